"""[camera] projection = "orthographic": the silhouette's size, the float64 reference
for both engines and both viewers, framing, the file's keys and the viewer's zoom/pan."""

from __future__ import annotations

import math

import numpy as np
import pytest

from helpers import scene_toml
from pyrender_app.shading import reference as ref
from pyrender_app import scanline as S
from pyrender_app.viewer import logic as VL
from pyrender_app.errors import InputError
from pyrender_app.shading.options import Options
from pyrender_app.gl.renderer import Renderer
from test_render_reference import LIGHTS, TOL, torus_scene
from test_scanline_engine import TOL64, screen_reference

ORTHO = 'projection = "orthographic"\n'


def sphere(scene_from, camera, subdivisions=5):
    return scene_from(scene_toml(f'primitive = "icosphere"\nsubdivisions = {subdivisions}',
                                 ['type = "directional"\ndirection = [0.0, 0.0, -1.0]'], "", camera))


@pytest.mark.parametrize("eye", [(0.0, 0.0, 3.0), (0.0, 0.0, 40.0), (2.0, 1.0, 1.5)])
def test_the_silhouette_of_a_unit_sphere_is_a_circle_of_height_over_2_ymag(ctx, scene_from, eye):
    # radius 1 world unit = H / (2 ymag) pixels, whatever the distance (orthographic: no foreshortening)
    w, h, ymag = 96, 80, 1.6
    s = sphere(scene_from, ORTHO + f"position = {list(eye)}\nymag = {ymag}\nwidth = {w}\nheight = {h}\nfar = 100.0")
    cov = Renderer(ctx).render(s)[..., 3] > 0.5
    radius = h / (2.0 * ymag)                                   # 25 px
    j, i = np.mgrid[0:h, 0:w]
    r = np.hypot(i + 0.5 - w / 2, j + 0.5 - h / 2)
    # every pixel centre inside the inscribed polyhedron's silhouette (within 0.05 %
    # of the sphere's at 5 subdivisions) is covered, none outside the circle
    assert np.all(cov[r < radius - 0.5]) and not np.any(cov[r > radius + 0.01])
    assert abs(math.sqrt(cov.sum() / math.pi) - radius) < 0.3


@pytest.mark.parametrize("viewer", ["infinite", "local"])
@pytest.mark.parametrize("lights", ["several", "spot attenuated"])
def test_orthographic_gl_matches_float64(ctx, tmp_path, lights, viewer):
    s = torus_scene(tmp_path, LIGHTS[lights], viewer).with_camera(projection="orthographic", ymag=1.3)
    r = Renderer(ctx)
    gbuf = r.gbuffer(s)
    inner = (gbuf[0] >= 0) & ~ref.edge_mask(gbuf[0])
    assert inner.sum() > 3000
    for method in ("phong", "gouraud"):
        img = r.render(s, Options(method))
        expect = ref.reference_image(r, s, Options(method), gbuf)
        np.testing.assert_array_equal(img[..., 3], (gbuf[0] >= 0).astype(np.float32))
        err = np.abs(img[..., :3] - expect[..., :3]).max(axis=-1)[inner].max()
        assert err <= TOL, f"{method}: {err:.3g}"
    # not the perspective picture: the comparison has teeth
    persp = r.render(torus_scene(tmp_path, LIGHTS[lights], viewer))
    assert np.abs(persp - img).max() > 0.1


@pytest.mark.parametrize("viewer", ["infinite", "local"])
def test_orthographic_scanline_matches_float64(tmp_path, viewer):
    s = torus_scene(tmp_path, LIGHTS["several"], viewer).with_size(96, 72).with_camera(
        projection="orthographic", ymag=1.3)
    for method in ("phong", "reflection"):
        img, ids = S.render_ids(s, Options(method, engine="scanline", precision="float64"))
        inner = (ids >= 0) & ~ref.edge_mask(ids)
        assert inner.sum() > 600
        err = np.abs(img[..., :3] - screen_reference(s, method, ids)).max(axis=-1)[inner].max()
        assert err <= TOL64, f"{method}: {err:.3g}"


def test_orthographic_frame_fits_the_narrower_side(ctx, scene_from):
    s = sphere(scene_from, ORTHO + "frame = true\nposition = [1.0, 0.0, 1.0]\nwidth = 120\nheight = 60", 4)
    cam = s.camera
    assert cam.ymag == pytest.approx(1.05 * 1.0)               # height is the narrower side
    assert np.allclose(cam.target, (0.0, 0.0, 0.0), atol=1e-9)
    d = np.subtract(cam.position, cam.target)
    assert np.allclose(d / np.linalg.norm(d), np.array([1.0, 0.0, 1.0]) / math.sqrt(2))
    cov = Renderer(ctx).render(s)[..., 3] > 0.5
    rows = np.nonzero(cov.any(axis=1))[0]
    assert 0 < rows[0] and rows[-1] < 59                        # fits, with a margin
    assert rows[-1] - rows[0] + 1 >= 0.9 * 60 / 1.05
    tall = sphere(scene_from, ORTHO + "frame = true\nwidth = 60\nheight = 120", 4).camera
    assert tall.ymag == pytest.approx(1.05 * 2.0)              # width narrower: ymag = 1.05 r h / w


@pytest.mark.parametrize("camera, key", [(ORTHO + "fov_y = 30.0", "fov_y"), ("ymag = 2.0", "ymag"),
                                         ('projection = "fisheye"', "projection"),
                                         (ORTHO + "ymag = 0.0", "ymag"), (ORTHO + "ymag = 1e-31", "ymag")])
def test_a_projection_key_that_does_not_apply_or_is_out_of_range_is_an_error(scene_from, camera, key):
    with pytest.raises(InputError, match=rf"\[camera\]\.?{key}|{key}"):
        sphere(scene_from, camera, 1)


def test_viewer_zoom_and_pan_in_orthographic(scene_from):
    cam = sphere(scene_from, ORTHO + "ymag = 2.0\nheight = 100", 1).camera
    z = VL.zoom(cam, 1)
    assert z.position == cam.position and z.ymag == pytest.approx(2.0 * VL.ZOOM_PER_STEP)
    p = VL.pan(cam, 10.0, 0.0, 100)
    # 10 px of a 100 px window showing 4 world units: 0.4 units, whatever the distance
    assert np.linalg.norm(np.subtract(p.position, cam.position)) == pytest.approx(0.4)
