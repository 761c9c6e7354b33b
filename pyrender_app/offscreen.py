"""OffscreenRenderer: the Python API's renderer, one GL context reused across calls.

As pyrender's OffscreenRenderer, it is made once and given a scene per call.
It keeps the compiled programs (keyed by the program description, so moving
the camera or changing a light's value compiles nothing) and the mesh's
buffers (uploaded again only for another mesh or eye, so another method on
the same scene uploads nothing). `render` returns what `render --raw` writes;
the command line's `render` is built on `strips`.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Callable, Iterator

import numpy as np

from . import methods as M
from .errors import InputError
from .options import Options

if TYPE_CHECKING:
    from .renderer import Renderer
    from .scene import Scene

ENGINES = ("gl", "scanline")        # gl: the GLSL programs; scanline: the paper's CPU inner loops
PRECISIONS = ("float32", "float64")  # the scan-line recurrences' state; the GL shades in float32
DEFAULT_ENGINE, DEFAULT_PRECISION = ENGINES[0], PRECISIONS[0]


def check_engine(engine: str, precision: str) -> None:
    """A known engine and precision, and one the engine has (InputError naming the option)."""
    if engine not in ENGINES:
        raise InputError("--engine", f"unknown engine {engine!r} (expected {', '.join(ENGINES)})")
    if precision not in PRECISIONS:
        raise InputError("--precision", f"unknown precision {precision!r} (expected {', '.join(PRECISIONS)})")
    if engine == DEFAULT_ENGINE and precision != DEFAULT_PRECISION:
        raise InputError("--precision", f"{precision}: the {engine} engine shades in {DEFAULT_PRECISION} only "
                                        f"(use --engine scanline)")


def scanline_render() -> Callable:
    """pyrender_app.scanline.render(scene, method, vectors, highlight, precision), or an InputError
    naming the engine where this build has none."""
    from . import scanline

    render = getattr(scanline, "render", None)
    if render is None:
        raise InputError("--engine", "scanline is not available in this build "
                                     "(pyrender_app.scanline has no render)")
    return render


class OffscreenRenderer:
    """Renders scenes headless into float32 images; use it as a context manager.

    >>> with OffscreenRenderer() as r:
    ...     rgba = r.render(scene, method="phong")   # doctest: +SKIP
    """

    def __init__(self) -> None:
        self._gl = None
        self._last = (None, None)   # (scene given, the scene rescaled to unit size)

    def __enter__(self) -> "OffscreenRenderer":
        return self

    def __exit__(self, *exc) -> None:
        self.release()

    @property
    def renderer(self) -> "Renderer":
        """The GL Renderer (programs, buffers, target), made with the context on first use."""
        if self._gl is None:
            from .platforms import create_context
            from .renderer import Renderer

            self._gl = Renderer(create_context())
        return self._gl

    def release(self) -> None:
        """Free the GL buffers and target (the process-wide context stays for the next renderer)."""
        if self._gl is not None:
            self._gl.release()
            self._gl = None
        self._last = (None, None)

    def unit_scene(self, scene: "Scene") -> "Scene":
        """The scene as the renderer shades it: rescaled by a power of two where it is far from unit
        size (docs/scene-format.md), as the scene loader does; the same object for the same scene."""
        if self._last[0] is not scene:
            from .scale import unit_scaled

            self._last = (scene, unit_scaled(scene))
        return self._last[1]

    def render(self, scene: "Scene", method: str = M.REFERENCE, vectors: str | None = None,
               highlight: str = M.DEFAULT_HIGHLIGHT, engine: str = DEFAULT_ENGINE,
               precision: str = DEFAULT_PRECISION) -> np.ndarray:
        """float32 (height, width, 4): linear RGB before clamping, coverage in alpha, row 0 at the
        top; exactly what `pyrender-app render SCENE --raw` writes for the same scene and options.

        method: a name of `pyrender-app methods`; vectors: "exact", "reflect", "reflect-literal" or
        None (the method's default); highlight: "phong" or "blinn"; engine: "gl" or "scanline";
        precision: "float32" or (scanline only) "float64". Bad values raise InputError.
        """
        options = self._options(method, vectors, highlight, engine, precision)
        scene = self.unit_scene(scene)
        if engine != DEFAULT_ENGINE:
            return self._scanline(scene, method, vectors, highlight, precision)
        gl = self.renderer
        gl.draw_scene(scene, options)
        return gl.read()

    def strips(self, scene: "Scene", method: str = M.REFERENCE, vectors: str | None = None,
               highlight: str = M.DEFAULT_HIGHLIGHT, engine: str = DEFAULT_ENGINE,
               precision: str = DEFAULT_PRECISION, rows: int = 64) -> Iterator[tuple]:
        """As render, as (top row, float32 (n, width, 4) strip) pairs top first: a large image is
        never held whole beside the GL's (the command line streams these to its files)."""
        options = self._options(method, vectors, highlight, engine, precision)
        scene = self.unit_scene(scene)
        if engine != DEFAULT_ENGINE:
            img = self._scanline(scene, method, vectors, highlight, precision)
            return ((top, img[top:top + rows]) for top in range(0, len(img), rows))
        gl = self.renderer
        gl.draw_scene(scene, options)
        return gl.read_strips(rows)

    @staticmethod
    def _options(method, vectors, highlight, engine, precision) -> Options:
        options = Options(method, vectors, highlight).validate()
        check_engine(engine, precision)
        if engine != DEFAULT_ENGINE:
            scanline_render()   # not in this build: say so before any work
        elif DEFAULT_ENGINE not in options.record.engines:   # the scan-line engine checks its own
            raise InputError("--method", f"{method} runs on {', '.join(options.record.engines)} only, "
                                         f"not {DEFAULT_ENGINE} (use --engine scanline)")
        return options

    @staticmethod
    def _scanline(scene, method, vectors, highlight, precision) -> np.ndarray:
        img = scanline_render()(scene, method, vectors, highlight, precision)
        return np.ascontiguousarray(img, dtype=np.float32)
