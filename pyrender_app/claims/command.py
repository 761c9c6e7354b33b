"""`pyrender-app claims --out DIR`: measure every claim, write DIR/claims.json and DIR/claims.html.

Sizes are chosen so the whole run takes about a minute on 2 cores (docs/claims.md);
every output is written whole or not at all (temp file, then rename).
"""

from __future__ import annotations

from ..shading import methods as M

import datetime
import json
import math
import platform
import sys
import tempfile
from pathlib import Path

from ..atomic import check_out_dir, staged_folder, write_text
from ..machine import cpu_name
from . import catalogue, gl, maths, scenes
from .arithmetic import f_minus_p_counts, inner_counts, setup_counts
from .provider import measure_scanline

SOFTWARE_RENDERERS = ("llvmpipe", "softpipe", "swrast", "software")
REPEATS = 31                     # timed rounds per GL timing (a shared machine: many short rounds)
REFINEMENT_LEVELS = (1, 2, 3, 4)


def is_gpu(renderer: str) -> bool:
    """False for a software rasterizer (Mesa's llvmpipe...): its timings are never a GPU's."""
    return not any(w in renderer.lower() for w in SOFTWARE_RENDERERS)


def _progress():
    from rich.console import Console
    from rich.progress import BarColumn, Progress, TextColumn, TimeElapsedColumn

    return Progress(TextColumn("{task.description:<42}"), BarColumn(), TextColumn("{task.completed}/{task.total}"),
                    TimeElapsedColumn(), console=Console(stderr=True), transient=True,
                    disable=not sys.stderr.isatty(),
                    auto_refresh=False)  # refreshed at each step: no thread competing with the timed frames


def measure(repeats: int = REPEATS, progress=None) -> dict:
    """Every measurement the claims need: {name: numbers}. `progress(label)` marks each step."""
    step = progress or (lambda label: None)
    from ..gl.platforms import create_context, renderer_string

    data = {}
    load = _load()
    step("Prop. 2.1, Eq. 37 spot, Blinn fit (numpy)")
    data["prop21"] = maths.prop21()
    data["spot"] = maths.spot()
    data["blinn"] = maths.blinn_fit()
    step("wrap axis on the demo mesh, F - P counts")
    demo = scenes.demo()
    data["wrap"] = maths.wrap_axis(demo.mesh, [-x for x in demo.lights[0].direction], demo.camera.position)
    data["fp"] = {"counts": f_minus_p_counts()}
    data["near_opposite"] = maths.wrap_near_opposite()
    data["previous"] = maths.previous_vector()
    data["view_axis"] = maths.view_axis(demo.mesh, demo.camera.position, demo.camera.target, demo.camera.up)
    data["f1"] = maths.f1_normalized_edges()
    data["eq34_eq17"] = maths.eq34_equals_eq17()
    step("scan-line engine: timed loop pairs, span costs")
    data["scanline"] = measure_scanline(repeats)        # None without numba: its parts are then not measured
    data["counts"] = {"inner": inner_counts(), "setup": setup_counts()}

    ctx = create_context()
    data["machine"] = {"cpu": cpu_name(), "cores": _cores(), "renderer": renderer_string(ctx),
                       "python": platform.python_version(), "system": f"{platform.system()} {platform.release()}"}
    data["gl"] = {"timing": {}, "accuracy": {"cases": {}, "refinement": []}}
    step("GL timing: fragment-bound sphere")
    data["gl"]["timing"]["fullscreen 960x540"] = gl.timing(ctx, scenes.fullscreen(), repeats)
    step("GL timing: demo")
    data["gl"]["timing"]["demo"] = gl.timing(ctx, demo, repeats)
    data["gl"]["vectors"] = gl.vector_timing(ctx, demo, repeats)
    step("GL accuracy: demo, 1280-triangle blob")
    data["gl"]["accuracy"]["cases"]["demo"] = gl.accuracy(
        ctx, demo, (M.REFLECTION.name, M.DUFF.name, M.HYBRID.name, M.GOURAUD.name))
    with tempfile.TemporaryDirectory() as scratch:     # the blob's OBJ is scratch, not output
        data["gl"]["accuracy"]["cases"]["blob"] = gl.accuracy(ctx, scenes.blob(Path(scratch)))
    for k in REFINEMENT_LEVELS:
        step(f"GL accuracy: icosphere({k})")
        data["gl"]["accuracy"]["refinement"].append(gl.accuracy(ctx, scenes.refined(k)))
    data["machine"]["load_average"] = [load, _load()]     # at the start and the end: a busy machine says so
    r = data["machine"]["renderer"]
    data["gpu"] = f"the GL timings here are this GPU's: {r}" if is_gpu(r) else None
    return data


def _load():
    import os
    return round(os.getloadavg()[0], 2) if hasattr(os, "getloadavg") else None


def _cores() -> int:
    import os
    return len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else (os.cpu_count() or 1)


STEPS = 6 + len(REFINEMENT_LEVELS)   # the step() calls in measure


def _finite(x):
    """JSON has no inf/nan: write them as strings."""
    if isinstance(x, float) and not math.isfinite(x):
        return "inf" if x > 0 else ("-inf" if x < 0 else "nan")
    if isinstance(x, dict):
        return {str(k): _finite(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [_finite(v) for v in x]
    return x


def run_claims(args) -> int:
    out = check_out_dir(args.out)
    started = datetime.datetime.now(datetime.timezone.utc)
    plain = not sys.stderr.isatty()   # a log or a pipe: a line per step instead of the bar
    with _progress() as bar:
        task = bar.add_task("claims", total=STEPS)

        def step(label):
            if step.calls:
                bar.advance(task)
            step.calls += 1
            bar.update(task, description=label)
            bar.refresh()
            if plain:
                elapsed = (datetime.datetime.now(datetime.timezone.utc) - started).total_seconds()
                print(f"claims: step {step.calls}/{STEPS} at {elapsed:.0f} s: {label}", file=sys.stderr, flush=True)

        step.calls = 0
        data = measure(getattr(args, "repeats", REPEATS), step)
        bar.update(task, completed=STEPS)
    claims = catalogue.evaluate(data)
    seconds = (datetime.datetime.now(datetime.timezone.utc) - started).total_seconds()
    doc = {"claims": _finite(claims),
           "machine": data["machine"], "date": started.isoformat(timespec="seconds"),
           "seconds": round(seconds, 1),
           "engines": {"gl": data["machine"]["renderer"],
                       "scanline": (data["scanline"] or {}).get("engine", "not yet measured"),
                       "gpu": data["machine"]["renderer"] if data["gpu"] else "not measured"}}
    from .page import html

    with staged_folder(out, ["claims.html", "claims.json"]) as stage:   # one set: the old or the new
        write_text(stage / "claims.html", html(doc, data))
        write_text(stage / "claims.json", json.dumps(doc, indent=2) + "\n")
    width = max(len(c["id"]) for c in claims)
    for c in claims:
        cond = c["measured"].get("condition")
        print(f"{c['id']:<{width}}  {c['verdict']:<11}  {cond or ''}")
    print(f"wrote {out / 'claims.json'} and {out / 'claims.html'} ({seconds:.0f} s)")
    return 0
