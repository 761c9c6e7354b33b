"""`pip install .` builds a wheel that carries every GLSL file, and says nothing about it.

setuptools copies only the package data it is told about; a chunk it misses
works in a checkout and fails once installed. A glsl subfolder that is not a
listed package also draws a "Package would be ignored" warning, and an old
license table a deprecation warning: the build's own output must have neither.
The wheel is built offline from a copy of the sources with the venv's
setuptools (the `test` extra pins the same lower bound as the build system),
so a stale build/ folder cannot hide a missing file (~1 s).
"""

import shutil
import subprocess
import sys
import zipfile
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent


def glsl_files() -> set[str]:
    root = REPO / "glsl"
    return {p.relative_to(root).as_posix() for p in root.rglob("*")
            if p.is_file() and "__pycache__" not in p.parts and p.suffix not in (".py", ".pyc")}


def test_wheel_ships_every_glsl_file_without_warnings(tmp_path):
    src = tmp_path / "src"
    src.mkdir()
    for name in ("pyproject.toml", "README.md"):
        shutil.copy(REPO / name, src / name)
    ignore = shutil.ignore_patterns("__pycache__", "*.pyc")
    for name in ("pyrender_app", "glsl"):
        shutil.copytree(REPO / name, src / name, ignore=ignore)
    p = subprocess.run([sys.executable, "-m", "pip", "wheel", str(src), "--no-deps", "--no-build-isolation",
                        "--no-index", "-w", str(tmp_path / "dist")],
                       capture_output=True, text=True, timeout=300)
    out = p.stdout + p.stderr
    assert p.returncode == 0, out
    for word in ("Warning", "deprecated", "would be ignored", "absent from the `packages`"):
        assert word not in out, out
    (wheel,) = (tmp_path / "dist").glob("pyrender_app-*.whl")
    names = zipfile.ZipFile(wheel).namelist()
    shipped = {n.removeprefix("pyrender_app/glsl/") for n in names if n.startswith("pyrender_app/glsl/")}
    expected = glsl_files()
    assert len(expected) > 20
    assert expected - shipped == set()
    assert "pyrender_app/cli.py" in names and "pyrender_app/gl/platforms/egl.py" in names


def test_license_is_an_spdx_string():
    if sys.version_info >= (3, 11):
        import tomllib
    else:
        import tomli as tomllib
    project = tomllib.loads((REPO / "pyproject.toml").read_text())["project"]
    assert project["license"] == "MIT"


def test_every_python_package_is_installed():
    # a sub-package missing from `packages` (commands/, platforms/) imports in a
    # checkout and is absent from a wheel
    if sys.version_info >= (3, 11):
        import tomllib
    else:
        import tomli as tomllib
    listed = set(tomllib.loads((REPO / "pyproject.toml").read_text())["tool"]["setuptools"]["packages"])
    found = {".".join(p.parent.relative_to(REPO).parts) for p in (REPO / "pyrender_app").rglob("__init__.py")
             if "__pycache__" not in p.parts}
    assert found and found <= listed, found - listed
