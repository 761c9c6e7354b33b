"""A mesh file's parts: each geometry placed by its node transform, with its vertex colours and base colour.

trimesh reads every format (a plain OBJ goes through obj_reader first, at a
fraction of trimesh's memory); a file of several parts (glTF/GLB nodes, OBJ
objects with MTL materials, 3MF, DAE) comes back as a trimesh.Scene, whose
graph places each geometry. The base colour is glTF's baseColorFactor, an MTL
Kd, or what trimesh gives as the part's main colour (docs/scene-format.md:
files of several parts). Parts without triangles (point clouds, paths) are left
out; a file with none is refused in one line.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..constants import OBJ_CHUNK_BYTES, PLY_HEADER_BYTES, SINGULAR_SCALE
from ..errors import InputError, warn

# trimesh's optional loaders and the module each needs: the `formats` extra installs them
FORMATS_EXTRA = "pip install 'pyrender-app[formats]'"
_OPTIONAL_MODULES = ("networkx", "lxml", "collada", "pycollada", "shapely", "rtree", "xxhash", "scipy")
_PACKAGE = {"collada": "pycollada"}   # the pip name of a module, where they differ


@dataclass(frozen=True)
class Part:
    """One geometry of a file, in the file's units with its node transform applied."""
    vertices: np.ndarray             # (V, 3) float64
    faces: np.ndarray                # (F, 3) int64
    normals: "np.ndarray | None"     # (V, 3) the file's vertex normals, or None
    colors: "np.ndarray | None"      # (V, 3) vertex colours in [0, 1], or None
    base_color: "tuple | None"       # the part's main colour (linear RGB), or None
    name: str
    uvs: "np.ndarray | None" = None  # (V, 2) texture coordinates of its texture, or None
    texture: "object | None" = None  # its base-colour texture (scene/texture.py), or None
    base_from_vertices: bool = False  # base_color is the one colour of all its vertex colours


def missing_module(e: BaseException) -> "str | None":
    """The optional module a trimesh loader lacked, from its error (or None)."""
    name = getattr(e, "name", None)
    text = str(e)
    for module in _OPTIONAL_MODULES:
        if name == module or f"'{module}'" in text or f"install {module}" in text or f"No module named {module}" in text:
            return _PACKAGE.get(module, module)
    return None


def read_parts(path: Path, where: str, uvs: bool = False) -> list:
    """The file's parts (at least one, each with triangles); InputError names `where`. An OBJ
    whose material has a map_Kd, or whose vt are wanted (uvs: an image given for it), goes
    through trimesh (the plain reader keeps no vt, no MTL)."""
    ext = path.suffix.lower().lstrip(".")
    if ext == "obj":
        from .obj_reader import for_trimesh, read_plain_obj

        arrays = None if uvs or textured_obj(path) else read_plain_obj(path)   # None: trimesh reads it
        if arrays is not None:
            return [Part(*arrays, None, None, path.stem)]
        with for_trimesh(path, lambda message: warn(where, message)) as readable:
            return _parts(_trimesh_load(readable, path, where), where)
    if ext == "stl":
        check_binary_stl(path)
    if ext == "ply":
        check_ply(path)
    wraps = {}
    if ext in ("gltf", "glb"):
        from .texture import gltf_wraps
        wraps = gltf_wraps(path)
    return _parts(_trimesh_load(path, path, where), where, wraps)


_MTLLIB = re.compile(rb"^[ \t]*mtllib[ \t]+([^\r\n]+)", re.M)
_MAP_KD = re.compile(rb"^[ \t]*map_Kd[ \t]", re.M | re.I)


def textured_obj(path: Path) -> bool:
    """Whether an OBJ names a material library (beside it) with a map_Kd texture: scanned in
    chunks for its mtllib lines, as bytes (a line cut by a chunk's end is read whole next time)."""
    names, tail = [], b""
    with open(path, "rb") as f:
        while block := f.read(OBJ_CHUNK_BYTES):
            block = tail + block
            cut = block.rfind(b"\n") + 1
            names += _MTLLIB.findall(block[:cut])
            tail = block[cut:]
    names += _MTLLIB.findall(tail)
    for name in names:
        mtl = path.parent / name.strip().decode("utf-8", "replace")
        try:
            if mtl.is_file() and _MAP_KD.search(mtl.read_bytes()):
                return True
        except OSError:
            continue
    return False


def _trimesh_load(readable: Path, original: Path, where: str):
    """trimesh.load of the file, its companion files (glTF buffers, MTL, textures) read from
    beside the original; a missing optional loader names the extra that installs it."""
    from ..atomic import deferred_interrupts

    with deferred_interrupts():   # trimesh's optional imports swallow KeyboardInterrupt
        import trimesh
    from trimesh.resolvers import FilePathResolver

    try:
        return trimesh.load(str(readable), process=False, resolver=FilePathResolver(str(original)))
    except (ImportError, ModuleNotFoundError, ValueError) as e:
        module = missing_module(e)
        if module is None:
            raise
        raise InputError(where, f"reading a .{original.suffix.lower().lstrip('.')} file needs the optional "
                                f"module {module}: {FORMATS_EXTRA}") from None


def _parts(loaded, where: str, wraps: dict | None = None) -> list:
    import trimesh

    if isinstance(loaded, trimesh.Scene):
        placed = []
        for node in loaded.graph.nodes_geometry:
            matrix, name = loaded.graph[node]
            geometry = loaded.geometry.get(name)
            if isinstance(geometry, trimesh.Trimesh) and len(geometry.faces):
                placed.append((geometry, np.asarray(matrix, np.float64), str(node)))
    else:
        placed = [(loaded, np.eye(4), "mesh")] if isinstance(loaded, trimesh.Trimesh) and len(loaded.faces) else []
    if not placed:
        kind = type(loaded).__name__
        raise InputError(where, f"mesh has no triangles (trimesh read a {kind} with no faces: "
                                "points or lines only, or an empty file)")
    return [_part(g, m, name, where, wraps) for g, m, name in placed]


def _uvs(tm, where: str, wraps: dict | None = None) -> tuple:
    """(uvs (V, 2) float64 or None, its base-colour Texture or None) of a trimesh geometry."""
    from .texture import texture_of_visual

    visual = tm.visual
    uv = getattr(visual, "uv", None) if getattr(visual, "kind", None) == "texture" else None
    if uv is None or np.shape(uv) != (len(tm.vertices), 2):
        return None, None
    return np.asarray(uv, np.float64), texture_of_visual(visual, where, wraps)


def _part(tm, matrix: np.ndarray, name: str, where: str = "<mesh>", wraps: dict | None = None) -> Part:
    v = np.asarray(tm.vertices, np.float64)
    f = np.asarray(tm.faces, np.int64)
    cache = getattr(getattr(tm, "_cache", None), "cache", {})
    n = cache.get("vertex_normals")   # the file's own: trimesh keeps them in its cache until asked
    n = None if n is None or np.shape(n) != v.shape else np.asarray(n, np.float64)
    if not np.allclose(matrix, np.eye(4)):
        linear = matrix[:3, :3]
        v = v @ linear.T + matrix[:3, 3]
        if n is not None:
            n = _normals_turned(n, linear)
        if np.linalg.det(linear) < 0:
            f = f[:, ::-1]                   # a mirroring node keeps the front faces counter-clockwise
    colors, base = _colors(tm)
    uvs, tex = _uvs(tm, where, wraps)
    return Part(v, np.ascontiguousarray(f), n, colors, base, name, uvs, tex,
                base_from_vertices=colors is None and getattr(tm.visual, "kind", None) == "vertex")


def _normals_turned(n: np.ndarray, linear: np.ndarray) -> np.ndarray:
    """Normals turned by the inverse transpose of a node's linear part. A node that flattens its
    geometry (a scale of 0 on an axis) has no inverse: its normals take their limit as that scale
    goes to 0 (each zero singular value raised to SINGULAR_SCALE of the largest), so the flat
    side faces its way and the sides that lost their area keep a direction."""
    try:
        return n @ np.linalg.inv(linear)
    except np.linalg.LinAlgError:
        u, s, vt = np.linalg.svd(linear)
        if not s[0] > 0:
            return n                          # every vertex on one point: nothing to draw
        s = np.maximum(s, s[0] * SINGULAR_SCALE)
        return n @ (vt.T / s) @ u.T           # A^-1 = V S^-1 U^T


def _colors(tm) -> tuple:
    """(vertex colours (V, 3) in [0, 1] or None, base colour or None) of a trimesh geometry."""
    visual = tm.visual
    kind = getattr(visual, "kind", None)
    if kind == "vertex":
        c = np.asarray(visual.vertex_colors)[:, :3].astype(np.float64) / 255.0
        if len(np.unique(c, axis=0)) > 1:
            return c, None
        return None, tuple(float(x) for x in c[0])   # one colour everywhere: the base colour
    material = getattr(visual, "material", None)
    from .texture import made_up

    if material is not None and not made_up(material):
        factor = getattr(material, "baseColorFactor", None)   # glTF (trimesh's PBRMaterial)
        if factor is None:
            factor = getattr(material, "diffuse", None)       # MTL Kd (trimesh's SimpleMaterial)
        if factor is not None:
            factor = np.asarray(factor)
            rgb = factor[:3].astype(np.float64) / (255.0 if factor.dtype.kind in "iu" else 1.0)
            return None, tuple(float(x) for x in np.clip(rgb, 0.0, 1.0))
    if kind == "face":
        return None, tuple(float(x) / 255.0 for x in np.asarray(visual.main_color)[:3])
    return None, None


def check_binary_stl(path: Path) -> None:
    """A binary STL (80-byte header, uint32 count, 50 bytes a triangle) cut short says so;
    trimesh would fall back to reading it as ASCII and find nothing."""
    size = path.stat().st_size
    with open(path, "rb") as f:
        head = f.read(84)
    if len(head) < 84 or head[:5].lower() == b"solid" and size != 84 + 50 * int.from_bytes(head[80:84], "little"):
        return   # ASCII STL (or too short to be binary): trimesh reports its own errors
    count = int.from_bytes(head[80:84], "little")
    if size < 84 + 50 * count:
        raise InputError(str(path), f"truncated binary STL: its header says {count} triangles "
                                    f"({84 + 50 * count} bytes), the file has {size} bytes")


class BadFile(ValueError):
    """A mesh file that contradicts itself: the message says where (the caller names the file and key)."""


# the property types trimesh reads (trimesh.exchange.ply._dtypes)
_PLY_TYPES = {b"char", b"uchar", b"short", b"ushort", b"int", b"uint", b"float", b"double", b"int8", b"uint8",
              b"int16", b"uint16", b"int32", b"uint32", b"int64", b"uint64", b"float16", b"float32", b"float64"}
_PLY_NOT_NUMBER = re.compile(rb"[^-+.0-9eE \t\r\n]+")


def check_ply(path: Path) -> None:
    """The PLY header's own account of the file, checked before trimesh reads it (trimesh
    answers a missing `x` with KeyError('x') and a stray word with numpy's parse error)."""
    with open(path, "rb") as f:
        head = f.read(PLY_HEADER_BYTES)
        end = head.find(b"end_header")
        if not head.startswith(b"ply") or end < 0:
            return   # not a PLY header trimesh reads: its own error says so
        lines = head[:end].replace(b"\r", b"").split(b"\n")
        fmt, elements, current = None, [], None
        for number, line in enumerate(lines, 1):
            words = line.split()
            if words[:1] == [b"format"] and len(words) > 1:
                fmt = words[1]
            elif words[:1] == [b"element"]:
                if len(words) != 3 or not words[2].isdigit():
                    raise BadFile(f"PLY header line {number}: expected "
                                                f"'element <name> <count>', got {_text(line)!r}")
                current = (words[1], int(words[2]), [])
                elements.append(current)
            elif words[:1] == [b"property"] and current is not None:
                types = words[2:4] if words[1:2] == [b"list"] else words[1:2]
                bad = [t for t in types if t not in _PLY_TYPES]
                if bad or len(words) != (5 if words[1:2] == [b"list"] else 3):
                    raise BadFile(f"PLY header line {number}: "
                                                + (f"unknown property type {_text(bad[0])!r}" if bad
                                                   else f"malformed property line {_text(line)!r}"))
                current[2].append(words[-1])
        vertex = [e for e in elements if e[0] == b"vertex"]
        if not vertex:
            raise BadFile("PLY header declares no vertex element")
        missing = [a for a in (b"x", b"y", b"z") if a not in vertex[0][2]]
        if missing:
            raise BadFile(f"PLY vertex element has no {_text(missing[0])!r} property "
                                        f"(it has {', '.join(_text(p) for p in vertex[0][2]) or 'none'})")
        if fmt != b"ascii":
            return
        # the body: numbers only (len(lines) counts the end_header line: split leaves a last ""), at least as many lines as the header's elements
        f.seek(head.index(b"\n", end) + 1 if b"\n" in head[end:] else len(head))
        lines_read, want, last = 0, sum(e[1] for e in elements), b"\n"
        while block := f.read(OBJ_CHUNK_BYTES):
            word = _PLY_NOT_NUMBER.search(block)
            if word:
                line = len(lines) + lines_read + block.count(b"\n", 0, word.start()) + 1
                raise BadFile(f"PLY line {line}: {_text(word.group())[:40]!r} is not a number")
            lines_read += block.count(b"\n")
            last = block
        if lines_read + (not last.endswith(b"\n")) < want:
            counts = ", ".join(f"{e[1]} {_text(e[0])}" for e in elements)
            raise BadFile(f"PLY body ends after {lines_read} lines; its header declares "
                                        f"{want} ({counts})")


def _text(b: bytes) -> str:
    return b.decode("utf-8", errors="replace")


