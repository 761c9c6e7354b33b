"""Scenes of several objects ([[objects]], pa.Object): each object keeps its own material on
every method of both engines and in the float64 reference (docs/scene-format.md: [[objects]])."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

import pyrender_app as pa
from pyrender_app.shading import methods as M
from pyrender_app.errors import InputError
from pyrender_app.scene.mesh import load_mesh
from pyrender_app.shading.options import Options
from pyrender_app.gl.program import describe

DIRECTIONAL = (pa.DirectionalLight(direction=(-0.4, -0.6, -1.0)),
               pa.DirectionalLight(direction=(0.6, 0.2, -1.0), intensity=0.5, color=(0.9, 0.9, 1.0)))
POSITIONAL = (pa.PointLight(position=(0.5, 1.5, 2.5), attenuation=(1.0, 0.1, 0.0)),
              pa.SpotLight(position=(-1.0, 2.0, 2.0), direction=(0.3, -0.6, -0.6), exponent=4.0))
# three objects apart on screen, each of another material (one with no highlight at all)
MATERIALS = (pa.Material(color=(0.9, 0.2, 0.2), shininess=12.0, ks=0.8),
             None,   # the scene's own material
             pa.Material(color=(0.2, 0.5, 0.9), specular_color=(1.0, 0.8, 0.5), ka=0.2, kd=0.5, ks=0.0))
DEFAULT = pa.Material(color=(0.3, 0.9, 0.4), shininess=60.0)


def prim(name, translate=(0.0, 0.0, 0.0), rotate=(0.0, 0.0, 0.0), **params):
    """A primitive as a [mesh] table makes it."""
    return load_mesh(primitive=name, params=params, translate=translate, rotate=rotate)


def _objects():
    meshes = (prim("icosphere", subdivisions=2, radius=0.45, translate=(-1.1, 0.0, 0.0)),
              prim("torus", major_radius=0.35, minor_radius=0.13, rotate=(70, 0, 0)),
              prim("box", extents=(0.6, 0.6, 0.6), rotate=(20, 30, 0), translate=(1.1, 0, 0)))
    return [pa.Object(m, mat) for m, mat in zip(meshes, MATERIALS)]


def _scene(objects, lights, viewer):
    return pa.Scene(objects=objects, material=DEFAULT, lights=lights,
                    camera=pa.Camera(position=(0.0, 0.3, 3.2), width=72, height=40, viewer=viewer, fov_y=40))


def _cases():
    """(engine, method, lights, viewer): every method of both engines; the positional lights and a
    local viewer wherever the method takes them, and the directional lights with a local viewer
    (the ks = 0 object alone needs no V, so the scan-line engine runs its constant-L loop)."""
    for engine in M.ENGINES:
        for name in M.engine_names(engine):
            yield engine, name, "directional", "infinite"
            rec = M.get(name)
            constant_only = engine == M.SCANLINE and rec.scanline is not None and rec.scanline.surface is None \
                and not rec.scanline.gouraud
            if not constant_only:
                yield engine, name, "positional", "local"
                yield engine, name, "directional", "local"   # V per pixel; L constant for ks = 0 alone


@pytest.fixture(scope="module")
def renderer():
    with pa.OffscreenRenderer() as r:
        yield r


@pytest.mark.parametrize("engine,method,lights,viewer", list(_cases()))
def test_objects_apart_render_as_the_union_of_each_alone(renderer, engine, method, lights, viewer):
    """Pixel for pixel: an object's shading depends on its own material only, so the scene's picture
    is the sum of the pictures of each object alone (they cover disjoint pixels; no tolerance)."""
    lights = DIRECTIONAL if lights == "directional" else POSITIONAL
    objects = _objects()
    whole = renderer.render(_scene(objects, lights, viewer), method=method, engine=engine)
    alone = [renderer.render(_scene([o], lights, viewer), method=method, engine=engine) for o in objects]
    covered = [a[..., 3] > 0 for a in alone]
    assert all(c.sum() > 40 for c in covered)                   # each object is seen
    assert not np.any(np.sum(covered, axis=0) > 1)              # and apart from the others
    union = np.sum(alone, axis=0)
    assert np.array_equal(whole, union), np.abs(whole - union).max()
    # and the materials differ where it shows: the objects are not all one colour
    means = [a[c][:, :3].mean(axis=0) for a, c in zip(alone, covered)]
    assert np.abs(means[0] - means[2]).max() > 0.1


def test_objects_match_the_float64_reference(renderer):
    """GL phong of three objects of three materials against the float64 evaluation of the same
    scene, which reads each triangle's material itself: float32 rounding only (1e-4)."""

    s = _scene(_objects(), POSITIONAL, "local")
    img = renderer.render(s)
    with renderer.gl():
        ref = renderer.engine("gl").reference(s, Options())
    both = (img[..., 3] > 0) & (ref[..., 3] > 0)
    assert both.sum() > 300
    assert np.abs(img[..., :3] - ref[..., :3])[both].max() < 1e-4


def test_one_material_compiles_as_one_object():
    """Objects that share a material compile the program of one material (no table); several
    materials add the table, and every object's ks = 0 still drops the highlight code."""
    objs = _objects()
    same = pa.Scene(objects=[pa.Object(o.mesh) for o in objs], lights=DIRECTIONAL)
    one = pa.Scene(mesh=objs[0].mesh, lights=DIRECTIONAL)
    assert describe(same).key == describe(one).key
    several = describe(_scene(objs, DIRECTIONAL, "infinite"))
    assert several.defines.get("MATERIAL_TABLE") == 1 and several.defines["USE_SPECULAR"] == 1
    dull = pa.Scene(objects=[pa.Object(o.mesh, pa.Material(ks=0.0, color=(i / 3, 0.5, 0.5)))
                             for i, o in enumerate(objs)], lights=DIRECTIONAL)
    assert describe(dull).defines["USE_SPECULAR"] == 0


def test_scene_keeps_objects_through_changes():
    objs = _objects()
    s = _scene(objs, DIRECTIONAL, "infinite")
    moved = s.with_camera(position=(0.0, 0.0, 4.0))
    assert moved.mesh is s.mesh and moved.objects == s.objects     # no re-merge, no re-upload
    assert len(s.mesh.faces) == sum(len(o.mesh.faces) for o in objs)
    assert s.materials[s.object_material[1]] == DEFAULT             # None: the scene's material
    assert np.array_equal(np.bincount(s.face_material()), [len(o.mesh.faces) for o in objs])
    dull = s.with_materials(ks=0.0)
    assert all(m.ks == 0.0 for m in dull.materials) and dull.mesh.positions.shape == s.mesh.positions.shape


def test_objects_framed_together():
    objs = _objects()
    s = pa.Scene(objects=objs, lights=DIRECTIONAL, camera=pa.Camera(frame=True, width=48, height=48))
    fixed = dataclasses.replace(s.camera, frame=False)   # the camera framing all of them
    with pa.OffscreenRenderer() as r:
        alone = [r.render(pa.Scene(objects=[o], lights=DIRECTIONAL, camera=fixed))[..., 3] > 0 for o in objs]
        whole = r.render(s)[..., 3] > 0
    for c in alone:                                             # each inside, off the border
        rows, cols = np.flatnonzero(c.any(axis=1)), np.flatnonzero(c.any(axis=0))
        assert len(cols) and cols.min() > 0 and cols.max() < 47 and rows.min() > 0 and rows.max() < 47
    ends = [np.flatnonzero(c.any(axis=0)) for c in (alone[0], alone[2])]
    assert ends[1].max() - ends[0].min() > 48 * 0.7             # together they fill the width
    assert np.array_equal(whole, np.any(alone, axis=0))


@pytest.mark.parametrize("kwargs,message", [
    ({"objects": [pa.Object(prim("box"))], "mesh": prim("box")},
     "give mesh= (one object) or objects=, not both"),
    ({"objects": ["box"]}, "Scene: objects[0]: expected a pyrender_app.Object"),
    ({}, "Scene: mesh: missing"),
])
def test_scene_api_errors(kwargs, message):
    with pytest.raises(InputError) as e:
        pa.Scene(lights=DIRECTIONAL, **kwargs)
    assert message in str(e.value)


def test_object_api_errors():
    with pytest.raises(InputError, match=r"Object: mesh: expected a pyrender_app.Mesh"):
        pa.Object("bunny.obj")
    with pytest.raises(InputError, match=r"Object: material: expected a pyrender_app.Material"):
        pa.Object(prim("box"), material={"color": (1, 0, 0)})


OBJECTS_TOML = """
[material]
color = [0.3, 0.9, 0.4]

[[objects]]
primitive = "icosphere"
subdivisions = 1
translate = [-1.2, 0, 0]
[objects.material]
color = [0.8, 0.2, 0.2]
ks = 0.0

[[objects]]
primitive = "torus"
rotate = [0, 30, 0]
translate = [1.2, 0, 0]

[[lights]]
type = "directional"
direction = [0, -1, -1]

[camera]
width = 48
height = 24
"""


def test_objects_table_reads_each_material(scene_from):
    s = scene_from(OBJECTS_TOML)
    assert len(s.objects) == 2 and s.objects[1].material is None
    assert s.materials == (pa.Material(color=(0.8, 0.2, 0.2), ks=0.0), pa.Material(color=(0.3, 0.9, 0.4)))
    assert s.mesh.positions[:, 0].min() < -2.0 and s.mesh.positions[:, 0].max() > 2.0


@pytest.mark.parametrize("change,message", [
    (lambda t: '[mesh]\nprimitive = "box"\n' + t, "[[objects]]: a scene gives [mesh] (one object) or [[objects]], not both"),
    (lambda t: t.replace("ks = 0.0", "ks = -1.0"), "[objects][0].material.ks: -1 is out of range"),
    (lambda t: t.replace('rotate = [0, 30, 0]', 'rotate = [0, 30, 0]\nsize = 2'), "[objects][1].size: unknown key"),
    (lambda t: t.replace('primitive = "torus"', 'path = "missing.obj"'), "[objects][1].path"),
    (lambda t: t.replace("[objects.material]", "material = 3"), "[objects][0].material: expected a table"),
])
def test_objects_table_errors_name_file_and_key(scene_from, change, message):
    with pytest.raises(InputError) as e:
        scene_from(change(OBJECTS_TOML))
    assert "scene.toml" in str(e.value) and message in str(e.value)


def test_objects_draw_in_one_call_of_one_program():
    """Several materials are one program and one draw call a frame, whatever the object count."""
    s = _scene(_objects(), DIRECTIONAL, "infinite")
    with pa.OffscreenRenderer() as r:
        r.render(s, method="phong")
        gl = r.renderer
        programs, uploads = len(gl.programs), gl.uploads
        _, vao = gl.prepare(s.with_materials(shininess=80.0), Options("phong"))   # other values, same layout
        calls = []
        real = vao.render
        vao.render = lambda *a, **k: (calls.append(1), real(*a, **k))
        gl.draw(vao)
        assert calls == [1] and len(gl.programs) == programs == 1 and gl.uploads == uploads
