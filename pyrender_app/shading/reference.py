"""Independent float64 evaluation of each method's formula (docs/scene-format.md: shading).

The GPU supplies only visibility: a G-buffer of triangle id and
perspective-correct barycentrics b. Everything else is computed here in
float64 from the mesh data: P = sum b_i P_i, N = sum b_i N_i, H = n + N, the
light and view vectors, and the method's own surface (its registry record,
pyrender_app/shading/surfaces.py). The same guards as the GLSL
(glsl/common/guards.glsl) are applied, so hard cases compare too.

Every guarded quantity is also shown to a `probe` (NO_PROBE by default): the
stress audit (pyrender_app/analysis/stress.py) is one, so it reads these formulas
rather than a copy of them.
"""

from __future__ import annotations

import numpy as np

from ..scene import camera as cam_math
from ..constants import ATTEN_FLOOR, TINY2, TINY_DIST2
from .options import Options
from ..scene.scene import DirectionalLight, PointLight
from .surfaces import NO_PROBE, NoProbe, dot, eq27_wrap, eq35_light_vector, eq37_spot_base, pow01, safe_normalize  # noqa: F401 (NoProbe: for R.NoProbe)
from .vertex import corner_colours, corner_lights, corner_view, light_arrays




def _norm(v):
    return np.sqrt(dot(v, v))


def _atten(light, FP, L, k, probe):
    if light.attenuation is None:
        return 1.0
    c0, c1, c2 = light.attenuation
    d = dot(FP, L) / k
    denom = c0 + d * (c1 + d * c2)
    probe.floor("attenuation", denom, ATTEN_FLOOR)
    return 1.0 / np.maximum(denom, ATTEN_FLOOR)


def light_samples(scene, P, vectors="exact", centroid=None, probe=NO_PROBE):
    """[(L, radiance)] per light at camera-relative points P (..., 3).

    vectors: exact (Eq. 35), reflect (Eq. 36/37 with k = 1/|F - c| per
    triangle), reflect-literal (Eq. 36/37 with the paper's unscaled F - P).
    """
    eye = np.asarray(scene.camera.position, np.float64)
    out = []
    for light in scene.lights:
        rad = light.radiance
        if isinstance(light, DirectionalLight):
            L = np.broadcast_to(light.toward_light, P.shape)
            out.append((L, np.broadcast_to(rad, P.shape)))
            continue
        F = np.subtract(light.position, eye)
        k = np.ones(P.shape[:-1])
        if vectors != "exact":
            cc = np.broadcast_to(centroid, P.shape) if centroid.ndim == P.ndim else centroid
            Fc = F - cc
            if vectors == "reflect" or isinstance(light, PointLight):
                probe.squared("|F-c|^2 (k)", dot(Fc, Fc), TINY_DIST2, (_norm(F) + _norm(cc)) ** 2)
        if vectors == "reflect":
            Fc = F - centroid
            k = 1.0 / np.sqrt(np.maximum(dot(Fc, Fc), TINY_DIST2))
        FP = k[..., None] * (F - P)
        if vectors == "exact":
            probe.squared("|F-P|^2 (Eq. 35)", dot(F - P, F - P), TINY2, (_norm(F) + _norm(P)) ** 2)
        spot = 1.0
        if isinstance(light, PointLight):
            if vectors == "exact":
                L = eq35_light_vector(FP)
            else:
                Fc = F - centroid
                axis = Fc / np.sqrt(np.maximum(dot(Fc, Fc), TINY_DIST2))[..., None]
                H = axis + FP
                L = eq27_wrap(H, axis)  # Eq. 36 about normalize(F - c)
        else:
            S = light.toward_light
            if vectors == "exact":
                L = eq35_light_vector(FP)
                base = dot(S, L)
            else:
                H = S + FP
                L = eq27_wrap(H, np.broadcast_to(S, H.shape))  # Eq. 36
                base = eq37_spot_base(H, S)
            probe.pow_base(base, light.exponent)
            spot = pow01(base, light.exponent)
        if vectors != "exact":
            probe.squared("H.H (Eq. 36/37)", dot(H, H), TINY2, (1.0 + k * _norm(F - P)) ** 2)
        r = rad * (np.asarray(spot)[..., None] * np.asarray(_atten(light, FP, L, k, probe))[..., None])
        out.append((L, np.broadcast_to(r, P.shape)))
    return out


def view_vectors(scene, P, vectors="exact", centroid=None, probe=NO_PROBE):
    v = cam_math.view_direction(scene.camera)
    if scene.camera.viewer == "infinite":
        return np.broadcast_to(v, P.shape)
    EP = -P
    if vectors == "exact":
        probe.squared("|E-P|^2", dot(EP, EP), TINY2, dot(P, P))
        return safe_normalize(EP)
    k = np.ones(P.shape[:-1])
    if vectors == "reflect":
        cc = np.broadcast_to(centroid, P.shape) if centroid.ndim == P.ndim else centroid
        probe.squared("|E-c|^2 (k)", dot(cc, cc), TINY_DIST2, dot(cc, cc))
        k = 1.0 / np.sqrt(np.maximum(dot(centroid, centroid), TINY_DIST2))
        scaled = EP * k[..., None]
    else:
        scaled = EP
    H = v + scaled
    probe.squared("H.H (Eq. 38)", dot(H, H), TINY2, (1.0 + k * _norm(EP)) ** 2)
    return eq27_wrap(H, np.broadcast_to(v, EP.shape))  # Eq. 38


class Materials:
    """Each shaded point's material: C and C_s (..., 3), ka, kd, ks and n (...); a scene of
    objects has one per triangle, and vertex colours give C per point."""

    def __init__(self, scene, t, C=None):
        table = np.asarray([[*m.color, *m.specular_color, m.ka, m.kd, m.ks, m.shininess] for m in scene.materials])
        rows = table[scene.face_material()[t]] if len(table) > 1 else np.broadcast_to(table[0], (len(t), 10))
        self.C = rows[:, 0:3] if C is None else C
        self.Cs, self.ka, self.kd, self.ks, self.n = rows[:, 3:6], rows[:, 6], rows[:, 7], rows[:, 8], rows[:, 9]
        self.any_specular = any(m.ks > 0 for m in scene.materials)

    def at_corners(self, C):
        """The same materials at each of the triangles' three corners, C (K, 3, 3) given per corner."""
        out = object.__new__(Materials)
        out.C = C
        out.Cs = np.broadcast_to(self.Cs[:, None], C.shape)
        for k in ("ka", "kd", "ks", "n"):
            setattr(out, k, np.broadcast_to(getattr(self, k)[:, None], C.shape[:-1]))
        out.any_specular = self.any_specular
        return out


def _lit(mat, surface, samples, V, diffuse=True, specular=True, probe=NO_PROBE):
    total = 0.0
    for L, rad in samples:
        NL = surface.diffuse(L)
        probe.gate(NL)
        c = 0.0
        if diffuse:
            c = c + (mat.kd * np.maximum(NL, 0.0))[..., None] * mat.C
        if specular and mat.any_specular:
            gate = NL > 0.0
            if surface.blinn:
                probe.squared("|L+V|^2 (Blinn)", dot(L + V, L + V), TINY2, 4.0, where=gate)
            base = surface.highlight(L, V, NL)
            exponent = mat.n * surface.exponent_scale
            probe.pow_base(base, exponent, where=gate)
            spec = gate.astype(np.float64) * pow01(base, exponent)
            c = c + (mat.ks * spec)[..., None] * mat.Cs
        total = total + rad * c
    return total


def _stage(scene, mat, surface, P, centroid, vectors, terms, probe):
    """One stage's lighting: `terms` of the surface at P, with the stage's vectors."""
    specular = "specular" in terms and mat.any_specular
    V = view_vectors(scene, P, vectors, centroid, probe if specular else NO_PROBE)
    return _lit(mat, surface, light_samples(scene, P, vectors, centroid, probe), V,
                diffuse="diffuse" in terms, specular="specular" in terms, probe=probe)


def texels(scene, t, b) -> "np.ndarray | None":
    """float64 (K, 3): the base-colour texel at each shaded point (triangles t, barycentrics b),
    bilinear at uv = sum b_i uv_i, 1 on an untextured object's triangles; None for an untextured scene."""
    if not scene.has_texture():
        return None
    from ..scene.texture import sample_bilinear

    textures, _ = scene.textures()
    which = scene.face_texture()[t]
    uv = np.einsum("ki,kij->kj", b, scene.mesh.uvs[scene.mesh.faces[t]])
    out = np.ones((len(t), 3))
    for k, texture in enumerate(textures):
        sel = which == k
        out[sel] = sample_bilinear(texture, uv[sel])
    return out


def shade(scene, options: Options, tri, bary, probe=NO_PROBE, uv_bary=None) -> np.ndarray:
    """float64 (H, W, 3) radiance of options.method at every covered pixel (0 elsewhere).
    uv_bary: the barycentrics texture coordinates interpolate with (default bary)."""
    rec = options.record
    blinn = options.highlight == "blinn"
    mesh = scene.mesh
    eye = np.asarray(scene.camera.position, np.float64)
    covered = tri >= 0
    t = tri[covered]
    b = bary[covered]
    corners = mesh.faces[t]                                   # (K, 3)
    Pc = mesh.positions[corners] - eye                        # (K, 3, 3) camera-relative
    Nc = mesh.normals[corners]
    albedo = scene.vertex_albedo()
    Cc = None if albedo is None else albedo[corners]          # (K, 3, 3) vertex colours
    mat = Materials(scene, t, None if Cc is None else np.einsum("ki,kij->kj", b, Cc))
    texel = texels(scene, t, b if uv_bary is None else uv_bary[covered])
    base_C = mat.C
    if texel is not None:
        mat.C = mat.C * texel                                 # C per pixel: ambient and diffuse
    color = mat.ka[:, None] * mat.C                           # ambient
    centroid = Pc.mean(axis=1)

    if rec.vertex_terms:
        # Eq. 1 at each corner with exact vectors (the scan-line engine's own formula), then
        # interpolated with b
        at = mat.at_corners(np.broadcast_to(base_C[:, None], Pc.shape) if Cc is None else Cc)
        specular = "specular" in rec.vertex_terms and mat.any_specular
        lights = light_arrays(scene, eye)
        V = corner_view(Pc, cam_math.view_direction(scene.camera), scene.camera.viewer == "local",
                        probe if specular else NO_PROBE)
        diff, spec = corner_lights(lights, Pc, Nc, V, blinn, at.n, at.ks, specular, probe)
        kd = at.kd if "diffuse" in rec.vertex_terms else np.zeros_like(at.kd)
        vc = corner_colours(diff, spec, lights.radiance, at.ka, kd, at.ks, at.C, at.Cs)
        color = np.einsum("ki,kij->kj", b, np.broadcast_to(vc, Pc.shape))
        if texel is not None:   # the texel times the interpolated ambient + diffuse, not the highlight
            ad = corner_colours(diff, spec, lights.radiance, at.ka, kd, 0.0 * at.ks, at.C, at.Cs)
            ad = np.einsum("ki,kij->kj", b, np.broadcast_to(ad, Pc.shape))
            color = ad * texel + (color - ad)
    if rec.fragment_terms:
        P = np.einsum("ki,kij->kj", b, Pc)
        N = np.einsum("ki,kij->kj", b, Nc)
        n = mesh.face_normals()[t]
        H = n + N                                              # Eq. 28
        surface = rec.surface(N, H, n, blinn, probe)
        if "diffuse" in rec.fragment_terms or mat.any_specular or probe is not NO_PROBE:
            color = color + _stage(scene, mat, surface, P, centroid, options.resolved_vectors(),
                                   rec.fragment_terms, probe)
    out = np.zeros(tri.shape + (3,))
    out[covered] = color
    return out


def reference_image(renderer, scene, options: Options = Options(), gbuf=None):
    """float64 (H, W, 4): the method's formula in float64, coverage in alpha."""
    tri, bary = gbuf if gbuf is not None else renderer.gbuffer(scene)
    rgb = shade(scene, options, tri, bary)
    return np.concatenate([rgb, (tri >= 0)[..., None].astype(np.float64)], axis=-1)


def screen_reference(scene, options: Options, tri) -> np.ndarray:
    """float64 (H, W, 4) as reference_image, on triangle ids `tri` with screen-space linear
    barycentrics: the float64 twin of the scan-line engine's interpolation."""
    screen = screen_barycentrics(scene, tri)
    uv_bary = None if not scene.has_texture() else perspective_barycentrics(scene, tri, screen)
    rgb = shade(scene, options, tri, screen, uv_bary=uv_bary)
    return np.concatenate([rgb, (tri >= 0)[..., None].astype(np.float64)], axis=-1)


def perspective_barycentrics(scene, tri, screen) -> np.ndarray:
    """(H, W, 3) perspective-correct barycentrics of screen-linear ones: b_i / w_i normalized
    (w_i the corners' clip w), as the scan-line engine divides u/w, v/w by 1/w per pixel."""
    covered = tri >= 0
    Pc = scene.mesh.positions[scene.mesh.faces[tri[covered]]] - np.asarray(scene.camera.position, np.float64)
    vp = cam_math.view_projection(scene.camera)
    w = Pc @ vp[3, :3] + vp[3, 3]                                              # (K, 3)
    b = screen[covered] / w
    out = np.zeros_like(screen)
    out[covered] = b / b.sum(axis=1, keepdims=True)
    return out


def edge_mask(tri) -> np.ndarray:
    """True where a pixel's 3x3 neighbourhood holds another triangle (or background)."""
    pad = np.pad(tri, 1, mode="edge")
    h, w = tri.shape
    same = np.ones(tri.shape, bool)
    for dy in (0, 1, 2):
        for dx in (0, 1, 2):
            same &= pad[dy:dy + h, dx:dx + w] == tri
    return ~same


def screen_barycentrics(scene, tri) -> np.ndarray:
    """(H, W, 3) barycentrics linear in SCREEN space at each pixel centre of triangle tri
    (the scan-line engine's interpolation), 0 where tri < 0. The perspective-correct
    ones come from the G-buffer (Renderer.gbuffer)."""
    cam = scene.camera
    h, w = tri.shape
    mesh = scene.mesh
    eye = np.asarray(cam.position, np.float64)
    covered = tri >= 0
    Pc = mesh.positions[mesh.faces[tri[covered]]] - eye                       # (K, 3, 3)
    clip = np.einsum("ij,kcj->kci", cam_math.view_projection(cam)[:, :3], Pc) \
        + cam_math.view_projection(cam)[:, 3]
    ndc = clip[..., :2] / clip[..., 3:4]
    sx, sy = cam_math.ndc_to_pixels(ndc, w, h)
    rows, cols = np.nonzero(covered)
    px, py = cols + 0.5, rows + 0.5
    x0, y0 = sx[:, 0], sy[:, 0]
    d1x, d1y = sx[:, 1] - x0, sy[:, 1] - y0
    d2x, d2y = sx[:, 2] - x0, sy[:, 2] - y0
    det = d1x * d2y - d2x * d1y
    b1 = ((px - x0) * d2y - d2x * (py - y0)) / det
    b2 = (d1x * (py - y0) - (px - x0) * d1y) / det
    out = np.zeros((h, w, 3))
    out[covered] = np.stack([1.0 - b1 - b2, b1, b2], -1)
    return out
