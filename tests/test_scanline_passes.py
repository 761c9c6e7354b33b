"""The frame's vector passes (scanline/passes.py) against kernels.vector_span, the per-pixel
loop the timer and the counter use: the same arithmetic in the same order, so every output
(N'.L, the highlight's base, the light factor) must be equal bit for bit, NaN included,
for every surface, highlight, viewer, wrap and light mix, in both precisions."""

from __future__ import annotations

import itertools

import numpy as np
import pytest

from pyrender_app.scanline import kernels as K
from pyrender_app.scanline import passes as P

vector_span = K.jit(K.vector_span)
SURFACES = (K.PHONG, K.NEWTON, K.UNNORMALIZED, K.DUFF, K.HYBRID, K.REFLECTION, K.REFLECTION_PREV)
LIGHTS = ((1, 0), (0, 1), (1, 2))     # (directional, positional)


def _inputs(rng, dt, n, ndir, npos, spots):
    def u(*shape, s=1.0):
        return (rng.standard_normal(shape) * s).astype(dt)
    unit = lambda v: (v / np.linalg.norm(v, axis=-1, keepdims=True)).astype(dt)   # noqa: E731
    nl = ndir + npos
    return dict(
        c=np.array(K.CONSTANTS, dt), N=u(3), dN=u(3, s=0.02), nf=unit(u(3)), vdir=unit(u(3)),
        EP=u(3), dEP=u(3, s=0.02), Ldir=unit(u(max(ndir, 1), 3)), FP=u(max(npos, 1), 3),
        dFP=u(max(npos, 1), 3, s=0.02), spot=np.array(spots + (0,) * (max(npos, 1) - len(spots)), np.int64),
        S=unit(u(max(npos, 1), 3)), axis=unit(u(max(npos, 1), 3)),
        kpos=np.abs(u(max(npos, 1))) + dt(0.5), sexp=np.abs(u(max(npos, 1), s=8)) + dt(1),
        att=np.abs(u(max(npos, 1), 3)), idf=u(max(nl, 1)), didf=u(max(nl, 1), s=0.01))


def _run(f, flags, a, n, nl, extra):
    dv = np.zeros((max(nl, 1), n), a["c"].dtype)
    sb = np.zeros_like(dv)
    fac = np.ones_like(dv)
    a = {k: v.copy() for k, v in a.items()}                 # both mutate FP, axis, idf in place
    meth, spec, blinn, wrapv, local, ndir, npos, useatt, prevl = flags
    head = (n, meth, spec, blinn, wrapv, local, a["c"], a["N"], a["dN"], a["nf"], a["vdir"], a["EP"],
            a["dEP"], ndir, a["Ldir"], npos, a["FP"], a["dFP"], a["spot"], a["S"], a["axis"], a["kpos"],
            a["sexp"], a["att"], useatt, prevl)
    f(*head, *extra(a), dv, sb, fac, *([np.zeros((P.ROWS, n), a["c"].dtype)] if f is P.vector_passes else []))
    return dv, sb, fac


@pytest.mark.parametrize("dt", [np.float32, np.float64])
@pytest.mark.parametrize("meth", SURFACES)
def test_passes_equal_vector_span_bit_for_bit(dt, meth):
    rng = np.random.default_rng(meth)
    n = 37
    checked = 0
    for spec, blinn, wrapv, local, (ndir, npos), useatt, prevl in itertools.product(
            (False, True), (False, True), (False, True), (False, True), LIGHTS, (False, True), (False, True)):
        if prevl and not wrapv:
            continue                                       # the engine sets prevl only with wrapped vectors
        for spots in ((0,), (1,), (1, 0)):
            a = _inputs(rng, dt, n, ndir, npos, spots)
            flags = (meth, spec, blinn, wrapv, local, ndir, npos, useatt, prevl)
            ref = _run(vector_span, flags, a, n, ndir + npos, lambda a: (False, a["FP"], a["idf"], a["didf"]))
            got = _run(P.vector_passes, flags, a, n, ndir + npos, lambda a: (a["idf"], a["didf"]))
            for name, r, g in zip(("dv", "sb", "fac"), ref, got):
                assert np.array_equal(r, g, equal_nan=True), (flags, spots, name, np.nanmax(np.abs(r - g)))
            checked += 1
    assert checked == 2 * 2 * 3 * 2 * 3 * 2 * 3               # spec, blinn, wrap x prev, local, lights, att, spots


def test_passes_see_a_changed_operand():
    """The comparison above can fail: a shifted light gives different bits."""
    rng = np.random.default_rng(1)
    a = _inputs(rng, np.float32, 16, 0, 1, (0,))
    flags = (K.PHONG, True, False, False, True, 0, 1, True, False)
    ref = _run(vector_span, flags, a, 16, 1, lambda a: (False, a["FP"], a["idf"], a["didf"]))
    a["FP"] = a["FP"] + np.float32(1e-3)
    got = _run(P.vector_passes, flags, a, 16, 1, lambda a: (a["idf"], a["didf"]))
    assert not np.array_equal(ref[1], got[1])
