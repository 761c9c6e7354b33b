"""A scene of many objects against the same triangles as one object (GL engine, llvmpipe).

    .venv/bin/python benchmarks/objects.py [--objects 100] [--rounds 15] [--frames 3] [--width 640 --height 480]

100 tori of 10 000 triangles each (1M in all) on a 10 x 10 grid, every one with
its own material (colour, ks, shininess), drawn as a scene of objects (one
merged mesh, a material row per vertex from the table texture); against the
same merged triangles as one object of one material. Per method: draw +
ctx.finish() timed with time.perf_counter(), warm-up first, the two variants
interleaved round by round; medians with min-max and the per-round ratio.
Also counted: programs compiled and draw calls per frame for each variant.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import time
from pathlib import Path

from pyrender_app.interleave import interleave

REPO = Path(__file__).resolve().parent.parent


def scenes(count: int, width: int, height: int):
    import pyrender_app as pa
    from pyrender_app.scene.mesh import load_mesh, merged

    side = int(round(count ** 0.5))
    lights = (pa.DirectionalLight(direction=(0.3, -0.6, -1.0)), pa.PointLight(position=(0.0, 4.0, 6.0)))
    camera = pa.Camera(position=(0.0, 0.0, 1.6 * side), width=width, height=height, viewer="local", far=1000.0)
    objects = []
    for i in range(count):
        x, y = (i % side - (side - 1) / 2) * 1.1, (i // side - (side - 1) / 2) * 1.1
        mesh = load_mesh(primitive="torus", params={"major_radius": 0.4, "minor_radius": 0.12,
                                                    "major_sections": 100, "minor_sections": 50},
                         translate=(x, y, 0.0), rotate=(40.0 + 3 * i, 10.0 * i, 0.0))
        material = pa.Material(color=((i % 7) / 7, (i % 5) / 5, (i % 3) / 3), ks=0.2 + (i % 4) * 0.2,
                               shininess=10.0 + 5 * (i % 9))
        objects.append(pa.Object(mesh, material))
    many = pa.Scene(objects=objects, lights=lights, camera=camera, path="100 objects")
    one = pa.Scene(mesh=merged([o.mesh for o in objects]), material=objects[0].material, lights=lights,
                   camera=camera, path="one object")
    return many, one


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--objects", type=int, default=100)
    ap.add_argument("--rounds", type=int, default=15)
    ap.add_argument("--frames", type=int, default=3)
    ap.add_argument("--width", type=int, default=640)
    ap.add_argument("--height", type=int, default=480)
    ap.add_argument("--methods", default="phong,gouraud,reflection")
    ap.add_argument("--json", type=Path)
    args = ap.parse_args()

    from pyrender_app.shading.options import Options
    from pyrender_app.gl.platforms import create_context
    from pyrender_app.gl.renderer import Renderer

    many, one = scenes(args.objects, args.width, args.height)
    ctx = create_context()
    variants = {"objects": many, "one": one}
    renderers = {k: Renderer(ctx) for k in variants}   # each keeps its own buffers: no re-upload between
    out = {"machine": os.uname().nodename, "renderer": ctx.info["GL_RENDERER"],
           "date": time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime()), "load_before": os.getloadavg(),
           "triangles": len(many.mesh.faces), "objects": len(many.objects), "materials": len(many.materials),
           "size": [args.width, args.height], "methods": {}}
    for method in args.methods.split(","):
        prepared, calls = {}, {}
        for k, s in variants.items():
            r = renderers[k]
            before = len(r.programs)
            _, vao = r.prepare(s, Options(method))
            prepared[k] = (r, vao)
            calls[k] = {"programs": len(r.programs) - before, "draw_calls": 0}
            real = vao.render

            def counting(*a, _k=k, _real=real, **kw):
                calls[_k]["draw_calls"] += 1
                return _real(*a, **kw)
            vao.render = counting
            r.draw(vao)                            # warm-up: the first draw compiles the driver's code
            ctx.finish()
            calls[k]["draw_calls"] = 0
        def ms(k):
            r, vao = prepared[k]
            ctx.finish()
            t = time.perf_counter()
            for _ in range(args.frames):
                r.draw(vao)
            ctx.finish()
            return 1000 * (time.perf_counter() - t) / args.frames

        times = interleave(prepared, args.rounds, ms)   # both variants every round, the order rotated
        ratios = [a / b for a, b in zip(times["objects"], times["one"])]
        out["methods"][method] = {
            **{k: {"median_ms": statistics.median(v), "min_ms": min(v), "max_ms": max(v)} for k, v in times.items()},
            "ratio_median": statistics.median(ratios), "ratio_min": min(ratios), "ratio_max": max(ratios),
            "draw_calls_per_frame": {k: c["draw_calls"] / (args.rounds * args.frames) for k, c in calls.items()},
            "programs_compiled": {k: c["programs"] for k, c in calls.items()},
        }
        print(method, json.dumps(out["methods"][method]))
    out["load_after"] = os.getloadavg()
    if args.json:
        args.json.write_text(json.dumps(out, indent=1))
    print(json.dumps({k: v for k, v in out.items() if k != "methods"}))


if __name__ == "__main__":
    main()
