"""Every hard case x every method stays finite, and stays close to
its own float64 formula wherever that formula is well conditioned.

One sweep (pyrender_app.analysis.stress.sweep) renders every case with every method,
vector mode and highlight, guarded and unguarded; the tests read its rows.
Expected values are the float64 twins in reference.py, never GPU output.
"""

from __future__ import annotations

import json
import re
from pathlib import Path

import numpy as np
import pytest

from pyrender_app.analysis import hardcases as HC
from pyrender_app.shading import methods as M
from pyrender_app.analysis import stress
from pyrender_app.shading.options import Options
from pyrender_app.gl.program import describe
from pyrender_app.gl.renderer import Renderer

GLSL_GUARDS = Path(__file__).resolve().parent.parent / "glsl" / "common" / "guards.glsl"

# Tolerance against a row's own float64 formula, clamped RGB, on pixels the
# audit finds well conditioned (no guarded vector shorter than 1e-3 of its
# operands, |N'.L| >= 1e-5, and a pow whose slope turns a 1e-6 rounding into
# less than 1e-2). There float32 rounding (~1e-7 relative per operation,
# a few hundred operations, long interpolation spans) stays below ~1.3e-3 on
# llvmpipe (shininess_10000's highlight is the largest); 4e-3 leaves room
# for other drivers' interpolation.
OWN_TOL = 4e-3
# Exact methods (phong, duff) against float64 phong on bounded cases, over
# every covered pixel: the same float32 rounding, nothing excluded.
EXACT_TOL = 4e-3


@pytest.fixture(scope="module")
def rows(ctx):
    results = stress.sweep(ctx, keep_images=False)
    return [r for res in results for r in res.rows]


def guarded(rows, case=None):
    return [r for r in rows if r["guarded"] and (case is None or r["case"] == case)]


def label(r):
    return f"{r['case']}/{r['method']}/{r['vectors']}/{r['highlight']}"


# --- the catalogue ----------------------------------------------------------

def test_catalogue_names_at_least_12_cases_each_with_one_sentence_why():
    names = [c.name for c in HC.CASES]
    assert len(names) >= 12 and len(set(names)) == len(names)
    for c in HC.CASES:
        assert re.fullmatch(r"[a-z0-9_.+-]+", c.name), c.name
        assert c.why.endswith(".") and "\n" not in c.why and len(c.why) > 40, c.name


def test_catalogue_scenes_are_small_and_what_they_claim():
    for c in HC.CASES:
        s = c.scene()
        assert s.camera.width <= 200 and s.camera.height <= 150, c.name
        assert np.allclose(np.linalg.norm(s.mesh.normals, axis=1), 1.0), c.name  # unit after loading, also for file normals
    # a few of the constructions, checked in float64 where they are exact by design
    away = HC.BY_NAME["normals_away"].scene()
    n = away.mesh.face_normals()
    assert np.allclose(n + away.mesh.normals[away.mesh.faces[:, 0]], 0.0)      # H = n + N = 0 at the centre
    on = HC.BY_NAME["point_light_on_vertex"].scene()
    assert any(np.array_equal(p, on.lights[0].position) for p in on.mesh.positions)
    at = HC.BY_NAME["point_light_at_centroid"].scene()
    assert any(np.array_equal(c, at.lights[0].position) for c in at.mesh.centroids())
    back = HC.BY_NAME["backlight"].scene()
    from pyrender_app.scene.camera import view_direction
    assert np.array_equal(back.lights[0].toward_light, -view_direction(back.camera))   # L = -V exactly
    degenerate = HC.BY_NAME["degenerate_triangles"].scene()
    t = degenerate.mesh.triangles
    area = np.linalg.norm(np.cross(t[:, 1] - t[:, 0], t[:, 2] - t[:, 0]), axis=1)
    assert (area == 0).sum() >= 4                                               # kept by the loader
    far = HC.BY_NAME["translated_1e5"].scene()
    assert np.all(far.mesh.positions > 9e4)


# --- the sweep: finite everywhere, bounded where defined ----------------------

def test_sweep_covers_every_case_method_and_vector_mode(rows):
    seen = {(r["case"], r["method"], r["vectors"], r["highlight"]) for r in guarded(rows)}
    for c in HC.CASES:
        for m in M.NAMES:
            for opt in stress.row_options(c, m):
                assert (c.name, m, opt.resolved_vectors(), opt.highlight) in seen
    positional = [c for c in HC.CASES if c.vectors == HC.ALL_VECTORS]
    assert len(positional) >= 8
    assert len(rows) == 2 * len(guarded(rows))     # each guarded row has its unguarded twin


@pytest.mark.parametrize("case", [c.name for c in HC.CASES])
def test_every_guarded_output_pixel_is_finite(rows, case):
    bad = [f"{label(r)}: {r['nonfinite_pixels']}" for r in guarded(rows, case) if r["nonfinite_pixels"]]
    assert not bad
    assert all(r["covered_pixels"] > 0 for r in guarded(rows, case))


@pytest.mark.parametrize("case", [c.name for c in HC.CASES if c.name != "rv_above_one"])
def test_every_method_stays_within_its_own_float64_formula(rows, case):
    rs = guarded(rows, case)
    assert rs
    for r in rs:
        err = r["max_abs_error_vs_own_conditioned"]
        # the comparison must not be vacuous: most pixels are well conditioned
        assert err is not None, label(r)
        assert err <= OWN_TOL, f"{label(r)}: {err:.3g} > {OWN_TOL}"


def test_ill_conditioned_pixels_are_a_small_part_of_each_case(rows):
    # except rv_above_one, where R.V = 1 at every pixel by construction
    for row in guarded(rows):
        if row["case"] != "rv_above_one":
            assert row["ill_conditioned_pixels"] <= 0.2 * row["covered_pixels"], label(row)


def test_exact_methods_match_float64_phong_where_the_answer_is_defined(rows):
    checked = 0
    for c in HC.CASES:
        if not c.bounded:
            continue
        for r in guarded(rows, c.name):
            if r["method"] in ("phong", "duff") and r["vectors"] == "exact":
                assert r["max_abs_error_vs_phong"] <= EXACT_TOL, label(r)
                checked += 1
    assert checked >= 2 * 12


def test_rv_above_one_highlight_never_exceeds_its_largest_value(ctx):
    # R.V = 1 in exact arithmetic at every pixel; the pow clamp keeps every
    # method's highlight at most ks (one light of intensity 1, ka = 0).
    s = HC.BY_NAME["rv_above_one"].scene()
    m = s.material
    top = np.asarray(m.color) * (m.ka + m.kd) + m.ks * np.asarray(m.specular_color)
    r = Renderer(ctx)
    for method in M.NAMES:
        img = r.render(s, Options(method))
        cov = img[..., 3] > 0.5
        assert cov.any()
        assert np.all(img[cov][:, :3] <= top + 1e-6), method
    r.release()


# --- which guard fires: float64 facts of the constructions -------------------

def fired(rows, case, method=None, vectors=None):
    out = set()
    for r in guarded(rows, case):
        if (method is None or r["method"] == method) and (vectors is None or r["vectors"] == vectors):
            out |= set(r["guards_fired"])
    return out


def test_guard_audit_names_the_guard_each_construction_needs(rows):
    assert "N.N" in fired(rows, "opposite_normals", "phong")
    assert "|F-P|^2 (Eq. 35)" in fired(rows, "point_light_on_vertex", "gouraud")
    assert "|F-c|^2 (k)" in fired(rows, "point_light_at_centroid", "phong", "reflect")
    assert "|F-c|^2 (k)" not in fired(rows, "point_light_at_centroid", "phong", "exact")
    assert "|L+V|^2 (Blinn)" in fired(rows, "backlight", "phong")
    assert "pow 0^0" in fired(rows, "spot_exponent_zero", "phong")
    # a plain sphere trips nothing
    assert fired(rows, "shininess_1") == set()


def test_audit_counts_below_the_floor_on_a_crafted_triangle():
    # N = 0 exactly at b = (1/2, 1/2, 0) of a triangle with opposite corner normals
    s = HC.BY_NAME["opposite_normals"].scene()
    tri = np.array([[0, 0, -1]])
    bary = np.array([[[0.5, 0.0, 0.5], [0.25, 0.5, 0.25], [0.0, 0.0, 0.0]]])
    a = stress.audit(s, Options("phong"), tri, bary)
    # face 0 corners: N0 = +z, N1 = -z, N2 = -z; b = (.5, 0, .5) gives N = 0
    assert a.stats["N.N"]["fired"] == 1
    assert a.ill.tolist() == [True, False]


# --- the unguarded demonstration ---------------------------------------------

def test_unguarded_is_an_opt_in_define_only():
    s = HC.BY_NAME["point_light_on_vertex"].scene()
    on, off = describe(s, Options("gouraud")).defines, describe(s, Options("gouraud", guards=False)).defines
    assert "UNGUARDED" not in on and off.pop("UNGUARDED") == 1 and off == on


def test_unguarded_demonstration_shows_what_the_guards_prevent(rows):
    demo = {label(r): r for r in rows if not r["guarded"]}
    # 0/0 at the vertex under the light: NaN spreads over the triangles around it
    assert demo["point_light_on_vertex/gouraud/exact/phong"]["nonfinite_pixels"] > 0
    # k = 1/|F - c| = inf on the triangle holding the light
    assert demo["point_light_at_centroid/phong/reflect/phong"]["nonfinite_pixels"] > 0
    assert all(r["demonstration"] for r in demo.values())


def test_every_guard_in_the_glsl_says_which_hard_case_needs_it():
    text = GLSL_GUARDS.read_text()
    for case in ("opposite_normals", "normals_away", "spot_pointing_away", "point_light_on_vertex",
                 "backlight", "point_light_at_centroid", "spot_exponent_zero", "rv_above_one"):
        assert case in HC.BY_NAME and case in text, case


# --- exit status and the report ----------------------------------------------

def synthetic_row(guarded, nonfinite):
    return {"case": "c", "method": "phong", "vectors": "exact", "highlight": "phong", "guarded": guarded,
            "demonstration": not guarded, "nonfinite_pixels": nonfinite, "max_abs_error_vs_phong": 0.0,
            "max_abs_error_vs_own": 0.0, "max_abs_error_vs_own_conditioned": 0.0,
            "ill_conditioned_pixels": 0, "covered_pixels": 1, "max_abs_diff_vs_guarded": 0.0, "guards_fired": [],
            "guards_near": [], "image": "img/x.png"}


def test_exit_status_counts_guarded_rows_only():
    info = {"name": "c", "why": "x.", "width": 1, "height": 1, "covered_pixels": 1, "bounded": True}
    demo_nan = stress.build_report([stress.CaseResult(info, [synthetic_row(True, 0), synthetic_row(False, 7)],
                                                      {})], ["phong"], "r")
    assert demo_nan["exit_status"] == 0
    assert demo_nan["summary"]["demonstration"]["nonfinite_pixels"] == 7
    product_nan = stress.build_report([stress.CaseResult(info, [synthetic_row(True, 1), synthetic_row(False, 0)],
                                                         {})], ["phong"], "r")
    assert product_nan["exit_status"] == 1


def test_stress_command_writes_json_html_and_pictures(tmp_path, monkeypatch, capsys):
    from pyrender_app.cli import main

    monkeypatch.setattr(HC, "CASES", (HC.BY_NAME["point_light_at_centroid"], HC.BY_NAME["backlight"]))
    out = tmp_path / "stress"
    assert main(["stress", "--out", str(out), "--methods", "phong,gouraud"]) == 0
    report = json.loads((out / "stress.json").read_text())
    assert [c["name"] for c in report["cases"]] == ["point_light_at_centroid", "backlight"]
    assert report["exit_status"] == 0 and report["methods"] == ["phong", "gouraud"]
    # phong x 3 vector modes + gouraud (exact only), backlight: 2 highlights each; x 2 (guarded, unguarded)
    assert len(report["rows"]) == 2 * ((3 + 1) + 2 * 2)
    assert {r["guarded"] for r in report["rows"]} == {True, False}
    html = (out / "stress.html").read_text()
    for r in report["rows"]:
        assert (out / r["image"]).is_file() and r["image"] in html
    assert "unguarded" in capsys.readouterr().out


def test_stress_command_exits_1_when_a_guarded_pixel_is_nan(tmp_path, monkeypatch):
    from pyrender_app.cli import main

    real = stress.run_case

    def poisoned(*args, **kwargs):
        res = real(*args, **kwargs)
        res.rows[0]["nonfinite_pixels"] = 3     # as if the guarded program had produced NaN
        return res

    monkeypatch.setattr(HC, "CASES", (HC.BY_NAME["shininess_1"],))
    monkeypatch.setattr(stress, "run_case", poisoned)
    assert main(["stress", "--out", str(tmp_path), "--methods", "phong"]) == 1
    assert json.loads((tmp_path / "stress.json").read_text())["exit_status"] == 1
