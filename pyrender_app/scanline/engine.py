"""Scene + method -> triangles in screen space -> numba raster -> float32/64 (H, W, 4).

Per triangle (numpy, float64): clip coordinates through the GL engine's
view_projection, back faces culled (counter-clockwise front), screen
positions with row 0 at the top, and for every attribute its screen-space
plane a(x, y) = a0 + ax (x - x0) + ay (y - y0): attributes are linear in
screen space along edges and spans, as a scan-line renderer of the paper's
time interpolates them (not perspective-correct as GL). Attributes: N (or
H = n + N, Eq. 28), E - P, each k (F - P) (Sections 5-6), hybrid's vertex
diffuse intensities, Gouraud's vertex colours. Vertex lighting uses exact
vectors, as the GL engine's vertex stage (shading/vertex.py, shared with the float64 twin).

Triangles are clipped against the near plane (z_clip >= -w) as GL clips
them: a corner beyond it is replaced by points on the edges, each a blend of
the original corners whose attributes it takes; a fragment beyond the far
plane (NDC z > 1) is discarded. Triangles reaching past GUARD_BAND in NDC are
clipped there in screen space (guard_band), so screen coordinates stay bounded.
"""

from __future__ import annotations

import math
import sys
import time
from contextlib import contextmanager
from dataclasses import dataclass, replace

import numpy as np

from ..scene import camera as cam_math
from ..constants import FLOAT64_TINY, POW_FLOOR, TINY_DIST2   # TINY_DIST2: the floor of |X - c|^2 for k = 1/|X - c|
from ..errors import InputError
from ..interleave import interleave
from . import kernels as K
from . import powf
from . import raster as R
from .adapter import CONSTANT_L_ONLY, scene_arrays
from .records import Config, RasterInputs
from ..shading import methods as M
from ..scene.depth import fitted_camera
from ..shading import vertex
from ..shading.options import Options

PRECISIONS = {"float32": np.float32, "float64": np.float64}
ROWS_PER_BLOCK = 4          # prange grain: 270 blocks at 1080p balance two cores
TRIANGLE_CHUNK = 1 << 17    # mesh triangles per piece of the screen-space stage and setup (prepare)
MAX_BIN_ENTRIES = 1 << 23   # (block, triangle) pairs of the row bins: 64 MB (row_bins)
BIN_PIECE = 1 << 20         # of those pairs sorted at a time (row_bins)
GUARD_BAND = 1024.0        # NDC: a triangle reaching past |x|, |y| = GUARD_BAND is clipped there (screen_triangles)
CULL_MARGIN = 1e-6          # pixels: a box this near a pixel centre is kept (the edges' rounding)
EQUAL_ANGLE_TOLERANCE = 1e-3   # the highlight error an equal-angle piece may reach (equal_angle_restart)
EQUAL_ANGLE_MAX_PIECE = 256    # at shininess ~1 the recurrence needs few restarts
FLOAT32_EPS = 2.0 ** -24       # float32's unit roundoff




@dataclass(frozen=True)
class Loop:
    """A record's ScanlineLoop with kernels.py's ids resolved: spans maps a highlight key
    ("diffuse", "phong", "blinn") to its loop's branch number (kernels.LOOP_NUMBER)."""
    highlight: str | None
    spans: dict
    surface: int | None
    gouraud: bool
    modify: int
    prev_light: bool
    half_blinn_exponent: bool


def loop_of(record: M.Method) -> Loop:
    sl = M.require_engine(record.name, M.SCANLINE).scanline
    spans = {key: K.LOOP_NUMBER[loop] for key, loop in sl.loops.items()}
    return Loop(sl.highlight, spans, None if sl.surface is None else getattr(K, sl.surface), sl.gouraud,
                getattr(K, sl.modify), sl.prev_light, sl.half_blinn_exponent)


def clip_plane(d):
    """Sutherland-Hodgman against d >= 0 for each triangle (d: (T, 3), linear over it: the
    near plane's z + w in clip space, the guard band's in NDC): (source triangle index (T',),
    corner weights (T', 3, 3) over its corners).

    Vectorized over the triangles that cross the plane: each edge i -> i+1 gives its
    inside corner and its crossing, in order, so a polygon has 3 or 4 points (one or two
    corners inside), fanned from its first point as the loop over triangles did."""
    inside = d >= 0
    full = np.all(inside, axis=1)
    src_full = np.nonzero(full)[0]
    part = np.nonzero(~full & np.any(inside, axis=1))[0]
    eye = np.eye(3)
    di, ins = d[part], inside[part]
    pts, ok = [], []
    for i in range(3):
        j = (i + 1) % 3
        pts.append(np.broadcast_to(eye[i], (len(part), 3)))
        ok.append(ins[:, i])
        # the crossing as a step from the edge's inside corner: a neighbour sharing the edge
        # (which runs it the other way) gets the same point to the bit, so no pixel centre on
        # the clipped edge is lost between the two
        fwd = ins[:, i][:, None]
        d_in, d_out = np.where(fwd[:, 0], di[:, i], di[:, j]), np.where(fwd[:, 0], di[:, j], di[:, i])
        with np.errstate(divide="ignore", invalid="ignore"):   # an edge not crossing: masked by ok
            a = (d_in / (d_in - d_out))[:, None]
            pts.append(np.where(fwd, (1.0 - a) * eye[i] + a * eye[j], a * eye[i] + (1.0 - a) * eye[j]))
        ok.append(ins[:, i] != ins[:, j])
    pts, ok = np.stack(pts, 1), np.stack(ok, 1)                # (P, 6, 3), (P, 6)
    first = np.argsort(~ok, axis=1, kind="stable")[:, :4]      # the valid points, in edge order
    poly = np.take_along_axis(pts, first[..., None], axis=1)   # (P, 4, 3): 3 or 4 of them valid
    quad = ok.sum(axis=1) == 4
    fans = [(part, poly[:, [0, 1, 2]], 0), (part[quad], poly[quad][:, [0, 2, 3]], 1)]
    src = np.concatenate([src_full] + [f[0] for f in fans]).astype(np.int64)
    fan = np.concatenate([np.zeros(len(src_full), np.int64)] + [np.full(len(f[0]), f[2]) for f in fans])
    weights = np.concatenate([np.broadcast_to(eye, (len(src_full), 3, 3))] + [f[1] for f in fans], axis=0)
    order = np.lexsort((fan, src))                             # index order: GL's order for depth ties
    return src[order], weights[order]


def screen_triangles(sa, s0: int, W: int, H: int):
    """Mesh triangles s0 .. s0 + TRIANGLE_CHUNK: (mesh triangle of each kept triangle, corner
    weights (T, 3, 3), NDC (T, 3, 3)), in index order: near-clipped, front-facing, and covering
    at least one pixel centre (its bounding box holds one), so a 5M-triangle mesh seen small
    keeps only what can be drawn."""
    fc = sa.faces[s0:s0 + TRIANGLE_CHUNK]
    clip0 = np.einsum("ij,tcj->tci", sa.view_proj[:, :3], sa.corners(fc)) + sa.view_proj[:, 3]
    src, Wc = clip_plane(clip0[..., 2] + clip0[..., 3])        # against z >= -w, as GL clips
    clip = np.einsum("tij,tjk->tik", Wc, clip0[src])
    del clip0
    with np.errstate(divide="ignore", invalid="ignore"):
        ndc = clip[..., :3] / clip[..., 3:4]
    del clip
    src, Wc, ndc = guard_band(src, Wc, ndc)
    area = (ndc[:, 1, 0] - ndc[:, 0, 0]) * (ndc[:, 2, 1] - ndc[:, 0, 1]) \
        - (ndc[:, 2, 0] - ndc[:, 0, 0]) * (ndc[:, 1, 1] - ndc[:, 0, 1])
    sx, sy = cam_math.ndc_to_pixels(ndc, W, H)
    # the raster covers columns ceil(xl - 0.5) .. ceil(xr - 0.5) - 1 of rows ceil(y0 - 0.5) ..
    # ceil(y1 - 0.5) - 1 (half-open): none in the box, none drawn; a pixel's margin for rounding
    with np.errstate(invalid="ignore"):
        cols = np.maximum(np.ceil(sx.min(1) - 0.5 - CULL_MARGIN), 0) < np.minimum(np.ceil(sx.max(1) - 0.5 + CULL_MARGIN), W)
        rows = np.maximum(np.ceil(sy.min(1) - 0.5 - CULL_MARGIN), 0) < np.minimum(np.ceil(sy.max(1) - 0.5 + CULL_MARGIN), H)
    k = (area > 0) & cols & rows                               # counter-clockwise front faces
    return src[k] + s0, Wc[k], ndc[k]


def guard_band(src, Wc, ndc):
    """Triangles reaching past |x| or |y| = GUARD_BAND in NDC clipped there, so that every
    screen coordinate the raster sees is within GUARD_BAND / 2 + 1 view widths of it: a
    corner just in front of the near plane, or a 1e-4 degree view, put corners at 1e20
    pixels, past int64 in a span's pixel bounds and past float64's pixel resolution. The new
    corners are blends in NDC, i.e. in screen space, where the engine's attributes and depth
    are linear: the part of a triangle inside the band keeps its planes, only the rounding
    of the corners moves. Most meshes reach no band edge and pass untouched."""
    for axis in (0, 1):
        for sign in (1.0, -1.0):
            d = GUARD_BAND - sign * ndc[..., axis]
            if not (d < 0).any():
                continue
            s2, W2 = clip_plane(d)
            src, Wc = src[s2], np.einsum("tij,tjk->tik", W2, Wc[s2])
            ndc = np.einsum("tij,tjk->tik", W2, ndc[s2])
    return src, Wc, ndc


def joined(pieces: list, key: str):
    """One field of every piece, concatenated, the pieces' copies of it dropped: joining
    holds the frame plus one field twice, never the whole frame twice."""
    return np.concatenate([p.pop(key) for p in pieces])


def row_bins(sy, H: int):
    """(rows per block, bin_start, bin_items): each block's triangles in index order (GL's draw
    order for depth ties). Blocks of ROWS_PER_BLOCK rows, doubled while the bins would hold
    more than MAX_BIN_ENTRIES entries (tall slivers: 400k over 2048 rows were 1.06 GiB of bins).
    Filled BIN_PIECE entries at a time, so the sort's temporaries stay small beside the bins."""
    T = len(sy)
    r0 = np.clip(np.floor(sy.min(axis=1) - 0.5), 0, H - 1).astype(np.int64) if T else np.zeros(0, np.int64)
    r1 = np.clip(np.ceil(sy.max(axis=1) - 0.5), 0, H - 1).astype(np.int64) if T else np.zeros(0, np.int64)
    rpb = ROWS_PER_BLOCK
    while rpb < H and int((r1 // rpb - r0 // rpb + 1).sum()) > MAX_BIN_ENTRIES:
        rpb *= 2
    nblocks = (H + rpb - 1) // rpb
    y0, y1 = r0 // rpb, r1 // rpb
    del r0, r1
    per_block = np.zeros(nblocks + 1, np.int64)                # a triangle enters at y0, leaves after y1
    np.add.at(per_block, y0, 1)
    np.add.at(per_block, y1 + 1, -1)
    bin_start = np.concatenate([[0], np.cumsum(np.cumsum(per_block)[:-1])])
    bin_items = np.empty(int(bin_start[-1]), np.int64)
    fill = bin_start[:-1].copy()                               # each block's next free entry
    ends = np.cumsum(y1 - y0 + 1)                              # entries up to each triangle
    t0 = done = 0                                              # triangles, entries placed so far
    while t0 < T:                                              # whole triangles, ~BIN_PIECE entries
        t1 = max(int(np.searchsorted(ends, done + BIN_PIECE, "right")), t0 + 1)
        reps = y1[t0:t1] - y0[t0:t1] + 1
        tri = np.repeat(np.arange(t0, t1), reps)
        first = np.cumsum(reps) - reps
        blk = np.repeat(y0[t0:t1], reps) + (np.arange(len(tri)) - np.repeat(first, reps))
        order = np.argsort(blk, kind="stable")                 # tri ascends already: index order kept
        blk, tri = blk[order], tri[order]
        rank = np.arange(len(blk)) - np.searchsorted(blk, blk, "left")   # place within its block
        bin_items[fill[blk] + rank] = tri
        fill += np.bincount(blk, minlength=nblocks)
        t0, done = t1, int(ends[t1 - 1])
    return rpb, bin_start, bin_items


@dataclass
class Frame:
    """Everything raster() takes, built once per (scene, method, options)."""
    inputs: RasterInputs
    cfg: Config
    shape: tuple
    dtype: type
    faces: np.ndarray     # mesh face index of each rasterized triangle


def prepare(scene, options: Options = Options(engine=M.SCANLINE), restart=0, strict=True) -> Frame:
    options.validate()
    rec = M.require_engine(options.method, M.SCANLINE)
    lp = loop_of(rec)
    method, precision = rec.name, options.precision
    highlight = lp.highlight or options.highlight
    dt = PRECISIONS[precision]
    vectors = options.resolved_vectors()
    sa = scene_arrays(scene, strict)
    lt = sa.lights
    W, H = sa.width, sa.height
    ndir, npos = len(lt.dir_L), len(lt.F)
    nl = ndir + npos
    spec = bool(np.any(sa.ks > 0))
    blinn = highlight == "blinn" and spec
    local = sa.local_viewer and spec
    gouraud = lp.gouraud
    span = lp.spans.get(highlight if spec else "diffuse")       # a highlight name, or ks = 0
    use_rec = gouraud or (span is not None and npos == 0 and not local)
    if not use_rec and lp.surface is None:
        raise InputError("--method", f"{method} {CONSTANT_L_ONLY}")
    kind = K.GOURAUD_LOOP if gouraud else K.PAPER_LOOP if use_rec else K.VECTOR_LOOP
    surface = lp.surface if lp.surface is not None else -1
    paper_loop = K.LOOP_AT[span] if kind == K.PAPER_LOOP else None       # its entry of the one table
    reflect_slot = (paper_loop is not None and paper_loop.h_slot) or (kind == K.VECTOR_LOOP and surface == K.REFLECTION)
    wrapv = vectors != "exact" and kind == K.VECTOR_LOOP
    literal = vectors == "reflect-literal"

    hybrid = lp.surface == K.HYBRID
    fragment_lit = not gouraud
    textured = scene.has_texture()
    face_tex = scene.face_texture() if textured else None

    def setup(keep, Wc, ndc):
        """One piece's kept triangles: screen corners, depth plane, attribute planes, the
        per-triangle constants and materials (and the attributes' offsets in a plane row)."""
        T = len(keep)
        sx, sy = cam_math.ndc_to_pixels(ndc, W, H)
        xy = np.ascontiguousarray(np.stack([sx, sy], -1))
        del sx, sy
        # attributes at the ORIGINAL corners (vertex lighting as GL's vertex stage);
        # a clipped corner gets its weights' blend of them (GL interpolates in clip space)
        fk = sa.faces[keep]
        P = sa.corners(fk)
        N = sa.normals[fk]
        n = np.asarray(sa.mesh.face_normals(fk), np.float64)
        cen = P.mean(axis=1)
        mat = sa.face_material[keep]                           # each triangle's material
        albedo = None if sa.albedo is None else sa.albedo[fk]  # (T, 3, 3) vertex colours

        cols, offs = [], {}

        def add(name, a):
            offs[name] = sum(c.shape[-1] for c in cols)
            cols.append(a if a.ndim == 3 else a[..., None])

        add("N", (N + n[:, None, :]) if reflect_slot else N)
        if fragment_lit and local and kind == K.VECTOR_LOOP:
            kE = np.ones(T) if (not wrapv or literal) else \
                1.0 / np.sqrt(np.maximum(np.einsum("ti,ti->t", cen, cen), TINY_DIST2))
            add("EP", -P * kE[:, None, None])
        tconst = [n]
        if kind == K.VECTOR_LOOP and npos:
            FPs = []
            for j in range(npos):
                Fc = lt.F[j] - cen
                d2 = np.maximum(np.einsum("ti,ti->t", Fc, Fc), TINY_DIST2)
                kj = np.ones(T) if (not wrapv or literal) else 1.0 / np.sqrt(d2)
                FPs.append(kj[:, None, None] * (lt.F[j] - P))
                tconst += [Fc / np.sqrt(d2)[:, None], kj[:, None]]
            add("FP", np.concatenate(FPs, axis=-1))
        if hybrid or gouraud:                                  # the vertex stage, exact vectors
            V = vertex.corner_view(P, sa.view_dir, sa.local_viewer)
            diff, specv = vertex.corner_lights(lt, P, N, V, blinn, sa.shininess[mat][:, None],
                                               sa.ks[mat][:, None], specular=gouraud)
            del V
        if hybrid:
            add("IDF", diff)
        if gouraud:
            C = sa.color[mat][:, None] if albedo is None else albedo
            rgb = vertex.corner_colours(diff, specv, lt.radiance, sa.ka[mat][:, None], sa.kd[mat][:, None],
                                        sa.ks[mat][:, None], C, sa.specular_color[mat][:, None])
            if textured:   # ambient + diffuse (the texel multiplies them per pixel) and the highlight apart
                ad = vertex.corner_colours(diff, specv, lt.radiance, sa.ka[mat][:, None], sa.kd[mat][:, None],
                                           0.0 * sa.ks[mat][:, None], C, sa.specular_color[mat][:, None])
                add("RGB", ad)
                add("GSPEC", rgb - ad)
            else:
                add("RGB", rgb)
        elif albedo is not None:
            add("ALB", albedo)                                 # C, interpolated as the other attributes
        uvw = None
        if textured:   # u, v and w at the corners, blended as clip coordinates are (a clipped corner)
            vp = sa.view_proj
            w0 = np.einsum("j,tcj->tc", vp[3, :3], P) + vp[3, 3]
            uvw = np.einsum("tij,tjk->tik", Wc, np.concatenate([sa.mesh.uvs[fk], w0[..., None]], axis=-1))
        del P, N, cen, albedo
        corner = np.einsum("tij,tjk->tik", Wc, np.concatenate(cols, axis=-1))
        del cols
        # screen-space planes: a = a0 + ax (x - x0) + ay (y - y0)
        d1 = xy[:, 1] - xy[:, 0]
        d2 = xy[:, 2] - xy[:, 0]
        det = d1[:, 0] * d2[:, 1] - d2[:, 0] * d1[:, 1]
        det = np.where(det != 0, det, 1.0)

        def planes(a):                                         # a: (T, 3, A)
            a1, a2 = a[:, 1] - a[:, 0], a[:, 2] - a[:, 0]
            ax = (a1 * d2[:, 1, None] - a2 * d1[:, 1, None]) / det[:, None]
            ay = (d1[:, 0, None] * a2 - d2[:, 0, None] * a1) / det[:, None]
            return np.stack([a[:, 0], ax, ay], -1)

        extra = {}
        if textured:   # u/w, v/w, 1/w: linear in screen space (divided per pixel: raster.texel_span)
            q = 1.0 / uvw[..., 2:3]
            extra = dict(uvp=planes(np.concatenate([uvw[..., :2] * q, q], axis=-1)), ttex=face_tex[keep])
        return dict(keep=keep, xy=xy, ap=planes(corner), zp=planes(ndc[..., 2:3])[:, 0, :],
                    tc=np.concatenate(tconst, axis=1), mat=mat, **extra), offs

    # --- triangles in screen space, TRIANGLE_CHUNK mesh triangles at a time: a piece's
    # float64 temporaries (~1.5 KB a triangle at their peak) stay bounded whatever the mesh
    pieces = []
    for s0 in range(0, max(len(sa.faces), 1), TRIANGLE_CHUNK):
        piece, offs = setup(*screen_triangles(sa, s0, W, H))
        pieces.append(piece)
    keep, xy, ap, zp, tc, mat = (joined(pieces, key) for key in ("keep", "xy", "ap", "zp", "tc", "mat"))
    uvp, ttex = (joined(pieces, key) for key in ("uvp", "ttex")) if textured else (None, None)
    del pieces
    T = len(keep)
    org = np.ascontiguousarray(xy[:, 0])

    # --- row bins, triangles in index order (GL's draw order for depth ties) ----
    rows_per_block, bin_start, bin_items = row_bins(xy[..., 1], H)

    # --- lights and material in the state's dtype -------------------------------
    v = sa.view_dir
    Ldir = lt.dir_L
    Hb = vertex.unit_rows(Ldir + v) if ndir else np.zeros((0, 3))
    LV = Ldir @ v if ndir else np.zeros(0)
    rad = lt.radiance
    pad = lambda a, shape: a if len(a) else np.zeros(shape)  # noqa: E731 (numba wants >= 1 row)
    if restart == 0 and paper_loop is not None and paper_loop.pieces:   # its table entry says it drifts
        restart = equal_angle_restart(float(np.max(sa.shininess)))   # the shiniest material's
    cfg = Config(
        kind=kind, span=span if kind == K.PAPER_LOOP else -1,
        # a triangle whose material has no highlight runs the method's diffuse paper loop wherever L is
        # constant, as the scene of its object alone does (V is then not needed)
        span_diffuse=lp.spans.get("diffuse", -1) if kind == K.PAPER_LOOP or (kind == K.VECTOR_LOOP and npos == 0)
        else -1,
        surface=surface, modify=lp.modify,
        spec=int(spec), blinn=int(blinn), wrapv=int(wrapv), local=int(local), att=int(lt.atten_on),
        prevl=int(lp.prev_light and wrapv), vertex_diffuse=int(hybrid), tex=int(textured),
        ndir=ndir, npos=npos,
        off_n=offs["N"], off_ep=offs.get("EP", 0), off_fp=offs.get("FP", 0), off_idf=offs.get("IDF", 0),
        off_rgb=offs.get("RGB", 0), off_alb=offs.get("ALB", 0),   # ALB > 0 when present: N comes first
        off_gspec=offs.get("GSPEC", 0),
        mode=0, restart=int(restart))
    cfg = Config(*(int(x) for x in cfg))                         # every field an int64 for numba
    shin = sa.shininess * (0.5 if (blinn and lp.half_blinn_exponent) else 1.0)
    cast = lambda a: np.ascontiguousarray(a, dt)  # noqa: E731
    pow_cut = np.where(shin > 0, POW_FLOOR ** (1.0 / np.maximum(shin, FLOAT64_TINY)), 0.0)
    table = np.concatenate([sa.ka[:, None] * sa.color, sa.kd[:, None] * sa.color, sa.ks[:, None] * sa.specular_color,
                            shin[:, None], pow_cut[:, None], sa.ka[:, None], sa.kd[:, None], sa.ks[:, None],
                            sa.color, inline_pow(dt, shin, pow_cut)[:, None]], axis=1)   # raster.M_*
    texels, tinfo = texture_table(scene, dt)
    inputs = RasterInputs(
        W=W, H=H, rows_per_block=rows_per_block, xy=xy, org=org, zp=zp, ap=ap, tc=tc,
        bin_start=bin_start, bin_items=bin_items, c=cast(K.CONSTANTS),
        Ldir=cast(pad(Ldir, (1, 3))), Hb=cast(pad(Hb, (1, 3))), LV=cast(pad(LV, (1,))), vdir=cast(v),
        rad=cast(pad(rad, (1, 3))), spot=pad(lt.spot.astype(np.int64), (1,)).astype(np.int64),
        S=cast(pad(lt.S, (1, 3))), sexp=cast(pad(lt.exponent, (1,))), att=cast(pad(lt.atten, (1, 3))),
        mat=cast(table), tmat=np.ascontiguousarray(mat if T else np.zeros(1, np.int64), np.int64),
        uvp=np.ascontiguousarray(uvp if textured and T else np.zeros((1, 3, 3))),
        ttex=np.ascontiguousarray(ttex if textured and T else np.full(1, -1), np.int64), texels=texels, tinfo=tinfo)
    return Frame(inputs, cfg, (H, W), dt, keep)


def inline_pow(dt, shin, cut) -> np.ndarray:
    """Per material, 1.0 where the raster may take powf.powf for libm's powf: float32, this
    libm's powf is the one it ports (powf.matches_platform), and every base b the highlight
    raises (cut < b <= 1) is in the ported path: the exponent n a positive normal float, the
    cut (as float32) a normal one, n log2(cut) above -125 (the port's range is |n log2 b| < 126)."""
    if dt is not np.float32 or not powf.matches_platform():
        return np.zeros(len(shin))
    tiny = float(np.finfo(np.float32).tiny)
    n32, cut32 = shin.astype(np.float32).astype(np.float64), cut.astype(np.float32).astype(np.float64)
    with np.errstate(divide="ignore", invalid="ignore"):
        ok = np.isfinite(n32) & (n32 >= tiny) & (cut32 >= tiny) & (n32 * np.log2(np.maximum(cut32, tiny)) > -125.0)
    return ok.astype(np.float64)


def texture_table(scene, dt) -> tuple:
    """(texels, rows): every texture's linear texels (bottom row first, scene/texture.py) flat in
    the state's dtype, and per texture its raster.T_* row; one dummy row for none."""
    textures = scene.textures()[0]
    wraps = {"repeat": R.WRAP_REPEAT, "clamp": R.WRAP_CLAMP, "mirror": R.WRAP_MIRROR}
    flat, rows, off = [], [], 0
    for t in textures:
        lin = t.linear()
        flat.append(lin.ravel())
        rows.append((off, lin.shape[1], lin.shape[0], wraps[t.wrap_s], wraps[t.wrap_t]))
        off += lin.size
    texels = np.ascontiguousarray(np.concatenate(flat) if flat else np.ones(3), dt)
    return texels, np.asarray(rows if rows else [(0, 1, 1, 0, 0)], np.int64)


def equal_angle_restart(shininess: float) -> int:
    """Pixels per equal-angle piece: 2cos(t) rounded to float32 (6e-8) bends the Chebyshev
    recurrence by ~K^2 6e-8 / 2 over K pixels, and the power multiplies an error of R.V by the
    shininess n, so K = sqrt(EQUAL_ANGLE_TOLERANCE / (n 6e-8)) keeps the highlight within ~1e-3
    (measured, 1080p: max |f32 - f64| 0.017 unrestarted; docs/benchmarks.md, float32 drift). Both precisions run
    the same pieces, so float64 is the same method exactly: each piece steps at equal angles from
    its own end normals (closer to Phong's normalize(lerp) than one whole-span arc)."""
    n = max(float(shininess), 1.0)
    return int(min(max(math.sqrt(EQUAL_ANGLE_TOLERANCE / (n * FLOAT32_EPS)), 2), EQUAL_ANGLE_MAX_PIECE))


def run(frame: Frame, mode: int = 0, target=None):
    """raster() on a prepared frame: (rgba (H, W, 4) of the frame's dtype, ids, counts).

    target: the (rgba, ids, counts) of an earlier run of this frame, rendered over in place
    as GL draws into its framebuffer (the raster writes every pixel of rgba and ids in mode 0,
    so nothing is cleared first); None: new arrays. Modes 1-3 (engine.timings) leave covered
    pixels of a new rgba at 0 and of a reused one as they were."""
    H, W = frame.shape
    nblocks = len(frame.inputs.bin_start) - 1
    if target is None:
        out = (np.empty if mode == 0 else np.zeros)((H, W, 4), frame.dtype)
        ids = np.empty((H, W), np.int32)
        counts = np.empty((nblocks, 2), np.int64)
    else:
        out, ids, counts = target
        if out.shape != (H, W, 4) or out.dtype != frame.dtype or ids.shape != (H, W) or counts.shape != (nblocks, 2):
            raise ValueError("run: target is not an earlier run's output of this frame")
    with _compile_notice(frame.dtype):
        R.raster(frame.inputs, frame.cfg._replace(mode=mode), out, ids, counts)
    return out, ids, counts


COMPILE_ESTIMATE_S = 50         # the raster's compile per precision: 48.8 s on the quiet 2-core VM (docs/benchmarks.md)
_READY = set()


@contextmanager
def _compile_notice(dtype):
    """One stderr line when numba starts compiling the engine for a precision (silent for ~a
    minute otherwise); nothing when it loads from the cache (numba compiles only on a miss)."""
    if dtype in _READY:
        yield
        return
    from numba.core import event

    name = np.dtype(dtype).name

    class Notice(event.Listener):
        said = False

        def on_start(self, ev):
            if not self.said:
                self.said = True
                print(f"compiling the scan-line engine for {name}, once: ~{COMPILE_ESTIMATE_S} s",
                      file=sys.stderr, flush=True)

        def on_end(self, ev):
            pass

    with event.install_listener("numba:compile", Notice()):
        yield
    _READY.add(dtype)


def compile_engine(precision: str) -> float:
    """Seconds to compile (or load) the raster for one precision: one tiny frame, whose
    compile brings in every span loop and pass the raster can call."""
    from ..scene.scene import Camera, DirectionalLight, Scene
    from ..scene.mesh import Mesh
    t0 = time.perf_counter()
    tri = Mesh(np.array([[-1.0, -1.0, 0.0], [1.0, -1.0, 0.0], [0.0, 1.0, 0.0]]), np.array([[0, 1, 2]]))
    scene = Scene(mesh=tri, lights=(DirectionalLight(direction=(0.0, 0.0, -1.0)),),
                  camera=Camera(position=(0.0, 0.0, 3.0), width=4, height=4))
    run(prepare(scene, Options(engine=M.SCANLINE, precision=precision)))
    return time.perf_counter() - t0


def render(scene, options: Options = Options(engine=M.SCANLINE), restart=0, strict=True) -> np.ndarray:
    """float32 (H, W, 4): linear RGB before clamping, coverage in alpha, row 0 at the top.
    restart = K > 0 sets each span up afresh every K pixels (float32 drift, measure/drift.py)."""
    out, _, _ = run(prepare(scene, options, restart, strict))
    return out.astype(np.float32, copy=False)


def render_depth(scene, options: Options = Options(engine=M.SCANLINE), restart=0, strict=True):
    """(float32 rgba as render, float32 (H, W) eye-space distance along the view axis, inf
    where uncovered): render_outputs with depth."""
    img, z, _ = render_outputs(scene, options, True, False, restart, strict)
    return img, z


def outputs(scene, options: Options = Options(engine=M.SCANLINE), depth: bool = False, ids: bool = False,
            faces: bool = False, restart=0, strict=True):
    """(rgba in the precision's dtype, depth, ids, faces), each None unless asked for, from one
    raster: depth float32 (H, W) the visible triangle's NDC z plane at each pixel centre, in
    float64, inverted through the projection (camera.view_distance), inf where uncovered; ids
    int32 (H, W) the visible triangle's object (its index in scene.objects), faces its mesh face
    index, both -1 where uncovered."""
    frame = prepare(scene, options, restart, strict)
    out, tri, _ = run(frame)
    covered = tri >= 0
    rows, cols = np.nonzero(covered)
    t = tri[rows, cols]
    z = obj = face = None
    if depth:
        org, zp = frame.inputs.org, frame.inputs.zp
        z = np.ones(frame.shape)
        z[rows, cols] = zp[t, 0] + zp[t, 1] * (cols + 0.5 - org[t, 0]) + zp[t, 2] * (rows + 0.5 - org[t, 1])
        z = cam_math.view_distance(z, fitted_camera(scene, strict), covered)
    if ids:
        obj = np.full(frame.shape, -1, np.int32)
        obj[rows, cols] = scene.face_object()[frame.faces[t]]
    if faces:
        drawn = frame.faces if len(frame.faces) else np.full(1, -1)   # nothing drawn: every face is -1
        face = np.where(covered, drawn[np.maximum(tri, 0)], -1)
    return out, z, obj, face


def render_outputs(scene, options: Options = Options(engine=M.SCANLINE), depth: bool = True, ids: bool = True,
                   restart=0, strict=True):
    """(float32 rgba as render, depth or None, ids or None) from one raster (outputs)."""
    out, z, obj, _ = outputs(scene, options, depth, ids, False, restart, strict)
    return out.astype(np.float32, copy=False), z, obj


def render_ids(scene, options: Options = Options(engine=M.SCANLINE), strict=True):
    """(rgba in the precision's dtype, visible triangle per pixel: mesh face index, -1 for none)."""
    out, _, _, face = outputs(scene, options, faces=True, strict=strict)
    return out, face


def timings(scene, methods, options: Options = Options(engine=M.SCANLINE), repeats=5, restart=0,
            per_sample=1) -> dict:
    """Per method: ns_per_pixel of the inner loop alone and setup ns per span.

    Each frame runs in four modes, interleaved round by round (every method's every mode
    once a round, the order rotated: interleave.py): all, no combine
    (pow and material), no inner loop, visibility only. Inner loop = median(no
    combine) - median(no inner loop) over the shaded pixels; setup = median(no
    inner loop) - median(visibility) over the spans; frame = median(all).
    `rounds` keeps each round's inner-loop ns per pixel (same-round ratios).
    per_sample: frames run back to back per timed sample (their mean is the sample),
    so that a small frame's difference of two modes stands above the timer's noise."""
    frames = {m: prepare(scene, replace(options, method=m), restart) for m in methods}
    # compile / load the cache; each method's frames are drawn into one set of buffers, as
    # GL's into its framebuffer (benchmarks/scanline_vs_gl.py)
    targets = {m: run(fr) for m, fr in frames.items()}
    counts = {}

    def seconds(label):
        m, mode = label
        t0 = time.perf_counter()
        for _ in range(per_sample):
            _, _, c = run(frames[m], mode, targets[m])
        t = (time.perf_counter() - t0) / per_sample
        if mode == 0:
            counts[m] = c.sum(axis=0)
        return t

    samples = interleave([(m, mode) for m in frames for mode in range(4)], repeats, seconds)
    times = {m: {mode: samples[m, mode] for mode in range(4)} for m in methods}
    out = {}
    for m in methods:
        med = {mode: float(np.median(v)) for mode, v in times[m].items()}
        spans, pixels = (int(x) for x in counts[m])   # of mode 0
        diffs = {"ns_per_pixel": (1, 2, pixels), "combine_ns_per_pixel": (0, 1, pixels),
                 "setup_ns_per_span": (2, 3, spans)}
        out[m] = {key: _per(med[a] - med[b], count) for key, (a, b, count) in diffs.items()}
        out[m].update({
            "frame_ms": med[0] * 1e3, "spans": spans, "pixels": pixels,
            "rounds": [(a - b) / pixels * 1e9 for a, b in zip(times[m][1], times[m][2])] if pixels else [],
            "frame_rounds_ms": [t * 1e3 for t in times[m][0]],
        })
        unresolved = {key: _unresolved([x - y for x, y in zip(times[m][a], times[m][b])], count)
                      for key, (a, b, count) in diffs.items() if count and out[m][key] is None}
        if unresolved:
            out[m]["unresolved"] = unresolved
        if not pixels:
            out[m]["note"] = NOTHING_MEASURED
    return out


NOTHING_MEASURED = ("nothing measured per pixel or per span: the frame shades no pixel "
                    "(the mesh is off screen or culled), so those are null")


def _per(seconds: float, count: int) -> float | None:
    """ns per item of a time difference of medians; None for no items, and None where the
    difference is not above 0: the timer did not resolve it (noise, or a loop shorter than the
    spread of the frame times), and a 0 the loop did not take is never reported."""
    ns = seconds / count * 1e9 if count else 0.0
    return ns if ns > 0 else None


def _unresolved(diffs: list, count: int) -> str:
    """What is said in place of a difference the timer did not resolve: the rounds' range."""
    ns = sorted(d / count * 1e9 for d in diffs)
    return (f"below the timer's resolution: the median difference is not above 0 (rounds "
            f"{ns[0]:.2f} to {ns[-1]:.2f} ns)")


def renderer_name(options: Options) -> str:
    """What bench.json's `renderer` says of this engine: engine, precision, numba, threads, CPU."""
    import numba

    from ..machine import cpu_name
    return (f"{M.SCANLINE} {options.precision} (numba {numba.__version__}, {numba.get_num_threads()} threads), "
            f"{cpu_name()}")


def numba_threads() -> int:
    import numba
    return numba.get_num_threads()

