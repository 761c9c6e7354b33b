"""One function per claim: measurements (the dict command.measure gathers) -> record.

Pure: each reads only `data` and decides through record.py's rules, so a test
feeding crafted data flips the verdict. Thresholds are named here once.
"""

from __future__ import annotations

from .. import methods as M

from . import record as V
from .counts import CLAIM_LOOPS, PAPER_LOOPS, cost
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
    measured = {k: inner.get(k) for k in loops}
    m = {"paper": {k: PAPER_LOOPS[k][2] for k in loops},
         "measured": {k: v if v is not None else NOT_MEASURED for k, v in measured.items()},
         "counted_by": {k: NOT_MEASURED if measured[k] is None else "scan-line engine"
                        if k in _scanline(data, "op_counts") else "counted recurrence (scanline/algebra.py, claims/counts.py)"
                        for k in loops}}
    return record(claim, section, statement, V.counts_match(measured, {k: PAPER_LOOPS[k][2] for k in loops}), m,
                  "operations counted per pixel while each inner loop runs (each +, -, *, /, sqrt on a "
                  "counting number), over an 8-pixel span; loops not yet run by a counting engine "
                  "are listed as not yet measured and do not vote.")


def duff_op_count(data):
    return _op_count("duff-op-count", data, "Duff's N.L/|N| costs 3 additions, 1 division and 1 square "
                     "root per pixel; with highlights: N.H 4 add 2 mul 1 div 1 sqrt, Eq. 17 5 add 2 div "
                     "1 sqrt, Eq. 33 4 add 1 sub 1 mul 2 div 1 sqrt, Eq. 34 4 add 1 sub 3 mul 1 div 1 sqrt.",
                     "1.2, 4.2")


def hybrid_op_count(data):
    return _op_count("hybrid-op-count", data, "Hybrid shading's specular R.V costs 4 additions and "
                     "1 division per pixel, no square root (plus 1 addition for the Gouraud diffuse).", "3")


def reflection_op_count(data):
    return _op_count("reflection-op-count", data, "Reflection shading's N'.L costs 4 additions and 1 "
                     "division per pixel; with highlights: N.H 6 add 2 mul 1 div, fast R.V 8 add 2 div, "
                     "Eq. 34 6 add 1 sub 3 mul 1 div.", "4, 4.3")


def _faster(claim, data, pair, statement, section):
    per, m = {}, {}
    for label, t in data["gl"]["timing"].items():
        r = t["ratios"][pair]
        per[f"GL ({label})"] = V.faster(r)
        m[f"gl_{label}"] = {"engine": f"GL, {data['machine']['renderer']}", "ratio": r,
                            "scene": t["scene"], "size": t["size"]}
    ratios = _scanline(data, "ratios")
    if pair in ratios:
        r = V.ratio_summary(ratios[pair])
        per[_engine(data)] = V.faster(r)
        m["scanline"] = {"engine": _engine(data), "ratio": r}
    else:
        m["scanline"] = NOT_MEASURED
    m["gpu"] = data.get("gpu") or GPU_NOT_MEASURED
    m["outcome_by_engine"] = {e: ("faster" if v == "holds" else "slower" if v == "fails" else
                                  "within the spread") for e, v in per.items()}
    return record(claim, section, statement, V.across_engines(per), m,
                  f"time({pair.replace('/', ') / time(')}) per interleaved round (bench's harness: "
                  "warm-up, order rotated each round, ctx.finish() + perf_counter); median with its "
                  "95% confidence interval, quartiles and range. Faster means the whole confidence "
                  "interval of the median is below 1.")


def reflection_faster_than_duff(data):
    return _faster("reflection-faster-than-duff", data, "reflection/duff",
                   "Reflection shading is faster than Duff's method in the inner loop (it trades the "
                   "square root for 1 addition), at the price of more setup per scan line.", "4")


def hybrid_faster_than_phong(data):
    return _faster("hybrid-faster-than-phong", data, "hybrid/phong",
                   "Hybrid shading (Gouraud diffuse, square-root-free specular) is a very fast "
                   "method, faster than Phong shading.", "3, 7")


def eq34_faster_than_eq33(data):
    statement = ("R.V by Eq. 34 (1 division, 3 multiplications) is probably faster than by Eq. 33 "
                 "(2 divisions, 1 multiplication), since a multiplication is many times faster than a "
                 "division.")
    how = ("scan-line engine: per-round ratio of the two loops' ns per pixel; until it runs, this "
           "CPU's float32 latencies of a division and a multiplication (numba dependent chains) "
           "decide only the condition.")
    ratios = _scanline(data, "ratios")
    m = {"paper": {k: PAPER_LOOPS[k][2] for k in (M.DUFF_EQ33.name, "duff-eq34")}}
    if "eq34/eq33" in ratios:
        r = V.ratio_summary(ratios["eq34/eq33"])
        m["scanline"] = {"engine": _engine(data), "ratio": r}
        v = V.faster(r)
        return record("eq34-faster-than-eq33", "4.2", statement, (v if v != "tie" else "fails", None), m, how)
    m["scanline"] = NOT_MEASURED
    lat = data["counts"].get("latency_ns")
    if lat is None:
        m["latency_ns"] = NOT_MEASURED
        return record("eq34-faster-than-eq33", "4.2", statement,
                      ("conditional", "holds where a division costs more than two multiplications; "
                       "neither the loops nor the operations were timed here"), m, how)
    m["latency_ns"] = {"divs": lat["divs"], "muls": lat["muls"]}
    if lat["divs"] > 2 * lat["muls"]:
        cond = (f"a division costs more than two multiplications, as on this CPU (div {lat['divs']:.2f} ns, "
                f"mul {lat['muls']:.2f} ns); the loops themselves are not yet timed")
        return record("eq34-faster-than-eq33", "4.2", statement, ("conditional", cond), m, how)
    return record("eq34-faster-than-eq33", "4.2", statement, ("fails", None), m, how)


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
    timed = _scanline(data, "ratios").get("fp/p-then-subtract")
    m = {"counts_per_pixel": f["counts"], "scanline": NOT_MEASURED}
    if timed is not None:
        t = V.ratio_summary(timed)
        m["timing"] = m["scanline"] = {"engine": _engine(data), "ratio": t}
    elif f.get("timing"):
        t = f["timing"]["ratio"]
        m["timing"] = {"engine": "numba float32 span loop on this CPU (not the scan-line engine)", **f["timing"]}
    else:
        t, m["timing"] = None, NOT_MEASURED
    return record("interpolate-f-minus-p", "5",
                  "Interpolating F - P directly is faster than interpolating P and then subtracting it from F.",
                  V.cheaper(ops_a, ops_b, t), m,
                  "operations counted per pixel while each recurrence runs; time: the two span loops "
                  "(2e5 pixels, writing the vector out) per interleaved round, ratio median and spread.")


def break_even_span(data):
    c = data["counts"]
    setup, inner, lat = c["setup"], c["inner"], c.get("latency_ns")
    m = {"setup_ops_per_span": setup, "inner_ops_per_pixel": {k: inner[k] for k in ("duff-diffuse", "reflection-diffuse")},
         "typical_span_px": data["gl"]["accuracy"]["cases"]["demo"]["mean_span_px"]}
    span_ns = _scanline(data, "span_ns")
    how = ("setup operations counted as one span's setup runs (Eq. 3-8 against Eq. 30-32); break-even "
           "length = extra setup cost / saving per pixel. Time: the scan-line engine's setup and per-pixel "
           "ns where it gives them; else a latency model (this CPU's float32 add, mul, div, sqrt in numba "
           "dependent chains) weighting the counts.")
    if {M.DUFF.name, M.REFLECTION.name} <= set(span_ns):
        d, r = span_ns[M.DUFF.name], span_ns[M.REFLECTION.name]
        px = V.break_even(r["setup"] - d["setup"], d["pixel"] - r["pixel"])
        m["timed"] = {"engine": _engine(data), "span_ns": span_ns, "break_even_px": px}
    elif lat is not None:
        extra = cost(setup["reflection-diffuse"], lat) - cost(setup["duff-diffuse"], lat)
        saving = cost(inner["duff-diffuse"], lat) - cost(inner["reflection-diffuse"], lat)
        px = V.break_even(extra, saving)
        m["latency_model"] = {"latency_ns": lat, "extra_setup_ns": extra, "saving_per_pixel_ns": saving,
                              "break_even_px": px}
        m["timed"] = NOT_MEASURED
    else:
        m["timed"] = NOT_MEASURED
        px = float("nan")
    counted_equal_cost = V.break_even(sum(setup["reflection-diffuse"].values()) - sum(setup["duff-diffuse"].values()),
                                      sum(inner["duff-diffuse"].values()) - sum(inner["reflection-diffuse"].values()))
    m["break_even_px_every_op_equal"] = counted_equal_cost
    verdict = (V.break_even_verdict(px, m["typical_span_px"]) if px == px
               else ("conditional", "pays back only where a square root costs more than an addition; not timed"))
    return record("break-even-span", "4",
                  "Reflection shading is faster in the inner loop but requires a bit more computation in the "
                  "setup for each scan line: a long enough span pays the setup back.", verdict, m, how)


CLAIMS = (prop21, duff_op_count, hybrid_op_count, reflection_op_count, reflection_faster_than_duff,
          hybrid_faster_than_phong, eq34_faster_than_eq33, reflection_indistinguishable, spot_narrower_eq37,
          blinn_needs_higher_exponent, interpolate_f_minus_p, wrap_axis_fails, break_even_span)


# --- one line of numbers per claim (measured["summary"]: README table, page) ------

def _fmt_counts(c):
    if not isinstance(c, dict):
        return str(c)
    return " ".join(f"{v:g} {k[:-1]}" for k, v in c.items() if v) or "0"


def _ratio(r):
    return (f"{r['median']:.3f} (95% CI {r['ci95'][0]:.3f}-{r['ci95'][1]:.3f}, IQR {r['q25']:.3f}-{r['q75']:.3f}, "
            f"n={r['rounds']})")


def _s_counts(m):
    done = [k for k, v in m["measured"].items() if v != NOT_MEASURED]
    todo = [k for k, v in m["measured"].items() if v == NOT_MEASURED]
    text = "; ".join(f"{k}: {_fmt_counts(m['measured'][k])} (paper {_fmt_counts(m['paper'][k])})" for k in done)
    return text + (f"; not yet measured: {', '.join(todo)}" if todo else "")


def _s_faster(m):
    gl = [f"{k[3:]}: {_ratio(v['ratio'])}" for k, v in m.items() if k.startswith("gl_")]
    return "GL time ratio " + "; ".join(gl)


def _s_eq34(m):
    if isinstance(m["scanline"], dict):
        return f"scan-line time ratio {_ratio(m['scanline']['ratio'])}"
    lat = m["latency_ns"]
    return ("loops not yet timed; " + (f"float32 latency div {lat['divs']:.2f} ns, mul {lat['muls']:.2f} ns"
                                       if isinstance(lat, dict) else "latencies not measured"))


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
    t = m["timing"]
    timed = f"; time ratio {_ratio(t['ratio'])} ({t['engine']})" if isinstance(t, dict) else "; not timed"
    return (f"{sum(c['interpolate_F_minus_P'].values()):g} vs {sum(c['interpolate_P_then_subtract'].values()):g} "
            f"operations per pixel{timed}")


def _s_break_even(m):
    s = m["setup_ops_per_span"]
    text = (f"setup {sum(s['reflection-diffuse'].values())} vs {sum(s['duff-diffuse'].values())} operations "
            f"per span")
    if isinstance(m.get("timed"), dict):
        return text + f"; timed: {m['timed']['break_even_px']:.1f} px"
    lm = m.get("latency_model")
    if lm:
        text += (f"; latency model: {lm['extra_setup_ns']:.1f} ns extra setup / {lm['saving_per_pixel_ns']:.2f} "
                 f"ns saved per pixel = {lm['break_even_px']:.1f} px")
    return text + f"; mean span {m['typical_span_px']:.0f} px"


SUMMARIES = {
    "prop-2.1": lambda m: f"max |Eq. 10 - Eq. 9| = {m['max_abs_difference']:.1e} over {m['samples']} normals of "
                          f"length {m['normal_lengths'][0]:.0e}-{m['normal_lengths'][1]:.0e}",
    "duff-op-count": _s_counts, "hybrid-op-count": _s_counts, "reflection-op-count": _s_counts,
    "reflection-faster-than-duff": _s_faster, "hybrid-faster-than-phong": _s_faster,
    "eq34-faster-than-eq33": _s_eq34, "reflection-indistinguishable": _s_indist,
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
