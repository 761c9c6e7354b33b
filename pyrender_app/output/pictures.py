"""A render's float image as a picture: saved as PNG, a PIL image, or shown (the Python API).

`render` returns linear RGB before clamping with coverage in alpha. These turn
it into 8 bits as the command line's PNG does (docs/scene-format.md: PNG):
sRGB-encoded (as pyrender's and three.js's pictures are stored, so they can be
set side by side) and transparent where uncovered by default; srgb=False stores
the linear values; background=(r, g, b), linear like every colour of the scene,
fills the uncovered pixels and makes the picture opaque.
"""

from __future__ import annotations

import math
import os
import shutil
import subprocess
import sys
import tempfile

from typing import TYPE_CHECKING

import numpy as np

from ..errors import InputError
from .images import png_bytes, to_rgba8
from ..atomic import write_bytes
from ..scene.validate import show as _show_value

if TYPE_CHECKING:
    import PIL.Image


def _rgba(where: str, rgba) -> np.ndarray:
    a = np.asarray(rgba)
    if a.ndim != 3 or a.shape[-1] not in (3, 4) or not (a.dtype.kind == "f" or a.dtype == np.uint8):
        raise InputError(where, f"rgba: expected a float (height, width, 4) image as render returns "
                                f"(or (height, width, 3), or uint8), got {_describe(rgba)}")
    if a.shape[-1] == 3:   # colour without coverage: covered everywhere
        alpha = np.full(a.shape[:2] + (1,), 255 if a.dtype == np.uint8 else 1.0, a.dtype)
        a = np.concatenate([a, alpha], axis=-1)
    return a


def _describe(v) -> str:
    if isinstance(v, np.ndarray):
        return f"an array of shape {v.shape} and dtype {v.dtype}"
    return _show_value(v)


def background_color(where: str, background):
    """None, or (r, g, b) of floats in [0, 1]."""
    if background is None:
        return None
    try:
        c = tuple(float(x) for x in background)
    except (TypeError, ValueError):
        c = ()
    if len(c) != 3 or not all(math.isfinite(x) and 0.0 <= x <= 1.0 for x in c):
        raise InputError(where, f"background: expected 3 numbers in [0, 1] (linear RGB), got "
                                f"{_show_value(background)}")
    return c


def _srgb(where: str, srgb) -> bool:
    if not isinstance(srgb, (bool, np.bool_)):
        raise InputError(where, f"srgb: expected True or False, got {_show_value(srgb)}")
    return bool(srgb)


def rgba8(rgba, srgb: bool = True, background=None, where: str = "to_pil") -> np.ndarray:
    """uint8 (H, W, 4) of a render's image with the given encoding (uint8 input is taken as it is)."""
    a, srgb, bg = _rgba(where, rgba), _srgb(where, srgb), background_color(where, background)
    if a.dtype == np.uint8:
        return a
    return to_rgba8(a, srgb=srgb, background=bg)


def to_pil(rgba, srgb: bool = True, background=None) -> "PIL.Image.Image":
    """A PIL.Image (RGBA) of a render's float image: RGB clamped to [0, 1], 8 bits,
    alpha = coverage; srgb and background as save_png."""
    from PIL import Image

    return Image.fromarray(rgba8(rgba, srgb, background, "to_pil"), "RGBA")


def save_png(rgba, path, srgb: bool = True, background=None) -> None:
    """Write a render's float image as an 8-bit RGBA PNG, whole or not at all.

    Defaults as `render --output`: sRGB-encoded RGB (what viewers and browsers expect),
    transparent where uncovered. srgb=False stores the linear values (`render --linear`);
    background=(r, g, b) in [0, 1], linear, fills uncovered pixels (then encoded like the rest)."""
    data = rgba8(rgba, srgb, background, "save_png")
    if not isinstance(path, (str, os.PathLike)):
        raise InputError("save_png", f"path: expected a file name, got {_show_value(path)}")
    write_bytes(path, png_bytes(data))


def _in_ipython() -> bool:
    shell = sys.modules.get("IPython")
    return shell is not None and shell.get_ipython() is not None


def show(rgba, srgb: bool = True, background=None) -> str:
    """Show a render's image: inline in Jupyter or IPython, else in the system's image
    viewer. Returns how it was shown ("inline", "viewer"); raises InputError when
    neither is available (the message says so). sRGB by default, as pyrender's pictures look."""
    data = png_bytes(rgba8(rgba, srgb, background, "show"))
    if _in_ipython():
        from IPython.display import Image, display

        display(Image(data=data, format="png"))
        return "inline"
    opener = _system_viewer()
    if opener is None:
        raise InputError("show", "no IPython display and no system image viewer (xdg-open, open) to show "
                                 "the picture: use save_png(rgba, path) and open the file")
    fd, path = tempfile.mkstemp(prefix="pyrender-app-", suffix=".png")
    with os.fdopen(fd, "wb") as f:
        f.write(data)
    subprocess.Popen([*opener, path], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    return "viewer"


def _system_viewer():
    """The command that opens a file in the desktop's viewer, or None (no desktop)."""
    if sys.platform == "darwin":
        return ["open"]
    if sys.platform == "win32":
        return ["cmd", "/c", "start", ""]
    if (os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY")) and shutil.which("xdg-open"):
        return ["xdg-open"]
    return None
