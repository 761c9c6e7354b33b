"""The scan-line engine's paper loops (pyrender_app/scanline/kernels.py), each its setup
then its span loop, run as written in float64 Python: their values equal direct
evaluation of the formula each loop stands for, and their counted per-pixel
operations equal the counts the paper states (Sections 1.2, 3, 4, 4.2, 4.3)."""

import numpy as np
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from pyrender_app.shading import methods as M
from pyrender_app.shading import surfaces as ref
from pyrender_app.measure import opcount as C
from pyrender_app.scanline import kernels as K

# Forward differences accumulate rounding: after n steps of a quadratic the
# error is ~n^2 * 1e-16 relative to the largest term; n <= 64 keeps it far
# below 1e-9, while any wrong coefficient in Eq. 22/30 is off by O(1).
RTOL = 1e-9
GATE_MARGIN = 1e-12   # |N.L| below this: the recurrence's sign may differ from the exact one's

unit = st.tuples(*[st.floats(-1, 1)] * 3).map(np.array).filter(lambda v: np.linalg.norm(v) > 0.1) \
    .map(lambda v: v / np.linalg.norm(v))


def _run(loop, N1, N2, L, V, n, face=None):
    """dv, sb of LOOPS[loop] along the span N1 (x = 0) .. N2 (x = n - 1), float64 Python."""
    span = M.LOOPS[loop].span
    k, m = (N2 - N1) / (n - 1), N1
    face = face if face is not None else (N1 + N2) / np.linalg.norm(N1 + N2)
    Hb = (L + V) / np.linalg.norm(L + V)
    st_ = np.zeros(K.STATE)
    K.SETUP_OF[span](n, m + face if M.LOOPS[loop].h_slot else m, k, face, L, V, Hb, L @ V, 0.3, 0.01, st_)
    dv, sb = np.zeros(n), np.zeros(n)
    getattr(K, span)(n, st_, np.asarray(K.CONSTANTS), dv, sb)
    N = N1 + np.arange(n)[:, None] * k
    return dv, sb, N, face, Hb


def _case(N1, N2, L, V, n):
    # the paper's setting: neighbouring vertex normals (less than 90 degrees apart), a lit span
    return N1 @ N2 > 0.0 and n >= 2 and np.linalg.norm(L + V) > 0.1


def _close(a, b):
    np.testing.assert_allclose(a, b, rtol=RTOL, atol=1e-10)


@settings(max_examples=40, deadline=None)
@given(unit, unit, unit, unit, st.integers(2, 64))
def test_duff_loops_are_eq5_and_their_highlights(N1, N2, L, V, n):
    assume(_case(N1, N2, L, V, n))
    for loop in ("duff-diffuse", "duff-eq34", "duff-eq33", "duff-eq17", "duff-blinn"):
        dv, sb, N, _, Hb = _run(loop, N1, N2, L, V, n)
        Nu = N / np.linalg.norm(N, axis=1, keepdims=True)
        _close(dv, Nu @ L)                                              # Eq. 5
        if loop == "duff-blinn":
            _close(sb, Nu @ Hb)
        elif loop != "duff-diffuse":                                    # Eq. 33, 34, 17 = Eq. 9's R.V
            _close(sb, ref.eq09_reflect_dot(Nu, np.broadcast_to(L, N.shape), V))


@settings(max_examples=40, deadline=None)
@given(unit, unit, unit, unit, st.integers(2, 64))
def test_hybrid_loop_is_eq10_without_a_square_root_gated_by_n_dot_l(N1, N2, L, V, n):
    assume(_case(N1, N2, L, V, n))
    dv, sb, N, _, _ = _run("hybrid", N1, N2, L, V, n)
    _close(dv, 0.3 + 0.01 * np.arange(n))                              # Gouraud's interpolated intensity
    nl = N @ L
    rv = ref.eq10_rv_unnormalized(nl, N @ V, np.einsum("ij,ij->i", N, N), L @ V)
    # The loop gates on its recurrence's N.L, which carries rounding of ~n * 1e-16: where the exact
    # N.L is that close to 0 the two gates may disagree (R.V is O(1) there), so those pixels are
    # left out; anywhere else a wrong gate or a wrong Eq. 10 is off by O(1).
    clear = np.abs(nl) > GATE_MARGIN
    _close(sb[clear], np.where(nl > 0, rv, 0.0)[clear])


@settings(max_examples=40, deadline=None)
@given(unit, unit, unit, unit, st.integers(2, 64))
def test_reflection_loops_are_eq29_and_their_highlights(N1, N2, L, V, n):
    assume(_case(N1, N2, L, V, n))
    for loop in ("reflection-diffuse", "reflection-eq34", "reflection-blinn", "reflection-eq17"):
        dv, sb, N, face, Hb = _run(loop, N1, N2, L, V, n)
        H = face + N                                                    # Eq. 28
        f = np.broadcast_to(face, H.shape)
        _close(dv, ref.eq29_wrapped_dot(H, f, np.broadcast_to(L, H.shape)))
        Nw = ref.eq27_wrap(H, f)
        if loop == "reflection-eq34":
            _close(sb, ref.eq09_reflect_dot(Nw, np.broadcast_to(L, N.shape), V))
        elif loop == "reflection-blinn":
            _close(sb, ref.eq29_wrapped_dot(H, f, np.broadcast_to(Hb, H.shape)))
        elif loop == "reflection-eq17":                                 # Eq. 10 on N = H - n
            _close(sb, ref.eq10_rv_unnormalized(N @ L, N @ V, np.einsum("ij,ij->i", N, N), L @ V))


@settings(max_examples=20, deadline=None)
@given(unit, unit, unit, unit, st.integers(2, 64))
def test_vector_phong_loop_normalizes_n_per_pixel(N1, N2, L, V, n):
    assume(_case(N1, N2, L, V, n))
    dv, sb, N, _, _ = _run("phong-vector", N1, N2, L, V, n)
    Nu = N / np.linalg.norm(N, axis=1, keepdims=True)
    _close(dv, Nu @ L)
    _close(sb, ref.eq09_reflect_dot(Nu, np.broadcast_to(L, N.shape), V))


def test_counted_ops_per_pixel_equal_the_papers():
    stated = {k: p for k, p in M.LOOPS.items() if p.paper}
    assert len(stated) == 11                # the paper's ten loops and Gouraud's intensity
    for loop, p in stated.items():
        got = C.span_ops(p.span)
        expect = {op: p.paper[op] + p.unstated.get(op, 0) for op in M.OPS}
        assert got == expect, loop
    # the one thing the paper's count leaves out: hybrid's gate N.L > 0, one recurrence
    assert M.LOOPS["hybrid"].unstated == {"adds": 1, "subs": 0, "muls": 0, "divs": 0, "sqrts": 0}


def test_counted_numbers_count_each_operation():
    from pyrender_app.measure.counted import Counted, Ops, csqrt
    ops = Ops()
    a, b = Counted(2.0, ops), Counted(8.0, ops)
    r = 1 - (a + b) * a / csqrt(b)
    assert abs(r.v - (1 - 20 / 8 ** 0.5)) < 1e-15
    assert ops == Ops(adds=1, subs=1, muls=1, divs=1, sqrts=1)


def test_methods_command_shows_the_counted_loops_beside_the_papers():
    from pyrender_app.commands.methods import listing
    out = listing()
    assert ("scan-line loop (phong): duff-eq34, Duff + R.V by Eq. 34: the paper's Phong (Fig. 2): counted "
            "4 adds, 1 subs, 3 muls, 1 divs, 1 sqrts per pixel; paper 4 adds, 1 subs, 3 muls, 1 divs, 1 sqrts") in out
    assert "scan-line loop (diffuse): reflection-diffuse, reflection's N'.L (Eq. 30-32): counted 4 adds, 1 divs" in out


def test_the_generated_dispatch_runs_each_table_entry_by_its_number():
    # raster.run_paper_loop is generated from the one table (shading/methods.py LOOPS): branch
    # LOOP_NUMBER[id] runs that entry's own setup and span, nothing else
    from pyrender_app.measure.opcount import span_inputs
    from pyrender_app.scanline import raster as R
    n = 16
    m, k, face, L, V, Hb, LV, i0, di = span_inputs(n)
    c = np.asarray(K.CONSTANTS)
    assert len(K.SPANS) == len(M.LOOPS) and R.dispatch_source(K.SPANS).count("if s == ") == len(M.LOOPS)
    for lid, p in M.LOOPS.items():
        mm = m + face if p.h_slot else m
        got = [np.zeros(n), np.zeros(n)]
        R.run_paper_loop.py_func(K.LOOP_NUMBER[lid], n, mm.copy(), k, face, L, V, Hb, LV, i0, di, np.zeros(K.STATE),
                                 c, *got, True)
        st_ = np.zeros(K.STATE)
        want = [np.zeros(n), np.zeros(n)]
        getattr(K, p.setup)(n, mm.copy(), k, face, L, V, Hb, LV, i0, di, st_)
        getattr(K, p.span)(n, st_, c, *want)
        assert np.array_equal(got[0], want[0]) and np.array_equal(got[1], want[1]), lid
