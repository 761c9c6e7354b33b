"""Scene file (TOML, docs/scene-format.md) -> validated, immutable Scene.

Each TOML table is a class (Material, the typed lights, Camera; Mesh in
mesh.py), each key a keyword argument with the same default, checked by the
same code (validate.py) whether it comes from a file or from Python. Every error
names the file (or the class) and the key: `scene.toml: [lights][0].direction: ...`.
Every key is optional with the default docs/scene-format.md gives, except the
mesh source, the lights, each light's type, and its direction or position.
Ranges come from pyrender_app/constants.py.
"""

from __future__ import annotations

import inspect
import math
from types import SimpleNamespace
from dataclasses import InitVar, dataclass, field, fields, replace
from typing import ClassVar, Optional
from pathlib import Path

try:
    import tomllib
except ModuleNotFoundError:  # Python 3.10
    import tomli as tomllib

import numpy as np

from .camera import ORTHOGRAPHIC, PROJECTIONS, camera_pose, frame_half_angle, look_from_pose, pose_problem
from ..constants import MAX_ATTEN, MAX_COEFF, MAX_COORD, MAX_DEPTH, MAX_FOCAL, MAX_INTENSITY, MAX_LIGHTS, MAX_OBJECTS, MAX_SECTIONS, MAX_SHININESS, MAX_SIZE, MAX_SPOT_EXPONENT, MAX_SUBDIVISIONS, MAX_YMAG, MIN_FOV_Y, MIN_PARALLEL_SINE, MIN_POSE_SINGULAR_RATIO, MIN_YMAG_RATIO, POSE_TOLERANCE, MIN_PRIMITIVE_SIZE, MIN_SECTIONS
from .arguments import api, api_class
from .budget import check_triangles
from ..errors import InputError
from .mesh import NORMAL_MODES, PRIMITIVE_ALIASES, PRIMITIVE_KEYS, Mesh, file_objects, load_mesh, merged, mesh_keys
from .validate import Reader, file_path, key_name, labelled, plain, reader_for, show, show_object

__all__ = ["Scene", "Object", "Material", "DirectionalLight", "PointLight", "SpotLight", "Camera", "NORMAL_MODES",
           "VIEWERS", "LIGHT_CLASSES", "load_scene", "parse_scene", "load_objects"]

VIEWERS = ("infinite", "local")


def _check(obj, where: str, check) -> None:
    """Run a table's check over a class's keyword values and keep what it returns (tuples of floats)."""
    r = reader_for(obj, where, {f.name: getattr(obj, f.name) for f in fields(obj)})
    for k, v in check(r).items():
        object.__setattr__(obj, k, v)


def _check_material(r: Reader) -> dict:
    return {
        "color": r.vector("color", None, lo=0.0, hi=MAX_COEFF),
        "specular_color": r.vector("specular_color", None, lo=0.0, hi=MAX_COEFF),
        "ka": r.number("ka", None, lo=0.0, hi=MAX_COEFF),
        "kd": r.number("kd", None, lo=0.0, hi=MAX_COEFF),
        "ks": r.number("ks", None, lo=0.0, hi=MAX_COEFF),
        "shininess": r.number("shininess", None, lo=0.0, hi=MAX_SHININESS, lo_open=True),
    }


@api_class
@dataclass(frozen=True)
class Material:
    """[material]: Phong's coefficients (Eq. 1). color: diffuse and ambient albedo C (linear RGB);
    ka ambient, kd diffuse, ks specular, shininess n. Bad values raise InputError."""
    color: tuple = (1.0, 1.0, 1.0)
    specular_color: tuple = (1.0, 1.0, 1.0)
    ka: float = 0.05
    kd: float = 0.7
    ks: float = 0.5
    shininess: float = 40.0

    def __post_init__(self):
        _check(self, "[material]", _check_material)


def _radiance(light) -> np.ndarray:
    return light.intensity * np.asarray(light.color, dtype=np.float64)


def _toward(direction) -> np.ndarray:
    """-normalize(direction): L of a directional light, S of a spot light."""
    d = np.asarray(direction, dtype=np.float64)
    return -d / np.linalg.norm(d)


def _attenuation(r: Reader):
    if r.raw("attenuation") is None:
        return None   # not computed at all
    a = r.vector("attenuation", None, lo=0.0, hi=MAX_ATTEN)
    if sum(a) <= 0.0:
        r.fail("attenuation", "c0 + c1 + c2 must be positive")
    if a[0] <= 0.0:
        r.fail("attenuation", "c0 must be positive (1/(c0 + c1 d + c2 d^2) at d = 0)")
    return a


# every light key's check, in the order a [[lights]] table is read
_LIGHT_CHECKS = {
    "direction": lambda r: r.vector("direction", None, nonzero=True, bound=MAX_COORD),
    "position": lambda r: r.vector("position", None, bound=MAX_COORD),
    "exponent": lambda r: r.number("exponent", None, lo=0.0, hi=MAX_SPOT_EXPONENT),
    "attenuation": _attenuation,
    "color": lambda r: r.vector("color", None, lo=0.0, hi=MAX_COEFF),
    "intensity": lambda r: r.number("intensity", None, lo=0.0, hi=MAX_INTENSITY),
}


def _check_light(r: Reader, keys=None) -> dict:
    return {k: check(r) for k, check in _LIGHT_CHECKS.items() if (k in r.table if keys is None else k in keys)}


class _Light:
    def __post_init__(self):
        _check(self, "[lights]", _check_light)

    radiance = property(_radiance)


# Typed lights, each with only its own fields (as pyrender's). `type` is the
# scene file's name for the class (docs/scene-format.md: [[lights]]).

@api_class
@dataclass(frozen=True)
class DirectionalLight(_Light):
    """[[lights]] type = "directional": parallel light travelling along `direction` (required)."""
    direction: tuple = None          # the way the light travels; required
    color: tuple = (1.0, 1.0, 1.0)
    intensity: float = 1.0
    type: ClassVar[str] = "directional"
    positional: ClassVar[bool] = False

    @property
    def toward_light(self) -> np.ndarray:
        """L = -normalize(direction)."""
        return _toward(self.direction)


@api_class
@dataclass(frozen=True)
class PointLight(_Light):
    """[[lights]] type = "point": light at `position` F (required); attenuation (c0, c1, c2) gives
    1/(c0 + c1 d + c2 d^2), None computes none."""
    position: tuple = None           # F; required
    attenuation: Optional[tuple] = None
    color: tuple = (1.0, 1.0, 1.0)
    intensity: float = 1.0
    type: ClassVar[str] = "point"
    positional: ClassVar[bool] = True


@api_class
@dataclass(frozen=True)
class SpotLight(_Light):
    """[[lights]] type = "spot": a point light at `position` aimed along `direction` (both required),
    with Warn's falloff (S.L)^exponent."""
    position: tuple = None           # F; required
    direction: tuple = None          # the way the light travels; required
    exponent: float = 20.0           # Warn's n in (S.L)^n
    attenuation: Optional[tuple] = None
    color: tuple = (1.0, 1.0, 1.0)
    intensity: float = 1.0
    type: ClassVar[str] = "spot"
    positional: ClassVar[bool] = True

    @property
    def toward_light(self) -> np.ndarray:
        """S = -normalize(direction)."""
        return _toward(self.direction)


LIGHT_CLASSES = {cls.type: cls for cls in (DirectionalLight, PointLight, SpotLight)}


def _check_camera(r: Reader) -> dict:
    cam = {
        "position": r.vector("position", None, bound=MAX_COORD),
        "target": r.vector("target", None, bound=MAX_COORD),
        "up": r.vector("up", None, nonzero=True, bound=MAX_COORD),
        "projection": r.choice("projection", None, PROJECTIONS),
        "fov_y": r.number("fov_y", None, lo=MIN_FOV_Y, hi=180.0, hi_open=True),
        "ymag": r.number("ymag", None, lo=0.0, hi=MAX_YMAG, lo_open=True),
        "intrinsics": None if r.raw("intrinsics") is None else r.vector("intrinsics", None, n=4, bound=MAX_COORD),
        "width": r.integer("width", None, 1, MAX_SIZE),
        "height": r.integer("height", None, 1, MAX_SIZE),
        "near": r.number("near", None, lo=0.0, hi=MAX_DEPTH, lo_open=True),
        "far": r.number("far", None, lo=0.0, hi=MAX_DEPTH, lo_open=True),
        "viewer": r.choice("viewer", None, VIEWERS),
        "frame": r.boolean("frame", None),
    }
    if 1.0 / cam["ymag"] > MAX_FOCAL:
        r.fail("ymag", f"{cam['ymag']:g} is too small: the projection overflows float32")
    if cam["far"] <= cam["near"]:
        r.fail("far", f"must be greater than near ({cam['near']:g}), got {cam['far']:g}")
    if cam["intrinsics"] is not None:
        _check_intrinsics(r, cam)
    fwd = np.subtract(cam["target"], cam["position"])
    if not np.linalg.norm(fwd) > 0:
        r.fail("target", "must differ from position")
    if np.linalg.norm(np.cross(fwd / np.linalg.norm(fwd), cam["up"])) < MIN_PARALLEL_SINE * np.linalg.norm(cam["up"]):
        r.fail("up", "must not be parallel to target - position")
    return cam


def _check_intrinsics(r: Reader, cam: dict) -> None:
    fx, fy, cx, cy = cam["intrinsics"]
    for name, f, size in (("fx", fx, cam["width"]), ("fy", fy, cam["height"])):
        if not f > 0:
            r.fail("intrinsics", f"{name} must be positive, got {f:g}")
        if 2.0 * f / size > MAX_FOCAL:
            r.fail("intrinsics", f"{name} = {f:g} is too large: the projection overflows float32")
    if cam["projection"] != PROJECTIONS[0]:
        r.fail("intrinsics", f"a pinhole camera's; projection = \"{cam['projection']}\" takes ymag")
    if cam["frame"] and frame_half_angle(SimpleNamespace(**cam)) <= 0:
        r.fail("frame", f"true needs the principal point ({cx:g}, {cy:g}) inside the {cam['width']}x"
                        f"{cam['height']} image")


_POSED = ("position", "target", "up")   # the keys a camera pose stands in place of


def _place_by_pose(cam, pose) -> None:
    """Camera(pose=M): position, target and up from the rigid matrix M, which they must not contradict."""
    r = reader_for(cam, "[camera]", {"pose": pose})
    m = r.matrix("pose", bound=MAX_COORD)
    problem = pose_problem(m)
    if problem:
        r.fail("pose", problem)
    for key in _POSED:
        if plain(getattr(cam, key)) != list(Camera.__dataclass_fields__[key].default):
            r.fail("pose", f"give pose or position/target/up, not both ({key} is given too)")
    if cam.frame:
        r.fail("pose", "a pose places the camera: frame = true would move it (leave frame off)")
    for key, v in look_from_pose(m).items():
        object.__setattr__(cam, key, v)


@api_class
@dataclass(frozen=True)
class Camera:
    """[camera]: look-at and projection (as gluLookAt / gluPerspective / glOrtho).
    projection "perspective" takes fov_y (degrees, vertical), "orthographic" ymag (half
    the view's height in world units, as pyrender's OrthographicCamera); each ignores
    the other's key. intrinsics (fx, fy, cx, cy) in pixels, pyrender's IntrinsicsCamera, stand
    in place of fov_y (docs/scene-format.md: intrinsics). pose, a 4x4 rigid camera-to-world
    matrix (OpenGL axes, as pyrender's camera pose), stands in place of position/target/up,
    which it sets (camera_to_world gives it back). viewer "infinite" (V constant) or "local"
    (V = E - P). frame=True places the camera to fit the mesh: it looks at the mesh's
    bounding-sphere centre from the direction of position relative to target, at the
    distance (perspective) or ymag (orthographic) where the sphere fits the view."""
    position: tuple = (0.0, 0.0, 3.0)
    target: tuple = (0.0, 0.0, 0.0)
    up: tuple = (0.0, 1.0, 0.0)
    projection: str = "perspective"
    fov_y: float = 45.0
    ymag: float = 1.0
    width: int = 800
    height: int = 600
    near: float = 0.01
    far: float = 100.0
    viewer: str = "infinite"
    frame: bool = False
    intrinsics: Optional[tuple] = None   # (fx, fy, cx, cy) in pixels: in place of fov_y
    pose: InitVar[Optional[tuple]] = None   # 4x4 camera-to-world: sets position, target, up

    def __post_init__(self, pose):
        if pose is not None:
            _place_by_pose(self, pose)
        _check(self, "[camera]", _check_camera)

    @property
    def camera_to_world(self) -> np.ndarray:
        """4x4 float64 camera-to-world matrix (OpenGL axes: right, up, back, eye as columns), the
        pose the render uses: a given pose back, re-orthonormalized."""
        return camera_pose(self)


def _check_lights(where: str, lights) -> tuple:
    try:
        lights = (lights,) if isinstance(lights, _Light) else tuple(lights)   # one light needs no list
    except TypeError:
        raise InputError(where, f"lights: expected a light or a list of lights, got {show_object(lights)}") from None
    if not lights:
        if where == "Scene":
            raise InputError(where, "lights: at least one light is required, e.g. "
                                    "lights=[pyrender_app.DirectionalLight(direction=(0, -1, -1))]")
        raise InputError(where, "[[lights]]: at least one light is required")
    if len(lights) > MAX_LIGHTS:
        raise InputError(where, f"{'lights' if where == 'Scene' else '[[lights]]'}: {len(lights)} lights, "
                                f"at most {MAX_LIGHTS} are supported")
    return lights


def min_ymag(mesh: Mesh) -> float:
    """The smallest orthographic ymag a mesh can be drawn at, in its units (MIN_YMAG_RATIO)."""
    return MIN_YMAG_RATIO * mesh.extent()


def _up3(x: float) -> str:
    """x to 3 significant digits, rounded up: a lower bound an error message advises."""
    step = 10.0 ** (math.floor(math.log10(x)) - 2)
    return f"{math.ceil(x / step) * step:.3g}"


def require_scene(where: str, scene) -> None:
    """InputError naming the function unless `scene` is a Scene."""
    if not isinstance(scene, Scene):
        hint = " (pa.load_scene(path) reads a scene file)" if isinstance(scene, (str, Path)) else ""
        raise InputError(where, f"scene: expected a pyrender_app.Scene, got {show_object(scene)}{hint}")


def _object_pose(obj, pose) -> tuple:
    """[[objects]] pose checked: an affine 4x4 (last row 0 0 0 1) whose 3x3 part is invertible
    well enough to turn normals (a rotation, scale, shear or mirror, and a translation)."""
    r = reader_for(obj, "[objects]", {"pose": pose})
    m = r.matrix("pose", bound=MAX_COORD)
    a = np.asarray(m, np.float64)
    if np.abs(a[3] - (0.0, 0.0, 0.0, 1.0)).max() > POSE_TOLERANCE:
        r.fail("pose", f"not an affine transform: the last row must be [0, 0, 0, 1], got {list(m[3])}")
    sv = np.linalg.svd(a[:3, :3], compute_uv=False)
    if not sv[-1] > MIN_POSE_SINGULAR_RATIO * sv[0]:
        r.fail("pose", "not invertible: its 3x3 part flattens the object (smallest singular value "
                       f"{sv[-1]:.3g} of largest {sv[0]:.3g})")
    return m


@api_class
@dataclass(frozen=True)
class Object:
    """[[objects]]: a mesh, its own material (None: the scene's [material]) and its pose, a 4x4
    object-to-world matrix (None: the mesh as it is). `placed` is the mesh in the world."""
    mesh: Mesh
    material: Optional[Material] = None
    pose: Optional[tuple] = None

    def __post_init__(self):
        if not isinstance(self.mesh, Mesh):
            hint = ": make one with pyrender_app.Mesh.from_trimesh(mesh)" \
                if type(self.mesh).__module__.split(".")[0] == "trimesh" else ""
            raise InputError("Object", f"mesh: expected a pyrender_app.Mesh, got {show_object(self.mesh)}{hint}")
        if self.material is not None and not isinstance(self.material, Material):
            raise InputError("Object", f"material: expected a pyrender_app.Material or None, "
                                       f"got {show_object(self.material)}")
        placed = self.mesh
        if self.pose is not None:
            object.__setattr__(self, "pose", _object_pose(self, self.pose))
            r = reader_for(self, "[objects]", {})
            placed = self.mesh.posed(np.asarray(self.pose, np.float64), r.file, f"{r.where}.pose")
        object.__setattr__(self, "placed", placed)


class _Objects(tuple):
    """The objects as a Scene holds them, with their merged mesh: dataclasses.replace hands both back,
    and `one` says the scene was given mesh= (a replaced mesh then replaces the object's)."""
    merged: Mesh
    one: bool


@api_class
@dataclass(frozen=True)
class Scene:
    """One or more objects, one or more lights and a camera (the scene file's tables).

    `Scene(mesh=, material=)` is one object; `Scene(objects=[Object(mesh, material), ...],
    material=)` several, `material` the default of those without their own. `mesh` is then
    the objects' meshes merged in order (what every stage draws), `materials` the distinct
    materials and `face_material()` each triangle's row of them.
    path names the scene in messages and reports (the file it was read from)."""
    mesh: Optional[Mesh] = None
    material: Optional[Material] = None
    lights: tuple = ()
    camera: Camera = field(default_factory=Camera)
    path: str = "<scene>"
    objects: tuple = ()

    def __post_init__(self):
        # built from Python (no file): errors name the class and its keyword
        where, key = ("Scene", "{}") if self.path == "<scene>" else (self.path, "[{}]")
        for name, cls in (("material", Material), ("camera", Camera)):
            value = getattr(self, name)
            if not isinstance(value, cls) and not (name == "material" and value is None):
                raise InputError(where, f"{key.format(name)}: expected a pyrender_app.{cls.__name__}, "
                                        f"got {show_object(value)}")
        if self.material is None:
            object.__setattr__(self, "material", Material())
        held = self.objects
        if not (isinstance(held, _Objects) and (self.mesh is held.merged or (self.mesh is None and not held.one))):
            held = self._held(held.__class__ is _Objects and held.one, self.mesh, held, where, key)
        object.__setattr__(self, "objects", held)
        object.__setattr__(self, "mesh", held.merged)
        lights = _check_lights(where, self.lights)
        for i, light in enumerate(lights):
            if not isinstance(light, tuple(LIGHT_CLASSES.values())):
                raise InputError(where, f"lights[{i}]: expected a DirectionalLight, PointLight or "
                                        f"SpotLight, got {show_object(light)}")
        object.__setattr__(self, "lights", lights)
        own = [self.material if o.material is None else o.material for o in held]
        materials = tuple(dict.fromkeys(own))           # distinct, in order of first use
        object.__setattr__(self, "materials", materials)
        object.__setattr__(self, "object_material", tuple(materials.index(m) for m in own))
        if self.camera.frame:   # again after every change: the fit depends on the size and the mesh
            from .camera import framed

            centre, radius = self.mesh.bounding_sphere()
            if not radius > 0:
                raise InputError(self.path, "[camera].frame: true, but the mesh is one point (every vertex at "
                                            f"{show(tuple(centre.tolist()))}): nothing to frame; set frame = false "
                                            "and place the camera")
            object.__setattr__(self, "camera", replace(self.camera, **framed(self.camera, centre, radius)))
        if self.camera.projection == ORTHOGRAPHIC:
            lo = min_ymag(self.mesh)
            if self.camera.ymag < lo:
                raise InputError(where, f"{key.format('camera')}.ymag: {self.camera.ymag:g} is too small for a mesh "
                                        f"{self.mesh.extent():.3g} across: below {MIN_YMAG_RATIO:g} of its extent, "
                                        f"float32 clipping loses its triangles; raise ymag to at least {_up3(lo)}")

    def _held(self, replaced_one: bool, mesh, objects, where: str, key: str) -> _Objects:
        """The objects checked, with their merged mesh. replaced_one: dataclasses.replace gave a
        one-object scene a new mesh, which replaces its object's. where, key: as errors name the
        scene and a keyword (the class from Python, the file's table from a file)."""
        if replaced_one:
            objects = ()
        if isinstance(objects, (Object, Mesh)):
            objects = (objects,)
        try:
            objects = tuple(objects)
        except TypeError:
            raise InputError(where, f"{key.format('objects')}: expected a list of pyrender_app.Object, "
                                    f"got {show_object(objects)}") from None
        if objects and mesh is not None:
            raise InputError(where, "give mesh= (one object) or objects=, not both")
        if len(objects) > MAX_OBJECTS:
            raise InputError(where, f"{key.format('objects')}: {len(objects)} objects, at most {MAX_OBJECTS} "
                                    "are supported")
        if not objects:
            if not isinstance(mesh, Mesh):
                hint = ""
                if type(mesh).__module__.split(".")[0] == "trimesh":
                    hint = ": make one with pyrender_app.Mesh.from_trimesh(mesh)"
                raise InputError(where, f"{key.format('mesh')}: missing (give mesh= or objects=)" if mesh is None
                                 else f"{key.format('mesh')}: expected a pyrender_app.Mesh, "
                                      f"got {show_object(mesh)}{hint}")
            objects = (Object(mesh),)
        for i, o in enumerate(objects):
            if not isinstance(o, Object):
                raise InputError(where, f"objects[{i}]: expected a pyrender_app.Object, got {show_object(o)}")
        held = _Objects(objects)
        held.one = mesh is not None
        if len(objects) > 1:
            check_triangles(sum(len(o.mesh.faces) for o in objects), f"{where}: objects")
        held.merged = merged([o.placed for o in objects],
                             [(self.material if o.material is None else o.material).color for o in objects])
        return held

    def _per_face(self, per_object) -> np.ndarray:
        """(F,) int32: each object's value repeated over its triangles (the merged mesh's order)."""
        return np.repeat(np.asarray(per_object, np.int32), [len(o.mesh.faces) for o in self.objects])

    def face_material(self) -> np.ndarray:
        """(F,) int32: each triangle's index into `materials` (all 0 for one material)."""
        return self._per_face(self.object_material)

    def has_texture(self) -> bool:
        """Whether any object has a base-colour texture (what the shading program samples)."""
        return any(o.mesh.texture is not None for o in self.objects)

    def textures(self) -> tuple:
        """(distinct textures in order of first use, each object's index into them or -1)."""
        first = {}   # id(texture) -> its index: the same object, not an equal one
        index = [-1 if o.mesh.texture is None else first.setdefault(id(o.mesh.texture), len(first))
                 for o in self.objects]
        textures = {id(o.mesh.texture): o.mesh.texture for o in self.objects if o.mesh.texture is not None}
        return tuple(textures.values()), tuple(index)

    def texture_ranges(self) -> list:
        """[(texture or None, first triangle, triangle count)]: the merged mesh's runs of objects
        with one texture (the GL engine binds each run's and draws it)."""
        runs, first = [], 0
        for o in self.objects:
            count = len(o.mesh.faces)
            if runs and runs[-1][0] is o.mesh.texture:
                runs[-1][2] += count
            else:
                runs.append([o.mesh.texture, first, count])
            first += count
        return [tuple(r) for r in runs]

    def face_texture(self) -> np.ndarray:
        """(F,) int32: each triangle's index into textures()[0], -1 for an untextured object's."""
        return self._per_face(self.textures()[1])

    def face_object(self) -> np.ndarray:
        """(F,) int32: each triangle's object, its index in `objects` (ids, docs/api.md)."""
        return self._per_face(range(len(self.objects)))

    def vertex_albedo(self) -> "np.ndarray | None":
        """(V, 3) float64: each vertex's C, its vertex colour or else its object's material colour;
        None when no object has vertex colours (C is then the material's, per triangle)."""
        if self.mesh.colors is None:
            return None
        rows = [o.mesh.colors if o.mesh.colors is not None else
                np.broadcast_to(self.materials[k].color, (len(o.mesh.positions), 3))
                for o, k in zip(self.objects, self.object_material)]
        return np.concatenate(rows).astype(np.float64)

    def material_key(self) -> tuple:
        """What the per-vertex material data depends on besides the mesh (the renderer's upload key)."""
        return self.object_material, self.materials if self.mesh.colors is not None else len(self.materials)

    def with_materials(self, **changes) -> "Scene":
        """The scene with material keys changed in every material (the default and each object's)."""
        objects = tuple(replace(o, material=None if o.material is None else replace(o.material, **changes))
                        for o in self.objects)
        if self.objects.one:
            return replace(self, material=replace(self.material, **changes))
        held = _Objects(objects)   # the same meshes: their merged mesh (and its upload) is kept
        held.one, held.merged = False, self.objects.merged
        return replace(self, objects=held, mesh=held.merged, material=replace(self.material, **changes))

    def with_size(self, width: int | None, height: int | None) -> "Scene":
        """The scene at another image size (None keeps the camera's; 0 is refused as any bad size)."""
        cam = self.camera
        return replace(self, camera=replace(cam, width=cam.width if width is None else width,
                                            height=cam.height if height is None else height))

    def with_lights(self, lights) -> "Scene":
        """The scene with other lights (one light, or a list)."""
        return replace(self, lights=lights)

    def with_camera(self, **changes) -> "Scene":
        """The scene with camera keys changed; a pose replaces position/target/up (and frame)."""
        if changes.get("pose") is not None:
            defaults = Camera.__dataclass_fields__
            changes = {**{k: defaults[k].default for k in _POSED}, "frame": False, **changes}
        return replace(self, camera=replace(self.camera, **changes))


def _table(file, doc, key, required=False) -> dict:
    v = doc.get(key)
    if v is None:
        if required:
            raise InputError(file, f"[{key}]: missing table")
        return {}
    if not isinstance(v, dict):
        raise InputError(file, f"{key}: expected a table, got {show(v)}")
    return v


def _build(cls, file: str, table: dict, where: str, keys=None):
    """cls(**table) with its keyword check naming the file and table; unknown keys are errors."""
    own = list(inspect.signature(cls).parameters)   # the constructor's keywords: fields and InitVars (pose)
    Reader(file, table, where).finish(set(own) if keys is None else keys)
    with labelled(file, where):
        return cls(**{k: v for k, v in table.items() if k in own})


# --- sections -------------------------------------------------------------

def _read_material(file, doc) -> Material:
    return _build(Material, file, _table(file, doc, "material"), "[material]")


_LIGHT_KEYS = {"type"} | set(_LIGHT_CHECKS)


def _read_light(file, table, i):
    where = f"[lights][{i}]"
    if not isinstance(table, dict):
        raise InputError(file, f"{where}: expected a table, got {show(table)}")
    r = Reader(file, table, where)
    r.finish(_LIGHT_KEYS)
    cls = LIGHT_CLASSES[r.choice("type", None, tuple(LIGHT_CLASSES))]
    own = {f.name for f in fields(cls)}
    # Keys that do not apply to this type (a scene may list all of them
    # under one directional light) are read for type checking and then ignored.
    _check_light(r, set(table) - own)
    return _build(cls, file, {k: v for k, v in table.items() if k != "type"}, where, _LIGHT_KEYS)


def _read_lights(file, doc) -> tuple:
    lights = doc.get("lights")
    if lights is None:
        raise InputError(file, "[[lights]]: at least one light is required")
    if not isinstance(lights, list) or not lights:
        raise InputError(file, f"lights: expected an array of tables [[lights]], got {show(lights)}")
    _check_lights(file, lights)   # the count, before any light is read
    return tuple(_read_light(file, t, i) for i, t in enumerate(lights))


# the key each projection takes, which the other refuses in a file (a typo'd intent)
_PROJECTION_KEY = {PROJECTIONS[0]: "fov_y", PROJECTIONS[1]: "ymag"}


def _read_camera(file, doc) -> Camera:
    table = _table(file, doc, "camera")
    for key, instead in (("pose", _POSED), ("intrinsics", ("fov_y",))):
        both = [k for k in instead if k in table]
        if key in table and both:
            raise InputError(file, f"[camera].{key}: stands in place of {'/'.join(instead)}; "
                                   f"give one or the other, not both ({both[0]} is given too)")
    projection = table.get("projection", PROJECTIONS[0])
    if projection in _PROJECTION_KEY:
        for other, key in _PROJECTION_KEY.items():
            if other != projection and key in table:
                raise InputError(file, f"[camera].{key}: applies to projection = \"{other}\"; "
                                       f"a {projection} camera takes {_PROJECTION_KEY[projection]}")
    return _build(Camera, file, table, "[camera]")


def _with_colour(default: Material, color) -> Material | None:
    """A file part's material: the default with the part's base colour (None: no colour of its own)."""
    return None if color is None else replace(default, color=color)


def _read_objects(file, doc, base: Path, default: Material) -> dict:
    """mesh= (the [mesh] table) or objects= (the [[objects]] tables, each with its [objects.material]).
    A file of several parts, or one with a base colour, gives an object per part: its base colour
    stands unless the table has a material of its own ([material] is [mesh]'s own)."""
    if "objects" not in doc:
        parts = _read_mesh(file, _table(file, doc, "mesh", required=True), base, "[mesh]")
        if len(parts) == 1 and (parts[0][1] is None or "material" in doc):
            return {"mesh": parts[0][0]}
        return {"objects": tuple(Object(m, None if "material" in doc else _with_colour(default, c)) for m, c in parts)}
    if "mesh" in doc:
        raise InputError(file, "[[objects]]: a scene gives [mesh] (one object) or [[objects]], not both")
    tables = doc["objects"]
    if not isinstance(tables, list) or not tables:
        raise InputError(file, f"objects: expected an array of tables [[objects]], got {show(tables)}")
    if len(tables) > MAX_OBJECTS:
        raise InputError(file, f"[[objects]]: {len(tables)} objects, at most {MAX_OBJECTS} are supported")
    objects = []
    for i, t in enumerate(tables):
        where = f"[objects][{i}]"
        if not isinstance(t, dict):
            raise InputError(file, f"{where}: expected a table, got {show(t)}")
        t = dict(t)
        material = t.pop("material", None)
        if material is not None and not isinstance(material, dict):
            raise InputError(file, f"{where}.material: expected a table, got {show(material)}")
        own = None if material is None else _build(Material, file, material, f"{where}.material")
        pose = t.pop("pose", None)
        placing = [k for k in ("translate", "scale", "rotate") if k in t]
        if pose is not None and placing:
            raise InputError(file, f"{where}.pose: stands in place of translate/scale/rotate; give one or "
                                   f"the other, not both ({placing[0]} is given too)")
        parts = _read_mesh(file, t, base, where)
        with labelled(file, where):
            objects += [Object(m, own if own is not None else _with_colour(default, c), pose) for m, c in parts]
    return {"objects": tuple(objects)}


def _read_mesh(file, table, base: Path, where: str) -> list:
    """[(Mesh, base colour or None)]: a primitive, or a mesh file's parts (mesh.file_objects)."""
    r = Reader(file, table, where)
    has_path, has_prim = r.has("path"), r.has("primitive")
    if has_path == has_prim:
        r.fail("", "give exactly one of path or primitive")
    keys = mesh_keys(r)   # the checks of Mesh's keywords
    placement = set(keys) | {"texture"}
    texture = _texture_key(r, base)
    if has_path:
        raw = r.string("path")
        if any(ord(c) < 32 for c in raw):
            r.fail("path", f"{show(raw)} contains a control character")
        path = base / raw
        r.finish({"path"} | placement)
        return file_objects(path, **keys, scene_file=file, table=where, texture=texture)
    prim = r.choice("primitive", None, tuple(PRIMITIVE_KEYS))
    allowed = PRIMITIVE_KEYS[prim]
    r.finish({"primitive"} | placement | set(allowed))
    params = {}
    for key, kind in allowed.items():
        if not r.has(key):
            continue
        if kind == "int":
            params[key] = r.integer(key, None, 0 if key == "subdivisions" else MIN_SECTIONS,
                                    MAX_SUBDIVISIONS if key == "subdivisions" else MAX_SECTIONS)
        elif kind == "count":
            v = r.raw(key)
            if isinstance(v, int) and not isinstance(v, bool):
                v = [v, v]
            if (not isinstance(v, list) or len(v) != 2
                    or any(isinstance(x, bool) or not isinstance(x, int) or not 1 <= x <= MAX_SECTIONS for x in v)):
                r.fail(key, f"expected an integer or 2 integers in [1, {MAX_SECTIONS}], got {show(v)}")
            params[key] = tuple(v)
        elif kind in ("vec2", "vec3"):
            n = int(kind[-1])
            v = r.raw(key)
            if isinstance(v, (int, float)) and not isinstance(v, bool):
                table[key] = [v] * n   # one number: the same size along every axis
            params[key] = r.vector(key, None, n=n, lo=0.0, hi=MAX_COORD)
            if min(params[key]) <= 0:
                r.fail(key, "every component must be positive")
        else:
            params[key] = r.number(key, None, lo=MIN_PRIMITIVE_SIZE, hi=MAX_COORD)   # sizes: float32 needs a scale
    for alias, stands_for in PRIMITIVE_ALIASES.get(prim, {}).items():
        both = [k for k in stands_for if k in params]
        if alias in params and both:
            r.fail(alias, f"give {alias} or {both[0]}, not both")
    if prim == "torus" and params.get("minor_radius", 0.25) >= params.get("major_radius", 1.0):
        r.fail("minor_radius", "must be smaller than major_radius")
    return [(load_mesh(primitive=prim, params=params, **keys, scene_file=file, table=where, texture=texture), None)]


def _texture_key(r: Reader, base: Path):
    """[mesh] texture: an image file (relative to the scene file) replacing the mesh file's, or
    false (the file's ignored); absent: the file's own. None, False or a Texture."""
    from .mesh import texture_key

    value = r.raw("texture")
    if value is None or value is False:
        return value
    if not isinstance(value, str) or not value or any(ord(c) < 32 for c in value):
        r.fail("texture", f"expected an image file's name or false, got {show(value)}")
    return texture_key(value, f"{r.file}: {r.where}.texture", base)


@api("parse_scene", text=str, file=str, base=(Path, None))
def parse_scene(text: str, file: str = "<scene>", base: Path | None = None) -> Scene:
    """The Scene a scene file's text describes; mesh paths are relative to `base`."""
    from .safe_read import check_toml_shape

    check_toml_shape(text, file)   # before tomllib: its cost is quadratic in a dotted key's parts
    try:
        doc = tomllib.loads(text)
    except tomllib.TOMLDecodeError as e:
        raise InputError(file, f"malformed TOML: {e}") from None
    except RecursionError:   # tomllib recurses into nested arrays and inline tables
        raise InputError(file, "malformed TOML: nested too deeply") from None
    for key in doc:
        if key not in ("mesh", "objects", "material", "lights", "camera"):
            raise InputError(file, f"{key_name(key)}: unknown key (expected mesh or objects, material, lights, camera)")
    base = Path(file).parent if base is None else base
    material = _read_material(file, doc)
    return Scene(   # as written: an engine rescales a scene far from unit size (pyrender_app/engine.py)
        path=file,
        material=material,
        lights=_read_lights(file, doc),
        camera=_read_camera(file, doc),
        **_read_objects(file, doc, base, material),
    )


# A mesh file given where a scene file goes (docs/scene-format.md: a mesh file as the scene):
# a key light from the upper left, in front, and a dimmer fill from the right; the camera frames it all.
# Their intensities sum to 0.75, so that under the default material no pixel can clip:
# ka + 0.75 (kd + ks) = 0.05 + 0.75 * 1.2 = 0.95 < 1 even where both lights peak at once.
MESH_FILE_LIGHTS = (DirectionalLight(direction=(0.4, -0.6, -1.0), intensity=0.55),
                    DirectionalLight(direction=(-0.7, 0.1, -0.6), intensity=0.2))
MESH_FILE_CAMERA = Camera(position=(0.0, 0.0, 3.0), frame=True)


def is_mesh_file(path) -> bool:
    """Whether a path names a mesh file (an extension trimesh reads) rather than a scene file."""
    ext = Path(path).suffix.lower().lstrip(".")
    if ext in ("", "toml"):
        return False
    from ..atomic import deferred_interrupts

    with deferred_interrupts():   # trimesh's optional imports swallow KeyboardInterrupt
        import trimesh
    return ext in trimesh.available_formats()


def mesh_file_scene(path) -> Scene:
    """The default scene of a mesh file: its objects (its parts, with their base colours, else
    the default material), MESH_FILE_LIGHTS and MESH_FILE_CAMERA framing every object, in the
    file's own units."""
    file = str(path)
    objects = tuple(Object(mesh, _with_colour(Material(), color))
                    for mesh, color in file_objects(Path(path), scene_file=file))
    return Scene(objects=objects, lights=MESH_FILE_LIGHTS, camera=MESH_FILE_CAMERA, path=file)


def load_scene(path) -> Scene:
    """The Scene of a scene file (TOML, docs/scene-format.md), or the default scene of a mesh file
    (mesh_file_scene: any extension trimesh reads); bad input raises InputError."""
    file_path("load_scene", path)
    if is_mesh_file(path):
        return mesh_file_scene(path)
    from .safe_read import read_scene_text   # bounded: no FIFO, device or huge file; BOM dropped

    return parse_scene(read_scene_text(path), str(path), Path(path).parent)


def load_objects(path, *, vertex_colors: bool = True) -> list:
    """A mesh file's parts as Objects, each placed by its node transform, its base colour (glTF
    baseColorFactor, an MTL Kd, trimesh's main colour of the part) as its material's colour, or no
    material of its own where the file gives none. A file of one part gives one object;
    pyrender_app.Mesh.load merges the parts instead. Bad input raises InputError."""
    where = "load_objects"
    path = file_path(where, path)
    keys = mesh_keys(Reader(where, {"vertex_colors": vertex_colors}, "[mesh]"))
    return [Object(mesh, _with_colour(Material(), color))
            for mesh, color in file_objects(path, **keys, scene_file=where)]
