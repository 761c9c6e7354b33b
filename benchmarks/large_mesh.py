"""Large meshes: a 1M- and a 3M-triangle OBJ with normals rendered at 1280x720.

    .venv/bin/python benchmarks/large_mesh.py [--triangles 1000000 3000000] [--runs 3]
        [--pyrender-python /tmp/pyrender-venv/bin/python] [--baseline-repo /tmp/before]

The OBJ (a height field of n x n quads, two triangles each, with `vn`
normals) is generated into a temporary folder and deleted afterwards. Each run
is a fresh child process (ours: `pyrender-app render` through cli.main; pyrender:
trimesh.load + Mesh.from_trimesh + OffscreenRenderer.render), the variants
interleaved run by run. Reported per variant: wall time of the whole command,
the part inside the parse (ours: mesh._raw_file_arrays, the plain-OBJ reader for
this file; pyrender: trimesh.load, its import included), everything after it
(validation, normals, vertex, index and corner buffers, per-triangle textures,
upload, draw, readback, PNG), and peak RSS (the child's VmHWM). Medians with min-max.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent
W, H = 1280, 720

OURS = r"""
import json, sys, time
t0 = time.perf_counter()
from pyrender_app import cli
from pyrender_app.scene import mesh
stamp = {}
raw = mesh._raw_file_arrays
def timed(path):
    t = time.perf_counter()
    out = raw(path)
    stamp["parse"] = time.perf_counter() - t
    stamp["parse_end"] = time.perf_counter()
    return out
mesh._raw_file_arrays = timed
if len(sys.argv) > 3:   # after-parse mode: trimesh's arrays, parsed once beforehand
    import numpy as np
    def cached(path):
        stamp["parse"] = 0.0
        z = np.load(sys.argv[3])
        out = z["v"], z["f"], z["n"]
        stamp["parse_end"] = time.perf_counter()
        return out
    mesh._raw_file_arrays = cached
rc = cli.main(["render", sys.argv[1], "--output", sys.argv[2]])
end = time.perf_counter()
hwm = [int(l.split()[1]) for l in open("/proc/self/status") if l.startswith("VmHWM")][0]
print(json.dumps({"rc": rc, "total": end - t0, "parse": stamp["parse"], "after": end - stamp["parse_end"],
                  "hwm_kib": hwm}))
"""

PYRENDER = r"""
import json, sys, time
t0 = time.perf_counter()
import numpy as np
tp = time.perf_counter()
import trimesh
if len(sys.argv) > 3:   # after-parse mode: the same arrays, parsed once beforehand
    z = np.load(sys.argv[3])
    tp = time.perf_counter()
    m = trimesh.Trimesh(z["v"], z["f"], vertex_normals=z["n"], process=False)
else:
    m = trimesh.load(sys.argv[1], force="mesh")
tq = time.perf_counter()
import pyrender
from PIL import Image
scene = pyrender.Scene(ambient_light=[0.05, 0.05, 0.05], bg_color=[0, 0, 0, 0])
scene.add(pyrender.Mesh.from_trimesh(m, smooth=True))
pose = np.eye(4); pose[:3, 3] = [0.0, 0.0, 3.0]
scene.add(pyrender.PerspectiveCamera(yfov=np.radians(45.0), aspectRatio=%d / %d, znear=0.01, zfar=100.0), pose=pose)
scene.add(pyrender.DirectionalLight(color=np.ones(3), intensity=1.0), pose=pose)
r = pyrender.OffscreenRenderer(%d, %d)
color, depth = r.render(scene)
Image.fromarray(color).save(sys.argv[2])
end = time.perf_counter()
hwm = [int(l.split()[1]) for l in open("/proc/self/status") if l.startswith("VmHWM")][0]
print(json.dumps({"rc": 0, "total": end - t0, "parse": tq - tp, "after": end - tq, "hwm_kib": hwm,
                  "covered": int((depth > 0).sum()), "version": pyrender.__version__}))
""" % (W, H, W, H)


def write_obj(path: Path, triangles: int) -> int:
    """A height field z = 0.05 sin(..) over [-1, 1]^2 with analytic normals; returns its triangle count."""
    import numpy as np

    n = max(1, int(round((triangles / 2) ** 0.5)))
    xs = np.linspace(-1.0, 1.0, n + 1)
    gx, gy = np.meshgrid(xs, xs)
    z = 0.05 * np.sin(6 * gx) * np.cos(5 * gy)
    dzdx, dzdy = 0.3 * np.cos(6 * gx) * np.cos(5 * gy), -0.25 * np.sin(6 * gx) * np.sin(5 * gy)
    nrm = np.stack([-dzdx, -dzdy, np.ones_like(z)], -1).reshape(-1, 3)
    nrm /= np.linalg.norm(nrm, axis=1, keepdims=True)
    v = np.column_stack([gx.ravel(), gy.ravel(), z.ravel()])
    idx = np.arange((n + 1) ** 2).reshape(n + 1, n + 1) + 1
    a, b, c, d = idx[:-1, :-1].ravel(), idx[:-1, 1:].ravel(), idx[1:, 1:].ravel(), idx[1:, :-1].ravel()
    f = np.concatenate([np.column_stack([a, b, c]), np.column_stack([a, c, d])])
    with open(path, "w") as out:
        np.savetxt(out, v, fmt="v %.6f %.6f %.6f")
        np.savetxt(out, nrm, fmt="vn %.6f %.6f %.6f")
        np.savetxt(out, np.repeat(f, 2, axis=1), fmt="f %d//%d %d//%d %d//%d")
    return len(f)


def child(argv, env, cwd) -> dict:
    """Run one measurement: its JSON line, with peak RSS from the child's own VmHWM
    (per address space, so reset at exec: ru_maxrss would count the parent's pages
    the child had before exec)."""
    with tempfile.TemporaryFile("w+") as err:
        # cwd: not the checkout, whose folder `python -c` would put first on sys.path
        p = subprocess.Popen(argv, stdout=subprocess.PIPE, stderr=err, text=True, env=env, cwd=cwd)
        out = p.stdout.read()
        _, status, _ = os.wait4(p.pid, 0)
        p.returncode = os.waitstatus_to_exitcode(status)
        if p.returncode != 0:
            err.seek(0)
            raise RuntimeError(f"{argv[0]} failed: {err.read()[-2000:]}")
    res = json.loads(out.strip().splitlines()[-1])
    res["rss_mib"] = res.pop("hwm_kib") / 1024.0
    return res


def median(rows, key):
    xs = [r[key] for r in rows]
    return statistics.median(xs), min(xs), max(xs)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--triangles", type=int, nargs="+", default=[1_000_000, 3_000_000])
    ap.add_argument("--runs", type=int, default=3)
    ap.add_argument("--pyrender-python")
    ap.add_argument("--after-parse", action="store_true",
                    help="feed every child trimesh's arrays parsed once beforehand: times and peak RSS "
                         "of everything after the parse alone (steadier on a loaded machine)")
    ap.add_argument("--baseline-repo", help="another checkout (e.g. `git archive` of an older commit), run as 'before'")
    args = ap.parse_args()
    env = dict(os.environ, PYTHONPATH=str(REPO))
    results = {}
    with tempfile.TemporaryDirectory() as d:
        d = Path(d)
        for want in args.triangles:
            obj = d / "large.obj"
            count = write_obj(obj, want)
            scene = d / "large.toml"
            scene.write_text(f'[mesh]\npath = "{obj}"\n[[lights]]\ntype = "directional"\n'
                             f'direction = [0.0, 0.0, -1.0]\n[camera]\nposition = [0.0, 0.0, 3.0]\n'
                             f'width = {W}\nheight = {H}\n')
            cache = []
            if args.after_parse:
                sys.path.insert(0, str(REPO))
                from pyrender_app.scene.mesh import _raw_file_arrays
                v, f, n = _raw_file_arrays(obj)
                np_save = __import__("numpy").savez
                np_save(d / "arrays.npz", v=v, f=f, n=n)
                cache = [str(d / "arrays.npz")]
                del v, f, n
            variants = {"ours": [sys.executable, "-c", OURS, str(scene), str(d / "ours.png"), *cache]}
            if args.baseline_repo:
                variants["before"] = [sys.executable, "-c", OURS, str(scene), str(d / "before.png"), *cache]
            if args.pyrender_python:
                variants["pyrender"] = [args.pyrender_python, "-c", PYRENDER, str(obj), str(d / "pr.png"), *cache]
            rows = {k: [] for k in variants}
            for i in range(args.runs):
                order = list(variants) if i % 2 == 0 else list(variants)[::-1]
                for k in order:
                    extra = dict(env, PYOPENGL_PLATFORM="egl") if k == "pyrender" else \
                        dict(env, PYTHONPATH=args.baseline_repo) if k == "before" else env
                    rows[k].append(child(variants[k], extra, d))
            results[count] = rows
            mib = obj.stat().st_size / 2**20
            for k, rs in rows.items():
                t, p, a, m = (median(rs, key) for key in ("total", "parse", "after", "rss_mib"))
                print(f"{count} triangles ({mib:.0f} MiB OBJ), {k}: total {t[0]:.2f} s ({t[1]:.2f}-{t[2]:.2f}), "
                      f"parse {p[0]:.2f} s, after parse {a[0]:.2f} s ({a[1]:.2f}-{a[2]:.2f}), "
                      f"peak RSS {m[0]:.0f} MiB ({m[1]:.0f}-{m[2]:.0f}), n={len(rs)}", flush=True)
    return results


if __name__ == "__main__":
    main()
