"""Scene file (TOML, docs/scene-format.md) -> validated, immutable Scene.

Every error names the file and the key: `scene.toml: [lights][0].direction: ...`.
Every key is optional with the default docs/scene-format.md gives, except the
mesh source, the lights, each light's type, and its direction or position.
Ranges come from pyrender_app/constants.py.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, fields, replace
from typing import ClassVar
from pathlib import Path

try:
    import tomllib
except ModuleNotFoundError:  # Python 3.10
    import tomli as tomllib

import numpy as np

from .constants import (MAX_ATTEN, MAX_COEFF, MAX_COORD, MAX_DEPTH, MAX_FOCAL, MAX_INTENSITY, MAX_LIGHTS,
                        MAX_SECTIONS, MAX_SHININESS, MAX_SIZE, MAX_SPOT_EXPONENT, MAX_SUBDIVISIONS,
                        MIN_DIRECTION_LENGTH, MIN_PARALLEL_SINE, MIN_PRIMITIVE_SIZE, MIN_SECTIONS)
from .errors import InputError
from .mesh import PRIMITIVE_ALIASES, PRIMITIVE_KEYS, Mesh, load_mesh

NORMAL_MODES = ("file", "smooth", "flat")
VIEWERS = ("infinite", "local")


@dataclass(frozen=True)
class Material:
    color: tuple = (1.0, 1.0, 1.0)
    specular_color: tuple = (1.0, 1.0, 1.0)
    ka: float = 0.05
    kd: float = 0.7
    ks: float = 0.5
    shininess: float = 40.0


def _radiance(light) -> np.ndarray:
    return light.intensity * np.asarray(light.color, dtype=np.float64)


def _toward(direction) -> np.ndarray:
    """-normalize(direction): L of a directional light, S of a spot light."""
    d = np.asarray(direction, dtype=np.float64)
    return -d / np.linalg.norm(d)


# Typed lights, each with only its own fields (as pyrender's). `type` is the
# scene file's name for the class (docs/scene-format.md: [[lights]]).

@dataclass(frozen=True)
class DirectionalLight:
    direction: tuple                 # the way the light travels
    color: tuple = (1.0, 1.0, 1.0)
    intensity: float = 1.0
    type: ClassVar[str] = "directional"
    positional: ClassVar[bool] = False

    radiance = property(_radiance)

    @property
    def toward_light(self) -> np.ndarray:
        """L = -normalize(direction)."""
        return _toward(self.direction)


@dataclass(frozen=True)
class PointLight:
    position: tuple                  # F
    attenuation: tuple | None = None  # (c0, c1, c2) or None: not computed
    color: tuple = (1.0, 1.0, 1.0)
    intensity: float = 1.0
    type: ClassVar[str] = "point"
    positional: ClassVar[bool] = True

    radiance = property(_radiance)


@dataclass(frozen=True)
class SpotLight:
    position: tuple                  # F
    direction: tuple                 # the way the light travels
    exponent: float = 20.0           # Warn's n in (S.L)^n
    attenuation: tuple | None = None
    color: tuple = (1.0, 1.0, 1.0)
    intensity: float = 1.0
    type: ClassVar[str] = "spot"
    positional: ClassVar[bool] = True

    radiance = property(_radiance)

    @property
    def toward_light(self) -> np.ndarray:
        """S = -normalize(direction)."""
        return _toward(self.direction)


LIGHT_CLASSES = {cls.type: cls for cls in (DirectionalLight, PointLight, SpotLight)}


@dataclass(frozen=True)
class Camera:
    position: tuple = (0.0, 0.0, 3.0)
    target: tuple = (0.0, 0.0, 0.0)
    up: tuple = (0.0, 1.0, 0.0)
    fov_y: float = 45.0
    width: int = 800
    height: int = 600
    near: float = 0.01
    far: float = 100.0
    viewer: str = "infinite"


@dataclass(frozen=True)
class Scene:
    path: str
    mesh: Mesh
    material: Material = field(default_factory=Material)
    lights: tuple = ()
    camera: Camera = field(default_factory=Camera)

    def with_size(self, width: int | None, height: int | None) -> "Scene":
        cam = self.camera
        return replace(self, camera=replace(cam, width=width or cam.width,
                                            height=height or cam.height))

    def with_lights(self, lights) -> "Scene":
        return replace(self, lights=tuple(lights))

    def with_camera(self, **changes) -> "Scene":
        return replace(self, camera=replace(self.camera, **changes))


# --- typed readers: each names the key on failure --------------------------

class _Reader:
    def __init__(self, file: str, table: dict, where: str):
        self.file, self.table, self.where = file, table, where
        self.used: set[str] = set()

    def fail(self, key: str, what: str):
        raise InputError(self.file, f"{self.where}.{key}: {what}" if key else f"{self.where}: {what}")

    def has(self, key: str) -> bool:
        return key in self.table

    def raw(self, key, default=None):
        self.used.add(key)
        return self.table.get(key, default)

    def number(self, key, default, lo=-math.inf, hi=math.inf, lo_open=False, hi_open=False):
        v = self.raw(key, default)
        if isinstance(v, bool) or not isinstance(v, (int, float)):
            self.fail(key, f"expected a number, got {_show(v)}")
        f = _float(v)
        if isinstance(v, int) and not math.isfinite(f):
            self.fail(key, f"{_show(v)} is out of range")
        v = f
        if not math.isfinite(v):
            self.fail(key, f"must be finite, got {v}")
        if v < lo or v > hi or (lo_open and v == lo) or (hi_open and v == hi):
            self.fail(key, f"{v:g} is out of range {_range(lo, hi, lo_open, hi_open)}")
        return v

    def integer(self, key, default, lo, hi):
        v = self.raw(key, default)
        if isinstance(v, bool) or not isinstance(v, int):
            self.fail(key, f"expected an integer, got {_show(v)}")
        if v < lo or v > hi:
            self.fail(key, f"{v} is out of range [{lo}, {hi}]")
        return v

    def vector(self, key, default, n=3, lo=-math.inf, nonzero=False, hi=math.inf, bound=math.inf):
        """n numbers, each >= lo and <= hi, |each| <= bound (bound: a coordinate)."""
        v = self.raw(key, default)
        if (not isinstance(v, list) or len(v) != n
                or any(isinstance(x, bool) or not isinstance(x, (int, float)) for x in v)):
            self.fail(key, f"expected {n} numbers, got {_show(v)}")
        if any(isinstance(x, int) and not math.isfinite(_float(x)) for x in v):
            self.fail(key, f"{_show(v)} is out of range")
        v = tuple(_float(x) for x in v)
        if not all(math.isfinite(x) for x in v):
            self.fail(key, f"must be finite, got {_show(list(v))}")
        if any(x < lo for x in v):
            self.fail(key, f"every component must be >= {lo:g}, got {_show(list(v))}")
        if any(x > hi for x in v):
            self.fail(key, f"every component must be <= {hi:g}, got {_show(list(v))}")
        if any(abs(x) > bound for x in v):
            self.fail(key, f"{_show(list(v))} is out of range: coordinates must lie within "
                           f"[-{bound:g}, {bound:g}] (float32 precision)")
        # the norm of a vector this short underflows in float64: it has no direction
        if nonzero and not float(np.linalg.norm(v)) >= MIN_DIRECTION_LENGTH:
            self.fail(key, "must not be the zero vector" if not any(v) else
                      f"{_show(list(v))} is too short to have a direction (length < {MIN_DIRECTION_LENGTH:g})")
        return v

    def choice(self, key, default, options):
        v = self.raw(key, default)
        if v not in options:
            self.fail(key, f"expected one of {', '.join(options)}, got {_show(v)}")
        return v

    def string(self, key):
        v = self.raw(key)
        if not isinstance(v, str) or not v:
            self.fail(key, f"expected a non-empty string, got {_show(v)}")
        return v

    def finish(self, allowed):
        for key in self.table:
            if key not in allowed:
                self.fail(_key(key), "unknown key")


def _float(x) -> float:
    """float(x), with TOML's unbounded integers beyond float range as inf (then: must be finite)."""
    try:
        return float(x)
    except OverflowError:
        return math.inf if x > 0 else -math.inf


def _key(k) -> str:
    """A key as it can be printed on one line: bare if it is a TOML bare key, else quoted."""
    k = str(k)
    return k if k and all(c.isascii() and (c.isalnum() or c in "_-") for c in k) else repr(k)


def _show(v) -> str:
    if v is None:
        return "nothing (the key is missing)"
    s = repr(v)
    return s if len(s) < 40 else s[:37] + "..."


def _range(lo, hi, lo_open, hi_open) -> str:
    return f"{'(' if lo_open else '['}{lo:g}, {hi:g}{')' if hi_open else ']'}"


def _table(file, doc, key, required=False) -> dict:
    v = doc.get(key)
    if v is None:
        if required:
            raise InputError(file, f"[{key}]: missing table")
        return {}
    if not isinstance(v, dict):
        raise InputError(file, f"{key}: expected a table, got {_show(v)}")
    return v


# --- sections -------------------------------------------------------------

def _read_material(file, doc) -> Material:
    r = _Reader(file, _table(file, doc, "material"), "[material]")
    d = Material()
    m = Material(
        color=r.vector("color", list(d.color), lo=0.0, hi=MAX_COEFF),
        specular_color=r.vector("specular_color", list(d.specular_color), lo=0.0, hi=MAX_COEFF),
        ka=r.number("ka", d.ka, lo=0.0, hi=MAX_COEFF),
        kd=r.number("kd", d.kd, lo=0.0, hi=MAX_COEFF),
        ks=r.number("ks", d.ks, lo=0.0, hi=MAX_COEFF),
        shininess=r.number("shininess", d.shininess, lo=0.0, hi=MAX_SHININESS, lo_open=True),
    )
    r.finish(r.used)
    return m


_LIGHT_KEYS = {"type", "direction", "position", "exponent", "attenuation", "color", "intensity"}


def _read_light(file, table, i):
    where = f"[lights][{i}]"
    if not isinstance(table, dict):
        raise InputError(file, f"{where}: expected a table, got {_show(table)}")
    r = _Reader(file, table, where)
    r.finish(_LIGHT_KEYS)
    cls = LIGHT_CLASSES[r.choice("type", None, tuple(LIGHT_CLASSES))]
    own = {f.name for f in fields(cls)}
    # Keys that do not apply to this type (a scene may list all of them
    # under one directional light) are read for type checking and then ignored.
    values = {}
    if "direction" in own or r.has("direction"):
        values["direction"] = r.vector("direction", None, nonzero=True, bound=MAX_COORD)
    if "position" in own or r.has("position"):
        values["position"] = r.vector("position", None, bound=MAX_COORD)
    values["exponent"] = r.number("exponent", SpotLight.exponent, lo=0.0, hi=MAX_SPOT_EXPONENT)
    if r.has("attenuation"):
        attenuation = r.vector("attenuation", None, lo=0.0, hi=MAX_ATTEN)
        if sum(attenuation) <= 0.0:
            r.fail("attenuation", "c0 + c1 + c2 must be positive")
        if attenuation[0] <= 0.0:
            r.fail("attenuation", "c0 must be positive (1/(c0 + c1 d + c2 d^2) at d = 0)")
        values["attenuation"] = attenuation
    values["color"] = r.vector("color", [1.0, 1.0, 1.0], lo=0.0, hi=MAX_COEFF)
    values["intensity"] = r.number("intensity", 1.0, lo=0.0, hi=MAX_INTENSITY)
    return cls(**{k: v for k, v in values.items() if k in own})


def _read_lights(file, doc) -> tuple:
    lights = doc.get("lights")
    if lights is None:
        raise InputError(file, "[[lights]]: at least one light is required")
    if not isinstance(lights, list) or not lights:
        raise InputError(file, f"lights: expected an array of tables [[lights]], got {_show(lights)}")
    if len(lights) > MAX_LIGHTS:
        raise InputError(file, f"[[lights]]: {len(lights)} lights, at most {MAX_LIGHTS} are supported")
    out = tuple(_read_light(file, t, i) for i, t in enumerate(lights))
    return out


_CAMERA_KEYS = {"position", "target", "up", "fov_y", "width", "height", "near", "far", "viewer"}


def _read_camera(file, doc) -> Camera:
    r = _Reader(file, _table(file, doc, "camera"), "[camera]")
    r.finish(_CAMERA_KEYS)
    d = Camera()
    cam = Camera(
        position=r.vector("position", list(d.position), bound=MAX_COORD),
        target=r.vector("target", list(d.target), bound=MAX_COORD),
        up=r.vector("up", list(d.up), nonzero=True, bound=MAX_COORD),
        fov_y=r.number("fov_y", d.fov_y, lo=0.0, hi=180.0, lo_open=True, hi_open=True),
        width=r.integer("width", d.width, 1, MAX_SIZE),
        height=r.integer("height", d.height, 1, MAX_SIZE),
        near=r.number("near", d.near, lo=0.0, hi=MAX_DEPTH, lo_open=True),
        far=r.number("far", d.far, lo=0.0, hi=MAX_DEPTH, lo_open=True),
        viewer=r.choice("viewer", d.viewer, VIEWERS),
    )
    if 1.0 / math.tan(math.radians(cam.fov_y) / 2.0) > MAX_FOCAL:
        r.fail("fov_y", f"{cam.fov_y:g} is too small: the projection overflows float32")
    if cam.far <= cam.near:
        r.fail("far", f"must be greater than near ({cam.near:g}), got {cam.far:g}")
    fwd = np.subtract(cam.target, cam.position)
    if not np.linalg.norm(fwd) > 0:
        r.fail("target", "must differ from position")
    if np.linalg.norm(np.cross(fwd / np.linalg.norm(fwd), cam.up)) < MIN_PARALLEL_SINE * np.linalg.norm(cam.up):
        r.fail("up", "must not be parallel to target - position")
    return cam


def _read_mesh(file, doc, base: Path) -> Mesh:
    table = _table(file, doc, "mesh", required=True)
    r = _Reader(file, table, "[mesh]")
    has_path, has_prim = r.has("path"), r.has("primitive")
    if has_path == has_prim:
        r.fail("", "give exactly one of path or primitive")
    normals = r.choice("normals", "file", NORMAL_MODES) if r.has("normals") else None
    translate = r.vector("translate", [0.0, 0.0, 0.0], bound=MAX_COORD)
    scale = r.number("scale", 1.0, lo=0.0, hi=MAX_COORD, lo_open=True)
    if has_path:
        raw = r.string("path")
        if any(ord(c) < 32 for c in raw):
            r.fail("path", f"{_show(raw)} contains a control character")
        path = base / raw
        r.finish({"path", "normals", "translate", "scale"})
        return _in_range(file, load_mesh(path=path, normals=normals, translate=translate, scale=scale,
                                         scene_file=file))
    prim = r.choice("primitive", None, tuple(PRIMITIVE_KEYS))
    allowed = PRIMITIVE_KEYS[prim]
    r.finish({"primitive", "normals", "translate", "scale"} | set(allowed))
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
                r.fail(key, f"expected an integer or 2 integers in [1, {MAX_SECTIONS}], got {_show(v)}")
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
    for alias, keys in PRIMITIVE_ALIASES.get(prim, {}).items():
        both = [k for k in keys if k in params]
        if alias in params and both:
            r.fail(alias, f"give {alias} or {both[0]}, not both")
    if prim == "torus" and params.get("minor_radius", 0.25) >= params.get("major_radius", 1.0):
        r.fail("minor_radius", "must be smaller than major_radius")
    return _in_range(file, load_mesh(primitive=prim, params=params, normals=normals, translate=translate,
                                     scale=scale, scene_file=file))


def _in_range(file, mesh: Mesh) -> Mesh:
    """Vertices within MAX_COORD after scale and translate; finite unit normals."""
    big = np.abs(mesh.positions).max(axis=1) > MAX_COORD
    if np.any(big):
        i = int(np.flatnonzero(big)[0])
        raise InputError(file, f"[mesh]: vertex {i} lies at {_show(mesh.positions[i].tolist())} after scale "
                               f"and translate: coordinates must lie within [-{MAX_COORD:g}, {MAX_COORD:g}]")
    if not np.all(np.isfinite(mesh.normals)):
        raise InputError(file, "[mesh]: vertex normals are not finite (a mesh too small to have directions?)")
    return mesh


def parse_scene(text: str, file: str = "<scene>", base: Path | None = None) -> Scene:
    from .safe_read import check_toml_shape

    check_toml_shape(text, file)   # before tomllib: its cost is quadratic in a dotted key's parts
    try:
        doc = tomllib.loads(text)
    except tomllib.TOMLDecodeError as e:
        raise InputError(file, f"malformed TOML: {e}") from None
    except RecursionError:   # tomllib recurses into nested arrays and inline tables
        raise InputError(file, "malformed TOML: nested too deeply") from None
    for key in doc:
        if key not in ("mesh", "material", "lights", "camera"):
            raise InputError(file, f"{_key(key)}: unknown key (expected mesh, material, lights, camera)")
    base = Path(file).parent if base is None else base
    from .scale import unit_scaled   # far from unit size: rescaled by 2^k, exactly

    return unit_scaled(Scene(
        path=file,
        material=_read_material(file, doc),
        lights=_read_lights(file, doc),
        camera=_read_camera(file, doc),
        mesh=_read_mesh(file, doc, base),
    ))


def load_scene(path) -> Scene:
    from .safe_read import read_scene_text   # bounded: no FIFO, device or huge file; BOM dropped

    return parse_scene(read_scene_text(path), str(path), Path(path).parent)
