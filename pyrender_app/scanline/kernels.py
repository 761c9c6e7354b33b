"""Span loops, each with its setup: plain-scalar functions compiled by numba.

The paper's constant-L loops (one directional light, an infinite viewer) come
in pairs: a setup that turns the span's first-pixel attributes m and their
step k (N = k x + m) into the recurrence's start values, in the paper's own
letters (Eq. 3-4, 18-22, 30-32), and a span loop that advances them by
forward differences. Each loop does one thing: its method and highlight are
fixed when it is written (no mode test inside the pixel loop), it shades one
light with that light's state in local scalars (registers), and writes what
combine needs: the diffuse value `dv` (N'.L, whose sign gates the highlight,
or hybrid's interpolated intensity) and, with a highlight, its base `sb`
(hybrid gates its own: 0 where N.L <= 0). Several lights: the same loop once
per light. Pow, the material and the sum over lights come after
(raster.combine): the paper leaves them out of its counts (Section 1).

Every setup takes the same arguments (n, m, k, face, L, V, Hb, LV, i0, di, st)
and stores only what its loop reads into `st`; every loop takes
(n, st, c, dv, sb). The raster, the drift study (drift.py), the loop timer
(looptime.py) and the operation counter (counts.py) all call these same
functions: the counter runs them in Python on Counted numbers (kernel calls
and sqrt rebound to counting versions), so the counted setup and loop are the
timed ones. Setups compute in the attributes' float64 and round to the
state's dtype when they store; loops take their constants from `c`, an array
of the state's dtype (a float literal would promote float32 state to float64
in numba): c = [1, 2, 1/2, 3, TINY2, TINY, ATTEN_FLOOR, 0].

Compile options (FLAGS): error_model="numpy" gives IEEE division (x/0 is inf
or nan) as C does; numba's default "python" puts a zero-divisor test and a
branch before every division, which would charge the loop with more divisions
for a test the paper's C loops never make. fastmath stays off: it would let
LLVM reassociate the recurrences and turn 1/sqrt into an approximation, so the
compiled loop would no longer be the one counted.
"""

from __future__ import annotations

import math
import types

import numpy as np

from ..constants import ATTEN_FLOOR, FLOAT64_TINY, TINY, TINY2
from .counted import Counted, Ops, csqrt

sqrt = math.sqrt
power = math.pow

CONSTANTS = (1.0, 2.0, 0.5, 3.0, TINY2, TINY, ATTEN_FLOOR, 0.0)   # reference.py's guards
FLAGS = dict(cache=True, fastmath=False, error_model="numpy", nogil=True, boundscheck=False)
STATE = 16                                                    # st's length: the largest setup's

# vector_span's surfaces (N' per pixel)
PHONG, NEWTON, UNNORMALIZED, DUFF, HYBRID, REFLECTION, REFLECTION_PREV = range(7)
# raster.shade_span's kinds of span: the vector loop, Gouraud's colours, or one of SPANS
VECTOR_LOOP, GOURAUD_LOOP, PAPER_LOOP = range(3)
# span-end modifiers: Section 3's normalized edge normals (F = 1); Fig. 3's wrapped ones
MODIFY_NONE, MODIFY_NORMALIZE, MODIFY_WRAP = range(3)


def dot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


# --- Duff (Section 1.2): N.L = Ax + B = p, N.N = Cx^2 + Dx + E = q -------------

def duff_setup(n, m, k, face, L, V, Hb, LV, i0, di, st):
    A = dot(k, L)                 # Eq. 3
    B = dot(m, L)
    C = dot(k, k)                 # Eq. 4 (E = 1 only for a unit N1: not assumed)
    D = 2.0 * dot(k, m)
    E = dot(m, m)
    st[0] = B                     # p0 = B, dp = A
    st[1] = A
    st[2] = E                     # q0 = E, dq0 = C + D, d2q = 2C
    st[3] = C + D
    st[4] = 2.0 * C


def duff_rv_setup(n, m, k, face, L, V, Hb, LV, i0, di, st):
    """Duff's p, q and r = 2N.V (Section 4.2: r0 = 2m.V, dr = 2k.V), shared by Eq. 33 and 34."""
    duff_setup(n, m, k, face, L, V, Hb, LV, i0, di, st)
    st[5] = 2.0 * dot(m, V)
    st[6] = 2.0 * dot(k, V)
    st[7] = LV


def duff_blinn_setup(n, m, k, face, L, V, Hb, LV, i0, di, st):
    """Duff's p, q and N.H_b = r (Section 4.2)."""
    duff_setup(n, m, k, face, L, V, Hb, LV, i0, di, st)
    st[5] = dot(m, Hb)
    st[6] = dot(k, Hb)


def duff_eq17_setup(n, m, k, face, L, V, Hb, LV, i0, di, st):
    """Duff's p/sqrt(q) beside R.V = u/q by Eq. 18-22 (Section 3's letters: N.N = Dx^2 + Ex + F)."""
    A1 = dot(k, L)                # Eq. 18: N.L = A1 x + B1
    B1 = dot(m, L)
    A2 = 2.0 * dot(k, V)          # Eq. 19: 2N.V = A2 x + B2 (the paper's 2N_z, V = [0, 0, -1])
    B2 = 2.0 * dot(m, V)
    D = dot(k, k)                 # Eq. 21
    E = 2.0 * dot(k, m)
    F = dot(m, m)
    A = A1 * A2 - LV * D          # Eq. 22: u = 2(N.V)(N.L) - (L.V)(N.N)
    B = A1 * B2 + A2 * B1 - LV * E
    C = B1 * B2 - LV * F
    st[0] = B1
    st[1] = A1
    st[2] = F
    st[3] = D + E
    st[4] = 2.0 * D
    st[5] = C                     # Eq. 23-24: u0 = C, du0 = A + B, d2u = 2A
    st[6] = A + B
    st[7] = 2.0 * A


def duff_diffuse_span(n, st, c, dv, sb):
    """Eq. 5-8: I_d = p/sqrt(q); 3 adds, 1 div, 1 sqrt."""
    p = st[0]
    dp = st[1]
    q = st[2]
    dq = st[3]
    d2q = st[4]
    tiny2 = c[4]
    for i in range(n):
        qq = q
        if qq < tiny2:
            qq = tiny2
        dv[i] = p / sqrt(qq)          # Eq. 5
        p = p + dp                    # Eq. 6
        q = q + dq                    # Eq. 7
        dq = dq + d2q                 # Eq. 8


def duff_eq34_span(n, st, c, dv, sb):
    """Eq. 34: s = 1/sqrt(q) shared, I_d = p s, I_s = r s (p s) - L.V."""
    p = st[0]
    dp = st[1]
    q = st[2]
    dq = st[3]
    d2q = st[4]
    r = st[5]
    dr = st[6]
    LV = st[7]
    one = c[0]
    tiny2 = c[4]
    for i in range(n):
        qq = q
        if qq < tiny2:
            qq = tiny2
        s = one / sqrt(qq)
        d = p * s
        dv[i] = d
        sb[i] = r * s * d - LV        # Eq. 34
        p = p + dp
        q = q + dq
        dq = dq + d2q
        r = r + dr


def duff_eq33_span(n, st, c, dv, sb):
    """Eq. 33: I_d = p/sqrt(q), I_s = r (p/q) - L.V: duff_eq34_span but for the highlight line."""
    p = st[0]
    dp = st[1]
    q = st[2]
    dq = st[3]
    d2q = st[4]
    r = st[5]
    dr = st[6]
    LV = st[7]
    tiny2 = c[4]
    for i in range(n):
        qq = q
        if qq < tiny2:
            qq = tiny2
        dv[i] = p / sqrt(qq)
        sb[i] = r * (p / qq) - LV     # Eq. 33
        p = p + dp
        q = q + dq
        dq = dq + d2q
        r = r + dr


def duff_blinn_span(n, st, c, dv, sb):
    """Section 4.2: s = 1/sqrt(q) normalizes both p and r = N.H_b."""
    p = st[0]
    dp = st[1]
    q = st[2]
    dq = st[3]
    d2q = st[4]
    r = st[5]
    dr = st[6]
    one = c[0]
    tiny2 = c[4]
    for i in range(n):
        qq = q
        if qq < tiny2:
            qq = tiny2
        s = one / sqrt(qq)
        dv[i] = p * s
        sb[i] = r * s
        p = p + dp
        q = q + dq
        dq = dq + d2q
        r = r + dr


def duff_eq17_span(n, st, c, dv, sb):
    """Section 4.2: Duff's p/sqrt(q) and Eq. 17's fast form u/q: 5 adds, 2 divs, 1 sqrt."""
    p = st[0]
    dp = st[1]
    q = st[2]
    dq = st[3]
    d2q = st[4]
    u = st[5]
    du = st[6]
    d2u = st[7]
    tiny2 = c[4]
    for i in range(n):
        qq = q
        if qq < tiny2:
            qq = tiny2
        dv[i] = p / sqrt(qq)
        sb[i] = u / qq                # Eq. 17 as u/q (Eq. 23-26)
        p = p + dp
        q = q + dq
        dq = dq + d2q
        u = u + du
        du = du + d2u


# --- hybrid (Section 3) -------------------------------------------------------

def hybrid_diffuse_setup(n, m, k, face, L, V, Hb, LV, i0, di, st):
    st[0] = i0                    # the vertex intensity's value and step (raster's planes)
    st[1] = di


def hybrid_setup(n, m, k, face, L, V, Hb, LV, i0, di, st):
    """Gouraud's diffuse, the gate N.L and R.V = p/q by Eq. 18-22 (any V; the paper's V = [0, 0, -1])."""
    A1 = dot(k, L)                # Eq. 18
    B1 = dot(m, L)
    A2 = 2.0 * dot(k, V)          # Eq. 19
    B2 = 2.0 * dot(m, V)
    D = dot(k, k)                 # Eq. 21
    E = 2.0 * dot(k, m)
    F = dot(m, m)
    A = A1 * A2 - LV * D          # Eq. 22
    B = A1 * B2 + A2 * B1 - LV * E
    C = B1 * B2 - LV * F
    st[0] = i0
    st[1] = di
    st[2] = B1                    # N.L = A1 x + B1: only its sign is used (the gate)
    st[3] = A1
    st[4] = C                     # p0 = C, dp0 = A + B, d2p = 2A (Eq. 23-24)
    st[5] = A + B
    st[6] = 2.0 * A
    st[7] = F                     # q0 = F, dq0 = D + E, d2q = 2D (Eq. 25-26)
    st[8] = D + E
    st[9] = 2.0 * D


def hybrid_blinn_setup(n, m, k, face, L, V, Hb, LV, i0, di, st):
    """Gouraud's diffuse, the gate and (N.H_b)^2/(N.N) (the exponent halved by the engine)."""
    D = dot(k, k)
    E = 2.0 * dot(k, m)
    st[0] = i0
    st[1] = di
    st[2] = dot(m, L)
    st[3] = dot(k, L)
    st[4] = dot(m, Hb)
    st[5] = dot(k, Hb)
    st[6] = dot(m, m)
    st[7] = D + E
    st[8] = 2.0 * D


def hybrid_diffuse_span(n, st, c, dv, sb):
    """Section 3's diffuse alone: the interpolated intensity, 1 add."""
    i0 = st[0]
    di = st[1]
    for i in range(n):
        dv[i] = i0
        i0 = i0 + di


def hybrid_span(n, st, c, dv, sb):
    """Section 3: 1 add for the diffuse, R.V = p/q with 4 adds and 1 division (Eq. 23-26),
    and 1 add for the gate N.L > 0, which the paper leaves out."""
    i0 = st[0]
    di = st[1]
    g = st[2]
    dg = st[3]
    p = st[4]
    dp = st[5]
    d2p = st[6]
    q = st[7]
    dq = st[8]
    d2q = st[9]
    tiny2 = c[4]
    zero = c[7]
    for i in range(n):
        qq = q
        if qq < tiny2:
            qq = tiny2
        s = p / qq                    # Eq. 17 = p/q
        if g <= zero:
            s = zero                  # no highlight where N.L <= 0
        dv[i] = i0
        sb[i] = s
        i0 = i0 + di
        g = g + dg
        p = p + dp                    # Eq. 23
        dp = dp + d2p                 # Eq. 24
        q = q + dq                    # Eq. 25
        dq = dq + d2q                 # Eq. 26


def hybrid_blinn_span(n, st, c, dv, sb):
    """Hybrid with Blinn's N.H_b: (N.H_b)^2/(N.N) = (N'.H_b)^2, raised to n/2 (as the GL hybrid)."""
    i0 = st[0]
    di = st[1]
    g = st[2]
    dg = st[3]
    h = st[4]
    dh = st[5]
    q = st[6]
    dq = st[7]
    d2q = st[8]
    tiny2 = c[4]
    zero = c[7]
    for i in range(n):
        qq = q
        if qq < tiny2:
            qq = tiny2
        hp = h
        if hp < zero:
            hp = zero
        s = hp * h / qq
        if g <= zero:
            s = zero
        dv[i] = i0
        sb[i] = s
        i0 = i0 + di
        g = g + dg
        h = h + dh
        q = q + dq
        dq = dq + d2q


# --- reflection (Section 4): H = n + N, Eq. 27-32 -------------------------------

def reflection_setup(n, m, k, face, L, V, Hb, LV, i0, di, st):
    """N'.L = p/q (Eq. 29-32): m, k are H's (Eq. 28), face is n. Returns (A2, B2, D, E, F),
    which a highlight's setup shares."""
    A1 = dot(k, L)                # H.L = A1 x + B1
    B1 = dot(m, L)
    A2 = dot(k, face)             # H.n = A2 x + B2
    B2 = dot(m, face)
    A = 2.0 * A1 * A2             # Eq. 30
    B = 2.0 * (A1 * B2 + A2 * B1)
    C = 2.0 * B1 * B2
    D = dot(k, k)                 # Eq. 31: H.H = Dx^2 + Ex + F
    E = 2.0 * dot(k, m)
    F = dot(m, m)
    G = dot(face, L)              # Eq. 32
    a = A - G * D                 # n.L folded into the numerator: (A - GD)x^2 + (B - GE)x + C - GF
    st[0] = C - G * F
    st[1] = a + B - G * E
    st[2] = 2.0 * a
    st[3] = F
    st[4] = D + E
    st[5] = 2.0 * D
    return A2, B2, D, E, F


def _wrapped_quadratic(m, k, face, X, A2, B2, D, E, F, scale, st, o):
    """scale N'.X q = scale (2(H.X)(H.n) - (n.X)(H.H)) as Eq. 30-32 write it for X."""
    A1 = dot(k, X)
    B1 = dot(m, X)
    G = dot(face, X)
    a = 2.0 * A1 * A2 - G * D
    b = 2.0 * (A1 * B2 + A2 * B1) - G * E
    st[o] = scale * (2.0 * B1 * B2 - G * F)
    st[o + 1] = scale * (a + b)
    st[o + 2] = scale * (2.0 * a)


def reflection_rv_setup(n, m, k, face, L, V, Hb, LV, i0, di, st):
    """Reflection's p/q and r = 2N'.V q (Eq. 27 for V), for Eq. 34 with s = 1/q (Section 4.3)."""
    A2, B2, D, E, F = reflection_setup(n, m, k, face, L, V, Hb, LV, i0, di, st)
    _wrapped_quadratic(m, k, face, V, A2, B2, D, E, F, 2.0, st, 6)
    st[9] = LV


def reflection_blinn_setup(n, m, k, face, L, V, Hb, LV, i0, di, st):
    """Reflection's p/q and h = N'.H_b q (Eq. 29 for H_b, Section 4.3)."""
    A2, B2, D, E, F = reflection_setup(n, m, k, face, L, V, Hb, LV, i0, di, st)
    _wrapped_quadratic(m, k, face, Hb, A2, B2, D, E, F, 1.0, st, 6)


def reflection_eq17_setup(n, m, k, face, L, V, Hb, LV, i0, di, st):
    """Reflection's p/q and, on N = H - n, R.V = u/w by Eq. 18-22 (Section 4.3's fast version)."""
    A2_, B2_, D, E_, F_ = reflection_setup(n, m, k, face, L, V, Hb, LV, i0, di, st)
    M0 = m[0] - face[0]           # N = H - n: the same k, m less n
    M1 = m[1] - face[1]
    M2 = m[2] - face[2]
    A1 = dot(k, L)
    B1 = M0 * L[0] + M1 * L[1] + M2 * L[2]
    A2 = 2.0 * dot(k, V)
    B2 = 2.0 * (M0 * V[0] + M1 * V[1] + M2 * V[2])
    E = 2.0 * (k[0] * M0 + k[1] * M1 + k[2] * M2)
    F = M0 * M0 + M1 * M1 + M2 * M2
    A = A1 * A2 - LV * D
    st[6] = B1 * B2 - LV * F
    st[7] = A + A1 * B2 + A2 * B1 - LV * E
    st[8] = 2.0 * A
    st[9] = F
    st[10] = D + E
    st[11] = 2.0 * D


def reflection_diffuse_span(n, st, c, dv, sb):
    """Eq. 29-32: N'.L = p/q, 4 adds and 1 division."""
    p = st[0]
    dp = st[1]
    d2p = st[2]
    q = st[3]
    dq = st[4]
    d2q = st[5]
    tiny2 = c[4]
    for i in range(n):
        qq = q
        if qq < tiny2:
            qq = tiny2
        dv[i] = p / qq
        p = p + dp
        dp = dp + d2p
        q = q + dq
        dq = dq + d2q


def reflection_eq34_span(n, st, c, dv, sb):
    """Section 4.3: s = 1/q, I_d = p s, I_s = r s (p s) - L.V: 6 adds, 1 sub, 3 muls, 1 div."""
    p = st[0]
    dp = st[1]
    d2p = st[2]
    q = st[3]
    dq = st[4]
    d2q = st[5]
    r = st[6]
    dr = st[7]
    d2r = st[8]
    LV = st[9]
    one = c[0]
    tiny2 = c[4]
    for i in range(n):
        qq = q
        if qq < tiny2:
            qq = tiny2
        s = one / qq
        d = p * s
        dv[i] = d
        sb[i] = r * s * d - LV        # Eq. 34 with N' unit
        p = p + dp
        dp = dp + d2p
        q = q + dq
        dq = dq + d2q
        r = r + dr
        dr = dr + d2r


def reflection_blinn_span(n, st, c, dv, sb):
    """Section 4.3: N'.L = p s and N'.H_b = h s, s = 1/q: 6 adds, 2 muls, 1 div."""
    p = st[0]
    dp = st[1]
    d2p = st[2]
    q = st[3]
    dq = st[4]
    d2q = st[5]
    h = st[6]
    dh = st[7]
    d2h = st[8]
    one = c[0]
    tiny2 = c[4]
    for i in range(n):
        qq = q
        if qq < tiny2:
            qq = tiny2
        s = one / qq
        dv[i] = p * s
        sb[i] = h * s
        p = p + dp
        dp = dp + d2p
        q = q + dq
        dq = dq + d2q
        h = h + dh
        dh = dh + d2h


def reflection_eq17_span(n, st, c, dv, sb):
    """Section 4.3's fast R.V: p/q (Eq. 30-32) and u/w (Eq. 18-26 on N = H - n): 8 adds, 2 divs."""
    p = st[0]
    dp = st[1]
    d2p = st[2]
    q = st[3]
    dq = st[4]
    d2q = st[5]
    u = st[6]
    du = st[7]
    d2u = st[8]
    w = st[9]
    dw = st[10]
    d2w = st[11]
    tiny2 = c[4]
    for i in range(n):
        qq = q
        if qq < tiny2:
            qq = tiny2
        ww = w
        if ww < tiny2:
            ww = tiny2
        dv[i] = p / qq
        sb[i] = u / ww
        p = p + dp
        dp = dp + d2p
        q = q + dq
        dq = dq + d2q
        u = u + du
        du = du + d2u
        w = w + dw
        dw = dw + d2w


# --- Phong as a vector loop, constant L and V (N normalized per pixel, Eq. 2) -----

def phong_vector_setup(n, m, k, face, L, V, Hb, LV, i0, di, st):
    for a in range(3):
        st[a] = m[a]
        st[3 + a] = k[a]
        st[6 + a] = L[a]
        st[9 + a] = V[a]
    st[12] = LV


def phong_vector_span(n, st, c, dv, sb):
    """N advanced as a vector, N' = N/|N| (Eq. 2), R.V = 2(N'.V)(N'.L) - L.V (Eq. 9)."""
    nx = st[0]
    ny = st[1]
    nz = st[2]
    kx = st[3]
    ky = st[4]
    kz = st[5]
    lx = st[6]
    ly = st[7]
    lz = st[8]
    vx = st[9]
    vy = st[10]
    vz = st[11]
    LV = st[12]
    one = c[0]
    two = c[1]
    tiny2 = c[4]
    for i in range(n):
        q = nx * nx + ny * ny + nz * nz
        if q < tiny2:
            q = tiny2
        s = one / sqrt(q)
        ux = nx * s
        uy = ny * s
        uz = nz * s
        d = ux * lx + uy * ly + uz * lz
        dv[i] = d
        sb[i] = two * (ux * vx + uy * vy + uz * vz) * d - LV
        nx = nx + kx
        ny = ny + ky
        nz = nz + kz


# --- anchors: not the paper's loops, for comparison -----------------------------

def equal_angle_setup(n, m, k, face, L, V, Hb, LV, i0, di, st):
    """Barrera, Hast, Bengtsson (2004): unit normals at equal angle steps between the
    span's normalized ends; x_{i+1} = 2cos(t) x_i - x_{i-1} for x = N'.L, 2N'.V, N'.H_b.
    Scalars only (no array temporaries: a span's setup allocates nothing)."""
    s1 = 1.0 / math.sqrt(max(dot(m, m), FLOAT64_TINY))
    e0 = m[0] + k[0] * (n - 1)
    e1 = m[1] + k[1] * (n - 1)
    e2 = m[2] + k[2] * (n - 1)
    s2 = 1.0 / math.sqrt(max(e0 * e0 + e1 * e1 + e2 * e2, FLOAT64_TINY))
    a0, a1, a2 = m[0] * s1, m[1] * s1, m[2] * s1            # N1
    b0, b1, b2 = e0 * s2, e1 * s2, e2 * s2                  # N2
    cc = 2.0
    p0, p1, p2 = a0, a1, a2                                 # N at x = -1
    if n > 1:
        T = math.acos(min(max(a0 * b0 + a1 * b1 + a2 * b2, -1.0), 1.0))
        if T >= 1e-9:
            t = T / (n - 1)
            cc = 2.0 * math.cos(t)
            u = math.sin(T - t) / math.sin(T)
            w = math.sin(t) / math.sin(T)
            p0 = cc * a0 - (u * a0 + w * b0)
            p1 = cc * a1 - (u * a1 + w * b1)
            p2 = cc * a2 - (u * a2 + w * b2)
    st[0] = cc
    st[1] = a0 * L[0] + a1 * L[1] + a2 * L[2]
    st[2] = p0 * L[0] + p1 * L[1] + p2 * L[2]
    st[3] = 2.0 * (a0 * V[0] + a1 * V[1] + a2 * V[2])
    st[4] = 2.0 * (p0 * V[0] + p1 * V[1] + p2 * V[2])
    st[5] = a0 * Hb[0] + a1 * Hb[1] + a2 * Hb[2]
    st[6] = p0 * Hb[0] + p1 * Hb[1] + p2 * Hb[2]
    st[7] = LV


def equal_angle_span(n, st, c, dv, sb):
    """Diffuse and R.V = e d - L.V, each dot product 1 mul and 1 sub a pixel."""
    cc = st[0]
    d = st[1]
    dprev = st[2]
    e = st[3]
    eprev = st[4]
    LV = st[7]
    for i in range(n):
        dv[i] = d
        sb[i] = e * d - LV
        t = cc * d - dprev
        dprev = d
        d = t
        t = cc * e - eprev
        eprev = e
        e = t


def equal_angle_blinn_span(n, st, c, dv, sb):
    cc = st[0]
    d = st[1]
    dprev = st[2]
    h = st[5]
    hprev = st[6]
    for i in range(n):
        dv[i] = d
        sb[i] = h
        t = cc * d - dprev
        dprev = d
        d = t
        t = cc * h - hprev
        hprev = h
        h = t


def equal_angle_diffuse_span(n, st, c, dv, sb):
    cc = st[0]
    d = st[1]
    dprev = st[2]
    for i in range(n):
        dv[i] = d
        t = cc * d - dprev
        dprev = d
        d = t


def _taylor(mA, kA, m, k, xc, st, o):
    """Second-order Taylor series of (N.A)/|N| about x = xc, N = m + k x, as forward
    differences from x = 0 into st[o:o + 3] (scalars only)."""
    b = mA + kA * xc
    c0 = m[0] + k[0] * xc
    c1 = m[1] + k[1] * xc
    c2 = m[2] + k[2] * xc
    Q = max(c0 * c0 + c1 * c1 + c2 * c2, TINY2)
    Q1 = 2.0 * (k[0] * c0 + k[1] * c1 + k[2] * c2)
    Q2 = 2.0 * dot(k, k)
    r = 1.0 / math.sqrt(Q)
    f0 = b * r
    f1 = kA * r - 0.5 * b * r ** 3 * Q1
    f2 = -kA * r ** 3 * Q1 + 0.75 * b * r ** 5 * Q1 * Q1 - 0.5 * b * r ** 3 * Q2
    st[o] = f0 - f1 * xc + 0.5 * f2 * xc * xc
    st[o + 1] = f1 + 0.5 * f2 * (1.0 - 2.0 * xc)
    st[o + 2] = f2


def taylor_setup(n, m, k, face, L, V, Hb, LV, i0, di, st):
    """Bishop and Weimer (1986): N'.L and N'.H_b by their Taylor series about the span's centre."""
    xc = 0.5 * (n - 1)
    _taylor(dot(m, L), dot(k, L), m, k, xc, st, 0)
    _taylor(dot(m, Hb), dot(k, Hb), m, k, xc, st, 3)


def taylor_span(n, st, c, dv, sb):
    """2 adds per term; the highlight is Blinn's, as theirs."""
    a = st[0]
    da = st[1]
    d2a = st[2]
    b = st[3]
    db = st[4]
    d2b = st[5]
    for i in range(n):
        dv[i] = a
        sb[i] = b
        a = a + da
        da = da + d2a
        b = b + db
        db = db + d2b


def taylor_diffuse_span(n, st, c, dv, sb):
    a = st[0]
    da = st[1]
    d2a = st[2]
    for i in range(n):
        dv[i] = a
        a = a + da
        da = da + d2a


# Every (setup, span) pair the raster dispatches on, by position (raster.run_paper_loop).
SPANS = (
    (duff_setup, duff_diffuse_span), (duff_rv_setup, duff_eq34_span), (duff_rv_setup, duff_eq33_span),
    (duff_blinn_setup, duff_blinn_span), (duff_eq17_setup, duff_eq17_span),
    (hybrid_diffuse_setup, hybrid_diffuse_span), (hybrid_setup, hybrid_span),
    (hybrid_blinn_setup, hybrid_blinn_span),
    (reflection_setup, reflection_diffuse_span), (reflection_rv_setup, reflection_eq34_span),
    (reflection_blinn_setup, reflection_blinn_span), (reflection_eq17_setup, reflection_eq17_span),
    (phong_vector_setup, phong_vector_span),
    (equal_angle_setup, equal_angle_diffuse_span), (equal_angle_setup, equal_angle_span),
    (equal_angle_setup, equal_angle_blinn_span),
    (taylor_setup, taylor_diffuse_span), (taylor_setup, taylor_span),
)
SPAN_ID = {span.__name__: i for i, (_, span) in enumerate(SPANS)}
SETUP_OF = {span.__name__: setup for setup, span in SPANS}


# --- every method with L and V varying per pixel ------------------------------

def vector_span(n, meth, spec, blinn, wrapv, local, c, N, dN, nf, vdir, EP, dEP,
                ndir, Ldir, npos, FP, dFP, spot, S, axis, kpos, sexp, att, useatt, prevl,
                psub, Fp, idf, didf, dv, sb, fac):
    """N (or H = n + N), E - P and each F - P advanced by forward differences
    (Sections 5, 6: F - P interpolates exactly); L and V normalized (Eq. 35) or
    wrapped (Eq. 36-38) per pixel; the method's N' per pixel as the GL engine's.
    prevl (Section 5.1): every positional light's L' wraps the previous pixel's
    L' (axis[k], set up as normalize(F - P) at the span's start), not S, and
    the spot base is S.L'. Outputs per light j and pixel i: dv[j, i], sb[j, i]
    (hybrid's gated, 0 where N.L <= 0), the spot and attenuation factor fac[j, i]. psub (Section 5's alternative, timed by looptime.py): F - P
    formed per pixel and light from the interpolated E - P = -P and F (camera-relative,
    in Fp) instead of advancing each F - P."""
    one = c[0]
    two = c[1]
    half = c[2]
    three = c[3]
    tiny2 = c[4]
    tiny = c[5]
    afloor = c[6]
    zero = c[7]
    nx = N[0]
    ny = N[1]
    nz = N[2]
    fx = nf[0]
    fy = nf[1]
    fz = nf[2]
    px = fx       # reflection-prev: N' of the previous pixel (setup: N/|N| at the start)
    py = fy
    pz = fz
    ex = EP[0]
    ey = EP[1]
    ez = EP[2]
    vx = vdir[0]
    vy = vdir[1]
    vz = vdir[2]
    NN = one
    for i in range(n):
        if meth == HYBRID:
            NN = nx * nx + ny * ny + nz * nz
            if NN < tiny2:
                NN = tiny2
            ux = nx
            uy = ny
            uz = nz
        elif meth == REFLECTION:
            hh = nx * nx + ny * ny + nz * nz
            if hh < tiny2:
                hh = tiny2
            w = two * (nx * fx + ny * fy + nz * fz) / hh       # Eq. 27
            ux = nx * w - fx
            uy = ny * w - fy
            uz = nz * w - fz
        elif meth == REFLECTION_PREV:
            hx = px + nx                                       # Section 4.1
            hy = py + ny
            hz = pz + nz
            hh = hx * hx + hy * hy + hz * hz
            if hh < tiny2:
                hh = tiny2
            w = two * (hx * px + hy * py + hz * pz) / hh
            ux = hx * w - px
            uy = hy * w - py
            uz = hz * w - pz
            px = ux
            py = uy
            pz = uz
        elif meth == NEWTON:
            t = half * (three - (nx * nx + ny * ny + nz * nz))
            ux = nx * t
            uy = ny * t
            uz = nz * t
        elif meth == UNNORMALIZED:
            ux = nx
            uy = ny
            uz = nz
        else:                                                  # phong (Eq. 2), duff (Eq. 5)
            q = nx * nx + ny * ny + nz * nz
            if q < tiny2:
                q = tiny2
            s = one / sqrt(q)
            ux = nx * s
            uy = ny * s
            uz = nz * s
        if local:
            if wrapv:                                          # Eq. 38
                hx = vdir[0] + ex
                hy = vdir[1] + ey
                hz = vdir[2] + ez
                hh = hx * hx + hy * hy + hz * hz
                if hh < tiny2:
                    hh = tiny2
                w = two * (hx * vdir[0] + hy * vdir[1] + hz * vdir[2]) / hh
                vx = hx * w - vdir[0]
                vy = hy * w - vdir[1]
                vz = hz * w - vdir[2]
            else:
                q = ex * ex + ey * ey + ez * ez
                if q < tiny2:
                    q = tiny2
                s = one / sqrt(q)
                vx = ex * s
                vy = ey * s
                vz = ez * s
        for j in range(ndir + npos):
            if j < ndir:
                lx = Ldir[j, 0]
                ly = Ldir[j, 1]
                lz = Ldir[j, 2]
            else:
                k = j - ndir
                if psub:
                    qx = Fp[k, 0] + ex                         # F - P = F + (E - P), E = 0
                    qy = Fp[k, 1] + ey
                    qz = Fp[k, 2] + ez
                else:
                    qx = FP[k, 0]
                    qy = FP[k, 1]
                    qz = FP[k, 2]
                base = one
                kk = one
                if wrapv:
                    if spot[k] and not prevl:
                        ax = S[k, 0]
                        ay = S[k, 1]
                        az = S[k, 2]
                    else:
                        ax = axis[k, 0]
                        ay = axis[k, 1]
                        az = axis[k, 2]
                    hx = ax + qx
                    hy = ay + qy
                    hz = az + qz
                    hh = hx * hx + hy * hy + hz * hz
                    if hh < tiny2:
                        hh = tiny2
                    ha = hx * ax + hy * ay + hz * az
                    w = two * ha / hh                          # Eq. 36
                    lx = hx * w - ax
                    ly = hy * w - ay
                    lz = hz * w - az
                    if prevl:
                        axis[k, 0] = lx                        # H = L'_{n-1} + L_n (Section 5.1)
                        axis[k, 1] = ly
                        axis[k, 2] = lz
                        base = S[k, 0] * lx + S[k, 1] * ly + S[k, 2] * lz
                    else:
                        base = two * ha * ha / hh - one        # Eq. 37
                    kk = kpos[k]
                else:
                    q = qx * qx + qy * qy + qz * qz
                    if q < tiny2:
                        q = tiny2
                    s = one / sqrt(q)                          # Eq. 35
                    lx = qx * s
                    ly = qy * s
                    lz = qz * s
                    base = S[k, 0] * lx + S[k, 1] * ly + S[k, 2] * lz
                f = one
                if spot[k]:
                    if base < tiny:
                        base = tiny
                    if base > one:
                        base = one
                    f = power(base, sexp[k])                   # Warn
                if useatt:
                    dd = (qx * lx + qy * ly + qz * lz) / kk
                    den = att[k, 0] + dd * (att[k, 1] + dd * att[k, 2])
                    if den < afloor:
                        den = afloor
                    f = f / den
                fac[j, i] = f
            NL = ux * lx + uy * ly + uz * lz
            if meth == HYBRID:
                dv[j, i] = idf[j]
            else:
                dv[j, i] = NL
            if spec:
                if blinn:
                    bx = lx + vx
                    by = ly + vy
                    bz = lz + vz
                    q = bx * bx + by * by + bz * bz
                    if q < tiny2:
                        q = tiny2
                    NH = (ux * bx + uy * by + uz * bz) / sqrt(q)
                    if meth == HYBRID:
                        hpos = NH
                        if hpos < zero:
                            hpos = zero
                        sv = hpos * NH / NN
                    else:
                        sv = NH
                else:
                    NV = ux * vx + uy * vy + uz * vz
                    LVj = lx * vx + ly * vy + lz * vz
                    if meth == HYBRID:
                        sv = two * NL * NV / NN - LVj          # Eq. 10
                    else:
                        sv = two * NV * NL - LVj               # Eq. 9 / 34
                if meth == HYBRID and NL <= zero:
                    sv = zero                                  # hybrid's gate: dv is no N'.L
                sb[j, i] = sv
        nx = nx + dN[0]
        ny = ny + dN[1]
        nz = nz + dN[2]
        if local or psub:
            ex = ex + dEP[0]
            ey = ey + dEP[1]
            ez = ez + dEP[2]
        if not psub:
            for k in range(npos):
                FP[k, 0] = FP[k, 0] + dFP[k, 0]
                FP[k, 1] = FP[k, 1] + dFP[k, 1]
                FP[k, 2] = FP[k, 2] + dFP[k, 2]
        if meth == HYBRID:
            for j in range(ndir + npos):
                idf[j] = idf[j] + didf[j]


def vector_span_args(dt, surface=PHONG, spec=True, blinn=False, wrapv=False, local=False, *, N, dN,
                     nf=(0.0, 0.0, 1.0), vdir=(0.0, 0.0, 1.0), EP=(0.0, 0.0, 0.0), dEP=(0.0, 0.0, 0.0),
                     Ldir=(), FP=(), dFP=(), spot=(), S=(), axis=(), kpos=(), sexp=(), att=(),
                     useatt=False, prevl=False, psub=False, Fp=(), idf=(0.0,), didf=(0.0,)) -> dict:
    """vector_span's arguments after n by name, in its order (outputs dv, sb, fac apart), for
    the callers outside the raster (the loop timer, the counter, the tests): vectors as
    triples, one row per light (directional Ldir, positional FP), an empty sequence one zero
    row (numba wants one); arrays in the state's dtype dt, fresh copies (the loop advances FP,
    axis and idf in place). passes.vector_passes takes the same names less psub and Fp."""
    vec = lambda x: np.array(x, dt).reshape(3)                                  # noqa: E731
    rows = lambda x: np.array(x, dt).reshape(-1, 3) if len(x) else np.zeros((1, 3), dt)   # noqa: E731
    vals = lambda x: np.array(x, dt).reshape(-1) if len(x) else np.zeros(1, dt)          # noqa: E731
    return dict(meth=surface, spec=spec, blinn=blinn, wrapv=wrapv, local=local, c=np.asarray(CONSTANTS, dt),
                N=vec(N), dN=vec(dN), nf=vec(nf), vdir=vec(vdir), EP=vec(EP), dEP=vec(dEP), ndir=len(Ldir),
                Ldir=rows(Ldir), npos=len(FP), FP=rows(FP), dFP=rows(dFP),
                spot=np.array(spot, np.int64).reshape(-1) if len(spot) else np.zeros(1, np.int64),
                S=rows(S), axis=rows(axis), kpos=vals(kpos), sexp=vals(sexp), att=rows(att), useatt=useatt,
                prevl=prevl, psub=psub, Fp=rows(Fp), idf=vals(idf), didf=vals(didf))


def gouraud_span(n, col, dcol, rgb):
    """Gouraud: the vertex colour interpolated (3 adds, one per channel)."""
    r = col[0]
    g = col[1]
    b = col[2]
    for i in range(n):
        rgb[i, 0] = r
        rgb[i, 1] = g
        rgb[i, 2] = b
        r = r + dcol[0]
        g = g + dcol[1]
        b = b + dcol[2]



# --- compiled and counted -----------------------------------------------------

_COMPILED = {}


def _kernel_calls(f, bind):
    """f's globals with every kernel function it calls replaced by bind(that function)."""
    g = dict(f.__globals__)
    for name in f.__code__.co_names:
        v = g.get(name)
        if isinstance(v, types.FunctionType) and v.__module__ == __name__:
            g[name] = bind(v)
    return g


def jit(f, cache=True, inline=False):
    """f compiled with FLAGS (once per function; the kernels it calls compiled alike).
    cache=False: a fresh compile whose LLVM IR can be inspected (mix.py); inline: inlined
    where called (the paper loops into the raster's span dispatch)."""
    key = (f.__name__, cache, inline)
    if key not in _COMPILED:
        import numba
        g = _kernel_calls(f, lambda h: jit(h, cache, inline))
        _COMPILED[key] = numba.njit(**dict(FLAGS, cache=cache, inline="always" if inline else "never"))(
            types.FunctionType(f.__code__, g, f.__name__, f.__defaults__, f.__closure__))
    return _COMPILED[key]


def counting(f):
    """The same code object as `f`, with sqrt counting and the kernels it calls counting too."""
    g = _kernel_calls(f, counting)
    g["sqrt"] = csqrt
    return types.FunctionType(f.__code__, g, f.__name__, f.__defaults__, f.__closure__)


def counted(a, ops):
    """a float or float array as Counted numbers sharing `ops` (arrays become object arrays)."""
    if isinstance(a, np.ndarray) and a.dtype.kind == "f":
        o = np.empty(a.shape, object)
        for idx in np.ndindex(a.shape):
            o[idx] = Counted(float(a[idx]), ops)
        return o
    if isinstance(a, (float, np.floating)):
        return Counted(float(a), ops)
    return a


def count_span(span, n, st, c=CONSTANTS):
    """Run a paper loop for n pixels on Counted state `st`; (ops per pixel, dv, sb)."""
    ops = Ops()
    dv, sb = np.empty(n, object), np.empty(n, object)
    counting(span)(n, counted(np.asarray(st, float), ops), counted(np.asarray(c, float), ops), dv, sb)
    return ops.per_pixel(n), dv, sb


def count_setup(setup, n, m, k, face, L, V, Hb, LV, i0=0.0, di=0.0):
    """Run a setup on Counted inputs; (ops, the state it stores)."""
    ops = Ops()
    st = np.zeros(STATE, object)
    args = [counted(np.asarray(a, float) if not np.isscalar(a) else float(a), ops)
            for a in (m, k, face, L, V, Hb, LV, i0, di)]
    counting(setup)(n, *args, st)
    return {k_: getattr(ops, k_) for k_ in ("adds", "subs", "muls", "divs", "sqrts")}, st


def count_ops(f, n, args, outputs=3):
    """Run vector_span (its arguments after n, floats replaced by Counted numbers sharing
    one Ops) for n pixels; operations per pixel and its outputs (nl = 1)."""
    ops = Ops()
    outs = [np.empty((1, n), object) for _ in range(outputs)]
    counting(f)(n, *[counted(a, ops) for a in args], *outs)
    return ops.per_pixel(n), outs


# --- one operation's cost: float32 latency (a dependent chain) and throughput (8 chains) --

def mul_chain(n, x, a):
    for i in range(n):
        x = x * a
    return x


def div_chain(n, x, a):
    for i in range(n):
        x = x / a
    return x


def sqrt_chain(n, x, a):
    for i in range(n):
        x = sqrt(x)
    return x * a


def sqrt_streams(n, x, a):
    x0 = x
    x1 = x + a
    x2 = x1 + a
    x3 = x2 + a
    x4 = x3 + a
    x5 = x4 + a
    x6 = x5 + a
    x7 = x6 + a
    for i in range(n):
        x0 = sqrt(x0)
        x1 = sqrt(x1)
        x2 = sqrt(x2)
        x3 = sqrt(x3)
        x4 = sqrt(x4)
        x5 = sqrt(x5)
        x6 = sqrt(x6)
        x7 = sqrt(x7)
    return x0 + x1 + x2 + x3 + x4 + x5 + x6 + x7


def mul_streams(n, x, a):
    x0 = x
    x1 = x + a
    x2 = x1 + a
    x3 = x2 + a
    x4 = x3 + a
    x5 = x4 + a
    x6 = x5 + a
    x7 = x6 + a
    for i in range(n):
        x0 = x0 * a
        x1 = x1 * a
        x2 = x2 * a
        x3 = x3 * a
        x4 = x4 * a
        x5 = x5 * a
        x6 = x6 * a
        x7 = x7 * a
    return x0 + x1 + x2 + x3 + x4 + x5 + x6 + x7


def div_streams(n, x, a):
    x0 = x
    x1 = x + a
    x2 = x1 + a
    x3 = x2 + a
    x4 = x3 + a
    x5 = x4 + a
    x6 = x5 + a
    x7 = x6 + a
    for i in range(n):
        x0 = x0 / a
        x1 = x1 / a
        x2 = x2 / a
        x3 = x3 / a
        x4 = x4 / a
        x5 = x5 / a
        x6 = x6 / a
        x7 = x7 / a
    return x0 + x1 + x2 + x3 + x4 + x5 + x6 + x7


# --- Sections 5-6 in isolation: the claims' controlled pairs for a point light and the view --
# Each loop holds its state in local scalars, advances the span's vector by forward differences
# and does the one thing its claim is about, then the same consumer in both loops of a pair
# (dv = N.L' with N the face's normal): nothing else of the vector loop (no spot base, no S.L,
# no highlight), so a pair differs only in the claim. Setups: point_setup, spot_setup.
# State: 0-2 the advanced vector (F - P, E - P, or P), 3-5 its step, 6-8 N, 9-11 S (the wrap
# axis), 12-14 F, 15 the constant -2 (Eq. 38: 2(H.v) = -2 H_z for v = [0, 0, -1]).

def point_setup(n, X0, dX, N, S, F, st):
    """The point-light loops' state: X0 and dX the advanced vector's start and step."""
    for j in range(3):
        st[j] = X0[j]
        st[3 + j] = dX[j]
        st[6 + j] = N[j]
        st[9 + j] = S[j]
        st[12 + j] = F[j]
    st[15] = -2.0


def normalize_span(n, st, c, dv, sb):
    """L = (F - P)/|F - P| (Eq. 35) with F - P advanced (or V = (E - P)/|E - P|): 7 add 9 mul 1 div 1 sqrt."""
    lx = st[0]
    ly = st[1]
    lz = st[2]
    dx = st[3]
    dy = st[4]
    dz = st[5]
    nx = st[6]
    ny = st[7]
    nz = st[8]
    one = c[0]
    for i in range(n):
        s = one / sqrt(lx * lx + ly * ly + lz * lz)
        ux = lx * s
        uy = ly * s
        uz = lz * s
        dv[i] = nx * ux + ny * uy + nz * uz
        lx = lx + dx
        ly = ly + dy
        lz = lz + dz


def normalize_psub_span(n, st, c, dv, sb):
    """As normalize_span with P advanced and L = F - P formed per pixel (Section 5): 3 subs more."""
    px = st[0]
    py = st[1]
    pz = st[2]
    dx = st[3]
    dy = st[4]
    dz = st[5]
    nx = st[6]
    ny = st[7]
    nz = st[8]
    fx = st[12]
    fy = st[13]
    fz = st[14]
    one = c[0]
    for i in range(n):
        lx = fx - px
        ly = fy - py
        lz = fz - pz
        s = one / sqrt(lx * lx + ly * ly + lz * lz)
        ux = lx * s
        uy = ly * s
        uz = lz * s
        dv[i] = nx * ux + ny * uy + nz * uz
        px = px + dx
        py = py + dy
        pz = pz + dz


def fp_raw_span(n, st, c, dv, sb):
    """N.(F - P) with F - P advanced, no normalization: 5 add 3 mul."""
    lx = st[0]
    ly = st[1]
    lz = st[2]
    dx = st[3]
    dy = st[4]
    dz = st[5]
    nx = st[6]
    ny = st[7]
    nz = st[8]
    for i in range(n):
        dv[i] = nx * lx + ny * ly + nz * lz
        lx = lx + dx
        ly = ly + dy
        lz = lz + dz


def psub_raw_span(n, st, c, dv, sb):
    """N.(F - P) with P advanced and F - P formed per pixel: 3 subs more than fp_raw_span."""
    px = st[0]
    py = st[1]
    pz = st[2]
    dx = st[3]
    dy = st[4]
    dz = st[5]
    nx = st[6]
    ny = st[7]
    nz = st[8]
    fx = st[12]
    fy = st[13]
    fz = st[14]
    for i in range(n):
        dv[i] = nx * (fx - px) + ny * (fy - py) + nz * (fz - pz)
        px = px + dx
        py = py + dy
        pz = pz + dz


def wrap_light_span(n, st, c, dv, sb):
    """L' = 2H(H.S)/(H.H) - S, H = S + L (Eq. 36), F - P advanced: 12 add 3 sub 13 mul 1 div."""
    lx = st[0]
    ly = st[1]
    lz = st[2]
    dx = st[3]
    dy = st[4]
    dz = st[5]
    nx = st[6]
    ny = st[7]
    nz = st[8]
    sx = st[9]
    sy = st[10]
    sz = st[11]
    two = c[1]
    for i in range(n):
        hx = sx + lx
        hy = sy + ly
        hz = sz + lz
        t = two * (hx * sx + hy * sy + hz * sz) / (hx * hx + hy * hy + hz * hz)
        ux = hx * t - sx
        uy = hy * t - sy
        uz = hz * t - sz
        dv[i] = nx * ux + ny * uy + nz * uz
        lx = lx + dx
        ly = ly + dy
        lz = lz + dz


def wrap_view_span(n, st, c, dv, sb):
    """V' = 2H(H.v)/(H.H) - v, H = v + V (Eq. 38) about the paper's v = [0, 0, -1], E - P advanced:
    v's zero components drop H_x's and H_y's additions, H.v's x and y products and -v's x and
    y subtractions, so 8 add 1 sub 10 mul 1 div."""
    vx = st[0]
    vy = st[1]
    vz = st[2]
    dx = st[3]
    dy = st[4]
    dz = st[5]
    nx = st[6]
    ny = st[7]
    nz = st[8]
    mtwo = st[15]
    one = c[0]
    for i in range(n):
        hz = vz - one                                       # H = V + v
        t = mtwo * hz / (vx * vx + vy * vy + hz * hz)       # 2(H.v)/(H.H), H.v = -H_z
        ux = vx * t
        uy = vy * t
        uz = hz * t + one                                   # - v
        dv[i] = nx * ux + ny * uy + nz * uz
        vx = vx + dx
        vy = vy + dy
        vz = vz + dz


def spot_setup(n, X0, dX, N, S, F, st):
    """Section 5.1's spot factor along a span, L = F - P linear in x: H = S + L is linear, so
    H.S (like S.L) is linear and H.H (like L.L) quadratic: forward differences for both pairs."""
    H0 = [S[j] + X0[j] for j in range(3)]
    st[0] = dot(H0, S)                  # u = H.S and its step (Eq. 37)
    st[1] = dot(dX, S)
    st[2] = dot(H0, H0)                 # q = H.H, its first and second differences
    st[3] = 2.0 * dot(H0, dX) + dot(dX, dX)
    st[4] = 2.0 * dot(dX, dX)
    st[5] = dot(S, X0)                  # p = S.L and its step (the normalized spot factor)
    st[6] = dot(S, dX)
    st[7] = dot(X0, X0)                 # q = L.L, its differences
    st[8] = 2.0 * dot(X0, dX) + dot(dX, dX)
    st[9] = 2.0 * dot(dX, dX)


def spot_eq37_span(n, st, c, dv, sb):
    """S.L' = 2(H.S)^2/(H.H) - 1 (Eq. 37) by recurrences: 3 add 1 sub 2 mul 1 div."""
    u = st[0]
    du = st[1]
    q = st[2]
    dq = st[3]
    d2q = st[4]
    one = c[0]
    two = c[1]
    for i in range(n):
        dv[i] = two * (u * u) / q - one
        u = u + du
        q = q + dq
        dq = dq + d2q


def spot_normalize_span(n, st, c, dv, sb):
    """S.L/|L| by recurrences (S.L linear, L.L quadratic): 3 add 1 div 1 sqrt."""
    p = st[5]
    dp = st[6]
    q = st[7]
    dq = st[8]
    d2q = st[9]
    for i in range(n):
        dv[i] = p / sqrt(q)
        p = p + dp
        q = q + dq
        dq = dq + d2q
