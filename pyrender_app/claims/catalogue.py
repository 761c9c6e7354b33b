"""One function per claim: measurements (the dict command.measure gathers) -> record.

Pure: each reads only `data` and decides through record.py's rules, so a test
feeding crafted data flips the verdict. Thresholds are named here once.
"""

from __future__ import annotations

import numpy as np

from .. import methods as M

from . import record as V
from .counts import CLAIM_LOOPS
from .provider import PAIRS
from .record import NOT_MEASURED, record

PROP21_TOLERANCE = 1e-12          # float64: |Eq. 10 - Eq. 9| is rounding only
FLIP_LIMIT = 0.02                 # mean FLIP at or under this: hard to tell apart on a display
MAX_ERROR_LIMIT = 8 / 255         # and no pixel off by more than 8 of 255 levels
GPU_NOT_MEASURED = "not measured (the GL renderer here is a software rasterizer)"
WRAP_LIMIT_DEG = 1.0              # a wrapped normal within 1 degree of N/|N| is good


def _scanline(data, key):
    s = data.get("scanline") or {}
    return s.get(key) or {}


def _engine(data):
    return (data.get("scanline") or {}).get("engine", "scanline")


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
    m = {"paper": paper, "measured": measured, "counted_by": "the scan-line engine's own loops (scanline/counts.py)"}
    if unstated:
        m["not_in_the_papers_count"] = {k: {op: x for op, x in v.items() if x} for k, v in unstated.items()}
    mix = _scanline(data, "mix")
    if mix:
        m["compiled"] = {k: mix[k] for k in loops if k in mix}
    return record(claim, section, statement, V.counts_match(compared, paper), m,
                  "operations counted per pixel while each inner loop runs (each +, -, *, /, sqrt on a "
                  "counting number), over a 16-pixel span; 'compiled': the same loop's fadd, fsub, fmul, "
                  "fdiv and square roots per pixel in its optimized LLVM IR (float32).")


def duff_op_count(data):
    return _op_count("duff-op-count", data, "Duff's N.L/|N| costs 3 additions, 1 division and 1 square "
                     "root per pixel; with highlights: N.H 4 add 2 mul 1 div 1 sqrt, Eq. 17 5 add 2 div "
                     "1 sqrt, Eq. 33 4 add 1 sub 1 mul 2 div 1 sqrt, Eq. 34 4 add 1 sub 3 mul 1 div 1 sqrt.",
                     "1.2, 4.2")


def hybrid_op_count(data):
    return _op_count("hybrid-op-count", data, "Hybrid shading's specular R.V costs 4 additions and "
                     "1 division per pixel, no square root, plus 1 addition for the Gouraud diffuse.", "3")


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
            "decided": p.get("decided") or f"undecided after {len(p['ratios'])} rounds"}


TIMING_HOW = ("scan-line engine: time(a)/time(b) of the two compiled span loops per interleaved round "
              "(one thread, warm, each over the same 131072-pixel span, state set up by its own setup "
              "outside the timed region), sampled in batches until the 95% interval of the median ratio "
              "excludes 1 or lies within 1 +- 2% (at most 400 rounds); ")
GL_HOW = ("GL: time of whole frames per interleaved round (bench's harness: warm-up, order rotated, "
          "ctx.finish() + perf_counter). ")
RULE_HOW = ("Faster: the interval wholly below 1; slower: wholly above; equal: within 1 +- 2%.")


def _faster(claim, data, pair, statement, section, variants=()):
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
        per[_engine(data)] = V.faster(m["scanline"]["ratio"])
    for key, vpair in variants:
        m[key] = _timed(data, vpair)
    m["gpu"] = data.get("gpu") or GPU_NOT_MEASURED
    m["outcome_by_engine"] = {e: V.OUTCOME[v] for e, v in per.items()}
    how = TIMING_HOW + GL_HOW + RULE_HOW + (" The variants beside 'scanline' are reported, not voted." if variants else "")
    return record(claim, section, statement, V.across_engines(per), m, how)


def reflection_faster_than_duff(data):
    return _faster("reflection-faster-than-duff", data, "reflection/duff",
                   "Reflection shading is faster than Duff's method in the inner loop: it trades the square "
                   "root for 1 addition (4 add 1 div against 3 add 1 div 1 sqrt), at the price of more setup "
                   "per scan line.", "4", (("scanline_eq34", "reflection/duff eq34"),))


def hybrid_faster_than_phong(data):
    return _faster("hybrid-faster-than-phong", data, "hybrid/phong",
                   "Hybrid shading (Gouraud diffuse, square-root-free specular: 5 add 1 div) is a very fast "
                   "method, faster than the paper's Phong shading (Duff's method with Eq. 34 highlights: "
                   "4 add 1 sub 3 mul 1 div 1 sqrt).", "3, 7", (("scanline_vector_phong", "hybrid/vector-phong"),))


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


def eq34_faster_than_eq33(data):
    statement = ("R.V by Eq. 34 (1 division, 3 multiplications) is probably faster than by Eq. 33 "
                 "(2 divisions, 1 multiplication), since a multiplication is many times faster than a "
                 "division.")
    got = _single("eq34-faster-than-eq33", data, "eq34/eq33", statement, "4.2",
                  "holds where a division costs more than two multiplications; the loops were not timed here")
    if isinstance(got, dict):
        return got
    m, verdict = got
    m["paper"] = {k: M.LOOPS[k].paper for k in ("duff-eq33", "duff-eq34")}
    return record("eq34-faster-than-eq33", "4.2", statement, verdict, m,
                  TIMING_HOW + RULE_HOW + " The two loops are Duff's with the same state; only the highlight line differs.")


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


def blinn_needs_higher_exponent(data):
    b = data["blinn"]
    factors = {str(n): f["factor"] for n, f in b["fits"].items()}
    m = {"fits": {str(n): f for n, f in b["fits"].items()}, "factor_by_n": factors,
         "in_plane_factor_by_n": {str(n): f for n, f in b.get("in_plane", {}).items()},
         "max_angle_excess_deg": b["max_angle_excess_deg"],
         "angle_excess_fraction_in_highlight": b.get("excess_fraction_in_highlight")}
    mean_factor = sum(factors.values()) / len(factors)
    return record("blinn-needs-higher-exponent", "4.2",
                  "N.H is greater than R.V, so Blinn's highlight must be raised to a higher power to "
                  "produce the same result, since the angle between N and H is always smaller than the "
                  "angle between R and V.",
                  V.higher_exponent(mean_factor, b["max_angle_excess_deg"]), m,
                  "numpy float64: L and V uniform in solid angle over N's hemisphere; for each n, the m "
                  "minimizing the mean squared difference of (N.H)^m and max(R.V, 0)^n (bounded scalar "
                  "search on log m, scipy); in_plane: the same fit with L, V and N coplanar (the "
                  "textbook setting, where angle(N, H) is exactly half angle(R, V)).")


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


def interpolate_f_minus_p(data):
    f = data["fp"]
    ops_a, ops_b = f["counts"]["interpolate_F_minus_P"], f["counts"]["interpolate_P_then_subtract"]
    m = {"counts_per_pixel": f["counts"], "scanline": _timed(data, "fp/p-then-subtract")}
    t = m["scanline"]["ratio"] if isinstance(m["scanline"], dict) else None
    return record("interpolate-f-minus-p", "5",
                  "Interpolating F - P directly is faster than interpolating P and then subtracting it from F.",
                  V.cheaper(ops_a, ops_b, t), m,
                  "operations counted per pixel while each recurrence runs; time: the engine's vector loop "
                  "with one point light, F - P advanced against F - P formed from the advanced P. "
                  + TIMING_HOW + RULE_HOW)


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


CLAIMS = (prop21, duff_op_count, hybrid_op_count, reflection_op_count, reflection_faster_than_duff,
          hybrid_faster_than_phong, eq34_faster_than_eq33, reflection_indistinguishable, spot_narrower_eq37,
          blinn_needs_higher_exponent, interpolate_f_minus_p, wrap_axis_fails, break_even_span)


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
            f"from behind), V {v['max_error_deg']:.0f} deg (|H| = {v['worst']['H_length']:.3f})")


def _s_fp(m):
    c = m["counts_per_pixel"]
    return (f"{sum(c['interpolate_F_minus_P'].values()):g} vs {sum(c['interpolate_P_then_subtract'].values()):g} "
            f"operations per pixel; " + _s_timed(m))


def _s_break_even(m):
    s = m["setup_ops_per_span"]
    text = (f"setup {sum(s['reflection-diffuse'].values())} vs {sum(s['duff-diffuse'].values())} operations "
            f"per span")
    t = m.get("timed")
    if isinstance(t, dict):
        shares = ", ".join(f"{k} {100 * v:.0f}%" for k, v in m["pixels_on_spans_that_pay_back"].items())
        return text + f"; timed break-even {t['break_even_px']:.1f} px; pixels on spans that pay back: {shares}"
    return text + "; not timed"


SUMMARIES = {
    "prop-2.1": lambda m: f"max |Eq. 10 - Eq. 9| = {m['max_abs_difference']:.1e} over {m['samples']} normals of "
                          f"length {m['normal_lengths'][0]:.0e}-{m['normal_lengths'][1]:.0e}",
    "duff-op-count": _s_counts, "hybrid-op-count": _s_counts, "reflection-op-count": _s_counts,
    "reflection-faster-than-duff": _s_faster, "hybrid-faster-than-phong": _s_faster,
    "eq34-faster-than-eq33": _s_timed, "reflection-indistinguishable": _s_indist,
    "spot-narrower-eq37": _s_spot, "blinn-needs-higher-exponent": _s_blinn, "wrap-axis-fails": _s_wrap,
    "interpolate-f-minus-p": _s_fp, "break-even-span": _s_break_even,
}


def evaluate(data) -> list:
    out = []
    for claim in CLAIMS:
        r = claim(data)
        r["measured"]["summary"] = SUMMARIES[r["id"]](r["measured"])
        out.append(r)
    return out
