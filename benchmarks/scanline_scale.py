"""The scan-line engine beside GL at 1M and 5M triangles: time and peak memory.

    .venv/bin/python benchmarks/scanline_scale.py [--runs 2] [--cases plane-1M,plane-5M,near-1.2M]

Each run is a fresh child process that builds the scene through the Python API
and renders it twice with one engine (pa.OffscreenRenderer.render, phong, float32):
the first call includes the engine's start (the GL context, or numba loading its
cached code), the second is the render alone. Reported: the build, both calls,
and the child's peak RSS (VmHWM), medians over runs, engines interleaved run by run.

Cases: a plane of 1M or 5M triangles filling a 320x240 view (most triangles far
smaller than a pixel), and 1.2M long slivers that each cross the near plane
(the camera stands inside their span), at 320x240.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import time
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent

CHILD = r"""
import json, sys, time
import numpy as np
t0 = time.perf_counter()
import pyrender_app as pa
case, engine = sys.argv[1], sys.argv[2]
light = pa.DirectionalLight(direction=(0.2, 0.1, -1.0))
if case.startswith("plane"):
    count = {"plane-1M": 707, "plane-5M": 1581}[case]
    scene = pa.parse_scene(f'[mesh]\nprimitive = "plane"\ncount = {count}\n[[lights]]\ntype = "directional"\n'
                           'direction = [0.2, 0.1, -1.0]\n[camera]\nposition = [0.0, 0.0, 2.5]\n'
                           'width = 320\nheight = 240\n', case)
else:   # slivers from behind the camera (z = +1) to in front of it (z = -4): each crosses near
    n = 1_200_000
    x = np.linspace(-1.0, 1.0, n)
    v = np.empty((3 * n, 3))
    v[0::3] = np.stack([x, np.full(n, -0.5), np.full(n, 1.0)], 1)
    v[1::3] = np.stack([x + 2.0 / n, np.full(n, -0.5), np.full(n, -4.0)], 1)
    v[2::3] = np.stack([x, np.full(n, -0.4), np.full(n, -4.0)], 1)
    faces = np.arange(3 * n).reshape(n, 3)
    mesh = pa.Mesh(v, faces, normals=np.tile([0.0, 1.0, 0.0], (3 * n, 1)))
    scene = pa.Scene(mesh=mesh, lights=[light], camera=pa.Camera(position=(0.0, 0.0, 0.0), target=(0.0, -0.2, -1.0),
                                                                  width=320, height=240, near=0.01))
t1 = time.perf_counter()
with pa.OffscreenRenderer() as r:
    a = r.render(scene, engine=engine)
    t2 = time.perf_counter()
    b = r.render(scene, engine=engine)
    t3 = time.perf_counter()
hwm = [int(l.split()[1]) for l in open("/proc/self/status") if l.startswith("VmHWM")][0]
print(json.dumps({"triangles": len(scene.mesh.faces), "build_s": t1 - t0, "first_s": t2 - t1, "second_s": t3 - t2,
                  "covered": int(a[..., 3].sum()), "same": bool(np.array_equal(a, b)), "peak_mib": hwm / 1024}))
"""


def one(case: str, engine: str) -> dict:
    env = dict(os.environ, PYTHONPATH=str(REPO))
    p = subprocess.run([sys.executable, "-c", CHILD, case, engine], capture_output=True, text=True, env=env,
                       timeout=900)
    if p.returncode != 0:
        return {"error": p.stderr.strip().splitlines()[-1] if p.stderr.strip() else f"exit {p.returncode}"}
    return json.loads(p.stdout.strip().splitlines()[-1])


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--runs", type=int, default=2)
    ap.add_argument("--cases", default="plane-1M,plane-5M,near-1.2M")
    args = ap.parse_args()
    out = {}
    for case in args.cases.split(","):
        runs = {"gl": [], "scanline": []}
        for r in range(args.runs):
            for engine in (("gl", "scanline") if r % 2 == 0 else ("scanline", "gl")):
                runs[engine].append(one(case, engine))
        for engine, rs in runs.items():
            ok = [x for x in rs if "error" not in x]
            if not ok:
                out[f"{case} {engine}"] = rs[0]
                continue
            med = {k: statistics.median(x[k] for x in ok) for k in ("build_s", "first_s", "second_s", "peak_mib")}
            med.update(triangles=ok[0]["triangles"], covered=ok[0]["covered"], runs=len(ok),
                       second_min_max=[min(x["second_s"] for x in ok), max(x["second_s"] for x in ok)])
            out[f"{case} {engine}"] = med
    out["load_average"] = os.getloadavg()
    out["date"] = time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime())
    print(json.dumps(out, indent=2))


if __name__ == "__main__":
    main()
