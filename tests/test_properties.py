"""Property tests of the paper's identities, in float64 (reference.py) and in
the GLSL itself (glsl/equations/, run by transform feedback: tests/glsl_eval.py),
and the refinement behaviour of reflection shading.

Tolerances. float64: 1e-12 (a dozen operations on values of order 1, eps
2.2e-16, so ~1e-15 is typical; 1e-12 leaves room for the conditioning of
N/|N| at |N| down to 1e-10). float32 (GLSL): 2e-5 absolute on unit vectors
and dot products bounded by 2: float32 eps is 6e-8, the formulas take ~15
roundings and a cancellation of terms of size <= 2, so errors are a few 1e-7
(measured max 1e-6 over 1e5 random inputs); 2e-5 is "float32 precision" with a margin for drivers
whose inversesqrt and division are a few ulps off, and still 5000x below what
an unnormalized or half-normalized vector would give.
"""

from __future__ import annotations

import numpy as np
import pytest
from helpers import scene_toml
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from glsl_eval import GlslEval
from pyrender_app.shading import reference as ref
from pyrender_app.shading import surfaces as eqs
from pyrender_app.shading.options import Options
from pyrender_app.gl.renderer import Renderer
from pyrender_app.scene.scene import parse_scene

F32_TOL = 2e-5
F64_TOL = 1e-12
BATCH = 64
SETTINGS = settings(max_examples=30, deadline=None)

# --- strategies: batches of vectors ------------------------------------------

_raw = arrays(np.float64, (BATCH, 3), elements=st.floats(-1.0, 1.0))


def _unit_rows(v):
    n = np.linalg.norm(v, axis=1, keepdims=True)
    return np.where(n > 1e-3, v / np.maximum(n, 1e-300), [0.0, 0.0, 1.0])


units = _raw.map(_unit_rows)


def scaled(lo_exp, hi_exp):
    """Unit directions times lengths log-uniform in [10^lo, 10^hi]: vectors of any length."""
    exps = arrays(np.float64, (BATCH, 1), elements=st.floats(lo_exp, hi_exp))
    return st.tuples(units, exps).map(lambda t: t[0] * 10.0 ** t[1])


def _basis_dots(fn, *args):
    """R as a vector from a function that returns R.V: R_i = R.e_i."""
    return np.stack([fn(*args, np.broadcast_to(e, args[0].shape)) for e in np.eye(3)], axis=-1)


# --- Prop. 2.1 in float64 ------------------------------------------------------

@SETTINGS
@given(N=scaled(-10, 10), L=units, V=units)
def test_prop21_float64_R_from_any_length_N_equals_R_from_unit_N(N, L, V):
    """Eq. 10 with N of any length == Eq. 9 with N/|N| (reference.py's functions)."""
    NL, NV, NN, LV = eqs.dot(N, L), eqs.dot(N, V), eqs.dot(N, N), eqs.dot(L, V)
    rv10 = eqs.eq10_rv_unnormalized(NL, NV, NN, LV)
    rv09 = eqs.eq09_reflect_dot(eqs.eq02_normalize(N), L, V)
    np.testing.assert_allclose(rv10, rv09, rtol=0, atol=F64_TOL)
    # the whole vector, not only one dot product: R_i = R.e_i
    R10 = np.stack([eqs.eq10_rv_unnormalized(NL, N[:, i], NN, L[:, i]) for i in range(3)], axis=-1)
    R09 = _basis_dots(lambda Nu, L_, e: eqs.eq09_reflect_dot(Nu, L_, e), eqs.eq02_normalize(N), L)
    np.testing.assert_allclose(R10, R09, rtol=0, atol=F64_TOL)
    np.testing.assert_allclose(np.linalg.norm(R10, axis=1), 1.0, rtol=0, atol=F64_TOL)


# --- the same identities in the GLSL ----------------------------------------

@pytest.fixture(scope="module")
def prop21_glsl(ctx):
    return GlslEval(
        ctx, ["equations/normalize.glsl", "equations/reflect.glsl", "equations/unnormalized_reflect.glsl"],
        inputs={"N": "vec3", "L": "vec3", "V": "vec3"},
        outputs={
            "rv10": ("float", "eq10_rv_unnormalized(dot(N, L), dot(N, V), dot(N, N), dot(L, V))"),
            "rv09": ("float", "eq09_reflect_dot(eq02_normalize(N), L, V)"),
            # R itself by Eq. 10, component i = R.e_i
            "R10": ("vec3", "vec3(eq10_rv_unnormalized(dot(N, L), N.x, dot(N, N), L.x),"
                            "     eq10_rv_unnormalized(dot(N, L), N.y, dot(N, N), L.y),"
                            "     eq10_rv_unnormalized(dot(N, L), N.z, dot(N, N), L.z))"),
        })


@SETTINGS
@given(N=scaled(-6, 6), L=units, V=units)
def test_prop21_glsl_R_from_any_length_N_equals_R_from_unit_N(prop21_glsl, N, L, V):
    out = prop21_glsl(N=N, L=L, V=V)
    # |N| in [1e-6, 1e6]: N.N stays far inside float32's range and above the TINY2 guard
    np.testing.assert_allclose(out["rv10"], out["rv09"], rtol=0, atol=F32_TOL)
    N32, L32, V32 = (a.astype(np.float32).astype(np.float64) for a in (N, L, V))
    exact = eqs.eq09_reflect_dot(eqs.eq02_normalize(N32), L32, V32)
    np.testing.assert_allclose(out["rv10"], exact, rtol=0, atol=F32_TOL)
    np.testing.assert_allclose(np.linalg.norm(out["R10"].astype(np.float64), axis=1), 1.0, rtol=0, atol=F32_TOL)


@pytest.fixture(scope="module")
def eq27_glsl(ctx):
    return GlslEval(
        ctx, ["equations/reflection_shading.glsl"],
        inputs={"H": "vec3", "n": "vec3", "N": "vec3", "X": "vec3"},
        outputs={
            "Nw": ("vec3", "eq27_wrap_normal(H, n, eq27_wrap_factor(H, n))"),
            "Nw_halfway": ("vec3", "eq27_wrap_normal(eq28_halfway(n, N), n, eq27_wrap_factor(eq28_halfway(n, N), n))"),
            "NX29": ("float", "eq29_wrapped_dot(H, n, X, eq27_wrap_factor(H, n))"),
        })


@SETTINGS
@given(H=scaled(-6, 6), n=units, N=units, X=units)
def test_eq27_wrapped_normal_is_unit_for_any_H_not_near_zero(eq27_glsl, H, n, N, X):
    """Reflection's N' (Eq. 27) has unit length for every H with |H| >= 1e-6, in float32."""
    out = eq27_glsl(H=H, n=n, N=N, X=X)
    Nw = out["Nw"].astype(np.float64)
    np.testing.assert_allclose(np.linalg.norm(Nw, axis=1), 1.0, rtol=0, atol=F32_TOL)
    # and it is the float64 Eq. 27 of the same float32 inputs (so not just any unit vector)
    H32, n32, N32, X32 = (a.astype(np.float32).astype(np.float64) for a in (H, n, N, X))
    np.testing.assert_allclose(Nw, eqs.eq27_wrap(H32, n32), rtol=0, atol=F32_TOL)
    # Eq. 29 is N'.X without forming N'
    np.testing.assert_allclose(out["NX29"], eqs.dot(Nw, X32), rtol=0, atol=F32_TOL)
    # H = n + N exactly halfway (|N| = 1, Eq. 28) gives back N itself, away from n + N = 0
    far = np.linalg.norm(n32 + N32, axis=1) > 0.1
    np.testing.assert_allclose(out["Nw_halfway"].astype(np.float64)[far], N32[far], rtol=0, atol=F32_TOL)


@pytest.fixture(scope="module")
def wraps_glsl(ctx):
    return GlslEval(
        ctx, ["equations/wraps.glsl"],
        inputs={"S": "vec3", "L": "vec3"},
        outputs={
            "Lw": ("vec3", "eq36_wrap_light(S + L, S)"),
            "SL37": ("float", "eq37_spot_base(S + L, S)"),
            "SLw": ("float", "dot(S, eq36_wrap_light(S + L, S))"),
            "Vw": ("vec3", "eq38_wrap_view(S + L, S)"),
        })


@SETTINGS
@given(S=units, Ldir=units, Lexp=arrays(np.float64, (BATCH, 1), elements=st.floats(-2, 2)))
def test_eq36_37_38_wraps_give_unit_vectors_and_consistent_spot_base(wraps_glsl, S, Ldir, Lexp):
    """L' (Eq. 36) and V' (Eq. 38) are unit for any unnormalized L (length 0.01..100)
    with S + L not near zero; Eq. 37's S.L' equals S.L' formed from Eq. 36's L'."""
    L = Ldir * 10.0 ** Lexp
    S32, L32 = (a.astype(np.float32).astype(np.float64) for a in (S, L))
    H = S32 + L32
    ok = np.linalg.norm(H, axis=1) > 1e-2 * np.maximum(1.0, np.linalg.norm(L32, axis=1))
    out = wraps_glsl(S=S, L=L)
    Lw, Vw = out["Lw"].astype(np.float64)[ok], out["Vw"].astype(np.float64)[ok]
    np.testing.assert_allclose(np.linalg.norm(Lw, axis=1), 1.0, rtol=0, atol=F32_TOL)
    np.testing.assert_allclose(np.linalg.norm(Vw, axis=1), 1.0, rtol=0, atol=F32_TOL)
    np.testing.assert_allclose(out["SL37"][ok], out["SLw"][ok], rtol=0, atol=F32_TOL)
    np.testing.assert_allclose(out["SL37"][ok], eqs.eq37_spot_base(H, S32)[ok], rtol=0, atol=F32_TOL)
    np.testing.assert_allclose(Lw, eqs.eq27_wrap(H, S32)[ok], rtol=0, atol=F32_TOL)
    # a unit L is its own wrap: H = S + L is then exactly halfway
    unit = np.abs(np.linalg.norm(L32, axis=1) - 1.0) < 1e-6
    np.testing.assert_allclose(Lw[unit[ok]], L32[ok & unit], rtol=0, atol=F32_TOL)


def test_glsl_eval_sees_a_wrong_formula(ctx):
    """The evaluator is live: an unnormalized N (no Eq. 27) is caught by the unit-length check."""
    ev = GlslEval(ctx, [], inputs={"H": "vec3", "n": "vec3"}, outputs={"Np": ("vec3", "H - n")})
    H = np.array([[0.3, 0.2, 1.4], [0.0, 2.0, 0.1]])
    n = np.array([[0.0, 0.0, 1.0], [0.0, 1.0, 0.0]])
    got = ev(H=H, n=n)["Np"]
    np.testing.assert_allclose(got, H - n, rtol=0, atol=1e-6)
    assert np.abs(np.linalg.norm(got, axis=1) - 1.0).max() > 0.1


# --- refinement: reflection's error against Phong shrinks -----------------------

REFINE_SCENES = {
    "directional, infinite viewer": 'type = "directional"\ndirection = [-0.4, -0.6, -1.0]',
    "point light + attenuation, local viewer (reflect vectors)":
        'type = "point"\nposition = [1.5, 1.5, 2.0]\nattenuation = [1.0, 0.1, 0.02]',
}


def _refine_scene(subdivisions, light, viewer):
    return parse_scene(scene_toml(f'primitive = "icosphere"\nsubdivisions = {subdivisions}', [light],
                                  "shininess = 40.0",
                                  f'position = [0.0, 0.0, 3.0]\nwidth = 160\nheight = 120\nviewer = "{viewer}"'))


def refinement_table(ctx, light, viewer):
    """[(subdivisions, triangles, max abs error, RMSE)] of reflection (default vectors)
    against float64 phong, clamped RGB over covered pixels."""
    rows = []
    for k in range(5):
        scene = _refine_scene(k, light, viewer)
        r = Renderer(ctx)
        try:
            gbuf = r.gbuffer(scene)
            covered = gbuf[0] >= 0
            got = np.clip(r.render(scene, Options("reflection"))[..., :3], 0.0, 1.0)
            want = np.clip(ref.reference_image(r, scene, Options("phong"), gbuf)[..., :3], 0.0, 1.0)
        finally:
            r.release()
        d = (got - want)[covered]
        rows.append((k, len(scene.mesh.faces), float(np.abs(d).max()), float(np.sqrt(np.mean(d ** 2)))))
    return rows


@pytest.mark.parametrize("label", list(REFINE_SCENES))
def test_reflection_error_against_phong_shrinks_with_refinement(ctx, label):
    light = REFINE_SCENES[label]
    viewer = "infinite" if "infinite" in label else "local"
    rows = refinement_table(ctx, light, viewer)
    print(f"\nreflection vs float64 phong, icosphere, 160x120, {label}")
    print("subdivisions  triangles  max_abs_error  rmse")
    for k, f, mx, rmse in rows:
        print(f"{k:12d}  {f:9d}  {mx:13.6f}  {rmse:.6f}")
    rmses = [r[3] for r in rows]
    assert all(a > b for a, b in zip(rmses, rmses[1:])), rmses
    # the coarsest mesh is visibly wrong, so the decrease is not rounding noise
    assert rmses[0] > 0.003 and rmses[-1] < rmses[0] / 20
    if viewer == "infinite":
        # only N' is approximated here, and its worst pixel improves at every level too
        maxes = [r[2] for r in rows]
        assert all(a > b for a, b in zip(maxes, maxes[1:])), maxes
