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

from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from .errors import InputError

if TYPE_CHECKING:
    import os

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


def missing_module(e: BaseException) -> "str | None":
    """The optional module a trimesh loader lacked, from its error (or None)."""
    name = getattr(e, "name", None)
    text = str(e)
    for module in _OPTIONAL_MODULES:
        if name == module or f"'{module}'" in text or f"install {module}" in text or f"No module named {module}" in text:
            return _PACKAGE.get(module, module)
    return None


def read_parts(path: Path, where: str) -> list:
    """The file's parts (at least one, each with triangles); InputError names `where`."""
    from .mesh import _check_binary_stl, _check_ply, warn

    ext = path.suffix.lower().lstrip(".")
    if ext == "obj":
        from .obj_reader import for_trimesh, read_plain_obj

        arrays = read_plain_obj(path)   # None: not a plain OBJ, trimesh reads it
        if arrays is not None:
            return [Part(*arrays, None, None, path.stem)]
        with for_trimesh(path, lambda message: warn(where, message)) as readable:
            return _parts(_trimesh_load(readable, path, where), where)
    if ext == "stl":
        _check_binary_stl(path)
    if ext == "ply":
        _check_ply(path)
    return _parts(_trimesh_load(path, path, where), where)


def _trimesh_load(readable: Path, original: Path, where: str):
    """trimesh.load of the file, its companion files (glTF buffers, MTL, textures) read from
    beside the original; a missing optional loader names the extra that installs it."""
    from .atomic import deferred_interrupts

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


def _parts(loaded, where: str) -> list:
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
    return [_part(g, m, name) for g, m, name in placed]


def _part(tm, matrix: np.ndarray, name: str) -> Part:
    v = np.asarray(tm.vertices, np.float64)
    f = np.asarray(tm.faces, np.int64)
    cache = getattr(getattr(tm, "_cache", None), "cache", {})
    n = cache.get("vertex_normals")   # the file's own: trimesh keeps them in its cache until asked
    n = None if n is None or np.shape(n) != v.shape else np.asarray(n, np.float64)
    if not np.allclose(matrix, np.eye(4)):
        linear = matrix[:3, :3]
        v = v @ linear.T + matrix[:3, 3]
        if n is not None:
            n = n @ np.linalg.inv(linear)   # normals turn by the inverse transpose
        if np.linalg.det(linear) < 0:
            f = f[:, ::-1]                   # a mirroring node keeps the front faces counter-clockwise
    colors, base = _colors(tm)
    return Part(v, np.ascontiguousarray(f), n, colors, base, name)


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
    if material is not None:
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


def load_objects(path: "str | os.PathLike", *, vertex_colors: bool = True) -> list:
    """A mesh file's parts as pyrender_app.Object, each with its node transform applied and its
    base colour as its material's colour (the default material where the file gives none).
    A file of one part gives one object; pyrender_app.Mesh.load merges the parts instead."""
    from .scene import Material, Object
    from .mesh import file_objects

    return [Object(mesh, None if color is None else Material(color=color))
            for mesh, color in file_objects(Path(path), vertex_colors=vertex_colors, scene_file="load_objects")]
