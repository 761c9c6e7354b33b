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

import datetime
import json
import math
import statistics
import sys
import time
from contextlib import nullcontext
from dataclasses import replace

import moderngl
import numpy as np

from . import methods as M
from .atomic import staged_folder, write_bytes, write_text
from .features import Options

WARMUP_ROUNDS = 2
TARGET_SAMPLE_S = 0.1    # default K: enough frames for ~100 ms per sample
MAX_FRAMES = 1000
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
    _draw_frames(renderer, vao, 1, layers)
    t = _draw_frames(renderer, vao, 1, layers)
    return max(1, min(MAX_FRAMES, math.ceil(TARGET_SAMPLE_S / max(t, 1e-6))))


def time_variants(variants: dict, repeats: int, frames: int, advance=None, layers: int = 1) -> dict:
    """variants: {label: (renderer, vao)} -> {label: [ms per frame, one per round]}.

    Interleaved: each round times every variant once, the order rotated by one
    each round; WARMUP_ROUNDS untimed rounds first.
    """
    labels = list(variants)
    samples = {k: [] for k in labels}
    for r in range(WARMUP_ROUNDS + repeats):
        shift = r % len(labels)
        for label in labels[shift:] + labels[:shift]:
            renderer, vao = variants[label]
            ms = 1000.0 * _draw_frames(renderer, vao, frames, layers) / frames
            if r >= WARMUP_ROUNDS:
                samples[label].append(ms)
        if advance and r >= WARMUP_ROUNDS:
            advance()
    return samples


def paired_ratio(xs: list, base: list) -> float:
    """Median over rounds of xs[r] / base[r]."""
    return statistics.median(x / b for x, b in zip(xs, base))


def summary(ms: list) -> dict:
    return {"median_ms": statistics.median(ms), "min_ms": min(ms), "max_ms": max(ms)}


def diffuse_directional(scene):
    """The scene's mesh and camera, one directional light, no specular, infinite viewer."""
    from .scene import Light

    d = next((l.direction for l in scene.lights if l.type == "directional"), (-0.4, -0.6, -1.0))
    return replace(scene.with_lights([Light("directional", direction=tuple(d))]),
                   material=replace(scene.material, ks=0.0)).with_camera(viewer="infinite")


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


def run_bench(args) -> int:
    from .compare import accuracy, setup

    s = setup(args)
    from .platforms import create_context, gl_version_string, renderer_string
    from .renderer import Renderer

    ctx = create_context()
    renderer = Renderer(ctx, s.scene)
    w, h = renderer.size
    timed = s.names if "phong" in s.names else ("phong",) + s.names
    variants = {n: (renderer, renderer.prepare(Options(n, s.vectors, s.highlight))[1]) for n in timed}

    spec_variants = {}
    if not args.no_specialization:
        plain = Renderer(ctx, diffuse_directional(s.scene), renderer.programs)
        spec_variants = {"specialized": (plain, plain.prepare(Options("phong"))[1]),
                         "uber": (plain, plain.prepare(Options("phong"), uber=True)[1])}

    layers = getattr(args, "layers", None) or layers_for(renderer, variants["phong"][1])
    frames = args.frames or frames_for(renderer, variants["phong"][1], layers)
    total = len(s.names) + args.repeats * (2 if spec_variants else 1)
    with _progress(total, "bench") as bar:
        task = bar.add_task(f"bench {w}x{h}", total=total) if bar else None
        advance = (lambda: (bar.advance(task), bar.refresh())) if bar else None
        acc, _ = accuracy(renderer, s.names, s.vectors, s.highlight, advance)
        samples = time_variants(variants, args.repeats, frames, advance, layers)
        spec_samples = (time_variants(spec_variants, args.repeats, frames, advance, layers)
                        if spec_variants else None)

    tri, _ = renderer.gbuffer()
    covered = int((tri >= 0).sum())
    phong_median = statistics.median(samples["phong"])
    methods = {}
    for n in s.names:
        entry = summary(samples[n])
        # the median of same-round ratios: each pair ran back to back, so load that
        # drifts over the run (a busy machine) cancels; phong's own ratio is exactly 1
        entry["relative_to_phong"] = paired_ratio(samples[n], samples["phong"])
        entry["max_abs_error"] = acc[n][1]["max_abs_error"]
        entry["flip_mean"] = acc[n][1]["flip_mean"]
        methods[n] = entry

    result = {
        "renderer": renderer_string(ctx), "gl_version": gl_version_string(ctx),
        "width": w, "height": h, "repeats": args.repeats, "methods": methods,
        "scene": str(args.scene), "vectors": s.vectors, "highlight": s.highlight,
        "frames_per_sample": frames, "warmup_rounds": WARMUP_ROUNDS,
        "baseline_phong_ms": phong_median,
        "samples_ms": {n: samples[n] for n in timed},   # per round, in round order
        "workload": {"triangles": len(s.scene.mesh.faces), "covered_pixels": covered,
                     "covered_fraction": covered / (w * h), "layers": layers,
                     "fragments_per_frame": covered * layers},
        "date": datetime.datetime.now().astimezone().isoformat(timespec="seconds"),
    }
    if spec_samples:
        sp, ub = summary(spec_samples["specialized"]), summary(spec_samples["uber"])
        plain = spec_variants["specialized"][0]
        same = float(np.abs(plain.render(Options("phong")) - plain.render(Options("phong"), uber=True)).max())
        result["specialization"] = {
            "scene": "the bench scene's mesh and camera, one directional light, ks = 0, infinite viewer",
            "method": "phong", "specialized_ms": sp["median_ms"], "uber_ms": ub["median_ms"],
            "specialized_min_max_ms": [sp["min_ms"], sp["max_ms"]], "uber_min_max_ms": [ub["min_ms"], ub["max_ms"]],
            "speedup": paired_ratio(spec_samples["uber"], spec_samples["specialized"]),
            "max_abs_image_difference": same,
        }

    from .plots import error_vs_time
    with staged_folder(s.out, ["error_vs_time.png", "bench.json"]) as stage:
        write_bytes(stage / "error_vs_time.png", error_vs_time(result))
        write_text(stage / "bench.json", json.dumps(result, indent=2) + "\n")
    print(table(result))
    print(f"wrote {s.out / 'bench.json'} and {s.out / 'error_vs_time.png'}")
    return 0
