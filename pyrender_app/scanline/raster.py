"""The scan-line rasterizer, compiled by numba: rows in parallel, spans in order.

For each row (prange over blocks of rows): every triangle of the row's bin
yields a span of the pixel centres it covers (its edges crossed at the row's
centre, half-open on the right and bottom: each centre belongs to one
triangle of a shared edge); depth (NDC z, affine in screen space) keeps the
nearest, the first drawn on ties, as GL's `<`. Then each run of pixels of one
triangle is one span: its attributes are evaluated at the first pixel centre
from their screen-space planes (float64), rounded to the state's dtype, and
the method's inner loop (kernels.py) advances them by forward differences.

`cfg[C_RESTART]` = K > 0 cuts runs into spans of at most K pixels, each set
up afresh from float64: the remedy for float32 drift on long spans (drift.py).
`mode` skips stages, for the timing hooks (engine.timings): 0 all, 1 no
combine (pow, material), 2 no inner loop either, 3 visibility only.
"""

from __future__ import annotations

import math

from .cache import cache_dir

cache_dir()                              # before numba reads its configuration
import numba  # noqa: E402
import numpy as np  # noqa: E402
from numba import prange  # noqa: E402

from . import kernels as K  # noqa: E402

duff_span = K.jit(K.duff_span)
duff_eq33_span = K.jit(K.duff_eq33_span)
duff_eq17_span = K.jit(K.duff_eq17_span)
hybrid_span = K.jit(K.hybrid_span)
reflection_span = K.jit(K.reflection_span)
reflection_fastrv_span = K.jit(K.reflection_fastrv_span)
equal_angle_span = K.jit(K.equal_angle_span)
taylor_span = K.jit(K.taylor_span)
vector_span = K.jit(K.vector_span)
gouraud_span = K.jit(K.gouraud_span)

# cfg indices (engine.py fills them)
C_KIND, C_SPEC, C_BLINN, C_WRAPV, C_LOCAL, C_NDIR, C_NPOS, C_ATT, C_OFF_N, C_OFF_EP, \
    C_OFF_FP, C_OFF_IDF, C_OFF_RGB, C_MODIFY, C_SURFACE, C_MODE, C_RESTART, C_PREVL, C_OFF_ALB = range(19)
# a row of the material table (engine.py): ka C, kd C, ks C_s, n, the pow cut 1e-12^(1/n), ka, kd, ks
M_AMB, M_KDC, M_KSCS, M_SHIN, M_CUT, M_KA, M_KD, M_KS = 0, 3, 6, 9, 10, 11, 12, 13
VECTOR, DUFF, EQ33, EQ17, HYBRID, REFLECTION, FASTRV, EQUAL_ANGLE, TAYLOR, GOURAUD = (
    K.VECTOR_LOOP, K.DUFF_LOOP, K.EQ33_LOOP, K.EQ17_LOOP, K.HYBRID_LOOP, K.REFLECTION_LOOP,
    K.FASTRV_LOOP, K.EQUAL_ANGLE_LOOP, K.TAYLOR_LOOP, K.GOURAUD_LOOP)
MODIFY_NONE, MODIFY_NORMALIZE, MODIFY_WRAP = K.MODIFY_NONE, K.MODIFY_NORMALIZE, K.MODIFY_WRAP

jit = numba.njit(cache=True, nogil=True)


@jit
def _dot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


@jit
def _quad(kA, mA, kB, mB, sc, G, kk, km, mm, out, i):
    """u(x) = sc (kA x + mA)(kB x + mB) - G (kk x^2 + 2 km x + mm) (Eq. 20-22, 30-32):
    u0, du0 = a + b, d2u = 2a into out[0:3, i]."""
    a = sc * kA * kB - G * kk
    b = sc * (kA * mB + kB * mA) - G * 2.0 * km
    out[0, i] = sc * mA * mB - G * mm
    out[1, i] = a + b
    out[2, i] = 2.0 * a


@jit
def _unit(v):
    s = math.sqrt(max(v[0] * v[0] + v[1] * v[1] + v[2] * v[2], 1e-300))
    return v / s


@jit
def _modify_ends(m, k, n, face, how):
    """Replace N's span by one between unit end normals: normalized (Eq. 2) or
    wrapped about the face normal (Eq. 27); m, k of N itself."""
    N1 = m.copy()
    N2 = m + k * (n - 1)
    if how == MODIFY_NORMALIZE:
        N1 = _unit(N1)
        N2 = _unit(N2)
    else:
        for N in (N1, N2):
            H = face + N
            w = 2.0 * _dot(H, face) / max(_dot(H, H), 1e-30)
            N[:] = H * w - face
    m[:] = N1
    if n > 1:
        k[:] = (N2 - N1) / (n - 1)
    else:
        k[:] = 0.0


@jit
def _slerp_pair(N1, N2, n):
    """Equal-angle steps from unit N1 toward unit N2: (2 cos t, N at x = -1)."""
    if n <= 1:
        return 2.0, N1.copy()
    cosT = min(max(_dot(N1, N2), -1.0), 1.0)
    T = math.acos(cosT)
    t = T / (n - 1)
    if T < 1e-9:
        return 2.0, N1.copy()
    N_1 = (math.sin(T - t) * N1 + math.sin(t) * N2) / math.sin(T)
    cc = 2.0 * math.cos(t)
    return cc, cc * N1 - N_1


@jit
def _taylor(mA, kA, m, k, xc, out, i):
    """Second-order Taylor series of (N.A)/|N| about x = xc, N = m + k x, as
    forward differences from x = 0 into out[0:3, i]."""
    b = mA + kA * xc
    Nc = m + k * xc
    Q = max(_dot(Nc, Nc), 1e-30)
    Q1 = 2.0 * _dot(k, Nc)
    Q2 = 2.0 * _dot(k, k)
    r = 1.0 / math.sqrt(Q)
    f0 = b * r
    f1 = kA * r - 0.5 * b * r ** 3 * Q1
    f2 = -kA * r ** 3 * Q1 + 0.75 * b * r ** 5 * Q1 * Q1 - 0.5 * b * r ** 3 * Q2
    out[0, i] = f0 - f1 * xc + 0.5 * f2 * xc * xc
    out[1, i] = f1 + 0.5 * f2 * (1.0 - 2.0 * xc)
    out[2, i] = f2


@jit
def shade_span(cfg, t, x0, y, n, m, k, tc, c, Ldir, Hb, LV, vdir, spot, S, sexp, att,
               st, st3, FPs, dFPs, axis, kpos, dv, gv, sb, fac, rgb, spec_t):
    """Set up the span's recurrences from m (attributes at its first pixel) and k
    (their step per pixel), then run its inner loop. spec_t: the triangle's material
    has a highlight (ks > 0): as a GL program of that material alone, none is computed."""
    kind = cfg[C_KIND]
    spec = cfg[C_SPEC] != 0 and spec_t
    blinn = cfg[C_BLINN] != 0
    ndir = cfg[C_NDIR]
    npos = cfg[C_NPOS]
    nl = ndir + npos
    oN = cfg[C_OFF_N]
    face = tc[t, 0:3]
    mN = m[oN:oN + 3]
    kN = k[oN:oN + 3]
    if cfg[C_MODIFY] != MODIFY_NONE:
        if kind == REFLECTION or cfg[C_SURFACE] == K.REFLECTION:
            Nm = mN - face                      # the slot holds H = n + N (Eq. 28)
            _modify_ends(Nm, kN, n, face, cfg[C_MODIFY])
            mN[:] = Nm + face
        else:
            _modify_ends(mN, kN, n, face, cfg[C_MODIFY])
    if kind == GOURAUD:
        o = cfg[C_OFF_RGB]
        st[0, 0:3] = m[o:o + 3]
        st[1, 0:3] = k[o:o + 3]
        if cfg[C_MODE] < 2:
            gouraud_span(n, st[0], st[1], rgb)
        return
    if kind == VECTOR:
        oE = cfg[C_OFF_EP]
        oF = cfg[C_OFF_FP]
        prevl = cfg[C_PREVL] != 0
        for j in range(npos):
            for a in range(3):
                FPs[j, a] = m[oF + 3 * j + a]
                dFPs[j, a] = k[oF + 3 * j + a]
                axis[j, a] = tc[t, 3 + 4 * j + a]
            kpos[j] = tc[t, 6 + 4 * j]
            if prevl:                                          # L'_{-1} = (F - P)/|F - P|
                axis[j, 0:3] = _unit(m[oF + 3 * j:oF + 3 * j + 3].copy())
        st[0, 0:3] = mN
        st[1, 0:3] = kN
        if cfg[C_SURFACE] == K.REFLECTION_PREV:
            st[2, 0:3] = _unit(mN)
        else:
            st[2, 0:3] = face
        if cfg[C_LOCAL] != 0:
            st[3, 0:3] = m[oE:oE + 3]
            st[4, 0:3] = k[oE:oE + 3]
        if cfg[C_SURFACE] == K.HYBRID:
            oI = cfg[C_OFF_IDF]
            st[5, 0:nl] = m[oI:oI + nl]
            st[6, 0:nl] = k[oI:oI + nl]
        if cfg[C_MODE] < 2:
            vector_span(n, cfg[C_SURFACE], spec, blinn, cfg[C_WRAPV] != 0, cfg[C_LOCAL] != 0, c,
                        st[0], st[1], st[2], vdir, st[3], st[4], ndir, Ldir, npos, FPs, dFPs,
                        spot, S, axis, kpos, sexp, att, cfg[C_ATT] != 0, prevl, False, FPs, st[5], st[6],
                        dv, gv, sb, fac)
        return
    # the paper's recurrences: directional lights, an infinite viewer (V = vdir)
    kk = _dot(kN, kN)
    km = _dot(kN, mN)
    mm = _dot(mN, mN)
    q0 = mm
    dq0 = kk + 2.0 * km
    d2q = 2.0 * kk
    if kind == DUFF or kind == EQ33 or kind == EQ17:
        for j in range(nl):
            st[0, j] = _dot(mN, Ldir[j])                       # Eq. 3: B
            st[1, j] = _dot(kN, Ldir[j])                       # A
            st[2, j] = _dot(mN, Hb[j])
            st[3, j] = _dot(kN, Hb[j])
            _quad(_dot(kN, Ldir[j]), _dot(mN, Ldir[j]), _dot(kN, vdir), _dot(mN, vdir),
                  2.0, LV[j], kk, km, mm, st3, j)
        r0 = 2.0 * _dot(mN, vdir)                              # r = 2N.V (Eq. 33, 34)
        dr = 2.0 * _dot(kN, vdir)
        st[8, 0] = q0
        st[8, 1] = dq0
        st[8, 2] = d2q
        st[8, 3] = r0
        st[8, 4] = dr
        if cfg[C_MODE] >= 2:
            return
        if kind == DUFF:
            duff_span(n, nl, spec, blinn, c, st[0], st[1], st[8, 0], st[8, 1], st[8, 2],
                      st[8, 3], st[8, 4], st[2], st[3], LV, dv, gv, sb)
        elif kind == EQ33:
            duff_eq33_span(n, nl, c, st[0], st[1], st[8, 0], st[8, 1], st[8, 2], st[8, 3],
                           st[8, 4], LV, dv, gv, sb)
        else:
            duff_eq17_span(n, nl, c, st[0], st[1], st[8, 0], st[8, 1], st[8, 2],
                           st3[0], st3[1], st3[2], dv, gv, sb)
        return
    if kind == HYBRID:
        oI = cfg[C_OFF_IDF]
        for j in range(nl):
            st[0, j] = m[oI + j]
            st[1, j] = k[oI + j]
            st[2, j] = _dot(mN, Ldir[j])                       # the gate's N.L
            st[3, j] = _dot(kN, Ldir[j])
            if blinn:
                st3[0, j] = _dot(mN, Hb[j])
                st3[1, j] = _dot(kN, Hb[j])
                st3[2, j] = 0.0
            else:                                              # Eq. 22, any V
                _quad(_dot(kN, Ldir[j]), _dot(mN, Ldir[j]), _dot(kN, vdir), _dot(mN, vdir),
                      2.0, LV[j], kk, km, mm, st3, j)
        st[8, 0] = q0
        st[8, 1] = dq0
        st[8, 2] = d2q
        if cfg[C_MODE] >= 2:
            return
        hybrid_span(n, nl, spec, blinn, c, st[0], st[1], st[2], st[3], st3[0], st3[1], st3[2],
                    st[8, 0], st[8, 1], st[8, 2], dv, gv, sb)
        return
    if kind == REFLECTION or kind == FASTRV:
        kn = _dot(kN, face)
        mn = _dot(mN, face)
        for j in range(nl):                                    # Eq. 30-32, n.L folded in
            _quad(_dot(kN, Ldir[j]), _dot(mN, Ldir[j]), kn, mn, 2.0, _dot(face, Ldir[j]),
                  kk, km, mm, st, j)
            _quad(_dot(kN, Hb[j]), _dot(mN, Hb[j]), kn, mn, 2.0, _dot(face, Hb[j]),
                  kk, km, mm, st3, j)
        _quad(_dot(kN, vdir), _dot(mN, vdir), kn, mn, 2.0, _dot(face, vdir), kk, km, mm, st[8:11], 0)
        for a in range(3):
            st[8 + a, 0] *= 2.0                                # r = 2 N'.V q
        st[11, 0] = q0
        st[11, 1] = dq0
        st[11, 2] = d2q
        if kind == FASTRV:
            Nm = mN - face                                     # N = H - n
            nkm = _dot(kN, Nm)
            nmm = _dot(Nm, Nm)
            for j in range(nl):
                _quad(_dot(kN, Ldir[j]), _dot(Nm, Ldir[j]), _dot(kN, vdir), _dot(Nm, vdir),
                      2.0, LV[j], kk, nkm, nmm, st3, j)
            st[11, 3] = nmm
            st[11, 4] = kk + 2.0 * nkm
            st[11, 5] = 2.0 * kk
        if cfg[C_MODE] >= 2:
            return
        if kind == REFLECTION:
            reflection_span(n, nl, spec, blinn, c, st[0], st[1], st[2], st[11, 0], st[11, 1],
                            st[11, 2], st[8, 0], st[9, 0], st[10, 0], st3[0], st3[1], st3[2],
                            LV, dv, gv, sb)
        else:
            reflection_fastrv_span(n, nl, c, st[0], st[1], st[2], st[11, 0], st[11, 1], st[11, 2],
                                   st3[0], st3[1], st3[2], st[11, 3], st[11, 4], st[11, 5],
                                   dv, gv, sb)
        return
    if kind == EQUAL_ANGLE:
        N1 = _unit(mN)
        N2 = _unit(mN + kN * (n - 1))
        cc, Nm1 = _slerp_pair(N1, N2, n)
        for j in range(nl):
            st[0, j] = _dot(N1, Ldir[j])
            st[1, j] = _dot(Nm1, Ldir[j])
            st[2, j] = _dot(N1, Hb[j])
            st[3, j] = _dot(Nm1, Hb[j])
        st[8, 0] = cc
        st[8, 1] = 2.0 * _dot(N1, vdir)
        st[8, 2] = 2.0 * _dot(Nm1, vdir)
        if cfg[C_MODE] >= 2:
            return
        equal_angle_span(n, nl, spec, blinn, c, st[8, 0], st[0], st[1], st[8, 1], st[8, 2],
                         st[2], st[3], LV, dv, gv, sb)
        return
    if kind == TAYLOR:
        xc = 0.5 * (n - 1)
        for j in range(nl):
            _taylor(_dot(mN, Ldir[j]), _dot(kN, Ldir[j]), mN, kN, xc, st, j)
            _taylor(_dot(mN, Hb[j]), _dot(kN, Hb[j]), mN, kN, xc, st3, j)
        if cfg[C_MODE] >= 2:
            return
        taylor_span(n, nl, spec, st[0], st[1], st[2], st3[0], st3[1], st3[2], dv, gv, sb)


@jit
def combine(cfg, n, row, x0, c, mat, rad, dv, gv, sb, fac, rgb, m, k, alb):
    """Eq. 1 per pixel as the GL engine's accumulate: ambient + sum over lights of
    radiance * spot * atten * (kd C max(N'.L, 0) + ks C_s (base)^n where N'.L > 0),
    with the triangle's row `mat` of the material table (M_* above). A base b with
    b^n < 1e-12 adds nothing (mat[M_CUT] = 1e-12^(1/n)): below float32's resolution of
    any lit pixel, and pow skipped on most of the frame. cfg[C_OFF_ALB] > 0: C is the
    span's interpolated vertex colour, m + k i at pixel i (from float64, as the setup,
    rounded into alb: the state's dtype)."""
    one = c[0]
    zero = c[7]
    cut = mat[M_CUT]      # bases below it give pow < 1e-12: skipped (powf is most of this loop's time)
    shin = mat[M_SHIN]
    kind = cfg[C_KIND]
    spec = cfg[C_SPEC] != 0 and mat[M_KS] > 0
    hybrid = kind == HYBRID or (kind == VECTOR and cfg[C_SURFACE] == K.HYBRID)
    nl = cfg[C_NDIR] + cfg[C_NPOS]
    oa = cfg[C_OFF_ALB]
    ar = mat[M_AMB]
    ag = mat[M_AMB + 1]
    ab = mat[M_AMB + 2]
    dr = mat[M_KDC]
    dg = mat[M_KDC + 1]
    db = mat[M_KDC + 2]
    for i in range(n):
        if oa > 0 and kind != GOURAUD:
            for a in range(3):
                alb[i, a] = m[oa + a] + k[oa + a] * i
            ka = mat[M_KA]
            kd = mat[M_KD]
            ar = ka * alb[i, 0]
            ag = ka * alb[i, 1]
            ab = ka * alb[i, 2]
            dr = kd * alb[i, 0]
            dg = kd * alb[i, 1]
            db = kd * alb[i, 2]
        if kind == GOURAUD:
            cr = rgb[i, 0]
            cg = rgb[i, 1]
            cb = rgb[i, 2]
        else:
            cr = ar
            cg = ag
            cb = ab
            for j in range(nl):
                f = fac[i, j]
                if hybrid:
                    d = dv[i, j]
                else:
                    d = dv[i, j]
                    if d < zero:
                        d = zero
                    d = d * f
                wr = dr * d
                wg = dg * d
                wb = db * d
                if spec and gv[i, j] > zero and sb[i, j] > cut:
                    b = sb[i, j]
                    if b > one:
                        b = one
                    s = math.pow(b, shin) * f
                    wr += mat[M_KSCS] * s
                    wg += mat[M_KSCS + 1] * s
                    wb += mat[M_KSCS + 2] * s
                cr += rad[j, 0] * wr
                cg += rad[j, 1] * wg
                cb += rad[j, 2] * wb
        row[x0 + i, 0] = cr
        row[x0 + i, 1] = cg
        row[x0 + i, 2] = cb
        row[x0 + i, 3] = one


@numba.njit(cache=True, parallel=True)
def raster(W, H, rows_per_block, xy, org, zp, ap, tc, bin_start, bin_items, cfg, c,
           Ldir, Hb, LV, vdir, rad, spot, S, sexp, att, mat, tmat, out, ids, counts):
    """Render into out (H, W, 4) (zeroed by the caller); ids (H, W) int32 gets the
    visible triangle (-1: none); counts[block] = (spans, pixels) shaded. mat: the
    material table (M, 13), tmat: each triangle's row of it."""
    nblocks = len(bin_start) - 1
    A = ap.shape[1]
    nl = cfg[C_NDIR] + cfg[C_NPOS]
    npos = max(cfg[C_NPOS], 1)
    nlb = max(nl, 1)
    mode = cfg[C_MODE]
    restart = cfg[C_RESTART]      # > 0: a span is set up afresh every `restart` pixels
    for b in prange(nblocks):
        depth = np.empty(W, np.float64)
        m = np.empty(A, np.float64)
        k = np.empty(A, np.float64)
        st = np.zeros((12, max(nlb, 6)), c.dtype)
        st3 = np.zeros((3, nlb), c.dtype)
        FPs = np.zeros((npos, 3), c.dtype)
        dFPs = np.zeros((npos, 3), c.dtype)
        axis = np.zeros((npos, 3), c.dtype)
        kpos = np.zeros(npos, c.dtype)
        dv = np.zeros((W, nlb), c.dtype)
        gv = np.zeros((W, nlb), c.dtype)
        sb = np.zeros((W, nlb), c.dtype)
        fac = np.ones((W, nlb), c.dtype)
        rgb = np.zeros((W, 3), c.dtype)
        alb = np.zeros((W, 3), c.dtype)
        spans = 0
        pixels = 0
        for y in range(b * rows_per_block, min(H, (b + 1) * rows_per_block)):
            tid = ids[y]
            depth[:] = np.inf
            yc = y + 0.5
            for s in range(bin_start[b], bin_start[b + 1]):
                t = bin_items[s]
                xl = np.inf
                xr = -np.inf
                for e in range(3):
                    ax_ = xy[t, e, 0]
                    ay_ = xy[t, e, 1]
                    bx_ = xy[t, (e + 1) % 3, 0]
                    by_ = xy[t, (e + 1) % 3, 1]
                    if (ay_, ax_) > (by_, bx_):   # one order per edge: a shared edge's two
                        ax_, ay_, bx_, by_ = bx_, by_, ax_, ay_   # triangles get the same bits of xe
                    if ay_ <= yc < by_:
                        xe = ax_ + (yc - ay_) * (bx_ - ax_) / (by_ - ay_)
                        xl = min(xl, xe)
                        xr = max(xr, xe)
                if xl >= xr:
                    continue
                i0 = max(0, int(math.ceil(xl - 0.5)))
                i1 = min(W, int(math.ceil(xr - 0.5)))
                for i in range(i0, i1):
                    z = zp[t, 0] + zp[t, 1] * (i + 0.5 - org[t, 0]) + zp[t, 2] * (yc - org[t, 1])
                    if z < depth[i] and -1.0 <= z <= 1.0:
                        depth[i] = z
                        tid[i] = t
            if mode == 3:
                continue
            x = 0
            while x < W:
                t = tid[x]
                if t < 0:
                    x += 1
                    continue
                x1 = x + 1
                while x1 < W and tid[x1] == t and (restart == 0 or x1 - x < restart):
                    x1 += 1
                n = x1 - x
                dx = x + 0.5 - org[t, 0]
                dy = yc - org[t, 1]
                for a in range(A):
                    m[a] = ap[t, a, 0] + ap[t, a, 1] * dx + ap[t, a, 2] * dy
                    k[a] = ap[t, a, 1]
                shade_span(cfg, t, x, y, n, m, k, tc, c, Ldir, Hb, LV, vdir, spot, S, sexp, att,
                           st, st3, FPs, dFPs, axis, kpos, dv, gv, sb, fac, rgb, mat[tmat[t], M_KS] > 0)
                if mode == 0:
                    combine(cfg, n, out[y], x, c, mat[tmat[t]], rad, dv, gv, sb, fac, rgb, m, k, alb)
                spans += 1
                pixels += n
                x = x1
        counts[b, 0] = spans
        counts[b, 1] = pixels
