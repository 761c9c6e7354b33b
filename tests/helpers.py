"""Shared test code (import it: `from helpers import scene_toml, load_toml`): the one scene
builder (scene_toml), scene TOML -> file -> Scene, the app's command line and a subprocess's
environment. The fixtures are in conftest.py.
"""

from __future__ import annotations

import os
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent
PYTHON = sys.executable
# the console script beside this interpreter (the venv's), else `python -m pyrender_app`
_SCRIPT = Path(sys.executable).with_name("pyrender-app")
APP = [str(_SCRIPT)] if _SCRIPT.exists() else [PYTHON, "-m", "pyrender_app"]

def _body(table) -> str:
    """A table's keys as TOML: a dict, or TOML text as it is."""
    if isinstance(table, dict):
        import tomli_w
        return tomli_w.dumps(table)
    return table


def scene_toml(mesh, lights, material="", camera="") -> str:
    """The tests' one scene builder: TOML text of a scene.

    mesh, material, camera: a table's keys (a dict, or TOML text without the
    header); lights: a list of light tables (dicts or TOML text), or TOML text
    holding its own [[lights]] headers.
    """
    if not isinstance(lights, str):
        lights = "".join(f"[[lights]]\n{_body(l)}\n" for l in lights)
    return (f"[mesh]\n{_body(mesh)}\n[material]\n{_body(material)}\n{lights}\n"
            f"[camera]\n{_body(camera)}\n")


# A minimal valid scene: a unit icosphere, one directional light, a 64x48 camera.
MINIMAL_SCENE = scene_toml('primitive = "icosphere"\nsubdivisions = 2',
                           ['type = "directional"\ndirection = [0.0, -1.0, -1.0]'], camera="width = 64\nheight = 48")


def viewer_scene(width: int, height: int) -> str:
    """The viewer tests' scene: a coarse sphere, a directional and a point light, a local viewer."""
    return scene_toml('primitive = "icosphere"\nsubdivisions = 1',
                      ['type = "directional"\ndirection = [-0.5, -0.7, -1.0]\nintensity = 0.7',
                       'type = "point"\nposition = [1.5, 1.0, 2.0]\nattenuation = [1.0, 0.1, 0.0]'],
                      material="color = [0.9, 0.6, 0.4]\nshininess = 20.0",
                      camera=f'position = [0.0, 0.4, 2.8]\nwidth = {width}\nheight = {height}\nviewer = "local"')


def srgb_curve(linear):
    """The sRGB transfer function (IEC 61966-2-1) of linear values in [0, 1], in float64, written
    from the standard (not the package's encoder): what a picture for people stores."""
    import numpy as np

    x = np.asarray(linear, np.float64)
    return np.where(x <= 0.0031308, 12.92 * x, 1.055 * np.maximum(x, 0.0) ** (1 / 2.4) - 0.055)


def write_scene(directory, text: str, name: str = "scene.toml") -> Path:
    """Write scene TOML text into directory (mesh paths are relative to it); return the path."""
    path = Path(directory) / name
    path.write_text(text)
    return path


def load_toml(directory, text: str, name: str = "scene.toml"):
    """Write scene TOML text into directory and load it as a validated Scene."""
    from pyrender_app.scene.scene import load_scene
    return load_scene(write_scene(directory, text, name))


def run_env(**extra) -> dict:
    """Environment for a subprocess of the app: this checkout first on sys.path."""
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join([str(REPO)] + ([env["PYTHONPATH"]] if env.get("PYTHONPATH") else []))
    env.update(extra)
    return env


def point_colours(fig, names) -> dict:
    """{method: the one colour (hex) of its points in every panel of fig} (AssertionError if two)."""
    from matplotlib.colors import to_hex

    seen = {}
    for ax in fig.axes:
        for c in ax.collections:                      # scatter
            if c.get_label() in names:
                seen.setdefault(c.get_label(), set()).add(to_hex(c.get_facecolor()[0]))
        for c in ax.containers:                       # errorbar: its data line
            if c.get_label() in names:
                seen.setdefault(c.get_label(), set()).add(to_hex(c.lines[0].get_color()))
    assert all(len(v) == 1 for v in seen.values()), seen
    return {n: v.pop() for n, v in seen.items()}
