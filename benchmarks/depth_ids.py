"""Colour + depth + ids from one GL draw against colour alone, per call at 640x480.

    .venv/bin/python benchmarks/depth_ids.py [--rounds 15] [--frames 20] [--write-docs]

One `pa.OffscreenRenderer` renders spot.obj (the test suite's real mesh, framed by `[camera] frame`)
with phong under one directional light, four ways, interleaved round by round
(pyrender_app/interleave.py: every variant once a round, the order rotated), warmed up:
`render()` (colour), `render(depth=True)`, `render(depth=True, ids=True)` (the second
colour attachment of the same draw, glsl/main.frag), and the depth path before it (the
colour draw, then the depth buffer read and inverted through near/far in float64:
Renderer.read_depth). Each call waits for the GL (its readback) and is timed with
time.perf_counter. Reported: median and min-max ms per call, and each variant's per-round
ratio to colour alone (the figure to quote on a shared machine).
"""

from __future__ import annotations

import statistics
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from api_vs_pyrender import SCENE, SPOT  # noqa: E402  (the same scene as the pyrender comparison)
from core import fmt, publish, rounds_args, spread  # noqa: E402

import pyrender_app as pa  # noqa: E402
from pyrender_app.gl.platforms import renderer_string  # noqa: E402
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

    calls = {"colour": lambda: r.render(scene),
             "depth": lambda: r.render(scene, depth=True),
             "depth + ids": lambda: r.render(scene, depth=True, ids=True),
             "depth buffer (before)": depth_buffer}
    _, z, ids = calls["depth + ids"]()
    _, z_before = depth_buffer()
    both = (ids >= 0) & (z_before < float("inf"))
    assert (ids >= 0).sum() > 0.1 * W * H and abs(z - z_before)[both].max() < 1e-3 * z[both].max(), \
        "the two depth paths disagree"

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
    r.release()
    return {"times": {k: spread([x for s in v for x in s]) for k, v in samples.items()}, "ratios": ratios,
            "info": info}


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
    return "\n".join(lines)


def main(argv=None) -> int:
    a, res = rounds_args(__doc__, 20, argv)
    with tempfile.TemporaryDirectory() as tmp:
        res["m"] = measure(a.rounds, a.frames, Path(tmp))
    return publish(report(res), a.write_docs, SECTION, START, END)


if __name__ == "__main__":
    raise SystemExit(main())
