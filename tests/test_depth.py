"""Depth (render(..., depth=True), render --depth) against the analytic distance of a
plane and a sphere, ray-cast here in float64 through each pixel centre, for both
engines and both projections.

Tolerance 1e-4 relative. The plane is exact in the mesh, so what is left is the
24-bit depth buffer's step (near is fitted to half the nearest depth: ~z/near *
2^-24 ~ 1e-7) and float32 rounding. The sphere is an icosphere of 6 subdivisions
whose flat triangles lie inside the sphere by at most ~4e-5 of its radius; seen
5 radii away and where the ray meets the surface at less than 60 degrees from
its normal, the mesh's depth is within ~2e-5 of the sphere's.
"""

from __future__ import annotations

import numpy as np
import pytest

import pyrender_app as pa
from pyrender_app.scene.camera import look_at_rotation
from pyrender_app.scene.mesh import load_mesh

W, H = 48, 36
ENGINES = ("gl", "scanline")
PROJECTIONS = ("perspective", "orthographic")


def _scene(mesh, projection, position, far=100.0):
    cam = pa.Camera(position=position, target=(0.0, 0.0, 0.0), width=W, height=H, fov_y=30.0, ymag=1.2,
                    projection=projection, far=far)
    return pa.Scene(mesh=mesh, lights=[pa.DirectionalLight(direction=(0.0, 0.0, -1.0))], camera=cam)


def _rays(cam):
    """Per pixel centre (origin, direction) in world space, the direction's component
    along the view axis 1, so a ray parameter t is the distance along the view axis."""
    rot = look_at_rotation(cam.position, cam.target, cam.up)    # rows: right, up, -forward
    j, i = np.mgrid[0:H, 0:W]
    x, y = (i + 0.5) / W * 2.0 - 1.0, 1.0 - (j + 0.5) / H * 2.0
    eye = np.asarray(cam.position, np.float64)
    if cam.projection == "orthographic":
        offset = np.stack([x * cam.ymag * W / H, y * cam.ymag, np.zeros_like(x)], -1) @ rot
        return eye + offset, np.broadcast_to(-rot[2], (H, W, 3))
    t = np.tan(np.radians(cam.fov_y) / 2.0)
    d = np.stack([x * t * W / H, y * t, -np.ones_like(x)], -1) @ rot
    return np.broadcast_to(eye, (H, W, 3)), d


@pytest.fixture(scope="module")
def renderer():
    with pa.OffscreenRenderer() as r:
        yield r


@pytest.mark.parametrize("engine", ENGINES)
@pytest.mark.parametrize("projection", PROJECTIONS)
def test_plane_depth(renderer, engine, projection):
    mesh = load_mesh(primitive="plane", params={"size": (6.0, 6.0)}, scene_file="plane")
    scene = _scene(mesh, projection, (0.7, -1.1, 2.5))             # seen obliquely: depth varies
    rgba, depth = renderer.render(scene, engine=engine, depth=True)
    assert depth.dtype == np.float32 and depth.shape == (H, W)
    origin, d = _rays(scene.camera)
    t = -origin[..., 2] / d[..., 2]                               # the plane z = 0
    hit = (np.abs(origin[..., 0] + t * d[..., 0]) < 3.0) & (np.abs(origin[..., 1] + t * d[..., 1]) < 3.0)
    covered = rgba[..., 3] > 0.5
    assert np.array_equal(np.isfinite(depth), covered)
    assert np.all(np.isinf(depth[~covered]))
    assert covered.sum() > 0.9 * hit.sum() and not np.any(covered & ~hit)
    rel = np.abs(depth[covered] - t[covered]) / t[covered]
    assert rel.max() <= 1e-4, rel.max()
    # row 0 is the top: the camera is below the plane's centre, looking up at it, so the
    # top rows see farther points than the bottom ones
    assert np.nanmean(np.where(covered, depth, np.nan)[0]) > np.nanmean(np.where(covered, depth, np.nan)[-1])


@pytest.mark.parametrize("engine", ENGINES)
@pytest.mark.parametrize("projection", PROJECTIONS)
def test_sphere_depth(renderer, engine, projection):
    mesh = load_mesh(primitive="icosphere", params={"subdivisions": 6}, scene_file="sphere")
    scene = _scene(mesh, projection, (0.3, 0.2, 5.0))
    rgba, depth = renderer.render(scene, engine=engine, depth=True)
    origin, d = _rays(scene.camera)
    a, b = (d * d).sum(-1), 2.0 * (origin * d).sum(-1)
    disc = b * b - 4.0 * a * ((origin * origin).sum(-1) - 1.0)
    hit = disc > 0
    t = (-b - np.sqrt(np.where(hit, disc, 0.0))) / (2.0 * a)
    p = origin + t[..., None] * d
    cos_incidence = np.abs((p * d).sum(-1)) / np.sqrt(a)
    inner = hit & (cos_incidence > 0.5)
    assert np.all(np.isfinite(depth[inner])) and np.all(np.isinf(depth[~hit]))
    rel = np.abs(depth[inner] - t[inner]) / t[inner]
    assert inner.sum() > 300 and rel.max() <= 1e-4, rel.max()


def test_depth_in_the_scenes_units(renderer):
    """A scene far from unit size is shaded rescaled by a power of two; depth is in its own units."""
    mesh = load_mesh(primitive="plane", params={"size": (6e4, 6e4)}, scene_file="plane")
    scene = _scene(mesh, "perspective", (0.0, 0.0, 2.5e4), far=1e6)
    _, depth = renderer.render(scene, depth=True)
    assert abs(float(depth[H // 2, W // 2]) - 2.5e4) <= 1e-4 * 2.5e4
