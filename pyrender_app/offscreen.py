"""OffscreenRenderer: the Python API's renderer, one GL context reused across calls.

As pyrender's OffscreenRenderer, it is made once and given a scene per call.
It keeps the compiled programs (keyed by the program description, so moving
the camera or changing a light's value compiles nothing) and the mesh's
buffers (uploaded again only for another mesh or eye, so another method on
the same scene uploads nothing). `render` returns what `render --raw` writes;
the command line's `render` is built on `strips` and `frame`. Both engines are reached
through pyrender_app.engine (Engine.render(scene, options) -> Frame), which rescales a
scene far from unit size and gives its depth back in the scene's own units.
"""

from __future__ import annotations

from contextlib import contextmanager
from typing import TYPE_CHECKING, Iterator

import numpy as np

from .shading import methods as M
from .engine import Engines
from .scene.arguments import api
from .scene.budget import check_render
from .errors import InputError
from .shading.options import DEFAULT_ENGINE, DEFAULT_PRECISION, Options
from .scene.scene import require_scene
from .scene.validate import show, show_object

if TYPE_CHECKING:
    from .gl.renderer import Renderer
    from .engine import Engine, Frame
    from .scene.scene import Scene



STRIP_ROWS = 64   # rows a strip of `strips`


class OffscreenRenderer:
    """Renders scenes headless into float32 images; use it as a context manager.

    It holds a GL context of its own (docs/api.md: what a renderer costs and holds),
    current only during its calls: the caller's context is current again after each,
    and any thread may call it (one call at a time; others wait).

    >>> with OffscreenRenderer() as r:
    ...     rgba = r.render(scene, method="phong")   # doctest: +SKIP
    """

    def __init__(self) -> None:
        self._context = None        # platforms.Context, taken on first use
        self._gl = None
        self._engines = Engines(None)   # the GL one made on the Renderer once there is one

    def __enter__(self) -> "OffscreenRenderer":
        return self

    def __exit__(self, *exc) -> None:
        self.release()

    @contextmanager
    def gl(self) -> "Iterator[Renderer]":
        """The GL Renderer (programs, buffers, target) with this renderer's context current
        for the block; both made on first use."""
        from .gl.platforms import take_context
        from .gl.renderer import Renderer

        if self._context is None:
            self._context = take_context()
        with self._context.current(type(self).__name__):
            if self._gl is None:
                self._gl = Renderer(self._context.ctx)
            yield self._gl

    @property
    def renderer(self) -> "Renderer":
        """The GL Renderer for low-level use (reference.reference_image(r.renderer, ...), its counts),
        with this renderer's context made current on the calling thread and left current there;
        `with r.gl() as gl:` is the same but gives the caller's context back afterwards."""
        from .gl.platforms import take_context
        from .gl.renderer import Renderer

        if self._context is None:
            self._context = take_context()
        self._context.make_current(type(self).__name__)
        if self._gl is None:
            self._gl = Renderer(self._context.ctx)
        return self._gl

    def release(self) -> None:
        """Free every GL object this renderer made (programs too) and hand its context back."""
        from .errors import GLForkError
        from .gl.platforms import give_back

        context, gl = self._context, self._gl
        self._context = self._gl = None
        self._engines = Engines(None)
        if context is None:
            return
        try:
            if gl is not None:
                with context.current(type(self).__name__):
                    gl.release()
        except GLForkError:   # a fork child's copy of the parent's renderer: nothing to free here
            return
        give_back(context)

    def engines(self) -> Engines:
        """Both engines (pyrender_app.engine: the one interface), the GL one on this renderer's
        Renderer: use them with this renderer's context current (`with r.gl():`)."""
        if self._gl is not None and (self._engines.gl is None or self._engines.gl.renderer is not self._gl):
            self._engines.use_renderer(self._gl)
        return self._engines

    def unit_scene(self, scene: "Scene") -> "Scene":
        """The scene as the engines draw it (engine.Engine.unit: the one rescale, a power of two
        where it is far from unit size): for timing loops that prepare draws themselves."""
        return self._engines.scanline.unit(scene)[0]

    def engine(self, name: str) -> "Engine":
        """engines()[name]: the GL engine ("gl") or the scan-line engine ("scanline")."""
        return self.engines()[name]

    @api("OffscreenRenderer.render")   # keywords that do not bind; the values' checks are in _options
    def render(self, scene: "Scene", method: str = M.REFERENCE, vectors: str | None = None,
               highlight: str = M.DEFAULT_HIGHLIGHT, engine: str = DEFAULT_ENGINE,
               precision: str = DEFAULT_PRECISION, depth: bool = False, ids: bool = False) -> "np.ndarray | tuple":
        """float32 (height, width, 4): linear RGB before clamping, coverage in alpha, row 0 at the
        top; exactly what `pyrender-app render SCENE --raw` writes for the same scene and options.

        method: a name of `pyrender-app methods`; vectors: "exact", "reflect", "reflect-literal" or
        None (the method's default); highlight: "phong" or "blinn"; engine: "gl" or "scanline";
        precision: "float32" or (scanline only) "float64". depth=True adds depth: float32
        (height, width), the eye-space distance along the view axis in the scene's units, inf
        where uncovered, row 0 at the top (`render --depth`). ids=True adds ids: int32
        (height, width), the index in scene.objects of the object seen at each pixel, -1 where
        nothing is (`render --ids`). Returns rgba, (rgba, depth), (rgba, ids) or (rgba, depth, ids);
        all from the same draw. Bad values raise InputError.
        """
        options = self._options("render", scene, method, vectors, highlight, engine, precision)
        for name, flag in (("depth", depth), ("ids", ids)):
            if not isinstance(flag, (bool, np.bool_)):
                raise InputError("OffscreenRenderer.render", f"{name}: expected True or False, got {show(flag)}")
        frame = self._frame(scene, options, bool(depth), bool(ids))
        if not (depth or ids):
            return frame.rgba
        return (frame.rgba, *(a for a, on in ((frame.depth, depth), (frame.ids, ids)) if on))

    def frame(self, scene: "Scene", options: Options, depth: bool = False, ids: bool = False) -> "Frame":
        """pyrender_app.engine.Frame (rgba, depth, ids) of a Scene drawn with an Options, the
        engine interface's own call (`render` is this with its keywords made into the Options);
        a loop can make the Options once. Bad values raise InputError."""
        where = "OffscreenRenderer.frame"
        require_scene(where, scene)
        if not isinstance(options, Options):
            raise InputError(where, f"options: expected a pyrender_app.shading.options.Options, "
                                    f"got {show_object(options)}")
        for name, flag in (("depth", depth), ("ids", ids)):
            if not isinstance(flag, (bool, np.bool_)):
                raise InputError(where, f"{name}: expected True or False, got {show(flag)}")
        return self._frame(scene, options.validate(api=where), bool(depth), bool(ids))

    def _frame(self, scene: "Scene", options: Options, depth: bool, ids: bool = False) -> "Frame":
        check_render(scene, options.engine == M.SCANLINE)   # the scan-line engine takes no GL context
        if options.engine == M.SCANLINE:
            return self.engine(M.SCANLINE).render(scene, options, depth=depth, ids=ids)
        with self.gl():
            return self.engine(options.engine).render(scene, options, depth=depth, ids=ids)

    def strips(self, scene: "Scene", method: str = M.REFERENCE, vectors: str | None = None,
               highlight: str = M.DEFAULT_HIGHLIGHT, engine: str = DEFAULT_ENGINE,
               precision: str = DEFAULT_PRECISION, rows: int = STRIP_ROWS) -> Iterator[tuple]:
        """As render, as (top row, float32 (n, width, 4) strip) pairs top first: a large image is
        never held whole beside the GL's (the command line streams these to its files)."""
        options = self._options("strips", scene, method, vectors, highlight, engine, precision)
        check_render(scene, options.engine == M.SCANLINE)   # the command line's render passes here too
        if options.engine == M.SCANLINE:
            img = self.engine(M.SCANLINE).render(scene, options).rgba
            return ((top, img[top:top + rows]) for top in range(0, len(img), rows))
        with self.gl():
            strips = self.engine(options.engine).draw(scene, options).read_strips(rows)
        return self._current_each(strips)

    def _current_each(self, items: Iterator) -> Iterator:
        """The items of a GL generator, each read with this renderer's context current."""
        while True:
            with self.gl():
                item = next(items, None)
            if item is None:
                return
            yield item

    @staticmethod
    def _options(call, scene, method, vectors, highlight, engine, precision) -> Options:
        # the command line's checks, each error naming this method and its keyword
        api = f"OffscreenRenderer.{call}"
        require_scene(api, scene)
        return Options(method, vectors, highlight, engine=engine, precision=precision).validate(api=api)


@contextmanager
def borrowed(call: str, renderer: "OffscreenRenderer | None") -> "Iterator[OffscreenRenderer]":
    """The caller's renderer for a block (its context, programs and buffers reused), or a new one
    released after it where None is given; anything else is InputError naming `call`."""
    if renderer is not None and not isinstance(renderer, OffscreenRenderer):
        raise InputError(call, f"renderer: expected a pyrender_app.OffscreenRenderer or None, "
                               f"got {show_object(renderer)}")
    if renderer is not None:
        yield renderer
        return
    own = OffscreenRenderer()
    try:
        yield own
    finally:
        own.release()
