"""float32 drift of the span recurrences: the same compiled loop in float32 and float64.

One span from N1 to N2 (about 60 degrees apart, unit) over n pixels under one
directional light, viewed from the mirror direction of its middle pixel (so
the highlight peaks, R.V = 1, on the span), set up in float64 as raster.shade_span does and run by
the compiled inner loops in both precisions; the drift is max |f32 - f64| of
the diffuse value N'.L and of the highlight base R.V, and of the highlight
after the power (shininess 40 and 10000). `restart` runs the span in pieces
of that many pixels, each set up afresh from float64 (the remedy; equal-angle
runs in pieces by default, engine.equal_angle_restart).
"""

from __future__ import annotations

import numpy as np

from . import kernels as K
from . import raster as R

N1 = np.array([0.0, 0.6, 0.8])
N2 = np.array([0.7, -0.1, 0.7071067811865476])
L = np.array([0.3, 0.4, 0.866]) / np.linalg.norm([0.3, 0.4, 0.866])
_mid = (N1 + N2) / np.linalg.norm(N1 + N2)
V = 2.0 * _mid * (_mid @ L) - L     # the mirror direction at the span's middle: R.V = 1 there


def _state(kind, m, k, face, dt):
    """The recurrence state of raster.shade_span for one light, as arrays of dtype dt."""
    Ld, vd = L / np.linalg.norm(L), V
    kk, km, mm = k @ k, k @ m, m @ m
    q = np.array([mm, kk + 2 * km, 2 * kk])
    LV = np.array([Ld @ vd], dt)
    c = np.asarray(K.CONSTANTS, dt)

    def quad(kA, mA, kB, mB, G, kk=kk, km=km, mm=mm):
        a = 2 * kA * kB - G * kk
        b = 2 * (kA * mB + kB * mA) - G * 2 * km
        return np.array([2 * mA * mB - G * mm, a + b, 2 * a])

    if kind == "duff_span":
        return (c, np.array([m @ Ld], dt), np.array([k @ Ld], dt), dt(q[0]), dt(q[1]), dt(q[2]),
                dt(2 * m @ vd), dt(2 * k @ vd), np.zeros(1, dt), np.zeros(1, dt), LV)
    if kind == "hybrid_span":
        u = quad(k @ Ld, m @ Ld, k @ vd, m @ vd, Ld @ vd)
        return (c, np.zeros(1, dt), np.zeros(1, dt), np.array([m @ Ld], dt), np.array([k @ Ld], dt),
                np.array([u[0]], dt), np.array([u[1]], dt), np.array([u[2]], dt), dt(q[0]), dt(q[1]), dt(q[2]))
    # reflection: H = face + N
    p = quad(k @ Ld, m @ Ld, k @ face, m @ face, face @ Ld)
    r = 2 * quad(k @ vd, m @ vd, k @ face, m @ face, face @ vd)
    return (c, np.array([p[0]], dt), np.array([p[1]], dt), np.array([p[2]], dt), dt(q[0]), dt(q[1]),
            dt(q[2]), dt(r[0]), dt(r[1]), dt(r[2]), np.zeros(1, dt), np.zeros(1, dt), np.zeros(1, dt), LV)


def _equal_angle_state(N1, N2, n, dt):
    """equal_angle_span's state from the unit end normals of an n-pixel span, as raster.shade_span
    sets it up: 2cos(t), and each dot product at x = 0 and x = -1 (Chebyshev needs two)."""
    cc, Nm1 = R._slerp_pair(N1, N2, n)
    Hb = (L + V) / np.linalg.norm(L + V)
    arr = lambda v: np.array([v], dt)  # noqa: E731
    return (np.asarray(K.CONSTANTS, dt), dt(cc), arr(N1 @ L), arr(Nm1 @ L), dt(2 * N1 @ V), dt(2 * Nm1 @ V),
            arr(N1 @ Hb), arr(Nm1 @ Hb), np.array([L @ V], dt))


LOOPS = {"duff_span": (R.duff_span, (True, False)), "hybrid_span": (R.hybrid_span, (True, False)),
         "reflection_span": (R.reflection_span, (True, False)),
         "equal_angle_span": (R.equal_angle_span, (True, False))}


def run_span(kind, n, dt, restart=0):
    """(N'.L or hybrid's gate N.L, highlight base) along the span, in dtype dt."""
    face = (N1 + N2) / np.linalg.norm(N1 + N2)
    fn, flags = LOOPS[kind]
    kN = (N2 - N1) / (n - 1)
    dv, gv, sb = (np.zeros((n, 1), dt) for _ in range(3))
    step = restart or n
    for x0 in range(0, n, step):
        m_ = N1 + kN * x0
        cnt = min(step, n - x0)
        if kind == "equal_angle_span":   # each piece steps at equal angles between its own ends
            unit = lambda v: v / np.linalg.norm(v)  # noqa: E731
            st = _equal_angle_state(unit(m_), unit(m_ + kN * (cnt - 1)), cnt, dt)
        elif kind == "reflection_span":
            st = _state(kind, m_ + face, kN, face, dt)
        else:
            st = _state(kind, m_, kN, face, dt)
        d, g, s = dv[x0:], gv[x0:], sb[x0:]
        fn(cnt, 1, *flags, *st, d, g, s)
    return gv[:, 0].astype(np.float64), sb[:, 0].astype(np.float64)


def drift(kind, n, shininess=(40.0, 10000.0), restart=0) -> dict:
    """max |f32 - f64| along an n-pixel span: before the power (N'.L, R.V) and after."""
    g32, s32 = run_span(kind, n, np.float32, restart)
    g64, s64 = run_span(kind, n, np.float64, restart)
    out = {"n": n, "NL": float(np.abs(g32 - g64).max()), "RV": float(np.abs(s32 - s64).max())}
    for e in shininess:
        p32 = np.clip(s32, 1e-30, 1.0) ** e
        p64 = np.clip(s64, 1e-30, 1.0) ** e
        out[f"pow{e:g}"] = float(np.abs(p32 - p64).max())
    return out


def table(lengths=(256, 1024, 4096, 16384), kinds=tuple(LOOPS), restart=0):
    return [dict(kind=k, **drift(k, n, restart=restart)) for k in kinds for n in lengths]
