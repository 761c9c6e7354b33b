"""Program description -> GL draw -> float32 readback (docs/scene-format.md: raw layout).

`Renderer` holds GL state only (programs, the mesh's vertex buffers, the
render target) and is given the scene at each call, as pyrender's
renderer.render(scene, flags): buffers are uploaded again only when the mesh
or the eye changes, the target only when the size does.

Two layouts of the same triangles, each built when a program first needs it:
indexed (per-vertex P - E and N and an index buffer) for programs that read
only per-vertex attributes, and de-indexed (three corners per triangle) for
those that need the corner (the G-buffer's gl_VertexID % 3) or the
triangle's face normal n and centroid c, which come per triangle from float32
textures at texel gl_VertexID / 3, never repeated onto the corners. Positions
are camera-relative (P - E, in float64 then float32).
"""

from __future__ import annotations

from dataclasses import replace

import moderngl
import numpy as np

from ..scene import camera as cam_math
from ..constants import ALWAYS_LINKING_POSITIONAL_LIGHTS, MAX_SIZE
from ..scene.depth import fitted_camera
from ..errors import InputError
from .objects import GLObjects
from ..shading.options import Options
from .program import IdTarget, describe, gbuffer_program, id_target, material_table
from .shaders import ProgramCache

ATTRIBUTES = ("a_position", "a_normal", "a_material", "a_albedo", "a_uv")   # per vertex, or per corner when de-indexed
ID_ATTRIBUTES = ("a_object",)   # per vertex, only in programs that write ids of several objects (OBJECT_IDS)
WIDTHS = {"a_material": 1, "a_object": 1, "a_uv": 2}    # components of each attribute (3 unless named)
BASE_COLOR_TEXTURE = "u_base_color"                      # a textured scene's sampler (glsl/common/texture.glsl)
SRGB8_ALPHA8 = 0x8C43                                    # GL's sRGB texture format: texels decoded before filtering
MATERIAL_TEXTURE = "u_materials"                         # a scene of several materials: their table
TRIANGLE_TEXTURES = ("u_face_normals", "u_centroids")   # per triangle: texel gl_VertexID / 3
CORNER_ID_SHADERS = frozenset({"gbuffer.vert"})          # take the corner from gl_VertexID % 3
FIRST_TEXTURE_UNIT = 8   # above the units the viewer's own programs bind

DESCRIPTIONS_KEPT = 8    # (scene, options) descriptions a renderer keeps: a loop over methods stays cached
CORNER_CHUNK = 1 << 18   # triangles per piece: float64 temporaries stay ~20 MB whatever the mesh
TRIANGLE_TEXTURE_WIDTH = 1 << 12   # texels a row; divides CORNER_CHUNK, so a piece is whole rows


def vertex_values(scene, name: str) -> np.ndarray:
    """float32 (V, 3) of one attribute: P - E (rounded once from float64), N, C (vertex colours),
    or (V, 1) the vertex's row of the material table."""
    mesh = scene.mesh
    if name == "a_position":
        return (mesh.positions - np.asarray(scene.camera.position, np.float64)).astype("f4")
    if name in ("a_material", "a_object"):
        counts = [len(o.mesh.positions) for o in scene.objects]
        rows = scene.object_material if name == "a_material" else range(len(scene.objects))
        return np.repeat(np.asarray(rows, "f4"), counts)[:, None]
    if name == "a_albedo":
        return scene.vertex_albedo().astype("f4")
    if name == "a_uv":   # halved along a mirrored axis (Geometry._upload_image)
        halve = [np.broadcast_to([0.5 if o.mesh.texture is not None and w == "mirror" else 1.0
                                  for w in (getattr(o.mesh.texture, "wrap_s", ""), getattr(o.mesh.texture, "wrap_t", ""))],
                                 (len(o.mesh.positions), 2)) for o in scene.objects]
        return np.ascontiguousarray(mesh.uvs * np.concatenate(halve), "f4")
    return mesh.normals.astype("f4")


def triangle_pieces(scene, start: int = 0, stop: int | None = None, names=TRIANGLE_TEXTURES) -> dict:
    """float32 (k, 3) per-triangle values of triangles [start, stop): the unit face
    normal n and the camera-relative centroid c - E, from float64, rounded once."""
    mesh, eye = scene.mesh, np.asarray(scene.camera.position, np.float64)
    f = mesh.faces[start:stop]
    tri = mesh.corners(f)
    out = {}
    if "u_face_normals" in names:
        out["u_face_normals"] = mesh.face_normals(f, tri).astype("f4")
    if "u_centroids" in names:
        out["u_centroids"] = (mesh.centroids(f, tri) - eye).astype("f4")
    return out


def corner_arrays(scene) -> dict:
    """The de-indexed layout whole, as numpy: per-corner float32 (3F, 3) attributes
    and per-triangle float32 (F, 3) values (tests; the renderer builds it in pieces)."""
    corners = scene.mesh.faces.ravel()
    return {**{a: vertex_values(scene, a)[corners] for a in scene_attributes(scene)}, **triangle_pieces(scene)}


def scene_attributes(scene) -> tuple:
    """The ATTRIBUTES this scene has: a material row only for several materials, C only with vertex colours."""
    return tuple(a for a in ATTRIBUTES if not (a == "a_material" and len(scene.materials) == 1
                                               or a == "a_albedo" and scene.mesh.colors is None
                                               or a == "a_uv" and not scene.has_texture()))


class Geometry:
    """The GL objects of one mesh seen from one eye, each made on first use and
    written CORNER_CHUNK triangles at a time: no whole-mesh per-corner array is
    ever held beside the GL's own copy."""

    def __init__(self, objects, scene):
        self.objects, self.ctx, self.scene = objects, objects.ctx, scene
        self.count = len(scene.mesh.faces)
        self._vertex = {}     # name -> buffer (V, 3) float32
        self._corner = {}     # name -> buffer (3F, 3) float32
        self._texture = {}    # name -> texture of F float32 RGB texels
        self._index = None
        self._materials = None   # the material table's texture (several materials)
        self._images = {}        # id(Texture) -> its GL texture (a textured scene)

    def release(self):
        self.objects.free(*self._vertex.values(), *self._corner.values(), *self._texture.values(), self._index,
                          self._materials, *self._images.values())
        self._vertex, self._corner, self._texture, self._index, self._materials = {}, {}, {}, None, None
        self._images = {}

    def image_ranges(self) -> list:
        """[(GL texture, first corner, corners)]: each run of objects with one base-colour texture
        (an untextured object's: one white texel), uploaded once: sRGB, mipmapped, the file's wraps."""
        out = []
        for texture, first, count in self.scene.texture_ranges():
            key = id(texture)
            if key not in self._images:
                self._images[key] = self._upload_image(texture)
            out.append((self._images[key], 3 * first, 3 * count))
        return out

    def _upload_image(self, texture):
        """moderngl sets REPEAT or CLAMP_TO_EDGE; a mirrored axis is uploaded as the image and its
        mirror image side by side, repeated, its coordinate halved (vertex_values): the same
        texels at every coordinate as GL's MIRRORED_REPEAT."""
        texels = np.full((1, 1, 3), 255, np.uint8) if texture is None else texture.texels
        if texture is not None and texture.wrap_s == "mirror":
            texels = np.concatenate([texels, texels[:, ::-1]], axis=1)
        if texture is not None and texture.wrap_t == "mirror":
            texels = np.concatenate([texels, texels[::-1]], axis=0)
        texels = np.concatenate([texels, np.full(texels.shape[:2] + (1,), 255, np.uint8)], axis=-1)
        h, w = texels.shape[:2]
        limit = self.ctx.info.get("GL_MAX_TEXTURE_SIZE", MAX_SIZE)
        if max(w, h) > limit:
            raise InputError(texture.source, f"{w}x{h} texels exceed this GL's limit of {limit}")
        tex = self.objects.make("texture", (w, h), 4, np.ascontiguousarray(texels).tobytes(),
                                internal_format=SRGB8_ALPHA8)
        tex.build_mipmaps()
        tex.filter = (moderngl.LINEAR_MIPMAP_LINEAR, moderngl.LINEAR)
        if texture is not None:
            tex.repeat_x, tex.repeat_y = texture.wrap_s != "clamp", texture.wrap_t != "clamp"
        return tex

    def material_texture(self):
        """The material table: 3 RGBA float32 texels a material, a row each (program.material_table)."""
        if self._materials is None:
            self._materials = self.objects.make("texture", (3, len(self.scene.materials)), 4, dtype="f4")
            self._materials.filter = (moderngl.NEAREST, moderngl.NEAREST)
            self._materials.write(material_table(self.scene))
        return self._materials

    def write_materials(self, scene) -> None:
        """The same objects with other material values (as many): the table written again."""
        self.scene = replace(self.scene, objects=scene.objects, mesh=scene.mesh, material=scene.material)
        if self._materials is not None:
            self._materials.write(material_table(scene))

    def move(self, scene) -> None:
        """Same mesh, new eye: write the eye-relative objects again, in place."""
        self.scene = scene
        if "a_position" in self._vertex or "a_position" in self._corner:
            positions = vertex_values(scene, "a_position")   # P - E once, for both layouts
            if "a_position" in self._vertex:
                self._vertex["a_position"].write(positions)
            if "a_position" in self._corner:
                self._write_corners("a_position", self._corner["a_position"], positions)
        if "u_centroids" in self._texture:
            self._write_triangles(["u_centroids"])

    def vertex_buffer(self, name):
        if name not in self._vertex:
            self._vertex[name] = self.objects.make("buffer", vertex_values(self.scene, name))
        return self._vertex[name]

    def index_buffer(self):
        if self._index is None:
            faces = self.scene.mesh.faces
            self._index = self.objects.make("buffer", reserve=max(faces.size * 4, 4))
            for s in range(0, self.count, CORNER_CHUNK):
                self._index.write(np.ascontiguousarray(faces[s:s + CORNER_CHUNK], np.uint32), offset=s * 3 * 4)
        return self._index

    def corner_buffer(self, name):
        buf = self._corner.get(name)
        if buf is None:
            buf = self._corner[name] = self.objects.make("buffer", reserve=max(self.count * 3 * WIDTHS.get(name, 3) * 4, 4))
            self._write_corners(name, buf)
        return buf

    def _write_corners(self, name, buf, values=None):
        values = vertex_values(self.scene, name) if values is None else values
        faces = self.scene.mesh.faces
        width = values.shape[1]
        for s in range(0, self.count, CORNER_CHUNK):
            buf.write(values[faces[s:s + CORNER_CHUNK].ravel()], offset=s * 3 * width * 4)

    def textures(self, names) -> list:
        """The per-triangle textures of `names`, the missing ones built in one pass."""
        missing = [n for n in names if n not in self._texture]
        if missing:
            limit = self.ctx.info.get("GL_MAX_TEXTURE_SIZE", MAX_SIZE)
            width = min(TRIANGLE_TEXTURE_WIDTH, limit)
            rows = max(-(-self.count // width), 1)
            if rows > limit:
                raise InputError(self.scene.path, f"[mesh]: {self.count} triangles exceed this GL's "
                                                  f"{width} x {limit} per-triangle texture")
            for name in missing:
                tex = self._texture[name] = self.objects.make("texture", (width, rows), 3, dtype="f4")
                tex.filter = (moderngl.NEAREST, moderngl.NEAREST)
                tex.repeat_x = tex.repeat_y = False
            self._write_triangles(missing)
        return [self._texture[n] for n in names]

    def _write_triangles(self, names):
        width = self._texture[names[0]].width
        for s in range(0, self.count, CORNER_CHUNK):
            for name, piece in triangle_pieces(self.scene, s, s + CORNER_CHUNK, names).items():
                rows = -(-len(piece) // width)
                if rows * width != len(piece):   # the last row, padded
                    piece = np.concatenate([piece, np.zeros((rows * width - len(piece), 3), "f4")])
                self._texture[name].write(piece, viewport=(0, s // width, width, rows))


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


def _check_size(ctx, w, h):
    limit = min(ctx.info.get("GL_MAX_RENDERBUFFER_SIZE", MAX_SIZE), ctx.info.get("GL_MAX_TEXTURE_SIZE", MAX_SIZE))
    if w > limit or h > limit:
        raise InputError("--width/--height", f"{w}x{h} exceeds this GL's limit of {limit}")


class Renderer:
    """GL state for drawing scenes: programs cached per description key, the
    current mesh's buffers and a float32 target at the current camera size.

    Every GL object it makes is kept in one GLObjects and freed by `release`, its
    own programs included; a ProgramCache passed in belongs to the caller.
    strict_depth=False (the viewer, whose camera moves): near/far are checked for a new
    mesh only; a later pose that cannot be fitted draws with the camera's own."""

    def __init__(self, ctx, programs: ProgramCache | None = None, strict_depth: bool = True):
        self.ctx = ctx
        self.strict_depth = strict_depth
        self.objects = GLObjects(ctx)
        # `is None`: an empty cache is falsy (len 0) and must still be shared
        self.programs = programs if programs is not None else ProgramCache(ctx, self.objects)
        self.size = None
        self.vertex_count = 0
        self.uploads = 0            # times the mesh (or a new eye) was taken on: tests count them
        self._geometry = None       # Geometry of the current mesh and eye
        self._vaos = {}             # program glo -> (vao, [(texture, unit)])
        self._described = {}        # (id(scene), options) -> (scene, description): the last few
        self._prepared = None       # (description, geometry, program, vao) of the last prepare
        self.fbo = self._color = self._depth = None
        self.id_fbos = {}       # IdTarget -> (framebuffer, its ids renderbuffer): the ids beside the colour
        self._drawn_ids = None  # the IdTarget of the last draw with ids (read_frame reads it)

    def release(self):
        """Free everything this renderer made: VAOs, buffers, textures, target and its programs."""
        self.objects.release()
        self._vaos, self._geometry = {}, None   # size kept: callers read it after release
        self._prepared = None
        self.fbo = self._color = self._depth = None
        self.id_fbos, self._drawn_ids = {}, None   # freed with the rest: made again at the next ids draw
        self._described = {}
        if self.programs.objects is self.objects:
            self.programs.release()

    def _release_geometry(self):
        self._prepared = None
        self.objects.free(*(entry[0] for entry in self._vaos.values()))
        if self._geometry is not None:
            self._geometry.release()
        self._vaos, self._geometry = {}, None

    def _release_target(self):
        self.objects.free(*(x for pair in self.id_fbos.values() for x in pair), self.fbo, self._color, self._depth)
        self.fbo = self._color = self._depth = None
        self.id_fbos, self._drawn_ids = {}, None

    def _ids_target(self, target: IdTarget):
        """The target with one more colour attachment (program.IdTarget: the object's index + 1,
        0 where nothing is drawn) beside the same colour and depth buffers, made on first use at
        this size, one per format. unorm or float, not integer: moderngl clears every attachment
        with one glClear of a float colour, which the GL leaves undefined for an integer one
        (docs/benchmarks.md: depth and ids)."""
        if target not in self.id_fbos:
            ids = self.objects.make("renderbuffer", self.size, components=1, dtype=target.dtype)
            fbo = self.objects.make("framebuffer", color_attachments=[self._color, ids],
                                    depth_attachment=self._depth)
            self.id_fbos[target] = (fbo, ids)
        return self.id_fbos[target][0]

    # -- scene state --------------------------------------------------------
    def use(self, scene) -> None:
        """Make the buffers and target match this scene (uploads only what changed)."""
        g = self._geometry
        if self.strict_depth or g is None or g.scene.mesh is not scene.mesh:
            # each call (the answer must not depend on what was drawn before): a mesh outside
            # [near, far], or depths no buffer resolves, is InputError (exit 2)
            fitted_camera(scene)
        w, h = scene.camera.width, scene.camera.height
        if self.size != (w, h) or self.fbo is None:   # a new size, or the target released
            _check_size(self.ctx, w, h)
            self._release_target()
            try:
                self._color = self.objects.make("renderbuffer", (w, h), components=4, dtype="f4")
                self._depth = self.objects.make("depth_renderbuffer", (w, h))
                self.fbo = self.objects.make("framebuffer", color_attachments=[self._color],
                                             depth_attachment=self._depth)
            except moderngl.Error as e:   # the GL's own limit (memory), below its advertised size
                self._release_target()
                raise InputError("--width/--height", f"{w}x{h}: this GL cannot make the framebuffer "
                                                     f"({str(e).splitlines()[0]})") from None
            self.size = (w, h)
        g = self._geometry
        if g is not None and g.scene is scene:   # the scene drawn last, again (a render loop): all in place
            return
        same = g is not None and g.scene.mesh is scene.mesh and g.scene.material_key() == scene.material_key()
        if same and g.scene.materials != scene.materials:   # other values, same layout: the table in place
            g.write_materials(scene)
        if same and g.scene.camera.position == scene.camera.position:
            return
        if same:
            # same mesh, new eye: positions are stored camera-relative (P - E); a
            # moving camera (the viewer) keeps its own near/far where the fit fails
            g.move(scene)
        else:
            self._release_geometry()
            self._geometry = Geometry(self.objects, scene)
            self.vertex_count = len(scene.mesh.faces) * 3
        self.uploads += 1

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

    def program(self, scene, options: Options = Options(), depth: bool = False, ids: bool = False):
        return self._compile(scene, describe(scene, options, depth, ids))

    def _vao(self, prog, corner_ids: bool = False):
        """The program's VAO: indexed, unless it takes the corner (corner_ids) or
        per-triangle texels from gl_VertexID, which count corners only de-indexed."""
        entry = self._vaos.get(prog.glo)
        if entry is None:
            g = self._geometry
            textures = [t for t in TRIANGLE_TEXTURES if t in prog]
            names = [a for a in ATTRIBUTES + ID_ATTRIBUTES if a in prog]
            fmt = {a: f"{WIDTHS.get(a, 3)}f" for a in names}
            if corner_ids or textures:
                vao = self.objects.make("vertex_array", prog, [(g.corner_buffer(a), fmt[a], a) for a in names])
            else:
                vao = self.objects.make("vertex_array", prog, [(g.vertex_buffer(a), fmt[a], a) for a in names],
                                            index_buffer=g.index_buffer(), index_element_size=4)
            bound = g.textures(textures)
            if MATERIAL_TEXTURE in prog:
                textures, bound = [*textures, MATERIAL_TEXTURE], [*bound, g.material_texture()]
            units = list(zip(bound, range(FIRST_TEXTURE_UNIT, FIRST_TEXTURE_UNIT + len(textures))))
            for t, (_, unit) in zip(textures, units):
                prog[t].value = unit
            images = None   # a textured program: (unit, [(texture, first corner, corners)])
            if BASE_COLOR_TEXTURE in prog:
                unit = FIRST_TEXTURE_UNIT + len(textures)
                prog[BASE_COLOR_TEXTURE].value = unit
                images = (unit, g.image_ranges())
            entry = self._vaos[prog.glo] = (vao, units, images)
        return entry[0]

    def _prepare(self, scene, description):
        self.use(scene)
        last = self._prepared
        if last is not None and last[0] is description and last[1] is self._geometry:
            # the call before drew the same description on the same buffers (a render loop):
            # its program and VAO, without the program key's sort and the lookups again
            prog, vao = last[2], last[3]
        else:
            prog = self._compile(scene, description)
            vao = self._vao(prog, description.vertex in CORNER_ID_SHADERS)
            self._prepared = (description, self._geometry, prog, vao)
        # a program's uniforms stay set until another description writes them (the cache is
        # shared, so the last writer is kept beside the programs): a repeated call sets none
        if self.programs.uniforms_from.get(prog.glo) is not description:
            set_uniforms(prog, description.uniforms)
            self.programs.uniforms_from[prog.glo] = description
        return prog, vao

    def prepare(self, scene, options: Options = Options(), depth: bool = False, ids: bool = False):
        """Program + VAO with uniforms set: what `draw` needs (bench reuses it); depth, ids: the
        program also writes them (read_frame)."""
        return self._prepare(scene, self._describe(scene, options, depth, ids))

    def _describe(self, scene, options: Options, depth: bool = False, ids: bool = False):
        """describe(scene, options), kept for the last few (scene, options): scenes are immutable,
        so the same scene object asked again (a render loop) gets the same description without
        the projection, light rows and defines being formed again."""
        key = (id(scene), options, depth, ids)
        hit = self._described.get(key)
        if hit is not None and hit[0] is scene:
            return hit[1]
        description = describe(scene, options, depth, ids)
        if len(self._described) >= DESCRIPTIONS_KEPT:
            self._described.pop(next(iter(self._described)))
        self._described[key] = (scene, description)   # the scene kept alive: its id stays its own
        return description

    # -- drawing ------------------------------------------------------------
    def _begin(self, fbo):
        ctx = self.ctx
        fbo.use()
        ctx.viewport = (0, 0, *self.size)
        ctx.enable(moderngl.DEPTH_TEST | moderngl.CULL_FACE)
        ctx.front_face = "cw"   # counter-clockwise as seen: the y-mirrored projection reverses the winding
        ctx.cull_face = "back"
        ctx.depth_func = "<"
        fbo.clear(0.0, 0.0, 0.0, 0.0, depth=1.0)

    def draw(self, vao, ids: IdTarget | None = None):
        """Clear the target and draw a prepared VAO into it (ids: into the target of that format
        with the ids beside the colour, for a program prepared with ids: program.id_target)."""
        self._drawn_ids = ids
        self._begin(self.fbo if ids is None else self._ids_target(ids))
        _, units, images = self._vaos[vao.program.glo]
        for texture, unit in units:
            texture.use(unit)
        if images is None:
            vao.render(moderngl.TRIANGLES, vertices=self.vertex_count)
            return
        unit, ranges = images
        for texture, first, count in ranges:   # one draw per run of objects with one texture
            texture.use(unit)
            vao.render(moderngl.TRIANGLES, vertices=count, first=first)

    def read_strips(self, rows: int = 64):
        """Yield (top, strip): the image `rows` rows at a time, top first
        (docs/scene-format.md), each strip float32 (n, W, 4). The CLI streams them
        to its files, so a 1080p render never holds the whole float image (33 MB)
        beside the GL's."""
        w, h = self.size
        for top in range(0, h, rows):
            n = min(rows, h - top)
            strip = np.empty((n, w, 4), np.float32)
            # the target holds the image's rows top first (program.ROWS_TOP_FIRST)
            self.fbo.read_into(strip, viewport=(0, top, w, n), components=4, dtype="f4")
            yield top, strip

    def read(self) -> np.ndarray:
        w, h = self.size
        # one read straight into the result, already top row first (program.ROWS_TOP_FIRST):
        # no flip, which at 1080p cost ~5 ms of a ~50 ms call
        data = np.empty((h, w, 4), np.float32)
        self.fbo.read_into(data, components=4, dtype="f4")
        return data

    def read_depth(self, scene) -> np.ndarray:
        """float32 (H, W): the eye-space distance along the view axis of what the target
        holds, inf where nothing was drawn, row 0 at the top: the depth buffer inverted
        through the near and far the draw used (fitted, depth.py)."""
        w, h = self.size
        d = np.frombuffer(self.fbo.read(components=1, attachment=-1, dtype="f4"), np.float32).reshape(h, w)
        return cam_math.view_distance(2.0 * d.astype(np.float64) - 1.0, fitted_camera(scene, strict=False),
                                      d < 1.0)

    def read_frame(self, depth: bool = False, ids: bool = False) -> tuple:
        """(rgba, depth, ids) of the last draw, prepared with the same depth and ids; depth and
        ids None unless asked for: depth float32 (H, W) the view-axis distance, inf where nothing
        was drawn; ids int32 (H, W) the object's index in scene.objects, -1 where nothing was
        drawn; row 0 at the top."""
        rgba = self.read()
        z = obj = None
        # every large array read or made once and turned in place: no second one, whose fresh
        # pages cost more than the pass itself (docs/benchmarks.md: depth and ids)
        if depth:   # alpha = s / d: s / (s / d) is within 2 float32 roundings of d, s / 0 = inf
            alpha = rgba[..., 3]
            z = np.empty(alpha.shape, np.float32)
            with np.errstate(divide="ignore"):
                np.divide(np.float32(self._prepared[0].uniforms["u_depth_scale"]), alpha, out=z)
            np.ceil(alpha, out=alpha)   # the coverage again: 1 where drawn (0 < s / d <= 1/2), else 0
        if ids:     # index + 1, read into the format's small array (1 or 2 bytes a pixel), - 1 in one pass
            t = self._drawn_ids
            raw = np.empty(rgba.shape[:2], t.array)
            self.id_fbos[t][0].read_into(raw, components=1, attachment=1, dtype=t.dtype)
            obj = np.subtract(raw, 1, dtype=np.int32, casting="unsafe")   # unsafe: R32F's float
        return rgba, z, obj

    def draw_scene(self, scene, options: Options = Options(), depth: bool = False, ids: bool = False) -> None:
        """Draw (scene, options) into the target (ids: the one of the scene's ids format, with the
        ids beside the colour; depth: the distance in the colour's alpha), not read back."""
        _, vao = self.prepare(scene, options, depth, ids)
        self.draw(vao, id_target(scene) if ids else None)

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
