"""The streaming plain-OBJ reader gives trimesh's own arrays, or steps aside for trimesh."""

from pathlib import Path

import numpy as np
import pytest

from pyrender_app import constants, obj_reader
from pyrender_app.obj_reader import read_plain_obj

SPOT = Path("/work/shared/meshes/spot.obj")


def trimesh_arrays(path):
    """What trimesh's OBJ loader gives, taken as mesh._raw_file_arrays takes it."""
    from trimesh.exchange.obj import load_obj

    from pyrender_app.mesh import _triangles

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
    "CR line ends": V.replace("\n", "\r\n") + "f 1 2 3\r\n",
    "tabs": V.replace("v 1 0 0", "v\t1 0 0") + "f 1 2 3\n",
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


@pytest.mark.skipif(not SPOT.exists(), reason="the shared spot.obj is not on this machine")
def test_spot_reads_as_trimesh_reads_it():
    """A real model: v/vt faces, a material library, UV seams unmerged."""
    mine = read_plain_obj(SPOT)
    assert mine is not None
    assert_same(mine, trimesh_arrays(SPOT))


def test_a_file_larger_than_a_chunk_is_read_across_chunk_edges(tmp_path, monkeypatch):
    """Pieces of 100 bytes: lines cut at every chunk edge, sections changing mid-chunk."""
    monkeypatch.setattr(obj_reader, "OBJ_CHUNK_BYTES", 100)
    rng = np.random.default_rng(3)
    v, n = rng.normal(size=(60, 3)), rng.normal(size=(40, 3))
    f = rng.integers(1, 41, size=(90, 3))
    text = "".join(f"v {a:.9g} {b:.9g} {c:.9g}\n" for a, b, c in v) + "# normals\n" \
        + "".join(f"vn {a:.6f} {b:.6f} {c:.6f}\n" for a, b, c in n) \
        + "".join(f"f {a}//{a} {b}//{c} {c}//{b}\n" for a, b, c in f)
    p = tmp_path / "m.obj"
    p.write_text(text)
    assert constants.OBJ_CHUNK_BYTES > 100
    assert_same(read_plain_obj(p), trimesh_arrays(p))
