"""Mesh files as users have them, written here by trimesh: several parts with node transforms and base
colours, glTF buffers beside the file, vertex colours, degenerate and stray vertices, bad OBJ attribute
indices, the optional format loaders (docs/scene-format.md: files of several parts, vertex colours)."""

from __future__ import annotations

import re

import subprocess
import sys

import numpy as np
import pytest

import pyrender_app as pa
from helpers import APP, run_env, scene_toml
from pyrender_app.errors import InputError
from pyrender_app.shading.options import Options

trimesh = pytest.importorskip("trimesh")

RED, BLUE = (0.8, 0.2, 0.1), (0.1, 0.3, 0.9)
LIGHT = 'type = "point"\nposition = [1.0, 2.0, 3.0]'


def _two_parts():
    """A ball moved left and a box moved right by their nodes, each with its glTF base colour."""
    from trimesh.visual import TextureVisuals
    from trimesh.visual.material import PBRMaterial

    ball, box = trimesh.creation.icosphere(1), trimesh.creation.box()
    ball.visual = TextureVisuals(material=PBRMaterial(baseColorFactor=[*RED, 1.0]))
    box.visual = TextureVisuals(material=PBRMaterial(baseColorFactor=[*BLUE, 1.0]))
    scene = trimesh.Scene()
    scene.add_geometry(ball, node_name="ball", transform=trimesh.transformations.translation_matrix([-1.5, 0, 0]))
    scene.add_geometry(box, node_name="box", transform=trimesh.transformations.translation_matrix([1.5, 0.5, 0]))
    return scene, ball, box


def _coloured_sphere():
    s = trimesh.creation.icosphere(2)
    s.visual.vertex_colors = (np.c_[s.vertices * 0.5 + 0.5, np.ones(len(s.vertices))] * 255).astype(np.uint8)
    return s


@pytest.mark.parametrize("ext", ["glb", "gltf", "obj", "3mf"])
def test_parts_load_as_objects_with_their_node_transforms(tmp_path, ext):
    scene, ball, box = _two_parts()
    path = tmp_path / f"two.{ext}"
    scene.export(str(path))          # .gltf: its buffers in .bin files beside it; .obj: an .mtl beside it
    objects = pa.load_objects(path)
    by_size = sorted(objects, key=lambda o: len(o.mesh.faces))
    assert [len(o.mesh.faces) for o in by_size] == [len(box.faces), len(ball.faces)]
    box_o, ball_o = by_size
    np.testing.assert_allclose(ball_o.mesh.positions.mean(axis=0), ball.vertices.mean(axis=0) + [-1.5, 0, 0], atol=1e-6)
    np.testing.assert_allclose(box_o.mesh.positions.mean(axis=0), box.vertices.mean(axis=0) + [1.5, 0.5, 0], atol=1e-6)
    if ext != "3mf":                 # trimesh writes no colour into 3MF
        np.testing.assert_allclose(ball_o.material.color, RED, atol=1 / 255)   # baseColorFactor, MTL Kd
        np.testing.assert_allclose(box_o.material.color, BLUE, atol=1 / 255)
    merged = pa.Mesh.load(path)      # one mesh of both parts, placed alike
    assert len(merged.faces) == len(ball.faces) + len(box.faces)
    np.testing.assert_allclose(np.sort(merged.positions[:, 0]),
                               np.sort(np.concatenate([o.mesh.positions[:, 0] for o in objects])))


def test_a_scene_of_a_file_of_parts_renders_each_in_its_colour(tmp_path):
    scene, _, _ = _two_parts()
    scene.export(str(tmp_path / "two.glb"))
    toml = scene_toml('path = "two.glb"', [LIGHT], camera="width = 64\nheight = 32\nframe = true")
    s = pa.parse_scene(toml, str(tmp_path / "scene.toml"))
    assert s.materials == (pa.Material(),) and len(s.objects) == 2   # an empty [material] is [mesh]'s own
    # [material] is [mesh]'s own: it overrides the file's colours; without it they stand
    plain = toml.replace("[material]\n", "")
    s = pa.parse_scene(plain, str(tmp_path / "scene.toml"))
    colors = sorted(m.color for m in s.materials)
    np.testing.assert_allclose(colors, sorted([RED, BLUE]), atol=1 / 255)
    with pa.OffscreenRenderer() as r:
        img = r.render(s)
    left, right = img[:, :32], img[:, 32:]
    lit = lambda half: half[half[..., 3] > 0][:, :3].mean(axis=0)   # noqa: E731
    assert lit(left)[0] > lit(left)[2] and lit(right)[2] > lit(right)[0]   # red ball left, blue box right
    own = pa.parse_scene(toml.replace("[material]\n", "[material]\ncolor = [0.5, 0.5, 0.5]\n"),
                         str(tmp_path / "scene.toml"))
    assert own.materials == (pa.Material(color=(0.5, 0.5, 0.5)),)


@pytest.mark.parametrize("ext", ["ply", "obj", "glb"])
def test_vertex_colours_are_the_diffuse_colour_as_the_reference_computes_it(tmp_path, ext):
    """GL against the float64 reference, which interpolates C with the same barycentrics: float32
    rounding only (1e-4), Gouraud lit at the vertex with its colour; vertex_colors = false: white."""
    sphere = _coloured_sphere()
    sphere.export(str(tmp_path / f"col.{ext}"))
    toml = scene_toml(f'path = "col.{ext}"', [LIGHT], camera='width = 48\nheight = 40\nframe = true\nviewer = "local"')
    s = pa.parse_scene(toml, str(tmp_path / "scene.toml"))
    assert s.mesh.colors is not None and s.mesh.colors.std(axis=0).min() > 0.1
    with pa.OffscreenRenderer() as r:
        for method in ("phong", "gouraud", "hybrid", "reflection"):
            img = r.render(s, method=method)
            with r.gl():
                ref = r.engine("gl").reference(s, Options(method))
            both = (img[..., 3] > 0) & (ref[..., 3] > 0)
            assert both.sum() > 800
            assert np.abs(img - ref)[both][:, :3].max() < 1e-4, method
        spread = img[img[..., 3] > 0][:, :3].std(axis=0)
        white = pa.parse_scene(toml.replace(f'path = "col.{ext}"', f'path = "col.{ext}"\nvertex_colors = false'),
                               str(tmp_path / "scene.toml"))
        assert white.mesh.colors is None
        grey = r.render(white, method="reflection")
    g = grey[grey[..., 3] > 0][:, :3]
    assert np.abs(g[:, 0] - g[:, 2]).max() < 1e-6 and spread.min() > 0.02   # no colour without them


def test_vertex_colours_on_the_scanline_engine(tmp_path):
    """The scan-line engine interpolates C linearly in screen space, as its other attributes:
    within its usual distance of the perspective-correct reference (2e-2 on this small sphere)."""
    _coloured_sphere().export(str(tmp_path / "col.ply"))
    s = pa.parse_scene(scene_toml('path = "col.ply"', ['type = "directional"\ndirection = [0.0, -0.5, -1.0]'],
                                  camera="width = 48\nheight = 40\nframe = true"), str(tmp_path / "scene.toml"))
    with pa.OffscreenRenderer() as r:
        for method in ("phong", "gouraud", "duff"):
            img = r.render(s, method=method, engine="scanline")
            with r.gl():
                ref = r.engine("gl").reference(s, Options(method))
            both = (img[..., 3] > 0) & (ref[..., 3] > 0)
            assert np.abs(img - ref)[both][:, :3].max() < 2e-2, method
            assert img[both][:, 0].std() > 0.05                     # colours, not one grey


def test_degenerate_and_stray_vertices_render_with_one_warning_each(tmp_path, capfd):
    """A vertex on zero-area faces only takes its largest face's normal; a vertex no face uses is
    dropped; each told once on stderr, counted."""
    v = [[0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 1, 0], [2, 2, 0], [5, 5, 5]]
    f = [[0, 1, 2], [1, 3, 2], [3, 4, 4]]          # vertex 4 on a zero-area face only; 5 unused
    trimesh.Trimesh(v, f, process=False).export(str(tmp_path / "bad.ply"))
    m = pa.Mesh.load(tmp_path / "bad.ply")
    err = capfd.readouterr().err.splitlines()
    assert len(m.positions) == 5 and np.all(np.isfinite(m.normals))
    assert any("1 vertices no face uses are dropped" in line for line in err), err
    assert any("1 vertices have no smooth normal" in line and "bad.ply" in line for line in err), err
    np.testing.assert_allclose(m.normals[4], [0.0, 0.0, 1.0])   # its only face has no area: +z


def test_bad_texture_and_normal_indices_drop_that_attribute(tmp_path):
    obj = tmp_path / "bad.obj"
    obj.write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nvt 0 0\nvn 0 0 1\n"
                   "f 1/1/1 2/7/1 3/1/1\nf 2/1/1 4/1/1 3/1/9\n")
    scene = tmp_path / "scene.toml"
    scene.write_text(scene_toml('path = "bad.obj"', ['type = "directional"\ndirection = [0.0, 0.0, -1.0]'],
                                camera="width = 16\nheight = 16\nframe = true"))
    out = tmp_path / "bad.png"
    p = subprocess.run([*APP, "render", str(scene), "--output", str(out)], capture_output=True, text=True,
                       env=run_env(), timeout=120)
    assert p.returncode == 0, p.stderr
    lines = [line for line in p.stderr.splitlines() if "warning" in line]
    assert len(lines) == 2, p.stderr
    assert "line 7: texture index 7 is past the end" in lines[0] and "[mesh].path" in lines[0]
    assert "line 8: normal index 9 is past the end" in lines[1] and out.exists()


def test_no_triangles_is_a_one_line_refusal(tmp_path):
    trimesh.PointCloud(np.random.default_rng(0).random((20, 3))).export(str(tmp_path / "cloud.ply"))
    with pytest.raises(InputError, match=r"cloud.ply: mesh has no triangles"):
        pa.Mesh.load(tmp_path / "cloud.ply")
    with pytest.raises(InputError, match=r"got a trimesh.PointCloud \(no triangles\)"):
        pa.Mesh.from_trimesh(trimesh.PointCloud(np.zeros((3, 3))))


def test_from_trimesh_takes_a_scene_and_names_anything_else():
    scene, ball, box = _two_parts()
    m = pa.Mesh.from_trimesh(scene)
    assert len(m.faces) == len(ball.faces) + len(box.faces) and m.positions[:, 0].min() < -2.0
    with pytest.raises(InputError, match=r"Mesh.from_trimesh: expected a trimesh.Trimesh or trimesh.Scene, got a builtins.str"):
        pa.Mesh.from_trimesh("bunny.obj")


def test_a_missing_format_library_names_the_extra(tmp_path, monkeypatch):
    scene, _, _ = _two_parts()
    (tmp_path / "two.dae").write_bytes(trimesh.exchange.dae.export_collada(scene.dump()))
    assert len(pa.Mesh.load(tmp_path / "two.dae").faces) == 92     # read with the extra installed
    monkeypatch.setitem(sys.modules, "collada", None)   # as if it were not
    with pytest.raises(InputError) as e:
        pa.Mesh.load(tmp_path / "two.dae")
    assert "two.dae" in str(e.value) and "pycollada" in str(e.value)
    assert "pip install 'pyrender-app[formats]'" in str(e.value) and "\n" not in str(e.value)


def test_the_formats_extra_is_declared_and_installed_by_make():
    from helpers import REPO

    try:
        import tomllib
    except ModuleNotFoundError:
        import tomli as tomllib
    extra = tomllib.loads((REPO / "pyproject.toml").read_text())["project"]["optional-dependencies"]["formats"]
    assert {e.split(">")[0] for e in extra} >= {"networkx", "lxml", "pycollada"}
    extras = re.search(r"pip install -q -e '\.\[([\w,]+)\]'", (REPO / "Makefile").read_text()).group(1)
    assert "formats" in extras.split(",")
    import collada, lxml, networkx  # noqa: F401  (installed here: CI runs make)


def test_a_mesh_file_where_a_scene_goes_gets_the_default_scene(tmp_path):
    """render, compare and view take a mesh file: its parts framed, the key and fill lights, the
    file's colours else the default material; --method and the rest as for a scene."""
    from pyrender_app.scene.scene import MESH_FILE_LIGHTS

    scene, _, _ = _two_parts()
    scene.export(str(tmp_path / "two.glb"))
    s = pa.load_scene(tmp_path / "two.glb")
    assert s.lights == MESH_FILE_LIGHTS and len(s.objects) == 2 and s.camera.frame
    raw = tmp_path / "two.npy"
    p = subprocess.run([*APP, "render", "two.glb", "--method", "gouraud", "--width", "64", "--height", "32",
                        "--raw", str(raw)], cwd=tmp_path, capture_output=True, text=True, env=run_env(), timeout=120)
    assert p.returncode == 0, p.stderr
    img = np.load(raw)
    cols = np.flatnonzero(img[..., 3].any(axis=0))
    assert cols.min() > 0 and cols.max() < 63 and cols.max() - cols.min() > 20   # both parts, framed
    p = subprocess.run([*APP, "compare", "two.glb", "--methods", "phong,duff", "--width", "32", "--height", "16",
                        "--out", "cmp"], cwd=tmp_path, capture_output=True, text=True, env=run_env(), timeout=120)
    assert p.returncode == 0 and (tmp_path / "cmp" / "report.json").exists(), p.stderr
    p = subprocess.run([*APP, "render", "missing.glb"], cwd=tmp_path, capture_output=True, text=True,
                       env=run_env(), timeout=60)
    assert p.returncode == 2 and p.stderr.count("\n") == 1 and "missing.glb" in p.stderr and "not found" in p.stderr


def test_the_default_scene_of_a_mesh_file_does_not_clip_under_the_default_material(tmp_path):
    """The key and fill lights sum to less than what would clip the default material: a bound
    (every light at its peak at once) and a render of a shiny sphere both stay below 1."""
    import trimesh

    from pyrender_app.scene.scene import MESH_FILE_LIGHTS

    m = pa.Material()
    assert m.ka + sum(l.intensity for l in MESH_FILE_LIGHTS) * (m.kd + m.ks) < 1.0
    trimesh.creation.icosphere(subdivisions=4).export(str(tmp_path / "ball.ply"))
    with pa.OffscreenRenderer() as r:
        rgba = r.render(pa.load_scene(tmp_path / "ball.ply").with_size(96, 72), method="phong")
    covered = rgba[..., 3] > 0
    assert covered.sum() > 1000 and 0.5 < rgba[covered][:, :3].max() < 1.0
