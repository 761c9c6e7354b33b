"""A render's float image as 8 bits: the table (output/images.py, _Codes32) gives the codes of
the formula it replaced for every float32 near each of the 255 code steps and a dense sweep of
the rest, special values included; the PNG writer's files read back, by Pillow and by pypng,
as exactly the pixels they were given. (Run once over all 2^32 float32 bit patterns, as colour
and as alpha, sRGB and linear, on 2026-12-22: no code differed; 23 minutes, too long for the suite.)"""

from __future__ import annotations

import io

import numpy as np
import png
import pytest
from PIL import Image

from pyrender_app.output import images as I
from pyrender_app.output.images import png_bytes, to_rgba8


def old_to_rgba8(img, out=None, srgb=True, background=None):
    """The oracle: to_rgba8 as it was before the table, the sRGB curve evaluated per channel."""
    rgb = np.nan_to_num(img[..., :3], nan=0.0, posinf=1.0, neginf=0.0)
    np.clip(rgb, 0.0, 1.0, out=rgb)
    covered = img[..., 3] > 0.5
    if background is not None:
        rgb[~covered] = background
    if srgb:
        low = rgb <= 0.0031308
        high = 1.055 * np.power(rgb, 1.0 / 2.4) - 0.055
        np.multiply(rgb, 12.92, out=rgb, where=low)
        np.copyto(rgb, high, where=~low)
    rgb *= 255.0
    np.rint(rgb, out=rgb)
    if out is None:
        out = np.empty(img.shape[:2] + (4,), np.uint8)
    out[..., :3] = rgb
    out[..., 3] = 255 if background is not None else np.where(covered, 255, 0)
    return out


def f32(bits) -> np.ndarray:
    return np.asarray(bits, np.int64).astype(np.uint32).view(np.float32)


def picture(values: np.ndarray, alpha=None) -> np.ndarray:
    """(n, 1, 4) float32: each value in R, G and B; alpha the values themselves unless given."""
    img = np.empty((len(values), 1, 4), np.float32)
    img[:, 0, :3] = values[:, None]
    img[:, 0, 3] = values if alpha is None else alpha
    return img


def assert_same(img, **kw):
    new, old = to_rgba8(img, **kw), old_to_rgba8(img, **kw)
    bad = np.flatnonzero((new != old).any(axis=-1))
    assert bad.size == 0, (f"{bad.size} pixels differ, first {img.reshape(-1, 4)[bad[0]]!r}: "
                           f"{new.reshape(-1, 4)[bad[0]]} against {old.reshape(-1, 4)[bad[0]]}")


def expected_steps(srgb: bool) -> np.ndarray:
    """Where the rounded code steps from k-1 to k (k = 1..255), in float64 from the curve's
    inverse: the float32 formula's steps lie within a few ulps of these."""
    y = (np.arange(1, 256) - 0.5) / 255.0
    if not srgb:
        return y
    return np.where(y <= 0.04045, y / 12.92, ((y + 0.055) / 1.055) ** 2.4)


WINDOW = 1 << 12   # ulps either side of each step: every float32 there is checked


@pytest.mark.parametrize("srgb", [True, False], ids=["srgb", "linear"])
def test_every_float32_near_each_code_step_encodes_as_the_formula(srgb):
    centre = expected_steps(srgb).astype(np.float32).view(np.uint32).astype(np.int64)
    bits = (centre[:, None] + np.arange(-WINDOW, WINDOW + 1)).ravel()
    values = f32(bits)
    assert_same(picture(values), srgb=srgb)
    # each window holds its step: the formula's code is below k at its start and k or more at its end
    k = np.arange(1, 256)
    ends = old_to_rgba8(picture(f32(np.stack([centre - WINDOW, centre + WINDOW], 1).ravel())), srgb=srgb)
    codes = ends[:, 0, 0].reshape(255, 2).astype(int)
    assert (codes[:, 0] < k).all() and (codes[:, 1] >= k).all()


@pytest.mark.parametrize("srgb", [True, False], ids=["srgb", "linear"])
def test_a_dense_sweep_of_0_to_1_and_every_kind_of_float32_encode_as_the_formula(srgb):
    one = int(np.float32(1.0).view(np.uint32))
    for start in range(0, 97 * 8, 97):   # every 97th float32 of [0, 1]: 11M values, in 8 passes
        assert_same(picture(f32(np.arange(start, one + 1, 97 * 8))), srgb=srgb)
    rng = np.random.default_rng(28)
    anything = f32(rng.integers(0, 1 << 32, 1 << 20))   # negatives, NaNs of every payload, > 1, subnormals
    special = np.array([0.0, -0.0, 1.0, np.nextafter(np.float32(1), np.float32(2)), np.inf, -np.inf, np.nan,
                        -np.nan, 1e-45, -1e-45, 3.4e38, -3.4e38, 0.5, 0.0031308, 0.04045], np.float32)
    nans = f32([0x7F800001, 0x7F80FFFF, 0x7FC00000, 0x7FFFFFFF, 0xFF800001, 0xFFC00000, 0xFFFFFFFF])
    for values in (anything, special, nans):
        assert_same(picture(values), srgb=srgb)
        assert_same(picture(values, alpha=1.0), srgb=srgb, background=(0.18, 0.0031308, 1.0))


def test_whole_images_in_every_layout_and_dtype_encode_as_before():
    rng = np.random.default_rng(7)
    img = (rng.random((61, 83, 4)) * 1.4 - 0.2).astype(np.float32)
    img[..., 3] = rng.choice([0.0, 0.5, 0.50000006, 1.0, np.nan], size=img.shape[:2])
    img[5, :, :3] = np.nan
    for kw in ({}, {"srgb": False}, {"background": (0.18, 0.18, 0.2)}, {"srgb": False, "background": (1, 0, 0.5)}):
        assert_same(img, **kw)
        assert_same(img[:, ::2], **kw)                       # not contiguous
        assert_same(np.ascontiguousarray(img.transpose(1, 0, 2)), **kw)
        assert_same(img.astype(np.float64), **kw)            # the formula itself, as the golden files use
        assert_same(img.astype(np.float16), **kw)
        # render --output's strips: into rows of a picture
        new, old = np.zeros((61, 83, 4), np.uint8), np.zeros((61, 83, 4), np.uint8)
        to_rgba8(img[10:40], out=new[10:40], **kw)
        old_to_rgba8(img[10:40], out=old[10:40], **kw)
        np.testing.assert_array_equal(new, old)


def test_one_table_a_process_is_the_formula_at_its_steps():
    """The table's step values themselves: the formula gives k there and k - 1 one ulp below."""
    for srgb in (True, False):
        steps = I._Codes32(srgb).steps
        assert steps.dtype == np.float32 and (np.diff(steps) > 0).all()
        below = np.nextafter(steps, np.float32(-1))
        at, before = (old_to_rgba8(picture(v, alpha=1.0), srgb=srgb)[:, 0, 0].astype(int) for v in (steps, below))
        np.testing.assert_array_equal(at, np.arange(1, 256))
        np.testing.assert_array_equal(before, np.arange(0, 255))


def decode_pypng(data: bytes) -> np.ndarray:
    w, h, rows, info = png.Reader(bytes=data).read()
    planes = info["planes"]
    return np.vstack([np.asarray(r, np.uint8) for r in rows]).reshape(h, w, planes)


@pytest.mark.parametrize("shape", [(1, 1, 4), (7, 300, 4), (480, 640, 4), (33, 17, 3), (2, 2, 3)])
def test_png_files_read_back_as_exactly_their_pixels(shape):
    rng = np.random.default_rng(shape[0] * shape[1])
    pic = rng.integers(0, 256, shape, dtype=np.uint8)
    pic[: shape[0] // 2, : shape[1] // 3] = 0      # runs, as a render's background is
    data = png_bytes(pic)
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    with Image.open(io.BytesIO(data)) as im:
        assert im.mode == ("RGBA" if shape[-1] == 4 else "RGB") and im.size == (shape[1], shape[0])
        np.testing.assert_array_equal(np.asarray(im), pic)
    np.testing.assert_array_equal(decode_pypng(data), pic)   # pypng checks every chunk's CRC
    # not contiguous in memory: the same file
    wide = np.zeros(shape[:1] + (2 * shape[1],) + shape[2:], np.uint8)
    wide[:, ::2] = pic
    assert png_bytes(wide[:, ::2]) == data


def test_png_data_split_over_several_chunks_reads_back(monkeypatch):
    pic = np.random.default_rng(3).integers(0, 256, (40, 50, 4), dtype=np.uint8)
    monkeypatch.setattr(I, "PNG_CHUNK_BYTES", 1000)
    data = png_bytes(pic)
    assert data.count(b"IDAT") > 5
    np.testing.assert_array_equal(np.asarray(Image.open(io.BytesIO(data))), pic)
    np.testing.assert_array_equal(decode_pypng(data), pic)


def test_png_bytes_refuses_what_is_not_8_bit_rgb_or_rgba():
    for bad in (np.zeros((2, 2, 4), np.float32), np.zeros((2, 2, 2), np.uint8), np.zeros((2, 2), np.uint8)):
        with pytest.raises(ValueError):
            png_bytes(bad)
