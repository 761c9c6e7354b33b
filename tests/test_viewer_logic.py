"""The viewer without a window: camera maths, keys and modes (viewer.logic), and
the drawing pipeline (viewer.ViewPipeline) on the headless conftest context.

Pipeline pictures are compared with the float64 evaluation in reference.py.
Tolerance 1/255 on covered, non-edge pixels: the screen pass stores 8 bits
(rounding: 0.5/255; measured 0.50/255 here) and the float32 GPU result
differs from float64 by far less than 0.5/255 for these methods away from
triangle edges (an edge pixel's centre can fall on the neighbouring triangle).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from pyrender_app.scene import camera as cam_math
from pyrender_app.shading import methods as M
from pyrender_app.viewer import logic as logic
from pyrender_app.shading.options import Options
from pyrender_app.scene.scene import Camera, DirectionalLight, PointLight, SpotLight

from helpers import srgb_curve, viewer_scene

TOL8 = 1.0 / 255.0

coord = st.floats(-5, 5, allow_nan=False)
pixels = st.floats(-400, 400, allow_nan=False)


@st.composite
def cameras(draw):
    target = np.array([draw(coord), draw(coord), draw(coord)])
    direction = np.array([draw(coord), draw(coord), draw(coord)])
    if np.linalg.norm(direction) < 0.1:
        direction = np.array([0.0, 0.0, 1.0])
    d = draw(st.floats(0.5, 20))
    eye = target + direction / np.linalg.norm(direction) * d
    up = draw(st.sampled_from([(0.0, 1.0, 0.0), (0.0, 0.0, 1.0), (1.0, 0.0, 0.0)]))
    f = (target - eye) / d
    if abs(np.dot(f, up)) > 0.99:  # gluLookAt's degenerate case: the scene validator's concern
        up = (0.0, 1.0, 0.0) if abs(f[1]) < 0.9 else (1.0, 0.0, 0.0)
    return Camera(position=tuple(eye), target=tuple(target), up=up, width=160, height=120)


def forward(cam):
    f = np.subtract(cam.target, cam.position)
    return f / np.linalg.norm(f)


def angle_to(v, axis):
    v = np.asarray(v, float) / np.linalg.norm(v)
    a = np.asarray(axis, float) / np.linalg.norm(axis)
    return math.acos(np.clip(np.dot(v, a), -1, 1))


# --- camera ------------------------------------------------------------------

@settings(max_examples=60, deadline=None)
@given(cameras(), pixels, pixels)
def test_orbit_keeps_target_and_distance_and_an_orthonormal_up(cam, dx, dy):
    new = logic.orbit(cam, dx, dy)
    assert new.target == cam.target
    assert logic.distance(new) == pytest.approx(logic.distance(cam), rel=1e-9)
    up = np.asarray(new.up)
    assert np.linalg.norm(up) == pytest.approx(1.0, abs=1e-9)
    assert abs(np.dot(up, forward(new))) < 1e-9
    # never flips over the pole: the view stays off world up by the margin
    margin = logic.PITCH_MARGIN - 1e-9
    assert margin <= angle_to(np.subtract(new.position, new.target), cam.up) <= math.pi - margin


@settings(max_examples=40, deadline=None)
@given(cameras(), pixels)
def test_horizontal_drag_is_a_turntable_about_world_up(cam, dx):
    new = logic.orbit(cam, dx, 0.0)
    up = np.asarray(cam.up)
    before = np.dot(np.subtract(cam.position, cam.target), up)
    after = np.dot(np.subtract(new.position, new.target), up)
    assert after == pytest.approx(before, abs=1e-9)


def test_orbit_directions():
    cam = Camera(position=(0.0, 0.0, 3.0), target=(0.0, 0.0, 0.0), up=(0.0, 1.0, 0.0))
    right = logic.orbit(cam, 10, 0)   # drag right: the eye goes left (-x), the object turns right
    assert right.position[0] < -0.1
    down = logic.orbit(cam, 0, 10)    # drag down: the eye rises
    assert down.position[1] > 0.1
    # 0.01 rad per pixel
    assert angle_to(right.position, cam.position) == pytest.approx(10 * logic.ORBIT_RAD_PER_PX, rel=1e-9)


def test_zoom_changes_only_the_distance():
    cam = Camera(position=(1.0, 2.0, 3.0), target=(0.5, 0.0, 0.0))
    d = logic.distance(cam)
    near = logic.zoom(cam, 2)
    assert logic.distance(near) == pytest.approx(d * 0.81, rel=1e-12)
    assert np.allclose(forward(near), forward(cam)) and near.target == cam.target
    far = logic.zoom(cam, -1)
    assert logic.distance(far) == pytest.approx(d / 0.9, rel=1e-12)
    # clamped: never through the target, never beyond half the far plane
    assert logic.distance(logic.zoom(cam, 500)) == pytest.approx(4 * cam.near)
    assert logic.distance(logic.zoom(cam, -500)) == pytest.approx(cam.far / 2)


@settings(max_examples=40, deadline=None)
@given(cameras(), pixels, pixels)
def test_pan_moves_eye_and_target_together_and_the_target_follows_the_cursor(cam, dx, dy):
    new = logic.pan(cam, dx, dy, cam.height)
    shift_eye = np.subtract(new.position, cam.position)
    shift_target = np.subtract(new.target, cam.target)
    assert np.allclose(shift_eye, shift_target, atol=1e-9)
    assert abs(np.dot(shift_eye, forward(cam))) < 1e-9 * (1 + np.linalg.norm(shift_eye))
    # the old target, seen by the new camera, sits (dx, dy) pixels from the centre (y down)
    clip = cam_math.view_projection(new) @ np.append(np.subtract(cam.target, new.position), 1.0)
    px = (clip[0] / clip[3] + 1) / 2 * cam.width - cam.width / 2
    py = (1 - clip[1] / clip[3]) / 2 * cam.height - cam.height / 2
    assert px == pytest.approx(dx, abs=1e-6 * (1 + abs(dx)))
    assert py == pytest.approx(dy, abs=1e-6 * (1 + abs(dy)))


def test_resize_sets_the_aspect():
    cam = logic.resize(Camera(), 300, 100)
    assert (cam.width, cam.height) == (300, 100)
    assert logic.resize(cam, 0, 0).width == 1


@settings(max_examples=40, deadline=None)
@given(pixels, pixels)
def test_light_drag_turns_the_rig_about_the_target(dx, dy):
    cam = Camera(position=(0.0, 0.0, 3.0), target=(0.0, 0.5, 0.0))
    lights = (DirectionalLight(direction=(0.0, -1.0, -1.0)),
              PointLight(position=(1.0, 2.0, 2.0)),
              SpotLight(position=(2.0, 0.0, 1.0), direction=(-2.0, 0.0, -1.5)))
    moved = logic.move_lights(lights, cam, dx, dy)
    t = np.asarray(cam.target)
    d0, d1 = np.asarray(lights[0].direction), np.asarray(moved[0].direction)
    assert np.linalg.norm(d1) == pytest.approx(np.linalg.norm(d0))
    for a, b in zip(lights[1:], moved[1:]):
        assert np.linalg.norm(np.subtract(b.position, t)) == pytest.approx(np.linalg.norm(np.subtract(a.position, t)))
    # one rigid rotation: the spot still points the same way relative to the target
    def cos_to_target(light):
        a, b = np.asarray(light.direction), t - np.asarray(light.position)
        return np.dot(a, b) / np.linalg.norm(a) / np.linalg.norm(b)
    assert cos_to_target(moved[2]) == pytest.approx(cos_to_target(lights[2]), abs=1e-12)
    assert moved[0].type == "directional" and getattr(moved[0], "position", None) is None


def test_light_drag_right_moves_the_light_right():
    cam = Camera(position=(0.0, 0.0, 3.0), target=(0.0, 0.0, 0.0))
    (p,) = logic.move_lights((PointLight(position=(0.0, 0.0, 2.0)),), cam, 20, 0)
    assert p.position[0] > 0.1
    (q,) = logic.move_lights((PointLight(position=(0.0, 0.0, 2.0)),), cam, 0, 20)
    assert q.position[1] < -0.1  # drag down: the light goes down
    assert logic.move_lights((PointLight(position=(0.0, 0.0, 2.0)),), cam, 0, 0)[0].position == (0, 0, 2)


# --- keys and modes --------------------------------------------------------------

def test_number_keys_follow_the_methods_listing_order():
    s = logic.ViewerState()
    for i, name in enumerate(M.NAMES):
        assert s.press(str(i + 1)) == "method"
        assert s.method == name and s.options().method == name
    assert len(M.NAMES) == 7 and s.press("8") is None and s.method == M.NAMES[-1]


def test_toggles():
    s = logic.ViewerState()
    s.press("b")
    assert s.options().highlight == "blinn" and s.reference_options() == Options("phong", "exact", "blinn")
    s.press("B")  # case does not matter
    assert s.highlight == "phong"
    for key, attr in (("d", "diff"), ("s", "split"), ("h", "help"), ("l", "light_mode")):
        before = getattr(s, attr)
        s.press(key)
        s.release(key)
        assert getattr(s, attr) is (not before)
        s.press(key)
        s.release(key)
        assert getattr(s, attr) is before
    assert s.press("z") is None and s.press("escape") == "quit" and s.press("q") == "quit"
    assert s.press("p") == "screenshot" and s.press("r") == "reset"


def test_vectors_toggle_starts_from_the_methods_default():
    s = logic.ViewerState.from_options(Options("reflection"))
    assert s.options().resolved_vectors() == "reflect"  # reflection's registry default is reflect
    s.press("v")
    assert s.options().resolved_vectors() == "exact"
    s.press("1")
    s.press("v")
    assert s.options() == Options("phong", "reflect", "phong")
    # the reference is phong with exact vectors whatever the method uses
    assert s.reference_options().resolved_vectors() == "exact"
    s2 = logic.ViewerState.from_options(Options("duff", "reflect-literal", "blinn"))
    assert (s2.method, s2.vectors, s2.highlight) == ("duff", "reflect-literal", "blinn")
    s2.press("v")
    assert s2.vectors == "exact"


def test_gain_steps_and_clamps():
    s = logic.ViewerState()
    assert s.gain == logic.DEFAULT_GAIN
    s.press("]")
    assert s.gain == 20.0
    for _ in range(20):
        s.press("[")
    assert s.gain == logic.GAINS[0]


def test_drag_routing_and_the_light_key():
    s = logic.ViewerState()
    assert s.drag_action(True, False, False, False) == "orbit"
    assert s.drag_action(False, True, False, False) == "pan"
    assert s.drag_action(False, False, True, False) == "pan"
    assert s.drag_action(True, False, False, True) == "pan"
    assert s.drag_action(False, False, False, False) is None
    # l held while dragging: momentary
    s.press("l")
    assert s.drag_action(True, False, False, False) == "light"
    s.release("l")
    assert not s.light_mode and s.drag_action(True, False, False, False) == "orbit"
    # l tapped: stays on until tapped again
    s.press("l")
    s.release("l")
    assert s.light_mode and s.drag_action(True, False, False, False) == "light"
    s.press("l")
    s.release("l")
    assert not s.light_mode


def test_help_lists_every_key_and_method():
    text = logic.help_text()
    for key, (_, _, what) in logic.KEYS.items():
        assert f"{key:>3}  {what}" in text
    for name in M.NAMES:
        assert name in text
    assert "orbit" in text and "pan" in text and "zoom" in text


def test_status_line():
    s = logic.ViewerState.from_options(Options("hybrid"))
    line = logic.status_line(s, 1.234, 16.0, 0.0421)
    assert "4:hybrid" in line and "1.23 ms/frame" in line and "max err vs phong 0.0421" in line
    assert "vectors exact" in line and "highlight phong" in line
    s.press("d")
    s.press("s")
    assert "diff x10 split" in logic.status_line(s, None, None, float("nan"))
    assert "max err vs phong NaN" in logic.status_line(s, None, None, float("nan"))


# --- the drawing pipeline on the headless context ------------------------------

SCENE = viewer_scene(96, 72)


@pytest.fixture
def pipeline(ctx, scene_from):
    from pyrender_app.viewer.window import ViewPipeline

    p = ViewPipeline(ctx, scene_from(SCENE))
    yield p
    if p.renderer is not None:
        p.renderer.release()


def _target(ctx, size):
    tex = ctx.texture(size, 4)
    return tex, ctx.framebuffer([tex])


def _shown(ctx, pipeline, state):
    """(H, W, 3) float in [0, 1], row 0 at the top: what the screen pass draws."""
    from pyrender_app.viewer.window import read_framebuffer

    pipeline.render_views(state.options(), state.reference_options())
    tex, fbo = _target(ctx, pipeline.size)
    pipeline.compose(fbo, state)
    img = read_framebuffer(fbo, pipeline.size).astype(float) / 255.0
    fbo.release()
    tex.release()
    return img


def _reference(ctx, scene, options):
    """float64 clamped RGB, coverage, interior mask (no triangle edge in 3x3)."""
    from pyrender_app.shading.reference import edge_mask, reference_image
    from pyrender_app.gl.renderer import Renderer

    r = Renderer(ctx)
    tri, bary = r.gbuffer(scene)
    ref = reference_image(r, scene, options, (tri, bary))
    r.release()
    covered = tri >= 0
    return np.clip(ref[..., :3], 0, 1), covered, covered & ~edge_mask(tri)


def test_plain_view_is_the_methodssrgb_curve(ctx, pipeline):
    from pyrender_app.viewer.window import BACKGROUND

    for method in ("phong", "unnormalized", "gouraud"):
        state = logic.ViewerState.from_options(Options(method))
        img = _shown(ctx, pipeline, state)
        ref, covered, inner = _reference(ctx, pipeline.scene, Options(method))
        assert inner.sum() > 0.2 * inner.size
        assert np.abs(img - srgb_curve(ref))[inner].max() <= TOL8, method
        assert np.abs(img[~covered] - np.round(np.array(BACKGROUND) * 255) / 255).max() < 1e-6


def test_gpu_max_error_is_the_float_renders_difference(ctx, pipeline):
    state = logic.ViewerState.from_options(Options("phong"))
    pipeline.render_views(state.options(), state.reference_options())
    assert pipeline.max_error() == 0.0  # the same program twice: bit-identical
    state.press("7")
    pipeline.render_views(state.options(), state.reference_options())
    err = pipeline.max_error()
    a = np.frombuffer(pipeline.main_tex.read(), "f4").reshape(72, 96, 4)
    b = np.frombuffer(pipeline.ref_tex.read(), "f4").reshape(72, 96, 4)
    expect = np.abs(np.clip(a[..., :3], 0, 1) - np.clip(b[..., :3], 0, 1)).max()
    assert err == pytest.approx(float(expect), abs=1e-7)
    # and it is the float64 error of the method: float32 rounding apart
    ru, _, _ = _reference(ctx, pipeline.scene, Options("unnormalized"))
    rp, _, _ = _reference(ctx, pipeline.scene, Options("phong"))
    assert err == pytest.approx(np.abs(ru - rp).max(), abs=1e-3)
    assert err > 0.05  # the coarse sphere makes unnormalized visibly wrong


def test_diff_view_is_the_heat_map_of_the_difference(ctx, pipeline):
    import matplotlib

    inferno = matplotlib.colormaps["inferno"]
    state = logic.ViewerState.from_options(Options("phong"))
    state.press("d")
    img = _shown(ctx, pipeline, state)
    _, covered, inner = _reference(ctx, pipeline.scene, Options("phong"))
    zero = np.round(np.array(inferno(0.0)[:3]) * 255) / 255
    assert np.abs(img[covered] - zero).max() < 1e-6  # phong against itself: all zero colour

    state.press("7")
    img = _shown(ctx, pipeline, state)
    ru, _, _ = _reference(ctx, pipeline.scene, Options("unnormalized"))
    rp, _, _ = _reference(ctx, pipeline.scene, Options("phong"))
    e = np.clip(np.abs(ru - rp).max(axis=-1) * state.gain, 0, 1)
    expect = inferno(e)[..., :3]
    # matplotlib looks up the nearest of 256 entries, the shader interpolates them:
    # up to one entry apart (inferno's steps are < 0.02), plus 8-bit rounding
    assert np.abs(img - expect)[inner].max() <= 0.02 + TOL8
    assert (np.abs(img[inner] - zero).max(axis=-1) > 0.1).mean() > 0.3  # not all zero colour


def test_split_view(ctx, pipeline):
    state = logic.ViewerState.from_options(Options("unnormalized"))
    state.press("s")
    img = _shown(ctx, pipeline, state)
    ru, _, inner = _reference(ctx, pipeline.scene, Options("unnormalized"))
    rp, _, _ = _reference(ctx, pipeline.scene, Options("phong"))
    half = pipeline.size[0] // 2
    left, right = inner.copy(), inner.copy()
    left[:, half - 1:] = False
    right[:, :half] = False
    assert np.abs(img - srgb_curve(ru))[left].max() <= TOL8
    assert np.abs(img - srgb_curve(rp))[right].max() <= TOL8
    assert np.all(img[:, half - 1] == 1.0)  # the divider
    assert np.abs(ru - rp)[left].max() > 0.05 and np.abs(ru - rp)[right].max() > 0.05  # the halves can tell


def test_camera_and_size_changes_reach_thesrgb_curve(ctx, pipeline):
    """Orbit re-uploads the camera-relative vertices; a resize re-creates the targets."""
    from dataclasses import replace

    state = logic.ViewerState.from_options(Options("phong"))
    _shown(ctx, pipeline, state)  # the first view is drawn: its vertex data is on the GPU
    cam = logic.zoom(logic.orbit(pipeline.scene.camera, 40, -25), 1)
    scene = pipeline.scene.with_camera(position=cam.position, target=cam.target, up=cam.up)
    moved = logic.move_lights(scene.lights, cam, 30, 10)
    scene = scene.with_lights(moved)
    pipeline.set_scene(scene)
    img = _shown(ctx, pipeline, state)
    ref, _, inner = _reference(ctx, scene, Options("phong"))
    assert np.abs(img - srgb_curve(ref))[inner].max() <= TOL8
    old, _, _ = _reference(ctx, replace(scene, camera=replace(scene.camera, position=(0.0, 0.4, 2.8),
                                                              target=(0.0, 0.0, 0.0), up=(0.0, 1.0, 0.0))),
                           Options("phong"))
    assert np.abs(img - old).max() > 0.1  # the view did change

    scene = scene.with_size(64, 80)
    pipeline.set_scene(scene)
    img = _shown(ctx, pipeline, state)
    ref, _, inner = _reference(ctx, scene, Options("phong"))
    assert img.shape == (80, 64, 3) and np.abs(img - srgb_curve(ref))[inner].max() <= TOL8


def test_help_overlay_covers_only_its_box(ctx, pipeline):
    from pyrender_app.viewer.window import read_framebuffer, text_image

    assert len(logic.help_text().splitlines()) == len(logic.KEYS) + 5
    text = "1:phong"  # a short line, so the box leaves most of this small target alone
    rgba = text_image(text, 96, 72)
    assert rgba.shape == (72, 96, 4) and rgba[..., 3].max() > 200 and rgba[-1, -1, 3] == 0
    state = logic.ViewerState()
    plain = _shown(ctx, pipeline, state)
    tex, fbo = _target(ctx, pipeline.size)
    pipeline.compose(fbo, state)
    pipeline.overlay(fbo, text)
    img = read_framebuffer(fbo, pipeline.size).astype(float) / 255
    fbo.release()
    tex.release()
    box = rgba[..., 3] > 0
    assert 0.02 < box.mean() < 0.5
    assert np.abs(img - plain)[box].max() > 0.2
    assert np.array_equal(img[~box], plain[~box])


def test_the_engine_key_switches_engines_and_keeps_the_precision_for_the_scanline():
    s = logic.ViewerState.from_options(Options("duff", engine="scanline", precision="float64"))
    assert s.options() == Options("duff", engine="scanline", precision="float64")
    s.press("e")
    assert s.engine == "gl" and s.options() == Options("duff")   # GL shades in float32: a valid Options
    s.options().validate()
    s.press("e")
    assert s.options().engine == "scanline" and s.options().precision == "float64"
    line = logic.status_line(s, 20.0, None, 0.01, (18.5, 15), None)
    assert "3:duff | scanline float64" in line and "median 18.50 ms of 15" in line
    assert "vs float64 phong ..." in line
    assert "vs float64 phong 0.0123" in logic.status_line(s, 20.0, None, 0.01, (18.5, 15), 0.0123)
