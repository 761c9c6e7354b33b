"""Readback arrays -> files (docs/scene-format.md: outputs): PNG clamped and sRGB-encoded unless linear is asked
for (pictures are for people; raw arrays and every metric stay linear); raw float32."""

from __future__ import annotations

import io

import numpy as np
from PIL import Image

from ..atomic import atomic_path, write_bytes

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


def to_rgba8(img: np.ndarray, out: np.ndarray | None = None, srgb: bool = True,
             background=None) -> np.ndarray:
    """(H, W, 4) float: RGB clamped to [0, 1] -> 8 bits, alpha = coverage. The defaults are
    the PNG layout (RGB encoded with the sRGB curve, as viewers show it; transparent where
    uncovered); srgb=False stores the linear values, background=(r, g, b) (linear, as every
    colour) fills uncovered pixels and makes the picture opaque."""
    rgb = np.nan_to_num(img[..., :3], nan=0.0, posinf=1.0, neginf=0.0)  # the one temporary
    np.clip(rgb, 0.0, 1.0, out=rgb)
    covered = img[..., 3] > 0.5
    if background is not None:
        rgb[~covered] = background
    if srgb:
        srgb_encode(rgb)
    rgb *= 255.0
    np.rint(rgb, out=rgb)
    if out is None:
        out = np.empty(img.shape[:2] + (4,), np.uint8)
    out[..., :3] = rgb
    out[..., 3] = 255 if background is not None else np.where(covered, 255, 0)
    return out


def png_bytes(rgba8: np.ndarray) -> bytes:
    buf = io.BytesIO()
    mode = "RGBA" if rgba8.shape[-1] == 4 else "RGB"
    Image.fromarray(rgba8, mode).save(buf, format="PNG")
    return buf.getvalue()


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
