"""The numba scan-line engine (pyrender_app/scanline/): float64 output equals the
float64 formula of each method with screen-space-linear attributes
(reference.shade on reference.screen_barycentrics), for every method x light
type x viewer; and it agrees with the GL engine where screen-space and
perspective-correct interpolation coincide (a triangle parallel to the image
plane).
"""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest

from helpers import MINIMAL_SCENE, PYTHON, load_toml
from test_render_reference import torus_scene
from pyrender_app.shading import reference as ref
from pyrender_app import scanline as S
from pyrender_app.errors import InputError
from pyrender_app.shading.options import Options
from pyrender_app.scene.mesh import mesh_from_arrays
from pyrender_app.scene.scene import Camera, DirectionalLight, Material, PointLight, Scene, SpotLight

# float64 engine vs float64 reference: the engine advances its state by forward
# differences over spans of <= 96 px; the rounding that accumulates is ~n^2 * 1e-16
# of the largest term (~1e-12 here), and pow(., 60) multiplies it by 60. SPEC's
# bound is 1e-4; measured: <= 3e-14. A wrong coefficient is off by >= 1e-3.
TOL64 = 1e-4

DIR = '[[lights]]\ntype = "directional"\ndirection = [-0.4, -0.6, -1.0]\n'
DIR2 = '[[lights]]\ntype = "directional"\ndirection = [1.0, 0.2, -0.3]\nintensity = 0.4\ncolor = [1.0, 0.8, 0.6]\n'
POINT = '[[lights]]\ntype = "point"\nposition = [1.6, 1.2, 1.6]\nattenuation = [1.0, 0.3, 0.1]\n'
SPOT = ('[[lights]]\ntype = "spot"\nposition = [0.0, -1.5, 2.0]\ndirection = [0.0, 1.0, -1.2]\n'
        'exponent = 8.0\nattenuation = [1.0, 0.1, 0.05]\n')
LIGHTS = {"directional": DIR + DIR2, "point": POINT, "spot": SPOT, "several": DIR + POINT + SPOT}
GL_METHODS = ("phong", "gouraud", "duff", "hybrid", "reflection", "newton", "unnormalized")


def sl(method, precision="float32", **kw):
    """The scan-line engine's options for a method."""
    return Options(method, engine="scanline", precision=precision, **kw)


def torus(tmp_path, lights, viewer):
    # the GL reference tests' coarse torus, at a quarter of their pixels (cheaper here)
    return torus_scene(tmp_path, lights, viewer).with_size(96, 72)


def screen_reference(scene, method, ids, highlight="phong", vectors=None):
    b = ref.screen_barycentrics(scene, ids)
    return ref.shade(scene, Options(method=method, highlight=highlight, vectors=vectors), ids, b)


@pytest.mark.parametrize("viewer", ["infinite", "local"])
@pytest.mark.parametrize("lights", list(LIGHTS))
def test_float64_engine_equals_the_screen_space_reference(tmp_path, lights, viewer):
    scene = torus(tmp_path, LIGHTS[lights], viewer)
    worst = {}
    for method in GL_METHODS:
        for highlight in ("phong", "blinn"):
            img, ids = S.render_ids(scene, sl(method, highlight=highlight, precision="float64"))
            inner = (ids >= 0) & ~ref.edge_mask(ids)
            assert inner.sum() > 800
            np.testing.assert_array_equal(img[..., 3], (ids >= 0).astype(float))
            assert np.all(img[ids < 0] == 0.0)
            expect = screen_reference(scene, method, ids, highlight)
            err = np.abs(img[..., :3] - expect)[inner].max()
            worst[method, highlight] = err
            assert err <= TOL64, f"{method}/{highlight}: {err:.3g}"
    # the comparison has teeth: methods differ from each other by far more than TOL64
    ph = screen_reference(scene, "phong", ids)
    gou = screen_reference(scene, "gouraud", ids)
    assert np.abs(ph - gou)[inner].max() > 100 * TOL64


@pytest.mark.parametrize("vectors", ["reflect", "reflect-literal", "exact"])
def test_float64_engine_equals_the_reference_for_each_vector_mode(tmp_path, vectors):
    scene = torus(tmp_path, LIGHTS["several"], "local")
    for method in ("phong", "duff", "hybrid", "reflection"):
        img, ids = S.render_ids(scene, sl(method, vectors=vectors, precision="float64"))
        inner = (ids >= 0) & ~ref.edge_mask(ids)
        err = np.abs(img[..., :3] - screen_reference(scene, method, ids, vectors=vectors))[inner].max()
        assert err <= TOL64, f"{method}/{vectors}: {err:.3g}"


def test_float32_engine_is_within_float32_rounding_of_float64(tmp_path):
    # float32 state over spans <= 96 px: drift ~n * 6e-8 * |state| plus pow's n-fold
    # amplification of the base's error (drift.py measures it span by span); 2e-4 bounds it.
    scene = torus(tmp_path, LIGHTS["several"], "local")
    for method in GL_METHODS:
        img64, ids = S.render_ids(scene, sl(method, precision="float64"))
        img32 = S.render(scene, sl(method))
        assert img32.dtype == np.float32
        inner = (ids >= 0) & ~ref.edge_mask(ids)
        assert np.abs(img32[..., :3] - img64[..., :3])[inner].max() <= 2e-4, method


def test_paper_variants_that_are_exact_equal_phong(tmp_path):
    # Eq. 33 and Eq. 17 + Duff compute R.V and N'.L exactly (no approximation), so
    # they equal phong's formula; the approximations differ from it, but not wildly.
    scene = torus(tmp_path, LIGHTS["directional"], "infinite")
    img, ids = S.render_ids(scene, sl("phong", precision="float64"))
    inner = (ids >= 0) & ~ref.edge_mask(ids)
    ph = screen_reference(scene, "phong", ids)
    for m in ("duff-eq33", "duff-eq17"):
        out, _ = S.render_ids(scene, sl(m, precision="float64"))
        assert np.abs(out[..., :3] - ph)[inner].max() <= TOL64, m
    for m, lo, hi in (("reflection-edges", 1e-4, 0.1), ("reflection-fastrv", 1e-5, 0.1),
                      ("equal-angle", 1e-4, 0.1), ("hybrid-f1", 1e-4, 0.3)):
        out, _ = S.render_ids(scene, sl(m, precision="float64"))
        err = np.abs(out[..., :3] - ph)[inner].max()
        assert lo < err < hi, (m, err)


def test_reflection_prev_wraps_the_previous_normal(tmp_path):
    # Section 4.1: H = N'(previous pixel) + N keeps N' unit, so it is far closer to
    # phong than the unnormalized N is; it needs no face normal.
    scene = torus(tmp_path, LIGHTS["several"], "local")
    ph, ids = S.render_ids(scene, sl("phong", precision="float64"))
    inner = (ids >= 0) & ~ref.edge_mask(ids)
    prev, _ = S.render_ids(scene, sl("reflection-prev", vectors="exact", precision="float64"))
    raw, _ = S.render_ids(scene, sl("unnormalized", precision="float64"))
    e_prev = np.abs(prev - ph)[inner].max()
    assert e_prev < 0.02 < np.abs(raw - ph)[inner].max()


def test_constant_L_variants_refuse_point_lights(tmp_path):
    scene = torus(tmp_path, POINT, "infinite")
    with pytest.raises(InputError, match="directional lights"):
        S.render(scene, sl("duff-eq33"))
    with pytest.raises(InputError, match="unknown method"):
        S.render(scene, sl("no-such-method"))


def tilted_square(viewer, lights):
    """Two triangles in the plane z = 0, seen head on: parallel to the image plane,
    so screen-space and perspective-correct interpolation coincide. Normals tilt
    differently at each corner so N, H, F - P, E - P all vary."""
    v = np.array([[-0.8, -0.6, 0.0], [0.8, -0.6, 0.0], [0.8, 0.6, 0.0], [-0.8, 0.6, 0.0]])
    nrm = np.array([[-0.5, -0.3, 1.0], [0.4, -0.4, 1.0], [0.3, 0.5, 1.0], [-0.4, 0.2, 1.0]])
    nrm /= np.linalg.norm(nrm, axis=1, keepdims=True)
    mesh = mesh_from_arrays(v, np.array([[0, 1, 2], [0, 2, 3]]), nrm)
    return Scene(path="<test>", mesh=mesh, material=Material(color=(0.8, 0.6, 0.4), shininess=30.0),
                 lights=tuple(lights), camera=Camera(position=(0.0, 0.0, 2.0), width=96, height=72,
                                                    viewer=viewer))


@pytest.mark.parametrize("viewer", ["infinite", "local"])
def test_engine_agrees_with_gl_on_a_triangle_parallel_to_the_image_plane(ctx, viewer):
    from pyrender_app.gl.renderer import Renderer
    lights = [DirectionalLight(direction=(-0.3, -0.4, -1.0)),
              PointLight(position=(0.5, 0.4, 1.0), attenuation=(1.0, 0.2, 0.1)),
              SpotLight(position=(-0.3, 0.2, 1.5), direction=(0.2, -0.1, -1.0), exponent=5.0)]
    scene = tilted_square(viewer, lights)
    r = Renderer(ctx)
    tri, _ = r.gbuffer(scene)
    for method in GL_METHODS:
        gl = r.render(scene, Options(method))
        img, ids = S.render_ids(scene, sl(method, precision="float64"))
        inner = (ids >= 0) & ~ref.edge_mask(ids) & ~ref.edge_mask(tri)
        assert inner.sum() > 2000
        # float32 GL vs float64 engine: the GL engine's own tolerance (test_render_reference)
        err = np.abs(gl[..., :3] - img[..., :3])[inner].max()
        assert err <= 1e-4, f"{method}: {err:.3g}"
        assert np.array_equal(gl[..., 3] > 0, img[..., 3] > 0) or \
            np.mean((gl[..., 3] > 0) != (img[..., 3] > 0)) < 0.01


def test_geometry_culling_depth_and_coverage(tmp_path):
    # a sphere covers a disc; back faces never win (the front hemisphere is nearer);
    # a scene outside the frustum is refused
    scene = load_toml(tmp_path, MINIMAL_SCENE).with_size(80, 80)   # unit icosphere from (0, 0, 3)
    img, ids = S.render_ids(scene, sl("phong", precision="float64"))
    faces_n = scene.mesh.face_normals()
    seen = ids[ids >= 0]
    assert np.all(faces_n[seen, 2] > -0.2)          # only faces turned toward the eye at (0, 0, 3)
    j, i = np.mgrid[0:80, 0:80]
    r_px = np.hypot(i + 0.5 - 40, j + 0.5 - 40)
    # radius of the unit sphere's silhouette from distance 3, fov 45: tan(asin(1/3)) / tan(22.5 deg)
    R = 40 * np.tan(np.arcsin(1 / 3)) / np.tan(np.radians(22.5))
    assert np.all(img[r_px < R - 1.5, 3] == 1) and np.all(img[r_px > R + 0.5, 3] == 0)
    # a mesh wholly behind the camera: refused as the GL engine refuses it (the same fitted camera)
    away = scene.with_camera(target=(0.0, 0.0, 10.0))
    with pytest.raises(InputError, match="nothing would be drawn"):
        S.render(away, sl("phong"))


def test_pixel_centres_on_a_shared_edge_belong_to_exactly_one_triangle():
    # a 20 x 20 quad at z = 0 fills the 64 x 48 view; its diagonal y = x passes exactly
    # through pixel centres (x/y = 48/64 in NDC). Each triangle used to intersect the
    # shared edge from its own end, the two x's differed in the last bit, and those
    # centres fell in neither span: holes. Every pixel must be covered once.
    quad = Scene(mesh=mesh_from_arrays([[-10, -10, 0], [10, -10, 0], [10, 10, 0], [-10, 10, 0]],
                                       [[0, 1, 2], [0, 2, 3]], [[0, 0, 1]] * 4),
                 lights=[DirectionalLight(direction=(0.0, 0.0, -1.0))],
                 camera=Camera(width=64, height=48))
    img, ids = S.render_ids(quad, sl("phong"))
    assert np.all(img[..., 3] == 1) and np.all(ids >= 0)
    # y = x projects to 48 * ndc_y = 64 * ndc_x: (2i + 1) - 64 = 48 - (2j + 1), i.e. i + j = 55
    on_diagonal = [(j, 55 - j) for j in range(48) if 0 <= 55 - j < 64]
    assert len(on_diagonal) == 48


def test_timings_run_per_sample_frames_for_each_sample(tmp_path, monkeypatch):
    # bench's --frames (and its default, enough for SCANLINE_SAMPLE_S) reaches the engine:
    # a sample is per_sample frames of each mode, so a tiny frame's mode difference is not noise
    from pyrender_app.scanline import engine as E
    calls, real = [], E.run
    monkeypatch.setattr(E, "run", lambda fr, mode=0, target=None: (calls.append(mode), real(fr, mode, target))[1])
    scene = load_toml(tmp_path, MINIMAL_SCENE).with_size(16, 12)
    t = E.timings(scene, ["phong"], sl("phong"), repeats=2, per_sample=3)
    assert calls.count(0) == 1 + 2 * 3 and all(calls.count(m) == 2 * 3 for m in (1, 2, 3))
    assert len(t["phong"]["rounds"]) == 2


def test_importing_the_gl_path_does_not_import_numba():
    code = ("import sys; import pyrender_app.cli, pyrender_app.gl.renderer, pyrender_app.shading.methods, "
            "pyrender_app.scanline, pyrender_app.measure.opcount, pyrender_app.shading.options, "
            "pyrender_app.commands.methods; "
            "pyrender_app.commands.methods.listing(); print('numba' in sys.modules)")
    out = subprocess.run([PYTHON, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False"


def test_read_only_package_gets_a_user_cache_folder(monkeypatch, tmp_path):
    import os

    from pyrender_app.scanline import cache
    monkeypatch.delenv("NUMBA_CACHE_DIR", raising=False)
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path))
    monkeypatch.setattr(cache.os, "access", lambda path, mode: False)
    cache.cache_dir()
    assert os.environ["NUMBA_CACHE_DIR"] == str(tmp_path / "pyrender_app" / "numba")
    monkeypatch.setattr(cache.os, "access", lambda path, mode: True)
    monkeypatch.delenv("NUMBA_CACHE_DIR")
    cache.cache_dir()                       # a writable package keeps numba's default
    assert "NUMBA_CACHE_DIR" not in os.environ


def test_registry_records_the_scanline_only_methods_and_their_loops():
    from pyrender_app.shading import methods as M
    from pyrender_app.scanline import engine as E
    from pyrender_app.scanline import kernels as K
    names = {m.name for m in M.SCANLINE_ONLY}
    assert {"reflection-prev", "reflection-prevl", "reflection-edges", "hybrid-f1", "duff-eq33", "duff-eq17",
            "reflection-fastrv", "equal-angle", "taylor"} == names
    for m in M.SCANLINE_ONLY:
        assert m.engines == ("scanline",) and m.summary and m.equations
    for m in M.ALL:
        for loop in m.scanline.loops.values():  # every loop the record names has its kernels
            assert callable(getattr(K, M.LOOPS[loop].span)) and M.LOOPS[loop].span in K.SETUP_OF
        lp = E.loop_of(m)                     # every id the record names exists in kernels.py
        assert lp.spans or lp.surface is not None or lp.gouraud, m.name
    # the GL engine refuses a scan-line-only method with the engine it needs
    with pytest.raises(InputError, match="--engine scanline"):
        Options("duff-eq33").validate()
    with pytest.raises(InputError, match="--engine scanline"):
        Options("phong", precision="float64").validate()


if __name__ == "__main__":
    sys.exit(pytest.main([__file__]))


def test_previous_light_vector_wrap_is_closer_to_exact_than_wrapping_s(tmp_path):
    # Section 5.1: wrapping the previous pixel's L' (consecutive L are nearly equal,
    # so H is nearly halfway) recovers the unit L far better than wrapping S does
    # away from the spot's axis; Eq. 37's base also narrows the cone.
    scene = torus(tmp_path, SPOT, "infinite")
    exact, ids = S.render_ids(scene, sl("reflection", vectors="exact", precision="float64"))
    inner = (ids >= 0) & ~ref.edge_mask(ids)
    wrap_s, _ = S.render_ids(scene, sl("reflection", vectors="reflect", precision="float64"))
    wrap_prev, _ = S.render_ids(scene, sl("reflection-prevl", precision="float64"))
    e_s = np.abs(wrap_s - exact)[inner].max()
    e_prev = np.abs(wrap_prev - exact)[inner].max()
    assert e_prev < 0.1 * e_s, (e_prev, e_s)


def test_restarting_spans_changes_only_rounding(tmp_path):
    # restart = K sets a span up afresh from float64 every K pixels (the drift remedy):
    # in float64 the picture is the same to rounding; the frame then has more spans
    from pyrender_app.scanline import engine as E
    scene = torus(tmp_path, LIGHTS["directional"], "infinite")
    for method in ("duff", "reflection"):
        whole = E.run(E.prepare(scene, sl(method, "float64")))
        cut = E.run(E.prepare(scene, sl(method, "float64"), restart=4))
        np.testing.assert_allclose(cut[0], whole[0], rtol=0, atol=1e-12)
        assert cut[2][:, 0].sum() > 1.3 * whole[2][:, 0].sum()
        assert cut[2][:, 1].sum() == whole[2][:, 1].sum() == (whole[1] >= 0).sum()


def test_a_loop_runs_in_pieces_where_its_table_entry_says(tmp_path, monkeypatch):
    # the engine sets a paper loop's spans up afresh every few pixels where its LOOPS entry says
    # `pieces` (equal-angle's recurrence drifts whatever the span), read from the table, not from
    # the loop's name: every method's loop restarts exactly where its entry says, and flipping a
    # duff loop's entry makes duff's frame restart too
    import dataclasses

    from pyrender_app.scanline import engine as E
    from pyrender_app.scanline import kernels as K
    from pyrender_app.shading import methods as M
    scene = torus(tmp_path, LIGHTS["directional"], "infinite")
    seen = set()
    for m in M.ALL:
        if M.SCANLINE not in m.engines or "phong" not in m.scanline.loops:
            continue
        cfg = E.prepare(scene, sl(m.name)).cfg
        entry = K.LOOP_AT[cfg.span]
        assert (cfg.restart > 0) == entry.pieces, m.name
        seen.add(entry.pieces)
    assert seen == {False, True}
    assert E.prepare(scene, sl("duff")).cfg.restart == 0
    duff = K.LOOP_NUMBER[M.DUFF.scanline.loops["phong"]]
    flipped = tuple(dataclasses.replace(p, pieces=True) if i == duff else p for i, p in enumerate(K.LOOP_AT))
    monkeypatch.setattr(K, "LOOP_AT", flipped)
    assert E.prepare(scene, sl("duff")).cfg.restart > 0


def test_hard_cases_render_finite_with_gl_coverage(ctx, tmp_path):
    # the stress catalogue (pyrender_app/analysis/hardcases.py): zero normals, zero H, lights on
    # vertices and centroids, a viewer 1e-3 above the surface (triangles cut by the near
    # plane), 1e+-4 scales, degenerate triangles. Every method, vector mode, highlight
    # and precision gives finite values, and coverage is GL's but for centres on or
    # within rounding of an edge (at most 1% of the covered pixels).
    from pyrender_app.analysis.hardcases import CASES
    from pyrender_app.gl.renderer import Renderer
    for case in CASES:
        (tmp_path / case.name).mkdir()
        scene = case.scene(tmp_path / case.name).with_size(64, 48)
        gl = Renderer(ctx).render(scene, Options("phong"))[..., 3] > 0
        for method in GL_METHODS:
            for vectors in case.vectors:
                for highlight in case.highlights:
                    for precision in ("float32", "float64"):
                        img = S.render(scene, sl(method, vectors=vectors, highlight=highlight,
                                       precision=precision))
                        assert np.all(np.isfinite(img)), (case.name, method, vectors, precision)
        # a symmetric fan puts pixel centres exactly on its edges: GL's tie rule and
        # the engine's half-open spans may give those to different sides
        assert ((img[..., 3] > 0) != gl).sum() <= max(4, 0.01 * gl.sum()), case.name


def test_the_engine_interface_rescales_a_tiny_scene_exactly(tmp_path):
    """OffscreenRenderer (through pyrender_app.engine, the one rescale) draws a scene of size ~1e-7
    as the same scene at unit size (by a power of two), and gives its depth in its own units;
    without the rescale the absolute floor of |E - c|^2 in the reflect mode's scale k = 1/|E - c|
    (1e-12) acts on a local viewer 3e-7 away and the picture changes."""
    import dataclasses

    import pyrender_app as pa
    from pyrender_app.scene.scale import unit_factor

    big = load_toml(tmp_path, MINIMAL_SCENE).with_camera(viewer="local")
    m = big.mesh
    small = dataclasses.replace(big, mesh=m.scaled(2.0 ** -24)).with_camera(
        position=tuple(x * 2.0 ** -24 for x in big.camera.position), near=big.camera.near * 2.0 ** -24,
        far=big.camera.far * 2.0 ** -24)
    assert unit_factor(small) != 1.0
    opts = sl("reflection", vectors="reflect")
    with pa.OffscreenRenderer() as r:
        via, z_small = r.render(small, method="reflection", vectors="reflect", engine="scanline", depth=True)
    np.testing.assert_array_equal(via, S.render(big, opts))    # 2^-24 scales exactly back
    _, z_big = S.render_depth(big, opts)
    np.testing.assert_array_equal(z_small, z_big * np.float32(2.0 ** -24))
    assert not np.array_equal(S.render(small, opts), via)   # the engine drawn directly: no rescale


def test_compile_line_when_numba_compiles_and_only_then(capsys):
    """The engine's first frame of a precision says on stderr that it compiles, when numba does
    compile (a cache miss); a cached or loaded engine starts silently. A fresh function stands in
    for the raster, whose real compile takes a minute."""
    import numba
    import numpy as np

    from pyrender_app.scanline import engine as E

    E._READY.discard(np.float16)
    f = numba.njit(lambda x: x + 1)
    with E._compile_notice(np.float16):
        f(1)                                        # compiles now
    assert capsys.readouterr().err.count("compiling the scan-line engine for float16, once") == 1
    E._READY.discard(np.float16)
    with E._compile_notice(np.float16):
        f(2)                                        # compiled already: nothing to say
    assert capsys.readouterr().err == ""
