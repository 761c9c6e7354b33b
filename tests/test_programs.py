"""A scene's program holds only what its features need, programs
are cached by their feature key, and the uber program (every feature compiled
in, switched by uniforms) renders the same image as the specialized one.

Two views of "holds": the preprocessed GLSL the driver is given
(shaders.sources(features(...)): the #if blocks are resolved in Python), and
the linked moderngl Program's active members (`name in prog`).
"""

from __future__ import annotations

import re

import moderngl
import numpy as np
import pytest

from helpers import load_toml, scene_toml
from pyrender_app.shading import methods as M
from pyrender_app.shading.options import Options
from pyrender_app.gl.program import describe
from pyrender_app.gl.renderer import Renderer
from pyrender_app.gl.shaders import ProgramCache, glsl_dir

DIR = '[[lights]]\ntype = "directional"\ndirection = [0.0, -1.0, -1.0]\n'
DIR2 = '[[lights]]\ntype = "directional"\ndirection = [1.0, 0.5, -1.0]\ncolor = [0.2, 0.4, 1.0]\n'
POINT = '[[lights]]\ntype = "point"\nposition = [1.5, 1.0, 2.0]\n'
POINT_ATT = POINT + 'attenuation = [1.0, 0.1, 0.05]\n'
SPOT_ATT = ('[[lights]]\ntype = "spot"\nposition = [0.0, 1.5, 2.0]\ndirection = [0.0, -1.0, -1.2]\n'
            'exponent = 4.0\nattenuation = [1.0, 0.2, 0.02]\n')

SPOT_NAMES = ("u_spot_pos", "u_spot_S", "u_spot_exponent", "u_spot_radiance", "u_spot_atten", "v_spot_FP")
POINT_NAMES = ("u_point_pos", "u_point_radiance", "u_point_atten", "v_point_FP")
ATTEN_NAMES = ("u_point_atten", "u_spot_atten", "attenuation")
SPECULAR_NAMES = ("u_ks", "u_shininess", "u_specular_color", "surface_highlight", "eq09_reflect_dot")
UBER_NAMES = ("u_dir_count", "u_point_count", "u_spot_count", "u_specular_on", "u_atten_on",
              "u_local_viewer_on")


def scene_text(lights, material="", camera="", mesh='primitive = "icosphere"\nsubdivisions = 1'):
    return scene_toml(mesh, lights, material, f"width = 32\nheight = 24\n{camera}")


@pytest.fixture
def scene(tmp_path):
    count = iter(range(1000))
    return lambda *a, **kw: load_toml(tmp_path, scene_text(*a, **kw), f"s{next(count)}.toml")


def glsl(scene, method="phong", uber=False, **kw):
    """(vertex, fragment) source as the driver receives it."""
    return describe(scene, Options(method, uber=uber, **kw)).sources()


def mentions(src: str, name: str) -> bool:
    """name appears in the code (comments stripped)."""
    code = re.sub(r"//[^\n]*", "", src)
    return re.search(rf"\b{re.escape(name)}\b", code) is not None


def program(ctx, scene, method="phong", uber=False, **kw):
    return Renderer(ctx).program(scene, Options(method, uber=uber, **kw))


def assert_absent(ctx, scene, method, names, uber=False):
    vs, fs = glsl(scene, method, uber)
    prog = program(ctx, scene, method, uber)
    for name in names:
        assert not mentions(vs, name) and not mentions(fs, name), f"{method}: {name} is in the source"
        assert name not in prog, f"{method}: {name} is in the program"


def assert_uniform(prog, name):
    assert name in prog and isinstance(prog[name], moderngl.Uniform), name


# --- what each feature set compiles in ---------------------------------------------

@pytest.mark.parametrize("method", ["phong", "gouraud"])
def test_directional_only_has_no_positional_light_code(ctx, scene, method):
    s = scene(DIR + DIR2, camera='viewer = "infinite"')
    assert_absent(ctx, s, method, SPOT_NAMES + POINT_NAMES + ATTEN_NAMES
                  + ("v_EP", "u_centroids", "point_sample", "spot_sample", "eq35_light_vector") + UBER_NAMES)
    prog = program(ctx, s, method)
    assert_uniform(prog, "u_dir_L")
    assert_uniform(prog, "u_dir_radiance")
    assert prog["u_dir_L"].array_length == 2  # one slot per light, no padding
    assert isinstance(prog["a_normal"], moderngl.Attribute)


@pytest.mark.parametrize("method", ["phong", "gouraud"])
def test_spot_only_has_no_point_or_directional_code(ctx, scene, method):
    s = scene(SPOT_ATT)
    assert_absent(ctx, s, method, POINT_NAMES + ("u_dir_L", "u_dir_radiance", "point_sample"))
    prog = program(ctx, s, method)
    for name in ("u_spot_pos", "u_spot_S", "u_spot_exponent", "u_spot_radiance", "u_spot_atten"):
        assert_uniform(prog, name)
    vs, fs = glsl(s, method)
    # phong interpolates F - P; gouraud lights the vertices and passes only a colour
    assert mentions(fs, "v_spot_FP") == (method == "phong")


@pytest.mark.parametrize("method", ["phong", "gouraud"])
def test_point_without_attenuation_has_no_attenuation_or_spot_code(ctx, scene, method):
    s = scene(POINT)
    assert_absent(ctx, s, method, SPOT_NAMES + ATTEN_NAMES + ("u_dir_L",))
    assert_uniform(program(ctx, s, method), "u_point_pos")
    with_att = program(ctx, scene(POINT_ATT), method)
    assert_uniform(with_att, "u_point_atten")


@pytest.mark.parametrize("method", ["phong", "gouraud"])
def test_no_specular_code_when_ks_is_zero(ctx, scene, method):
    s = scene(DIR + POINT_ATT, material="ks = 0.0", camera='viewer = "local"')
    # diffuse needs no view vector, so a local viewer adds nothing either
    assert_absent(ctx, s, method, SPECULAR_NAMES + ("u_view_dir", "v_EP", "pow01(surface_highlight"))
    shiny = program(ctx, scene(DIR + POINT_ATT, camera='viewer = "local"'), method)
    for name in ("u_ks", "u_shininess", "u_specular_color"):
        assert_uniform(shiny, name)


def test_infinite_viewer_has_no_view_varying(ctx, scene):
    s = scene(POINT_ATT, camera='viewer = "infinite"')
    assert_absent(ctx, s, "phong", ("v_EP",))
    assert_uniform(program(ctx, s, "phong"), "u_view_dir")  # V is the constant normalize(E - T)
    vs, fs = glsl(scene(POINT_ATT, camera='viewer = "local"'), "phong")
    assert mentions(vs, "v_EP") and mentions(fs, "v_EP")


def test_gouraud_interpolates_only_a_colour(ctx, scene):
    s = scene(DIR + POINT_ATT + SPOT_ATT, camera='viewer = "local"')
    vs, fs = glsl(s, "gouraud")
    for name in ("v_N", "v_EP", "v_point_FP", "v_spot_FP", "v_H", "eq02_normalize"):
        assert not mentions(vs, name) and not mentions(fs, name), name
    assert mentions(vs, "v_color") and mentions(fs, "v_color")
    assert mentions(vs, "accumulate_lights") and not mentions(fs, "accumulate_lights")
    pvs, pfs = glsl(s, "phong")
    assert not mentions(pvs, "v_color") and not mentions(pfs, "v_color")
    assert mentions(pfs, "v_N") and mentions(pfs, "eq02_normalize") and mentions(pfs, "accumulate_lights")


def test_preprocessed_source_has_no_conditionals_left(scene):
    s = scene(DIR + POINT_ATT + SPOT_ATT, camera='viewer = "local"')
    for method in M.NAMES:
        for src in glsl(s, method) + glsl(s, method, uber=True):
            directives = {m.group(1) for m in re.finditer(r"^\s*#\s*(\w+)", src, re.M)}
            assert directives <= {"version", "define"}, (method, directives)


def test_uber_program_compiles_every_feature_in(ctx, scene):
    s = scene(DIR, material="ks = 0.0")
    prog = program(ctx, s, "phong", uber=True)
    for name in ("u_specular_on", "u_atten_on", "u_local_viewer_on", "u_point_count", "u_spot_count",
                 "u_ks", "u_spot_S", "u_point_atten"):
        assert_uniform(prog, name)
    assert prog["u_dir_L"].array_length > 1


# --- the cache ---------------------------------------------------------------------

def test_programs_are_cached_by_feature_key(ctx, scene):
    cache = ProgramCache(ctx)
    a = scene(DIR, material="color = [1.0, 0.0, 0.0]")
    # a different mesh, light direction, colour and camera: the same features
    b = scene(DIR2, material="color = [0.0, 1.0, 0.0]\nks = 0.9", camera="position = [0.0, 1.0, 4.0]",
              mesh='primitive = "torus"')
    r = Renderer(ctx, cache)
    p = r.program(a, Options("phong"))
    assert r.program(a, Options("phong")) is p
    assert r.program(b, Options("phong")) is p
    assert len(cache) == 1
    different = [
        r.program(a, Options("gouraud")),
        r.program(a, Options("phong", uber=True)),
        r.program(a, Options("phong", highlight="blinn")),
        r.program(scene(DIR, material="ks = 0.0"), Options("phong")),
        r.program(scene(DIR, camera='viewer = "local"'), Options("phong")),
        r.program(scene(DIR + DIR2), Options("phong")),
        r.program(scene(POINT), Options("phong")),
        r.program(scene(POINT_ATT), Options("phong")),
    ]
    assert len({id(x) for x in [p] + different}) == len(different) + 1
    assert len(cache) == len(different) + 1
    # and asking again builds nothing new
    assert r.program(a, Options("gouraud")) is different[0]
    assert len(cache) == len(different) + 1


# --- uber == specialized -----------------------------------------------------------

UBER_SCENES = {
    "dir-only diffuse": (DIR + DIR2, "ks = 0.0", ""),
    "dir-only shiny": (DIR, "", ""),
    "point+spot attenuated": (POINT_ATT + SPOT_ATT, "shininess = 12.0", ""),
    "local viewer": (DIR + POINT, "", 'viewer = "local"'),
    "ks = 0, local, attenuated": (POINT_ATT + SPOT_ATT, "ks = 0.0", 'viewer = "local"'),
}


@pytest.mark.parametrize("name", list(UBER_SCENES))
def test_uber_program_renders_the_specialized_image(ctx, tmp_path, name):
    lights, material, camera = UBER_SCENES[name]
    s = load_toml(tmp_path, f"""
[mesh]
primitive = "torus"
major_sections = 12
minor_sections = 8
minor_radius = 0.4
[material]
{material}
{lights}
[camera]
position = [0.0, -2.0, 2.5]
up = [0.0, 0.0, 1.0]
width = 96
height = 72
{camera}
""")
    r = Renderer(ctx)
    for method in M.NAMES:
        special = r.render(s, Options(method))
        uber = r.render(s, Options(method, uber=True))
        assert special[..., 3].sum() > 1000  # the torus is in view
        np.testing.assert_array_equal(uber[..., 3], special[..., 3])
        # Same formulas in the same order, so the images agree to float32 rounding:
        # the compiler may fuse a*b + c differently when the surrounding code (loops
        # with uniform bounds, uniform switches) differs; a few ulp of values <= ~2.
        err = np.abs(uber[..., :3] - special[..., :3]).max()
        assert err <= 1e-6, f"{method}: uber differs from specialized by {err:g}"


# --- the program description --------------------------------------------------------

def test_the_description_is_the_cache_key_and_the_uniforms_are_not(scene):
    a = scene(DIR, material="color = [1.0, 0.0, 0.0]")
    b = scene(DIR2, material="color = [0.0, 1.0, 0.0]")
    da, db = describe(a, Options("phong")), describe(b, Options("phong"))
    assert da.key == db.key                                        # same features: one program
    assert not np.array_equal(da.uniforms["u_color"], db.uniforms["u_color"])
    keys = {describe(a, Options(m)).key for m in M.NAMES}
    assert len(keys) == len(M.NAMES)                               # each method its own program
    assert describe(a, Options("phong", uber=True)).key != da.key
    assert describe(a, Options("phong", guards=False)).key != da.key


def test_every_registry_record_names_a_chunk_and_a_float64_surface():
    for m in M.METHODS:
        assert "gl" in m.engines, m.name
        if m.fragment_terms:
            chunk = glsl_dir() / m.glsl
            assert chunk.is_file(), m.glsl
            assert "surface_at_fragment" in chunk.read_text(), m.glsl
            assert callable(m.surface), m.name
        else:
            assert m.glsl is None and m.surface is None, m.name


def test_describe_means_one_thing_the_program_of_a_scene():
    # one name, one meaning: the text the scan-line engine and `methods` give are
    # scanline.engine.renderer_name and commands.methods.listing
    import ast

    from helpers import REPO

    found = {str(p.relative_to(REPO)): n for p in (REPO / "pyrender_app").rglob("*.py")
             for n in ast.walk(ast.parse(p.read_text())) if isinstance(n, ast.FunctionDef) and n.name == "describe"}
    assert list(found) == ["pyrender_app/gl/program.py"], found
    assert ast.unparse(found["pyrender_app/gl/program.py"].returns) == "Program"
