"""OSMesa: Mesa's off-screen software GL, for machines without EGL.

moderngl accepts any loader object with `load_opengl_function(name)`; this
one makes an OSMesa core-profile context current and resolves GL entry points
with OSMesaGetProcAddress. Rendering goes to our own framebuffers, so the
OSMesa buffer is a 1x1 dummy.
"""

import ctypes
import ctypes.util
import os
from functools import lru_cache

import moderngl

OSMESA_RGBA = 0x1908
OSMESA_FORMAT = 0x22
OSMESA_DEPTH_BITS = 0x30
OSMESA_PROFILE = 0x33
OSMESA_CORE_PROFILE = 0x34
OSMESA_CONTEXT_MAJOR_VERSION = 0x36
OSMESA_CONTEXT_MINOR_VERSION = 0x37
GL_UNSIGNED_BYTE = 0x1401
NAME = "libOSMesa.so.8"


def _declare(lib):
    """The signatures of the entry points called here and in current.py."""
    P = ctypes.POINTER
    lib.OSMesaCreateContextAttribs.restype = ctypes.c_void_p
    lib.OSMesaCreateContextAttribs.argtypes = [P(ctypes.c_int), ctypes.c_void_p]
    lib.OSMesaMakeCurrent.argtypes = [ctypes.c_void_p, ctypes.c_void_p, ctypes.c_int, ctypes.c_int, ctypes.c_int]
    lib.OSMesaGetProcAddress.restype = ctypes.c_void_p
    lib.OSMesaGetProcAddress.argtypes = [ctypes.c_char_p]
    lib.OSMesaGetCurrentContext.restype = ctypes.c_void_p
    lib.OSMesaGetCurrentContext.argtypes = []
    lib.OSMesaGetColorBuffer.argtypes = [ctypes.c_void_p, P(ctypes.c_int), P(ctypes.c_int), P(ctypes.c_int),
                                         P(ctypes.c_void_p)]
    lib.OSMesaGetIntegerv.argtypes = [ctypes.c_int, P(ctypes.c_int)]
    return lib


@lru_cache(maxsize=None)
def _path() -> str:
    return ctypes.util.find_library("OSMesa") or NAME


@lru_cache(maxsize=None)
def library():
    """libOSMesa, loaded (raises OSError where it is missing)."""
    return _declare(ctypes.CDLL(_path()))


def loaded():
    """libOSMesa if this process has loaded it already (ours or the caller's), else None: where
    it is not loaded, no OSMesa context can be current, and EGL users never load it."""
    try:
        ctypes.CDLL(_path(), mode=os.RTLD_NOLOAD | os.RTLD_LAZY)
    except OSError:
        return None
    return library()


class _Loader:
    def __init__(self, lib):
        self.lib = lib

    def load_opengl_function(self, name):
        return self.lib.OSMesaGetProcAddress(name.encode()) or 0

    def release(self):
        pass


def bind(lib, handle, buf) -> bool:
    """Make one of our contexts current on this thread, with its 1x1 buffer."""
    return bool(lib.OSMesaMakeCurrent(handle, buf, GL_UNSIGNED_BYTE, 1, 1))


def create(require: int):
    """A new context, left current on this thread (as moderngl's standalone contexts are)."""
    lib = library()
    attribs = (ctypes.c_int * 11)(OSMESA_FORMAT, OSMESA_RGBA, OSMESA_DEPTH_BITS, 24,
                                  OSMESA_PROFILE, OSMESA_CORE_PROFILE,
                                  OSMESA_CONTEXT_MAJOR_VERSION, require // 100,
                                  OSMESA_CONTEXT_MINOR_VERSION, (require // 10) % 10, 0)
    handle = lib.OSMesaCreateContextAttribs(attribs, None)
    if not handle:
        raise RuntimeError("OSMesaCreateContextAttribs failed")
    buf = (ctypes.c_ubyte * 4)()
    if not bind(lib, handle, buf):
        raise RuntimeError("OSMesaMakeCurrent failed")
    moderngl.init_context(_Loader(lib))
    ctx = moderngl.get_context()
    ctx.extra = {"osmesa": (lib, handle, buf)}  # keep the buffer and library alive
    return ctx
