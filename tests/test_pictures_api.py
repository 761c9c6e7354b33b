"""pa.save_png / pa.to_pil / pa.show and render --linear / --background / --depth / --version:
what a user saves and shows, read back with Pillow and compared with the sRGB curve's
own definition (IEC 61966-2-1), not with this package's encoder."""

from __future__ import annotations

import subprocess
import sys
from importlib import metadata

import numpy as np
import pytest
from PIL import Image

import pyrender_app as pa
from helpers import APP, MINIMAL_SCENE, srgb_curve, write_scene
from pyrender_app import cli


def srgb8(linear):
    """8-bit sRGB of linear values in [0, 1]: the standard's piecewise curve, in float64."""
    return np.rint(255.0 * srgb_curve(linear)).astype(np.uint8)


def assert_8bit(actual, expected):
    """The encoder rounds in float32, the expectation in float64: equal but where a value
    sits within float32 rounding of a half step (then one apart)."""
    d = np.abs(actual.astype(int) - expected.astype(int))
    assert d.max() <= 1 and (d == 0).mean() > 0.99, (d.max(), (d == 0).mean())


def image():
    """A float (4, 5, 4) render-like image: a ramp of linear values, the last column uncovered,
    one value above 1 (clamped) and one NaN (as 0)."""
    rgba = np.zeros((4, 5, 4), np.float32)
    ramp = np.linspace(0.0, 1.0, 16, dtype=np.float32).reshape(4, 4)
    rgba[:, :4, 0], rgba[:, :4, 1], rgba[:, :4, 2] = ramp, ramp[::-1], 0.5
    rgba[:, :4, 3] = 1.0
    rgba[0, 0, 2], rgba[1, 1, 2] = 7.0, np.nan
    return rgba


def expected_rgb(rgba):
    rgb = np.nan_to_num(rgba[..., :3].astype(np.float64), nan=0.0)
    return np.clip(rgb, 0.0, 1.0)


def test_save_png_is_srgb_and_transparent_by_default_and_linear_on_request(tmp_path):
    rgba = image()
    pa.save_png(rgba, tmp_path / "a.png")
    back = np.asarray(Image.open(tmp_path / "a.png"))
    assert back.dtype == np.uint8 and back.shape == (4, 5, 4)
    covered = rgba[..., 3] > 0.5
    np.testing.assert_array_equal(back[..., 3], np.where(covered, 255, 0))
    assert_8bit(back[covered, :3], srgb8(expected_rgb(rgba))[covered])
    # the same bytes as the command line's PNG layout and to_pil's picture
    np.testing.assert_array_equal(np.asarray(pa.to_pil(rgba)), back)
    pa.save_png(rgba, tmp_path / "lin.png", srgb=False)
    linear = np.asarray(Image.open(tmp_path / "lin.png"))
    assert_8bit(linear[covered, :3], np.rint(255 * expected_rgb(rgba))[covered])
    np.testing.assert_array_equal(np.asarray(pa.to_pil(rgba, srgb=False)), linear)


def test_save_png_srgb_and_background(tmp_path):
    rgba = image()
    bg = (0.25, 0.5, 0.0)
    pa.save_png(rgba, tmp_path / "b.png", srgb=True, background=bg)
    back = np.asarray(Image.open(tmp_path / "b.png"))
    covered = rgba[..., 3] > 0.5
    assert np.all(back[..., 3] == 255)                       # opaque
    assert_8bit(back[covered, :3], srgb8(expected_rgb(rgba))[covered])
    assert_8bit(back[~covered, :3], np.broadcast_to(srgb8(bg), (int((~covered).sum()), 3)))
    assert srgb8(0.5)[()] == 188                               # mid grey is brighter in sRGB
    # a picture read back as 8 bits round-trips unchanged
    pa.save_png(back, tmp_path / "c.png")
    np.testing.assert_array_equal(np.asarray(Image.open(tmp_path / "c.png")), back)


@pytest.mark.parametrize("call, message", [
    (lambda p: pa.save_png(np.zeros((4, 4)), p), "save_png: rgba:"),
    (lambda p: pa.save_png(image(), p, background=(1.0, 2.0, 0.0)), "save_png: background:"),
    (lambda p: pa.save_png(image(), p, background="red"), "save_png: background:"),
    (lambda p: pa.save_png(image(), p, srgb="yes"), "save_png: srgb:"),
    (lambda p: pa.save_png(image(), 3), "save_png: path:"),
    (lambda p: pa.to_pil("not an image"), "to_pil: rgba:"),
    (lambda p: pa.show(image(), background=(0, 0)), "show: background:"),
])
def test_bad_picture_arguments_name_the_function_and_keyword(tmp_path, call, message):
    with pytest.raises(pa.InputError) as e:
        call(tmp_path / "x.png")
    assert str(e.value).startswith(message)
    assert not list(tmp_path.iterdir())


def test_show_displays_inline_under_ipython():
    # the real IPython: an interactive shell's display hook receives the PNG
    from IPython.core.interactiveshell import InteractiveShell
    from IPython.display import Image as IPImage

    shell = InteractiveShell.instance()
    shown = []
    shell.display_pub.publish = lambda data, metadata=None, **kw: shown.append(data)
    try:
        assert pa.show(image(), srgb=True) == "inline"
    finally:
        InteractiveShell.clear_instance()
    assert len(shown) == 1 and "image/png" in shown[0]
    png = shown[0]["image/png"]
    data = png if isinstance(png, bytes) else __import__("base64").b64decode(png)
    assert data == IPImage(data=data).data
    from io import BytesIO
    back = np.asarray(Image.open(BytesIO(data)))
    np.testing.assert_array_equal(back, np.asarray(pa.to_pil(image(), srgb=True)))


def test_show_outside_ipython_without_a_desktop_says_it_cannot(monkeypatch):
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    monkeypatch.setattr(sys, "platform", "linux")
    monkeypatch.delitem(sys.modules, "IPython", raising=False)
    with pytest.raises(pa.InputError, match="show: no IPython display and no system image viewer"):
        pa.show(image())


def test_render_srgb_background_and_depth_files(tmp_path):
    scene = write_scene(tmp_path, MINIMAL_SCENE)
    raw, png, depth = tmp_path / "o.npy", tmp_path / "o.png", tmp_path / "d.npy"
    assert cli.main(["render", str(scene), "--raw", str(raw), "--output", str(png), "--depth", str(depth),
                     "--background", "0.1,0.2,0.3"]) == 0
    img, pic, z = np.load(raw), np.asarray(Image.open(png)), np.load(depth)
    covered = img[..., 3] > 0.5
    assert_8bit(pic[covered, :3], srgb8(expected_rgb(img))[covered])
    assert np.all(pic[~covered, :3] == srgb8((0.1, 0.2, 0.3))) and np.all(pic[..., 3] == 255)
    assert z.dtype == np.float32 and z.shape == img.shape[:2]
    np.testing.assert_array_equal(np.isfinite(z), covered)
    # the unit sphere seen from 3 along the axis: its nearest point is 2 away (an icosphere
    # of 2 subdivisions lies up to ~1% inside; test_depth.py holds depth to 1e-4)
    assert 2.0 <= z[covered].min() <= 2.02 and z[covered].max() < 3.0
    with pa.OffscreenRenderer() as r:
        rgba, z2 = r.render(pa.load_scene(scene), depth=True)
    np.testing.assert_array_equal(rgba, img)
    np.testing.assert_array_equal(z2, z)


@pytest.mark.parametrize("argv", [["--depth", "d.txt"], ["--ids", "i.png"], ["--linear", "--raw", "o.npy"],
                                  ["--srgb", "--linear", "--output", "o.png"],
                                  ["--background", "0.1,0.2"], ["--background", "0,0,2"]])
def test_bad_picture_options_exit_2_and_write_nothing(tmp_path, capsys, argv):
    scene = write_scene(tmp_path, MINIMAL_SCENE)
    argv = [str(tmp_path / a) if a.endswith((".npy", ".txt", ".png")) else a for a in argv]
    assert cli.main(["render", str(scene), *argv]) == 2
    err = capsys.readouterr().err
    assert len(err.strip().splitlines()) == 1 and "Traceback" not in err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["scene.toml"]


def test_version_agrees_with_the_package_metadata():
    out = subprocess.run([*APP, "--version"], capture_output=True, text=True, check=True).stdout
    assert out.strip() == f"pyrender-app {metadata.version('pyrender_app')}"
    assert pa.__version__ == metadata.version("pyrender_app")
