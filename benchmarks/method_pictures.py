"""Regenerate the README's method pictures (docs/images/method-*.png).

    .venv/bin/python benchmarks/method_pictures.py [--scene assets/demo.toml] [--width 320 --height 240]

For each method of the registry, with its default options: the picture the real
renderer draws (RGB clamped to [0, 1], 8-bit, sRGB-encoded, alpha = coverage, as
`render` writes it, shown on the background grey), and its difference from the float64 evaluation of
phong (reference.py), max over the three clamped channels, shown as a heat
map from 0 (black) to DIFF_SCALE (and above: white-yellow). Prints the
markdown table of max abs error, RMSE and mean FLIP (pyrender_app.analysis.metrics,
the same as `compare`'s report.json) that the README shows.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(REPO))

from pyrender_app.analysis import metrics
from pyrender_app.shading import reference  # noqa: E402
from pyrender_app.output import report as R  # noqa: E402
from pyrender_app.shading.options import Options  # noqa: E402
from pyrender_app.output.images import write_png  # noqa: E402
from pyrender_app.shading.methods import METHODS  # noqa: E402
from pyrender_app.gl.platforms import create_context, renderer_string  # noqa: E402
from pyrender_app.gl.renderer import Renderer  # noqa: E402
from pyrender_app.scene.scene import load_scene  # noqa: E402

DIFF_SCALE = 0.05          # |error| that maps to the top of the colour map
COLORMAP = "inferno"


def save_scale(path: Path, width: int) -> None:
    """The colour bar: 0 .. DIFF_SCALE."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(width / 100, 0.55), dpi=100)
    fig.subplots_adjust(left=0.04, right=0.96, bottom=0.55, top=0.95)
    ax.imshow(np.linspace(0, 1, 256)[None, :], aspect="auto", cmap=COLORMAP, extent=(0, DIFF_SCALE, 0, 1))
    ax.set_yticks([])
    ticks = np.linspace(0, DIFF_SCALE, 6)
    ax.set_xticks(ticks, [f"{t:.2f}" for t in ticks[:-1]] + [f"≥{DIFF_SCALE:.2f}"], fontsize=7)
    fig.savefig(path)
    plt.close(fig)


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--scene", default=str(REPO / "assets" / "demo.toml"))
    p.add_argument("--width", type=int, default=320)
    p.add_argument("--height", type=int, default=240)
    p.add_argument("--out", default=str(REPO / "docs" / "images"))
    a = p.parse_args(argv)

    out = Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    scene = load_scene(a.scene).with_size(a.width, a.height)
    ctx = create_context()
    r = Renderer(ctx)
    gbuf = r.gbuffer(scene)
    phong = reference.reference_image(r, scene, Options("phong"), gbuf)
    covered = gbuf[0] >= 0

    rows = []
    for m in METHODS:
        img = r.render(scene, Options(m.name))
        # opaque, uncovered pixels on the one background grey, as compare's grid shows them
        write_png(out / f"method-{m.name}.png", R.rgb8(img))
        write_png(out / f"method-{m.name}-diff.png", R.heat(metrics.abs_diff(phong, img), DIFF_SCALE, COLORMAP, covered))
        rows.append((m.name, m.default_vectors, metrics.max_abs_error(phong, img), metrics.rmse(phong, img),
                     metrics.flip_mean(phong, img)))
    save_scale(out / "method-diff-scale.png", a.width)
    r.release()

    print(f"{Path(a.scene).name} at {a.width}x{a.height} on {renderer_string(ctx)}; "
          f"errors of clamped RGB over covered pixels against float64 phong")
    print("| method | vectors | max abs error | RMSE | mean FLIP |")
    print("| --- | --- | --- | --- | --- |")
    for name, vec, mx, rmse, flip in rows:
        print(f"| `{name}` | {vec} | {mx:.4f} | {rmse:.5f} | {flip:.4f} |")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
