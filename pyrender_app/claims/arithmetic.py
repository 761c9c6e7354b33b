"""Operation counts for the claims: the scan-line engine's own loops and setups counted
as they run (measure/opcount.py: Counted numbers, no compiler needed), beside the
paper's stated counts (methods.LOOPS, the one table of them); and Section 5's two
ways of having F - P, counted.
"""

from __future__ import annotations

from ..shading import methods as M

OPS = M.OPS

CLAIM_LOOPS = {
    "duff-op-count": ("duff-diffuse", "duff-blinn", M.DUFF_EQ17.name, M.DUFF_EQ33.name, "duff-eq34"),
    "hybrid-op-count": (M.HYBRID.name, "hybrid-diffuse"),
    "reflection-op-count": ("reflection-diffuse", "reflection-blinn", "reflection-eq17", "reflection-eq34"),
}
BREAK_EVEN_LOOPS = ("duff-diffuse", "reflection-diffuse")     # the trade of Section 4: sqrt for 1 add


def inner_counts() -> dict:
    """{loop id: per-pixel counts} of every loop the paper states a count for."""
    from ..measure.opcount import span_ops
    return {k: {op: int(round(v)) for op, v in span_ops(p.span).items()} for k, p in M.LOOPS.items() if p.paper}


def setup_counts() -> dict:
    """{loop id: operations of one span's setup}, counted on the setup the raster and the timer run."""
    from ..measure.opcount import setup_ops
    return {k: setup_ops(M.LOOPS[k].span) for k in BREAK_EVEN_LOOPS}


def f_minus_p_counts(pixels: int = 8) -> dict:
    """Operations per pixel of the two ways to have F - P along a span, counted while they run."""
    from ..measure.counted import Counted, Ops

    F, P0, dP = (1.0, 2.0, 3.0), (0.1, 0.2, 0.3), (0.01, 0.02, 0.03)
    FP0 = [f - p for f, p in zip(F, P0)]
    a, b = Ops(), Ops()
    fp = [Counted(x, a) for x in FP0]
    p = [Counted(x, b) for x in P0]
    for _ in range(pixels):
        fp = [c - d for c, d in zip(fp, dP)]                  # F - P advanced: 3 per pixel
        p = [c + d for c, d in zip(p, dP)]                    # P advanced ...
        _ = [f - c for f, c in zip(F, p)]                     # ... then F - P formed: 3 more
    return {"interpolate_F_minus_P": a.per_pixel(pixels), "interpolate_P_then_subtract": b.per_pixel(pixels)}
