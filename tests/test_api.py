"""The Python API: the scene file's names and checks, OffscreenRenderer, pa.compare.

The command line is one subprocess here (its --raw is the API's render, byte
for byte); the rest runs in this process.
"""

from __future__ import annotations

import math
import subprocess
from pathlib import Path

import numpy as np
import pytest

from helpers import APP, MINIMAL_SCENE, scene_toml
from optional import shared_mesh

import pyrender_app as pa
from pyrender_app.shading import methods as M
from pyrender_app.scene.scene import parse_scene

SPOT = shared_mesh("spot.obj")   # a real downloaded model (Y-up, facing +z)
needs_spot = pytest.mark.usefixtures("shared_spot")

LIGHT = {"type": "directional", "direction": [0.0, -1.0, -1.0]}


def _toml_error(table: str, keys: dict) -> pa.InputError:
    tables = {"mesh": {"primitive": "icosphere", "subdivisions": 1}, "lights": [dict(LIGHT)], "material": {},
              "camera": {"width": 32, "height": 24}}
    if table == "lights":
        tables["lights"][0].update(keys)
    else:
        tables[table].update(keys)
    with pytest.raises(pa.InputError) as e:
        parse_scene(scene_toml(tables["mesh"], tables["lights"], tables["material"], tables["camera"]), "s.toml")
    return e.value


def _ico():
    from pyrender_app.scene.primitives import icosphere
    return icosphere(subdivisions=1, radius=1.0)


# (table, the bad keys, the class's call with the same bad keys)
BAD = [
    ("material", {"ks": -1.0}, lambda: pa.Material(ks=-1.0)),
    ("material", {"shininess": 0.0}, lambda: pa.Material(shininess=0.0)),
    ("material", {"color": [1.0, 2.0]}, lambda: pa.Material(color=(1.0, 2.0))),
    ("camera", {"fov_y": 180.0}, lambda: pa.Camera(fov_y=180.0)),
    ("camera", {"near": 1.0, "far": 0.5}, lambda: pa.Camera(near=1.0, far=0.5)),
    ("camera", {"width": 0}, lambda: pa.Camera(width=0)),
    ("camera", {"viewer": "near"}, lambda: pa.Camera(viewer="near")),
    ("camera", {"up": [0.0, 0.0, 1.0]}, lambda: pa.Camera(up=(0.0, 0.0, 1.0))),
    ("camera", {"frame": 1}, lambda: pa.Camera(frame=1)),
    ("lights", {"direction": [0.0, 0.0, 0.0]}, lambda: pa.DirectionalLight(direction=(0.0, 0.0, 0.0))),
    ("lights", {"type": "point", "position": [0.0, 1.0, 0.0], "attenuation": [0.0, 1.0, 0.0]},
     lambda: pa.PointLight(position=(0.0, 1.0, 0.0), attenuation=(0.0, 1.0, 0.0))),
    ("lights", {"type": "spot", "position": [0.0, 1.0, 0.0], "exponent": -1.0},
     lambda: pa.SpotLight(position=(0.0, 1.0, 0.0), direction=(0.0, -1.0, 0.0), exponent=-1.0)),
    ("lights", {"type": "point"}, lambda: pa.PointLight()),
    ("mesh", {"scale": 0.0}, lambda: pa.Mesh(*_ico(), scale=0.0)),
    ("mesh", {"rotate": [400.0, 0.0, 0.0]}, lambda: pa.Mesh(*_ico(), rotate=(400.0, 0.0, 0.0))),
    ("mesh", {"normals": "bumpy"}, lambda: pa.Mesh(*_ico(), normals_mode="bumpy")),
    ("mesh", {"translate": [1e9, 0.0, 0.0]}, lambda: pa.Mesh(*_ico(), translate=(1e9, 0.0, 0.0))),
]


@pytest.mark.parametrize("table,keys,call", BAD, ids=[f"{t}-{'-'.join(k)}" for t, k, _ in BAD])
def test_a_bad_keyword_fails_with_the_scene_files_message(table, keys, call):
    from_file = _toml_error(table, keys)
    with pytest.raises(pa.InputError) as e:
        call()
    # the same line after the file name (a light in a file also says which one)
    assert e.value.what == from_file.what.replace("[lights][0]", "[lights]"), (e.value, from_file)
    assert from_file.where == "s.toml"
    assert e.value.where in ("Material", "Camera", "DirectionalLight", "PointLight", "SpotLight", "Mesh")


def test_defaults_and_values_are_the_scene_files():
    s = parse_scene(MINIMAL_SCENE.replace("width = 64\nheight = 48", ""), "s.toml")
    assert s.material == pa.Material() and s.camera == pa.Camera()
    # numpy values are taken as TOML's numbers and kept as tuples of float
    m = pa.Material(color=np.array([0.5, 0.25, 1.0]), ks=np.float32(0.25))
    assert m.color == (0.5, 0.25, 1.0) and type(m.color[0]) is float and m.ks == 0.25
    assert pa.Camera(width=np.int64(320)).width == 320
    with pytest.raises(pa.InputError, match=r"Camera: \[camera\].width: expected an integer"):
        pa.Camera(width=320.0)


def test_scene_checks_its_parts():
    mesh = pa.Mesh(*_ico())
    with pytest.raises(pa.InputError, match=r"^Scene: lights: at least one light is required"):
        pa.Scene(mesh=mesh)
    with pytest.raises(pa.InputError, match=r"^Scene: lights: 9 lights, at most 8"):
        pa.Scene(mesh=mesh, lights=[pa.DirectionalLight(direction=(0, 0, -1))] * 9)
    with pytest.raises(pa.InputError, match=r"^Scene: lights\[0\]: expected a DirectionalLight"):
        pa.Scene(mesh=mesh, lights=[{"type": "directional"}])
    with pytest.raises(pa.InputError, match=r"^Scene: mesh: expected a pyrender_app.Mesh"):
        pa.Scene(mesh=np.zeros((3, 3)), lights=[pa.DirectionalLight(direction=(0, 0, -1))])
    with pytest.raises(pa.InputError, match=r"Mesh: faces: expected an \(n, 3\) array of integers"):
        pa.Mesh(np.zeros((3, 3)), np.zeros((1, 3)))
    with pytest.raises(pa.InputError, match=r"Mesh: face 0 refers to vertex 3, but there are 3 vertices"):
        pa.Mesh(np.eye(3), [[0, 1, 3]])
    m = pa.Mesh(*_ico())
    with pytest.raises(ValueError):
        m.positions[0, 0] = 5.0   # read-only: the renderer keeps buffers by mesh identity


@needs_spot
def test_api_render_is_the_command_lines_raw(tmp_path):
    """A scene built in Python renders to the same bytes as `render --raw` of the same scene file."""
    toml = scene_toml({"path": str(SPOT), "rotate": [0.0, 30.0, 0.0]},
                      [{"type": "directional", "direction": [-0.4, -0.6, -1.0], "intensity": 0.8},
                       {"type": "point", "position": [1.6, 1.2, 1.6], "attenuation": [1.0, 0.05, 0.02]}],
                      {"color": [0.85, 0.55, 0.35], "shininess": 30.0},
                      {"width": 96, "height": 72, "viewer": "local", "frame": True, "position": [1.0, 0.5, 2.0]})
    (tmp_path / "s.toml").write_text(toml)
    p = subprocess.run(APP + ["render", "s.toml", "--method", M.REFLECTION.name, "--raw", "out.npy"],
                       cwd=tmp_path, capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    scene = pa.Scene(
        mesh=pa.Mesh.load(SPOT, rotate=(0, 30, 0)),
        material=pa.Material(color=(0.85, 0.55, 0.35), shininess=30),
        lights=[pa.DirectionalLight(direction=(-0.4, -0.6, -1.0), intensity=0.8),
                pa.PointLight(position=(1.6, 1.2, 1.6), attenuation=(1.0, 0.05, 0.02))],
        camera=pa.Camera(width=96, height=72, viewer="local", frame=True, position=(1.0, 0.5, 2.0)))
    with pa.OffscreenRenderer() as r:
        img = r.render(scene, method=M.REFLECTION.name)
        loaded = r.render(pa.load_scene(tmp_path / "s.toml"), method=M.REFLECTION.name)
    raw = np.load(tmp_path / "out.npy")
    assert img.dtype == np.float32 and img.shape == (72, 96, 4)
    assert img[..., 3].sum() > 500    # the mesh is in view
    assert np.array_equal(img, raw) and np.array_equal(loaded, raw)


def test_another_method_uploads_nothing_and_a_moved_camera_compiles_nothing():
    scene = parse_scene(MINIMAL_SCENE, "s.toml")
    with pa.OffscreenRenderer() as r:
        r.render(scene, method=M.PHONG.name)
        r.render(scene, method=M.REFLECTION.name)
        r.render(scene, method=M.PHONG.name)
        gl = r.renderer
        assert gl.uploads == 1           # one mesh, one eye: written once
        compiled = len(gl.programs)
        assert compiled == 2
        for i in range(3):                # orbit: positions are stored camera-relative, so they are
            eye = (3.0 * math.sin(i), 0.5, 3.0 * math.cos(i))   # written again, but no program is built
            moved = scene.with_camera(position=eye)
            r.render(moved, method=M.PHONG.name)
            r.render(moved, method=M.REFLECTION.name)
        brighter = scene.with_lights([pa.DirectionalLight(direction=(0.2, -1.0, -1.0), intensity=2.0)])
        r.render(brighter, method=M.PHONG.name)
        assert len(gl.programs) == compiled
        assert gl.uploads == 1 + 3 + 1   # each new eye once; the new light's scene is the same mesh, new eye


def test_engines_and_precisions():
    from pyrender_app import scanline
    from pyrender_app.shading.options import Options

    scene = parse_scene(MINIMAL_SCENE, "s.toml")
    r = pa.OffscreenRenderer()
    with pytest.raises(pa.InputError, match=r"OffscreenRenderer.render: precision 'float64' needs engine='scanline'"):
        r.render(scene, precision="float64")
    with pytest.raises(pa.InputError, match=r"OffscreenRenderer.render: engine 'cuda' is unknown \(gl, scanline\)"):
        r.render(scene, engine="cuda")
    with pytest.raises(pa.InputError, match=r"OffscreenRenderer.render: method '.*' runs on the scanline engine only"):
        r.render(scene, method=M.SCANLINE_ONLY[0].name)
    # the API's scan-line render is the engine's own, as float32, streamed in strips too
    img = r.render(scene, method=M.DUFF.name, highlight="blinn", engine="scanline", precision="float64")
    direct = scanline.render(scene, Options(M.DUFF.name, None, "blinn", engine="scanline", precision="float64"))
    assert img.dtype == np.float32 and img.shape == (48, 64, 4)
    assert np.array_equal(img, np.asarray(direct, np.float32)) and img[..., 3].sum() > 100
    strips = list(r.strips(scene, engine="scanline", rows=20))
    assert [top for top, _ in strips] == [0, 20, 40] and sum(len(s) for _, s in strips) == 48
    r.release()


def test_compare_returns_report_json(tmp_path):
    import json

    (tmp_path / "s.toml").write_text(MINIMAL_SCENE)
    p = subprocess.run(APP + ["compare", "s.toml", "--methods", f"{M.PHONG.name},{M.DUFF.name}", "--out", "out"],
                       cwd=tmp_path, capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    from_cli = json.loads((tmp_path / "out" / "report.json").read_text())
    report = pa.compare(pa.load_scene(tmp_path / "s.toml"), methods=[M.PHONG.name, M.DUFF.name])
    # the same keys, integers and names; floats to 1e-6 relative: two processes' renders have
    # differed once in one pixel's last float32 bit (an rmse's 9th digit), not yet explained
    expect = {**from_cli, "scene": str(tmp_path / "s.toml")}
    assert {k: v for k, v in report.items() if k != "methods"} == {k: v for k, v in expect.items() if k != "methods"}
    assert list(report["methods"]) == list(expect["methods"])
    for name, entry in report["methods"].items():
        assert entry == pytest.approx(expect["methods"][name], rel=1e-6, abs=1e-12), name
    assert from_cli["scene"] == "s.toml"
    with pytest.raises(pa.InputError, match="^compare: method 'nope' is unknown"):
        pa.compare(pa.load_scene(tmp_path / "s.toml"), methods=["nope"])


def test_every_public_name_has_a_docstring_and_type_hints():
    import inspect

    for name in pa.__all__:
        obj = getattr(pa, name)
        assert inspect.getdoc(obj), name
        functions = [obj] if inspect.isfunction(obj) else [
            m for k, m in vars(obj).items() if inspect.isfunction(m) and not k.startswith("_")
        ] + [m.__func__ for k, m in vars(obj).items() if isinstance(m, (classmethod, staticmethod))
             and not k.startswith("_")]
        for f in functions:
            assert inspect.getdoc(f), f"{name}.{f.__name__}"
            assert "return" in f.__annotations__ or f.__name__ == "__init__", f"{name}.{f.__name__}"
    for cls in (pa.Material, pa.Camera, pa.DirectionalLight, pa.PointLight, pa.SpotLight, pa.Scene):
        import dataclasses
        assert all(f.type for f in dataclasses.fields(cls)), cls


def test_compare_on_the_scanline_engine_returns_its_report_json(tmp_path):
    import json

    (tmp_path / "s.toml").write_text(MINIMAL_SCENE)
    names = f"{M.PHONG.name},{M.SCANLINE_ONLY[0].name}"
    p = subprocess.run(APP + ["compare", "s.toml", "--engine", "scanline", "--precision", "float64",
                              "--methods", names, "--out", "out"], cwd=tmp_path, capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    from_cli = json.loads((tmp_path / "out" / "report.json").read_text())
    report = pa.compare(pa.load_scene(tmp_path / "s.toml"), methods=names.split(","), engine="scanline",
                        precision="float64")
    assert report == {**from_cli, "scene": str(tmp_path / "s.toml")}
    assert set(report["methods"]) == set(names.split(","))
    with pytest.raises(pa.InputError, match="^compare: method 'reflection-prev' runs on the scanline engine only"):
        pa.compare(pa.load_scene(tmp_path / "s.toml"), methods=[M.SCANLINE_ONLY[0].name])
