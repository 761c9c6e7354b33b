"""Base-colour textures (docs/scene-format.md: textures) on both engines and the float64 twin.

Every expected value is computed here independently: texels decoded by the sRGB formula in
float64, the tilted quad's cells by a float64 ray cast through each pixel centre; the
textured files are written by trimesh in the test (nothing outside the repository).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import pyrender_app as pa
from pyrender_app.errors import InputError
from pyrender_app.gl.program import describe
from pyrender_app.scene.texture import srgb_to_linear
from pyrender_app.shading.options import Options
from pyrender_app.shading.reference import reference_image

from helpers import scene_toml

QUAD_V = np.array([[-1, -1, 0], [1, -1, 0], [1, 1, 0], [-1, 1, 0]], float)
QUAD_F = np.array([[0, 1, 2], [0, 2, 3]])
QUAD_UV = np.array([[0, 0], [1, 0], [1, 1], [0, 1]], float)
LIGHT = pa.DirectionalLight(direction=(0.0, 0.0, -1.0))
EMISSIVE = pa.Material(ka=1.0, kd=0.0, ks=0.0)   # the picture is the texel itself
ENGINES = ("gl", "scanline")


@pytest.fixture(scope="module")
def renderer():
    r = pa.OffscreenRenderer()
    yield r
    r.release()


def quad_scene(texture, *, rotate=(0.0, 0.0, 0.0), camera=None, material=EMISSIVE, lights=(LIGHT,)):
    mesh = pa.Mesh(QUAD_V, QUAD_F, uvs=QUAD_UV, texture=texture, rotate=rotate)
    return pa.Scene(mesh=mesh, material=material, lights=list(lights),
                    camera=camera or pa.Camera(projection="orthographic", ymag=1.0, width=32, height=32))


def _trimesh_quad(image, material_kind: str):
    import trimesh
    from PIL import Image
    from trimesh.visual.material import PBRMaterial, SimpleMaterial

    im = Image.fromarray(image)
    material = (PBRMaterial(name="quad", baseColorTexture=im, baseColorFactor=[255, 128, 255, 255])
                if material_kind == "pbr" else SimpleMaterial(name="quad", image=im, diffuse=[255, 128, 255, 255]))
    return trimesh.Trimesh(QUAD_V, QUAD_F, visual=trimesh.visual.TextureVisuals(uv=QUAD_UV, material=material),
                           process=False)


@pytest.mark.parametrize("engine", ENGINES)
def test_fronto_parallel_quad_reproduces_its_texels(renderer, engine):
    """32x32 texels on 32x32 pixels under an orthographic camera: each pixel centre is a texel
    centre, so bilinear returns that texel exactly and the picture is the decoded texture
    (2e-3: the bar; llvmpipe's 8-bit sRGB decode measured 1.2e-3, the scan-line engine 3e-8)."""
    img = np.random.default_rng(1).integers(0, 256, (32, 32, 3), dtype=np.uint8)
    out = renderer.render(quad_scene(img), method="phong", engine=engine)
    assert out[..., 3].min() == 1.0
    assert np.abs(out[..., :3] - srgb_to_linear(img / 255.0)).max() < 2e-3


def _ray_cast_cells(camera, tilt_deg, cells, texels):
    """(cell parity (H, W), inside (H, W)): the float64 ray cast of each pixel centre onto the
    tilted quad; `inside` where the pixel's four corners land in the same cell as its centre,
    one texel (bilinear's reach) inside its edges."""
    h, w = camera.height, camera.width
    t = math.tan(math.radians(camera.fov_y) / 2.0)
    a = math.radians(tilt_deg)
    rot = np.array([[1, 0, 0], [0, math.cos(a), -math.sin(a)], [0, math.sin(a), math.cos(a)]])
    eye = np.asarray(camera.position, float)

    def uv_at(px, py):
        x = (2.0 * px / w - 1.0) * t * w / h
        y = (1.0 - 2.0 * py / h) * t
        d = np.stack([x, y, -np.ones_like(x)], -1)
        local_eye, local_d = rot.T @ eye, d @ rot   # the quad's frame: z = 0
        s = -local_eye[2] / local_d[..., 2]
        p = local_eye + s[..., None] * local_d
        return p[..., 0] / 2.0 + 0.5, p[..., 1] / 2.0 + 0.5

    jj, ii = np.mgrid[0:h, 0:w].astype(float)
    u, v = uv_at(ii + 0.5, jj + 0.5)
    cell = lambda u_, v_: (np.floor(u_ * cells) + np.floor(v_ * cells)).astype(int) % 2   # noqa: E731
    parity = cell(u, v)
    margin = 1.0 / (cells * texels)   # one texel in uv
    inside = (u > 0) & (u < 1) & (v > 0) & (v < 1)
    for du in (-margin, margin):
        for dv in (-margin, margin):
            for cx, cy in ((0, 0), (1, 0), (0, 1), (1, 1)):
                cu, cv = uv_at(ii + cx, jj + cy)
                inside &= cell(cu + du, cv + dv) == parity
    return parity, inside


@pytest.mark.parametrize("engine", ENGINES)
def test_tilted_checker_shows_the_ray_cast_cell(renderer, engine):
    """A checker (8 x 8 cells of 8 texels) on a quad tilted 70 degrees under a perspective camera:
    on >= 99% of the pixels whose footprint lies inside one cell the picture shows that cell's
    colour (measured: 100% of 3060 on both engines). Screen-linear u, v (no perspective
    division, the scan-line engine's other attributes) bend the cells: 54% of the same pixels."""
    cells, texels = 8, 8
    n = cells * texels
    jj, ii = np.mgrid[0:n, 0:n]
    parity_img = ((ii // texels) + ((n - 1 - jj) // texels)) % 2   # top row first; cell (0, 0) at the bottom
    img = np.repeat((parity_img * 255).astype(np.uint8)[..., None], 3, axis=-1)
    camera = pa.Camera(position=(0.0, 0.0, 2.2), fov_y=60.0, width=160, height=160)
    scene = quad_scene(img, rotate=(-70.0, 0.0, 0.0), camera=camera)
    out = renderer.render(scene, method="phong", engine=engine)
    parity, inside = _ray_cast_cells(camera, -70.0, cells, texels)
    assert inside.sum() > 3000   # the check covers most of the quad
    shown = (out[..., 1] > 0.5).astype(int)
    agree = (shown == parity)[inside].mean()
    assert agree >= 0.99, f"{engine}: {agree:.4f} of {inside.sum()} pixels show the ray-cast cell"


def _lit_scene(texture):
    camera = pa.Camera(position=(0.0, 0.0, 3.0), width=160, height=120, viewer="local")
    return quad_scene(texture, rotate=(-50.0, 20.0, 0.0), camera=camera,
                      material=pa.Material(color=(0.9, 0.8, 0.7), ka=0.2, kd=0.7, ks=0.4),
                      lights=(pa.PointLight(position=(0.5, 1.0, 2.0)),))


SMOOTH = np.stack([*np.meshgrid(np.linspace(40, 220, 16), np.linspace(220, 60, 16)), np.full((16, 16), 128.0)],
                  -1).astype(np.uint8)


@pytest.mark.parametrize("method", ["phong", "gouraud", "hybrid"])
def test_gl_matches_the_float64_twin_with_a_texture(renderer, method):
    """The twin samples the texture bilinearly at the G-buffer's perspective-correct uv; GL
    agrees within 2e-3 (measured 9e-4: float32 shading and llvmpipe's 8-bit filter weights),
    magnified (16 texels over ~80 pixels: no mip level but the first)."""
    scene = _lit_scene(SMOOTH)
    with renderer.gl() as gl:
        ref = reference_image(gl, scene, Options(method=method))
    out = renderer.render(scene, method=method)
    cov = (ref[..., 3] > 0) & (out[..., 3] > 0)
    assert cov.sum() > 4000
    assert np.abs(out[..., :3] - ref[..., :3])[cov].max() < 2e-3


@pytest.mark.parametrize("method", ["phong", "gouraud", "hybrid"])
def test_gl_and_scanline_agree_as_closely_textured_as_untextured(renderer, method):
    """The same lit quad with and without a (smooth, magnified) texture: GL against the scan-line
    engine over the pixels both cover away from the edges. The scan-line engine interpolates
    N, E - P and F - P in screen space, GL perspective-correctly; that difference is the
    same with the texture, which only adds the two filters' difference (llvmpipe's 8-bit
    weights: < 1e-3), so the textured difference may exceed the untextured one by 1e-3 at
    most. Measured max |GL - scan-line| (phong, gouraud, hybrid): untextured 0.050, 0.030,
    0.030; textured 0.017, 0.009, 0.009 (the texel, <= 0.8, scales the lit terms down)."""
    diffs = {}
    for name, tex in (("plain", None), ("textured", SMOOTH)):
        scene = _lit_scene(tex) if tex is not None else pa.Scene(
            mesh=pa.Mesh(QUAD_V, QUAD_F, rotate=(-50.0, 20.0, 0.0)), material=_lit_scene(SMOOTH).material,
            lights=_lit_scene(SMOOTH).lights, camera=_lit_scene(SMOOTH).camera)
        gl = renderer.render(scene, method=method)
        sl = renderer.render(scene, method=method, engine="scanline")
        a = (gl[..., 3] > 0) & (sl[..., 3] > 0)
        inner = a & np.roll(a, 1, 0) & np.roll(a, -1, 0) & np.roll(a, 1, 1) & np.roll(a, -1, 1)
        diffs[name] = np.abs(gl[..., :3] - sl[..., :3])[inner].max()
    assert diffs["textured"] <= diffs["plain"] + 1e-3, diffs


def test_untextured_program_is_unchanged_and_textured_compiles_sampling():
    """The defines are the program cache key: a scene without a texture gets the key it had
    before textures existed (no TEXTURE define at all), so its program is the same one."""
    plain = pa.Scene(mesh=pa.Mesh(QUAD_V, QUAD_F), lights=[LIGHT])
    textured = quad_scene(SMOOTH, material=pa.Material())
    d_plain = describe(plain, Options()).defines
    d_tex = describe(textured, Options()).defines
    assert "TEXTURE" not in d_plain and d_tex.get("TEXTURE") == 1
    assert {k: v for k, v in d_tex.items() if k != "TEXTURE"} == d_plain
    vs, fs = describe(plain, Options()).sources()
    assert "u_base_color" not in fs and "v_uv" not in vs
    vs, fs = describe(textured, Options()).sources()
    assert "u_base_color" in fs and "v_uv" in vs


@pytest.mark.parametrize("kind,ext", [("pbr", "glb"), ("pbr", "gltf"), ("simple", "obj")])
@pytest.mark.parametrize("engine", ENGINES)
def test_textured_files_show_texture_times_factor(renderer, tmp_path, kind, ext, engine):
    """glTF baseColorTexture x baseColorFactor, OBJ map_Kd x Kd, as trimesh writes them: the
    fronto-parallel picture is the decoded texel times the factor (1, 128/255, 1)."""
    img = np.random.default_rng(2).integers(0, 256, (32, 32, 3), dtype=np.uint8)
    path = tmp_path / f"quad.{ext}"
    _trimesh_quad(img, kind).export(str(path))
    (tmp_path / "scene.toml").write_text(scene_toml(
        {"path": path.name}, [{"type": "directional", "direction": [0, 0, -1]}],
        camera={"projection": "orthographic", "ymag": 1.0, "width": 32, "height": 32},
    ).replace("[material]\n", ""))
    scene = pa.load_scene(tmp_path / "scene.toml")
    scene = scene.with_materials(ka=1.0, kd=0.0, ks=0.0)
    assert scene.mesh.texture is not None or scene.textures()[0]
    factor = np.array(scene.materials[0].color)
    assert factor == pytest.approx([1.0, 128 / 255, 1.0], abs=1e-6)
    out = renderer.render(scene, method="phong", engine=engine)
    assert np.abs(out[..., :3] - srgb_to_linear(img / 255.0) * factor).max() < 2e-3

    # texture = false ignores the file's; texture = "file.png" replaces it
    from PIL import Image
    Image.fromarray(np.full((4, 4, 3), 255, np.uint8)).save(tmp_path / "white.png")
    for key, want in (("false", factor), ('"white.png"', factor)):
        text = (tmp_path / "scene.toml").read_text().replace("[mesh]\n", f"[mesh]\ntexture = {key}\n")
        (tmp_path / "other.toml").write_text(text)
        s = pa.load_scene(tmp_path / "other.toml").with_materials(ka=1.0, kd=0.0, ks=0.0)
        got = renderer.render(s, method="phong", engine=engine)
        assert np.abs(got[..., :3] - want).max() < 2e-3


def test_texture_key_errors_name_the_key(tmp_path, scene_from):
    light = [{"type": "directional", "direction": [0, 0, -1]}]
    from PIL import Image
    Image.fromarray(SMOOTH).save(tmp_path / "ok.png")
    (tmp_path / "t.png").write_bytes(b"not a png")
    with pytest.raises(InputError, match=r"\[mesh\]\.texture: the mesh has no texture coordinates"):
        scene_from(scene_toml({"primitive": "icosphere", "texture": "ok.png"}, light))
    with pytest.raises(InputError, match=r"cannot read the image .*t\.png"):
        scene_from(scene_toml({"primitive": "plane", "texture": "t.png"}, light))
    with pytest.raises(InputError, match=r"texture: expected an image file's name or false"):
        scene_from(scene_toml({"primitive": "plane", "texture": True}, light))
    with pytest.raises(InputError, match=r"texture: the mesh has no texture coordinates"):
        pa.Mesh(QUAD_V, QUAD_F, texture=SMOOTH)


@pytest.mark.parametrize("wrap", ["repeat", "clamp", "mirror"])
@pytest.mark.parametrize("engine", ENGINES)
def test_wrap_modes_match_the_twin(renderer, wrap, engine):
    """uv from -1 to 2 over a fronto-parallel quad: three periods, each wrap mode's texels as
    the float64 twin's wrap (GL's REPEAT, CLAMP_TO_EDGE, MIRRORED_REPEAT)."""
    from pyrender_app.scene.texture import Texture, sample_bilinear, texture_of_image

    img = np.random.default_rng(3).integers(0, 256, (8, 8, 3), dtype=np.uint8)
    t = texture_of_image(img, "test")
    tex = Texture(t.texels, wrap, wrap)
    mesh = pa.Mesh(QUAD_V, QUAD_F, uvs=QUAD_UV * 3.0 - 1.0, texture=tex)
    scene = pa.Scene(mesh=mesh, material=EMISSIVE, lights=[LIGHT],
                     camera=pa.Camera(projection="orthographic", ymag=1.0, width=48, height=48))
    out = renderer.render(scene, method="phong", engine=engine)
    c = (np.arange(48) + 0.5) / 48.0
    u, v = np.meshgrid(c * 3.0 - 1.0, (1.0 - c) * 3.0 - 1.0)
    want = sample_bilinear(tex, np.stack([u, v], -1))
    assert np.abs(out[..., :3] - want).max() < 4e-3   # llvmpipe's 8-bit filter weights at half-texel offsets


def test_texture_key_on_a_plain_obj_with_vt(renderer, tmp_path, scene_from):
    """An OBJ with vt and no material: `texture = "file.png"` maps the image with its vt."""
    from PIL import Image
    img = np.random.default_rng(4).integers(0, 256, (32, 32, 3), dtype=np.uint8)
    Image.fromarray(img).save(tmp_path / "img.png")
    lines = [f"v {x:g} {y:g} 0" for x, y, _ in QUAD_V] + [f"vt {u:g} {v:g}" for u, v in QUAD_UV]
    lines += [f"f {a + 1}/{a + 1} {b + 1}/{b + 1} {c + 1}/{c + 1}" for a, b, c in QUAD_F]
    (tmp_path / "quad.obj").write_text("\n".join(lines) + "\n")
    scene = scene_from(scene_toml({"path": "quad.obj", "texture": "img.png"},
                                  [{"type": "directional", "direction": [0, 0, -1]}],
                                  material={"ka": 1.0, "kd": 0.0, "ks": 0.0},
                                  camera={"projection": "orthographic", "ymag": 1.0, "width": 32, "height": 32}))
    out = renderer.render(scene, method="phong")
    assert np.abs(out[..., :3] - srgb_to_linear(img / 255.0)).max() < 2e-3


@pytest.mark.parametrize("engine", ENGINES)
def test_compare_measures_a_textured_scene(engine):
    """compare's float64 twin carries the texture: phong, an exact method, stays at float32's
    rounding (< 2e-3 max: llvmpipe's filter weights on GL) on a lit, textured scene; with the twin
    untextured the same renders would differ by the texture itself (> 0.1)."""
    scene = _lit_scene(SMOOTH)
    report = pa.compare(scene, methods=["phong"], engine=engine)
    assert report["methods"]["phong"]["max_abs_error"] < 2e-3
    plain = pa.Scene(mesh=pa.Mesh(QUAD_V, QUAD_F, rotate=(-50.0, 20.0, 0.0)), material=scene.material,
                     lights=scene.lights, camera=scene.camera)
    r = pa.OffscreenRenderer()
    try:
        gap = np.abs(r.render(scene, method="phong", engine=engine)[..., :3]
                     - r.render(plain, method="phong", engine=engine)[..., :3]).max()
    finally:
        r.release()
    assert gap > 0.1


@pytest.mark.parametrize("engine", ENGINES)
def test_objects_with_different_textures(renderer, engine):
    """Three objects: two quads with their own textures and an untextured one between them (its
    texel is 1): each shows its own, in one picture (GL draws a run per texture)."""
    rng = np.random.default_rng(5)
    imgs = [rng.integers(0, 256, (8, 8, 3), dtype=np.uint8) for _ in range(2)]
    small = QUAD_V * [1.0 / 3.0, 1.0, 1.0]
    meshes = [pa.Mesh(small, QUAD_F, uvs=QUAD_UV, texture=imgs[0], translate=(-2.0 / 3.0, 0, 0)),
              pa.Mesh(small, QUAD_F, translate=(0, 0, 0)),
              pa.Mesh(small, QUAD_F, uvs=QUAD_UV, texture=imgs[1], translate=(2.0 / 3.0, 0, 0))]
    scene = pa.Scene(objects=[pa.Object(m, EMISSIVE) for m in meshes], lights=[LIGHT],
                     camera=pa.Camera(projection="orthographic", ymag=1.0, width=24, height=24))
    out = renderer.render(scene, method="phong", engine=engine)
    # each third is 8 x 24 pixels: 8 texels across, 8 down over 24 rows (magnified 3x vertically)
    from pyrender_app.scene.texture import sample_bilinear
    c = (np.arange(24) + 0.5) / 24.0
    u, v = np.meshgrid(((np.arange(8) + 0.5) / 8.0), 1.0 - c)
    uv = np.stack([u, v], -1)
    for k, cols in ((0, slice(0, 8)), (2, slice(16, 24))):
        want = sample_bilinear(scene.objects[k].mesh.texture, uv)
        assert np.abs(out[:, cols, :3] - want).max() < 4e-3
    assert np.abs(out[:, 8:16, :3] - 1.0).max() < 1e-6


def test_gltf_sampler_wrap_modes_and_api_keywords(tmp_path):
    """A glTF's sampler gives the wrap modes (trimesh keeps the image, not the sampler: read from
    the file's JSON); Mesh.load / from_trimesh take texture=False (none) or an image (replaces)."""
    import json

    import trimesh

    img = np.random.default_rng(6).integers(0, 256, (8, 8, 3), dtype=np.uint8)
    _trimesh_quad(img, "pbr").export(str(tmp_path / "quad.gltf"))
    doc = json.loads((tmp_path / "quad.gltf").read_text())
    doc["samplers"] = [{"wrapS": 33071, "wrapT": 33648}]
    for t in doc["textures"]:
        t["sampler"] = 0
    (tmp_path / "quad.gltf").write_text(json.dumps(doc))
    mesh = pa.Mesh.load(tmp_path / "quad.gltf")
    assert (mesh.texture.wrap_s, mesh.texture.wrap_t) == ("clamp", "mirror")
    assert np.array_equal(mesh.texture.texels, img[::-1])   # kept bottom row first
    assert pa.Mesh.load(tmp_path / "quad.gltf", texture=False).texture is None
    tm = _trimesh_quad(img, "simple")
    assert np.array_equal(pa.Mesh.from_trimesh(tm).texture.texels, img[::-1])
    white = np.full((2, 2, 3), 255, np.uint8)
    assert pa.Mesh.from_trimesh(tm, texture=white).texture.texels.min() == 255
    assert pa.Mesh.from_trimesh(tm, texture=False).uvs is None
    with pytest.raises(InputError, match="texture: the mesh has no texture coordinates"):
        pa.Mesh.from_trimesh(trimesh.creation.box(), texture=white)


def test_texture_files_that_are_not_images(tmp_path, scene_from):
    import os
    light = [{"type": "directional", "direction": [0, 0, -1]}]
    os.mkfifo(tmp_path / "pipe.png")
    (tmp_path / "folder.png").mkdir()
    for name, message in (("missing.png", "image .*missing.png not found"), ("pipe.png", "image .*pipe.png is a FIFO"),
                          ("folder.png", "image .*folder.png is a folder")):
        with pytest.raises(InputError, match=r"\[mesh\]\.texture: " + message):
            scene_from(scene_toml({"primitive": "plane", "texture": name}, light))


def test_a_posed_object_keeps_its_texture(renderer):
    """pa.Object(mesh, pose=M): the placed mesh carries the texture and uvs (a shift by 0.5 on x
    moves the picture by 8 of the 32 pixels)."""
    img = np.random.default_rng(7).integers(0, 256, (32, 32, 3), dtype=np.uint8)
    pose = np.eye(4)
    pose[0, 3] = 0.5
    mesh = pa.Mesh(QUAD_V, QUAD_F, uvs=QUAD_UV, texture=img)
    scene = pa.Scene(objects=[pa.Object(mesh, EMISSIVE, pose=pose)], lights=[LIGHT],
                     camera=pa.Camera(projection="orthographic", ymag=1.0, width=32, height=32))
    out = renderer.render(scene, method="phong")
    assert np.abs(out[:, 8:, :3] - srgb_to_linear(img[:, :24] / 255.0)).max() < 2e-3


def _ply(path, uvs: bool, texture_file: str | None = None):
    """An ASCII PLY of the quad, with per-vertex s, t (and a TextureFile comment) or without."""
    head = ["ply", "format ascii 1.0"] + ([f"comment TextureFile {texture_file}"] if texture_file else [])
    head += ["element vertex 4", "property float x", "property float y", "property float z"]
    head += ["property float s", "property float t"] if uvs else []
    head += ["element face 2", "property list uchar int vertex_indices", "end_header"]
    rows = [" ".join(f"{x:g}" for x in (*p, *(uv if uvs else ()))) for p, uv in zip(QUAD_V, QUAD_UV)]
    path.write_text("\n".join(head + rows + [f"3 {a} {b} {c}" for a, b, c in QUAD_F]) + "\n")


@pytest.mark.parametrize("ext", ["ply", "obj"])
def test_texture_coordinates_without_an_image_are_untextured(renderer, tmp_path, ext):
    """A PLY's s, t or an OBJ's vt with no image: trimesh fills in a made-up material (a 2 x 2
    grey image, 0.4 grey colours) that no file gave. The file renders as the same file without
    texture coordinates (the default material, no texture sampling), not at 0.4 x 0.13."""
    if ext == "ply":
        _ply(tmp_path / "uv.ply", True)
        _ply(tmp_path / "plain.ply", False)
    else:
        v = [f"v {x:g} {y:g} 0" for x, y, _ in QUAD_V]
        # its material library missing, as trimesh's chair_model.obj's: trimesh reads it
        (tmp_path / "uv.obj").write_text("\n".join(["mtllib missing.mtl", "o quad", "usemtl m"] + v + [
            f"vt {u:g} {w:g}" for u, w in QUAD_UV] + [
            f"f {a + 1}/{a + 1} {b + 1}/{b + 1} {c + 1}/{c + 1}" for a, b, c in QUAD_F]) + "\n")
        (tmp_path / "plain.obj").write_text("\n".join(v + [f"f {a + 1} {b + 1} {c + 1}" for a, b, c in QUAD_F]) + "\n")
    with_uv, plain = (pa.load_scene(tmp_path / f"{name}.{ext}") for name in ("uv", "plain"))
    assert not with_uv.has_texture() and with_uv.objects[0].material is None
    assert "TEXTURE" not in describe(with_uv, Options("phong")).defines
    for engine in ENGINES:
        a = renderer.render(with_uv, method="phong", engine=engine)
        b = renderer.render(plain, method="phong", engine=engine)
        assert (a[..., 3] > 0).sum() > 100 and np.array_equal(a, b)


def test_a_ply_texture_is_not_darkened_by_a_made_up_colour(renderer, tmp_path):
    """A PLY's TextureFile: the texels times the default material's colour (1, 1, 1), as the
    same quad made in code with the image; trimesh's made-up 0.4 grey is no colour of the file."""
    from PIL import Image
    img = np.random.default_rng(6).integers(0, 256, (32, 32, 3), dtype=np.uint8)
    Image.fromarray(img).save(tmp_path / "img.png")
    _ply(tmp_path / "quad.ply", True, "img.png")
    scene = pa.load_scene(tmp_path / "quad.ply")
    assert scene.has_texture() and scene.objects[0].material is None
    emissive = pa.Scene(objects=[pa.Object(scene.objects[0].mesh, EMISSIVE)], lights=[LIGHT],
                        camera=pa.Camera(projection="orthographic", ymag=1.0, width=32, height=32))
    out = renderer.render(emissive, method="phong")
    assert np.abs(out[..., :3] - srgb_to_linear(img / 255.0)).max() < 2e-3
