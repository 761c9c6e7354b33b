"""numba's settings for the engine: where it caches the compiled code, which threading layer.

numba reads NUMBA_CACHE_DIR and NUMBA_THREADING_LAYER when it is first
imported, so raster.py calls `configure` before its `import numba`. A cache
file cut short (a full disk, a killed compile) made every later run fail in
numba's unpickling until it was deleted: `repair` checks each of the engine's
cache files first and removes the damaged ones, which numba then rebuilds.
numba checks a cached function against its own file only, and the frame
functions in raster.py inline the loops of passes.py and kernels.py: after an
edit or an upgrade that changed those alone, the cache would hand back the old
machine code. `invalidate_stale` keeps a digest of every source of the engine (and
of the table of loops its dispatch is generated from) beside the cache and removes
the engine's cache files when it differs.
"""

from __future__ import annotations

import hashlib
import os
import pickletools
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
CACHE_SUFFIXES = (".nbi", ".nbc")   # numba's index and data files
SOURCES_STAMP = "pyrender_app-scanline.sources"   # the digest of the sources the cache was built from


_CONFIGURED = False


def configure() -> None:
    """Once a process (raster.py, passes.py and powf.py each call it before their numba import):
    a stale cache removed whole first, then what is left checked for damage."""
    global _CONFIGURED
    if _CONFIGURED:
        return
    cache_dir()
    threading_layer()
    invalidate_stale()
    repair()
    _CONFIGURED = True


def threading_layer() -> None:
    """A fork-safe layer unless the user chose one: GNU OpenMP (numba's default here)
    kills a child forked after a parallel render ("fork() called from a process already
    using GNU OpenMP"), so multiprocessing's default start method hung. "forksafe" is
    TBB where installed, else numba's workqueue, which is not thread-safe: the engine's
    entry points (scanline/__init__.py) take one lock, so threads run it one at a time."""
    os.environ.setdefault("NUMBA_THREADING_LAYER", "forksafe")


def _writable(folder: str) -> bool:
    """Whether numba could write there: the folder made if missing and a file made in it."""
    import tempfile

    try:
        os.makedirs(folder, exist_ok=True)
        with tempfile.TemporaryFile(dir=folder):
            return True
    except OSError:
        return False


def cache_dir() -> None:
    """A read-only package folder (a system install) caches to
    $XDG_CACHE_HOME/pyrender_app/numba (default ~/.cache/...); a folder set by
    the user in NUMBA_CACHE_DIR is left alone. Where neither can be written, a
    temporary folder, removed at exit, holds this run's compiled code (one line says so)."""
    if "NUMBA_CACHE_DIR" in os.environ:
        return
    if os.access(HERE, os.W_OK):
        return
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    user = os.path.join(base, "pyrender_app", "numba")
    if _writable(user):
        os.environ["NUMBA_CACHE_DIR"] = user
        return
    import atexit
    import shutil
    import tempfile

    temp = tempfile.mkdtemp(prefix="pyrender_app-numba-")
    atexit.register(shutil.rmtree, temp, True)
    os.environ["NUMBA_CACHE_DIR"] = temp
    print(f"pyrender-app: note: neither {HERE} nor {user} can be written: the scan-line engine is "
          f"compiled for this run only (set NUMBA_CACHE_DIR to a writable folder to keep it)", file=sys.stderr)


def _complete(path: Path) -> bool:
    """Whether the file is whole pickles end to end (an index holds two): read, never executed."""
    try:
        data = path.read_bytes()
        pos = 0
        while pos < len(data):
            for op, _, at in pickletools.genops(data[pos:]):
                end = at
            if op.name != "STOP":
                return False
            pos += end + 1
        return len(data) > 0
    except Exception:   # genops raises ValueError, EOFError, ... on a cut or garbled pickle
        return False


def _folders(folders=None) -> list:
    if folders is None:
        user = os.environ.get("NUMBA_CACHE_DIR")
        folders = [Path(user)] if user else [HERE / "__pycache__"]
    return [Path(f) for f in folders]


def sources_digest() -> str:
    """sha256 over the engine's sources (every .py of this folder, by name and content) and the
    table's functions in order (shading/methods.py LOOPS), from which the raster's span dispatch
    is generated (raster.dispatch_source)."""
    from ..shading.methods import LOOPS

    h = hashlib.sha256()
    for p in sorted(HERE.glob("*.py")):
        h.update(p.name.encode() + b"\0" + p.read_bytes() + b"\0")
    h.update("".join(f"{p.setup} {p.span}\n" for p in LOOPS.values()).encode())
    return h.hexdigest()


def invalidate_stale(folders=None) -> list:
    """Remove the engine's cache files where they were built from other sources than these
    (numba then compiles afresh), and record these sources' digest; the removed files."""
    digest, removed = sources_digest(), []
    for folder in _folders(folders):
        stamp = folder / SOURCES_STAMP
        try:
            if stamp.read_text().strip() == digest:
                continue
        except OSError:
            pass   # no stamp yet: built by an older copy, or nothing built
        for p in cache_files([folder]):
            try:
                p.unlink()
                removed.append(p)
            except OSError:
                pass
        try:
            folder.mkdir(parents=True, exist_ok=True)
            stamp.write_text(digest + "\n")
        except OSError:
            pass   # a read-only cache: numba cannot write there either
    return removed


def cache_files(folders=None) -> list:
    """The engine's numba cache files: beside the package, or under NUMBA_CACHE_DIR."""
    folders = _folders(folders)
    stems = tuple(f"{p.stem}." for p in HERE.glob("*.py"))
    return [p for folder in folders if Path(folder).is_dir() for p in Path(folder).rglob("*")
            if p.suffix in CACHE_SUFFIXES and p.name.startswith(stems) and p.is_file()]


def repair(folders=None) -> list:
    """Remove damaged cache files (and the index of a damaged data file), saying so in one line;
    numba compiles what they held again and caches it afresh."""
    removed = []
    for p in cache_files(folders):
        if not _complete(p):
            index = p.with_name(p.name.split(".py")[0] + f".py{sys.version_info[0]}{sys.version_info[1]}.nbi")
            for q in {p, index}:
                try:
                    q.unlink()
                    removed.append(q)
                except FileNotFoundError:
                    pass
                except OSError:
                    return removed
    if removed:
        print(f"pyrender-app: warning: {len(removed)} damaged numba cache file(s) of the scan-line engine "
              f"removed ({removed[0].name}, ...); they are compiled again", file=sys.stderr)
    return removed
