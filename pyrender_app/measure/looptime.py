"""The inner loops alone, timed as controlled pairs, on one thread.

Each paper loop (kernels.py) runs over one long span (drift.py's span from N1
to N2 under one directional light, an infinite viewer), its state set up by
its own setup function and restored before each run, outside the timed
region: what is timed is the per-pixel recurrence and nothing of
rasterization, span setup, pow or the material. Sections 5-6's pairs (one
point light: F - P advanced or formed from P; L normalized or wrapped by Eq.
36, V by Eq. 38; the spot factor by Eq. 37 or normalized) run kernels.py's
minimal experiment loops for them (point_loops.py, POINT_LOOPS: the lab's,
never run by a frame) over the same span length. VECTOR_LOOPS time the frame's
own vector passes (scanline/passes.py, compiled as the raster calls them) over
the same span: the loop a frame runs with point lights or a local viewer.

`time_pairs` runs each pair's two loops adjacent in a round (A B B A, then B A A B),
the pairs' order rotated each round (interleave.py, as every timer here), and keeps
sampling until every pair's ratio is decided (its 95% interval lies within
+-EQUIVALENCE of 1, or excludes 1) or MAX_ROUNDS.
`span_costs` times setup + loop over many spans of each length, for the
break-even span: the same setup code that is counted.
"""

from __future__ import annotations

import math
import time

import numpy as np

from ..interleave import interleave
from ..scanline import kernels as K
from ..scanline.records import RepeatSpans
from . import drift as D
from . import op_chains
from . import point_loops as PL
from .opcount import paper_state, span_inputs

SPAN_PX = 1 << 17          # ~0.3 ms a run at ~2 ns per pixel: timer and call overhead < 1%; every pair's span
MIN_ROUNDS, BATCH, MAX_ROUNDS = 15, 10, 400
EQUIVALENCE = 0.02         # a ratio whose 95% interval lies within 1 +- 2% shows no difference

# Sections 5-6's experiment loops (point_loops.py: point_setup's and spot_setup's loops), minimal,
# state in registers: loop id -> (span function, what its state holds)
FP_LOOP, PSUB_LOOP = "point: F - P advanced, L normalized", "point: P advanced, L = F - P, normalized"
FP_RAW_LOOP, PSUB_RAW_LOOP = "point: F - P advanced, N.L", "point: P advanced, L = F - P, N.L"
NORMALIZE_LOOP, WRAP_LOOP = "point: L = (F - P)/|F - P| (Eq. 35)", "point: L' by Eq. 36 about S"
NORMALIZE_VIEW_LOOP, WRAP_VIEW_LOOP = "view: V = (E - P)/|E - P|", "view: V' by Eq. 38 about v = [0, 0, -1]"
SPOT37_LOOP, SPOT_NORMALIZE_LOOP = "spot: S.L' by Eq. 37, recurrences", "spot: S.L/|L|, recurrences"
POINT_LOOPS = {
    FP_LOOP: ("normalize_span", "light"), PSUB_LOOP: ("normalize_psub_span", "p"),
    FP_RAW_LOOP: ("fp_raw_span", "light"), PSUB_RAW_LOOP: ("psub_raw_span", "p"),
    NORMALIZE_LOOP: ("normalize_span", "light"), WRAP_LOOP: ("wrap_light_span", "light"),
    NORMALIZE_VIEW_LOOP: ("normalize_span", "view"), WRAP_VIEW_LOOP: ("wrap_view_span", "view"),
    SPOT37_LOOP: ("spot_eq37_span", "spot"), SPOT_NORMALIZE_LOOP: ("spot_normalize_span", "spot"),
}


def _paper_args(span, n, dt):
    st = paper_state(span, n, dt)
    return K.jit(getattr(K, span)), (n,), (st, np.asarray(K.CONSTANTS, dt)), _outs(n, 2, dt)


# the frame's vector passes along the point light's span (F_POINT, P0, DP below), phong's N'
# (Eq. 2): loop id -> (the light exact or wrapped (Eq. 36), a local viewer)
VECTOR_EXACT_LOOP, VECTOR_WRAP_LOOP = "vector passes: point light, L by Eq. 35", "vector passes: point light, L' by Eq. 36"
VECTOR_LOOPS = {VECTOR_EXACT_LOOP: False, VECTOR_WRAP_LOOP: True}


def vector_state(loop: str, n: int, dt):
    """A records.VectorSpan of VECTOR_LOOPS' loop over an n-pixel span (opcount.vector_inputs)."""
    from .opcount import vector_inputs
    k = 1.0 / np.linalg.norm(F_POINT - P0)
    N0 = _unit(D.N1)
    return vector_inputs(dt, K.PHONG, True, False, VECTOR_LOOPS[loop], False, N=N0, dN=(D.N2 - D.N1) / n,
                         nf=D.FACE, FP=[k * (F_POINT - P0)], dFP=[-k * DP * (SPAN_PX / n)], spot=[0], S=[D.L],
                         axis=[_unit(F_POINT - P0)], kpos=[k], sexp=[1.0], att=[(1.0, 0.0, 0.0)])


# Section 5's point light along one span: F camera-relative, P from P0 by DP per pixel, L = F - P
# scaled by 1/|F - P0| (as --vectors reflect scales it per triangle: near unit length, so the
# wrap is accurate); S a spot axis 15 degrees off L. The view (Section 6): the paper's axes, the
# viewer looking along +z, so E - P is near v = [0, 0, -1]; E - P scaled by 1/|P0v|.
F_POINT, P0, DP = np.array([0.8, 0.9, 1.2]), np.array([-0.3, 0.1, -1.5]), np.array([4e-6, 1e-6, -2e-6])
P0_VIEW = np.array([0.25, -0.1, 1.6])


def _unit(v):
    return v / np.linalg.norm(v)


def point_state(loop: str, n: int, dt) -> tuple:
    """(span function name, its state) of a POINT_LOOPS loop over an n-pixel span."""
    span, kind = POINT_LOOPS[loop]
    k = 1.0 / np.linalg.norm(F_POINT - P0)
    L0, dL = k * (F_POINT - P0), -k * DP * (SPAN_PX / n)    # the same path over any n
    c, s = math.cos(math.radians(15.0)), math.sin(math.radians(15.0))
    S = _unit(c * _unit(L0) + s * _unit(np.cross(L0, [0.0, 1.0, 0.0])))
    X0, dX, F = {"light": (L0, dL, F_POINT), "spot": (L0, dL, F_POINT), "p": (k * P0, -dL, k * F_POINT),
                 "view": (-P0_VIEW / np.linalg.norm(P0_VIEW), -DP * (SPAN_PX / n) / np.linalg.norm(P0_VIEW),
                          F_POINT)}[kind]
    st = np.zeros(K.STATE)
    (PL.spot_setup if kind == "spot" else PL.point_setup)(n, X0, dX, D.FACE, S, F, st)
    return span, st.astype(dt)


def _args(loop, n, dt):
    """(compiled loop, head arguments, state, outputs) for one span of n pixels."""
    if loop in POINT_LOOPS:
        span, st = point_state(loop, n, dt)
        return K.jit(getattr(PL, span)), (n,), (st, np.asarray(K.CONSTANTS, dt)), _outs(n, 2, dt)
    if loop in VECTOR_LOOPS:
        from ..scanline.passes import vector_passes
        from .opcount import vector_outputs
        v = vector_state(loop, n, dt)
        return vector_passes, (n,), (v,), list(vector_outputs(v, n, dt))
    return _paper_args(loop, n, dt)


def _fresh(state):
    """The state's arrays copied (a loop advances them in place), inside a record too."""
    def copy(s):
        if isinstance(s, tuple):
            return type(s)(*(copy(x) for x in s))
        return s.copy() if isinstance(s, np.ndarray) else s
    return tuple(copy(s) for s in state)


def _outs(n, k, dt):
    return [np.zeros(n, dt) for _ in range(k)]


def _timer(loops, n, dt):
    """ns(loop): one timed run of the loop's compiled function over an n-pixel span, its state
    restored outside the timed region; every loop compiled and run once first."""
    setups = {lp: _args(lp, n, dt) for lp in loops}
    outs = {lp: o for lp, (_, _, _, o) in setups.items()}
    for lp, (fn, head, st, _) in setups.items():
        fn(*head, *_fresh(st), *outs[lp])                      # compile / load, touch the pages

    def ns(lp):
        fn, head, st, _ = setups[lp]
        args = _fresh(st)
        t0 = time.perf_counter()
        fn(*head, *args, *outs[lp])
        return (time.perf_counter() - t0) / head[0] * 1e9
    return ns


def time_loops(loops, rounds: int, precision: str = "float32", n: int = SPAN_PX, samples=None) -> dict:
    """{loop: [ns per pixel, one per round]}: each loop's compiled function over an n-pixel
    span, rounds interleaved with the order rotated; `samples` (the same dict) is extended."""
    dt = np.float32 if precision == "float32" else np.float64
    return interleave(loops, rounds, _timer(loops, n, dt), samples=samples)


def decided(summary: dict, equivalence: float = EQUIVALENCE) -> str | None:
    """'equivalent' when the ratio's 95% interval lies within 1 +- equivalence (checked first: a
    0.4% effect with a tight interval is no difference), 'different' when it excludes 1, None
    while neither (sample more)."""
    if "ci95" not in summary:                                  # too few rounds for a 95% interval
        return None
    lo, hi = summary["ci95"]
    if 1.0 - equivalence <= lo and hi <= 1.0 + equivalence:
        return "equivalent"
    if hi < 1.0 or lo > 1.0:
        return "different"
    return None


def time_pairs(pairs: dict, summarize, precision: str = "float32", min_rounds=MIN_ROUNDS,
               max_rounds=MAX_ROUNDS, n: int = SPAN_PX) -> dict:
    """{pair: {"ratios": per-round a/b, "decided": 'different' | 'equivalent' | None, "loops",
    "span_px"}} for pairs {name: (loop a, loop b)}, sampled in batches until every pair is
    decided or max_rounds. Within a round each pair runs adjacent, A B B A (then B A A B the next
    round: a drift within the four runs falls on both alike), its ratio (A + A)/(B + B); the pairs'
    order rotates from round to round (interleave.py). summarize(ratios) -> {"ci95": [lo, hi], ...}
    (the claims' ratio_summary: this package imports nothing of the claims)."""
    dt = np.float32 if precision == "float32" else np.float64
    loops = tuple(dict.fromkeys(x for ab in pairs.values() for x in ab))
    ns = _timer(loops, n, dt)
    each = {lp: [] for lp in loops}
    runs = dict.fromkeys(pairs, 0)

    def ratio(name):
        a, b = pairs[name]
        flip, runs[name] = runs[name] % 2, runs[name] + 1
        t = {a: 0.0, b: 0.0}
        for lp in ((b, a, a, b) if flip else (a, b, b, a)):
            x = ns(lp)
            t[lp] += x
            each[lp].append(x)
        return t[a] / t[b]

    ratios = interleave(pairs, min_rounds, ratio)
    while True:
        out = {name: {"ratios": r, "decided": decided(summarize(r)), "loops": list(pairs[name]), "span_px": n}
               for name, r in ratios.items()}
        rounds = len(next(iter(ratios.values())))
        if all(v["decided"] for v in out.values()) or rounds >= max_rounds:
            return {"pairs": out, "ns_per_pixel": {lp: float(np.median(v)) for lp, v in each.items()},
                    "rounds": rounds}
        interleave(pairs, BATCH, ratio, samples=ratios)


# --- setup + loop per span, for the break-even span -----------------------------

SPAN_LENGTHS = (1, 2, 4, 8, 16, 32, 64, 128, 256)
PIXELS_PER_LENGTH = 1 << 15


def span_costs(spans, rounds: int, precision: str = "float32") -> dict:
    """{span: {"setup_ns": [...], "pixel_ns": [...], "break_even": ...}}: per round, each loop's
    time per span of setup + loop over spans of SPAN_LENGTHS, fitted by t(n) = setup + pixel n
    (least squares); the spans' m differ (read from an array, no arithmetic) so no setup is
    hoisted out of the repeat."""
    from ..scanline import raster as R
    dt = np.float32 if precision == "float32" else np.float64
    c = np.asarray(K.CONSTANTS, dt)
    rng = np.random.default_rng(0)
    t = {s: {n: [] for n in SPAN_LENGTHS} for s in spans}
    jobs = []
    for n in SPAN_LENGTHS:
        count = PIXELS_PER_LENGTH // n
        m, k, face, L, V, H, LV, i0, di = span_inputs(max(n, 2))
        Ms = m + 1e-3 * rng.standard_normal((count, 3))
        for s in spans:
            Mx = Ms + face if K.LOOP_OF[s].h_slot else Ms
            jobs.append((s, n, count, np.ascontiguousarray(Mx), k))
    args = lambda s, n, count, Mx, k: (K.SPAN_ID[s], count, n, RepeatSpans(  # noqa: E731
        Ms=Mx, k=k, face=D.FACE, L=D.L.astype(dt), V=D.V.astype(dt), Hb=D.HB.astype(dt), LV=dt(D.L @ D.V), c=c,
        st=np.zeros(K.STATE, dt), dv=np.zeros(n, dt), sb=np.zeros(n, dt)))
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

OP_LOOPS = {"mul latency": ("mul_chain", 1), "div latency": ("div_chain", 1), "sqrt latency": ("sqrt_chain", 1),
            "mul throughput": ("mul_streams", 8), "div throughput": ("div_streams", 8),
            "sqrt throughput": ("sqrt_streams", 8)}
OP_STEPS = 1 << 16


def time_operations(rounds: int) -> dict:
    """{name: [ns per float32 operation, one per round]}: a dependent chain x = x * a (or / a,
    or sqrt(x): why a square-root trade may not pay on this CPU) gives the latency, 8 independent chains the throughput (LLVM may pack those into one
    vector instruction, for the multiplication and the division alike); interleaved rounds."""
    fns = {k: (K.jit(getattr(op_chains, f)), per) for k, (f, per) in OP_LOOPS.items()}
    x, a = np.float32(1.0), np.float32(1.0000001)
    for fn, _ in fns.values():
        fn(4, x, a)

    def ns(k):
        fn, per = fns[k]
        t0 = time.perf_counter()
        fn(OP_STEPS, x, a)
        return (time.perf_counter() - t0) / (OP_STEPS * per) * 1e9

    return interleave(fns, rounds, ns)
