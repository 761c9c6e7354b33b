"""Lighting at a triangle's corners with exact vectors, as the GL engine's vertex stage:
Gouraud's colours and hybrid's diffuse intensities, for the scan-line engine and the
float64 reference alike (one formula, so the two cannot drift apart).

Per corner and light: the diffuse intensity max(N.L, 0) * spot * attenuation and the
highlight term pow(base, n) * spot * attenuation (0 where N.L <= 0 or ks = 0), with
L = normalize(F - P) (Eq. 35) and V = normalize(E - P) or v. The lights' radiance is
applied after: the scan-line engine interpolates hybrid's intensities per light.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..constants import ATTEN_FLOOR, TINY2
from ..scene.scene import SpotLight
from .surfaces import NO_PROBE, dot, pow01


@dataclass(frozen=True)
class Lights:
    """A scene's lights as arrays, directional ones first, then points, then spots."""
    dir_L: np.ndarray       # (nd, 3) unit, toward the light
    dir_rad: np.ndarray     # (nd, 3) intensity * color
    F: np.ndarray           # (np, 3) point then spot positions, camera-relative (F - E)
    rad: np.ndarray         # (np, 3)
    spot: np.ndarray        # (np,) bool
    S: np.ndarray           # (np, 3) spot axis toward the light (0 for points)
    exponent: np.ndarray    # (np,)
    atten: np.ndarray       # (np, 3) c0, c1, c2 (1, 0, 0 where absent)
    atten_on: bool

    @property
    def radiance(self) -> np.ndarray:
        """(nd + np, 3): each light's intensity * color, in the order of corner_lights' last axis."""
        return np.concatenate([self.dir_rad, self.rad]).reshape(-1, 3)


def light_arrays(scene, eye) -> Lights:
    """The scene's lights, positions relative to the eye."""
    # the classes say what they are: positional or not, a spot by its axis and exponent
    dirs = [l for l in scene.lights if not l.positional]
    points = [l for l in scene.lights if l.positional and not isinstance(l, SpotLight)]
    pos = points + [l for l in scene.lights if isinstance(l, SpotLight)]

    def rows(values, width=3):
        return np.asarray(values, np.float64).reshape(len(values), width)

    return Lights(
        dir_L=rows([l.toward_light for l in dirs]),
        dir_rad=rows([l.radiance for l in dirs]),
        F=rows([np.subtract(l.position, eye) for l in pos]),
        rad=rows([l.radiance for l in pos]),
        spot=np.array([isinstance(l, SpotLight) for l in pos], bool),
        S=rows([l.toward_light if isinstance(l, SpotLight) else (0.0, 0.0, 0.0) for l in pos]),
        exponent=np.array([l.exponent if isinstance(l, SpotLight) else 0.0 for l in pos], np.float64),
        atten=rows([l.attenuation or (1.0, 0.0, 0.0) for l in pos]),
        atten_on=any(l.attenuation is not None for l in pos),
    )


def unit_rows(v):
    """v / |v| row by row, |v|^2 floored at TINY2 (as the GLSL's safe_normalize)."""
    return v / np.sqrt(np.maximum(dot(v, v), TINY2))[..., None]


def corner_view(P, view_dir, local: bool, probe=NO_PROBE):
    """V at camera-relative corners P (..., 3): normalize(E - P) for a local viewer, else v."""
    if not local:
        return np.broadcast_to(view_dir, P.shape)
    if probe is not NO_PROBE:
        probe.squared("|E-P|^2", dot(P, P), TINY2, dot(P, P))
    return unit_rows(-P)


def corner_lights(lights: Lights, P, N, V, blinn: bool, shininess, ks, specular: bool = True, probe=NO_PROBE):
    """(diffuse, highlight), each (..., lights): per corner (P, N: (..., 3) camera-relative
    positions and unit normals) and light, spot and attenuation included, radiance not.
    shininess, ks: broadcast against P[..., 0]; specular False leaves the highlight 0."""
    L_all, f_all = [], []
    for L in lights.dir_L:
        L_all.append(np.broadcast_to(L, P.shape))
        f_all.append(np.ones(P.shape[:-1]))
    for j in range(len(lights.F)):
        FP = lights.F[j] - P
        d2 = dot(FP, FP)
        if probe is not NO_PROBE:   # the scale costs a pass over the corners: only for an audit
            probe.squared("|F-P|^2 (Eq. 35)", d2, TINY2, (np.sqrt(dot(lights.F[j], lights.F[j])) + np.sqrt(dot(P, P))) ** 2)
        L = FP / np.sqrt(np.maximum(d2, TINY2))[..., None]    # Eq. 35
        f = np.ones(P.shape[:-1])
        if lights.spot[j]:
            base = L @ lights.S[j]
            probe.pow_base(base, lights.exponent[j])
            f = pow01(base, lights.exponent[j])
        if lights.atten_on:
            d = dot(FP, L)
            c0, c1, c2 = lights.atten[j]
            denom = c0 + d * (c1 + d * c2)
            probe.floor("attenuation", denom, ATTEN_FLOOR)
            f = f / np.maximum(denom, ATTEN_FLOOR)
        L_all.append(L)
        f_all.append(f)
    diff, spec = [], []
    for L, f in zip(L_all, f_all):
        NL = dot(N, L)
        probe.gate(NL)
        diff.append(np.maximum(NL, 0.0) * f)
        if not specular:
            spec.append(np.zeros(P.shape[:-1]))
            continue
        gate = NL > 0.0
        if blinn:
            if probe is not NO_PROBE:
                probe.squared("|L+V|^2 (Blinn)", dot(L + V, L + V), TINY2, 4.0, where=gate)
            base = dot(N, unit_rows(L + V))
        else:
            base = 2.0 * dot(N, V) * NL - dot(L, V)
        probe.pow_base(base, shininess, where=gate)
        s = np.where(gate & (ks > 0), pow01(base, shininess), 0.0)
        spec.append(s * f)
    empty = np.zeros(P.shape[:-1] + (0,))
    return (np.stack(diff, -1) if diff else empty), (np.stack(spec, -1) if spec else empty)


def corner_colours(diff, spec, rad, ka, kd, ks, C, Cs):
    """ka C + (sum_j diff_j rad_j) kd C + (sum_j spec_j rad_j) ks C_s at each corner:
    diff, spec (T, 3, lights); rad (lights, 3); ka, kd, ks broadcast against (T, 3); C, Cs (T, 3 or 1, 3)."""
    return ka[..., None] * C + np.einsum("tcj,jk->tck", diff, rad) * (kd[..., None] * C) \
        + np.einsum("tcj,jk->tck", spec, rad) * (ks[..., None] * Cs)
