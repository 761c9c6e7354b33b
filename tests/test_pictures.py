"""Pictures a person looks at: the demo's framing, one background for uncovered pixels,
labels legible at 100%, plot labels that do not overlap, rounding said as rounding."""

from __future__ import annotations

import json

import numpy as np
import pytest
from PIL import Image

from helpers import REPO
from pyrender_app import cli
from pyrender_app.output import report as R
from pyrender_app.output.images import BACKGROUND, BACKGROUND8, BACKGROUND_CSS

DEMO = REPO / "assets" / "demo.toml"


def test_demo_is_framed_with_nothing_cut_off(ctx):
    from pyrender_app.shading.options import Options
    from pyrender_app.gl.renderer import Renderer
    from pyrender_app.scene.scene import load_scene

    r = Renderer(ctx)
    covered = r.render(load_scene(DEMO), Options("phong"))[..., 3] > 0.5
    r.release()
    assert covered.shape == (480, 640)
    for name, edge in (("top", covered[0]), ("bottom", covered[-1]), ("left", covered[:, 0]),
                       ("right", covered[:, -1])):
        assert edge.sum() == 0, f"{edge.sum()} covered pixels on the {name} edge"
    # and still a picture worth looking at: the torus fills a good part of the frame
    assert 0.25 < covered.mean() < 0.6


@pytest.fixture(scope="module")
def compared(tmp_path_factory):
    out = tmp_path_factory.mktemp("compare") / "cmp"
    assert cli.main(["compare", str(DEMO), "--width", "160", "--height", "120", "--out", str(out),
                     "--methods", "phong,gouraud,duff,reflection"]) == 0
    return out


def test_one_background_for_uncovered_pixels(compared):
    from pyrender_app.viewer import window as viewer

    assert viewer.BACKGROUND is BACKGROUND  # the window's clear colour is the same constant
    png = np.asarray(Image.open(compared / "gouraud.png"))
    uncovered = png[..., 3] == 0
    assert 0.2 < uncovered.mean() < 0.9
    assert (png[uncovered][:, :3] == 0).all()  # the PNG: transparent (alpha = coverage)
    for name in ("gouraud-diff.png", "gouraud-flip.png"):  # opaque pictures: the grey
        pic = np.asarray(Image.open(compared / name))[:120, :160]
        assert (pic[uncovered] == BACKGROUND8).all(), name
        assert not (pic[~uncovered] == BACKGROUND8).all(axis=-1).any(), name  # no heat colour is the grey
    # grid.png: every tile's corners (the demo has a margin) are the grey, up to resampling's rounding
    grid = np.asarray(Image.open(compared / "grid.png")).astype(int)
    tile_h = R.GRID_TILE_W * 120 // 160
    for x in (4, 4 + R.GRID_TILE_W + 4, 4 + 2 * (R.GRID_TILE_W + 4)):
        for y in (4 + R.LABEL_H + tile_h + 4 + R.LABEL_H + 2, 4 + R.LABEL_H + tile_h + 4 + R.LABEL_H + tile_h - 3):
            assert np.abs(grid[y, x + 2] - BACKGROUND8).max() <= 1, (x, y, grid[y, x + 2])
    page = (compared / "index.html").read_text()
    assert f"background: {BACKGROUND_CSS}" in page  # transparent PNGs shown on the same grey
    assert BACKGROUND_CSS == "#{:02x}{:02x}{:02x}".format(*(round(c * 255) for c in BACKGROUND))


def test_exact_methods_difference_maps_say_rounding(compared):
    page = (compared / "index.html").read_text()
    report = json.loads((compared / "report.json").read_text())
    for name in ("phong", "duff"):
        assert report["methods"][name]["max_abs_error"] < R.ROUNDING
        assert page.count("float32 rounding only") == 2
    assert R.diff_caption(1e-5, True, 8e-6) == "float32 rounding only"
    assert R.diff_caption(0.2, False, 0.1) == "|diff| x5"
    assert R.diff_caption(0.2, True, 0.1) == "|diff| x5"  # an exact method in error is not excused
    # and the picture itself carries the words (dark ink in the caption's place)
    strip = np.asarray(Image.open(compared / "phong-diff.png").convert("L"))[-R.TEXT_H:]
    middle = strip[:, strip.shape[1] // 4: 3 * strip.shape[1] // 4]
    assert (middle < 100).sum() > 150


def _ink_rows(gray: np.ndarray) -> int:
    rows = np.flatnonzero((gray < 100).any(axis=1))
    return int(rows.max() - rows.min() + 1) if len(rows) else 0


def test_grid_labels_are_legible_at_100_percent():
    # a 640x480 heat map shrunk into a grid tile: its strip and label are drawn at tile size
    heat = R.heat(np.tile(np.linspace(0, 1, 640), (480, 1)), 1.0, "magma")
    out = R.grid([[("phong: FLIP, mean 0.000", heat, (1.0, "magma", "FLIP"))]])
    assert out.shape[1] == R.GRID_TILE_W + 8
    gray = np.asarray(Image.fromarray(out).convert("L"))
    label = gray[4:4 + R.LABEL_H]
    strip_text = gray[-4 - R.TEXT_H:-4]
    # "phong", "0" and "1": cap height of 10+ pixels, the size of body text on a screen
    assert _ink_rows(label) >= 10
    assert _ink_rows(strip_text[:, :20]) >= 10 and _ink_rows(strip_text[:, -20:]) >= 10


def _result(points):
    m = {n: {"median_ms": t, "min_ms": 0.95 * t, "max_ms": 1.15 * t, "max_abs_error": e, "flip_mean": f}
         for n, (t, e, f) in points.items()}
    return {"scene": "demo", "width": 640, "height": 480, "renderer": "llvmpipe", "methods": m}


@pytest.mark.parametrize("points", [
    # the recorded demo bench: hybrid and newton sit close on the error axis, exact methods at 0
    {"phong": (1.97, 8.8e-6, 0.0), "gouraud": (0.83, 0.568, 0.146), "duff": (1.98, 8e-6, 0.0),
     "hybrid": (1.77, 0.10, 0.097), "reflection": (2.14, 0.0146, 0.013), "newton": (1.97, 0.128, 0.033),
     "unnormalized": (1.95, 0.55, 0.133)},
    # crowded: every method within a few percent in time and error, one at the right edge
    {f"m{i}": (2.0 + 0.03 * i, 0.1 * (1 + 0.05 * i), 0.05 + 0.002 * i) for i in range(7)},
])
def test_error_vs_time_labels_do_not_overlap(points):
    from pyrender_app.output.plots import MARKER_R_PX, figure

    fig = figure(_result(points))
    renderer = fig.canvas.get_renderer()
    for ax in fig.axes:
        frame = ax.get_window_extent(renderer)
        markers = [ax.transData.transform(line.get_xydata()[0]) for line in ax.lines if line.get_marker() == "o"]
        assert len(markers) == len(points)
        boxes = [t.get_window_extent(renderer) for t in ax.texts]
        named = sorted(n for t in ax.texts for n in t.get_text().split(", "))
        assert named == sorted(points)  # every method labelled once
        for i, a in enumerate(boxes):
            assert frame.x0 <= a.x0 and a.x1 <= frame.x1 and frame.y0 <= a.y0 and a.y1 <= frame.y1
            for mx, my in markers:  # no label covers a point
                r = MARKER_R_PX
                assert a.x1 <= mx - r or mx + r <= a.x0 or a.y1 <= my - r or my + r <= a.y0, (a, mx, my)
            for b in boxes[i + 1:]:
                assert a.x1 <= b.x0 or b.x1 <= a.x0 or a.y1 <= b.y0 or b.y1 <= a.y0, (a, b)
