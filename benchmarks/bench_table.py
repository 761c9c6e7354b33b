"""Markdown table of a bench.json (docs/benchmarks.md), with the operation counts beside.

    python benchmarks/bench_table.py RUN1/bench.json [RUN2/bench.json]

With a second run of the same bench, adds its relative_to_phong and the
spread between the two (each method's |run2 / run1 - 1|), the repeatability
check of docs/benchmarks.md.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from pyrender_app.shading import methods as M  # noqa: E402


def ops(name: str) -> str:
    o = M.get(name).ops
    return f"{o['adds']} add, {o['muls']} mul, {o['divs']} div, {o['sqrts']} sqrt"


def table(a: dict, b: dict | None = None) -> str:
    w = a["workload"]
    head = (f"{a['scene']}, {a['width']}x{a['height']}, {w['covered_fraction']:.0%} covered, "
            f"{w['triangles']} triangles, {w.get('layers', 1)} layer(s); {a['repeats']} rounds x "
            f"{a['frames_per_sample']} frames; `{a['renderer']}`, {a['gl_version']}; {a['date']}")
    cols = ["method", "median ms", "min-max ms", "x phong"]
    if b:
        cols += ["x phong (run 2)", "spread"]
    cols += ["max abs error", "FLIP mean", "ops/fragment/light (our GLSL)", "paper's count (scan-line)"]
    lines = [head, "", "| " + " | ".join(cols) + " |", "|" + "---|" * len(cols)]
    worst = 0.0
    for name, m in a["methods"].items():
        row = [f"`{name}`", f"{m['median_ms']:.3f}", f"{m['min_ms']:.3f}-{m['max_ms']:.3f}",
               f"{m['relative_to_phong']:.3f}"]
        if b:
            r2 = b["methods"][name]["relative_to_phong"]
            spread = abs(r2 / m["relative_to_phong"] - 1)
            worst = max(worst, spread)
            row += [f"{r2:.3f}", f"{spread:.1%}"]
        row += [f"{m['max_abs_error']:.2g}", f"{m['flip_mean']:.4f}", ops(name), M.get(name).paper_ops or "-"]
        lines.append("| " + " | ".join(row) + " |")
    s = a.get("specialization")
    if s:
        extra = ""
        if b and b.get("specialization"):
            extra = f" (run 2: {b['specialization']['speedup']:.2f}x)"
        lines += ["", f"Specialization (Phong, {s['scene']}): specialized {s['specialized_ms']:.3f} ms, "
                      f"uber {s['uber_ms']:.3f} ms per frame: specialized is {s['speedup']:.2f}x faster{extra}."]
    if b:
        lines += ["", f"Largest spread of relative_to_phong between the two runs: {worst:.1%}."]
    return "\n".join(lines)


if __name__ == "__main__":
    runs = [json.loads(Path(p).read_text()) for p in sys.argv[1:3]]
    if not runs:
        sys.exit(__doc__)
    print(table(*runs))
