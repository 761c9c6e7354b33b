"""Good scenes load (documented defaults, primitives, mesh files,
normals = file|smooth|flat, translate and scale). Bad inputs live elsewhere.

Expected values come from docs/scene-format.md, from geometry worked out by hand, or
from trimesh's own exporters (the files are written here, then read back).
"""

from __future__ import annotations

import numpy as np
import pytest
import trimesh

from helpers import load_toml, scene_toml, write_scene
from pyrender_app.errors import InputError

LIGHT = """
[[lights]]
type = "directional"
direction = [0.0, -1.0, -1.0]
"""


def mesh_scene(mesh_table: str, camera: str = "") -> str:
    return scene_toml(mesh_table, LIGHT, camera=camera)


def unit(v):
    v = np.asarray(v, np.float64)
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def face_normals(positions, faces):
    t = positions[faces]
    return unit(np.cross(t[:, 1] - t[:, 0], t[:, 2] - t[:, 0]))


def triangle_set(positions, faces, decimals=5):
    """Triangles as rotation-canonical tuples of rounded corners: equal sets mean the
    same triangles with the same winding, whatever the vertex order or sharing."""
    out = set()
    for tri in np.round(positions[faces], decimals) + 0.0:  # + 0.0: no -0.0
        corners = [tuple(c) for c in tri]
        k = min(range(3), key=lambda i: corners[i])
        out.add(tuple(corners[k:] + corners[:k]))
    return out


def assert_unit(n):
    np.testing.assert_allclose(np.linalg.norm(n, axis=1), 1.0, atol=1e-12)


# --- documented defaults ------------------------------------------------------

def test_minimal_scene_takes_the_documented_defaults(scene_from):
    s = scene_from(mesh_scene('primitive = "icosphere"'))
    m, c, (light,) = s.material, s.camera, s.lights
    # values copied from docs/scene-format.md, not from the dataclasses under test
    assert (m.color, m.specular_color) == ((1.0, 1.0, 1.0), (1.0, 1.0, 1.0))
    assert (m.ka, m.kd, m.ks, m.shininess) == (0.05, 0.7, 0.5, 40.0)
    assert (c.position, c.target, c.up) == ((0.0, 0.0, 3.0), (0.0, 0.0, 0.0), (0.0, 1.0, 0.0))
    assert (c.fov_y, c.width, c.height, c.near, c.far, c.viewer) == (45.0, 800, 600, 0.01, 100.0, "infinite")
    assert light.type == "directional" and light.direction == (0.0, -1.0, -1.0)
    assert (light.color, light.intensity, getattr(light, "attenuation", None)) == ((1.0, 1.0, 1.0), 1.0, None)
    np.testing.assert_allclose(light.toward_light, unit([0.0, 1.0, 1.0]), atol=1e-15)
    # translate 0 and scale 1: the unit icosphere stays on the unit sphere at the origin
    np.testing.assert_allclose(np.linalg.norm(s.mesh.positions, axis=1), 1.0, atol=1e-12)


def test_documented_example_scene_loads_verbatim(scene_from):
    # the documented example, with a primitive for the mesh file; its one directional
    # light lists position, exponent and attenuation too, which must be accepted.
    s = scene_from("""
[mesh]
primitive = "icosphere"
normals = "file"
translate = [0.0, 0.0, 0.0]
scale = 1.0

[material]
color = [1.0, 1.0, 1.0]
specular_color = [1.0, 1.0, 1.0]
ka = 0.05
kd = 0.7
ks = 0.5
shininess = 40.0

[[lights]]
type = "directional"
direction = [0.0, -1.0, -1.0]
position = [2.0, 2.0, 2.0]
exponent = 20.0
attenuation = [1.0, 0.0, 0.0]
color = [1.0, 1.0, 1.0]
intensity = 1.0

[camera]
position = [0.0, 0.0, 3.0]
target = [0.0, 0.0, 0.0]
up = [0.0, 1.0, 0.0]
fov_y = 45.0
width = 800
height = 600
near = 0.01
far = 100.0
viewer = "infinite"
""")
    assert s.lights[0].type == "directional"
    assert getattr(s.lights[0], "attenuation", None) is None  # does not apply to a directional light


def test_every_key_is_read(scene_from):
    s = scene_from("""
[mesh]
primitive = "box"
[material]
color = [0.1, 0.2, 0.3]
specular_color = [0.4, 0.5, 0.6]
ka = 0.2
kd = 0.3
ks = 0.0
shininess = 7.5
[[lights]]
type = "spot"
position = [1.0, 2.0, 3.0]
direction = [0.0, 0.0, -2.0]
exponent = 3.0
attenuation = [1.0, 0.5, 0.25]
color = [0.5, 1.0, 0.25]
intensity = 2.0
[[lights]]
type = "point"
position = [-1.0, 0.0, 4.0]
[camera]
position = [0.0, 1.0, 5.0]
target = [0.0, 0.5, 0.0]
up = [0.0, 0.0, 1.0]
fov_y = 30.0
width = 33
height = 17
near = 0.5
far = 20.0
viewer = "local"
""")
    m, c = s.material, s.camera
    assert (m.color, m.specular_color, m.ka, m.kd, m.ks, m.shininess) == \
        ((0.1, 0.2, 0.3), (0.4, 0.5, 0.6), 0.2, 0.3, 0.0, 7.5)
    spot, point = s.lights
    assert (spot.type, spot.position, spot.exponent, spot.attenuation, spot.intensity) == \
        ("spot", (1.0, 2.0, 3.0), 3.0, (1.0, 0.5, 0.25), 2.0)
    np.testing.assert_allclose(spot.toward_light, [0.0, 0.0, 1.0])  # S = -normalize(direction)
    np.testing.assert_allclose(spot.radiance, [1.0, 2.0, 0.5])     # intensity * color
    assert (point.type, point.position, point.attenuation, getattr(point, "exponent", None)) == \
        ("point", (-1.0, 0.0, 4.0), None, None)   # a point light has no exponent (typed lights)
    assert (c.position, c.target, c.up, c.fov_y, c.width, c.height, c.near, c.far, c.viewer) == \
        ((0.0, 1.0, 5.0), (0.0, 0.5, 0.0), (0.0, 0.0, 1.0), 30.0, 33, 17, 0.5, 20.0, "local")


# --- primitives -------------------------------------------------------------

def assert_outward(mesh):
    """Closed primitive: counter-clockwise seen from outside, i.e. positive signed volume."""
    t = mesh.positions[mesh.faces]
    vol = np.einsum("ij,ij->i", t[:, 0], np.cross(t[:, 1], t[:, 2])).sum() / 6.0
    assert vol > 0


@pytest.mark.parametrize("subdivisions,radius", [(0, 1.0), (2, 0.5), (3, 2.0)])
def test_icosphere(scene_from, subdivisions, radius):
    s = scene_from(mesh_scene(f'primitive = "icosphere"\nsubdivisions = {subdivisions}\nradius = {radius}'))
    m = s.mesh
    assert len(m.faces) == 20 * 4 ** subdivisions
    np.testing.assert_allclose(np.linalg.norm(m.positions, axis=1), radius, rtol=1e-12)
    np.testing.assert_allclose(m.normals, unit(m.positions), atol=1e-12)  # analytic: radial
    assert_outward(m)


def test_uv_sphere(scene_from):
    coarse = scene_from(mesh_scene('primitive = "uv_sphere"\nradius = 1.5\ncount = [8, 6]')).mesh
    fine = scene_from(mesh_scene('primitive = "uv_sphere"\nradius = 1.5\ncount = 16')).mesh
    for m in (coarse, fine):
        np.testing.assert_allclose(np.linalg.norm(m.positions, axis=1), 1.5, rtol=1e-12)
        np.testing.assert_allclose(m.normals, unit(m.positions), atol=1e-12)
        assert_outward(m)
    assert len(fine.faces) > len(coarse.faces)


def test_torus(scene_from):
    s = scene_from(mesh_scene('primitive = "torus"\nmajor_radius = 2.0\nminor_radius = 0.5\n'
                              'major_sections = 12\nminor_sections = 6'))
    m = s.mesh
    assert len(m.faces) == 2 * 12 * 6
    p = m.positions
    ring = 2.0 * unit(np.column_stack([p[:, 0], p[:, 1], np.zeros(len(p))]))  # the circle in XY
    np.testing.assert_allclose(np.linalg.norm(p - ring, axis=1), 0.5, rtol=1e-9)
    np.testing.assert_allclose(m.normals, unit(p - ring), atol=1e-9)  # analytic
    assert_outward(m)


def test_cylinder(scene_from):
    m = scene_from(mesh_scene('primitive = "cylinder"\nradius = 0.75\nheight = 3.0\nsections = 10')).mesh
    p = m.positions
    np.testing.assert_allclose([p[:, 2].min(), p[:, 2].max()], [-1.5, 1.5], atol=1e-12)
    r = np.hypot(p[:, 0], p[:, 1])
    assert np.all((np.abs(r - 0.75) < 1e-12) | (r < 1e-12))  # rim or cap centre
    assert len(np.unique(np.round(np.arctan2(p[r > 0, 1], p[r > 0, 0]), 9))) == 10
    assert_unit(m.normals)  # default: smooth
    assert_outward(m)


def test_box(scene_from):
    m = scene_from(mesh_scene('primitive = "box"\nextents = [1.0, 2.0, 4.0]')).mesh
    assert len(m.faces) == 12
    np.testing.assert_allclose(np.abs(m.positions), np.tile([0.5, 1.0, 2.0], (len(m.positions), 1)))
    assert_unit(m.normals)
    assert_outward(m)


def test_plane_faces_the_default_camera(scene_from):
    m = scene_from(mesh_scene('primitive = "plane"\nsize = [4.0, 2.0]\ncount = [3, 2]')).mesh
    assert len(m.faces) == 2 * 3 * 2
    p = m.positions
    np.testing.assert_array_equal(p[:, 2], 0.0)
    np.testing.assert_allclose([p[:, 0].min(), p[:, 0].max(), p[:, 1].min(), p[:, 1].max()], [-2, 2, -1, 1])
    np.testing.assert_allclose(face_normals(p, m.faces), np.tile([0, 0, 1.0], (12, 1)))  # CCW seen from +Z
    np.testing.assert_allclose(m.normals, np.tile([0, 0, 1.0], (len(p), 1)))
    # the grid tiles the rectangle: total area 8
    t = p[m.faces]
    assert np.linalg.norm(np.cross(t[:, 1] - t[:, 0], t[:, 2] - t[:, 0]), axis=1).sum() / 2 == pytest.approx(8.0)


def test_box_smooth_normal_is_area_weighted(scene_from):
    # trimesh's box shares its 8 corners. At corner (+,+,+) of extents (1, 2, 4) the
    # adjacent triangles lie on the +x face (area 2*4 = 8 per face, triangles 4 each),
    # +y (1*4: 2 each) and +z (1*2: 1 each). How many triangles of each face touch
    # the corner depends on the split, so sum the areas of those that do.
    m = scene_from(mesh_scene('primitive = "box"\nextents = [1.0, 2.0, 4.0]\nnormals = "smooth"')).mesh
    corner = int(np.flatnonzero(np.all(np.isclose(m.positions, [0.5, 1.0, 2.0]), axis=1))[0])
    t = m.positions[m.faces]
    cross = np.cross(t[:, 1] - t[:, 0], t[:, 2] - t[:, 0])  # = 2 area * unit normal
    touching = np.any(m.faces == corner, axis=1)
    area = np.zeros(3)
    for c in cross[touching]:
        axis = int(np.argmax(np.abs(c)))
        area[axis] += np.linalg.norm(c) / 2
    np.testing.assert_allclose(m.normals[corner], unit(area), atol=1e-12)


# --- mesh files --------------------------------------------------------------

REFERENCE = trimesh.creation.icosphere(subdivisions=1)


@pytest.mark.parametrize("ext,has_normals", [("obj", True), ("ply", True), ("stl", False),
                                             ("off", False), ("glb", True)])
def test_mesh_file_formats(tmp_path, ext, has_normals):
    src = REFERENCE.copy()
    # file normals tilted away from radial, so "file" and "smooth" are told apart
    tilted = unit(src.vertices + [0.5, 0.0, 0.0])
    src.vertex_normals = tilted
    mesh_dir = tmp_path / "meshes"
    mesh_dir.mkdir()
    path = mesh_dir / f"ball.{ext}"
    if ext in ("obj", "glb"):
        src.export(path, include_normals=True)
    else:
        src.export(path)
    # the mesh path is relative to the scene file, not to the working directory
    s = load_toml(tmp_path, mesh_scene(f'path = "meshes/ball.{ext}"'))
    m = s.mesh
    assert triangle_set(m.positions, m.faces) == triangle_set(src.vertices, src.faces)
    assert_unit(m.normals)
    # default normals: "file" when the file has them (equal to the tilted ones up to
    # the file's float32 storage), else "smooth" (radial for this symmetric sphere)
    expected = unit(m.positions + [0.5, 0.0, 0.0]) if has_normals else unit(m.positions)
    np.testing.assert_allclose(m.normals, expected, atol=1e-6)
    if not has_normals:
        with pytest.raises(InputError, match=r"\[mesh\]\.normals"):
            load_toml(tmp_path, mesh_scene(f'path = "meshes/ball.{ext}"\nnormals = "file"'))


def test_stl_smooth_normals_average_across_unshared_corners(tmp_path):
    # STL stores each triangle's corners separately: smooth normals must still
    # average over all triangles at a position, as they do for the indexed OFF.
    REFERENCE.export(tmp_path / "ball.stl")
    REFERENCE.export(tmp_path / "ball.off")
    stl = load_toml(tmp_path, mesh_scene('path = "ball.stl"'), "a.toml").mesh
    off = load_toml(tmp_path, mesh_scene('path = "ball.off"'), "b.toml").mesh
    by_pos = {tuple(np.round(p, 6)): n for p, n in zip(off.positions, off.normals)}
    for p, n in zip(stl.positions, stl.normals):
        np.testing.assert_allclose(n, by_pos[tuple(np.round(p, 6))], atol=1e-6)


def test_glb_node_transform_is_applied(tmp_path):
    scene = trimesh.Scene()
    moved = np.eye(4)
    moved[:3, 3] = [5.0, 0.0, 0.0]
    scene.add_geometry(trimesh.creation.box(extents=[1, 1, 1]), transform=moved)
    scene.export(tmp_path / "moved.glb")
    m = load_toml(tmp_path, mesh_scene('path = "moved.glb"')).mesh
    np.testing.assert_allclose(m.positions.min(axis=0), [4.5, -0.5, -0.5], atol=1e-6)
    np.testing.assert_allclose(m.positions.max(axis=0), [5.5, 0.5, 0.5], atol=1e-6)


# --- normals = file | smooth | flat --------------------------------------------

QUAD_OBJ = """\
v 0 0 0
v 1 0 0
v 1 1 0
v 0 1 0
vn 0 0 5
vn 3 0 4
vn 0 -0.1 0.1
vn 1e-3 2e-3 2e-3
f 1//1 2//2 3//3
f 1//1 3//3 4//4
"""


@pytest.mark.parametrize("normals_key", ["", 'normals = "file"'])
def test_file_normals_are_normalized_on_load(tmp_path, normals_key):
    (tmp_path / "quad.obj").write_text(QUAD_OBJ)
    m = load_toml(tmp_path, mesh_scene(f'path = "quad.obj"\n{normals_key}')).mesh
    given = {(0, 0, 0): [0, 0, 5], (1, 0, 0): [3, 0, 4], (1, 1, 0): [0, -0.1, 0.1], (0, 1, 0): [1e-3, 2e-3, 2e-3]}
    assert len(m.positions) == 4
    for p, n in zip(m.positions, m.normals):
        np.testing.assert_allclose(n, unit(given[tuple(p)]), atol=1e-15)
    assert_unit(m.normals)


def test_flat_normals_give_each_corner_its_face_normal(scene_from):
    m = scene_from(mesh_scene('primitive = "icosphere"\nsubdivisions = 1\nnormals = "flat"')).mesh
    assert len(m.positions) == 3 * len(m.faces)  # one corner per face: no sharing
    expected = face_normals(m.positions, m.faces)
    for k in range(3):
        np.testing.assert_allclose(m.normals[m.faces[:, k]], expected, atol=1e-12)
    # and those normals point out of the sphere (the winding is kept)
    assert np.all(np.einsum("ij,ij->i", expected, m.positions[m.faces].mean(axis=1)) > 0)


# Two triangles share vertex 1 (the origin): triangle A lies in z = 0 with
# normal +z and area 2; triangle B has normal (0, 1, 1)/sqrt2 and area sqrt2.
# Area-weighted: 2(0,0,1) + sqrt2(0,1,1)/sqrt2 = (0, 1, 3). Unweighted it would
# be (0, 1/sqrt2, 1 + 1/sqrt2): a different direction.
FAN_OBJ = """\
v 0 0 0
v 2 0 0
v 0 2 0
v 0 -1 1
vn 1 0 0
vn 1 0 0
vn 1 0 0
vn 1 0 0
f 1//1 2//2 3//3
f 1//1 4//4 2//2
"""


def test_smooth_normals_are_the_area_weighted_average(tmp_path):
    (tmp_path / "fan.obj").write_text(FAN_OBJ)
    # the file's own normals (all +x) are ignored with normals = "smooth"
    m = load_toml(tmp_path, mesh_scene('path = "fan.obj"\nnormals = "smooth"')).mesh
    by_pos = {tuple(p): n for p, n in zip(m.positions, m.normals)}
    np.testing.assert_allclose(by_pos[(0.0, 0.0, 0.0)], unit([0, 1, 3]), atol=1e-12)
    np.testing.assert_allclose(by_pos[(2.0, 0.0, 0.0)], unit([0, 1, 3]), atol=1e-12)  # also on both
    np.testing.assert_allclose(by_pos[(0.0, 2.0, 0.0)], [0, 0, 1], atol=1e-12)      # only on A
    np.testing.assert_allclose(by_pos[(0.0, -1.0, 1.0)], unit([0, 1, 1]), atol=1e-12)  # only on B
    file_n = load_toml(tmp_path, mesh_scene('path = "fan.obj"'), "f.toml").mesh
    np.testing.assert_allclose(file_n.normals, np.tile([1.0, 0, 0], (4, 1)))  # default: file


# --- translate and scale --------------------------------------------------------

def test_translate_and_scale(scene_from):
    base = scene_from(mesh_scene('primitive = "icosphere"\nsubdivisions = 1')).mesh
    moved = scene_from(mesh_scene('primitive = "icosphere"\nsubdivisions = 1\n'
                                  'translate = [1.0, -2.0, 30.0]\nscale = 2.5')).mesh
    # world = scale * model + translate (the translate is in world units)
    np.testing.assert_allclose(moved.positions, 2.5 * base.positions + [1.0, -2.0, 30.0], atol=1e-12)
    np.testing.assert_allclose(moved.normals, base.normals, atol=1e-15)  # uniform scale keeps normals
    np.testing.assert_array_equal(moved.faces, base.faces)


def test_translate_and_scale_apply_to_mesh_files(tmp_path):
    (tmp_path / "fan.obj").write_text(FAN_OBJ)
    m = load_toml(tmp_path, mesh_scene('path = "fan.obj"\nscale = 0.5\ntranslate = [0.0, 0.0, -1.0]')).mesh
    assert {tuple(p) for p in m.positions} == {(0, 0, -1), (1, 0, -1), (0, 1, -1), (0, -0.5, -0.5)}


def test_missing_mesh_file_names_the_key(tmp_path):
    path = write_scene(tmp_path, mesh_scene('path = "nowhere.obj"'))
    with pytest.raises(InputError) as e:
        load_toml(tmp_path, path.read_text())
    assert str(path) in str(e.value) and "[mesh].path" in str(e.value) and "nowhere.obj" in str(e.value)


# --- primitives are trimesh.creation's triangles, built without importing trimesh ----

@pytest.mark.parametrize("table,make", [
    ('primitive = "icosphere"\nsubdivisions = 0', lambda: trimesh.creation.icosphere(0)),
    ('primitive = "icosphere"\nsubdivisions = 3\nradius = 2.0', lambda: trimesh.creation.icosphere(3, 2.0)),
    ('primitive = "uv_sphere"\nradius = 1.5\ncount = [7, 5]', lambda: trimesh.creation.uv_sphere(1.5, [7, 5])),
    ('primitive = "uv_sphere"', lambda: trimesh.creation.uv_sphere(1.0, [32, 32])),
    ('primitive = "torus"\nmajor_radius = 1.0\nminor_radius = 0.45\nmajor_sections = 20\nminor_sections = 10',
     lambda: trimesh.creation.torus(1.0, 0.45, 20, 10)),
    ('primitive = "torus"', lambda: trimesh.creation.torus(1.0, 0.25)),
    ('primitive = "cylinder"\nradius = 0.75\nheight = 3.0\nsections = 10',
     lambda: trimesh.creation.cylinder(radius=0.75, height=3.0, sections=10)),
    ('primitive = "cylinder"', lambda: trimesh.creation.cylinder(radius=0.5, height=1.0)),
    ('primitive = "box"\nextents = [1.0, 2.0, 4.0]', lambda: trimesh.creation.box(extents=[1.0, 2.0, 4.0])),
])
def test_primitives_are_trimesh_creation_triangles(scene_from, table, make):
    m, ref = scene_from(mesh_scene(table)).mesh, make()
    assert len(m.faces) == len(ref.faces) and len(m.positions) == len(ref.vertices)
    assert triangle_set(m.positions, m.faces) == triangle_set(ref.vertices, ref.faces)


def test_rendering_a_primitive_scene_does_not_import_trimesh_or_scipy(tmp_path):
    # trimesh imports scipy: ~60 MB and a large share of the cold start (docs/benchmarks.md)
    import subprocess
    from helpers import PYTHON, run_env
    scene = write_scene(tmp_path, mesh_scene('primitive = "torus"', "width = 16\nheight = 12"))
    code = ("import sys; from pyrender_app.cli import main; "
            f"s = main(['render', {str(scene)!r}, '--raw', {str(tmp_path / 'x.npy')!r}]); "
            "print(s, sorted({m.split('.')[0] for m in sys.modules} & {'trimesh', 'scipy', 'matplotlib'}))")
    p = subprocess.run([PYTHON, "-c", code], env=run_env(), capture_output=True, text=True, timeout=120)
    assert p.stdout.strip().splitlines()[-1] == "0 []", p.stdout + p.stderr  # after render's "wrote x.npy"


# --- primitive parameter aliases (README: design choices) ----------------------

ALIAS_BASE = '[[lights]]\ntype = "directional"\ndirection = [0.0, 0.0, -1.0]\n[mesh]\n'


@pytest.mark.parametrize("alias, canonical", [
    ('primitive = "box"\nsize = 2.0', 'primitive = "box"\nextents = [2.0, 2.0, 2.0]'),
    ('primitive = "box"\nsize = [1.0, 2.0, 3.0]', 'primitive = "box"\nextents = [1.0, 2.0, 3.0]'),
    ('primitive = "cylinder"\ncount = 12', 'primitive = "cylinder"\nsections = 12'),
    ('primitive = "torus"\ncount = [16, 8]', 'primitive = "torus"\nmajor_sections = 16\nminor_sections = 8'),
    ('primitive = "plane"\nsize = 3.0', 'primitive = "plane"\nsize = [3.0, 3.0]'),
])
def test_primitive_aliases_build_the_same_mesh(alias, canonical):
    from pyrender_app.scene.scene import parse_scene
    a, b = parse_scene(ALIAS_BASE + alias).mesh, parse_scene(ALIAS_BASE + canonical).mesh
    assert a.faces.shape == b.faces.shape
    np.testing.assert_array_equal(a.positions, b.positions)


def test_alias_and_its_key_together_is_an_error():
    from pyrender_app.errors import InputError
    from pyrender_app.scene.scene import parse_scene
    with pytest.raises(InputError, match=r"\[mesh\]\.count: give count or major_sections, not both"):
        parse_scene(ALIAS_BASE + 'primitive = "torus"\ncount = [16, 8]\nmajor_sections = 4')


def test_obj_split_by_material_keeps_every_part_and_its_file_normals(tmp_path):
    # trimesh's OBJ loader returns one geometry per material; all of it is the mesh
    (tmp_path / "two.obj").write_text(
        "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nvn 0.6 0 0.8\n"
        "usemtl red\nf 1//1 2//1 3//1\nusemtl blue\nf 2//1 4//1 3//1\n")
    scene = load_toml(tmp_path, ALIAS_BASE + 'path = "two.obj"')
    assert len(scene.mesh.faces) == 2
    np.testing.assert_allclose(scene.mesh.normals, np.tile([0.6, 0.0, 0.8], (len(scene.mesh.normals), 1)))
