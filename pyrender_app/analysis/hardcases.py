"""The hard-case catalogue: scenes where the paper's formulas divide
by something that vanishes, raise a base above 1, or lose float32 precision.

Each case is built by code: most as Scene dataclasses over arrays
(mesh.mesh_from_arrays), two through the real loader (a TOML file and an OBJ
written into a temporary folder). Images are small (65x49 or 64x48): an odd
size puts a pixel centre exactly on the optical axis, where several cases put
their singular point. `stress` renders each with every method; the tests in
tests/test_hardcases.py hold every guarded output finite.
"""

from __future__ import annotations

import tempfile
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Callable

import numpy as np

from ..shading import methods as M
from ..scene import primitives
from ..atomic import write_text
from ..scene.mesh import mesh_from_arrays
from ..scene.scene import Camera, DirectionalLight, Material, PointLight, Scene, SpotLight, load_scene

ALL_VECTORS = ("exact", "reflect", "reflect-literal")


@dataclass(frozen=True)
class HardCase:
    name: str
    why: str
    build: Callable[[Path], Scene]      # argument: a scratch folder for mesh/scene files
    vectors: tuple = ("exact",)         # vector modes worth rendering (positional lights / local viewer: all)
    highlights: tuple = (M.DEFAULT_HIGHLIGHT,)
    bounded: bool = True                # False: the exact answer is undefined somewhere (N = 0,
                                        # F = P) or float32 cannot resolve it (R.V = 1 at n = 1e6),
                                        # so no bound against float64 phong is claimed for exact methods

    def scene(self, folder: Path | None = None) -> Scene:
        if folder is not None:
            return self.build(Path(folder))
        with tempfile.TemporaryDirectory(prefix="pyrender-hardcase-") as d:
            return self.build(Path(d))


# --- geometry helpers -------------------------------------------------------

def _grid(nx, ny, size=(2.0, 2.0)):
    """Vertices and CCW (seen from +z) faces of a grid in the z = 0 plane."""
    return primitives.plane(size, (nx, ny))


def _icosphere(subdivisions=3, radius=1.0):
    v, f = primitives.icosphere(subdivisions=subdivisions, radius=radius)
    return v, f, v / np.linalg.norm(v, axis=1, keepdims=True)


def _unit(v):
    v = np.asarray(v, np.float64)
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def _cam(position=(0.0, 0.0, 2.5), target=(0.0, 0.0, 0.0), up=(0.0, 1.0, 0.0), fov_y=40.0,
         width=65, height=49, near=0.01, far=100.0, viewer="infinite") -> Camera:
    return Camera(position=tuple(map(float, position)), target=tuple(map(float, target)),
                  up=tuple(map(float, up)), fov_y=fov_y, width=width, height=height,
                  near=near, far=far, viewer=viewer)


def _dir(direction, intensity=1.0, color=(1.0, 1.0, 1.0)) -> DirectionalLight:
    return DirectionalLight(direction=tuple(map(float, direction)), intensity=intensity, color=color)


def _point(position, attenuation=None, intensity=1.0) -> PointLight:
    return PointLight(position=tuple(map(float, position)),
                      attenuation=None if attenuation is None else tuple(map(float, attenuation)),
                      intensity=intensity)


def _spot(position, direction, exponent, attenuation=None, intensity=1.0) -> SpotLight:
    return SpotLight(position=tuple(map(float, position)), direction=tuple(map(float, direction)),
                     exponent=float(exponent), intensity=intensity,
                     attenuation=None if attenuation is None else tuple(map(float, attenuation)))


MAT = Material(color=(0.8, 0.6, 0.4), ka=0.05, kd=0.7, ks=0.5, shininess=40.0)
FILL = _dir((-0.3, -0.4, -1.0), intensity=0.6)


def _scene(name, mesh, lights, camera, material=MAT) -> Scene:
    return Scene(path=f"<hardcase {name}>", mesh=mesh, material=material, lights=tuple(lights),
                 camera=camera)


# --- the cases ----------------------------------------------------------------

def _opposite_normals(_):
    # one quad filling the frame; left corners N = +z, right corners N = -z
    v = np.array([[-1, -1, 0], [1, -1, 0], [1, 1, 0], [-1, 1, 0]], np.float64)
    f = np.array([[0, 1, 2], [0, 2, 3]])
    n = np.array([[0, 0, 1], [0, 0, -1], [0, 0, -1], [0, 0, 1]], np.float64)
    return _scene("opposite_normals", mesh_from_arrays(v, f, n), [FILL], _cam())


def _normals_away(_):
    # a fan: centre N = -z (away from the face normal +z), rim N = +z
    k = 8
    ang = 2 * np.pi * np.arange(k) / k
    v = np.vstack([[0.0, 0.0, 0.0], np.column_stack([1.4 * np.cos(ang), 1.4 * np.sin(ang), np.zeros(k)])])
    f = np.array([[0, 1 + i, 1 + (i + 1) % k] for i in range(k)])
    n = np.vstack([[0.0, 0.0, -1.0], np.tile([0.0, 0.0, 1.0], (k, 1))])
    return _scene("normals_away", mesh_from_arrays(v, f, n), [FILL], _cam())


def _coarse_tetrahedron(_):
    v = _unit([[1, 1, 1], [1, -1, -1], [-1, 1, -1], [-1, -1, 1]])
    f = np.array([[0, 1, 2], [0, 3, 1], [0, 2, 3], [1, 3, 2]])
    return _scene("coarse_tetrahedron", mesh_from_arrays(v, f, v.copy()), [FILL],
                  _cam(position=(0.4, 0.7, 3.0), fov_y=45.0, width=64, height=48))


def _grazing_light(_):
    v, f, n = _icosphere(3)
    # the light travels along -x: L = +x, the terminator runs down the middle of the disc
    return _scene("grazing_light", mesh_from_arrays(v, f, n), [_dir((-1.0, 0.0, 0.0))],
                  _cam(position=(0.0, 0.0, 3.2), fov_y=45.0, width=64, height=48))


def _shininess(n_exp):
    def build(_):
        v, f, nn = _icosphere(3)
        mat = replace(MAT, ks=1.0, kd=0.4, shininess=float(n_exp))
        return _scene(f"shininess_{n_exp}", mesh_from_arrays(v, f, nn), [_dir((-0.2, -0.3, -1.0))],
                      _cam(position=(0.0, 0.0, 3.2), fov_y=45.0, width=64, height=48), mat)
    return build


def _rv_above_one(_):
    # N = +z everywhere and V the mirror image of L: R.V = 1 at every pixel
    # in exact arithmetic; float32 rounds about half of them a step above 1.
    v, f = _grid(4, 4)
    n = np.tile([0.0, 0.0, 1.0], (len(v), 1))
    L = _unit([0.3, 0.2, 1.0])
    eye = 2.5 * np.array([-L[0], -L[1], L[2]])
    mat = Material(color=(0.8, 0.6, 0.4), ka=0.0, kd=0.2, ks=0.5, shininess=1e6)
    return _scene("rv_above_one", mesh_from_arrays(v, f, n), [_dir(-L)],
                  _cam(position=eye, fov_y=30.0, width=64, height=48), mat)


def _bowl(n=4, depth=0.35):
    """A concave grid z = depth (x^2 + y^2) with its analytic normals: a light on it lights it."""
    v, f = _grid(n, n)
    v[:, 2] = depth * (v[:, 0] ** 2 + v[:, 1] ** 2)
    return mesh_from_arrays(v, f, _unit(np.column_stack([-2 * depth * v[:, 0], -2 * depth * v[:, 1],
                                                         np.ones(len(v))])))


def _point_light_on_vertex(_):
    mesh = _bowl()   # vertices every 0.5: the bottom (0, 0, 0) is one of them
    return _scene("point_light_on_vertex", mesh, [_point((0.0, 0.0, 0.0), attenuation=(1.0, 0.0, 1.0)), FILL],
                  _cam(position=(0.0, -1.2, 2.2), fov_y=50.0))


def _point_light_at_centroid(_):
    mesh = _bowl(3)
    c = mesh.centroids()[7]
    return _scene("point_light_at_centroid", mesh, [_point(c, attenuation=(1.0, 0.5, 0.0)), FILL],
                  _cam(position=(0.0, -1.2, 2.2), fov_y=50.0))


def _spot_pointing_away(_):
    v, f = _grid(4, 4)
    n = np.tile([0.0, 0.0, 1.0], (len(v), 1))
    # 1 above the plane, shining up (away): S = -z, L ~ +z below it, so S + L ~ 0;
    # the paper's literal H = S + (F - P) is exactly 0 right under the light.
    return _scene("spot_pointing_away", mesh_from_arrays(v, f, n),
                  [_spot((0.0, 0.0, 1.0), (0.0, 0.0, 1.0), 2.0), FILL], _cam(position=(0.0, 0.0, 3.0)))


def _spot_exponent_zero(_):
    v, f = _grid(4, 4)
    n = np.tile([0.0, 0.0, 1.0], (len(v), 1))
    # aimed sideways: half the plane is behind the spot (S.L < 0, base clamped to 0) and 0^0 = 1
    return _scene("spot_exponent_zero", mesh_from_arrays(v, f, n),
                  [_spot((0.0, 0.0, 0.6), (1.0, 0.0, -0.3), 0.0, attenuation=(1.0, 0.0, 0.5))],
                  _cam(position=(0.0, 0.0, 3.0)))


def _local_viewer_touching(_):
    v, f = _grid(8, 8, (4.0, 4.0))
    n = _unit(np.column_stack([0.15 * v[:, 0], 0.15 * v[:, 1], np.ones(len(v))]))
    cam = _cam(position=(0.0, 0.0, 1e-3), target=(1e-3, 5e-4, 0.0), fov_y=100.0, near=1e-5, far=10.0,
               viewer="local")
    return _scene("local_viewer_touching", mesh_from_arrays(v, f, n),
                  [_point((0.5, 0.4, 0.6), attenuation=(1.0, 0.2, 0.0))], cam)


def _sphere_scene(name, offset=0.0, scale=1.0):
    v, f, n = _icosphere(3)
    o = np.full(3, offset, np.float64)
    mesh = mesh_from_arrays(v * scale + o, f, n)
    cam = _cam(position=o + scale * np.array([0.3, 0.6, 3.0]), target=o, fov_y=45.0, width=64, height=48,
               near=0.01 * scale, far=100.0 * scale, viewer="local")
    lights = [_point(o + scale * np.array([1.5, 1.8, 2.0]), attenuation=(1.0, 0.2 / scale, 0.0)), FILL]
    return _scene(name, mesh, lights, cam)


def _translated(_):
    return _sphere_scene("translated_1e5", offset=1e5)


def _scaled(s):
    return lambda _: _sphere_scene(f"scaled_{s:g}", scale=s)


def _write_obj(path: Path, v, f, n):
    lines = ["v " + " ".join(repr(float(x)) for x in row) for row in v]
    lines += ["vn " + " ".join(repr(float(x)) for x in row) for row in n]
    lines += [f"f {a + 1}//{a + 1} {b + 1}//{b + 1} {c + 1}//{c + 1}" for a, b, c in f]
    write_text(path, "\n".join(lines) + "\n")   # a full disk names the file


_FILE_SCENE = """
[mesh]
path = "{mesh}"
normals = "file"

[material]
color = [0.8, 0.6, 0.4]
shininess = 40.0

[[lights]]
type = "directional"
direction = [-0.3, -0.4, -1.0]

[[lights]]
type = "point"
position = [0.8, 0.6, 1.2]
attenuation = [1.0, 0.3, 0.0]

[camera]
position = [0.2, -0.6, 2.6]
fov_y = 45.0
width = 64
height = 48
viewer = "local"
"""


def _degenerate_triangles(folder: Path):
    v, f = _grid(4, 4)
    n = _unit(np.column_stack([0.2 * v[:, 0], 0.2 * v[:, 1], np.ones(len(v))]))
    k = len(v)
    extra_v = np.array([[0.3, 0.3, 0.0], [0.3, 0.3, 0.0], [0.3, 0.3, 0.0],     # three corners on one point
                        [-1.0, -0.2, 0.0], [0.0, -0.2, 0.0], [1.0, -0.2, 0.0]])  # collinear, across the plane
    extra_n = np.tile([0.0, 0.0, 1.0], (len(extra_v), 1))
    extra_f = np.array([[k, k + 1, k + 2], [k + 3, k + 4, k + 5], [5, 5, 6], [7, 8, 7]])  # + repeated indices
    path = folder / "degenerate.obj"
    _write_obj(path, np.vstack([v, extra_v]), np.vstack([f, extra_f]), np.vstack([n, extra_n]))
    scene_path = folder / "degenerate.toml"
    write_text(scene_path, _FILE_SCENE.format(mesh=path.name))
    return load_scene(scene_path)


def _non_unit_file_normals(folder: Path):
    v, f, n = _icosphere(2)
    lengths = 10.0 ** np.random.default_rng(5).uniform(-3, 3, len(v))   # 1e-3 .. 1e3
    path = folder / "nonunit.obj"
    _write_obj(path, v, f, n * lengths[:, None])
    scene_path = folder / "nonunit.toml"
    write_text(scene_path, _FILE_SCENE.format(mesh=path.name))
    return load_scene(scene_path)


def _long_thin_triangles(_):
    # 24 strips 0.1 high and 200 wide (the frame is ~2 wide): every triangle
    # crosses the whole frame and is clipped; the normals swing +-35 degrees
    # from one long edge to the other.
    rows = 24
    ys = np.linspace(-1.2, 1.2, rows + 1)
    v = np.array([[x, y, 0.0] for y in ys for x in (-100.0, 100.0)])
    tilt = np.where(np.arange(rows + 1) % 2 == 0, 0.7, -0.7)
    n = _unit(np.column_stack([np.zeros(2 * (rows + 1)), np.repeat(tilt, 2), np.ones(2 * (rows + 1))]))
    f = []
    for r in range(rows):
        a, b, c, d = 2 * r, 2 * r + 1, 2 * r + 3, 2 * r + 2
        f += [[a, b, c], [a, c, d]]
    return _scene("long_thin_triangles", mesh_from_arrays(v, np.array(f), n),
                  [_point((0.3, 0.2, 0.8), attenuation=(1.0, 0.0, 0.4)), FILL],
                  _cam(position=(0.0, 0.0, 2.8), fov_y=45.0, width=64, height=48, viewer="local"))


def _backlight(_):
    v, f, n = _icosphere(3)
    eye = np.array([0.0, 0.0, 3.2])
    # the light shines from behind the sphere straight at the camera: L = -V exactly
    return _scene("backlight", mesh_from_arrays(v, f, n), [_dir(eye), _dir((-1.0, -0.5, -0.5), 0.5)],
                  _cam(position=eye, fov_y=45.0, width=64, height=48))


CASES = (
    HardCase("opposite_normals", "Left corners have N = +z and right corners N = -z, so the interpolated "
             "N passes through 0 down the middle of the quad: N.N = 0 in Eq. 2, 5, 10.",
             _opposite_normals, bounded=False),
    HardCase("normals_away", "The fan's centre normal faces away from the face normal (-n), so "
             "H = n + N is 0 at the centre pixel and N = 0 on a ring: H.H = 0 in Eq. 27/29.",
             _normals_away, bounded=False),
    HardCase("coarse_tetrahedron", "Four triangles with radial normals 109.5 degrees apart: the "
             "interpolated N shrinks to length 1/3 at face centres, far from what newton and "
             "unnormalized assume.", _coarse_tetrahedron),
    HardCase("grazing_light", "The light is perpendicular to the view, so N.L crosses 0 across the "
             "disc and rounding decides the diffuse gate pixel by pixel.", _grazing_light),
    HardCase("shininess_1", "Shininess 1: the highlight is as wide as the diffuse term and every "
             "negative R.V is clamped before the power.", _shininess(1)),
    HardCase("shininess_10000", "Shininess 10000: a float32 rounding of R.V near 1 changes (R.V)^n by "
             "n times as much, so exact methods differ from float64 in the highlight.", _shininess(10000)),
    HardCase("rv_above_one", "V is L mirrored about N = +z, so R.V = 1 at every pixel and float32 rounds "
             "about half of them above 1: unclamped, pow(1 + ulp, 1e6) exceeds the largest highlight.",
             _rv_above_one, bounded=False),
    HardCase("point_light_on_vertex", "A point light sits exactly on a mesh vertex: F - P = 0 there, "
             "so L = (F - P)/|F - P| (Eq. 35) is 0/0 at that vertex for Gouraud and hybrid.",
             _point_light_on_vertex, vectors=ALL_VECTORS, bounded=False),
    HardCase("point_light_at_centroid", "A point light sits on a triangle's centroid c, so the per-triangle "
             "reflect scale k = 1/|F - c| and the point light's wrap axis divide by 0.",
             _point_light_at_centroid, vectors=ALL_VECTORS, bounded=False),
    HardCase("spot_pointing_away", "A spot 1 above the plane shines away from it: S = -L, so H = S + L is "
             "near 0 (Eq. 36/37), and exactly 0 under the light in the paper's literal form.",
             _spot_pointing_away, vectors=ALL_VECTORS),
    HardCase("spot_exponent_zero", "A spot with exponent 0 aimed sideways: half the plane is behind it, "
             "where the clamped base is 0 and 0^0 must give 1, not pow's exp2(0 * -inf) = NaN.",
             _spot_exponent_zero, vectors=ALL_VECTORS),
    HardCase("local_viewer_touching", "A local viewer 1e-3 above a plane of 0.5-wide triangles: E - P "
             "is tiny and varies fast, and the reflect scale 1/|E - c| is set by far-away centroids.",
             _local_viewer_touching, vectors=ALL_VECTORS),
    HardCase("translated_1e5", "Sphere, camera and light all moved by 1e5: in float32 world coordinates "
             "F - P and E - P would cancel to a few bits; camera-relative positions keep them.",
             _translated, vectors=ALL_VECTORS),
    HardCase("scaled_1e-4", "Everything scaled by 1e-4: |F - P| ~ 1e-4, so the paper's literal "
             "H = S + (F - P) is almost S and squared lengths reach 1e-8.", _scaled(1e-4),
             vectors=ALL_VECTORS),
    HardCase("scaled_1e4", "Everything scaled by 1e4: |F - P| ~ 1e4 and squared lengths reach 1e8; the "
             "literal wrap's H = S + (F - P) is almost F - P.", _scaled(1e4), vectors=ALL_VECTORS),
    HardCase("degenerate_triangles", "The OBJ holds zero-area triangles (three corners on one point, "
             "collinear corners, repeated indices): no geometric normal, no pixels, but their corners "
             "still run through the vertex shader.", _degenerate_triangles, vectors=ALL_VECTORS),
    HardCase("non_unit_file_normals", "The OBJ's normals have lengths from 1e-3 to 1e3; loading must "
             "normalize them, or interpolation weights them by length.", _non_unit_file_normals,
             vectors=ALL_VECTORS),
    HardCase("long_thin_triangles", "Strips 200 wide and 0.1 high cross the whole frame and are clipped; "
             "perspective-correct interpolation runs over long spans with fast-turning normals.",
             _long_thin_triangles, vectors=ALL_VECTORS),
    HardCase("backlight", "The light shines from behind the sphere straight at the camera: L = -V "
             "exactly, so Blinn's half vector normalize(L + V) is 0/0.", _backlight,
             highlights=M.HIGHLIGHTS),
)

BY_NAME = {c.name: c for c in CASES}
