"""The inner loops alone, timed: each compiled span loop of the engine run over one long
span (drift.py's span from N1 to N2 under one directional light, infinite viewer), so
what is timed is the per-pixel recurrence and nothing of rasterization, span setup,
pow or the material. Single-threaded (one span is one thread's work in the engine).

Rounds are interleaved (every loop once per round, the order rotated each round), and
the state is set up afresh before each run, outside the timed region.
"""

from __future__ import annotations

import time

import numpy as np

from . import counts as C
from . import drift as D
from . import kernels as K

SPAN_PX = 1 << 17
FP_LOOP, PSUB_LOOP = "vector_span: F - P interpolated", "vector_span: P interpolated, then F - P"          # ~0.3 ms a run at ~2 ns per pixel: timer and call overhead < 1%


def _vector_args(surface, n, dt):
    """vector_span's arguments for one directional light, infinite viewer (counts.py's
    template), N advanced from N1 to N2."""
    c = np.asarray(K.CONSTANTS, dt)
    a = lambda *v: np.array(v, dt)  # noqa: E731
    z13, z3 = np.zeros((1, 3), dt), np.zeros(1, dt)
    return (surface, True, False, False, False, c, a(*D.N1), a(*((D.N2 - D.N1) / (n - 1))), a(0.0, 0.0, 1.0),
            a(*D.V), a(0, 0, 0), a(0, 0, 0), 1, np.array([D.L], dt), 0, z13, z13, np.zeros(1, np.int64), z13,
            z13, z3, z3, z13, False, False, False, z13, a(0.5), a(0.0))


# Section 5's two ways of having F - P, in the engine's vector loop: one point light
# (F camera-relative), an infinite viewer, the span's P running from P0 by dP
F_POINT, P0, DP = np.array([0.8, 0.9, 1.2]), np.array([-0.3, 0.1, -1.5]), np.array([4e-6, 1e-6, -2e-6])


def _point_args(psub, n, dt):
    """vector_span's arguments for one point light: F - P advanced (psub False) or formed
    per pixel from the advanced E - P = -P (psub True)."""
    args = list(_vector_args(K.PHONG, n, dt))
    a = lambda *v: np.array(v, dt)  # noqa: E731
    args[10], args[11] = a(*-P0), a(*-DP)                      # E - P and its step
    args[12], args[13], args[14] = 0, np.zeros((1, 3), dt), 1  # no directional light, one point light
    args[15], args[16] = np.array([F_POINT - P0], dt), np.array([-DP], dt)
    args[17] = np.zeros(1, np.int64)
    args[20] = np.ones(1, dt)                                  # kpos
    args[25], args[26] = psub, np.array([F_POINT], dt)
    return tuple(args)


def _args(loop, n, dt):
    """(compiled loop, head arguments, state, number of outputs) for one span of n pixels."""
    from . import raster as R

    kN = (D.N2 - D.N1) / (n - 1)
    face = (D.N1 + D.N2) / np.linalg.norm(D.N1 + D.N2)
    if loop in ("duff_span", "hybrid_span", "reflection_span"):
        m = D.N1 + face if loop == "reflection_span" else D.N1
        return getattr(R, loop), (n, 1, True, False), D._state(loop, m, kN, face, dt), 3
    if loop == "duff_eq33_span":
        st = D._state("duff_span", D.N1, kN, face, dt)
        return R.duff_eq33_span, (n, 1), st[:8] + st[10:], 3
    if loop == "vector_span":
        return R.vector_span, (n,), _vector_args(K.PHONG, n, dt), 4
    if loop in (FP_LOOP, PSUB_LOOP):
        return R.vector_span, (n,), _point_args(loop == PSUB_LOOP, n, dt), 4
    raise ValueError(loop)


def _fresh(state):
    return tuple(s.copy() if isinstance(s, np.ndarray) else s for s in state)


def time_loops(loops, rounds: int, precision: str = "float32", n: int = SPAN_PX) -> dict:
    """{loop: [ns per pixel, one per round]}: each loop's compiled function over an
    n-pixel span, rounds interleaved with the order rotated."""
    dt = np.float32 if precision == "float32" else np.float64
    setups = {lp: _args(lp, n, dt) for lp in loops}
    outs = {lp: [np.zeros((n, 1), dt) for _ in range(k)] for lp, (_, _, _, k) in setups.items()}
    for lp, (fn, head, st, _) in setups.items():
        fn(*head, *_fresh(st), *outs[lp])                      # compile / load, touch the pages
    samples = {lp: [] for lp in loops}
    order = list(loops)
    for r in range(rounds):
        for lp in order[r % len(order):] + order[:r % len(order)]:
            fn, head, st, _ = setups[lp]
            args = _fresh(st)
            t0 = time.perf_counter()
            fn(*head, *args, *outs[lp])
            samples[lp].append((time.perf_counter() - t0) / n * 1e9)
    return samples


def count(loop) -> dict:
    """Operations per pixel of the same loop, counted (counts.py), phong highlight."""
    if loop == "vector_span":
        return C.full(C.vector_ops_per_pixel(K.PHONG))
    return C.full(C.ops_per_pixel(getattr(K, loop)))
