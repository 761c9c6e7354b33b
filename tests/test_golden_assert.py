"""pa.testing.assert_images_close and the golden file format, without pytest's plugin machinery."""

from __future__ import annotations

import numpy as np
import png
import pytest

import pyrender_app as pa
from pyrender_app.testing.png16 import STEP, png16_bytes, quantize, read_golden, write_golden


def disc(w=24, h=18, level=0.5, cx=12.0, ramp=True):
    """A disc of colour `level` (a ramp across the picture, or flat), uncovered around it."""
    y, x = np.mgrid[0:h, 0:w] + 0.5
    img = np.zeros((h, w, 4), np.float32)
    inside = (x - cx) ** 2 + (y - h / 2) ** 2 < 36
    shade = level * (1 + x[inside] / w) / 2 if ramp else np.full(inside.sum(), level)
    img[inside, :3] = shade[:, None] * np.array([1.0, 0.8, 0.6])
    img[inside, 3] = 1.0
    return img


def test_pa_testing_is_the_same_comparison():
    img = disc()
    pa.testing.assert_images_close(img, img.copy(), max_abs=0)
    with pytest.raises(AssertionError):
        pa.testing.assert_images_close(img, disc(level=0.6))


def test_the_first_line_counts_the_pixels_and_names_the_largest_difference(tmp_path):
    a, e = disc(), disc()
    a[9, 12, 1] += 0.25   # one pixel, one channel, inside the disc
    with pytest.raises(AssertionError) as info:
        pa.testing.assert_images_close(a, e, report_dir=tmp_path / "rep", shift=0)
    first = str(info.value).splitlines()[0]
    assert first == (f"1 of {int(e[..., 3].sum())} covered pixels differ by more than 0.002; the largest difference is {np.float32(0.25):.3g} at x=12, y=9; expected, actual "
                     f"and difference pictures in {tmp_path / 'rep'}")
    assert sorted(p.name for p in (tmp_path / "rep").iterdir()) == ["actual.png", "difference.png", "expected.png"]
    with pytest.raises(AssertionError, match="no pictures written"):
        pa.testing.assert_images_close(a, e)


def test_a_coverage_mismatch_counts_whatever_its_colour():
    e = disc(level=0.0)   # black where covered
    a = e.copy()
    a[0, 0, 3] = 1.0
    with pytest.raises(AssertionError, match="1 covered in one image only; the largest difference is 1 at x=0, y=0"):
        pa.testing.assert_images_close(a, e)


def test_an_edge_one_pixel_over_passes_a_missing_feature_does_not():
    e = disc(cx=12.0, ramp=False)
    moved = disc(cx=12.6, ramp=False)   # the silhouette crosses other pixel centres
    assert (moved[..., 3] != e[..., 3]).any()
    pa.testing.assert_images_close(moved, e)   # shift=1, the default
    with pytest.raises(AssertionError, match="covered in one image only"):
        pa.testing.assert_images_close(moved, e, shift=0)
    dot = e.copy()
    dot[9, 12, :3] = 1.0   # a one-pixel highlight missing from e: no neighbour of e has it
    for a, b in ((dot, e), (e, dot)):
        with pytest.raises(AssertionError, match="1 of .* the largest difference is .* at x=12, y=9"):
            pa.testing.assert_images_close(a, b)


def test_each_tolerance_bounds_its_own_measure():
    e = disc()
    a = e.copy()
    a[..., :3] += np.float32(1e-3) * e[..., 3:]   # a broad shift under max_abs
    pa.testing.assert_images_close(a, e)
    with pytest.raises(AssertionError, match=r"rmse: 0\.001 > 0\.0001  FAILED"):
        pa.testing.assert_images_close(a, e, rmse=1e-4)
    pa.testing.assert_images_close(a, e, rmse=2e-3, flip=0.05)
    with pytest.raises(AssertionError, match=r"flip: .* > 0\.001  FAILED"):
        pa.testing.assert_images_close(disc(level=0.6), e, flip=1e-3)


@pytest.mark.parametrize("kwargs, message", [
    ({"max_abs": -1.0}, "max_abs: expected a number >= 0 or None, got -1.0"),
    ({"rmse": True}, "rmse: expected a number >= 0 or None, got True"),
    ({"flip": "0.1"}, "flip: expected a number >= 0 or None, got '0.1'"),
    ({"shift": 4}, "shift: expected a whole number of pixels in [0, 3], got 4"),
    ({"report_dir": 3}, "report_dir: expected a folder name or None, got 3"),
])
def test_bad_arguments_are_one_line(kwargs, message):
    with pytest.raises(pa.InputError) as info:
        pa.testing.assert_images_close(disc(), disc(), **kwargs)
    assert str(info.value) == "assert_images_close: " + message


def test_bad_images_are_one_line():
    with pytest.raises(pa.InputError, match=r"^assert_images_close: expected is 12x9 pixels, the image checked "
                                            r"24x18: "):
        pa.testing.assert_images_close(disc(), disc()[::2, ::2])
    with pytest.raises(pa.InputError, match=r"^assert_images_close: actual: expected a float \(height, width, 4\) "
                                            r"RGBA image as render returns it, got an array of shape \(18, 24, 4\) "
                                            r"and dtype uint8$"):
        pa.testing.assert_images_close(disc().astype(np.uint8), disc())


def test_a_golden_file_is_16_bit_linear_rgba_and_reads_back_to_the_step(tmp_path):
    img = disc()
    img[0, 0] = (2.0, -1.0, np.nan, 0.0)   # clamped as the metrics clamp; uncovered
    path = tmp_path / "g.png"
    write_golden(path, img)
    w, h, _, info = png.Reader(filename=str(path)).read()
    assert (w, h, info["bitdepth"], info["planes"], info["gamma"]) == (24, 18, 16, 4, 1.0)
    back = read_golden(path)
    from pyrender_app.analysis.metrics import clamped_rgb, coverage
    assert np.abs(back[..., :3] - clamped_rgb(img)).max() <= STEP / 2 + 1e-12
    assert (back[..., 3] == coverage(img)).all()
    assert (quantize(back) == quantize(img)).all()   # a golden read and written again is the same file
    assert png16_bytes(back) == path.read_bytes()


def test_an_8_bit_picture_saved_over_a_golden_is_refused(tmp_path):
    path = tmp_path / "g.png"
    pa.save_png(disc(), path)
    with pytest.raises(pa.InputError, match=r"g\.png: expected a 16-bit linear RGBA PNG as --update-golden writes "
                                            r"it, got 8-bit RGBA"):
        read_golden(path)
    path.write_bytes(b"not a png")
    with pytest.raises(pa.InputError, match=r"g\.png: not a PNG file"):
        read_golden(path)
