"""Span inner loops: one plain-scalar function per method, compiled by numba.

Each loop starts from the span's first pixel with state set up by raster.py
(the recurrence coefficients of the paper) and advances it by forward
differences, writing per pixel and light three numbers: the diffuse value
`dv` (N'.L, or hybrid's interpolated vertex intensity), the gate `gv` (N'.L,
whose sign switches the highlight on) and the highlight base `sb`. Pow,
the material and the sum over lights come after (raster.combine): the paper
leaves them out of its counts (Section 1), and so does `count_ops`.

The same code object runs compiled (`jit(f)`) and, for `count_ops`, in
Python on `Counted` numbers with `sqrt` rebound to the counting square root:
the counts are those of the loop that is timed. Constants come in the array
`c` of the state's dtype (a float literal would promote float32 state to
float64 in numba): c = [1, 2, 1/2, 3, TINY2, TINY, ATTEN_FLOOR, 0].
"""

from __future__ import annotations

import math
import types

import numpy as np

from .counted import Counted, Ops, csqrt

sqrt = math.sqrt
power = math.pow

CONSTANTS = (1.0, 2.0, 0.5, 3.0, 1e-30, 1e-30, 1e-6, 0.0)   # reference.py's guards

# vector_span's surfaces (N' per pixel)
PHONG, NEWTON, UNNORMALIZED, DUFF, HYBRID, REFLECTION, REFLECTION_PREV = range(7)
# raster.shade_span's inner loops
VECTOR_LOOP, DUFF_LOOP, EQ33_LOOP, EQ17_LOOP, HYBRID_LOOP, REFLECTION_LOOP, FASTRV_LOOP, \
    EQUAL_ANGLE_LOOP, TAYLOR_LOOP, GOURAUD_LOOP = range(10)
# span-end modifiers: Section 3's normalized edge normals (F = 1); Fig. 3's wrapped ones
MODIFY_NONE, MODIFY_NORMALIZE, MODIFY_WRAP = range(3)


# --- Duff's family (Sections 1.2, 4.2): N.N = q by second differences ----------

def duff_span(n, nl, spec, blinn, c, p, dp, q, dq, d2q, r, dr, rb, drb, LV, dv, gv, sb):
    """Eq. 3-8 diffuse p/sqrt(q); highlight Eq. 34 I_s = r s p s - L.V (r = 2N.V,
    s = 1/sqrt(q) shared) or Blinn's r_j s (r_j = N.H_j, Section 4.2)."""
    one = c[0]
    tiny2 = c[4]
    for i in range(n):
        qq = q
        if qq < tiny2:
            qq = tiny2
        if spec:
            s = one / sqrt(qq)
            if not blinn:
                rs = r * s
            for j in range(nl):
                d = p[j] * s                       # Eq. 5 with the shared s
                dv[i, j] = d
                gv[i, j] = d
                if blinn:
                    sb[i, j] = rb[j] * s           # N'.H
                    rb[j] = rb[j] + drb[j]
                else:
                    sb[i, j] = rs * d - LV[j]      # Eq. 34
                p[j] = p[j] + dp[j]                # Eq. 6
            if not blinn:
                r = r + dr
        else:
            sq = sqrt(qq)
            for j in range(nl):
                d = p[j] / sq                      # Eq. 5
                dv[i, j] = d
                gv[i, j] = d
                p[j] = p[j] + dp[j]                # Eq. 6
        q = q + dq                                 # Eq. 7
        dq = dq + d2q                              # Eq. 8


def duff_eq33_span(n, nl, c, p, dp, q, dq, d2q, r, dr, LV, dv, gv, sb):
    """Eq. 33: R.V = r p/q - L.V beside Duff's p/sqrt(q): two divisions."""
    tiny2 = c[4]
    for i in range(n):
        qq = q
        if qq < tiny2:
            qq = tiny2
        sq = sqrt(qq)
        for j in range(nl):
            d = p[j] / sq                          # Eq. 5
            dv[i, j] = d
            gv[i, j] = d
            sb[i, j] = r * (p[j] / qq) - LV[j]     # Eq. 33
            p[j] = p[j] + dp[j]
        q = q + dq
        dq = dq + d2q
        r = r + dr


def duff_eq17_span(n, nl, c, p, dp, q, dq, d2q, u, du, d2u, dv, gv, sb):
    """Eq. 17's fast form (Eq. 22-26: R.V = u/q, u quadratic) beside Duff's p/sqrt(q)."""
    tiny2 = c[4]
    for i in range(n):
        qq = q
        if qq < tiny2:
            qq = tiny2
        sq = sqrt(qq)
        for j in range(nl):
            d = p[j] / sq
            dv[i, j] = d
            gv[i, j] = d
            sb[i, j] = u[j] / qq                   # Eq. 17 as p/q of Eq. 23-26
            p[j] = p[j] + dp[j]
            u[j] = u[j] + du[j]
            du[j] = du[j] + d2u[j]
        q = q + dq
        dq = dq + d2q


# --- hybrid (Section 3) ----------------------------------------------------

def hybrid_span(n, nl, spec, blinn, c, idf, didf, g, dg, u, du, d2u, q, dq, d2q, dv, gv, sb):
    """Diffuse: the vertex intensity interpolated (1 add). Highlight Eq. 18-26:
    R.V = u/q with u (Eq. 22) and q = N.N (Eq. 21) by second differences; the
    gate N.L > 0 needs N.L (g, 1 add). Blinn: (N.H)^2/(N.N), exponent halved."""
    tiny2 = c[4]
    zero = c[7]
    for i in range(n):
        for j in range(nl):
            dv[i, j] = idf[j]
            idf[j] = idf[j] + didf[j]
        if spec:
            qq = q
            if qq < tiny2:
                qq = tiny2
            for j in range(nl):
                gv[i, j] = g[j]
                g[j] = g[j] + dg[j]
                if blinn:
                    h = u[j]
                    if h < zero:
                        h = zero
                    sb[i, j] = h * u[j] / qq
                    u[j] = u[j] + du[j]
                else:
                    sb[i, j] = u[j] / qq           # Eq. 17 / 23-26: p/q
                    u[j] = u[j] + du[j]            # Eq. 23
                    du[j] = du[j] + d2u[j]         # Eq. 24
            q = q + dq                             # Eq. 25
            dq = dq + d2q                          # Eq. 26


# --- reflection (Section 4): H = n + N, q = H.H ------------------------------

def reflection_span(n, nl, spec, blinn, c, p, dp, d2p, q, dq, d2q, r, dr, d2r, h, dh, d2h,
                    LV, dv, gv, sb):
    """Eq. 30-32: N'.L = p/q, n.L folded into p (4 adds, 1 division). Highlight
    by Eq. 34 with r = 2N'.V q from Eq. 27 (Section 4.3: 6 adds, 1 sub, 3 muls,
    1 div) or Blinn's N'.H = h/q (Eq. 29 with H_b: 6 adds, 2 muls, 1 div)."""
    one = c[0]
    tiny2 = c[4]
    for i in range(n):
        qq = q
        if qq < tiny2:
            qq = tiny2
        if spec:
            s = one / qq
            if not blinn:
                rs = r * s
            for j in range(nl):
                d = p[j] * s
                dv[i, j] = d
                gv[i, j] = d
                if blinn:
                    sb[i, j] = h[j] * s
                    h[j] = h[j] + dh[j]
                    dh[j] = dh[j] + d2h[j]
                else:
                    sb[i, j] = rs * d - LV[j]      # Eq. 34, s of a unit N'
                p[j] = p[j] + dp[j]
                dp[j] = dp[j] + d2p[j]
            if not blinn:
                r = r + dr
                dr = dr + d2r
        else:
            for j in range(nl):
                d = p[j] / qq                      # Eq. 29 as p/q (Eq. 30-32)
                dv[i, j] = d
                gv[i, j] = d
                p[j] = p[j] + dp[j]
                dp[j] = dp[j] + d2p[j]
        q = q + dq
        dq = dq + d2q


def reflection_fastrv_span(n, nl, c, p, dp, d2p, q, dq, d2q, u, du, d2u, w, dw, d2w, dv, gv, sb):
    """Section 4.3's 'fast version': diffuse by Eq. 30-32 (p/q, q = H.H) and
    R.V by Eq. 18-26 on N = H - n (u/w, w = N.N): 8 adds, 2 divisions."""
    tiny2 = c[4]
    for i in range(n):
        qq = q
        if qq < tiny2:
            qq = tiny2
        ww = w
        if ww < tiny2:
            ww = tiny2
        for j in range(nl):
            d = p[j] / qq
            dv[i, j] = d
            gv[i, j] = d
            sb[i, j] = u[j] / ww
            p[j] = p[j] + dp[j]
            dp[j] = dp[j] + d2p[j]
            u[j] = u[j] + du[j]
            du[j] = du[j] + d2u[j]
        q = q + dq
        dq = dq + d2q
        w = w + dw
        dw = dw + d2w


# --- anchors -------------------------------------------------------------

def equal_angle_span(n, nl, spec, blinn, c, cc, d, dprev, e, eprev, h, hprev, LV, dv, gv, sb):
    """Barrera, Hast, Bengtsson (2004): unit normals at equal angle steps, every
    dot product with a constant vector by the Chebyshev recurrence
    x_{i+1} = 2cos(t) x_i - x_{i-1} (1 mul, 1 sub). Highlight R.V = e d - L.V
    with e = 2N'.V, or N'.H."""
    for i in range(n):
        if spec and not blinn:
            ev = e
        for j in range(nl):
            dv[i, j] = d[j]
            gv[i, j] = d[j]
            if spec:
                if blinn:
                    sb[i, j] = h[j]
                    t = cc * h[j] - hprev[j]
                    hprev[j] = h[j]
                    h[j] = t
                else:
                    sb[i, j] = ev * d[j] - LV[j]
            t = cc * d[j] - dprev[j]
            dprev[j] = d[j]
            d[j] = t
        if spec and not blinn:
            t = cc * e - eprev
            eprev = e
            e = t


def taylor_span(n, nl, spec, a, da, d2a, b, db, d2b, dv, gv, sb):
    """Bishop and Weimer (1986): N'.L and N'.H_b replaced by their second-order
    Taylor series about the span's centre, evaluated by second differences
    (2 adds each); the highlight is Blinn's, as theirs."""
    for i in range(n):
        for j in range(nl):
            dv[i, j] = a[j]
            gv[i, j] = a[j]
            a[j] = a[j] + da[j]
            da[j] = da[j] + d2a[j]
            if spec:
                sb[i, j] = b[j]
                b[j] = b[j] + db[j]
                db[j] = db[j] + d2b[j]


# --- every method with L and V varying per pixel ------------------------------

def vector_span(n, meth, spec, blinn, wrapv, local, c, N, dN, nf, vdir, EP, dEP,
                ndir, Ldir, npos, FP, dFP, spot, S, axis, kpos, sexp, att, useatt, prevl,
                psub, Fp, idf, didf, dv, gv, sb, fac):
    """N (or H = n + N), E - P and each F - P advanced by forward differences
    (Sections 5, 6: F - P interpolates exactly); L and V normalized (Eq. 35) or
    wrapped (Eq. 36-38) per pixel; the method's N' per pixel as the GL engine's.
    prevl (Section 5.1): every positional light's L' wraps the previous pixel's
    L' (axis[k], set up as normalize(F - P) at the span's start), not S, and
    the spot base is S.L'. psub (Section 5's alternative, timed by looptime.py): F - P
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
                fac[i, j] = f
            NL = ux * lx + uy * ly + uz * lz
            gv[i, j] = NL
            if meth == HYBRID:
                dv[i, j] = idf[j]
            else:
                dv[i, j] = NL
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
                        sb[i, j] = hpos * NH / NN
                    else:
                        sb[i, j] = NH
                else:
                    NV = ux * vx + uy * vy + uz * vz
                    LVj = lx * vx + ly * vy + lz * vz
                    if meth == HYBRID:
                        sb[i, j] = two * NL * NV / NN - LVj    # Eq. 10
                    else:
                        sb[i, j] = two * NV * NL - LVj         # Eq. 9 / 34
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


RECURRENCE_LOOPS = (duff_span, duff_eq33_span, duff_eq17_span, hybrid_span, reflection_span,
                    reflection_fastrv_span, equal_angle_span, taylor_span)


# --- compiled and counted -----------------------------------------------------

def jit(f):
    import numba
    return numba.njit(cache=True, fastmath=False, nogil=True)(f)


def counting(f):
    """The same code object as `f`, with sqrt counting (for count_ops)."""
    g = dict(f.__globals__)
    g["sqrt"] = csqrt
    return types.FunctionType(f.__code__, g, f.__name__, f.__defaults__, f.__closure__)


def count_ops(f, n, args, nl=1, outputs=3, pass_nl=True):
    """Run span loop `f` for n pixels on Counted state; operations per pixel.

    `args` are the loop's arguments after (n, nl) with every float replaced by
    a Counted sharing one Ops (arrays become object arrays); vector_span takes
    no nl (pass_nl=False) and writes 4 outputs."""
    ops = Ops()

    def wrap(a):
        if isinstance(a, np.ndarray) and a.dtype.kind == "f":
            o = np.empty(a.shape, object)
            for idx in np.ndindex(a.shape):
                o[idx] = Counted(float(a[idx]), ops)
            return o
        if isinstance(a, float):
            return Counted(a, ops)
        return a

    outs = [np.empty((n, nl), object) for _ in range(outputs)]
    wrapped = [wrap(a) for a in args]
    head = (n, nl) if pass_nl else (n,)
    counting(f)(*head, *wrapped, *outs)
    return ops.per_pixel(n), outs
