"""The scan-line engine's measurements for `pyrender-app claims`
(pyrender_app/claims/provider.py: the contract of the dict).

The paper's setting: one directional light and an infinite viewer (Sections
5-6: one point light, the view vector). Timings are controlled pairs
(measure/looptime.py): two span loops that differ only in what a claim is about, each
over the same long span with its state set up by its own setup, one thread,
warm, the pair's loops adjacent in each round (A B B A, B A A B), sampled
until each pair's interval decides. The break-even span times setup + loop over spans of many lengths
(the very setup the counter counts) and the span lengths are those the engine
draws on the demo and at 1080p. Accuracy: the engine's own image of a sphere
that fills the frame against float64 phong evaluated on the engine's pixels
with the same screen-space-linear attributes, so the error is the method's.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from ..shading import methods as M
from ..shading.options import Options
from ..scene.scene import parse_scene
from .record import ratio_summary

# accuracy frame: small enough that a whole claims run stays within minutes on 2 cores
SIZE = (640, 360)
SCENE = """
[mesh]
primitive = "icosphere"
subdivisions = 2

[material]          # the default ka, kd, ks and shininess 40
color = [0.85, 0.55, 0.35]

[[lights]]
type = "directional"
direction = [-0.4, -0.6, -1.0]

[camera]
position = [0.0, 0.0, 1.35]
viewer = "infinite"
"""
ACCURACY = (M.PHONG.name, M.DUFF.name, M.DUFF_EQ33.name, M.HYBRID.name, M.REFLECTION.name)


def _span(loop: str) -> str:
    return M.LOOPS[loop].span


def pairs() -> dict:
    """pair name (provider.PAIRS) -> (loop a, loop b) of looptime: time(a) / time(b)."""
    from ..measure import looptime as T
    s = _span
    return {
        "reflection/duff": (s("reflection-diffuse"), s("duff-diffuse")),
        "reflection/duff eq34": (s("reflection-eq34"), s("duff-eq34")),
        "hybrid/phong": (s(M.HYBRID.name), s("duff-eq34")),
        "hybrid/vector-phong": (s(M.HYBRID.name), s("phong-vector")),
        "eq34/eq33": (s("duff-eq34"), s(M.DUFF_EQ33.name)),
        "nh/rv": (s("duff-blinn"), s("duff-eq34")),
        "fp/p-then-subtract": (T.FP_LOOP, T.PSUB_LOOP),
        "fp/p-then-subtract raw": (T.FP_RAW_LOOP, T.PSUB_RAW_LOOP),
        "wrap/normalize": (T.WRAP_LOOP, T.NORMALIZE_LOOP),
        "wrap-view/normalize": (T.WRAP_VIEW_LOOP, T.NORMALIZE_VIEW_LOOP),
        "spot-eq37/normalize": (T.SPOT37_LOOP, T.SPOT_NORMALIZE_LOOP),
    }


def scene(size=SIZE):
    return parse_scene(SCENE, "<scanline claims: fullscreen sphere>").with_size(*size)


def mix() -> dict:
    """{loop id: compiled instruction mix per pixel} of the paper's loops (measure/mix.py)."""
    from ..measure import mix as X
    return {k: X.per_pixel(p.span, p.outputs) for k, p in M.LOOPS.items()
            if p.paper or k == "phong-vector"}


def span_lengths(sc, options: Options) -> list:
    """Lengths of the spans the engine draws on a scene (runs of one triangle along a row)."""
    from ..scanline.engine import render_ids
    _, ids = render_ids(sc, replace(options, method=M.DUFF.name))
    starts = np.ones(ids.shape, bool)
    starts[:, 1:] = ids[:, 1:] != ids[:, :-1]
    out = []
    for row_ids, row_starts in zip(ids, starts):
        edges = np.flatnonzero(row_starts)
        lengths = np.diff(np.append(edges, len(row_ids)))
        out += [int(n) for n, e in zip(lengths, edges) if row_ids[e] >= 0]
    return out


def accuracy(sc, options: Options) -> dict:
    from ..analysis import metrics
    from ..shading import reference as ref
    from ..scanline.engine import render_ids

    # visibility does not depend on the precision (depth is float64 in both): no second compile
    _, ids = render_ids(sc, replace(options, method=M.PHONG.name))
    b = ref.screen_barycentrics(sc, ids)
    phong = ref.shade(sc, Options(M.PHONG.name, "exact", options.highlight), ids, b)
    reference = np.concatenate([phong, (ids >= 0)[..., None].astype(np.float64)], axis=-1)
    out = {}
    for name in ACCURACY:
        img, _ = render_ids(sc, replace(options, method=name))
        entry, _, _ = metrics.evaluate(reference, img.astype(np.float32))
        out[name] = {"flip_mean": entry["flip_mean"], "max_abs_error": entry["max_abs_error"]}
    return out


def measure(repeats: int, precision: str = "float32", size=SIZE, span_scenes=None) -> dict:
    from ..measure import looptime as T
    from ..scanline.engine import renderer_name

    options = Options(engine=M.SCANLINE, precision=precision)
    timed = T.time_pairs(pairs(), ratio_summary, precision, min_rounds=max(repeats, 6))
    spans = (_span("duff-diffuse"), _span("reflection-diffuse"))
    costs = T.span_costs(spans, max(6, min(repeats, 15)), precision)
    ops = T.time_operations(max(repeats, 6))
    from .scenes import demo
    scenes_ = span_scenes if span_scenes is not None else {"demo 640x480": demo(), "demo 1920x1080": demo().with_size(1920, 1080)}
    return {
        "engine": f"{renderer_name(options)}, each inner loop alone on 1 thread",
        "mix": mix(),
        "pairs": timed["pairs"],
        "rounds": timed["rounds"],
        "ns_per_pixel": timed["ns_per_pixel"],
        "break_even": {"rounds": T.break_even_rounds(costs, spans[0], spans[1]),
                       "costs": {s: {"setup_ns": float(np.median(c["setup_ns"])),
                                     "pixel_ns": float(np.median(c["pixel_ns"])), "span_ns": c["span_ns"]}
                                 for s, c in costs.items()}},
        "operations": ops,
        "span_lengths": {label: span_lengths(sc, options) for label, sc in scenes_.items()},
        "accuracy": accuracy(scene(size), options),
    }
