"""OffscreenRenderer: the Python API's renderer, one GL context reused across calls.

As pyrender's OffscreenRenderer, it is made once and given a scene per call.
It keeps the compiled programs (keyed by the program description, so moving
the camera or changing a light's value compiles nothing) and the mesh's
buffers (uploaded again only for another mesh or eye, so another method on
the same scene uploads nothing). `render` returns what `render --raw` writes;
the command line's `render` is built on `strips`.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Iterator

import numpy as np

from . import methods as M
from .errors import InputError
from .options import DEFAULT_ENGINE, DEFAULT_PRECISION, Options
from .scene import require_scene
from .validate import show

if TYPE_CHECKING:
    from .renderer import Renderer
    from .scene import Scene



STRIP_ROWS = 64   # rows a strip of `strips`


class OffscreenRenderer:
    """Renders scenes headless into float32 images; use it as a context manager.

    >>> with OffscreenRenderer() as r:
    ...     rgba = r.render(scene, method="phong")   # doctest: +SKIP
    """

    def __init__(self) -> None:
        self._gl = None
        self._last = (None, None)   # (scene given, the scene rescaled to unit size)
        self._factor = 1.0          # the rescaling's power of two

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
            from .scale import unit_factor, unit_scaled

            self._last, self._factor = (scene, unit_scaled(scene)), unit_factor(scene)
        return self._last[1]

    def render(self, scene: "Scene", method: str = M.REFERENCE, vectors: str | None = None,
               highlight: str = M.DEFAULT_HIGHLIGHT, engine: str = DEFAULT_ENGINE,
               precision: str = DEFAULT_PRECISION, depth: bool = False) -> "np.ndarray | tuple":
        """float32 (height, width, 4): linear RGB before clamping, coverage in alpha, row 0 at the
        top; exactly what `pyrender-app render SCENE --raw` writes for the same scene and options.

        method: a name of `pyrender-app methods`; vectors: "exact", "reflect", "reflect-literal" or
        None (the method's default); highlight: "phong" or "blinn"; engine: "gl" or "scanline";
        precision: "float32" or (scanline only) "float64". depth=True returns (rgba, depth):
        depth float32 (height, width), the eye-space distance along the view axis in the
        scene's units, inf where uncovered, row 0 at the top (`render --depth`).
        Bad values raise InputError.
        """
        options = self._options("render", scene, method, vectors, highlight, engine, precision)
        if not isinstance(depth, (bool, np.bool_)):
            raise InputError("OffscreenRenderer.render", f"depth: expected True or False, got {show(depth)}")
        if not depth:
            img = self._draw(scene, options)
            return self.renderer.read() if img is None else img
        unit = self.unit_scene(scene)
        if options.engine == M.SCANLINE:
            from . import scanline

            img, z = scanline.render_depth(unit, options)
        else:
            self.renderer.draw_scene(unit, options)
            img, z = self.renderer.read(), self.renderer.read_depth(unit)
        if self._factor != 1.0:
            z /= np.float32(self._factor)   # back to the scene's own units (exact: a power of two)
        return img, z

    def strips(self, scene: "Scene", method: str = M.REFERENCE, vectors: str | None = None,
               highlight: str = M.DEFAULT_HIGHLIGHT, engine: str = DEFAULT_ENGINE,
               precision: str = DEFAULT_PRECISION, rows: int = STRIP_ROWS) -> Iterator[tuple]:
        """As render, as (top row, float32 (n, width, 4) strip) pairs top first: a large image is
        never held whole beside the GL's (the command line streams these to its files)."""
        img = self._draw(scene, self._options("strips", scene, method, vectors, highlight, engine, precision))
        if img is None:
            return self.renderer.read_strips(rows)
        return ((top, img[top:top + rows]) for top in range(0, len(img), rows))

    def _draw(self, scene: "Scene", options: Options) -> np.ndarray | None:
        """Shade the scene: the scan-line engine's image, or None once the GL target holds it."""
        scene = self.unit_scene(scene)
        if options.engine == M.SCANLINE:
            return self._scanline(scene, options)
        self.renderer.draw_scene(scene, options)
        return None

    @staticmethod
    def _options(call, scene, method, vectors, highlight, engine, precision) -> Options:
        # the command line's checks, each error naming this method and its keyword
        api = f"OffscreenRenderer.{call}"
        require_scene(api, scene)
        return Options(method, vectors, highlight, engine=engine, precision=precision).validate(api=api)

    @staticmethod
    def _scanline(scene, options: Options) -> np.ndarray:
        from . import scanline   # numba is imported only here: the GL path never loads it

        return np.ascontiguousarray(scanline.render(scene, options), dtype=np.float32)
