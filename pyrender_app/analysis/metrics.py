"""Errors of one rendered image against a reference, over covered pixels (docs/scene-format.md: report.json).

Both images are (H, W, 4): RGB, coverage in alpha. Errors are taken on RGB
clamped to [0, 1] (what the PNG shows); a non-finite value is mapped as the
PNG maps it (NaN -> 0, +Inf -> 1, -Inf -> 0) so the errors stay finite, and
is counted separately in `nan_pixels`. A pixel counts as covered where either
image covers it: a pixel one method covers and the other does not is an error.
"""

from __future__ import annotations

import numpy as np

METRIC_KEYS = ("max_abs_error", "rmse", "flip_mean", "nan_pixels", "covered_pixels")


def clamped_rgb(img: np.ndarray) -> np.ndarray:
    """RGB of (H, W, 3|4) as float64 in [0, 1], non-finite mapped as the PNG maps it."""
    rgb = np.nan_to_num(np.asarray(img, np.float64)[..., :3], nan=0.0, posinf=1.0, neginf=0.0)
    return np.clip(rgb, 0.0, 1.0)


def coverage(img: np.ndarray) -> np.ndarray:
    return np.asarray(img)[..., 3] > 0.5


def nan_pixels(img: np.ndarray) -> int:
    """Pixels with any non-finite channel (RGB or alpha)."""
    return int((~np.isfinite(img)).any(axis=-1).sum())


def abs_diff(ref: np.ndarray, test: np.ndarray) -> np.ndarray:
    """(H, W): the largest |ref - test| over the three clamped channels; 0 where uncovered."""
    covered = coverage(ref) | coverage(test)
    d = np.abs(clamped_rgb(ref) - clamped_rgb(test)).max(axis=-1)
    return np.where(covered, d, 0.0)


def max_abs_error(ref, test) -> float:
    covered = coverage(ref) | coverage(test)
    if not covered.any():
        return 0.0
    return float(np.abs(clamped_rgb(ref) - clamped_rgb(test))[covered].max())


def rmse(ref, test) -> float:
    """Root mean square over covered pixels and the three channels."""
    covered = coverage(ref) | coverage(test)
    if not covered.any():
        return 0.0
    d = (clamped_rgb(ref) - clamped_rgb(test))[covered]
    return float(np.sqrt(np.mean(d * d)))


def flip_map(ref, test) -> np.ndarray:
    """(H, W) float32 FLIP error in [0, 1]; 0 where neither image covers the pixel.

    flip-evaluator wants float32 RGB (H, W, 3) in [0, 1]: it reads an RGBA or
    uint8 array without complaint and returns wrong numbers. LDR-FLIP with
    its default sRGB input: our PNGs store linear values without gamma, so a
    display shows them as sRGB, and that is the picture FLIP should judge.
    Uncovered pixels get the reference's value in both images, so the
    background adds no error (FLIP's filters still see the silhouette).
    """
    import flip_evaluator

    covered = coverage(ref) | coverage(test)
    r = clamped_rgb(ref)
    t = np.where(covered[..., None], clamped_rgb(test), r)
    emap, _, _ = flip_evaluator.evaluate(np.ascontiguousarray(r, np.float32),
                                         np.ascontiguousarray(t, np.float32),
                                         "LDR", applyMagma=False, computeMeanError=False)
    emap = np.asarray(emap, np.float32).reshape(r.shape[:2])
    return np.where(covered, emap, np.float32(0.0))


def flip_mean(ref, test, emap: np.ndarray | None = None) -> float:
    covered = coverage(ref) | coverage(test)
    if not covered.any():
        return 0.0
    if emap is None:
        emap = flip_map(ref, test)
    return float(np.mean(emap[covered], dtype=np.float64))


def evaluate(ref: np.ndarray, test: np.ndarray) -> tuple[dict, np.ndarray, np.ndarray]:
    """(report.json entry, |difference| map, FLIP map) of `test` against `ref`.

    The same numbers as max_abs_error, rmse and flip_mean, clamping each image once.
    """
    covered = coverage(ref) | coverage(test)
    r, t = clamped_rgb(ref), clamped_rgb(test)
    d = np.abs(r - t)
    dc = d[covered]
    emap = flip_map(ref, test)
    n = int(covered.sum())
    entry = {
        "max_abs_error": float(dc.max()) if n else 0.0,
        "rmse": float(np.sqrt(np.mean(dc * dc))) if n else 0.0,
        "flip_mean": float(np.mean(emap[covered], dtype=np.float64)) if n else 0.0,
        "nan_pixels": nan_pixels(test),
        "covered_pixels": n,
    }
    return entry, np.where(covered, d.max(axis=-1), 0.0), emap


def coverage_mismatch(ref: np.ndarray, test: np.ndarray) -> int:
    """Pixels one image covers and the other does not (counted apart from the errors)."""
    return int((coverage(ref) != coverage(test)).sum())


def on_both(ref: np.ndarray, test: np.ndarray) -> dict:
    """max_abs_error and rmse of clamped RGB over the pixels both images cover, and the
    pixels only one covers: a comparison across two samplings of the surface."""
    both = coverage(ref) & coverage(test)
    d = np.abs(clamped_rgb(ref) - clamped_rgb(test))[both]
    n = int(both.sum())
    return {"max_abs_error": float(d.max()) if n else 0.0,
            "rmse": float(np.sqrt(np.mean(d * d))) if n else 0.0,
            "coverage_mismatch_pixels": coverage_mismatch(ref, test)}


# --- heat maps -----------------------------------------------------------

def nice_scale(value: float) -> float:
    """The smallest of 1, 2, 5 x 10^k at or above `value` (a colour scale's top)."""
    if not np.isfinite(value) or value <= 0:
        return 1e-6
    k = np.floor(np.log10(value))
    for m in (1.0, 2.0, 5.0, 10.0):
        if m * 10 ** k >= value * (1 - 1e-9):
            return float(m * 10 ** k)
    return float(10 ** (k + 1))


def colormap(values: np.ndarray, top: float, name: str) -> np.ndarray:
    """(H, W) values in [0, top] -> uint8 RGB (H, W, 3) through a matplotlib colour map."""
    import matplotlib

    cmap = matplotlib.colormaps[name]
    x = np.clip(np.nan_to_num(values / top if top > 0 else values), 0.0, 1.0)
    return (cmap(x)[..., :3] * 255.0 + 0.5).astype(np.uint8)
