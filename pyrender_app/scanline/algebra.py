"""The paper's scan-line recurrences, run as written, in float64.

On its 2001 CPU the paper evaluates everything along a scan line by forward
differences: N = k x + m (x = 0..n, k = (N2 - N1)/n, m = N1), so every dot
product with N is a polynomial in x, updated by additions only. This module
runs those inner loops on `Counted` numbers, which count each add, subtract,
multiply, divide and square root they take part in, so the paper's per-pixel
operation counts are measured, not restated; tests check the values against
direct evaluation of the same formulas (pyrender_app/reference.py).

The GPU methods do not use these recurrences (the rasterizer interpolates
varyings in hardware); they are here to reproduce the paper's algebra and its
counts, shown beside ours by `pyrender-app methods`.
"""

from __future__ import annotations

import numpy as np

from .counted import Counted, Ops, csqrt  # noqa: F401  (re-exported)


def _span(N1, N2, n):
    """k and m of N = k x + m from N1 (x = 0) to N2 (x = n)."""
    N1, N2 = np.asarray(N1, float), np.asarray(N2, float)
    return (N2 - N1) / n, N1


def _run(n, step):
    """Call step() for x = 0..n; values and the per-pixel operation count."""
    ops = Ops()
    values = [step(ops) for _ in range(n + 1)]
    return np.array(values), ops.per_pixel(n + 1)


def _quadratic_ratio(num, den, n):
    """p/q with p = ax^2 + bx + c and q = Dx^2 + Ex + F, both by second differences.

    Inner loop (Eq. 23-26): p += dp; dp += d2p; q += dq; dq += d2q; p/q:
    4 additions and 1 division per pixel.
    """
    (a, b, c), (D, E, F) = num, den
    state = {"p": c, "dp": a + b, "q": F, "dq": D + E}   # p0 = c, dp0 = a + b, d2p = 2a
    d2p, d2q = 2 * a, 2 * D

    def step(ops):
        p, q = Counted(state["p"], ops), Counted(state["q"], ops)
        value = (p / q).v
        state["p"] = (p + state["dp"]).v                    # Eq. 23
        state["dp"] = (Counted(state["dp"], ops) + d2p).v   # Eq. 24
        state["q"] = (q + state["dq"]).v                    # Eq. 25
        state["dq"] = (Counted(state["dq"], ops) + d2q).v   # Eq. 26
        return value

    return _run(n, step)


def duff_diffuse(N1, N2, L, n):
    """Eq. 3-8: I_d = p/sqrt(q), p = Ax + B, q = Cx^2 + Dx + E.

    Inner loop: p += dp; q += dq; dq += d2q; I_d = p/sqrt(q).
    The paper: 3 additions, 1 division and 1 square root per pixel.
    """
    k, m = _span(N1, N2, n)
    L = np.asarray(L, float)
    A, B = k @ L, m @ L                       # Eq. 3
    C, D, E = k @ k, 2 * (k @ m), m @ m       # Eq. 4 (E = 1 for a unit N1)
    state = {"p": B, "q": E, "dq": C + D}     # p0 = B, q0 = E, dq0 = C + D
    d2q = 2 * C

    def step(ops):
        p, q = Counted(state["p"], ops), Counted(state["q"], ops)
        value = (p / csqrt(q)).v              # Eq. 5
        state["p"] = (p + A).v                # Eq. 6
        state["q"] = (q + state["dq"]).v      # Eq. 7
        state["dq"] = (Counted(state["dq"], ops) + d2q).v   # Eq. 8
        return value

    return _run(n, step)


def duff_with_highlight(N1, N2, L, n):
    """Section 4.2, Eq. 34: I_d = p s and I_s = L_z - r s p s, s = 1/sqrt(q), r = 2N_z.

    V = [0, 0, -1]. The paper: 4 additions, 1 subtraction, 3 multiplications,
    1 division and 1 square root per pixel for both terms.
    """
    k, m = _span(N1, N2, n)
    L = np.asarray(L, float)
    A, B = k @ L, m @ L
    C, D, E = k @ k, 2 * (k @ m), m @ m
    state = {"p": B, "q": E, "dq": C + D, "r": 2 * m[2]}
    d2q, dr = 2 * C, 2 * k[2]

    def step(ops):
        p, q, r = (Counted(state[x], ops) for x in ("p", "q", "r"))
        s = 1 / csqrt(q)
        ps = p * s
        value = (ps.v, (L[2] - r * s * ps).v)     # Eq. 34
        state["p"] = (p + A).v
        state["q"] = (q + state["dq"]).v
        state["dq"] = (Counted(state["dq"], ops) + d2q).v
        state["r"] = (r + dr).v
        return value

    return _run(n, step)


def hybrid_highlight(N1, N2, L, n):
    """Section 3, Eq. 17-26: R.V = (L_z q - 2N_z N.L)/q = p/q for V = [0, 0, -1], no square root.

    p = Ax^2 + Bx + C (Eq. 22), q = Dx^2 + Ex + F (Eq. 21), both by second
    differences. The paper: 4 additions and 1 division per pixel.
    """
    k, m = _span(N1, N2, n)
    L = np.asarray(L, float)
    A1, B1 = k @ L, m @ L                     # Eq. 18
    A2, B2 = 2 * k[2], 2 * m[2]               # Eq. 19
    D, E, F = k @ k, 2 * (k @ m), m @ m       # Eq. 21
    A = L[2] * D - A1 * A2                    # Eq. 22
    B = L[2] * E - A1 * B2 - A2 * B1
    C = L[2] * F - B1 * B2
    return _quadratic_ratio((A, B, C), (D, E, F), n)


def reflection_diffuse(N1, N2, n_face, L, n):
    """Section 4, Eq. 27-32: N'.L = ((A - GD)x^2 + (B - GE)x + (C - GF))/q, H = n + N.

    H interpolates from n + N1 to n + N2 (Eq. 28). The paper: 4 additions and
    1 division per pixel.
    """
    n_face, L = np.asarray(n_face, float), np.asarray(L, float)
    k, m = _span(np.add(N1, n_face), np.add(N2, n_face), n)
    A1, B1 = k @ L, m @ L                     # H.L = A1 x + B1
    A2, B2 = k @ n_face, m @ n_face           # H.n = A2 x + B2
    A, B, C = 2 * A1 * A2, 2 * (A1 * B2 + A2 * B1), 2 * B1 * B2   # Eq. 30
    D, E, F = k @ k, 2 * (k @ m), m @ m       # Eq. 31: H.H
    G = n_face @ L                            # Eq. 32
    return _quadratic_ratio((A - G * D, B - G * E, C - G * F), (D, E, F), n)


# The paper's stated per-pixel counts, for the tests and `pyrender-app methods`.
PAPER_COUNTS = {
    "duff_diffuse": {"adds": 3, "subs": 0, "muls": 0, "divs": 1, "sqrts": 1},
    "duff_with_highlight": {"adds": 4, "subs": 1, "muls": 3, "divs": 1, "sqrts": 1},
    "hybrid_highlight": {"adds": 4, "subs": 0, "muls": 0, "divs": 1, "sqrts": 0},
    "reflection_diffuse": {"adds": 4, "subs": 0, "muls": 0, "divs": 1, "sqrts": 0},
}
