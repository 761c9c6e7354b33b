"""The claims measured on the GL engine: paired timings (bench's harness) and accuracy
against the float64 evaluation of Phong (compare's)."""

from __future__ import annotations


from ..shading import methods as M

import numpy as np

from ..analysis.bench import frames_for, summary, time_variants
from ..interleave import median_ratio, round_ratios
from ..shading.options import Options
from .record import faster, ratio_summary

TIMED = (M.PHONG.name, M.DUFF.name, M.HYBRID.name, M.REFLECTION.name, M.GOURAUD.name)
PAIRS = {"hybrid/phong": (M.HYBRID.name, M.PHONG.name), "reflection/duff": (M.REFLECTION.name, M.DUFF.name)}


def timing(ctx, scene, repeats: int, advance=None) -> dict:
    """Per-round ms of each TIMED method, interleaved; paired ratios with their spread."""
    from ..engine import GLEngine
    from ..gl.renderer import Renderer

    gl = GLEngine(Renderer(ctx))
    r = gl.renderer
    try:
        variants = {n: (r, gl.prepare(scene, Options(n))) for n in TIMED}
        frames = frames_for(r, variants[M.PHONG.name][1])
        samples = time_variants(variants, repeats, frames, advance)
        for _ in range(EXTRA_BATCHES):                  # sample on while a pair's interval decides nothing
            if all(faster(_pair(samples, a, b)) != "tie" for a, b in PAIRS.values()):
                break
            more = time_variants(variants, repeats, frames)
            samples = {n: samples[n] + more[n] for n in samples}
        tri, _ = gl.gbuffer(scene)
        w, h = r.size
    finally:
        r.release()
    return {"scene": scene.path, "size": [w, h], "triangles": len(scene.mesh.faces),
            "covered_fraction": float((tri >= 0).mean()), "frames_per_sample": frames,
            "methods": {n: summary(samples[n]) for n in TIMED},
            "relative_to_phong": {n: median_ratio(samples[n], samples[M.PHONG.name]) for n in TIMED},
            "ratios": {p: _pair(samples, a, b) for p, (a, b) in PAIRS.items()}}


EXTRA_BATCHES = 3


def _pair(samples, a, b):
    return ratio_summary(round_ratios(samples[a], samples[b]))


def vector_timing(ctx, scene, repeats: int) -> dict:
    """Phong with L and V normalized per fragment (Eq. 35) against wrapped (Eq. 36, 38),
    interleaved: the ratio reflect / exact of each round."""
    from ..engine import GLEngine
    from ..gl.renderer import Renderer

    gl = GLEngine(Renderer(ctx))
    r = gl.renderer
    try:
        variants = {v: (r, gl.prepare(scene, Options(M.PHONG.name, vectors=v))) for v in ("exact", "reflect")}
        frames = frames_for(r, variants["exact"][1])
        samples = time_variants(variants, repeats, frames)
        for _ in range(EXTRA_BATCHES):
            if faster(_pair(samples, "reflect", "exact")) != "tie":
                break
            more = time_variants(variants, repeats, frames)
            samples = {n: samples[n] + more[n] for n in samples}
    finally:
        r.release()
    return {"scene": scene.path, "size": list(r.size),
            "ratio": _pair(samples, "reflect", "exact")}


def accuracy(ctx, scene, methods=(M.REFLECTION.name,)) -> dict:
    """{method: {max_abs_error, flip_mean, rmse}} against float64 phong, and span lengths."""
    from ..analysis.comparison import accuracy as compare_accuracy
    from ..engine import Engines
    from ..gl.renderer import Renderer

    engines = Engines(Renderer(ctx))
    r = engines.gl.renderer
    try:
        results, _ = compare_accuracy(engines, scene, methods, None, M.DEFAULT_HIGHLIGHT)
        tri, _ = engines.gl.gbuffer(scene)
        size = list(r.size)
    finally:
        r.release()
    out = {n: {k: results[n][1][k] for k in ("max_abs_error", "rmse", "flip_mean")} for n in methods}
    return {"scene": scene.path, "size": size, "triangles": len(scene.mesh.faces),
            "methods": out, "mean_span_px": mean_span(tri)}


def mean_span(tri: np.ndarray) -> float:
    """Mean length in pixels of a run of one triangle along a row (what a scan line sets up once)."""
    t = np.asarray(tri)
    starts = np.ones(t.shape, bool)
    starts[:, 1:] = t[:, 1:] != t[:, :-1]
    runs = int((starts & (t >= 0)).sum())
    return float((t >= 0).sum() / runs) if runs else 0.0
