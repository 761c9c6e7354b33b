"""The operation counter: the engine's own loops and passes, run on Counted numbers.

The paper loops (scanline/kernels.py) and the frame's vector passes
(scanline/passes.py) are plain functions that numba compiles for the frames;
`counting(f)` is the same code object with its module's sqrt and pow rebound
to counting versions and every function it calls counting too, run on Counted
numbers (object arrays for its arrays and scratch), so what is counted is the
code the frames run and the loop timer times. pow is not counted: the paper
leaves it out (Section 1). `span_ops(span)` counts a paper loop per pixel,
`setup_ops(span)` the setup the raster calls before it, `vector_ops` the
vector passes per pixel. The paper's setting: one directional light, an
infinite viewer; the values are a span of drift.py's (any span would do: a
count depends only on the code, which has no data-dependent arithmetic).
"""

from __future__ import annotations

import math
import types

import numpy as np

from ..scanline import kernels as K
from ..scanline.records import VectorSpan
from ..shading.methods import OPS
from .counted import Counted, Ops, csqrt


def _power(b, e):
    """pow on a Counted base, not counted (the paper leaves pow out, Section 1)."""
    return Counted(math.pow(float(b), float(e)), b.ops)


def counting(f):
    """The same code object as `f` (a function or a numba dispatcher: its Python), with sqrt
    and pow counting, and every function of its module and compiled function it calls counting too."""
    f = getattr(f, "py_func", f)
    g = dict(f.__globals__)
    for name in f.__code__.co_names:
        v = g.get(name)
        if hasattr(v, "py_func") or isinstance(v, types.FunctionType) and v.__module__ == f.__module__:
            g[name] = counting(v)
    g["sqrt"] = csqrt
    g["power"] = _power
    return types.FunctionType(f.__code__, g, f.__name__, f.__defaults__, f.__closure__)


def counted(a, ops):
    """a float or float array as Counted numbers sharing `ops` (arrays become object arrays)."""
    if isinstance(a, np.ndarray) and a.dtype.kind == "f":
        o = np.empty(a.shape, object)
        for idx in np.ndindex(a.shape):
            o[idx] = Counted(float(a[idx]), ops)
        return o
    if isinstance(a, (float, np.floating)):
        return Counted(float(a), ops)
    return a


def full(d: dict) -> dict:
    return {k: d.get(k, 0) for k in OPS}


def count_span(span, n, st, c=K.CONSTANTS):
    """Run a loop for n pixels on Counted state `st`; (ops per pixel, dv, sb)."""
    ops = Ops()
    dv, sb = np.empty(n, object), np.empty(n, object)
    counting(span)(n, counted(np.asarray(st, float), ops), counted(np.asarray(c, float), ops), dv, sb)
    return ops.per_pixel(n), dv, sb


def count_setup(setup, n, m, k, face, L, V, Hb, LV, i0=0.0, di=0.0):
    """Run a setup on Counted inputs; (ops, the state it stores)."""
    ops = Ops()
    st = np.zeros(K.STATE, object)
    args = [counted(np.asarray(a, float) if not np.isscalar(a) else float(a), ops)
            for a in (m, k, face, L, V, Hb, LV, i0, di)]
    counting(setup)(n, *args, st)
    return full(ops.__dict__), st


def span_inputs(n: int = 16):
    """(m, k, face, L, V, Hb, LV, i0, di) of drift.py's span over n pixels, float64."""
    from . import drift as D
    kN = (D.N2 - D.N1) / (n - 1)
    face = D.FACE
    H = (D.L + D.V) / np.linalg.norm(D.L + D.V)
    return D.N1, kN, face, D.L, D.V, H, float(D.L @ D.V), D.I0, D.DI / (n - 1)


def _slot(span: str, m, face):
    """What the N slot holds at the span's first pixel: H = n + N for a loop whose table entry
    says so (Eq. 28), else N."""
    return m + face if K.LOOP_OF[span].h_slot else m


def paper_state(span: str, n: int, dt=float):
    """The state kernels.`span`'s own setup stores for drift.py's n-pixel span (the slot holds
    H = n + N for a loop whose table entry says so, Eq. 28), in dtype dt."""
    m, k, face, L, V, H, LV, i0, di = span_inputs(n)
    st = np.zeros(K.STATE, dt)
    K.SETUP_OF[span](n, _slot(span, m, face), k, face, L, V, H, LV, i0, di, st)
    return st


def setup_ops(span: str, n: int = 16) -> dict:
    """Operations the setup of kernels.`span` takes for one span (m and k given)."""
    m, k, face, L, V, H, LV, i0, di = span_inputs(n)
    ops, _ = count_setup(K.SETUP_OF[span], n, _slot(span, m, face), k, face, L, V, H, LV, i0, di)
    return ops


def span_ops(span: str, n: int = 16) -> dict:
    """Operations per pixel of kernels.`span` over an n-pixel span, one light."""
    ops, _, _ = count_span(getattr(K, span), n, paper_state(span, n))
    return full(ops)


def vector_inputs(dt, surface=K.PHONG, spec=True, blinn=False, wrapv=False, local=False, *, N, dN,
                  nf=(0.0, 0.0, 1.0), vdir=(0.0, 0.0, 1.0), EP=(0.0, 0.0, 0.0), dEP=(0.0, 0.0, 0.0),
                  Ldir=(), FP=(), dFP=(), spot=(), S=(), axis=(), kpos=(), sexp=(), att=(),
                  useatt=False, prevl=False, idf=(0.0,), didf=(0.0,)) -> VectorSpan:
    """passes.vector_passes' span record from values given by name, for the lab (the counter,
    the timer, the tests): vectors as triples, one row per light (directional Ldir,
    positional FP), an empty sequence one zero row (numba wants one); arrays in dtype dt,
    fresh copies (the passes advance FP, axis and idf in place)."""
    vec = lambda x: np.array(x, dt).reshape(3)                                  # noqa: E731
    rows = lambda x: np.array(x, dt).reshape(-1, 3) if len(x) else np.zeros((1, 3), dt)   # noqa: E731
    vals = lambda x: np.array(x, dt).reshape(-1) if len(x) else np.zeros(1, dt)          # noqa: E731
    return VectorSpan(meth=surface, spec=spec, blinn=blinn, wrapv=wrapv, local=local, useatt=useatt, prevl=prevl,
                      ndir=len(Ldir), npos=len(FP), c=np.asarray(K.CONSTANTS, dt), N=vec(N), dN=vec(dN), nf=vec(nf),
                      vdir=vec(vdir), EP=vec(EP), dEP=vec(dEP), Ldir=rows(Ldir), FP=rows(FP), dFP=rows(dFP),
                      spot=np.array(spot, np.int64).reshape(-1) if len(spot) else np.zeros(1, np.int64),
                      S=rows(S), axis=rows(axis), kpos=vals(kpos), sexp=vals(sexp), att=rows(att),
                      idf=vals(idf), didf=vals(didf))


def vector_outputs(v: VectorSpan, n: int, dt) -> tuple:
    """(dv, sb, fac, sc) for the passes over n pixels of v's lights, in dtype dt (object: Counted)."""
    from ..scanline.passes import ROWS
    nl = max(v.ndir + v.npos, 1)
    make = (lambda shape, one: np.full(shape, one, object)) if dt is object else \
        (lambda shape, one: np.full(shape, one, dt))                           # noqa: E731
    return make((nl, n), 0.0), make((nl, n), 0.0), make((nl, n), 1.0), make((ROWS, n), 0.0)


def count_vector(v: VectorSpan, n: int):
    """Run passes.vector_passes' Python on v (floats made Counted numbers sharing one Ops)
    over n pixels; (operations per pixel, (dv, sb, fac))."""
    from ..scanline.passes import vector_passes
    ops = Ops()
    cv = VectorSpan(*(counted(a, ops) for a in v))
    dv, sb, fac, sc = vector_outputs(v, n, object)
    counting(vector_passes)(n, cv, dv, sb, fac, sc)
    return ops.per_pixel(n), (dv, sb, fac)


def vector_ops(surface, spec=True, blinn=False, n=16) -> dict:
    """Operations per pixel of the frame's vector passes (N advanced as a vector, L and V per
    pixel: here one directional light and an infinite viewer, so only N' and the dot products
    are counted) for the surface id (kernels.PHONG, ...)."""
    v = vector_inputs(float, surface, spec, blinn, N=(0.1, 0.2, 0.9), dN=(0.01, -0.01, 0.0),
                      Ldir=[(0.3, 0.4, 0.866)], idf=[0.5], didf=[0.01])
    ops, _ = count_vector(v, n)
    return full(ops)
