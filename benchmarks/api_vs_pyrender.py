"""The Python API against pyrender, per frame, side by side.

    .venv/bin/python benchmarks/api_vs_pyrender.py --pyrender-python /tmp/pyrender-venv/bin/python \
        [--write-docs]

One `pa.OffscreenRenderer` renders spot.obj (5856 triangles) at 320x240 with
phong under one directional light, the camera framed by `[camera] frame`;
pyrender 0.1.45's `OffscreenRenderer.render` renders the same mesh from the same
camera pose under the same light (its defaults: 4x MSAA, RGB8 + depth
readback). Each runs in its own persistent worker process (as
benchmarks/core.py: pyrender lives in a separate venv, PYOPENGL_PLATFORM=egl),
warmed up, then timed in interleaved rounds of --frames frames, alternating
which goes first; each frame is render + readback (both wait for the GL), with
time.perf_counter. Reported: median and min-max ms/frame, the ratio of medians
and the per-round ratio (median, min, max).
"""

from __future__ import annotations

import argparse
import datetime
import json
import os
import statistics
import sys
import tempfile
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from core import PYRENDER_LOOK_AT, Worker, fmt, machine, write_block, spread  # noqa: E402  (benchmarks/ is not a package)

SPOT = Path(__file__).resolve().parents[1] / "tests" / "meshes" / "spot.obj"   # the test suite's real mesh
W, H = 320, 240
SECTION = "## Python API against pyrender"
START, END = "<!-- api numbers: benchmarks/api_vs_pyrender.py -->", "<!-- end of api numbers -->"

SCENE = """
[mesh]
path = "{mesh}"
normals = "smooth"
[[lights]]
type = "directional"
direction = {forward}
[camera]
frame = true
position = [1.0, 0.4, 2.0]
width = {w}
height = {h}
"""

OURS = r"""
import json, sys, time
import pyrender_app as pa
from pyrender_app.gl.platforms import renderer_string
scene = pa.load_scene(sys.argv[1])
r = pa.OffscreenRenderer()
img = r.render(scene, method="phong")          # warm-up: context, program, upload
cam = scene.camera
print(json.dumps({"renderer": renderer_string(r.renderer.ctx), "covered": int(img[..., 3].sum()),
                  "triangles": len(scene.mesh.faces), "eye": cam.position, "target": cam.target,
                  "up": cam.up, "near": cam.near, "far": cam.far}), flush=True)
for line in sys.stdin:
    times = []
    for _ in range(int(line)):
        t = time.perf_counter()
        img = r.render(scene, method="phong")  # uniforms + draw + float32 RGBA readback
        times.append(1000 * (time.perf_counter() - t))
    print(json.dumps(times), flush=True)
"""

PYRENDER = r"""
import os
os.environ.setdefault("PYOPENGL_PLATFORM", "egl")
import json, sys, time
import numpy as np
import trimesh
import pyrender
w, h = int(sys.argv[2]), int(sys.argv[3])
cam = json.loads(sys.argv[4])
tm = trimesh.load(sys.argv[1], force="mesh", process=False)
# LOOK_AT
scene = pyrender.Scene(ambient_light=[0.05, 0.05, 0.05], bg_color=[0, 0, 0, 0])
scene.add(pyrender.Mesh.from_trimesh(tm, smooth=True))
pose = look_at(cam["eye"], cam["target"], cam["up"])
scene.add(pyrender.PerspectiveCamera(yfov=np.radians(45.0), aspectRatio=w / h, znear=cam["near"],
                                     zfar=cam["far"]), pose=pose)
scene.add(pyrender.DirectionalLight(color=np.ones(3), intensity=1.0), pose=pose)  # travels along -back
r = pyrender.OffscreenRenderer(w, h)
color, depth = r.render(scene)             # warm-up
from OpenGL import GL
print(json.dumps({"renderer": GL.glGetString(GL.GL_RENDERER).decode(), "covered": int((depth > 0).sum()),
                  "triangles": len(tm.faces), "pyrender": pyrender.__version__}), flush=True)
for line in sys.stdin:
    times = []
    for _ in range(int(line)):
        t = time.perf_counter()
        color, depth = r.render(scene)     # draw + RGB8 and depth readback
        times.append(1000 * (time.perf_counter() - t))
    print(json.dumps(times), flush=True)
"""


def measure(rounds: int, frames: int, pyrender_python: str, tmp: Path) -> dict:
    scene = tmp / "spot.toml"
    # the light travels along the framed camera's view direction (both renderers: from the eye)
    forward = [-1.0, -0.4, -2.0]
    scene.write_text(SCENE.format(mesh=SPOT, forward=forward, w=W, h=H))
    ours = Worker([sys.executable, "-c", OURS, str(scene)])
    script = PYRENDER.replace("# LOOK_AT", PYRENDER_LOOK_AT)
    theirs = Worker([pyrender_python, "-c", script, str(SPOT), str(W), str(H), json.dumps(ours.info)],
                    {"PYOPENGL_PLATFORM": "egl", "PYTHONPATH": ""})
    workers = {"pa.OffscreenRenderer": ours, "pyrender 0.1.45": theirs}
    times = {k: [] for k in workers}
    ratios = []
    for i in range(rounds):
        this = {}
        for name in (list(workers) if i % 2 == 0 else list(workers)[::-1]):   # alternate who goes first
            this[name] = workers[name].frames(frames)
            times[name].extend(this[name])
        ratios.append(statistics.median(this["pyrender 0.1.45"]) / statistics.median(this["pa.OffscreenRenderer"]))
    for w in workers.values():
        w.close()
    return {"times": {k: spread(v) for k, v in times.items()}, "ratio": spread(ratios),
            "info": {k: w.info for k, w in workers.items()}}


def report(res: dict) -> str:
    t, info = res["times"], res["info"]
    ours, theirs = t["pa.OffscreenRenderer"], t["pyrender 0.1.45"]
    return "\n".join([
        f"Measured {res['date']} with `benchmarks/api_vs_pyrender.py` on {res['machine']};",
        f"renderer `{info['pa.OffscreenRenderer']['renderer']}` (pyrender's: "
        f"`{info['pyrender 0.1.45']['renderer']}`); load average before: {res['load']}.",
        f"spot.obj ({info['pa.OffscreenRenderer']['triangles']} triangles), {W}x{H}, one directional light, "
        f"camera framed by `[camera] frame`; {res['rounds']} interleaved rounds of {res['frames']} frames.",
        "",
        "| what | goal | measured (median, min-max) |",
        "| --- | --- | --- |",
        f"| `pa.OffscreenRenderer.render`, phong, float32 RGBA readback | | {fmt(ours, 'ms/frame', 2)} |",
        f"| pyrender `OffscreenRenderer.render`, RGB8 + depth readback | | {fmt(theirs, 'ms/frame', 2)} |",
        f"| speed-up, ratio of medians | >= 2x | {theirs['median'] / ours['median']:.1f}x |",
        f"| speed-up, per interleaved round | >= 2x | {fmt(res['ratio'], 'x', 2)} |",
        "",
        f"Covered pixels: ours {info['pa.OffscreenRenderer']['covered']}, "
        f"pyrender {info['pyrender 0.1.45']['covered']} (its 4x MSAA counts partly covered edge pixels).",
    ])


def write_docs(text: str) -> None:
    write_block(SECTION, START, END, text)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--pyrender-python", required=True, help="python of a venv with pyrender==0.1.45")
    ap.add_argument("--rounds", type=int, default=10, help="interleaved rounds (default 10)")
    ap.add_argument("--frames", type=int, default=30, help="frames per worker per round (default 30)")
    ap.add_argument("--write-docs", action="store_true", help="replace the numbers in docs/benchmarks.md")
    args = ap.parse_args(argv)
    if not SPOT.exists():
        raise SystemExit(f"{SPOT}: not found (the benchmark mesh)")
    load = " ".join(open("/proc/loadavg").read().split()[:3]) if os.path.exists("/proc/loadavg") else "?"
    with tempfile.TemporaryDirectory() as d:
        res = measure(args.rounds, args.frames, args.pyrender_python, Path(d))
    res.update(date=datetime.date.today().isoformat(), machine=machine(), rounds=args.rounds, frames=args.frames,
               load=load)
    text = report(res)
    print(text)
    if args.write_docs:
        write_docs(text)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
