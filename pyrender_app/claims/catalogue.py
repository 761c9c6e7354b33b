"""One function per claim: measurements (the dict command.measure gathers) -> record, each
listed in CLAIMS by @listed with its one-line summary of the numbers.

Pure: each reads only `data` and decides through record.py's rules, so a test
feeding crafted data flips the verdict. Thresholds are named here once.
"""

from __future__ import annotations

import numpy as np

from ..interleave import round_ratios
from ..shading import methods as M

from . import record as V
from .arithmetic import CLAIM_LOOPS
from .provider import PAIRS
from .record import NOT_MEASURED, record

PROP21_TOLERANCE = 1e-12          # float64: |Eq. 10 - Eq. 9| is rounding only
FLIP_LIMIT = 0.02                 # mean FLIP at or under this: hard to tell apart on a display
MAX_ERROR_LIMIT = 8 / 255         # and no pixel off by more than 8 of 255 levels
GPU_NOT_MEASURED = "not measured (the GL renderer here is a software rasterizer)"
WRAP_LIMIT_DEG = 1.0              # a wrapped normal within 1 degree of N/|N| is good


# --- one line of numbers per claim (measured["summary"]: README table, page) ------

def _fmt_counts(c):
    if not isinstance(c, dict):
        return str(c)
    return " ".join(f"{v:g} {k[:-1]}" for k, v in c.items() if v) or "0"


def _ratio(r):
    ci = r.get("ci95")
    spread = f"95% CI {ci[0]:.3f}-{ci[1]:.3f}" if ci else f"range {r['min']:.3f}-{r['max']:.3f}"
    return f"{r['median']:.3f} ({spread}, n={r['rounds']})"


def _s_counts(m):
    return "; ".join(f"{k}: {_fmt_counts(v)} (paper {_fmt_counts(m['paper'][k])})" for k, v in m["measured"].items())


def _s_timed(m, key="scanline", label="scan-line"):
    t = m.get(key)
    return f"{label} {_ratio(t['ratio'])}" if isinstance(t, dict) else f"{label}: not measured"


def _s_faster(m):
    parts = [_s_timed(m)] + [_s_timed(m, k, k.replace("scanline_", "scan-line, ")) for k in m
                             if k.startswith("scanline_")]
    parts += [f"GL {k[3:]} {_ratio(v['ratio'])}" for k, v in m.items() if k.startswith("gl_")]
    return "; ".join(parts)


def _s_indist(m):
    cases = "; ".join(f"{k} ({c['triangles']} tri): FLIP {c['flip_mean']:.4f}, max {c['max_abs_error']:.3f}"
                      for k, c in m["cases"].items())
    ref = ", ".join(f"{r['triangles']}: {r['flip_mean']:.4f}" for r in m["refinement"])
    return f"{cases}; icosphere FLIP by triangles {ref}"


def _s_spot(m):
    lit = m["literal_half_width_deg"]
    return (f"half-width (n = {m['exponent']:g}): exact {m['exact_half_width_deg']:.2f} deg; literal F - P: "
            + ", ".join(f"{a:.1f} at {d}" for d, a in lit.items() if d in ("0.5", "1.0", "2.0", "8.0"))
            + f"; scaled: {next(iter(m['scaled_half_width_deg'].values())):.2f}")


def _s_blinn(m):
    f = ", ".join(f"n={float(n):g}: {v:.2f}" for n, v in m["factor_by_n"].items())
    p = ", ".join(f"{v:.2f}" for v in m["in_plane_factor_by_n"].values())
    return (f"m/n over the hemisphere {f}; in the plane of incidence {p}; angle(N,H) > angle(R,V) "
            f"by up to {m['max_angle_excess_deg']:.0f} deg")


def _s_wrap(m):
    f, l, v = m["face_normal"], m["light"], m["view"]
    return (f"max error of N' with axis n {f['max_error_deg']:.2f} deg, L {l['max_error_deg']:.0f} deg "
            f"(|H| = {l['worst']['H_length']:.3f} there; {l['leaking_samples']} of {m['samples']} samples lit "
            f"from behind), V {v['max_error_deg']:.0f} deg (|H| = {v['worst']['H_length']:.3f})"
            + ("; V as the axis as |H| -> 0: " + ", ".join(f"{r['error_deg']:.0f} deg at |H| {r['H_length']:.2f}"
                                                        for r in m["view_near_zero_H"][::2])
               if m.get("view_near_zero_H") else ""))


def _s_fp(m):
    c = m["counts_per_pixel"]
    return (f"{sum(c['interpolate_F_minus_P'].values()):g} vs {sum(c['interpolate_P_then_subtract'].values()):g} "
            f"operations per pixel; " + _s_timed(m) + "; " + _s_timed(m, "scanline_no_normalize", "without L's normalization"))


def _s_break_even(m):
    s = m["setup_ops_per_span"]
    text = (f"setup {sum(s['reflection-diffuse'].values())} vs {sum(s['duff-diffuse'].values())} operations "
            f"per span")
    t = m.get("timed")
    if isinstance(t, dict):
        shares = ", ".join(f"{k} {100 * v:.0f}%" for k, v in m["pixels_on_spans_that_pay_back"].items())
        return text + f"; timed break-even {t['break_even_px']:.1f} px; pixels on spans that pay back: {shares}"
    return text + "; not timed"

def _s_prop21(m):
    return (f"max |Eq. 10 - Eq. 9| = {m['max_abs_difference']:.1e} over {m['samples']} normals of "
            f"length {m['normal_lengths'][0]:.0e}-{m['normal_lengths'][1]:.0e}")


def _s_eq34_eq17(m):
    return ("max |Eq. 34 - Eq. 17| = {eq34_vs_eq17:.1e}, |Eq. 34 - Eq. 33| = {eq34_vs_eq33:.1e}"
            .format(**m["max_abs_difference"]) + f" over {m['spans']} spans (float64)")


def _s_nh(m):
    return f"Eq. 34 - N.H: {_fmt_counts(m['counts_eq34_minus_nh'])} per pixel; " + _s_timed(m)


def _s_previous(m):
    return "; ".join(f"{k}: fixed axis {m[k]['fixed_axis']} max {m[k]['max_error_fixed_deg']:.0f} deg, previous vector "
                     f"{m[k]['max_error_previous_deg']:.3f} deg" for k in ("light", "normal"))


def _s_wrap_opposite(m):
    return "; ".join(f"|L| {k}: " + ", ".join(f"{v:.1f} deg at {x}" for x, v in r.items() if x in ("1", "0.2"))
                     + f", {r['worst at <= 0.15']:.0f} deg at <= 0.15"
                     for k, r in m["error_deg_by_S_plus_L"].items()) + " (||S + L||)"


def _s_view_axis(m):
    return "; ".join(f"{k}: max {a['max_error_deg']:.2f} deg" for k, a in m["axes"].items())


def _s_f1(m):
    return (f"unit edges: |F - 1| <= {m['normalized edges']['max_abs_F_minus_1']:.0e}, R.V "
            f"change {m['normalized edges']['max_abs_rv_change']:.0e}; interpolated edges: "
            f"R.V change {m['interpolated edges']['max_abs_rv_change']:.2f}")


def _s_division(m):
    if "ns" not in m:
        return "not timed"
    return (f"float32 latency div/mul {_ratio(m['latency_ratio'])}, throughput {_ratio(m['throughput_ratio'])}; "
            f"div {m['ns']['div latency']['median']:.2f} ns, mul {m['ns']['mul latency']['median']:.2f} ns")


_CLAIMS: list = []


def listed(summary):
    """Lists a claim function (data -> record) in CLAIMS, in the order of definition, with its
    summary (measured -> the one line of numbers the README table and the page show): a claim
    cannot be listed without one."""
    def register(fn):
        fn.summary = summary
        _CLAIMS.append(fn)
        return fn
    return register


# --- the claims, in the order of claims.json and the README table ---------------

def _scanline(data, key):
    s = data.get("scanline") or {}
    return s.get(key) or {}


def _engine(data):
    return (data.get("scanline") or {}).get("engine", "scanline")


@listed(summary=_s_prop21)
def prop21(data):
    m = data["prop21"]
    return record("prop-2.1", "2", "R = 2N(N.L)/(N.N) - L (Eq. 10) is the unit reflection vector "
                  "for a normal N of any length: no normalization needed.",
                  V.prop21(m["max_abs_difference"], PROP21_TOLERANCE),
                  dict(m, tolerance=PROP21_TOLERANCE),
                  "numpy float64: random unit N', L; N = N' scaled by 10^U(-3, 3); Eq. 10 from N "
                  "against Eq. 9 from N'.")


def _op_count(claim, data, statement, section):
    inner = data["counts"]["inner"]
    loops = CLAIM_LOOPS[claim]
    paper = {k: M.LOOPS[k].paper for k in loops}
    unstated = {k: M.LOOPS[k].unstated for k in loops if M.LOOPS[k].unstated}
    measured = {k: inner[k] for k in loops}
    # an operation the paper's count leaves out (hybrid's gate) is shown, and taken off before comparing
    compared = {k: {op: v[op] - unstated.get(k, {}).get(op, 0) for op in v} for k, v in measured.items()}
    m = {"paper": paper, "measured": measured, "counted_by": "the scan-line engine's own loops (measure/opcount.py)"}
    if unstated:
        m["not_in_the_papers_count"] = {k: {op: x for op, x in v.items() if x} for k, v in unstated.items()}
    mix = _scanline(data, "mix")
    if mix:
        m["compiled"] = {k: mix[k] for k in loops if k in mix}
    return record(claim, section, statement, V.counts_match(compared, paper), m,
                  "operations counted per pixel while each inner loop runs (each +, -, *, /, sqrt on a "
                  "counting number), over a 16-pixel span; 'compiled': the same loop's fadd, fsub, fmul, "
                  "fdiv and square roots per pixel in its optimized LLVM IR (float32).")


@listed(summary=_s_counts)
def duff_op_count(data):
    return _op_count("duff-op-count", data, "Duff's N.L/|N| costs 3 additions, 1 division and 1 square "
                     "root per pixel; with highlights: N.H 4 add 2 mul 1 div 1 sqrt, Eq. 17 5 add 2 div "
                     "1 sqrt, Eq. 33 4 add 1 sub 1 mul 2 div 1 sqrt, Eq. 34 4 add 1 sub 3 mul 1 div 1 sqrt.",
                     "1.2, 4.2")


@listed(summary=_s_counts)
def hybrid_op_count(data):
    return _op_count("hybrid-op-count", data, "Hybrid shading's specular R.V costs 4 additions and "
                     "1 division per pixel, no square root, plus 1 addition for the Gouraud diffuse.", "3")


@listed(summary=_s_counts)
def reflection_op_count(data):
    return _op_count("reflection-op-count", data, "Reflection shading's N'.L costs 4 additions and 1 "
                     "division per pixel; with highlights: N.H 6 add 2 mul 1 div, fast R.V 8 add 2 div, "
                     "Eq. 34 6 add 1 sub 3 mul 1 div.", "4, 4.3")


def _timed(data, pair):
    """The scan-line engine's record of a timed pair, or NOT_MEASURED."""
    p = _scanline(data, "pairs").get(pair)
    if not p:
        return NOT_MEASURED
    return {"engine": _engine(data), "what": dict(zip(("a", "b"), PAIRS[pair])),
            "loops": dict(zip(("a", "b"), p.get("loops") or ("?", "?"))), "ratio": V.ratio_summary(p["ratios"]),
            "span_px": p.get("span_px"), "decided": p.get("decided") or f"undecided after {len(p['ratios'])} rounds"}


def _why_not(data, m, trade: str):
    """Where the scan-line outcome is not 'faster': what the pair trades and what those operations
    cost on this CPU (float32 latencies), the reason a 2001 argument need not hold here."""
    t = m.get("scanline")
    if not isinstance(t, dict) or V.faster(t["ratio"]) == "holds":
        return
    ops = _scanline(data, "operations")
    text = f"the pair trades {trade}"
    if ops and "sqrt latency" in ops:
        med = {k: float(np.median(v)) for k, v in ops.items()}
        text += (f"; on this CPU a float32 square root's latency is {med['sqrt latency']:.2f} ns = "
                 f"{med['sqrt latency'] / med['div latency']:.2f} divisions = "
                 f"{med['sqrt latency'] / med['mul latency']:.1f} multiplications (throughput "
                 f"{med['sqrt throughput'] / med['div throughput']:.2f} divisions), where on the paper's "
                 "x87 hardware of 2001 it cost tens of cycles, many additions; what a loop saves by "
                 "dropping one can be less than the operations it adds")
    m["why_not_faster_here"] = text


TIMING_HOW = ("scan-line engine: time(a)/time(b) of the two compiled span loops per round, the two run "
              "adjacent (A B B A, the next round B A A B; the pairs' order rotated round by round), one "
              "thread, warm, each over the same 131072-pixel span (`span_px`), state in registers, set up "
              "by its own setup outside the timed region; sampled in batches until the 95% interval of the "
              "median ratio lies within 1 +- 2% or excludes 1 (at most 400 rounds); ")
GL_HOW = ("GL: time of whole frames per interleaved round (bench's harness: warm-up, order rotated, "
          "ctx.finish() + perf_counter). ")
RULE_HOW = ("Equal: the interval within 1 +- 2% (checked first); faster: wholly below 1; slower: wholly above.")


def _faster(claim, data, pair, statement, section, variants=(), trade=None):
    per, m = {}, {}
    for label, t in data["gl"]["timing"].items():
        if pair not in t["ratios"]:
            continue
        r = t["ratios"][pair]
        per[f"GL ({label})"] = V.faster(r)
        m[f"gl_{label}"] = {"engine": f"GL, {data['machine']['renderer']}", "ratio": r,
                            "scene": t["scene"], "size": t["size"]}
    m["scanline"] = _timed(data, pair)
    if isinstance(m["scanline"], dict):
        per["scan-line engine"] = V.faster(m["scanline"]["ratio"])
    for key, vpair in variants:
        m[key] = _timed(data, vpair)
    m["gpu"] = data.get("gpu") or GPU_NOT_MEASURED
    m["outcome_by_engine"] = {e: V.OUTCOME[v] for e, v in per.items()}
    if trade:
        _why_not(data, m, trade)
    how = TIMING_HOW + GL_HOW + RULE_HOW + (" The variants beside 'scanline' are reported, not voted." if variants else "")
    if not per:
        return record(claim, section, statement, ("conditional", "not timed here (no numba, no GL pair)"), m, how)
    return record(claim, section, statement, V.across_engines(per), m, how)


@listed(summary=_s_faster)
def reflection_faster_than_duff(data):
    return _faster("reflection-faster-than-duff", data, "reflection/duff",
                   "Reflection shading is faster than Duff's method in the inner loop: it trades the square "
                   "root for 1 addition (4 add 1 div against 3 add 1 div 1 sqrt), at the price of more setup "
                   "per scan line.", "4", (("scanline_eq34", "reflection/duff eq34"),),
                   "a square root for one addition")


@listed(summary=_s_faster)
def hybrid_faster_than_phong(data):
    return _faster("hybrid-faster-than-phong", data, "hybrid/phong",
                   "Hybrid shading (Gouraud diffuse, square-root-free specular: 5 add 1 div) is a very fast "
                   "method, faster than the paper's Phong shading (Duff's method with Eq. 34 highlights: "
                   "4 add 1 sub 3 mul 1 div 1 sqrt).", "3, 7", (("scanline_vector_phong", "hybrid/vector-phong"),),
                   "a square root and 3 multiplications for 1 addition")


def _single(claim, data, pair, statement, section, untimed):
    """A claim timed on the scan-line engine only."""
    m = {"scanline": _timed(data, pair)}
    if not isinstance(m["scanline"], dict):
        return record(claim, section, statement, ("conditional", untimed), m, TIMING_HOW + RULE_HOW)
    t = V.faster(m["scanline"]["ratio"])
    verdict = {"holds": ("holds", None), "fails": ("fails", None), "equal": ("fails", None),
               "tie": ("conditional", f"undecided: {m['scanline']['decided']}")}[t]
    m["outcome"] = V.OUTCOME[t]
    return m, verdict


@listed(summary=_s_timed)
def eq34_faster_than_eq33(data):
    statement = ("R.V by Eq. 34 (1 division, 3 multiplications) is probably faster than by Eq. 33 "
                 "(2 divisions, 1 multiplication), since a multiplication is many times faster than a "
                 "division.")
    got = _single("eq34-faster-than-eq33", data, "eq34/eq33", statement, "4.2",
                  "holds where a division costs more than two multiplications; the loops were not timed here")
    if isinstance(got, dict):
        return got
    m, verdict = got
    m["paper"] = {k: M.LOOPS[k].paper for k in (M.DUFF_EQ33.name, "duff-eq34")}
    return record("eq34-faster-than-eq33", "4.2", statement, verdict, m,
                  TIMING_HOW + RULE_HOW + " The two loops are Duff's with the same state; only the highlight line differs.")


@listed(summary=_s_indist)
def reflection_indistinguishable(data):
    acc = data["gl"]["accuracy"]
    cases = {label: {"triangles": a["triangles"], **a["methods"][M.REFLECTION.name]}
             for label, a in acc["cases"].items()}
    refinement = [{"triangles": a["triangles"], **a["methods"][M.REFLECTION.name]} for a in acc["refinement"]]
    m = {"engine": f"GL, {data['machine']['renderer']}", "cases": cases, "refinement": refinement,
         "flip_limit": FLIP_LIMIT, "max_error_limit": MAX_ERROR_LIMIT}
    all_cases = dict(cases, **{f"icosphere, {r['triangles']} triangles": r for r in refinement})
    return record("reflection-indistinguishable", "4.1",
                  "It is very hard for the human eye to distinguish reflection shading from Phong shading "
                  "(Figs. 2 and 3, a 1416-triangle statue).",
                  V.indistinguishable(all_cases, FLIP_LIMIT, MAX_ERROR_LIMIT), m,
                  "reflection (default vectors) rendered on the GL engine against the float64 evaluation of "
                  "phong, clamped RGB over covered pixels: mean FLIP (LDR) and max |error|, on the demo, a "
                  "generated lumpy sphere of about the paper's triangle count, and an icosphere refined "
                  "level by level.")


@listed(summary=_s_spot)
def spot_narrower_eq37(data):
    s = data["spot"]
    hw = s["half_width_deg"]
    exact = next(iter(hw.values()))["exact"]
    literal = {d: row["literal"] for d, row in hw.items()}
    m = {"exponent": s["exponent"], "exact_half_width_deg": exact,
         "literal_half_width_deg": {str(d): a for d, a in literal.items()},
         "scaled_half_width_deg": {str(d): row["scaled"] for d, row in hw.items()},
         "scaled_band_half_width_deg": s.get("scaled_band")}
    return record("spot-narrower-eq37", "5.1",
                  "With Eq. 37 (H = S + L, L = F - P unnormalized) the spot is narrower than with "
                  "ordinary normalization, since H is not halfway; so a smaller exponent n suffices.",
                  V.narrower(literal, exact), m,
                  "numpy float64: the spot factor (S.L)^n at angle theta from S, sampled every 0.009 "
                  "degrees; the half-width is where it first falls to 1/2: exact (Eq. 35), Eq. 37 with the "
                  "literal F - P of length ||F - P||, and Eq. 37 with F - P scaled to unit length at the "
                  "triangle's centroid (our reflect mode; the band: a point 5% nearer or farther).")


@listed(summary=_s_blinn)
def blinn_needs_higher_exponent(data):
    b = data["blinn"]
    factors = {str(n): f["factor"] for n, f in b["fits"].items()}
    m = {"fits": {str(n): f for n, f in b["fits"].items()}, "factor_by_n": factors,
         "in_plane_factor_by_n": {str(n): f for n, f in b.get("in_plane", {}).items()},
         "max_angle_excess_deg": b["max_angle_excess_deg"],
         "angle_excess_fraction_in_highlight": b.get("excess_fraction_in_highlight")}
    mean_factor = sum(factors.values()) / len(factors)
    verdict = V.higher_exponent(mean_factor, b["max_angle_excess_deg"])
    if verdict[0] == "conditional":
        plane = m["in_plane_factor_by_n"]
        frac = b.get("excess_fraction_in_highlight")
        verdict = ("conditional",
                   f"holds in the plane of incidence, where angle(N, H) is half angle(R, V) and m/n = "
                   f"{min(plane.values()):.2f}-{max(plane.values()):.2f}; over the hemisphere m/n is still "
                   f"{min(factors.values()):.2f}-{max(factors.values()):.2f}, but the 'always smaller angle' fails "
                   f"away from the plane at low elevations of L and V (angle(N, H) exceeds angle(R, V) by up to "
                   f"{b['max_angle_excess_deg']:.0f} deg"
                   + (f"; {100 * frac:.0f}% of the samples where the highlight shows)" if frac is not None else ")"))
    return record("blinn-needs-higher-exponent", "4.2",
                  "N.H is greater than R.V, so Blinn's highlight must be raised to a higher power to "
                  "produce the same result, since the angle between N and H is always smaller than the "
                  "angle between R and V.",
                  verdict, m,
                  "numpy float64: L and V uniform in solid angle over N's hemisphere; for each n, the m "
                  "minimizing the mean squared difference of (N.H)^m and max(R.V, 0)^n (bounded scalar "
                  "search on log m, scipy); in_plane: the same fit with L, V and N coplanar (the "
                  "textbook setting, where angle(N, H) is exactly half angle(R, V)).")


@listed(summary=_s_fp)
def interpolate_f_minus_p(data):
    f = data["fp"]
    ops_a, ops_b = f["counts"]["interpolate_F_minus_P"], f["counts"]["interpolate_P_then_subtract"]
    m = {"counts_per_pixel": f["counts"], "scanline": _timed(data, "fp/p-then-subtract"),
         "scanline_no_normalize": _timed(data, "fp/p-then-subtract raw")}
    t = m["scanline"]["ratio"] if isinstance(m["scanline"], dict) else None
    return record("interpolate-f-minus-p", "5",
                  "Interpolating F - P directly is faster than interpolating P and then subtracting it from F.",
                  V.cheaper(ops_a, ops_b, t), m,
                  "operations counted per pixel while each recurrence runs; time: two minimal loops with one "
                  "point light, the vector and its step in registers, that differ only in the claim: F - P "
                  "advanced (3 adds) against P advanced and F - P formed (3 adds, 3 subs), each then "
                  "normalizing L and taking N.L (the variant 'scanline_no_normalize': N.L of the unnormalized "
                  "L, the 3 subtractions against fewer other operations). " + TIMING_HOW + RULE_HOW)


@listed(summary=_s_wrap)
def wrap_axis_fails(data):
    w = data["wrap"]
    m = dict(w)
    return record("wrap-axis-fails", "4.1",
                  "Choosing L or V instead of the polygon's normal n as the vector wrapped about "
                  "H = n + N gives bad results when n + N comes close to 0.",
                  V.wrap_axis(w["face_normal"]["max_error_deg"],
                              min(w["light"]["max_error_deg"], w["view"]["max_error_deg"]), WRAP_LIMIT_DEG),
                  dict(m, limit_deg=WRAP_LIMIT_DEG),
                  "numpy float64 on the demo's torus: N interpolated at random barycentrics of every "
                  "triangle, N' by Eq. 27 about the face normal, about the key light's L and about the "
                  "local viewer's V = normalize(E - P); the error is "
                  "the angle from N' to N/|N|; leaking samples face away from the light yet come out lit.")


@listed(summary=_s_break_even)
def break_even_span(data):
    c = data["counts"]
    setup, inner = c["setup"], c["inner"]
    a, b = "duff-diffuse", "reflection-diffuse"
    m = {"setup_ops_per_span": setup, "inner_ops_per_pixel": {k: inner[k] for k in (a, b)},
         "counted_equal_cost_px": V.break_even(sum(setup[b].values()) - sum(setup[a].values()),
                                               sum(inner[a].values()) - sum(inner[b].values()))}
    be = _scanline(data, "break_even")
    how = ("setup and loop counted on the code the raster runs (each loop's setup function, Eq. 3-4 "
           "against Eq. 30-32); time: setup + loop per span over spans of 1-256 pixels, fitted per round "
           "by t(n) = setup + pixel n; break-even = extra setup / saving per pixel, per round (median, "
           "95% interval). The verdict weighs it against the lengths of the spans the engine draws on the "
           "demo and at 1080p: the share of pixels on spans that pay back (holds at >= 90% on every scene).")
    if not be:
        m["timed"] = NOT_MEASURED
        return record("break-even-span", "4", BREAK_EVEN_STATEMENT,
                      ("conditional", "pays back only where a square root costs more than an addition; not timed"),
                      m, how)
    rounds = [x for x in be["rounds"] if x == x]
    finite = [x for x in rounds if x != float("inf")]
    px = float(np.median(rounds)) if rounds else float("inf")
    lengths = _scanline(data, "span_lengths")
    fractions = {label: V.pays_back(px, ls) for label, ls in lengths.items()}
    m["timed"] = {"engine": _engine(data), "break_even_px": px,
                  "break_even": V.ratio_summary(finite) if len(finite) == len(rounds) and finite else None,
                  "costs_ns": be["costs"]}
    m["pixels_on_spans_that_pay_back"] = fractions
    m["span_length_median_px"] = {label: float(np.median(ls)) if ls else 0.0 for label, ls in lengths.items()}
    return record("break-even-span", "4", BREAK_EVEN_STATEMENT, V.break_even_verdict(px, fractions), m, how)


BREAK_EVEN_STATEMENT = ("Reflection shading is faster in the inner loop but requires a bit more computation in "
                        "the setup for each scan line: a long enough span pays the setup back.")


EQ_TOLERANCE = 1e-9             # float64 over 32-pixel spans: forward differences' rounding, far below 1e-9
SMALL_ADVANTAGE = 0.10          # "not that great": N.H's loop saves less than 10% of Eq. 34's time
MUCH_SLOWER = 2.0               # "much longer": a division at least twice a multiplication
NEAR_OPPOSITE = (1.0, 0.15)     # ||S + L|| where Eq. 36 is fine, and where it is "in trouble"
TROUBLE_DEG = 45.0


@listed(summary=_s_faster)
def wrap_faster_than_normalize(data):
    statement = ("Wrapping L about S (Eq. 36) and V about v (Eq. 38) is faster than normalizing F - P and "
                 "E - P per pixel (Sections 5.1, 6).")
    per, m = {}, {"scanline": _timed(data, "wrap/normalize"), "scanline_eq38": _timed(data, "wrap-view/normalize")}
    for key, label in (("scanline", "scan-line Eq. 36 (L about S)"), ("scanline_eq38", "scan-line Eq. 38 (V about v)")):
        if isinstance(m[key], dict):
            per[label] = V.faster(m[key]["ratio"])
    _why_not(data, m, "a square root for 5 additions, 3 subtractions and 4 multiplications (Eq. 36)")
    g = data["gl"]["vectors"]                           # measure() always times the GL pair
    m["gl_demo"] = {"engine": f"GL, {data['machine']['renderer']}", "ratio": g["ratio"], "scene": g["scene"],
                    "size": g["size"], "pair": "phong --vectors reflect / exact (point light, local viewer)"}
    per["GL (demo)"] = V.faster(g["ratio"])
    m["gpu"] = data.get("gpu") or GPU_NOT_MEASURED
    m["outcome_by_engine"] = {e: V.OUTCOME[v] for e, v in per.items()}
    verdict = V.across_engines(per)
    return record("wrap-faster-than-normalize", "5.1, 6", statement, verdict, m,
                  "scan-line engine, two pairs, each voting: 'scanline' L' by Eq. 36 about S against "
                  "L = (F - P)/|F - P| (Eq. 35), F - P advanced in both; 'scanline_eq38' V' by Eq. 38 about the "
                  "paper's v = [0, 0, -1] (v's zero components drop two additions, two products of H.v and two "
                  "subtractions of -v) against V = (E - P)/|E - P|; each loop then takes N.L' and does nothing "
                  "else (no spot base, no S.L). The condition names which pair holds. "
                  + TIMING_HOW + GL_HOW + RULE_HOW)


@listed(summary=_s_eq34_eq17)
def eq34_equals_eq17(data):
    e = data["eq34_eq17"]
    worst = e["max_abs_difference"]
    ok = max(worst.values()) <= EQ_TOLERANCE
    return record("eq34-equals-eq17", "4.2, 7",
                  "Eq. 34 (I_s = L_z - r s p s, s = 1/sqrt(q)) gives the same expression as Eq. 17, since "
                  "ss = 1/q: both forms of the reflection equation end up the same.",
                  ("holds", None) if ok else ("fails", None), dict(e, tolerance=EQ_TOLERANCE),
                  "the engine's Duff + Eq. 34, Duff + Eq. 17 (u/q) and Duff + Eq. 33 loops, each with its own "
                  "setup, run in float64 along random 32-pixel spans (random unit N1, L, V; N2 halfway to "
                  "another): the largest |difference| of their R.V; holds at or under the tolerance.")


@listed(summary=_s_nh)
def nh_advantage_small(data):
    inner = data["counts"]["inner"]
    diff = {op: inner["duff-eq34"][op] - inner["duff-blinn"][op] for op in M.OPS}
    m = {"counts_eq34_minus_nh": diff, "paper": {"subs": 1, "muls": 1}, "scanline": _timed(data, "nh/rv"),
         "small_advantage": SMALL_ADVANTAGE}
    counts_ok = diff == {"adds": 0, "subs": 1, "muls": 1, "divs": 0, "sqrts": 0}
    statement = ("With Eq. 34, R.V costs only 1 subtraction and 1 multiplication more than N.H, so the advantage "
                 "of N.H is not that great.")
    how = ("counted: the engine's Duff + Eq. 34 loop less its Duff + Blinn loop; time: time(N.H loop) / "
           f"time(Eq. 34 loop); small: N.H saves less than {100 * SMALL_ADVANTAGE:.0f}% (the whole interval "
           "above 0.9). " + TIMING_HOW)
    t = m["scanline"]
    if not counts_ok:
        return record("nh-advantage-small", "4.2", statement, ("fails", None), m, how)
    if not isinstance(t, dict):
        return record("nh-advantage-small", "4.2", statement,
                      ("conditional", "by count (1 sub, 1 mul); not timed here"), m, how)
    lo, hi = V.interval(t["ratio"])
    if lo > 1.0 - SMALL_ADVANTAGE:
        return record("nh-advantage-small", "4.2", statement, ("holds", None), m, how)
    if hi < 1.0 - SMALL_ADVANTAGE:
        return record("nh-advantage-small", "4.2", statement, ("fails", None), m, how)
    return record("nh-advantage-small", "4.2", statement,
                  ("conditional", f"by count; in time N.H saves {100 * (1 - t['ratio']['median']):.0f}%, "
                                  f"its interval reaching past {100 * SMALL_ADVANTAGE:.0f}%"), m, how)


@listed(summary=_s_previous)
def previous_vector_avoids_failure(data):
    p = data["previous"]
    cases = {k: p[k] for k in ("light", "normal")}
    fixed_fails = all(c["max_error_fixed_deg"] > WRAP_LIMIT_DEG for c in cases.values())
    prev_ok = all(c["max_error_previous_deg"] <= WRAP_LIMIT_DEG for c in cases.values())
    verdict = ("holds", None) if fixed_fails and prev_ok else ("fails", None) if fixed_fails else \
        ("conditional", "the fixed axis did not fail on these spans: nothing to avoid")
    return record("previous-vector-avoids-failure", "4.1, 5.1",
                  "Wrapping about the previous pixel's vector (H = N'_{n-1} + N_n, H = L'_{n-1} + L_n) gets "
                  "around the failure of a fixed axis whose sum with the vector nears 0.",
                  verdict, dict(p, limit_deg=WRAP_LIMIT_DEG),
                  "numpy float64, Eq. 27 along a 400-pixel span: L = F - P sweeping from 120 to 179 degrees "
                  "off S, |L| 0.9-1.1, wrapped about S (Eq. 36) and about the previous L'; N sweeping to 178 "
                  "degrees off L, wrapped about L and about the previous N' (first axis: the vector "
                  "normalized, as the engine's setup); error: the angle to the exact unit vector. Holds when the "
                  "fixed axis exceeds the limit and the previous vector stays within it.")


@listed(summary=_s_wrap_opposite)
def wrap_fails_near_opposite(data):
    w = data["near_opposite"]
    good_at, bad_at = NEAR_OPPOSITE
    rows = {}
    for length, c in w["curves"].items():
        sl, err = np.asarray(c["S_plus_L"]), np.asarray(c["error_deg"])
        rows[length] = {f"{x:g}": float(err[np.argmin(np.abs(sl - x))]) for x in (1.5, 1.0, 0.5, 0.2, 0.1, 0.05)}
        rows[length][f"worst at <= {bad_at:g}"] = float(err[sl <= bad_at].max())
    trouble = all(r[f"worst at <= {bad_at:g}"] > TROUBLE_DEG for r in rows.values())
    grows = all(r["1"] < r["0.5"] < r["0.2"] for r in rows.values())
    m = {"error_deg_by_S_plus_L": rows, "trouble_deg": TROUBLE_DEG, "lengths": w["lengths"]}
    return record("wrap-fails-near-opposite", "5.1",
                  "Eq. 36 (L wrapped about S, H = S + L) is in trouble whenever S + L is close to 0.",
                  ("holds", None) if trouble and grows else ("fails", None), m,
                  "numpy float64: L at angle psi from S with |L| 0.9, 0.99, 1.1 (F - P scaled near unit "
                  "length), psi up to 179.99 degrees; the error of Eq. 36's L' (angle to L/|L|) against "
                  f"||S + L||. Holds when the error grows as ||S + L|| falls and exceeds {TROUBLE_DEG:g} "
                  f"degrees at ||S + L|| <= {bad_at:g} for every length.")


@listed(summary=_s_view_axis)
def view_axis_best(data):
    v = data["view_axis"]
    axes = v["axes"]
    paper = "view direction turned 0 deg"
    constant = {k: a for k, a in axes.items() if k.startswith("view direction")}
    best_constant = min(constant, key=lambda k: constant[k]["max_error_deg"])
    per = "per triangle normalize(E - c)"
    m = dict(v, paper_axis=paper)
    if best_constant != paper:
        verdict = ("fails", None)
    elif axes[per]["max_error_deg"] < axes[paper]["max_error_deg"]:
        verdict = ("conditional", f"best of the constant axes (max {axes[paper]['max_error_deg']:.2f} deg); an "
                                  f"axis per triangle, normalize(E - c), does better ({axes[per]['max_error_deg']:.3f} "
                                  "deg) at one normalization per triangle")
    else:
        verdict = ("holds", None)
    return record("view-axis-best", "6",
                  "v = [0, 0, -1], the middle of the view field, is the best choice of axis to wrap V about (Eq. 38).",
                  verdict, m,
                  "numpy float64 on the demo's front faces: V = E - P scaled per triangle (k = 1/|E - c|, the "
                  "engine's reflect mode) wrapped by Eq. 38 about the view direction normalize(E - T) (the "
                  "paper's [0, 0, -1] in eye space), about it turned 30, 60 and 90 degrees, and about "
                  "normalize(E - c) per triangle; error: the angle to V/|V|; best: the smallest maximum.")


@listed(summary=_s_f1)
def f1_normalized_edges(data):
    f = data["f1"]
    norm, raw = f["normalized edges"], f["interpolated edges"]
    holds = norm["max_abs_F_minus_1"] <= EQ_TOLERANCE and norm["max_abs_rv_change"] <= EQ_TOLERANCE
    return record("f1-normalized-edges", "3",
                  "With normalized normals on the edges, F = m.m = 1 in Eq. 21 and q0 can be set to 1.",
                  ("holds", None) if holds else ("fails", None), dict(f, tolerance=EQ_TOLERANCE),
                  "the engine's hybrid setup and loop in float64 on random 24-pixel spans: F = m.m as set up, "
                  "and R.V with q0 replaced by 1, on spans from unit edge normals and (for contrast) from "
                  "interpolated ones 1-15% short; holds when with unit edges F = 1 and R.V is unchanged to the "
                  "tolerance.")


@listed(summary=_s_division)
def division_slower_than_multiplication(data):
    ops = _scanline(data, "operations")
    statement = "A division takes much longer time than a multiplication (Section 4.2)."
    how = ("float32 in numba (the engine's compile flags), interleaved rounds: a dependent chain x = x * a "
           "against x = x / a (latency), and 8 independent chains of each (throughput); ratio div/mul per round. "
           f"Much longer: the whole interval of the latency ratio at or above {MUCH_SLOWER:g}.")
    if not ops:
        return record("division-slower-than-multiplication", "4.2", statement,
                      ("conditional", "not timed here (no numba)"), {"scanline": NOT_MEASURED}, how)
    m = {k: V.ratio_summary(v) for k, v in ops.items()}
    lat = V.ratio_summary(round_ratios(ops["div latency"], ops["mul latency"]))
    thr = V.ratio_summary(round_ratios(ops["div throughput"], ops["mul throughput"]))
    m = {"ns": m, "latency_ratio": lat, "throughput_ratio": thr, "much": MUCH_SLOWER}
    lo, hi = V.interval(lat)
    if lo >= MUCH_SLOWER:
        verdict = ("holds", None)
    elif hi <= 1.0:
        verdict = ("fails", None)
    else:
        verdict = ("conditional", f"a division is slower, {lat['median']:.1f}x a multiplication, not {MUCH_SLOWER:g}x")
    return record("division-slower-than-multiplication", "4.2", statement, verdict, m, how)




@listed(summary=_s_faster)
def spot_recurrence_faster(data):
    statement = ("With a single point light the lighting calculations are faster: the spot factor S.L' by "
                 "Eq. 37, 2(H.S)^2/(H.H) - 1 with H.S and H.H advanced by recurrences, costs no square root, "
                 "against S.L/|L| (Section 5.1, the abstract).")
    return _faster("spot-recurrence-faster", data, "spot-eq37/normalize", statement, "5.1", (),
                   "a square root for 2 multiplications and 1 subtraction")


CLAIMS = tuple(_CLAIMS)


def evaluate(data) -> list:
    out = []
    for claim in CLAIMS:
        r = claim(data)
        r["measured"]["summary"] = claim.summary(r["measured"])
        out.append(r)
    return out
