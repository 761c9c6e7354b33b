"""Cameras as vision users give them ([camera] intrinsics and pose, [[objects]] pose) and object
ids, on both engines, against a float64 ray cast through the same K written here (not the
package's projection), and against pyrender's IntrinsicsCamera."""

from __future__ import annotations

import functools
import json
import os
import subprocess
import sys

import numpy as np
import pytest

import pyrender_app as pa
from helpers import PYTHON, write_scene
from pyrender_app import cli

W, H = 96, 64
K = (88.0, 64.0, 55.3, 27.8)            # fx != fy, principal point off centre (centre: 48, 32)


def look(eye, target, up=(0.0, 1.0, 0.0)) -> np.ndarray:
    """A 4x4 camera-to-world pose (OpenGL axes: columns right, up, back, eye)."""
    back = np.subtract(eye, target) / np.linalg.norm(np.subtract(eye, target))
    right = np.cross(up, back)
    right /= np.linalg.norm(right)
    m = np.eye(4)
    m[:3, 0], m[:3, 1], m[:3, 2], m[:3, 3] = right, np.cross(back, right), back, eye
    return m


CAMERA_POSE = look((1.2, 0.9, 3.4), (0.1, -0.1, 0.0))
# two spheres, the second scaled, sheared a little and placed nearer: they overlap on screen
POSES = (np.array([[1.0, 0, 0, -0.5], [0, 1.0, 0, 0.1], [0, 0, 1.0, -0.4], [0, 0, 0, 1]]),
         np.array([[0.6, 0.1, 0, 0.45], [0, 0.5, 0, -0.2], [0, 0, 0.7, 0.6], [0, 0, 0, 1]]))


# pyrender keeps a node's pose as translation, rotation and scale (a shear is lost): against it
# the second sphere is turned 30 degrees about y and scaled (0.6, 0.5, 0.7) instead
_C, _S = np.cos(np.radians(30)), np.sin(np.radians(30))
TRS_POSES = (POSES[0], np.array([[_C, 0, _S, 0.45], [0, 1, 0, -0.2], [-_S, 0, _C, 0.6], [0, 0, 0, 1]])
             @ np.diag([0.6, 0.5, 0.7, 1.0]))


def sphere() -> pa.Mesh:
    import trimesh

    tm = trimesh.creation.icosphere(subdivisions=2)
    return pa.Mesh(np.asarray(tm.vertices), np.asarray(tm.faces))


def posed_scene(poses=POSES) -> pa.Scene:
    m = sphere()
    return pa.Scene(objects=[pa.Object(m, pose=p) for p in poses],
                    lights=[pa.DirectionalLight(direction=(0.3, -0.5, -1.0))],
                    camera=pa.Camera(intrinsics=K, pose=CAMERA_POSE, width=W, height=H, near=0.1, far=20.0))


def ray_cast(triangles, objects, pose, k, width, height):
    """float64 ray per pixel centre through K (u = cx + fx x/(-z), v = cy - fy y/(-z), pixel k's
    centre at k + 0.5), Moller-Trumbore against every triangle: (covered, depth along the
    view axis, object id of the nearest hit)."""
    fx, fy, cx, cy = k
    u, v = np.meshgrid(np.arange(width) + 0.5, np.arange(height) + 0.5)
    d_cam = np.stack([(u - cx) / fx, -(v - cy) / fy, -np.ones_like(u)], -1).reshape(-1, 3)
    d = d_cam @ pose[:3, :3].T
    o = pose[:3, 3]
    best = np.full(len(d), np.inf)
    ids = np.full(len(d), -1)
    for (a, b, c), obj in zip(triangles, objects):
        e1, e2 = b - a, c - a
        p = np.cross(d, e2)
        det = p @ e1
        if abs(det).max() == 0:
            continue
        with np.errstate(divide="ignore", invalid="ignore"):
            inv = 1.0 / det
            s = o - a
            bu = (p @ s) * inv
            q = np.cross(s, e1)
            bv = (d @ q) * inv
            t = (e2 @ q) * inv
        hit = (det > 0) & (bu >= 0) & (bv >= 0) & (bu + bv <= 1) & (t > 0) & (t < best)   # front faces only
        best[hit], ids[hit] = t[hit], obj
    covered = np.isfinite(best)
    return covered.reshape(height, width), best.reshape(height, width), ids.reshape(height, width)


def expected(scene):
    mesh = scene.mesh
    tri = mesh.positions[mesh.faces]
    objects = scene.face_object()
    # t along d, whose camera-space z is -1: t is the depth along the view axis itself
    return ray_cast([tuple(t) for t in tri], objects, CAMERA_POSE, K, W, H)


def iou(a, b) -> float:
    return (a & b).sum() / (a | b).sum()


def interior(mask):
    """Pixels whose 3x3 neighbourhood is all inside the mask (no silhouette edge)."""
    m = mask.copy()
    for dy in (-1, 0, 1):
        for dx in (-1, 0, 1):
            m &= np.roll(np.roll(mask, dy, 0), dx, 1)
    return m


@pytest.mark.parametrize("engine", ["gl", "scanline"])
def test_intrinsics_and_poses_cover_what_a_ray_cast_through_k_covers(engine):
    scene = posed_scene()
    covered, depth, ids = expected(scene)
    with pa.OffscreenRenderer() as r:
        rgba, z, got = r.render(scene, engine=engine, depth=True, ids=True)
        np.testing.assert_array_equal(rgba, r.render(scene, engine=engine))   # the same colour, extras or not
    drawn = rgba[..., 3] > 0
    assert covered.sum() > 0.15 * W * H and iou(drawn, covered) >= 0.99
    # the principal point matters: the same scene through a centred K covers something else
    centred = pa.Scene(objects=scene.objects, lights=scene.lights,
                       camera=pa.Camera(intrinsics=(K[0], K[1], W / 2, H / 2), pose=CAMERA_POSE, width=W,
                                        height=H, near=0.1, far=20.0))
    with pa.OffscreenRenderer() as r:
        assert iou(r.render(centred, engine=engine)[..., 3] > 0, covered) < 0.9
    np.testing.assert_array_equal(got >= 0, drawn)               # ids >= 0 exactly where alpha > 0
    np.testing.assert_array_equal(np.isfinite(z), drawn)
    both = interior(covered) & interior(drawn)
    # depth at the pixel centre, in float32 (GL: a varying; scan-line: the NDC z plane inverted)
    np.testing.assert_allclose(z[both], depth[both], rtol=2e-4)
    # the nearer object's id where the spheres overlap: both ids are seen, the second in front
    assert set(np.unique(ids[covered])) == {0, 1}
    assert (got[both] == ids[both]).mean() >= 0.99


def test_one_mesh_scene_is_object_zero_and_cli_ids_match_the_api(tmp_path):
    text = ('[mesh]\nprimitive = "icosphere"\nsubdivisions = 2\n[[lights]]\ntype = "directional"\n'
            'direction = [0.0, 0.0, -1.0]\n[camera]\nwidth = 40\nheight = 30\n'
            f'intrinsics = [40.0, 36.0, 22.0, 14.0]\npose = {json.dumps(look((0, 0, 3.0), (0, 0, 0)).tolist())}\n')
    path = write_scene(tmp_path, text)
    ids_file = tmp_path / "ids.npy"
    assert cli.main(["render", str(path), "--ids", str(ids_file), "--output", str(tmp_path / "o.png")]) == 0
    ids = np.load(ids_file)
    assert ids.dtype == np.int32 and ids.shape == (30, 40)
    with pa.OffscreenRenderer() as r:
        rgba, api_ids = r.render(pa.load_scene(path), ids=True)
    np.testing.assert_array_equal(ids, api_ids)
    assert set(np.unique(ids)) == {-1, 0}
    np.testing.assert_array_equal(ids == 0, rgba[..., 3] > 0)


def test_a_pose_is_kept_and_framing_with_intrinsics_fits_the_mesh():
    cam = pa.Camera(intrinsics=K, pose=CAMERA_POSE, width=W, height=H)
    np.testing.assert_allclose(cam.camera_to_world, CAMERA_POSE, atol=1e-12)
    scene = pa.Scene(mesh=sphere(), lights=[pa.DirectionalLight(direction=(0, 0, -1))],
                     camera=pa.Camera(intrinsics=K, width=W, height=H, frame=True))
    with pa.OffscreenRenderer() as r:
        alpha = r.render(scene)[..., 3] > 0
    rows, cols = np.flatnonzero(alpha.any(1)), np.flatnonzero(alpha.any(0))
    assert rows[0] > 0 and cols[0] > 0 and rows[-1] < H - 1 and cols[-1] < W - 1   # whole, inside the view
    # the nearest edge from the principal point (cy = 27.8 rows to the top) is what it fits
    assert rows[0] < 3
    # with_camera(pose=) replaces position/target/up and turns framing off
    moved = scene.with_camera(pose=CAMERA_POSE)
    assert not moved.camera.frame and moved.camera.position == tuple(CAMERA_POSE[:3, 3])


ROTATE_NOT_RIGID = np.diag([2.0, 1.0, 1.0, 1.0]).tolist()


@pytest.mark.parametrize("camera, message", [
    ({"intrinsics": [0.0, 50.0, 10.0, 10.0]}, "[camera].intrinsics: fx must be positive, got 0"),
    ({"intrinsics": [50.0, -1.0, 10.0, 10.0]}, "[camera].intrinsics: fy must be positive"),
    ({"intrinsics": [50.0, 50.0, 10.0]}, "[camera].intrinsics: expected 4 numbers"),
    ({"intrinsics": [50.0, 50.0, 10.0, 10.0], "fov_y": 30.0}, "[camera].intrinsics: stands in place of fov_y"),
    ({"intrinsics": [50.0, 50.0, 10.0, 10.0], "projection": "orthographic"}, "[camera].intrinsics: a pinhole"),
    ({"pose": ROTATE_NOT_RIGID}, "[camera].pose: not a rigid transform"),
    ({"pose": np.diag([1.0, 1.0, -1.0, 1.0]).tolist()}, "[camera].pose: not a rigid transform: the rotation mirrors"),
    ({"pose": np.eye(4).tolist(), "position": [0.0, 0.0, 3.0]}, "[camera].pose: stands in place of position"),
    ({"pose": np.eye(4).tolist(), "frame": True}, "[camera].pose: a pose places the camera"),
    ({"pose": [[1.0, 0.0], [0.0, 1.0]]}, "[camera].pose: expected 4 rows of 4 numbers"),
])
def test_bad_cameras_are_one_line_naming_the_key_from_file_and_api(tmp_path, capsys, camera, message):
    import tomli_w

    body = tomli_w.dumps({"mesh": {"primitive": "icosphere"}, "lights": [{"type": "directional",
                                                                          "direction": [0.0, 0.0, -1.0]}],
                          "camera": {"width": 32, "height": 24, **camera}})
    path = write_scene(tmp_path, body)
    assert cli.main(["render", str(path), "--output", str(tmp_path / "o.png")]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and f"scene.toml: {message}" in err, err
    assert not (tmp_path / "o.png").exists()
    if "stands in place" in message:   # the file's keys; the API's words for the same below
        return
    with pytest.raises(pa.InputError, match=None) as e:
        pa.Camera(width=32, height=24, **camera)
    assert str(e.value).startswith(f"Camera: {message}"), str(e.value)


def test_api_pose_with_position_names_the_key():
    with pytest.raises(pa.InputError, match=r"Camera: \[camera\]\.pose: give pose or position/target/up, "
                                            r"not both \(position is given too\)"):
        pa.Camera(pose=np.eye(4), position=(1.0, 2.0, 3.0))


@pytest.mark.parametrize("pose, message", [
    ([[1.0, 0, 0, 0], [0, 1.0, 0, 0], [0, 0, 0.0, 0], [0, 0, 0, 1]], "pose: not invertible"),
    ([[1.0, 0, 0, 0], [0, 1.0, 0, 0], [0, 0, 1.0, 0], [0, 0.5, 0, 1]], "pose: not an affine transform"),
    ([[50.0, 0, 0, 1e8], [0, 50.0, 0, 0], [0, 0, 50.0, 0], [0, 0, 0, 1]], "pose: vertex 1 lies at"),
])
def test_bad_object_poses_name_the_key(tmp_path, capsys, pose, message):
    import tomli_w

    body = tomli_w.dumps({"objects": [{"primitive": "icosphere", "pose": pose}],
                          "lights": [{"type": "directional", "direction": [0.0, 0.0, -1.0]}],
                          "camera": {"width": 32, "height": 24}})
    path = write_scene(tmp_path, body)
    assert cli.main(["render", str(path), "--output", str(tmp_path / "o.png")]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and f"scene.toml: [objects][0].{message}" in err, err
    with pytest.raises(pa.InputError, match=r"^Object: \[objects\]\." + message):
        pa.Object(sphere(), pose=pose)


def test_object_pose_with_translate_is_refused(tmp_path, capsys):
    import tomli_w

    body = tomli_w.dumps({"objects": [{"primitive": "icosphere", "pose": np.eye(4).tolist(), "scale": 2.0}],
                          "lights": [{"type": "directional", "direction": [0.0, 0.0, -1.0]}]})
    assert cli.main(["render", str(write_scene(tmp_path, body)), "--output", str(tmp_path / "o.png")]) == 2
    assert "[objects][0].pose: stands in place of translate/scale/rotate" in capsys.readouterr().err


def test_a_mirroring_object_pose_keeps_front_faces_front():
    mirrored = np.diag([-1.0, 1.0, 1.0, 1.0])
    plain = pa.Scene(mesh=sphere(), lights=[pa.DirectionalLight(direction=(0, 0, -1))],
                     camera=pa.Camera(width=32, height=24))
    flipped = pa.Scene(objects=[pa.Object(sphere(), pose=mirrored)], lights=plain.lights, camera=plain.camera)
    with pa.OffscreenRenderer() as r:
        a, b = r.render(plain), r.render(flipped)
    # a sphere mirrored in x is the same sphere: the same pixels, none culled
    np.testing.assert_array_equal(a[..., 3], b[..., 3])
    np.testing.assert_allclose(a[..., :3], b[..., :3][:, ::-1], atol=2e-3)   # the mirror image


PYRENDER_SCRIPT = r"""
import json, sys
import numpy as np, trimesh, pyrender
spec = json.loads(sys.stdin.read())
scene = pyrender.Scene()
tm = trimesh.creation.icosphere(subdivisions=2)
for pose in spec["poses"]:
    scene.add(pyrender.Mesh.from_trimesh(tm, smooth=False), pose=np.array(pose))
fx, fy, cx, cy = spec["k"]
cam = pyrender.IntrinsicsCamera(fx=fx, fy=fy, cx=cx, cy=cy, znear=0.1, zfar=20.0)
scene.add(cam, pose=np.array(spec["camera"]))
r = pyrender.OffscreenRenderer(spec["width"], spec["height"])
depth = r.render(scene, flags=pyrender.RenderFlags.DEPTH_ONLY)
r.delete()
np.save(spec["out"], depth)
"""


def test_agrees_with_pyrenders_intrinsics_camera(tmp_path):
    """pyrender renders in a child process (its EGL display would be terminated beside ours):
    the same meshes, poses and K. Its depth buffer is multisampled and resolved to one sample
    per pixel, which is not at the pixel centre (llvmpipe's 4x sample 0 lies 1/8 px left of and
    3/8 px below it): so depth is compared on pixels a pixel away from every silhouette, within
    the depth's change over half a pixel along each axis, and coverage within the silhouette."""
    spec = {"poses": [p.tolist() for p in TRS_POSES], "k": K, "camera": CAMERA_POSE.tolist(), "width": W,
            "height": H, "out": str(tmp_path / "pyrender.npy")}
    env = {**os.environ, "PYOPENGL_PLATFORM": "egl"}
    p = subprocess.run([PYTHON, "-c", PYRENDER_SCRIPT], input=json.dumps(spec), env=env, capture_output=True,
                       text=True, timeout=120)
    assert p.returncode == 0, p.stderr[-2000:]
    theirs = np.load(spec["out"])
    with pa.OffscreenRenderer() as r:
        _, ours, ids = r.render(posed_scene(TRS_POSES), depth=True, ids=True)
    mine, other = np.isfinite(ours), theirs > 0
    # their sample may fall on the other side of an edge within a pixel of it, nowhere else
    edge = ~(interior(mine) | interior(~mine))
    assert ((mine ^ other) & ~edge).sum() == 0 and (mine ^ other).sum() <= 0.5 * edge.sum()
    # a pixel away from every silhouette, one sphere's in front of the other included
    inside = interior(mine) & interior(other) & (interior(ids == 0) | interior(ids == 1))
    assert inside.sum() > 500
    slope = np.zeros_like(ours)   # per axis, the larger change to a neighbour, summed over the axes
    finite = np.where(mine, ours, 0.0)   # inf - inf off the mesh: those pixels are not compared
    for axis in (0, 1):
        fwd = np.abs(np.diff(finite, axis=axis, append=np.take(finite, [-1], axis=axis)))
        bwd = np.abs(np.diff(finite, axis=axis, prepend=np.take(finite, [0], axis=axis)))
        slope += np.maximum(fwd, bwd)
    # measured: at most 0.73 of that bound; K off by OpenCV's half pixel reaches 1.19, a shear
    # (which pyrender drops) ~20
    assert np.all(np.abs(ours - theirs)[inside] <= 0.5 * slope[inside] + 1e-4 * ours[inside])


def test_colour_alone_compiles_the_program_it_compiled_before_and_ids_add_their_own():
    from pyrender_app.gl.program import describe
    from pyrender_app.shading.options import Options

    scene = posed_scene()
    plain, extra = describe(scene, Options()), describe(scene, Options(), depth=True, ids=True)
    assert not {"DEPTH_OUTPUT", "ID_OUTPUT", "ID_SCALE", "OBJECT_IDS"} & set(plain.defines)
    assert extra.defines == {**plain.defines, "DEPTH_OUTPUT": 1, "ID_OUTPUT": 1, "ID_SCALE": 255, "OBJECT_IDS": 1}
    assert extra.key != plain.key
    depth = describe(scene, Options(), depth=True)
    assert depth.defines == {**plain.defines, "DEPTH_OUTPUT": 1}   # no ids attribute, no second output
    one = describe(pa.Scene(mesh=sphere(), lights=scene.lights, camera=scene.camera), Options(), ids=True)
    assert "OBJECT_IDS" not in one.defines   # one object: id 0 everywhere, no attribute


@pytest.mark.parametrize("near", [1e-3, 0.1, 1.0, 3.9])
def test_depth_in_the_colours_alpha_leaves_the_colour_and_coverage_as_they_were(near):
    """depth=True carries s / d in the colour target's alpha (s = program.depth_scale(near)):
    read back, the colour and the coverage are the colour-only render's to the bit, and the
    depth is 1 / (1 / d) of the same draw's d, whatever near is (the mesh starts ~4 away)."""
    from pyrender_app.gl.program import depth_scale

    scene = posed_scene()
    scene = scene.with_camera(near=near)
    with pa.OffscreenRenderer() as r:
        plain = r.render(scene, method="phong")
        rgba, depth, ids = r.render(scene, method="phong", depth=True, ids=True)
        _, depth_only = r.render(scene, method="phong", depth=True)
    assert np.array_equal(rgba, plain) and set(np.unique(rgba[..., 3])) == {0.0, 1.0}
    assert np.array_equal(np.isfinite(depth), rgba[..., 3] == 1.0) and np.array_equal(ids >= 0, rgba[..., 3] == 1.0)
    assert np.array_equal(depth, depth_only)
    s = depth_scale(near)
    assert s <= near / 2 and s > near / 4 and np.log2(s) == int(np.log2(s))
    d = depth[np.isfinite(depth)]
    assert np.array_equal(np.float32(s) / (np.float32(s) / d), np.float32(1) / (np.float32(1) / d))
    # a near no camera check refuses: s stays where s / MAX_DEPTH is a normal float32, never flushed to 0
    from pyrender_app.constants import MAX_DEPTH
    assert np.float32(depth_scale(1e-40)) * (np.float32(1) / np.float32(MAX_DEPTH)) >= np.finfo(np.float32).tiny


def test_ndc_to_pixels_lands_where_k_projects_a_point():
    # the one viewport transform (both engines' rasterizers and the float64 twin use it) after the
    # package's projection, against the pinhole K written here: u = cx + fx x/(-z), v = cy - fy y/(-z)
    from pyrender_app.scene.camera import ndc_to_pixels, view_projection

    cam = pa.Camera(intrinsics=K, pose=CAMERA_POSE, width=W, height=H, near=0.1, far=20.0)
    rng = np.random.default_rng(7)
    local = np.column_stack([rng.uniform(-1, 1, (50, 2)), -rng.uniform(0.5, 8.0, 50)])   # in front
    world = local @ CAMERA_POSE[:3, :3].T + CAMERA_POSE[:3, 3]
    clip = (world - CAMERA_POSE[:3, 3]) @ view_projection(cam)[:, :3].T + view_projection(cam)[:, 3]
    sx, sy = ndc_to_pixels(clip[:, :3] / clip[:, 3:], W, H)
    fx, fy, cx, cy = K
    np.testing.assert_allclose(sx, cx + fx * local[:, 0] / -local[:, 2], atol=1e-9)
    np.testing.assert_allclose(sy, cy - fy * local[:, 1] / -local[:, 2], atol=1e-9)
    corners = ndc_to_pixels(np.array([[-1.0, 1.0], [1.0, -1.0]]), W, H)
    assert corners[0].tolist() == [0.0, W] and corners[1].tolist() == [0.0, H]   # row 0 at the top


def test_ndc_to_pixels_is_written_once():
    import re

    from helpers import REPO

    for path in (REPO / "pyrender_app").rglob("*.py"):
        if path.as_posix().endswith("scene/camera.py"):
            continue
        assert not re.search(r"ndc\[\.\.\., ?0\] \+ 1|1(\.0)? - ndc\[\.\.\., ?1\]", path.read_text()), path


def test_a_released_renderer_draws_ids_again_on_new_targets(ctx):
    """Renderer.release frees the ids target with the others; the next ids draw makes a new one
    and gives the same colour, depth and ids."""
    from pyrender_app.gl.renderer import Renderer
    from pyrender_app.shading.options import Options

    scene = posed_scene()
    r = Renderer(ctx)
    r.draw_scene(scene, Options(), depth=True, ids=True)
    first = r.read_frame(True, True)
    r.release()
    r.draw_scene(scene, Options(), depth=True, ids=True)
    again = r.read_frame(True, True)
    r.release()
    assert all(np.array_equal(a, b) for a, b in zip(first, again)) and (first[2] >= 0).any()



GRID = 64   # a GRID x GRID orthographic view, one object a pixel: MAX_OBJECTS = 4096 of them fit


@functools.lru_cache(maxsize=1)
def pixel_objects() -> tuple:
    """MAX_OBJECTS quads, object i filling pixel i (row i // GRID, column i % GRID), row 0 at the top."""
    from pyrender_app.constants import MAX_OBJECTS

    quad = pa.Mesh(np.array([[-0.4, -0.4, 0], [0.4, -0.4, 0], [0.4, 0.4, 0], [-0.4, 0.4, 0]], float),
                   np.array([[0, 1, 2], [0, 2, 3]]))
    return tuple(pa.Object(quad, pose=((1, 0, 0, i % GRID + 0.5), (0, 1, 0, -(i // GRID) - 0.5), (0, 0, 1, 0),
                                       (0, 0, 0, 1))) for i in range(MAX_OBJECTS))


def pixel_scene(n: int) -> pa.Scene:
    """The first n of pixel_objects, seen face on."""
    return pa.Scene(objects=pixel_objects()[:n], lights=[pa.DirectionalLight(direction=(0, 0, -1))],
                    camera=pa.Camera(projection="orthographic", ymag=GRID / 2, position=(GRID / 2, -GRID / 2, 5),
                                     target=(GRID / 2, -GRID / 2, 0), width=GRID, height=GRID, near=1, far=10))


def test_the_ids_target_is_the_smallest_format_that_holds_every_index():
    """R8 unorm while every index + 1 <= 255, R16 unorm to 65535, R32F (exact to 2^24) beyond;
    each format is its own program (ID_SCALE in the defines) and every scene the validation
    lets through has a format."""
    from pyrender_app.constants import MAX_OBJECTS
    from pyrender_app.gl.program import ID_TARGETS, describe, id_target

    class Counted:   # id_target reads only the number of objects
        def __init__(self, n):
            self.objects = range(n)

    assert [id_target(Counted(n)).dtype for n in (1, 255, 256, 65535, 65536, 1 << 24)] == \
        ["f1", "f1", "nu2", "nu2", "f4", "f4"]
    assert [(t.scale, t.objects) for t in ID_TARGETS] == [(255, 255), (65535, 65535), (1, 1 << 24)]
    assert MAX_OBJECTS <= ID_TARGETS[-1].objects
    with pytest.raises(pa.InputError, match=f"at most {MAX_OBJECTS}"):
        pa.Scene(objects=pixel_objects() + pixel_objects()[:1], lights=pixel_scene(1).lights)
    scales = {describe(pixel_scene(n), ids=True).defines["ID_SCALE"] for n in (255, 256)}
    assert scales == {255, 65535}


@pytest.mark.parametrize("n", [1, 255, 256, 4096])
def test_ids_are_exact_at_every_format_boundary(n):
    """Object i drawn at pixel i: the ids read back are 0 .. n - 1 there and -1 elsewhere, with the
    last index of R8 (254), the first of R16 (255) and every index a scene may hold (4096 objects)."""
    from pyrender_app.constants import MAX_OBJECTS

    assert n <= MAX_OBJECTS == GRID * GRID
    scene = pixel_scene(n)
    want = np.where(np.arange(GRID * GRID) < n, np.arange(GRID * GRID), -1).reshape(GRID, GRID)
    with pa.OffscreenRenderer() as r:
        rgba, ids = r.render(scene, ids=True)
    assert ids.dtype == np.int32 and np.array_equal(ids, want)
    assert np.array_equal(rgba[..., 3] > 0, want >= 0)


def test_every_value_of_each_ids_format_decodes_exactly_on_the_gl(ctx):
    """A full-screen program writes the fragment shader's (index + 1) / ID_SCALE for every index + 1
    of R8 and R16 (and 0 .. 65535 for R32F) into the renderer's own ids target of each format,
    read back by read_frame: every index comes back (the unorm's conversion rounds to nearest)."""
    import moderngl

    from pyrender_app.gl.program import ID_TARGETS
    from pyrender_app.gl.renderer import Renderer

    side = 256   # 65536 pixels, pixel k = row * side + column holds the value k
    prog = ctx.program(vertex_shader="#version 330\nin vec2 p;\nvoid main() { gl_Position = vec4(p, 0.0, 1.0); }",
                       fragment_shader="""#version 330
uniform float scale;
layout(location = 0) out vec4 c;
layout(location = 1) out float id1;
void main() {
    c = vec4(0.0);
    id1 = float(int(gl_FragCoord.y) * 256 + int(gl_FragCoord.x)) / scale;   // main.frag's f_object
}""")
    vbo = ctx.buffer(np.array([-1, -1, -1, 3, 3, -1], "f4"))   # clockwise: the renderer culls the other side
    vao = ctx.vertex_array(prog, [(vbo, "2f", "p")])
    r = Renderer(ctx)
    r.use(pa.Scene(mesh=sphere(), lights=pixel_scene(1).lights, camera=pa.Camera(width=side, height=side)))
    try:
        for t in ID_TARGETS:
            prog["scale"].value = t.scale
            r._begin(r._ids_target(t))
            vao.render(moderngl.TRIANGLES)
            r._drawn_ids = t
            ids = r.read_frame(ids=True)[2].ravel()
            values = min(t.objects + 1, side * side)   # index + 1 from 0 (nothing drawn) to the largest
            assert np.array_equal(ids[:values], np.arange(values) - 1), t
    finally:
        r.release()
        vao.release(), vbo.release(), prog.release()
