"""Which method to use for this scene, on this machine, within an error budget: `pa.advise`
and `pyrender-app advise`.

Every method the engine runs on the scene is measured twice over, by the functions the
other commands use: its error by `pa.compare` (against the float64 evaluation of exact
Phong, clamped RGB over covered pixels) and its time by bench's timer (gl_samples /
scanline_samples: whole frames, methods interleaved round by round, warm). The choice is
the fastest method whose error is within the budget; the Pareto front the methods that no
other is both faster and more accurate than. advise.json is the dict `advise` returns
(docs/scene-format.md: advise.json).
"""

from __future__ import annotations

import math
import statistics
from typing import TYPE_CHECKING

from ..constants import BENCH_REPEATS, MAX_COUNT, MAX_REPEATS
from ..errors import InputError
from ..scene.arguments import api
from ..shading import methods as M
from ..shading.options import DEFAULT_ENGINE, DEFAULT_PRECISION, Options

if TYPE_CHECKING:
    from ..offscreen import OffscreenRenderer
    from ..scene.scene import Scene

METRICS = ("max_abs_error", "rmse", "flip_mean")   # report.json's errors, the ones a budget can bound
DEFAULT_METRIC = METRICS[0]


def check_budget(max_error, where: str, key: str) -> float:
    """max_error as a float: a finite number >= 0 (0 admits only an error of exactly 0)."""
    from ..scene.validate import show

    if isinstance(max_error, bool) or not isinstance(max_error, (int, float)) or not math.isfinite(max_error) \
            or max_error < 0:
        raise InputError(where, f"{key}: expected a finite number >= 0 (the largest error allowed, "
                                f"in the metric's units), got {show(max_error)}")
    return float(max_error)


def pareto(errors: dict, times: dict) -> list:
    """The methods no other is both at least as fast and at least as accurate as (strictly one
    of the two), fastest first: along it, each step buys accuracy with time."""
    front, best = [], math.inf
    for n in sorted(errors, key=lambda n: (times[n], errors[n])):
        if errors[n] < best:
            front.append(n)
            best = errors[n]
    return front


def decide(metric: str, budget: float, engine: str, renderer: str, errors: dict, times: dict,
           extra: dict | None = None) -> dict:
    """advise.json's dict from each method's error (in `metric`) and median ms per frame."""
    within = [n for n in errors if errors[n] <= budget]
    choice = min(within, key=lambda n: (times[n], errors[n])) if within else None
    return {"metric": metric, "budget": budget, "engine": engine, "renderer": renderer,
            "methods": {n: {"error": errors[n], "median_ms": times[n], "within_budget": errors[n] <= budget}
                        for n in errors},
            "choice": choice, "pareto": pareto(errors, times),
            "most_accurate": min(errors, key=lambda n: (errors[n], times[n])), **(extra or {})}


def median_times(r, scene, names, options: Options, repeats: int, frames: int | None = None,
                 progress=None) -> tuple:
    """({name: median ms per frame}, renderer string) as bench measures them."""
    from .bench import gl_samples, scanline_samples

    if options.engine == M.SCANLINE:
        from ..scanline.engine import renderer_name

        t, _ = scanline_samples(scene, names, options, repeats, frames)
        return {n: statistics.median(t[n]["frame_rounds_ms"]) for n in names}, renderer_name(options)
    from ..gl.platforms import renderer_string

    with r.gl() as gl:
        samples, _, _ = gl_samples(gl, scene, names, options.vectors, options.highlight, repeats, frames,
                                   advance=progress)
        return {n: statistics.median(samples[n]) for n in names}, renderer_string(gl.ctx)


@api("advise")   # unbound keywords; the values are checked below
def advise(scene: "Scene", max_error: float, metric: str = DEFAULT_METRIC, engine: str = DEFAULT_ENGINE,
           precision: str = DEFAULT_PRECISION, vectors: str | None = None, highlight: str = M.DEFAULT_HIGHLIGHT,
           repeats: int = BENCH_REPEATS, frames: int | None = None,
           renderer: "OffscreenRenderer | None" = None, progress=None) -> dict:
    """advise.json's dict: every method `engine` runs on `scene`, its error in `metric` as
    pa.compare reports it and its median ms per frame as `pyrender-app bench` times it
    (`repeats` rounds; `frames` per sample, None: bench's default), the fastest method within
    `max_error` ("choice", None when none is), the Pareto front and the most accurate method.

    renderer: an OffscreenRenderer to reuse; None makes one. Bad values raise InputError, as
    `pyrender-app advise` exits 2. progress: called after each measured step (a progress bar).
    """
    from ..offscreen import borrowed
    from ..scene.scene import require_scene
    from ..scene.validate import show
    from .comparison import compare

    require_scene("advise", scene)
    budget = check_budget(max_error, "advise", "max_error")
    if metric not in METRICS:
        raise InputError("advise", f"metric: expected one of {', '.join(METRICS)}, got {show(metric)}")
    options = Options(M.REFERENCE, vectors, highlight, engine=engine, precision=precision).validate(api="advise")
    for key, v, most, none in (("repeats", repeats, MAX_REPEATS, ""), ("frames", frames, MAX_COUNT, " or None")):
        if (v is not None or not none) and (isinstance(v, bool) or not isinstance(v, int) or not 1 <= v <= most):
            raise InputError("advise", f"{key}: expected an integer in [1, {most}]{none}, got {show(v)}")
    with borrowed("advise", renderer) as r:
        report = compare(scene, None, vectors, highlight, renderer=r, engine=engine, precision=precision)
        if progress:
            progress()
        names = tuple(report["methods"])   # every method the engine runs on this scene
        times, renderer_name = median_times(r, r.unit_scene(scene), names, options, repeats, frames, progress)
    errors = {n: report["methods"][n][metric] for n in names}
    return decide(metric, budget, engine, renderer_name, errors, times,
                  {"precision": precision, "width": report["width"], "height": report["height"],
                   "repeats": repeats})


def summary_line(result: dict) -> str:
    """The one line advise prints: the choice (or that none is within budget, and the most accurate)."""
    m, b = result["metric"], result["budget"]
    ms = result["methods"]
    c = result["choice"]
    if c is None:
        a = result["most_accurate"]
        return (f"no method within {m} <= {b:g} on {result['engine']}; the most accurate is {a} "
                f"({m} {ms[a]['error']:.3g}, {ms[a]['median_ms']:.3g} ms per frame)")
    base = ms.get(M.REFERENCE)
    rel = f", {ms[c]['median_ms'] / base['median_ms']:.2f}x {M.REFERENCE}" if base else ""
    return (f"use {c}: {m} {ms[c]['error']:.3g} <= {b:g}, {ms[c]['median_ms']:.3g} ms per frame{rel} "
            f"({result['engine']}, {result['width']}x{result['height']}); pareto: {', '.join(result['pareto'])}")
