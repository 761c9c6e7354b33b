"""The scenes the claims are measured on: the demo and the full-screen bench scene read from
assets/ (shipped in the package as pyrender_app.assets), and scenes built from them."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import numpy as np

from ..scene.primitives import icosphere
from ..scene.scene import load_scene, parse_scene


def asset(name: str) -> Path:
    """assets/NAME: the installed copy (pyrender_app/assets/) or the checkout's top-level assets/,
    as gl/shaders.glsl_dir finds glsl/."""
    here = Path(__file__).resolve().parent.parent
    for folder in (here / "assets", here.parent / "assets"):
        if (folder / "demo.toml").is_file():
            return folder / name
    from importlib.resources import files
    return Path(str(files("pyrender_app.assets"))) / name


def _asset_scene(name: str, label: str):
    """The asset's scene, named `label` in reports (not the path it was installed at)."""
    return replace(load_scene(asset(name)), path=label)


def demo():
    """The built-in demo, assets/demo.toml."""
    return _asset_scene("demo.toml", "assets/demo.toml")


def fullscreen(w=960, h=540):
    """The fragment-bound timing scene, assets/bench_fullscreen.toml (a coarse sphere from close by,
    covering the frame), at a size that keeps a frame near 5 ms on llvmpipe."""
    return _asset_scene("bench_fullscreen.toml", "assets/bench_fullscreen.toml").with_size(w, h)


def _camera(distance: float, w: int, h: int) -> str:
    """On the +z axis looking at the origin, a local viewer."""
    return f'\n[camera]\nposition = [0.0, 0.0, {distance}]\nwidth = {w}\nheight = {h}\nviewer = "local"\n'


def _demo_lit(text: str, file: str, base: Path | None = None):
    """The mesh and camera of `text` under the demo's material and lights (the light written
    with them only makes the text a whole scene: the demo's replace it)."""
    s = parse_scene(text + '[[lights]]\ntype = "directional"\ndirection = [0.0, 0.0, -1.0]\n', file, base)
    return replace(demo(), mesh=s.mesh, camera=s.camera, path=file)


def _icosphere(subdivisions: int) -> str:
    return f'[mesh]\nprimitive = "icosphere"\nsubdivisions = {subdivisions}\n'


def refined(subdivisions: int, w=240, h=180):
    """The icosphere at a subdivision level: 20 * 4^k triangles."""
    return _demo_lit(_icosphere(subdivisions) + _camera(3.2, w, h), f"<claims: icosphere({subdivisions})>")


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
    return _demo_lit('[mesh]\npath = "blob.obj"\n' + _camera(3.2, w, h), "<claims: blob>", Path(folder))
