"""The scene's own units through every loader: a scene file whose mesh is scaled by 1e-4, 1
or 1e4, a mesh file given as the scene (a 4572 mm STL made here), and `pa.Scene`. Each is
read back as written (the camera's numbers are the file's), drawn by both engines in both
projections, and its depth compared with the plane's distance ray-cast here in float64
through each pixel centre (tolerance 1e-4 relative, as tests/test_depth.py: the 24-bit
buffer's step and float32 rounding; the rescale an engine draws with is a power of two and
exact). The errors a user reads name the numbers they wrote, and their advice works.
"""

from __future__ import annotations

import re

import numpy as np
import pytest

import pyrender_app as pa
from pyrender_app.cli import main
from pyrender_app.scene.scale import unit_factor

from test_depth import ENGINES, H, PROJECTIONS, W, _rays, renderer  # noqa: F401  (renderer: its fixture)

SCALES = (1e-4, 1.0, 1e4)
TOL = 1e-4


def _plane_scene_text(scale: float, projection: str) -> str:
    """A 6 x 6 plane (z = 0) scaled by `scale`, seen obliquely from 2.5 sizes away, every
    length of the camera in the same units."""
    s = scale
    lens = f"ymag = {1.2 * s!r}" if projection == "orthographic" else "fov_y = 30.0"
    return f"""
[mesh]
primitive = "plane"
size = [6.0, 6.0]
scale = {s!r}

[[lights]]
type = "directional"
direction = [0.0, 0.0, -1.0]

[camera]
position = [{0.7 * s!r}, {-1.1 * s!r}, {2.5 * s!r}]
target = [0.0, 0.0, 0.0]
width = {W}
height = {H}
{lens}
near = {0.01 * s!r}
far = {100.0 * s!r}
projection = "{projection}"
"""


def _plane_depth(cam, z0: float = 0.0, half: tuple = (3.0, 3.0)):
    """(t along the view axis where each pixel's ray meets the plane z = z0, inside the rectangle)."""
    origin, d = _rays(cam)
    t = (z0 - origin[..., 2]) / d[..., 2]
    hit = (np.abs(origin[..., 0] + t * d[..., 0]) < half[0]) & (np.abs(origin[..., 1] + t * d[..., 1]) < half[1])
    return t, hit


def _assert_depth(rgba, depth, t, hit):
    covered = rgba[..., 3] > 0.5
    assert np.array_equal(np.isfinite(depth), covered)
    assert covered.sum() > 0.9 * hit.sum() > 0 and not np.any(covered & ~hit)
    rel = np.abs(depth[covered] - t[covered]) / t[covered]
    assert rel.max() <= TOL, rel.max()


@pytest.mark.parametrize("engine", ENGINES)
@pytest.mark.parametrize("projection", PROJECTIONS)
@pytest.mark.parametrize("scale", SCALES)
def test_a_scene_file_is_read_as_written_and_its_depth_is_in_its_units(renderer, tmp_path, engine, projection,
                                                                       scale):
    path = tmp_path / "plane.toml"
    path.write_text(_plane_scene_text(scale, projection))
    scene = pa.load_scene(path)
    # the file's numbers, not a rescaled copy's (1e-4 and 1e4 are beyond the free octaves)
    assert scene.camera.position == (0.7 * scale, -1.1 * scale, 2.5 * scale)
    assert scene.camera.near == 0.01 * scale and scene.camera.far == 100.0 * scale
    if projection == "orthographic":
        assert scene.camera.ymag == 1.2 * scale
    assert float(np.abs(scene.mesh.positions).max()) == pytest.approx(3.0 * scale, rel=1e-12)
    assert (unit_factor(scene) == 1.0) == (scale == 1.0)
    rgba, depth = renderer.render(scene, engine=engine, depth=True)
    t, hit = _plane_depth(scene.camera, half=(3.0 * scale, 3.0 * scale))
    _assert_depth(rgba, depth, t, hit)
    # the picture is the one of the same scene at unit size
    path1 = tmp_path / "unit.toml"
    path1.write_text(_plane_scene_text(1.0, projection))
    unit = renderer.render(pa.load_scene(path1), engine=engine)
    assert np.abs(rgba - unit).max() <= 1e-5


@pytest.mark.parametrize("engine", ENGINES)
@pytest.mark.parametrize("projection", PROJECTIONS)
@pytest.mark.parametrize("scale", (1e-4, 1e4))
def test_the_command_lines_depth_is_in_the_files_units(tmp_path, scale, projection, engine):
    path = tmp_path / "plane.toml"
    path.write_text(_plane_scene_text(scale, projection))
    out = tmp_path / "depth.npy"
    assert main(["render", str(path), "--depth", str(out), "--raw", str(tmp_path / "raw.npy"),
                 "--engine", engine]) == 0
    depth, rgba = np.load(out), np.load(tmp_path / "raw.npy")
    t, hit = _plane_depth(pa.load_scene(path).camera, half=(3.0 * scale, 3.0 * scale))
    _assert_depth(rgba, depth, t, hit)


def _stl_4572mm(path):
    """A slab 4572 x 3000 x 10 mm (a 15 ft panel drawn in millimetres), its front face at z = 5."""
    import trimesh

    trimesh.creation.box(extents=(4572.0, 3000.0, 10.0)).export(path)


@pytest.mark.parametrize("engine", ENGINES)
@pytest.mark.parametrize("projection", PROJECTIONS)
def test_a_mesh_file_in_millimetres_as_the_scene(renderer, tmp_path, engine, projection):
    path = tmp_path / "panel.stl"
    _stl_4572mm(path)
    scene = pa.load_scene(path).with_size(W, H)
    if projection == "orthographic":   # framed again: ymag in millimetres
        scene = scene.with_camera(projection=projection)
        assert scene.camera.ymag > 1500.0
    assert unit_factor(scene) != 1.0   # far from unit size: drawn rescaled
    extent = scene.mesh.positions.max(axis=0) - scene.mesh.positions.min(axis=0)
    assert extent == pytest.approx((4572.0, 3000.0, 10.0))   # millimetres, as written
    cam = scene.camera
    assert cam.position[2] > 4572.0 / 2   # framed from in front, in millimetres
    rgba, depth = renderer.render(scene, engine=engine, depth=True)
    t, hit = _plane_depth(cam, z0=5.0, half=(2286.0, 1500.0))
    _assert_depth(rgba, depth, t, hit)
    # the same panel as a pa.Scene (the API path) gives the same depth
    api = pa.Scene(objects=scene.objects, lights=scene.lights, camera=cam)
    assert np.array_equal(renderer.render(api, engine=engine, depth=True)[1], depth)


@pytest.mark.parametrize("engine", ENGINES)
def test_a_camera_moved_in_the_files_units_is_taken(renderer, tmp_path, engine):
    path = tmp_path / "plane.toml"
    path.write_text(_plane_scene_text(1e4, "perspective"))
    moved = pa.load_scene(path).with_camera(position=(0.0, 0.0, 2.5e4))
    assert moved.camera.position == (0.0, 0.0, 2.5e4)
    rgba, depth = renderer.render(moved, engine=engine, depth=True)
    assert abs(float(depth[H // 2, W // 2]) - 2.5e4) <= TOL * 2.5e4


def test_the_near_error_names_the_files_number_and_its_advice_works(renderer, tmp_path):
    """A camera 1000 above a plane 60000 across, looking along it: the plane crosses near,
    and near = 0.001 is too small for the depth buffer. The advice, followed, renders."""
    text = _plane_scene_text(1e4, "perspective")
    text = re.sub(r"position = .*", "position = [0.0, -2.0e4, 1.0e3]", text)
    text = re.sub(r"target = .*", "target = [0.0, 3.0e4, 0.0]", text)
    text = re.sub(r"near = .*", "near = 0.001", text).replace("far = 1000000.0", "far = 1.0e6")
    path = tmp_path / "low.toml"
    path.write_text(text)
    scene = pa.load_scene(path)
    with pytest.raises(pa.InputError) as e:
        renderer.render(scene)
    message = str(e.value)
    assert "[camera].near: 0.001 is too small" in message, message
    advice = float(re.search(r"raise near to at least (\S+)", message).group(1))
    assert 1e-3 < advice < 1.0   # the file's units (a rescaled copy's would be ~1e-6)
    path.write_text(re.sub(r"near = .*", f"near = {advice!r}", text))
    for engine in ENGINES:
        rgba = renderer.render(pa.load_scene(path), engine=engine)
        assert (rgba[..., 3] > 0).sum() > 0


def test_a_mesh_outside_near_far_is_named_in_the_files_units(renderer, tmp_path):
    text = re.sub(r"far = .*", "far = 1000.0", _plane_scene_text(1e4, "perspective"))
    path = tmp_path / "far.toml"
    path.write_text(text)
    with pytest.raises(pa.InputError, match=r"depths \[9.04e\+03, 4.73e\+04\], outside near = 100 .. far = 1000: nothing"):
        renderer.render(pa.load_scene(path))


@pytest.mark.parametrize("engine", ENGINES)
def test_frame_is_render_with_its_options_made_once(renderer, tmp_path, engine):
    from pyrender_app.engine import Frame
    from pyrender_app.shading.options import Options

    path = tmp_path / "plane.toml"
    path.write_text(_plane_scene_text(1e4, "perspective"))
    scene = pa.load_scene(path)
    frame = renderer.frame(scene, Options("phong", engine=engine), depth=True)
    rgba, depth = renderer.render(scene, method="phong", engine=engine, depth=True)
    assert isinstance(frame, Frame) and frame.ids is None
    assert np.array_equal(frame.rgba, rgba) and np.array_equal(frame.depth, depth)
    with pytest.raises(pa.InputError, match="^OffscreenRenderer.frame: options: expected"):
        renderer.frame(scene, "phong")
    with pytest.raises(pa.InputError, match="^OffscreenRenderer.frame: method 'nope' is unknown"):
        renderer.frame(scene, Options("nope", engine=engine))
