"""The viewer's engines are the interface's (pyrender_app/engine.py): what the headless
pipeline (viewer.ViewPipeline) draws and measures on the conftest context.

- a pan and orbit that leaves the mesh behind the eye shows an empty view on both engines
  (the GL engine drew one already; the scan-line engine closed the viewer with InputError);
- the status line's "vs float64 phong" is compare's own number (analysis/comparison.measure:
  the same function, the same reference sampling) on a real mesh, and names the sampling.
"""

from __future__ import annotations

import numpy as np
import pytest

import pyrender_app as pa
from pyrender_app.shading.options import Options
from pyrender_app.viewer import logic

from helpers import viewer_scene

ENGINES = ("gl", "scanline")


@pytest.fixture
def pipeline(ctx, scene_from):
    from pyrender_app.viewer.window import ViewPipeline

    p = ViewPipeline(ctx, scene_from(viewer_scene(64, 48)))
    yield p
    p.renderer.release()


def _behind_the_eye(cam):
    """A right drag far enough that the target leaves the mesh, then an orbit of a quarter turn:
    the eye ends past the mesh, looking away from it."""
    cam = logic.pan(cam, -200.0, 0.0, cam.height)   # eye and target move 200 px along +right
    for dx in (1.0, -1.0):
        turned = logic.orbit(cam, dx * (np.pi / 2) / logic.ORBIT_RAD_PER_PX, 0.0)
        forward = np.subtract(turned.target, turned.position)
        if np.dot(-np.asarray(turned.position), forward) < 0:   # the origin (the mesh) is behind
            return turned
    raise AssertionError("no quarter turn leaves the mesh behind the eye")


@pytest.mark.parametrize("engine", ENGINES)
def test_a_pan_and_orbit_leaving_the_mesh_behind_shows_an_empty_view(pipeline, engine):
    scene = pipeline.scene
    cam = _behind_the_eye(scene.camera)
    # precondition: every vertex lies behind the eye (negative view depth)
    forward = np.subtract(cam.target, cam.position)
    assert ((scene.mesh.positions - np.asarray(cam.position)) @ forward).max() < 0
    options = Options("phong", engine=engine)
    pipeline.render_views(options, logic.ViewerState().reference_options())   # the first pose: the mesh seen
    assert (pipeline.method_image()[..., 3] > 0).sum() > 0
    pipeline.set_scene(scene.with_camera(position=cam.position, target=cam.target, up=cam.up))
    pipeline.render_views(options, logic.ViewerState().reference_options())
    img = pipeline.method_image()
    assert img.shape == (48, 64, 4) and not np.any(img)   # nothing drawn, no error
    assert pipeline.max_error() == 0.0


@pytest.mark.parametrize("engine", ENGINES)
def test_the_viewers_float64_error_is_compares(ctx, tmp_path, shared_spot, engine):
    from pyrender_app.viewer.window import ViewPipeline

    scene = pa.load_scene(shared_spot).with_size(96, 72)
    options = Options("phong", engine=engine)
    reference = logic.ViewerState().reference_options()
    p = ViewPipeline(ctx, scene)
    try:
        p.render_views(options, reference)
        error, sampled = p.error64(options, reference)
    finally:
        p.renderer.release()
    report = pa.compare(scene, methods=["phong"], engine=engine)
    assert error == report["methods"]["phong"]["max_abs_error"]
    # exact phong against float64 phong sampled as the engine samples: float32 rounding only
    assert error < 1e-4
    assert report["reference_sampling"].startswith(sampled)
    state = logic.ViewerState(engine=engine)
    line = logic.status_line(state, 1.0, None, 0.0, (1.0, 3), error, sampled)
    assert f"vs float64 phong ({sampled}) {error:.3g}" in line


def test_a_moving_camera_on_a_millimetre_mesh_uploads_no_new_mesh(ctx, tmp_path):
    """The viewer's scene changes camera every frame; drawn rescaled (a 4572 mm panel), the
    rescaled mesh is the last frame's, so only the eye moves (Geometry kept, no upload of a mesh)."""
    import trimesh

    from pyrender_app.viewer.window import ViewPipeline

    trimesh.creation.box(extents=(4572.0, 3000.0, 10.0)).export(tmp_path / "panel.stl")
    scene = pa.load_scene(tmp_path / "panel.stl").with_size(64, 48).with_camera(frame=False)
    p = ViewPipeline(ctx, scene)
    try:
        options, reference = Options("phong"), logic.ViewerState().reference_options()
        p.render_views(options, reference)
        geometry = p.renderer._geometry
        cam = logic.orbit(scene.camera, 30.0, 10.0)
        p.set_scene(scene.with_camera(position=cam.position, target=cam.target, up=cam.up))
        p.render_views(options, reference)
        assert p.renderer._geometry is geometry
        assert (p.method_image()[..., 3] > 0).sum() > 100
    finally:
        p.renderer.release()
