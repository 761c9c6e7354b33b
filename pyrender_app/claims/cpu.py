"""Small numba-compiled loops timed on this CPU: what one float32 operation costs, and the
two ways of having F - P along a span (Section 5). None where numba is not installed.

Timing: each loop compiled first, then rounds interleaved, time.perf_counter(). Samples are
short (about a millisecond), so few are hit by another process on a shared machine. A
latency is the fastest round (the work is fixed, so load only adds time); the F - P ratio
is per round, with its spread.
"""

from __future__ import annotations

import time

import numpy as np

from .record import ratio_summary


def _numba():
    try:
        import numba
    except ImportError:
        return None
    return numba


def op_latencies_ns(chain: int = 500_000, rounds: int = 15) -> dict | None:
    """ns per float32 add, mul, div, sqrt in a dependent chain (numba-compiled loop), the
    fastest of `rounds` interleaved rounds. A latency model of a scan-line loop's critical path."""
    numba = _numba()
    if numba is None:
        return None

    @numba.njit(cache=False)
    def add(n, x):
        c = np.float32(1e-7)
        for _ in range(n):
            x = x + c
        return x

    @numba.njit(cache=False)
    def mul(n, x):
        c = np.float32(1.0000001)
        for _ in range(n):
            x = x * c
        return x

    @numba.njit(cache=False)
    def div(n, x):
        c = np.float32(1.0001)
        for _ in range(n):
            x = c / x
        return x

    @numba.njit(cache=False)
    def sqrt(n, x):
        for _ in range(n):
            x = np.sqrt(x + np.float32(1.0)) - np.float32(0.5)
        return x

    @numba.njit(cache=False)
    def add2(n, x):          # the sqrt chain's extra add and subtract, to take off
        c = np.float32(1e-7)
        for _ in range(n):
            x = x + c - c
        return x

    fns = {"adds": add, "muls": mul, "divs": div, "sqrts": sqrt, "_add2": add2}
    x0 = np.float32(1.5)
    for f in fns.values():
        f(10, x0)                                       # compile
    samples = {k: [] for k in fns}
    for _ in range(rounds):
        for k, f in fns.items():
            t = time.perf_counter()
            f(chain, x0)
            samples[k].append(1e9 * (time.perf_counter() - t) / chain)
    med = {k: float(np.min(v)) for k, v in samples.items()}
    med["sqrts"] = max(med["sqrts"] - med.pop("_add2"), 0.0)
    med["subs"] = med["adds"]
    return med




def f_minus_p_ratio(pixels: int = 200_000, rounds: int = 41) -> dict | None:
    """Per-round time of a span loop that advances F - P (3 operations a pixel) over one that
    advances P and forms F - P (6), both writing the vector out; ratio_summary of the two."""
    numba = _numba()
    if numba is None:
        return None

    @numba.njit(cache=False)
    def direct(out, fp0, d):
        x, y, z = fp0[0], fp0[1], fp0[2]
        for i in range(out.shape[0]):
            out[i, 0], out[i, 1], out[i, 2] = x, y, z
            x, y, z = x - d[0], y - d[1], z - d[2]

    @numba.njit(cache=False)
    def subtract(out, F, p0, d):
        x, y, z = p0[0], p0[1], p0[2]
        for i in range(out.shape[0]):
            out[i, 0], out[i, 1], out[i, 2] = F[0] - x, F[1] - y, F[2] - z
            x, y, z = x + d[0], y + d[1], z + d[2]

    f32 = lambda *v: np.array(v, np.float32)  # noqa: E731
    F, P0, dP = f32(1.0, 2.0, 3.0), f32(0.1, 0.2, 0.3), f32(1e-6, 2e-6, 3e-6)
    out = np.empty((pixels, 3), np.float32)
    direct(out[:8], F - P0, dP)
    subtract(out[:8], F, P0, dP)
    a, b = [], []
    for r in range(rounds + 2):
        order = (0, 1) if r % 2 == 0 else (1, 0)
        t = {}
        for k in order:
            t0 = time.perf_counter()
            direct(out, F - P0, dP) if k == 0 else subtract(out, F, P0, dP)
            t[k] = time.perf_counter() - t0
        if r >= 2:
            a.append(t[0])
            b.append(t[1])
    return {"pixels": pixels, "ns_per_pixel": {"interpolate_F_minus_P": 1e9 * float(np.median(a)) / pixels,
                                               "interpolate_P_then_subtract": 1e9 * float(np.median(b)) / pixels},
            "ratio": ratio_summary([x / y for x, y in zip(a, b)])}
