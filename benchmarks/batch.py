"""`pyrender-app batch` throughput: images per second for 1, 2 and N workers, beside a pyrender loop.

    .venv/bin/python benchmarks/batch.py --pyrender-python /tmp/pyrender-venv/bin/python [--write-docs]

Every job renders spot.obj (tests/meshes) from its own camera position on an orbit (framed by
`[camera] frame`) with phong under one directional light and writes NAME.png + NAME.depth.npy.
Each variant is one fresh process running the local executor (pyrender_app/batch/local.py, the
code `batch` runs, its manifest included) into an empty folder, timed from its start to its end:
the pool's start-up (the process's imports, the fork server, the workers, their GL contexts) is
in the wall clock, and reported apart (start-up: to the last worker ready), with the first job
of each worker (program compile, scene load) and the steady state after them. pyrender 0.1.45 (its own venv: pip install pyrender==0.1.45;
PYOPENGL_PLATFORM=egl) runs the same jobs in one loop, from the same camera poses, writing the
same files (RGBA PNG through PIL at our zlib level, PNG_DEFLATE_LEVEL, np.save of its depth). Variants of a size
are interleaved round by round (pyrender_app/interleave.py); medians of the rounds.
The per-image stages (draw until ctx.finish(), readback of colour and of depth, PNG encoding
and writing, .npy writing) are timed in one process for each renderer, after warm-up.
Each run's CPU time (its processes and theirs, getrusage) is reported per image and as the
cores it kept busy (CPU time / wall clock), beside the cores the whole machine was busy (/proc/stat,
every session): on a shared machine that shows the share a run got.
"""

from __future__ import annotations

import argparse
import datetime
import json
import math
import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from api_vs_pyrender import SCENE  # noqa: E402  (benchmarks/ is not a package)
from core import PYRENDER_LOOK_AT, machine, write_block, spread  # noqa: E402

from pyrender_app.constants import PNG_DEFLATE_LEVEL  # noqa: E402
from pyrender_app.interleave import interleave  # noqa: E402

from api_vs_pyrender import SPOT  # noqa: E402  (the test suite's real mesh, tests/meshes/spot.obj)

START, END = "<!-- batch numbers: benchmarks/batch.py -->", "<!-- end of batch numbers -->"
SECTION = "## batch: images per second"




def orbit(i: int, n: int) -> list:
    a = 2 * math.pi * i / n
    return [2.2 * math.sin(a), 0.4 + 0.3 * math.sin(3 * a), 2.2 * math.cos(a)]


def write_jobs(tmp: Path, w: int, h: int, n: int) -> Path:
    scene = tmp / f"spot-{w}x{h}.toml"
    # the light travels along the first camera's view direction, as api_vs_pyrender.py's
    scene.write_text(SCENE.format(mesh=SPOT, forward=[-1.0, -0.4, -2.0], w=w, h=h))
    jobs = tmp / f"jobs-{w}x{h}.jsonl"
    jobs.write_text("".join(json.dumps({"name": f"v{i:04d}", "scene": scene.name, "outputs": ["png", "depth"],
                                        "camera": {"position": orbit(i, n)}}) + "\n" for i in range(n)))
    return jobs


def poses(jobs: Path) -> list:
    """Each job's framed camera (eye, target, up, near, far), as our loader places it, for pyrender."""
    import pyrender_app as pa
    from pyrender_app.batch.jobs import read_jobs

    out = []
    for j in read_jobs(jobs):
        c = pa.load_scene(j.scene).with_camera(**j.camera).camera
        out.append({"eye": list(c.position), "target": list(c.target), "up": list(c.up), "near": c.near,
                    "far": c.far, "fov_y": c.fov_y})
    return out


OURS = r"""
import json, sys, time
t0 = time.perf_counter()   # the process's start: its imports are in the wall clock, as pyrender's are
from pyrender_app.batch import local
from pyrender_app.batch.jobs import read_jobs
from pyrender_app.batch.manifest import Manifest
jobs, out, workers = sys.argv[1], sys.argv[2], int(sys.argv[3])
todo = read_jobs(jobs)
manifest = Manifest(out)
ready, ends = [], []
def record(rec):
    assert rec["status"] == "done", rec
    manifest.append(rec)
    ends.append(time.perf_counter() - t0)
local.run(todo, out, workers, None, record, lambda seconds: ready.append(time.perf_counter() - t0))
from multiprocessing import forkserver
forkserver._forkserver._stop()   # waited for, so its CPU time and its workers' count in the parent's
print(json.dumps({"ready": ready, "ends": ends}))
"""


def cpu_seconds() -> float:
    """User + system CPU time of this process's finished children and theirs."""
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


def machine_busy() -> tuple:
    """(busy, total) jiffies of every CPU since boot (/proc/stat): every session's work."""
    f = [int(x) for x in open("/proc/stat").readline().split()[1:]]
    idle = f[3] + f[4]
    return sum(f) - idle, sum(f)


def busy_cores(before: tuple, after: tuple) -> float:
    return (after[0] - before[0]) / max(1, after[1] - before[1]) * (os.cpu_count() or 1)


def ours(jobs: Path, workers: int, out: Path) -> dict:
    """One batch run of the local pool (pyrender_app/batch/local.py, as `batch` runs it) in a fresh
    process: wall clock, start-up (to the last worker ready), first jobs, steady images/s."""
    out.mkdir()
    t0, c0, m0 = time.perf_counter(), cpu_seconds(), machine_busy()
    p = subprocess.run([sys.executable, "-c", OURS, str(jobs), str(out), str(workers)], capture_output=True,
                       text=True, check=True)
    wall, cpu, machine_cores = time.perf_counter() - t0, cpu_seconds() - c0, busy_cores(m0, machine_busy())
    res = json.loads(p.stdout)
    ready, ends = res["ready"], res["ends"]
    w = min(workers, len(ends))
    first = ends[w - 1]   # by then every worker has (about) finished its first job
    return {"wall": wall, "images_per_s": len(ends) / wall, "cpu_per_image": cpu / len(ends), "cores": cpu / wall,
            "machine_cores": machine_cores, "startup": max(ready), "first_jobs": first - max(ready),
            "steady_images_per_s": (len(ends) - w) / (ends[-1] - first) if len(ends) > w else math.nan}


PYRENDER = r"""
import os
os.environ.setdefault("PYOPENGL_PLATFORM", "egl")
import io, json, sys, time
t0 = time.perf_counter()
import numpy as np
import trimesh
import pyrender
from PIL import Image
from OpenGL import GL
mesh, w, h, out, stages = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), sys.argv[4], sys.argv[5] == "1"
level = int(sys.argv[6])
cams = json.loads(sys.stdin.read())
tm = trimesh.load(mesh, force="mesh", process=False)
scene = pyrender.Scene(ambient_light=[0.05, 0.05, 0.05], bg_color=[0, 0, 0, 0])
scene.add(pyrender.Mesh.from_trimesh(tm, smooth=True))
# LOOK_AT
def pose(c):
    return look_at(c["eye"], c["target"], c["up"])
c0 = cams[0]
cam = scene.add(pyrender.PerspectiveCamera(yfov=np.radians(c0["fov_y"]), aspectRatio=w / h, znear=c0["near"],
                                           zfar=c0["far"]), pose=pose(c0))
light = scene.add(pyrender.DirectionalLight(color=np.ones(3), intensity=1.0), pose=pose(c0))
r = pyrender.OffscreenRenderer(w, h)
flags = pyrender.RenderFlags.RGBA
marks = {"render": [], "readback": [], "png": [], "npy": []}
inner = r._renderer._read_main_framebuffer
def timed_read(*a, **k):   # the draw ends at glFinish; the readback is what follows
    GL.glFinish()
    t = time.perf_counter()
    marks["render"].append(t - t_render)
    res = inner(*a, **k)
    marks["readback"].append(time.perf_counter() - t)
    return res
if stages:
    r._renderer._read_main_framebuffer = timed_read
t_render = time.perf_counter()
color, depth = r.render(scene, flags)   # warm-up: context, shaders, upload
marks["render"].clear(); marks["readback"].clear()
start = time.perf_counter() - t0
ends = []
for i, c in enumerate(cams):
    scene.set_pose(cam, pose(c))
    scene.set_pose(light, pose(c))
    t_render = time.perf_counter()
    color, depth = r.render(scene, flags)
    t = time.perf_counter()
    Image.fromarray(color, "RGBA").save(f"{out}/v{i:04d}.png", compress_level=level)   # our zlib level
    t2 = time.perf_counter()
    with open(f"{out}/v{i:04d}.depth.npy", "wb") as f:
        np.save(f, depth)
    marks["png"].append(t2 - t)
    marks["npy"].append(time.perf_counter() - t2)
    ends.append(time.perf_counter())
print(json.dumps({"startup": start, "ends": [e - t0 for e in ends], "marks": marks,
                  "renderer": GL.glGetString(GL.GL_RENDERER).decode()}))
"""


def theirs(python: str, w: int, h: int, cams: list, out: Path, stages: bool = False) -> dict:
    out.mkdir()
    t0, c0, m0 = time.perf_counter(), cpu_seconds(), machine_busy()
    script = PYRENDER.replace("# LOOK_AT", PYRENDER_LOOK_AT)
    p = subprocess.run([python, "-c", script, str(SPOT), str(w), str(h), str(out), "1" if stages else "0",
                        str(PNG_DEFLATE_LEVEL)],
                       input=json.dumps(cams), capture_output=True, text=True, check=True,
                       env={**os.environ, "PYOPENGL_PLATFORM": "egl", "PYTHONPATH": ""})
    wall, cpu, machine_cores = time.perf_counter() - t0, cpu_seconds() - c0, busy_cores(m0, machine_busy())
    res = json.loads(p.stdout)
    ends = res["ends"]
    return {"wall": wall, "images_per_s": len(ends) / wall, "cpu_per_image": cpu / len(ends), "cores": cpu / wall,
            "machine_cores": machine_cores, "startup": res["startup"],
            "steady_images_per_s": (len(ends) - 1) / (ends[-1] - ends[0]), "marks": res["marks"],
            "renderer": res["renderer"]}


OUR_STAGES = r"""
import json, sys, time
import numpy as np
import pyrender_app as pa
from pyrender_app.batch.jobs import read_jobs
from pyrender_app.output.images import write_npy
from pyrender_app.output.pictures import rgba8
from pyrender_app.gl.platforms import renderer_string
from pyrender_app.shading.options import Options
jobs = read_jobs(sys.argv[1])
out = sys.argv[2]
base = pa.load_scene(jobs[0].scene)
r = pa.OffscreenRenderer()
r.render(base, depth=True)   # warm-up: context, program, upload
marks = {"render": [], "readback": [], "codes": [], "png": [], "npy": []}
for j in jobs:
    scene = base.with_camera(**j.camera)
    unit = r.unit_scene(scene)
    with r.gl() as gl:
        t = time.perf_counter()
        gl.draw_scene(unit, Options())
        gl.ctx.finish()
        t1 = time.perf_counter()
        img, z = gl.read(), gl.read_depth(unit)
        t2 = time.perf_counter()
    pic = rgba8(img)   # what save_png does first: the same bytes as save_png(img, ...)
    t2b = time.perf_counter()
    pa.save_png(pic, f"{out}/{j.name}.png")
    t3 = time.perf_counter()
    write_npy(f"{out}/{j.name}.depth.npy", z)
    t4 = time.perf_counter()
    for k, a, b in (("render", t, t1), ("readback", t1, t2), ("codes", t2, t2b), ("png", t2b, t3), ("npy", t3, t4)):
        marks[k].append(b - a)
with r.gl() as gl:
    name = renderer_string(gl.ctx)
print(json.dumps({"marks": marks, "renderer": name}))
"""


def our_stages(jobs: Path, out: Path) -> dict:
    out.mkdir()
    p = subprocess.run([sys.executable, "-c", OUR_STAGES, str(jobs), str(out)], capture_output=True, text=True,
                       check=True)
    return json.loads(p.stdout)


def ms(xs) -> str:
    return f"{1000 * statistics.median(xs):.1f}"


def measure(args, tmp: Path) -> dict:
    sizes = [(320, 240, args.jobs), (640, 480, args.jobs), (1920, 1080, max(3 * args.workers, args.jobs // 4))]
    sizes = [s for s in sizes if not args.sizes or f"{s[0]}x{s[1]}" in args.sizes.split(",")]
    counts = sorted({1, 2, args.workers})
    res = {"sizes": {}}
    run = [0]
    for w, h, n in sizes:
        jobs = write_jobs(tmp, w, h, n)
        cams = poses(jobs)

        def sample(label):
            run[0] += 1
            out = tmp / f"run{run[0]}"
            x = theirs(args.pyrender_python, w, h, cams, out) if label == "pyrender" else ours(jobs, int(label), out)
            print(f"{w}x{h} {label}: {x['images_per_s']:.2f} images/s (load {load()})", file=sys.stderr)
            return x

        labels = [str(c) for c in counts] + (["pyrender"] if args.pyrender_python else [])
        samples = interleave(labels, args.rounds, sample)
        size = {"jobs": n, "variants": {}}
        for label, xs in samples.items():
            size["variants"][label] = {k: statistics.median(x[k] for x in xs) for k in xs[0]
                                       if isinstance(xs[0][k], float)}
            size["variants"][label]["spread_images_per_s"] = spread([x["images_per_s"] for x in xs])
        if w == 640:
            run[0] += 1
            size["stages_ours"] = our_stages(jobs, tmp / f"run{run[0]}")
            if args.pyrender_python:
                run[0] += 1
                size["stages_pyrender"] = theirs(args.pyrender_python, w, h, cams, tmp / f"run{run[0]}", True)
        res["sizes"][f"{w}x{h}"] = size
    return res


def report(res: dict) -> str:
    lines = [f"Measured {res['date']} with `benchmarks/batch.py` on {res['machine']}; renderer "
             f"`{res['renderer']}`; load average before: {res['load_before']}, after: {res['load_after']}.",
             f"spot.obj (5856 triangles), phong, one directional light, each job its own camera on an orbit; "
             f"PNG + depth per job; {res['rounds']} interleaved rounds, medians.", "",
             "| size | jobs | variant | wall clock, start-up included | start-up | first job a worker | steady "
             "state | CPU an image | cores: this run / the machine | vs 1 worker | vs pyrender loop |",
             "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |"]
    for size, s in res["sizes"].items():
        v = s["variants"]
        one, py = v["1"]["images_per_s"], v.get("pyrender", {}).get("images_per_s")
        for label, x in v.items():
            name = "pyrender loop" if label == "pyrender" else f"batch, {label} worker{'s' * (label != '1')}"
            first = f"{x['first_jobs']:.2f} s" if "first_jobs" in x else "(in start-up)"
            sp = x["spread_images_per_s"]
            lines.append(f"| {size} | {s['jobs']} | {name} | {x['images_per_s']:.1f} images/s "
                         f"(min {sp['min']:.1f}, max {sp['max']:.1f}) | {x['startup']:.2f} s | {first} | "
                         f"{x['steady_images_per_s']:.1f} images/s | {1000 * x['cpu_per_image']:.0f} ms | "
                         f"{x['cores']:.2f} / {x['machine_cores']:.2f} | {x['images_per_s'] / one:.2f}x | "
                         + (f"{x['images_per_s'] / py:.2f}x |" if py else "|"))
    s = res["sizes"].get("640x480", {})
    if "stages_ours" in s:
        lines += ["", "Per image at 640x480, one process, after warm-up (median ms):", "",
                  "| stage | batch (pa.OffscreenRenderer) | pyrender |", "| --- | --- | --- |"]
        theirs_ = s.get("stages_pyrender", {}).get("marks", {})
        for k, what in (("render", "draw, until the GL finishes"), ("readback", "readback: colour + depth"),
                        ("codes", "float -> 8-bit sRGB codes"), ("png", "PNG: deflate + write"),
                        ("npy", "depth .npy: write")):
            theirs_k = ms(theirs_[k]) if k in theirs_ else ("(8 bits from GL)" if k == "codes" else "not measured")
            lines.append(f"| {what} | {ms(s['stages_ours']['marks'][k])} | {theirs_k} |")
    return "\n".join(lines)


def load() -> str:
    return " ".join(open("/proc/loadavg").read().split()[:3]) if os.path.exists("/proc/loadavg") else "?"


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--pyrender-python", help="python of a venv with pyrender==0.1.45 (else that column is empty)")
    ap.add_argument("--jobs", type=int, default=48, help="jobs at 320x240 and 640x480 (a quarter at 1080p)")
    ap.add_argument("--workers", type=int, default=4, help="N, the third worker count (default 4: 2x the cores)")
    ap.add_argument("--rounds", type=int, default=2, help="interleaved rounds (default 2)")
    ap.add_argument("--sizes", help="only these sizes, e.g. 640x480 (default: all three)")
    ap.add_argument("--write-docs", action="store_true", help="replace the numbers in docs/benchmarks.md")
    args = ap.parse_args(argv)
    if not SPOT.exists():
        raise SystemExit(f"{SPOT}: not found (the benchmark mesh)")
    before = load()
    with tempfile.TemporaryDirectory() as d:
        res = measure(args, Path(d))
    s = res["sizes"].get("640x480") or {"stages_ours": {"renderer": "?"}}
    res.update(date=datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="minutes"), machine=machine(),
               rounds=args.rounds, load_before=before, load_after=load(), renderer=s["stages_ours"]["renderer"])
    text = report(res)
    print(text)
    if args.write_docs:
        write_block(SECTION, START, END, text)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
