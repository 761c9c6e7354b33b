"""Independent float64 evaluation of each method's formula (SPEC 3 and 4).

The GPU supplies only visibility: a G-buffer of triangle id and
perspective-correct barycentrics b. Everything else is computed here in
float64 from the mesh data: P = sum b_i P_i, N = sum b_i N_i, H = n + N, the
light and view vectors, and the method's own formula. The same guards as the
GLSL (glsl/common/guards.glsl) are applied, so hard cases compare too.
"""

from __future__ import annotations

import numpy as np

from . import camera as cam_math
from .features import Options

# The guard constants of glsl/common/guards.glsl (which says which hard case
# needs each); tests/test_hardcases.py holds the two files equal.
TINY2 = 1e-30
TINY_DIST2 = 1e-12
TINY = 1e-30
ATTEN_FLOOR = 1e-6


def dot(a, b):
    return np.einsum("...i,...i->...", a, b)


def safe_rsqrt(x):
    return 1.0 / np.sqrt(np.maximum(x, TINY2))


def safe_inv(x):
    return 1.0 / np.maximum(x, TINY2)


def safe_normalize(v):
    return v * safe_rsqrt(dot(v, v))[..., None]


def pow01(base, e):
    return np.clip(base, TINY, 1.0) ** e


# --- the paper's equations, one function each (as in glsl/equations) -----

def eq02_normalize(N):
    return safe_normalize(N)


def eq09_reflect_dot(Nu, L, V):
    R = 2.0 * Nu * dot(L, Nu)[..., None] - L
    return dot(R, V)


def eq05_duff_diffuse(p, s):
    return p * s


def eq34_rv_shared_rsqrt(p, NV, s, LV):
    return (2.0 * NV * s) * (p * s) - LV


def eq10_rv_unnormalized(NL, NV, NN, LV):
    return 2.0 * NL * NV * safe_inv(NN) - LV


def eq27_wrap(H, u):
    """Eq. 27 (and 36, 38): u wrapped about H, 2H(H.u)/(H.H) - u."""
    return 2.0 * H * (dot(H, u) * safe_inv(dot(H, H)))[..., None] - u


def eq29_wrapped_dot(H, n, X):
    return 2.0 * dot(H, X) * dot(H, n) * safe_inv(dot(H, H)) - dot(n, X)


def eq35_light_vector(FP):
    return safe_normalize(FP)


def eq37_spot_base(H, S):
    HS = dot(H, S)
    return 2.0 * HS * HS * safe_inv(dot(H, H)) - 1.0


def newton_normalize(N):
    return N * (0.5 * (3.0 - dot(N, N)))[..., None]


# --- surfaces: N'.L and the highlight base per method ------------------

class UnitNormal:
    """phong, newton, unnormalized, and every vertex-stage evaluation."""
    exponent_scale = 1.0

    def __init__(self, Nu, blinn):
        self.Nu, self.blinn = Nu, blinn

    def diffuse(self, L):
        return dot(self.Nu, L)

    def highlight(self, L, V, NL):
        if self.blinn:
            return dot(self.Nu, safe_normalize(L + V))
        return eq09_reflect_dot(self.Nu, L, V)


class Duff:
    exponent_scale = 1.0

    def __init__(self, N, blinn):
        self.N, self.s, self.blinn = N, safe_rsqrt(dot(N, N)), blinn

    def diffuse(self, L):
        return eq05_duff_diffuse(dot(self.N, L), self.s)

    def highlight(self, L, V, NL):
        if self.blinn:
            return dot(self.N, safe_normalize(L + V)) * self.s
        return eq34_rv_shared_rsqrt(dot(self.N, L), dot(self.N, V), self.s, dot(L, V))


class Hybrid:
    def __init__(self, N, blinn):
        self.N, self.NN, self.blinn = N, dot(N, N), blinn
        self.exponent_scale = 0.5 if blinn else 1.0

    def diffuse(self, L):
        return dot(self.N, L)

    def highlight(self, L, V, NL):
        if self.blinn:
            NH = dot(self.N, safe_normalize(L + V))
            return np.maximum(NH, 0.0) * NH * safe_inv(self.NN)
        return eq10_rv_unnormalized(NL, dot(self.N, V), self.NN, dot(L, V))


class Reflection:
    exponent_scale = 1.0

    def __init__(self, H, n, blinn):
        self.H, self.n, self.blinn = H, n, blinn

    def diffuse(self, L):
        return eq29_wrapped_dot(self.H, self.n, L)

    def highlight(self, L, V, NL):
        if self.blinn:
            return eq29_wrapped_dot(self.H, self.n, safe_normalize(L + V))
        Nw = eq27_wrap(self.H, self.n)
        return eq34_rv_shared_rsqrt(NL, dot(Nw, V), 1.0, dot(L, V))


def fragment_surface(method, N, H, n, blinn):
    if method == "phong":
        return UnitNormal(eq02_normalize(N), blinn)
    if method == "newton":
        return UnitNormal(newton_normalize(N), blinn)
    if method == "unnormalized":
        return UnitNormal(N, blinn)
    if method == "duff":
        return Duff(N, blinn)
    if method == "hybrid":
        return Hybrid(N, blinn)
    if method == "reflection":
        return Reflection(H, n, blinn)
    raise ValueError(method)


# --- lights ------------------------------------------------------------

def _atten(light, FP, L, k):
    if light.attenuation is None:
        return 1.0
    c0, c1, c2 = light.attenuation
    d = dot(FP, L) / k
    return 1.0 / np.maximum(c0 + d * (c1 + d * c2), ATTEN_FLOOR)


def light_samples(scene, P, vectors="exact", centroid=None):
    """[(L, radiance)] per light at camera-relative points P (..., 3).

    vectors: exact (Eq. 35), reflect (Eq. 36/37 with k = 1/|F - c| per
    triangle), reflect-literal (Eq. 36/37 with the paper's unscaled F - P).
    """
    eye = np.asarray(scene.camera.position, np.float64)
    out = []
    for light in scene.lights:
        rad = light.radiance
        if light.type == "directional":
            L = np.broadcast_to(light.toward_light, P.shape)
            out.append((L, np.broadcast_to(rad, P.shape)))
            continue
        F = np.subtract(light.position, eye)
        k = np.ones(P.shape[:-1])
        if vectors == "reflect":
            Fc = F - centroid
            k = 1.0 / np.sqrt(np.maximum(dot(Fc, Fc), TINY_DIST2))
        FP = k[..., None] * (F - P)
        spot = 1.0
        if light.type == "point":
            if vectors == "exact":
                L = eq35_light_vector(FP)
            else:
                Fc = F - centroid
                axis = Fc / np.sqrt(np.maximum(dot(Fc, Fc), TINY_DIST2))[..., None]
                L = eq27_wrap(axis + FP, axis)  # Eq. 36 about normalize(F - c)
        else:
            S = light.toward_light
            if vectors == "exact":
                L = eq35_light_vector(FP)
                base = dot(S, L)
            else:
                H = S + FP
                L = eq27_wrap(H, np.broadcast_to(S, H.shape))  # Eq. 36
                base = eq37_spot_base(H, S)
            spot = pow01(base, light.exponent)
        r = rad * (np.asarray(spot)[..., None] * np.asarray(_atten(light, FP, L, k))[..., None])
        out.append((L, np.broadcast_to(r, P.shape)))
    return out


def view_vectors(scene, P, vectors="exact", centroid=None):
    v = cam_math.view_direction(scene.camera)
    if scene.camera.viewer == "infinite":
        return np.broadcast_to(v, P.shape)
    EP = -P
    if vectors == "exact":
        return safe_normalize(EP)
    if vectors == "reflect":
        k = 1.0 / np.sqrt(np.maximum(dot(centroid, centroid), TINY_DIST2))
        EP = EP * k[..., None]
    return eq27_wrap(v + EP, np.broadcast_to(v, EP.shape))  # Eq. 38


def _lit(scene, surface, samples, V, diffuse=True, specular=True):
    m = scene.material
    C, Cs = np.asarray(m.color), np.asarray(m.specular_color)
    total = 0.0
    for L, rad in samples:
        NL = surface.diffuse(L)
        c = 0.0
        if diffuse:
            c = c + m.kd * C * np.maximum(NL, 0.0)[..., None]
        if specular and m.ks > 0:
            gate = (NL > 0.0).astype(np.float64)
            spec = gate * pow01(surface.highlight(L, V, NL), m.shininess * surface.exponent_scale)
            c = c + m.ks * Cs * spec[..., None]
        total = total + rad * c
    return total


def shade(scene, options: Options, tri, bary) -> np.ndarray:
    """float64 (H, W, 3) radiance of options.method at every covered pixel (0 elsewhere)."""
    method = options.method
    blinn = options.highlight == "blinn"
    vectors = options.resolved_vectors()
    mesh = scene.mesh
    eye = np.asarray(scene.camera.position, np.float64)
    covered = tri >= 0
    t = tri[covered]
    b = bary[covered]
    corners = mesh.faces[t]                                   # (K, 3)
    Pc = mesh.positions[corners] - eye                        # (K, 3, 3) camera-relative
    Nc = mesh.normals[corners]
    P = np.einsum("ki,kij->kj", b, Pc)
    N = np.einsum("ki,kij->kj", b, Nc)
    m = scene.material
    ambient = m.ka * np.asarray(m.color)

    out = np.zeros(tri.shape + (3,))
    if method in ("gouraud", "hybrid"):
        # SPEC 3 at each corner with exact vectors, then interpolated with b.
        Vv = view_vectors(scene, Pc, "exact")
        vc = ambient + _lit(scene, UnitNormal(Nc, blinn), light_samples(scene, Pc, "exact"), Vv,
                            diffuse=True, specular=(method == "gouraud"))
        color = np.einsum("ki,kij->kj", b, np.broadcast_to(vc, Pc.shape))
        if method == "hybrid" and m.ks > 0:
            centroid = Pc.mean(axis=1)
            surf = fragment_surface("hybrid", N, None, None, blinn)
            color = color + _lit(scene, surf, light_samples(scene, P, vectors, centroid),
                                 view_vectors(scene, P, vectors, centroid), diffuse=False)
    else:
        centroid = Pc.mean(axis=1)
        n = mesh.face_normals()[t]
        H = n + N                                              # Eq. 28
        surf = fragment_surface(method, N, H, n, blinn)
        color = ambient + _lit(scene, surf, light_samples(scene, P, vectors, centroid),
                               view_vectors(scene, P, vectors, centroid))
    out[covered] = color
    return out


def reference_image(renderer, options: Options = Options(), gbuf=None):
    """float64 (H, W, 4): the method's formula in float64, coverage in alpha."""
    tri, bary = gbuf if gbuf is not None else renderer.gbuffer()
    rgb = shade(renderer.scene, options, tri, bary)
    return np.concatenate([rgb, (tri >= 0)[..., None].astype(np.float64)], axis=-1)


def edge_mask(tri) -> np.ndarray:
    """True where a pixel's 3x3 neighbourhood holds another triangle (or background)."""
    pad = np.pad(tri, 1, mode="edge")
    h, w = tri.shape
    same = np.ones(tri.shape, bool)
    for dy in (0, 1, 2):
        for dx in (0, 1, 2):
            same &= pad[dy:dy + h, dx:dx + w] == tri
    return ~same
