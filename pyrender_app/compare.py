"""`pyrender-app compare`: every method against the float64 evaluation of exact Phong.

Writes DIR/report.json (SPEC 5, exactly its keys), DIR/reference.png,
DIR/METHOD.png, DIR/METHOD-diff.png (|difference| heat map with its scale),
DIR/METHOD-flip.png (FLIP error map), DIR/grid.png and DIR/index.html.
The reference is Phong with exact vectors and the chosen --highlight, so a
method's error is what its own approximations (normals, vectors) cost.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from . import methods as M
from .atomic import check_out_dir, staged_folder, write_text
from .features import Options


@dataclass
class Setup:
    scene: object
    names: tuple
    vectors: str | None
    highlight: str
    out: Path


def setup(args) -> Setup:
    """Validate everything the command takes before any GL work (bad input -> InputError)."""
    from .budget import check_frame
    from .constants import COMPARE_BYTES_PER_PIXEL
    from .scene import load_scene

    names = M.parse_list(args.methods)
    for n in names:
        Options(n, args.vectors, args.highlight).validate()
    scene = load_scene(args.scene).with_size(getattr(args, "width", None), getattr(args, "height", None))
    check_frame(scene.camera.width, scene.camera.height, COMPARE_BYTES_PER_PIXEL, "compare")
    out = check_out_dir(args.out)
    return Setup(scene, names, args.vectors, args.highlight, out)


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
    return Options("phong", "exact", highlight)


def accuracy(renderer, names, vectors, highlight, progress=None):
    """{name: (GPU image, report entry, |diff| map, FLIP map)} and the float64 reference image."""
    from . import metrics
    from .reference import reference_image

    ref = reference_image(renderer, reference_options(highlight))
    out = {}
    for name in names:
        img = renderer.render(Options(name, vectors, highlight))
        entry, diff, emap = metrics.evaluate(ref, img)
        out[name] = (img, entry, diff, emap)
        if progress:
            progress()
    return out, ref


def run_compare(args) -> int:
    s = setup(args)
    from . import report as R
    from .images import png_bytes, save_png
    from .metrics import nice_scale
    from .platforms import create_context
    from .renderer import Renderer
    from .atomic import write_bytes

    renderer = Renderer(create_context(), s.scene)
    results, ref = accuracy(renderer, s.names, s.vectors, s.highlight)
    w, h = renderer.size

    report = {"scene": str(args.scene), "width": w, "height": h, "reference": "phong",
              "methods": {n: results[n][1] for n in s.names}}
    files = {"reference": "reference.png", "grid": "grid.png"}
    names = picture_names(s.names)
    with staged_folder(s.out, names, previous_set(s.out)) as stage:   # the folder swaps to the new set at the end
        save_png(stage / "reference.png", ref.astype(np.float32))
        rows = [[("reference: float64 phong", R.rgb8(ref))]]
        for name in s.names:
            img, entry, diff, emap = results[name]
            top = nice_scale(entry["max_abs_error"])
            f = {"image": f"{name}.png", "diff": f"{name}-diff.png", "flip": f"{name}-flip.png", "diff_top": top}
            files[name] = f
            dpic, fpic = R.diff_picture(diff, top), R.flip_picture(emap)
            save_png(stage / f["image"], img)
            write_bytes(stage / f["diff"], png_bytes(dpic))
            write_bytes(stage / f["flip"], png_bytes(fpic))
            rows.append([(name, R.rgb8(img)), (f"{name}: |diff|, max {entry['max_abs_error']:.2g}", dpic),
                         (f"{name}: FLIP, mean {entry['flip_mean']:.3f}", fpic)])
        write_bytes(stage / "grid.png", png_bytes(R.grid(rows)))
        write_text(stage / "index.html", R.index_html(report, files, s.vectors, s.highlight))
        write_text(stage / "report.json", json.dumps(report, indent=2) + "\n")

    print(f"{'method':<13}{'max_abs':>10}{'rmse':>10}{'flip':>8}{'nan':>6}  ({w}x{h}, vs float64 phong)")
    for name in s.names:
        m = report["methods"][name]
        print(f"{name:<13}{m['max_abs_error']:>10.3g}{m['rmse']:>10.3g}{m['flip_mean']:>8.4f}{m['nan_pixels']:>6}")
    print(f"wrote {s.out / 'index.html'}")
    return 0
