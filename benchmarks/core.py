"""Core renderer numbers: cold start, peak memory, ms/frame against pyrender.

    .venv/bin/python benchmarks/core.py                                  # table on stdout
    .venv/bin/python benchmarks/core.py --pyrender-python /tmp/pyrender-venv/bin/python \
        --write-docs                                                     # and docs/benchmarks.md

1. Cold wall time of `pyrender-app render assets/demo.toml` as a fresh process
   (median of --cold runs), with a per-stage breakdown from a child that runs
   the same steps (imports, scene, GL context, program, draw + readback, PNG).
2. Peak RSS of a 1920x1080 render of the demo: ru_maxrss of the child (os.wait4).
3. 1920x1080 render + readback ms/frame of trimesh's icosphere(subdivisions=3)
   under one directional light: ours (phong, float32 RGBA readback) and
   pyrender 0.1.45's OffscreenRenderer (its default: 4x MSAA, RGB8 + depth
   readback), each in its own persistent worker process, interleaved round by
   round in alternating order. pyrender lives in a separate venv
   (pip install pyrender==0.1.45; PYOPENGL_PLATFORM=egl); without
   --pyrender-python that column is reported as not measured.
"""

from __future__ import annotations

import argparse
import datetime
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
DOCS = REPO / "docs" / "benchmarks.md"
SECTION = "## Core renderer"
PLACEHOLDER = "<!-- core numbers: benchmarks/core.py -->"
APP = Path(sys.executable).with_name("pyrender-app")
W, H = 1920, 1080

# --- children ------------------------------------------------------------------

STAGES = r"""
import json, sys, time
t0 = time.perf_counter()
marks = {}
def mark(name):
    marks[name] = time.perf_counter()
import numpy
from pyrender_app import cli
from pyrender_app.shading.options import Options
from pyrender_app.output.images import write_png
from pyrender_app.gl.platforms import create_context
from pyrender_app.gl.renderer import Renderer
from pyrender_app.scene.scene import load_scene
mark("imports")
scene = load_scene(sys.argv[1])
mark("scene + mesh")
ctx = create_context()
mark("GL context")
r = Renderer(ctx)
prog, vao = r.prepare(scene, Options())
mark("buffers + program")
r.draw(vao)
img = r.read()
mark("draw + readback")
write_png(sys.argv[2], img)
mark("PNG")
out, prev = {}, t0
for k, v in marks.items():
    out[k] = 1000 * (v - prev)
    prev = v
print(json.dumps(out))
"""

OURS_WORKER = r"""
import json, sys, time
from pyrender_app.shading.options import Options
from pyrender_app.gl.platforms import create_context, renderer_string
from pyrender_app.gl.renderer import Renderer
from pyrender_app.scene.scene import load_scene
ctx = create_context()
scene = load_scene(sys.argv[1])
r = Renderer(ctx)
opts = Options("phong")
img = r.render(scene, opts)                       # warm-up: compile, first allocation
print(json.dumps({"renderer": renderer_string(ctx), "covered": int(img[..., 3].sum()),
                  "triangles": len(scene.mesh.faces)}), flush=True)
for line in sys.stdin:
    n = int(line)
    times = []
    for _ in range(n):
        t = time.perf_counter()
        img = r.render(scene, opts)        # uniforms + draw + float32 RGBA readback (waits for the GPU)
        times.append(1000 * (time.perf_counter() - t))
    print(json.dumps(times), flush=True)
"""

PYRENDER_WORKER = r"""
import os
os.environ.setdefault("PYOPENGL_PLATFORM", "egl")
import json, sys, time
import numpy as np
import trimesh
import pyrender
w, h = int(sys.argv[1]), int(sys.argv[2])
mesh = trimesh.creation.icosphere(subdivisions=3)
scene = pyrender.Scene(ambient_light=[0.05, 0.05, 0.05], bg_color=[0, 0, 0, 0])
scene.add(pyrender.Mesh.from_trimesh(mesh, smooth=True))
pose = np.eye(4)
pose[2, 3] = 3.0                           # camera at (0, 0, 3) looking down -z, as ours
scene.add(pyrender.PerspectiveCamera(yfov=np.radians(45.0), aspectRatio=w / h, znear=0.01, zfar=100.0), pose=pose)
scene.add(pyrender.DirectionalLight(color=np.ones(3), intensity=1.0), pose=pose)  # travels along -z
r = pyrender.OffscreenRenderer(w, h)
color, depth = r.render(scene)             # warm-up
from OpenGL import GL
renderer = GL.glGetString(GL.GL_RENDERER).decode()
print(json.dumps({"renderer": renderer, "covered": int((depth > 0).sum()), "triangles": len(mesh.faces),
                  "pyrender": pyrender.__version__}), flush=True)
for line in sys.stdin:
    n = int(line)
    times = []
    for _ in range(n):
        t = time.perf_counter()
        color, depth = r.render(scene)     # draw + RGB8 and depth readback
        times.append(1000 * (time.perf_counter() - t))
    print(json.dumps(times), flush=True)
"""

ICOSPHERE = f"""
[mesh]
primitive = "icosphere"
subdivisions = 3
[[lights]]
type = "directional"
direction = [0.0, 0.0, -1.0]
[camera]
position = [0.0, 0.0, 3.0]
width = {W}
height = {H}
"""


def env():
    e = dict(os.environ)
    e["PYTHONPATH"] = os.pathsep.join([str(REPO)] + ([e["PYTHONPATH"]] if e.get("PYTHONPATH") else []))
    return e


def spread(xs):
    return {"median": statistics.median(xs), "min": min(xs), "max": max(xs), "n": len(xs)}


def fmt(s, unit="ms", digits=0):
    return f"{s['median']:.{digits}f} {unit} (min {s['min']:.{digits}f}, max {s['max']:.{digits}f}, n={s['n']})"


# --- 1. cold start ---------------------------------------------------------------

def cold_start(runs: int, tmp: Path):
    demo = REPO / "assets" / "demo.toml"
    walls, stages = [], []
    for i in range(runs):
        # interleave the plain command and the staged child
        t = time.perf_counter()
        p = subprocess.run([str(APP), "render", str(demo), "--output", str(tmp / "cold.png")],
                           env=env(), capture_output=True, text=True)
        walls.append(1000 * (time.perf_counter() - t))
        if p.returncode != 0:
            raise SystemExit(f"render failed: {p.stderr}")
        q = subprocess.run([sys.executable, "-c", STAGES, str(demo), str(tmp / "stages.png")],
                           env=env(), capture_output=True, text=True, check=True)
        stages.append(json.loads(q.stdout))
    per_stage = {k: statistics.median(s[k] for s in stages) for k in stages[0]}
    return spread(walls), per_stage


# --- 2. peak RSS -----------------------------------------------------------------

def peak_rss(runs: int, tmp: Path):
    demo = REPO / "assets" / "demo.toml"
    variants = {"--raw": ["--raw", str(tmp / "big.npy")],
                "--output": ["--output", str(tmp / "big.png")],
                "--raw --output": ["--raw", str(tmp / "big.npy"), "--output", str(tmp / "big.png")]}
    out = {k: [] for k in variants}
    for _ in range(runs):
        for name, extra in variants.items():
            p = subprocess.Popen([str(APP), "render", str(demo), "--width", str(W), "--height", str(H), *extra],
                                 env=env(), stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
            _, status, usage = os.wait4(p.pid, 0)
            p.returncode = os.waitstatus_to_exitcode(status)
            if p.returncode != 0:
                raise SystemExit(f"render failed: {p.stderr.read().decode()}")
            out[name].append(usage.ru_maxrss / 1024)  # KiB on Linux -> MiB
    return {k: spread(v) for k, v in out.items()}


# --- 3. ms/frame against pyrender -------------------------------------------------

class Worker:
    def __init__(self, argv, extra_env=None):
        e = env()
        e.update(extra_env or {})
        self.p = subprocess.Popen(argv, stdin=subprocess.PIPE, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                                  text=True, env=e)
        line = self.p.stdout.readline()
        if not line:
            raise RuntimeError(self.p.stderr.read()[-2000:])
        self.info = json.loads(line)

    def frames(self, n):
        self.p.stdin.write(f"{n}\n")
        self.p.stdin.flush()
        return json.loads(self.p.stdout.readline())

    def close(self):
        self.p.stdin.close()
        self.p.wait(timeout=30)


def frame_times(rounds: int, frames: int, tmp: Path, pyrender_python: str | None):
    scene = tmp / "icosphere.toml"
    scene.write_text(ICOSPHERE)
    workers = {"ours (phong)": Worker([sys.executable, "-c", OURS_WORKER, str(scene)])}
    if pyrender_python:
        workers["pyrender 0.1.45"] = Worker([pyrender_python, "-c", PYRENDER_WORKER, str(W), str(H)],
                                            {"PYOPENGL_PLATFORM": "egl", "PYTHONPATH": ""})
    times = {k: [] for k in workers}
    names = list(workers)
    ratios = []  # per round: pyrender's median / ours, robust to load that changes between rounds
    for i in range(rounds):
        this = {}
        for name in (names if i % 2 == 0 else names[::-1]):  # alternate who goes first
            this[name] = workers[name].frames(frames)
            times[name].extend(this[name])
        if len(this) == 2:
            ratios.append(statistics.median(this["pyrender 0.1.45"]) / statistics.median(this["ours (phong)"]))
    for w in workers.values():
        w.close()
    out = {k: spread(v) for k, v in times.items()}
    if ratios:
        out["ratio"] = spread(ratios)
    return out, {k: w.info for k, w in workers.items()}


# --- report ------------------------------------------------------------------------

def machine():
    try:
        cpu = next(l.split(":", 1)[1].strip() for l in open("/proc/cpuinfo") if l.startswith("model name"))
    except (OSError, StopIteration):
        cpu = platform.processor() or "unknown CPU"
    return f"{cpu}, {os.cpu_count()} cores, {platform.system()} {platform.release()}, Python {platform.python_version()}"


def report(res) -> str:
    cold, stages = res["cold"]
    lines = [
        f"Measured {res['date']} with `benchmarks/core.py` on {res['machine']};",
        f"renderer `{res['renderer']}`; load average before: {res['load']}.",
        "",
        "| what | goal | measured (median, min-max) |",
        "| --- | --- | --- |",
        f"| cold `pyrender-app render assets/demo.toml` (640x480, fresh process) | <= 1.0 s | {fmt(cold)} |",
    ]
    for k, s in res["rss"].items():
        lines.append(f"| peak RSS, demo at {W}x{H}, `{k}` | <= 200 MB | {fmt(s, 'MiB')} |")
    ft, info = res["frames"]
    ours = ft["ours (phong)"]
    for k, s in ft.items():
        if k != "ratio":
            lines.append(f"| {W}x{H} render + readback, icosphere(3), {k} | | {fmt(s, 'ms/frame', 1)} |")
    if "pyrender 0.1.45" in ft:
        ratio = ft["pyrender 0.1.45"]["median"] / ours["median"]
        lines.append(f"| speed-up over pyrender, ratio of medians | >= 4x | {ratio:.1f}x |")
        lines.append(f"| speed-up over pyrender, per interleaved round | >= 4x | {fmt(ft['ratio'], 'x', 1)} |")
        best = ft["pyrender 0.1.45"]["min"] / ours["min"]
        lines.append(f"| speed-up over pyrender, ratio of fastest frames | >= 4x | {best:.1f}x |")
    else:
        lines.append("| pyrender 0.1.45 | | not measured: no `--pyrender-python` given |")
    lines += ["", "Cold start by stage (median of the staged child, ms): "
              + ", ".join(f"{k} {v:.0f}" for k, v in stages.items()) + "."]
    if "pyrender 0.1.45" in info:
        lines.append(f"pyrender's renderer: `{info['pyrender 0.1.45']['renderer']}`; covered pixels "
                     f"ours {info['ours (phong)']['covered']}, pyrender {info['pyrender 0.1.45']['covered']}.")
    return "\n".join(lines)


END = "<!-- end of core numbers -->"


# pyrender's camera-to-world pose of a look-at camera (eye, target, up), as source for the
# scripts that run in pyrender's own venv (api_vs_pyrender.py, batch.py)
PYRENDER_LOOK_AT = r"""
def look_at(eye, target, up):
    eye, target, up = (np.array(v, float) for v in (eye, target, up))
    back = eye - target
    back /= np.linalg.norm(back)
    right = np.cross(up, back)
    right /= np.linalg.norm(right)
    m = np.eye(4)
    m[:3, 0], m[:3, 1], m[:3, 2], m[:3, 3] = right, np.cross(back, right), back, eye
    return m
"""


def rounds_args(doc: str, frames: int, argv=None):
    """--rounds, --frames, --write-docs of an interleaved-rounds benchmark, and what a report
    states before its numbers (date, machine, load average before the run, rounds, frames)."""
    p = argparse.ArgumentParser(description=doc.splitlines()[0])
    p.add_argument("--rounds", type=int, default=15)
    p.add_argument("--frames", type=int, default=frames)
    p.add_argument("--write-docs", action="store_true")
    a = p.parse_args(argv)
    facts = {"date": datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="seconds"),
             "machine": machine(), "load": ", ".join(f"{x:.2f}" for x in os.getloadavg()),
             "rounds": a.rounds, "frames": a.frames}
    return a, facts


def write_block(section: str, start: str, end: str, text: str) -> None:
    """docs/benchmarks.md with the text between the markers start and end replaced, or the
    section appended with them at the end of the page when the markers are not there yet."""
    doc = DOCS.read_text()
    block = f"{start}\n{text}\n{end}"
    if start in doc:
        doc = doc.split(start)[0] + block + doc.split(end, 1)[1]
    else:
        doc = doc.rstrip() + f"\n\n{section}\n\n{block}\n"
    DOCS.write_text(doc)


def publish(text: str, write: bool, section: str, start: str, end: str) -> int:
    """Print a benchmark's report and, with --write-docs, put it in docs/benchmarks.md (write_block)."""
    print(text)
    if write:
        write_block(section, start, end, text)
    return 0


def write_docs(text: str):
    """Replace what lies between PLACEHOLDER and END in our section; prose around them stays."""
    doc = DOCS.read_text()
    start = doc.index(SECTION)
    nxt = doc.find("\n## ", start + len(SECTION))
    nxt = len(doc) if nxt < 0 else nxt
    body = doc[start:nxt]
    head = body.split(PLACEHOLDER)[0] if PLACEHOLDER in body else SECTION + "\n\n"
    tail = body.split(END, 1)[1] if END in body else "\n"
    body = head + PLACEHOLDER + "\n\n" + text.strip() + "\n\n" + END + tail
    DOCS.write_text(doc[:start] + body + doc[nxt:])


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--cold", type=int, default=7, help="cold-start runs (default 7)")
    ap.add_argument("--rss", type=int, default=3, help="peak-RSS runs per variant (default 3)")
    ap.add_argument("--rounds", type=int, default=8, help="interleaved rounds for ms/frame (default 8)")
    ap.add_argument("--frames", type=int, default=5, help="frames per worker per round (default 5)")
    ap.add_argument("--pyrender-python", help="python of a venv with pyrender==0.1.45")
    ap.add_argument("--json", help="also write the raw results here")
    ap.add_argument("--markdown", help="write the markdown table to this file")
    ap.add_argument("--write-docs", action="store_true", help="replace the numbers in docs/benchmarks.md")
    args = ap.parse_args(argv)
    if args.pyrender_python and not Path(args.pyrender_python).exists():
        raise SystemExit(f"--pyrender-python {args.pyrender_python}: not found")
    if not args.pyrender_python:
        print("pyrender: not measured (give --pyrender-python PATH to a venv with pyrender==0.1.45)",
              file=sys.stderr)

    with tempfile.TemporaryDirectory() as d:
        tmp = Path(d)
        res = {"date": datetime.date.today().isoformat(), "machine": machine(),
               "load": " ".join(open("/proc/loadavg").read().split()[:3]) if os.path.exists("/proc/loadavg") else "?"}
        res["frames"] = frame_times(args.rounds, args.frames, tmp, args.pyrender_python)
        res["renderer"] = res["frames"][1]["ours (phong)"]["renderer"]
        res["cold"] = cold_start(args.cold, tmp)
        res["rss"] = peak_rss(args.rss, tmp)
    text = report(res)
    print(text)
    if args.json:
        Path(args.json).write_text(json.dumps(res, indent=2))
    if args.markdown:
        Path(args.markdown).write_text(text + "\n")
    if args.write_docs:
        write_docs(text)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
