"""Operations per pixel of the engine's own inner loops, counted while they run.

`ops_per_pixel(loop, ...)` runs the kernels.py function (the code numba
compiles for the engine) on Counted numbers for one directional light and an
infinite viewer, the paper's setting. The state values are arbitrary: the
count depends only on the path the loop takes (spec, blinn).
"""

from __future__ import annotations

import numpy as np

from . import kernels as K


def _a(*v):
    return np.array(v, float)


def _args(loop, spec, blinn):
    c = np.asarray(K.CONSTANTS, float)
    one = _a(0.9)
    if loop is K.duff_span:
        return (spec, blinn, c, one, _a(0.01), 1.0, 0.01, 0.001, 0.5, 0.01, _a(0.8), _a(0.01), _a(0.2))
    if loop is K.duff_eq33_span:
        return (c, one, _a(0.01), 1.0, 0.01, 0.001, 0.5, 0.01, _a(0.2))
    if loop is K.duff_eq17_span:
        return (c, one, _a(0.01), 1.0, 0.01, 0.001, _a(0.5), _a(0.01), _a(0.001))
    if loop is K.hybrid_span:
        return (spec, blinn, c, one, _a(0.01), _a(0.5), _a(0.01), _a(0.5), _a(0.01), _a(0.001),
                1.0, 0.01, 0.001)
    if loop is K.reflection_span:
        return (spec, blinn, c, one, _a(0.01), _a(0.001), 4.0, 0.01, 0.001, 1.0, 0.01, 0.001,
                _a(1.0), _a(0.01), _a(0.001), _a(0.2))
    if loop is K.reflection_fastrv_span:
        return (c, one, _a(0.01), _a(0.001), 4.0, 0.01, 0.001, _a(0.5), _a(0.01), _a(0.001),
                1.0, 0.01, 0.001)
    if loop is K.equal_angle_span:
        return (spec, blinn, c, 1.99, one, _a(0.89), 1.0, 0.99, _a(0.8), _a(0.79), _a(0.2))
    if loop is K.taylor_span:
        return (spec, one, _a(0.01), _a(0.001), _a(0.8), _a(0.01), _a(0.001))
    raise ValueError(loop)


def ops_per_pixel(loop, spec=True, blinn=False, n=16) -> dict:
    """{adds, subs, muls, divs, sqrts} per pixel of `loop` over an n-pixel span, one light."""
    ops, _ = K.count_ops(loop, n, _args(loop, spec, blinn))
    return ops


# The paper's ten stated counts: (what, loop, spec, blinn, stated), Sections 1.2, 3, 4, 4.2, 4.3.
PAPER_STATED = (
    ("Duff diffuse (Eq. 3-8)", K.duff_span, False, False, dict(adds=3, divs=1, sqrts=1)),
    ("Duff + Eq. 34", K.duff_span, True, False, dict(adds=4, subs=1, muls=3, divs=1, sqrts=1)),
    ("Duff + Blinn (N.H)", K.duff_span, True, True, dict(adds=4, muls=2, divs=1, sqrts=1)),
    ("Eq. 17 + Duff", K.duff_eq17_span, True, False, dict(adds=5, divs=2, sqrts=1)),
    ("Eq. 33", K.duff_eq33_span, True, False, dict(adds=4, subs=1, muls=1, divs=2, sqrts=1)),
    ("hybrid highlight (Eq. 18-26) + diffuse", K.hybrid_span, True, False, dict(adds=5, divs=1)),
    ("reflection diffuse (Eq. 28-32)", K.reflection_span, False, False, dict(adds=4, divs=1)),
    ("reflection + Blinn", K.reflection_span, True, True, dict(adds=6, muls=2, divs=1)),
    ("reflection + fast R.V", K.reflection_fastrv_span, True, False, dict(adds=8, divs=2)),
    ("reflection + Eq. 34", K.reflection_span, True, False, dict(adds=6, subs=1, muls=3, divs=1)),
)


def full(d: dict) -> dict:
    return {k: d.get(k, 0) for k in ("adds", "subs", "muls", "divs", "sqrts")}


def vector_ops_per_pixel(surface, spec=True, blinn=False, n=16) -> dict:
    """The same for kernels.vector_span (N advanced as a vector, L and V per pixel:
    here one directional light and an infinite viewer, so only N' and the dot
    products are counted) for the surface id (kernels.PHONG, ...)."""
    c = np.asarray(K.CONSTANTS, float)
    z13, z3 = np.zeros((1, 3)), np.zeros(1)
    N, dN = _a(0.1, 0.2, 0.9), _a(0.01, -0.01, 0.0)
    nf = _a(0.0, 0.0, 1.0)
    args = (surface, spec, blinn, False, False, c, N, dN, nf, _a(0.0, 0.0, 1.0), _a(0, 0, 0.0),
            _a(0, 0, 0.0), 1, np.array([[0.3, 0.4, 0.866]]), 0, z13, z13, np.zeros(1, np.int64), z13,
            z13, z3, z3, z13, False, False, False, z13, _a(0.5), _a(0.01))
    ops, _ = K.count_ops(K.vector_span, n, args, outputs=4, pass_nl=False)
    return ops
