"""Readback arrays -> files (docs/scene-format.md: outputs): PNG clamped and sRGB-encoded unless linear is asked
for (pictures are for people; raw arrays and every metric stay linear); raw float32."""

from __future__ import annotations

import struct
import zlib

import numpy as np

from ..atomic import atomic_path, write_bytes
from ..constants import ENCODE_CHUNK_VALUES, PNG_CHUNK_BYTES, PNG_DEFLATE_LEVEL

# Uncovered pixels. The PNG keeps them transparent (alpha = coverage); wherever a
# picture is shown opaque (grid.png, heat maps, the compare page, the viewer) they
# are this dark grey: not black, so a heat map's 0 (black) stays distinct from "no surface".
BACKGROUND = (0.18, 0.18, 0.20)
BACKGROUND8 = tuple(round(c * 255) for c in BACKGROUND)
BACKGROUND_CSS = "#{:02x}{:02x}{:02x}".format(*BACKGROUND8)


def srgb_encode(linear: np.ndarray) -> np.ndarray:
    """The sRGB transfer function (IEC 61966-2-1) of linear values in [0, 1], in place."""
    low = linear <= 0.0031308
    high = 1.055 * np.power(linear, 1.0 / 2.4) - 0.055
    np.multiply(linear, 12.92, out=linear, where=low)
    np.copyto(linear, high, where=~low)
    return linear


def codes8(values: np.ndarray, srgb: bool = True) -> np.ndarray:
    """The 8-bit code of each value, by definition: NaN -> 0, clamped to [0, 1], the sRGB
    curve (or none), times 255, rounded half to even, all in the values' own dtype.
    float32 images take the exact table below instead (_Codes32); other dtypes this."""
    x = np.nan_to_num(values, nan=0.0, posinf=1.0, neginf=0.0)
    np.clip(x, 0.0, 1.0, out=x)
    if srgb:
        srgb_encode(x)
    x *= 255.0
    return np.rint(x, out=x)


class _Codes32:
    """codes8 of float32 values without its pow, by table, equal for every float32.

    steps[k - 1] is the least float32 whose code is k or more (k = 1..255), found by bisection
    on codes8 itself over the bit patterns of [0, 1] (non-negative floats order as their bits;
    codes8 is non-decreasing: tests/test_pictures_codes.py holds every value near each step).
    A float32's top 16 bits (sign, exponent, 7 bits of mantissa) name its bucket; no bucket of
    [0, 1] holds two steps (checked here), so a value's code is its bucket's first code plus
    one where it is at or past the bucket's step: two lookups and a compare a channel."""

    def __init__(self, srgb: bool) -> None:
        one = int(np.float32(1.0).view(np.uint32))
        k = np.arange(1, 256)
        lo, hi = np.zeros(255, np.int64), np.full(255, one, np.int64)
        while (lo < hi).any():
            mid = (lo + hi) // 2
            up = codes8(mid.astype(np.uint32).view(np.float32), srgb) >= k
            hi, lo = np.where(up, mid, hi), np.where(up, lo, mid + 1)
        self.steps = steps = hi.astype(np.uint32).view(np.float32)
        if (np.diff(steps) < 0).any():
            raise AssertionError("codes8 decreases somewhere in [0, 1]: no table of steps gives it")
        starts = (np.arange(one >> 16) << 16).astype(np.uint32).view(np.float32)  # buckets below 1.0
        first = np.searchsorted(steps, starts, side="right")
        last = np.searchsorted(steps, (starts.view(np.uint32) | 0xFFFF).view(np.float32), side="right")
        if (last - first).max() > 1:
            raise AssertionError("a float32 bucket holds two code steps: the table cannot be exact")
        self.first = np.zeros(1 << 16, np.uint8)   # negative (sign bit set) and NaN buckets: 0
        self.first[:len(first)] = first
        self.first[one >> 16:0x7F80] = 255        # 1.0 (values above it are clamped first)
        self.step = np.full(1 << 16, np.inf, np.float32)   # NaN >= inf is False: NaN stays 0
        inside = last > first
        self.step[:len(first)][inside] = steps[first[inside]]

    def __call__(self, values: np.ndarray) -> np.ndarray:
        """codes8(values) as a new C-contiguous uint8 array of values' shape."""
        flat = np.ravel(values)   # a view of contiguous values
        codes = np.empty(flat.shape, np.uint8)
        n = max(1, min(ENCODE_CHUNK_VALUES, flat.size))
        x, bucket, step, past = (np.empty(n, t) for t in (np.float32, np.intp, np.float32, np.bool_))
        for i in range(0, flat.size, n):   # a chunk's temporaries stay in cache, reused
            m = min(n, flat.size - i)
            c, x_, b, s, p = codes[i:i + m], x[:m], bucket[:m], step[:m], past[:m]
            np.minimum(flat[i:i + m], np.float32(1.0), out=x_)   # +inf -> 1; NaN stays NaN
            np.right_shift(x_.view(np.uint32), 16, out=b, casting="unsafe")
            np.take(self.first, b, out=c, mode="clip")
            np.take(self.step, b, out=s, mode="clip")
            np.add(c, np.greater_equal(x_, s, out=p), out=c)
        return codes.reshape(values.shape)


_codes32: dict = {}


def _encode(values: np.ndarray, srgb: bool) -> np.ndarray:
    """codes8(values, srgb) as uint8."""
    if values.dtype != np.float32:
        return codes8(values, srgb).astype(np.uint8)
    if srgb not in _codes32:
        _codes32[srgb] = _Codes32(srgb)
    return _codes32[srgb](values)


def to_rgba8(img: np.ndarray, out: np.ndarray | None = None, srgb: bool = True,
             background=None) -> np.ndarray:
    """(H, W, 4) float: RGB clamped to [0, 1] -> 8 bits, alpha = coverage. The defaults are
    the PNG layout (RGB encoded with the sRGB curve, as viewers show it; transparent where
    uncovered); srgb=False stores the linear values, background=(r, g, b) (linear, as every
    colour) fills uncovered pixels and makes the picture opaque."""
    covered = img[..., 3] > 0.5
    if img.dtype == np.float32:   # all four channels in one contiguous pass; alpha set below
        codes = _encode(img, srgb)
        out = codes if out is None else _copy(codes, out)
    else:
        if out is None:
            out = np.empty(img.shape[:2] + (4,), np.uint8)
        out[..., :3] = _encode(img[..., :3], srgb)
    if background is not None:
        out[~covered, :3] = _encode(np.array(background, img.dtype), srgb)
        out[..., 3] = 255
    else:
        np.multiply(covered, np.uint8(255), out=out[..., 3])
    return out


def _copy(src: np.ndarray, out: np.ndarray) -> np.ndarray:
    out[...] = src
    return out


_PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"
_PNG_UP = 2   # the PNG row filter "Up": each byte less the byte above it


def _png_chunk(kind: bytes, data) -> bytes:
    return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(data, zlib.crc32(kind)))


def png_bytes(pic: np.ndarray) -> bytes:
    """An 8-bit RGBA or RGB PNG (uint8 (H, W, 4|3)): every row filtered Up, deflated at
    PNG_DEFLATE_LEVEL (docs/benchmarks.md: PNG encoding). Pillow's encoder has no choice of
    filter: its per-row trial of all five costs more than zlib's fast levels themselves."""
    if pic.dtype != np.uint8 or pic.ndim != 3 or pic.shape[-1] not in (3, 4):
        raise ValueError(f"png_bytes: expected uint8 (H, W, 3 or 4), got {pic.dtype} {pic.shape}")
    h, w, c = pic.shape
    rows = np.ascontiguousarray(pic).reshape(h, w * c)
    filtered = np.empty((h, 1 + w * c), np.uint8)
    filtered[:, 0] = _PNG_UP
    filtered[0, 1:] = rows[0]   # the row above the first is zeros
    np.subtract(rows[1:], rows[:-1], out=filtered[1:, 1:])
    idat = zlib.compress(filtered, PNG_DEFLATE_LEVEL)
    header = struct.pack(">IIBBBBB", w, h, 8, 6 if c == 4 else 2, 0, 0, 0)   # 8 bits, RGBA or RGB
    return b"".join([_PNG_SIGNATURE, _png_chunk(b"IHDR", header),
                     *(_png_chunk(b"IDAT", idat[i:i + PNG_CHUNK_BYTES])
                       for i in range(0, len(idat), PNG_CHUNK_BYTES)),
                     _png_chunk(b"IEND", b"")])


def write_png(path, img: np.ndarray) -> None:
    """Float (H, W, 4) readback (sRGB-encoded, to_rgba8) or uint8 (H, W, 3|4) picture, written atomically."""
    data = img if img.dtype == np.uint8 else to_rgba8(img)
    write_bytes(path, png_bytes(data))


def write_npy(path, array: np.ndarray) -> None:
    """One array as a .npy file, written atomically."""
    with atomic_path(path) as tmp:
        with open(tmp, "wb") as f:
            np.save(f, array)


def save_raw_strips(path, shape, strips) -> None:
    """Write (top, float32 strip) pieces, top first, as one .npy of `shape`, atomically:
    np.save's file for float32 (H, W, 4), row 0 = top, without holding the whole array."""
    header = {"descr": np.lib.format.dtype_to_descr(np.dtype("<f4")), "fortran_order": False,
              "shape": tuple(shape)}
    with atomic_path(path) as tmp:
        with open(tmp, "wb") as f:
            np.lib.format.write_array_header_1_0(f, header)
            expect = 0
            for top, strip in strips:
                assert top == expect, "strips must come in order"
                f.write(np.ascontiguousarray(strip, dtype="<f4").tobytes())
                expect += len(strip)
            assert expect == shape[0]
