"""Every method on the GPU against its own formula in float64 (reference.py).

For each method x light (directional; point and spot, each with and without
attenuation; all three together on a torus) x viewer (infinite, local) x
highlight (phong, blinn) x vectors (exact, reflect, reflect-literal where a
light or view vector is interpolated), the rendered float32 image equals
reference.reference_image with the same Options within TOL over covered
pixels away from triangle edges.

Tolerance TOL = 1e-4 (absolute, linear RGB of order 1). The GPU and the
reference see the same float32 inputs and the same barycentrics (the
G-buffer), so they differ only by float32 rounding in the shader: ~30-60
roundings of eps = 6e-8, amplified by the highlight's power (d(x^n) = n x^(n-1)
dx, n = 40: a 1e-6 error in R.V becomes <= 4e-5). Measured on llvmpipe:
<= 2e-5 (reflection, whose Eq. 29 has the longest chain), 7e-6 for phong. A wrong
formula (a missing normalization, a swapped vector, the wrong wrap axis) moves
pixels by 1e-3 .. 1e-1 (see the controls at the bottom), so 1e-4 separates
the two by an order of magnitude each way.

Edges are excluded (reference.edge_mask: any pixel whose 3x3 neighbourhood
holds another triangle or background): reflection's face normal n and the
reflect mode's per-triangle scale k are discontinuous there by design, so a
pixel centre a hair from an edge is ill-conditioned for every method.
"""

from __future__ import annotations

import numpy as np
import pytest
from helpers import scene_toml

from pyrender_app.shading import reference as ref
from pyrender_app.shading.options import Options
from pyrender_app.shading.methods import HIGHLIGHTS, NAMES, VECTOR_MODES
from pyrender_app.gl.renderer import Renderer
from pyrender_app.scene.scene import parse_scene

TOL = 1e-4
W, H = 96, 72

_LIGHTS = {
    "directional": ['type = "directional"\ndirection = [-0.4, -0.6, -1.0]\nintensity = 0.9'],
    "point": ['type = "point"\nposition = [1.5, 1.5, 2.0]\ncolor = [1.0, 0.9, 0.8]'],
    "point-atten": ['type = "point"\nposition = [1.5, 1.5, 2.0]\nattenuation = [1.0, 0.2, 0.1]'],
    "spot": ['type = "spot"\nposition = [1.5, 1.5, 2.0]\ndirection = [-1.5, -1.5, -2.0]\nexponent = 5.0'],
    "spot-atten": ['type = "spot"\nposition = [1.5, 1.5, 2.0]\ndirection = [-1.5, -1.5, -2.0]\n'
                   'exponent = 5.0\nattenuation = [0.5, 0.3, 0.05]\nintensity = 1.5'],
}
_LIGHTS["all"] = _LIGHTS["directional"] + _LIGHTS["point-atten"] + [
    'type = "spot"\nposition = [-1.5, 1.0, 2.5]\ndirection = [1.5, -1.0, -2.5]\nexponent = 8.0\n'
    'attenuation = [1.0, 0.1, 0.05]\ncolor = [0.6, 0.8, 1.0]']

ICOSPHERE = 'primitive = "icosphere"\nsubdivisions = 1'
TORUS = 'primitive = "torus"\nmajor_radius = 0.8\nminor_radius = 0.4\nmajor_sections = 10\nminor_sections = 6'


def scene_text(light: str, viewer: str, ka=0.05, kd=0.7, mesh=None) -> str:
    return scene_toml(mesh or (TORUS if light == "all" else ICOSPHERE), _LIGHTS[light],
                      {"color": [0.8, 0.5, 0.3], "specular_color": [1.0, 0.9, 0.8], "ka": ka, "kd": kd,
                       "ks": 0.5, "shininess": 40.0},
                      {"position": [0.3, 0.5, 3.0], "target": [0.0, 0.0, 0.0], "width": W, "height": H,
                       "viewer": viewer})


SCENES = [(light, viewer) for light in _LIGHTS for viewer in ("infinite", "local")]


def vector_modes(light, viewer):
    """Interpolated light or view vectors exist: every mode; else only the default."""
    return VECTOR_MODES if (light != "directional" or viewer == "local") else (None,)


CASES = [(light, viewer, method, hl, vec)
         for light, viewer in SCENES
         for method in NAMES
         for hl in HIGHLIGHTS
         for vec in vector_modes(light, viewer)]


class Bench:
    """One Renderer + G-buffer per scene, and each reference image once."""

    def __init__(self, ctx):
        self.ctx, self.items, self.refs = ctx, {}, {}

    def get(self, key, text):
        if key not in self.items:
            s = parse_scene(text, f"<{key}>")
            r = Renderer(self.ctx)
            tri, bary = r.gbuffer(s)
            interior = (tri >= 0) & ~ref.edge_mask(tri)
            self.items[key] = (r, s, (tri, bary), interior)
        return self.items[key]

    def reference(self, key, options):
        if (key, options) not in self.refs:
            r, s, gbuf, _ = self.items[key]
            self.refs[key, options] = ref.reference_image(r, s, options, gbuf)
        return self.refs[key, options]

    def release(self):
        for r, _, _, _ in self.items.values():
            r.release()


@pytest.fixture(scope="module")
def bench(ctx):
    b = Bench(ctx)
    yield b
    b.release()


def _check(img, want, interior, what):
    assert np.array_equal(img[..., 3], want[..., 3]), f"{what}: coverage differs from the G-buffer's"
    err = np.abs(img[..., :3].astype(np.float64) - want[..., :3])[interior]
    assert np.isfinite(err).all(), what
    assert err.max() <= TOL, f"{what}: max |GPU - float64| = {err.max():.3g} > {TOL}"


@pytest.mark.parametrize("light,viewer,method,highlight,vectors", CASES,
                         ids=[f"{l}-{v}-{m}-{h}-{x or 'default'}" for l, v, m, h, x in CASES])
def test_method_matches_its_own_float64_formula(bench, light, viewer, method, highlight, vectors):
    key = (light, viewer)
    r, s, gbuf, interior = bench.get(key, scene_text(light, viewer))
    # most of the picture is away from edges: the comparison is not vacuous
    assert interior.sum() > 0.25 * (gbuf[0] >= 0).sum() > 500
    options = Options(method, vectors, highlight)
    img = r.render(s, options)
    _check(img, bench.reference(key, options), interior, f"{method} {options}")
    if method == "duff":
        # duff is exact: it equals float64 phong (with the same light/view vectors) entirely
        _check(img, bench.reference(key, Options("phong", vectors, highlight)), interior, "duff vs phong")


HYBRID_CASES = [(light, viewer, hl, vec)
              for light, viewer in SCENES
              for hl in HIGHLIGHTS
              for vec in vector_modes(light, viewer)]


@pytest.mark.parametrize("light,viewer,highlight,vectors", HYBRID_CASES,
                         ids=[f"{l}-{v}-{h}-{x or 'default'}" for l, v, h, x in HYBRID_CASES])
def test_hybrid_specular_equals_float64_phong(bench, light, viewer, highlight, vectors):
    """ka = kd = 0 leaves only hybrid's per-fragment specular: it is float64 Phong's."""
    key = (light, viewer, "specular only")
    r, s, gbuf, interior = bench.get(key, scene_text(light, viewer, ka=0.0, kd=0.0))
    img = r.render(s, Options("hybrid", vectors, highlight))
    phong = bench.reference(key, Options("phong", vectors, highlight))
    assert phong[..., :3][interior].max() > 0.2   # there is a highlight to compare
    _check(img, phong, interior, f"hybrid specular {highlight} {vectors}")


# --- controls: the approximations are not Phong, so the tests above can fail ---

APPROX_MARGIN = {
    # max |method - float64 phong| (clamped RGB) on 80 triangles must exceed this: about a
    # third of the measured value (gouraud 0.47, hybrid 0.031, reflection 0.012,
    # newton 0.22, unnormalized 0.47) and still 40x TOL
    "gouraud": 0.15, "hybrid": 0.01, "reflection": 0.004, "newton": 0.07, "unnormalized": 0.15,
}


@pytest.mark.parametrize("method", list(APPROX_MARGIN))
def test_approximations_differ_from_phong_on_a_coarse_mesh(bench, method):
    key = ("directional", "infinite")
    r, s, gbuf, interior = bench.get(key, scene_text(*key))
    img = np.clip(r.render(s, Options(method)), 0.0, 1.0)
    phong = np.clip(bench.reference(key, Options("phong")), 0.0, 1.0)
    err = np.abs(img[..., :3] - phong[..., :3])[interior].max()
    assert err > APPROX_MARGIN[method], f"{method} is within {err:.3g} of phong on 80 triangles"


@pytest.mark.parametrize("vectors", ["reflect", "reflect-literal"])
def test_reflect_vectors_differ_from_exact(bench, vectors):
    """The wraps of Eq. 36-38 are approximations; the paper's literal unscaled form
    (|F - P| ~ 2.5 here, so S + L is far from halfway) is the worse one."""
    key = ("spot", "local")
    r, s, gbuf, interior = bench.get(key, scene_text(*key))
    exact = bench.reference(key, Options("phong", "exact"))
    errs = {v: np.abs(bench.reference(key, Options("phong", v))[..., :3] - exact[..., :3])[interior].max()
            for v in ("reflect", "reflect-literal")}
    assert errs[vectors] > 3e-3                            # measured 0.010 and 0.086
    assert errs["reflect-literal"] > 3 * errs["reflect"]
