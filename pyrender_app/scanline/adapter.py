"""Scene -> plain numpy arrays: the engine's one point of contact with scene objects.

Everything the scan-line engine needs from a Scene (mesh, material, camera,
lights) is read here and nowhere else, so a change to the scene classes
(typed lights, say) touches only this function.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..scene import camera as cam_math
from ..scene.depth import fitted_camera
from ..shading.vertex import Lights, light_arrays

# why a method with only the constant-L recurrence is refused on a scene (constant_vectors is False)
CONSTANT_L_ONLY = ("runs the paper's constant-L recurrences only: it needs directional lights "
                   "and an infinite viewer (or ks = 0)")


@dataclass(frozen=True)
class SceneArrays:
    positions: np.ndarray     # (V, 3) P, float64, the mesh's own (corners() makes P - E of a few)
    eye: np.ndarray           # E
    normals: np.ndarray       # (V, 3) unit
    faces: np.ndarray         # (F, 3)
    mesh: object              # the scene's mesh: n of the triangles drawn, from mesh.face_normals(faces)
    view_proj: np.ndarray     # (4, 4) of camera-relative positions
    view_dir: np.ndarray      # v = normalize(E - T)
    width: int
    height: int
    local_viewer: bool
    color: np.ndarray           # (M, 3) per material (a scene's objects may have several)
    specular_color: np.ndarray  # (M, 3)
    ka: np.ndarray              # (M,)
    kd: np.ndarray
    ks: np.ndarray
    shininess: np.ndarray
    face_material: np.ndarray   # (F,) each triangle's material
    albedo: "np.ndarray | None"  # (V, 3) C per vertex (vertex colours), or None
    lights: Lights

    def corners(self, faces: np.ndarray) -> np.ndarray:
        """(T, 3, 3) P - E at the corners of faces (T, 3): camera-relative, formed per piece
        (a whole copy of the mesh's vertices would be 86 MB at 3.6M)."""
        return self.positions[faces] - self.eye


def constant_vectors(scene) -> bool:
    """L and V the same at every pixel (directional lights; an infinite viewer or no
    highlight): the case where the paper's dot products are polynomials in x."""
    return not any(l.positional for l in scene.lights) and (scene.camera.viewer != "local"
                                                             or all(m.ks <= 0 for m in scene.materials))


def scene_arrays(scene, strict: bool = True) -> SceneArrays:
    mesh, cam, ms = scene.mesh, scene.camera, scene.materials
    eye = np.asarray(cam.position, np.float64)
    return SceneArrays(
        positions=np.asarray(mesh.positions, np.float64),
        eye=eye,
        normals=np.asarray(mesh.normals, np.float64),
        faces=np.asarray(mesh.faces, np.int64),
        mesh=mesh,   # n only for the triangles drawn: a whole (F, 3, 3) corner array at 5M is 360 MB
        # the GL engine's camera: near/far fitted to the mesh (a mesh outside them: exit 2;
        # strict=False, the viewer's moving camera: the camera's own, as the GL viewer draws)
        view_proj=cam_math.view_projection(fitted_camera(scene, strict)),
        view_dir=cam_math.view_direction(cam),
        width=int(cam.width), height=int(cam.height),
        local_viewer=cam.viewer == "local",
        color=np.asarray([m.color for m in ms], np.float64),
        specular_color=np.asarray([m.specular_color for m in ms], np.float64),
        **{k: np.asarray([getattr(m, k) for m in ms], np.float64) for k in ("ka", "kd", "ks", "shininess")},
        face_material=scene.face_material().astype(np.int64),
        albedo=scene.vertex_albedo(),
        lights=light_arrays(scene, eye),
    )
