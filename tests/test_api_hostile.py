"""The Python API and the scan-line engine under load, faults and bad input.

As tests/test_hostile.py: each case that could hang or blow up runs in a
subprocess under a memory limit (RLIMIT_AS) and a timeout, and each starts
with a control (the good case, or the measurement shown able to see the fault).
"""

from __future__ import annotations

import json
import subprocess
import sys
import textwrap
from pathlib import Path

import numpy as np
import pytest

from helpers import MINIMAL_SCENE, PYTHON, REPO, run_env
from test_hostile import GIB, _limits, listing, one_line_error, run

import pyrender_app as pa
from pyrender_app.scene.scene import parse_scene

PRELUDE = textwrap.dedent(f"""
    import json, sys, threading
    import numpy as np
    import pyrender_app as pa
    from pyrender_app.scene.scene import parse_scene
    SCENE = parse_scene({MINIMAL_SCENE!r}, "s.toml")
    def rss_mb():
        return int(open("/proc/self/statm").read().split()[1]) * 4096 / 2**20
""")


def script(body: str, cwd, *args, mem=3 * GIB, timeout=120, env=None, defs=""):
    """PRELUDE + defs + body (run as __main__) as a script file run under limits (spawned
    workers import it, and find defs); its stdout's last line parsed as JSON."""
    path = cwd / "case.py"
    path.write_text(PRELUDE + textwrap.dedent(defs) + "\nif __name__ == '__main__':\n"
                    + textwrap.indent(textwrap.dedent(body), "    "))
    p = subprocess.run([PYTHON, str(path), *args], cwd=cwd, env=run_env(**(env or {})), capture_output=True,
                       text=True, timeout=timeout, preexec_fn=_limits(mem, None))
    assert p.returncode == 0, p.stderr[-3000:]
    return json.loads(p.stdout.strip().splitlines()[-1])


# --- 1: a renderer frees everything it made ----------------------------------------

def test_renderers_made_and_closed_many_times_stay_flat(tmp_path):
    out = script("""
        def loop(n, close=True):
            kept = []
            for i in range(n):
                r = pa.OffscreenRenderer()
                for m in ("phong", "reflection", "gouraud"):   # three programs each
                    r.render(SCENE, method=m)
                r.release() if close else kept.append(r)
            return kept
        first = pa.OffscreenRenderer().render(SCENE, method="phong")
        loop(30)                                  # warm: pools, driver caches, numpy
        base = rss_mb()
        loop(200)
        closed = rss_mb() - base
        pa.compare(SCENE, methods=["phong"])
        base2 = rss_mb()
        for _ in range(30):
            pa.compare(SCENE, methods=["phong", "reflection"])
        compared = rss_mb() - base2
        with pa.OffscreenRenderer() as r:
            same = bool(np.array_equal(r.render(SCENE, method="phong"), first))
        base3 = rss_mb()
        kept = loop(60, close=False)              # control: renderers left open do grow
        print(json.dumps({"closed": closed, "compared": compared, "open": rss_mb() - base3, "same": same}))
    """, tmp_path, timeout=240)
    assert out["open"] > 10, out          # the measurement sees what 60 open renderers hold
    assert out["closed"] < 8, out         # 200 renderers x 3 programs (it was ~0.6 MB each)
    assert out["compared"] < 8, out
    assert out["same"], out


# --- 3 and 14: threads, and the caller's own GL context -------------------------------

def test_a_renderer_works_from_any_thread(tmp_path):
    out = script("""
        with pa.OffscreenRenderer() as r:
            ref = r.render(SCENE, method="phong")             # control: made and used in one thread
        got = {}
        def use(r, key):
            got[key] = r.render(SCENE, method="phong")
        r = pa.OffscreenRenderer()
        r.render(SCENE, method="phong")
        t = threading.Thread(target=use, args=(r, "other thread")); t.start(); t.join()
        made = {}
        t = threading.Thread(target=lambda: made.update(r=pa.OffscreenRenderer(), img=None) or
                             made.update(img=made["r"].render(SCENE, method="phong")))
        t.start(); t.join()
        got["made in a thread"] = made["img"]
        got["made in a thread, used here"] = made["r"].render(SCENE, method="phong")
        threads = [threading.Thread(target=use, args=(r, f"together {i}")) for i in range(4)]
        [t.start() for t in threads]; [t.join() for t in threads]
        got["back here"] = r.render(SCENE, method="phong")
        r.release(); made["r"].release()
        print(json.dumps({"covered": float(ref[..., 3].sum()),
                          "equal": {k: bool(np.array_equal(v, ref)) for k, v in got.items()}}))
    """, tmp_path)
    assert out["covered"] > 500, out
    assert len(out["equal"]) == 8 and all(out["equal"].values()), out


def test_the_callers_own_context_is_left_current_and_untouched(tmp_path):
    out = script("""
        import moderngl
        from pyrender_app.gl.platforms.current import egl_context
        with pa.OffscreenRenderer() as r:
            ref = r.render(SCENE, method="phong")
        r = pa.OffscreenRenderer()
        first = r.render(SCENE, method="phong")
        mine = moderngl.create_standalone_context(backend="egl")    # the user's own GL work
        handle = egl_context()
        fbo = mine.simple_framebuffer((8, 8))
        fbo.use(); mine.viewport = (1, 2, 3, 4); fbo.clear(0.25, 0.5, 0.75, 1.0)
        second = r.render(SCENE, method="reflection")
        third = r.render(SCENE, method="phong")
        pixels = np.frombuffer(fbo.read(components=4), np.uint8).reshape(8, 8, 4)
        print(json.dumps({"first": bool(np.array_equal(first, ref)), "third": bool(np.array_equal(third, ref)),
                          "second_covered": float(second[..., 3].sum()), "ref_covered": float(ref[..., 3].sum()),
                          "current": egl_context() == handle, "viewport": list(mine.viewport),
                          "pixels": pixels[0, 0].tolist(), "fbo": mine.fbo == fbo}))
    """, tmp_path)
    assert out["first"], out                                        # control: before any foreign context
    assert out["third"] and out["second_covered"] == out["ref_covered"] > 500, out
    assert out["current"], out                                      # the user's context is current again
    assert out["viewport"] == [1, 2, 3, 4] and out["pixels"] == [64, 128, 191, 255], out



def test_the_callers_own_osmesa_context_is_left_current_with_its_buffer(tmp_path):
    from optional import OSMESA, require

    require(OSMESA)
    out = script("""
        import ctypes
        lib = ctypes.CDLL("libOSMesa.so.8")                          # as the user loads it
        lib.OSMesaGetCurrentContext.restype = lib.OSMesaCreateContextAttribs.restype = ctypes.c_void_p
        lib.OSMesaGetProcAddress.restype = ctypes.c_void_p
        lib.OSMesaCreateContextAttribs.argtypes = [ctypes.POINTER(ctypes.c_int), ctypes.c_void_p]
        lib.OSMesaMakeCurrent.argtypes = [ctypes.c_void_p, ctypes.c_void_p] + [ctypes.c_int] * 3
        with pa.OffscreenRenderer() as r:
            ref = r.render(SCENE, method="phong")
            after_own = lib.OSMesaGetCurrentContext()                 # control: none was current
        r = pa.OffscreenRenderer()
        first = r.render(SCENE, method="phong")
        gl = {n: ctypes.CFUNCTYPE(None, *a)(lib.OSMesaGetProcAddress(n.encode()))
              for n, a in (("glClearColor", [ctypes.c_float] * 4), ("glClear", [ctypes.c_uint]), ("glFinish", []))}
        attribs = (ctypes.c_int * 5)(0x22, 0x1908, 0x30, 0, 0)      # OSMESA_FORMAT RGBA, no depth buffer
        mine = lib.OSMesaCreateContextAttribs(attribs, None)       # the user's own OSMesa work
        buf = (ctypes.c_ubyte * (5 * 3 * 4))()
        lib.OSMesaMakeCurrent(mine, buf, 0x1401, 5, 3)             # GL_UNSIGNED_BYTE, 5x3
        gl["glClearColor"](0.25, 0.5, 0.75, 1.0); gl["glClear"](0x4000); gl["glFinish"]()
        second = r.render(SCENE, method="reflection")
        third = r.render(SCENE, method="phong")
        current = lib.OSMesaGetCurrentContext() == mine
        gl["glClearColor"](1.0, 0.0, 0.0, 1.0); gl["glClear"](0x4000); gl["glFinish"]()   # into the user's buffer
        print(json.dumps({"first": bool(np.array_equal(first, ref)), "third": bool(np.array_equal(third, ref)),
                          "second_covered": float(second[..., 3].sum()), "ref_covered": float(ref[..., 3].sum()),
                          "after_own": bool(after_own), "current": current, "pixels": list(buf[-4:])}))
    """, tmp_path, env={"PYRENDER_APP_GL": "osmesa"})
    assert out["first"], out                                        # control: before any foreign context
    assert not out["after_own"], out                                # none was current: none is left current
    assert out["third"] and out["second_covered"] == out["ref_covered"] > 500, out
    assert out["current"], out                                      # the user's context is current again,
    assert out["pixels"] == [255, 0, 0, 255], out                   # on its own buffer, type and size


# --- 2: fork ---------------------------------------------------------------------------

def test_fork_children_render_or_say_why_in_one_line(tmp_path):
    out = script("""
        res = {}
        with mp.get_context("fork").Pool(2) as p:            # control: GL not started yet in the parent
            res["gl before"] = p.map(gl_child, [0, 1])
        with pa.OffscreenRenderer() as r:
            res["parent gl"] = float(r.render(SCENE, method="phong")[..., 3].sum())
            res["parent scanline"] = float(r.render(SCENE, method="phong", engine="scanline")[..., 3].sum())
        with mp.get_context("fork").Pool(2) as p:
            res["scanline after"] = p.map(scanline_child, [0, 1])
            try:
                p.map(gl_child, [0, 1])
                res["gl after"] = "drew"
            except GLForkError as e:
                res["gl after"] = str(e)
        with mp.get_context("spawn").Pool(1) as p:            # what the message says to use
            res["spawn"] = p.map(gl_child, [0])
        print(json.dumps(res))
    """, tmp_path, timeout=180, defs="""
        import multiprocessing as mp
        from pyrender_app.errors import GLForkError
        def gl_child(i):
            with pa.OffscreenRenderer() as r:
                return float(r.render(SCENE, method="phong")[..., 3].sum())
        def scanline_child(i):
            with pa.OffscreenRenderer() as r:
                return float(r.render(SCENE, method="phong", engine="scanline")[..., 3].sum())
    """)
    n = out["parent gl"]
    assert n > 500 and out["gl before"] == [n, n] and out["spawn"] == [n], out
    assert out["scanline after"] == [out["parent scanline"]] * 2, out
    assert "forked" in out["gl after"] and "spawn" in out["gl after"] and "\n" not in out["gl after"], out


# --- 6: the same answer whatever the renderer drew before -----------------------------

@pytest.mark.parametrize("changes", [{"near": 50.0, "far": 60.0}, {"position": (0.0, 0.0, 0.9), "near": 1e-7}],
                         ids=["mesh outside near..far", "near 1e-7 crossing the mesh"])
def test_a_camera_change_is_judged_alike_on_a_used_renderer(changes):
    scene = parse_scene(MINIMAL_SCENE, "s.toml")
    bad = scene.with_camera(**changes)
    with pa.OffscreenRenderer() as fresh, pytest.raises(pa.InputError) as first:   # control: a fresh renderer
        fresh.render(bad)
    with pa.OffscreenRenderer() as used:
        assert used.render(scene)[..., 3].sum() > 500
        with pytest.raises(pa.InputError) as again:
            used.render(bad)
        assert str(again.value) == str(first.value) and "[camera]" in str(first.value)
        assert used.render(scene)[..., 3].sum() > 500     # and it still draws the good scene


# --- 7: normals of any finite non-zero length -----------------------------------------

def _triangle_scene(normals):
    v = np.array([[-1.0, -1.0, 0.0], [1.0, -1.0, 0.0], [0.0, 1.0, 0.0]])
    mesh = pa.Mesh(v, [[0, 1, 2]], normals)
    return pa.Scene(mesh=mesh, lights=[pa.DirectionalLight(direction=(0.3, -0.2, -1.0))],
                    camera=pa.Camera(width=32, height=32))


@pytest.mark.parametrize("length", [1e200, 1e-200, 1e300, 1e-305])
def test_huge_and_tiny_normals_are_normalized(length):
    n = np.array([[0.2, 0.1, 1.0], [-0.1, 0.2, 1.0], [0.0, -0.2, 1.0]])
    unit = n / np.linalg.norm(n, axis=1, keepdims=True)
    with pa.OffscreenRenderer() as r:
        ref = r.render(_triangle_scene(unit))                     # control: unit normals
        got = r.render(_triangle_scene(n * length))
    assert ref[..., 3].sum() > 100 and ref[..., 0].max() > 0.5     # lit, not ambient only
    # float64 normalization of the scaled rows differs from the unit rows by an ulp or two;
    # float32 shading then by at most a few float32 ulps
    np.testing.assert_allclose(got, ref, atol=2e-6, rtol=0)
    assert np.allclose(_triangle_scene(n * length).mesh.normals, unit, atol=1e-15, rtol=0)


def test_only_a_true_zero_normal_is_refused(tmp_path):
    obj = "v -1 -1 0\nv 1 -1 0\nv 0 1 0\nvn 0 0 {}\nf 1//1 2//1 3//1\n"
    scene = ('[mesh]\npath = "m.obj"\n[[lights]]\ntype = "directional"\ndirection = [0.3, -0.2, -1.0]\n'
             '[camera]\nwidth = 32\nheight = 32\n')
    (tmp_path / "s.toml").write_text(scene)
    images = {}
    for z in ("1", "1e200", "1e-200"):
        (tmp_path / "m.obj").write_text(obj.format(z))
        with pa.OffscreenRenderer() as r:
            images[z] = r.render(pa.load_scene(tmp_path / "s.toml"))
    assert images["1"][..., 0].max() > 0.5
    assert np.array_equal(images["1e200"], images["1"]) and np.array_equal(images["1e-200"], images["1"])
    (tmp_path / "m.obj").write_text(obj.format("0"))
    with pytest.raises(pa.InputError, match="vertex normal 0 is zero"):
        pa.load_scene(tmp_path / "s.toml")


# --- 11: the frame budget on the API ----------------------------------------------------

@pytest.mark.parametrize("call", ["r.render(SCENE.with_size(16384, 16384), engine='scanline')",
                                  "r.render(SCENE.with_size(16384, 16384))",
                                  "pa.compare(SCENE.with_size(4096, 4096))"])
def test_the_api_passes_the_command_lines_budget_check(tmp_path, call):
    out = script(f"""
        r = pa.OffscreenRenderer()
        ok = float(r.render(SCENE.with_size(640, 480))[..., 3].sum())       # control: a normal size
        try:
            {call}
            res = "drew"
        except pa.InputError as e:
            res = str(e)
        print(json.dumps({{"ok": ok, "res": res}}))
    """, tmp_path, mem=2 * GIB)
    assert out["ok"] > 1000
    assert "budget of 4 GiB" in out["res"] and "width/height" in out["res"], out


# --- 12: every bad API argument is one InputError naming the call and the key ------------

def test_bad_api_arguments_name_the_call_and_the_key(tmp_path):
    scene = parse_scene(MINIMAL_SCENE, "s.toml")
    r = pa.OffscreenRenderer()
    assert r.render(scene)[..., 3].sum() > 500                    # control
    one_point = pa.Mesh([[1.0, 1.0, 1.0]] * 3, [[0, 1, 2]], normals=[[0.0, 0.0, 1.0]] * 3)
    cases = [
        (lambda: r.render(None), ["OffscreenRenderer.render", "scene", "pyrender_app.Scene"]),
        (lambda: r.render(scene, methd="phong"), ["OffscreenRenderer.render", "methd", "it takes scene, method"]),
        (lambda: r.render(scene, method=3), ["OffscreenRenderer.render", "method", "3"]),
        (lambda: r.render(scene, method="phogn"), ["OffscreenRenderer.render", "method", "phogn"]),
        (lambda: pa.compare(scene, methods=3), ["compare", "methods", "3"]),
        (lambda: pa.Scene(mesh=scene.mesh, lights=None), ["lights", "expected a light or a list of lights"]),
        (lambda: scene.with_lights(None), ["s.toml", "lights", "expected a light or a list of lights"]),
        (lambda: scene.with_camera(fov=30), ["Camera", "'fov'", "fov_y"]),
        (lambda: pa.load_scene("/tmp"), ["/tmp", "is a folder"]),
        (lambda: pa.load_scene(None), ["load_scene", "path", "expected a file name"]),
        (lambda: pa.Scene(mesh=one_point, lights=scene.lights, camera=pa.Camera(frame=True)),
         ["[camera].frame", "one point", "(1.0, 1.0, 1.0)"]),
        (lambda: pa.Mesh(one_point.positions, np.array([[0, 1, 2**64 - 1]], np.uint64)),
         ["Mesh", "faces", "18446744073709551615"]),
    ]
    for call, words in cases:
        with pytest.raises(pa.InputError) as e:
            call()
        line = str(e.value)
        assert "\n" not in line and all(w in line for w in words), (line, words)
    r.release()


def test_a_tiny_mesh_scale_names_the_users_camera(tmp_path):
    text = (REPO / "assets" / "demo.toml").read_text()
    (tmp_path / "s.toml").write_text(text)
    assert run(["render", "s.toml", "--output", "o.png"], tmp_path).returncode == 0   # control
    (tmp_path / "o.png").unlink()
    (tmp_path / "s.toml").write_text(text.replace("[mesh]\n", "[mesh]\nscale = 1e-9\n", 1))
    p = run(["render", "s.toml", "--output", "o.png"], tmp_path)
    line = one_line_error(p, "s.toml", "[mesh]", "(0.0, -2.6, 3.0)", "[mesh].scale")
    assert "697932185" not in line and not (tmp_path / "o.png").exists()   # not the rescale's numbers
    p = run(["render", str(tmp_path), "--output", "o.png"], tmp_path)
    one_line_error(p, str(tmp_path), "is a folder")


# --- 15: the smaller ones -----------------------------------------------------------------

def test_a_zero_size_is_refused():
    scene = parse_scene(MINIMAL_SCENE, "s.toml")
    assert scene.with_size(None, 32).camera.width == 64          # control: None keeps the camera's
    with pytest.raises(pa.InputError, match=r"\[camera\].width: 0 is out of range"):
        scene.with_size(0, 0)


def test_repeats_have_a_stated_maximum(tmp_path):
    p = run(["claims", "--out", "c", "--repeats", "1" + "0" * 23], tmp_path, timeout=30)
    one_line_error(p, "--repeats", "at most 1000")
    assert not (tmp_path / "c").exists()


def test_a_released_mesh_is_not_kept_by_the_depth_memo():
    import gc
    import weakref

    scene = parse_scene(MINIMAL_SCENE, "s.toml")
    with pa.OffscreenRenderer() as r:
        r.render(scene)
    alive = weakref.ref(scene.mesh)
    del scene
    gc.collect()
    assert alive() is None


def test_a_1e300_mesh_is_its_input_error_alone():
    import warnings

    v = np.array([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]])
    with warnings.catch_warnings(record=True) as seen:
        warnings.simplefilter("always")
        pa.Mesh(v, [[0, 1, 2]])                                   # control: no warning either
        with pytest.raises(pa.InputError, match="vertex 1 lies at"):
            pa.Mesh(v * 1e300, [[0, 1, 2]])
    assert not seen, [str(w.message) for w in seen]


# --- 13: nothing measured is null, with a note ----------------------------------------------

def test_bench_of_an_off_screen_mesh_reports_null_not_numbers(tmp_path):
    results = {}
    for name, x in (("on", 0.0), ("off", 20.0)):          # control first: the mesh in view
        (tmp_path / f"{name}.toml").write_text(
            f'[mesh]\nprimitive = "icosphere"\nsubdivisions = 1\ntranslate = [{x}, 0.0, 0.0]\n'
            '[[lights]]\ntype = "directional"\ndirection = [0.0, 0.0, -1.0]\n[camera]\nwidth = 32\nheight = 24\n')
        p = run(["bench", f"{name}.toml", "--engine", "scanline", "--methods", "phong", "--repeats", "2",
                 "--frames", "1", "--out", name], tmp_path, mem=4 * GIB, timeout=300)
        assert p.returncode == 0, p.stderr
        results[name] = json.loads((tmp_path / name / "bench.json").read_text())["methods"]["phong"]
    on, off = results["on"], results["off"]
    # in view: a time, or (a 32x24 frame under load) null with the timer's resolution named, never 0
    assert on["pixels"] > 100
    for key in ("ns_per_pixel", "setup_ns_per_span"):
        assert (on[key] or 0) > 0 or "below the timer's resolution" in on["unresolved"][key], key
    assert "note" not in on and "unresolved" not in off
    assert off["pixels"] == 0 and off["spans"] == 0
    assert off["ns_per_pixel"] is None and off["setup_ns_per_span"] is None and off["combine_ns_per_pixel"] is None
    assert off["ns_per_pixel_min_max"] is None and "nothing measured" in off["note"]


# --- 10: claims writes its two files as one set ---------------------------------------------

CLAIMS = f"""
import sys
sys.path.insert(0, {str(REPO / "tests")!r})
import test_claims
from pyrender_app import cli
from pyrender_app.claims import command
data = test_claims.base.__wrapped__()            # test_claims' crafted measurements: the writing is under test
data["gl"]["timing"]["demo"]["relative_to_phong"] = {{"phong": 1.0, "reflection": 1.1}}   # the page's plot
command.measure = lambda repeats, step: data
sys.exit(cli.main(["claims", "--out", sys.argv[1]]))
"""


def test_claims_files_are_replaced_together_or_not_at_all(tmp_path):
    out = tmp_path / "c"
    p = run([str(out)], tmp_path, script=CLAIMS, timeout=120)           # control: both written
    assert p.returncode == 0, p.stderr
    old = listing(out)
    assert set(old) == {"claims.html", "claims.json"}
    (out / "notes.txt").write_text("the user's own file")              # so the folder cannot be swapped whole
    (out / "claims.json").unlink()
    (out / "claims.json").mkdir()                                      # a claims.json that cannot be replaced
    (out / "claims.json" / "x").write_text("x")
    p = run([str(out)], tmp_path, script=CLAIMS, timeout=120)
    one_line_error(p, "claims.json")
    assert (out / "claims.html").read_bytes() == old["claims.html"]    # the old set, not half the new one
    assert (out / "notes.txt").exists() and sorted(q.name for q in tmp_path.iterdir()) == ["c"]


# --- 9: a damaged or unwritable numba cache ---------------------------------------------------

def _seeded_cache(tmp_path) -> tuple:
    """A NUMBA_CACHE_DIR holding a copy of the engine's cache, where numba looks for it."""
    import shutil

    from pyrender_app.scanline import cache

    import hashlib

    folder = tmp_path / "numba"
    # numba's layout (caching._CacheLocator.get_suitable_cache_subpath): folder name _ sha1 of its path
    where = folder / f"{cache.HERE.name}_{hashlib.sha1(str(cache.HERE).encode()).hexdigest()}"
    where.mkdir(parents=True)
    for p in cache.cache_files([cache.HERE / "__pycache__"]):
        shutil.copy2(p, where / p.name)
    (folder / cache.SOURCES_STAMP).write_text(cache.sources_digest() + "\n")   # built from these sources
    return folder, where


def test_damaged_cache_files_are_found_and_only_they_removed(tmp_path):
    from pyrender_app.scanline import cache

    folder, where = _seeded_cache(tmp_path)
    files = sorted(p.name for p in cache.cache_files([folder]))
    assert len(files) > 10 and cache.repair([folder]) == []              # control: an intact copy
    index = next(where.glob("kernels.gouraud_span*.nbi"))
    # another loop's compiled code: whichever the suite has compiled by now (not a fixed name)
    data = next(p for p in sorted(where.glob("kernels.*.nbc")) if not p.name.startswith("kernels.gouraud_span"))
    index.write_bytes(index.read_bytes()[:20])                           # cut short
    data.write_bytes(b"\x80\x04garbage")                                 # garbled
    removed = sorted(p.name for p in cache.repair([folder]))
    data_index = data.name.split(".py")[0] + f".py{sys.version_info[0]}{sys.version_info[1]}.nbi"
    assert removed == sorted({index.name, data.name, data_index})
    assert sorted(p.name for p in cache.cache_files([folder])) == sorted(set(files) - set(removed))


def test_a_cache_built_from_other_sources_is_removed_whole(tmp_path):
    """numba checks a cached function against its own file only, and raster.py's frames inline
    passes.py's and kernels.py's loops: a cache from other sources of the engine must go."""
    from pyrender_app.scanline import cache

    folder, where = _seeded_cache(tmp_path)
    files = cache.cache_files([folder])
    assert len(files) > 10 and cache.invalidate_stale([folder]) == []    # control: these sources
    (folder / cache.SOURCES_STAMP).write_text("0" * 64 + "\n")          # as after an edit of passes.py
    assert sorted(cache.invalidate_stale([folder])) == sorted(files)
    assert cache.cache_files([folder]) == []
    assert (folder / cache.SOURCES_STAMP).read_text().strip() == cache.sources_digest()
    (folder / cache.SOURCES_STAMP).unlink()                              # a cache with no stamp: an older copy's
    (where / "kernels.old_span.nbi").write_bytes(b"")
    assert cache.invalidate_stale([folder]) == [where / "kernels.old_span.nbi"]


def test_a_damaged_cache_is_one_warning_and_the_same_picture(tmp_path):
    folder, where = _seeded_cache(tmp_path)
    body = """
        img = pa.OffscreenRenderer().render(SCENE, engine="scanline")
        print(json.dumps({"covered": float(img[..., 3].sum()), "sum": float(img.astype(np.float64).sum())}))
    """
    env = {"NUMBA_CACHE_DIR": str(folder)}
    control = script(body, tmp_path, mem=4 * GIB, env=env)
    for p in where.glob("kernels.gouraud_span*"):
        p.write_bytes(p.read_bytes()[:30])
    path = tmp_path / "case.py"
    runs = [subprocess.run([PYTHON, str(path)], cwd=tmp_path, env=run_env(**env), capture_output=True, text=True,
                           timeout=300, preexec_fn=_limits(4 * GIB, None)) for _ in range(2)]
    assert all(p.returncode == 0 for p in runs), runs[0].stderr[-2000:]
    assert json.loads(runs[0].stdout.splitlines()[-1]) == control and control["covered"] > 500
    # the rebuild may say that it compiles (numba does, for what the damaged file held); any
    # other line is the damage warning; the next run loads everything and says nothing at all
    warning = [line for line in runs[0].stderr.strip().splitlines() if not line.startswith("compiling the scan-line")]
    assert len(warning) == 1 and "damaged numba cache" in warning[0], runs[0].stderr
    assert runs[1].stderr == "", runs[1].stderr                          # said once: the damage is gone


def test_no_writable_cache_folder_compiles_for_this_run_and_says_so(monkeypatch, tmp_path, capsys):
    import os

    from pyrender_app.scanline import cache
    monkeypatch.delenv("NUMBA_CACHE_DIR", raising=False)
    (tmp_path / "file").write_text("XDG_CACHE_HOME is a file")
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "file"))
    monkeypatch.setattr(cache.os, "access", lambda path, mode: False if Path(path) == cache.HERE else True)
    cache.cache_dir()
    chosen = Path(os.environ["NUMBA_CACHE_DIR"])
    assert chosen.is_dir() and "pyrender_app-numba-" in chosen.name
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "compiled for this run only" in err[0] and "NUMBA_CACHE_DIR" in err[0]
    monkeypatch.setattr(cache.os, "access", lambda path, mode: True)  # control: a writable package
    monkeypatch.delenv("NUMBA_CACHE_DIR")
    cache.cache_dir()
    assert "NUMBA_CACHE_DIR" not in os.environ and capsys.readouterr().err == ""


# --- 8: the narrowest view both engines draw -----------------------------------------------

def _narrow(fov_y):
    from pyrender_app.constants import MIN_FOV_Y  # noqa: F401  (the bound under test)

    return parse_scene(f'[mesh]\nprimitive = "plane"\ncount = 8\n[[lights]]\ntype = "directional"\n'
                       f'direction = [0.2, 0.1, -1.0]\n[camera]\nposition = [0.1, 0.05, 3.0]\n'
                       f'target = [0.1, 0.05, 0.0]\nfov_y = {fov_y!r}\nwidth = 64\nheight = 48\n', "p.toml")


@pytest.mark.parametrize("engine", ["gl", "scanline"])
def test_a_plane_past_the_narrowest_view_fills_it(engine):
    from pyrender_app.constants import MIN_FOV_Y

    with pa.OffscreenRenderer() as r:
        wide = r.render(_narrow(10.0), engine=engine)              # control: an ordinary view
        narrow = r.render(_narrow(MIN_FOV_Y), engine=engine)
    assert wide[..., 3].all() and narrow[..., 3].all()           # every pixel: no triangle lost
    # a directional light and an infinite viewer light a plane evenly: the same colour at any fov
    np.testing.assert_allclose(narrow[..., :3], wide[..., :3], atol=2e-6, rtol=0)


def test_below_the_narrowest_view_is_one_range_error():
    from pyrender_app.constants import MIN_FOV_Y

    with pytest.raises(pa.InputError, match=r"p.toml: \[camera\].fov_y: 1e-05 is out of range \[0.0001, 180\)"):
        _narrow(MIN_FOV_Y / 10)


# --- 5: equal-angle in float32 ---------------------------------------------------------------

SHINY_SPHERE = ('[mesh]\nprimitive = "icosphere"\nsubdivisions = 3\n[material]\nshininess = 200.0\nks = 1.0\n'
                '[[lights]]\ntype = "directional"\ndirection = [-0.3, -0.4, -1.0]\n'
                '[camera]\nposition = [0.0, 0.0, 2.6]\nwidth = 1920\nheight = 1080\n')


@pytest.mark.parametrize("shininess", [40.0, 200.0])
def test_equal_angle_in_float32_is_within_2e3_of_float64_at_1080p(shininess):
    from pyrender_app.shading.options import Options
    from pyrender_app.scanline import engine as E

    scene = parse_scene(SHINY_SPHERE.replace("200.0", repr(shininess)), "s.toml")

    def rgb(precision, restart=0):
        img = E.render(scene, Options("equal-angle", engine="scanline", precision=precision), restart)
        return np.clip(img[..., :3].astype(np.float64), 0.0, 1.0)

    K = E.equal_angle_restart(shininess)
    one_arc = np.abs(rgb("float32", 10**6) - rgb("float64", 10**6)).max()
    # control: one recurrence over each whole span (the paper's) drifts past 1/255 in float32
    assert one_arc > 4e-3, one_arc
    # the engine's pieces: the same method in both precisions, float32 rounding only
    assert np.abs(rgb("float32") - rgb("float64")).max() < 2e-3
    assert np.array_equal(rgb("float32"), rgb("float32", K))     # the pieces are its default



def test_the_drift_study_measures_equal_angle_in_the_engines_pieces():
    from pyrender_app.measure import drift as D

    assert "equal_angle_span" in D.KINDS                     # in the drift table with the other loops
    whole = D.drift("equal_angle_span", 1024, shininess=())
    assert whole["RV"] > 1e-2, whole                         # control: one arc per span drifts
    for row in D.engine_pieces(lengths=(1024, 4096)):        # docs/benchmarks.md: float32 drift
        assert row["K40"] == 20 and max(row["NL40"], row["RV40"]) < 1e-4 and row["pow40"] < 3e-3, row


# --- 4: the scan-line engine at millions of triangles ------------------------------------------

def _clip_near_loop(d):
    """The per-triangle Sutherland-Hodgman the engine's vectorized clip replaced (the reference)."""
    inside = d >= 0
    full = np.all(inside, axis=1)
    src, weights, eye = [np.nonzero(full)[0]], [np.broadcast_to(np.eye(3), (int(full.sum()), 3, 3))], np.eye(3)
    for t in np.nonzero(~full & np.any(inside, axis=1))[0]:
        poly = []
        for i in range(3):
            j = (i + 1) % 3
            if inside[t, i]:
                poly.append(eye[i])
            if inside[t, i] != inside[t, j]:   # the crossing stepped from the inside corner
                k, o = (i, j) if inside[t, i] else (j, i)
                a = d[t, k] / (d[t, k] - d[t, o])
                poly.append((1.0 - a) * eye[k] + a * eye[o])
        for k in range(1, len(poly) - 1):
            src.append(np.array([t]))
            weights.append(np.stack([poly[0], poly[k], poly[k + 1]])[None])
    src = np.concatenate(src).astype(np.int64)
    order = np.argsort(src, kind="stable")
    return src[order], np.concatenate(weights, axis=0)[order]


def test_the_vectorized_near_clip_is_the_loop_it_replaced():
    from pyrender_app.scanline.engine import clip_plane

    d = np.random.default_rng(4).normal(size=(5000, 3))
    d[:50] = np.abs(d[:50])                       # wholly inside
    d[50:100] = -np.abs(d[50:100])                # wholly outside
    d[100:110, 0] = 0.0                           # a corner on the plane
    src, w = clip_plane(d)
    ref_src, ref_w = _clip_near_loop(d)
    assert len(ref_src) > 5000                    # control: many triangles became two
    assert np.array_equal(src, ref_src) and np.array_equal(w, ref_w)


def test_row_bins_stay_within_their_budget_and_hold_every_triangle_in_order():
    from pyrender_app.scanline import engine as E

    rng = np.random.default_rng(5)
    small = rng.uniform(0, 64, size=(300, 3))     # control: small triangles keep 4-row blocks
    rpb, start, items = E.row_bins(small, 64)
    assert rpb == E.ROWS_PER_BLOCK
    for b in range(len(start) - 1):               # each block: its triangles, in index order
        lo, hi = b * rpb, (b + 1) * rpb - 1
        r0 = np.clip(np.floor(small.min(1) - 0.5), 0, 63) // 1
        r1 = np.clip(np.ceil(small.max(1) - 0.5), 0, 63) // 1
        expect = np.nonzero((r0 // rpb <= b) & (r1 // rpb >= b))[0]
        assert np.array_equal(items[start[b]:start[b + 1]], expect), (b, lo, hi)
    slivers = np.tile([0.0, 2048.0, 1024.0], (400_000, 1))   # 400k slivers over 2048 rows
    rpb, start, items = E.row_bins(slivers, 2048)
    assert len(items) <= E.MAX_BIN_ENTRIES and rpb > E.ROWS_PER_BLOCK
    assert np.all(np.diff(start) == 400_000)      # every block holds every sliver, in order
    assert np.array_equal(items[start[-2]:start[-1]], np.arange(400_000))


@pytest.mark.parametrize("method", ["phong", "duff", "gouraud"])
def test_pieces_of_any_size_give_the_same_picture(monkeypatch, method):
    from pyrender_app.shading.options import Options
    from pyrender_app.scanline import engine as E

    scene = pa.load_scene(REPO / "assets" / "demo.toml").with_size(96, 72)
    options = Options(method, engine="scanline")
    whole = E.render(scene, options)
    assert whole[..., 3].sum() > 1000
    monkeypatch.setattr(E, "TRIANGLE_CHUNK", 7)    # 400 triangles in 58 pieces, clipped or not
    assert np.array_equal(E.render(scene, options), whole)


def test_tall_slivers_bin_within_the_memory_limit(tmp_path):
    out = script("""
        n = 100_000
        x = np.linspace(-0.15, 0.15, n)
        v = np.empty((3 * n, 3))
        v[0::3] = np.stack([x, np.full(n, -1.3), np.zeros(n)], 1)
        v[1::3] = np.stack([x + 0.0024, np.full(n, -1.3), np.zeros(n)], 1)   # ~2 px wide at the bottom
        v[2::3] = np.stack([x, np.full(n, 1.3), np.zeros(n)], 1)
        mesh = pa.Mesh(v, np.arange(3 * n).reshape(n, 3), normals=np.tile([0.0, 0.0, 1.0], (3 * n, 1)))
        res = {}
        for w, h in ((40, 256), (320, 2048)):   # control first: the same view, 1/64 of the pixels
            scene = pa.Scene(mesh=mesh, lights=[pa.DirectionalLight(direction=(0.0, 0.0, -1.0))],
                             camera=pa.Camera(width=w, height=h))
            img = pa.OffscreenRenderer().render(scene, engine="scanline")
            res[h] = float(img[..., 3].mean())
        hwm = [int(l.split()[1]) for l in open("/proc/self/status") if l.startswith("VmHWM")][0]
        print(json.dumps({"covered": res, "peak_mib": hwm / 1024}))
    """, tmp_path, mem=2 * GIB, timeout=300)
    # the slivers fill the middle of the view: the same fraction at either height
    assert out["covered"]["256"] > 0.5 and abs(out["covered"]["2048"] - out["covered"]["256"]) < 0.02, out
    assert out["peak_mib"] < 1024, out   # 4-row bins were 51M entries (1.6 GB) at 2048 rows


SLIVERS = """
    def slivers(n):   # from behind the camera (z = +1) to in front of it (z = -4): each crosses near
        x = np.linspace(-1.0, 1.0, n)
        v = np.empty((3 * n, 3))
        v[0::3] = np.stack([x, np.full(n, -0.5), np.full(n, 1.0)], 1)
        v[1::3] = np.stack([x + 2.0 / n, np.full(n, -0.5), np.full(n, -4.0)], 1)
        v[2::3] = np.stack([x, np.full(n, -0.4), np.full(n, -4.0)], 1)
        mesh = pa.Mesh(v, np.arange(3 * n).reshape(n, 3), normals=np.tile([0.0, 1.0, 0.0], (3 * n, 1)))
        return pa.Scene(mesh=mesh, lights=[pa.DirectionalLight(direction=(0.2, 0.1, -1.0))],
                        camera=pa.Camera(position=(0.0, 0.0, 0.0), target=(0.0, -0.2, -1.0), width=160,
                                         height=120, near=0.01))
"""


def test_slivers_crossing_the_near_plane_are_set_up_in_bounded_pieces(tmp_path):
    out = script("""
        from pyrender_app.scanline import engine as E
        r = pa.OffscreenRenderer()
        r.render(slivers(1000), engine="scanline")            # the engine's code loaded
        n = 300_000
        scene = slivers(n)
        res = {}
        # control first: the whole mesh as one piece, the float64 setup as one whole-array pass
        for name, chunk in (("one piece", 1 << 40), ("pieces", E.TRIANGLE_CHUNK)):
            E.TRIANGLE_CHUNK = chunk
            before = rss_mb()
            open("/proc/self/clear_refs", "w").write("5")      # the peak RSS (VmHWM) counts from here
            img = r.render(scene, engine="scanline")
            hwm = [int(l.split()[1]) for l in open("/proc/self/status") if l.startswith("VmHWM")][0]
            res[name] = {"bytes_per_triangle": (hwm / 1024 - before) * 2**20 / n, "covered": float(img[..., 3].sum())}
        print(json.dumps(res))
    """, tmp_path, mem=2 * GIB, timeout=120, defs=SLIVERS)
    assert out["pieces"]["covered"] == out["one piece"]["covered"] > 1000, out
    # the frame the raster reads is ~200 B a kept triangle (corners, planes, constants), held
    # once more while the pieces are joined; one whole-array pass peaked at ~900 B
    assert out["one piece"]["bytes_per_triangle"] > 700, out
    assert out["pieces"]["bytes_per_triangle"] < 560, out



# --- 8: screen coordinates past int64 near the near plane ---------------------------------------

def _reaching(reach: float, fov_y: float, depth: float):
    """A triangle with a corner `reach` to the side at `depth` (-3e-5: just in front of the
    camera, near 2e-5; +1: behind it, so the near plane clips it) and its far edge crossing
    the middle of the view: a span from that edge runs to about reach / 3e-5 times the focal
    length in pixels (9e19 px at reach 1e8, fov_y 1e-4; int64 ends at 9.2e18)."""
    x0 = -1.0 + 3e-7   # the view's middle, just right of the edge x = -1 (off the pixel centres)
    v = np.array([[reach, 0.0, depth], [-1.0, -1.0, -10.0], [-1.0, 1.0, -10.0]])
    mesh = pa.Mesh(v, np.array([[0, 2, 1]]), normals=np.tile([0.0, 0.0, 1.0], (3, 1)))
    return pa.Scene(mesh=mesh, lights=[pa.DirectionalLight(direction=(0.2, -0.1, -1.0))],
                    camera=pa.Camera(position=(x0, 0.0, 0.0), target=(x0, 0.0, -1.0), fov_y=fov_y, near=2e-5,
                                     width=64, height=48))


def _ray_cast_coverage(scene):
    """Pixel centres whose ray hits the triangle beyond the near plane, float64 (a 3x3 solve per
    pixel): independent of both rasterizers; the camera maths (the inverse view-projection)
    is the one they share."""
    from pyrender_app.scene.camera import view_projection

    cam = scene.camera
    W, H = cam.width, cam.height
    inv = np.linalg.inv(view_projection(cam))
    j, i = np.mgrid[0:H, 0:W]
    ndc = np.stack([2 * (i + 0.5) / W - 1, 1 - 2 * (j + 0.5) / H, -np.ones((H, W)), np.ones((H, W))], -1)
    p = ndc @ inv.T
    d = p[..., :3] / p[..., 3:4]                     # camera-relative points on the near plane
    A, B, C = scene.mesh.positions[scene.mesh.faces[0]] - np.asarray(cam.position)
    M = np.stack([np.broadcast_to(B - A, d.shape), np.broadcast_to(C - A, d.shape), -d], -1)
    u, v, t = np.moveaxis(np.linalg.solve(M, np.broadcast_to(-A, d.shape)[..., None])[..., 0], -1, 0)
    return (u >= 0) & (v >= 0) & (u + v <= 1) & (t >= 1)


SILHOUETTE = 48   # pixels: one column of the 48-row view, the far edge's rounding either way


@pytest.mark.parametrize("depth", [-3e-5, 1.0], ids=["just in front", "crossing near"])
def test_a_corner_far_to_the_side_near_the_camera_draws_as_gl_and_a_ray_cast(depth):
    expect = {reach: _ray_cast_coverage(_reaching(reach, 45.0, depth)) for reach in (10.0, 1e8)}
    with pa.OffscreenRenderer() as r:
        for reach, want in expect.items():            # up to 2e14 px off screen at 45 degrees
            assert want.sum() > 200, reach
            for engine in ("gl", "scanline"):
                got = r.render(_reaching(reach, 45.0, depth), engine=engine)[..., 3] > 0.5
                assert (got != want).sum() <= SILHOUETTE, (reach, engine, (got != want).sum())


@pytest.mark.parametrize("depth", [-3e-5, 1.0], ids=["just in front", "crossing near"])
def test_the_narrowest_view_with_a_corner_past_int64_is_drawn(tmp_path, depth):
    import inspect

    out = script(f"""
        from pyrender_app.constants import MIN_FOV_Y
        res = {{}}
        with pa.OffscreenRenderer() as r:
            for reach in (10.0, 1e8):    # control first: 9e12 px, within int64; then 9e19 px
                scene = _reaching(reach, MIN_FOV_Y, {depth!r})
                got = r.render(scene, engine="scanline")[..., 3] > 0.5
                want = _ray_cast_coverage(scene)
                res[str(reach)] = [int(want.sum()), int((got != want).sum())]
        print(json.dumps(res))
    """, tmp_path, mem=3 * GIB, timeout=300, defs=inspect.getsource(_reaching) + inspect.getsource(_ray_cast_coverage))
    # the far edge splits the view; llvmpipe draws nothing of it at this fov (not the engine tested)
    for reach, (want, wrong) in out.items():
        assert 0.3 * 64 * 48 < want < 0.7 * 64 * 48 and wrong <= SILHOUETTE, out
