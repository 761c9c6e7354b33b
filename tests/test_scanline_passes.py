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


def _run(f, flags, a, n, nl):
    """f (vector_span or vector_passes) on inputs a with flags; (dv, sb, fac)."""
    meth, spec, blinn, wrapv, local, ndir, npos, useatt, prevl = flags
    per_light = {k: a[k][:npos] for k in ("FP", "dFP", "spot", "S", "axis", "kpos", "sexp", "att")}
    args = K.vector_span_args(a["c"].dtype, meth, spec, blinn, wrapv, local, N=a["N"], dN=a["dN"], nf=a["nf"],
                              vdir=a["vdir"], EP=a["EP"], dEP=a["dEP"], Ldir=a["Ldir"][:ndir], useatt=useatt,
                              prevl=prevl, Fp=a["FP"][:npos], idf=a["idf"][:nl], didf=a["didf"][:nl],
                              **per_light)
    out = {o: (np.ones if o == "fac" else np.zeros)((max(nl, 1), n), a["c"].dtype) for o in ("dv", "sb", "fac")}
    if f is P.vector_passes:
        del args["psub"], args["Fp"]
        out["sc"] = np.zeros((P.ROWS, n), a["c"].dtype)
    f(n, **args, **out)
    return out["dv"], out["sb"], out["fac"]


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
            ref = _run(vector_span, flags, a, n, ndir + npos)
            got = _run(P.vector_passes, flags, a, n, ndir + npos)
            for name, r, g in zip(("dv", "sb", "fac"), ref, got):
                assert np.array_equal(r, g, equal_nan=True), (flags, spots, name, np.nanmax(np.abs(r - g)))
            checked += 1
    assert checked == 2 * 2 * 3 * 2 * 3 * 2 * 3               # spec, blinn, wrap x prev, local, lights, att, spots


def test_passes_see_a_changed_operand():
    """The comparison above can fail: a shifted light gives different bits."""
    rng = np.random.default_rng(1)
    a = _inputs(rng, np.float32, 16, 0, 1, (0,))
    flags = (K.PHONG, True, False, False, True, 0, 1, True, False)
    ref = _run(vector_span, flags, a, 16, 1)
    a["FP"] = a["FP"] + np.float32(1e-3)
    got = _run(P.vector_passes, flags, a, 16, 1)
    assert not np.array_equal(ref[1], got[1])


def _fresh_asm(f, *args):
    """f's machine code, compiled afresh (numba does not disassemble cached code)."""
    import numba

    g = numba.njit(**dict(K.FLAGS, cache=False))(f.py_func)
    g(*args)
    return g.inspect_asm(g.signatures[0])


def test_the_per_pixel_passes_compile_to_packed_simd():
    """What makes the passes fast: with no dependence between pixels, the float32 normalize,
    wrap and highlight passes compile to packed square roots and divisions (sqrtps, divps;
    8 lanes with AVX), which the pixel-at-a-time vector_span cannot use."""
    import re

    f32 = np.float32
    n = 64
    x = np.ones((P.ROWS, n), f32)
    c = np.array(K.CONSTANTS, f32)
    a = np.ones(3, f32)
    cases = {"unit": (P.unit, (n, f32(1), f32(1e-30), x[0], x[1], x[2], x[3], x[4], x[5]), ("sqrtps", "divps")),
             "wrap": (P.wrap, (n, c, a, x[0], x[1], x[2], x[3], x[4], x[5], x[6], True), ("divps",)),
             "shade": (P.shade, (n, c, True, True, False, x, x[7], x[8]), ("sqrtps", "divps"))}
    for name, (f, args, ops) in cases.items():
        asm = _fresh_asm(f, *args)
        for op in ops:
            assert re.search(rf"\bv?{op}\b", asm), (name, op)
    # while the pixel-at-a-time loop's square roots stay scalar
    fresh = K.jit(K.vector_span, cache=False)
    one_of_each = _inputs(np.random.default_rng(0), f32, n, 1, 1, (0,))
    _run(fresh, (K.PHONG, True, False, False, True, 1, 1, True, False), one_of_each, n, 2)
    asm = fresh.inspect_asm(fresh.signatures[0])
    assert re.search(r"\bv?sqrtss\b", asm) and not re.search(r"\bv?sqrtps\b", asm)
