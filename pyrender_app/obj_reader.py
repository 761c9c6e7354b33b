"""A streaming reader for plain Wavefront OBJ files: the same arrays as trimesh's, in a fraction of its memory.

trimesh reads an OBJ as one string and splits it into a Python string per
line (~630 bytes a triangle: 1.9 GB for 3M triangles). This reader goes
through the file OBJ_CHUNK_BYTES at a time, hands each chunk's v / vn / f
numbers to numpy's own parser (np.fromstring, as trimesh does, so every value
is the same double) and keeps only the arrays. It reads only what it can read
exactly as trimesh would: triangles in one corner format (`a`, `a/t`, `a//n`,
`a/t/n`), v / vn lines of three numbers, vt lines (counted by the faces only), comments,
`s`, `mtllib` and at most one `usemtl` before the first face. Anything else
(quads, groups, objects, several materials, line continuations, CR line ends,
tabs or leading spaces) returns None and trimesh reads the file. Split
indices are unmerged by trimesh's own unmerge_faces.
"""

from __future__ import annotations

import re

import numpy as np

from .constants import OBJ_CHUNK_BYTES

# a line the reader takes: the keyword, one space, the rest; or a comment, or an empty line
_KNOWN = re.compile(rb"^(?:(?:v|vn|vt|f|s|mtllib|usemtl) [^\n]*|#[^\n]*|)$", re.M)
_LINES = {k: re.compile(rb"^" + k + rb" ([^\n]*)$", re.M) for k in (b"v", b"vn", b"vt", b"f", b"usemtl")}
# a face line of each corner format, all three corners alike: every line is checked,
# as trimesh reads a file whose lines differ (quads, mixed formats) another way
_CORNERS = {"a": rb"-?\d+", "a/t": rb"-?\d+/-?\d+", "a//n": rb"-?\d+//-?\d+", "a/t/n": rb"-?\d+/-?\d+/-?\d+"}
_TRIANGLE = {k: re.compile(rb"^f +" + rb" +".join([c] * 3) + rb" *$", re.M) for k, c in _CORNERS.items()}


class _Plain(Exception):
    """The file is not plain: trimesh reads it."""


def read_plain_obj(path):
    """(vertices (V, 3) float64, faces (F, 3) int64, vertex normals (V, 3) float64 or None)
    as trimesh's OBJ loader gives them, or None where the file is not plain."""
    try:
        return _read(path)
    except _Plain:
        return None


def _floats(text: bytes, lines: int) -> np.ndarray:
    """(lines, 3) float64 of `lines` lines' numbers, joined by whitespace in `text`."""
    if not lines:
        return np.empty((0, 3))
    if b"+e" in text or b"-e" in text:
        raise _Plain   # trimesh rewrites these before parsing
    a = np.fromstring(text, sep=" ", dtype=np.float64)
    if a.size != 3 * lines:
        raise _Plain   # colours after v, a malformed number: trimesh's slow path
    return a.reshape(-1, 3)


def _kind(corner: bytes):
    """The corner format of a face's first corner, or None."""
    if b"//" in corner:
        return "a//n"
    return {0: "a", 1: "a/t", 2: "a/t/n"}.get(corner.count(b"/"))


def _faces(chunk: bytes, text: bytes, lines: int, state: dict) -> np.ndarray:
    """(lines, 3, per corner) int64 of the chunk's `lines` face lines, their corners
    in `text`; positive 1-based indices made 0-based as trimesh does."""
    first = _LINES[b"f"].search(chunk).group(1).split()
    kind = state.setdefault("kind", _kind(first[0]) if first else None)
    if kind is None or len(_TRIANGLE[kind].findall(chunk)) != lines:
        raise _Plain   # quads, pentagons, corners in another format, a malformed index
    per_corner = {"a": 1, "a/t": 2, "a//n": 2, "a/t/n": 3}[kind]
    a = np.fromstring(text.replace(b"/", b" "), sep=" ", dtype=np.int64)
    if a.size != 3 * per_corner * lines:
        raise _Plain
    a[a > 0] -= 1
    return a.reshape(-1, 3, per_corner)


def _section(chunk: bytes) -> tuple:
    """(key, line count) when every line of the chunk is `key ...` with the first
    line's key (the chunk lies inside one section of the file), else (None, 0)."""
    key = chunk[:chunk.find(b" ")]
    if key not in (b"v", b"vn", b"vt", b"f"):
        return None, 0
    lines = chunk.count(b"\n") + (not chunk.endswith(b"\n"))
    return (key, lines) if chunk.count(b"\n" + key + b" ") + 1 == lines else (None, 0)


def _pieces(chunk: bytes, parts: dict, state: dict) -> None:
    """Append the chunk's v, vn and face arrays to parts; a chunk inside one section
    of the file is parsed whole, a mixed one line type by line type."""
    key, lines = _section(chunk)
    if key is not None:
        if key != b"vt":   # vt values are not kept: only the faces' vt indices count
            # the keyword at each line start becomes a separator
            text = (b"\n" + chunk).replace(b"\n" + key + b" ", b" ")
            if key == b"f":
                _face_columns(_faces(chunk, text, lines, state), parts, state)
            else:
                parts[key].append(_floats(text, lines))
        return
    if len(_KNOWN.findall(chunk)) != chunk.count(b"\n") + 1:
        raise _Plain   # some line the reader does not take
    if chunk.startswith(b"usemtl ") or b"\nusemtl " in chunk:
        uses = len(_LINES[b"usemtl"].findall(chunk))
        face = _LINES[b"f"].search(chunk)
        first = _LINES[b"usemtl"].search(chunk).start()
        if state.get("materials", 0) + uses > 1 or parts["fv"] or face and face.start() < first:
            raise _Plain   # faces in two material groups
        state["materials"] = state.get("materials", 0) + uses
    for key in (b"v", b"vn", b"f"):
        found = _LINES[key].findall(chunk)
        if found:
            text = b" ".join(found)
            if key == b"f":
                _face_columns(_faces(chunk, text, len(found), state), parts, state)
            else:
                parts[key].append(_floats(text, len(found)))


def _face_columns(corners: np.ndarray, parts: dict, state: dict) -> None:
    """Keep a piece's v, vt and vn indices as (k, 3) arrays; vn indices equal to the v
    indices (the usual `a//a`) are kept once, as None, so 3M faces hold 72 MB, not 144."""
    kind = state["kind"]
    parts["fv"].append(np.ascontiguousarray(corners[:, :, 0]))
    if kind in ("a/t", "a/t/n"):
        parts["ft"].append(np.ascontiguousarray(corners[:, :, 1]))
    if kind in ("a//n", "a/t/n"):
        vn = corners[:, :, -1]
        parts["fn"].append(None if np.array_equal(vn, parts["fv"][-1]) else np.ascontiguousarray(vn))


def _read(path):
    parts = {b"v": [], b"vn": [], "fv": [], "ft": [], "fn": []}
    state, carry = {}, b""
    with open(path, "rb") as f:
        while True:
            block = f.read(OBJ_CHUNK_BYTES)
            chunk = carry + block
            if block:
                cut = chunk.rfind(b"\n") + 1
                chunk, carry = chunk[:cut], chunk[cut:]
            if b"\r" in chunk or b"\\" in chunk or b"\t" in chunk:
                raise _Plain
            if chunk:
                _pieces(chunk, parts, state)
            if not block:
                break
    if not parts["fv"] or not parts[b"v"]:
        raise _Plain       # trimesh says what is missing
    v = np.concatenate(parts.pop(b"v"))
    vn_pieces = parts.pop(b"vn")
    vn = np.concatenate(vn_pieces) if vn_pieces else None
    fn = parts.pop("fn")
    faces = np.concatenate(parts["fv"])
    if fn and all(n is None for n in fn):
        norm = faces   # every vn index is its v index
    else:
        norm = np.concatenate([f if n is None else n for f, n in zip(parts["fv"], fn)]) if fn else None
    del parts["fv"]
    tex = np.concatenate(parts.pop("ft")) if parts["ft"] else None
    return _assemble(v, vn, faces, tex, norm)


def _assemble(v, vn, faces, tex, norm):
    """trimesh's load_obj from here on, for one material group and no colours."""
    mask_vn = None
    if tex is not None:
        unmerge_faces = _unmerge_faces()
        if norm is not None:
            faces, mask_v, _, mask_vn = unmerge_faces(faces, tex, norm)
        else:
            faces, mask_v, _ = unmerge_faces(faces, tex)
    elif vn is not None and norm is not None:
        if norm is faces and faces.min() >= 0:
            # unmerge_faces of identical index pairs is the referenced vertices in order
            norm = None   # the old faces go as soon as they are renumbered
            mask_v = _referenced(faces, len(v))
            faces = _renumber(faces, mask_v, len(v))
            mask_vn = mask_v
        else:
            faces, mask_v, mask_vn = _unmerge_faces()(faces, norm)
    else:
        mask_v = _referenced(faces, len(v))
        faces = _renumber(faces, mask_v, len(v))
    vertices = v[mask_v]
    normals = None
    if mask_vn is not None and vn is not None:
        try:
            normals = vn[mask_vn]
        except IndexError:
            normals = None     # trimesh drops normals it cannot index
        if normals is not None and normals.shape != vertices.shape:
            normals = None
    return vertices, faces.astype(np.int64, copy=False), normals


def _unmerge_faces():
    from .atomic import deferred_interrupts

    with deferred_interrupts():   # trimesh's optional imports swallow KeyboardInterrupt
        from trimesh.visual.texture import unmerge_faces
    return unmerge_faces


def _referenced(faces: np.ndarray, count: int) -> np.ndarray:
    mask = np.zeros(count, dtype=bool)
    mask[faces] = True
    return np.flatnonzero(mask)


def _renumber(faces: np.ndarray, used: np.ndarray, count: int) -> np.ndarray:
    inverse = np.zeros(count, dtype=np.int64)
    inverse[used] = np.arange(len(used))
    return inverse[faces]
