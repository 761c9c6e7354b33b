"""The paper's equations in float64, one function each (as glsl/equations/),
and each method's surface: N'.L and the highlight base at a point.

The method registry (pyrender_app/shading/methods.py) names each method's surface;
pyrender_app/shading/reference.py lights it. The guards are the GLSL's
(glsl/common/guards.glsl), with the same floors (pyrender_app/constants.py).
A `probe` (pyrender_app/shading/reference.py: NO_PROBE, or the stress audit) is told
each guarded quantity, so the audit reads these very formulas.
"""

from __future__ import annotations

import numpy as np

from ..constants import TINY, TINY2


class NoProbe:
    """The probe interface: told each guarded quantity; this one ignores them."""

    def squared(self, name, x, floor, scale2, where=None):
        """A squared length x guarded by max(x, floor); scale2: its operands' size squared."""

    def floor(self, name, x, floor):
        """A denominator x guarded by max(x, floor)."""

    def pow_base(self, base, exponent, where=None):
        """A base of pow01 (clamped to [TINY, 1]; 0 where base <= 0 < exponent)."""

    def gate(self, NL):
        """N'.L, whose sign gates the highlight."""


NO_PROBE = NoProbe()


def dot(a, b):
    return np.einsum("...i,...i->...", a, b)


def safe_rsqrt(x):
    return 1.0 / np.sqrt(np.maximum(x, TINY2))


def safe_inv(x):
    return 1.0 / np.maximum(x, TINY2)


def safe_normalize(v):
    return v * safe_rsqrt(dot(v, v))[..., None]


def pow01(base, e):
    """base^e with the base clamped to [TINY, 1] (0^0 = 1), and 0 where base <= 0 < e, at any e."""
    base, e = np.asarray(base), np.asarray(e)
    return np.where((base <= 0.0) & (e > 0.0), 0.0, np.clip(base, TINY, 1.0) ** e)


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


# --- surfaces: N'.L and the highlight base ------------------------------------
# Each is built from the interpolated N, H = n + N (Eq. 28) and the face normal n.

class UnitNormal:
    """A normal used as it is: phong, newton, unnormalized, every vertex stage."""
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


# The registry's float64 surface functions: (N, H, n, blinn, probe) -> surface.
# Each tells the probe the squared length it divides by, if any.

def _probe_NN(N, probe):
    probe.squared("N.N", dot(N, N), TINY2, 1.0)


def phong_surface(N, H, n, blinn, probe):
    _probe_NN(N, probe)
    return UnitNormal(eq02_normalize(N), blinn)


def duff_surface(N, H, n, blinn, probe):
    _probe_NN(N, probe)
    return Duff(N, blinn)


def hybrid_surface(N, H, n, blinn, probe):
    _probe_NN(N, probe)
    return Hybrid(N, blinn)


def reflection_surface(N, H, n, blinn, probe):
    probe.squared("H.H (Eq. 27/29)", dot(H, H), TINY2, 4.0)
    return Reflection(H, n, blinn)


def newton_surface(N, H, n, blinn, probe):
    return UnitNormal(newton_normalize(N), blinn)


def unnormalized_surface(N, H, n, blinn, probe):
    return UnitNormal(N, blinn)
