"""Scene + method -> the feature set that decides what a program contains.

The feature set is a dict of preprocessor defines; it is also the program
cache key. Only what the scene calls for is switched on: no spot code without
a spot light, no specular code when ks = 0, no view vector for an infinite
viewer's diffuse-only scene, no vector mode where no vector is interpolated.
"""

from __future__ import annotations

from dataclasses import dataclass

from . import methods as M
from .errors import InputError

# Light counts compiled into the "uber" program (every feature in, switched by uniforms).
UBER_LIGHTS = {"directional": 4, "point": 2, "spot": 2}


@dataclass(frozen=True)
class Options:
    method: str = "phong"
    vectors: str | None = None      # None: the method's default
    highlight: str = "phong"
    guards: bool = True             # False: UNGUARDED formulas (stress demonstration only)

    def resolved_vectors(self) -> str:
        return self.vectors or M.get(self.method).default_vectors

    def validate(self) -> "Options":
        M.get(self.method)
        if self.vectors is not None and self.vectors not in M.VECTOR_MODES:
            raise InputError("--vectors", f"unknown mode {self.vectors!r} (expected {', '.join(M.VECTOR_MODES)})")
        if self.highlight not in M.HIGHLIGHTS:
            raise InputError("--highlight", f"unknown highlight {self.highlight!r} (expected phong, blinn)")
        return self


def light_counts(lights) -> dict:
    counts = {"directional": 0, "point": 0, "spot": 0}
    for light in lights:
        counts[light.type] += 1
    return counts


def features(scene, options: Options, uber: bool = False) -> dict:
    """Preprocessor defines for this scene and method (integers, 0 = off)."""
    method = options.method
    counts = UBER_LIGHTS if uber else light_counts(scene.lights)
    specular = uber or scene.material.ks > 0
    atten = uber or any(l.attenuation is not None for l in scene.lights)
    local = uber or scene.camera.viewer == "local"

    per_vertex = method in ("gouraud", "hybrid")
    frag_diffuse = not per_vertex
    frag_specular = specular and method != "gouraud"
    frag_lighting = frag_diffuse or frag_specular
    frag_local = local and frag_specular
    positional = counts["point"] + counts["spot"] > 0
    interpolated_vectors = frag_lighting and (positional or frag_local)
    vectors = options.resolved_vectors() if interpolated_vectors else "exact"

    d = {
        f"METHOD_{method.upper()}": 1,
        "NUM_DIR_LIGHTS": counts["directional"],
        "NUM_POINT_LIGHTS": counts["point"],
        "NUM_SPOT_LIGHTS": counts["spot"],
        "USE_SPECULAR": int(specular),
        "USE_ATTENUATION": int(atten),
        "LOCAL_VIEWER": int(local),
        "HIGHLIGHT_BLINN": int(specular and options.highlight == "blinn"),
        "VECTORS_REFLECT": int(vectors != "exact"),
        "VECTORS_LITERAL": int(vectors == "reflect-literal"),
        "VERTEX_DIFFUSE": int(per_vertex),
        "VERTEX_SPECULAR": int(method == "gouraud" and specular),
        "VERTEX_LIGHTING": int(per_vertex),
        "FRAGMENT_DIFFUSE": int(frag_diffuse),
        "FRAGMENT_SPECULAR": int(frag_specular),
        "FRAGMENT_LIGHTING": int(frag_lighting),
        "FRAGMENT_LOCAL_VIEWER": int(frag_local),
        "NEEDS_N": int(frag_lighting and method != "reflection"),
        "PER_TRIANGLE_SCALE": int(vectors != "exact"),
        "UBER": int(uber),
    }
    if not options.guards:
        d["UNGUARDED"] = 1   # glsl/common/guards.glsl; absent by default, so default keys stay as they are
    return d


def key(defines: dict) -> tuple:
    return tuple(sorted(defines.items()))
