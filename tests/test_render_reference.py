"""Phong and gouraud on the GPU against the independent
float64 evaluation (reference.py) for every light type and both viewers, and
the geometry of docs/scene-format.md: coverage, culling, depth, pixel-centre sampling.
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest

from helpers import load_toml, scene_toml
from pyrender_app.shading.options import Options
from pyrender_app.shading.reference import edge_mask, reference_image
from pyrender_app.gl.renderer import Renderer

# Tolerance for GPU float32 vs float64 over covered pixels away from triangle
# edges (edges are excluded: there the G-buffer and the shading pass may pick
# different triangles for a pixel centre that sits on the shared edge).
# Every float32 op rounds with relative error 2^-24 ~ 6e-8; normalize, the dot
# products and R = 2N'(N'.L) - L take ~10 of them, so R.V is off by ~1e-6 at
# most. pow(x, n) turns a relative error e of x into n*e: with n = 60 that is
# ~6e-5 relative on a highlight, times ks * radiance <= 1. Diffuse and ambient
# add a few 1e-7. Measured here: <= 1.3e-5. 1e-4 bounds it with headroom, and is
# still 100x below what a wrong formula (Gouraud vs Phong: > 1e-2) produces.
TOL = 1e-4

DIR = '[[lights]]\ntype = "directional"\ndirection = [-0.4, -0.6, -1.0]\n'
POINT = '[[lights]]\ntype = "point"\nposition = [1.6, 1.2, 1.6]\n'
SPOT = '[[lights]]\ntype = "spot"\nposition = [0.0, -1.5, 2.0]\ndirection = [0.0, 1.0, -1.2]\nexponent = 8.0\n'
LIGHTS = {
    "directional": DIR,
    "point": POINT,
    "point attenuated": POINT + "attenuation = [1.0, 0.3, 0.1]\n",
    "spot": SPOT,
    "spot attenuated": SPOT + "attenuation = [1.0, 0.1, 0.05]\n",
    "several": (DIR + "intensity = 0.6\ncolor = [1.0, 0.9, 0.8]\n" + POINT + "attenuation = [1.0, 0.3, 0.1]\n"
                + SPOT + "color = [0.3, 0.6, 1.0]\nintensity = 1.5\n"
                + '[[lights]]\ntype = "directional"\ndirection = [1.0, 0.2, 0.3]\nintensity = 0.4\n'),
}


def torus_scene(tmp_path, lights, viewer):
    # a coarse torus: large triangles, so interpolated N is far from unit length
    return load_toml(tmp_path, scene_toml(
        'primitive = "torus"\nmajor_sections = 16\nminor_sections = 8\nminor_radius = 0.45', lights,
        "color = [0.85, 0.55, 0.35]\nshininess = 60.0",
        f'position = [0.0, -2.2, 2.6]\nup = [0.0, 0.0, 1.0]\nwidth = 160\nheight = 120\nviewer = "{viewer}"'))


@pytest.mark.parametrize("viewer", ["infinite", "local"])
@pytest.mark.parametrize("lights", list(LIGHTS))
def test_phong_and_gouraud_match_float64(ctx, tmp_path, lights, viewer):
    s = torus_scene(tmp_path, LIGHTS[lights], viewer)
    r = Renderer(ctx)
    gbuf = r.gbuffer(s)
    tri = gbuf[0]
    covered = tri >= 0
    inner = covered & ~edge_mask(tri)
    assert inner.sum() > 3000  # most of the torus is tested
    refs = {}
    for method in ("phong", "gouraud"):
        img = r.render(s, Options(method))
        ref = reference_image(r, s, Options(method), gbuf)
        refs[method] = ref
        np.testing.assert_array_equal(img[..., 3], covered.astype(np.float32))  # GPU coverage = G-buffer's
        np.testing.assert_array_equal(img[~covered], 0.0)
        err = np.abs(img[..., :3].astype(np.float64) - ref[..., :3]).max(axis=-1)
        assert err[inner].max() <= TOL, f"{method}: max abs error {err[inner].max():.3g}"
        assert ref[inner, :3].std() > 0.05  # not a flat picture: the comparison has teeth
    # the two formulas differ by far more than TOL, so TOL tells them apart
    assert np.abs(refs["phong"] - refs["gouraud"])[inner].max() > 100 * TOL


def test_spot_cone_and_attenuation_are_visible(ctx, tmp_path):
    # guards against the comparisons above passing on a trivially lit scene
    plain = Renderer(ctx).render(torus_scene(tmp_path, POINT, "infinite"))
    att = Renderer(ctx).render(torus_scene(tmp_path, LIGHTS["point attenuated"], "infinite"))
    assert np.all(att[..., :3] <= plain[..., :3] + 1e-6) and (plain - att)[..., :3].max() > 0.1
    spot_scene = torus_scene(tmp_path, SPOT, "infinite")
    spot = reference_image(Renderer(ctx), spot_scene)
    cov = spot[..., 3] > 0
    ambient = 0.05 * np.array([0.85, 0.55, 0.35])
    # the cone lights part of the torus brightly and leaves part nearly dark
    value = spot[cov, :3].max(axis=-1)
    assert np.mean(value > 0.3) > 0.1 and np.mean(value < ambient.max() + 0.05) > 0.02


# --- geometry: culling, depth, sampling -------------------------------------------

def plane_scene(tmp_path, camera="", mesh_extra=""):
    return load_toml(tmp_path, scene_toml(
        f'primitive = "plane"\nsize = [1.3, 0.7]\ntranslate = [0.35, 0.2, 0.0]\n{mesh_extra}',
        ['type = "directional"\ndirection = [0.0, 0.0, -1.0]'], "ks = 0.0",
        f"width = 120\nheight = 90\n{camera}"))


def basis(cam):
    """gluLookAt's right, up and forward, worked out here (not camera.py's)."""
    f = np.subtract(cam.target, cam.position)
    f = f / np.linalg.norm(f)
    r = np.cross(f, cam.up)
    r = r / np.linalg.norm(r)
    return r, np.cross(r, f), f


def pixel_rays(cam):
    """World direction of the ray through each pixel centre (docs/scene-format.md), (H, W, 3)."""
    w, h = cam.width, cam.height
    x = 2.0 * (np.arange(w) + 0.5) / w - 1.0
    y = 1.0 - 2.0 * (np.arange(h) + 0.5) / h        # row 0 is the top
    right, up, fwd = basis(cam)
    t = math.tan(math.radians(cam.fov_y) / 2.0)
    X, Y = np.meshgrid(x * t * w / h, y * t)
    return X[..., None] * right + Y[..., None] * up + fwd


def hits_on_plane_z0(cam):
    E = np.asarray(cam.position, np.float64)
    d = pixel_rays(cam)
    s = -E[2] / d[..., 2]
    return E + s[..., None] * d


def to_pixels(cam, points):
    """World points -> (column, row) pixel coordinates; pixel (i, j) has its centre at (i + .5, j + .5)."""
    right, up, fwd = basis(cam)
    q = np.asarray(points, np.float64) - cam.position
    depth = q @ fwd
    t = math.tan(math.radians(cam.fov_y) / 2.0)
    x_ndc = (q @ right) / depth / (t * cam.width / cam.height)
    y_ndc = (q @ up) / depth / t
    return np.column_stack([(x_ndc + 1.0) / 2.0 * cam.width, (1.0 - y_ndc) / 2.0 * cam.height])


def polygon_coverage(cam, corners):
    """Pixel centres inside a convex screen polygon, and its distance to the nearest edge (pixels).

    Perspective maps the plane's straight edges to straight lines, so this is exact."""
    c = to_pixels(cam, corners)
    j, i = np.mgrid[0:cam.height, 0:cam.width]
    centre = np.stack([i + 0.5, j + 0.5], axis=-1)
    dist = []
    for a, b in zip(c, np.roll(c, -1, axis=0)):
        e = b - a
        cross = e[0] * (centre[..., 1] - a[1]) - e[1] * (centre[..., 0] - a[0])
        dist.append(cross / np.linalg.norm(e))
    dist = np.stack(dist)
    if np.all(np.sum(dist, axis=(1, 2)) < 0):  # orientation of the winding on screen
        dist = -dist
    return np.all(dist > 0, axis=0), np.abs(dist).min(axis=0)


@pytest.mark.parametrize("camera", [
    "",                                                       # head on, from (0, 0, 3)
    "position = [0.6, -1.8, 2.4]\ntarget = [0.1, 0.1, 0.0]",  # oblique: perspective matters
])
def test_plane_covers_exactly_the_pixel_centres_it_contains(ctx, tmp_path, camera):
    s = plane_scene(tmp_path, camera)
    x0, x1, y0, y1 = 0.35 - 0.65, 0.35 + 0.65, 0.2 - 0.35, 0.2 + 0.35
    expected, margin = polygon_coverage(s.camera, [[x0, y0, 0], [x1, y0, 0], [x1, y1, 0], [x0, y1, 0]])
    # A centre within 1/64 pixel of an edge is left to the rasterizer's fixed-point
    # snapping and tie rule (GL leaves both open); every other pixel is decided.
    decided = margin > 1 / 64
    assert (~decided).sum() <= 0.05 * (2 * (s.camera.width + s.camera.height))
    assert 0.05 < expected.mean() < 0.6
    r = Renderer(ctx)
    img = r.render(s)
    np.testing.assert_array_equal((img[..., 3] > 0)[decided], expected[decided])
    np.testing.assert_array_equal(np.unique(img[..., 3]), [0.0, 1.0])
    # the G-buffer's perspective-correct barycentrics put P where the ray through the
    # pixel centre meets the plane (float32 barycentrics: ~1e-6 of the plane's size)
    tri, bary = r.gbuffer(s)
    np.testing.assert_array_equal(tri >= 0, img[..., 3] > 0)
    hit = hits_on_plane_z0(s.camera)
    cov = tri >= 0
    P = np.einsum("ki,kij->kj", bary[cov], s.mesh.positions[s.mesh.faces[tri[cov]]])
    np.testing.assert_allclose(P, hit[cov], atol=2e-5)


def test_back_faces_are_culled(ctx, tmp_path):
    front = Renderer(ctx).render(plane_scene(tmp_path))
    assert front[..., 3].sum() > 1000
    # the same plane seen from behind (it faces +Z; the camera is at z = -3)
    back = Renderer(ctx).render(plane_scene(tmp_path, "position = [0.0, 0.0, -3.0]"))
    np.testing.assert_array_equal(back, 0.0)
    # and flipped by a mirrored winding in a mesh file, seen from the front
    (tmp_path / "cw.obj").write_text("v -1 -1 0\nv 1 -1 0\nv 1 1 0\nv -1 1 0\nf 1 3 2\nf 1 4 3\n")
    (tmp_path / "ccw.obj").write_text("v -1 -1 0\nv 1 -1 0\nv 1 1 0\nv -1 1 0\nf 1 2 3\nf 1 3 4\n")
    common = '[[lights]]\ntype = "directional"\ndirection = [0.0, 0.0, -1.0]\n[camera]\nwidth = 40\nheight = 30\n'
    cw = load_toml(tmp_path, f'[mesh]\npath = "cw.obj"\nnormals = "flat"\n{common}', "cw.toml")
    ccw = load_toml(tmp_path, f'[mesh]\npath = "ccw.obj"\nnormals = "flat"\n{common}', "ccw.toml")
    assert Renderer(ctx).render(cw)[..., 3].sum() == 0
    assert Renderer(ctx).render(ccw)[..., 3].sum() > 300


NEAR = "v -0.5 -0.5 0.5\nv 0.5 -0.5 0.5\nv 0.5 0.5 0.5\nv -0.5 0.5 0.5\n"
FAR = "v -1 -1 -0.5\nv 1 -1 -0.5\nv 1 1 -0.5\nv -1 1 -0.5\n"


@pytest.mark.parametrize("near_first", [True, False])
def test_nearest_surface_wins_whatever_the_draw_order(ctx, tmp_path, near_first):
    # Two quads in one OBJ, the near one small and lit head-on (normal +z), the far
    # one large and tilted (normal (1, 0, 1)/sqrt2): colour tells which one a pixel shows.
    quads = [(NEAR, "vn 0 0 1\n"), (FAR, "vn 1 0 1\n")]
    if not near_first:
        quads.reverse()
    lines, faces = [], []
    for q, (verts, vn) in enumerate(quads):
        lines.append(verts)
        lines.append(vn)
        a = 4 * q
        faces.append(f"f {a+1}//{q+1} {a+2}//{q+1} {a+3}//{q+1}\nf {a+1}//{q+1} {a+3}//{q+1} {a+4}//{q+1}\n")
    (tmp_path / "two.obj").write_text("".join(lines) + "".join(faces))
    s = load_toml(tmp_path, """
[mesh]
path = "two.obj"
[material]
color = [1.0, 1.0, 1.0]
ka = 0.1
kd = 0.8
ks = 0.0
[[lights]]
type = "directional"
direction = [0.0, 0.0, -1.0]
[camera]
width = 60
height = 60
""")
    img = Renderer(ctx).render(s)
    near_value = 0.1 + 0.8 * 1.0                 # ka + kd (n.L), n.L = 1
    far_value = 0.1 + 0.8 / math.sqrt(2.0)
    # rays meet z = 0.5 from z = 3 where they would meet z = 0 from z = 2.5
    hit_near = hits_on_plane_z0(replace(s.camera, position=(0.0, 0.0, 2.5)))
    inside_near = (np.abs(hit_near[..., 0]) < 0.49) & (np.abs(hit_near[..., 1]) < 0.49)
    assert inside_near.sum() > 100
    np.testing.assert_allclose(img[inside_near, :3], near_value, atol=1e-6)
    # the far quad shows around the near one
    covered_far = (img[..., 3] > 0) & ~inside_near
    ring = covered_far & (np.abs(img[..., 0] - far_value) < 1e-6)
    assert ring.sum() > 200
    shown = img[img[..., 3] > 0, 0]
    assert np.all(np.isclose(shown, near_value, atol=1e-6) | np.isclose(shown, far_value, atol=1e-6))


def _eight_positional_lights():
    text = ""
    for i, (x, y) in enumerate([(2, 0), (-2, 0), (0, 2), (0, -2), (1.5, 1.5), (-1.5, 1.5), (1.5, -1.5), (-1.5, -1.5)]):
        if i % 2:
            text += f'[[lights]]\ntype = "spot"\nposition = [{x}, {y}, 2.5]\ndirection = [{-x}, {-y}, -2.5]\n' \
                    f'exponent = 4.0\nintensity = 0.3\n'
        else:
            text += f'[[lights]]\ntype = "point"\nposition = [{x}, {y}, 2.0]\nintensity = 0.3\n' \
                    f'attenuation = [1.0, 0.1, 0.05]\n'
    return text


@pytest.mark.parametrize("method", ["phong", "hybrid", "reflection"])
@pytest.mark.parametrize("vectors", ["exact", "reflect"])
def test_eight_point_and_spot_lights_match_float64(ctx, tmp_path, method, vectors):
    # the most varyings a scene can ask for: 8 interpolated F - P (+ wrap frames), N or H, E - P
    s = torus_scene(tmp_path, _eight_positional_lights(), "local").with_size(96, 72)
    r = Renderer(ctx)
    tri, bary = r.gbuffer(s)
    options = Options(method, vectors)
    img = r.render(s, options)
    ref = reference_image(r, s, options, (tri, bary))
    inner = (tri >= 0) & ~edge_mask(tri)
    assert inner.sum() > 500
    assert np.abs(img[..., :3] - ref[..., :3])[inner].max() <= TOL
