"""`pyrender-app advise SCENE --max-error E --out DIR`: the fastest method within an error budget.

What it measures and how: pyrender_app/analysis/advise.py. Writes DIR/advise.json (docs/scene-format.md:
its layout) and DIR/advise.png, and prints one line: the choice, or that none is within the budget and
which method is the most accurate.
"""

from __future__ import annotations

import json

from ..analysis.advise import advise, check_budget, summary_line
from ..analysis.bench import _progress
from ..atomic import check_out_dir, staged_folder, write_bytes, write_text
from ..offscreen import OffscreenRenderer
from ..output.plots import advise_plot
from ..scene.scene import load_scene
from ..shading import methods as M
from ..shading.options import Options

FILES = ["advise.png", "advise.json"]


def run(args) -> int:
    budget = check_budget(args.max_error, "advise", "--max-error")
    Options(M.REFERENCE, args.vectors, args.highlight, engine=args.engine, precision=args.precision).validate()
    scene = load_scene(args.scene).with_size(args.width, args.height)
    out = check_out_dir(args.out)
    steps = 1 + args.repeats if args.engine != M.SCANLINE else 1
    with _progress(steps, "advise") as bar, OffscreenRenderer() as r:
        task = bar.add_task(f"advise ({args.engine})", total=steps) if bar else None
        advance = (lambda: (bar.advance(task), bar.refresh())) if bar else None
        result = advise(scene, budget, args.metric, args.engine, args.precision, args.vectors, args.highlight,
                        args.repeats, args.frames, renderer=r, progress=advance)
    result = {"scene": str(args.scene), **result}
    with staged_folder(out, FILES) as stage:
        write_bytes(stage / "advise.png", advise_plot(result))
        write_text(stage / "advise.json", json.dumps(result, indent=2) + "\n")
    print(f"{summary_line(result)}; wrote {out / 'advise.json'} and {out / 'advise.png'}")
    return 0
