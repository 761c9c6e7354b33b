"""--engine scanline on the command line: the same files as the GL engine, the registry's
engines honoured (exit 2 with one line), bench's and claims' scan-line numbers present."""

from __future__ import annotations

import json
import subprocess

import numpy as np
import pytest
from PIL import Image

from helpers import MINIMAL_SCENE, PYTHON
from pyrender_app.shading import methods as M
from pyrender_app.cli import main


@pytest.fixture()
def scene(tmp_path):
    p = tmp_path / "s.toml"
    p.write_text(MINIMAL_SCENE)          # 64x48 icosphere, one directional light
    return p


def test_render_scanline_writes_gl_s_layout(scene, tmp_path, capsys):
    files = {}
    for engine in ("gl", "scanline"):
        raw, png = tmp_path / f"{engine}.npy", tmp_path / f"{engine}.png"
        assert main(["render", str(scene), "--engine", engine, "--raw", str(raw), "--output", str(png)]) == 0
        files[engine] = (np.load(raw), np.asarray(Image.open(png)))
    (g, gp), (s, sp) = files["gl"], files["scanline"]
    assert g.shape == s.shape == (48, 64, 4) and g.dtype == s.dtype == np.float32
    assert gp.shape == sp.shape and gp.dtype == sp.dtype == np.uint8
    # same pixels covered (pixel centres, culling), but for centres on an edge;
    # rows in the same order (row 0 at the top): the sphere's top and bottom rows agree
    assert np.mean((g[..., 3] > 0) != (s[..., 3] > 0)) < 0.01
    np.testing.assert_array_equal(sp[..., 3], np.where(s[..., 3] > 0, 255, 0))
    inner = (g[..., 3] > 0) & (s[..., 3] > 0)
    # screen-space against perspective-correct interpolation: close, not equal
    assert np.abs(g[..., :3] - s[..., :3])[inner].mean() < 0.02


def test_gl_refuses_scanline_only_methods_and_float64(scene, tmp_path, capsys):
    for extra in (["--method", "duff-eq33"], ["--method", "reflection-prev"], ["--precision", "float64"]):
        out = tmp_path / "x.png"
        assert main(["render", str(scene), "--output", str(out), *extra]) == 2
        err = capsys.readouterr().err.strip()
        assert len(err.splitlines()) == 1 and "--engine scanline" in err and err.split(": ")[2].startswith("--")
        assert not out.exists()
    for command in ("compare", "bench"):
        assert main([command, str(scene), "--methods", "phong,taylor", "--out", str(tmp_path / command)]) == 2
        err = capsys.readouterr().err.strip()
        assert err.startswith("pyrender-app: error: --methods: taylor") and "--engine scanline" in err
        assert not (tmp_path / command).exists()


def test_methods_lists_every_method_with_its_engines(capsys):
    assert main(["methods"]) == 0
    text = capsys.readouterr().out
    for m in M.ALL:
        block = text.split(f". {m.name}", 1)[1].split("\n", 2)[1]
        assert block.strip() == f"engines: {', '.join(m.engines)}; scan-line vector loop: {m.scanline.surface or 'none'}", \
            m.name
    assert set(M.engine_names("gl")) == set(M.NAMES)
    assert set(M.engine_names("scanline")) == set(M.ALL_NAMES)


def test_compare_and_bench_on_the_scanline_engine(scene, tmp_path, capsys):
    cmp, b = tmp_path / "cmp", tmp_path / "bench"
    assert main(["compare", str(scene), "--engine", "scanline", "--methods", "phong,duff-eq33",
                 "--out", str(cmp)]) == 0
    gl = tmp_path / "gl"
    assert main(["compare", str(scene), "--methods", "phong", "--out", str(gl)]) == 0
    r, rg = json.loads((cmp / "report.json").read_text()), json.loads((gl / "report.json").read_text())
    assert r.keys() == rg.keys() and rg["methods"]["phong"].keys() <= r["methods"]["phong"].keys()
    assert (r["engine"], r["precision"], rg["engine"]) == ("scanline", "float32", "gl")
    assert "screen-space" in r["reference_sampling"] and "perspective" in rg["reference_sampling"]
    # exact methods are exact against the reference the report names: float32 rounding only
    # (1e-4: a float32 R.V of ~40 ulps raised to n = 40), though screen-space and
    # perspective-correct interpolation differ by far more on this perspective view
    for name in ("phong", "duff-eq33"):
        m = r["methods"][name]
        assert m["max_abs_error"] < 1e-4 and m["coverage_mismatch_pixels"] == 0, name
        assert m["perspective_correct"]["max_abs_error"] > 10 * m["max_abs_error"], name
    page = (cmp / "index.html").read_text()
    assert "engine scanline, precision\nfloat32" in page and "vs perspective-correct" in page
    assert main(["bench", str(scene), "--engine", "scanline", "--precision", "float64", "--methods",
                 "phong,reflection", "--repeats", "2", "--frames", "3", "--out", str(b)]) == 0
    j = json.loads((b / "bench.json").read_text())
    assert j["frames_per_sample"] == 3   # --frames is honoured (it was ignored: 1 frame a sample)
    assert {"renderer", "gl_version", "width", "height", "repeats", "methods"} <= set(j)
    assert j["renderer"].startswith("scanline float64 (numba") and j["precision"] == "float64"
    for m in ("phong", "reflection"):
        e = j["methods"][m]
        assert {"median_ms", "min_ms", "max_ms", "relative_to_phong", "max_abs_error", "flip_mean",
                "ns_per_pixel", "setup_ns_per_span"} <= set(e)
        assert e["pixels"] == j["workload"]["covered_pixels"] > 0


def test_render_gl_does_not_import_numba(scene, tmp_path):
    code = ("import sys; from pyrender_app.cli import main; "
            f"rc = main(['render', {str(scene)!r}, '--output', {str(tmp_path / 'g.png')!r}]); "
            "print(rc, 'numba' in sys.modules)")
    out = subprocess.run([PYTHON, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.split()[-2:] == ["0", "False"]


def test_the_claims_scanline_measurements_time_the_engine_s_loops_in_pairs():
    from pyrender_app.claims import provider, scenes
    from pyrender_app.claims import scanline_claims as SC
    from pyrender_app.measure import opcount as C
    got = provider.check(SC.measure(repeats=3, size=(64, 48), span_scenes={"demo 64x48": scenes.demo().with_size(64, 48)}))
    # the compiled mix of every paper loop is its counted operations
    ir = {"adds": "fadd", "subs": "fsub", "muls": "fmul", "divs": "fdiv", "sqrts": "sqrt"}
    for loop, mix in got["mix"].items():
        assert {op: mix[ir[op]] for op in ir} == C.span_ops(M.LOOPS[loop].span), loop
    assert set(got["pairs"]) == set(provider.PAIRS)
    for p in got["pairs"].values():       # at least 6 rounds: enough for a 95% interval of the median
        assert len(p["ratios"]) >= 6 and min(p["ratios"]) > 0 and len(p["loops"]) == 2
    assert len(got["break_even"]["rounds"]) >= 6
    assert set(got["operations"]) == {f"{op} {kind}" for op in ("mul", "div", "sqrt") for kind in ("latency", "throughput")}
    assert {p["span_px"] for p in got["pairs"].values()} == {131072}   # the span docs/claims.md states
    assert sum(got["span_lengths"]["demo 64x48"]) > 100
    assert got["accuracy"][M.PHONG.name]["max_abs_error"] < 1e-4 < got["accuracy"][M.HYBRID.name]["max_abs_error"]


def test_the_point_light_pairs_compute_what_their_claims_compare():
    # Sections 5-6's experiment loops (looptime.POINT_LOOPS), float64: F - P advanced equals F - P
    # formed from the advanced P (to rounding); Eq. 36, Eq. 38 and Eq. 37 are close to the
    # normalized vectors they replace, not equal; every output varies along the span
    from pyrender_app.measure import looptime as T
    out = {}
    for lp in T.POINT_LOOPS:
        fn, head, st, o = T._args(lp, 512, np.float64)
        fn(*head, *T._fresh(st), *o)
        out[lp] = o[0]
        assert np.ptp(o[0]) > 1e-6, lp
    for a, b in ((T.FP_LOOP, T.PSUB_LOOP), (T.FP_RAW_LOOP, T.PSUB_RAW_LOOP)):
        np.testing.assert_allclose(out[a], out[b], rtol=0, atol=1e-12)
    for a, b in ((T.WRAP_LOOP, T.NORMALIZE_LOOP), (T.WRAP_VIEW_LOOP, T.NORMALIZE_VIEW_LOOP),
                 (T.SPOT37_LOOP, T.SPOT_NORMALIZE_LOOP)):
        assert 1e-9 < np.abs(out[a] - out[b]).max() < 0.01, a




def test_the_loop_timer_times_the_frames_own_vector_passes():
    # VECTOR_LOOPS run scanline/passes.vector_passes, the function the raster calls: a point
    # light's L by Eq. 35 and by Eq. 36 give close, different N'.L; both are timed
    from pyrender_app.measure import looptime as T
    from pyrender_app.scanline import passes as P
    out = {}
    for lp in T.VECTOR_LOOPS:
        fn, head, st, o = T._args(lp, 512, np.float64)
        assert fn is P.vector_passes
        fn(*head, *T._fresh(st), *o)
        out[lp] = o[0][0]
        assert np.ptp(out[lp]) > 1e-6, lp
    assert 1e-9 < np.abs(out[T.VECTOR_EXACT_LOOP] - out[T.VECTOR_WRAP_LOOP]).max() < 0.01
    ns = T.time_loops(tuple(T.VECTOR_LOOPS), rounds=2, n=4096)
    assert all(len(v) == 2 and min(v) > 0 for v in ns.values())
