"""A non-editable `pip install .` must carry every GLSL file the program reads.

setuptools copies only the package-data patterns in pyproject.toml; a chunk
that matches none of them works in a checkout and fails once installed.
"""

import fnmatch
import sys
from pathlib import Path

if sys.version_info >= (3, 11):
    import tomllib
else:
    import tomli as tomllib

REPO = Path(__file__).resolve().parent.parent


def test_every_glsl_file_is_package_data():
    cfg = tomllib.loads((REPO / "pyproject.toml").read_text())["tool"]["setuptools"]
    assert cfg["package-dir"]["pyrender_app.glsl"] == "glsl"
    patterns = cfg["package-data"]["pyrender_app.glsl"]
    root = REPO / "glsl"
    files = [p.relative_to(root).as_posix() for p in root.rglob("*")
             if p.is_file() and "__pycache__" not in p.parts and p.suffix != ".py"]
    assert files, "no GLSL found"
    missing = [f for f in files if not any(fnmatch.fnmatch(f, pat) and f.count("/") == pat.count("/")
                                           for pat in patterns)]
    assert missing == []


def test_every_python_package_is_installed():
    # a sub-package missing from `packages` (commands/, platforms/) imports in a
    # checkout and is absent from a wheel
    listed = set(tomllib.loads((REPO / "pyproject.toml").read_text())["tool"]["setuptools"]["packages"])
    found = {".".join(p.parent.relative_to(REPO).parts) for p in (REPO / "pyrender_app").rglob("__init__.py")
             if "__pycache__" not in p.parts}
    assert found and found <= listed, found - listed
