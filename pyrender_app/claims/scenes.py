"""The scenes the claims are measured on, built from scene-file text (docs/scene-format.md),
so the command needs no file from the repository."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..scene.primitives import icosphere
from ..scene.scene import parse_scene

# The built-in demo (assets/demo.toml; tests/test_claims.py holds the two equal), in parts:
# the other scenes here take its material and lights.
DEMO_MESH = """
[mesh]
primitive = "torus"
major_radius = 1.0
minor_radius = 0.45
major_sections = 20
minor_sections = 10
"""
LIGHTING = """
[material]
color = [0.85, 0.55, 0.35]
specular_color = [1.0, 1.0, 1.0]
ka = 0.05
kd = 0.7
ks = 0.5
shininess = 40.0

[[lights]]
type = "directional"
direction = [-0.4, -0.6, -1.0]
intensity = 0.8

[[lights]]
type = "point"
position = [1.6, 1.2, 1.6]
attenuation = [1.0, 0.05, 0.02]
color = [0.9, 0.95, 1.0]
"""
DEMO = DEMO_MESH + LIGHTING + """
[camera]
position = [0.0, -2.6, 3.0]
target = [0.0, -0.2, 0.0]
up = [0.0, 0.0, 1.0]
fov_y = 45.0
width = 640
height = 480
viewer = "local"
"""


def _camera(distance: float, w: int, h: int) -> str:
    """On the +z axis looking at the origin, a local viewer."""
    return f'\n[camera]\nposition = [0.0, 0.0, {distance}]\nwidth = {w}\nheight = {h}\nviewer = "local"\n'


def _icosphere(subdivisions: int) -> str:
    return f'[mesh]\nprimitive = "icosphere"\nsubdivisions = {subdivisions}\n'


def demo():
    return parse_scene(DEMO, "<claims: demo>")


def fullscreen(w=960, h=540):
    """The fragment-bound timing scene: a coarse sphere from close by, covering the frame (as
    assets/bench_fullscreen.toml), at a size that keeps a frame near 5 ms on llvmpipe."""
    return parse_scene(_icosphere(1) + LIGHTING + _camera(1.35, w, h), "<claims: fullscreen sphere>")


def refined(subdivisions: int, w=240, h=180):
    """The icosphere at a subdivision level: 20 * 4^k triangles."""
    return parse_scene(_icosphere(subdivisions) + LIGHTING + _camera(3.2, w, h),
                       f"<claims: icosphere({subdivisions})>")


def blob_obj(subdivisions: int = 3) -> str:
    """A lumpy sphere as OBJ text: 20 * 4^k triangles (1280 at k = 3, about the paper's
    1416-triangle statue), normals left to the loader (smooth)."""
    v, f = icosphere(subdivisions)
    r = 1.0 + 0.18 * np.sin(3 * v[:, 0]) * np.cos(2 * v[:, 1]) + 0.1 * np.sin(4 * v[:, 2])
    v = v * r[:, None]
    lines = [f"v {x:.6f} {y:.6f} {z:.6f}" for x, y, z in v]
    lines += [f"f {a + 1} {b + 1} {c + 1}" for a, b, c in f]
    return "\n".join(lines) + "\n"


def blob(folder: Path, w=480, h=480):
    """The blob scene; its OBJ is written into `folder` (a scratch folder: the mesh is read here)."""
    from ..atomic import write_text

    write_text(Path(folder) / "blob.obj", blob_obj())
    return parse_scene('[mesh]\npath = "blob.obj"\n' + LIGHTING + _camera(3.2, w, h), "<claims: blob>",
                       base=Path(folder))
