"""Look-at and perspective or orthographic projection (as gluLookAt /
gluPerspective / glOrtho), or a pinhole camera's intrinsics (as pyrender's
IntrinsicsCamera) and a camera-to-world pose, in float64.

Shading happens in camera-relative world coordinates: every position is
stored as P - E (computed in float64, then rounded to float32). A mesh far from
the origin (translated by 1e5, say) then keeps its precision near the eye,
and F - P and E - P do not cancel catastrophically in float32.
"""

from __future__ import annotations

import math

import numpy as np

from ..constants import FLOAT64_TINY, FRAME_MARGIN, ORTHO_FRAME_DISTANCE, POSE_TOLERANCE


def look_at_rotation(position, target, up) -> np.ndarray:
    """3x3 rotation of gluLookAt: rows are right, up, -forward."""
    f = np.subtract(target, position).astype(np.float64)
    f /= np.linalg.norm(f)
    s = np.cross(f, up)
    s /= np.linalg.norm(s)
    u = np.cross(s, f)
    return np.array([s, u, -f])


def pose_problem(m) -> "str | None":
    """What keeps a 4x4 camera-to-world matrix from being a rigid transform (None: rigid):
    last row (0, 0, 0, 1), rotation columns orthonormal, determinant +1 (no mirror)."""
    m = np.asarray(m, np.float64)
    if np.abs(m[3] - (0.0, 0.0, 0.0, 1.0)).max() > POSE_TOLERANCE:
        return f"the last row must be [0, 0, 0, 1], got {m[3].tolist()}"
    r = m[:3, :3]
    off = float(np.abs(r.T @ r - np.eye(3)).max())
    if off > POSE_TOLERANCE:
        return (f"not a rigid transform: the rotation's columns are not orthonormal "
                f"(|R^T R - I| = {off:.3g} > {POSE_TOLERANCE:g}; a scale belongs in the object's pose)")
    if np.linalg.det(r) < 0:
        return "not a rigid transform: the rotation mirrors (determinant -1)"
    return None


def look_from_pose(m) -> dict:
    """position, target, up of a rigid camera-to-world matrix (OpenGL axes: the camera looks
    down its -z column with its +y column up): look_at_rotation of these gives the pose back."""
    m = np.asarray(m, np.float64)
    eye = m[:3, 3]
    return {"position": tuple(float(x) for x in eye), "target": tuple(float(x) for x in eye - m[:3, 2]),
            "up": tuple(float(x) for x in m[:3, 1])}


def camera_pose(cam) -> np.ndarray:
    """4x4 camera-to-world matrix of a camera (columns right, up, back, eye): pyrender's pose."""
    m = np.eye(4)
    m[:3, :3] = look_at_rotation(cam.position, cam.target, cam.up).T
    m[:3, 3] = cam.position
    return m


PROJECTIONS = ("perspective", "orthographic")
ORTHOGRAPHIC = PROJECTIONS[1]


def perspective(fov_y_deg: float, aspect: float, near: float, far: float) -> np.ndarray:
    t = 1.0 / math.tan(math.radians(fov_y_deg) / 2.0)
    return np.array([
        [t / aspect, 0, 0, 0],
        [0, t, 0, 0],
        [0, 0, (far + near) / (near - far), 2 * far * near / (near - far)],
        [0, 0, -1, 0],
    ], dtype=np.float64)


def orthographic(ymag: float, aspect: float, near: float, far: float) -> np.ndarray:
    """glOrtho(-ymag aspect, ymag aspect, -ymag, ymag, near, far): w stays 1."""
    return np.array([
        [1.0 / (ymag * aspect), 0, 0, 0],
        [0, 1.0 / ymag, 0, 0],
        [0, 0, -2.0 / (far - near), (far + near) / (near - far)],
        [0, 0, 0, 1],
    ], dtype=np.float64)


def intrinsic(fx: float, fy: float, cx: float, cy: float, width: int, height: int, near: float,
              far: float) -> np.ndarray:
    """pyrender's IntrinsicsCamera projection: a camera-space point (x, y, z) lands at column
    u = cx + fx x / (-z) and row v = cy - fy y / (-z), measured from the image's top-left
    corner (pixel k's centre at k + 0.5); near and far as gluPerspective's."""
    return np.array([
        [2.0 * fx / width, 0, 1.0 - 2.0 * cx / width, 0],
        [0, 2.0 * fy / height, 2.0 * cy / height - 1.0, 0],
        [0, 0, (far + near) / (near - far), 2 * far * near / (near - far)],
        [0, 0, -1, 0],
    ], dtype=np.float64)


def projection(cam) -> np.ndarray:
    aspect = cam.width / cam.height
    if cam.intrinsics is not None:
        return intrinsic(*cam.intrinsics, cam.width, cam.height, cam.near, cam.far)
    if cam.projection == ORTHOGRAPHIC:
        return orthographic(cam.ymag, aspect, cam.near, cam.far)
    return perspective(cam.fov_y, aspect, cam.near, cam.far)


def view_projection(cam) -> np.ndarray:
    """Matrix taking camera-relative world positions (P - E) to clip space."""
    view = np.eye(4)
    view[:3, :3] = look_at_rotation(cam.position, cam.target, cam.up)
    return projection(cam) @ view


def ndc_to_pixels(ndc, width, height) -> tuple:
    """(x, y) in pixels of NDC x, y (ndc[..., 0], ndc[..., 1]): GL's viewport transform, the
    pixel centre i + 0.5 at NDC 2 (i + 0.5) / width - 1, and y flipped so that row 0 is the top."""
    return (ndc[..., 0] + 1.0) * 0.5 * width, (1.0 - ndc[..., 1]) * 0.5 * height


def view_distance(ndc_z, cam, covered) -> np.ndarray:
    """float32 eye-space distance along the view axis (-z_eye) from NDC z in float64,
    inf where not covered: the inverse of the projection's third and fourth rows."""
    n, f = float(cam.near), float(cam.far)
    ndc_z = np.asarray(ndc_z, np.float64)
    if cam.projection == ORTHOGRAPHIC:     # ndc = (2 d - f - n) / (f - n), linear in d
        d = 0.5 * (ndc_z * (f - n) + (f + n))
    else:                                  # ndc = (f + n) / (f - n) - 2 f n / ((f - n) d)
        d = 2.0 * f * n / ((f + n) - ndc_z * (f - n))
    return np.where(covered, d, np.inf).astype(np.float32)


def view_direction(cam) -> np.ndarray:
    """v = normalize(E - T): V of an infinite viewer, and the wrap axis of Eq. 38."""
    d = np.subtract(cam.position, cam.target).astype(np.float64)
    return d / np.linalg.norm(d)


def pixels_per_unit(cam, distance: float) -> float:
    """Screen pixels per world unit at `distance` along the view axis (pan follows the cursor)."""
    if cam.projection == ORTHOGRAPHIC:
        return cam.height / (2.0 * cam.ymag)
    if cam.intrinsics is not None:
        return cam.intrinsics[1] / distance
    return cam.height / (2.0 * distance * math.tan(math.radians(cam.fov_y) / 2.0))


def frame_half_angle(cam) -> float:
    """The half-angle of the widest cone about the view axis that the view holds (perspective):
    the narrower of the vertical and horizontal half fields, or with intrinsics the nearest
    image edge seen from the principal point (<= 0 when the principal point is outside)."""
    if cam.intrinsics is not None:
        fx, fy, cx, cy = cam.intrinsics
        return min(math.atan(min(cx, cam.width - cx) / fx), math.atan(min(cy, cam.height - cy) / fy))
    half_y = math.radians(cam.fov_y) / 2.0
    return min(half_y, math.atan(math.tan(half_y) * cam.width / cam.height))


def framed(cam, centre, radius: float) -> dict:
    """Camera keys that frame a sphere (docs/scene-format.md: [camera] frame).

    The camera keeps its view direction (target - position) and up, looks at
    the centre, and stands where the sphere fits the narrower of the vertical
    and horizontal fields of view (a sphere of radius r seen from distance D
    spans the half-angle asin(r / D)), FRAME_MARGIN farther; near and far
    bracket the sphere (the renderer then fits them to the mesh). Orthographic: ymag
    is set so the sphere fits the narrower side, FRAME_MARGIN wider, and the camera
    stands ORTHO_FRAME_DISTANCE radii from the centre (outside the sphere).
    """
    forward = np.subtract(cam.target, cam.position).astype(np.float64)
    forward /= np.linalg.norm(forward)
    radius = max(float(radius), FLOAT64_TINY)
    centre = np.asarray(centre, np.float64)
    if cam.projection == ORTHOGRAPHIC:
        distance = ORTHO_FRAME_DISTANCE * radius
        return {"position": tuple(float(x) for x in centre - distance * forward),
                "target": tuple(float(x) for x in centre),
                "ymag": FRAME_MARGIN * radius / min(1.0, cam.width / cam.height),
                "near": (distance - radius) / 2.0, "far": 2.0 * (distance + radius)}
    half = frame_half_angle(cam)
    distance = FRAME_MARGIN * radius / math.sin(half)
    return {"position": tuple(float(x) for x in centre - distance * forward),
            "target": tuple(float(x) for x in centre),
            "near": (distance - radius) / 2.0, "far": 2.0 * (distance + radius)}
