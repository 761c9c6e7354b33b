"""Where the scan-line engine's measurements plug in.

The claims' scan-line part implements one function

    pyrender_app.claims.scanline_claims.measure(repeats: int, precision: str = "float32") -> dict

and returns a dict with (every key optional; a claim whose numbers are absent
reports its scan-line part as "not yet measured", it never guesses them):

    "engine":       str, e.g. "scanline float32 (numba), <CPU name>"
    "mix":          {loop id of methods.LOOPS: {"fadd", "fsub", "fmul", "fdiv", "sqrt", ...}}
                    per pixel of the compiled pixel loop (measure/mix.py)
    "pairs":        {pair of PAIRS: {"ratios": [time(a)/time(b) per interleaved round],
                                     "decided": "different" | "equivalent" | None,
                                     "loops": [the timed function a, b], "span_px": pixels a run}}
    "rounds":       rounds the pairs took to decide
    "ns_per_pixel": {loop: median ns per pixel}
    "break_even":   {"rounds": [span length where reflection's setup pays back, per round],
                     "costs": {loop: {"setup_ns", "pixel_ns", "span_ns"}}}
    "operations":   {"mul latency" | "div latency" | "mul throughput" | "div throughput": [ns per round]}
    "span_lengths": {scene label: [length of every span the engine draws]}
    "accuracy":     {method: {"flip_mean", "max_abs_error"}} of the engine's own images
                    against the float64 evaluation of phong (the error-vs-time plot)
"""

from __future__ import annotations

# pair -> (what a is, what b is): time(a) / time(b), < 1 when a is faster
PAIRS = {
    "reflection/duff": ("reflection's diffuse loop (Eq. 30-32)", "Duff's (Eq. 3-8)"),
    "reflection/duff eq34": ("reflection + Eq. 34 (Section 4.3)", "Duff + Eq. 34 (Section 4.2)"),
    "hybrid/phong": ("hybrid (Eq. 23-26, Gouraud diffuse)", "the paper's Phong: Duff + Eq. 34"),
    "hybrid/vector-phong": ("hybrid (Eq. 23-26, Gouraud diffuse)", "N normalized per pixel (Eq. 2, 9)"),
    "eq34/eq33": ("Duff + Eq. 34", "Duff + Eq. 33"),
    "nh/rv": ("Duff + Blinn's N.H", "Duff + Eq. 34's R.V"),
    "fp/p-then-subtract": ("F - P interpolated, L normalized", "P interpolated, then F - P, L normalized"),
    "fp/p-then-subtract raw": ("F - P interpolated, N.L", "P interpolated, then F - P, N.L"),
    "wrap/normalize": ("L' wrapped about S (Eq. 36)", "L = (F - P)/|F - P| (Eq. 35)"),
    "wrap-view/normalize": ("V' wrapped about v = [0, 0, -1] (Eq. 38)", "V = (E - P)/|E - P|"),
    "spot-eq37/normalize": ("S.L' by Eq. 37 (recurrences)", "S.L/|L| (recurrences)"),
}
KEYS = ("engine", "mix", "pairs", "rounds", "ns_per_pixel", "break_even", "operations", "span_lengths", "accuracy")


def check(data: dict) -> dict:
    """The provider's dict, its keys checked (a wrong key is an engine bug, said plainly)."""
    unknown = set(data) - set(KEYS)
    if unknown:
        raise ValueError(f"claims.scanline_claims.measure: unknown keys {sorted(unknown)} (expected {KEYS})")
    for pair in data.get("pairs", {}):
        if pair not in PAIRS:
            raise ValueError(f"claims.scanline_claims.measure: unknown pair {pair!r} (expected {sorted(PAIRS)})")
    return data


def measure_scanline(repeats: int = 15, precision: str = "float32") -> dict | None:
    """The engine's measurements, or None where the engine does not provide them yet."""
    try:
        import numba  # noqa: F401  (the engine compiles with it; a GPU image may lack it)
    except ImportError:
        return None
    from . import scanline_claims
    return check(scanline_claims.measure(repeats, precision))
