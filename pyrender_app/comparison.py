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

from . import methods as M
from .atomic import check_out_dir
from .errors import InputError
from .options import DEFAULT_ENGINE, DEFAULT_PRECISION, Options

if TYPE_CHECKING:
    from typing import Sequence

    from .offscreen import OffscreenRenderer
    from .scene import Scene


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
    from .budget import check_frame
    from .constants import COMPARE_BYTES_PER_PIXEL
    from .scene import load_scene

    engine, precision = getattr(args, "engine", DEFAULT_ENGINE), getattr(args, "precision", DEFAULT_PRECISION)
    names = M.parse_list(args.methods, engine=engine)
    for n in names:
        M.require_engine(n, engine, "--methods")
        Options(n, args.vectors, args.highlight, engine=engine, precision=precision).validate()
    scene = load_scene(args.scene).with_size(getattr(args, "width", None), getattr(args, "height", None))
    if engine == M.SCANLINE:
        # constant-L loops need directional lights: the default list skips them, a named one is an error
        from . import scanline
        from .scanline.adapter import CONSTANT_L_ONLY
        left = tuple(n for n in names if not scanline.runs(scene, n))
        if left and args.methods is not None:
            raise InputError("--methods", f"{left[0]} {CONSTANT_L_ONLY}")
        if left:
            print(f"skipped {', '.join(left)}: they need directional lights and an infinite viewer",
                  file=sys.stderr)
        names = tuple(n for n in names if n not in left)
    check_frame(scene.camera.width, scene.camera.height, COMPARE_BYTES_PER_PIXEL, "compare")
    out = check_out_dir(args.out)
    return Setup(scene, names, args.vectors, args.highlight, out, engine, precision)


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


def accuracy(renderer, scene, names, vectors, highlight, progress=None, engine: str = DEFAULT_ENGINE,
             precision: str = DEFAULT_PRECISION):
    """{name: (engine's image, report entry, |diff| map, FLIP map)} and the float64 reference
    image: perspective-correct (the GL G-buffer's barycentrics) for either engine."""
    from . import metrics
    from .engines import draw
    from .reference import reference_image

    ref = reference_image(renderer, scene, reference_options(highlight))
    out = {}
    for name in names:
        options = Options(name, vectors, highlight, engine=engine, precision=precision)
        img = draw(renderer, scene, options)
        entry, diff, emap = metrics.evaluate(ref, img)
        out[name] = (img, entry, diff, emap)
        if progress:
            progress()
    return out, ref


def report(scene: "Scene", results: dict, names, size) -> dict:
    """report.json's dict (docs/scene-format.md: report.json) of accuracy()'s results."""
    w, h = size
    return {"scene": str(scene.path), "width": w, "height": h, "reference": M.REFERENCE,
            "methods": {n: results[n][1] for n in names}}


def compare(scene: "Scene", methods: "Sequence[str] | str | None" = None, vectors: str | None = None,
            highlight: str = M.DEFAULT_HIGHLIGHT, renderer: "OffscreenRenderer | None" = None,
            engine: str = DEFAULT_ENGINE, precision: str = DEFAULT_PRECISION) -> dict:
    """report.json's dict for `scene`: each of `methods` (names; None: every method the engine runs)
    against the float64 evaluation of exact Phong with the same highlight, errors over covered pixels
    of clamped RGB, as `pyrender-app compare [--engine E --precision P]` writes it.

    renderer: an OffscreenRenderer to reuse (its GL context, programs and buffers); None makes one.
    Bad names or options raise InputError, as `pyrender-app compare` exits 2.
    """
    from .offscreen import OffscreenRenderer

    from .scene import require_scene

    require_scene("compare", scene)
    Options(M.REFERENCE, vectors, highlight, engine=engine, precision=precision).validate(api="compare")
    if methods is None:
        names = M.engine_names(engine)
        if engine == M.SCANLINE:   # as the command: what the engine runs on this scene
            from . import scanline
            names = tuple(n for n in names if scanline.runs(scene, n))
    else:
        names = tuple(n.strip() for n in methods.split(",") if n.strip()) if isinstance(methods, str) \
            else tuple(methods)
        if not names:
            raise InputError("compare", "methods: an empty list (give method names, or None for all)")
    for n in names:
        Options(n, vectors, highlight, engine=engine, precision=precision).validate(api="compare")
    own = renderer is None
    r = OffscreenRenderer() if own else renderer
    try:
        scene = r.unit_scene(scene)
        results, _ = accuracy(r.renderer, scene, names, vectors, highlight, engine=engine, precision=precision)
        return report(scene, results, names, r.renderer.size)
    finally:
        if own:
            r.release()
