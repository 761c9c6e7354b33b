"""The claims measured on the GL engine: paired timings (bench's harness) and accuracy
against the float64 evaluation of Phong (compare's)."""

from __future__ import annotations

import numpy as np

from ..bench import frames_for, paired_ratio, summary, time_variants
from ..features import Options
from .record import ratio_summary

TIMED = ("phong", "duff", "hybrid", "reflection", "gouraud")
PAIRS = {"hybrid/phong": ("hybrid", "phong"), "reflection/duff": ("reflection", "duff")}


def timing(ctx, scene, repeats: int, advance=None) -> dict:
    """Per-round ms of each TIMED method, interleaved; paired ratios with their spread."""
    from ..renderer import Renderer

    r = Renderer(ctx, scene)
    try:
        variants = {n: (r, r.prepare(Options(n))[1]) for n in TIMED}
        frames = frames_for(r, variants["phong"][1])
        samples = time_variants(variants, repeats, frames, advance)
        tri, _ = r.gbuffer()
    finally:
        r.release()
    w, h = r.size
    return {"scene": scene.path, "size": [w, h], "triangles": len(scene.mesh.faces),
            "covered_fraction": float((tri >= 0).mean()), "frames_per_sample": frames,
            "methods": {n: summary(samples[n]) for n in TIMED},
            "relative_to_phong": {n: paired_ratio(samples[n], samples["phong"]) for n in TIMED},
            "ratios": {p: ratio_summary([x / y for x, y in zip(samples[a], samples[b])])
                       for p, (a, b) in PAIRS.items()}}


def accuracy(ctx, scene, methods=("reflection",)) -> dict:
    """{method: {max_abs_error, flip_mean, rmse}} against float64 phong, and span lengths."""
    from ..compare import accuracy as compare_accuracy
    from ..renderer import Renderer

    r = Renderer(ctx, scene)
    try:
        results, _ = compare_accuracy(r, methods, None, "phong")
        tri, _ = r.gbuffer()
    finally:
        r.release()
    out = {n: {k: results[n][1][k] for k in ("max_abs_error", "rmse", "flip_mean")} for n in methods}
    return {"scene": scene.path, "size": list(r.size), "triangles": len(scene.mesh.faces),
            "methods": out, "mean_span_px": mean_span(tri)}


def mean_span(tri: np.ndarray) -> float:
    """Mean length in pixels of a run of one triangle along a row (what a scan line sets up once)."""
    t = np.asarray(tri)
    starts = np.ones(t.shape, bool)
    starts[:, 1:] = t[:, 1:] != t[:, :-1]
    runs = int((starts & (t >= 0)).sum())
    return float((t >= 0).sum() / runs) if runs else 0.0
