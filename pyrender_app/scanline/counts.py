"""Operations per pixel and per span setup of the engine's own loops, counted while they run.

`span_ops(span)` runs the kernels.py span loop (the code numba compiles for the
engine) on Counted numbers; `setup_ops(span)` runs the setup that the raster,
the drift study and the loop timer call before it, on Counted inputs. The
paper's setting: one directional light, an infinite viewer. The values are a
span of drift.py's (any span would do: a count depends only on the code, which
has no data-dependent arithmetic).
"""

from __future__ import annotations

import numpy as np

from . import kernels as K

OPS = ("adds", "subs", "muls", "divs", "sqrts")


def full(d: dict) -> dict:
    return {k: d.get(k, 0) for k in OPS}


def span_inputs(n: int = 16):
    """(m, k, face, L, V, Hb, LV, i0, di) of drift.py's span over n pixels, float64."""
    from . import drift as D
    kN = (D.N2 - D.N1) / (n - 1)
    face = D.FACE
    H = (D.L + D.V) / np.linalg.norm(D.L + D.V)
    return D.N1, kN, face, D.L, D.V, H, float(D.L @ D.V), D.I0, D.DI / (n - 1)


def _m(span, m, face):
    """A reflection loop's slot holds H = n + N (Eq. 28)."""
    return m + face if span.startswith("reflection_") else m


def setup_ops(span: str, n: int = 16) -> dict:
    """Operations the setup of kernels.`span` takes for one span (m and k given)."""
    m, k, face, L, V, H, LV, i0, di = span_inputs(n)
    ops, _ = K.count_setup(K.SETUP_OF[span], n, _m(span, m, face), k, face, L, V, H, LV, i0, di)
    return full(ops)


def span_ops(span: str, n: int = 16) -> dict:
    """Operations per pixel of kernels.`span` over an n-pixel span, one light."""
    m, k, face, L, V, H, LV, i0, di = span_inputs(n)
    st = np.zeros(K.STATE)
    K.SETUP_OF[span](n, _m(span, m, face), k, face, L, V, H, LV, i0, di, st)
    ops, _, _ = K.count_span(getattr(K, span), n, st)
    return full(ops)


def vector_ops_per_pixel(surface, spec=True, blinn=False, n=16) -> dict:
    """The same for kernels.vector_span (N advanced as a vector, L and V per pixel:
    here one directional light and an infinite viewer, so only N' and the dot
    products are counted) for the surface id (kernels.PHONG, ...)."""
    args = K.vector_span_args(float, surface, spec, blinn, N=(0.1, 0.2, 0.9), dN=(0.01, -0.01, 0.0),
                              Ldir=[(0.3, 0.4, 0.866)], idf=[0.5], didf=[0.01])
    ops, _ = K.count_ops(K.vector_span, n, tuple(args.values()))
    return full(ops)
