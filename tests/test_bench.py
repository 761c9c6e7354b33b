"""`bench`: bench.json's schema from real tiny runs, the interleaving harness, bad input.

No timing assertions: speed is measured in benchmarks, not in unit tests.
"""

import json

import pytest
from helpers import write_scene
from PIL import Image
from test_compare import SCENE

from pyrender_app.analysis import bench
from pyrender_app import cli
from pyrender_app.shading import methods as M

REQUIRED_KEYS = {"renderer", "gl_version", "width", "height", "repeats", "methods"}
METHOD_KEYS = {"median_ms", "min_ms", "max_ms", "relative_to_phong", "max_abs_error", "flip_mean"}
FAST = ["--repeats", "2", "--frames", "1", "--width", "40", "--height", "30"]


@pytest.fixture(scope="module")
def benched(tmp_path_factory):
    d = tmp_path_factory.mktemp("bench")
    scene = write_scene(d, SCENE)
    out = d / "out"
    assert cli.main(["bench", str(scene), "--out", str(out)] + FAST) == 0
    return out, json.loads((out / "bench.json").read_text())


def test_bench_schema(ctx, benched):
    out, b = benched
    from pyrender_app.gl.platforms import gl_version_string, renderer_string

    assert REQUIRED_KEYS <= set(b)
    assert b["renderer"] == renderer_string(ctx) and b["gl_version"] == gl_version_string(ctx)
    assert (b["width"], b["height"], b["repeats"]) == (40, 30, 2)
    assert list(b["methods"]) == list(M.NAMES)
    for name, m in b["methods"].items():
        assert set(m) == METHOD_KEYS, name
        assert all(isinstance(v, float) for v in m.values()), name
        assert 0 < m["min_ms"] <= m["median_ms"] <= m["max_ms"], name
        assert m["relative_to_phong"] > 0
    assert b["methods"]["phong"]["relative_to_phong"] == 1.0
    # accuracy columns are compare's: exact phong at rounding, no normalization far off
    assert b["methods"]["phong"]["max_abs_error"] < 1e-4
    assert b["methods"]["unnormalized"]["max_abs_error"] > 1e-3
    assert b["workload"]["covered_pixels"] > 0 and b["frames_per_sample"] == 1


def test_specialization_compares_the_same_picture(benched):
    out, b = benched
    s = b["specialization"]
    assert s["specialized_ms"] > 0 and s["uber_ms"] > 0
    assert s["speedup"] > 0
    # the uber program with its features switched off by uniforms must draw what the
    # specialized program draws, or the timing compares different work (float32 rounding only)
    assert s["max_abs_image_difference"] < 1e-5


def test_plot_is_a_png(benched):
    out, b = benched
    im = Image.open(out / "error_vs_time.png")
    assert im.format == "PNG" and im.width > 300 and im.height > 200


def test_phong_is_the_baseline_even_when_not_listed(tmp_path):
    scene = write_scene(tmp_path, SCENE)
    out = tmp_path / "out"
    assert cli.main(["bench", str(scene), "--methods", "duff,gouraud", "--no-specialization",
                     "--out", str(out)] + FAST) == 0
    b = json.loads((out / "bench.json").read_text())
    assert list(b["methods"]) == ["duff", "gouraud"]
    assert "specialization" not in b
    assert b["baseline_phong_ms"] > 0 and all(m["relative_to_phong"] > 0 for m in b["methods"].values())


def test_rounds_interleave_and_rotate(monkeypatch):
    order = []
    monkeypatch.setattr(bench, "_draw_frames", lambda renderer, vao, k, layers=1: order.append(vao) or 0.001 * k)
    samples = bench.time_variants({"a": (None, "a"), "b": (None, "b"), "c": (None, "c")}, repeats=3, frames=2)
    rounds = [order[i:i + 3] for i in range(0, len(order), 3)]
    assert len(rounds) == bench.WARMUP_ROUNDS + 3
    for r, got in enumerate(rounds):
        s = r % 3
        assert got == (["a", "b", "c"][s:] + ["a", "b", "c"][:s])
    assert {k: len(v) for k, v in samples.items()} == {"a": 3, "b": 3, "c": 3}   # warm-up not kept
    assert samples["a"][0] == pytest.approx(1.0)                              # ms per frame


def test_interleave_rotates_each_round_and_keeps_only_timed_rounds():
    from pyrender_app.interleave import interleave

    calls, ends = [], []
    samples = interleave("abc", 4, lambda k: calls.append(k) or len(calls), warmup=2,
                         after_round=lambda: ends.append(len(calls)))
    rounds = ["".join(calls[i:i + 3]) for i in range(0, len(calls), 3)]
    assert rounds == ["abc", "bca", "cab", "abc", "bca", "cab"]
    assert samples == {"a": [8, 10, 15, 17], "b": [9, 11, 13, 18], "c": [7, 12, 14, 16]}   # warm-up not kept
    assert ends == [9, 12, 15, 18]                                     # after each timed round only
    interleave("abc", 2, lambda k: calls.append(k) or 0.0, samples=samples)
    assert "".join(calls[18:]) == "bcacab"                             # the rotation goes on from round 4
    assert {k: len(v) for k, v in samples.items()} == {"a": 6, "b": 6, "c": 6}


def test_scanline_frame_modes_interleave_and_rotate(monkeypatch):
    """engine.timings: every method's four modes once a round, the order rotated round by round."""
    import numpy as np

    from pyrender_app.scanline import engine as E

    order = []
    monkeypatch.setattr(E, "prepare", lambda scene, options, restart=0: options.method)
    monkeypatch.setattr(E, "run", lambda fr, mode=0: order.append((fr, mode)) or (None, None, np.ones((2, 2), np.int64)))
    out = E.timings(None, ["phong", "duff"], repeats=3)
    timed = order[2:]                                                  # after one compile run per method
    labels = [(m, mode) for m in ("phong", "duff") for mode in range(4)]
    assert [timed[i:i + 8] for i in range(0, 24, 8)] == [labels[r:] + labels[:r] for r in range(3)]
    assert len(out["phong"]["frame_rounds_ms"]) == 3


def test_bench_bad_input_exits_2(tmp_path, capsys):
    scene = write_scene(tmp_path, SCENE)
    out = tmp_path / "out"
    assert cli.main(["bench", str(scene), "--methods", "phong,fast", "--out", str(out)] + FAST) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "--methods" in err and "fast" in err
    assert not out.exists()
    assert cli.main(["bench", str(tmp_path / "missing.toml"), "--out", str(out)] + FAST) == 2
    assert "missing.toml" in capsys.readouterr().err
    assert not out.exists()


def test_overdraw_layers_shade_the_same_picture(ctx, tmp_path):
    """Layers after the first pass the <= depth test: more fragments, the same image."""
    from pyrender_app.shading.options import Options
    from pyrender_app.gl.renderer import Renderer
    from pyrender_app.scene.scene import load_scene

    s = load_scene(write_scene(tmp_path, SCENE))
    r = Renderer(ctx)
    once = r.render(s, Options("phong"))
    _, vao = r.prepare(s, Options("phong"))
    bench._draw_frames(r, vao, 1, layers=3)
    assert (r.read() == once).all()


def test_relative_time_pairs_samples_of_the_same_round():
    import statistics

    from pyrender_app.interleave import round_ratios

    # same-round ratios 1, 2, 0.55 -> median 1 (a ratio of the medians would say 10 / 5 = 2)
    assert statistics.median(round_ratios([1.0, 10.0, 11.0], [1.0, 5.0, 20.0])) == pytest.approx(1.0)
    assert round_ratios([3.0, 3.3], [1.5, 1.65]) == pytest.approx([2.0, 2.0])
    # a round whose base came out <= 0 (a difference of two frame times) is left out, not inf or < 0
    assert round_ratios([1.0, 2.0, 3.0], [0.5, 0.0, -1.0]) == [2.0]


def test_one_timing_protocol_sizes_every_sample_and_takes_every_ratio():
    # the calibration and the ratio live once, in interleave.py: no timer restates them
    import re

    from helpers import REPO

    for path in (REPO / "pyrender_app").rglob("*.py"):
        if path.name == "interleave.py":
            continue
        text = path.read_text()
        where = path.relative_to(REPO)
        assert not re.search(r"ceil\([A-Za-z_.]*(TARGET|target)[A-Za-z_]* / ", text), f"{where}: a sample calibration"
        assert not re.search(r"def (paired_ratio|round_ratios|frames_per_sample|per_sample)\b", text), where


def test_per_sample_warms_up_then_sizes_a_sample_from_one_timed_frame():
    from pyrender_app.interleave import per_sample

    times = iter([5.0, 0.003])                           # the first (a compile) is not the one used
    assert per_sample(lambda: next(times), 0.1, 1000) == 34            # ceil(0.1 / 0.003)
    assert per_sample(lambda: 0.0, 0.1, 1000) == 1000                  # the floor keeps it finite, `most` caps it
    assert per_sample(lambda: 1.0, 0.1, 1000) == 1                     # a slow frame: one a sample


def test_a_difference_the_timer_did_not_resolve_is_never_reported_as_0():
    # the inner loop's ns/pixel is a difference of two frame times' medians: noise makes it <= 0
    # for a loop as short as Gouraud's under load; it was clamped and printed as "0.00 ns/pixel"
    from pyrender_app.commands.bench import _cell
    from pyrender_app.scanline.engine import _per, _unresolved
    assert _per(-2e-6, 1000) is None and _per(0.0, 1000) is None
    assert _per(3e-6, 1000) == pytest.approx(3.0)
    assert _per(1.0, 0) is None
    assert _unresolved([-2e-6, 1e-6, 0.5e-6], 1000) == ("below the timer's resolution: the median difference "
                                                        "is not above 0 (rounds -2.00 to 1.00 ns)")
    assert _cell(None, 8, ".2f", True).strip() == "<res" and _cell(None, 8, ".2f").strip() == "-"
