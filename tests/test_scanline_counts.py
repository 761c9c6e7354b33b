"""The engine's inner loops (pyrender_app/scanline/kernels.py), counted while they run:
per-pixel operations equal the paper's ten stated counts, the counted code is
the compiled code, float32 state stays float32 when compiled, and float32
drift along a span stays within the bound docs/benchmarks.md states."""

from __future__ import annotations

import re

import numpy as np
import pytest

from pyrender_app.scanline import counts as C
from pyrender_app.scanline import kernels as K


@pytest.mark.parametrize("what,loop,spec,blinn,stated", C.PAPER_STATED, ids=[p[0] for p in C.PAPER_STATED])
def test_counted_ops_per_pixel_equal_the_papers(what, loop, spec, blinn, stated):
    got = C.ops_per_pixel(loop, spec, blinn)
    if loop is K.hybrid_span:
        # The paper's 4 adds + 1 div (Eq. 23-26) and 1 add (the interpolated diffuse
        # intensity) leave out the gate "spec only where N.L > 0" (docs/scene-format.md,
        # the lighting formula), which needs N.L itself: one more recurrence, 1 add. Without it the counts are the paper's.
        assert got == C.full(dict(stated, adds=stated["adds"] + 1))
    else:
        assert got == C.full(stated)


def test_counting_runs_the_code_numba_compiles():
    # the counted function is the compiled one's own code object, with sqrt rebound
    from pyrender_app.scanline import raster as R
    for name in ("duff_span", "reflection_span", "hybrid_span"):
        compiled = getattr(R, name)
        assert compiled.py_func.__code__ is getattr(K, name).__code__
        assert K.counting(getattr(K, name)).__code__ is compiled.py_func.__code__


def test_counted_and_compiled_loops_compute_the_same_values():
    from pyrender_app.scanline import drift as D
    from pyrender_app.scanline import raster as R
    n = 32
    st = D._state("reflection_span", D.N1 + D.N1, (D.N2 - D.N1) / (n - 1), D.N1, np.float64)
    args = [a.copy() if isinstance(a, np.ndarray) else a for a in st]   # the loops advance arrays in place
    outs = [np.zeros((n, 1)) for _ in range(3)]
    R.reflection_span(n, 1, True, False, *st, *outs)
    _, counted = K.count_ops(K.reflection_span, n, (True, False, *args))
    for a, b in zip(outs, counted):
        np.testing.assert_allclose(a, np.vectorize(lambda v: float(v))(b), rtol=0, atol=1e-15)


def _ir(kind, blinn):
    import numba

    from pyrender_app.scanline import drift as D
    f = getattr(K, kind)
    fresh = numba.njit(f)               # not cached: a cached function has no IR to inspect
    st = D._state(kind, D.N1, (D.N2 - D.N1) / 63, D.N1, np.float32)
    fresh(64, 1, True, blinn, *st, *[np.zeros((64, 1), np.float32) for _ in range(3)])
    return fresh.inspect_llvm(fresh.signatures[0])


@pytest.mark.parametrize("kind", ["duff_span", "hybrid_span", "reflection_span"])
def test_float32_state_compiles_to_float32_arithmetic(kind):
    # numba promotes float32 with a Python float literal to float64; the loops take
    # their constants from an array of the state's dtype, so none may appear
    ir = _ir(kind, blinn=False)
    assert len(re.findall(r"f(add|sub|mul|div) float ", ir)) > 10
    assert not re.findall(r"f(add|sub|mul|div) double ", ir)
    assert "fpext" not in ir


# docs/benchmarks.md (float32 drift): on a 4096-px span through a highlight peak,
# max |f32 - f64| of N'.L and R.V stays below 2e-4 without restarts; restarting
# every 256 px keeps spans of any length below 2e-5.
@pytest.mark.parametrize("kind", ["duff_span", "hybrid_span", "reflection_span"])
def test_float32_drift_within_the_documented_bound(kind):
    from pyrender_app.scanline import drift as D
    long = D.drift(kind, 4096, shininess=())
    assert max(long["NL"], long["RV"]) < 2e-4
    fixed = D.drift(kind, 16384, shininess=(), restart=256)
    assert max(fixed["NL"], fixed["RV"]) < 2e-5
    assert long["NL"] + long["RV"] > 0          # float32 does differ: the measurement is live


def test_vector_loop_normalizes_once_per_pixel_and_the_wraps_not_at_all():
    # one directional light, infinite viewer: phong and duff take the one square root
    # of Eq. 2 per pixel; reflection, reflection-prev (Eq. 27) and newton take none
    for surface in (K.PHONG, K.DUFF):
        ops = C.vector_ops_per_pixel(surface)
        assert ops["sqrts"] == 1 and ops["divs"] == 1
    for surface in (K.REFLECTION, K.REFLECTION_PREV, K.HYBRID, K.NEWTON):
        assert C.vector_ops_per_pixel(surface)["sqrts"] == 0
    assert C.vector_ops_per_pixel(K.REFLECTION_PREV)["adds"] == C.vector_ops_per_pixel(K.REFLECTION)["adds"] + 3


def test_float32_vector_loop_compiles_to_float32_arithmetic():
    # the loop of point/spot lights and a local viewer: powf and sqrtf, never double
    import numba
    c = np.asarray(K.CONSTANTS, np.float32)

    def f32(*v, shape=None):
        a = np.array(v, np.float32)
        return a.reshape(shape) if shape else a

    z13 = np.zeros((1, 3), np.float32)
    args = (K.PHONG, True, False, True, True, c, f32(0.1, 0.2, 0.9), f32(0.01, -0.01, 0), f32(0, 0, 1.0),
            f32(0, 0, 1.0), f32(0.1, 0.1, 1), f32(0.01, 0, 0), 1, f32(0.3, 0.4, 0.866, shape=(1, 3)), 1,
            f32(1, 1, 1, shape=(1, 3)), z13, np.ones(1, np.int64), f32(0, 0, 1, shape=(1, 3)),
            f32(0, 0, 1, shape=(1, 3)), f32(1.0), f32(8.0), f32(1, 0.1, 0.1, shape=(1, 3)), True, False,
            True, f32(1, 1, 1, shape=(1, 3)), f32(0.5, 0.5), f32(0, 0))      # psub on: its adds too
    fresh = numba.njit(K.vector_span)
    fresh(16, *args, *[np.zeros((16, 2), np.float32) for _ in range(4)])
    ir = fresh.inspect_llvm(fresh.signatures[0])
    assert len(re.findall(r"f(add|sub|mul|div) float ", ir)) > 50
    assert not re.findall(r"f(add|sub|mul|div) double ", ir) and "fpext" not in ir
    assert "@llvm.pow.f32" in ir and "@sqrtf" in ir
