"""The frame's vector loop (L and V varying per pixel) as passes over a span.

A frame runs this loop wherever L or V varies (point and spot lights, a local
viewer, the methods without a paper loop), and the lab counts and times this same
code (pyrender_app/measure/: opcount.vector_ops runs vector_passes' Python on Counted
numbers, looptime times it compiled). Each pass runs over the whole span and does one
thing: the forward differences of N, E - P and F - P (three independent chains per
pass, so their add latencies overlap), then N' per pixel, V, and per light L, its spot
and attenuation factor, N'.L and the highlight's base. The options are tested once per
span, outside the passes, and a pass with no dependence between pixels compiles to
8-wide SIMD (vsqrtps, vdivps; docs/benchmarks.md, scan-line frames).

A dot product is (x x' + y y') + z z'; a floor is `if q < floor: q = floor`, so a NaN
stays NaN. sqrt and pow are called through this module's names, which the counter rebinds.
"""

from __future__ import annotations

import math

from .cache import configure

configure()                              # before numba reads its configuration
import numba  # noqa: E402

from . import kernels as K  # noqa: E402

# the passes make no array: compiled without numba's reference counting, so the row views of
# the scratch they take and pass on cost no atomic count updates (7% of a frame in perf)
jit = numba.njit(**K.FLAGS, _nrt=False)
sqrt = math.sqrt
power = math.pow

# rows of the scratch array `sc` (ROWS x W, the state's dtype), one quantity each
R_N, R_U, R_E, R_V, R_Q, R_L = 0, 3, 6, 9, 12, 15   # N, N', E - P, V, F - P, L: 3 rows each
R_NN, R_BASE = 18, 19                              # hybrid's N.N; a light's spot base
ROWS = 20


@jit
def advance(n, a, d, x, y, z):
    """x[i], y[i], z[i] = a + i d by forward differences (three chains in one loop)."""
    ax = a[0]
    ay = a[1]
    az = a[2]
    dx = d[0]
    dy = d[1]
    dz = d[2]
    for i in range(n):
        x[i] = ax
        y[i] = ay
        z[i] = az
        ax = ax + dx
        ay = ay + dy
        az = az + dz


@jit
def advance_two(n, a, d, x, y, z, b, e, u, v, w):
    """advance for a, d into x, y, z and for b, e into u, v, w in one loop: six independent
    chains, so each pixel costs one add's latency, not two."""
    ax = a[0]
    ay = a[1]
    az = a[2]
    dx = d[0]
    dy = d[1]
    dz = d[2]
    bx = b[0]
    by = b[1]
    bz = b[2]
    ex = e[0]
    ey = e[1]
    ez = e[2]
    for i in range(n):
        x[i] = ax
        y[i] = ay
        z[i] = az
        u[i] = bx
        v[i] = by
        w[i] = bz
        ax = ax + dx
        ay = ay + dy
        az = az + dz
        bx = bx + ex
        by = by + ey
        bz = bz + ez


@jit
def fill(n, a, x, y, z):
    for i in range(n):
        x[i] = a[0]
        y[i] = a[1]
        z[i] = a[2]


@jit
def unit(n, one, tiny2, x, y, z, ux, uy, uz):
    """u = x / |x| (Eq. 2, 35), |x|^2 floored at TINY2 (a zero vector gives 0, not NaN)."""
    for i in range(n):
        q = x[i] * x[i] + y[i] * y[i] + z[i] * z[i]
        if q < tiny2:
            q = tiny2
        s = one / sqrt(q)
        ux[i] = x[i] * s
        uy[i] = y[i] * s
        uz[i] = z[i] * s


@jit
def wrap(n, c, a, x, y, z, ux, uy, uz, base, want_base):
    """u = x wrapped about the unit axis a: H = a + x, u = 2 (H.a)/(H.H) H - a (Eq. 27, 36,
    38), H.H floored at TINY2 (x opposite a); base = 2 (H.a)^2/(H.H) - 1 (Eq. 37)."""
    one = c[0]
    two = c[1]
    tiny2 = c[4]
    a0 = a[0]
    a1 = a[1]
    a2 = a[2]
    for i in range(n):
        hx = a0 + x[i]
        hy = a1 + y[i]
        hz = a2 + z[i]
        hh = hx * hx + hy * hy + hz * hz
        if hh < tiny2:
            hh = tiny2
        ha = hx * a0 + hy * a1 + hz * a2
        w = two * ha / hh
        ux[i] = hx * w - a0
        uy[i] = hy * w - a1
        uz[i] = hz * w - a2
        if want_base:
            base[i] = two * ha * ha / hh - one


@jit
def wrap_previous(n, c, a, x, y, z, ux, uy, uz, S, base, want_base):
    """u_i = x_i wrapped about u_{i-1}, u_{-1} = a (updated in place to the last u): Section
    4.1's N' about the previous pixel's, 5.1's L' about the previous L'; base = S.u_i."""
    two = c[1]
    tiny2 = c[4]
    ax = a[0]
    ay = a[1]
    az = a[2]
    for i in range(n):
        hx = ax + x[i]
        hy = ay + y[i]
        hz = az + z[i]
        hh = hx * hx + hy * hy + hz * hz
        if hh < tiny2:
            hh = tiny2
        ha = hx * ax + hy * ay + hz * az
        w = two * ha / hh
        ax = hx * w - ax
        ay = hy * w - ay
        az = hz * w - az
        ux[i] = ax
        uy[i] = ay
        uz[i] = az
        if want_base:
            base[i] = S[0] * ax + S[1] * ay + S[2] * az
    a[0] = ax
    a[1] = ay
    a[2] = az


@jit
def surface(n, meth, c, nf, sc):
    """N' per pixel from N (rows R_N) into rows R_U, one branch per method (nf: the
    face normal; reflection-prev's N'_{-1}, left at the span's last N')."""
    one = c[0]
    two = c[1]
    half = c[2]
    three = c[3]
    tiny2 = c[4]
    nx, ny, nz = sc[R_N], sc[R_N + 1], sc[R_N + 2]
    ux, uy, uz = sc[R_U], sc[R_U + 1], sc[R_U + 2]
    NN = sc[R_NN]
    if meth == K.HYBRID or meth == K.UNNORMALIZED:
        for i in range(n):
            ux[i] = nx[i]
            uy[i] = ny[i]
            uz[i] = nz[i]
        if meth == K.HYBRID:
            for i in range(n):
                q = nx[i] * nx[i] + ny[i] * ny[i] + nz[i] * nz[i]
                if q < tiny2:
                    q = tiny2
                NN[i] = q
    elif meth == K.REFLECTION:                                 # Eq. 27: H = n + N about n
        fx = nf[0]
        fy = nf[1]
        fz = nf[2]
        for i in range(n):
            hh = nx[i] * nx[i] + ny[i] * ny[i] + nz[i] * nz[i]
            if hh < tiny2:
                hh = tiny2
            w = two * (nx[i] * fx + ny[i] * fy + nz[i] * fz) / hh
            ux[i] = nx[i] * w - fx
            uy[i] = ny[i] * w - fy
            uz[i] = nz[i] * w - fz
    elif meth == K.REFLECTION_PREV:                            # Section 4.1: about N'_{i-1}
        wrap_previous(n, c, nf, nx, ny, nz, ux, uy, uz, nf, sc[R_BASE], False)
    elif meth == K.NEWTON:                                     # one Newton step on 1/|N|
        for i in range(n):
            t = half * (three - (nx[i] * nx[i] + ny[i] * ny[i] + nz[i] * nz[i]))
            ux[i] = nx[i] * t
            uy[i] = ny[i] * t
            uz[i] = nz[i] * t
    else:                                                      # phong (Eq. 2), duff (Eq. 5)
        unit(n, one, tiny2, nx, ny, nz, ux, uy, uz)


@jit
def light_factor(n, c, spot, sexp, useatt, att, kk, sc, fac):
    """fac = spot^sexp (base clamped to [TINY, 1]; 0 where base <= 0 < sexp) / attenuation(d),
    d = (F - P).L / k."""
    one = c[0]
    tiny = c[5]
    afloor = c[6]
    zero = c[7]
    base = sc[R_BASE]
    qx, qy, qz = sc[R_Q], sc[R_Q + 1], sc[R_Q + 2]
    lx, ly, lz = sc[R_L], sc[R_L + 1], sc[R_L + 2]
    if spot:
        for i in range(n):
            b = base[i]
            if b <= zero and sexp > zero:
                fac[i] = zero                                  # 0^n = 0 at any n > 0, not TINY^n
                continue
            if b < tiny:
                b = tiny
            if b > one:
                b = one
            fac[i] = power(b, sexp)                         # Warn
    else:
        for i in range(n):
            fac[i] = one
    if useatt:
        a0 = att[0]
        a1 = att[1]
        a2 = att[2]
        for i in range(n):
            dd = (qx[i] * lx[i] + qy[i] * ly[i] + qz[i] * lz[i]) / kk
            den = a0 + dd * (a1 + dd * a2)
            if den < afloor:
                den = afloor
            fac[i] = fac[i] / den


@jit
def shade(n, c, spec, blinn, hybrid, sc, dv, sb):
    """dv = N'.L (hybrid: its interpolated intensity, already in dv) and, with a highlight,
    its base sb: Eq. 9/34's 2 (N.V)(N.L) - L.V, Eq. 10's hybrid form, or Blinn's N.H."""
    two = c[1]
    tiny2 = c[4]
    zero = c[7]
    ux, uy, uz = sc[R_U], sc[R_U + 1], sc[R_U + 2]
    lx, ly, lz = sc[R_L], sc[R_L + 1], sc[R_L + 2]
    vx, vy, vz = sc[R_V], sc[R_V + 1], sc[R_V + 2]
    NN = sc[R_NN]
    if not hybrid:
        for i in range(n):
            dv[i] = ux[i] * lx[i] + uy[i] * ly[i] + uz[i] * lz[i]
    if not spec:
        return
    if blinn:
        for i in range(n):
            bx = lx[i] + vx[i]
            by = ly[i] + vy[i]
            bz = lz[i] + vz[i]
            q = bx * bx + by * by + bz * bz
            if q < tiny2:
                q = tiny2
            NH = (ux[i] * bx + uy[i] * by + uz[i] * bz) / sqrt(q)
            if hybrid:
                hpos = NH
                if hpos < zero:
                    hpos = zero
                sv = hpos * NH / NN[i]
                if ux[i] * lx[i] + uy[i] * ly[i] + uz[i] * lz[i] <= zero:
                    sv = zero                                  # hybrid's gate: dv is no N'.L
                sb[i] = sv
            else:
                sb[i] = NH
    elif hybrid:
        for i in range(n):
            NL = ux[i] * lx[i] + uy[i] * ly[i] + uz[i] * lz[i]
            NV = ux[i] * vx[i] + uy[i] * vy[i] + uz[i] * vz[i]
            sv = two * NL * NV / NN[i] - (lx[i] * vx[i] + ly[i] * vy[i] + lz[i] * vz[i])   # Eq. 10
            if NL <= zero:
                sv = zero
            sb[i] = sv
    else:
        for i in range(n):
            NV = ux[i] * vx[i] + uy[i] * vy[i] + uz[i] * vz[i]
            sb[i] = two * NV * dv[i] - (lx[i] * vx[i] + ly[i] * vy[i] + lz[i] * vz[i])     # Eq. 9 / 34


@jit
def vector_passes(n, v, dv, sb, fac, sc):
    """The vector loop over an n-pixel span, v a records.VectorSpan: per light j and pixel i,
    dv[j, i] = N'.L (hybrid: its interpolated intensity), sb[j, i] the highlight's base
    (hybrid's gated: 0 where N.L <= 0), fac[j, i] the spot and attenuation factor; FP's
    rows, axis (prevl) and idf are advanced in place. sc: scratch (ROWS, >= n) of the
    state's dtype."""
    meth, spec, blinn, wrapv, local, useatt, prevl = v.meth, v.spec, v.blinn, v.wrapv, v.local, v.useatt, v.prevl
    ndir, npos, c, N, dN, nf, vdir, EP, dEP = v.ndir, v.npos, v.c, v.N, v.dN, v.nf, v.vdir, v.EP, v.dEP
    Ldir, FP, dFP, spot, S, axis, kpos, sexp, att = v.Ldir, v.FP, v.dFP, v.spot, v.S, v.axis, v.kpos, v.sexp, v.att
    idf, didf = v.idf, v.didf
    one = c[0]
    tiny2 = c[4]
    hybrid = meth == K.HYBRID
    if local:                                                  # N and E - P: both chains at once
        advance_two(n, N, dN, sc[R_N], sc[R_N + 1], sc[R_N + 2], EP, dEP, sc[R_E], sc[R_E + 1], sc[R_E + 2])
    else:
        advance(n, N, dN, sc[R_N], sc[R_N + 1], sc[R_N + 2])
    surface(n, meth, c, nf, sc)
    if local:
        if wrapv:                                              # Eq. 38
            wrap(n, c, vdir, sc[R_E], sc[R_E + 1], sc[R_E + 2], sc[R_V], sc[R_V + 1], sc[R_V + 2],
                 sc[R_BASE], False)
        else:
            unit(n, one, tiny2, sc[R_E], sc[R_E + 1], sc[R_E + 2], sc[R_V], sc[R_V + 1], sc[R_V + 2])
    else:
        fill(n, vdir, sc[R_V], sc[R_V + 1], sc[R_V + 2])
    for j in range(ndir + npos):
        if hybrid:                                             # the vertex intensity, interpolated
            x = idf[j]
            for i in range(n):
                dv[j, i] = x
                x = x + didf[j]
            idf[j] = x
        if j < ndir:
            fill(n, Ldir[j], sc[R_L], sc[R_L + 1], sc[R_L + 2])
        else:
            k = j - ndir
            advance(n, FP[k], dFP[k], sc[R_Q], sc[R_Q + 1], sc[R_Q + 2])
            q3 = (sc[R_Q], sc[R_Q + 1], sc[R_Q + 2])
            kk = one
            if wrapv:
                kk = kpos[k]
                if prevl:                                      # H = L'_{n-1} + L_n (Section 5.1)
                    wrap_previous(n, c, axis[k], q3[0], q3[1], q3[2], sc[R_L], sc[R_L + 1], sc[R_L + 2],
                                  S[k], sc[R_BASE], True)
                else:                                          # Eq. 36 about S (a spot) or the axis
                    a = S[k] if spot[k] else axis[k]
                    wrap(n, c, a, q3[0], q3[1], q3[2], sc[R_L], sc[R_L + 1], sc[R_L + 2],
                         sc[R_BASE], True)
            else:                                              # Eq. 35
                unit(n, one, tiny2, q3[0], q3[1], q3[2], sc[R_L], sc[R_L + 1], sc[R_L + 2])
                if spot[k]:
                    s = S[k]
                    lx, ly, lz, base = sc[R_L], sc[R_L + 1], sc[R_L + 2], sc[R_BASE]
                    for i in range(n):
                        base[i] = s[0] * lx[i] + s[1] * ly[i] + s[2] * lz[i]
            light_factor(n, c, spot[k], sexp[k], useatt, att[k], kk, sc, fac[j])
        shade(n, c, spec, blinn, hybrid, sc, dv[j], sb[j])
