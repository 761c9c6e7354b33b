"""(scene, options) -> everything a program needs: its #defines, its method
chunk and its uniforms. The defines and chunk are the program cache key
(three.js's WebGLPrograms.getParameters is the model); the uniforms are set
at each draw. Pure: no GL, so tests and the API call it directly.

Only what the scene calls for is switched on: no spot code without a spot
light, no specular code when ks = 0, no view vector for an infinite viewer's
diffuse-only scene, no vector mode where no vector is interpolated. What the
method needs comes from its registry record (pyrender_app/methods.py).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from . import camera as cam_math
from .constants import UBER_LIGHTS
from .options import Options
from .shaders import sources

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
        return (self.vertex, self.fragment, tuple(sorted(self.defines.items())),
                tuple(sorted(self.chunks.items())))

    def sources(self) -> tuple:
        """(vertex source, fragment source) as handed to the driver."""
        return sources(self.defines, self.vertex, self.fragment, self.chunks)


def light_counts(lights) -> dict:
    counts = {"directional": 0, "point": 0, "spot": 0}
    for light in lights:
        counts[light.type] += 1
    return counts


def defines(scene, options: Options) -> tuple:
    """(defines, chunks) for this scene and options."""
    rec, uber = options.record, options.uber
    counts = UBER_LIGHTS if uber else light_counts(scene.lights)
    specular = uber or scene.material.ks > 0
    atten = uber or any(l.attenuation is not None for l in scene.lights)
    local = uber or scene.camera.viewer == "local"

    per_vertex = "vertex_lighting" in rec.needs
    frag_diffuse = "diffuse" in rec.fragment_terms
    frag_specular = specular and "specular" in rec.fragment_terms
    frag_lighting = frag_diffuse or frag_specular
    frag_local = local and frag_specular
    positional = counts["point"] + counts["spot"] > 0
    interpolated_vectors = frag_lighting and (positional or frag_local)
    vectors = options.resolved_vectors() if interpolated_vectors else "exact"

    d = {
        "NUM_DIR_LIGHTS": counts["directional"],
        "NUM_POINT_LIGHTS": counts["point"],
        "NUM_SPOT_LIGHTS": counts["spot"],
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
    chunks = {"METHOD_SURFACE": rec.glsl} if frag_lighting else {}
    return d, chunks


# --- uniforms -------------------------------------------------------------------

def light_uniforms(scene, uber: bool = False) -> dict:
    """Uniform name -> float32 array, padded to the compiled array length."""
    eye = np.asarray(scene.camera.position, np.float64)
    by_type = {t: [l for l in scene.lights if l.type == t] for t in ("directional", "point", "spot")}
    u = {}

    def put(name, rows, n, width):
        a = np.zeros((n, width), np.float64)
        if rows:
            a[: len(rows)] = np.asarray(rows, np.float64).reshape(len(rows), width)
        u[name] = a.astype("f4")

    for t, prefix in (("directional", "u_dir"), ("point", "u_point"), ("spot", "u_spot")):
        lights = by_type[t]
        n = UBER_LIGHTS[t] if uber else len(lights)
        if n == 0:
            continue
        put(f"{prefix}_radiance", [l.radiance for l in lights], n, 3)
        if t == "directional":
            put("u_dir_L", [l.toward_light for l in lights], n, 3)
        else:
            put(f"{prefix}_pos", [np.subtract(l.position, eye) for l in lights], n, 3)
            put(f"{prefix}_atten", [l.attenuation or (1.0, 0.0, 0.0) for l in lights], n, 3)
        if t == "spot":
            put("u_spot_S", [l.toward_light for l in lights], n, 3)
            put("u_spot_exponent", [[l.exponent] for l in lights], n, 1)
    if uber:
        u["u_dir_count"] = len(by_type["directional"])
        u["u_point_count"] = len(by_type["point"])
        u["u_spot_count"] = len(by_type["spot"])
        u["u_specular_on"] = scene.material.ks > 0
        u["u_atten_on"] = any(l.attenuation is not None for l in scene.lights)
        u["u_local_viewer_on"] = scene.camera.viewer == "local"
    return u


def camera_uniforms(scene) -> dict:
    c = scene.camera
    return {"u_view_proj": cam_math.view_projection(c).T.astype("f4"),  # column-major
            "u_view_dir": cam_math.view_direction(c).astype("f4")}


def scene_uniforms(scene, uber: bool = False) -> dict:
    m = scene.material
    u = camera_uniforms(scene)
    u.update({
        "u_color": np.asarray(m.color, "f4"),
        "u_specular_color": np.asarray(m.specular_color, "f4"),
        "u_ka": m.ka, "u_kd": m.kd, "u_ks": m.ks, "u_shininess": m.shininess,
    })
    u.update(light_uniforms(scene, uber))
    return u


def describe(scene, options: Options = Options()) -> Program:
    """Everything the shading program of (scene, options) needs."""
    d, chunks = defines(scene, options)
    return Program(d, chunks, scene_uniforms(scene, options.uber))


def gbuffer_program(scene) -> Program:
    """Triangle id and barycentrics: the visibility the float64 twin reads."""
    return Program({}, {}, {"u_view_proj": camera_uniforms(scene)["u_view_proj"]},
                   "gbuffer.vert", "gbuffer.frag")
