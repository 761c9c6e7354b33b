"""The streaming plain-OBJ reader gives trimesh's own arrays, or steps aside for trimesh."""

from pathlib import Path

import numpy as np
import pytest

from optional import shared_mesh

from pyrender_app import constants
from pyrender_app.scene import obj_reader
from pyrender_app.scene.mesh import _raw_file_arrays
from pyrender_app.scene.obj_reader import ObjError, read_plain_obj

SPOT = shared_mesh("spot.obj")


def trimesh_arrays(path):
    """What trimesh's OBJ loader gives, taken as mesh._raw_file_arrays takes it."""
    from trimesh.exchange.obj import load_obj

    from pyrender_app.scene.mesh import _triangles

    with open(path, "rb") as f:
        kw = load_obj(f)
    (g,) = kw["geometry"].values()
    vn = g.get("vertex_normals")
    return np.asarray(g["vertices"], np.float64), _triangles(g["faces"]), vn


def assert_same(mine, theirs):
    for a, b, what in zip(mine, theirs, ("vertices", "faces", "normals")):
        if b is None:
            assert a is None, what
        else:
            assert a is not None and a.dtype == b.dtype and np.array_equal(a, b), what


V = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0.5 0.5 1e-3\n"
VN = "vn 0 0 1\nvn 0 0.6 0.8\nvn 0.6 0 0.8\n"
PLAIN = {
    "plain": V + "f 1 2 3\nf 1 3 4\n",
    "same v/vn indices": V + VN + "vn 0 0 1\nvn 0 0 1\nf 1//1 2//2 3//3\nf 1//1 3//3 4//4\n",
    "split v/vn indices": V + VN + "f 1//1 2//2 3//3\nf 1//2 3//1 4//3\nf 5//1 1//3 2//2\n",
    "v/vt and v/vt/vn": V + "vt 0 0\nvt 1 0\nvt 1 1\n" + VN + "f 1/1/1 2/2/2 3/3/3\nf 1/2/1 3/3/2 4/1/3\n",
    "negative indices": V + "f -5 -4 -3\nf 1 -3 -2\n",
    "comments, blank lines, odd spaces": "# a comment\n\n" + V.replace("v 1 0 0", "v  1   0 0  ")
    + "# more\ns off\nf 1 2 3   \n\nf 1  3 4\n",
    "unreferenced vertex": V + "f 1 2 3\n",
    "no final newline": V + "f 1 2 3\nf 1 3 4",
    "one material": "mtllib none.mtl\n" + V + "usemtl red\nf 1 2 3\nf 1 3 4\n",
}
NOT_PLAIN = {
    "quads": V + "f 1 2 3 4\n",
    "mixed triangles and quads": V + "f 1 2 3\nf 1 2 3 4\n",
    "two materials": V + "usemtl a\nf 1 2 3\nusemtl b\nf 1 3 4\n",
    "groups": V + "g top\nf 1 2 3\n",
    "vertex colours": "v 0 0 0 1 0 0\nv 1 0 0 1 0 0\nv 0 1 0 1 0 0\nf 1 2 3\n",
    "line continuation": V + "f 1 2 \\\n3\n",
    "mixed corner formats": V + VN + "f 1//1 2//2 3//3\nf 1 3 4\n",
    # totals that look like triangles: slashes and numbers add up, lines do not
    "a 2-gon and a quad": V + "vt 0 0\nvt 1 0\nf 1/1 2/2\nf 1/1 2/2 3/1 4/2\n",
    "a/t/n after a": V + "vt 0 0\n" + VN + "f 1 2 3\nf 1/1/1 2/1/2 3/1/3\n",
}


@pytest.mark.parametrize("name", list(PLAIN))
def test_plain_files_read_as_trimesh_reads_them(tmp_path, name):
    p = tmp_path / "m.obj"
    p.write_text(PLAIN[name])
    mine = read_plain_obj(p)
    assert mine is not None, "the reader stepped aside"
    assert_same(mine, trimesh_arrays(p))


@pytest.mark.parametrize("name", list(NOT_PLAIN))
def test_other_files_are_left_to_trimesh(tmp_path, name):
    p = tmp_path / "m.obj"
    p.write_text(NOT_PLAIN[name])
    assert read_plain_obj(p) is None


@pytest.mark.usefixtures("shared_spot")
def test_spot_reads_as_trimesh_reads_it():
    """A real model: v/vt faces, a material library, UV seams unmerged."""
    mine = read_plain_obj(SPOT)
    assert mine is not None
    assert_same(mine, trimesh_arrays(SPOT))


@pytest.mark.parametrize("line_end", ["\n", "\r\n", "\r"])
def test_a_file_larger_than_a_chunk_is_read_across_chunk_edges(tmp_path, monkeypatch, line_end):
    """Pieces of 100 bytes: lines cut at every chunk edge (a CR LF split between two),
    sections changing mid-chunk; expected: trimesh's arrays of the LF twin."""
    monkeypatch.setattr(obj_reader, "OBJ_CHUNK_BYTES", 100)
    rng = np.random.default_rng(3)
    v, n = rng.normal(size=(60, 3)), rng.normal(size=(40, 3))
    f = rng.integers(1, 41, size=(90, 3))
    text = "".join(f"v {a:.9g} {b:.9g} {c:.9g}\n" for a, b, c in v) + "# normals\n" \
        + "".join(f"vn {a:.6f} {b:.6f} {c:.6f}\n" for a, b, c in n) \
        + "".join(f"f {a}//{a} {b}//{c} {c}//{b}\n" for a, b, c in f)
    p, twin = tmp_path / "m.obj", tmp_path / "lf.obj"
    p.write_bytes(text.replace("\n", line_end).encode())
    twin.write_text(text)
    assert constants.OBJ_CHUNK_BYTES > 100
    assert_same(read_plain_obj(p), trimesh_arrays(twin))



# The same text spelled as odd exporters write it. Expected: trimesh's arrays of the plain
# twin (LF, one space, no byte-order mark), on both paths: triangles (the reader) and a quad (trimesh).
SPELLINGS = {
    "tab after the keyword": lambda t: t.replace("v ", "v\t").replace("f ", "f\t"),
    "byte-order mark": lambda t: "\ufeff" + t,
    "CR-only line ends": lambda t: t.replace("\n", "\r"),
    "CR LF line ends": lambda t: t.replace("\n", "\r\n"),
    "leading spaces and tabs": lambda t: t.replace("\nv", "\n \t v").replace("\nf", "\n\tf"),
}
TWINS = {"triangles": PLAIN["split v/vn indices"], "a quad": V + VN + "f 1//1 2//2 3//3 4//1\nf 5//2 1//3 2//1\n"}


@pytest.mark.parametrize("twin", list(TWINS))
@pytest.mark.parametrize("spelling", list(SPELLINGS))
def test_odd_spellings_read_as_their_plain_twin(tmp_path, spelling, twin):
    plain, odd = tmp_path / "plain.obj", tmp_path / "odd.obj"
    plain.write_text(TWINS[twin])
    odd.write_bytes(SPELLINGS[spelling](TWINS[twin]).encode())
    expected = _raw_file_arrays(plain)
    assert expected[2] is not None and len(expected[1]) == 3
    assert_same(_raw_file_arrays(odd), expected)
    assert (read_plain_obj(odd) is None) == (twin == "a quad")   # each path was the one taken


def relative_blocks(rng, blocks: int, corner: str, sides: int) -> tuple:
    """An OBJ whose v / vt / vn and face lines alternate, every face counting back from the
    lines before it, its twin with the same indices written absolute, and each face's corner positions."""
    rel, absolute, corners = [], [], []
    for b in range(blocks):
        pos = np.array([[float(f"{x:.9g}") for x in row] for row in rng.normal(size=(sides, 3))])
        block = "".join(f"v {x:.9g} {y:.9g} {z:.9g}\n" for x, y, z in pos) \
            + "".join(f"vt {u:.6f} {w:.6f}\n" for u, w in rng.random((sides, 2))) \
            + "".join(f"vn {x:.6f} {y:.6f} {z:.6f}\n" for x, y, z in rng.normal(size=(sides, 3)))
        order = rng.permutation(sides)
        back = [k - sides for k in order]                 # -sides .. -1
        ahead = [b * sides + k + 1 for k in order]        # the same lines, 1-based
        rel.append(block + "f " + " ".join(corner.format(i=i) for i in back) + "\n")
        absolute.append(block + "f " + " ".join(corner.format(i=i) for i in ahead) + "\n")
        corners.append(pos[order])
    return "".join(rel), "".join(absolute), corners


@pytest.mark.parametrize("chunk", [constants.OBJ_CHUNK_BYTES, 150])
@pytest.mark.parametrize("sides", [3, 4])
@pytest.mark.parametrize("corner", ["{i}", "{i}/{i}", "{i}//{i}", "{i}/{i}/{i}"])
def test_relative_indices_count_back_from_the_lines_before_them(tmp_path, monkeypatch, chunk, sides, corner):
    """`v v v f -3 -2 -1` twice is two faces on six vertices (trimesh counts back from the
    file's end: both on the last three); 150-byte chunks mix line kinds in one piece."""
    monkeypatch.setattr(obj_reader, "OBJ_CHUNK_BYTES", chunk)
    rel, absolute, corners = relative_blocks(np.random.default_rng(sides), 12, corner, sides)
    (tmp_path / "rel.obj").write_text(rel)
    (tmp_path / "abs.obj").write_text(absolute)
    assert (read_plain_obj(tmp_path / "rel.obj") is None) == (sides == 4)   # quads: trimesh's path
    v, f, n, _ = _raw_file_arrays(tmp_path / "rel.obj")
    assert_same((v, f, n), _raw_file_arrays(tmp_path / "abs.obj")[:3])
    # a quad splits as trimesh splits it, (0, 1, 2) and (2, 3, 0): every first half, then every second
    halves = [[0, 1, 2]] if sides == 3 else [[0, 1, 2], [2, 3, 0]]
    fans = [c[h] for h in halves for c in corners]
    assert len(f) == len(fans)
    np.testing.assert_array_equal(v[f], np.array(fans))   # parsed from the same decimal text: exact


BAD_INDICES = {
    "index 0": (V + "f 0 1 2\n", "line 6: face index 0: OBJ indices start at 1"),
    "vertex past the end": (V + "f 1 2 6\n", "line 6: face index 6 is past the end: the file has 5 vertices"),
    "counting back past the first": ("v 0 0 0\nv 1 0 0\nf -3 -2 -1\nv 0 1 0\n",
                                     "line 3: face index -3 counts back past the first: 2 vertices"),
}


# a texture or normal index the file lacks drops that attribute, as trimesh does, with a warning
DROPPED = {
    "normal past the end": (V + VN + "f 1//1 2//4 3//3\n",
                            "line 9: normal index 4 is past the end: the file has 3 vertex normals"),
    "normals never given": (V + "f 1//1 2//1 3//1\n", "line 6: normal index 1 is past the end: the file has 0"),
    "texture past the end": (V + "vt 0 0\nf 1/1 2/2 3/1\n", "line 7: texture index 2 is past the end"),
}


def _as_quad(text: str, sides: int) -> str:
    if sides == 4:   # a quad: trimesh's path; its fourth corner is a good one
        head, face = text.rsplit("f ", 1)
        text = head + "f " + face.split()[0] + " " + face.strip().split(maxsplit=1)[1] + " " + face.split()[0] + "\n"
    return text


@pytest.mark.parametrize("sides", [3, 4])
@pytest.mark.parametrize("name", list(BAD_INDICES))
def test_a_bad_index_names_its_line_on_both_paths(tmp_path, name, sides):
    text, message = BAD_INDICES[name]
    p = tmp_path / "m.obj"
    p.write_text(_as_quad(text, sides))
    with pytest.raises(ObjError) as e:
        _raw_file_arrays(p)
    assert message in str(e.value)


@pytest.mark.parametrize("sides", [3, 4])
@pytest.mark.parametrize("name", list(DROPPED))
def test_a_bad_attribute_index_drops_it_with_a_warning_naming_the_line(tmp_path, capfd, name, sides):
    text, message = DROPPED[name]
    p = tmp_path / "m.obj"
    p.write_text(_as_quad(text, sides))
    v, f, n, _ = _raw_file_arrays(p, "m.obj")
    assert n is None and len(f) == sides - 2                  # normals dropped, the faces kept
    err = capfd.readouterr().err.splitlines()
    assert len(err) == 1 and err[0].startswith("m.obj: warning: ") and message in err[0], err
