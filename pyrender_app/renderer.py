"""Scene + options -> program -> GL draw -> float32 readback (SPEC 5 raw layout).

Meshes are de-indexed: three corners per triangle, each carrying its
triangle's face normal n and centroid c; the G-buffer takes the corner from
gl_VertexID % 3. Positions are camera-relative (P - E, in float64 then float32).
"""

from __future__ import annotations

import moderngl
import numpy as np

from . import camera as cam_math
from .depth import fitted_camera
from .errors import InputError
from .features import UBER_LIGHTS, Options, features
from .shaders import ProgramCache

ATTRIBUTES = ("a_position", "a_normal", "a_face_normal", "a_centroid")  # corner id: gl_VertexID % 3


CORNER_CHUNK = 1 << 18   # triangles per piece: float64 temporaries stay ~20 MB whatever the mesh


def corner_pieces(scene, start: int = 0, stop: int | None = None, vertices_f4: tuple | None = None) -> dict:
    """Per-corner float32 attributes of triangles [start, stop), camera-relative.

    Per-vertex and per-triangle values are rounded to float32 before they are
    gathered or repeated (the same values as rounding the per-corner float64
    arrays, at a fraction of the memory and time). vertices_f4: the float32
    (P - E, N) of every vertex, when the caller builds many pieces.
    """
    mesh, eye = scene.mesh, np.asarray(scene.camera.position, np.float64)
    f = mesh.faces[start:stop]
    rel, nrm = vertices_f4 if vertices_f4 is not None else _vertices_f4(scene)
    corners = f.ravel()
    tri = mesh.corners(f)
    return {
        "a_position": rel[corners],
        "a_normal": nrm[corners],
        "a_face_normal": np.repeat(mesh.face_normals(f, tri).astype("f4"), 3, axis=0),
        "a_centroid": np.repeat((mesh.centroids(f, tri) - eye).astype("f4"), 3, axis=0),
    }


def _vertices_f4(scene) -> tuple:
    eye = np.asarray(scene.camera.position, np.float64)
    return (scene.mesh.positions - eye).astype("f4"), scene.mesh.normals.astype("f4")


def corner_arrays(scene) -> dict:
    """Per-corner float32 attributes of the de-indexed mesh, camera-relative."""
    return corner_pieces(scene)


def upload_corners(ctx, scene, buffers: dict | None = None) -> dict:
    """GL buffers of the corner attributes, written CORNER_CHUNK triangles at a time:
    no whole-mesh float32 or float64 copy is ever held beside the GL's own."""
    n = len(scene.mesh.faces)
    if buffers is None:
        buffers = {a: ctx.buffer(reserve=max(n * 3 * 3 * 4, 4)) for a in ATTRIBUTES}
    vertices = _vertices_f4(scene)
    for start in range(0, n, CORNER_CHUNK):
        for a, piece in corner_pieces(scene, start, start + CORNER_CHUNK, vertices).items():
            buffers[a].write(piece, offset=start * 3 * 3 * 4)
    return buffers


def light_uniforms(scene, uber: bool = False) -> dict:
    """Uniform name -> float32 array, padded to the compiled array length."""
    eye = np.asarray(scene.camera.position, np.float64)
    by_type = {t: [l for l in scene.lights if l.type == t] for t in ("directional", "point", "spot")}
    u = {}

    def put(name, rows, n, width):
        a = np.zeros((n, width), np.float64)
        if rows:
            a[: len(rows)] = np.asarray(rows, np.float64).reshape(len(rows), width)
        u[name] = a.astype("f4")

    for t, prefix in (("directional", "u_dir"), ("point", "u_point"), ("spot", "u_spot")):
        lights = by_type[t]
        n = UBER_LIGHTS[t] if uber else len(lights)
        if n == 0:
            continue
        put(f"{prefix}_radiance", [l.radiance for l in lights], n, 3)
        if t == "directional":
            put("u_dir_L", [l.toward_light for l in lights], n, 3)
        else:
            put(f"{prefix}_pos", [np.subtract(l.position, eye) for l in lights], n, 3)
            put(f"{prefix}_atten", [l.attenuation or (1.0, 0.0, 0.0) for l in lights], n, 3)
        if t == "spot":
            put("u_spot_S", [l.toward_light for l in lights], n, 3)
            put("u_spot_exponent", [[l.exponent] for l in lights], n, 1)
    if uber:
        u["u_dir_count"] = len(by_type["directional"])
        u["u_point_count"] = len(by_type["point"])
        u["u_spot_count"] = len(by_type["spot"])
        u["u_specular_on"] = scene.material.ks > 0
        u["u_atten_on"] = any(l.attenuation is not None for l in scene.lights)
        u["u_local_viewer_on"] = scene.camera.viewer == "local"
    return u


def scene_uniforms(scene, uber: bool = False) -> dict:
    m, c = scene.material, scene.camera
    u = {
        "u_view_proj": cam_math.view_projection(fitted_camera(scene, strict=False)).T.astype("f4"),  # column-major
        "u_view_dir": cam_math.view_direction(c).astype("f4"),
        "u_color": np.asarray(m.color, "f4"),
        "u_specular_color": np.asarray(m.specular_color, "f4"),
        "u_ka": m.ka, "u_kd": m.kd, "u_ks": m.ks, "u_shininess": m.shininess,
    }
    u.update(light_uniforms(scene, uber))
    return u


def set_uniforms(prog, values: dict) -> None:
    """Set the uniforms the program has; inactive ones were compiled out."""
    for name, v in values.items():
        if name not in prog:
            continue
        member = prog[name]
        if not isinstance(member, moderngl.Uniform):
            continue
        if isinstance(v, np.ndarray):
            if v.ndim == 2 and v.shape[1] == member.dimension:
                # a driver may shrink an array to its last element in use
                v = v[: max(member.array_length, 1)]
            member.write(np.ascontiguousarray(v, "f4").tobytes())
        else:
            member.value = v


def _flip_rows(a: np.ndarray, chunk: int = 64) -> None:
    """Reverse the rows of `a` in place, through a temporary of `chunk` rows."""
    h = a.shape[0]
    for top in range(0, h // 2, chunk):
        n = min(chunk, h // 2 - top)
        bottom = a[h - top - n:h - top]
        saved = a[top:top + n].copy()
        a[top:top + n] = bottom[::-1]
        bottom[...] = saved[::-1]


class Renderer:
    """Draws one scene at its camera size; programs cached per feature set."""

    def __init__(self, ctx, scene, programs: ProgramCache | None = None):
        self.ctx = ctx
        self.scene = scene
        # `is None`: an empty cache is falsy (len 0) and must still be shared
        self.programs = programs if programs is not None else ProgramCache(ctx)
        w, h = scene.camera.width, scene.camera.height
        limit = min(ctx.info.get("GL_MAX_RENDERBUFFER_SIZE", 16384), ctx.info.get("GL_MAX_TEXTURE_SIZE", 16384))
        if w > limit or h > limit:
            raise InputError("--width/--height", f"{w}x{h} exceeds this GL's limit of {limit}")
        self.size = (w, h)
        fitted_camera(scene)   # a mesh outside [near, far] or depths no buffer resolves: exit 2
        self.buffers = upload_corners(ctx, scene)
        self.vertex_count = len(scene.mesh.faces) * 3
        try:
            self.color = ctx.renderbuffer((w, h), components=4, dtype="f4")
            self.depth = ctx.depth_renderbuffer((w, h))
            self.fbo = ctx.framebuffer(color_attachments=[self.color], depth_attachment=self.depth)
        except moderngl.Error as e:   # the GL's own limit (memory), below its advertised size
            raise InputError("--width/--height", f"{w}x{h}: this GL cannot make the framebuffer "
                                                 f"({str(e).splitlines()[0]})") from None
        self._vaos = {}
        self._uniforms = {}

    def release(self):
        for v in self._vaos.values():
            v.release()
        for b in self.buffers.values():
            b.release()
        self.fbo.release()
        self.color.release()
        self.depth.release()

    # -- programs ---------------------------------------------------------
    def program(self, options: Options, uber: bool = False):
        try:
            return self.programs.get(features(self.scene, options, uber))
        except moderngl.Error as e:
            # the one way a valid scene can fail to link: more interpolated
            # F - P vectors than this GL has varyings for (up to 4 positional
            # lights always fit GL 3.3's minimum of 15 varying vectors)
            positional = sum(1 for l in self.scene.lights if l.type != "directional")
            message = str(e).lower()
            if positional <= 4 or ("varying" not in message and "output" not in message):
                raise
            raise InputError(self.scene.path, f"[[lights]]: {positional} point/spot lights need more "
                             f"interpolated varyings than this GL has (GL_MAX_VARYING_VECTORS = "
                             f"{self.ctx.info.get('GL_MAX_VARYING_VECTORS')}); use fewer") from None

    def _vao(self, prog):
        vao = self._vaos.get(prog.glo)
        if vao is None:
            content = [(self.buffers[a], "3f", a) for a in ATTRIBUTES if a in prog]
            vao = self.ctx.vertex_array(prog, content)
            self._vaos[prog.glo] = vao
        return vao

    def prepare(self, options: Options, uber: bool = False):
        """Program + VAO with uniforms set: what `draw` needs (bench reuses it)."""
        prog = self.program(options, uber)
        set_uniforms(prog, scene_uniforms(self.scene, uber))
        return prog, self._vao(prog)

    # -- drawing ----------------------------------------------------------
    def _begin(self, fbo):
        ctx = self.ctx
        fbo.use()
        ctx.viewport = (0, 0, *self.size)
        ctx.enable(moderngl.DEPTH_TEST | moderngl.CULL_FACE)
        ctx.front_face = "ccw"
        ctx.cull_face = "back"
        ctx.depth_func = "<"
        fbo.clear(0.0, 0.0, 0.0, 0.0, depth=1.0)

    def draw(self, vao):
        self._begin(self.fbo)
        vao.render(moderngl.TRIANGLES, vertices=self.vertex_count)

    def read_strips(self, rows: int = 64):
        """Yield (top, strip): the image `rows` rows at a time, top first (SPEC 5),
        each strip float32 (n, W, 4). The CLI streams them to its files, so a
        1080p render never holds the whole float image (33 MB) beside the GL's."""
        w, h = self.size
        for top in range(0, h, rows):
            n = min(rows, h - top)
            strip = np.empty((n, w, 4), np.float32)
            # GL's row 0 is the bottom: image rows top..top+n-1 are GL rows h-top-n..h-top-1
            self.fbo.read_into(strip, viewport=(0, h - top - n, w, n), components=4, dtype="f4")
            yield top, strip[::-1]

    def read(self) -> np.ndarray:
        w, h = self.size
        # one read straight into the result, flipped in place: one (H, W, 4) array
        # instead of bytes + a flipped copy (1080p: 33 MB each, and ~2 ms faster)
        data = np.empty((h, w, 4), np.float32)
        self.fbo.read_into(data, components=4, dtype="f4")
        _flip_rows(data)  # GL's row 0 is the bottom; SPEC 5's is the top
        return data

    def render(self, options: Options = Options(), uber: bool = False) -> np.ndarray:
        """float32 (H, W, 4): linear RGB before clamping, coverage in alpha."""
        _, vao = self.prepare(options, uber)
        self.draw(vao)
        return self.read()

    def gbuffer(self):
        """(triangle id (H, W) int64, -1 where uncovered; barycentrics (H, W, 3) float64)."""
        prog = self.programs.get({}, "gbuffer.vert", "gbuffer.frag")
        set_uniforms(prog, {"u_view_proj": scene_uniforms(self.scene)["u_view_proj"]})
        self.draw(self._vao(prog))
        g = self.read().astype(np.float64)
        tri = np.rint(g[..., 3]).astype(np.int64) - 1
        return tri, g[..., :3]
