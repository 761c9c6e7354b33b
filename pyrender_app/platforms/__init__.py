"""Headless OpenGL contexts: EGL first, OSMesa where EGL is missing.

`PYRENDER_APP_GL=egl|osmesa` forces one platform.
"""

from __future__ import annotations

import os

from ..errors import NoOpenGLError

GL_REQUIRE = 330

INSTALL_HINT = ("no usable OpenGL 3.3: install Mesa's EGL and drivers "
                "(Debian/Ubuntu: apt-get install libegl1 libgl1-mesa-dri; or libosmesa6 for OSMesa)")

_context = None


def create_context():
    """The process-wide headless moderngl context (created once)."""
    global _context
    if _context is not None:
        return _context
    wanted = os.environ.get("PYRENDER_APP_GL", "").lower()
    order = [wanted] if wanted in ("egl", "osmesa") else ["egl", "osmesa"]
    errors = []
    for name in order:
        try:
            if name == "egl":
                from .egl import create
            else:
                from .osmesa import create
            _context = create(GL_REQUIRE)
            return _context
        except Exception as e:  # each platform fails in its own way
            errors.append(f"{name}: {str(e).splitlines()[0] if str(e) else type(e).__name__}")
    raise NoOpenGLError(f"{INSTALL_HINT} ({'; '.join(errors)})")


def renderer_string(ctx) -> str:
    return ctx.info.get("GL_RENDERER", "unknown")


def gl_version_string(ctx) -> str:
    return ctx.info.get("GL_VERSION", "unknown")
