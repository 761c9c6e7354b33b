"""`advise` and `pa.advise`: the fastest method within an error budget, on the demo scene at
320x240 on both engines, its errors those compare measures, and bad input.

The timings come from bench's timer and differ from run to run, so what is asserted of them is
the rule the choice follows within one run (the fastest within budget, the Pareto front), never
a speed; the errors are deterministic and are compared with pa.compare's exactly.
"""

import json
import math
import subprocess

import pytest
from helpers import APP, REPO, point_colours, run_env

import pyrender_app as pa
from pyrender_app import cli
from pyrender_app.analysis.advise import METRICS, decide, pareto
from pyrender_app.shading import methods as M

DEMO = REPO / "assets" / "demo.toml"
SIZE = (320, 240)
TIGHT = 1e-4          # above float32 rounding (exact methods: ~1e-5), below every approximation (>= 5e-3)
FAST = {"repeats": 3, "frames": 1}   # the rule is tested, not the speed: few rounds suffice
KEYS = {"metric", "budget", "engine", "renderer", "methods", "choice", "pareto"}


def demo():
    return pa.load_scene(DEMO).with_size(*SIZE)


@pytest.fixture(scope="module")
def runs():
    """engine -> (engine, pa.compare's report, pa.advise's dict at TIGHT), each measured once."""
    done = {}

    def get(engine):
        if engine not in done:
            scene = demo()
            with pa.OffscreenRenderer() as r:
                report = pa.compare(scene, engine=engine, renderer=r)
                done[engine] = engine, report, pa.advise(scene, max_error=TIGHT, engine=engine, renderer=r, **FAST)
        return done[engine]
    return get


@pytest.fixture(params=["gl", M.SCANLINE])
def measured(request, runs):
    return runs(request.param)


def test_the_choice_is_within_budget_and_the_fastest_within_it(measured):
    _, _, a = measured
    assert KEYS <= set(a)
    ms = a["methods"]
    within = [n for n, m in ms.items() if m["error"] <= a["budget"]]
    assert within and a["choice"] in within
    assert all(ms[a["choice"]]["median_ms"] <= ms[n]["median_ms"] for n in within)
    assert all(m["within_budget"] == (m["error"] <= a["budget"]) for m in ms.values())
    assert all(m["median_ms"] > 0 and math.isfinite(m["median_ms"]) for m in ms.values())


def test_errors_are_compares_for_every_method_of_the_engine(measured):
    engine, report, a = measured
    assert list(a["methods"]) == list(report["methods"])   # every method compare runs on the scene
    assert set(M.engine_names(engine)) >= set(a["methods"]) >= set(M.engine_names("gl"))
    for n, m in a["methods"].items():
        assert m["error"] == report["methods"][n]["max_abs_error"], n


def test_a_budget_of_1e_4_picks_an_exact_method(measured):
    _, _, a = measured
    assert M.get(a["choice"]).exact
    assert {n for n, m in a["methods"].items() if m["within_budget"]} == \
        {n for n in a["methods"] if M.get(n).exact}


def test_the_pareto_front_is_every_method_no_other_beats_on_both(measured):
    _, _, a = measured
    ms = a["methods"]
    e, t = ({n: m[k] for n, m in ms.items()} for k in ("error", "median_ms"))
    dominated = {n for n in ms if any(t[o] <= t[n] and e[o] <= e[n] and (t[o], e[o]) != (t[n], e[n]) for o in ms)}
    assert set(a["pareto"]) == set(ms) - dominated
    assert [t[n] for n in a["pareto"]] == sorted(t[n] for n in a["pareto"])
    assert a["choice"] in a["pareto"]


def test_pareto_and_choice_rule_on_numbers_given():
    errors = {"a": 0.5, "b": 0.1, "c": 1e-6, "d": 0.2}
    times = {"a": 1.0, "b": 2.0, "c": 3.0, "d": 2.5}
    assert pareto(errors, times) == ["a", "b", "c"]
    assert decide("rmse", 0.15, "gl", "r", errors, times)["choice"] == "b"
    none = decide("rmse", 1e-9, "gl", "r", errors, times)
    assert none["choice"] is None and none["most_accurate"] == "c"


def test_cli_writes_advise_json_as_pa_advise_and_an_impossible_budget_gives_null(runs, tmp_path):
    _, _, a = runs("gl")
    out = tmp_path / "adv"
    p = subprocess.run(APP + ["advise", str(DEMO), "--max-error", "1e-12", "--width", "320", "--height", "240",
                              "--repeats", "3", "--frames", "1", "--out", str(out)],
                       capture_output=True, text=True, env=run_env(), timeout=600)
    assert p.returncode == 0, p.stderr
    lines = p.stdout.strip().splitlines()
    d = json.loads((out / "advise.json").read_text())
    assert len(lines) == 1 and "no method within" in lines[0] and f"most accurate is {d['most_accurate']}" in lines[0]
    assert d["choice"] is None and not any(m["within_budget"] for m in d["methods"].values())
    assert d["most_accurate"] == min(d["methods"], key=lambda n: d["methods"][n]["error"])
    # the same dict as pa.advise's, up to the times (another run) and what follows from them
    assert set(d) == set(a) | {"scene"}
    assert (d["metric"], d["engine"], d["renderer"], d["budget"]) == (a["metric"], a["engine"], a["renderer"], 1e-12)
    assert {n: m["error"] for n, m in d["methods"].items()} == {n: m["error"] for n, m in a["methods"].items()}
    assert d["pareto"] == pareto({n: m["error"] for n, m in d["methods"].items()},
                                 {n: m["median_ms"] for n, m in d["methods"].items()})
    assert (out / "advise.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


@pytest.mark.parametrize("argv, words", [
    (["--max-error", "-1"], "--max-error: expected a finite number >= 0"),
    (["--max-error", "nan"], "--max-error: expected a finite number >= 0"),
    (["--max-error", "x"], "--max-error: expected a number"),
    (["--max-error", "0.1", "--metric", "psnr"], "--metric"),
    (["--max-error", "0.1", "--engine", "scanline", "--vectors", "reflect", "--precision", "float16"], "--precision"),
])
def test_bad_cli_input_is_one_line_exit_2_and_no_output(tmp_path, capsys, argv, words):
    out = tmp_path / "never"
    assert cli.main(["advise", str(DEMO), *argv, "--out", str(out)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and words in err[0] and "advise" in err[0]
    assert not out.exists()


def test_a_missing_scene_is_one_line_naming_it(tmp_path, capsys):
    out = tmp_path / "never"
    assert cli.main(["advise", str(tmp_path / "nope.toml"), "--max-error", "0.1", "--out", str(out)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "nope.toml" in err[0]
    assert not out.exists()


@pytest.mark.parametrize("kwargs, words", [
    ({"max_error": "0.1"}, "advise: max_error: expected a finite number >= 0"),
    ({"max_error": -0.5}, "advise: max_error: expected a finite number >= 0"),
    ({"max_error": 0.1, "metric": "psnr"}, f"advise: metric: expected one of {', '.join(METRICS)}"),
    ({"max_error": 0.1, "engine": "vulkan"}, "advise: engine"),
    ({"max_error": 0.1, "repeats": 0}, "advise: repeats: expected an integer"),
    ({"max_error": 0.1, "frames": 1.5}, "advise: frames: expected an integer"),
    ({"max_error": 0.1, "renderer": "gl"}, "advise: renderer: expected a pyrender_app.OffscreenRenderer"),
])
def test_bad_api_input_raises_input_error_naming_the_keyword(kwargs, words):
    with pytest.raises(pa.InputError) as e:
        pa.advise(demo(), **kwargs)
    assert str(e.value).startswith(words), str(e.value)


def test_a_scene_that_is_not_one_is_named():
    with pytest.raises(pa.InputError, match="advise: scene: expected a pyrender_app.Scene"):
        pa.advise(str(DEMO), max_error=0.1)


def test_one_colour_per_method_in_advise_and_bench_plots():
    from matplotlib.colors import to_rgba

    from pyrender_app.output.plots import METHOD_COLOURS, advise_figure, figure

    assert set(METHOD_COLOURS) == set(M.ALL_NAMES) and len(set(METHOD_COLOURS.values())) == len(M.ALL_NAMES)
    names = ["phong", "gouraud", "reflection"]
    errors, times = {"phong": 1e-6, "gouraud": 0.5, "reflection": 0.01}, {"phong": 3.0, "gouraud": 1.0, "reflection": 2.0}
    adv = {**decide("max_abs_error", 0.02, "gl", "llvmpipe", errors, times), "width": 32, "height": 24}
    bench = {"renderer": "llvmpipe", "width": 32, "height": 24,
             "methods": {n: {"median_ms": times[n], "min_ms": times[n], "max_ms": times[n],
                             "max_abs_error": errors[n], "flip_mean": errors[n]} for n in names}}
    for fig in (advise_figure(adv), figure(bench)):
        assert point_colours(fig, names) == {n: METHOD_COLOURS[n] for n in names}
