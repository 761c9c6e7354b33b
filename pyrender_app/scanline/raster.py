"""The scan-line rasterizer, compiled by numba: rows in parallel, spans in order.

For each row (prange over blocks of rows): every triangle of the row's bin
yields a span of the pixel centres it covers (its edges crossed at the row's
centre, half-open on the right and bottom: each centre belongs to one
triangle of a shared edge); depth (NDC z, affine in screen space) keeps the
nearest, the first drawn on ties, as GL's `<`. Then each run of pixels of one
triangle is one span: its attributes are evaluated at the first pixel centre
from their screen-space planes (float64), the loop's setup (kernels.py) forms
its recurrence's start values from them in float64 and stores them in the
state's dtype, and the loop advances them by forward differences: the paper's
loops once per light (the constant-L case), else the vector loop.

`cfg.restart` (records.Config) = K > 0 cuts runs into spans of at most K pixels, each set
up afresh from float64: the remedy for float32 drift on long spans (measure/drift.py).
`mode` skips stages, for the timing hooks (engine.timings): 0 all, 1 no
combine (pow, material), 2 no inner loop either, 3 visibility only.
"""

from __future__ import annotations

import math

from .cache import configure

configure()                              # before numba reads its configuration
import numba  # noqa: E402
import numpy as np  # noqa: E402
from numba import prange  # noqa: E402

from ..constants import FLOAT64_TINY, TINY2  # noqa: E402
from . import kernels as K  # noqa: E402
from .passes import ROWS as SCRATCH_ROWS, vector_passes  # noqa: E402
from .powf import powf  # noqa: E402
from .records import Scratch, Shaded, VectorSpan  # noqa: E402

gouraud_span = K.jit(K.gouraud_span)
for _setup, _span in K.SPANS:             # each compiled once, as module names run_paper_loop calls
    globals()[_setup.__name__] = K.jit(_setup)
    globals()[_span.__name__] = K.jit(_span)
# a row of the material table (engine.py): ka C, kd C, ks C_s, n, the pow cut POW_FLOOR^(1/n), ka, kd, ks, C,
# 1 where powf.powf stands for libm's pow on every base above the cut (else 0: the libm call)
M_AMB, M_KDC, M_KSCS, M_SHIN, M_CUT, M_KA, M_KD, M_KS, M_C, M_POWF = 0, 3, 6, 9, 10, 11, 12, 13, 14, 17
# texture table rows (engine.py): offset into the texels, width, height, wrap along u and v (WRAP_*)
T_OFF, T_W, T_H, T_WRAP_S, T_WRAP_T = range(5)
WRAP_REPEAT, WRAP_CLAMP, WRAP_MIRROR = range(3)
# rows of combine's scratch w: the pixel's r, g, b sums; one light's r, g, b weights; its diffuse factor;
# the powers of its lit pixels (in the order of combine's `lit`)
W_SUM, W_LIGHT, W_DIFFUSE, W_POW, W_ROWS = 0, 3, 6, 7, 8
# rows of shade_span's span vectors `vs` (the vector loop's start values and steps): N, its step
# dN, the face normal (reflection-prev: N'_{-1}), E - P and its step, hybrid's vertex intensities
# and their steps (one per light); Gouraud's colour and its step take the first two rows
V_N, V_DN, V_FACE, V_EP, V_DEP, V_IDF, V_DIDF, V_ROWS = range(8)
V_RGB, V_DRGB = V_N, V_DN

# the raster's parallel loop: chunks of interleaved row blocks, each with its own scratch
# (numba's get_num_threads cannot be called there: a ctypes pointer keeps it from the cache)
CHUNKS = 16

jit = numba.njit(cache=True, nogil=True, error_model="numpy")
# a function that makes no array: compiled without numba's reference counting, so the views
# it takes and passes on cost no atomic count updates (7% of a frame in perf)
views_only = numba.njit(cache=True, nogil=True, error_model="numpy", _nrt=False)
# the span dispatch is inlined into its caller, so a caller that names its loop by a constant
# (repeat_spans) keeps that branch alone; the setups and loops it calls are compiled once each
# (inlining them all into the raster doubled its compile time)
inline = numba.njit(cache=True, nogil=True, error_model="numpy", inline="always")

@jit
def _unit_into(v, u):
    """u[0:3] = v / |v|, |v|^2 floored at FLOAT64_TINY (in float64, then u's dtype); no array
    is made, as nothing a span calls allocates."""
    s = math.sqrt(max(v[0] * v[0] + v[1] * v[1] + v[2] * v[2], FLOAT64_TINY))
    x, y, z = v[0] / s, v[1] / s, v[2] / s
    u[0] = x
    u[1] = y
    u[2] = z


@jit
def _end(x, y, z, face, how):
    """One span end's N made unit: normalized (Eq. 2) or wrapped about the face normal (Eq. 27)."""
    if how == K.MODIFY_NORMALIZE:
        s = math.sqrt(max(x * x + y * y + z * z, FLOAT64_TINY))
        return x / s, y / s, z / s
    hx, hy, hz = face[0] + x, face[1] + y, face[2] + z
    w = 2.0 * (hx * face[0] + hy * face[1] + hz * face[2]) / max(hx * hx + hy * hy + hz * hz, TINY2)
    return hx * w - face[0], hy * w - face[1], hz * w - face[2]


@jit
def _modify_ends(m, k, n, face, how):
    """Replace N's span by one between unit end normals: normalized (Eq. 2) or
    wrapped about the face normal (Eq. 27); m, k of N itself."""
    a = _end(m[0], m[1], m[2], face, how)
    b = _end(m[0] + k[0] * (n - 1), m[1] + k[1] * (n - 1), m[2] + k[2] * (n - 1), face, how)
    for i in range(3):
        m[i] = a[i]
        k[i] = (b[i] - a[i]) / (n - 1) if n > 1 else 0.0


def dispatch_source(spans) -> str:
    """run_paper_loop's source: one numbered branch per (setup, span) of kernels.SPANS, that is
    per entry of the one table (shading/methods.py LOOPS), in its order."""
    lines = ["def run_paper_loop(s, n, m, k, face, L, V, Hb, LV, i0, di, st, c, dv, sb, pixels):",
             '    """Setup and span loop number s of kernels.SPANS (pixels False: the setup alone)."""']
    for i, (setup, span) in enumerate(spans):
        lines += [f"    {'if' if i == 0 else 'elif'} s == {i}:",
                  f"        {setup.__name__}(n, m, k, face, L, V, Hb, LV, i0, di, st)",
                  "        if pixels:",
                  f"            {span.__name__}(n, st, c, dv, sb)"]
    return "\n".join(lines) + "\n"


# generated, so that adding a loop is its table entry and its functions; compiled under this
# file's name (numba's cache locates a function by its file; cache.py digests the table too)
exec(compile(dispatch_source(K.SPANS), __file__, "exec"))   # noqa: S102
run_paper_loop = inline(run_paper_loop)  # noqa: F821


@views_only
def shade_span(inp, cfg, scr, t, n, spec_t):
    """Set up the span from scr.m (attributes at its first pixel) and scr.k (their step per
    pixel), then run its inner loop: the paper's (one per light), Gouraud's, or the
    vector loop (as passes, passes.py). inp, cfg, scr: records.RasterInputs, Config, Scratch.
    spec_t: the triangle's material has a highlight
    (ks > 0): as a GL program of that material alone, none is computed (the method's
    diffuse loop; with constant L, a paper loop even where the scene's V varies)."""
    tc, c, Ldir, Hb, LV, vdir = inp.tc, inp.c, inp.Ldir, inp.Hb, inp.LV, inp.vdir
    m, k, st, vs, FPs, dFPs, axis, kpos = scr.m, scr.k, scr.st, scr.vs, scr.FPs, scr.dFPs, scr.axis, scr.kpos
    dv, sb, fac, rgb, sc = scr.dv, scr.sb, scr.fac, scr.rgb, scr.sc
    kind = cfg.kind
    diffuse_only = not spec_t and cfg.span_diffuse >= 0
    if diffuse_only:
        kind = K.PAPER_LOOP
    ndir = cfg.ndir
    npos = cfg.npos
    nl = ndir + npos
    pixels = cfg.mode < 2
    oN = cfg.off_n
    face = tc[t, 0:3]
    mN = m[oN:oN + 3]
    kN = k[oN:oN + 3]
    if cfg.modify != K.MODIFY_NONE:
        if cfg.surface == K.REFLECTION:
            for a in range(3):                  # the slot holds H = n + N (Eq. 28)
                mN[a] = mN[a] - face[a]
            _modify_ends(mN, kN, n, face, cfg.modify)
            for a in range(3):
                mN[a] = mN[a] + face[a]
        else:
            _modify_ends(mN, kN, n, face, cfg.modify)
    if kind == K.PAPER_LOOP:
        oI = cfg.off_idf                     # hybrid's vertex intensities (others: unused)
        s = cfg.span_diffuse if diffuse_only else cfg.span
        for j in range(nl):
            run_paper_loop(s, n, mN, kN, face, Ldir[j], vdir, Hb[j], LV[j], m[oI + j], k[oI + j],
                           st, c, dv[j], sb[j], pixels)
        return
    if kind == K.GOURAUD_LOOP:
        o = cfg.off_rgb
        for a in range(3):
            vs[V_RGB, a] = m[o + a]
            vs[V_DRGB, a] = k[o + a]
        if pixels:
            gouraud_span(n, vs[V_RGB], vs[V_DRGB], rgb)
        return
    oE = cfg.off_ep
    oF = cfg.off_fp
    prevl = cfg.prevl != 0
    for j in range(npos):
        for a in range(3):
            FPs[j, a] = m[oF + 3 * j + a]
            dFPs[j, a] = k[oF + 3 * j + a]
            axis[j, a] = tc[t, 3 + 4 * j + a]
        kpos[j] = tc[t, 6 + 4 * j]
        if prevl:                                              # L'_{-1} = (F - P)/|F - P|
            _unit_into(m[oF + 3 * j:oF + 3 * j + 3], axis[j])
    for a in range(3):                          # element by element: a slice copy may allocate
        vs[V_N, a] = mN[a]
        vs[V_DN, a] = kN[a]
        vs[V_FACE, a] = face[a]
        if cfg.local != 0:
            vs[V_EP, a] = m[oE + a]
            vs[V_DEP, a] = k[oE + a]
    if cfg.surface == K.REFLECTION_PREV:
        _unit_into(mN, vs[V_FACE])
    if cfg.surface == K.HYBRID:
        oI = cfg.off_idf
        for a in range(nl):
            vs[V_IDF, a] = m[oI + a]
            vs[V_DIDF, a] = k[oI + a]
    spec = cfg.spec != 0 and spec_t
    if pixels:
        vector_passes(n, VectorSpan(meth=cfg.surface, spec=spec, blinn=cfg.blinn != 0, wrapv=cfg.wrapv != 0,
                                    local=cfg.local != 0, useatt=cfg.att != 0, prevl=prevl, ndir=ndir, npos=npos,
                                    c=c, N=vs[V_N], dN=vs[V_DN], nf=vs[V_FACE], vdir=vdir, EP=vs[V_EP],
                                    dEP=vs[V_DEP], Ldir=Ldir, FP=FPs, dFP=dFPs, spot=inp.spot, S=inp.S, axis=axis,
                                    kpos=kpos, sexp=inp.sexp, att=inp.att, idf=vs[V_IDF], didf=vs[V_DIDF]),
                      dv, sb, fac, sc)


@views_only
def _wrap(i, n, mode):
    """Texel index i wrapped into [0, n) as GL's REPEAT, CLAMP_TO_EDGE, MIRRORED_REPEAT."""
    if mode == WRAP_REPEAT:
        return i % n
    if mode == WRAP_CLAMP:
        return min(max(i, 0), n - 1)
    j = i % (2 * n)
    return 2 * n - 1 - j if j >= n else j


@views_only
def texel_span(t, x0, yc, n, org, uvp, ttex, texels, tinfo, tx):
    """The span's base-colour texels into tx (n, 3): u/w, v/w and 1/w are linear in screen
    space (their planes uvp[t]), stepped per pixel in float64 and divided per pixel (the
    perspective division the screen-space attributes do not take), bilinear with the
    texture's wraps (scene/texture.py's filter). An untextured triangle's texel is 1."""
    j = ttex[t]
    if j < 0:
        for i in range(n):
            tx[i, 0] = tx[i, 1] = tx[i, 2] = 1.0
        return
    dx = x0 + 0.5 - org[t, 0]
    dy = yc - org[t, 1]
    a = uvp[t, 0, 0] + uvp[t, 0, 1] * dx + uvp[t, 0, 2] * dy
    b = uvp[t, 1, 0] + uvp[t, 1, 1] * dx + uvp[t, 1, 2] * dy
    q = uvp[t, 2, 0] + uvp[t, 2, 1] * dx + uvp[t, 2, 2] * dy
    da, db, dq = uvp[t, 0, 1], uvp[t, 1, 1], uvp[t, 2, 1]
    off, tw, th, ws, wt = tinfo[j, T_OFF], tinfo[j, T_W], tinfo[j, T_H], tinfo[j, T_WRAP_S], tinfo[j, T_WRAP_T]
    for i in range(n):
        x = a / q * tw - 0.5
        y = b / q * th - 0.5
        xf = math.floor(x)
        yf = math.floor(y)
        fx = x - xf
        fy = y - yf
        i0 = _wrap(int(xf), tw, ws)
        i1 = _wrap(int(xf) + 1, tw, ws)
        r0 = off + _wrap(int(yf), th, wt) * tw * 3
        r1 = off + _wrap(int(yf) + 1, th, wt) * tw * 3
        for ch in range(3):
            tx[i, ch] = (1.0 - fy) * ((1.0 - fx) * texels[r0 + 3 * i0 + ch] + fx * texels[r0 + 3 * i1 + ch]) \
                + fy * ((1.0 - fx) * texels[r1 + 3 * i0 + ch] + fx * texels[r1 + 3 * i1 + ch])
        a += da
        b += db
        q += dq


@views_only
def combine(cfg, sh, n, row, x0, mat):
    """Eq. 1 per pixel as the GL engine's accumulate: ambient + sum over lights of
    radiance * spot * atten * (kd C max(N'.L, 0) + ks C_s (base)^n where N'.L > 0),
    with the triangle's row `mat` of the material table (M_* above), into row[x0:x0 + n]; cfg:
    records.Config, sh: records.Shaded (shade_span's outputs). A base b with
    b^n < POW_FLOOR = 1e-12 adds nothing (mat[M_CUT] = POW_FLOOR^(1/n)): below float32's resolution of
    any lit pixel, and pow skipped on most of the frame. Hybrid's dv is its
    interpolated intensity (already lit and clamped) and its sb comes gated.
    cfg.off_alb > 0: C is the span's interpolated vertex colour, m + k i at pixel i
    (from float64, as the setup, rounded into alb: the state's dtype).
    In passes over the span (rows of w: W_* above), options tested outside them: the
    passes without pow compile to SIMD; each light's weight is complete before it is
    added, so the sums round as a pixel-at-a-time loop's would. The highlight's powers: the lit
    pixels' indices into lit first, then powf.powf (where mat[M_POWF]: libm's bits) or libm's
    call over them alone, then each added to its pixel."""
    c, rad, m, k, dv, sb, fac, rgb, alb = sh.c, sh.rad, sh.m, sh.k, sh.dv, sh.sb, sh.fac, sh.rgb, sh.alb
    w, tx, lit = sh.w, sh.tx, sh.lit
    one = c[0]
    zero = c[7]
    tex = cfg.tex != 0
    if cfg.kind == K.GOURAUD_LOOP and tex:   # the texel times ambient + diffuse, plus the highlight
        og = cfg.off_gspec
        for i in range(n):
            for a in range(3):
                row[x0 + i, a] = rgb[i, a] * tx[i, a] + (m[og + a] + k[og + a] * i)
            row[x0 + i, 3] = one
        return
    if cfg.kind == K.GOURAUD_LOOP:
        for i in range(n):
            row[x0 + i, 0] = rgb[i, 0]
            row[x0 + i, 1] = rgb[i, 1]
            row[x0 + i, 2] = rgb[i, 2]
            row[x0 + i, 3] = one
        return
    cut = mat[M_CUT]      # bases below it give pow < POW_FLOOR: skipped (powf is most of this loop's time)
    shin = mat[M_SHIN]
    spec = cfg.spec != 0 and mat[M_KS] > 0
    inline_pow = mat[M_POWF] != zero   # powf.py's inline powf gives this material's powers to the bit
    hybrid = cfg.vertex_diffuse != 0
    oa = cfg.off_alb
    ar, ag, ab = w[W_SUM], w[W_SUM + 1], w[W_SUM + 2]
    wr, wg, wb = w[W_LIGHT], w[W_LIGHT + 1], w[W_LIGHT + 2]
    dd = w[W_DIFFUSE]
    pw = w[W_POW]
    use_alb = oa > 0 or tex
    if use_alb:   # C per pixel: the vertex colour or the material's, times the texel
        ka = mat[M_KA]
        for i in range(n):
            for a in range(3):
                alb[i, a] = m[oa + a] + k[oa + a] * i if oa > 0 else mat[M_C + a]
                if tex:
                    alb[i, a] *= tx[i, a]
            ar[i] = ka * alb[i, 0]
            ag[i] = ka * alb[i, 1]
            ab[i] = ka * alb[i, 2]
    else:
        for i in range(n):
            ar[i] = mat[M_AMB]
            ag[i] = mat[M_AMB + 1]
            ab[i] = mat[M_AMB + 2]
    kd = mat[M_KD]
    for j in range(cfg.ndir + cfg.npos):
        dj = dv[j]
        sj = sb[j]
        fj = fac[j]
        if hybrid:
            for i in range(n):
                dd[i] = dj[i]
        else:
            for i in range(n):
                d = dj[i]
                if d < zero:
                    d = zero
                dd[i] = d * fj[i]
        if use_alb:
            for i in range(n):
                wr[i] = kd * alb[i, 0] * dd[i]
                wg[i] = kd * alb[i, 1] * dd[i]
                wb[i] = kd * alb[i, 2] * dd[i]
        else:
            dr = mat[M_KDC]
            dg = mat[M_KDC + 1]
            db = mat[M_KDC + 2]
            for i in range(n):
                wr[i] = dr * dd[i]
                wg[i] = dg * dd[i]
                wb[i] = db * dd[i]
        if spec:
            # the lit pixels first, then their powers in a loop of nothing else (no branch, each
            # power independent: the CPU overlaps several), then each added to its pixel
            cnt = 0
            for i in range(n):
                if (hybrid or dj[i] > zero) and sj[i] > cut:
                    lit[cnt] = i
                    cnt += 1
            if inline_pow:
                for q in range(cnt):
                    b = sj[lit[q]]
                    if b > one:
                        b = one
                    pw[q] = powf(b, shin)
            else:
                for q in range(cnt):
                    b = sj[lit[q]]
                    if b > one:
                        b = one
                    pw[q] = math.pow(b, shin)
            for q in range(cnt):
                i = lit[q]
                s = pw[q] * fj[i]
                wr[i] += mat[M_KSCS] * s
                wg[i] += mat[M_KSCS + 1] * s
                wb[i] += mat[M_KSCS + 2] * s
        r0 = rad[j, 0]
        r1 = rad[j, 1]
        r2 = rad[j, 2]
        for i in range(n):
            ar[i] += r0 * wr[i]
            ag[i] += r1 * wg[i]
            ab[i] += r2 * wb[i]
    for i in range(n):
        row[x0 + i, 0] = ar[i]
        row[x0 + i, 1] = ag[i]
        row[x0 + i, 2] = ab[i]
        row[x0 + i, 3] = one


@numba.njit(cache=True, parallel=True, error_model="numpy")
def raster(inp, cfg, out, ids, counts):
    """Render the frame inp (records.RasterInputs) with its records.Config cfg into out (H, W, 4)
    (every pixel written in mode 0: 0 where uncovered); ids (H, W) int32 gets the visible
    triangle (-1: none); counts[block] = (spans, pixels) shaded. inp.mat: the material
    table (M, 18), inp.tmat: each triangle's row of it. With
    cfg.tex: uvp the triangles' (u/w, v/w, 1/w) planes, ttex each one's texture (-1: none),
    texels the textures' linear texels, flat, tinfo their rows (T_*)."""
    W, H, rows_per_block, xy, org, zp, ap = inp.W, inp.H, inp.rows_per_block, inp.xy, inp.org, inp.zp, inp.ap
    bin_start, bin_items, c, rad, mat, tmat = inp.bin_start, inp.bin_items, inp.c, inp.rad, inp.mat, inp.tmat
    uvp, ttex, texels, tinfo = inp.uvp, inp.ttex, inp.texels, inp.tinfo
    nblocks = len(bin_start) - 1
    A = ap.shape[1]
    nl = cfg.ndir + cfg.npos
    npos = max(cfg.npos, 1)
    nlb = max(nl, 1)
    mode = cfg.mode
    restart = cfg.restart      # > 0: a span is set up afresh every `restart` pixels
    # scratch allocated once per chunk of blocks, not per block (270 blocks' zeroing at 1080p
    # was ~80 MB of memset a frame); chunk p takes blocks p, p + CHUNKS, ...: interleaved, so
    # the contiguous range of chunks prange gives each thread covers the whole frame and a
    # scene whose pixels gather in one part of it still splits evenly over the threads
    nchunks = min(nblocks, CHUNKS)
    for p in prange(nchunks):
        depth = np.empty(W, np.float64)
        m = np.empty(A, np.float64)
        k = np.empty(A, np.float64)
        st = np.zeros(K.STATE, c.dtype)
        vs = np.zeros((V_ROWS, max(nlb, 3)), c.dtype)
        FPs = np.zeros((npos, 3), c.dtype)
        dFPs = np.zeros((npos, 3), c.dtype)
        axis = np.zeros((npos, 3), c.dtype)
        kpos = np.zeros(npos, c.dtype)
        dv = np.zeros((nlb, W), c.dtype)
        sb = np.zeros((nlb, W), c.dtype)
        fac = np.ones((nlb, W), c.dtype)
        rgb = np.zeros((W, 3), c.dtype)
        alb = np.zeros((W, 3), c.dtype)
        sc = np.zeros((SCRATCH_ROWS, W), c.dtype)
        w = np.zeros((W_ROWS, W), c.dtype)
        tx = np.ones((W, 3), c.dtype)
        lit = np.empty(W, np.int64)
        scr = Scratch(depth=depth, m=m, k=k, st=st, vs=vs, FPs=FPs, dFPs=dFPs, axis=axis, kpos=kpos, dv=dv, sb=sb,
                      fac=fac, rgb=rgb, alb=alb, sc=sc, w=w, tx=tx)
        sh = Shaded(c=c, rad=rad, m=m, k=k, dv=dv, sb=sb, fac=fac, rgb=rgb, alb=alb, w=w, tx=tx, lit=lit)
        tex = cfg.tex != 0
        for b in range(p, nblocks, nchunks):
            spans = 0
            pixels = 0
            for y in range(b * rows_per_block, min(H, (b + 1) * rows_per_block)):
                tid = ids[y]
                orow = out[y]
                depth[:] = np.inf
                for i in range(W):
                    tid[i] = -1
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
                    # the plane's terms read once a span: inside the loop the stores to depth
                    # and tid kept the compiler from hoisting them (they might alias)
                    z0 = zp[t, 0]
                    zx = zp[t, 1]
                    ox = org[t, 0]
                    zy = zp[t, 2] * (yc - org[t, 1])
                    for i in range(i0, i1):
                        z = z0 + zx * (i + 0.5 - ox) + zy
                        if z < depth[i] and -1.0 <= z <= 1.0:
                            depth[i] = z
                            tid[i] = t
                if mode == 3:
                    continue
                x = 0
                while x < W:
                    t = tid[x]
                    if t < 0:
                        for a in range(4):
                            orow[x, a] = 0.0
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
                    shade_span(inp, cfg, scr, t, n, mat[tmat[t], M_KS] > 0)
                    if mode == 0:
                        if tex:
                            texel_span(t, x, yc, n, org, uvp, ttex, texels, tinfo, tx)
                        combine(cfg, sh, n, orow, x, mat[tmat[t]])
                    spans += 1
                    pixels += n
                    x = x1
            counts[b, 0] = spans
            counts[b, 1] = pixels


_DUFF_DIFFUSE, _REFLECTION_DIFFUSE = K.SPAN_ID["duff_diffuse_span"], K.SPAN_ID["reflection_diffuse_span"]
BREAK_EVEN_SPANS = ("duff_diffuse_span", "reflection_diffuse_span")


@jit
def repeat_spans(s, count, n, rep):
    """count spans of n pixels through paper loop s (one of BREAK_EVEN_SPANS), span j
    starting at N = rep.Ms[j] (rep: records.RepeatSpans): setup and loop as the raster runs
    them, for the loop timer's break-even span. Each loop's repeat names its loop by a
    constant, so the other loops' branches are pruned: no per-span dispatch is timed, which
    both would pay alike."""
    Ms, k, face, L, V, Hb, LV = rep.Ms, rep.k, rep.face, rep.L, rep.V, rep.Hb, rep.LV
    c, st, dv, sb = rep.c, rep.st, rep.dv, rep.sb
    if s == _DUFF_DIFFUSE:
        for j in range(count):
            run_paper_loop(_DUFF_DIFFUSE, n, Ms[j], k, face, L, V, Hb, LV, 0.0, 0.0, st, c, dv, sb, True)
    elif s == _REFLECTION_DIFFUSE:
        for j in range(count):
            run_paper_loop(_REFLECTION_DIFFUSE, n, Ms[j], k, face, L, V, Hb, LV, 0.0, 0.0, st, c, dv, sb, True)
