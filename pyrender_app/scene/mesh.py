"""Meshes: loaded with trimesh or built as primitives; unit vertex normals (docs/scene-format.md).

A Mesh keeps float64 data. The renderer de-indexes it (three corners per
triangle) so every corner can carry its triangle's face normal n and centroid,
which reflection shading (Eq. 27) and the per-triangle vector scaling use.
"""

from __future__ import annotations

import math
import warnings
from contextlib import contextmanager
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from .arguments import api
from .budget import check_triangles
from ..constants import FLOAT64_TINY, MAX_COORD, MAX_MESH_FILE_BYTES, MAX_ROTATE_DEGREES
from ..errors import InputError, warn
from .validate import Reader, file_path, plain, reader_for, show

if TYPE_CHECKING:
    import os

    import trimesh
    from numpy.typing import ArrayLike

# parameters each primitive takes: "int", "float", "count" (int or [int, int]), "vec2", "vec3"
PRIMITIVE_KEYS = {
    "icosphere": {"subdivisions": "int", "radius": "float"},
    "uv_sphere": {"radius": "float", "count": "count"},
    "torus": {"major_radius": "float", "minor_radius": "float",
              "major_sections": "int", "minor_sections": "int", "count": "count"},
    "cylinder": {"radius": "float", "height": "float", "sections": "int", "count": "int"},
    "box": {"extents": "vec3", "size": "vec3"},
    "plane": {"size": "vec2", "count": "count"},
}
# Other names users reach for (trimesh's `count`, a box's `size`): alias -> the key it stands for.
PRIMITIVE_ALIASES = {
    "torus": {"count": ("major_sections", "minor_sections")},
    "cylinder": {"count": ("sections",)},
    "box": {"size": ("extents",)},
}


NORMAL_MODES = ("file", "smooth", "flat")


def mesh_keys(r: Reader) -> dict:
    """normals, translate, scale, rotate and vertex_colors of a [mesh] table, or of Mesh's keywords
    (one check for both)."""
    return {
        "normals": r.choice("normals", None, NORMAL_MODES) if r.raw("normals") is not None else None,
        "translate": r.vector("translate", [0.0, 0.0, 0.0], bound=MAX_COORD),
        "scale": r.number("scale", 1.0, lo=0.0, hi=MAX_COORD, lo_open=True),
        "rotate": r.vector("rotate", [0.0, 0.0, 0.0], lo=-MAX_ROTATE_DEGREES, hi=MAX_ROTATE_DEGREES),
        "vertex_colors": r.boolean("vertex_colors", True),
    }


class Mesh:
    """A triangle mesh in world units with unit vertex normals (docs/scene-format.md: [mesh]).

    `Mesh(vertices, faces, normals=None)` takes numpy arrays: vertices (V, 3),
    faces (F, 3) vertex indices, counter-clockwise seen from the front, and
    normals (V, 3) per vertex (normalized here) or None for smooth normals.
    The keywords are the [mesh] table's keys, with its defaults and its checks:
    `normals_mode` is the table's `normals` ("file" when normals are given,
    else "smooth"; "flat"), then `scale`, `rotate` (degrees about x, then y,
    then z) and `translate` are applied in that order. `colors` (V, 3) or
    (V, 4) in [0, 1] are vertex colours, the diffuse and ambient colour C in
    place of the material's (alpha is ignored). `uvs` (V, 2) are texture coordinates
    ((0, 0) the image's bottom-left corner, as trimesh and OpenGL), `texture` the base-colour
    texture they map (an image file's path, an (H, W, 3|4) sRGB array top row first, or a
    Texture; it needs uvs). Bad input raises InputError.
    The arrays are read-only: a changed mesh is a new Mesh.
    """

    positions: np.ndarray  # (V, 3) float64, world units
    normals: np.ndarray    # (V, 3) float64, unit length
    faces: np.ndarray      # (F, 3) int64, counter-clockwise front faces
    colors: "np.ndarray | None"   # (V, 3) float64 linear RGB in [0, 1]: the diffuse colour C per vertex
    uvs: "np.ndarray | None"      # (V, 2) float64 texture coordinates
    texture: "Texture | None"     # the base-colour texture the uvs map (scene/texture.py)
    source: str

    @api("Mesh")
    def __init__(self, vertices: "ArrayLike", faces: "ArrayLike", normals: "ArrayLike | None" = None, *,
                 normals_mode: str | None = None, translate: "ArrayLike" = (0.0, 0.0, 0.0), scale: float = 1.0,
                 rotate: "ArrayLike" = (0.0, 0.0, 0.0), colors: "ArrayLike | None" = None,
                 uvs: "ArrayLike | None" = None, texture=None) -> None:
        keys = mesh_keys(reader_for(self, "[mesh]", {"normals": normals_mode, "translate": translate,
                                                     "scale": scale, "rotate": rotate}))
        keys.pop("vertex_colors")   # arrays: colors= is given or not
        where = type(self).__name__
        v = _array(vertices, np.float64, where, "vertices")
        f = _array(faces, np.int64, where, "faces")
        n = None if normals is None else _array(normals, np.float64, where, "normals")
        if n is not None and n.shape != v.shape:
            raise InputError(where, f"normals: shape {n.shape} differs from the vertices' {v.shape}")
        c = None if colors is None else _color_array(colors, len(v), where)
        uv = None if uvs is None else _uv_array(uvs, len(v), where)
        tex = texture_argument(texture, uv is not None, where)
        with _quiet():   # a 1e300 vertex is its InputError alone, as from a file
            self._set(*_finish(v, f, n, **keys, where=where, scene_file=where, merge=False,
                               name="Mesh(normals=None)", colors=c, uvs=uv), "<arrays>", tex)

    @classmethod
    def from_trimesh(cls, tm: "trimesh.Trimesh | trimesh.Scene", *, normals_mode: str | None = None,
                     translate: "ArrayLike" = (0.0, 0.0, 0.0), scale: float = 1.0,
                     rotate: "ArrayLike" = (0.0, 0.0, 0.0), vertex_colors: bool = True, texture=None) -> "Mesh":
        """A Mesh of a trimesh.Trimesh, or of a trimesh.Scene's geometries placed by its graph and
        merged; its vertex normals only with normals_mode="file" (otherwise the smooth normals of
        docs/scene-format.md, as for a mesh file without normals); its vertex colours unless
        vertex_colors=False; its texture and uvs (texture=False drops it, an image replaces it).
        Anything else (a point cloud, a path) raises InputError."""
        import trimesh

        from .parts import _colors, _parts, _uvs

        where = f"{cls.__name__}.from_trimesh"
        if isinstance(tm, trimesh.Scene):
            parts = _parts(tm, where)
            v, f, n, colors = _joined(parts)
            n = n if normals_mode == "file" else None
            uvs, tex = joined_texture(parts, where)
        elif isinstance(tm, trimesh.Trimesh):
            v, f = np.asarray(tm.vertices), np.asarray(tm.faces)
            n = np.asarray(tm.vertex_normals) if normals_mode == "file" else None
            colors = _colors(tm)[0]
            uvs, tex = _uvs(tm, where)
        else:
            raise InputError(where, f"expected a trimesh.Trimesh or trimesh.Scene, got a "
                                    f"{type(tm).__module__.split('.')[0]}.{type(tm).__name__}"
                                    + (" (no triangles)" if type(tm).__module__.startswith("trimesh") else ""))
        uvs, tex = with_texture(uvs, tex, texture_key(texture, f"{where}: texture", Path.cwd()), where, "texture")
        return cls(v, f, n, normals_mode=normals_mode, translate=translate, scale=scale, rotate=rotate,
                   colors=colors if vertex_colors else None, uvs=uvs, texture=tex)

    @classmethod
    def load(cls, path: "str | os.PathLike", *, normals_mode: str | None = None,
             translate: "ArrayLike" = (0.0, 0.0, 0.0), scale: float = 1.0,
             rotate: "ArrayLike" = (0.0, 0.0, 0.0), vertex_colors: bool = True, texture=None) -> "Mesh":
        """A mesh file (any format trimesh reads), read as the scene file's [mesh] path is: a file of
        several parts is one merged mesh (pyrender_app.load_objects keeps the parts); texture: an
        image file replacing the file's, False to ignore the file's."""
        where = f"{cls.__name__}.load"
        keys = mesh_keys(Reader(where, {k: plain(v) for k, v in (
            ("normals", normals_mode), ("translate", translate), ("scale", scale), ("rotate", rotate),
            ("vertex_colors", vertex_colors))}, "[mesh]"))
        return load_mesh(path=file_path(where, path), **keys, scene_file=where,
                         texture=texture_key(texture, where, Path.cwd()))

    @classmethod
    def _of(cls, positions, normals, faces, source, colors=None, uvs=None, texture=None) -> "Mesh":
        """A Mesh of arrays already checked (the loader's, a rescaled copy)."""
        m = object.__new__(cls)
        m._set(positions, normals, faces, colors, uvs, source, texture)
        return m

    def _set(self, positions, normals, faces, colors, uvs, source, texture=None):
        object.__setattr__(self, "texture", texture)
        for name, a in (("positions", positions), ("normals", normals), ("faces", faces), ("colors", colors),
                        ("uvs", uvs)):
            if a is not None:
                a = np.ascontiguousarray(a)
                a.flags.writeable = False   # the renderer keeps uploaded buffers by mesh identity
            object.__setattr__(self, name, a)
        object.__setattr__(self, "source", source)

    @property
    def vertices(self) -> np.ndarray:
        """The positions, read-only, by trimesh's name for them."""
        return self.positions

    def __setattr__(self, name, value):
        raise AttributeError(f"Mesh is immutable: make a new Mesh instead of setting {name}")

    def __repr__(self) -> str:
        return f"Mesh({len(self.positions)} vertices, {len(self.faces)} triangles, source={self.source!r})"

    def scaled(self, s: float) -> "Mesh":
        """The same mesh with every position multiplied by s (normals unchanged)."""
        return Mesh._of(self.positions * s, self.normals, self.faces, self.source, self.colors, self.uvs,
                        self.texture)

    def extent(self) -> float:
        """The diagonal of the bounding box (kept: the arrays are read-only)."""
        kept = self.__dict__.get("_extent")
        if kept is None:
            kept = float(_row_norms((self.positions.max(axis=0) - self.positions.min(axis=0))[None])[0])
            object.__setattr__(self, "_extent", kept)
        return kept

    def posed(self, pose: np.ndarray, where: str, key: str) -> "Mesh":
        """The mesh placed by an invertible affine 4x4 object-to-world matrix: positions by it,
        normals by its inverse transpose (renormalized), and a mirroring pose (negative
        determinant) reverses each triangle's corners, so front faces stay counter-clockwise."""
        a, t = pose[:3, :3], pose[:3, 3]
        v = self.positions @ a.T + t
        big = ~(np.abs(v).max(axis=1) <= MAX_COORD) if len(v) else np.zeros(0, bool)
        if np.any(big):
            i = int(np.flatnonzero(big)[0])
            raise InputError(where, f"{key}: vertex {i} lies at {show(v[i].tolist())} once placed: "
                                    f"coordinates must lie within [-{MAX_COORD:g}, {MAX_COORD:g}]")
        n = unit_rows(self.normals @ np.linalg.inv(a))[0]
        f = self.faces[:, ::-1] if np.linalg.det(a) < 0 else self.faces
        return Mesh._of(v, n, f, self.source, self.colors, self.uvs, self.texture)

    def bounding_sphere(self) -> tuple:
        """(centre, radius): centred on the bounding box, through the farthest vertex."""
        centre = (self.positions.min(axis=0) + self.positions.max(axis=0)) / 2.0
        return centre, float(_row_norms(self.positions - centre).max())

    @property
    def triangles(self) -> np.ndarray:
        """(F, 3, 3) float64: each triangle's corner positions."""
        return self.positions[self.faces]

    def corners(self, faces: np.ndarray | None = None) -> tuple:
        """(P0, P1, P2): each triangle's corner positions, (F, 3) float64 each."""
        f = self.faces if faces is None else faces
        return self.positions[f[:, 0]], self.positions[f[:, 1]], self.positions[f[:, 2]]

    def face_normals(self, faces: np.ndarray | None = None, corners: tuple | None = None) -> np.ndarray:
        """Unit geometric normal n of each triangle, turned to the side of N0+N1+N2 (docs/scene-format.md).

        A zero-area triangle has no geometric normal: it takes normalize(N0+N1+N2)
        (it covers no pixel, but its corners still go through the vertex shader).
        """
        faces = self.faces if faces is None else faces   # a subset: the renderer works in pieces
        a, b, c = self.corners(faces) if corners is None else corners
        vn = self.normals
        n = _cross_rows(b - a, c - a)
        s = vn[faces[:, 0]] + vn[faces[:, 1]] + vn[faces[:, 2]]
        n_len = _row_norms(n)
        unit = n / np.maximum(n_len, FLOAT64_TINY)[:, None]
        bad = ~(n_len > 0)
        if bad.any():
            s_bad = s[bad]
            s_len = _row_norms(s_bad)
            unit[bad] = np.where(s_len[:, None] > 0, s_bad / np.maximum(s_len, FLOAT64_TINY)[:, None], [0.0, 0.0, 1.0])
        flip = np.einsum("ij,ij->i", unit, s) < 0
        unit[flip] *= -1.0
        return unit

    def centroids(self, faces: np.ndarray | None = None, corners: tuple | None = None) -> np.ndarray:
        """(F, 3) float64: each triangle's centroid c (Eq. 27's per-triangle point)."""
        a, b, c = self.corners(faces) if corners is None else corners
        return (a + b + c) / 3.0   # as .mean(axis=1), without the (F, 3, 3) copy


def merged(meshes, fill) -> Mesh:
    """One mesh of several, their vertices and faces concatenated in order (a scene's objects
    drawn at once); colours where any has them, the others' rows their colour in `fill` (one
    RGB per mesh: its material's), so the merged mesh drawn alone looks as the objects do."""
    meshes = list(meshes)
    if len(meshes) == 1:
        return meshes[0]
    offsets = np.cumsum([0] + [len(m.positions) for m in meshes[:-1]])
    colors = None
    if any(m.colors is not None for m in meshes):
        colors = np.concatenate([m.colors if m.colors is not None else
                                 np.broadcast_to(np.asarray(c, np.float64), (len(m.positions), 3))
                                 for m, c in zip(meshes, fill)])
    uvs = None   # texture coordinates where any is textured, 0 for the others (their texel is 1)
    if any(m.texture is not None for m in meshes):
        uvs = np.concatenate([m.uvs if m.texture is not None else np.zeros((len(m.positions), 2)) for m in meshes])
    return Mesh._of(np.concatenate([m.positions for m in meshes]), np.concatenate([m.normals for m in meshes]),
                    np.concatenate([m.faces + o for m, o in zip(meshes, offsets)]),
                    " + ".join(m.source for m in meshes[:3]) + (" + ..." if len(meshes) > 3 else ""), colors, uvs)


def _cross_rows(u: np.ndarray, v: np.ndarray) -> np.ndarray:
    """np.cross of (n, 3) rows, the same products and differences, at half its time."""
    out = np.empty_like(u)
    for i, j, k in ((0, 1, 2), (1, 2, 0), (2, 0, 1)):
        np.multiply(u[:, j], v[:, k], out=out[:, i])
        out[:, i] -= u[:, k] * v[:, j]
    return out


def _row_norms(x: np.ndarray) -> np.ndarray:
    """np.linalg.norm(x, axis=1) for (n, 3) rows, summed in the same order."""
    return np.sqrt(x[:, 0] * x[:, 0] + x[:, 1] * x[:, 1] + x[:, 2] * x[:, 2])


def _unit_rows(v: np.ndarray) -> np.ndarray:
    return v / np.linalg.norm(v, axis=1, keepdims=True)


def unit_rows(v: np.ndarray) -> tuple:
    """(unit rows, their largest component): each row divided by its largest |component| before
    squaring, so lengths of 1e200 do not overflow and of 1e-200 do not underflow; zero rows stay 0."""
    big = np.abs(v).max(axis=1)
    m = v / np.where(big > 0, big, 1.0)[:, None]
    return m / np.maximum(np.linalg.norm(m, axis=1), 1.0 * (big == 0))[:, None], big


def _primitive(name: str, p: dict, where: str = "<scene>", table: str = "[mesh]"):
    """(vertices, faces, analytic normals or None); numpy only (see primitives.py: no trimesh import)."""
    from . import primitives as prim

    for alias, keys in PRIMITIVE_ALIASES.get(name, {}).items():
        if alias in p:
            value = p.pop(alias)
            p.update(zip(keys, value if len(keys) > 1 else (value,)))
    count, keys = prim.triangle_count(name, p)   # before any array is allocated
    check_triangles(count, f"{where}: {table}.{keys}")
    if name == "plane":
        v, f = prim.plane(tuple(p.get("size", (2.0, 2.0))), tuple(p.get("count", (1, 1))))
        return v, f, np.tile([0.0, 0.0, 1.0], (len(v), 1))
    if name == "icosphere":
        v, f = prim.icosphere(subdivisions=p.get("subdivisions", 3), radius=p.get("radius", 1.0))
        return v, f, _unit_rows(v)
    if name == "uv_sphere":
        v, f = prim.uv_sphere(radius=p.get("radius", 1.0), count=tuple(p.get("count", (32, 32))))
        return v, f, _unit_rows(v)
    if name == "torus":
        return prim.torus(major_radius=p.get("major_radius", 1.0), minor_radius=p.get("minor_radius", 0.25),
                          major_sections=p.get("major_sections", 32),
                          minor_sections=p.get("minor_sections", 32))
    if name == "cylinder":
        v, f = prim.cylinder(radius=p.get("radius", 0.5), height=p.get("height", 1.0),
                             sections=p.get("sections", 32))
        return v, f, None
    if name == "box":
        v, f = prim.box(extents=tuple(p.get("extents", (1.0, 1.0, 1.0))))
        return v, f, None
    raise AssertionError(name)


def _raw_file_arrays(path: Path, where: str = "<mesh>"):
    """vertices, faces, the file's own vertex normals (or None) and vertex colours (or None) of
    the whole file, its parts merged (parts.read_parts): normals and colours only where every
    part has them."""
    from .parts import read_parts

    return _joined(read_parts(path, where))


def _joined(parts) -> tuple:
    offsets = np.cumsum([0] + [len(p.vertices) for p in parts[:-1]])
    normals = None if any(p.normals is None for p in parts) else np.concatenate([p.normals for p in parts])
    colors = None if any(p.colors is None for p in parts) else np.concatenate([p.colors for p in parts])
    return (np.concatenate([p.vertices for p in parts]), np.concatenate([p.faces + o for p, o in zip(parts, offsets)]),
            normals, colors)


def _triangles(faces) -> np.ndarray:
    """(F, 3) int64: polygons (quads, pentagons, mixed) split into fans, as trimesh.Trimesh does."""
    f = faces if isinstance(faces, np.ndarray) and faces.ndim == 2 and faces.shape[1] == 3 else None
    if f is None:
        from trimesh.geometry import triangulate_quads
        f = triangulate_quads(faces, use_fan=True)
    return np.asarray(f, dtype=np.int64).reshape(-1, 3)


def _smooth_normals(v: np.ndarray, f: np.ndarray, where: str, merge: bool = False) -> np.ndarray:
    """Area-weighted average of the face normals around each vertex.

    merge: average over every face touching the same position, not just the
    same vertex index (STL stores each triangle's corners separately, OBJ may
    split at seams); the vertex arrays themselves are left as they are.
    A vertex whose faces cancel or have zero area takes its largest face's
    normal (one warning line counts them); one with only zero-area faces, (0, 0, 1).
    """
    tri = v[f]
    fn = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])  # length = 2 * area
    acc = np.zeros_like(v)
    for k in range(3):
        np.add.at(acc, f[:, k], fn)
    if merge:
        _, group = np.unique(v, axis=0, return_inverse=True)
        group = group.ravel()
        summed = np.zeros((group.max() + 1, 3))
        np.add.at(summed, group, acc)
        acc = summed[group]
    length = np.linalg.norm(acc, axis=1)
    if np.any(length == 0):
        used = np.zeros(len(v), bool)
        used[f.ravel()] = True
        bad = (length == 0) & used   # an unused vertex (arrays given to Mesh) has no face to take: (0, 0, 1)
        area = np.linalg.norm(fn, axis=1)
        best = np.full(len(v), -1.0)
        pick = np.zeros((len(v), 3))
        pick[:, 2] = 1.0
        for k in range(3):   # the largest adjacent face, corner by corner
            idx = f[:, k]
            order = np.argsort(area, kind="stable")   # later writes win: the largest face last
            i, a = idx[order], area[order]
            take = a > best[i]
            best[i[take]] = a[take]
            pick[i[take]] = fn[order][take]
        pick_len = np.linalg.norm(pick, axis=1)
        pick = np.where(pick_len[:, None] > 0, pick / np.maximum(pick_len, FLOAT64_TINY)[:, None], [0.0, 0.0, 1.0])
        acc[length == 0] = pick[length == 0]
        length[length == 0] = 1.0
        if bad.any():
            warn(where, f"{int(bad.sum())} vertices have no smooth normal (their faces cancel or have zero area): "
                        "each takes its largest face's normal")
    return acc / length[:, None]


def _color_array(colors, count: int, where: str) -> np.ndarray:
    """(V, 3) float64 in [0, 1] of (V, 3) or (V, 4) colours: floats as they are, integers / 255."""
    try:
        c = np.asarray(colors)
    except (ValueError, TypeError):
        c = None
    if c is None or c.ndim != 2 or c.shape[1] not in (3, 4) or len(c) != count or c.dtype.kind not in "iuf":
        raise InputError(where, f"colors: expected a ({count}, 3) or ({count}, 4) array, got {show(colors)}")
    c = c[:, :3].astype(np.float64) / (255.0 if c.dtype.kind in "iu" else 1.0)
    if not np.all(np.isfinite(c)) or c.min() < 0.0 or c.max() > 1.0:
        raise InputError(where, "colors: every component must lie in [0, 1] (integers in [0, 255])")
    return c


@contextmanager
def _quiet():
    """numpy's overflow warnings silenced: what overflows is checked and refused in one line."""
    with np.errstate(all="ignore"), warnings.catch_warnings():
        warnings.simplefilter("ignore")
        yield


def load_mesh(**kw) -> Mesh:
    """A validated Mesh; numpy's overflow warnings stay silent (a 1e300 vertex is one error line)."""
    with _quiet():
        return _load_mesh(**kw)


def _load_mesh(*, path: Path | None = None, primitive: str | None = None, params=None,
               normals: str | None = None, translate=(0.0, 0.0, 0.0), scale=1.0, rotate=(0.0, 0.0, 0.0),
               vertex_colors: bool = True, scene_file: str = "<scene>", table: str = "[mesh]", texture=None) -> Mesh:
    """table: the scene file's table that names this mesh, as errors name it ([mesh], [objects][1]);
    texture: None the file's, False none, a Texture in place of the file's."""
    if path is not None:
        where = f"{scene_file}: {table}.path {path}"
        parts = _file_parts(path, where, scene_file, table, uvs=bool(texture))
        v, f, file_n, colors = _joined(parts)
        uvs, tex = joined_texture(parts, where)
    else:
        v, f, file_n = _primitive(primitive, params or {}, scene_file, table)
        v, f, colors = np.asarray(v, np.float64), np.asarray(f, np.int64), None
        uvs, tex = primitive_uvs(primitive, v, params or {}), None
        where = f"{scene_file}: {table}.primitive"
    uvs, tex = with_texture(uvs, tex, texture, scene_file, f"{table}.texture")
    positions, n, f, colors, uvs = _finish(v, f, file_n, normals=normals, translate=translate, scale=scale,
                                           rotate=rotate, where=where, scene_file=scene_file, merge=path is not None,
                                           name=path.name if path is not None else primitive,
                                           colors=colors if vertex_colors else None, table=table, uvs=uvs)
    return Mesh._of(positions, n, f, str(path or primitive), colors, uvs, tex)


def _file_parts(path: Path, where: str, scene_file: str, table: str, uvs: bool = False) -> list:
    """parts.read_parts of a mesh file, every failure one InputError naming the file and key
    (uvs: an image is given for it, so its texture coordinates are read)."""
    from .obj_reader import ObjError
    from .parts import FORMATS_EXTRA, BadFile, missing_module, read_parts
    from .safe_read import check_regular

    check_regular(path, f"{table}.path: mesh file", scene_file, MAX_MESH_FILE_BYTES)
    try:
        return read_parts(path, where, uvs)
    except InputError:
        raise
    except (ObjError, BadFile) as e:
        raise InputError(where, str(e)) from None
    except Exception as e:  # trimesh raises many kinds on corrupt files
        module = missing_module(e)
        if module is not None:
            raise InputError(where, f"reading this format needs the optional module {module}: "
                                    f"{FORMATS_EXTRA}") from None
        msg = str(e).splitlines()[0] if str(e) else type(e).__name__
        raise InputError(where, f"cannot read mesh ({msg[:120]})") from None


def file_objects(path: Path, *, normals: str | None = None, translate=(0.0, 0.0, 0.0), scale=1.0,
                 rotate=(0.0, 0.0, 0.0), vertex_colors: bool = True, scene_file: str = "<scene>",
                 table: str = "[mesh]", texture=None) -> list:
    """[(Mesh, base colour or None)]: a mesh file's parts, each placed by its node transform and
    then by the table's scale, rotate and translate, as load_mesh places the whole file; each
    with its own texture (texture: None the file's, False none, a Texture replacing every part's)."""
    where = f"{scene_file}: {table}.path {path}"
    with _quiet():
        parts = _file_parts(path, where, scene_file, table, uvs=bool(texture))
        out = []
        for p in parts:
            label = where if len(parts) == 1 else f"{where} (part {p.name})"
            uvs, tex = with_texture(p.uvs, p.texture, texture, scene_file, f"{table}.texture")
            positions, n, f, colors, uvs = _finish(
                p.vertices, p.faces, p.normals, normals=normals, translate=translate, scale=scale, rotate=rotate,
                where=label, scene_file=scene_file, merge=True, name=path.name if len(parts) == 1 else f"part {p.name}",
                colors=p.colors if vertex_colors else None, table=table, uvs=uvs)
            base = p.base_color if vertex_colors or not p.base_from_vertices else None   # colours off: all of them
            out.append((Mesh._of(positions, n, f, str(path) if len(parts) == 1 else f"{path}#{p.name}", colors,
                                 uvs, tex), base))
        return out


def _array(a, dtype, where: str, name: str) -> np.ndarray:
    """An (n, 3) array of `dtype` from what Mesh was given (indices must be integers)."""
    try:
        out = np.asarray(a)
    except (ValueError, TypeError):
        out = None
    if out is None or out.ndim != 2 or out.shape[1] != 3 or out.dtype.kind not in ("iu" if dtype is np.int64 else "iuf"):
        kind = "integers" if dtype is np.int64 else "numbers"
        raise InputError(where, f"{name}: expected an (n, 3) array of {kind}, got {show(a)}")
    if out.dtype.kind == "u" and out.size and out.max() > np.iinfo(np.int64).max:   # would wrap to < 0
        raise InputError(where, f"{name}: index {int(out.max())} is past any vertex (at most 2^63 - 1)")
    return out.astype(dtype)


def rotation(degrees) -> np.ndarray:
    """R = Rz Ry Rx of angles (rx, ry, rz) in degrees: about x first, then y, then z (right-handed).
    Multiples of 90 degrees are exact (cos 90 is 0, not 6e-17)."""
    def cos_sin(d):
        if d % 90 == 0:
            return ((1.0, 0.0), (0.0, 1.0), (-1.0, 0.0), (0.0, -1.0))[int(d // 90) % 4]
        return math.cos(math.radians(d)), math.sin(math.radians(d))

    (cx, sx), (cy, sy), (cz, sz) = (cos_sin(float(d)) for d in degrees)
    rx = np.array([[1, 0, 0], [0, cx, -sx], [0, sx, cx]], np.float64)
    ry = np.array([[cy, 0, sy], [0, 1, 0], [-sy, 0, cy]], np.float64)
    rz = np.array([[cz, -sz, 0], [sz, cz, 0], [0, 0, 1]], np.float64)
    return rz @ ry @ rx


def _finish(v, f, file_n, *, normals, translate, scale, rotate, where: str, scene_file: str, merge: bool,
            name: str = "the mesh", colors=None, table: str = "[mesh]", uvs=None):
    """Checked (positions, unit normals, faces, colours or None, uvs or None) of read arrays: the
    loader's and Mesh's one path. Vertices no face uses are dropped (one warning line counts them).

    normals: the mode ("file", "smooth", "flat"; None: "file" when there are normals);
    name: the mesh as an error names it (its file's name, the primitive).
    """
    if v.ndim != 2 or v.shape[1] != 3 or len(v) == 0 or f.ndim != 2 or f.shape[1] != 3 or len(f) == 0:
        raise InputError(where, "mesh has no triangles")
    if not np.all(np.isfinite(v)):
        bad = int(np.flatnonzero(~np.isfinite(v).all(axis=1))[0])
        raise InputError(where, f"vertex {bad} has a NaN or infinite coordinate")
    if f.min() < 0 or f.max() >= len(v):
        i = int(np.flatnonzero((f < 0).any(axis=1) | (f >= len(v)).any(axis=1))[0])
        bad = next(int(k) for k in f[i] if not 0 <= k < len(v))
        raise InputError(where, f"face {i} refers to vertex {bad}, but there are {len(v)} vertices "
                                f"(0 to {len(v) - 1})")
    check_triangles(len(f), where)
    used = np.zeros(len(v), bool)
    used[f.ravel()] = True
    if merge and not used.all():   # a file's stray points: no pixel, but they would move the framing and depth fit
        warn(where, f"{int((~used).sum())} vertices no face uses are dropped")
        new = np.cumsum(used) - 1
        v, f = v[used], new[f]
        file_n = None if file_n is None else file_n[used]
        colors = None if colors is None else colors[used]
        uvs = None if uvs is None else uvs[used]

    mode = normals or ("file" if file_n is not None else "smooth")
    if mode == "file":
        if file_n is None:
            raise InputError(scene_file, f'{table}.normals: "file", but {name} has no vertex normals '
                                         '(use "smooth" or "flat")')
        if not np.all(np.isfinite(file_n)):
            bad = int(np.flatnonzero(~np.isfinite(file_n).all(axis=1))[0])
            raise InputError(where, f"vertex normal {bad} is NaN or infinite")
        n, length = unit_rows(file_n)   # normalized on load (docs/scene-format.md), 1e-200 and 1e200 too
        zero = length == 0
        if np.any(zero):
            raise InputError(where, f"vertex normal {int(np.flatnonzero(zero)[0])} is zero")
    elif mode == "smooth":
        n = _smooth_normals(v, f, where, merge=merge)
    else:  # flat: one corner per face, each with the face's normal
        tri = v[f]
        fn = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
        length = np.linalg.norm(fn, axis=1)
        fn = np.where(length[:, None] > 0, fn / np.maximum(length, FLOAT64_TINY)[:, None], [0.0, 0.0, 1.0])
        v = tri.reshape(-1, 3)
        n = np.repeat(fn, 3, axis=0)
        colors = None if colors is None else colors[f.ravel()]
        uvs = None if uvs is None else uvs[f.ravel()]
        f = np.arange(len(v)).reshape(-1, 3)

    # scale, then rotate (a uniform scale keeps normals; a rotation turns them too), then translate
    v = v * float(scale)
    if any(rotate):
        r = rotation(rotate)
        v, n = v @ r.T, n @ r.T
    v = v + np.asarray(translate, np.float64)
    if not np.all(np.isfinite(v)):
        raise InputError(where, "vertices overflow after scale/translate")
    big = np.abs(v).max(axis=1) > MAX_COORD
    if np.any(big):
        i = int(np.flatnonzero(big)[0])
        raise InputError(scene_file, f"{table}: vertex {i} lies at {show(v[i].tolist())} after scale "
                                     f"and translate: coordinates must lie within [-{MAX_COORD:g}, {MAX_COORD:g}]")
    if not np.all(np.isfinite(n)):
        raise InputError(scene_file, f"{table}: vertex normals are not finite (a mesh too small to have directions?)")
    return v, np.ascontiguousarray(n), f, colors, uvs


def mesh_from_arrays(vertices, faces, normals=None) -> Mesh:
    """A Mesh of arrays taken as they are, normals only normalized (the hard-case catalogue's
    deliberately degenerate meshes; the public constructor is Mesh)."""
    v = np.asarray(vertices, np.float64)
    f = np.asarray(faces, np.int64)
    n = _smooth_normals(v, f, "<arrays>") if normals is None else np.asarray(normals, np.float64)
    n = unit_rows(n)[0]
    return Mesh._of(v, n, f, "<arrays>")


# --- textures (scene/texture.py; docs/scene-format.md: textures) ---------------------------

def texture_key(value, where: str, base: Path):
    """[mesh] texture / the texture= keyword: None (the file's), False (none), or the Texture of
    an image file (relative to base), an (H, W, 3|4) array or a Texture."""
    from .texture import Texture, read_texture, texture_of_image

    if value is None or value is False or isinstance(value, Texture):
        return value
    if isinstance(value, (str, Path)):
        return read_texture(base / value, where)
    if isinstance(value, np.ndarray):
        return texture_of_image(value, where)
    raise InputError(where, f"expected an image file's name, false or an image array, got {show(value)}")


def texture_argument(value, has_uvs: bool, where: str):
    """Mesh's texture= keyword: None or a Texture; it needs uvs."""
    tex = texture_key(value, f"{where}: texture", Path.cwd())
    if tex and not has_uvs:
        raise InputError(where, "texture: the mesh has no texture coordinates (give uvs=)")
    return tex or None


def with_texture(uvs, tex, key, where: str, name: str) -> tuple:
    """(uvs, texture) of a mesh after the texture key: False drops both, a Texture replaces the
    file's (the mesh must have uvs: else one line naming the key)."""
    if key is False:
        return None, None
    if key is None:
        return (uvs, tex) if tex is not None else (None, None)
    if uvs is None:
        raise InputError(where, f"{name}: the mesh has no texture coordinates (uv) to map the image with")
    return uvs, key


def joined_texture(parts, where: str) -> tuple:
    """(uvs, texture) of parts merged into one mesh: the texture where every part has the same
    one; else none (one warning: load_objects keeps each part's)."""
    textures = {id(p.texture): p.texture for p in parts if p.texture is not None}
    if not textures:   # uvs without an image: kept where every part has them (an image may be given)
        return (np.concatenate([p.uvs for p in parts]) if all(p.uvs is not None for p in parts) else None), None
    if len(textures) == 1 and all(p.texture is not None for p in parts):
        return np.concatenate([p.uvs for p in parts]), next(iter(textures.values()))
    warn(where, "its parts have different textures: a merged mesh takes none (load_objects, or the file as "
                "a scene, keeps each part's)")
    return None, None


def primitive_uvs(name: str, v: np.ndarray, params: dict):
    """A plane's texture coordinates: (0, 0) to (1, 1) over its size; other primitives have none."""
    if name != "plane":
        return None
    size = np.asarray(params.get("size", (2.0, 2.0)), np.float64)
    return v[:, :2] / size + 0.5


def _uv_array(uvs, count: int, where: str) -> np.ndarray:
    try:
        a = np.asarray(uvs)
    except (ValueError, TypeError):
        a = None
    if a is None or a.ndim != 2 or a.shape != (count, 2) or a.dtype.kind not in "iuf":
        raise InputError(where, f"uvs: expected a ({count}, 2) array, got {show(uvs)}")
    a = a.astype(np.float64)
    if not np.all(np.isfinite(a)) or np.abs(a).max(initial=0.0) > MAX_COORD:
        raise InputError(where, f"uvs: every coordinate must be finite, within [-{MAX_COORD:g}, {MAX_COORD:g}]")
    return a
