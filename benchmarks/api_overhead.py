"""The Python API's per-call cost against a bare moderngl program drawing the same triangles.

    .venv/bin/python benchmarks/api_overhead.py [--rounds 15 --frames 40] [--write-docs]

One process, one GL context. "api" is `pa.OffscreenRenderer.render(scene,
method="phong")`, the whole call: argument checks, uniforms, draw, float32 RGBA
readback with row 0 at the top; "frame" is `OffscreenRenderer.frame(scene, options)`,
the engine interface's call with the Options checked once outside the loop. "bare" is what a hand-written moderngl program
does for the same picture: the same compiled GLSL (the renderer's own program
source for this scene, compiled again as its own program), the same vertex
buffers, uniforms set once outside the loop, and per frame only clear + draw +
`read_into` a float32 (H, W, 4) array, row order as GL gives it. Both wait for
the GL (the readback). Timed with time.perf_counter, warmed up, in interleaved
rounds, the order rotated each round; reported: the medians and the per-round
ratio api / bare (median, min, max), at 320x240 and 1920x1080, spot.obj (5856
triangles), one directional light.
"""

from __future__ import annotations

import statistics
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
sys.path.insert(0, str(Path(__file__).resolve().parent.parent))
from api_vs_pyrender import SCENE, SPOT  # noqa: E402  (the same scene as the pyrender comparison)
from core import fmt, publish, rounds_args, spread  # noqa: E402

import moderngl  # noqa: E402

import pyrender_app as pa  # noqa: E402
from pyrender_app.scene.camera import view_projection  # noqa: E402
from pyrender_app.scene.depth import fitted_camera  # noqa: E402
from pyrender_app.shading.options import Options  # noqa: E402
from pyrender_app.gl.platforms import renderer_string  # noqa: E402
from pyrender_app.gl.program import describe  # noqa: E402
from pyrender_app.gl.renderer import set_uniforms  # noqa: E402
from pyrender_app.gl.shaders import sources  # noqa: E402
from pyrender_app.interleave import rotated  # noqa: E402

SIZES = ((320, 240), (1920, 1080))
SECTION = "## Per-call cost against a bare moderngl program"
START, END = "<!-- overhead numbers: benchmarks/api_overhead.py -->", "<!-- end of overhead numbers -->"
FORWARD = [-1.0, -0.4, -2.0]   # the light travels along the framed camera's view direction


class Bare:
    """The same triangles and lighting through moderngl alone."""

    def __init__(self, r: pa.OffscreenRenderer, scene):
        gl = r.renderer
        ctx = self.ctx = gl.ctx
        unit = r.engine("gl").unit(scene)[0]   # the scene as the GL engine draws it
        d = describe(unit, Options("phong"))
        src = sources(d.defines, d.vertex, d.fragment, d.chunks)
        self.prog = ctx.program(vertex_shader=src[0], fragment_shader=src[1])
        # GL's own orientation, as a hand-written program has it (the renderer's may differ):
        # the plain look-at and projection, counter-clockwise front faces
        proj = view_projection(fitted_camera(unit, strict=False)).T.astype("f4")
        set_uniforms(self.prog, {**d.uniforms, "u_view_proj": proj})
        geo = gl._geometry
        names = [a for a in ("a_position", "a_normal") if a in self.prog]
        self.vao = ctx.vertex_array(self.prog, [(geo.vertex_buffer(a), "3f", a) for a in names],
                                    index_buffer=geo.index_buffer(), index_element_size=4)
        w, h = self.size = scene.camera.width, scene.camera.height
        self.fbo = ctx.framebuffer([ctx.renderbuffer((w, h), 4, dtype="f4")], ctx.depth_renderbuffer((w, h)))

    def render(self) -> np.ndarray:
        ctx = self.ctx
        self.fbo.use()
        ctx.enable(moderngl.DEPTH_TEST | moderngl.CULL_FACE)
        ctx.front_face = "ccw"   # the renderer, interleaved, leaves its own (clockwise: mirrored y)
        self.fbo.clear(0.0, 0.0, 0.0, 0.0, depth=1.0)
        self.vao.render(moderngl.TRIANGLES)
        out = np.empty((self.size[1], self.size[0], 4), np.float32)
        self.fbo.read_into(out, components=4, dtype="f4")
        return out


def measure(w: int, h: int, rounds: int, frames: int, tmp: Path) -> dict:
    path = tmp / f"spot-{w}x{h}.toml"
    path.write_text(SCENE.format(mesh=SPOT, forward=FORWARD, w=w, h=h))
    scene = pa.load_scene(path)
    r = pa.OffscreenRenderer()
    ours = r.render(scene, method="phong")
    bare = Bare(r, scene)
    theirs = bare.render()
    # the same picture: the bare program's rows are GL's (bottom first). Mirrored, the
    # rasterizer interpolates from the other side: values agree to float32 rounding (< 1e-4)
    theirs = theirs[::-1]
    same_cover = np.mean((ours[..., 3] > 0.5) == (theirs[..., 3] > 0.5))
    both = (ours[..., 3] > 0.5) & (theirs[..., 3] > 0.5)
    assert same_cover > 0.999 and np.abs(ours - theirs)[both].max() < 1e-4, "the bare program draws another picture"
    options = Options("phong").validate()
    runs = {"api": lambda: r.render(scene, method="phong"), "bare": bare.render,
            "frame": lambda: r.frame(scene, options)}
    for f in runs.values():
        for _ in range(5):
            f()
    times = {k: [] for k in runs}
    cpu = {k: [] for k in runs}   # the calling thread's CPU time a call (llvmpipe rasterizes in its own threads)
    ratios, frame_ratios = [], []
    order = list(runs)
    for i in range(rounds):
        this = {}
        for name in rotated(order, i):   # each goes first in turn
            ts = []
            c = time.thread_time()
            for _ in range(frames):
                t = time.perf_counter()
                runs[name]()
                ts.append(1000 * (time.perf_counter() - t))
            cpu[name].append(1e6 * (time.thread_time() - c) / frames)
            this[name] = statistics.median(ts)
            times[name].extend(ts)
        ratios.append(this["api"] / this["bare"])
        frame_ratios.append(this["frame"] / this["bare"])
    info = {"renderer": renderer_string(r.renderer.ctx), "triangles": len(scene.mesh.faces)}
    r.release()
    over = {k: [a - b for a, b in zip(cpu[k], cpu["bare"])] for k in ("api", "frame")}   # same round
    return {"times": {k: spread(v) for k, v in times.items()}, "ratio": spread(ratios),
            "frame_ratio": spread(frame_ratios), "cpu_over_bare_us": {k: spread(v) for k, v in over.items()},
            "info": info}


def report(res: dict) -> str:
    lines = [f"Measured {res['date']} with `benchmarks/api_overhead.py` on {res['machine']};",
             f"renderer `{res['renderer']}`; load average before: {res['load']} (a shared, busy machine:",
             "the per-round ratio, both measured side by side, is what counts).",
             f"spot.obj ({res['triangles']} triangles), phong, one directional light, `[camera] frame`; "
             f"{res['rounds']} interleaved rounds of {res['frames']} calls.", "",
             "| size | `pa.OffscreenRenderer.render` | `.frame` (Options made once) | bare moderngl "
             "| render / bare, per round | frame / bare, per round | goal |",
             "| --- | --- | --- | --- | --- | --- | --- |"]
    for size, m in res["sizes"].items():
        lines.append(f"| {size} | {fmt(m['times']['api'], 'ms', 3)} | {fmt(m['times']['frame'], 'ms', 3)} | "
                     f"{fmt(m['times']['bare'], 'ms', 3)} | {fmt(m['ratio'], 'x', 3)} | "
                     f"{fmt(m['frame_ratio'], 'x', 3)} | <= 1.1x |")
    lines += ["", "The calling thread's CPU time a call beyond the bare program's, per round (the Python and",
              "the GL state the call adds; llvmpipe rasterizes in threads of its own, so this is the part",
              "of the cost the machine's load does not inflate much):", "",
              "| size | render - bare | frame - bare |", "| --- | --- | --- |"]
    for size, m in res["sizes"].items():
        o = m["cpu_over_bare_us"]
        lines.append(f"| {size} | {fmt(o['api'], 'us', 0)} | {fmt(o['frame'], 'us', 0)} |")
    return "\n".join(lines)


def main(argv=None) -> int:
    import tempfile

    a, res = rounds_args(__doc__, 40, argv)
    res["sizes"] = {}
    with tempfile.TemporaryDirectory() as tmp:
        for w, h in SIZES:
            m = res["sizes"][f"{w}x{h}"] = measure(w, h, a.rounds, a.frames if w < 1000 else max(a.frames // 8, 3),
                                                   Path(tmp))
            res["renderer"], res["triangles"] = m["info"]["renderer"], m["info"]["triangles"]
    return publish(report(res), a.write_docs, SECTION, START, END)


if __name__ == "__main__":
    raise SystemExit(main())
