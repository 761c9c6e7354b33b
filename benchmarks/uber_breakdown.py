"""Where the uber program's cost comes from (docs/benchmarks.md, specialization).

Times, interleaved, the phong program specialized to a diffuse-only
directional scene against the uber program (every feature compiled in,
switched off by uniforms) and two halfway variants: the uber source with its
light-loop bounds made compile-time constants, and with its feature toggles
made constants. Run: .venv/bin/python benchmarks/uber_breakdown.py
"""

import time

import numpy as np

from pyrender_app.interleave import interleave
from pyrender_app.shading.options import Options
from pyrender_app.gl.platforms import create_context, renderer_string
from pyrender_app.gl.program import describe, scene_uniforms
from pyrender_app.gl.renderer import Renderer, set_uniforms
from pyrender_app.scene.scene import load_scene

LOOPS = {"#define DIR_COUNT u_dir_count": "#define DIR_COUNT 1",
         "#define POINT_COUNT u_point_count": "#define POINT_COUNT 0",
         "#define SPOT_COUNT u_spot_count": "#define SPOT_COUNT 0"}
TOGGLES = {"#define SPECULAR_ON u_specular_on": "#define SPECULAR_ON false",
           "#define LOCAL_VIEWER_ON u_local_viewer_on": "#define LOCAL_VIEWER_ON false",
           "#define ATTEN_ON u_atten_on": "#define ATTEN_ON false"}


def patched(src, table):
    for a, b in table.items():
        src = src.replace(a, b)
    return src


def main(frames=20, rounds=12, warmup=2):
    ctx = create_context()
    s = load_scene("assets/demo.toml").with_size(640, 480)
    s = s.with_lights((s.lights[0],)).with_materials(ks=0.0).with_camera(viewer="infinite")
    r = Renderer(ctx)
    r.use(s)
    vs_u, fs_u = describe(s, Options("phong", uber=True)).sources()
    variants = {
        "specialized": (describe(s, Options("phong")).sources(), False),
        "uber": ((vs_u, fs_u), True),
        "uber, constant loop bounds": ((patched(vs_u, LOOPS), patched(fs_u, LOOPS)), True),
        "uber, constant toggles": ((vs_u, patched(fs_u, TOGGLES)), True),
    }
    vaos = {}
    for name, ((vs, fs), uber) in variants.items():
        prog = ctx.program(vertex_shader=vs, fragment_shader=fs)
        set_uniforms(prog, scene_uniforms(s, uber=uber))
        vaos[name] = r._vao(prog)
    def ms(name):
        t = time.perf_counter()
        for _ in range(frames):
            r.draw(vaos[name])
        ctx.finish()
        return (time.perf_counter() - t) / frames * 1e3

    times = interleave(vaos, rounds - warmup, ms, warmup=warmup)   # every variant each round, the order rotated
    print(f"{renderer_string(ctx)}, 640x480, median of {rounds - warmup} rounds x {frames} frames")
    for name, t in times.items():
        t = np.array(t)
        print(f"{name:28s} {np.median(t):7.3f} ms  (min {t.min():.3f}, max {t.max():.3f})")


if __name__ == "__main__":
    main()
