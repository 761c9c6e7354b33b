"""Built-in primitives in plain numpy: the same triangles as trimesh.creation's.

`import trimesh` pulls in scipy: ~60 MB of resident memory and 0.3-0.7 s
before the first pixel, a third of the render command's memory budget. A
primitive scene needs none of it, so the shapes are built here; each returns
the triangles trimesh.creation builds for the same parameters (same winding,
counter-clockwise seen from outside; tests/test_scene_loading.py checks the
triangle sets against trimesh itself). Vertex order may differ.
"""

from __future__ import annotations

import numpy as np

# trimesh/resources/creation.json
_ICO_T = 0.85065080835204
_ICO_S = 0.5257311121191336
ICOSAHEDRON_VERTICES = np.array([
    [-_ICO_S, _ICO_T, 0.0], [_ICO_S, _ICO_T, 0.0], [-_ICO_S, -_ICO_T, 0.0], [_ICO_S, -_ICO_T, 0.0],
    [0.0, -_ICO_S, _ICO_T], [0.0, _ICO_S, _ICO_T], [0.0, -_ICO_S, -_ICO_T], [0.0, _ICO_S, -_ICO_T],
    [_ICO_T, 0.0, -_ICO_S], [_ICO_T, 0.0, _ICO_S], [-_ICO_T, 0.0, -_ICO_S], [-_ICO_T, 0.0, _ICO_S]])
ICOSAHEDRON_FACES = np.array([
    [0, 11, 5], [0, 5, 1], [0, 1, 7], [0, 7, 10], [0, 10, 11], [1, 5, 9], [5, 11, 4], [11, 10, 2],
    [10, 7, 6], [7, 1, 8], [3, 9, 4], [3, 4, 2], [3, 2, 6], [3, 6, 8], [3, 8, 9], [4, 9, 5],
    [2, 4, 11], [6, 2, 10], [8, 6, 7], [9, 8, 1]])
BOX_VERTICES = np.array([[0, 0, 0], [0, 0, 1], [0, 1, 0], [0, 1, 1],
                         [1, 0, 0], [1, 0, 1], [1, 1, 0], [1, 1, 1]], dtype=np.float64)
BOX_FACES = np.array([[1, 3, 0], [4, 1, 0], [0, 3, 2], [2, 4, 0], [1, 7, 3], [5, 1, 4],
                      [5, 7, 1], [3, 7, 2], [6, 4, 2], [2, 7, 6], [6, 5, 4], [7, 5, 6]])


def _to_radius(v, radius):
    """Move every vertex onto the sphere, as trimesh does after each subdivision."""
    scalar = np.sqrt(np.dot(v ** 2, [1.0, 1.0, 1.0]))
    return v + (v / scalar[:, None]) * (radius - scalar)[:, None]


def icosphere(subdivisions=3, radius=1.0):
    """(vertices, faces): the icosahedron split 4-to-1 `subdivisions` times."""
    v, f = ICOSAHEDRON_VERTICES.copy(), ICOSAHEDRON_FACES.copy()
    for _ in range(subdivisions):
        edges = np.sort(f[:, [0, 1, 1, 2, 2, 0]].reshape(-1, 2), axis=1)
        unique, inverse = np.unique(edges, axis=0, return_inverse=True)
        mid = v[unique].mean(axis=1)
        m = inverse.reshape(-1, 3) + len(v)          # midpoints of edges 01, 12, 20
        f = np.column_stack([f[:, 0], m[:, 0], m[:, 2], m[:, 0], f[:, 1], m[:, 1],
                             m[:, 2], m[:, 1], f[:, 2], m[:, 0], m[:, 1], m[:, 2]]).reshape(-1, 3)
        v = _to_radius(np.vstack([v, mid]), radius)
    if subdivisions <= 0:
        v = _to_radius(v, radius)
    return v, f


def _band_faces(a, b, c, d):
    """A quad strip between rings, split as trimesh.creation.revolve does: (a, b, c), (c, b, d),
    where a, c are consecutive profile points on one slice and b, d on the next."""
    return np.column_stack([a, b, c, c, b, d]).reshape(-1, 3)


def torus(major_radius=1.0, minor_radius=0.25, major_sections=32, minor_sections=32):
    """(vertices, faces, unit normals): the profile circle revolved about Z."""
    theta = 2.0 * np.pi * np.arange(major_sections) / major_sections
    phi = 2.0 * np.pi * np.arange(minor_sections) / minor_sections
    T, P = np.meshgrid(theta, phi, indexing="ij")    # slice-major, as revolve
    ring = major_radius + minor_radius * np.cos(P)
    v = np.column_stack([(ring * np.cos(T)).ravel(), (ring * np.sin(T)).ravel(),
                         (minor_radius * np.sin(P)).ravel()])
    n = np.column_stack([(np.cos(P) * np.cos(T)).ravel(), (np.cos(P) * np.sin(T)).ravel(), np.sin(P).ravel()])
    i, j = np.meshgrid(np.arange(major_sections), np.arange(minor_sections), indexing="ij")
    i1, j1 = (i + 1) % major_sections, (j + 1) % minor_sections
    idx = lambda s, k: (s * minor_sections + k).ravel()  # noqa: E731
    return v, _band_faces(idx(i, j), idx(i1, j), idx(i, j1), idx(i1, j1)), n


def _revolve_poles(profile, sections):
    """Revolve a (radius, z) profile whose first and last points lie on the Z axis.

    Pole points are shared by every slice; triangles of zero area at the poles
    are left out, as trimesh does."""
    rings = profile[1:-1]
    if len(rings) == 0:  # nothing but the two poles: no triangle (an input error upstream)
        return np.array([[0.0, 0.0, profile[0][1]], [0.0, 0.0, profile[-1][1]]]), np.zeros((0, 3), np.int64)
    theta = 2.0 * np.pi * np.arange(sections) / sections
    c, s = np.cos(theta), np.sin(theta)
    v = [[0.0, 0.0, profile[0][1]]]
    for r, z in rings:
        v.extend(np.column_stack([r * c, r * s, np.full(sections, z)]))
    v.append([0.0, 0.0, profile[-1][1]])
    v = np.asarray(v, np.float64)
    south, north = 0, len(v) - 1
    i = np.arange(sections)
    i1 = (i + 1) % sections
    ring = lambda k, slot: 1 + k * sections + slot  # noqa: E731
    faces = [np.column_stack([ring(0, i), np.full(sections, south), ring(0, i1)])]   # (c, b, d)
    for k in range(len(rings) - 1):
        faces.append(_band_faces(ring(k, i), ring(k, i1), ring(k + 1, i), ring(k + 1, i1)))
    last = len(rings) - 1
    faces.append(np.column_stack([ring(last, i), ring(last, i1), np.full(sections, north)]))  # (a, b, c)
    return v, np.concatenate(faces)


def uv_sphere(radius=1.0, count=(32, 32)):
    """(vertices, faces): trimesh's uv_sphere, count rounded up to even, doubled around."""
    rows, around = (int(x) + int(x) % 2 for x in count)
    theta = np.linspace(0.0, np.pi, num=rows)
    profile = np.column_stack([np.sin(theta), -np.cos(theta)]) * radius
    profile[0, 0] = profile[-1, 0] = 0.0
    return _revolve_poles(profile, 2 * around)


def cylinder(radius=0.5, height=1.0, sections=32):
    """(vertices, faces): caps and side, centred on the origin along Z."""
    half = abs(float(height)) / 2.0
    return _revolve_poles(np.array([[0.0, -half], [radius, -half], [radius, half], [0.0, half]]), sections)


def box(extents=(1.0, 1.0, 1.0)):
    return (BOX_VERTICES - 0.5) * np.asarray(extents, np.float64), BOX_FACES.copy()


def plane(size=(2.0, 2.0), count=(1, 1)):
    """A grid in the z = 0 plane, counter-clockwise seen from +z (the default camera)."""
    nx, ny = count
    xs = np.linspace(-size[0] / 2, size[0] / 2, nx + 1)
    ys = np.linspace(-size[1] / 2, size[1] / 2, ny + 1)
    gx, gy = np.meshgrid(xs, ys)
    v = np.column_stack([gx.ravel(), gy.ravel(), np.zeros(gx.size)])
    idx = np.arange((nx + 1) * (ny + 1)).reshape(ny + 1, nx + 1)
    a, b, c, d = idx[:-1, :-1].ravel(), idx[:-1, 1:].ravel(), idx[1:, 1:].ravel(), idx[1:, :-1].ravel()
    return v, np.concatenate([np.column_stack([a, b, c]), np.column_stack([a, c, d])])


def triangle_count(name: str, p: dict) -> tuple[int, str]:
    """(triangles the primitive will have, the keys that set it), from its parameters alone."""
    if name == "plane":
        nx, ny = p.get("count", (1, 1))
        return 2 * nx * ny, "count"
    if name == "uv_sphere":
        rows, around = (int(x) + int(x) % 2 for x in p.get("count", (32, 32)))
        return 4 * around * max(rows - 2, 0), "count"
    if name == "torus":
        return 2 * p.get("major_sections", 32) * p.get("minor_sections", 32), "major_sections/minor_sections"
    if name == "cylinder":
        return 4 * p.get("sections", 32), "sections"
    if name == "icosphere":
        return 20 * 4 ** p.get("subdivisions", 3), "subdivisions"
    return 12, "primitive"
