"""`pyrender-app stress --out DIR`: every hard case x every method (pyrender_app/analysis/stress.py).

Writes DIR/stress.json, DIR/stress.html and DIR/img/*.png. Exit status 1 when a
guarded row has a NaN or Inf pixel, else 0: unguarded rows never change it.
"""

from __future__ import annotations

import json
import sys
import time
from pathlib import Path

from ..shading import methods as M
from ..atomic import check_out_dir, staged_folder, write_bytes, write_text
from ..analysis import hardcases as HC
from ..output.images import png_bytes
from ..output.pages import _fmt, stress_html
from ..gl.platforms import create_context, renderer_string
from ..analysis.stress import _json_default, build_report, sweep


def run(args) -> int:
    methods = M.parse_list(getattr(args, "methods", None))
    out = check_out_dir(args.out)
    ctx = create_context()
    t0 = time.perf_counter()
    results = _with_progress(ctx, methods)
    report = build_report(results, methods, renderer_string(ctx))
    report["seconds"] = round(time.perf_counter() - t0, 2)
    with staged_folder(out, ["img", "stress.json", "stress.html"]) as stage:   # old set or new, never a mix
        img_dir = stage / "img"
        img_dir.mkdir()
        for res in results:
            for name, pic in res.images.items():
                write_bytes(img_dir / name, png_bytes(pic))
        write_text(stage / "stress.json", json.dumps(report, indent=1, default=_json_default) + "\n")
        write_text(stage / "stress.html", stress_html(report))
    _print_summary(report, out)
    return report["exit_status"]


def _with_progress(ctx, methods):
    try:
        from rich.progress import Progress
    except ImportError:  # rich is a dependency; stay usable without it
        return sweep(ctx, methods)
    from rich.console import Console

    console = Console(stderr=True)
    with Progress(console=console, transient=True, disable=not console.is_terminal) as p:
        task = p.add_task("hard cases", total=len(HC.CASES))
        return sweep(ctx, methods, progress=lambda name: p.update(task, advance=1, description=name))


def _print_summary(report, out: Path):
    s = report["summary"]
    lines = [
        f"stress: {len(report['cases'])} hard cases x {len(report['methods'])} methods, "
        f"{s['product']['rows']} guarded rows in {report['seconds']} s on {report['renderer']}",
        f"  guarded (product):        {s['product']['rows_with_nonfinite']} rows with NaN/Inf "
        f"({s['product']['nonfinite_pixels']} pixels); max error vs own float64 formula away from "
        f"singularities {_fmt(s['product']['max_abs_error_vs_own_conditioned'])}",
        f"  unguarded (demonstration): {s['demonstration']['rows_with_nonfinite']} of "
        f"{s['demonstration']['rows']} rows with NaN/Inf ({s['demonstration']['nonfinite_pixels']} pixels)",
    ]
    for w in s["demonstration"]["where_nonfinite"]:
        lines.append(f"    unguarded NaN/Inf: {w}")
    for w in s["product"]["where_nonfinite"]:
        lines.append(f"    GUARDED NaN/Inf: {w}")
    lines.append(f"wrote {out / 'stress.json'} and {out / 'stress.html'}")
    print("\n".join(lines), file=sys.stdout)
