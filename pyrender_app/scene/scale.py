"""Scale invariance: a scene far from unit size is rescaled by a power of two.

Shading depends on directions only (attenuation aside), but the shaders'
guard floors (against a zero-length vector) are absolute: at a scene size of
1e-7 they are no longer small against the vectors they guard. Multiplying every
length (mesh, camera, light positions, near, far) by 2^k is exact in floating
point, and c1, c2 of the attenuation take 2^-k and 2^-2k so c0 + c1 d + c2 d^2
is unchanged; the picture is then the one of the same scene at unit size.
Scenes within 2^+-SCALE_FREE_OCTAVES of unit size are left exactly as they are.
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np

from .camera import ORTHOGRAPHIC
from ..constants import SCALE_FREE_OCTAVES
from ..errors import InputError


def scene_extent(mesh) -> float:
    lo, hi = mesh.positions.min(axis=0), mesh.positions.max(axis=0)
    return float(np.linalg.norm(hi - lo))


def unit_factor(scene) -> float:
    """The power of two unit_scaled multiplies every length by (1.0: left as it is)."""
    extent = scene_extent(scene.mesh)
    if extent <= 0 or not math.isfinite(extent):
        return 1.0
    k = -round(math.log2(extent))
    return 1.0 if abs(k) <= SCALE_FREE_OCTAVES else math.ldexp(1.0, k)


def unit_scaled(scene, like=None):
    """The scene rescaled by a power of two to extent ~1, or itself when near unit size.
    like: the rescaled copy of an earlier scene with the same objects (its camera or lights
    moved: the viewer): its meshes are taken again, so a moving camera uploads no new mesh."""
    s = unit_factor(scene) if like is None else like.scale_factor
    if s == 1.0:
        return scene
    vec = lambda v: tuple(float(x) * s for x in v)  # noqa: E731
    cam = scene.camera

    def light(l):
        changes = {}
        if getattr(l, "position", None) is not None:
            changes["position"] = vec(l.position)
        if getattr(l, "attenuation", None) is not None:
            c0, c1, c2 = l.attenuation
            changes["attenuation"] = (c0, c1 / s, c2 / (s * s))
        return replace(l, **changes)

    try:
        camera = replace(cam, position=vec(cam.position), target=vec(cam.target), near=cam.near * s,
                         far=cam.far * s, ymag=cam.ymag * s if cam.projection == ORTHOGRAPHIC else cam.ymag)
        lights = tuple(light(l) for l in scene.lights)
    except InputError:   # the rescale's own numbers mean nothing to the user: name theirs
        raise InputError(scene.path, f"[mesh]: the mesh is {scene_extent(scene.mesh):.3g} across, and the camera "
                                     f"at {tuple(cam.position)} (or a light) is too far from it for float32 once "
                                     f"the scene is rescaled to a mesh of size ~1 (by {s:g}); bring the camera "
                                     f"and lights nearer, or make the mesh larger ([mesh].scale)") from None
    if like is not None:
        return replace(like.scene, camera=camera, lights=lights, path=scene.path)
    if scene.objects.one:
        return replace(scene, mesh=scene.mesh.scaled(s), camera=camera, lights=lights)
    def placed(o):   # the pose's translation is a length; its 3x3 part scales nothing
        pose = None if o.pose is None else tuple((*row[:3], row[3] * s) if i < 3 else row for i, row in enumerate(o.pose))
        return replace(o, mesh=o.mesh.scaled(s), pose=pose)

    objects = tuple(placed(o) for o in scene.objects)
    return replace(scene, objects=objects, mesh=None, camera=camera, lights=lights)


class Scaled:
    """A rescaled scene with its power of two, for unit_scaled(..., like=)."""

    def __init__(self, scene, scale_factor: float) -> None:
        self.scene, self.scale_factor = scene, scale_factor
