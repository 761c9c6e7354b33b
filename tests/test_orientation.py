"""[mesh] rotate and [camera] frame (docs/scene-format.md): a downloaded model, Y-up or Z-up,
renders upright and whole without a hand-computed camera."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from helpers import scene_toml
from optional import shared_mesh

import pyrender_app as pa
from pyrender_app.scene.scene import parse_scene

SPOT = shared_mesh("spot.obj")   # Y-up, facing +z, 5856 triangles
pytestmark = pytest.mark.usefixtures("shared_spot")
LIGHTS = [{"type": "directional", "direction": [-0.3, -0.5, -1.0]}]


def _z_up_copy(tmp_path) -> Path:
    """spot.obj as a Z-up tool would write it: (x, y, z) -> (x, -z, y), a +90 degree turn about x."""
    out = []
    for line in SPOT.read_text().splitlines():
        if line.startswith("v "):
            x, y, z = (float(t) for t in line.split()[1:4])
            line = f"v {x!r} {-z!r} {y!r}"
        out.append(line)
    path = tmp_path / "spot-z-up.obj"
    path.write_text("\n".join(out) + "\n")
    return path


def test_rotate_is_rz_ry_rx_in_degrees_as_trimesh_builds_it():
    import trimesh.transformations as T

    rng = np.random.default_rng(3)
    v = rng.normal(size=(30, 3))
    f = np.array([[0, 1, 2], [3, 4, 5]])
    n = rng.normal(size=(30, 3))
    m = pa.Mesh(v, f, n, rotate=(30.0, -40.0, 125.0), scale=2.0, translate=(1.0, 2.0, 3.0))
    # an independent build: static axes x, then y, then z (sxyz), from trimesh
    R = T.euler_matrix(*np.radians([30.0, -40.0, 125.0]), axes="sxyz")[:3, :3]
    np.testing.assert_allclose(m.positions, 2.0 * v @ R.T + [1.0, 2.0, 3.0], rtol=0, atol=1e-12)
    np.testing.assert_allclose(m.normals, (n / np.linalg.norm(n, axis=1, keepdims=True)) @ R.T, atol=1e-12)
    quarter = pa.Mesh(v, f, n, rotate=(90.0, 0.0, 0.0))
    assert np.array_equal(quarter.positions, np.column_stack([v[:, 0], -v[:, 2], v[:, 1]]))   # exact


def test_a_z_up_model_turned_back_renders_as_the_y_up_one(tmp_path):
    """The Z-up copy with rotate = [-90, 0, 0] is the same mesh, exactly (quarter turns are exact),
    and so the same picture."""
    cam = {"width": 80, "height": 60, "frame": True, "position": [1.0, 0.3, 2.0]}
    upright = parse_scene(scene_toml({"path": str(SPOT)}, LIGHTS, camera=cam), str(tmp_path / "a.toml"))
    turned = parse_scene(scene_toml({"path": str(_z_up_copy(tmp_path)), "rotate": [-90.0, 0.0, 0.0]}, LIGHTS,
                                    camera=cam), str(tmp_path / "b.toml"))
    assert np.array_equal(upright.mesh.positions, turned.mesh.positions)
    np.testing.assert_allclose(turned.mesh.normals, upright.mesh.normals, atol=1e-15)
    with pa.OffscreenRenderer() as r:
        a, b = r.render(upright), r.render(turned)
    assert a[..., 3].sum() > 800
    # float32 output of float64 normals equal to 1e-15: the same float32 values but for a rare rounding
    np.testing.assert_allclose(a, b, rtol=0, atol=1e-6)


@pytest.mark.parametrize("size,direction", [((120, 90), (0.0, 0.0, 1.0)), ((200, 60), (1.0, 0.6, 0.4)),
                                            ((50, 150), (-1.0, -0.2, -0.5))])
def test_frame_fits_the_mesh_whole_and_large(tmp_path, size, direction):
    """Framed from any direction and aspect, no covered pixel lies on the image border, and the mesh
    fills most of the narrower side; the placement matches the documented formula."""
    w, h = size
    cam = {"frame": True, "position": list(direction), "width": w, "height": h}
    scene = parse_scene(scene_toml({"path": str(SPOT), "scale": 7.0, "translate": [40.0, -3.0, 9.0]}, LIGHTS,
                                   camera=cam), str(tmp_path / "s.toml"))
    with pa.OffscreenRenderer() as r:
        alpha = r.render(scene)[..., 3]
    assert alpha[0].sum() == alpha[-1].sum() == alpha[:, 0].sum() == alpha[:, -1].sum() == 0, "cut off"
    rows, cols = np.flatnonzero(alpha.any(axis=1)), np.flatnonzero(alpha.any(axis=0))
    span = max((rows[-1] - rows[0] + 1) / h, (cols[-1] - cols[0] + 1) / w)
    assert span > 0.5, span   # not a speck in the middle
    # the documented placement: c - D d, D = 1.05 r / sin(h), h the narrower half-angle
    c, radius = scene.mesh.bounding_sphere()
    half = min(math.radians(45.0) / 2, math.atan(math.tan(math.radians(45.0) / 2) * w / h))
    d = -np.asarray(direction) / np.linalg.norm(direction)
    np.testing.assert_allclose(scene.camera.position, c - 1.05 * radius / math.sin(half) * d, rtol=1e-12)
    np.testing.assert_allclose(scene.camera.target, c, rtol=1e-12)


def test_frame_follows_a_new_size():
    """--width/--height change the aspect: the camera is framed again for it."""
    mesh = pa.Mesh.load(SPOT)
    scene = pa.Scene(mesh=mesh, lights=[pa.DirectionalLight(direction=(0, 0, -1))],
                     camera=pa.Camera(frame=True, width=100, height=100))
    wide = scene.with_size(400, 100)
    tall = scene.with_size(100, 400)
    assert wide.camera.position == scene.camera.position   # the height stays the narrower side
    assert tall.camera.position[2] > 2 * scene.camera.position[2] - mesh.bounding_sphere()[0][2]
    without = pa.Scene(mesh=mesh, lights=scene.lights, camera=pa.Camera(width=100, height=100))
    assert without.camera.position == (0.0, 0.0, 3.0)   # frame = false keeps the given camera
