"""Look-at and perspective (as gluLookAt / gluPerspective), in float64.

Shading happens in camera-relative world coordinates: every position is
stored as P - E (computed in float64, then rounded to float32). A mesh far from
the origin (translated by 1e5, say) then keeps its precision near the eye,
and F - P and E - P do not cancel catastrophically in float32.
"""

from __future__ import annotations

import math

import numpy as np

from .constants import FLOAT64_TINY, FRAME_MARGIN


def look_at_rotation(position, target, up) -> np.ndarray:
    """3x3 rotation of gluLookAt: rows are right, up, -forward."""
    f = np.subtract(target, position).astype(np.float64)
    f /= np.linalg.norm(f)
    s = np.cross(f, up)
    s /= np.linalg.norm(s)
    u = np.cross(s, f)
    return np.array([s, u, -f])


def perspective(fov_y_deg: float, aspect: float, near: float, far: float) -> np.ndarray:
    t = 1.0 / math.tan(math.radians(fov_y_deg) / 2.0)
    return np.array([
        [t / aspect, 0, 0, 0],
        [0, t, 0, 0],
        [0, 0, (far + near) / (near - far), 2 * far * near / (near - far)],
        [0, 0, -1, 0],
    ], dtype=np.float64)


def view_projection(cam) -> np.ndarray:
    """Matrix taking camera-relative world positions (P - E) to clip space."""
    view = np.eye(4)
    view[:3, :3] = look_at_rotation(cam.position, cam.target, cam.up)
    return perspective(cam.fov_y, cam.width / cam.height, cam.near, cam.far) @ view


def view_direction(cam) -> np.ndarray:
    """v = normalize(E - T): V of an infinite viewer, and the wrap axis of Eq. 38."""
    d = np.subtract(cam.position, cam.target).astype(np.float64)
    return d / np.linalg.norm(d)


def framed(cam, centre, radius: float) -> dict:
    """Camera keys that frame a sphere (docs/scene-format.md: [camera] frame).

    The camera keeps its view direction (target - position) and up, looks at
    the centre, and stands where the sphere fits the narrower of the vertical
    and horizontal fields of view (a sphere of radius r seen from distance D
    spans the half-angle asin(r / D)), FRAME_MARGIN farther; near and far
    bracket the sphere (the renderer then fits them to the mesh).
    """
    forward = np.subtract(cam.target, cam.position).astype(np.float64)
    forward /= np.linalg.norm(forward)
    half_y = math.radians(cam.fov_y) / 2.0
    half = min(half_y, math.atan(math.tan(half_y) * cam.width / cam.height))
    radius = max(float(radius), FLOAT64_TINY)
    distance = FRAME_MARGIN * radius / math.sin(half)
    centre = np.asarray(centre, np.float64)
    return {"position": tuple(float(x) for x in centre - distance * forward),
            "target": tuple(float(x) for x in centre),
            "near": (distance - radius) / 2.0, "far": 2.0 * (distance + radius)}
