"""The paper's scan-line engine (CPU): its recurrences, compiled by numba.

Importing this package does not import numba: `render`, `outputs`, `render_outputs`, `render_ids`,
`timings` load the compiled engine (engine.py) on first use, so the GL path
never pays for it. The lab that counts, times and studies these loops is
pyrender_app/measure/, which this package never imports.
"""

import threading

# numba's fork-safe threading layer (workqueue, cache.py) takes one parallel launch at a time
_ONE_AT_A_TIME = threading.RLock()


def render(scene, options=None, restart=0, strict=True):
    """float32 (H, W, 4) as the GL engine's raw output, attributes linear in screen space;
    options: an options.Options (engine scanline; its precision is the state's);
    restart = K > 0 sets every span up afresh each K pixels (float32 drift remedy).
    The scene is drawn as given: pyrender_app.engine.ScanlineEngine rescales one far from
    unit size. strict=False: near/far that cannot be fitted to the mesh are the camera's own."""
    from .engine import render as _render
    with _ONE_AT_A_TIME:
        return _render(scene, _options(options), restart, strict)


def render_depth(scene, options=None, restart=0, strict=True):
    """(float32 rgba as render, float32 (H, W) eye-space depth along the view axis in the
    given scene's units, inf where uncovered)."""
    img, z, _ = render_outputs(scene, options, True, False, restart, strict)
    return img, z


def render_outputs(scene, options=None, depth=True, ids=True, restart=0, strict=True):
    """(float32 rgba as render, depth as render_depth's or None, int32 (H, W) object index per
    pixel (scene.objects), -1 where uncovered, or None) from one raster; the scene drawn as given
    (pyrender_app.engine.ScanlineEngine rescales)."""
    from .engine import render_outputs as _render_outputs
    with _ONE_AT_A_TIME:
        return _render_outputs(scene, _options(options), depth, ids, restart, strict)


def outputs(scene, options=None, depth=False, ids=False, faces=False, restart=0, strict=True):
    """(rgba in the precision's dtype, depth, ids, mesh face per pixel), each None unless asked
    for, from one raster; the scene drawn as given (pyrender_app.engine.ScanlineEngine rescales)."""
    from .engine import outputs as _outputs
    with _ONE_AT_A_TIME:
        return _outputs(scene, _options(options), depth, ids, faces, restart, strict)


def render_ids(scene, options=None, strict=True):
    """(rgba in the precision's dtype, mesh face index per pixel, -1 where uncovered)."""
    from .engine import render_ids as _render_ids
    with _ONE_AT_A_TIME:
        return _render_ids(scene, _options(options), strict)


def timings(scene, methods, options=None, repeats=5, restart=0, per_sample=1):
    """Per method: frame_ms, ns_per_pixel (inner loop alone), setup_ns_per_span, rounds;
    per_sample frames back to back make each timed sample."""
    from .engine import timings as _timings
    with _ONE_AT_A_TIME:
        return _timings(scene, methods, _options(options), repeats, restart, per_sample)


def compile(precisions=("float32", "float64")) -> dict:
    """Compile (or load from numba's cache) the engine for each precision now, so that a first
    render does not wait for it: seconds per precision. `make setup` runs it
    (`python -m pyrender_app.scanline`), printing the compile line while it works."""
    from .engine import compile_engine
    with _ONE_AT_A_TIME:
        return {p: compile_engine(p) for p in precisions}


def runs(scene, method: str) -> bool:
    """Whether the engine can run the method on this scene: a method with only the
    constant-L recurrence needs constant_vectors (adapter.py); the others always run."""
    from ..shading import methods as M
    from .adapter import constant_vectors
    sl = M.get(method).scanline
    return sl.surface is not None or sl.gouraud or constant_vectors(scene)


def _options(options):
    from dataclasses import replace

    from ..shading import methods as M
    from ..shading.options import Options
    return replace(options or Options(), engine=M.SCANLINE)
