"""Hostile inputs and OS faults: one line on stderr, exit 2 (or 128 + signal), nothing half-written.

Each case that could blow up runs in a subprocess under a memory limit
(RLIMIT_AS) and a timeout, so a regression fails the test instead of taking
the machine to the out-of-memory killer; full disks are RLIMIT_FSIZE (a write
past it fails with EFBIG, as one past a full disk fails with ENOSPC).
"""

from __future__ import annotations

import os
import resource
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from helpers import APP, PYTHON, REPO, run_env
from test_viewer_window import display  # noqa: F401  (the Xvfb fixture)

LIGHT = '[[lights]]\ntype = "directional"\ndirection = [0.0, 0.0, -1.0]\n'
CAMERA = "[camera]\nwidth = 32\nheight = 24\n"
GOOD = '[mesh]\nprimitive = "icosphere"\nsubdivisions = 1\n' + LIGHT + CAMERA
GIB = 1 << 30


def _limits(mem: int | None, fsize: int | None):
    def apply():
        if mem is not None:
            resource.setrlimit(resource.RLIMIT_AS, (mem, mem))
        if fsize is not None:
            resource.setrlimit(resource.RLIMIT_FSIZE, (fsize, fsize))
    return apply


def run(args, cwd, *, mem=3 * GIB, fsize=None, timeout=60, stdout=subprocess.PIPE, script=None, env=None, **kw):
    """The CLI (or a python script calling it) as a subprocess under limits."""
    cmd = [PYTHON, "-c", script, *args] if script else [*APP, *args]
    return subprocess.run(cmd, cwd=cwd, env=run_env(**(env or {})), stdout=stdout, stderr=subprocess.PIPE, text=True,
                          timeout=timeout, preexec_fn=_limits(mem, fsize), **kw)


def one_line_error(p, *words):
    """Exit 2, exactly one line on stderr, no traceback, naming each of `words`."""
    lines = p.stderr.strip().splitlines()
    assert p.returncode == 2, p.stderr
    assert len(lines) == 1, p.stderr
    assert "Traceback" not in p.stderr
    for w in words:
        assert w in lines[0], lines[0]
    return lines[0]


def listing(folder: Path) -> dict:
    return {str(p.relative_to(folder)): p.read_bytes() for p in sorted(folder.rglob("*")) if p.is_file()}


def write(folder: Path, name: str, text: str) -> Path:
    p = folder / name
    p.write_text(text)
    return p


# --- 1, 2, 16: the scene file ------------------------------------------------

def test_dotted_key_of_30000_parts_is_refused_before_tomllib(tmp_path):
    write(tmp_path, "s.toml", "[material]\nq." + "a." * 30000 + "a = 1\n" + LIGHT)
    t0 = time.perf_counter()
    p = run(["render", "s.toml", "--output", "o.png"], tmp_path, mem=1 * GIB, timeout=30)
    one_line_error(p, "s.toml", "dotted key", "16 parts")
    assert time.perf_counter() - t0 < 10   # interpreter start-up included; tomllib took minutes


@pytest.mark.parametrize("kind", ["dev_zero", "fifo", "100MB"])
def test_scene_path_that_is_a_device_fifo_or_huge_file(tmp_path, kind):
    if kind == "dev_zero":
        scene, words = "/dev/zero", ("character device",)
    elif kind == "fifo":
        scene, words = str(tmp_path / "pipe.toml"), ("FIFO",)
        os.mkfifo(scene)
    else:
        scene, words = str(tmp_path / "big.toml"), ("over the limit", str(1 << 20))
        with open(scene, "wb") as f:
            f.truncate(100 << 20)   # sparse: costs no disk
    p = run(["render", scene, "--output", "o.png"], tmp_path, mem=1 * GIB, timeout=30)
    one_line_error(p, scene, *words)
    assert not (tmp_path / "o.png").exists()


@pytest.mark.parametrize("kind", ["folder", "fifo", "oversized"])
@pytest.mark.parametrize("what, where", [("scene file", None), ("[mesh].path: mesh file", "s.toml")])
def test_stat_check_and_bounded_read_refuse_with_one_message(tmp_path, kind, what, where):
    """The mesh path (check_regular, os.stat) and the scene path (read_bounded, os.fstat of an
    open file) share one check of kind and size: the same file gives the same line."""
    from pyrender_app.errors import InputError
    from pyrender_app.scene.safe_read import check_regular, read_bounded

    path, limit = tmp_path / "x", 64
    if kind == "folder":
        path.mkdir()
        words = "is a folder, not a regular file"
    elif kind == "fifo":
        os.mkfifo(path)
        words = "is a FIFO (named pipe), not a regular file"
    else:
        path.write_bytes(b"#" * (limit + 1))
        words = f"is {limit + 1} bytes, over the limit of {limit}"
    messages = []
    for check in (lambda: check_regular(path, what, where, limit), lambda: read_bounded(path, what, limit, where)):
        with pytest.raises(InputError) as e:
            check()
        messages.append(str(e.value))
    subject = what if where is None else f"{what} {path}"
    assert messages[0] == messages[1] == f"{where or path}: {subject} {words}"


def test_scene_with_a_utf8_bom_renders(tmp_path):
    (tmp_path / "s.toml").write_bytes(b"\xef\xbb\xbf" + GOOD.encode())
    p = run(["render", "s.toml", "--output", "o.png"], tmp_path)
    assert p.returncode == 0, p.stderr
    assert (tmp_path / "o.png").stat().st_size > 0


def test_a_1mib_scene_of_ordinary_keys_parses_fast():
    """The shape check is linear: a file at the size cap of many short dotted keys."""
    from pyrender_app.scene.safe_read import check_toml_shape

    text = "".join(f"a{i}.b.c = {i}\n" for i in range(70000))[: 1 << 20]
    t0 = time.perf_counter()
    check_toml_shape(text, "s.toml")
    assert time.perf_counter() - t0 < 2.0


# --- 3, 4: budgets -----------------------------------------------------------

@pytest.mark.parametrize("prim,key", [("plane", "count"), ("uv_sphere", "count"),
                                      ("torus", "major_sections/minor_sections")])
def test_huge_primitives_are_refused_before_allocating(tmp_path, prim, key):
    extra = "count = [4096, 4096]" if prim != "torus" else "major_sections = 4096\nminor_sections = 4096"
    write(tmp_path, "s.toml", f'[mesh]\nprimitive = "{prim}"\n{extra}\n' + LIGHT + CAMERA)
    p = run(["render", "s.toml", "--output", "o.png"], tmp_path, mem=1 * GIB, timeout=30)
    one_line_error(p, "s.toml", f"[mesh].{key}", "budget of 5000000")


def test_triangle_count_matches_what_the_primitives_build():
    from pyrender_app.scene import primitives as prim

    assert len(prim.plane((2, 2), (7, 5))[1]) == prim.triangle_count("plane", {"count": (7, 5)})[0]
    assert len(prim.uv_sphere(1.0, (9, 13))[1]) == prim.triangle_count("uv_sphere", {"count": (9, 13)})[0]
    assert len(prim.torus(1, .2, 7, 5)[1]) == prim.triangle_count("torus", {"major_sections": 7,
                                                                            "minor_sections": 5})[0]
    assert len(prim.cylinder(sections=9)[1]) == prim.triangle_count("cylinder", {"sections": 9})[0]


@pytest.mark.parametrize("args", [["compare", "s.toml", "--out", "cmp", "--width", "8192", "--height", "8192"],
                                  ["render", "s.toml", "--output", "o.png", "--width", "16384",
                                   "--height", "16384"]])
def test_frames_past_the_memory_budget_are_refused(tmp_path, args):
    write(tmp_path, "s.toml", GOOD)
    p = run(args, tmp_path, mem=2 * GIB, timeout=60)
    one_line_error(p, "--width/--height", "budget of 4 GiB")
    assert not (tmp_path / "o.png").exists()
    assert not any((tmp_path / "cmp").glob("*")) if (tmp_path / "cmp").exists() else True


# --- 5: OS faults ------------------------------------------------------------

FULL_DISK = [
    (["render", "s.toml", "--raw", "out/o.npy", "--width", "1920", "--height", "1080"], "out/o.npy"),
    (["compare", "s.toml", "--out", "out", "--methods", "phong,duff"], "out"),
    (["bench", "s.toml", "--out", "out", "--methods", "phong", "--repeats", "1", "--frames", "1",
      "--no-specialization", "--layers", "1"], "out"),
]


@pytest.mark.parametrize("args,path", FULL_DISK, ids=["render-raw", "compare", "bench"])
def test_full_disk_is_one_line_and_leaves_nothing(tmp_path, args, path):
    write(tmp_path, "s.toml", GOOD.replace("width = 32\nheight = 24", "width = 64\nheight = 48"))
    (tmp_path / "out").mkdir()
    (tmp_path / "out" / "keep.txt").write_text("the user's file\n")
    before = listing(tmp_path)
    p = run(args, tmp_path, fsize=4096, timeout=120)
    line = one_line_error(p, path, "File too large")
    assert "Traceback" not in line
    assert listing(tmp_path) == before   # nothing new, nothing half-written, no staging folder
    assert sorted(os.listdir(tmp_path)) == sorted(["s.toml", "out"])


def test_view_screenshot_on_a_full_disk(display, tmp_path):
    write(tmp_path, "s.toml", GOOD)
    p = run(["view", "s.toml", "--frames", "2", "--screenshot", "shot.png", "--width", "256", "--height", "256"],
            tmp_path, fsize=4096,
            env={"DISPLAY": display}, mem=None)
    one_line_error(p, "shot.png", "File too large")
    assert os.listdir(tmp_path) == ["s.toml"]


def test_stress_full_disk_leaves_no_pictures(tmp_path):
    """40 kB a file: the hard cases' scratch meshes (26 kB) and the pictures fit,
    stress.json (~60 kB) does not; the pictures already written must not stay."""
    (tmp_path / "scratch").mkdir()
    p = run(["stress", "--out", "st", "--methods", "phong"], tmp_path, fsize=40_000, timeout=180,
            env={"TMPDIR": str(tmp_path / "scratch")})
    one_line_error(p, "st/stress.json", "File too large")
    assert list((tmp_path / "st").iterdir()) == []
    assert list((tmp_path / "scratch").iterdir()) == []
    assert sorted(os.listdir(tmp_path)) == ["scratch", "st"]


def test_name_too_long_and_proc_are_one_line(tmp_path):
    write(tmp_path, "s.toml", GOOD)
    long = "a" * 300 + ".png"
    one_line_error(run(["render", "s.toml", "--output", long], tmp_path), long[:40], "too long")
    line = one_line_error(run(["render", "s.toml", "--output", "/proc/x.png"], tmp_path), "/proc/x.png")
    assert os.listdir(tmp_path) == ["s.toml"]
    assert "error" in line


def test_folder_the_user_cannot_enter(tmp_path):
    """Root enters every folder, so EACCES is what the kernel would answer a user:
    `tempfile.mkstemp` in the output folder fails with it (in a subprocess)."""
    write(tmp_path, "s.toml", GOOD)
    (tmp_path / "locked").mkdir()
    script = ("import errno, sys, tempfile\n"
              "def denied(*a, **k):\n"
              "    raise PermissionError(errno.EACCES, 'Permission denied', k.get('dir'))\n"
              "tempfile.mkstemp = denied\n"
              "from pyrender_app import cli; sys.exit(cli.main(sys.argv[1:]))")
    p = run(["render", "s.toml", "--output", "locked/o.png"], tmp_path, script=script)
    one_line_error(p, "locked/o.png", "Permission denied")
    assert os.listdir(tmp_path / "locked") == []


def test_stdout_on_dev_full(tmp_path):
    with open("/dev/full", "w") as full:
        p = run(["methods"], tmp_path, stdout=full)
    one_line_error(p, "<stdout>", "No space left on device")


# --- 6, 7: signals and staged folders ----------------------------------------

SLOW_RAW = """
import sys, time
from pyrender_app.gl import renderer
from pyrender_app import cli
read = renderer.Renderer.read_strips
def slow(self, rows=64):
    for s in read(self, rows=8):
        time.sleep(0.02)
        yield s
renderer.Renderer.read_strips = slow
sys.exit(cli.main(sys.argv[1:]))
"""


@pytest.mark.parametrize("sig", [signal.SIGTERM, signal.SIGHUP, signal.SIGINT], ids=["TERM", "HUP", "INT"])
def test_signals_during_render_raw_leave_no_temp_file(tmp_path, sig):
    write(tmp_path, "s.toml", GOOD)
    p = subprocess.Popen([PYTHON, "-c", SLOW_RAW, "render", "s.toml", "--raw", "o.npy", "--width", "64",
                          "--height", "2048"], cwd=tmp_path, env=run_env(), stderr=subprocess.PIPE, text=True,
                         preexec_fn=_limits(3 * GIB, None))
    try:
        deadline = time.monotonic() + 60
        while not any(n.endswith(".tmp.npy") for n in os.listdir(tmp_path)):
            assert p.poll() is None and time.monotonic() < deadline, "render ended before writing"
            time.sleep(0.01)
        p.send_signal(sig)
        rc = p.wait(timeout=30)
    finally:
        p.kill()
    assert rc == 128 + sig, p.stderr.read()
    assert os.listdir(tmp_path) == ["s.toml"]


INTERRUPTED_COMPARE = """
import sys
from pyrender_app import cli
from pyrender_app.commands import compare
def stop(*a, **k):
    raise KeyboardInterrupt   # Ctrl-C after some pictures are written
compare.index_html = stop
sys.exit(cli.main(sys.argv[1:]))
"""


def test_interrupted_compare_keeps_the_old_complete_set(tmp_path):
    write(tmp_path, "s.toml", GOOD)
    args = ["compare", "s.toml", "--out", "cmp", "--methods", "phong,duff"]
    assert run(args, tmp_path).returncode == 0
    old = listing(tmp_path / "cmp")
    assert "report.json" in old and "duff-diff.png" in old
    write(tmp_path, "s.toml", GOOD.replace("subdivisions = 1", "subdivisions = 2"))
    p = run(args[:-1] + ["phong"], tmp_path, script=INTERRUPTED_COMPARE)
    assert p.returncode == 130, p.stderr
    assert listing(tmp_path / "cmp") == old
    assert sorted(os.listdir(tmp_path)) == ["cmp", "s.toml"]   # no staging folder left
    # finished: the new complete set only (duff's files of the old run are gone)
    assert run(args[:-1] + ["phong"], tmp_path).returncode == 0
    new = listing(tmp_path / "cmp")
    assert set(new) == {"reference.png", "phong.png", "phong-diff.png", "phong-flip.png", "grid.png",
                        "index.html", "report.json"}
    assert new["reference.png"] != old["reference.png"]


def test_a_folder_with_other_files_keeps_them():
    from pyrender_app.atomic import staged_folder
    import tempfile

    with tempfile.TemporaryDirectory() as d:
        out = Path(d) / "out"
        out.mkdir()
        (out / "mine.txt").write_text("keep")
        (out / "a.txt").write_text("old")
        with staged_folder(out, ["a.txt"]) as stage:
            (stage / "a.txt").write_text("new")
        assert (out / "mine.txt").read_text() == "keep" and (out / "a.txt").read_text() == "new"
        assert os.listdir(d) == ["out"]


# --- 8, 9: depth and scale ---------------------------------------------------

def _coverage(ctx, scene):
    from pyrender_app.shading.options import Options
    from pyrender_app.gl.renderer import Renderer

    r = Renderer(ctx)
    img = r.render(scene, Options("phong"))
    r.release()
    return img


def _scene(tmp_path, text):
    from pyrender_app.scene.scene import load_scene
    return load_scene(write(tmp_path, "s.toml", text))


def test_tiny_near_still_draws_the_surface(ctx, tmp_path):
    base = GOOD.replace("[camera]\n", "[camera]\nposition = [0.0, 0.0, 3.0]\n")
    want = _coverage(ctx, _scene(tmp_path, base))[..., 3] > 0.5
    got = _coverage(ctx, _scene(tmp_path, base.replace("[camera]\n", "[camera]\nnear = 1e-8\nfar = 100.0\n")))
    assert want.sum() > 100
    assert np.array_equal(got[..., 3] > 0.5, want)   # the same pixels, not an empty picture


def test_far_sphere_with_default_near_is_drawn(ctx, tmp_path):
    text = ('[mesh]\nprimitive = "icosphere"\nsubdivisions = 2\nradius = 2.5e5\n' + LIGHT +
            "[camera]\nposition = [0.0, 0.0, 1e6]\nfar = 1e7\nwidth = 32\nheight = 24\n")
    img = _coverage(ctx, _scene(tmp_path, text))
    assert (img[..., 3] > 0.5).sum() > 100


def test_unresolvable_depth_is_refused(tmp_path):
    """Camera just above a wide plane: the plane crosses near = 1e-8, which cannot be raised."""
    text = ('[mesh]\nprimitive = "plane"\nsize = [1000.0, 1000.0]\n' + LIGHT +
            "[camera]\nposition = [0.0, -1.0, 0.01]\ntarget = [0.0, 10.0, 0.0]\nup = [0.0, 0.0, 1.0]\n"
            "near = 1e-8\nfar = 1000.0\nwidth = 32\nheight = 24\n")
    write(tmp_path, "s.toml", text)
    one_line_error(run(["render", "s.toml", "--output", "o.png"], tmp_path), "[camera].near", "depth")
    assert not (tmp_path / "o.png").exists()


SCALED = """
[mesh]
primitive = "icosphere"
subdivisions = 3
scale = {r}
[material]
shininess = 60.0
[[lights]]
type = "point"
position = [{l}, {l}, {l2}]
[camera]
position = [0.0, {e}, {e2}]
viewer = "local"
near = {n}
far = {f}
width = 48
height = 36
"""


def _scaled(s):
    return SCALED.format(r=s, l=2 * s, l2=3 * s, e=0.5 * s, e2=3 * s,
                         n=0.01 * s, f=100 * s)


@pytest.mark.parametrize("method", ["phong", "reflection"])
@pytest.mark.parametrize("scale", [1e-7, 1e-18])
def test_whole_scene_scaled_renders_the_same(ctx, tmp_path, method, scale):
    """Scaling every length leaves the picture unchanged: within 2e-3 (float32
    rounding of re-derived values; the float64 maths is exactly invariant)."""
    from pyrender_app.engine import GLEngine
    from pyrender_app.shading.options import Options
    from pyrender_app.gl.renderer import Renderer

    imgs = []
    for s in (1.0, scale):
        r = Renderer(ctx)
        imgs.append(GLEngine(r).render(_scene(tmp_path, _scaled(s)), Options(method)).rgba)   # the engine rescales
        r.release()
    assert (imgs[0][..., 3] > 0.5).sum() > 300
    assert np.array_equal(imgs[0][..., 3], imgs[1][..., 3])
    assert np.abs(imgs[0][..., :3] - imgs[1][..., :3]).max() < 2e-3


# --- 10-12, 15: mesh files ---------------------------------------------------

CUBE = "".join(f"v {x} {y} {z}\n" for x, y, z in
               [(-1, -1, -1), (1, -1, -1), (1, 1, -1), (-1, 1, -1), (-1, -1, 1), (1, -1, 1), (1, 1, 1), (-1, 1, 1)])
CUBE += "f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf 4 1 5 8\n"
PENTAGON = "v 0 0 0\nv 1 0 0\nv 1.3 0.8 0\nv 0.5 1.3 0\nv -0.3 0.8 0\nf 1 2 3 4 5\n"


def _mesh_scene(name):
    return f'[mesh]\npath = "{name}"\n' + LIGHT + "[camera]\nposition = [2.0, 2.5, 4.0]\n" \
        "target = [0.3, 0.5, 0.0]\nwidth = 32\nheight = 24\n"


@pytest.mark.parametrize("body,triangles", [(CUBE, 12), (PENTAGON, 3)], ids=["quads", "pentagon"])
def test_polygons_are_triangulated_and_render(ctx, tmp_path, body, triangles):
    write(tmp_path, "m.obj", body)
    scene = _scene(tmp_path, _mesh_scene("m.obj"))
    assert scene.mesh.faces.shape == (triangles, 3)
    assert (_coverage(ctx, scene)[..., 3] > 0.5).sum() > 20


def test_latin1_comment_obj_renders(tmp_path):
    (tmp_path / "m.obj").write_bytes(b"# caf\xe9\n" + CUBE.encode())
    write(tmp_path, "s.toml", _mesh_scene("m.obj"))
    p = run(["render", "s.toml", "--output", "o.png"], tmp_path)
    assert p.returncode == 0, p.stderr


def test_truncated_binary_stl_names_the_cause(tmp_path):
    tri = np.zeros(12, "<f4").tobytes() + b"\0\0"
    (tmp_path / "m.stl").write_bytes(b"\0" * 80 + (100).to_bytes(4, "little") + tri * 40)
    write(tmp_path, "s.toml", _mesh_scene("m.stl"))
    one_line_error(run(["render", "s.toml", "--output", "o.png"], tmp_path),
                   "m.stl", "truncated binary STL", "100 triangles", "2084 bytes")


def test_a_1e300_vertex_is_exactly_one_line(tmp_path):
    write(tmp_path, "m.obj", "v 0 0 0\nv 1e300 0 0\nv 0 1 0\nf 1 2 3\n")
    write(tmp_path, "s.toml", _mesh_scene("m.obj"))
    one_line_error(run(["render", "s.toml", "--output", "o.png"], tmp_path), "vertex 1")


@pytest.mark.parametrize("kind", ["folder", "fifo", "dev_zero"])
def test_mesh_path_says_what_it_is(tmp_path, kind):
    if kind == "folder":
        (tmp_path / "m.obj").mkdir()
        path, word = "m.obj", "a folder"
    elif kind == "fifo":
        os.mkfifo(tmp_path / "m.obj")
        path, word = "m.obj", "FIFO"
    else:
        path, word = "/dev/zero", "character device"
    write(tmp_path, "s.toml", _mesh_scene(path))
    one_line_error(run(["render", "s.toml", "--output", "o.png"], tmp_path, mem=1 * GIB, timeout=30),
                   "s.toml", "[mesh].path", word)


# --- 13, 14 ------------------------------------------------------------------

def test_output_that_is_the_input_is_refused(tmp_path):
    (tmp_path / "scene.png").write_text(GOOD)
    one_line_error(run(["render", "scene.png", "--output", "scene.png"], tmp_path), "scene.png", "input")
    assert (tmp_path / "scene.png").read_text() == GOOD


FAKE_TRIMESH = """
import os, signal
try:   # as trimesh's optional imports do: `except BaseException` around them
    os.kill(os.getpid(), signal.SIGINT)
except BaseException:
    pass
"""


def test_ctrl_c_during_the_deferred_trimesh_import_exits_130(tmp_path):
    """A stand-in trimesh package that is interrupted inside its own `except BaseException`."""
    pkg = tmp_path / "fake" / "trimesh"
    (pkg / "exchange").mkdir(parents=True)
    (pkg / "__init__.py").write_text(FAKE_TRIMESH)
    (pkg / "exchange" / "__init__.py").write_text("")
    (pkg / "exchange" / "load.py").write_text("mesh_loaders = {}\n")
    write(tmp_path, "m.obj", CUBE)
    write(tmp_path, "s.toml", _mesh_scene("m.obj"))
    script = (f"import sys; sys.path.insert(0, {str(tmp_path / 'fake')!r}); sys.path.insert(1, {str(REPO)!r})\n"
              "from pyrender_app import cli; sys.exit(cli.main(sys.argv[1:]))")
    p = run(["render", "s.toml", "--output", "o.png"], tmp_path, script=script)
    assert p.returncode == 130, p.stderr
    assert not (tmp_path / "o.png").exists()


# --- scale: the corner arrays, built in pieces, are the plain formula's --------

def test_triangle_pieces_equal_the_whole_mesh_float64_formula(tmp_path):
    """Per-triangle values (the face-normal and centroid textures) built in pieces, and the
    per-corner attributes, equal bit for bit the straightforward whole-mesh float64
    evaluation (np.cross, norm, mean, one rounding), degenerate triangles included."""
    from pyrender_app.gl import renderer as R
    from pyrender_app.scene.mesh import mesh_from_arrays

    rng = np.random.default_rng(7)
    v = rng.normal(size=(300, 3))
    f = rng.integers(0, 300, size=(1000, 3))
    f[:20, 2] = f[:20, 1]                    # zero-area triangles: they take normalize(N0 + N1 + N2)
    scene = _scene(tmp_path, GOOD)
    mesh = mesh_from_arrays(v, f, normals=rng.normal(size=(300, 3)))
    from dataclasses import replace
    scene = replace(scene, mesh=mesh)
    eye = np.asarray(scene.camera.position)

    tri = v[f]
    n = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
    s = mesh.normals[f].sum(axis=1)
    n_len, s_len = np.linalg.norm(n, axis=1), np.linalg.norm(s, axis=1)
    fallback = np.where(s_len[:, None] > 0, s / np.maximum(s_len, 1e-300)[:, None], [0.0, 0.0, 1.0])
    unit = np.where(n_len[:, None] > 0, n / np.maximum(n_len, 1e-300)[:, None], fallback)
    unit[np.einsum("ij,ij->i", unit, s) < 0] *= -1.0
    want = {"a_position": (v[f.ravel()] - eye).astype("f4"), "a_normal": mesh.normals[f.ravel()].astype("f4"),
            "u_face_normals": unit.astype("f4"), "u_centroids": (tri.mean(axis=1) - eye).astype("f4")}
    got = {k: np.concatenate([R.triangle_pieces(scene, i, i + 128)[k] for i in range(0, 1000, 128)])
           for k in R.TRIANGLE_TEXTURES}
    got.update({k: v for k, v in R.corner_arrays(scene).items() if k in R.ATTRIBUTES})
    for k in want:
        assert np.array_equal(got[k].view(np.uint32), want[k].view(np.uint32)), k


def test_indexed_and_de_indexed_layouts_draw_the_same_bits(ctx):
    """A program that reads only per-vertex attributes draws indexed; drawn from the
    de-indexed corner buffers instead (the layout reflection and the G-buffer use), the
    float32 picture is bit for bit the same, for fragment and vertex lighting."""
    from pyrender_app.shading import methods as M
    from pyrender_app.shading.options import Options
    from pyrender_app.gl.renderer import ATTRIBUTES, Renderer
    from pyrender_app.scene.scene import load_scene

    scene = load_scene(Path(__file__).resolve().parent.parent / "assets" / "demo.toml").with_size(96, 72)
    r = Renderer(ctx)
    try:
        for method in (M.PHONG, M.GOURAUD):
            prog, indexed = r.prepare(scene, Options(method.name))
            assert r._geometry._index is not None, "drawn indexed"
            r.draw(indexed)
            want = r.read()
            corners = ctx.vertex_array(prog, [(r._geometry.corner_buffer(a), "3f", a) for a in ATTRIBUTES if a in prog])
            r.draw(corners)
            got = r.read()
            corners.release()
            assert want[..., 3].sum() > 100, "the mesh covers the picture"
            assert np.array_equal(want.view(np.uint32), got.view(np.uint32)), method.name
    finally:
        r.release()
