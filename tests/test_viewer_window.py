"""The real viewer window under Xvfb: what it shows, key and mouse handling, the CLI.

Xvfb is started here on a free display (-displayfd picks it); without Xvfb
or Mesa's GLX the window tests skip naming the package, and fail under CI=true
(.ci/run installs both; tests/optional.py). The window runs in a child
process (this file run as a script, `drive` below) because its GLX context
must not share this process with the headless EGL context of the other
tests. The driver feeds events through moderngl-window's pyglet handlers
(on_key_press, on_mouse_press/drag, on_mouse_scroll) with its key constants,
and saves what the window's framebuffer holds after each step.

Pictures are compared with the float64 evaluation in reference.py at the
window's size. Tolerance 1/255 on covered, non-edge pixels: the window holds
8 bits (0.5/255 rounding) and float32 vs float64 is far below that away from
triangle edges.
"""

from __future__ import annotations

import json
import os
import select
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

TOL8 = 1.0 / 255.0
W, H = 160, 120



# --- the child process: a real window, driven -----------------------------------

def drive(scene_path: str, out: str) -> None:
    from dataclasses import asdict

    from pyrender_app.shading.options import Options
    from pyrender_app.scene.scene import load_scene
    from pyrender_app.viewer.window import Viewer, open_window

    out = Path(out)
    scene = load_scene(scene_path)
    wnd = open_window(W, H, vsync=False)
    viewer = Viewer(wnd, scene, Options("phong"), screenshot_dir=out)
    K = wnd.keys
    record = {}

    def shot(name):
        viewer.frame()
        np.save(out / f"{name}.npy", viewer.read_window())
        s = viewer.state
        record[name] = {"method": s.method, "diff": s.diff, "split": s.split, "status": viewer.status,
                        "max_error": viewer.max_error, "camera": asdict(viewer.scene.camera),
                        "engine": s.engine, "draw_times": viewer.draw_times, "median_ms": viewer.median_ms,
                        "error64": viewer.error64,
                        "saved": [str(p) for p in viewer.saved]}
        wnd.swap_buffers()

    def press(*keys):
        for k in keys:
            wnd.on_key_press(k, 0)
            wnd.on_key_release(k, 0)

    shot("phong")
    press(K.NUMBER_7)
    shot("unnormalized")
    press(K.NUMBER_2)
    shot("gouraud")
    press(K.NUMBER_1, K.D)
    shot("diff_phong")
    press(K.NUMBER_7)
    shot("diff_unnormalized")
    press(K.D, K.S)
    shot("split_unnormalized")
    # the scan-line engine, switched live: after a few still frames the float64 error is in
    press(K.S, K.E)
    shot("scanline_moving")
    for _ in range(4):
        viewer.frame()
        wnd.swap_buffers()
    shot("scanline")
    press(K.E, K.S)
    press(K.S, K.NUMBER_1)
    # pyglet coordinates: y up; left button = 1
    wnd.on_mouse_press(80, 60, 1, 0)
    wnd.on_mouse_drag(110, 40, 30, -20, 1, 0)
    wnd.on_mouse_release(110, 40, 1, 0)
    wnd.on_mouse_scroll(80, 60, 0, 1)
    press(K.P)
    shot("orbit")
    wnd.size = (120, 90)
    for _ in range(50):  # the X server answers with a resize event
        if viewer.size == (120, 90):
            break
        viewer.frame()
        wnd.swap_buffers()
    shot("resized")
    press(K.Q)
    record["closing"] = bool(wnd.is_closing)
    (out / "record.json").write_text(json.dumps(record))


if __name__ == "__main__" and sys.argv[1:2] == ["--drive"]:
    drive(sys.argv[2], sys.argv[3])
    raise SystemExit(0)


# --- the tests --------------------------------------------------------------------

from helpers import APP, PYTHON, run_env, srgb_curve, viewer_scene, write_scene  # noqa: E402
from optional import GLX, XVFB, require  # noqa: E402

SCENE = viewer_scene(W, H)


@pytest.fixture(scope="module")
def display():
    """A private Xvfb server; its display name (":N")."""
    require(XVFB, GLX)
    xvfb = shutil.which("Xvfb")
    r, w = os.pipe()
    proc = subprocess.Popen([xvfb, "-displayfd", str(w), "-screen", "0", "640x480x24", "-nolisten", "tcp"],
                            pass_fds=(w,), stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    os.close(w)
    number = b""
    try:
        while not number.endswith(b"\n"):
            ready, _, _ = select.select([r], [], [], 30)
            chunk = os.read(r, 16) if ready else b""
            if not chunk:
                proc.kill()
                pytest.fail(f"Xvfb did not start: {proc.stderr.read().decode(errors='replace')[-500:]}")
            number += chunk
    finally:
        os.close(r)
    yield f":{int(number)}"
    proc.terminate()
    proc.wait(10)


@pytest.fixture(scope="module")
def scene_path(tmp_path_factory):
    return write_scene(tmp_path_factory.mktemp("viewer"), SCENE)


@pytest.fixture(scope="module")
def driven(display, scene_path, tmp_path_factory):
    out = tmp_path_factory.mktemp("viewer_out")
    p = subprocess.run([PYTHON, __file__, "--drive", str(scene_path), str(out)], env=run_env(DISPLAY=display),
                       capture_output=True, text=True, timeout=360)   # with a cold numba cache it compiles
    assert p.returncode == 0, p.stderr[-3000:]
    record = json.loads((out / "record.json").read_text())
    return out, record


def _shot(out, name):
    return np.load(out / f"{name}.npy").astype(float) / 255.0


def _reference(ctx, scene, method):
    """float64 clamped RGB, coverage and interior (no triangle edge in 3x3) masks."""
    from pyrender_app.shading.options import Options
    from pyrender_app.shading.reference import edge_mask, reference_image
    from pyrender_app.gl.renderer import Renderer

    r = Renderer(ctx)
    tri, bary = r.gbuffer(scene)
    ref = reference_image(r, scene, Options(method), (tri, bary))
    r.release()
    covered = tri >= 0
    return np.clip(ref[..., :3], 0, 1), covered, covered & ~edge_mask(tri)


@pytest.fixture(scope="module")
def scene(scene_path):
    from pyrender_app.scene.scene import load_scene
    return load_scene(scene_path)


def _background():
    from pyrender_app.viewer.window import BACKGROUND
    return np.round(np.array(BACKGROUND) * 255) / 255


def test_window_shows_each_methods_picture(driven, ctx, scene):
    out, record = driven
    refs = {}
    for method in ("phong", "unnormalized", "gouraud"):
        img = _shot(out, method)
        assert img.shape == (H, W, 3) and record[method]["method"] == method
        ref, covered, inner = refs[method] = _reference(ctx, scene, method)
        assert covered.mean() > 0.2                                   # not blank
        assert np.abs(img[~covered] - _background()).max() < 1e-6     # background as set
        assert np.abs(img[covered] - _background()).max(axis=-1).mean() > 0.1  # covered pixels differ from it
        assert np.abs(img - srgb_curve(ref))[inner].max() <= TOL8, method
    # switching the method changed the pixels, as much as the methods differ
    diff = np.abs(_shot(out, "unnormalized") - _shot(out, "phong"))[refs["phong"][2]].max()
    assert diff > 0.05
    shown = {m: srgb_curve(refs[m][0]) for m in ("unnormalized", "phong")}   # the pictures, as encoded
    assert diff == pytest.approx(np.abs(shown["unnormalized"] - shown["phong"])[refs["phong"][2]].max(),
                                 abs=2 * TOL8)


def test_status_line_reports_the_error_against_phong(driven, ctx, scene):
    _, record = driven
    assert record["phong"]["max_error"] == 0.0
    ru, covered, _ = _reference(ctx, scene, "unnormalized")
    rp, _, _ = _reference(ctx, scene, "phong")
    err = record["unnormalized"]["max_error"]
    # GPU float32 against GPU float32 phong; the float64 difference within float32 rounding
    assert err == pytest.approx(np.abs(ru - rp)[covered].max(), abs=1e-3) and err > 0.05
    status = record["unnormalized"]["status"]
    assert "7:unnormalized" in status and f"max err vs phong {err:.4f}" in status and "ms/frame" in status


def test_the_scanline_engine_runs_live_with_its_median_time_and_float64_error(driven, ctx, scene):
    import pyrender_app as pa
    from pyrender_app import scanline
    from pyrender_app.shading.options import Options

    out, record = driven
    moving, still = record["scanline_moving"], record["scanline"]
    assert moving["engine"] == still["engine"] == "scanline" and still["method"] == "unnormalized"
    # the median of the method's last draws, reset when the engine changed
    assert len(moving["draw_times"]) == 1 and len(still["draw_times"]) == 6
    assert still["median_ms"] == pytest.approx(float(np.median(still["draw_times"])))
    assert f"median {still['median_ms']:.2f} ms of 6" in still["status"]
    # the float64 error waits for the view to stand still ...
    assert moving["error64"] is None and "vs float64 phong ..." in moving["status"]
    # ... then is the scan-line image's against float64 phong, as compare measures it: on the
    # engine's own pixels (screen-space linear), the number compare reports
    img = scanline.render(scene, Options("unnormalized", engine="scanline"))
    expect = pa.compare(scene, methods=["unnormalized"], engine="scanline")["methods"]["unnormalized"]["max_abs_error"]
    assert still["error64"] == pytest.approx(expect, abs=1e-6) and expect > 0.05
    assert f"vs float64 phong (screen-space linear) {still['error64']:.3g}" in still["status"]
    assert "7:unnormalized | scanline float32" in still["status"]
    # and the window shows the scan-line picture (screen-space interpolation), not the GL one
    shown = _shot(out, "scanline")
    covered = img[..., 3] > 0.5
    assert np.abs(shown - srgb_curve(np.clip(img[..., :3], 0, 1)))[covered].max() <= TOL8


def test_diff_view_is_a_heat_map_of_the_difference(driven, ctx, scene):
    import matplotlib

    out, record = driven
    inferno = matplotlib.colormaps["inferno"]
    zero = np.round(np.array(inferno(0.0)[:3]) * 255) / 255
    _, covered, inner = _reference(ctx, scene, "phong")
    same = _shot(out, "diff_phong")
    assert record["diff_phong"]["diff"]
    assert np.abs(same[covered] - zero).max() < 1e-6                # phong vs phong: all the zero colour
    assert np.abs(same[~covered] - _background()).max() < 1e-6
    img = _shot(out, "diff_unnormalized")
    ru, _, _ = _reference(ctx, scene, "unnormalized")
    rp, _, _ = _reference(ctx, scene, "phong")
    expect = inferno(np.clip(np.abs(ru - rp).max(axis=-1) * 10.0, 0, 1))[..., :3]  # gain x10 (the default)
    # nearest of 256 entries (matplotlib) vs interpolated (shader): < 0.02 apart, plus rounding
    assert np.abs(img - expect)[inner].max() <= 0.02 + TOL8
    assert (np.abs(img[inner] - zero).max(axis=-1) > 0.1).mean() > 0.3


def _assert_split(img, ctx, scene, method):
    """Left half the method, right half phong (each as float64 says); returns the divider column + 1."""
    rm, _, inner = _reference(ctx, scene, method)
    rp, _, _ = _reference(ctx, scene, "phong")
    half = W // 2
    left, right = inner.copy(), inner.copy()
    left[:, half - 1:] = False
    right[:, :half] = False
    assert np.abs(img - srgb_curve(rm))[left].max() <= TOL8
    assert np.abs(img - srgb_curve(rp))[right].max() <= TOL8
    return half


def test_split_view_shows_phong_on_the_right(driven, ctx, scene):
    out, record = driven
    img = _shot(out, "split_unnormalized")
    assert record["split_unnormalized"]["split"] and not record["split_unnormalized"]["diff"]
    half = _assert_split(img, ctx, scene, "unnormalized")
    assert np.all(img[:, half - 1] == 1.0)


def test_mouse_orbit_zoom_and_the_screenshot_key(driven, ctx, scene):
    from pyrender_app.viewer import logic as logic

    out, record = driven
    cam = record["orbit"]["camera"]
    # the drag (30, 20) px and one scroll step, through the window's own handlers
    expect = logic.zoom(logic.orbit(scene.camera, 30, 20, scene.camera.up), 1)
    assert np.allclose(cam["position"], expect.position) and np.allclose(cam["target"], expect.target)
    moved = scene.with_camera(position=tuple(cam["position"]), target=tuple(cam["target"]), up=tuple(cam["up"]))
    img = _shot(out, "orbit")
    ref, _, inner = _reference(ctx, moved, "phong")
    assert np.abs(img - srgb_curve(ref))[inner].max() <= TOL8
    assert np.abs(img - _shot(out, "phong")).max() > 0.1
    # `p` saved what the window showed in that frame
    (saved,) = record["orbit"]["saved"]
    from PIL import Image
    png = np.asarray(Image.open(saved).convert("RGB"), float) / 255
    assert Path(saved).name == "view-scene-phong-001.png" and np.array_equal(png, img)


def test_resize_renders_at_the_new_size(driven, ctx, scene):
    out, record = driven
    img = _shot(out, "resized")
    assert img.shape == (90, 120, 3)
    cam = record["resized"]["camera"]
    moved = scene.with_camera(position=tuple(cam["position"]), target=tuple(cam["target"]),
                              up=tuple(cam["up"])).with_size(120, 90)
    ref, _, inner = _reference(ctx, moved, "phong")
    assert np.abs(img - srgb_curve(ref))[inner].max() <= TOL8
    assert record["closing"]  # q closes the window


def _run(args, **env):
    return subprocess.run(APP + args, env=run_env(**env), capture_output=True, text=True, timeout=120)


def test_cli_frames_screenshot_saves_the_window(display, ctx, scene, scene_path, tmp_path):
    from PIL import Image

    shot = tmp_path / "shot.png"
    p = _run(["view", str(scene_path), "--method", "unnormalized", "--frames", "3", "--screenshot", str(shot)],
             DISPLAY=display)
    assert p.returncode == 0, p.stderr
    img = np.asarray(Image.open(shot), float) / 255
    assert img.shape == (H, W, 3)
    ref, covered, inner = _reference(ctx, scene, "unnormalized")
    assert np.abs(img - srgb_curve(ref))[inner].max() <= TOL8
    assert np.abs(img[~covered] - _background()).max() < 1e-6


def _no_display_env():
    env = run_env()
    for k in ("DISPLAY", "WAYLAND_DISPLAY"):
        env.pop(k, None)
    return env


def test_cli_no_display_interactive_exits_3_with_one_line(scene_path):
    p = subprocess.run(APP + ["view", str(scene_path)], env=_no_display_env(),
                       capture_output=True, text=True, timeout=60)
    assert p.returncode == 3
    lines = p.stderr.strip().splitlines()
    assert len(lines) == 1 and "cannot open a window" in lines[0] and "xvfb-run" in lines[0]
    assert "no display (DISPLAY is not set)" in lines[0] and '"None"' not in lines[0]


def test_cli_no_display_scripted_capture_draws_headless(ctx, scene, scene_path, tmp_path):
    # --frames needs no screen: the headless window's framebuffer is what it shows
    from PIL import Image

    shot = tmp_path / "shot.png"
    p = subprocess.run(APP + ["view", str(scene_path), "--method", "unnormalized", "--frames", "2",
                              "--screenshot", str(shot)],
                       env=_no_display_env(), capture_output=True, text=True, timeout=60)
    assert p.returncode == 0, p.stderr
    lines = p.stderr.strip().splitlines()
    assert len(lines) == 1 and "headless window" in lines[0]
    img = np.asarray(Image.open(shot), float) / 255
    ref, covered, inner = _reference(ctx, scene, "unnormalized")
    assert np.abs(img - srgb_curve(ref))[inner].max() <= TOL8
    assert np.abs(img[~covered] - _background()).max() < 1e-6


@pytest.mark.parametrize("args, where", [
    (["--screenshot", "{tmp}/a.png"], "--screenshot"),                   # no --frames
    (["--frames", "2", "--screenshot", "{tmp}/missing/a.png"], "missing"),  # folder does not exist
    (["--frames", "2", "--screenshot", "{tmp}/a.jpg"], "a.jpg"),         # not a PNG
    (["--frames", "0"], "--frames"),
    (["--frames", "1", "--keys", "7x"], "--keys"),                     # not a mode key
])
def test_cli_bad_input_exits_2_before_any_window(scene_path, tmp_path, args, where):
    # no display: reaching the window would fall back or exit 3, so 2 means it stopped before
    args = [a.format(tmp=tmp_path) for a in args]
    p = subprocess.run(APP + ["view", str(scene_path)] + args, env=_no_display_env(),
                       capture_output=True, text=True, timeout=60)
    assert p.returncode == 2, p.stderr
    lines = p.stderr.strip().splitlines()
    assert len(lines) == 1 and where in lines[0] and "Traceback" not in p.stderr
    assert list(tmp_path.iterdir()) == []


def test_cli_keys_set_the_mode_of_a_scripted_capture(ctx, scene, scene_path, tmp_path):
    # `--keys 7s`: method 7 (unnormalized) split against phong, as pressing 7 then s would
    from PIL import Image

    shot = tmp_path / "split.png"
    p = subprocess.run(APP + ["view", str(scene_path), "--frames", "1", "--keys", "7s", "--screenshot", str(shot)],
                       env=_no_display_env(), capture_output=True, text=True, timeout=60)
    assert p.returncode == 0, p.stderr
    assert "7:unnormalized" in p.stdout and "split" in p.stdout
    img = np.asarray(Image.open(shot), float) / 255
    _assert_split(img, ctx, scene, "unnormalized")
