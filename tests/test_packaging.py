"""`pip install .` builds a wheel that carries every GLSL file and every scene of assets/, and
says nothing about it; installed (not editable) the package finds both outside the checkout.

setuptools copies only the package data it is told about; a chunk it misses
works in a checkout and fails once installed. A glsl subfolder that is not a
listed package also draws a "Package would be ignored" warning, and an old
license table a deprecation warning: the build's own output must have neither.
The wheel is built offline from a copy of the sources with the venv's
setuptools (the `test` extra pins the same lower bound as the build system),
so a stale build/ folder cannot hide a missing file (~1 s). The wheel is then installed by pip,
not editable, into a fresh venv whose dependencies are this venv's (a .pth line after its own
site-packages: no download, and this checkout's editable finder is not loaded there).
"""

import shutil
import subprocess
import sys
import zipfile
from pathlib import Path

import pytest

from pyrender_app.scene.scene import load_scene

REPO = Path(__file__).resolve().parent.parent


def data_files(folder: str) -> set[str]:
    root = REPO / folder
    return {p.relative_to(root).as_posix() for p in root.rglob("*")
            if p.is_file() and "__pycache__" not in p.parts and p.suffix not in (".py", ".pyc")}


def glsl_files() -> set[str]:
    return data_files("glsl")


@pytest.fixture(scope="module")
def wheel(tmp_path_factory) -> Path:
    """The wheel `pip wheel` builds from a copy of the sources, and pip's output."""
    tmp_path = tmp_path_factory.mktemp("wheel")
    src = tmp_path / "src"
    src.mkdir()
    for name in ("pyproject.toml", "README.md"):
        shutil.copy(REPO / name, src / name)
    ignore = shutil.ignore_patterns("__pycache__", "*.pyc")
    for name in ("pyrender_app", "glsl", "assets"):
        shutil.copytree(REPO / name, src / name, ignore=ignore)
    p = subprocess.run([sys.executable, "-m", "pip", "wheel", str(src), "--no-deps", "--no-build-isolation",
                        "--no-index", "-w", str(tmp_path / "dist")],
                       capture_output=True, text=True, timeout=300)
    out = p.stdout + p.stderr
    assert p.returncode == 0, out
    (built,) = (tmp_path / "dist").glob("pyrender_app-*.whl")
    return built, out


def test_wheel_ships_every_glsl_file_without_warnings(wheel):
    wheel, out = wheel
    for word in ("Warning", "deprecated", "would be ignored", "absent from the `packages`"):
        assert word not in out, out
    names = zipfile.ZipFile(wheel).namelist()
    shipped = {n.removeprefix("pyrender_app/glsl/") for n in names if n.startswith("pyrender_app/glsl/")}
    expected = glsl_files()
    assert len(expected) > 20
    assert expected - shipped == set()
    assert "pyrender_app/cli.py" in names and "pyrender_app/gl/platforms/egl.py" in names


def test_wheel_ships_every_asset(wheel):
    names = zipfile.ZipFile(wheel[0]).namelist()
    shipped = {n.removeprefix("pyrender_app/assets/") for n in names if n.startswith("pyrender_app/assets/")}
    expected = data_files("assets")
    assert {"demo.toml", "bench_fullscreen.toml", "meshes/blob.obj"} <= expected
    assert expected - shipped == set()


INSTALLED = """
import sys
from pathlib import Path
import pyrender_app
from pyrender_app.claims import scenes
from pyrender_app.gl.shaders import glsl_dir
from pyrender_app.scene.scene import load_scene
here = Path(pyrender_app.__file__).resolve().parent
demo, full, blob = scenes.demo(), scenes.fullscreen(64, 36), load_scene(scenes.asset("blob.toml"))
print(here, scenes.asset("demo.toml").resolve(), glsl_dir().resolve(), len(demo.mesh.faces),
      len(full.mesh.faces), len(blob.mesh.faces), sep="\\n")
"""


def test_an_installed_wheel_reads_its_own_scenes_and_glsl(wheel, tmp_path):
    import sysconfig

    venv = tmp_path / "venv"
    subprocess.run([sys.executable, "-m", "venv", "--without-pip", str(venv)], check=True, timeout=120)
    python = venv / "bin" / "python"
    p = subprocess.run([sys.executable, "-m", "pip", "--python", str(python), "install", "--no-deps", "--no-index",
                        "--no-cache-dir", "-q", str(wheel[0])], capture_output=True, text=True, timeout=300)
    assert p.returncode == 0, p.stdout + p.stderr
    site = subprocess.run([str(python), "-c", "import sysconfig; print(sysconfig.get_paths()['purelib'])"],
                          capture_output=True, text=True, check=True).stdout.strip()
    # the dependencies: this venv's site-packages, read after the new venv's own (.pth files there,
    # this checkout's editable finder among them, are not run from a folder a .pth line adds)
    (Path(site) / "deps.pth").write_text(sysconfig.get_paths()["purelib"] + "\n")
    away = tmp_path / "elsewhere"
    away.mkdir()
    p = subprocess.run([str(python), "-I", "-c", INSTALLED], cwd=away, capture_output=True, text=True, timeout=120)
    assert p.returncode == 0, p.stdout + p.stderr
    here, demo, glsl, *faces = p.stdout.split("\n")[:6]
    installed = Path(site).resolve() / "pyrender_app"
    assert Path(here) == installed                    # not this checkout
    assert Path(demo) == installed / "assets" / "demo.toml" and Path(glsl) == installed / "glsl"
    assert [int(x) for x in faces] == [400, 80, len(load_scene(REPO / "assets" / "blob.toml").mesh.faces)]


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
