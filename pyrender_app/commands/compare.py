"""`pyrender-app compare SCENE --out DIR`: every method against float64 phong.

Writes DIR/report.json (docs/scene-format.md: its layout), DIR/reference.png,
DIR/METHOD.png, DIR/METHOD-diff.png (|difference| heat map with its scale),
DIR/METHOD-flip.png (FLIP error map), DIR/grid.png and DIR/index.html.
"""

from __future__ import annotations

import json

import numpy as np

from ..shading import methods as M
from ..output import report as R
from ..atomic import staged_folder, write_bytes, write_text
from ..analysis.bench import _progress
from ..analysis.comparison import accuracy, picture_names, previous_set, report as make_report, setup
from ..output.images import png_bytes, write_png
from ..analysis.metrics import coverage, nice_scale
from ..output.pages import index_html
from ..offscreen import OffscreenRenderer


def run(args) -> int:
    s = setup(args)

    # a progress bar on stderr when it is a terminal: the float64 reference and a method each take seconds
    with _progress(len(s.names), "compare") as bar, OffscreenRenderer() as api, api.gl() as renderer:
        task = bar.add_task(f"compare ({s.engine}, {len(s.names)} methods)", total=len(s.names)) if bar else None
        advance = (lambda: (bar.advance(task), bar.refresh())) if bar else None
        results, ref = accuracy(api.engines(), s.scene, s.names, s.vectors, s.highlight, advance,
                                engine=s.engine, precision=s.precision)   # the Python API's renderer, as pa.compare
        w, h = renderer.size
    report = make_report(s.scene, results, s.names, (w, h), s.engine, s.precision)
    files = {"reference": "reference.png", "grid": "grid.png"}
    with staged_folder(s.out, picture_names(s.names), previous_set(s.out)) as stage:   # swaps in whole at the end
        write_png(stage / "reference.png", ref.astype(np.float32))
        rows = [[(f"reference: float64 {M.REFERENCE}", R.rgb8(ref))]]
        for name in s.names:
            img, entry, diff, emap = results[name]
            top = nice_scale(entry["max_abs_error"])
            caption = R.diff_caption(top, M.get(name).exact, entry["max_abs_error"])
            f = {"image": f"{name}.png", "diff": f"{name}-diff.png", "flip": f"{name}-flip.png", "diff_top": top,
                 "diff_caption": caption}
            files[name] = f
            covered = coverage(ref) | coverage(img)
            dpic, fpic = R.diff_picture(diff, top, covered, caption), R.flip_picture(emap, covered)
            write_png(stage / f["image"], img)
            write_bytes(stage / f["diff"], png_bytes(dpic))
            write_bytes(stage / f["flip"], png_bytes(fpic))
            rows.append([(name, R.rgb8(img)),
                         (f"{name}: |diff|, max {entry['max_abs_error']:.2g}", R.heat(diff, top, "inferno", covered),
                          (top, "inferno", caption)),
                         (f"{name}: FLIP, mean {entry['flip_mean']:.3f}", R.heat(emap, 1.0, "magma", covered),
                          (1.0, "magma", "FLIP"))])
        write_bytes(stage / "grid.png", png_bytes(R.grid(rows)))
        write_text(stage / "index.html", index_html(report, files, s.vectors, s.highlight))
        write_text(stage / "report.json", json.dumps(report, indent=2) + "\n")

    col = max(13, *(len(n) + 2 for n in s.names))
    scanline = s.engine == M.SCANLINE
    extra = f"{'cover≠':>8}{'vs persp':>10}" if scanline else ""
    print(f"{'method':<{col}}{'max_abs':>10}{'rmse':>10}{'flip':>8}{'nan':>6}{extra}  ({w}x{h}, {s.engine} "
          f"{s.precision}, vs float64 phong sampled {report['reference_sampling']})")
    for name in s.names:
        m = report["methods"][name]
        more = (f"{m['coverage_mismatch_pixels']:>8}{m['perspective_correct']['max_abs_error']:>10.3g}"
                if scanline else "")
        print(f"{name:<{col}}{m['max_abs_error']:>10.3g}{m['rmse']:>10.3g}{m['flip_mean']:>8.4f}{m['nan_pixels']:>6}"
              f"{more}")
    print(f"wrote {s.out / 'index.html'}")
    return 0
