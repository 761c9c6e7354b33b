"""Tests that need an optional system library: they run in CI, elsewhere they skip.

Under CI=true (set by .ci/run, which installs the packages) a missing library
FAILS the test, so CI can never pass by skipping. Elsewhere the test skips
with one line naming the Debian package that enables it; the README lists
these tests and the one apt-get line for all of them.
"""

from __future__ import annotations

import ctypes
import ctypes.util
import os
import shutil
from pathlib import Path

import pytest

# what each optional check needs: (how to tell it is there, the Debian packages)
OSMESA = "libOSMesa.so.8", "libosmesa6"
XVFB = "Xvfb", "xvfb xauth"
GLX = "libGLX_mesa.so.0", "libglx-mesa0"
CHROMIUM = "chromium", "chromium"


# The real test meshes ship with the tests (tests/meshes/, with their licence), so a fresh
# clone reads them with nothing beside the checkout.
SHARED_MESHES = Path(__file__).resolve().parent / "meshes"


def shared_mesh(name: str) -> Path:
    """Where a real test mesh lies (tests/meshes/)."""
    return SHARED_MESHES / name


def require_shared(path: Path) -> None:
    """Fail (never skip) unless the real test mesh `path` is there: it is part of the checkout."""
    if not path.is_file():
        pytest.fail(f"{path.name}: not in {path.parent}, where the checkout keeps its test meshes")


def in_ci() -> bool:
    return os.environ.get("CI", "").strip().lower() in ("1", "true", "yes")


def _have(name: str) -> bool:
    if ".so" in name:
        try:
            ctypes.CDLL(ctypes.util.find_library(name.split(".so")[0].removeprefix("lib")) or name)
        except OSError:
            return False
        return True
    return shutil.which(name) is not None


def require(*needs: tuple[str, str]) -> None:
    """Skip (fail under CI=true) unless every (library or program, package) is present."""
    missing = [(name, pkg) for name, pkg in needs if not _have(name)]
    if not missing:
        return
    names = ", ".join(name for name, _ in missing)
    msg = f"needs {names}: apt-get install {' '.join(pkg for _, pkg in missing)}"
    if in_ci():
        pytest.fail(f"{msg} (CI=true, so this is a failure: .ci/run installs it)")
    pytest.skip(msg)
