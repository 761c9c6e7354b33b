"""The scan-line engine against the GL engine on the same machine, side by side.

    .venv/bin/python benchmarks/scanline_vs_gl.py [--rounds 11] [--methods phong,...] [--start] [--memory]

A 1920x1080 frame of assets/bench_fullscreen.toml (every pixel shaded once).
Per round, in alternating order: the GL engine draws `frames` frames and
finishes (ctx.finish(); timed with perf_counter, as `bench`), then once more
with the float32 readback; the scan-line engine renders `frames` frames into a
float array (its output; no readback exists). Medians with min-max, and the
median of the per-round ratio scanline / GL. `--start`: cold (empty numba
cache) and warm start of a fresh process rendering one frame. `--memory`:
peak RSS of a fresh process rendering the frame with each engine.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(REPO))
SCENE = REPO / "assets" / "bench_fullscreen.toml"

CHILD = """
import resource, sys, time
t0 = time.perf_counter()
from pyrender_app.scene.scene import load_scene
scene = load_scene({scene!r}).with_size({w}, {h})
engine = {engine!r}
if engine == "gl":
    from pyrender_app.gl.platforms import create_context
    from pyrender_app.gl.renderer import Renderer
    from pyrender_app.shading.options import Options
    img = Renderer(create_context()).render(scene, Options({method!r}))
else:
    from pyrender_app import scanline
    from pyrender_app.shading.options import Options
    img = scanline.render(scene, Options({method!r}, engine="scanline"))
t1 = time.perf_counter()
print(t1 - t0, resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024, "numba" in sys.modules)
"""


def child(engine, method, w, h, env=None):
    code = CHILD.format(scene=str(SCENE), w=w, h=h, engine=engine, method=method)
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True,
                         cwd=REPO, env={**os.environ, **(env or {})})
    t, rss, numba = out.stdout.split()
    return float(t), float(rss), numba == "True"


def med(xs):
    return {"median": statistics.median(xs), "min": min(xs), "max": max(xs), "n": len(xs)}


def main(argv=None):
    ap = argparse.ArgumentParser()
    ap.add_argument("--rounds", type=int, default=11)
    ap.add_argument("--frames", type=int, default=3)
    ap.add_argument("--width", type=int, default=1920)
    ap.add_argument("--height", type=int, default=1080)
    ap.add_argument("--methods", default="phong")
    ap.add_argument("--precision", default="float32")
    ap.add_argument("--start", action="store_true")
    ap.add_argument("--memory", action="store_true")
    ap.add_argument("--json", type=Path)
    a = ap.parse_args(argv)
    memory = {}
    if a.memory:
        # first, while this process is small: Linux carries a parent's peak RSS into a
        # child's ru_maxrss across fork + exec
        _, rss_s, _ = child("scanline", "phong", a.width, a.height)
        _, rss_g, numba_in_gl = child("gl", "phong", a.width, a.height)
        memory = {"scanline": rss_s, "gl": rss_g, "gl_imports_numba": numba_in_gl}
        print(f"peak RSS: scanline {rss_s:.0f} MiB, GL {rss_g:.0f} MiB (GL process imported numba: {numba_in_gl})")

    from pyrender_app.shading.options import Options
    from pyrender_app.gl.platforms import create_context
    from pyrender_app.gl.renderer import Renderer
    from pyrender_app.scanline import engine as E
    from pyrender_app.scene.scene import load_scene

    scene = load_scene(SCENE).with_size(a.width, a.height)
    ctx = create_context()
    r = Renderer(ctx)
    report = {"machine": f"{platform.processor() or platform.machine()}, {os.cpu_count()} cores",
              "renderer": ctx.info["GL_RENDERER"], "numba_threads": E.numba_threads(),
              "size": [a.width, a.height], "precision": a.precision, "methods": {},
              "peak_rss_mib": memory}
    for method in a.methods.split(","):
        _, vao = r.prepare(scene, Options(method))
        frame = E.prepare(scene, Options(method, engine="scanline", precision=a.precision))
        E.run(frame)
        r.draw(vao)
        ctx.finish()
        gl, glr, sl, ratio = [], [], [], []
        for rnd in range(a.rounds + 1):
            def time_gl():
                ctx.finish()
                t0 = time.perf_counter()
                for _ in range(a.frames):
                    r.draw(vao)
                ctx.finish()
                t1 = time.perf_counter()
                r.draw(vao)
                r.read()
                return (t1 - t0) / a.frames, time.perf_counter() - t1

            def time_sl():
                t0 = time.perf_counter()
                for _ in range(a.frames):
                    E.run(frame)
                return (time.perf_counter() - t0) / a.frames

            if rnd % 2:
                s = time_sl()
                g, gr = time_gl()
            else:
                g, gr = time_gl()
                s = time_sl()
            if rnd == 0:
                continue                      # warm-up round
            gl.append(g * 1e3)
            glr.append(gr * 1e3)
            sl.append(s * 1e3)
            ratio.append(s / g)
        report["methods"][method] = {"gl_draw_ms": med(gl), "gl_draw_readback_ms": med(glr),
                                     "scanline_ms": med(sl), "scanline_over_gl": med(ratio)}
        m = report["methods"][method]
        print(f"{method}: GL {m['gl_draw_ms']['median']:.1f} ms (draw+finish; +readback "
              f"{m['gl_draw_readback_ms']['median']:.1f}), scanline {m['scanline_ms']['median']:.1f} ms "
              f"(min {m['scanline_ms']['min']:.1f}); scanline/GL per round {m['scanline_over_gl']['median']:.2f}x "
              f"(min {m['scanline_over_gl']['min']:.2f}, max {m['scanline_over_gl']['max']:.2f})")
    t = E.timings(scene, a.methods.split(","), Options(engine="scanline", precision=a.precision),
                  repeats=max(3, a.rounds // 2))
    report["inner_loop"] = t
    for mth, v in t.items():
        print(f"  {mth}: inner loop {v['ns_per_pixel']:.1f} ns/pixel, combine {v['combine_ns_per_pixel']:.1f} "
              f"ns/pixel, setup {v['setup_ns_per_span']:.0f} ns/span ({v['spans']} spans, {v['pixels']} px)")
    if a.start:
        with tempfile.TemporaryDirectory() as d:
            cold = child("scanline", "phong", a.width, a.height, {"NUMBA_CACHE_DIR": d})
            warm = [child("scanline", "phong", a.width, a.height, {"NUMBA_CACHE_DIR": d})[0] for _ in range(3)]
        gls = [child("gl", "phong", a.width, a.height)[0] for _ in range(3)]
        report["start_s"] = {"scanline_cold": cold[0], "scanline_warm": med(warm), "gl": med(gls)}
        print(f"start (fresh process, one {a.width}x{a.height} phong frame): scanline cold {cold[0]:.1f} s "
              f"(empty numba cache), warm {statistics.median(warm):.2f} s; GL {statistics.median(gls):.2f} s")
    if a.json:
        a.json.write_text(json.dumps(report, indent=1))


if __name__ == "__main__":
    main()
