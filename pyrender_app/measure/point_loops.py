"""Sections 5-6's experiment loops: the lab's controlled pairs for a point light and the view.

Not the engine's loop: the frames run the vector passes (scanline/passes.py), which do
all of a pixel's work; each loop here does one thing, so that a timed pair (looptime.py's
POINT_LOOPS) differs only in what its claim is about: F - P advanced or formed per pixel
from P (Section 5), L normalized (Eq. 35) or wrapped (Eq. 36), V normalized or wrapped (Eq.
38), the spot factor by Eq. 37 or normalized. Plain-scalar functions, compiled by
kernels.jit with the engine's flags and counted on Counted numbers as the paper loops are.

The loops share the reading of their state (`_advanced`, `_light`) and Eq. 35's N.L
(`_unit_dot`): helpers marked for kernels.jit to inline in numba's IR, so each loop compiles
to the machine code it had with them written out (compared instruction by instruction, both
precisions, when they were folded) and both loops of a pair keep their state in registers alike. What stays written
out in each loop is its pixel loop's own step: which vector it advances and what it forms
from it, the difference its pair times.
"""

from __future__ import annotations

import math

from ..scanline.kernels import dot

sqrt = math.sqrt     # a module name, so that the counter rebinds it (opcount.counting)

# --- Sections 5-6 in isolation: the claims' controlled pairs for a point light and the view --
# Each loop holds its state in local scalars, advances the span's vector by forward differences
# and does the one thing its claim is about, then the same consumer in both loops of a pair
# (dv = N.L' with N the face's normal): nothing else of the vector loop (no spot base, no S.L,
# no highlight), so a pair differs only in the claim. Setups: point_setup, spot_setup.
# State: 0-2 the advanced vector (F - P, E - P, or P), 3-5 its step, 6-8 N, 9-11 S (the wrap
# axis), 12-14 F, 15 the constant -2 (Eq. 38: 2(H.v) = -2 H_z for v = [0, 0, -1]).

def _advanced(st):
    """The advanced vector, its step and N (state 0-8), read into locals once before the pixel
    loop: both loops of a pair read theirs alike, and the loop holds them in registers."""
    return st[0], st[1], st[2], st[3], st[4], st[5], st[6], st[7], st[8]


def _light(st):
    """F (state 12-14), for the loops that form F - P per pixel from P."""
    return st[12], st[13], st[14]


# kernels.jit inlines these in numba's IR: each loop compiles to the machine code it had written out
_advanced.inline = _light.inline = True


def _unit_dot(nx, ny, nz, lx, ly, lz, one):
    """N.L with L normalized (Eq. 35): 4 add 9 mul 1 div 1 sqrt, alike in either loop of a pair."""
    s = one / sqrt(lx * lx + ly * ly + lz * lz)
    ux = lx * s
    uy = ly * s
    uz = lz * s
    return nx * ux + ny * uy + nz * uz


_unit_dot.inline = True     # inlined as _advanced is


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
    lx, ly, lz, dx, dy, dz, nx, ny, nz = _advanced(st)
    one = c[0]
    for i in range(n):
        dv[i] = _unit_dot(nx, ny, nz, lx, ly, lz, one)
        lx = lx + dx
        ly = ly + dy
        lz = lz + dz


def normalize_psub_span(n, st, c, dv, sb):
    """As normalize_span with P advanced and L = F - P formed per pixel (Section 5): 3 subs more."""
    px, py, pz, dx, dy, dz, nx, ny, nz = _advanced(st)
    fx, fy, fz = _light(st)
    one = c[0]
    for i in range(n):
        lx = fx - px
        ly = fy - py
        lz = fz - pz
        dv[i] = _unit_dot(nx, ny, nz, lx, ly, lz, one)
        px = px + dx
        py = py + dy
        pz = pz + dz


def fp_raw_span(n, st, c, dv, sb):
    """N.(F - P) with F - P advanced, no normalization: 5 add 3 mul."""
    lx, ly, lz, dx, dy, dz, nx, ny, nz = _advanced(st)
    for i in range(n):
        dv[i] = nx * lx + ny * ly + nz * lz
        lx = lx + dx
        ly = ly + dy
        lz = lz + dz


def psub_raw_span(n, st, c, dv, sb):
    """N.(F - P) with P advanced and F - P formed per pixel: 3 subs more than fp_raw_span."""
    px, py, pz, dx, dy, dz, nx, ny, nz = _advanced(st)
    fx, fy, fz = _light(st)
    for i in range(n):
        dv[i] = nx * (fx - px) + ny * (fy - py) + nz * (fz - pz)
        px = px + dx
        py = py + dy
        pz = pz + dz


def wrap_light_span(n, st, c, dv, sb):
    """L' = 2H(H.S)/(H.H) - S, H = S + L (Eq. 36), F - P advanced: 12 add 3 sub 13 mul 1 div."""
    lx, ly, lz, dx, dy, dz, nx, ny, nz = _advanced(st)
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
    vx, vy, vz, dx, dy, dz, nx, ny, nz = _advanced(st)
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
