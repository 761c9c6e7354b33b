"""The Python API's errors use the API's words: each bad argument an InputError whose one
line names the function (or class) and the keyword, never a command-line flag."""

from __future__ import annotations

import numpy as np
import pytest
import trimesh

import pyrender_app as pa
from helpers import MINIMAL_SCENE
from pyrender_app.scene.scene import parse_scene

LIGHT = pa.DirectionalLight(direction=(0.0, -1.0, -1.0))


@pytest.fixture(scope="module")
def scene():
    return parse_scene(MINIMAL_SCENE, "s.toml")


@pytest.fixture(scope="module")
def renderer():
    with pa.OffscreenRenderer() as r:
        yield r


@pytest.mark.parametrize("kwargs, line", [
    ({"method": "phogn"}, "OffscreenRenderer.render: method 'phogn' is unknown (phong, gouraud, duff,"),
    ({"method": ["phong"]}, "OffscreenRenderer.render: method ['phong'] is unknown (phong,"),
    ({"engine": "cuda"}, "OffscreenRenderer.render: engine 'cuda' is unknown (gl, scanline)"),
    ({"precision": "half"}, "OffscreenRenderer.render: precision 'half' is unknown (float32, float64)"),
    ({"precision": "float64"}, "OffscreenRenderer.render: precision 'float64' needs engine='scanline'"),
    ({"vectors": "approx"}, "OffscreenRenderer.render: vectors 'approx' is unknown (exact, reflect,"),
    ({"highlight": "cook"}, "OffscreenRenderer.render: highlight 'cook' is unknown (phong, blinn)"),
    ({"method": "taylor"}, "OffscreenRenderer.render: method 'taylor' runs on the scanline engine only"),
    ({"depth": "yes"}, "OffscreenRenderer.render: depth: expected True or False"),
])
def test_render_names_its_keyword(renderer, scene, kwargs, line):
    with pytest.raises(pa.InputError) as e:
        renderer.render(scene, **kwargs)
    assert str(e.value).startswith(line) and "--" not in str(e.value).split("(")[0]


def test_strips_and_compare_name_themselves(renderer, scene):
    with pytest.raises(pa.InputError, match=r"^OffscreenRenderer\.strips: method 'x' is unknown"):
        renderer.strips(scene, method="x")
    with pytest.raises(pa.InputError, match=r"^compare: method 'phogn' is unknown \(phong"):
        pa.compare(scene, methods=["phong", "phogn"])
    with pytest.raises(pa.InputError, match=r"^compare: engine 'vulkan' is unknown"):
        pa.compare(scene, engine="vulkan")
    with pytest.raises(pa.InputError, match=r"^compare: methods: an empty list"):
        pa.compare(scene, methods=[])
    with pytest.raises(pa.InputError, match=r"^compare: methods: expected method names .* got 3"):
        pa.compare(scene, methods=3)


def test_a_scene_file_name_where_a_scene_goes_points_to_load_scene(renderer):
    with pytest.raises(pa.InputError, match=r"^OffscreenRenderer\.render: scene: expected a pyrender_app\.Scene, "
                                            r"got 'scene\.toml' \(pa\.load_scene\(path\) reads a scene file\)"):
        renderer.render("scene.toml")


def test_a_scene_without_lights_is_refused_when_built():
    mesh = pa.Mesh.from_trimesh(trimesh.creation.icosphere(subdivisions=1))
    with pytest.raises(pa.InputError, match=r"^Scene: lights: at least one light is required, e\.g\. "):
        pa.Scene(mesh=mesh)
    with pytest.raises(pa.InputError, match=r"^Scene: lights: expected a light or a list of lights, got 3"):
        pa.Scene(mesh=mesh, lights=3)


def test_a_trimesh_where_a_mesh_goes_names_from_trimesh():
    tm = trimesh.creation.icosphere(subdivisions=1)
    with pytest.raises(pa.InputError) as e:
        pa.Scene(mesh=tm, lights=[LIGHT])
    line = str(e.value)
    assert line == ("Scene: mesh: expected a pyrender_app.Mesh, got a trimesh.Trimesh: make one with "
                    "pyrender_app.Mesh.from_trimesh(mesh)")
    assert "vertices.shape" not in line   # not the object's long repr


def test_mesh_vertices_is_the_read_only_positions():
    tm = trimesh.creation.icosphere(subdivisions=1)
    mesh = pa.Mesh.from_trimesh(tm)
    assert mesh.vertices is mesh.positions
    np.testing.assert_allclose(mesh.vertices, tm.vertices)
    with pytest.raises(ValueError):
        mesh.vertices[0, 0] = 5.0            # the array is read-only
    with pytest.raises(AttributeError):
        mesh.vertices = np.zeros((3, 3))     # and the mesh immutable


def test_wrong_kinds_of_argument_name_the_function_and_keyword(scene):
    with pytest.raises(pa.InputError, match=r"^compare: renderer: expected a pyrender_app\.OffscreenRenderer or None, "
                                            r"got 'x'"):
        pa.compare(scene, methods=["phong"], renderer="x")
    with pytest.raises(pa.InputError, match=r"^load_scene: path: expected a file name, got 123"):
        pa.load_scene(123)
    with pytest.raises(pa.InputError, match=r"^Mesh\.from_trimesh: expected a trimesh\.Trimesh or "
                                            r"trimesh\.Scene, got a builtins\.str"):
        pa.Mesh.from_trimesh("x")
