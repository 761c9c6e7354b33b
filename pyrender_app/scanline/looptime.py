"""The inner loops alone, timed as controlled pairs, on one thread.

Each paper loop (kernels.py) runs over one long span (drift.py's span from N1
to N2 under one directional light, an infinite viewer), its state set up by
its own setup function and restored before each run, outside the timed
region: what is timed is the per-pixel recurrence and nothing of
rasterization, span setup, pow or the material. The vector loop's variants
(one point light: F - P advanced or formed from P; L normalized or wrapped)
run the engine's vector_span over the same span.

`time_pairs` interleaves the loops of every pair round by round (the order
rotated each round: interleave.py, as every timer here) and keeps sampling until every pair's ratio is decided
(its 95% interval excludes 1, or lies within +-EQUIVALENCE of 1) or MAX_ROUNDS.
`span_costs` times setup + loop over many spans of each length, for the
break-even span: the same setup code that is counted.
"""

from __future__ import annotations

import math
import time

import numpy as np

from ..interleave import interleave
from . import drift as D
from . import kernels as K

SPAN_PX = 1 << 17          # ~0.3 ms a run at ~2 ns per pixel: timer and call overhead < 1%
VECTOR_PX = 1 << 14        # the vector loop's span: ~0.3 ms too at ~16 ns per pixel (a run much longer
                           # than a scheduler slice is often cut by another process on a busy machine)
MIN_ROUNDS, BATCH, MAX_ROUNDS = 15, 10, 400
EQUIVALENCE = 0.02         # a ratio whose 95% interval lies within 1 +- 2% shows no difference
FP_LOOP, PSUB_LOOP = "vector_span: F - P interpolated", "vector_span: P interpolated, then F - P"
NORMALIZE_LOOP, WRAP_LOOP = "vector_span: L = (F - P)/|F - P| (Eq. 35)", "vector_span: L' by Eq. 36"


def _paper_args(span, n, dt):
    m, k, face, L, V, H, LV, i0, di = _inputs(n)
    st = np.zeros(K.STATE, dt)
    K.SETUP_OF[span](n, m + face if span.startswith("reflection_") else m, k, face, L, V, H, LV, i0, di, st)
    return K.jit(getattr(K, span)), (n,), (st, np.asarray(K.CONSTANTS, dt)), 2


def _inputs(n):
    kN = (D.N2 - D.N1) / (n - 1)
    return D.N1, kN, D.FACE, D.L, D.V, D.HB, float(D.L @ D.V), D.I0, D.DI / (n - 1)


# Section 5's point light in the engine's vector loop: F camera-relative, an infinite
# viewer, the span's P running from P0 by dP
F_POINT, P0, DP = np.array([0.8, 0.9, 1.2]), np.array([-0.3, 0.1, -1.5]), np.array([4e-6, 1e-6, -2e-6])


def _vector_args(n, dt, psub=False, wrap=False):
    """vector_span's arguments for one point light, phong's N', the phong highlight."""
    S = (F_POINT - P0) / np.linalg.norm(F_POINT - P0)          # the wrap axis: toward F from the span
    args = K.vector_span_args(dt, K.PHONG, True, False, wrap, False, N=D.N1, dN=(D.N2 - D.N1) / (n - 1),
                              nf=D.FACE, vdir=D.V, EP=-P0, dEP=-DP, FP=[F_POINT - P0], dFP=[-DP], spot=[0],
                              S=[S], axis=[S], kpos=[1.0], sexp=[0.0], psub=psub, Fp=[F_POINT], idf=[0.5],
                              didf=[0.0])
    return K.jit(K.vector_span), (n,), tuple(args.values()), 3


def _length(loop, n):
    return n if loop in K.SPAN_ID else max(n // (SPAN_PX // VECTOR_PX), 2)


def _args(loop, n, dt):
    """(compiled loop, head arguments, state, number of (1, n) outputs) for one span of n pixels."""
    if loop in (FP_LOOP, PSUB_LOOP):
        return _vector_args(n, dt, psub=loop == PSUB_LOOP)
    if loop in (NORMALIZE_LOOP, WRAP_LOOP):
        return _vector_args(n, dt, wrap=loop == WRAP_LOOP)
    return _paper_args(loop, n, dt)


def _fresh(state):
    return tuple(s.copy() if isinstance(s, np.ndarray) else s for s in state)


def _outs(loop, n, k, dt):
    shape = (n,) if loop in K.SPAN_ID else (1, n)
    return [np.zeros(shape, dt) for _ in range(k)]


def time_loops(loops, rounds: int, precision: str = "float32", n: int = SPAN_PX, samples=None) -> dict:
    """{loop: [ns per pixel, one per round]}: each loop's compiled function over an n-pixel
    span, rounds interleaved with the order rotated; `samples` (the same dict) is extended."""
    dt = np.float32 if precision == "float32" else np.float64
    setups = {lp: _args(lp, _length(lp, n), dt) for lp in loops}
    outs = {lp: _outs(lp, _length(lp, n), k, dt) for lp, (_, _, _, k) in setups.items()}
    for lp, (fn, head, st, _) in setups.items():
        fn(*head, *_fresh(st), *outs[lp])                      # compile / load, touch the pages

    def ns(lp):
        fn, head, st, _ = setups[lp]
        args = _fresh(st)                                      # restored outside the timed region
        t0 = time.perf_counter()
        fn(*head, *args, *outs[lp])
        return (time.perf_counter() - t0) / head[0] * 1e9

    return interleave(loops, rounds, ns, samples=samples)


def decided(summary: dict, equivalence: float = EQUIVALENCE) -> str | None:
    """'different' when the ratio's 95% interval excludes 1, 'equivalent' when it lies within
    1 +- equivalence, None while neither (sample more)."""
    lo, hi = summary["ci95"]
    if hi < 1.0 or lo > 1.0:
        return "different"
    if 1.0 - equivalence <= lo and hi <= 1.0 + equivalence:
        return "equivalent"
    return None


def time_pairs(pairs: dict, summarize, precision: str = "float32", min_rounds=MIN_ROUNDS,
               max_rounds=MAX_ROUNDS) -> dict:
    """{pair: {"ratios": per-round a/b, "decided": 'different' | 'equivalent' | None}} for
    pairs {name: (loop a, loop b)}: every loop of every pair in each round, sampled in
    batches until every pair is decided or max_rounds. summarize(ratios) -> {"ci95": [lo, hi], ...}
    (the claims' ratio_summary: this package imports nothing of the claims)."""
    loops = tuple(dict.fromkeys(x for ab in pairs.values() for x in ab))
    samples = time_loops(loops, min_rounds, precision)
    while True:
        out = {}
        for name, (a, b) in pairs.items():
            r = [x / y for x, y in zip(samples[a], samples[b]) if y > 0]
            out[name] = {"ratios": r, "decided": decided(summarize(r)), "loops": [a, b]}
        rounds = len(samples[loops[0]])
        if all(v["decided"] for v in out.values()) or rounds >= max_rounds:
            return {"pairs": out, "ns_per_pixel": {lp: float(np.median(v)) for lp, v in samples.items()},
                    "rounds": rounds}
        time_loops(loops, BATCH, precision, samples=samples)


# --- setup + loop per span, for the break-even span -----------------------------

SPAN_LENGTHS = (1, 2, 4, 8, 16, 32, 64, 128, 256)
PIXELS_PER_LENGTH = 1 << 15


def span_costs(spans, rounds: int, precision: str = "float32") -> dict:
    """{span: {"setup_ns": [...], "pixel_ns": [...], "break_even": ...}}: per round, each loop's
    time per span of setup + loop over spans of SPAN_LENGTHS, fitted by t(n) = setup + pixel n
    (least squares); the spans' m differ (read from an array, no arithmetic) so no setup is
    hoisted out of the repeat."""
    from . import raster as R
    dt = np.float32 if precision == "float32" else np.float64
    c = np.asarray(K.CONSTANTS, dt)
    rng = np.random.default_rng(0)
    t = {s: {n: [] for n in SPAN_LENGTHS} for s in spans}
    jobs = []
    for n in SPAN_LENGTHS:
        count = PIXELS_PER_LENGTH // n
        m, k, face, L, V, H, LV, i0, di = _inputs(max(n, 2))
        Ms = m + 1e-3 * rng.standard_normal((count, 3))
        for s in spans:
            Mx = Ms + face if s.startswith("reflection_") else Ms
            jobs.append((s, n, count, np.ascontiguousarray(Mx), k))
    args = lambda s, n, count, Mx, k: (K.SPAN_ID[s], count, n, Mx, k, D.FACE, D.L.astype(dt), D.V.astype(dt),  # noqa: E731
                                        D.HB.astype(dt), dt(D.L @ D.V), c, np.zeros(K.STATE, dt),
                                        np.zeros(n, dt), np.zeros(n, dt))
    for job in jobs:
        R.repeat_spans(*args(*job))                            # compile / load

    def ns(i):
        a = args(*jobs[i])
        t0 = time.perf_counter()
        R.repeat_spans(*a)
        return (time.perf_counter() - t0) / jobs[i][2] * 1e9

    for i, v in interleave(range(len(jobs)), rounds, ns).items():
        s, n = jobs[i][:2]
        t[s][n] = v
    out = {}
    x = np.array(SPAN_LENGTHS, float)
    for s in spans:
        fits = [np.polyfit(x, [t[s][n][i] for n in SPAN_LENGTHS], 1) for i in range(rounds)]
        out[s] = {"pixel_ns": [float(f[0]) for f in fits], "setup_ns": [float(f[1]) for f in fits],
                  "span_ns": {str(n): float(np.median(v)) for n, v in t[s].items()}}
    return out


def break_even_rounds(costs: dict, slow_setup: str, fast_setup: str) -> list:
    """Per round: the span length where fast_setup's loop (more setup, less per pixel) pays back."""
    a, b = costs[fast_setup], costs[slow_setup]
    out = []
    for sa, pa, sb, pb in zip(a["setup_ns"], a["pixel_ns"], b["setup_ns"], b["pixel_ns"]):
        saving = pb - pa
        out.append(math.inf if saving <= 0 else max(0.0, (sa - sb) / saving))
    return out


# --- a division against a multiplication (Section 4.2) --------------------------

OP_LOOPS = {"mul latency": ("mul_chain", 1), "div latency": ("div_chain", 1),
            "mul throughput": ("mul_streams", 8), "div throughput": ("div_streams", 8)}
OP_STEPS = 1 << 16


def time_operations(rounds: int) -> dict:
    """{name: [ns per float32 operation, one per round]}: a dependent chain x = x * a (or / a)
    gives the latency, 8 independent chains the throughput (LLVM may pack those into one
    vector instruction, for the multiplication and the division alike); interleaved rounds."""
    fns = {k: (K.jit(getattr(K, f)), per) for k, (f, per) in OP_LOOPS.items()}
    x, a = np.float32(1.0), np.float32(1.0000001)
    for fn, _ in fns.values():
        fn(4, x, a)

    def ns(k):
        fn, per = fns[k]
        t0 = time.perf_counter()
        fn(OP_STEPS, x, a)
        return (time.perf_counter() - t0) / (OP_STEPS * per) * 1e9

    return interleave(fns, rounds, ns)
