"""Near and far fitted to the mesh, so a 24-bit depth buffer resolves the surface.

A depth d = f/(f-n) (1 - n/z) keeps 1 - d ~ n/z: with near = 1e-8 (or a scene
1e6 away with near = 0.01) every depth rounds to 1.0 and the depth test
rejects every fragment. The mesh's view depths bound where a surface can be,
so near is raised to DEPTH_FIT_NEAR of the closest vertex depth (when no vertex
lies nearer than near, no triangle crosses it) and far lowered to just past the
farthest. Nothing visible is clipped: x, y and w in clip space do not depend on
near and far, so coverage is unchanged; only depth precision improves. What
still cannot be resolved, or lies wholly outside [near, far], is refused.
"""

from __future__ import annotations

import math
import weakref
from dataclasses import replace

import numpy as np

from .camera import ORTHOGRAPHIC
from ..constants import DEPTH_BITS, DEPTH_FIT_MARGIN, DEPTH_FIT_NEAR
from ..errors import InputError


_last = []   # [((weakref to the mesh, pose), (zmin, zmax))]: the poses asked last, newest first
POSES_KEPT = 2   # the scene as written (the engine's check) and as drawn (rescaled, the renderer's)


def _view_depths(mesh, cam) -> tuple:
    """(closest, farthest) vertex depth along the view direction. Every draw, the G-buffer
    and the renderer's upload ask for the same pose, so the last one is kept (mesh arrays
    are read-only: the same mesh object has the same vertices); only weakly, so a mesh
    the caller let go of is freed (2M triangles: ~150 MB)."""
    pose = (tuple(cam.position), tuple(cam.target))
    for key, depths in _last:
        if key[0]() is mesh and key[1] == pose:
            return depths
    eye = np.asarray(cam.position, np.float64)
    forward = np.subtract(cam.target, eye).astype(np.float64)
    forward /= np.linalg.norm(forward)
    z = (mesh.positions - eye) @ forward
    _last[:] = [((weakref.ref(mesh), pose), (float(z.min()), float(z.max())))] + _last[:POSES_KEPT - 1]
    return _last[0][1]


def _rounded_up(x: float) -> str:
    """x to 3 significant digits, rounded up: advice followed to the letter must pass the check."""
    text = f"{x:.3g}"
    while float(text) < x:
        text = f"{float(text) + 10.0 ** (math.floor(math.log10(x)) - 2):.3g}"
    return text


_fitted = []   # [((weakref to the mesh, the camera, strict), fitted camera)]: the last few, newest first
FITS_KEPT = 4  # the scene as written and as drawn, each strict (the checks) and not (the projection)


def fitted_camera(scene, strict: bool = True):
    """The scene's camera with near/far narrowed to its mesh (a dataclass copy).

    strict=False (each frame of the viewer, whose camera moves): what cannot be
    fitted keeps the camera's own near and far instead of raising. A render loop asks
    for the same (mesh, camera) several times a call: the copy (whose checks cost ~0.2 ms)
    is made once and kept (meshes and cameras are immutable)."""
    for (mesh, cam, s), out in _fitted:
        if cam is scene.camera and s == strict and mesh() is scene.mesh:
            return out
    out = _fit(scene, strict)
    _fitted[:] = [((weakref.ref(scene.mesh), scene.camera, strict), out)] + _fitted[:FITS_KEPT - 1]
    return out


def _fit(scene, strict: bool):
    cam = scene.camera
    zmin, zmax = _view_depths(scene.mesh, cam)
    if zmax <= cam.near or zmin >= cam.far:
        if not strict:
            return cam
        raise InputError(scene.path, f"[camera]: the mesh lies at view depths [{zmin:.3g}, {zmax:.3g}], "
                                     f"outside near = {cam.near:g} .. far = {cam.far:g}: nothing would be drawn")
    near = max(cam.near, DEPTH_FIT_NEAR * zmin) if zmin > cam.near else cam.near
    far = min(cam.far, zmax * (1.0 + DEPTH_FIT_MARGIN))
    # the farthest surface point must keep a few of the buffer's bits: 1 - d ~ near / z
    # (perspective; an orthographic depth is linear in z and has no such loss)
    if near / min(zmax, far) < 2.0 ** -(DEPTH_BITS - 4) and strict and cam.projection != ORTHOGRAPHIC:
        raise InputError(scene.path, f"[camera].near: {cam.near:g} is too small for a {DEPTH_BITS}-bit depth "
                                     f"buffer to resolve a mesh reaching depth {min(zmax, far):.3g} "
                                     f"(the mesh crosses near, so near cannot be fitted); raise near to at "
                                     f"least {_rounded_up(min(zmax, far) * 2.0 ** -(DEPTH_BITS - 4))}")
    return replace(cam, near=near, far=far)
