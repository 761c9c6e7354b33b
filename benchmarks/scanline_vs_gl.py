"""The scan-line engine against the GL engine on the same machine, side by side.

    .venv/bin/python benchmarks/scanline_vs_gl.py [--sizes 960x540,1920x1080] [--rounds 9]
        [--methods phong,...] [--stages] [--start] [--memory]

Frames of assets/bench_fullscreen.toml (every pixel shaded once) at each size. A frame,
the same work on both sides: the scene is prepared once, outside the timed region (GL:
program, vertex buffers, framebuffer; scan-line: engine.prepare's screen-space triangles,
planes, bins and tables), and each timed frame draws the whole image into the engine's
own framebuffer, which stays allocated from frame to frame: GL clears its framebuffer,
draws and finishes (ctx.finish(), perf_counter, as `bench`); the scan-line engine's raster
writes every pixel of its float array and id buffer (engine.run with `target`: clear,
visibility, span setup, inner loops, pow and material). The GL readback of the float32
image is timed apart, after the frames (the scan-line image is in memory already).
Per round, in alternating order, each engine draws `frames` frames; medians with
min-max, and the median of the per-round ratio scanline / GL. `--stages`: the scan-line
frame split by raster mode (engine.timings). `--start`: cold (empty numba cache) and
warm start of a fresh process rendering one frame. `--memory`: peak RSS of a fresh
process rendering the frame with each engine.
"""

from __future__ import annotations

import argparse
import inspect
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


def _ns(v):
    return "n/a" if v is None else f"{v:.1f}"


def time_pair(r, ctx, E, scene, method, a) -> dict:
    """One method at one size: `rounds` rounds (after a warm-up round), GL and scan-line
    alternating which goes first; per round each draws `frames` frames into its framebuffer."""
    from pyrender_app.shading.options import Options
    _, vao = r.prepare(scene, Options(method))
    frame = E.prepare(scene, Options(method, engine="scanline", precision=a.precision))
    target = E.run(frame)                      # the scan-line framebuffer, drawn over each frame
    # an engine from before run() took a target allocates its arrays in every frame
    over = {"target": target} if "target" in inspect.signature(E.run).parameters else {}
    r.draw(vao)
    ctx.finish()
    gl, glr, sl, ratio = [], [], [], []

    def time_gl():
        ctx.finish()
        t0 = time.perf_counter()
        for _ in range(a.frames):
            r.draw(vao)
        ctx.finish()
        t1 = time.perf_counter()
        r.read()
        return (t1 - t0) / a.frames, time.perf_counter() - t1

    def time_sl():
        t0 = time.perf_counter()
        for _ in range(a.frames):
            E.run(frame, **over)
        return (time.perf_counter() - t0) / a.frames

    for rnd in range(a.rounds + 1):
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
    return {"gl_draw_ms": med(gl), "gl_readback_ms": med(glr), "scanline_ms": med(sl), "scanline_over_gl": med(ratio)}


def main(argv=None):
    ap = argparse.ArgumentParser()
    ap.add_argument("--rounds", type=int, default=9)
    ap.add_argument("--frames", type=int, default=2)
    ap.add_argument("--sizes", default="960x540,1920x1080", help="comma-separated WxH")
    ap.add_argument("--stages", action="store_true", help="the scan-line frame split by raster mode")
    ap.add_argument("--methods", default="phong")
    ap.add_argument("--precision", default="float32")
    ap.add_argument("--start", action="store_true")
    ap.add_argument("--memory", action="store_true")
    ap.add_argument("--json", type=Path)
    a = ap.parse_args(argv)
    sizes = [tuple(int(v) for v in wh.split("x")) for wh in a.sizes.split(",")]
    a.width, a.height = sizes[-1]                  # --start and --memory: the largest size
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

    report = {"machine": f"{platform.processor() or platform.machine()}, {os.cpu_count()} cores",
              "numba_threads": E.numba_threads(), "precision": a.precision, "sizes": {},
              "peak_rss_mib": memory, "loadavg_before": os.getloadavg()}
    ctx = create_context()
    r = Renderer(ctx)
    report["renderer"] = ctx.info["GL_RENDERER"]
    for w, h in sizes:
        scene = load_scene(SCENE).with_size(w, h)
        report["sizes"][f"{w}x{h}"] = per_size = {}
        for method in a.methods.split(","):
            per_size[method] = m = time_pair(r, ctx, E, scene, method, a)
            print(f"{w}x{h} {method}: GL {m['gl_draw_ms']['median']:.2f} ms (draw+finish; readback "
                  f"{m['gl_readback_ms']['median']:.2f} apart), scanline {m['scanline_ms']['median']:.2f} ms "
                  f"(min {m['scanline_ms']['min']:.2f}); scanline/GL per round {m['scanline_over_gl']['median']:.2f}x "
                  f"(min {m['scanline_over_gl']['min']:.2f}, max {m['scanline_over_gl']['max']:.2f})", flush=True)
        if a.stages:
            t = E.timings(scene, a.methods.split(","), Options(engine="scanline", precision=a.precision),
                          repeats=max(3, a.rounds // 2))
            per_size["stages"] = t
            for mth, v in t.items():
                print(f"  {mth}: frame {v['frame_ms']:.2f} ms; inner loop {_ns(v['ns_per_pixel'])} ns/pixel, "
                      f"combine {_ns(v['combine_ns_per_pixel'])} ns/pixel, setup {_ns(v['setup_ns_per_span'])} "
                      f"ns/span ({v['spans']} spans, {v['pixels']} px)")
    report["loadavg_after"] = os.getloadavg()
    print(f"load average before {report['loadavg_before'][0]:.2f}, after {report['loadavg_after'][0]:.2f}")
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
