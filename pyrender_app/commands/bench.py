"""`pyrender-app bench SCENE --out DIR`: each method timed side by side, beside its error.

How it times: pyrender_app/analysis/bench.py. Writes DIR/bench.json (docs/scene-format.md:
its layout) and DIR/error_vs_time.png.
"""

from __future__ import annotations

import datetime
import json
import statistics

import numpy as np

from ..shading import methods as M
from ..atomic import staged_folder, write_bytes, write_text
from ..analysis.bench import WARMUP_ROUNDS, _progress, diffuse_directional, gl_samples, scanline_samples, summary, table, time_variants
from ..analysis.comparison import accuracy, setup
from ..interleave import median_ratio, round_ratios
from ..shading.options import Options
from ..gl.platforms import create_context, gl_version_string, renderer_string
from ..output.plots import error_vs_time
from ..gl.renderer import Renderer
from ..engine import Engines, GLEngine


def run(args) -> int:
    s = setup(args)
    if s.engine == M.SCANLINE:
        return run_scanline(args, s)

    ctx = create_context()
    engines = Engines(Renderer(ctx))   # the GL engine: the draws timed are its prepared ones
    gl, renderer = engines.gl, engines.gl.renderer
    base = M.REFERENCE
    timed = s.names if base in s.names else (base,) + s.names
    gl.check(s.scene)   # near/far against the mesh, in the scene's own units
    unit = gl.unit(s.scene)[0]   # the scene as the GL engine draws it: what is timed
    renderer.use(unit)   # uploads the mesh and checks the size against this GL's limit
    w, h = renderer.size

    spec_variants = {}
    if not args.no_specialization:
        plain_scene = diffuse_directional(s.scene)
        plain = GLEngine(Renderer(ctx, renderer.programs))
        spec_variants = {"specialized": (plain.renderer, plain.prepare(plain_scene, Options(base))),
                         "uber": (plain.renderer, plain.prepare(plain_scene, Options(base, uber=True)))}

    total = len(s.names) + args.repeats * (2 if spec_variants else 1)
    with _progress(total, "bench") as bar:
        task = bar.add_task(f"bench {w}x{h}", total=total) if bar else None
        advance = (lambda: (bar.advance(task), bar.refresh())) if bar else None
        acc, ref = accuracy(engines, s.scene, s.names, s.vectors, s.highlight, advance)
        samples, frames, layers = gl_samples(renderer, unit, s.names, s.vectors, s.highlight, args.repeats,
                                             args.frames, getattr(args, "layers", None), advance)
        spec_samples = (time_variants(spec_variants, args.repeats, frames, advance, layers)
                        if spec_variants else None)

    covered = int((ref[..., 3] > 0).sum())   # the reference's alpha is the G-buffer's coverage
    phong_median = statistics.median(samples[base])
    methods = {}
    for n in s.names:
        entry = summary(samples[n])
        # the median of same-round ratios: each pair ran back to back, so load that
        # drifts over the run (a busy machine) cancels; phong's own ratio is exactly 1
        entry["relative_to_phong"] = median_ratio(samples[n], samples[base])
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
        same = float(np.abs(plain.render(plain_scene, Options(base)).rgba
                            - plain.render(plain_scene, Options(base, uber=True)).rgba).max())
        result["specialization"] = {
            "scene": "the bench scene's mesh and camera, one directional light, ks = 0, infinite viewer",
            "method": base, "specialized_ms": sp["median_ms"], "uber_ms": ub["median_ms"],
            "specialized_min_max_ms": [sp["min_ms"], sp["max_ms"]], "uber_min_max_ms": [ub["min_ms"], ub["max_ms"]],
            "speedup": median_ratio(spec_samples["uber"], spec_samples["specialized"]),
            "max_abs_image_difference": same,
        }

    with staged_folder(s.out, ["error_vs_time.png", "bench.json"]) as stage:
        write_bytes(stage / "error_vs_time.png", error_vs_time(result))
        write_text(stage / "bench.json", json.dumps(result, indent=2) + "\n")
    print(table(result))
    print(f"wrote {s.out / 'bench.json'} and {s.out / 'error_vs_time.png'}")
    return 0


def _cell(v, width: int, fmt: str, unresolved: bool = False) -> str:
    """A number, '<res' where the timer did not resolve it (a note line says more), '-' for none."""
    return f"{'<res' if unresolved else '-':>{width}}" if v is None else f"{v:>{width}{fmt}}"


def run_scanline(args, s) -> int:
    """The scan-line engine's bench: whole frames timed round by round as GL's are,
    plus each method's inner loop alone (ns per shaded pixel) and span setup
    (pyrender_app/scanline/engine.py: timings)."""
    from ..scanline.engine import renderer_name

    ctx = create_context()
    engines = Engines(Renderer(ctx))           # GL for the float64 reference's G-buffer only
    unit = engines.scanline.unit(s.scene)[0]   # the scene as the engine draws it: what is timed
    base = M.REFERENCE
    timed = s.names if base in s.names else (base,) + s.names
    with _progress(len(s.names) + 1, "bench") as bar:
        task = bar.add_task(f"bench {s.scene.camera.width}x{s.scene.camera.height} ({M.SCANLINE})",
                            total=len(s.names) + 1) if bar else None
        advance = (lambda: (bar.advance(task), bar.refresh())) if bar else None
        acc, ref = accuracy(engines, s.scene, s.names, s.vectors, s.highlight, advance,
                            engine=s.engine, precision=s.precision)
        t, per_sample = scanline_samples(unit, s.names, s.options(base), args.repeats, args.frames)
        if advance:
            advance()
    h, w = ref.shape[:2]
    covered = int((ref[..., 3] > 0).sum())
    methods = {}
    for n in s.names:
        entry = summary(t[n]["frame_rounds_ms"])
        entry["relative_to_phong"] = median_ratio(t[n]["frame_rounds_ms"], t[base]["frame_rounds_ms"])
        entry["max_abs_error"] = acc[n][1]["max_abs_error"]
        entry["flip_mean"] = acc[n][1]["flip_mean"]
        entry["ns_per_pixel"] = t[n]["ns_per_pixel"]
        rounds = t[n]["rounds"]
        entry["ns_per_pixel_min_max"] = [min(rounds), max(rounds)] if rounds else None
        ratios = round_ratios(t[n]["rounds"], t[base]["rounds"])
        entry["ns_per_pixel_relative_to_phong"] = statistics.median(ratios) if ratios else None
        entry["setup_ns_per_span"] = t[n]["setup_ns_per_span"]
        entry["combine_ns_per_pixel"] = t[n]["combine_ns_per_pixel"]
        entry["spans"], entry["pixels"] = t[n]["spans"], t[n]["pixels"]
        if "note" in t[n]:
            entry["note"] = t[n]["note"]
        if "unresolved" in t[n]:
            entry["unresolved"] = t[n]["unresolved"]
        methods[n] = entry
    result = {
        "renderer": renderer_name(s.options(base)), "engine": M.SCANLINE, "precision": s.precision,
        "gl_version": f"not used for drawing (the reference's G-buffer: {gl_version_string(ctx)})",
        "width": w, "height": h, "repeats": args.repeats, "methods": methods,
        "scene": str(args.scene), "vectors": s.vectors, "highlight": s.highlight,
        "frames_per_sample": per_sample, "warmup_rounds": 1,
        "baseline_phong_ms": statistics.median(t[base]["frame_rounds_ms"]),
        "samples_ms": {n: t[n]["frame_rounds_ms"] for n in timed},
        "ns_per_pixel_samples": {n: t[n]["rounds"] for n in timed},
        "workload": {"triangles": len(s.scene.mesh.faces), "covered_pixels": covered,
                     "covered_fraction": covered / (w * h), "layers": 1, "fragments_per_frame": covered},
        "date": datetime.datetime.now().astimezone().isoformat(timespec="seconds"),
    }
    with staged_folder(s.out, ["error_vs_time.png", "bench.json"]) as stage:
        write_bytes(stage / "error_vs_time.png", error_vs_time(result))
        write_text(stage / "bench.json", json.dumps(result, indent=2) + "\n")
    print(f"{result['renderer']} | {w}x{h}, {args.repeats} rounds, covered {covered / (w * h):.0%}")
    print(f"{'method':<18}{'frame ms':>9}{'x phong':>9}{'ns/px':>8}{'setup ns/span':>15}{'max_abs':>10}{'flip':>8}")
    for n, m in methods.items():
        low = m.get("unresolved", {})
        print(f"{n:<18}{m['median_ms']:>9.2f}{m['relative_to_phong']:>9.3f}"
              f"{_cell(m['ns_per_pixel'], 8, '.2f', 'ns_per_pixel' in low)}"
              f"{_cell(m['setup_ns_per_span'], 15, '.1f', 'setup_ns_per_span' in low)}"
              f"{m['max_abs_error']:>10.2g}{m['flip_mean']:>8.4f}")
    notes = {m["note"] for m in methods.values() if "note" in m}
    for note in notes:
        print(f"note: {note}")
    for n, m in methods.items():
        for key, why in m.get("unresolved", {}).items():
            print(f"note: {n} {key} {why}")
    print(f"wrote {s.out / 'bench.json'} and {s.out / 'error_vs_time.png'}")
    return 0
