"""The paper's mathematical claims, measured in float64 numpy, independent of any renderer.

Each function returns plain numbers (and curves for the page); the verdicts
are made from them in record.py.
"""

from __future__ import annotations

import numpy as np

from ..shading.reference import dot, eq27_wrap, eq37_spot_base


def unit_vectors(rng, count: int) -> np.ndarray:
    v = rng.normal(size=(count, 3))
    return v / np.linalg.norm(v, axis=1, keepdims=True)


# --- Prop. 2.1 ----------------------------------------------------------------

def prop21(samples: int = 20000, seed: int = 1) -> dict:
    """Eq. 10 with N of length 1e-3..1e3 against Eq. 9 with N' = N/|N|: the largest |R10 - R9|."""
    rng = np.random.default_rng(seed)
    Nu, L = unit_vectors(rng, samples), unit_vectors(rng, samples)
    length = 10.0 ** rng.uniform(-3, 3, samples)
    N = Nu * length[:, None]
    R9 = 2.0 * Nu * dot(L, Nu)[:, None] - L                   # Eq. 9
    R10 = 2.0 * N * (dot(N, L) / dot(N, N))[:, None] - L       # Eq. 10
    err = np.abs(R10 - R9).max()
    return {"samples": samples, "normal_lengths": [float(length.min()), float(length.max())],
            "max_abs_difference": float(err),
            "max_abs_unit_length_error": float(np.abs(np.linalg.norm(R10, axis=1) - 1.0).max())}


# --- Section 5.1: the Eq. 37 spot ---------------------------------------------

def spot_bases(theta: np.ndarray, distance: float) -> dict:
    """S.L of a point at angle theta from the spot axis S, ||F - P|| = distance.

    exact: Eq. 35 (= cos theta). literal: Eq. 37 with H = S + (F - P) as the paper writes it.
    scaled: Eq. 37 with F - P scaled by 1/||F - P|| at the triangle's centroid, as our reflect
    mode does; here the point itself stands for its centroid, so the scaled length is 1."""
    S = np.array([0.0, 0.0, 1.0])
    l = np.stack([np.sin(theta), np.zeros_like(theta), np.cos(theta)], axis=-1)
    out = {"exact": dot(l, S)}
    for name, length in (("literal", distance), ("scaled", 1.0)):
        out[name] = eq37_spot_base(S + length * l, S)
    return out


def half_width_deg(theta: np.ndarray, base: np.ndarray, exponent: float) -> float:
    """The angle where (S.L)^exponent first falls to 1/2, by dense sampling and linear
    interpolation between samples; inf when it never does."""
    f = np.clip(base, 0.0, 1.0) ** exponent
    below = np.nonzero(f <= 0.5)[0]
    if len(below) == 0:
        return float("inf")
    i = below[0]
    if i == 0:
        return 0.0
    t = (f[i - 1] - 0.5) / (f[i - 1] - f[i])
    return float(np.degrees(theta[i - 1] + t * (theta[i] - theta[i - 1])))


SPOT_DISTANCES = (0.25, 0.5, 0.75, 1.0, 1.5, 2.0, 3.0, 5.0, 8.0)


def spot(exponent: float = 20.0, distances=SPOT_DISTANCES, samples: int = 20001) -> dict:
    theta = np.linspace(0.0, np.pi, samples)
    rows = {}
    for d in distances:
        b = spot_bases(theta, d)
        rows[d] = {k: half_width_deg(theta, v, exponent) for k, v in b.items()}
    S = np.array([0.0, 0.0, 1.0])
    l = np.stack([np.sin(theta), np.zeros_like(theta), np.cos(theta)], axis=-1)
    band = [half_width_deg(theta, eq37_spot_base(S + k * l, S), exponent) for k in (0.95, 1.05)]
    return {"exponent": exponent, "half_width_deg": rows, "scaled_band": band}


# --- Section 4.2: the Blinn exponent -------------------------------------------

def hemisphere(count: int, rng) -> np.ndarray:
    """Directions uniform in solid angle over z > 0."""
    v = unit_vectors(rng, count)
    v[:, 2] = np.abs(v[:, 2])
    return v


def blinn_fit(shininess=(10.0, 40.0, 100.0), pairs: int = 40000, seed: int = 2) -> dict:
    """For each n, the m minimizing the mean of ((N.H)^m - (R.V)^n)^2 over L and V uniform in
    solid angle over the hemisphere of N = z (least squares over the whole lobe, zero where
    R.V <= 0). Fitted on log m by a bounded scalar search (scipy.optimize)."""
    from scipy.optimize import minimize_scalar

    rng = np.random.default_rng(seed)
    N = np.array([0.0, 0.0, 1.0])
    L, V = hemisphere(pairs, rng), hemisphere(pairs, rng)
    R = 2.0 * N * dot(L, N)[:, None] - L                       # Eq. 9
    H = (L + V) / np.linalg.norm(L + V, axis=1, keepdims=True)
    rv, nh = np.clip(dot(R, V), 0.0, 1.0), np.clip(H @ N, 0.0, 1.0)
    ang_rv, ang_nh = np.arccos(dot(R, V).clip(-1, 1)), np.arccos(nh)
    # the in-plane setting: L at elevation a, V at elevation b, opposite azimuths (both in N's plane)
    a, b = np.meshgrid(np.linspace(0.0, np.pi / 2, 301), np.linspace(0.0, np.pi / 2, 301))
    rv_p = np.clip(np.cos(np.abs(a - b)), 0.0, 1.0)          # R.V = cos(a - b) in the plane
    nh_p = np.cos(np.abs(a - b) / 2)                         # H bisects L and V: N.H = cos((a - b)/2)
    fits, in_plane = {}, {}
    for n in shininess:
        fits[n] = _fit_exponent(nh, rv ** n, n, minimize_scalar)
        in_plane[n] = _fit_exponent(nh_p.ravel(), rv_p.ravel() ** n, n, minimize_scalar)["factor"]
    excess = ang_nh - ang_rv
    lit = rv ** min(shininess) > 0.01                         # where the narrowest lobe still shows
    return {"pairs": pairs, "fits": fits, "in_plane": in_plane,
            "max_angle_excess_deg": float(np.degrees(excess.max())),
            "excess_fraction_in_highlight": float((excess[lit] > 1e-9).mean()),
            "samples": (nh, rv)}


def _fit_exponent(nh, target, n, minimize_scalar) -> dict:
    def loss(logm):
        return float(np.mean((nh ** np.exp(logm) - target) ** 2))

    res = minimize_scalar(loss, bounds=(np.log(n / 4), np.log(n * 16)), method="bounded",
                          options={"xatol": 1e-6})
    m = float(np.exp(res.x))
    return {"m": m, "factor": m / n, "rms_residual": float(np.sqrt(res.fun)),
            "rms_residual_m_equal_n": float(np.sqrt(loss(np.log(n))))}


# --- Section 4.1: the wrap axis -----------------------------------------------

def wrap_error_deg(psi: np.ndarray, length: float) -> np.ndarray:
    """Angle between N' = Eq. 27 (unit axis u wrapped about H = u + N) and N/|N|,
    for N at angle psi from u with |N| = length."""
    u = np.array([0.0, 0.0, 1.0])
    N = length * np.stack([np.sin(psi), np.zeros_like(psi), np.cos(psi)], axis=-1)
    Nw = eq27_wrap(u + N, np.broadcast_to(u, N.shape))
    c = dot(Nw, N / length) / np.linalg.norm(Nw, axis=-1)
    return np.degrees(np.arccos(np.clip(c, -1.0, 1.0)))


def wrap_axis(mesh, L, eye, samples_per_triangle: int = 16, seed: int = 3) -> dict:
    """On a mesh: N interpolated inside each triangle (random barycentrics), wrapped by Eq. 27
    about the face normal n (the paper's choice), about the light vector L and about the view
    vector V = normalize(eye - P) (the choices Section 4.1 warns against), on the triangles that
    face the eye. Errors are angles to N/|N|; 'leaking' counts samples that face away from the light (N.L < 0) yet come out lit
    (N'.L > 0)."""
    rng = np.random.default_rng(seed)
    b = rng.dirichlet((1.0, 1.0, 1.0), size=(len(mesh.faces), samples_per_triangle))
    Nc = mesh.normals[mesh.faces]                              # (F, 3, 3)
    N = np.einsum("fsi,fij->fsj", b, Nc).reshape(-1, 3)
    n = np.repeat(mesh.face_normals(), samples_per_triangle, axis=0)
    L = np.broadcast_to(np.asarray(L, float) / np.linalg.norm(L), N.shape)
    P = np.einsum("fsi,fij->fsj", b, mesh.positions[mesh.faces]).reshape(-1, 3)
    V = np.asarray(eye, float) - P
    V /= np.linalg.norm(V, axis=1, keepdims=True)
    front = dot(n, V) > 0                                     # only what the viewer can see
    N, n, L, V = N[front], n[front], L[front], V[front]
    Nu = N / np.linalg.norm(N, axis=1, keepdims=True)
    out = {"samples": len(N), "min_normal_length": float(np.linalg.norm(N, axis=1).min())}
    # V's case as H = V + N nears 0 (N nearly opposite V: a silhouette seen from behind its
    # normal), which the demo's visible triangles do not reach: |N| = 0.95, N turning to V's opposite
    psi = np.radians(np.linspace(150.0, 179.9, 300))
    h = np.sqrt(1.0 + 0.95 ** 2 + 2.0 * 0.95 * np.cos(psi))
    e = wrap_error_deg(psi, 0.95)
    out["view_near_zero_H"] = [{"H_length": float(h[i]), "error_deg": float(e[i])}
                               for i in (0, 100, 200, 250, 280, 299)]
    for name, axis in (("face_normal", n), ("light", L), ("view", V)):
        Nw = eq27_wrap(axis + N, axis)
        err = np.degrees(np.arccos(np.clip(dot(Nw, Nu), -1.0, 1.0)))
        leaks = (dot(Nu, L) < 0) & (dot(Nw, L) > 0)
        i = int(np.argmax(err))
        angle = np.degrees(np.arccos(np.clip(dot(Nu, axis), -1.0, 1.0)))
        out[name] = {"max_error_deg": float(err.max()), "p99_error_deg": float(np.percentile(err, 99)),
                     "max_angle_N_axis_deg": float(angle.max()),
                     "leaking_samples": int(leaks.sum()),
                     "worst": {"angle_N_axis_deg": float(angle[i]),
                               "normal_length": float(np.linalg.norm(N[i])), "H_length": float(np.linalg.norm(axis[i] + N[i]))}}
    return out


# --- Section 5.1: Eq. 36 as S + L nears 0 --------------------------------------

WRAP_LENGTHS = (0.9, 0.99, 1.1)      # |L| of F - P scaled per triangle: near 1, never exactly


def wrap_near_opposite(lengths=WRAP_LENGTHS, samples: int = 2001) -> dict:
    """The angle error of L' (Eq. 36, L wrapped about S) against L/|L| for L at angle psi from S,
    |L| in `lengths`, as a function of ||S + L||: psi from 0 to 179.99 degrees."""
    psi = np.radians(np.linspace(0.0, 179.99, samples))
    rows = {}
    for length in lengths:
        err = wrap_error_deg(psi, length)
        sl = np.sqrt(1.0 + length * length + 2.0 * length * np.cos(psi))
        rows[str(length)] = {"S_plus_L": sl.tolist(), "error_deg": err.tolist()}
    return {"lengths": list(lengths), "curves": rows}


# --- Sections 4.1, 5.1: wrapping the previous vector ------------------------------

def _angle_deg(a, b):
    c = dot(a, b) / np.maximum(np.linalg.norm(a, axis=-1) * np.linalg.norm(b, axis=-1), 1e-300)
    return np.degrees(np.arccos(np.clip(c, -1.0, 1.0)))


def _wrap_previous(X):
    """Eq. 27 along a span with the previous pixel's unit result as the axis; the first axis
    is X[0]/|X[0]| (as the engine's setup normalizes it)."""
    out = np.empty_like(X)
    axis = X[0] / np.linalg.norm(X[0])
    for i, x in enumerate(X):
        axis = eq27_wrap(axis + x, axis)
        out[i] = axis
    return out


def _sweep(label, degrees, lengths, pixels):
    """A vector X turning away from the axis z (angles `degrees`, lengths `lengths`, both
    linear along the span) wrapped about z and about the previous pixel's X': max errors."""
    axis = np.array([0.0, 0.0, 1.0])
    psi = np.radians(np.linspace(*degrees, pixels))
    X = np.linspace(*lengths, pixels)[:, None] * np.stack([np.sin(psi), np.zeros_like(psi), np.cos(psi)], -1)
    fixed = eq27_wrap(axis + X, np.broadcast_to(axis, X.shape))
    return {"fixed_axis": label, "max_error_fixed_deg": float(_angle_deg(fixed, X).max()),
            "max_error_previous_deg": float(_angle_deg(_wrap_previous(X), X).max())}


def previous_vector(pixels: int = 400) -> dict:
    """Spans on which a fixed wrap axis fails, wrapped about the fixed axis and about the
    previous pixel's vector: (light) L = F - P sweeping from 120 to 179 degrees off the spot
    axis S (Section 5.1: S + L near 0), |L| from 0.9 to 1.1; (normal) N sweeping to nearly
    opposite the light vector L used as the axis (Section 4.1's bad choice), |N| 1 to 0.9."""
    return {"light": _sweep("S (Eq. 36)", (120.0, 179.0), (0.9, 1.1), pixels),
            "normal": _sweep("L (Section 4.1)", (100.0, 178.0), (1.0, 0.9), pixels), "pixels": pixels}


# --- Section 6: the wrap axis of V ---------------------------------------------

def view_axis(mesh, eye, target, up, samples_per_triangle: int = 8, seed: int = 5) -> dict:
    """Eq. 38's error (angle of V' to V/|V|) over the mesh's front-facing points, V = E - P
    scaled per triangle to about unit length (k = 1/|E - c|, as the engine's reflect mode),
    for constant axes v: the view direction normalize(E - T) (the paper's [0, 0, -1]), it
    turned by 30 and 60 degrees toward `up`, and `up` itself; and per triangle normalize(E - c)."""
    rng = np.random.default_rng(seed)
    b = rng.dirichlet((1.0, 1.0, 1.0), size=(len(mesh.faces), samples_per_triangle))
    P = np.einsum("fsi,fij->fsj", b, mesh.positions[mesh.faces])
    c = mesh.positions[mesh.faces].mean(axis=1)
    eye = np.asarray(eye, float)
    k = 1.0 / np.linalg.norm(eye - c, axis=1)
    V = (eye - P) * k[:, None, None]
    front = dot(np.repeat(mesh.face_normals(), samples_per_triangle, axis=0).reshape(V.shape), V) > 0
    v = (eye - np.asarray(target, float))
    v /= np.linalg.norm(v)
    u = np.asarray(up, float) - v * (np.asarray(up, float) @ v)
    u /= np.linalg.norm(u)
    axes = {f"view direction turned {a} deg": np.cos(np.radians(a)) * v + np.sin(np.radians(a)) * u
            for a in (0, 30, 60, 90)}
    out = {}
    for name, axis in axes.items():
        err = _angle_deg(eq27_wrap(axis + V, np.broadcast_to(axis, V.shape)), V)[front]
        out[name] = {"max_error_deg": float(err.max()), "mean_error_deg": float(err.mean())}
    per = np.broadcast_to(((eye - c) * k[:, None])[:, None, :], V.shape)
    err = _angle_deg(eq27_wrap(per + V, per), V)[front]
    out["per triangle normalize(E - c)"] = {"max_error_deg": float(err.max()), "mean_error_deg": float(err.mean())}
    return {"samples": int(front.sum()), "axes": out}


# --- Section 3: F = 1 with normalized edge normals ------------------------------

def f1_normalized_edges(spans: int = 300, n: int = 24, seed: int = 6) -> dict:
    """Hybrid's R.V (Eq. 23-26, the engine's own setup and loop in float64) with q0 = F
    replaced by 1, against the loop as set up (F = m.m): on spans between unit edge normals
    (normalized edges) and on spans that start at an interpolated, shorter normal."""
    from ..scanline import kernels as K

    rng = np.random.default_rng(seed)
    c = np.asarray(K.CONSTANTS)
    out = {}
    for label, shrink in (("normalized edges", 1.0), ("interpolated edges", None)):
        worst_f, worst = 0.0, 0.0
        for _ in range(spans):
            N1, N2 = unit_vectors(rng, 2)
            N2 = N1 + 0.5 * (N2 - N1)
            N2 /= np.linalg.norm(N2)
            s1 = shrink if shrink else rng.uniform(0.85, 0.99)
            m, k = N1 * s1, (N2 - N1 * s1) / (n - 1)
            L, V = unit_vectors(rng, 2)
            st = np.zeros(K.STATE)
            K.hybrid_setup(n, m, k, None, L, V, None, L @ V, 0.0, 0.0, st)
            worst_f = max(worst_f, abs(st[7] - 1.0))
            a, b = np.zeros(n), np.zeros(n)
            K.hybrid_span(n, st.copy(), c, np.zeros(n), a)
            st1 = st.copy()
            st1[7] = 1.0                                         # q0 = F = 1
            K.hybrid_span(n, st1, c, np.zeros(n), b)
            worst = max(worst, float(np.abs(a - b).max()))
        out[label] = {"max_abs_F_minus_1": float(worst_f), "max_abs_rv_change": worst}
    return {"spans": spans, "pixels": n, **out}


# --- Sections 4.2, 7: Eq. 34 and Eq. 17 are the same expression --------------------

EQ_LOOPS = ("duff_eq34_span", "duff_eq17_span", "duff_eq33_span")


def eq34_equals_eq17(spans: int = 200, n: int = 32, seed: int = 7) -> dict:
    """R.V along random spans by the engine's three Duff highlight loops (its setups and loops,
    float64 Python): Eq. 34 (r s p s - L.V), Eq. 17's fast form (u/q) and Eq. 33 (r p/q - L.V).
    Since ss = 1/q they are one expression; the largest differences are rounding."""
    from ..scanline import kernels as K

    rng = np.random.default_rng(seed)
    c = np.asarray(K.CONSTANTS)
    worst = {"eq34_vs_eq17": 0.0, "eq34_vs_eq33": 0.0}
    for _ in range(spans):
        N1, N2, L, V = unit_vectors(rng, 4)
        N2 = N1 + 0.5 * (N2 - N1)
        m, k = N1, (N2 - N1) / (n - 1)
        out = {}
        for span in EQ_LOOPS:
            st = np.zeros(K.STATE)
            K.SETUP_OF[span](n, m, k, None, L, V, None, L @ V, 0.0, 0.0, st)
            sb = np.zeros(n)
            getattr(K, span)(n, st, c, np.zeros(n), sb)
            out[span] = sb
        worst["eq34_vs_eq17"] = max(worst["eq34_vs_eq17"], float(np.abs(out[EQ_LOOPS[0]] - out[EQ_LOOPS[1]]).max()))
        worst["eq34_vs_eq33"] = max(worst["eq34_vs_eq33"], float(np.abs(out[EQ_LOOPS[0]] - out[EQ_LOOPS[2]]).max()))
    return {"spans": spans, "pixels": n, "max_abs_difference": worst}
