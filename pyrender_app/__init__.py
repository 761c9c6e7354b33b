"""pyrender_app: the shading methods of Hast, Barrera and Bengtsson (WSCG 2001)
as GLSL programs, rendered headless and measured against float64 references.

The Python API (README: Python) has the scene file's names, each TOML table a
class and each key a keyword with the same default and the same checks:

    import pyrender_app as pa
    scene = pa.load_scene("scene.toml")
    with pa.OffscreenRenderer() as r:
        rgba = r.render(scene, method="reflection")   # float32 (H, W, 4), as `render --raw`
        rgba, depth = r.render(scene, depth=True)            # and eye-space depth (H, W)
    pa.save_png(rgba, "out.png", srgb=True)                   # or pa.to_pil(rgba), pa.show(rgba)
    report = pa.compare(scene, methods=["phong", "reflection"])   # report.json's dict
    advice = pa.advise(scene, max_error=0.01)                     # advise.json's dict: the fastest within it

Names are imported on first use, so `import pyrender_app` (and the command
line's start) stays cheap.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

# public name -> the module that defines it (one concept per module)
_API = {
    "load_scene": "scene.scene", "parse_scene": "scene.scene", "Scene": "scene.scene", "Material": "scene.scene",
    "DirectionalLight": "scene.scene", "PointLight": "scene.scene", "SpotLight": "scene.scene", "Camera": "scene.scene",
    "Object": "scene.scene", "load_objects": "scene.scene", "Mesh": "scene.mesh", "OffscreenRenderer": "offscreen", "compare": "analysis.comparison",
    "advise": "analysis.advise",
    "InputError": "errors", "NoOpenGLError": "errors",
    "save_png": "output.pictures", "to_pil": "output.pictures", "show": "output.pictures",
    "render_many": "batch.run",
}
__all__ = sorted(_API)

if TYPE_CHECKING:   # for type checkers and editors; at run time __getattr__ imports lazily
    from .analysis.advise import advise
    from .analysis.comparison import compare
    from .batch.run import render_many
    from .errors import InputError, NoOpenGLError
    from .scene.mesh import Mesh
    from .offscreen import OffscreenRenderer
    from .output.pictures import save_png, show, to_pil
    from .scene.scene import Camera, DirectionalLight, Material, Object, PointLight, Scene, SpotLight, load_objects, load_scene, parse_scene


def version() -> str:
    """The installed package's version (its metadata); from pyproject.toml in a bare checkout."""
    from importlib import metadata

    try:
        return metadata.version(__name__)
    except metadata.PackageNotFoundError:
        from pathlib import Path
        import re

        text = (Path(__file__).resolve().parent.parent / "pyproject.toml").read_text()
        return re.search(r'^version = "([^"]+)"', text, re.M).group(1)


def __getattr__(name: str):
    if name == "__version__":   # read from the metadata on first use: the one place it is written
        globals()[name] = value = version()
        return value
    if name == "testing":   # pa.testing: assert_images_close and golden files (docs/testing.md)
        from importlib import import_module
        return import_module(".testing", __name__)
    module = _API.get(name)
    if module is None:
        raise AttributeError(f"module 'pyrender_app' has no attribute {name!r}")
    from importlib import import_module

    value = getattr(import_module(f".{module}", __name__), name)
    globals()[name] = value
    return value


def __dir__() -> list:
    return sorted(set(globals()) | set(_API))
