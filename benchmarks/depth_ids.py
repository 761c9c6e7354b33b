"""Colour + depth + ids from one GL draw against colour alone, per call at 640x480.

    .venv/bin/python benchmarks/depth_ids.py [--rounds 15] [--frames 20] [--write-docs]

One `pa.OffscreenRenderer` renders spot.obj (the test suite's real mesh, framed by `[camera] frame`)
with phong under one directional light, four ways, interleaved round by round
(pyrender_app/interleave.py: every variant once a round, the order rotated), warmed up:
`render()` (colour), `render(depth=True)` (the distance in the colour target's alpha),
`render(depth=True, ids=True)` (and the ids in a second target of the same draw,
glsl/main.frag: R8 unorm for this one-object scene, program.id_target), and the renderer's own
depth + ids call with that R8 target and with the R32F one the ids had before (the same program
but for its ID_SCALE), and the depth path before them (the colour draw, then the depth buffer
read and inverted through near/far in float64: Renderer.read_depth). Each call waits for the GL
(its readback) and is timed with time.perf_counter. Reported: median and min-max ms per call,
and each variant's per-round ratio to colour alone (the figure to quote on a shared machine).

Then where the time goes, stage by stage on the same renderer, each stage ended by
ctx.finish(), interleaved the same way: the draw (clear + draw) of each program into its
target (the ids into R8, and into R32F as before), the colour readback, the ids readbacks, the
depth's two passes over the alpha and the ids' conversions, and, for scale, the draw into a
target with one float32 attachment more and two more (the three targets depth and ids had
before).
"""

from __future__ import annotations

import statistics
import sys
from dataclasses import replace
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from api_vs_pyrender import SCENE, SPOT  # noqa: E402  (the same scene as the pyrender comparison)
from core import fmt, publish, rounds_args, spread  # noqa: E402

import moderngl  # noqa: E402
import numpy as np  # noqa: E402

import pyrender_app as pa  # noqa: E402
from pyrender_app.gl.platforms import renderer_string  # noqa: E402
from pyrender_app.gl.program import ID_TARGETS, describe, id_target  # noqa: E402
from pyrender_app.interleave import interleave  # noqa: E402
from pyrender_app.shading.options import Options  # noqa: E402

W, H = 640, 480
SECTION = "## Depth and ids from the same draw"
START, END = "<!-- depth-ids numbers: benchmarks/depth_ids.py -->", "<!-- end of depth-ids numbers -->"
FORWARD = [-1.0, -0.4, -2.0]   # the light travels along the framed camera's view direction
GOAL = {"depth + ids": "<= 1.25x"}


def measure(rounds: int, frames: int, tmp: Path) -> dict:
    path = tmp / "spot.toml"
    path.write_text(SCENE.format(mesh=SPOT.as_posix(), forward=FORWARD, w=W, h=H))
    scene = pa.load_scene(path)
    r = pa.OffscreenRenderer()
    unit = r.unit_scene(scene)

    def depth_buffer():   # before: colour draw, then the depth buffer read and inverted
        with r.gl() as gl:
            gl.draw_scene(unit, Options("phong"))
            return gl.read(), gl.read_depth(unit)

    layouts = {t: formatted(unit, t) for t in (id_target(unit), ID_TARGETS[-1])}

    def renderer_ids(target):   # the renderer's own draw + readback, no API layer
        def call():
            with r.gl() as gl:
                _, vao = gl._prepare(unit, layouts[target])
                gl.draw(vao, target)
                return gl.read_frame(True, True)
        return call

    calls = {"colour": lambda: r.render(scene),
             "depth": lambda: r.render(scene, depth=True),
             "depth + ids": lambda: r.render(scene, depth=True, ids=True),
             "renderer: depth + ids, R8 ids": renderer_ids(id_target(unit)),
             "renderer: depth + ids, R32F ids (before)": renderer_ids(ID_TARGETS[-1]),
             "depth buffer (before)": depth_buffer}
    _, z, ids = calls["depth + ids"]()
    _, z_before = depth_buffer()
    both = (ids >= 0) & (z_before < float("inf"))
    assert (ids >= 0).sum() > 0.1 * W * H and abs(z[both] - z_before[both]).max() < 1e-3 * z[both].max(), \
        "the two depth paths disagree"
    assert id_target(unit).dtype == "f1" and all(np.array_equal(calls[k]()[2], ids) for k in calls if "ids," in k), \
        "the ids layouts disagree"

    def sample(name):
        ts = []
        for _ in range(frames):
            t = time.perf_counter()
            calls[name]()
            ts.append(1000 * (time.perf_counter() - t))
        return ts

    samples = interleave(list(calls), rounds, sample, warmup=1)
    ratios = {k: spread([statistics.median(a) / statistics.median(b) for a, b in zip(v, samples["colour"])])
              for k, v in samples.items() if k != "colour"}
    info = {"renderer": renderer_string(r.renderer.ctx), "triangles": len(scene.mesh.faces),
            "covered": int((ids >= 0).sum())}
    with r.gl() as gl:
        steps = stage_samples(gl, unit, rounds, frames)
    r.release()
    return {"times": {k: spread([x for s in v for x in s]) for k, v in samples.items()}, "ratios": ratios,
            "info": info, "stages": {k: spread([x for s in v for x in s]) for k, v in steps.items()}}


def formatted(unit, target):
    """The depth + ids program of `unit` writing its ids for `target` (program.IdTarget)."""
    p = describe(unit, Options("phong"), depth=True, ids=True)
    return replace(p, defines={**p.defines, "ID_SCALE": target.scale})


def stage_samples(gl, unit, rounds: int, frames: int) -> dict:
    """ms of each stage of a call, ended by ctx.finish() (module docstring)."""
    ctx, o = gl.ctx, Options("phong")
    for depth, ids in ((False, False), (True, False), (True, True)):   # every program compiled, warm
        gl.draw_scene(unit, o, depth=depth, ids=ids)
        gl.read_frame(depth, ids)
    rgba = gl.read()
    alpha, z, obj = rgba[..., 3], np.empty((H, W), np.float32), np.empty((H, W), np.int32)
    r8, r32f = id_target(unit), ID_TARGETS[-1]
    raw8, before = np.empty((H, W), np.uint8), formatted(unit, r32f)
    gl.draw(gl._prepare(unit, before)[1], r32f)   # the R32F target made and its program compiled
    fbo8, fbo32 = gl.id_fbos[r8][0], gl.id_fbos[r32f][0]
    scale = np.float32(gl.prepare(unit, o, depth=True)[0]["u_depth_scale"].value)
    _, vao = gl.prepare(unit, o)
    # for scale: the colour program into targets with 1 and 2 float32 attachments more
    more = {n: gl.objects.make("framebuffer", color_attachments=[gl._color] + [
        gl.objects.make("renderbuffer", (W, H), components=1, dtype="f4") for _ in range(n)],
        depth_attachment=gl._depth) for n in (1, 2)}

    def draw_into(fbo):
        gl._begin(fbo)
        vao.render(moderngl.TRIANGLES, vertices=gl.vertex_count)

    stages = {"draw: colour": lambda: gl.draw_scene(unit, o),
              "draw: depth (alpha)": lambda: gl.draw_scene(unit, o, depth=True),
              "draw: depth + ids (R8 ids target)": lambda: gl.draw_scene(unit, o, depth=True, ids=True),
              "draw: depth + ids (R32F ids target, before)": lambda: gl.draw(gl._prepare(unit, before)[1], r32f),
              "draw: colour program, 1 target more": lambda: draw_into(more[1]),
              "draw: colour program, 2 targets more": lambda: draw_into(more[2]),
              "read colour (4.9 MB, fresh array)": gl.read,
              "read ids R8 (0.3 MB, preallocated)": lambda: fbo8.read_into(raw8, components=1, attachment=1,
                                                                           dtype=r8.dtype),
              "read ids R32F (1.2 MB, preallocated, before)": lambda: fbo32.read_into(obj, components=1,
                                                                                      attachment=1, dtype="f4"),
              "depth: s / alpha (strided)": lambda: np.divide(scale, alpha, out=z),
              "depth: ceil(alpha) (strided)": lambda: np.ceil(alpha, out=alpha),
              "ids: uint8 -> int32 - 1 (fresh array)": lambda: np.subtract(raw8, 1, dtype=np.int32, casting="unsafe"),
              "ids: float -> int - 1 (in place, before)": lambda: np.subtract(obj.view(np.float32), 1.0, out=obj,
                                                                              casting="unsafe")}

    def sample(name):
        ts = []
        for _ in range(frames):
            t = time.perf_counter()
            stages[name]()
            ctx.finish()
            ts.append(1000 * (time.perf_counter() - t))
        return ts

    with np.errstate(divide="ignore", invalid="ignore"):   # the in-place stages repeat on their own output
        return interleave(list(stages), rounds, sample, warmup=1)


def report(res: dict) -> str:
    m = res["m"]
    lines = [f"Measured {res['date']} with `benchmarks/depth_ids.py` on {res['machine']};",
             f"renderer `{m['info']['renderer']}`; load average before: {res['load']} (a shared machine: the",
             "per-round ratio, every variant measured side by side, is what counts).",
             f"spot.obj ({m['info']['triangles']} triangles, {m['info']['covered']} pixels covered), {W}x{H}, phong, "
             f"one directional light, `[camera] frame`; {res['rounds']} interleaved rounds of {res['frames']} calls.",
             "", "| call | ms per call (median, min-max) | / colour, per round | goal |", "| --- | --- | --- | --- |"]
    for name, t in m["times"].items():
        ratio = "1" if name == "colour" else fmt(m["ratios"][name], "x", 2)
        lines.append(f"| {name} | {fmt(t, 'ms', 2)} | {ratio} | {GOAL.get(name, '')} |")
    lines += ["", "Stage by stage (each ended by ctx.finish()), the same rounds and calls:", "",
              "| stage | ms (median, min-max) |", "| --- | --- |"]
    lines += [f"| {name} | {fmt(t, 'ms', 3)} |" for name, t in m["stages"].items()]
    return "\n".join(lines)


def main(argv=None) -> int:
    a, res = rounds_args(__doc__, 20, argv)
    with tempfile.TemporaryDirectory() as tmp:
        res["m"] = measure(a.rounds, a.frames, Path(tmp))
    return publish(report(res), a.write_docs, SECTION, START, END)


if __name__ == "__main__":
    raise SystemExit(main())
