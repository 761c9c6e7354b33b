"""(scene, options) -> everything a program needs: its #defines, its method
chunk and its uniforms. The defines and chunk are the program cache key
(three.js's WebGLPrograms.getParameters is the model); the uniforms are set
at each draw. Pure: no GL, so tests and the API call it directly.

Only what the scene calls for is switched on: no spot code without a spot
light, no specular code when ks = 0, no view vector for an infinite viewer's
diffuse-only scene, no vector mode where no vector is interpolated. What the
method needs comes from its registry record (pyrender_app/shading/methods.py).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..scene import camera as cam_math
from ..constants import DEPTH_SCALE_MIN, UBER_DIRECTIONAL_LIGHTS, UBER_POINT_LIGHTS, UBER_SPOT_LIGHTS
from ..scene.depth import fitted_camera
from ..shading.options import Options
from ..scene.scene import DirectionalLight, PointLight, SpotLight
from .shaders import program_key, sources

MAIN_VERTEX, MAIN_FRAGMENT = "main.vert", "main.frag"


@dataclass(frozen=True)
class Program:
    defines: dict            # preprocessor defines (integers, 0 = off)
    chunks: dict             # `#include NAME` -> GLSL file (the method's chunk)
    uniforms: dict           # uniform name -> value (float32 arrays padded to the compiled length)
    vertex: str = MAIN_VERTEX
    fragment: str = MAIN_FRAGMENT

    @property
    def key(self) -> tuple:
        """The program cache key: what the sources depend on (never the uniforms)."""
        return program_key(self.defines, self.vertex, self.fragment, self.chunks)

    def sources(self) -> tuple:
        """(vertex source, fragment source) as handed to the driver."""
        return sources(self.defines, self.vertex, self.fragment, self.chunks)


@dataclass(frozen=True)
class IdTarget:
    """One format of the ids target. The fragment writes (index + 1) / scale (glsl/main.frag): a
    unorm target stores round(f * scale), index + 1 exactly, a float one index + 1 itself (exact
    to 2^24); 0, the clear, where nothing is drawn. Read into an array of `array`, turned into the
    int32 ids in one pass (renderer.read_frame). Smaller is faster on llvmpipe: every attachment
    is cleared and stored per tile (docs/benchmarks.md: depth and ids)."""
    dtype: str      # moderngl's dtype of the renderbuffer and of its readback
    array: str      # numpy's dtype of the array read into
    scale: int      # ID_SCALE: the unorm's largest value, 1 for float
    objects: int    # the most objects it holds: every index + 1 exact


ID_TARGETS = (IdTarget("f1", "u1", 255, 255),                    # R8
              IdTarget("nu2", "u2", 65535, 65535),               # R16
              IdTarget("f4", "f4", 1, 1 << 24))                  # R32F


def id_target(scene) -> IdTarget:
    """The smallest ids target holding every object index of the scene (constants.MAX_OBJECTS
    keeps them within R32F's)."""
    return next(t for t in ID_TARGETS if len(scene.objects) <= t.objects)


@dataclass(frozen=True)
class LightLayout:
    """How one light class reaches GLSL: its count define, uniform arrays and uber size."""
    count_define: str
    count_uniform: str
    uber_count: int
    uniforms: tuple          # (uniform name, row width, row(light, eye) -> numbers)


def _radiance(light, eye):
    return light.radiance


def _position(light, eye):
    return np.subtract(light.position, eye)      # F - E: camera-relative, as the mesh


def _atten(light, eye):
    return light.attenuation or (1.0, 0.0, 0.0)  # (1, 0, 0): no attenuation


def _toward(light, eye):
    return light.toward_light


def _exponent(light, eye):
    return [light.exponent]


LIGHT_LAYOUTS = {
    DirectionalLight: LightLayout("NUM_DIR_LIGHTS", "u_dir_count", UBER_DIRECTIONAL_LIGHTS,
                                  (("u_dir_radiance", 3, _radiance), ("u_dir_L", 3, _toward))),
    PointLight: LightLayout("NUM_POINT_LIGHTS", "u_point_count", UBER_POINT_LIGHTS,
                            (("u_point_radiance", 3, _radiance), ("u_point_pos", 3, _position),
                             ("u_point_atten", 3, _atten))),
    SpotLight: LightLayout("NUM_SPOT_LIGHTS", "u_spot_count", UBER_SPOT_LIGHTS,
                           (("u_spot_radiance", 3, _radiance), ("u_spot_pos", 3, _position),
                            ("u_spot_atten", 3, _atten), ("u_spot_S", 3, _toward),
                            ("u_spot_exponent", 1, _exponent))),
}


def _by_class(lights) -> dict:
    return {cls: [l for l in lights if type(l) is cls] for cls in LIGHT_LAYOUTS}


def defines(scene, options: Options, depth: bool = False, ids: bool = False) -> tuple:
    """(defines, chunks) for this scene and options; depth: the draw also writes each pixel's
    view-axis distance (in the colour's alpha), ids: its object index (a second output): glsl/main.frag."""
    rec, uber = options.record, options.uber
    by_class = _by_class(scene.lights)
    counts = {cls: (lay.uber_count if uber else len(by_class[cls])) for cls, lay in LIGHT_LAYOUTS.items()}
    specular = uber or any(m.ks > 0 for m in scene.materials)
    atten = uber or any(getattr(l, "attenuation", None) is not None for l in scene.lights)
    local = uber or scene.camera.viewer == "local"

    per_vertex = "vertex_lighting" in rec.needs
    frag_diffuse = "diffuse" in rec.fragment_terms
    frag_specular = specular and "specular" in rec.fragment_terms
    frag_lighting = frag_diffuse or frag_specular
    frag_local = local and frag_specular
    positional = any(counts[cls] for cls in LIGHT_LAYOUTS if cls.positional)
    interpolated_vectors = frag_lighting and (positional or frag_local)
    vectors = options.resolved_vectors() if interpolated_vectors else "exact"

    d = {
        **{lay.count_define: counts[cls] for cls, lay in LIGHT_LAYOUTS.items()},
        "USE_SPECULAR": int(specular),
        "USE_ATTENUATION": int(atten),
        "LOCAL_VIEWER": int(local),
        "HIGHLIGHT_BLINN": int(specular and options.highlight == "blinn"),
        "VECTORS_REFLECT": int(vectors != "exact"),
        "VECTORS_LITERAL": int(vectors == "reflect-literal"),
        "VERTEX_SPECULAR": int(specular and "specular" in rec.vertex_terms),
        "VERTEX_LIGHTING": int(per_vertex),
        "FRAGMENT_DIFFUSE": int(frag_diffuse),
        "FRAGMENT_SPECULAR": int(frag_specular),
        "FRAGMENT_LIGHTING": int(frag_lighting),
        "FRAGMENT_LOCAL_VIEWER": int(frag_local),
        "NEEDS_N": int(frag_lighting and "N" in rec.needs),
        "NEEDS_H": int("H" in rec.needs),
        "UBER": int(uber),
    }
    if not options.guards:
        d["UNGUARDED"] = 1   # glsl/common/guards.glsl; absent by default, so default keys stay as they are
    if len(scene.materials) > 1:
        d["MATERIAL_TABLE"] = 1   # objects of several materials: a row per vertex (glsl/common/uniforms.glsl)
    if scene.mesh.colors is not None:
        d["VERTEX_ALBEDO"] = 1    # vertex colours: C per vertex
    if scene.has_texture():
        d["TEXTURE"] = 1          # a base-colour texture (glsl/common/texture.glsl); absent: the program as before
    # depth and ids from the same draw; absent otherwise (the same keys as before)
    if depth:
        d["DEPTH_OUTPUT"] = 1
    if ids:
        d["ID_OUTPUT"] = 1
        d["ID_SCALE"] = id_target(scene).scale   # the target's format (its own program and target)
        if len(scene.objects) > 1:
            d["OBJECT_IDS"] = 1   # an object index per vertex; one object is 0 everywhere
    chunks = {"METHOD_SURFACE": rec.glsl} if frag_lighting else {}
    return d, chunks


# --- uniforms -------------------------------------------------------------------

def light_uniforms(scene, uber: bool = False) -> dict:
    """Uniform name -> float32 array, padded to the compiled array length."""
    eye = np.asarray(scene.camera.position, np.float64)
    u = {}
    for cls, lights in _by_class(scene.lights).items():
        lay = LIGHT_LAYOUTS[cls]
        n = lay.uber_count if uber else len(lights)
        if n == 0:
            continue
        for name, width, row in lay.uniforms:
            rows = [row(l, eye) for l in lights]
            a = np.zeros((n, width), np.float64)
            if rows:
                a[: len(rows)] = np.asarray(rows, np.float64).reshape(len(rows), width)
            u[name] = a.astype("f4")
    if uber:
        for cls, lights in _by_class(scene.lights).items():
            u[LIGHT_LAYOUTS[cls].count_uniform] = len(lights)
        u["u_specular_on"] = any(m.ks > 0 for m in scene.materials)
        u["u_atten_on"] = any(getattr(l, "attenuation", None) is not None for l in scene.lights)
        u["u_local_viewer_on"] = scene.camera.viewer == "local"
    return u


# The GL engine draws the image mirrored in y (NDC y -> -y, front faces then clockwise in GL's
# window coordinates): GL's row 0, the first a readback returns, is then the image's top row,
# and the pixel centres sampled are the same (row j at NDC y = 1 - 2 (j + 0.5) / height).
ROWS_TOP_FIRST = np.diag([1.0, -1.0, 1.0, 1.0])


def camera_uniforms(scene) -> dict:
    c = scene.camera
    # near/far fitted to the mesh (pyrender_app/scene/depth.py): the depth buffer resolves what is drawn
    fitted = fitted_camera(scene, strict=False)
    view_proj = ROWS_TOP_FIRST @ cam_math.view_projection(fitted)
    return {"u_view_proj": view_proj.T.astype("f4"),
            "u_view_dir": cam_math.view_direction(c).astype("f4"),
            "u_forward": (-cam_math.view_direction(c)).astype("f4"),
            "u_depth_scale": depth_scale(fitted.near)}


def depth_scale(near: float) -> float:
    """The power of two s <= near / 2 that DEPTH_OUTPUT's alpha s / d carries (glsl/main.frag):
    every drawn d >= near makes it <= 1/2, so ceil gives the coverage back, and s / (s / d)
    is 1 / (1 / d) to the bit (a power of two scales without rounding). At least
    DEPTH_SCALE_MIN: s / d stays a normal float32 (no flush to 0) for every far <= MAX_DEPTH."""
    return max(math.ldexp(1.0, math.floor(math.log2(near)) - 1), DEPTH_SCALE_MIN)


def material_table(scene) -> np.ndarray:
    """float32 (M, 3, 4): per material (C, ka), (C_s, kd), (ks, n, 0, 0), the rows u_materials holds."""
    return np.asarray([[(*m.color, m.ka), (*m.specular_color, m.kd), (m.ks, m.shininess, 0.0, 0.0)]
                       for m in scene.materials], "f4")


def scene_uniforms(scene, uber: bool = False) -> dict:
    u = camera_uniforms(scene)
    if len(scene.materials) == 1:   # else the material table (Renderer binds it)
        m = scene.materials[0]
        u.update({
            "u_color": np.asarray(m.color, "f4"),
            "u_specular_color": np.asarray(m.specular_color, "f4"),
            "u_ka": m.ka, "u_kd": m.kd, "u_ks": m.ks, "u_shininess": m.shininess,
        })
    u.update(light_uniforms(scene, uber))
    return u


def describe(scene, options: Options = Options(), depth: bool = False, ids: bool = False) -> Program:
    """Everything the shading program of (scene, options) needs (with depth, ids: writing them too)."""
    d, chunks = defines(scene, options, depth, ids)
    return Program(d, chunks, scene_uniforms(scene, options.uber))


def gbuffer_program(scene) -> Program:
    """Triangle id and barycentrics: the visibility the float64 twin reads."""
    return Program({}, {}, {"u_view_proj": camera_uniforms(scene)["u_view_proj"]},
                   "gbuffer.vert", "gbuffer.frag")
