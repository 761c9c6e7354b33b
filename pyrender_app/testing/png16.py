"""Golden pictures as files: 16-bit linear RGBA PNG (docs/testing.md: golden files).

Linear RGB clamped to [0, 1] in 16 bits (a step of 1/65535, 130 times finer than
the default max_abs: 8 bits would round by up to 2e-3, the default itself), alpha
= coverage (0 or 65535), and a gAMA chunk of 1.0 so that a viewer that reads it
shows the linear values as they are meant. These are data for comparison, not
pictures for people: whatever `save_png` encodes by default does not apply here.
"""

from __future__ import annotations

import io

import numpy as np

from ..atomic import write_bytes
from ..errors import InputError

STEP = 1.0 / 65535.0   # one 16-bit level: the finest difference a golden file holds


def quantize(rgba: np.ndarray) -> np.ndarray:
    """uint16 (H, W, 4) of a float render: RGB clamped as the metrics clamp it, alpha = coverage."""
    from ..analysis.metrics import clamped_rgb, coverage

    out = np.empty(rgba.shape[:2] + (4,), np.uint16)
    out[..., :3] = np.rint(clamped_rgb(rgba) * 65535.0)
    out[..., 3] = np.where(coverage(rgba), 65535, 0)
    return out


def to_float(q: np.ndarray) -> np.ndarray:
    """float64 (H, W, 4) of a uint16 golden: what the comparison reads."""
    return q.astype(np.float64) * STEP


def png16_bytes(rgba: np.ndarray) -> bytes:
    """The golden file's bytes of a float (H, W, 4) render."""
    import png

    q = quantize(rgba)
    h, w = q.shape[:2]
    writer = png.Writer(w, h, greyscale=False, alpha=True, bitdepth=16, gamma=1.0, compression=9)
    buf = io.BytesIO()
    # rows packed big-endian here: pypng's own packing runs per value in Python
    writer.write_packed(buf, (row.tobytes() for row in q.astype(">u2").reshape(h, w * 4)))
    return buf.getvalue()


def write_golden(path, rgba: np.ndarray) -> None:
    """Write a golden file, whole or not at all."""
    write_bytes(path, png16_bytes(rgba))


def read_golden(path) -> np.ndarray:
    """float64 (H, W, 4) of a golden file; anything but the 16-bit RGBA PNG write_golden
    writes (an 8-bit or sRGB picture saved over it) is an InputError naming the file."""
    __tracebackhide__ = True   # pytest shows the check's caller
    import png

    try:
        with open(path, "rb") as f:
            w, h, rows, info = png.Reader(file=f).read()
            q = np.vstack([np.frombuffer(r, np.uint16) for r in rows]) if h else np.zeros((0, w * 4), np.uint16)
    except OSError as e:
        raise InputError(str(path), f"cannot read the golden picture ({e.strerror})") from None
    except png.Error as e:
        raise InputError(str(path), f"not a PNG file ({e})") from None
    gamma = info.get("gamma")
    if info["bitdepth"] != 16 or info["planes"] != 4 or info["greyscale"] or (gamma is not None and gamma != 1.0):
        got = (f"{info['bitdepth']}-bit {'grey' if info['greyscale'] else 'RGB'}{'A' if info['alpha'] else ''}"
               + (f", gamma {gamma:g}" if gamma is not None else ""))
        raise InputError(str(path), f"expected a 16-bit linear RGBA PNG as --update-golden writes it, got "
                                    f"{got}: write it again with --update-golden")
    return to_float(q.reshape(h, w, 4))
