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
(n, st, c, dv, sb). Which pairs exist is the one table, shading/methods.py
LOOPS: each entry names its setup and span function here, SPANS resolves
them in its order (the raster's dispatch is generated from it:
raster.run_paper_loop) and each span's docstring ends with the entry's
counts. The frames run these functions (raster.py), and the lab
(pyrender_app/measure/: the drift study, the loop timer, the operation
counter, the instruction mix) runs the same ones: the counter in Python on
Counted numbers (the calls and sqrt rebound to counting versions), so the
counted setup and loop are the timed ones and the frames' own. Where L or V
varies per pixel a frame runs the vector loop instead (passes.py), and the
lab counts and times that one too. Setups compute in the attributes' float64 and round to the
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


from ..constants import ATTEN_FLOOR, FLOAT64_TINY, TINY, TINY2
from ..shading.methods import LOOPS

sqrt = math.sqrt
power = math.pow

CONSTANTS = (1.0, 2.0, 0.5, 3.0, TINY2, TINY, ATTEN_FLOOR, 0.0)   # reference.py's guards
FLAGS = dict(cache=True, fastmath=False, error_model="numpy", nogil=True, boundscheck=False)
STATE = 16                                                    # st's length: the largest setup's

# the vector loop's surfaces (N' per pixel, passes.surface)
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
    """Eq. 5-8: I_d = p/sqrt(q)."""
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
    """Section 4.2: Duff's p/sqrt(q) and Eq. 17's fast form u/q."""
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
    """Section 3's diffuse alone: the interpolated intensity."""
    i0 = st[0]
    di = st[1]
    for i in range(n):
        dv[i] = i0
        i0 = i0 + di


def hybrid_span(n, st, c, dv, sb):
    """Section 3: the interpolated diffuse, R.V = p/q (Eq. 23-26) and the gate N.L > 0's
    recurrence."""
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
    """Eq. 29-32: N'.L = p/q."""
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
    """Section 4.3: s = 1/q, I_d = p s, I_s = r s (p s) - L.V."""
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
    """Section 4.3: N'.L = p s and N'.H_b = h s, s = 1/q."""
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
    """Section 4.3's fast R.V: p/q (Eq. 30-32) and u/w (Eq. 18-26 on N = H - n)."""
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
# --- the one table's functions ---------------------------------------------------
# shading/methods.py LOOPS names each paper loop's setup and span function; here they are
# resolved, in its order (raster.run_paper_loop's branch numbers), so no second list exists:
# a name with no function here fails at import.

def _counts(ops: dict) -> str:
    return ", ".join(f"{v} {k}" for k, v in ops.items() if v) or "nothing"


def _resolve(loops):
    spans = []
    for lid, p in loops.items():
        setup, span = globals()[p.setup], globals()[p.span]
        paper = f"the paper's count {_counts(p.paper)}" if p.paper else "no count in the paper"
        span.__doc__ = (span.__doc__ or "").rstrip() + (
            f"\n\n    LOOPS[{lid!r}] (Section {p.section}): {paper}"
            + (f", plus {_counts(p.unstated)} it leaves out" if p.unstated else "") + " per pixel.")
        spans.append((setup, span))
    return tuple(spans)


SPANS = _resolve(LOOPS)                          # (setup, span) per loop id, in LOOPS' order
LOOP_NUMBER = {lid: i for i, lid in enumerate(LOOPS)}   # loop id -> its branch number
LOOP_AT = tuple(LOOPS.values())                  # branch number -> the loop's table entry
SPAN_ID = {span.__name__: i for i, (_, span) in enumerate(SPANS)}
SETUP_OF = {span.__name__: setup for setup, span in SPANS}
LOOP_OF = {p.span: p for p in LOOPS.values()}    # span function name -> its table entry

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



# --- compiled -----------------------------------------------------------------

_COMPILED = {}


def _kernel_calls(f, bind):
    """f's globals with every function of its own module it calls replaced by bind(that function)."""
    g = dict(f.__globals__)
    for name in f.__code__.co_names:
        v = g.get(name)
        if isinstance(v, types.FunctionType) and v.__module__ == f.__module__:
            g[name] = bind(v)
    return g


def jit(f, cache=True, inline=False):
    """f compiled with FLAGS (once per function; the kernels it calls compiled alike).
    cache=False: a fresh compile whose LLVM IR can be inspected (measure/mix.py); inline: inlined
    where called (the paper loops into the raster's span dispatch), as is a function marked
    `f.inline = True` (a lab loop's state reader, measure/point_loops.py)."""
    inline = inline or getattr(f, "inline", False)
    key = (f.__module__, f.__name__, cache, inline)
    if key not in _COMPILED:
        import numba
        g = _kernel_calls(f, lambda h: jit(h, cache, inline))
        _COMPILED[key] = numba.njit(**dict(FLAGS, cache=cache, inline="always" if inline else "never"))(
            types.FunctionType(f.__code__, g, f.__name__, f.__defaults__, f.__closure__))
    return _COMPILED[key]
