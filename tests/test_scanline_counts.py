"""The engine's inner loops (pyrender_app/scanline/kernels.py, passes.py) as compiled: the
counted loops compute the compiled loops' values, and their counted operations are
the compiled LLVM IR's (so what is counted is what runs); each timed pair's compiled pixel loops differ
in their instruction mix exactly as the paper's counts differ; float32 state
stays float32 when compiled; float32 drift along a span stays within the bound
docs/benchmarks.md states."""

from __future__ import annotations

import re

import numpy as np
import pytest

from pyrender_app.shading import methods as M
from pyrender_app.measure import opcount as C
from pyrender_app.scanline import kernels as K

# the timed pairs of `claims` (pyrender_app/claims/scanline_claims.py pairs): loop a, loop b
PAIRS = {
    "reflection-faster-than-duff": ("reflection-diffuse", "duff-diffuse"),
    "reflection-faster-than-duff (Eq. 34)": ("reflection-eq34", "duff-eq34"),
    "hybrid-faster-than-phong": ("hybrid", "duff-eq34"),
    "eq34-faster-than-eq33": ("duff-eq34", "duff-eq33"),
    "nh-advantage-small": ("duff-blinn", "duff-eq34"),
}
IR_OP = {"adds": "fadd", "subs": "fsub", "muls": "fmul", "divs": "fdiv", "sqrts": "sqrt"}


def _mix(loop):
    from pyrender_app.measure import mix
    return mix.per_pixel(M.LOOPS[loop].span, M.LOOPS[loop].outputs)


@pytest.mark.parametrize("claim", list(PAIRS))
def test_compiled_pairs_differ_as_the_papers_counts_differ(claim):
    # LLVM's optimized IR of the float32 pixel loops (mix.py): fadd, fsub, fmul, fdiv
    # and square roots per pixel. Each loop's mix is its counted operations (no test
    # or branch added by the compiler: error_model="numpy"), and a pair differs by
    # exactly the paper's difference (hybrid's gate is the same add on both sides'
    # counted and compiled loops, so it is added to the paper's side)
    a, b = PAIRS[claim]
    mix = {x: _mix(x) for x in (a, b)}
    for x in (a, b):
        counted = C.span_ops(M.LOOPS[x].span)
        assert {op: mix[x][IR_OP[op]] for op in C.OPS} == counted, x
    paper = {x: {op: M.LOOPS[x].paper[op] + M.LOOPS[x].unstated.get(op, 0) for op in C.OPS} for x in (a, b)}
    for op in C.OPS:
        assert mix[a][IR_OP[op]] - mix[b][IR_OP[op]] == paper[a][op] - paper[b][op], (claim, op)


# Sections 5-6's pairs (minimal loops, looptime.POINT_LOOPS): a - b per pixel as their docstrings
# and docs/claims.md state them
POINT_PAIR_DIFFERENCE = {
    "fp/p-then-subtract": {"subs": -3}, "fp/p-then-subtract raw": {"subs": -3},
    "wrap/normalize": {"adds": 5, "subs": 3, "muls": 4, "sqrts": -1},
    "wrap-view/normalize": {"adds": 1, "subs": 1, "muls": 1, "sqrts": -1},
    "spot-eq37/normalize": {"subs": 1, "muls": 2, "sqrts": -1},
}


def _point_mix(loop):
    from pyrender_app.measure import looptime as T
    from pyrender_app.measure import mix
    span, st = T.point_state(loop, 64, np.float64)
    from pyrender_app.measure import point_loops as PL
    counted, _, _ = C.count_span(getattr(PL, span), 16, T.point_state(loop, 16, np.float64)[1])
    return mix.per_pixel(span, 1, st=st), C.full(counted)


def test_every_timed_pair_is_covered_by_a_compiled_mix_test():
    from pyrender_app.claims import scanline_claims as SC
    from pyrender_app.measure import looptime as T
    covered = {(M.LOOPS[a].span, M.LOOPS[b].span) for a, b in PAIRS.values()} | {
        (M.LOOPS["hybrid"].span, M.LOOPS["phong-vector"].span)}
    for name, (a, b) in SC.pairs().items():
        assert (a, b) in covered or name in POINT_PAIR_DIFFERENCE and {a, b} <= set(T.POINT_LOOPS), name


@pytest.mark.parametrize("pair", list(POINT_PAIR_DIFFERENCE))
def test_point_light_pairs_compile_to_their_counted_operations_and_differ_only_in_the_claim(pair):
    from pyrender_app.claims import scanline_claims as SC
    a, b = SC.pairs()[pair]
    got = {x: _point_mix(x) for x in (a, b)}
    for x, (mix, counted) in got.items():
        assert {op: mix[IR_OP[op]] for op in C.OPS} == counted, x
        assert mix["fcmp"] == 0 and mix["select"] == 0, x      # no guard, no branch: nothing but the claim
    for op in C.OPS:
        assert got[a][1][op] - got[b][1][op] == POINT_PAIR_DIFFERENCE[pair].get(op, 0), (pair, op)


def test_the_wrap_pair_and_the_vector_phong_pair_differ_where_their_loops_say():
    # hybrid against N normalized per pixel: the square root and the vector work go
    mix = {x: _mix(x) for x in ("hybrid", "phong-vector")}
    assert mix["phong-vector"]["sqrt"] == 1 and mix["hybrid"]["sqrt"] == 0
    assert mix["phong-vector"]["fmul"] - mix["hybrid"]["fmul"] == 14


def test_python_default_error_model_would_add_a_test_per_division():
    # why FLAGS picks error_model="numpy": under numba's default every division gets a
    # zero-divisor compare and branch, which the paper's C loops do not have
    import numba
    from pyrender_app.measure import mix
    src = K.duff_eq33_span
    flags = dict(K.FLAGS, cache=False, error_model="python")
    f = numba.njit(**flags)(src)
    st = np.zeros(K.STATE, np.float32)
    st[2] = 1.0
    z = np.zeros(8, np.float32)
    f(8, st, np.asarray(K.CONSTANTS, np.float32), z, z.copy())
    body = [ls for name, ls in mix._functions(f.inspect_llvm(f.signatures[0])).items()
            if "duff_eq33_span" in name and "cpython" not in name][0]
    loop = "\n".join(ln for ls in mix._loop_blocks(body).values() for ln in ls)
    assert len(re.findall(r"= fcmp ", loop)) > _mix("duff-eq33")["fcmp"]


def test_counted_and_compiled_loops_compute_the_same_values():
    from pyrender_app.measure import drift as D
    n = 32
    for span in ("reflection_eq34_span", "duff_eq34_span", "hybrid_span"):
        dv, sb = D.run_span(span, n, np.float64)
        _, cdv, csb = C.count_span(getattr(K, span), n, C.paper_state(span, n))
        np.testing.assert_allclose(dv, [float(v) for v in cdv], rtol=0, atol=1e-15)
        np.testing.assert_allclose(sb, [float(v) for v in csb], rtol=0, atol=1e-15)


@pytest.mark.parametrize("loop", ["duff-eq34", "hybrid", "reflection-eq34", "phong-vector"])
def test_float32_state_compiles_to_float32_arithmetic(loop):
    # numba promotes float32 with a Python float literal to float64; the loops take
    # their constants from an array of the state's dtype, so none may appear
    from pyrender_app.measure import mix
    ir = mix.ir_of(M.LOOPS[loop].span)
    assert len(re.findall(r"f(add|sub|mul|div) float ", ir)) > 4
    assert not re.findall(r"f(add|sub|mul|div) double ", ir)
    assert "fpext" not in ir


# docs/benchmarks.md (float32 drift): on a 4096-px span through a highlight peak,
# max |f32 - f64| of N'.L and R.V stays below 2e-4 without restarts; restarting
# every 256 px keeps spans of any length below 2e-5.
@pytest.mark.parametrize("kind", ["duff_eq34_span", "hybrid_span", "reflection_eq34_span"])
def test_float32_drift_within_the_documented_bound(kind):
    from pyrender_app.measure import drift as D
    long = D.drift(kind, 4096, shininess=())
    assert max(long["NL"], long["RV"]) < 2e-4
    fixed = D.drift(kind, 16384, shininess=(), restart=256)
    assert max(fixed["NL"], fixed["RV"]) < 2e-5
    assert long["NL"] + long["RV"] > 0          # float32 does differ: the measurement is live


def test_vector_loop_normalizes_once_per_pixel_and_the_wraps_not_at_all():
    # one directional light, infinite viewer: phong and duff take the one square root
    # of Eq. 2 per pixel; reflection, reflection-prev (Eq. 27) and newton take none
    for surface in (K.PHONG, K.DUFF):
        ops = C.vector_ops(surface)
        assert ops["sqrts"] == 1 and ops["divs"] == 1
    for surface in (K.REFLECTION, K.REFLECTION_PREV, K.HYBRID, K.NEWTON):
        assert C.vector_ops(surface)["sqrts"] == 0
    assert C.vector_ops(K.REFLECTION_PREV)["adds"] == C.vector_ops(K.REFLECTION)["adds"] + 3


def test_float32_vector_passes_compile_to_float32_arithmetic():
    # the frame's loop for point/spot lights and a local viewer, every pass it calls compiled
    # afresh for float32 state: powf and square roots in float32, never double
    from pyrender_app.measure import mix
    from pyrender_app.scanline import passes as P
    v = C.vector_inputs(np.float32, K.PHONG, True, False, True, True, N=(0.1, 0.2, 0.9),
                        dN=(0.01, -0.01, 0), EP=(0.1, 0.1, 1), dEP=(0.01, 0, 0), Ldir=[(0.3, 0.4, 0.866)],
                        FP=[(1, 1, 1)], dFP=[(0.01, 0, 0)], spot=[1], S=[(0, 0, 1)], axis=[(0, 0, 1)], kpos=[1.0],
                        sexp=[8.0], att=[(1, 0.1, 0.1)], useatt=True, idf=(0.5, 0.5), didf=(0, 0))
    compiled = {}
    mix.fresh(P.vector_passes, compiled)(16, v, *C.vector_outputs(v, 16, np.float32))
    ir = "\n".join(f.inspect_llvm(f.signatures[0]) for f in compiled.values() if f.signatures)
    assert {"advance", "unit", "wrap", "light_factor", "shade", "vector_passes"} <= set(compiled)
    assert len(re.findall(r"f(add|sub|mul|div) (float|<\d+ x float>) ", ir)) > 50
    assert not re.findall(r"f(add|sub|mul|div) (double|<\d+ x double>) ", ir) and "fpext" not in ir
    assert re.search(r"@llvm\.pow\.f32|@powf", ir) and re.search(r"@llvm\.sqrt\.(v\d+)?f32|@sqrtf", ir)


def test_the_counted_vector_passes_compute_the_compiled_passes_values():
    # the counter runs the passes' own Python: in float64 it gives the compiled passes' numbers
    from pyrender_app.scanline import passes as P
    kw = dict(N=(0.1, 0.2, 0.9), dN=(0.01, -0.01, 0), EP=(0.1, 0.1, 1), dEP=(0.01, 0, 0), Ldir=[(0.3, 0.4, 0.866)],
              FP=[(1, 1, 1)], dFP=[(0.01, 0, -0.01)], spot=[1], S=[(0, 0, 1)], axis=[(0, 0, 1)], kpos=[1.0],
              sexp=[8.0], att=[(1, 0.1, 0.1)], useatt=True, idf=(0.5, 0.5), didf=(0.01, 0.02))
    n = 24
    for surface in (K.PHONG, K.HYBRID, K.REFLECTION_PREV):
        for wrapv in (False, True):
            v = C.vector_inputs(np.float64, surface, True, False, wrapv, True, **kw)
            _, counted = C.count_vector(v, n)
            outs = C.vector_outputs(v, n, np.float64)
            P.vector_passes(n, C.vector_inputs(np.float64, surface, True, False, wrapv, True, **kw), *outs)
            for name, c, x in zip(("dv", "sb", "fac"), counted, outs):
                np.testing.assert_allclose(x, np.vectorize(float)(c), rtol=1e-15, atol=1e-15, err_msg=name)
