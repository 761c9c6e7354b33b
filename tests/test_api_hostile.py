"""The Python API and the scan-line engine under load, faults and bad input.

As tests/test_hostile.py: each case that could hang or blow up runs in a
subprocess under a memory limit (RLIMIT_AS) and a timeout, and each starts
with a control (the good case, or the measurement shown able to see the fault).
"""

from __future__ import annotations

import json
import subprocess
import textwrap

import numpy as np
import pytest

from conftest import MINIMAL_SCENE, PYTHON, run_env
from test_hostile import GIB, _limits, one_line_error, run

import pyrender_app as pa
from pyrender_app.scene import parse_scene

PRELUDE = textwrap.dedent(f"""
    import json, sys, threading
    import numpy as np
    import pyrender_app as pa
    from pyrender_app.scene import parse_scene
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

def test_row1_renderers_made_and_closed_many_times_stay_flat(tmp_path):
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

def test_row3_a_renderer_works_from_any_thread(tmp_path):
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


def test_row14_the_callers_own_context_is_left_current_and_untouched(tmp_path):
    out = script("""
        import moderngl
        from pyrender_app.platforms.current import egl_context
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


# --- 2: fork ---------------------------------------------------------------------------

def test_row2_fork_children_render_or_say_why_in_one_line(tmp_path):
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
