"""Shared fixtures and helpers (import them: `from conftest import write_scene, load_toml`).

Kept small and stable: a session-wide GL context, and scene TOML -> file -> Scene.
"""

from __future__ import annotations

import os
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parent.parent
PYTHON = sys.executable
# the console script beside this interpreter (the venv's), else `python -m pyrender_app`
_SCRIPT = Path(sys.executable).with_name("pyrender-app")
APP = [str(_SCRIPT)] if _SCRIPT.exists() else [PYTHON, "-m", "pyrender_app"]

# A minimal valid scene: a unit icosphere, one directional light, a 64x48 camera.
MINIMAL_SCENE = """
[mesh]
primitive = "icosphere"
subdivisions = 2

[[lights]]
type = "directional"
direction = [0.0, -1.0, -1.0]

[camera]
width = 64
height = 48
"""


def viewer_scene(width: int, height: int) -> str:
    """The viewer tests' scene: a coarse sphere, a directional and a point light, a local viewer."""
    return f"""
[mesh]
primitive = "icosphere"
subdivisions = 1

[material]
color = [0.9, 0.6, 0.4]
shininess = 20.0

[[lights]]
type = "directional"
direction = [-0.5, -0.7, -1.0]
intensity = 0.7

[[lights]]
type = "point"
position = [1.5, 1.0, 2.0]
attenuation = [1.0, 0.1, 0.0]

[camera]
position = [0.0, 0.4, 2.8]
width = {width}
height = {height}
viewer = "local"
"""


@pytest.fixture(scope="session")
def ctx():
    """The process-wide headless moderngl context (EGL, else OSMesa)."""
    from pyrender_app.platforms import create_context
    return create_context()


def write_scene(directory, text: str, name: str = "scene.toml") -> Path:
    """Write scene TOML text into directory (mesh paths are relative to it); return the path."""
    path = Path(directory) / name
    path.write_text(text)
    return path


def load_toml(directory, text: str, name: str = "scene.toml"):
    """Write scene TOML text into directory and load it as a validated Scene."""
    from pyrender_app.scene import load_scene
    return load_scene(write_scene(directory, text, name))


@pytest.fixture
def scene_from(tmp_path):
    """scene_from(text, name="scene.toml") -> Scene, written into this test's tmp_path."""
    return lambda text, name="scene.toml": load_toml(tmp_path, text, name)


def run_env(**extra) -> dict:
    """Environment for a subprocess of the app: this checkout first on sys.path."""
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join([str(REPO)] + ([env["PYTHONPATH"]] if env.get("PYTHONPATH") else []))
    env.update(extra)
    return env
