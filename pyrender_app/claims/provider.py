"""Where the scan-line engine's measurements plug in.

The engine implements, in its own package, one function

    pyrender_app.scanline.measure_for_claims(repeats: int, precision: str = "float32") -> dict

and returns a dict with (every key optional; a claim whose numbers are absent
reports its scan-line part as "not yet measured", it never guesses them):

    "engine":       str, e.g. "scanline float32 (numba), <CPU name>"
    "op_counts":    {loop id of counts.PAPER_LOOPS: {"adds", "subs", "muls", "divs", "sqrts"}}
                    per pixel, counted while the engine's loop runs
    "ratios":       {pair: [per-round time ratio a/b, ...]} for the pairs in PAIRS,
                    each ratio the inner-loop ns_per_pixel of a over b in the same
                    round, rounds interleaved (as bench does)
    "ns_per_pixel": {method: median ns per shaded pixel}
    "span_ns":      {"duff" | "reflection": {"setup": ns per span, "pixel": ns per pixel}}
    "accuracy":     {method: {"flip_mean", "max_abs_error"}} of the engine's own images
                    against the float64 evaluation of phong (the error-vs-time plot)
"""

from __future__ import annotations

from .. import methods as M

# pair -> (what a is, what b is): time(a) / time(b), < 1 when a is faster
PAIRS = {
    "reflection/duff": ("reflection's inner loop (Eq. 30-32 + Eq. 34)", "Duff's (Eq. 3-8 + Eq. 34)"),
    "hybrid/phong": ("hybrid (Eq. 23-26, Gouraud diffuse)", M.PHONG.name),
    "eq34/eq33": ("Duff + Eq. 34", "Duff + Eq. 33"),
    "fp/p-then-subtract": ("F - P interpolated", "P interpolated, then F - P"),
}
KEYS = ("engine", "op_counts", "ratios", "ns_per_pixel", "span_ns", "accuracy")


def check(data: dict) -> dict:
    """The provider's dict, its keys checked (a wrong key is an engine bug, said plainly)."""
    unknown = set(data) - set(KEYS)
    if unknown:
        raise ValueError(f"measure_for_claims: unknown keys {sorted(unknown)} (expected {KEYS})")
    for pair in data.get("ratios", {}):
        if pair not in PAIRS:
            raise ValueError(f"measure_for_claims: unknown ratio {pair!r} (expected {sorted(PAIRS)})")
    return data


def measure_scanline(repeats: int = 15, precision: str = "float32") -> dict | None:
    """The engine's measurements, or None where the engine does not provide them yet."""
    try:
        from ..scanline import measure_for_claims
        import numba  # noqa: F401  (the engine compiles with it; a GPU image may lack it)
    except ImportError:
        return None
    return check(measure_for_claims(repeats=repeats, precision=precision))
