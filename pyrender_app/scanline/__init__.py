"""The paper's scan-line engine (CPU): its recurrences, counted and compiled.

Importing this package does not import numba: `render`, `render_ids`,
`timings` load the compiled engine (engine.py) on first use, so the GL path
never pays for it. The counted float64 recurrences of algebra.py and the
Counted numbers stay importable from here.
"""

from .algebra import (PAPER_COUNTS, _quadratic_ratio, _run, _span, duff_diffuse,  # noqa: F401
                      duff_with_highlight, hybrid_highlight, reflection_diffuse)
from .counted import Counted, Ops, csqrt  # noqa: F401


def render(scene, method="phong", vectors=None, highlight="phong", precision="float32", restart=0):
    """float32 (H, W, 4) as the GL engine's raw output, attributes linear in screen space;
    restart = K > 0 sets every span up afresh each K pixels (float32 drift remedy)."""
    from .engine import render as _render
    return _render(scene, method, vectors, highlight, precision, restart)


def render_ids(scene, method="phong", vectors=None, highlight="phong", precision="float32"):
    """(rgba in the precision's dtype, mesh face index per pixel, -1 where uncovered)."""
    from .engine import render_ids as _render_ids
    return _render_ids(scene, method, vectors, highlight, precision)


def timings(scene, methods, precision="float32", highlight="phong", repeats=5, restart=0):
    """Per method: frame_ms, ns_per_pixel (inner loop alone), setup_ns_per_span."""
    from .engine import timings as _timings
    return _timings(scene, methods, precision, highlight, repeats, restart)


def method_names():
    from .variants import BY_NAME
    return tuple(BY_NAME)
