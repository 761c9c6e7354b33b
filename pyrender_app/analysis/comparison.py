"""Every method against the float64 evaluation of exact Phong: `pa.compare` and `pyrender-app compare`.

Writes DIR/report.json (docs/scene-format.md, exactly its keys), DIR/reference.png,
DIR/METHOD.png, DIR/METHOD-diff.png (|difference| heat map with its scale),
DIR/METHOD-flip.png (FLIP error map), DIR/grid.png and DIR/index.html.
The reference is Phong with exact vectors and the chosen --highlight, so a
method's error is what its own approximations (normals, vectors) cost.
"""

from __future__ import annotations

import json
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from ..shading import methods as M
from ..engine import GLEngine, ScanlineEngine
from ..scene.arguments import api
from ..atomic import check_out_dir
from ..errors import InputError
from ..shading.options import DEFAULT_ENGINE, DEFAULT_PRECISION, Options

if TYPE_CHECKING:
    from typing import Sequence

    from ..offscreen import OffscreenRenderer
    from ..scene.scene import Scene


# Where the float64 reference samples the surface: each engine against its own interpolation.
SAMPLING = {"gl": GLEngine.sampling, M.SCANLINE: ScanlineEngine.sampling}


@dataclass
class Setup:
    scene: object
    names: tuple
    vectors: str | None
    highlight: str
    out: Path
    engine: str = DEFAULT_ENGINE
    precision: str = DEFAULT_PRECISION

    def options(self, name: str) -> Options:
        return Options(name, self.vectors, self.highlight, engine=self.engine, precision=self.precision)


def setup(args) -> Setup:
    """Validate everything the command takes before any GL work (bad input -> InputError)."""
    from ..scene.scene import load_scene

    engine, precision = getattr(args, "engine", DEFAULT_ENGINE), getattr(args, "precision", DEFAULT_PRECISION)
    names = method_names(args.methods, args.vectors, args.highlight, engine, precision, "--methods")
    scene = load_scene(args.scene).with_size(getattr(args, "width", None), getattr(args, "height", None))
    names, skipped = runnable(scene, names, engine, args.methods is not None, "--methods")
    if skipped:
        print(f"skipped {', '.join(skipped)}: they need directional lights and an infinite viewer",
              file=sys.stderr)
    out = check_out_dir(args.out)
    return Setup(scene, names, args.vectors, args.highlight, out, engine, precision)


def method_names(methods, vectors, highlight, engine, precision, key, api: str | None = None) -> tuple:
    """The methods a comma list names (None: every method the engine runs), each checked
    with the options it will run with; a bad one is an InputError naming `key` (the command's
    option), or with api the function and its keyword (a list of names is taken too)."""
    if api is not None:
        if methods is None:
            return M.engine_names(engine)
        try:
            names = tuple(n.strip() for n in methods.split(",") if n.strip()) if isinstance(methods, str) \
                else tuple(methods)
        except TypeError:
            raise InputError(api, f"{key}: expected method names (a list, or a comma-separated string) or None, "
                                  f"got {methods!r}") from None
        if not names:
            raise InputError(api, f"{key}: an empty list (give method names, or None for all)")
        for n in names:
            Options(n, vectors, highlight, engine=engine, precision=precision).validate(api=api)
        return names
    names = M.parse_list(methods, engine=engine)
    for n in names:
        M.require_engine(n, engine, key)
        Options(n, vectors, highlight, engine=engine, precision=precision).validate()
    return names


def runnable(scene, names, engine, named: bool, key) -> tuple:
    """(the names the engine runs on this scene, the ones a default list leaves out).
    A scan-line constant-L loop needs directional lights and an infinite viewer: a default
    list skips it; one the user named is an InputError naming `key`."""
    if engine != M.SCANLINE:
        return names, ()
    from .. import scanline
    from ..scanline.adapter import CONSTANT_L_ONLY
    left = tuple(n for n in names if not scanline.runs(scene, n))
    if left and named:
        raise InputError(key, f"{left[0]} {CONSTANT_L_ONLY}")
    return tuple(n for n in names if n not in left), left


def picture_names(methods) -> list:
    """Every file compare writes, the report last (it marks a complete set)."""
    return (["reference.png"] + [f"{n}{suffix}.png" for n in methods for suffix in ("", "-diff", "-flip")]
            + ["grid.png", "index.html", "report.json"])


def previous_set(out: Path) -> list:
    """The files an earlier compare wrote into `out`, from its report.json ([] if none)."""
    try:
        methods = json.loads((out / "report.json").read_text())["methods"]
        return picture_names(list(methods))
    except (OSError, ValueError, KeyError, TypeError):
        return []


def reference_options(highlight: str) -> Options:
    return Options(M.REFERENCE, "exact", highlight)


def measure(engine, scene, options: Options, ref_options: Options, last=None) -> tuple:
    """(the engine's float32 image, its float64 reference, what `last` takes next time): how
    compare, bench and the viewer measure a method. The reference is `ref_options` evaluated in
    float64 where this engine samples the surface (Engine.reference: GL's G-buffer, the scan-line
    engine's own raster); last: this call's third value from the same scene, so that a reference
    the frame's raster does not change is evaluated once."""
    frame = engine.render(scene, options, faces=engine.own_raster)
    key = engine.reference_key(frame)
    if last is not None and (key is None) == (last[0] is None) and (key is None or np.array_equal(key, last[0])):
        ref = last[1]
    else:
        ref = engine.reference(scene, ref_options, frame)
    return frame.rgba, ref, (key, ref)


def accuracy(engines, scene, names, vectors, highlight, progress=None, engine: str = DEFAULT_ENGINE,
             precision: str = DEFAULT_PRECISION):
    """{name: (engine's image, report entry, |diff| map, FLIP map)} and the float64 reference image;
    engines: a pyrender_app.engine.Engines (its GL engine current).

    Each engine is measured against the float64 evaluation of its own sampling (measure): GL
    against the perspective-correct barycentrics of its G-buffer; the scan-line engine against
    screen-space linear barycentrics on the pixels it covers itself (reference.screen_reference),
    so that an exact method differs by float32 rounding only. A scan-line entry adds its
    difference from the perspective-correct reference over the pixels both cover
    (`perspective_correct`, with the pixels only one covers counted on their own), and the pixels
    whose coverage differs from its own reference's (docs/scene-format.md: report.json)."""
    from . import metrics
    from ..scene.budget import check_compare

    check_compare(scene)   # the one frame-budget check of compare, pa.compare and bench

    ref_options = reference_options(highlight)
    gl_ref = ref = engines.gl.reference(scene, ref_options)
    last = (None, gl_ref)
    out = {}
    for name in names:
        options = Options(name, vectors, highlight, engine=engine, precision=precision)
        img, ref, last = measure(engines[engine], scene, options, ref_options, last)
        entry, diff, emap = metrics.evaluate(ref, img)
        if engine == M.SCANLINE:
            entry["coverage_mismatch_pixels"] = metrics.coverage_mismatch(ref, img)
            entry["perspective_correct"] = metrics.on_both(gl_ref, img)
        out[name] = (img, entry, diff, emap)
        if progress:
            progress()
    return out, ref


def report(scene: "Scene", results: dict, names, size, engine: str = DEFAULT_ENGINE,
           precision: str = DEFAULT_PRECISION) -> dict:
    """report.json's dict (docs/scene-format.md: report.json) of accuracy()'s results."""
    w, h = size
    return {"scene": str(scene.path), "width": w, "height": h, "reference": M.REFERENCE,
            "engine": engine, "precision": precision, "reference_sampling": SAMPLING[engine],
            "methods": {n: results[n][1] for n in names}}


@api("compare")   # unbound keywords; the values are checked below
def compare(scene: "Scene", methods: "Sequence[str] | str | None" = None, vectors: str | None = None,
            highlight: str = M.DEFAULT_HIGHLIGHT, renderer: "OffscreenRenderer | None" = None,
            engine: str = DEFAULT_ENGINE, precision: str = DEFAULT_PRECISION) -> dict:
    """report.json's dict for `scene`: each of `methods` (names; None: every method the engine runs)
    against the float64 evaluation of exact Phong with the same highlight, errors over covered pixels
    of clamped RGB, as `pyrender-app compare [--engine E --precision P]` writes it.

    renderer: an OffscreenRenderer to reuse (its GL context, programs and buffers); None makes one.
    Bad names or options raise InputError, as `pyrender-app compare` exits 2.
    """
    from ..offscreen import borrowed
    from ..scene.scene import require_scene

    require_scene("compare", scene)
    Options(M.REFERENCE, vectors, highlight, engine=engine, precision=precision).validate(api="compare")
    names = method_names(methods, vectors, highlight, engine, precision, "methods", api="compare")
    names, _ = runnable(scene, names, engine, methods is not None, "compare: methods")
    with borrowed("compare", renderer) as r, r.gl():
        results, ref = accuracy(r.engines(), scene, names, vectors, highlight, engine=engine, precision=precision)
        return report(scene, results, names, (ref.shape[1], ref.shape[0]), engine, precision)
