"""The paper's scan-line recurrences (pyrender_app/scanline.py): their values equal
direct evaluation of the same formulas, and their measured per-pixel operation
counts equal the counts the paper states (Sections 1.2, 3, 4, 4.2)."""

import numpy as np
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from pyrender_app import surfaces as ref
from pyrender_app import scanline as S

# Forward differences accumulate rounding: after n steps of a quadratic the
# error is ~n^2 * 1e-16 relative to the largest term; n <= 64 keeps it far
# below 1e-9, while any wrong coefficient in Eq. 22/30 is off by O(1).
RTOL = 1e-9

unit = st.tuples(*[st.floats(-1, 1)] * 3).map(np.array).filter(lambda v: np.linalg.norm(v) > 0.1) \
    .map(lambda v: v / np.linalg.norm(v))


def _N(N1, N2, n):
    x = np.arange(n + 1)[:, None] / n
    return N1 + (N2 - N1) * x          # N = kx + m along the scan line


def _nearby(N1, N2):
    # the paper's setting: neighbouring vertex normals, less than 90 degrees apart
    return N1 @ N2 > 0.0


@settings(max_examples=60, deadline=None)
@given(unit, unit, unit, st.integers(1, 64))
def test_duff_recurrence_is_eq5(N1, N2, L, n):
    assume(_nearby(N1, N2))
    values, ops = S.duff_diffuse(N1, N2, L, n)
    N = _N(N1, N2, n)
    np.testing.assert_allclose(values, (N @ L) / np.linalg.norm(N, axis=1), rtol=RTOL, atol=1e-12)
    assert ops == S.PAPER_COUNTS["duff_diffuse"]


@settings(max_examples=60, deadline=None)
@given(unit, unit, unit, st.integers(1, 64))
def test_duff_highlight_recurrence_is_eq34(N1, N2, L, n):
    assume(_nearby(N1, N2))
    values, ops = S.duff_with_highlight(N1, N2, L, n)
    N = _N(N1, N2, n)
    V = np.array([0.0, 0.0, -1.0])
    Nu = N / np.linalg.norm(N, axis=1, keepdims=True)
    np.testing.assert_allclose(values[:, 0], Nu @ L, rtol=RTOL, atol=1e-12)
    np.testing.assert_allclose(values[:, 1], ref.eq09_reflect_dot(Nu, np.broadcast_to(L, N.shape), V),
                               rtol=RTOL, atol=1e-12)
    assert ops == S.PAPER_COUNTS["duff_with_highlight"]


@settings(max_examples=60, deadline=None)
@given(unit, unit, unit, st.integers(1, 64))
def test_hybrid_recurrence_is_eq17_without_a_square_root(N1, N2, L, n):
    assume(_nearby(N1, N2))
    values, ops = S.hybrid_highlight(N1, N2, L, n)
    N = _N(N1, N2, n)
    V = np.array([0.0, 0.0, -1.0])
    direct = ref.eq10_rv_unnormalized(N @ L, N @ V, np.einsum("ij,ij->i", N, N), L @ V)
    np.testing.assert_allclose(values, direct, rtol=RTOL, atol=1e-12)
    assert ops == S.PAPER_COUNTS["hybrid_highlight"]


@settings(max_examples=60, deadline=None)
@given(unit, unit, unit, st.integers(1, 64))
def test_reflection_recurrence_is_eq29(N1, N2, L, n):
    assume(_nearby(N1, N2))
    n_face = (N1 + N2) / np.linalg.norm(N1 + N2)   # a face normal between the two
    values, ops = S.reflection_diffuse(N1, N2, n_face, L, n)
    H = n_face + _N(N1, N2, n)                     # Eq. 28
    direct = ref.eq29_wrapped_dot(H, np.broadcast_to(n_face, H.shape), np.broadcast_to(L, H.shape))
    np.testing.assert_allclose(values, direct, rtol=RTOL, atol=1e-12)
    assert ops == S.PAPER_COUNTS["reflection_diffuse"]


def test_counted_numbers_count_each_operation():
    ops = S.Ops()
    a, b = S.Counted(2.0, ops), S.Counted(8.0, ops)
    r = 1 - (a + b) * a / S.csqrt(b)
    assert abs(r.v - (1 - 20 / 8 ** 0.5)) < 1e-15
    assert ops == S.Ops(adds=1, subs=1, muls=1, divs=1, sqrts=1)


def test_methods_command_shows_the_measured_recurrence_counts():
    from pyrender_app.methods import describe
    out = describe()
    assert "Eq. 3-8 (diffuse), run in float64 (scanline/algebra.py): 3 adds, 1 divs, 1 sqrts per pixel" in out
    assert "Eq. 34 (highlight), run in float64 (scanline/algebra.py): 4 adds, 1 subs, 3 muls, 1 divs, 1 sqrts" in out
    assert "Eq. 18-26 (highlight), run in float64 (scanline/algebra.py): 4 adds, 1 divs per pixel" in out
    assert "Eq. 28-32 (diffuse), run in float64 (scanline/algebra.py): 4 adds, 1 divs per pixel" in out
