"""numba's settings for the engine: where it caches the compiled code, which threading layer.

numba reads NUMBA_CACHE_DIR and NUMBA_THREADING_LAYER when it is first
imported, so raster.py calls `configure` before its `import numba`.
"""

from __future__ import annotations

import os


def configure() -> None:
    cache_dir()
    threading_layer()


def threading_layer() -> None:
    """A fork-safe layer unless the user chose one: GNU OpenMP (numba's default here)
    kills a child forked after a parallel render ("fork() called from a process already
    using GNU OpenMP"), so multiprocessing's default start method hung. "forksafe" is
    TBB where installed, else numba's workqueue, which is not thread-safe: the engine's
    entry points (scanline/__init__.py) take one lock, so threads run it one at a time."""
    os.environ.setdefault("NUMBA_THREADING_LAYER", "forksafe")


def cache_dir() -> None:
    """A read-only package folder (a system install) caches to
    $XDG_CACHE_HOME/pyrender_app/numba (default ~/.cache/...); a folder set by
    the user in NUMBA_CACHE_DIR is left alone."""
    if "NUMBA_CACHE_DIR" in os.environ:
        return
    here = os.path.dirname(__file__)
    if not os.access(here, os.W_OK):
        base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
        os.environ["NUMBA_CACHE_DIR"] = os.path.join(base, "pyrender_app", "numba")
