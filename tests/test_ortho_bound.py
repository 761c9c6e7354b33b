"""The narrowest orthographic view: ymag below MIN_YMAG_RATIO of the mesh's extent is refused
in one line, in the scene's units, where GL lost half of a plane filling the view (at 1e-8 of
its size) and the scan-line engine all of it; at the bound both engines still fill the view."""

from __future__ import annotations

import numpy as np
import pytest

import pyrender_app as pa
from pyrender_app.constants import MIN_YMAG_RATIO
from pyrender_app.scene import primitives
from pyrender_app.scene.mesh import mesh_from_arrays
from pyrender_app.scene.scene import min_ymag
from pyrender_app.viewer import logic


def _plane_scene(size, ymag, offset=0.0):
    v, f = primitives.plane((size, size), (1, 1))
    mesh = mesh_from_arrays(np.asarray(v) + [offset, 0.0, 0.0], f, np.tile([0.0, 0.0, 1.0], (len(v), 1)))
    cam = pa.Camera(position=(offset, 0.0, 3.0 * size), target=(offset, 0.0, 0.0), projection="orthographic",
                    ymag=ymag, width=32, height=24, near=0.1 * size, far=10.0 * size)
    return pa.Scene(mesh=mesh, lights=[pa.DirectionalLight(direction=(0.0, 0.0, -1.0))], camera=cam)


@pytest.mark.parametrize("size", [2e-3, 2.0, 2e4])
def test_at_the_bound_a_plane_fills_the_view_on_both_engines(size):
    extent = size * np.sqrt(2.0)
    scene = _plane_scene(size, MIN_YMAG_RATIO * extent, offset=0.3 * size)
    with pa.OffscreenRenderer() as r:
        for engine in ("gl", "scanline"):
            img = r.render(scene, engine=engine)
            assert (img[..., 3] > 0).all(), (engine, int((img[..., 3] > 0).sum()))
            np.testing.assert_allclose(img[..., 0], img[0, 0, 0], rtol=1e-5, err_msg=engine)   # one colour


@pytest.mark.parametrize("ymag", [1e-8, 1e-15, 1e-25])
def test_below_it_one_line_in_the_scenes_units(ymag, tmp_path):
    with pytest.raises(pa.InputError, match=r"^Scene: camera\.ymag: .* too small for a mesh 2\.83 across: .*"
                                            r"raise ymag to at least 2\.83e-06$"):
        _plane_scene(2.0, ymag)
    (tmp_path / "s.toml").write_text('[mesh]\nprimitive = "plane"\n[camera]\nprojection = "orthographic"\n'
                                     f'ymag = {ymag}\n[[lights]]\ntype = "directional"\ndirection = [0.0, 0.0, -1.0]\n')
    with pytest.raises(pa.InputError, match=r"s\.toml: \[camera\]\.ymag: .*too small"):
        pa.load_scene(tmp_path / "s.toml")



@pytest.mark.parametrize("size", [2.0, 1.9975, 7.07e5])
def test_the_advice_works_when_followed(size):
    """The bound is printed to 3 digits rounded up: 1.9975 x sqrt(2) x 1e-6 = 2.82489e-06 says 2.83e-06, not 2.82e-06."""
    with pytest.raises(pa.InputError, match="raise ymag to at least") as e:
        _plane_scene(size, 1e-9 * size)
    advised = float(str(e.value).rsplit(" ", 1)[1])
    assert _plane_scene(size, advised).camera.ymag == advised


def test_the_viewer_zoom_stops_at_the_bound():
    scene = _plane_scene(2.0, 1e-4)
    cam = logic.zoom(scene.camera, 500.0, min_ymag(scene.mesh))
    assert cam.ymag == pytest.approx(MIN_YMAG_RATIO * 2.0 * np.sqrt(2.0))
    scene.with_camera(ymag=cam.ymag)     # drawable, not refused


@pytest.mark.parametrize("ymag", [1e-4, 2e-4])
def test_no_crack_where_the_guard_band_clips_both_sides_of_an_edge(ymag):
    """The plane's diagonal runs through the pixel centres (row r, column 27 - r) of a 32x24
    view; its two triangles reach past the scan-line engine's guard band and are clipped there.
    Each computed its own crossing of the shared edge, a rounding apart, and both left out the
    24 pixels on it; the crossing is now the same point from both sides."""
    scene = _plane_scene(2.0, ymag)
    with pa.OffscreenRenderer() as r:
        for precision in ("float32", "float64"):
            img = r.render(scene, engine="scanline", precision=precision)
            assert (img[..., 3] > 0).all(), (precision, np.argwhere(img[..., 3] == 0)[:4].tolist())
