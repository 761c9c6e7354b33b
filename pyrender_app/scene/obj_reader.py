"""A streaming reader for plain Wavefront OBJ files: the same arrays as trimesh's, in a fraction of its memory.

trimesh reads an OBJ as one string and splits it into a Python string per
line (~630 bytes a triangle: 1.9 GB for 3M triangles). This reader goes
through the file OBJ_CHUNK_BYTES at a time, hands each chunk's v / vn / f
numbers to numpy's own parser (np.fromstring, as trimesh does, so every value
is the same double) and keeps only the arrays. It reads only what it can read
exactly as trimesh would: triangles in one corner format (`a`, `a/t`, `a//n`,
`a/t/n`), v / vn lines of three numbers, vt lines (counted by the faces only), comments,
`s`, `mtllib` and at most one `usemtl` before the first face. Anything else
(quads, groups, objects, several materials, line continuations) returns None
and trimesh reads the file, through for_trimesh. Split indices are unmerged by
trimesh's own unmerge_faces.

Both paths read the text as clean_chunks gives it (a byte-order mark dropped,
CR and CR LF line ends made LF, tabs made spaces, leading spaces dropped) and
resolve a negative index against the v / vt / vn defined before its face line,
as the OBJ format says (trimesh counts back from the file's last vertex). A
vertex index 0, or one past the end, is an ObjError naming the line; a bad
texture or normal index drops that attribute for the whole file (as trimesh
does), told by one warning naming the first such line.
"""

from __future__ import annotations

import re
import tempfile
from contextlib import contextmanager
from pathlib import Path

import numpy as np

from ..constants import OBJ_CHUNK_BYTES
from .safe_read import BOM

# a line the reader takes: the keyword, one space, the rest; or a comment, or an empty line
_KNOWN = re.compile(rb"^(?:(?:v|vn|vt|f|s|mtllib|usemtl) [^\n]*|#[^\n]*|)$", re.M)
_LINES = {k: re.compile(rb"^" + k + rb" ([^\n]*)$", re.M) for k in (b"v", b"vn", b"vt", b"f", b"usemtl")}
# a face line of each corner format, all three corners alike: every line is checked,
# as trimesh reads a file whose lines differ (quads, mixed formats) another way
_CORNERS = {"a": rb"-?\d+", "a/t": rb"-?\d+/-?\d+", "a//n": rb"-?\d+//-?\d+", "a/t/n": rb"-?\d+/-?\d+/-?\d+"}
_TRIANGLE = {k: re.compile(rb"^f +" + rb" +".join([c] * 3) + rb" *$", re.M) for k, c in _CORNERS.items()}


# the start of each v / vt / vn / f line, in order: the counts a relative index counts back from
_KEYS = re.compile(rb"^(v|vt|vn|f) ", re.M)
_LEADING = re.compile(rb"^ +", re.M)
_FIRST_FACE = re.compile(rb"^f ", re.M)
_VERTEX_LINE = re.compile(rb"^v[tn]? ", re.M)
_COLUMN = {b"v": 0, b"vt": 1, b"vn": 2, b"f": 3}
_COLUMNS = {"a": (b"v",), "a/t": (b"v", b"vt"), "a//n": (b"v", b"vn"), "a/t/n": (b"v", b"vt", b"vn")}
# what an index of each column refers to, in an error: (the index, the things counted)
_NAMES = {b"v": ("face index", "vertices"), b"vt": ("texture index", "texture coordinates"),
          b"vn": ("normal index", "vertex normals")}


class _Plain(Exception):
    """The file is not plain: trimesh reads it."""


class _Bad(Exception):
    """An index 0 or past the end: the line-by-line check names it."""


class ObjError(ValueError):
    """A malformed OBJ: the message names the line (the caller names the file and key)."""


class _Drop(Exception):
    """A vt or vn index the file does not have: that attribute is dropped for the file."""

    def __init__(self, key: bytes, message: str):
        super().__init__(message)
        self.key = key


def read_plain_obj(path):
    """(vertices (V, 3) float64, faces (F, 3) int64, vertex normals (V, 3) float64 or None)
    as trimesh's OBJ loader gives them, or None where the file is not plain."""
    try:
        return _read(path)
    except _Plain:
        return None
    except _Bad:
        try:
            _scan(path, _survey(path)[0])   # raises ObjError naming the line
        except _Drop:
            return None   # a vt or vn index the file lacks: for_trimesh drops the attribute
        raise ObjError("a face refers to a v, vt or vn the file does not have") from None


def clean_chunks(path):
    """The file's text OBJ_CHUNK_BYTES at a time, each piece whole lines (the last may end
    without a line break), as (piece, changed): a UTF-8 byte-order mark dropped, CR LF and
    CR-only line ends made LF, tabs made spaces, leading spaces dropped."""
    carry, first = b"", True
    with open(path, "rb") as f:
        while True:
            block = f.read(OBJ_CHUNK_BYTES)
            chunk, carry = carry + block, b""
            changed = first and chunk.startswith(BOM)
            if changed:
                chunk = chunk[len(BOM):]
            first = False
            if block and chunk.endswith(b"\r"):
                chunk, carry = chunk[:-1], b"\r"   # a CR LF may straddle the edge
            if b"\r" in chunk:
                chunk, changed = chunk.replace(b"\r\n", b"\n").replace(b"\r", b"\n"), True
            if b"\t" in chunk:
                chunk, changed = chunk.replace(b"\t", b" "), True
            if chunk.startswith(b" ") or b"\n " in chunk:
                chunk, changed = _LEADING.sub(b"", chunk), True
            if block:
                cut = chunk.rfind(b"\n") + 1
                chunk, carry = chunk[:cut], chunk[cut:] + carry
            if chunk:
                yield chunk, changed
            if not block:
                return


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
    in `text`, as the file has them (1-based, or negative: counted back)."""
    first = _LINES[b"f"].search(chunk).group(1).split()
    kind = state.setdefault("kind", _kind(first[0]) if first else None)
    if kind is None or len(_TRIANGLE[kind].findall(chunk)) != lines:
        raise _Plain   # quads, pentagons, corners in another format, a malformed index
    per_corner = {"a": 1, "a/t": 2, "a//n": 2, "a/t/n": 3}[kind]
    a = np.fromstring(text.replace(b"/", b" "), sep=" ", dtype=np.int64)
    if a.size != 3 * per_corner * lines:
        raise _Plain
    return a.reshape(-1, 3, per_corner)


def _resolve(a: np.ndarray, state: dict, chunk: bytes | None) -> np.ndarray:
    """0-based indices, in place, of a (faces, 3, per corner) block: i > 0 is the file's i-th
    v (vt, vn), i < 0 counts back from those defined before the face's line; chunk: the
    lines of several kinds the block came from (None: face lines only)."""
    if a.min() > 0:   # the usual file: no relative index
        a -= 1
        return a
    if not a.all():
        raise _Bad   # index 0
    negative = a < 0
    np.subtract(a, 1, out=a, where=~negative)
    if negative.any():
        cols = _COLUMNS[state["kind"]]
        base = np.array([state["count"][c] for c in cols], dtype=np.int64)
        if chunk is not None:
            kinds = np.array([_COLUMN[k] for k in _KEYS.findall(chunk)], dtype=np.int8)
            before = np.cumsum(kinds[:, None] == np.array([_COLUMN[c] for c in cols]), axis=0)
            # the counts at each face line (a face line adds none)
            base = (base + before[kinds == _COLUMN[b"f"]])[:, None, :]
        np.add(a, np.broadcast_to(base, a.shape), out=a, where=negative)
        if (a < 0).any():
            raise _Bad   # counts back past the first
    return a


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
    count = state["count"]
    key, lines = _section(chunk)
    if key is not None:
        if key != b"vt":   # vt values are not kept: only the faces' vt indices count
            # the keyword at each line start becomes a separator
            text = (b"\n" + chunk).replace(b"\n" + key + b" ", b" ")
            if key == b"f":
                _face_columns(_resolve(_faces(chunk, text, lines, state), state, None), parts, state)
            else:
                parts[key].append(_floats(text, lines))
        if key != b"f":
            count[key] += lines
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
    found = {key: _LINES[key].findall(chunk) for key in (b"v", b"vt", b"vn", b"f")}
    for key in (b"v", b"vn"):
        if found[key]:
            parts[key].append(_floats(b" ".join(found[key]), len(found[key])))
    if found[b"f"]:
        faces = _faces(chunk, b" ".join(found[b"f"]), len(found[b"f"]), state)
        _face_columns(_resolve(faces, state, chunk), parts, state)
    for key in (b"v", b"vt", b"vn"):
        count[key] += len(found[key])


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
    state = {"count": {b"v": 0, b"vt": 0, b"vn": 0}}
    for chunk, _ in clean_chunks(path):
        if b"\\" in chunk:
            raise _Plain
        _pieces(chunk, parts, state)
    if not parts["fv"] or not parts[b"v"]:
        raise _Plain       # trimesh says what is missing
    count = state["count"]
    past = {b"v": count[b"v"], b"vt": count[b"vt"], b"vn": count[b"vn"]}
    for key, pieces in ((b"v", parts["fv"]), (b"vt", parts["ft"]), (b"vn", parts["fn"])):
        if any(p is not None and p.max() >= past[key] for p in pieces):
            raise _Bad     # an index past the end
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
    from ..atomic import deferred_interrupts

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



def _survey(path) -> tuple:
    """({v, vt, vn: count}, changed, relative indices before later v / vt / vn lines)."""
    totals = {b"v": 0, b"vt": 0, b"vn": 0}
    changed = negative = interleaved = faces_seen = False
    for chunk, c in clean_chunks(path):
        changed |= c
        text = b"\n" + chunk
        for key in totals:
            totals[key] += text.count(b"\n" + key + b" ")
        negative = negative or re.search(rb"^f [^\n]*-", chunk, re.M) is not None
        face = _FIRST_FACE.search(chunk)
        after = 0 if faces_seen else face.start() if face else len(chunk)
        interleaved = interleaved or _VERTEX_LINE.search(chunk, after) is not None
        faces_seen = faces_seen or face is not None
    return totals, changed, negative and interleaved


def _corner(token: bytes, seen: dict, totals: dict, line: int, drop=()) -> bytes:
    """A face corner `a`, `a/t`, `a//n` or `a/t/n` with every index absolute, each checked;
    the attributes in `drop` (b"vt", b"vn") left out."""
    fields = token.split(b"/")
    if len(fields) > 3 or not fields[0]:
        raise ObjError(f"line {line}: face corner {token.decode(errors='replace')!r} is not "
                       f"v, v/vt, v//vn or v/vt/vn")
    out = []
    for field, key in zip(fields, (b"v", b"vt", b"vn")):
        if key in drop:
            field = b""
        if field:
            try:
                i = int(field)
            except ValueError:
                raise ObjError(f"line {line}: face corner {token.decode(errors='replace')!r} "
                               f"is not made of indices") from None
            what, things = _NAMES[key]
            bad = ObjError if key == b"v" else lambda m: _Drop(key, f"{m}: the file's {things} are not used")
            if i == 0:
                raise bad(f"line {line}: {what} 0: OBJ indices start at 1")
            if i < 0:
                if -i > seen[key]:
                    raise bad(f"line {line}: {what} {i} counts back past the first: "
                              f"{seen[key]} {things} come before this line")
                i += seen[key] + 1
            if i > totals[key]:
                raise bad(f"line {line}: {what} {i} is past the end: the file has {totals[key]} {things}")
            field = b"%d" % i
        out.append(field)
    while len(out) > 1 and not out[-1]:
        out.pop()   # a/t/ or a// left by a dropped attribute: a/t or a
    return b"/".join(out)


# a corner's v, vt and vn index, where face text is digits, slashes and spaces only
_CORNER_INDEX = {b"v": re.compile(rb"(?:^| )(\d+)"), b"vt": re.compile(rb"(?:^| )\d+/(\d+)"),
                 b"vn": re.compile(rb"(?:^| )\d+/\d*/(\d+)")}
_NOT_PLAIN_CORNERS = re.compile(rb"[^\d/ ]|///|(?:^| )/")


def _indices_fit(chunk: bytes, totals: dict) -> bool:
    """Whether every face index of the chunk is positive and within the totals, told by
    numpy, not line by line (False also where the faces' text is not plain digits)."""
    text = b" ".join(_LINES[b"f"].findall(chunk))
    if not text:
        return True
    if _NOT_PLAIN_CORNERS.search(text):
        return False   # relative indices, comments, malformed corners: _scan judges
    for key, pattern in _CORNER_INDEX.items():
        found = pattern.findall(text)   # every corner starts with a digit: one v index each
        if found:
            a = np.fromstring(b" ".join(found), sep=" ", dtype=np.int64)
            if a.min() < 1 or a.max() > totals[key]:
                return False
    return True


def _scan(path, totals: dict, out=None, drop=()) -> None:
    """Check every face index line by line (ObjError names the first bad one; _Drop the first bad
    vt or vn index not in `drop`); with `out`, write the clean text there, every index made
    absolute, the attributes in `drop` left out."""
    seen = {b"v": 0, b"vt": 0, b"vn": 0}
    number, pending = 0, b""
    for chunk, _ in clean_chunks(path):
        lines = chunk.split(b"\n")
        if chunk.endswith(b"\n"):
            lines.pop()
        kept = []
        for line in lines:
            number += 1
            if line.endswith(b"\\"):   # continued on the next line
                pending += line[:-1] + b" "
                continue
            line, pending = pending + line, b""
            key = line[:line.find(b" ")] if b" " in line else line
            if key in seen:
                seen[key] += 1
            elif key == b"f":
                corners = line.split(b"#", 1)[0].split()[1:]   # a comment may end the line
                line = b"f " + b" ".join(_corner(t, seen, totals, number, drop) for t in corners)
            kept.append(line)
        if out is not None:
            out.write(b"\n".join(kept) + b"\n")


@contextmanager
def for_trimesh(path, warn=print):
    """The OBJ file as trimesh should read it, every index checked (ObjError names the line):
    the file itself, or a clean copy in a temporary folder where its text needed cleaning,
    relative indices come before later v / vt / vn lines, or a texture or normal index the
    file lacks drops that attribute (warn(message) names the line)."""
    totals, changed, relative = _survey(path)
    drop = set()
    if not (changed or relative) and all(_indices_fit(chunk, totals) for chunk, _ in clean_chunks(path)):
        yield Path(path)
        return
    while True:   # at most twice more: vt, then vn
        try:
            _scan(path, totals, None, drop)   # names the line of a bad vertex index
            break
        except _Drop as e:
            drop.add(e.key)
            warn(str(e))
    if not (changed or relative or drop):
        yield Path(path)
        return
    with tempfile.TemporaryDirectory(prefix="pyrender_obj_") as folder:
        copy = Path(folder) / Path(path).name
        with open(copy, "wb") as out:
            _scan(path, totals, out, drop)
        yield copy
