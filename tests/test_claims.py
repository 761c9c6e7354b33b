"""`pyrender-app claims`: each verdict is computed from data (crafted measurements flip it),
the mathematical claims hold when checked independently of the command, and claims.json
has the keys of its contract."""

import copy
import json
import math
import subprocess

import numpy as np
import pytest
from helpers import APP, REPO, run_env

from pyrender_app.claims import catalogue as C
from pyrender_app.claims import arithmetic as counts, maths, provider, record as V, scenes

IDS = ("prop-2.1", "duff-op-count", "hybrid-op-count", "reflection-op-count", "reflection-faster-than-duff",
       "hybrid-faster-than-phong", "eq34-faster-than-eq33", "reflection-indistinguishable", "spot-narrower-eq37",
       "blinn-needs-higher-exponent", "interpolate-f-minus-p", "wrap-axis-fails", "break-even-span",
       "wrap-faster-than-normalize", "eq34-equals-eq17", "nh-advantage-small", "previous-vector-avoids-failure",
       "wrap-fails-near-opposite", "view-axis-best", "f1-normalized-edges", "division-slower-than-multiplication",
       "spot-recurrence-faster")


def ratios(median, lo=None, hi=None):
    """A ratio summary with quartiles lo..hi around the median."""
    lo = median - 0.01 if lo is None else lo
    hi = median + 0.01 if hi is None else hi
    return {"median": median, "q25": lo, "q75": hi, "min": lo - 0.01, "max": hi + 0.01, "ci95": [lo, hi],
            "rounds": 9}


def accuracy_case(triangles, flip, max_err):
    return {"triangles": triangles, "mean_span_px": 20.0,
            "methods": {"reflection": {"flip_mean": flip, "max_abs_error": max_err, "rmse": max_err / 10}}}


@pytest.fixture(scope="module")
def base():
    """Measurements: the mathematical ones real (cheap), the GL and CPU timings crafted."""
    demo = scenes.demo()
    return {
        "prop21": maths.prop21(samples=2000),
        "spot": maths.spot(samples=4001),
        "blinn": maths.blinn_fit(pairs=4000),
        "wrap": maths.wrap_axis(demo.mesh, [-x for x in demo.lights[0].direction], demo.camera.position,
                                samples_per_triangle=4),
        "fp": {"counts": counts.f_minus_p_counts()},
        "near_opposite": maths.wrap_near_opposite(samples=801),
        "previous": maths.previous_vector(pixels=100),
        "view_axis": maths.view_axis(demo.mesh, demo.camera.position, demo.camera.target, demo.camera.up,
                                     samples_per_triangle=2),
        "f1": maths.f1_normalized_edges(spans=20),
        "eq34_eq17": maths.eq34_equals_eq17(spans=10),
        "scanline": None,
        "counts": {"inner": counts.inner_counts(), "setup": counts.setup_counts()},
        "machine": {"cpu": "test cpu", "cores": 2, "renderer": "test renderer", "python": "3", "system": "x"},
        "gl": {"timing": {"demo": {"scene": "demo", "size": [64, 48],
                                   "ratios": {"hybrid/phong": ratios(0.9), "reflection/duff": ratios(1.1)}}},
               "vectors": {"scene": "demo", "size": [64, 48], "ratio": ratios(0.9)},   # measure() always times it
               "accuracy": {"cases": {"demo": accuracy_case(400, 0.013, 0.015),
                                      "blob": accuracy_case(1280, 0.001, 0.002)},
                            "refinement": [accuracy_case(80 * 4 ** k, 0.01 / 4 ** k, 0.01 / 2 ** k)
                                           for k in range(3)]}},
        "gpu": None,
    }


def verdict(claim, data):
    r = claim(data)
    assert r["verdict"] in V.VERDICTS
    if r["verdict"] == "conditional":
        assert r["measured"]["condition"]
    return r["verdict"]


def timed(pairs, **extra):
    """A scan-line provider's dict with these {pair: per-round ratios}."""
    from pyrender_app.claims.scanline_claims import pairs as loops
    return {"engine": "e", "pairs": {p: {"ratios": r, "decided": "different", "loops": list(loops()[p])}
                                     for p, r in pairs.items()}, **extra}


def changed(base, path, value):
    d = copy.deepcopy(base)
    *head, last = path
    node = d
    for k in head:
        node = node[k]
    node[last] = value
    return d


# --- every verdict flips with its data ---------------------------------------------

def test_prop21_verdict_follows_the_measured_difference(base):
    assert verdict(C.prop21, base) == "holds"
    assert verdict(C.prop21, changed(base, ["prop21", "max_abs_difference"], 1e-6)) == "fails"


@pytest.mark.parametrize("claim, loop", [(C.duff_op_count, "duff-diffuse"), (C.hybrid_op_count, "hybrid"),
                                         (C.reflection_op_count, "reflection-diffuse")])
def test_op_count_verdicts_follow_the_counts(base, claim, loop):
    assert verdict(claim, base) == "holds"
    wrong = dict(base["counts"]["inner"][loop], adds=base["counts"]["inner"][loop]["adds"] + 1)
    assert verdict(claim, changed(base, ["counts", "inner", loop], wrong)) == "fails"


def test_hybrid_gate_is_shown_and_not_charged_to_the_paper(base):
    r = C.hybrid_op_count(base)
    assert r["measured"]["measured"]["hybrid"]["adds"] == 6 and r["measured"]["paper"]["hybrid"]["adds"] == 5
    assert r["measured"]["not_in_the_papers_count"] == {"hybrid": {"adds": 1}}


def test_timing_verdicts_follow_the_ratios_and_name_the_engine(base):
    assert verdict(C.hybrid_faster_than_phong, base) == "holds"
    assert verdict(C.reflection_faster_than_duff, base) == "fails"
    tie = changed(base, ["gl", "timing", "demo", "ratios", "hybrid/phong"], ratios(0.99, 0.97, 1.02))
    assert verdict(C.hybrid_faster_than_phong, tie) == "fails"
    # the scan-line engine plugs in: faster there, slower on GL -> conditional, naming the engine
    engine = changed(base, ["scanline"], dict(timed({"reflection/duff": [0.8, 0.82, 0.79, 0.81, 0.8, 0.81],
                                                     "reflection/duff eq34": [1.1] * 6}),
                                              engine="scanline float32 (test)"))
    r = C.reflection_faster_than_duff(engine)
    assert r["verdict"] == "conditional" and "holds on scan-line engine" in r["measured"]["condition"]
    assert r["measured"]["scanline"]["engine"] == "scanline float32 (test)"
    assert r["measured"]["scanline"]["ratio"]["median"] == pytest.approx(0.805)
    assert r["measured"]["scanline"]["loops"] == {"a": "reflection_diffuse_span", "b": "duff_diffuse_span"}
    # the variant with Eq. 34 highlights is beside it and does not vote
    assert r["measured"]["scanline_eq34"]["ratio"]["median"] == pytest.approx(1.1)
    assert C.reflection_faster_than_duff(base)["measured"]["scanline"] == V.NOT_MEASURED
    assert "gl_demo" in r["measured"] and r["measured"]["gl_demo"]["engine"].startswith("GL")


def test_hybrid_is_timed_against_the_papers_phong_with_vector_phong_beside(base):
    data = changed(base, ["scanline"], timed({"hybrid/phong": [0.7] * 8, "hybrid/vector-phong": [0.3] * 8}))
    m = C.hybrid_faster_than_phong(data)["measured"]
    assert m["scanline"]["loops"]["b"] == "duff_eq34_span"
    assert m["scanline_vector_phong"]["loops"]["b"] == "phong_vector_span"


def test_eq34_verdict_follows_its_own_pair(base):
    assert verdict(C.eq34_faster_than_eq33, base) == "conditional"      # not timed: the condition said
    assert verdict(C.eq34_faster_than_eq33, changed(base, ["scanline"], timed({"eq34/eq33": [0.7, 0.72, 0.71] * 3}))) \
        == "holds"
    assert verdict(C.eq34_faster_than_eq33, changed(base, ["scanline"], timed({"eq34/eq33": [1.2, 1.25, 1.22] * 3}))) \
        == "fails"
    equal = changed(base, ["scanline"], timed({"eq34/eq33": list(np.linspace(0.995, 1.005, 30))}))
    r = C.eq34_faster_than_eq33(equal)
    assert r["verdict"] == "fails" and r["measured"]["outcome"] == "equal within 2%"


def test_an_interval_from_fewer_than_6_rounds_is_not_called_95_percent():
    assert "ci95" not in V.ratio_summary([0.9, 0.95, 1.0, 1.05, 1.1])
    assert V.ratio_summary([0.9, 0.95, 1.0, 1.05, 1.1])["range_only"]
    assert V.faster(V.ratio_summary([0.8, 0.82, 0.81])) == "holds"      # the range decides then
    assert "ci95" in V.ratio_summary([1.0] * 6)


def test_indistinguishable_verdict_follows_flip_and_max_error(base):
    assert verdict(C.reflection_indistinguishable, base) == "holds"
    coarse = changed(base, ["gl", "accuracy", "cases", "demo"], accuracy_case(400, 0.05, 0.2))
    r = C.reflection_indistinguishable(coarse)
    assert r["verdict"] == "conditional" and "demo" in r["measured"]["condition"]
    bad = copy.deepcopy(base)
    for c in list(bad["gl"]["accuracy"]["cases"].values()) + bad["gl"]["accuracy"]["refinement"]:
        c["methods"]["reflection"]["max_abs_error"] = 0.5
    assert verdict(C.reflection_indistinguishable, bad) == "fails"


def test_spot_verdict_follows_the_half_widths(base):
    assert verdict(C.spot_narrower_eq37, base) == "conditional"
    far = copy.deepcopy(base)
    far["spot"]["half_width_deg"] = {d: r for d, r in far["spot"]["half_width_deg"].items() if d > 1.0}
    assert verdict(C.spot_narrower_eq37, far) == "holds"
    near = copy.deepcopy(base)
    near["spot"]["half_width_deg"] = {d: r for d, r in near["spot"]["half_width_deg"].items() if d <= 1.0}
    assert verdict(C.spot_narrower_eq37, near) == "fails"


def test_blinn_verdict_follows_the_fit_and_the_angles(base):
    assert verdict(C.blinn_needs_higher_exponent, base) == "conditional"
    assert verdict(C.blinn_needs_higher_exponent, changed(base, ["blinn", "max_angle_excess_deg"], 0.0)) == "holds"
    low = copy.deepcopy(base)
    for f in low["blinn"]["fits"].values():
        f["factor"] = 0.9
    assert verdict(C.blinn_needs_higher_exponent, low) == "fails"


def test_wrap_axis_verdict_follows_the_errors(base):
    assert verdict(C.wrap_axis_fails, base) == "holds"
    assert verdict(C.wrap_axis_fails, changed(base, ["wrap", "light", "max_error_deg"], 0.5)) == "fails"
    assert verdict(C.wrap_axis_fails, changed(base, ["wrap", "view", "max_error_deg"], 0.5)) == "fails"
    assert verdict(C.wrap_axis_fails, changed(base, ["wrap", "face_normal", "max_error_deg"], 5.0)) == "fails"


def test_f_minus_p_verdict_follows_count_and_time(base):
    r = C.interpolate_f_minus_p(base)
    assert r["verdict"] == "holds" and r["measured"]["scanline"] == V.NOT_MEASURED      # by count alone
    fast = changed(base, ["scanline"], timed({"fp/p-then-subtract": [0.7] * 8}))
    assert verdict(C.interpolate_f_minus_p, fast) == "holds"
    slow = changed(base, ["scanline"], timed({"fp/p-then-subtract": [1.1] * 8}))
    r = C.interpolate_f_minus_p(slow)
    # an interval wholly above 1 reads slower, not "within the spread"
    assert r["verdict"] == "conditional" and "slower" in r["measured"]["condition"]


def test_a_small_effect_with_a_tight_interval_is_equal_not_slower():
    # within 1 +- 2% is checked before faster/slower: a 0.4% effect is not there (docs/claims.md)
    from pyrender_app.measure import looptime as T
    tight = V.ratio_summary(list(np.linspace(1.003, 1.005, 31)))
    assert tight["ci95"][0] > 1.0
    assert V.faster(tight) == "equal" and T.decided(tight) == "equivalent"
    assert V.faster(V.ratio_summary(list(np.linspace(1.03, 1.05, 31)))) == "fails"


def test_a_pairs_loops_run_adjacent_a_b_b_a_then_b_a_a_b(monkeypatch):
    # time_pairs' schedule, with a timer that records instead of timing
    from pyrender_app.measure import looptime as T
    log = []
    monkeypatch.setattr(T, "_timer", lambda loops, n, dt: lambda lp: log.append(lp) or 1.0)
    out = T.time_pairs({"p": ("a", "b"), "q": ("c", "d")}, V.ratio_summary, min_rounds=2, max_rounds=2)
    assert log == list("abbacddc") + list("dccdbaab")       # the pairs' order rotates too
    assert out["pairs"]["p"]["ratios"] == [1.0, 1.0] and out["pairs"]["p"]["span_px"] == T.SPAN_PX


def _ops(sqrt_ns, div_ns=1.0, mul_ns=0.25):
    return {"mul latency": [mul_ns] * 6, "div latency": [div_ns] * 6, "sqrt latency": [sqrt_ns] * 6,
            "mul throughput": [mul_ns / 4] * 6, "div throughput": [div_ns / 4] * 6, "sqrt throughput": [sqrt_ns / 4] * 6}


def test_wrap_verdict_says_which_of_its_two_pairs_holds(base):
    both = changed(base, ["scanline"], timed({"wrap/normalize": [0.8] * 8, "wrap-view/normalize": [0.7] * 8}))
    both = changed(both, ["gl", "vectors", "ratio"], ratios(0.8))
    assert verdict(C.wrap_faster_than_normalize, both) == "holds"
    one = changed(base, ["scanline"], timed({"wrap/normalize": [1.2] * 8, "wrap-view/normalize": [0.7] * 8},
                                            operations=_ops(1.1)))
    one = changed(one, ["gl", "vectors", "ratio"], ratios(0.8))
    r = C.wrap_faster_than_normalize(one)
    assert r["verdict"] == "conditional"
    cond = r["measured"]["condition"]
    assert "holds on scan-line Eq. 38" in cond and "scan-line Eq. 36 (L about S) (slower)" in cond
    assert r["measured"]["scanline_eq38"]["loops"]["a"].startswith("view: V' by Eq. 38")
    # a verdict that does not hold here says why: the square root is cheap on this CPU
    assert "1.10 divisions" in r["measured"]["why_not_faster_here"]


def test_spot_recurrence_verdict_follows_its_pair(base):
    assert verdict(C.spot_recurrence_faster, base) == "conditional"         # not timed: said so
    fast = changed(base, ["scanline"], timed({"spot-eq37/normalize": [0.8, 0.82, 0.81] * 3}))
    r = C.spot_recurrence_faster(fast)
    assert r["verdict"] == "holds" and r["measured"]["scanline"]["loops"]["b"] == "spot: S.L/|L|, recurrences"
    assert "why_not_faster_here" not in r["measured"]
    slow = changed(base, ["scanline"], timed({"spot-eq37/normalize": [1.1, 1.12, 1.11] * 3}, operations=_ops(0.9)))
    r = C.spot_recurrence_faster(slow)
    assert r["verdict"] == "fails" and "square root for 2 multiplications" in r["measured"]["why_not_faster_here"]


def test_break_even_verdict_weighs_the_span_lengths(base):
    r = C.break_even_span(base)
    assert r["verdict"] == "conditional" and r["measured"]["timed"] == V.NOT_MEASURED
    be = {"rounds": [4.0, 5.0, 6.0, 5.0, 5.0, 5.0], "costs": {}}
    long = changed(base, ["scanline"], {"engine": "e", "break_even": be,
                                        "span_lengths": {"demo": [50] * 9 + [2], "1080p": [100] * 10}})
    r = C.break_even_span(long)
    assert r["measured"]["timed"]["break_even_px"] == pytest.approx(5.0)
    assert r["measured"]["pixels_on_spans_that_pay_back"]["demo"] == pytest.approx(450 / 452)
    assert r["verdict"] == "holds"
    short = changed(long, ["scanline", "span_lengths"], {"demo": [3] * 10 + [40], "1080p": [100] * 10})
    r = C.break_even_span(short)
    assert r["verdict"] == "conditional" and "demo" in r["measured"]["condition"]
    never = changed(long, ["scanline", "break_even", "rounds"], [math.inf] * 6)
    assert verdict(C.break_even_span, never) == "fails"


def test_wrap_faster_verdict_follows_both_engines(base):
    assert verdict(C.wrap_faster_than_normalize, base) == "holds"                   # GL alone (no numba)
    assert verdict(C.wrap_faster_than_normalize, changed(base, ["gl", "vectors", "ratio"], ratios(1.1))) == "fails"
    both = changed(base, ["scanline"], timed({"wrap/normalize": [0.8] * 8}))
    assert verdict(C.wrap_faster_than_normalize, both) == "holds"
    both["gl"]["vectors"]["ratio"] = ratios(1.1)
    r = C.wrap_faster_than_normalize(both)
    assert r["verdict"] == "conditional" and "GL (demo) (slower)" in r["measured"]["condition"]


def test_eq34_equals_eq17_verdict_follows_the_difference(base):
    assert verdict(C.eq34_equals_eq17, base) == "holds"
    assert base["eq34_eq17"]["max_abs_difference"]["eq34_vs_eq17"] < 1e-12
    bad = changed(base, ["eq34_eq17", "max_abs_difference", "eq34_vs_eq17"], 1e-3)
    assert verdict(C.eq34_equals_eq17, bad) == "fails"


def test_nh_advantage_verdict_follows_counts_and_time(base):
    assert verdict(C.nh_advantage_small, base) == "conditional"                     # by count, untimed
    assert C.nh_advantage_small(base)["measured"]["counts_eq34_minus_nh"] == {
        "adds": 0, "subs": 1, "muls": 1, "divs": 0, "sqrts": 0}                       # the paper's 1 sub 1 mul
    assert verdict(C.nh_advantage_small, changed(base, ["scanline"], timed({"nh/rv": [0.97] * 8}))) == "holds"
    assert verdict(C.nh_advantage_small, changed(base, ["scanline"], timed({"nh/rv": [0.6] * 8}))) == "fails"
    wrong = dict(base["counts"]["inner"]["duff-blinn"], muls=0)
    assert verdict(C.nh_advantage_small, changed(base, ["counts", "inner", "duff-blinn"], wrong)) == "fails"


def test_previous_vector_verdict_follows_the_errors(base):
    assert verdict(C.previous_vector_avoids_failure, base) == "holds"
    assert verdict(C.previous_vector_avoids_failure,
                   changed(base, ["previous", "light", "max_error_previous_deg"], 5.0)) == "fails"
    fine = copy.deepcopy(base)
    for k in ("light", "normal"):
        fine["previous"][k]["max_error_fixed_deg"] = 0.1
    assert verdict(C.previous_vector_avoids_failure, fine) == "conditional"


def test_wrap_near_opposite_verdict_follows_the_curve(base):
    assert verdict(C.wrap_fails_near_opposite, base) == "holds"
    flat = copy.deepcopy(base)
    for c in flat["near_opposite"]["curves"].values():
        c["error_deg"] = [0.1] * len(c["error_deg"])
    assert verdict(C.wrap_fails_near_opposite, flat) == "fails"


def test_view_axis_verdict_follows_the_errors(base):
    r = C.view_axis_best(base)
    assert r["verdict"] == "conditional" and "per triangle" in r["measured"]["condition"]
    worse = changed(base, ["view_axis", "axes", "per triangle normalize(E - c)", "max_error_deg"], 99.0)
    assert verdict(C.view_axis_best, worse) == "holds"
    beaten = changed(base, ["view_axis", "axes", "view direction turned 30 deg", "max_error_deg"], 1e-6)
    assert verdict(C.view_axis_best, beaten) == "fails"


def test_f1_verdict_follows_f(base):
    assert verdict(C.f1_normalized_edges, base) == "holds"
    assert base["f1"]["interpolated edges"]["max_abs_rv_change"] > 1e-3      # F = 1 matters off unit edges
    assert verdict(C.f1_normalized_edges, changed(base, ["f1", "normalized edges", "max_abs_F_minus_1"], 0.1)) \
        == "fails"


def test_division_verdict_follows_the_latencies(base):
    assert verdict(C.division_slower_than_multiplication, base) == "conditional"    # untimed
    ops = {"mul latency": [1.0] * 8, "div latency": [3.0] * 8, "mul throughput": [0.2] * 8, "div throughput": [1.0] * 8}
    assert verdict(C.division_slower_than_multiplication, changed(base, ["scanline"], {"operations": ops})) == "holds"
    same = dict(ops, **{"div latency": [0.9] * 8})
    assert verdict(C.division_slower_than_multiplication, changed(base, ["scanline"], {"operations": same})) == "fails"
    some = dict(ops, **{"div latency": [1.5] * 8})
    assert verdict(C.division_slower_than_multiplication, changed(base, ["scanline"], {"operations": some})) \
        == "conditional"


def test_wrap_axis_shows_v_s_case_as_h_nears_zero(base):
    rows = base["wrap"]["view_near_zero_H"]
    assert rows[0]["H_length"] > rows[-1]["H_length"] and rows[-1]["H_length"] < 0.06
    errors = [r["error_deg"] for r in rows]
    assert errors == sorted(errors) and errors[-1] > 90 > 20 > errors[0]     # grows as |H| falls; lost near 0
    assert "|H| -> 0" in C.evaluate(base)[[c.__name__ for c in C.CLAIMS].index("wrap_axis_fails")]["measured"]["summary"]


def test_blinn_condition_says_where_the_reasoning_holds(base):
    r = C.blinn_needs_higher_exponent(base)
    assert "plane of incidence" in r["measured"]["condition"] and "low elevations" in r["measured"]["condition"]


def test_every_claim_is_in_the_catalogue_once(base):
    got = [r["id"] for r in C.evaluate(base)]
    assert got == list(IDS) and len(set(got)) == len(got)      # in the README table's order


def test_every_claim_function_is_listed_with_its_summary(base):
    # a claim is listed by the decorator that gives it its summary: a public function of the
    # catalogue taking the measurements that is not listed (so has no summary) fails here
    import inspect

    public = {f for n, f in vars(C).items() if inspect.isfunction(f) and f.__module__ == C.__name__
              and not n.startswith("_") and list(inspect.signature(f).parameters) == ["data"]}
    assert public - {C.evaluate} == set(C.CLAIMS) and len(C.CLAIMS) == len(IDS)
    for claim, r in zip(C.CLAIMS, C.evaluate(base)):
        assert isinstance(r["measured"]["summary"], str) and r["measured"]["summary"], claim.__name__
        assert r["measured"]["summary"] == claim.summary(r["measured"])


# --- the mathematics, checked independently ------------------------------------------

def test_prop21_holds_for_normals_of_any_length():
    m = maths.prop21(samples=5000, seed=9)
    assert m["max_abs_difference"] < 1e-12 and m["normal_lengths"][0] < 0.01 < 100 < m["normal_lengths"][1]


def test_eq10_reflects_l_about_n_of_any_length():
    """Independently of the claim's code: R from Eq. 10 is unit, makes the same angle with N as
    L does, and R + L lies along N."""
    rng = np.random.default_rng(5)
    for _ in range(100):
        N = rng.normal(size=3) * 10 ** rng.uniform(-3, 3)
        L = rng.normal(size=3)
        L /= np.linalg.norm(L)
        R = 2 * N * (N @ L) / (N @ N) - L
        n = N / np.linalg.norm(N)
        assert np.linalg.norm(R) == pytest.approx(1.0, abs=1e-12)
        assert R @ n == pytest.approx(L @ n, abs=1e-12)
        assert np.linalg.norm(np.cross(R + L, n)) < 1e-12


def test_spot_half_width_matches_the_closed_form():
    """Eq. 37 wraps S about H = S + d l: the wrapped angle is 2 atan2(d sin t, 1 + d cos t), so
    the half-width t solves sin(t - p/2) = sin(p/2) / d, p the exact half-width."""
    s = maths.spot(exponent=20.0, distances=(0.5, 1.0, 2.0, 8.0))
    p = math.acos(0.5 ** (1 / 20.0))
    for d, row in s["half_width_deg"].items():
        want = math.degrees(p / 2 + math.asin(math.sin(p / 2) / d))
        assert row["exact"] == pytest.approx(math.degrees(p), abs=0.01)
        assert row["literal"] == pytest.approx(want, abs=0.01), d
        assert row["scaled"] == pytest.approx(math.degrees(p), abs=0.01)
    assert s["half_width_deg"][8.0]["literal"] < s["half_width_deg"][2.0]["literal"] < math.degrees(p) \
        < s["half_width_deg"][0.5]["literal"]


def test_blinn_exponent_is_four_times_in_the_plane_and_less_over_the_hemisphere():
    """In the plane of incidence angle(N, H) is half angle(R, V): cos(a/2)^m ~ cos(a)^n near
    the peak needs m = 4n (second-order expansion). Over the hemisphere the fit is lower."""
    b = maths.blinn_fit(shininess=(100.0,), pairs=8000)
    assert b["in_plane"][100.0] == pytest.approx(4.0, rel=0.02)
    assert 1.5 < b["fits"][100.0]["factor"] < 4.0
    assert b["fits"][100.0]["rms_residual"] < b["fits"][100.0]["rms_residual_m_equal_n"]


def test_n_h_angle_can_exceed_r_v_angle_at_grazing_light_and_view():
    L, V = np.array([-0.746, -0.666, 0.0037]), np.array([0.813, 0.582, 0.0094])
    L, V, N = L / np.linalg.norm(L), V / np.linalg.norm(V), np.array([0.0, 0.0, 1.0])
    R = 2 * N * (N @ L) - L
    H = (L + V) / np.linalg.norm(L + V)
    assert math.acos(H @ N) > math.acos(R @ V) + math.radians(45)


def test_wrap_error_matches_the_closed_form_and_the_hard_case():
    psi = np.radians(np.linspace(1, 179, 50))
    for rho in (0.8, 0.95):
        want = np.degrees(np.abs(2 * np.arctan2(rho * np.sin(psi), 1 + rho * np.cos(psi)) - psi))
        np.testing.assert_allclose(maths.wrap_error_deg(psi, rho), want, atol=1e-6)
    assert maths.wrap_error_deg(psi, 1.0).max() < 1e-6          # a unit N: H is exactly halfway
    demo = scenes.demo()
    w = maths.wrap_axis(demo.mesh, [-x for x in demo.lights[0].direction], demo.camera.position,
                        samples_per_triangle=4)
    assert w["face_normal"]["max_error_deg"] < 1.0 < min(w["light"]["max_error_deg"], w["view"]["max_error_deg"])
    assert w["light"]["leaking_samples"] > 0 == w["face_normal"]["leaking_samples"]
    # the hard case: N nearly opposite the axis, so H = u + N nears 0 and N' flips toward u
    assert maths.wrap_error_deg(np.radians([179.0]), 0.95)[0] > 90.0


def test_counts_of_f_minus_p_and_of_span_setup_by_hand():
    assert counts.inner_counts()["hybrid-diffuse"] == {"adds": 1, "subs": 0, "muls": 0, "divs": 0, "sqrts": 0}
    c = counts.f_minus_p_counts()
    assert sum(c["interpolate_F_minus_P"].values()) == 3 and sum(c["interpolate_P_then_subtract"].values()) == 6
    s = counts.setup_counts()
    # Duff (m, k from the attribute planes): A, B: 2 dots; C, D, E: 3 dots + 1 mul (D = 2k.m);
    # dq0 = C + D: 1 add; d2q = 2C: 1 mul.  A dot is 3 mul + 2 add.
    assert s["duff-diffuse"] == {"adds": 4 + 6 + 1, "subs": 0, "muls": 6 + 10 + 1, "divs": 0, "sqrts": 0}
    # reflection: A1, B1, A2, B2: 4 dots; A, B, C (Eq. 30): 7 mul 1 add; D, E, F: 3 dots + 1 mul;
    # G = n.L: 1 dot; A - GD, C - GF, (B - GE): 3 mul 3 sub; dp0 = a + b: 1 add; d2p, d2q: 2 mul; dq0: 1 add
    assert s["reflection-diffuse"] == {"adds": 8 + 1 + 6 + 2 + 1 + 1, "subs": 3,
                                       "muls": 12 + 7 + 10 + 3 + 3 + 2, "divs": 0, "sqrts": 0}


def test_ratio_summary_confidence_interval_of_the_median():
    r = V.ratio_summary(np.linspace(0.80, 1.10, 31))          # sorted ranks 10 and 22 of 31
    assert r["ci95"] == pytest.approx([0.89, 1.01]) and r["median"] == pytest.approx(0.95)
    assert V.faster(r) == "tie"
    assert V.faster(V.ratio_summary(np.linspace(0.80, 1.02, 31))) == "holds"
    assert V.faster(V.ratio_summary(np.linspace(0.99, 1.30, 31))) == "fails"
    assert "ci95" not in V.ratio_summary([0.5]) and V.interval(V.ratio_summary([0.5])) == [0.5, 0.5]


def test_break_even_rule():
    assert V.break_even(20.0, 4.0) == 5.0
    assert V.break_even(20.0, 0.0) == math.inf
    assert V.break_even_verdict(math.inf, {"demo": 1.0})[0] == "fails"
    assert V.break_even_verdict(3.0, {"demo": 0.95, "1080p": 0.99})[0] == "holds"
    assert V.break_even_verdict(3.0, {"demo": 0.5, "1080p": 0.4})[0] == "fails"
    assert V.pays_back(10, [5, 10, 20]) == pytest.approx(30 / 35)


def test_mean_span_counts_runs_of_one_triangle():
    from pyrender_app.claims.gl import mean_span
    tri = np.array([[-1, 0, 0, 0, 1, 1], [2, 2, -1, -1, 2, 2]])
    assert mean_span(tri) == pytest.approx(9 / 4)


# --- the scan-line engine's measurements plug in --------------------------------------

def test_provider_absent_means_not_measured_and_present_means_used(monkeypatch):
    import pyrender_app.claims.scanline_claims as S
    monkeypatch.setattr(S, "measure", lambda repeats, precision: {
        "engine": "fake", "pairs": {"eq34/eq33": {"ratios": [0.7] * 6, "decided": "different"}}}, raising=False)
    got = provider.measure_scanline(3)
    assert got["engine"] == "fake"
    monkeypatch.setattr(S, "measure", lambda repeats, precision: {"ratio": {}}, raising=False)
    with pytest.raises(ValueError, match="unknown keys"):
        provider.measure_scanline(3)
    monkeypatch.setattr(S, "measure", lambda repeats, precision: {"pairs": {"x/y": {}}}, raising=False)
    with pytest.raises(ValueError, match="unknown pair"):
        provider.measure_scanline(3)


def test_demo_scene_is_the_asset():
    from pyrender_app.scene.scene import load_scene
    a, b = load_scene(REPO / "assets" / "demo.toml"), scenes.demo()
    assert (a.material, a.lights, a.camera) == (b.material, b.lights, b.camera)
    np.testing.assert_array_equal(a.mesh.positions, b.mesh.positions)


# --- the command --------------------------------------------------------------

@pytest.fixture(scope="module")
def claims_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("claims")
    p = subprocess.run(APP + ["claims", "--out", str(out), "--repeats", "1"], capture_output=True, text=True,
                       env=run_env(), timeout=300)
    return p, out


def test_claims_json_has_the_contract_keys(claims_run):
    p, out = claims_run
    assert p.returncode == 0, p.stderr
    doc = json.loads((out / "claims.json").read_text())
    got = {c["id"]: c for c in doc["claims"]}
    assert set(IDS) <= set(got)
    for c in doc["claims"]:
        assert tuple(c) == V.KEYS
        assert c["verdict"] in V.VERDICTS and isinstance(c["measured"], dict) and c["how"] and c["statement"]
        if c["verdict"] == "conditional":
            assert c["measured"]["condition"]
    for claim in ("reflection-faster-than-duff", "hybrid-faster-than-phong"):
        m = got[claim]["measured"]
        assert m["gl_demo"]["engine"].startswith("GL") and "median" in m["gl_demo"]["ratio"]
    html = (out / "claims.html").read_text()
    assert all(f"id='{i}'" in html for i in IDS) and html.count("data:image/png;base64,") >= 5
    assert not list(out.glob(".*.tmp*"))
    assert sorted(f.name for f in out.iterdir()) == ["claims.html", "claims.json"]   # no scratch left
    # stderr is a pipe here, not a terminal: a line per step says the run is alive
    steps = [ln for ln in p.stderr.splitlines() if ln.startswith("claims: step ")]
    assert len(steps) >= 6 and steps[0].startswith("claims: step 1/")


def test_claims_out_naming_a_file_exits_2(tmp_path):
    f = tmp_path / "file"
    f.write_text("x")
    p = subprocess.run(APP + ["claims", "--out", str(f)], capture_output=True, text=True, env=run_env())
    assert p.returncode == 2 and len(p.stderr.strip().splitlines()) == 1 and "Traceback" not in p.stderr


def test_readme_table_names_the_machine_and_never_a_gpu_timing(base, tmp_path):
    import sys
    sys.path.insert(0, str(REPO / "benchmarks"))
    import claims_table

    doc = {"claims": C.evaluate(base), "machine": base["machine"], "date": "today", "seconds": 1.0,
           "engines": {"gl": "test renderer", "scanline": "not yet measured", "gpu": "not measured"}}
    t = claims_table.table(doc)
    assert "`test renderer`" in t and "test cpu" in t
    rows = [r for r in t.splitlines() if r.startswith("| `")]
    assert len(rows) == len(IDS)
    timed_rows = [r for r in rows if r.startswith(("| `reflection-faster-than-duff`", "| `hybrid-faster-than-phong`"))]
    assert timed_rows and all(r.rstrip(" |").endswith("not measured") for r in timed_rows)
    gpu = copy.deepcopy(doc)
    with pytest.raises(SystemExit, match="software rasterizer"):
        claims_table.table(doc, dict(gpu, machine=dict(base["machine"], renderer="llvmpipe (LLVM 15)")))
    gpu["machine"] = dict(base["machine"], renderer="NVIDIA H100/PCIe/SSE2")
    with_gpu = claims_table.table(doc, gpu)
    assert "NVIDIA H100" in with_gpu
    row = next(r for r in with_gpu.splitlines() if r.startswith("| `hybrid-faster-than-phong`"))
    assert row.rstrip(" |").endswith("holds; demo: 0.900")
    readme = tmp_path / "README.md"
    readme.write_text(f"a\n{claims_table.BEGIN}\nSTALE ROW\n{claims_table.END}\nb\n"
                      f"{claims_table.PAIRS_BEGIN}\nSTALE PAIR\n{claims_table.PAIRS_END}\n")
    timed_doc = dict(doc, claims=C.evaluate(changed(base, ["scanline"], timed({"spot-eq37/normalize": [0.5] * 8}))))
    pairs = claims_table.pairs_table(timed_doc)
    claims_table.write_between_markers(readme, {(claims_table.BEGIN, claims_table.END): t,
                                                (claims_table.PAIRS_BEGIN, claims_table.PAIRS_END): pairs})
    text = readme.read_text()
    assert "STALE ROW" not in text and text.startswith("a\n") and "`prop-2.1`" in text
    assert "STALE PAIR" not in text and "| `spot-recurrence-faster` | scanline | S.L' by Eq. 37" in text
    assert "0.500 (0.500-0.500) | 8 |" in text and text.endswith(f"{claims_table.PAIRS_END}\n")


def _cluster(v, f, cells):
    """Vertex-clustering decimation: vertices snapped to a grid of `cells` per side, merged to
    their mean; triangles that collapse are dropped, duplicates kept once."""
    lo = v.min(axis=0)
    q = np.floor((v - lo) / np.ptp(v, axis=0).max() * cells).astype(np.int64)
    _, inv = np.unique(q, axis=0, return_inverse=True)
    inv = inv.ravel()
    nv = np.zeros((inv.max() + 1, 3))
    np.add.at(nv, inv, v)
    nv /= np.bincount(inv)[:, None]
    nf = inv[f]
    nf = nf[(nf[:, 0] != nf[:, 1]) & (nf[:, 1] != nf[:, 2]) & (nf[:, 0] != nf[:, 2])]
    _, first = np.unique(np.sort(nf, axis=1), axis=0, return_index=True)
    return nv, nf[np.sort(first)]


def test_reflection_on_a_real_model_of_the_papers_size(ctx, shared_spot):
    """spot.obj (5856 triangles) decimated to ~1.4k, as the paper's 1416-triangle statue: mean
    FLIP of reflection against float64 phong is under the claim's limit. (Its worst pixels are
    not: clustering leaves slivers whose vertex normals stray far from the face normal.)"""
    import dataclasses

    import trimesh

    from pyrender_app.claims import gl
    from pyrender_app.scene.mesh import mesh_from_arrays

    m = trimesh.load(shared_spot, force="mesh")
    v, f = _cluster(np.asarray(m.vertices), np.asarray(m.faces), 18)
    v = (v - v.mean(axis=0)) / np.abs(v - v.mean(axis=0)).max()
    assert 1200 <= len(f) <= 1700
    scene = dataclasses.replace(scenes.refined(1, 320, 320), mesh=mesh_from_arrays(v, f), path="spot, decimated")
    r = gl.accuracy(ctx, scene)["methods"]["reflection"]
    print(f"\nspot.obj decimated to {len(f)} triangles: reflection FLIP {r['flip_mean']:.4f}, "
          f"max error {r['max_abs_error']:.3f}")
    assert r["flip_mean"] <= C.FLIP_LIMIT
    assert r["max_abs_error"] < 0.5


def test_a_full_provider_leaves_no_scanline_part_unmeasured(base, monkeypatch):
    """What the scan-line engine returns (provider.py's contract) reaches every claim."""
    import pyrender_app.claims.scanline_claims as S

    rounds = [0.8, 0.82, 0.79, 0.81, 0.8, 0.8]
    full = {"engine": "scanline float32 (fake)",
            "pairs": {p: {"ratios": rounds, "decided": "different"} for p in provider.PAIRS},
            "rounds": 6, "ns_per_pixel": {"hybrid_span": 2.0},
            "break_even": {"rounds": [10.0] * 6, "costs": {}},
            "operations": {"mul latency": [1.0] * 6, "div latency": [3.0] * 6,
                           "mul throughput": [0.2] * 6, "div throughput": [1.0] * 6},
            "span_lengths": {"demo": [20] * 10},
            "accuracy": {"phong": {"flip_mean": 0.0, "max_abs_error": 0.0},
                         "reflection": {"flip_mean": 0.01, "max_abs_error": 0.01}}}
    monkeypatch.setattr(S, "measure", lambda repeats, precision: full, raising=False)
    data = copy.deepcopy(base)
    data["scanline"] = provider.measure_scanline(5)
    records = {r["id"]: r for r in C.evaluate(data)}
    assert V.NOT_MEASURED not in json.dumps({k: r["measured"] for k, r in records.items()})
    for claim in ("reflection-faster-than-duff", "hybrid-faster-than-phong", "eq34-faster-than-eq33",
                  "interpolate-f-minus-p"):
        assert records[claim]["measured"]["scanline"]["engine"] == "scanline float32 (fake)"
    assert records["eq34-faster-than-eq33"]["verdict"] == "holds"
    assert records["break-even-span"]["measured"]["timed"]["break_even_px"] == pytest.approx(10.0)


def test_without_numba_the_scanline_parts_are_not_measured(monkeypatch):
    # a GPU image without numba still runs claims: the GL timings, and "not measured" for the engine
    import sys

    from pyrender_app.claims.provider import measure_scanline

    monkeypatch.setitem(sys.modules, "numba", None)
    assert measure_scanline(repeats=1) is None


def test_the_accuracy_time_figure_one_colour_one_unit_labels_inside_near_the_top(base):
    # the claims page's one picture of what accuracy costs: GL frames and scan-line loops, each
    # method in its one colour in both panels, x relative to that engine's phong, every label
    # inside the figure, and the figure above the table of claims
    from helpers import point_colours

    from pyrender_app.claims import page
    from pyrender_app.output.plots import METHOD_COLOURS
    names = ["phong", "duff", "hybrid", "reflection"]
    data = changed(base, ["gl", "timing", "demo", "relative_to_phong"],
                   {"phong": 1.0, "duff": 0.98, "hybrid": 0.9, "reflection": 1.05, "gouraud": 0.6})
    data["gl"]["accuracy"]["cases"]["demo"] = {"triangles": 400, "methods": {
        n: {"flip_mean": f, "max_abs_error": f} for n, f in (("duff", 0.0), ("hybrid", 0.04), ("reflection", 0.01),
                                                             ("gouraud", 0.2))}}
    data["scanline"] = {"ns_per_pixel": {"phong_vector_span": 10.0, "duff_eq34_span": 3.0, "hybrid_span": 2.0,
                                         "reflection_eq34_span": 2.5},
                        "accuracy": {n: {"flip_mean": f, "max_abs_error": f} for n, f in
                                     (("phong", 0.0), ("duff", 0.0), ("hybrid", 0.04), ("reflection", 0.01))}}
    gl, sl = (dict(p[2]) for p in page.error_time_points(data))
    assert gl["phong"][0] == sl["phong"][0] == 1.0 and sl["duff"][0] == pytest.approx(0.3)
    fig = page.error_time_figure(data)
    assert point_colours(fig, names + ["gouraud"]) == {n: METHOD_COLOURS[n] for n in names + ["gouraud"]}
    renderer = fig.canvas.get_renderer()
    frame = fig.bbox
    for ax in fig.axes:
        labels = [t for t in ax.texts if t.get_text()]
        assert labels
        for t in labels:
            b = t.get_window_extent(renderer)
            assert frame.x0 <= b.x0 and b.x1 <= frame.x1 and frame.y0 <= b.y0 and b.y1 <= frame.y1, t.get_text()
    doc = {"claims": C.evaluate(data), "machine": dict(base["machine"]), "date": "today", "seconds": 1.0,
           "engines": {"gl": "test renderer", "scanline": "test", "gpu": "not measured"}}
    html = page.html(doc, data)
    assert html.index("id='accuracy-time'") < html.index("<table>")

