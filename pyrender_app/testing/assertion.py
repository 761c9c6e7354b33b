"""One render against an expected picture: `pa.testing.assert_images_close` (docs/testing.md).

Over the pixels either image covers, as `compare` measures (analysis/metrics.py):
RGB clamped to [0, 1], and coverage (alpha > 0.5) as a fourth channel of 0 or 1,
so a pixel only one image covers differs by 1 whatever its colour. Rasterizers may
place an edge's pixel centres differently (GL leaves sub-pixel precision to the
implementation), so a pixel's difference is how far it lies outside the range of
the other image's values within `shift` pixels of it (each channel), taken both
ways (a feature missing from either image still counts); shift=0 compares pixel
by pixel. max_abs bounds that difference at
every pixel; rmse (RGB) and flip (mean LDR-FLIP) are compare's, pixel by pixel.
No tolerance given: max_abs = constants.GOLDEN_MAX_ABS; any given replaces it.
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .. import constants as C
from ..errors import InputError
from ..scene.validate import show_object

TOLERANCES = ("max_abs", "rmse", "flip")
DEFAULTS = {"max_abs": C.GOLDEN_MAX_ABS, "rmse": None, "flip": None}
PICTURES = ("expected.png", "actual.png", "difference.png")


def _describe(v) -> str:
    if isinstance(v, np.ndarray):
        return f"an array of shape {v.shape} and dtype {v.dtype}"
    return show_object(v)


def image(where: str, key: str, rgba) -> np.ndarray:
    """A float (H, W, 4) image as render returns it, else InputError naming `key`."""
    __tracebackhide__ = True   # pytest shows the caller's line, not this one
    if not (isinstance(rgba, np.ndarray) and rgba.ndim == 3 and rgba.shape[-1] == 4
            and rgba.dtype.kind == "f" and rgba.shape[0] > 0 and rgba.shape[1] > 0):
        raise InputError(where, f"{key}: expected a float (height, width, 4) RGBA image as render "
                                f"returns it, got {_describe(rgba)}")
    return rgba


def tolerances(where: str, max_abs=None, rmse=None, flip=None) -> dict:
    """{name: bound or None}: each a finite number >= 0 or None; all None: the defaults."""
    __tracebackhide__ = True   # pytest shows the caller's line, not this one
    given = {"max_abs": max_abs, "rmse": rmse, "flip": flip}
    for key, v in given.items():
        if v is None:
            continue
        if isinstance(v, (bool, np.bool_)) or not isinstance(v, (int, float, np.integer, np.floating)) \
                or not math.isfinite(v) or v < 0:
            raise InputError(where, f"{key}: expected a number >= 0 or None, got {show_object(v)}")
        given[key] = float(v)
    return given if any(v is not None for v in given.values()) else dict(DEFAULTS)


def same_size(where: str, actual: np.ndarray, expected: np.ndarray, expected_name: str = "expected") -> None:
    __tracebackhide__ = True   # pytest shows the caller's line, not this one
    if actual.shape != expected.shape:
        (h, w), (eh, ew) = actual.shape[:2], expected.shape[:2]
        raise InputError(where, f"{expected_name} is {ew}x{eh} pixels, the image checked {w}x{h}: "
                                f"render at the golden's size, or write the golden again")


@dataclass
class Outcome:
    """What one comparison measured, and which bounds it broke."""
    differ: int            # pixels whose difference (within shift) is above max_abs (above 0 without)
    covered: int           # pixels either image covers
    one_only: int          # pixels only one image covers
    largest: float
    at: tuple              # (x, y) of the largest difference, row 0 at the top
    measured: dict         # tolerance name -> the measured value
    bounds: dict           # tolerance name -> bound or None
    diff: np.ndarray       # (H, W) difference map, 0 where neither covers
    shift: int             # pixels an edge may move

    @property
    def failed(self) -> list:
        return [k for k in TOLERANCES if self.bounds[k] is not None and self.measured[k] > self.bounds[k]]


def shift_pixels(where: str, shift) -> int:
    __tracebackhide__ = True
    if isinstance(shift, (bool, np.bool_)) or not isinstance(shift, (int, np.integer)) \
            or not 0 <= shift <= C.MAX_GOLDEN_SHIFT:
        raise InputError(where, f"shift: expected a whole number of pixels in [0, {C.MAX_GOLDEN_SHIFT}], "
                                f"got {show_object(shift)}")
    return int(shift)


def _channels(img: np.ndarray) -> np.ndarray:
    """(H, W, 4): clamped RGB where covered (0 elsewhere) and coverage as 0 or 1."""
    from ..analysis.metrics import clamped_rgb, coverage

    c = coverage(img)[..., None]
    return np.concatenate([clamped_rgb(img) * c, c.astype(np.float64)], axis=-1)


def _outside(a: np.ndarray, b: np.ndarray, shift: int) -> np.ndarray:
    """(H, W): how far each pixel of a lies outside the per-channel range of b's pixels within
    shift of it (its largest channel); 0 inside. An edge that moved by up to shift pixels
    leaves values between its neighbours' on either side, as sampling the same surfaces."""
    h, w = a.shape[:2]
    pad = np.pad(b, ((shift, shift), (shift, shift), (0, 0)), mode="edge")
    lo, hi = b.copy(), b.copy()
    for dy in range(2 * shift + 1):
        for dx in range(2 * shift + 1):
            window = pad[dy:dy + h, dx:dx + w]
            np.minimum(lo, window, out=lo)
            np.maximum(hi, window, out=hi)
    return np.maximum(np.maximum(lo - a, a - hi), 0.0).max(axis=-1)


def measure(actual: np.ndarray, expected: np.ndarray, bounds: dict, shift: int = C.GOLDEN_SHIFT) -> Outcome:
    from ..analysis import metrics

    ca, ce = metrics.coverage(actual), metrics.coverage(expected)
    va, ve = _channels(actual), _channels(expected)
    diff = np.maximum(_outside(va, ve, shift), _outside(ve, va, shift)) if shift else np.abs(va - ve).max(axis=-1)
    k = int(np.argmax(diff))
    y, x = divmod(k, diff.shape[1])
    measured = {"max_abs": float(diff.flat[k]), "rmse": metrics.rmse(expected, actual),
                "flip": metrics.flip_mean(expected, actual) if bounds["flip"] is not None else None}
    threshold = bounds["max_abs"] if bounds["max_abs"] is not None else 0.0
    return Outcome(int((diff > threshold).sum()), int((ca | ce).sum()), int((ca != ce).sum()),
                   measured["max_abs"], (x, y), measured, bounds, diff, shift)


def message(o: Outcome, label: str, pictures: str) -> str:
    """The AssertionError's text: its first line says it all (how many pixels, how much, where,
    and where the pictures are); the lines below give each bound and its measure."""
    threshold = o.bounds["max_abs"] if o.bounds["max_abs"] is not None else 0.0
    one = f", {o.one_only} covered in one image only" if o.one_only else ""
    moved = f" (edges may move {o.shift} pixel{'s' if o.shift > 1 else ''})" if o.shift else ""
    first = (f"{label}{o.differ} of {o.covered} covered pixels differ by more than {threshold:g}{moved}{one}; "
             f"the largest difference is {o.largest:.3g} at x={o.at[0]}, y={o.at[1]}; {pictures}")
    lines = [first]
    for k in TOLERANCES:
        if o.bounds[k] is not None:
            bad = o.measured[k] > o.bounds[k]
            lines.append(f"  {k}: {o.measured[k]:.3g} {'>' if bad else '<='} {o.bounds[k]:g}"
                         f"{'  FAILED' if bad else ''}")
    return "\n".join(lines)


def _picture(path: Path, img: np.ndarray) -> None:
    """A render as a picture for people: 8-bit sRGB, transparent where uncovered."""
    from ..atomic import write_bytes
    from ..output.images import png_bytes, to_rgba8

    write_bytes(path, png_bytes(to_rgba8(np.asarray(img, np.float64), srgb=True)))


def write_actual(folder: Path, actual: np.ndarray) -> None:
    """actual.png alone (no golden to compare with), an earlier failure's other pictures removed."""
    remove_pictures(folder)
    folder.mkdir(parents=True, exist_ok=True)
    _picture(folder / "actual.png", actual)


def write_pictures(folder: Path, actual: np.ndarray, expected: np.ndarray, o: Outcome) -> None:
    """expected.png and actual.png (8-bit sRGB, for people; transparent where uncovered) and
    difference.png: compare's heat map of the difference, its colour scale below it."""
    from ..analysis.metrics import coverage, nice_scale
    from ..atomic import write_bytes
    from ..output.images import png_bytes
    from ..output.report import diff_caption, diff_picture

    folder.mkdir(parents=True, exist_ok=True)
    _picture(folder / "expected.png", expected)
    _picture(folder / "actual.png", actual)
    top = nice_scale(o.largest)
    covered = coverage(actual) | coverage(expected)
    write_bytes(folder / "difference.png", png_bytes(diff_picture(o.diff, top, covered, diff_caption(top, False, 0.0))))


def remove_pictures(folder: Path, root: Path | None = None) -> None:
    """An earlier failure's pictures, once the check passes (only the files written here), and
    the folders they leave empty, up to and with `root`."""
    for name in PICTURES:
        (folder / name).unlink(missing_ok=True)
    while root is not None and folder.is_relative_to(root):
        try:
            folder.rmdir()
        except OSError:   # not empty (another check's pictures) or not there
            return
        folder = folder.parent


def check(actual: np.ndarray, expected: np.ndarray, bounds: dict, shift: int = C.GOLDEN_SHIFT, report_dir=None,
          label: str = "", shown: str | None = None) -> None:
    """Raise AssertionError (pictures in report_dir, if given; `shown`: its name in the message)
    unless every bound holds."""
    __tracebackhide__ = True
    o = measure(actual, expected, bounds, shift)
    if not o.failed:
        return
    if report_dir is None:
        pictures = "no pictures written (report_dir=None)"
    else:
        write_pictures(Path(report_dir), actual, expected, o)
        pictures = f"expected, actual and difference pictures in {shown or report_dir}"
    raise AssertionError(message(o, label, pictures))


def assert_images_close(actual, expected, *, max_abs=None, rmse=None, flip=None, report_dir=None,
                        shift: int = C.GOLDEN_SHIFT) -> None:
    """Raise AssertionError unless `actual` is within the tolerances of `expected`.

    Both float (H, W, 4) images as render returns them (RGB, coverage in alpha),
    compared over the pixels either covers; a pixel only one covers differs by 1.
    max_abs: the largest difference of any channel at any pixel, matched within
    `shift` pixels (an edge's pixels may fall differently on another GL; 0: pixel
    by pixel); rmse: over RGB; flip: the mean FLIP error, both pixel by pixel. None
    given: max_abs=constants.GOLDEN_MAX_ABS, which the same scene passes on llvmpipe
    and other GLs (docs/testing.md: choosing tolerances). On failure, with report_dir,
    the folder receives expected.png, actual.png and difference.png, and the message's
    first line names it. Bad input raises InputError.
    """
    __tracebackhide__ = True
    where = "assert_images_close"
    a, e = image(where, "actual", actual), image(where, "expected", expected)
    same_size(where, a, e)
    bounds = tolerances(where, max_abs, rmse, flip)
    if report_dir is not None and not isinstance(report_dir, (str, os.PathLike)):
        raise InputError(where, f"report_dir: expected a folder name or None, got {show_object(report_dir)}")
    check(a, e, bounds, shift_pixels(where, shift), report_dir)
