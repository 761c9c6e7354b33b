"""Fuzz the scene loader. Whatever the input, scene.parse_scene
returns a valid Scene or raises the one-line InputError; no other exception
escapes, and no warning is printed (it would be a second stderr line).

Two generators: random text (raw, and lines assembled from TOML fragments so
that most inputs get past the TOML parser), and random structured documents
(near-valid scenes with keys, types and values perturbed) serialized with
tomli-w. Mesh paths point at a few prepared files: good, empty, corrupt,
NaN, zero normals, missing.
"""

from __future__ import annotations

import copy
import math
import warnings

import numpy as np
import pytest
import tomli_w
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from pyrender_app.errors import InputError
from pyrender_app.constants import MAX_COORD, MAX_SIZE
from pyrender_app.scene.scene import Scene, parse_scene

FILES = {
    "good.obj": b"v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nvn 0 0 2\nvn 0 0 1\nf 1//1 2//2 3//3\n",
    "nonormals.obj": b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n",
    "empty.obj": b"",
    "corrupt.ply": bytes(range(256)),
    "nan.obj": b"v nan 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n",
    "zeron.obj": b"v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 0\nvn 0 0 1\nvn 0 0 1\nf 1//1 2//2 3//3\n",
    "flat.obj": b"v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\n",
}
PATHS = tuple(FILES) + ("missing.obj", "", ".", "sub/../good.obj", "a\nb.obj", "/dev/null")

settings.register_profile("fuzz", deadline=None, derandomize=True, database=None,
                          suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture])


@pytest.fixture(scope="module")
def folder(tmp_path_factory):
    d = tmp_path_factory.mktemp("fuzz")
    for name, data in FILES.items():
        (d / name).write_bytes(data)
    return d


def load(text, folder):
    """parse_scene must give a valid Scene or a one-line InputError naming the file."""
    file = str(folder / "scene.toml")
    with warnings.catch_warnings():
        warnings.simplefilter("error")          # a warning would be a second line on stderr
        try:
            scene = parse_scene(text, file, folder)
        except InputError as e:
            msg = str(e)
            assert "\n" not in msg and "\r" not in msg, msg
            assert msg.startswith(file) or msg.startswith(str(folder)), msg
            assert e.exit_status == 2
            return None
    assert_valid(scene)
    return scene


def assert_valid(s: Scene):
    m = s.mesh
    assert len(m.faces) > 0 and m.faces.min() >= 0 and m.faces.max() < len(m.positions)
    assert np.all(np.isfinite(m.positions)) and np.abs(m.positions).max() <= MAX_COORD
    assert np.allclose(np.linalg.norm(m.normals, axis=1), 1.0)          # unit after loading
    assert 1 <= len(s.lights) <= 8
    for light in s.lights:
        assert light.type in ("directional", "point", "spot")
        if light.type != "point":
            assert np.all(np.isfinite(light.toward_light)) and math.isclose(np.linalg.norm(light.toward_light), 1.0)
    c = s.camera
    assert 1 <= c.width <= MAX_SIZE and 1 <= c.height <= MAX_SIZE
    assert 0 < c.fov_y < 180 and 0 < c.near < c.far
    assert s.material.shininess > 0


# --- random text ----------------------------------------------------------------

FRAGMENTS = [
    "[mesh]", "[material]", "[camera]", "[[lights]]", "[lights]", "[[mesh]]", "[mesh.x]",
    'primitive = "icosphere"', 'primitive = "plane"', 'primitive = "torus"', 'primitive = "teapot"',
    "subdivisions = 1", "subdivisions = 9", 'path = "good.obj"', 'path = "empty.obj"', 'path = "corrupt.ply"',
    'normals = "flat"', 'normals = "file"', 'normals = "smooth"', "translate = [1, 2, 3]", "scale = 0",
    "scale = 1e-3", 'type = "directional"', 'type = "point"', 'type = "spot"', "direction = [0, -1, -1]",
    "direction = [0, 0, 0]", "position = [2, 2, 2]", "position = [1e30, 0, 0]", "exponent = 0",
    "attenuation = [1, 0, 1]", "attenuation = [0, 0, 0]", "color = [1, 1, 1]", "color = [1, 1]",
    "intensity = -1", "shininess = 0", "shininess = 1e7", "ka = nan", "kd = inf", "ks = 0.5",
    "width = 0", "width = 64", "height = 48", "fov_y = 180", "fov_y = 45", "near = 1", "far = 0.5",
    'viewer = "local"', 'viewer = "nearby"', "up = [0, 0, 1]", "target = [0, 0, 3]", "count = [2, 3]",
    "size = [2, 2]", "extents = [1, 2, 3]", "radius = 1e-300", 'x = "', "= 1", "a.b = 2", "key = [1, [2]]",
    "width = 99999999999999999999999", 'path = "a\\nb"', "minor_radius = 2", "major_radius = 1",
]


@settings(settings.get_profile("fuzz"), max_examples=300)
@given(text=st.text(max_size=200))
def test_random_text_gives_a_scene_or_a_one_line_error(folder, text):
    load(text, folder)


@settings(settings.get_profile("fuzz"), max_examples=400)
@given(lines=st.lists(st.sampled_from(FRAGMENTS), max_size=25))
def test_random_toml_lines_give_a_scene_or_a_one_line_error(folder, lines):
    load("\n".join(lines) + "\n", folder)


# --- random structured documents ---------------------------------------------------

finite = st.floats(min_value=-10, max_value=10, allow_nan=False)
odd_numbers = st.sampled_from([0, -1, 0.0, -0.0, 1e-320, 1e-300, 1e-200, 1e-40, 1e8, 1.5e8, 1e30, 1e300, 2 ** 63,
                               10 ** 30, 10 ** 400, -(10 ** 400), 16384, 16385, 100000, 180, 179.9999999,
                               math.nan, math.inf, -math.inf])
odd_vec = st.lists(st.one_of(finite, odd_numbers), min_size=3, max_size=3)
number = st.one_of(finite, st.integers(min_value=-5, max_value=12), odd_numbers)
scalar = st.one_of(number, st.booleans(), st.text(max_size=6),
                   st.sampled_from(["icosphere", "plane", "torus", "box", "cylinder", "uv_sphere", "file",
                                    "smooth", "flat", "directional", "point", "spot", "local", "infinite"]))
vec = st.lists(number, min_size=0, max_size=4)
value = st.one_of(scalar, vec, st.lists(vec, max_size=2), st.dictionaries(st.text(max_size=4), scalar, max_size=2))

MESH_KEYS = ["path", "primitive", "normals", "translate", "scale", "subdivisions", "radius", "count",
             "major_radius", "minor_radius", "major_sections", "minor_sections", "height", "sections",
             "extents", "size"]
MATERIAL_KEYS = ["color", "specular_color", "ka", "kd", "ks", "shininess"]
LIGHT_KEYS = ["type", "direction", "position", "exponent", "attenuation", "color", "intensity"]
CAMERA_KEYS = ["position", "target", "up", "fov_y", "width", "height", "near", "far", "viewer"]

GOOD_VALUES = {
    "path": st.sampled_from(PATHS), "primitive": st.sampled_from(["icosphere", "plane", "torus", "box", "cylinder",
                                                                   "uv_sphere", "cone"]),
    "normals": st.sampled_from(["file", "smooth", "flat", "auto"]),
    "subdivisions": st.integers(-1, 3), "count": st.one_of(st.integers(0, 6), st.lists(st.integers(0, 6), max_size=3)),
    "major_sections": st.integers(2, 8), "minor_sections": st.integers(2, 8), "sections": st.integers(2, 8),
    "type": st.sampled_from(["directional", "point", "spot", "area"]),
    "viewer": st.sampled_from(["infinite", "local", "near"]),
    "width": st.integers(-1, 80), "height": st.integers(-1, 80),
}
KEYS = {"mesh": MESH_KEYS, "material": MATERIAL_KEYS, "lights": LIGHT_KEYS, "camera": CAMERA_KEYS}

# Valid starting points; the fuzzer perturbs a few keys of them.
MESHES = [
    {"primitive": "icosphere", "subdivisions": 1}, {"primitive": "plane", "count": [2, 3]},
    {"primitive": "torus", "major_sections": 6, "minor_sections": 4}, {"primitive": "box"},
    {"primitive": "cylinder", "sections": 5}, {"primitive": "uv_sphere", "count": [4, 4]},
    {"path": "good.obj"}, {"path": "nonormals.obj", "normals": "smooth"}, {"path": "flat.obj", "normals": "flat"},
]
LIGHTS = [
    {"type": "directional", "direction": [0.0, -1.0, -1.0]},
    {"type": "point", "position": [2.0, 2.0, 2.0], "attenuation": [1.0, 0.1, 0.01]},
    {"type": "spot", "position": [0.0, 2.0, 2.0], "direction": [0.0, -1.0, -1.0], "exponent": 10.0},
]
MATERIAL = {"color": [1.0, 0.5, 0.2], "ka": 0.1, "kd": 0.7, "ks": 0.4, "shininess": 20.0}
CAMERA = {"position": [0.0, 0.5, 3.0], "width": 16, "height": 12, "fov_y": 50.0, "viewer": "local"}
DELETE = "<delete this key>"


def perturbed_value(key):
    return st.one_of(GOOD_VALUES.get(key, number), odd_numbers, odd_vec, value, st.just(DELETE))


odd_keys = st.one_of(st.sampled_from(["a\nb", "", " ", "\u00fc", "x.y", "[lights]", "\r"]), st.text(max_size=4))


mutation = st.sampled_from(sorted(KEYS)).flatmap(
    lambda section: st.one_of(st.sampled_from(KEYS[section]), st.sampled_from(KEYS[section]), odd_keys).flatmap(
        lambda key: st.tuples(st.just(section), st.just(key), perturbed_value(key), st.integers(0, 3))))


@st.composite
def documents(draw):
    doc = {"mesh": copy.deepcopy(draw(st.sampled_from(MESHES))),
           "lights": copy.deepcopy(draw(st.lists(st.sampled_from(LIGHTS), min_size=1, max_size=3))),
           "material": dict(MATERIAL), "camera": copy.deepcopy(CAMERA)}
    for section, key, v, i in draw(st.lists(mutation, max_size=3)):
        target = doc[section][i % len(doc[section])] if section == "lights" else doc[section]
        if v == DELETE:
            target.pop(key, None)
        else:
            target[key] = v
    for section in draw(st.sets(st.sampled_from(["material", "camera", "lights"]), max_size=1)):
        del doc[section]                   # optional tables absent; no lights is an error
    if draw(st.sampled_from([False] * 15 + [True])):   # now and then an unknown top-level key
        doc[draw(odd_keys)] = draw(value)
    return doc


@settings(settings.get_profile("fuzz"), max_examples=1000)
@given(doc=documents())
def test_random_scene_documents_give_a_scene_or_a_one_line_error(folder, doc):
    load(tomli_w.dumps(doc), folder)


def test_the_fuzzers_reach_valid_scenes_too(folder):
    # the strategy's own documents are not all rejections (nor all accepted): a
    # fuzzer whose every output fails to load would test only the error paths
    outcomes = []

    @settings(settings.get_profile("fuzz"), max_examples=200)
    @given(doc=documents())
    def sample(doc):
        outcomes.append(load(tomli_w.dumps(doc), folder) is not None)

    sample()
    assert len(outcomes) >= 200
    assert 0.1 * len(outcomes) < sum(outcomes) < 0.9 * len(outcomes), f"{sum(outcomes)} of {len(outcomes)} loaded"
    # and a well-formed document still loads
    doc = {"mesh": {"primitive": "icosphere", "subdivisions": 1},
           "lights": [{"type": "spot", "position": [1.0, 1.0, 1.0], "direction": [-1.0, -1.0, -1.0]}],
           "camera": {"width": 16, "height": 12, "viewer": "local"}}
    assert load(tomli_w.dumps(doc), folder) is not None
    assert load('[mesh]\npath = "good.obj"\n[[lights]]\ntype = "directional"\ndirection = [0, 0, -1]\n',
                folder) is not None
