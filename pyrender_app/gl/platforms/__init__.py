"""Headless OpenGL contexts: EGL first, OSMesa where EGL is missing.

`PYRENDER_APP_GL=egl|osmesa` forces one platform.

Two kinds of use. The commands draw on one process-wide context, current on the
main thread (`create_context`). The Python API's renderers each take a context
of their own from a small pool (`take_context`, `give_back`), make it current
only for each call and give the caller's context back after (`Context.current`),
so they work from any thread, one call at a time per renderer, beside the user's
own GL. A process forked after GL started has the parent's driver state but not
its threads: GL there hangs, so it is refused in one line instead.
"""

from __future__ import annotations

import os
import threading
from contextlib import contextmanager

from ...constants import IDLE_CONTEXTS
from ...errors import GLForkError, NoOpenGLError
from . import current as _current
from . import osmesa as _osmesa

GL_REQUIRE = 330

INSTALL_HINT = ("no usable OpenGL 3.3: install Mesa's EGL and drivers "
                "(Debian/Ubuntu: apt-get install libegl1 libgl1-mesa-dri; or libosmesa6 for OSMesa)")

_context = None
_started_in = None      # the pid that first started GL; a fork child's pid differs
_pool: list = []        # idle renderer contexts, current nowhere
_pool_lock = threading.Lock()


def _check_fork(what: str) -> None:
    if _started_in is not None and _started_in != os.getpid():
        raise GLForkError(f"{what}: this process was forked from one that had started OpenGL, whose driver "
                          f"threads a forked child lacks (GL here would hang); start worker processes with "
                          f"multiprocessing.get_context('spawn') (or 'forkserver'), or fork before any rendering")


def _new_context():
    global _started_in
    _check_fork("OpenGL")
    wanted = os.environ.get("PYRENDER_APP_GL", "").lower()
    order = [wanted] if wanted in ("egl", "osmesa") else ["egl", "osmesa"]
    errors = []
    for name in order:
        try:
            if name == "egl":
                from .egl import create
            else:
                from .osmesa import create
            ctx = create(GL_REQUIRE)
            _started_in = os.getpid()
            return ctx
        except Exception as e:  # each platform fails in its own way
            errors.append(f"{name}: {str(e).splitlines()[0] if str(e) else type(e).__name__}")
    raise NoOpenGLError(f"{INSTALL_HINT} ({'; '.join(errors)})")


def create_context():
    """The process-wide headless moderngl context (created once, current on this thread)."""
    global _context
    _check_fork("OpenGL")
    if _context is None:
        _context = _new_context()
    return _context


def is_osmesa(ctx) -> bool:
    return "osmesa" in (getattr(ctx, "extra", None) or {})


class Context:
    """A renderer's own moderngl context, made current only inside `current()`."""

    def __init__(self, ctx, handle, lock):
        self.ctx, self.handle, self.lock = ctx, handle, lock
        self.before = None   # the thread's contexts before make_current left this one current

    @contextmanager
    def current(self, what: str):
        """Make the context current on this thread for the block, then the caller's again."""
        _check_fork(what)
        with self.lock:
            if is_osmesa(self.ctx):   # OSMesa: the caller's OSMesa context saved and given back alike
                lib, handle, buf = self.ctx.extra["osmesa"]
                saved = _current.osmesa_save(lib)
                _osmesa.bind(lib, handle, buf)
                try:
                    yield self.ctx
                finally:
                    _current.osmesa_restore(lib, saved)
                return
            saved = _current.save()
            self.ctx.__enter__()
            try:
                if _current.egl_context() != self.handle:
                    raise RuntimeError(f"{what}: its GL context could not be made current on this thread")
                yield self.ctx
            finally:
                _current.restore(saved, lambda: self.ctx.__exit__(None, None, None))


    def make_current(self, what: str) -> None:
        """Make the context current on this thread and leave it so (low-level access to the
        Renderer; `current()` is the call that gives the caller's context back)."""
        _check_fork(what)
        with self.lock:
            if is_osmesa(self.ctx):
                lib, handle, buf = self.ctx.extra["osmesa"]
                if lib.OSMesaGetCurrentContext() != handle:
                    self.before = _current.osmesa_save(lib)   # given back by let_go
                _osmesa.bind(lib, handle, buf)
                return
            if _current.egl_context() != self.handle:
                self.before = _current.save()   # given back by let_go
            self.ctx.__enter__()
            if _current.egl_context() != self.handle:
                raise RuntimeError(f"{what}: its GL context could not be made current on this thread "
                                   f"(it is current on another)")

    def let_go(self) -> None:
        """Before the context is pooled: if it is current on this thread, make current again what
        was before `make_current` (the commands' process-wide context), else nothing."""
        if is_osmesa(self.ctx):
            lib = self.ctx.extra["osmesa"][0]
            if lib.OSMesaGetCurrentContext() == self.handle:
                _current.osmesa_restore(lib, self.before)
        elif _current.egl_context() == self.handle:
            _current.restore(self.before or (None, None), lambda: self.ctx.__exit__(None, None, None))
        self.before = None


def take_context() -> Context:
    """An idle pooled context, or a new one; current nowhere (the caller's context stays current)."""
    _check_fork("OffscreenRenderer")
    with _pool_lock:
        if _pool:
            return _pool.pop()
    saved, saved_osmesa = _current.save(), _current.osmesa_save(_osmesa.loaded())
    ctx = _new_context()
    if is_osmesa(ctx):   # made current on creation too: the caller's given back
        lib, handle, _ = ctx.extra["osmesa"]
        _current.osmesa_restore(lib, saved_osmesa)
        return Context(ctx, handle, threading.RLock())
    handle = _current.egl_context()   # a new standalone context is made current on creation
    _current.restore(saved, lambda: ctx.__exit__(None, None, None))
    return Context(ctx, handle, threading.RLock())


def give_back(context: Context) -> None:
    """Return a renderer's context (its objects already freed) to the pool, or free it."""
    if _started_in != os.getpid():
        return   # a fork child's copy: never touched
    context.let_go()
    with _pool_lock:
        if len(_pool) < IDLE_CONTEXTS and context not in _pool:
            _pool.append(context)
            return
    if not is_osmesa(context.ctx):
        context.ctx.release()


def renderer_string(ctx) -> str:
    return ctx.info.get("GL_RENDERER", "unknown")


def gl_version_string(ctx) -> str:
    return ctx.info.get("GL_VERSION", "unknown")
