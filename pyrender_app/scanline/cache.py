"""Where numba caches the compiled engine: beside the package, or a user folder.

numba reads NUMBA_CACHE_DIR when it is first imported, so raster.py calls
this before its `import numba`.
"""

from __future__ import annotations

import os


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
