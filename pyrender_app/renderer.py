"""Program description -> GL draw -> float32 readback (docs/scene-format.md: raw layout).

`Renderer` holds GL state only (programs, the mesh's vertex buffers, the
render target) and is given the scene at each call, as pyrender's
renderer.render(scene, flags): buffers are uploaded again only when the mesh
or the eye changes, the target only when the size does.

Meshes are de-indexed: three corners per triangle, each carrying its
triangle's face normal n and centroid c; the G-buffer takes the corner from
gl_VertexID % 3. Positions are camera-relative (P - E, in float64 then float32).
"""

from __future__ import annotations

import moderngl
import numpy as np

from .constants import ALWAYS_LINKING_POSITIONAL_LIGHTS
from .depth import fitted_camera
from .errors import InputError
from .options import Options
from .program import describe, gbuffer_program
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


def _check_size(ctx, w, h):
    limit = min(ctx.info.get("GL_MAX_RENDERBUFFER_SIZE", 16384), ctx.info.get("GL_MAX_TEXTURE_SIZE", 16384))
    if w > limit or h > limit:
        raise InputError("--width/--height", f"{w}x{h} exceeds this GL's limit of {limit}")


class Renderer:
    """GL state for drawing scenes: programs cached per description key, the
    current mesh's buffers and a float32 target at the current camera size."""

    def __init__(self, ctx, programs: ProgramCache | None = None):
        self.ctx = ctx
        # `is None`: an empty cache is falsy (len 0) and must still be shared
        self.programs = programs if programs is not None else ProgramCache(ctx)
        self.size = None
        self.vertex_count = 0
        self.uploads = 0            # times the mesh's corner buffers were written (tests count them)
        self._buffers = {}
        self._geometry = None       # (mesh, eye) the buffers hold
        self._vaos = {}
        self.fbo = self._color = self._depth = None

    def release(self):
        self._release_geometry()
        self._release_target()

    def _release_geometry(self):
        for v in self._vaos.values():
            v.release()
        for b in self._buffers.values():
            b.release()
        self._vaos, self._buffers, self._geometry = {}, {}, None

    def _release_target(self):
        for o in (self.fbo, self._color, self._depth):
            if o is not None:
                o.release()
        self.fbo = self._color = self._depth = None

    # -- scene state --------------------------------------------------------
    def use(self, scene) -> None:
        """Make the buffers and target match this scene (uploads only what changed)."""
        w, h = scene.camera.width, scene.camera.height
        if self.size != (w, h):
            _check_size(self.ctx, w, h)
            self._release_target()
            try:
                self._color = self.ctx.renderbuffer((w, h), components=4, dtype="f4")
                self._depth = self.ctx.depth_renderbuffer((w, h))
                self.fbo = self.ctx.framebuffer(color_attachments=[self._color], depth_attachment=self._depth)
            except moderngl.Error as e:   # the GL's own limit (memory), below its advertised size
                self._release_target()
                raise InputError("--width/--height", f"{w}x{h}: this GL cannot make the framebuffer "
                                                     f"({str(e).splitlines()[0]})") from None
            self.size = (w, h)
        geometry = (scene.mesh, scene.camera.position)
        if self._geometry is not None and self._geometry[0] is scene.mesh and self._geometry[1] == geometry[1]:
            return
        if self._geometry is not None and self._geometry[0] is scene.mesh:
            # same mesh, new eye: positions are stored camera-relative (P - E); a
            # moving camera (the viewer) keeps its own near/far where the fit fails
            self._buffers = upload_corners(self.ctx, scene, self._buffers)
            self.uploads += 1
        else:
            fitted_camera(scene)   # a mesh outside [near, far] or depths no buffer resolves: exit 2
            self._release_geometry()
            self._buffers = upload_corners(self.ctx, scene)
            self.uploads += 1
            self.vertex_count = len(scene.mesh.faces) * 3
        self._geometry = geometry

    # -- programs -----------------------------------------------------------
    def _compile(self, scene, description):
        try:
            return self.programs.get(description.defines, description.vertex, description.fragment,
                                     description.chunks)
        except moderngl.Error as e:
            # the one way a valid scene can fail to link: more interpolated
            # F - P vectors than this GL has varyings for
            positional = sum(1 for l in scene.lights if l.positional)
            message = str(e).lower()
            if positional <= ALWAYS_LINKING_POSITIONAL_LIGHTS or ("varying" not in message and "output" not in message):
                raise
            raise InputError(scene.path, f"[[lights]]: {positional} point/spot lights need more "
                             f"interpolated varyings than this GL has (GL_MAX_VARYING_VECTORS = "
                             f"{self.ctx.info.get('GL_MAX_VARYING_VECTORS')}); use fewer") from None

    def program(self, scene, options: Options = Options()):
        return self._compile(scene, describe(scene, options))

    def _vao(self, prog):
        vao = self._vaos.get(prog.glo)
        if vao is None:
            content = [(self._buffers[a], "3f", a) for a in ATTRIBUTES if a in prog]
            vao = self.ctx.vertex_array(prog, content)
            self._vaos[prog.glo] = vao
        return vao

    def _prepare(self, scene, description):
        self.use(scene)
        prog = self._compile(scene, description)
        set_uniforms(prog, description.uniforms)
        return prog, self._vao(prog)

    def prepare(self, scene, options: Options = Options()):
        """Program + VAO with uniforms set: what `draw` needs (bench reuses it)."""
        return self._prepare(scene, describe(scene, options))

    # -- drawing ------------------------------------------------------------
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
        """Clear the target and draw a prepared VAO into it."""
        self._begin(self.fbo)
        vao.render(moderngl.TRIANGLES, vertices=self.vertex_count)

    def read_strips(self, rows: int = 64):
        """Yield (top, strip): the image `rows` rows at a time, top first
        (docs/scene-format.md), each strip float32 (n, W, 4). The CLI streams them
        to its files, so a 1080p render never holds the whole float image (33 MB)
        beside the GL's."""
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
        _flip_rows(data)  # GL's row 0 is the bottom; the raw layout's is the top
        return data

    def draw_scene(self, scene, options: Options = Options()) -> None:
        """Draw (scene, options) into the target (self.fbo), not read back."""
        _, vao = self.prepare(scene, options)
        self.draw(vao)

    def render(self, scene, options: Options = Options()) -> np.ndarray:
        """float32 (H, W, 4): linear RGB before clamping, coverage in alpha."""
        self.draw_scene(scene, options)
        return self.read()

    def gbuffer(self, scene):
        """(triangle id (H, W) int64, -1 where uncovered; barycentrics (H, W, 3) float64)."""
        _, vao = self._prepare(scene, gbuffer_program(scene))
        self.draw(vao)
        g = self.read().astype(np.float64)
        tri = np.rint(g[..., 3]).astype(np.int64) - 1
        return tri, g[..., :3]
