"""A textured 1M-triangle mesh against the same mesh untextured (GL engine).

    .venv/bin/python benchmarks/textures.py [--count 708] [--texels 1024] [--rounds 15] [--frames 3]

A plane primitive of count x count quads (2 * 708^2 = 1 002 528 triangles; the plane has
texture coordinates), tilted 60 degrees, a 1024 x 1024 noise texture (the worst case for
the texture cache; mipmapped, it is minified across most of the view), one point light and a
local viewer at 640x480. Per method: draw + ctx.finish() timed with time.perf_counter(), a
warm-up draw, the two variants interleaved round by round (pyrender_app/interleave.py);
medians with min-max and the per-round ratio textured / untextured.
--untextured-only times the untextured scene alone (run it against another checkout with
PYTHONPATH to compare the untextured program before and after textures).
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import time
from pathlib import Path

import numpy as np

from pyrender_app.interleave import interleave


def scenes(count: int, texels: int, width: int, height: int, textured: bool = True):
    import pyrender_app as pa
    from pyrender_app.scene.mesh import load_mesh

    params = {"size": (2.0, 2.0), "count": (count, count)}
    plain = load_mesh(primitive="plane", params=dict(params), rotate=(-60.0, 0.0, 0.0))
    lights = (pa.PointLight(position=(0.5, 1.5, 2.0)),)
    camera = pa.Camera(position=(0.0, 0.0, 2.4), width=width, height=height, viewer="local")
    out = {"untextured": pa.Scene(mesh=plain, lights=lights, camera=camera)}
    if textured:
        from pyrender_app.scene.texture import texture_of_image

        noise = np.random.default_rng(0).integers(0, 256, (texels, texels, 3), dtype=np.uint8)
        mesh = load_mesh(primitive="plane", params=dict(params), rotate=(-60.0, 0.0, 0.0),
                         texture=texture_of_image(noise, "noise"))
        assert np.array_equal(mesh.positions, plain.positions)
        out["textured"] = pa.Scene(mesh=mesh, lights=lights, camera=camera)
    return out


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--count", type=int, default=708)
    ap.add_argument("--texels", type=int, default=1024)
    ap.add_argument("--rounds", type=int, default=15)
    ap.add_argument("--frames", type=int, default=3)
    ap.add_argument("--width", type=int, default=640)
    ap.add_argument("--height", type=int, default=480)
    ap.add_argument("--methods", default="phong,gouraud")
    ap.add_argument("--untextured-only", action="store_true")
    ap.add_argument("--json", type=Path)
    args = ap.parse_args()

    from pyrender_app.gl.platforms import create_context
    from pyrender_app.gl.renderer import Renderer
    from pyrender_app.shading.options import Options

    variants = scenes(args.count, args.texels, args.width, args.height, not args.untextured_only)
    ctx = create_context()
    renderers = {k: Renderer(ctx) for k in variants}   # each keeps its own buffers
    out = {"machine": os.uname().nodename, "renderer": ctx.info["GL_RENDERER"],
           "date": time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime()), "load_before": os.getloadavg(),
           "triangles": len(variants["untextured"].mesh.faces), "texels": args.texels,
           "size": [args.width, args.height], "methods": {}}
    for method in args.methods.split(","):
        prepared = {}
        for k, s in variants.items():
            _, vao = renderers[k].prepare(s, Options(method))
            prepared[k] = (renderers[k], vao)

        def sample(k):
            r, vao = prepared[k]
            t0 = time.perf_counter()
            for _ in range(args.frames):
                r.draw(vao)
            ctx.finish()
            return (time.perf_counter() - t0) / args.frames * 1e3

        times = interleave(list(variants), args.rounds, sample, warmup=1)
        entry = {k: {"median_ms": statistics.median(v), "min_ms": min(v), "max_ms": max(v)} for k, v in times.items()}
        if "textured" in times:
            ratios = [a / b for a, b in zip(times["textured"], times["untextured"])]
            entry["ratio"] = {"median": statistics.median(ratios), "min": min(ratios), "max": max(ratios)}
        out["methods"][method] = entry
        print(method, json.dumps(entry), flush=True)
    out["load_after"] = os.getloadavg()
    print(json.dumps({k: v for k, v in out.items() if k != "methods"}))
    if args.json:
        args.json.write_text(json.dumps(out, indent=2))


if __name__ == "__main__":
    main()
