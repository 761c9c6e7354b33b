"""docs/scene-format.md documents every key the loader accepts, with its default."""

from __future__ import annotations

import dataclasses
import re

from helpers import REPO

from pyrender_app.scene import mesh, scene

DOC = (REPO / "docs" / "scene-format.md").read_text()


def _rows(section: str) -> dict:
    """key -> table row text, for the `| `key` | ...` rows of one ## section."""
    body = DOC.split(f"## {section}\n", 1)[1].split("\n## ", 1)[0]
    rows = {}
    for line in body.splitlines():
        m = re.match(r"\| (?:`\w+` \| )?`(\w+)`(?:, `(\w+)`)? \|", line)
        if m:
            for k in m.groups():
                if k:
                    rows[k] = line
    return rows


def test_every_material_and_camera_key_is_documented_with_its_default():
    for section, cls in (("[material]", scene.Material), ("[camera]", scene.Camera)):
        rows = _rows(section)
        for f in dataclasses.fields(cls):
            assert f.name in rows, f"{section}.{f.name}"
            default = f.default
            shown = (f"[{', '.join(repr(float(x)) for x in default)}]" if isinstance(default, tuple)
                     else str(default).lower() if isinstance(default, bool)
                     else f'"{default}"' if isinstance(default, str) else repr(default))
            assert f"`{shown}`" in rows[f.name], f"{section}.{f.name}: default {shown} not shown"


def test_every_light_and_mesh_key_is_documented():
    lights = _rows("[[lights]]")
    assert scene._LIGHT_KEYS <= set(lights), scene._LIGHT_KEYS - set(lights)
    mesh_rows = _rows("[mesh]")
    assert {"path", "primitive", "normals", "translate", "scale", "rotate", "vertex_colors"} <= set(mesh_rows)
    from pyrender_app.scene.validate import Reader
    assert set(mesh.mesh_keys(Reader("doc", {}, "[mesh]"))) <= set(mesh_rows)   # every key the loader reads
    objects = DOC.split("## [[objects]]\n", 1)[1].split("\n## ", 1)[0]
    for key in ("[objects.material]", "MAX_OBJECTS", "pa.Object(mesh, material=None)", "frame = true"):
        assert key in objects, key
    assert f"at most {scene.MAX_OBJECTS} objects" in objects


def test_the_mesh_file_defaults_are_documented():
    """The default scene of a mesh file: its lights' directions and intensities, its camera."""
    section = DOC.split("### A mesh file as the scene\n", 1)[1].split("\n## ", 1)[0].replace("\n", " ")
    for light in scene.MESH_FILE_LIGHTS:
        assert f"direction = [{', '.join(repr(float(x)) for x in light.direction)}]" in section, light
        assert f"intensity = {light.intensity!r}" in section, light
    assert scene.MESH_FILE_CAMERA.frame and "frame = true" in section
    assert "pip install 'pyrender-app[formats]'" in DOC
    for prim, keys in mesh.PRIMITIVE_KEYS.items():
        block = [line for line in DOC.splitlines() if line.startswith("| ") and "`" in line]
        assert any(f"`{prim}`" in line for line in block), prim
        for key in keys:
            assert f"`{key}`" in DOC, f"{prim}.{key}"


def test_the_output_layouts_are_documented():
    for name in ("### Raw", "### PNG", "### report.json", "### bench.json", "### stress.json"):
        assert name in DOC, name
