"""A catalogue of wrong inputs, each through the real CLI.

Every one must exit with status 2, print exactly one line on stderr that
names the file (or option) and the key or value and says what is wrong, print
no traceback, and leave outputs alone: a pre-existing output file stays byte
for byte, no output file or folder is created, and no temp file is left.

Most run in-process (pyrender_app.cli.main with capsys: the same code path
minus interpreter start-up); a handful run as real subprocesses to check the
installed entry point, `python -m pyrender_app`, and stderr as the shell sees it.
"""

from __future__ import annotations

import subprocess
from dataclasses import dataclass, field
from pathlib import Path

import pytest

from helpers import APP, PYTHON, run_env
from pyrender_app.cli import main

KEEP = b"\x89PNG existing output: must survive\n"

LIGHT = """
[[lights]]
type = "directional"
direction = [0.0, 0.0, -1.0]
"""
CAMERA = """
[camera]
width = 32
height = 24
"""
GOOD = '[mesh]\nprimitive = "icosphere"\nsubdivisions = 1\n' + LIGHT + CAMERA


def with_mesh(path: str, extra: str = "") -> str:
    return f'[mesh]\npath = "{path}"\n{extra}\n' + LIGHT + CAMERA


def replace(old: str, new: str, text: str = GOOD) -> str:
    assert old in text
    return text.replace(old, new)


TRI = "v 0 0 0\nv 1 0 0\nv 0 1 0\n"


@dataclass
class Bad:
    id: str
    scene: str | bytes | None            # scene.toml content (None: no scene file written)
    expect: tuple                        # substrings of the one stderr line: file/option, key/value, problem
    args: tuple = ("render", "{scene}", "--output", "{out}")
    files: dict = field(default_factory=dict)   # extra files beside the scene
    dirs: tuple = ()                             # extra folders beside the scene


CATALOGUE = [
    Bad("malformed_toml", "[mesh\nprimitive = 1\n", ("scene.toml", "malformed TOML", "line 1")),
    Bad("unknown_top_level_key", GOOD + "\ncolour = 1\n", ("scene.toml", "colour", "unknown key")),
    Bad("unknown_material_key", GOOD + "\n[material]\nshine = 3.0\n", ("scene.toml", "[material].shine", "unknown key")),
    Bad("wrong_type", replace("width = 32", 'width = "32"'), ("scene.toml", "[camera].width", "expected an integer")),
    Bad("missing_mesh_file", with_mesh("nope.obj"), ("scene.toml", "[mesh].path", "nope.obj", "not found")),
    Bad("empty_mesh_file", with_mesh("empty.obj"), ("empty.obj", "no triangles"), files={"empty.obj": b""}),
    Bad("corrupt_mesh_file", with_mesh("corrupt.ply"), ("corrupt.ply", "cannot read mesh"),
        files={"corrupt.ply": bytes(range(256)) * 3}),
    Bad("nan_vertex", with_mesh("nan.obj"), ("nan.obj", "vertex 0", "NaN"),
        files={"nan.obj": b"v nan 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"}),
    Bad("inf_vertex", with_mesh("inf.obj"), ("inf.obj", "vertex 1", "infinite"),
        files={"inf.obj": b"v 0 0 0\nv inf 0 0\nv 0 1 0\nf 1 2 3\n"}),
    Bad("zero_normal_in_file", with_mesh("zeron.obj"), ("zeron.obj", "vertex normal 1", "zero"),
        files={"zeron.obj": (TRI + "vn 0 0 1\nvn 0 0 0\nvn 0 0 1\nf 1//1 2//2 3//3\n").encode()}),
    # OBJ indices: each on the plain-triangle reader's path and, as a quad, on trimesh's
    Bad("face_index_out_of_range", with_mesh("badface.obj"),
        ("scene.toml", "[mesh].path", "badface.obj", "line 4", "face index 9 is past the end", "has 3 vertices"),
        files={"badface.obj": (TRI + "f 1 2 9\n").encode()}),
    Bad("quad_index_out_of_range", with_mesh("badquad.obj"),
        ("scene.toml", "[mesh].path", "badquad.obj", "line 5", "face index 8 is past the end", "has 4 vertices"),
        files={"badquad.obj": (TRI + "v 1 1 0\nf 1 2 8 3\n").encode()}),
    Bad("obj_index_zero", with_mesh("zero.obj"),
        ("scene.toml", "[mesh].path", "zero.obj", "line 4", "index 0: OBJ indices start at 1"),
        files={"zero.obj": (TRI + "f 0 1 2\n").encode()}),
    Bad("obj_quad_index_zero", with_mesh("zeroq.obj"),
        ("scene.toml", "[mesh].path", "zeroq.obj", "line 5", "index 0: OBJ indices start at 1"),
        files={"zeroq.obj": (TRI + "v 1 1 0\nf 1 2 4 0\n").encode()}),
    Bad("relative_index_before_the_first", with_mesh("back.obj"),
        ("back.obj", "line 4", "face index -4 counts back past the first", "3 vertices come before"),
        files={"back.obj": (TRI + "f -4 -2 -1\nv 5 5 5\n").encode()}),
    Bad("ply_without_x", with_mesh("nox.ply"), ("scene.toml", "[mesh].path", "nox.ply", "no 'x' property", "a, y, z"),
        files={"nox.ply": b"ply\nformat ascii 1.0\nelement vertex 3\nproperty float a\nproperty float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"}),
    Bad("ply_word_in_numbers", with_mesh("word.ply"), ("scene.toml", "word.ply", "PLY line 11", "'x' is not a number"),
        files={"word.ply": b"ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 x 0\n0 1 0\n3 0 1 2\n"}),
    Bad("ply_body_short", with_mesh("short.ply"), ("scene.toml", "short.ply", "PLY body ends after 2 lines",
                                                   "3 vertex, 1 face"),
        files={"short.ply": b"ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n"}),
    Bad("mesh_vertex_beyond_1e8", with_mesh("far.obj"), ("scene.toml", "[mesh]", "vertex 1", "1e+08"),
        files={"far.obj": b"v 0 0 0\nv 3e9 0 0\nv 0 1 0\nf 1 2 3\n"}),
    Bad("negative_shininess", GOOD + "\n[material]\nshininess = -1.0\n",
        ("scene.toml", "[material].shininess", "-1", "out of range")),
    Bad("nan_shininess", GOOD + "\n[material]\nshininess = nan\n", ("scene.toml", "[material].shininess", "finite")),
    Bad("fov_0", replace("width = 32", "fov_y = 0.0\nwidth = 32"), ("scene.toml", "[camera].fov_y", "out of range")),
    Bad("fov_180", replace("width = 32", "fov_y = 180\nwidth = 32"), ("scene.toml", "[camera].fov_y", "180")),
    Bad("width_0", replace("width = 32", "width = 0"), ("scene.toml", "[camera].width", "0", "out of range")),
    Bad("width_100000_option", GOOD, ("--width", "100000", "out of range"),
        args=("render", "{scene}", "--width", "100000", "--output", "{out}")),
    Bad("width_100000_scene", replace("width = 32", "width = 100000"), ("scene.toml", "[camera].width", "100000")),
    Bad("unknown_method", GOOD, ("--method", "blinnphong"),
        args=("render", "{scene}", "--method", "blinnphong", "--output", "{out}")),
    Bad("unknown_vectors", GOOD, ("--vectors", "sloppy"),
        args=("render", "{scene}", "--vectors", "sloppy", "--output", "{out}")),
    Bad("unknown_light_type", replace('type = "directional"', 'type = "area"'),
        ("scene.toml", "[lights][0].type", "area")),
    Bad("missing_lights", '[mesh]\nprimitive = "icosphere"\n' + CAMERA, ("scene.toml", "[[lights]]", "at least one")),
    Bad("zero_direction", replace("direction = [0.0, 0.0, -1.0]", "direction = [0.0, 0.0, 0.0]"),
        ("scene.toml", "[lights][0].direction", "zero vector")),
    Bad("far_not_beyond_near", replace("width = 32", "near = 5.0\nfar = 5.0\nwidth = 32"),
        ("scene.toml", "[camera].far", "greater than near")),
    Bad("target_is_position", replace("width = 32", "position = [1.0, 2.0, 3.0]\ntarget = [1.0, 2.0, 3.0]\nwidth = 32"),
        ("scene.toml", "[camera].target", "differ")),
    Bad("translate_1e30", replace("subdivisions = 1", "subdivisions = 1\ntranslate = [1e30, 0.0, 0.0]"),
        ("scene.toml", "[mesh].translate", "1e+30", "out of range")),
    Bad("light_position_1e30", GOOD + '\n[[lights]]\ntype = "point"\nposition = [0.0, -1e30, 0.0]\n',
        ("scene.toml", "[lights][1].position", "out of range")),
    Bad("attenuation_c0_zero", GOOD + '\n[[lights]]\ntype = "point"\nposition = [1.0, 1.0, 1.0]\n'
                                      'attenuation = [0.0, 1.0, 0.0]\n', ("scene.toml", "[lights][1].attenuation", "c0")),
    Bad("huge_integer", GOOD + "\n[material]\nka = 1" + "0" * 400 + "\n", ("scene.toml", "[material].ka", "out of range")),
    Bad("deeply_nested_toml", "x = " + "[" * 20000 + "]" * 20000 + "\n", ("scene.toml", "malformed TOML")),
    Bad("not_utf8", b"[mesh]\nprimitive = \"icosphere\xff\"\n", ("scene.toml", "UTF-8")),
    Bad("scene_file_missing", None, ("scene.toml", "not found")),
    Bad("output_not_png", GOOD, ("out.jpg", "--output", ".png"), args=("render", "{scene}", "--output", "{dir}/out.jpg")),
    Bad("output_folder_missing", GOOD, ("--output", "does not exist"),
        args=("render", "{scene}", "--output", "{dir}/no/such/folder/out.png")),
    Bad("output_parent_is_a_file", GOOD, ("--output", "does not exist"),
        args=("render", "{scene}", "--output", "{dir}/scene.toml/out.png")),
    Bad("output_is_a_folder", GOOD, ("pictures.png", "--output", "folder"),
        args=("render", "{scene}", "--output", "{dir}/pictures.png"), dirs=("pictures.png",)),
    Bad("key_with_line_break", GOOD + '\n[material]\n"a\\nb" = 1\n', ("scene.toml", "[material]", "unknown key")),
    Bad("compare_unknown_method", GOOD, ("--methods", "phong2"),
        args=("compare", "{scene}", "--methods", "phong,phong2", "--out", "{dir}/cmp")),
    Bad("compare_bad_scene", replace("width = 32", "width = -3"), ("scene.toml", "[camera].width"),
        args=("compare", "{scene}", "--out", "{dir}/cmp")),
    Bad("bench_missing_lights", '[mesh]\nprimitive = "icosphere"\n' + CAMERA, ("scene.toml", "[[lights]]"),
        args=("bench", "{scene}", "--out", "{dir}/cmp")),
    Bad("normals_file_without_normals", with_mesh("plain.obj", 'normals = "file"'),
        ("scene.toml", '[mesh].normals: "file", but plain.obj has', "no vertex normals"), files={"plain.obj": (TRI + "f 1 2 3\n").encode()}),
    Bad("normals_file_on_box", replace('primitive = "icosphere"', 'primitive = "box"\nnormals = "file"').replace(
        "subdivisions = 1\n", ""), ("scene.toml", '[mesh].normals: "file", but box has', "no vertex normals")),
    Bad("scanline_only_method_on_gl", GOOD, ("--method", "reflection-prev", "scanline"),
        args=("render", "{scene}", "--method", "reflection-prev", "--output", "{out}")),
    Bad("float64_on_gl", GOOD, ("--precision", "float64", "scanline"),
        args=("render", "{scene}", "--precision", "float64", "--output", "{out}")),
    Bad("compare_scanline_constant_l_method_on_a_point_light",
        GOOD + '\n[[lights]]\ntype = "point"\nposition = [1.0, 1.0, 2.0]\n', ("--methods", "taylor", "constant-L"),
        args=("compare", "{scene}", "--engine", "scanline", "--methods", "phong,taylor", "--out", "{dir}/cmp")),
    Bad("stress_out_is_a_file", None, ("out.png", "--out", "file"), args=("stress", "--out", "{out}")),
    Bad("stress_unknown_method", None, ("--methods", "nope"), args=("stress", "--out", "{dir}/cmp", "--methods", "nope")),
]


def prepare(tmp_path: Path, bad: Bad):
    """Scene, extra files and a pre-existing output; the folder listing to compare with afterwards."""
    scene = tmp_path / "scene.toml"
    if bad.scene is not None:
        scene.write_bytes(bad.scene if isinstance(bad.scene, bytes) else bad.scene.encode())
    for name in bad.dirs:
        (tmp_path / name).mkdir()
    for name, data in bad.files.items():
        (tmp_path / name).write_bytes(data)
    out = tmp_path / "out.png"
    out.write_bytes(KEEP)
    argv = [a.format(scene=scene, out=out, dir=tmp_path) for a in bad.args]
    return argv, out, sorted(p.relative_to(tmp_path) for p in tmp_path.rglob("*"))


def check(tmp_path, bad, out, before, status, stderr):
    assert status == 2, f"{bad.id}: exit status {status}; stderr: {stderr!r}"
    lines = stderr.splitlines()
    assert len(lines) == 1 and stderr.endswith("\n"), f"{bad.id}: {stderr!r}"
    line = lines[0]
    assert "Traceback" not in line and line.startswith("pyrender-app")
    for s in bad.expect:
        assert s in line, f"{bad.id}: {s!r} not in {line!r}"
    assert out.read_bytes() == KEEP                            # not truncated or replaced
    after = sorted(p.relative_to(tmp_path) for p in tmp_path.rglob("*"))
    assert after == before, f"{bad.id}: files created or removed: {set(after) ^ set(before)}"


def test_catalogue_is_large_and_its_names_unique():
    assert len(CATALOGUE) >= 15 and len({b.id for b in CATALOGUE}) == len(CATALOGUE)


@pytest.mark.parametrize("bad", CATALOGUE, ids=[b.id for b in CATALOGUE])
def test_bad_input_in_process(tmp_path, capsys, bad):
    argv, out, before = prepare(tmp_path, bad)
    status = main(argv)
    cap = capsys.readouterr()
    assert cap.out == ""
    check(tmp_path, bad, out, before, status, cap.err)


# The real entry points, in one subprocess each (~0.5-1 s apiece).
SUBPROCESS = ["malformed_toml", "nan_vertex", "translate_1e30", "unknown_method", "output_folder_missing",
              "compare_unknown_method", "bench_missing_lights", "stress_out_is_a_file", "obj_index_zero",
              "ply_without_x"]   # a bad vt/vn index drops the attribute: tests/test_mesh_files.py


@pytest.mark.parametrize("bad_id", SUBPROCESS)
def test_bad_input_through_a_real_process(tmp_path, bad_id):
    bad = next(b for b in CATALOGUE if b.id == bad_id)
    argv, out, before = prepare(tmp_path, bad)
    # alternate between the console script and `python -m pyrender_app`
    cmd = (APP if SUBPROCESS.index(bad_id) % 2 == 0 else [PYTHON, "-m", "pyrender_app"]) + argv
    p = subprocess.run(cmd, capture_output=True, text=True, env=run_env(), timeout=120, cwd=tmp_path)
    assert p.stdout == ""
    check(tmp_path, bad, out, before, p.returncode, p.stderr)
