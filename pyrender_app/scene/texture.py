"""Base-colour textures (docs/scene-format.md: textures): the image, its wrap modes, and its
float64 bilinear sampling (the float64 twin's; the GL sampler and the scan-line engine's
numba sampler compute the same filter).

Conventions every engine shares: texture coordinates (u, v) as trimesh and OpenGL give
them, (0, 0) at the image's bottom-left corner, so the image is kept bottom row first;
texel (i, j) has its centre at ((i + 0.5) / W, (j + 0.5) / H). Texels are stored as the
file's 8-bit sRGB and decoded to linear (the sRGB transfer function) before filtering, as
GL's sRGB textures are.
"""

from __future__ import annotations

import json
import struct
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..constants import MAX_IMAGE_FILE_BYTES, MAX_TEXTURE_SIZE
from ..errors import InputError

WRAPS = ("repeat", "clamp", "mirror")
# glTF sampler wrap codes (the GL enums): REPEAT, CLAMP_TO_EDGE, MIRRORED_REPEAT
GLTF_WRAPS = {10497: "repeat", 33071: "clamp", 33648: "mirror"}


@dataclass(frozen=True, eq=False)
class Texture:
    """An sRGB image, bottom row first, (H, W, 3) uint8 (read-only), with its wrap modes
    along u (wrap_s) and v (wrap_t). Compared by identity: the renderer keeps its upload."""
    texels: np.ndarray = field(repr=False)
    wrap_s: str = "repeat"
    wrap_t: str = "repeat"
    source: str = "<array>"
    _linear: list = field(default_factory=list, repr=False)

    @property
    def size(self) -> tuple:
        """(width, height) in texels."""
        return self.texels.shape[1], self.texels.shape[0]

    def linear(self) -> np.ndarray:
        """float64 (H, W, 3): the texels decoded from sRGB (computed once)."""
        if not self._linear:
            self._linear.append(srgb_to_linear(self.texels / 255.0))
        return self._linear[0]


def srgb_to_linear(c):
    """The sRGB transfer function inverted (IEC 61966-2-1), float64."""
    c = np.asarray(c, np.float64)
    return np.where(c <= 0.04045, c / 12.92, ((c + 0.055) / 1.055) ** 2.4)


def texture_of_image(image, where: str, wrap=("repeat", "repeat"), source: str = "<array>") -> Texture:
    """A Texture of a PIL image or an (H, W, 3|4) array (uint8 sRGB, or floats in [0, 1] taken as
    sRGB too), top row first as images are; alpha is dropped (nothing is blended)."""
    a = np.asarray(image.convert("RGB")) if hasattr(image, "convert") else np.asarray(image)
    if a.ndim == 2:
        a = np.repeat(a[..., None], 3, axis=-1)
    if a.ndim != 3 or a.shape[2] not in (3, 4) or a.shape[0] < 1 or a.shape[1] < 1 or a.dtype.kind not in "uif":
        raise InputError(where, f"expected an (H, W, 3) or (H, W, 4) image, got an array of shape {a.shape}")
    if max(a.shape[:2]) > MAX_TEXTURE_SIZE:
        raise InputError(where, f"{a.shape[1]}x{a.shape[0]} texels: at most {MAX_TEXTURE_SIZE} a side")
    if a.dtype.kind == "f":
        if not np.all(np.isfinite(a)) or a.min() < 0.0 or a.max() > 1.0:
            raise InputError(where, "float texels must lie in [0, 1]")
        a = np.rint(a * 255.0)
    elif a.min() < 0 or a.max() > 255:
        raise InputError(where, "integer texels must lie in [0, 255]")
    t = np.ascontiguousarray(a[::-1, :, :3].astype(np.uint8))
    t.flags.writeable = False
    return Texture(t, wrap[0], wrap[1], source)


def read_texture(path: Path, where: str) -> Texture:
    """A Texture of an image file; one that cannot be read is an InputError naming it (a FIFO,
    a device or a file over MAX_IMAGE_FILE_BYTES is refused before it is read)."""
    import io

    from PIL import Image, UnidentifiedImageError

    from .safe_read import read_bounded

    data = read_bounded(path, "image", MAX_IMAGE_FILE_BYTES, where)
    try:
        with Image.open(io.BytesIO(data)) as im:
            im.load()
            return texture_of_image(im, f"{where} {path}", source=str(path))
    except (OSError, UnidentifiedImageError, ValueError, Image.DecompressionBombError) as e:
        msg = str(e).splitlines()[0] if str(e) else type(e).__name__
        raise InputError(where, f"cannot read the image {path} ({msg[:120]})") from None


def texture_of_visual(visual, where: str, wraps: dict | None = None) -> "Texture | None":
    """The base-colour texture of a trimesh visual (TextureVisuals with a PBRMaterial's
    baseColorTexture or a SimpleMaterial's image), or None. wraps: material name -> (s, t)."""
    material = getattr(visual, "material", None)
    if getattr(visual, "kind", None) != "texture" or material is None:
        return None
    image = getattr(material, "baseColorTexture", None)
    if image is None:
        image = getattr(material, "image", None)
    if image is None or placeholder(material, image):
        return None
    wrap = (wraps or {}).get(getattr(material, "name", None), ("repeat", "repeat"))
    return texture_of_image(image, where, wrap, source=f"{where} ({getattr(material, 'name', None) or 'texture'})")


def made_up(material) -> bool:
    """Whether trimesh made the material up rather than read it: a PLY's or 3DXML's texture
    coordinates (with their image or none), an OBJ's without a material library, get a
    SimpleMaterial with trimesh's own defaults (name, 0.4 grey colours), which no file gave."""
    from trimesh.visual.material import SimpleMaterial

    made = SimpleMaterial()
    return type(material) is SimpleMaterial and material.name == made.name and all(
        np.array_equal(getattr(material, k), getattr(made, k)) for k in ("diffuse", "ambient", "specular")) \
        and material.glossiness == made.glossiness


def placeholder(material, image) -> bool:
    """Whether the image is trimesh's stand-in for none (texture coordinates without an image:
    its made-up material's one-colour 2 x 2 image), which would darken the file to 0.4 x 0.13."""
    from trimesh.visual.material import color_image

    return made_up(material) and hasattr(image, "convert") and image.size == (2, 2) and \
        np.array_equal(np.asarray(image.convert("RGBA")), np.asarray(color_image()))


def gltf_wraps(path: Path) -> dict:
    """material name -> (wrap_s, wrap_t) of its baseColorTexture's sampler, from a .gltf or .glb
    file's JSON (trimesh keeps the image but not the sampler); {} for other files or names
    two materials share."""
    ext = path.suffix.lower()
    try:
        if ext == ".gltf":
            doc = json.loads(path.read_text(encoding="utf-8"))
        elif ext == ".glb":
            with open(path, "rb") as f:
                head = f.read(20)
                if len(head) < 20 or head[:4] != b"glTF":
                    return {}
                length, kind = struct.unpack("<II", head[12:20])
                if kind != 0x4E4F534A:   # "JSON"
                    return {}
                doc = json.loads(f.read(length))
        else:
            return {}
        out, seen = {}, set()
        for m in doc.get("materials", []):
            name = m.get("name")
            index = m.get("pbrMetallicRoughness", {}).get("baseColorTexture", {}).get("index")
            if name is None or index is None:
                continue
            sampler = doc.get("samplers", [])[doc["textures"][index].get("sampler")] \
                if doc["textures"][index].get("sampler") is not None else {}
            wrap = (GLTF_WRAPS.get(sampler.get("wrapS", 10497), "repeat"),
                    GLTF_WRAPS.get(sampler.get("wrapT", 10497), "repeat"))
            if name in seen:
                out.pop(name, None)
            seen.add(name)
            out[name] = wrap
        return out
    except (OSError, ValueError, KeyError, IndexError, TypeError, AttributeError):
        return {}   # trimesh reports a broken file its own way; the sampler is then repeat


def wrap_index(i: np.ndarray, n: int, mode: str) -> np.ndarray:
    """Texel index i (any integer) wrapped into [0, n) as GL's REPEAT, CLAMP_TO_EDGE, MIRRORED_REPEAT."""
    if mode == "repeat":
        return np.mod(i, n)
    if mode == "clamp":
        return np.clip(i, 0, n - 1)
    m = np.mod(i, 2 * n)
    return np.where(m >= n, 2 * n - 1 - m, m)


def sample_bilinear(texture: Texture, uv: np.ndarray) -> np.ndarray:
    """float64 (..., 3): the linear texels bilinearly filtered at uv (..., 2), level 0 (no
    mipmaps: the float64 twin's and the scan-line engine's filter; GL's where not minified)."""
    lin = texture.linear()
    h, w = lin.shape[:2]
    x = uv[..., 0] * w - 0.5
    y = uv[..., 1] * h - 0.5
    x0, y0 = np.floor(x), np.floor(y)
    fx, fy = (x - x0)[..., None], (y - y0)[..., None]
    i0, j0 = x0.astype(np.int64), y0.astype(np.int64)
    i = [wrap_index(i0, w, texture.wrap_s), wrap_index(i0 + 1, w, texture.wrap_s)]
    j = [wrap_index(j0, h, texture.wrap_t), wrap_index(j0 + 1, h, texture.wrap_t)]
    return ((1 - fy) * ((1 - fx) * lin[j[0], i[0]] + fx * lin[j[0], i[1]])
            + fy * ((1 - fx) * lin[j[1], i[0]] + fx * lin[j[1], i[1]]))
