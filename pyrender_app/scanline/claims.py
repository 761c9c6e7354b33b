"""The scan-line engine's measurements for `pyrender-app claims`
(pyrender_app/claims/provider.py: the contract of the dict).

The paper's setting: one directional light and an infinite viewer, so every
method runs its constant-L recurrence (Eq. 3-8, 18-26, 30-32, 33, 34) on a
sphere that fills the frame (each pixel shaded once, spans of ~100-600 px).
Counts come from the very loops that are timed (counts.py runs kernels.py on
Counted numbers); times from engine.timings: every method's frames
interleaved round by round, the inner loop's ns per pixel taken apart from
span setup, ratios formed within a round. Accuracy: the engine's own image
against float64 phong evaluated on the engine's pixels with the same
screen-space-linear attributes, so the error is the method's, not the
interpolation's.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from .. import methods as M
from ..options import Options
from ..scene import parse_scene
from . import counts as C
from . import kernels as K

# timing frame: fragment-bound, small enough that a whole claims run stays within minutes on 2 cores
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

# loop id (claims/counts.PAPER_LOOPS) -> (kernel, highlight on, blinn)
LOOPS = {
    "duff-diffuse": (K.duff_span, False, False),
    "duff-blinn": (K.duff_span, True, True),
    M.DUFF_EQ17.name: (K.duff_eq17_span, True, False),
    M.DUFF_EQ33.name: (K.duff_eq33_span, True, False),
    "duff-eq34": (K.duff_span, True, False),
    "reflection-diffuse": (K.reflection_span, False, False),
    "reflection-blinn": (K.reflection_span, True, True),
    "reflection-eq17": (K.reflection_fastrv_span, True, False),
    "reflection-eq34": (K.reflection_span, True, False),
}
HYBRID_GATE_ADDS = 1      # p += dp of N.L, only to switch the highlight off where N.L <= 0
# the timed methods, and the ratio pairs (a / b) provider.PAIRS names
TIMED = (M.PHONG.name, M.DUFF.name, M.DUFF_EQ33.name, M.HYBRID.name, M.REFLECTION.name)
PAIRS = {"reflection/duff": (M.REFLECTION.name, M.DUFF.name), "hybrid/phong": (M.HYBRID.name, M.PHONG.name),
         "eq34/eq33": (M.DUFF.name, M.DUFF_EQ33.name)}


def scene(size=SIZE):
    return parse_scene(SCENE, "<scanline claims: fullscreen sphere>").with_size(*size)


def op_counts() -> dict:
    """{loop id: ops per pixel} of the engine's loops. hybrid_span runs the Gouraud diffuse
    (1 add) beside the highlight, and with the highlight the gate N.L > 0 (one more
    recurrence, 1 add, that the paper's Gouraud diffuse does without): R.V's own count is
    the loop's with the highlight on, less the loop's with it off, less the gate."""
    out = {k: C.full(C.ops_per_pixel(loop, spec, blinn)) for k, (loop, spec, blinn) in LOOPS.items()}
    both, diffuse = C.full(C.ops_per_pixel(K.hybrid_span, True, False)), C.full(C.ops_per_pixel(K.hybrid_span, False))
    out["hybrid-diffuse"] = diffuse
    out["hybrid-specular"] = {k: both[k] - diffuse[k] - (HYBRID_GATE_ADDS if k == "adds" else 0) for k in both}
    return {k: {op: int(round(v)) for op, v in d.items()} for k, d in out.items()}


def accuracy(sc, options: Options) -> dict:
    from .. import metrics
    from .. import reference as ref
    from .engine import render_ids

    # visibility does not depend on the precision (depth is float64 in both): no second compile
    _, ids = render_ids(sc, replace(options, method=M.PHONG.name))
    b = ref.screen_barycentrics(sc, ids)
    phong = ref.shade(sc, Options(M.PHONG.name, "exact", options.highlight), ids, b)
    reference = np.concatenate([phong, (ids >= 0)[..., None].astype(np.float64)], axis=-1)
    out = {}
    for name in TIMED:
        img, _ = render_ids(sc, replace(options, method=name))
        entry, _, _ = metrics.evaluate(reference, img.astype(np.float32))
        out[name] = {"flip_mean": entry["flip_mean"], "max_abs_error": entry["max_abs_error"]}
    return out


def span_setup_ns(sc, options: Options, names, rounds: int, restart: int = 2) -> dict:
    """{method: ns per span of setup}, one thread: frames cut into spans of `restart`
    pixels (so setup outweighs the timer's noise), set-up-only frames less
    visibility-only frames, interleaved, per span (engine.py's modes 2 and 3)."""
    import time

    import numba

    from .engine import prepare, run

    threads = numba.get_num_threads()
    numba.set_num_threads(1)
    try:
        frames = {n: prepare(sc, replace(options, method=n), restart) for n in names}
        spans = {n: int(run(f)[2][:, 0].sum()) for n, f in frames.items()}
        t = {(n, mode): [] for n in names for mode in (2, 3)}
        for _ in range(rounds):
            for n, f in frames.items():
                for mode in (2, 3):
                    t0 = time.perf_counter()
                    run(f, mode)
                    t[n, mode].append(time.perf_counter() - t0)
    finally:
        numba.set_num_threads(threads)
    return {n: max(float(np.median(t[n, 2]) - np.median(t[n, 3])), 0.0) / max(spans[n], 1) * 1e9
            for n in names}


def measure(repeats: int, precision: str = "float32", size=SIZE) -> dict:
    from .engine import describe, round_ratios
    from .looptime import FP_LOOP, PSUB_LOOP, time_loops

    sc = scene(size)
    options = Options(engine=M.SCANLINE, precision=precision)
    loop = {n: M.get(n).scanline.loop for n in TIMED}
    per_round = time_loops(tuple(dict.fromkeys(loop.values())) + (FP_LOOP, PSUB_LOOP), max(repeats, 5), precision)
    ns = {n: float(np.median(per_round[loop[n]])) for n in TIMED}
    setup = span_setup_ns(sc, options, (M.DUFF.name, M.REFLECTION.name), max(5, min(repeats, 15)))
    return {
        "engine": f"{describe(options)}, each inner loop alone on 1 thread",
        "op_counts": op_counts(),
        "ratios": {**{pair: round_ratios(per_round[loop[a]], per_round[loop[b]]) for pair, (a, b) in PAIRS.items()},
                   "fp/p-then-subtract": round_ratios(per_round[FP_LOOP], per_round[PSUB_LOOP])},
        "ns_per_pixel": ns,
        "span_ns": {n: {"setup": setup[n], "pixel": ns[n]} for n in (M.DUFF.name, M.REFLECTION.name)},
        "accuracy": accuracy(sc, options),
    }
