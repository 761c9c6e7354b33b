"""(x <= 0)^n is 0 at every exponent n > 0: no highlight where R.V < 0 and no spot light
behind a spot, however small the exponent (a floor under pow's base gave TINY^0.01 ~ 0.4),
on the GL engine, the scan-line engine in both precisions and the float64 twin.

The expected colours are Eq. 1 written out here for a flat plane (one unit normal, an
infinite viewer, a directional light: one colour over the whole plane), not the project's
twin, so a shared mistake cannot pass. On such a plane every method's vectors are exact:
all of them must give the formula."""

from __future__ import annotations

import numpy as np
import pytest

import pyrender_app as pa
from pyrender_app.scene import primitives
from pyrender_app.scene.mesh import mesh_from_arrays
from pyrender_app.shading import methods as M
from pyrender_app.shading.options import Options
from pyrender_app.shading.reference import reference_image

C = np.array([0.8, 0.6, 0.4])
KA, KD, KS = 0.05, 0.7, 0.6
L = np.array([1.0, 0.0, 0.2]) / np.hypot(1.0, 0.2)     # toward the light: N.L = 0.196 > 0
# float32 rounding of the unit vectors and dot products: a few ulps of values below 2;
# n^-th powers of a base ~0.7 at n <= 0.1 amplify no rounding
TOL = 2e-5
# taylor's highlight is Blinn's (N'.H_b)^n by its definition (positive where R.V is not)
PHONG_HIGHLIGHT = tuple(m for m in M.ALL_NAMES if m != "taylor")


def _plane_scene(eye, shininess=40.0, lights=None):
    v, f = primitives.plane((6.0, 6.0), (6, 6))
    mesh = mesh_from_arrays(v, f, np.tile([0.0, 0.0, 1.0], (len(v), 1)))
    return pa.Scene(mesh=mesh, material=pa.Material(color=tuple(C), ka=KA, kd=KD, ks=KS, shininess=shininess),
                    lights=lights or [pa.DirectionalLight(direction=tuple(-L))],
                    camera=pa.Camera(position=eye, target=(0.0, 0.0, 0.0), width=48, height=36, fov_y=60.0))


def _eq1(eye, n):
    """ka C + kd C (N.L) + ks (max(R.V, 0))^n, R = 2 N (N.L) - L (Eq. 9), N = +z, V toward the eye."""
    N = np.array([0.0, 0.0, 1.0])
    V = np.asarray(eye, float) / np.linalg.norm(eye)
    NL = N @ L
    RV = (2.0 * N * NL - L) @ V
    return KA * C + KD * C * NL + KS * (max(RV, 0.0) ** n if RV > 0 else 0.0)


def _images(scene, methods):
    """{(engine/precision, method): float (H, W, 4)} on both engines, and the float64 twin's phong."""
    out = {}
    with pa.OffscreenRenderer() as r:
        for m in methods:
            for engine, precision in (("gl", "float32"), ("scanline", "float32"), ("scanline", "float64")):
                if engine in M.get(m).engines:
                    out[f"{engine}/{precision}", m] = r.render(scene, m, engine=engine, precision=precision)
        out["float64 twin", "phong"] = reference_image(r.renderer, r.unit_scene(scene), Options("phong"))
    return out


def _check(images, expected):
    for key, img in images.items():
        covered = img[..., 3] > 0
        assert covered.sum() > 500, key
        err = np.abs(img[covered][:, :3] - expected).max()
        assert np.isfinite(img).all() and err < TOL, (key, err, img[covered][0, :3], expected)


@pytest.mark.parametrize("n", [0.1, 0.01, 0.001])
def test_no_highlight_where_r_dot_v_is_negative_at_any_shininess(n):
    eye = (2.0, 0.0, 3.0)              # on the light's side: R.V = -0.38
    assert (2.0 * L[2] * np.array([0.0, 0.0, 1.0]) - L) @ (np.array(eye) / np.linalg.norm(eye)) < -0.3
    expected = _eq1(eye, n)
    assert np.allclose(expected, KA * C + KD * C * L[2])   # no highlight at all
    _check(_images(_plane_scene(eye, n), PHONG_HIGHLIGHT), expected)


@pytest.mark.parametrize("n", [0.1, 0.001])
def test_the_highlight_of_a_small_exponent_where_r_dot_v_is_positive(n):
    """The other side of the same plane (R.V = +0.71): (R.V)^n is close to 1 and exact."""
    eye = (-2.0, 0.0, 3.0)
    expected = _eq1(eye, n)
    assert expected[0] > KA * C[0] + KD * C[0] * L[2] + 0.5 * KS
    _check(_images(_plane_scene(eye, n), PHONG_HIGHLIGHT), expected)


@pytest.mark.parametrize("exponent", [1.0, 0.01, 1e-6])
def test_a_spot_lights_nothing_behind_it_at_any_exponent(exponent):
    """A spot above the plane shining away from it: S.L < 0 at every point, so Warn's factor
    max(S.L, 0)^exponent is 0 and only the ambient ka C is left."""
    spot = pa.SpotLight(position=(0.0, 0.0, 0.5), direction=(0.0, 0.0, 1.0), exponent=exponent)
    _check(_images(_plane_scene((0.0, 0.0, 3.0), lights=[spot]), ("phong", "gouraud", "hybrid")), KA * C)
