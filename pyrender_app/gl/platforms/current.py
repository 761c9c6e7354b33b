"""Whose GL context is current on this thread: saved before a renderer's call, given back after.

A thread has one current context. The caller's (their own moderngl context, a
notebook's window) is saved, the renderer's made current for the call, and the
caller's made current again, so neither draws into the other's objects. EGL and
GLX contexts are saved and restored through their libraries (ctypes); without a
saved one the renderer's context is released, so any other thread may take it next.
OSMesa's (where the renderer runs on OSMesa) likewise, with the buffer, type and size
it was made current with (`osmesa_save`, `osmesa_restore`).
"""

from __future__ import annotations

import ctypes
import ctypes.util
from functools import lru_cache

EGL_DRAW, EGL_READ = 0x3059, 0x305A
OSMESA_TYPE = 0x23   # OSMesaGetIntegerv: the type the current buffer was made current with


@lru_cache(maxsize=None)
def _lib(name: str):
    path = ctypes.util.find_library(name)
    try:
        return ctypes.CDLL(path) if path else None
    except OSError:
        return None


@lru_cache(maxsize=None)
def _egl():
    lib = _lib("EGL")
    if lib is not None:
        for f in ("eglGetCurrentDisplay", "eglGetCurrentSurface", "eglGetCurrentContext"):
            getattr(lib, f).restype = ctypes.c_void_p
        lib.eglGetCurrentSurface.argtypes = [ctypes.c_int]
        lib.eglMakeCurrent.argtypes = [ctypes.c_void_p] * 4
        lib.eglMakeCurrent.restype = ctypes.c_uint
    return lib


@lru_cache(maxsize=None)
def _glx():
    lib = _lib("GL")
    if lib is not None and hasattr(lib, "glXGetCurrentContext"):
        for f in ("glXGetCurrentDisplay", "glXGetCurrentContext"):
            getattr(lib, f).restype = ctypes.c_void_p
        lib.glXGetCurrentDrawable.restype = ctypes.c_ulong
        lib.glXMakeCurrent.argtypes = [ctypes.c_void_p, ctypes.c_ulong, ctypes.c_void_p]
        return lib
    return None


def egl_context() -> int | None:
    """The EGLContext current on this thread (None: none, or no libEGL)."""
    egl = _egl()
    return egl.eglGetCurrentContext() if egl is not None else None


def save() -> tuple:
    """This thread's current EGL and GLX contexts, as `restore` takes them."""
    egl, glx = _egl(), _glx()
    e = g = None
    if egl is not None and egl.eglGetCurrentContext():
        e = (egl.eglGetCurrentDisplay(), egl.eglGetCurrentSurface(EGL_DRAW),
             egl.eglGetCurrentSurface(EGL_READ), egl.eglGetCurrentContext())
    if glx is not None and glx.glXGetCurrentContext():
        g = (glx.glXGetCurrentDisplay(), glx.glXGetCurrentDrawable(), glx.glXGetCurrentContext())
    return e, g


def restore(saved: tuple, release) -> None:
    """Make the saved contexts current again; `release()` first lets go of the renderer's."""
    e, g = saved
    if e is not None:
        _egl().eglMakeCurrent(*e)
    else:
        release()
    if g is not None:
        _glx().glXMakeCurrent(*g)


def osmesa_save(lib) -> tuple | None:
    """This thread's current OSMesa context as OSMesaMakeCurrent takes it again (context,
    buffer, type, width, height), or None (none current, or libOSMesa not loaded)."""
    if lib is None or not lib.OSMesaGetCurrentContext():
        return None
    ctx = lib.OSMesaGetCurrentContext()
    w, h, fmt, buf, kind = (ctypes.c_int(), ctypes.c_int(), ctypes.c_int(), ctypes.c_void_p(), ctypes.c_int())
    lib.OSMesaGetColorBuffer(ctx, ctypes.byref(w), ctypes.byref(h), ctypes.byref(fmt), ctypes.byref(buf))
    lib.OSMesaGetIntegerv(OSMESA_TYPE, ctypes.byref(kind))
    return ctx, buf.value, kind.value, w.value, h.value


def osmesa_restore(lib, saved: tuple | None) -> None:
    """Make the saved OSMesa context current again, or release the renderer's (None)."""
    if saved is None:
        lib.OSMesaMakeCurrent(None, None, 0, 0, 0)
    else:
        lib.OSMesaMakeCurrent(*saved)
