"""float32 drift of the span recurrences: the same compiled setup and loop in float32 and float64.

One span from N1 to N2 (about 60 degrees apart, unit) over n pixels under one
directional light, viewed from the mirror direction of its middle pixel (so
the highlight peaks, R.V = 1, on the span), set up in float64 by the loop's
own setup (kernels.py, as the raster calls it) and run by the compiled loop in
both precisions; the drift is max |f32 - f64| of the diffuse value and of the
highlight base, and of the highlight after the power (shininess 40 and
10000). `restart` runs the span in pieces of that many pixels, each set up
afresh from float64 (the remedy). Equal-angle's recurrence drifts whatever the
span, so the engine always runs it in pieces (engine.equal_angle_restart, by
shininess): `engine_pieces` measures it so.
"""

from __future__ import annotations

import numpy as np

from ..shading.surfaces import pow01
from ..scanline import kernels as K

N1 = np.array([0.0, 0.6, 0.8])
N2 = np.array([0.7, -0.1, 0.7071067811865476])
L = np.array([0.3, 0.4, 0.866]) / np.linalg.norm([0.3, 0.4, 0.866])
FACE = (N1 + N2) / np.linalg.norm(N1 + N2)     # the span's face normal n (reflection's axis)
V = 2.0 * FACE * (FACE @ L) - L                # the mirror direction at the span's middle: R.V = 1 there
HB = (L + V) / np.linalg.norm(L + V)
I0, DI = 0.2, 0.5                              # hybrid's vertex intensity: 0.2 to 0.7 along the span
KINDS = ("duff_eq34_span", "hybrid_span", "reflection_eq34_span", "equal_angle_span")


def run_span(span, n, dt, restart=0):
    """(diffuse value, highlight base) along the span, in dtype dt."""
    setup, loop = K.jit(K.SETUP_OF[span]), K.jit(getattr(K, span))
    c = np.asarray(K.CONSTANTS, dt)
    kN = (N2 - N1) / (n - 1)
    di = DI / (n - 1)
    dv, sb = np.zeros(n, dt), np.zeros(n, dt)
    st = np.zeros(K.STATE, dt)
    step = restart or n
    for x0 in range(0, n, step):
        m = N1 + kN * x0 + (FACE if K.LOOP_OF[span].h_slot else 0.0)
        cnt = min(step, n - x0)
        setup(cnt, m, kN, FACE, L, V, HB, float(L @ V), I0 + di * x0, di, st)
        loop(cnt, st, c, dv[x0:], sb[x0:])
    return dv.astype(np.float64), sb.astype(np.float64)


def drift(kind, n, shininess=(40.0, 10000.0), restart=0) -> dict:
    """max |f32 - f64| along an n-pixel span: before the power (N'.L, R.V) and after."""
    d32, s32 = run_span(kind, n, np.float32, restart)
    d64, s64 = run_span(kind, n, np.float64, restart)
    out = {"n": n, "NL": float(np.abs(d32 - d64).max()), "RV": float(np.abs(s32 - s64).max())}
    for e in shininess:
        p32 = pow01(s32, e)                                   # the engines' pow
        p64 = pow01(s64, e)
        out[f"pow{e:g}"] = float(np.abs(p32 - p64).max())
    return out


def table(lengths=(256, 1024, 4096, 16384), kinds=KINDS, restart=0):
    return [dict(kind=k, **drift(k, n, restart=restart)) for k in kinds for n in lengths]


def engine_pieces(lengths=(256, 1024, 4096, 16384), shininess=(40.0, 10000.0)):
    """Equal-angle as the engine runs it: per span length, the drift before and after the
    power with the pieces the engine takes at each shininess (K: pixels per piece)."""
    from ..scanline.engine import equal_angle_restart

    rows = []
    for n in lengths:
        row = {"kind": "equal_angle_span", "n": n}
        for e in shininess:
            K = equal_angle_restart(e)
            d = drift("equal_angle_span", n, shininess=(e,), restart=K)
            row.update({f"K{e:g}": K, f"NL{e:g}": d["NL"], f"RV{e:g}": d["RV"], f"pow{e:g}": d[f"pow{e:g}"]})
        rows.append(row)
    return rows
