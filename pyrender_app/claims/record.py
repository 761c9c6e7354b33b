"""One claim's record, and the pure rules that turn numbers into a verdict.

A record is what claims.json holds per claim: id, section, statement,
verdict (holds | fails | conditional), measured (the numbers, and for a
timing the engine), how. Every verdict below is a function of its inputs
only, so a crafted measurement flips it (tests/test_claims.py).
"""

from __future__ import annotations

import math
import statistics

VERDICTS = ("holds", "fails", "conditional")
NOT_MEASURED = "not yet measured"
KEYS = ("id", "section", "statement", "verdict", "measured", "how")


def record(id: str, section: str, statement: str, verdict: tuple, measured: dict, how: str) -> dict:
    """verdict: (word, condition or None); a conditional verdict must name its condition."""
    word, condition = verdict
    if word not in VERDICTS:
        raise ValueError(f"{id}: verdict {word!r}")
    if word == "conditional" and not condition:
        raise ValueError(f"{id}: a conditional verdict names its condition")
    measured = dict(measured)
    if condition:
        measured["condition"] = condition
    return {"id": id, "section": section, "statement": statement, "verdict": word,
            "measured": measured, "how": how}


MIN_CI_ROUNDS = 6        # below this the order statistics give less than 95%: no "ci95" then
EQUIVALENCE = 0.02       # a ratio whose interval lies within 1 +- 2% shows no difference


def ratio_summary(ratios) -> dict:
    """Per-round ratios -> median, quartiles, min, max, rounds (the spread quoted with a ratio),
    and ci95: a distribution-free 95% confidence interval of the median (order statistics
    j, k = n/2 -+ 1.96 sqrt(n)/2, the normal approximation of the sign test), given only
    from MIN_CI_ROUNDS rounds on (below, the interval used is the range, and says so)."""
    r = sorted(float(x) for x in ratios)
    if not r:
        raise ValueError("no ratios")
    n = len(r)
    q = statistics.quantiles(r, n=4, method="inclusive") if n > 1 else [r[0]] * 3
    out = {"median": statistics.median(r), "q25": q[0], "q75": q[2], "min": r[0], "max": r[-1], "rounds": n}
    if n >= MIN_CI_ROUNDS:
        half = 1.96 * math.sqrt(n) / 2
        j, k = max(1, math.floor(n / 2 - half)), min(n, math.ceil(1 + n / 2 + half))
        out["ci95"] = [r[j - 1], r[k - 1]]
    else:
        out["range_only"] = f"fewer than {MIN_CI_ROUNDS} rounds: the interval is the range, not a 95% interval"
    return out


def interval(summary: dict) -> list:
    """The interval a rule reads: ci95, or the range where the rounds were too few for one."""
    return summary.get("ci95") or [summary["min"], summary["max"]]


def faster(summary: dict, equivalence: float = EQUIVALENCE) -> str:
    """'equal' when the interval lies within 1 +- equivalence (checked first: an effect under
    2% is not there, however tight its interval), 'holds' when the ratio is below 1 with 95%
    confidence (the interval wholly below 1), 'fails' when above 1 with that confidence, else
    'tie' (undecided)."""
    lo, hi = interval(summary)
    if 1.0 - equivalence <= lo and hi <= 1.0 + equivalence:
        return "equal"
    if hi < 1.0:
        return "holds"
    if lo > 1.0:
        return "fails"
    return "tie"


OUTCOME = {"holds": "faster", "fails": "slower", "equal": "equal within 2%", "tie": "undecided"}


def across_engines(per_engine: dict) -> tuple:
    """{engine: 'holds'|'fails'|'tie'|None (not measured)} -> (verdict, condition).

    Over the engines measured: holds on all -> holds; on none -> fails;
    on some -> conditional, naming where it holds. Engines not measured do
    not vote (measured says which they are)."""
    done = {e: v for e, v in per_engine.items() if v is not None}
    if not done:
        raise ValueError("no engine measured")
    good = [e for e, v in done.items() if v == "holds"]
    if len(good) == len(done):
        return "holds", None
    if not good:
        return "fails", None
    bad = [f"{e} ({OUTCOME.get(done[e], done[e])})" for e in done if e not in good]
    return "conditional", f"holds on {', '.join(good)}; not on {', '.join(bad)}"


def counts_match(measured: dict, stated: dict) -> tuple:
    """{loop: counts or None} against the paper's {loop: counts} -> (verdict, condition).

    Loops not measured (None) do not vote; any mismatch fails."""
    done = {k: v for k, v in measured.items() if v is not None}
    if not done:
        raise ValueError("no count measured")
    wrong = [k for k, v in done.items() if any(v.get(op, 0) != stated[k].get(op, 0) for op in set(v) | set(stated[k]))]
    return ("fails", None) if wrong else ("holds", None)


def prop21(max_rel_error: float, tolerance: float) -> tuple:
    return ("holds", None) if max_rel_error <= tolerance else ("fails", None)


def narrower(half_width: dict, exact: float, tolerance_deg: float = 0.01) -> tuple:
    """half_width: {||F-P||: literal half-width angle (deg; inf: never falls to half)}.

    holds where every sampled distance narrows the spot (by more than tolerance_deg, the
    sampling's resolution), fails where none does; conditional names where it holds."""
    narrow = sorted(d for d, a in half_width.items() if a < exact - tolerance_deg)
    if len(narrow) == len(half_width):
        return "holds", None
    if not narrow:
        return "fails", None
    wide = sorted(d for d in half_width if d not in narrow)
    if max(wide) < min(narrow):
        return "conditional", (f"narrower only where ||F - P|| is longer than 1 scene unit (sampled: "
                               f"narrower from {min(narrow):g}; as wide or wider at {max(wide):g} and below)")
    return "conditional", f"narrower at ||F - P|| in {narrow}, not at {wide}"


def higher_exponent(factor: float, max_angle_excess_deg: float) -> tuple:
    """factor = fitted m / n; max_angle_excess = max over samples of angle(N, H) - angle(R, V)."""
    if factor > 1.0 and max_angle_excess_deg <= 1e-9:
        return "holds", None
    if factor > 1.0:
        return "conditional", (f"the fit needs m > n, but angle(N, H) exceeds angle(R, V) at some "
                               f"samples (by up to {max_angle_excess_deg:.3g} deg)")
    return "fails", None


def wrap_axis(face_axis_error_deg: float, other_axis_error_deg: float, limit_deg: float) -> tuple:
    """holds when the face normal axis stays within limit and L or V as the axis (the smaller
    of their errors: both must fail) exceeds it."""
    if face_axis_error_deg <= limit_deg < other_axis_error_deg:
        return "holds", None
    return "fails", None


def cheaper(ops_a: dict, ops_b: dict, time_ratio: dict | None) -> tuple:
    """a cheaper than b: by count (strictly fewer operations of no kind more), and by time if timed."""
    by_count = all(ops_a.get(k, 0) <= ops_b.get(k, 0) for k in set(ops_a) | set(ops_b)) and ops_a != ops_b
    if time_ratio is None:
        return ("holds", None) if by_count else ("fails", None)
    t = faster(time_ratio)
    if by_count and t == "holds":
        return "holds", None
    if not by_count and t != "holds":
        return "fails", None
    return "conditional", (f"fewer operations, but {OUTCOME[t]} in time" if by_count
                           else "faster, though not fewer operations")


def indistinguishable(cases: dict, flip_limit: float, max_limit: float) -> tuple:
    """cases: {label: {"flip_mean", "max_abs_error", "triangles"}}. holds when every case is
    under both limits, fails when none is, conditional names the cases that pass."""
    ok = {k for k, c in cases.items() if c["flip_mean"] <= flip_limit and c["max_abs_error"] <= max_limit}
    if len(ok) == len(cases):
        return "holds", None
    if not ok:
        return "fails", None
    tris = [cases[k]["triangles"] for k in ok]
    bad = [k for k in cases if k not in ok]
    return "conditional", (f"under FLIP {flip_limit} and max error {max_limit} only for "
                           f"{', '.join(sorted(ok))} (>= {min(tris)} triangles); not for {', '.join(bad)}")


def break_even(setup_extra: float, saving_per_pixel: float) -> float:
    """Pixels per span after which a larger setup is paid back: inf if the inner loop saves nothing."""
    if saving_per_pixel <= 0:
        return float("inf")
    return max(0.0, setup_extra / saving_per_pixel)


PAYS_BACK = 0.9          # "a long enough span pays back": on at least 90% of the pixels drawn


def pays_back(span_px: float, lengths) -> float:
    """Fraction of the pixels that lie on spans of at least span_px pixels."""
    lengths = [int(x) for x in lengths]
    total = sum(lengths)
    return sum(x for x in lengths if x >= span_px) / total if total else 0.0


def break_even_verdict(span_px: float, fractions: dict) -> tuple:
    """fractions: {scene: share of its pixels on spans that pay the setup back}. holds when
    every scene's share is at least PAYS_BACK, fails when the loop saves nothing or no scene
    reaches it, else conditional naming the scenes."""
    if span_px == float("inf"):
        return "fails", None
    if not fractions:
        return "conditional", f"pays back on spans of {span_px:.1f} pixels or more; no span lengths measured"
    good = [s for s, f in fractions.items() if f >= PAYS_BACK]
    text = ", ".join(f"{s}: {100 * f:.0f}% of pixels" for s, f in fractions.items())
    if len(good) == len(fractions):
        return "holds", None
    if not good:
        return "fails", None
    return "conditional", f"pays back on spans of {span_px:.1f} px or more: {text} (holds where >= {100 * PAYS_BACK:.0f}%)"
