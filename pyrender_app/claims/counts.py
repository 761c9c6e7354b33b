"""Operation counts: the paper's ten stated per-pixel counts, what our counted
recurrences measure of them, the per-span setup counts, and this CPU's cost
of each operation (for the break-even span).

The counted recurrences are pyrender_app/scanline/algebra.py's (four of the ten
loops) and the Gouraud intensity here; the scan-line engine counts all of them on its own
loops (provider.measure_scanline) and its counts take precedence; a loop neither counts is
reported as not measured.
This is the one module of the package that imports the scan-line code.
"""

from __future__ import annotations

import numpy as np

from .. import methods as M

OPS = ("adds", "subs", "muls", "divs", "sqrts")


def _c(adds=0, subs=0, muls=0, divs=0, sqrts=0) -> dict:
    return {"adds": adds, "subs": subs, "muls": muls, "divs": divs, "sqrts": sqrts}


# The paper's per-pixel inner-loop counts (section, what it computes, counts): its ten
# shading loops, and the Gouraud intensity that hybrid shading adds.
PAPER_LOOPS = {
    "duff-diffuse": ("1.2", "Duff's N.L/|N| (Eq. 3-8)", _c(adds=3, divs=1, sqrts=1)),
    "duff-blinn": ("4.2", "Duff + Blinn's N.H, 1/sqrt(q) shared", _c(adds=4, muls=2, divs=1, sqrts=1)),
    M.DUFF_EQ17.name: ("4.2", "Duff + the hybrid's fast R.V (Eq. 17)", _c(adds=5, divs=2, sqrts=1)),
    M.DUFF_EQ33.name: ("4.2", "Duff + R.V by Eq. 33", _c(adds=4, subs=1, muls=1, divs=2, sqrts=1)),
    "duff-eq34": ("4.2", "Duff + R.V by Eq. 34", _c(adds=4, subs=1, muls=3, divs=1, sqrts=1)),
    "hybrid-specular": ("3", "hybrid's R.V without a square root (Eq. 23-26)", _c(adds=4, divs=1)),
    "hybrid-diffuse": ("3", "hybrid's Gouraud diffuse: an interpolated intensity", _c(adds=1)),
    "reflection-diffuse": ("4", "reflection's N'.L (Eq. 30-32)", _c(adds=4, divs=1)),
    "reflection-blinn": ("4.3", "reflection + N.H by Eq. 29", _c(adds=6, muls=2, divs=1)),
    "reflection-eq17": ("4.3", "reflection + the hybrid's fast R.V", _c(adds=8, divs=2)),
    "reflection-eq34": ("4.3", "reflection + R.V by Eq. 34", _c(adds=6, subs=1, muls=3, divs=1)),
}
CLAIM_LOOPS = {
    "duff-op-count": ("duff-diffuse", "duff-blinn", M.DUFF_EQ17.name, M.DUFF_EQ33.name, "duff-eq34"),
    "hybrid-op-count": ("hybrid-specular", "hybrid-diffuse"),
    "reflection-op-count": ("reflection-diffuse", "reflection-blinn", "reflection-eq17", "reflection-eq34"),
}


def our_recurrences() -> dict:
    """{loop id: per-pixel counts} of the loops pyrender_app/scanline/algebra.py runs, counted
    along an 8-pixel span (counts do not depend on the span's data)."""
    from .. import scanline as S

    N1, N2, L, n = (0.0, 0.6, 0.8), (0.6, 0.0, 0.8), (0.0, 0.0, 1.0), 8
    face = np.add(N1, N2) / np.linalg.norm(np.add(N1, N2))
    runs = {"duff-diffuse": lambda: S.duff_diffuse(N1, N2, L, n),
            "duff-eq34": lambda: S.duff_with_highlight(N1, N2, L, n),
            "hybrid-specular": lambda: S.hybrid_highlight(N1, N2, L, n),
            "reflection-diffuse": lambda: S.reflection_diffuse(N1, N2, face, L, n),
            "hybrid-diffuse": lambda: _gouraud_intensity(0.2, 0.9, n)}
    return {k: {op: int(round(v)) for op, v in run()[1].items()} for k, run in runs.items()}


def _gouraud_intensity(i1: float, i2: float, n: int):
    """Gouraud's diffuse intensity along a span: I += dI (Section 3)."""
    from ..scanline import Counted, Ops

    ops, di = Ops(), (i2 - i1) / n
    value, out = Counted(i1, ops), []
    for _ in range(n + 1):
        out.append(value.v)
        value = value + di
    return np.array(out), ops.per_pixel(n + 1)


def inner_counts(provider: dict | None) -> dict:
    """{loop id: counts or None}: the engine's counts where it gives them, else ours, else None."""
    ours = our_recurrences()
    theirs = (provider or {}).get("op_counts", {})
    return {k: theirs.get(k, ours.get(k)) for k in PAPER_LOOPS}


# --- Section 5: interpolating F - P ---------------------------------------------

def f_minus_p_counts(pixels: int = 8) -> dict:
    """Operations per pixel of the two ways to have F - P along a span, counted while they run."""
    from ..scanline import Counted, Ops

    F, P0, dP = (1.0, 2.0, 3.0), (0.1, 0.2, 0.3), (0.01, 0.02, 0.03)
    FP0 = [f - p for f, p in zip(F, P0)]
    a, b = Ops(), Ops()
    fp = [Counted(x, a) for x in FP0]
    p = [Counted(x, b) for x in P0]
    for _ in range(pixels):
        fp = [c - d for c, d in zip(fp, dP)]                  # F - P advanced: 3 per pixel
        p = [c + d for c, d in zip(p, dP)]                    # P advanced ...
        _ = [f - c for f, c in zip(F, p)]                     # ... then F - P formed: 3 more
    return {"interpolate_F_minus_P": a.per_pixel(pixels), "interpolate_P_then_subtract": b.per_pixel(pixels)}


# --- per-span setup, counted as it runs ----------------------------------------

class _V:
    """A 3-vector of scanline.Counted numbers."""

    def __init__(self, xs):
        self.xs = list(xs)

    def __sub__(self, o):
        return _V(a - b for a, b in zip(self.xs, o.xs))

    def __mul__(self, s):
        return _V(a * s for a in self.xs)

    def dot(self, o):
        a, b, c = (x * y for x, y in zip(self.xs, o.xs))
        return a + b + c


def _vec(ops, v):
    from ..scanline import Counted
    return _V(Counted(float(x), ops) for x in v)


def setup_counts() -> dict:
    """Operations one span's setup takes before its first pixel, for Duff (Eq. 3-8) and
    reflection (Eq. 30-32), written as scanline/algebra.py sets them up. Span ends N1, N2
    (reflection: H1 = n + N1, H2 = n + N2, interpolated along the edges by Eq. 28, so
    they cost nothing here) and the span length come from the edge walk; 1/length is
    one division; n.L (G, Eq. 32) is per triangle, not per span, and not counted."""
    from ..scanline import Counted, Ops

    N1, N2, L, face = (0.0, 0.6, 0.8), (0.6, 0.0, 0.8), (0.0, 0.0, 1.0), (0.0, 0.3, 0.95)
    out = {}

    d = Ops()
    inv = 1 / Counted(8.0, d)
    k, m, Lv = (_vec(d, N2) - _vec(d, N1)) * inv, _vec(d, N1), _vec(d, L)
    A, B = k.dot(Lv), m.dot(Lv)                     # Eq. 3
    C, D, E = k.dot(k), 2 * k.dot(m), m.dot(m)      # Eq. 4
    _ = (C + D, 2 * C)                              # dq0, d2q
    out["duff-diffuse"] = {op: getattr(d, op) for op in OPS}

    r = Ops()
    inv = 1 / Counted(8.0, r)
    k, m, Lv, nv = (_vec(r, N2) - _vec(r, N1)) * inv, _vec(r, N1), _vec(r, L), _vec(r, face)
    A1, B1, A2, B2 = k.dot(Lv), m.dot(Lv), k.dot(nv), m.dot(nv)
    A, B, C = 2 * A1 * A2, 2 * (A1 * B2 + A2 * B1), 2 * B1 * B2     # Eq. 30
    D, E, F = k.dot(k), 2 * k.dot(m), m.dot(m)                       # Eq. 31
    G = 0.5                                                          # Eq. 32, per triangle
    a, b, _c0 = A - G * D, B - G * E, C - G * F
    _ = (a + b, 2 * a, D + E, 2 * D)                                 # dp0, d2p, dq0, d2q
    out["reflection-diffuse"] = {op: getattr(r, op) for op in OPS}
    return out


def cost(counts: dict, ns: dict) -> float:
    return float(sum(counts.get(op, 0) * ns[op] for op in OPS))
