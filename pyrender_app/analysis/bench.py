"""`pyrender-app bench`: what each method costs in time, beside what it loses in accuracy.

Timing (docs/benchmarks.md): each method's program is prepared once; then
per round every method draws K frames followed by ctx.finish() (llvmpipe's
timer queries report only submission time), timed with time.perf_counter().
The methods are interleaved within a round and their order rotates from round
to round, so drift on a busy machine hits all of them alike; warm-up rounds
come first. A sample is elapsed / K; median, min and max over rounds.
relative_to_phong is the median over rounds of the method's sample divided
by phong's sample of the same round (a paired ratio: robust to load that
drifts during the run, which a ratio of the two medians is not).

Phong is always timed, as the baseline of relative_to_phong, even when
--methods leaves it out (then it is reported only as "baseline_phong_ms").

The workload is made fragment-bound by the scene and by overdraw: at the
scene's own size (or --width/--height) every covered pixel runs the fragment
program once per layer; a frame draws the mesh `layers` times (--layers;
default 1, or enough for ~1 ms per frame where one layer is faster, as on a
GPU, where a frame would otherwise measure only Python and the driver).
bench.json's "workload" says how many fragments a frame shades. Use a scene
whose mesh fills the frame (assets/bench_fullscreen.toml) at 1920x1080.

Program specialization: the same harness times Phong specialized to a
diffuse-only scene with one directional light against the uber program
(every feature compiled in, switched off by uniforms) on the same mesh.
"""

from __future__ import annotations

import math
import statistics
import sys
import time
from contextlib import nullcontext

import moderngl

from ..interleave import interleave, per_sample
from ..shading import methods as M

WARMUP_ROUNDS = 2
TARGET_SAMPLE_S = 0.1    # default K: enough frames for ~100 ms per sample
MAX_FRAMES = 1000
SCANLINE_SAMPLE_S = 0.02  # the scan-line bench's sample (it runs 4 modes per method and round)
MIN_FRAME_S = 0.001      # default layers: a frame of at least ~1 ms (fragment-bound on a GPU)
MAX_LAYERS = 500


def _draw_frames(renderer, vao, k: int, layers: int = 1) -> float:
    """Seconds for k frames of `vao`, finished.

    A frame clears and draws the mesh `layers` times; layers after the first
    pass the depth test with <= (same vertices, same depth), so each is
    shaded again and the picture stays the same: overdraw makes a frame that
    a GPU draws in microseconds fragment-bound rather than submission-bound.
    """
    ctx = renderer.ctx
    ctx.finish()
    t0 = time.perf_counter()
    for _ in range(k):
        renderer.draw(vao)
        if layers > 1:
            ctx.depth_func = "<="
            for _ in range(layers - 1):
                vao.render(moderngl.TRIANGLES, vertices=renderer.vertex_count)
            ctx.depth_func = "<"
    ctx.finish()
    return time.perf_counter() - t0


def layers_for(renderer, vao) -> int:
    """1, or enough layers for a frame of about MIN_FRAME_S where one layer is faster."""
    _draw_frames(renderer, vao, 2)
    t = _draw_frames(renderer, vao, 4) / 4
    return max(1, min(MAX_LAYERS, math.ceil(MIN_FRAME_S / max(t, 1e-7)))) if t < MIN_FRAME_S else 1


def frames_for(renderer, vao, layers: int = 1) -> int:
    """K so that one sample lasts about TARGET_SAMPLE_S."""
    return per_sample(lambda: _draw_frames(renderer, vao, 1, layers), TARGET_SAMPLE_S, MAX_FRAMES)


def time_variants(variants: dict, repeats: int, frames: int, advance=None, layers: int = 1) -> dict:
    """variants: {label: (renderer, vao)} -> {label: [ms per frame, one per round]}.

    Interleaved (interleave.py): each round times every variant once, the order rotated
    by one each round; WARMUP_ROUNDS untimed rounds first.
    """
    def ms(label):
        renderer, vao = variants[label]
        return 1000.0 * _draw_frames(renderer, vao, frames, layers) / frames

    return interleave(variants, repeats, ms, warmup=WARMUP_ROUNDS, after_round=advance)


def gl_samples(renderer, scene, names, vectors, highlight, repeats: int, frames: int | None = None,
               layers: int | None = None, advance=None) -> tuple:
    """bench's GL timing of `names` (phong added as the baseline where missing) on `scene`:
    ({name: [ms per frame, one per round]}, frames per sample, layers). Each method's program
    is prepared once, then time_variants; frames/layers None: frames_for / layers_for."""
    from ..shading.options import Options

    base = M.REFERENCE
    timed = tuple(names) if base in names else (base,) + tuple(names)
    renderer.use(scene)   # uploads the mesh and checks the size against this GL's limit
    variants = {n: (renderer, renderer.prepare(scene, Options(n, vectors, highlight))[1]) for n in timed}
    layers = layers or layers_for(renderer, variants[base][1])
    frames = frames or frames_for(renderer, variants[base][1], layers)
    return time_variants(variants, repeats, frames, advance, layers), frames, layers


def scanline_samples(scene, names, options, repeats: int, frames: int | None = None) -> tuple:
    """bench's scan-line timing of `names` (phong added where missing): (scanline.timings' dict,
    frames per sample); options: the baseline's (engine, precision, vectors, highlight)."""
    from dataclasses import replace

    from .. import scanline
    from ..scanline.engine import prepare, run

    base = M.REFERENCE
    timed = tuple(names) if base in names else (base,) + tuple(names)
    options = replace(options, method=base)
    if not frames:
        frame = prepare(scene, options)

        def seconds():
            t0 = time.perf_counter()
            run(frame)
            return time.perf_counter() - t0

        frames = per_sample(seconds, SCANLINE_SAMPLE_S, MAX_FRAMES)
    return scanline.timings(scene, timed, options, repeats, per_sample=frames), frames


def summary(ms: list) -> dict:
    return {"median_ms": statistics.median(ms), "min_ms": min(ms), "max_ms": max(ms)}


def diffuse_directional(scene):
    """The scene's mesh and camera, one directional light, no specular, infinite viewer."""
    from ..scene.scene import DirectionalLight

    d = next((l.direction for l in scene.lights if isinstance(l, DirectionalLight)), (-0.4, -0.6, -1.0))
    return scene.with_lights([DirectionalLight(direction=tuple(d))]).with_materials(ks=0.0) \
        .with_camera(viewer="infinite")


def _progress(total: int, label: str):
    """A rich progress bar on stderr when it is a terminal; else nothing."""
    if not sys.stderr.isatty() or total <= 0:
        return nullcontext(None)
    from rich.console import Console
    from rich.progress import BarColumn, Progress, TextColumn, TimeRemainingColumn

    p = Progress(TextColumn("{task.description}"), BarColumn(), TextColumn("{task.completed}/{task.total}"),
                 TimeRemainingColumn(), console=Console(stderr=True), transient=True,
                 auto_refresh=False)  # no refresh thread competing with the timed frames
    return p


def ops_text(name: str) -> str:
    o = M.get(name).ops
    return f"{o['adds']}+ {o['muls']}x {o['divs']}/ {o['sqrts']}sqrt"


def table(result: dict) -> str:
    """The text table bench prints last."""
    lines = [f"{result['renderer']} | {result['gl_version']} | {result['width']}x{result['height']}, "
             f"{result['repeats']} rounds x {result['frames_per_sample']} frames, "
             f"covered {result['workload']['covered_fraction']:.0%}, {result['workload']['layers']} layer(s)",
             f"{'method':<13}{'median ms':>10}{'min':>9}{'max':>9}{'x phong':>9}{'max_abs':>10}{'flip':>8}"
             f"  ops/fragment/light (ours)"]
    for name, m in result["methods"].items():
        lines.append(f"{name:<13}{m['median_ms']:>10.3f}{m['min_ms']:>9.3f}{m['max_ms']:>9.3f}"
                     f"{m['relative_to_phong']:>9.3f}{m['max_abs_error']:>10.2g}{m['flip_mean']:>8.4f}"
                     f"  {ops_text(name)}")
    s = result.get("specialization")
    if s:
        lines.append(f"specialization (phong, diffuse-only directional): specialized {s['specialized_ms']:.3f} ms, "
                     f"uber {s['uber_ms']:.3f} ms -> specialized {s['speedup']:.3f}x faster")
    return "\n".join(lines)
