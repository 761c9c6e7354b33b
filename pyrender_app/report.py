"""Pictures of `compare`: heat maps with their colour scale, a grid.

Heat maps keep the render's pixels one to one; the colour scale is a strip
drawn below them, so a reader knows what full brightness means.
"""

from __future__ import annotations

import numpy as np
from PIL import Image, ImageDraw, ImageFont

from .images import to_rgba8

BAR_H = 14
TEXT_H = 14
LABEL_H = 16
GRID_TILE_W = 240


def _font():
    return ImageFont.load_default()


def rgb8(img: np.ndarray) -> np.ndarray:
    """Float (H, W, 4) render -> uint8 RGB as the PNG shows it (black where uncovered)."""
    return to_rgba8(img)[..., :3].copy()


def with_scale(picture: np.ndarray, top: float, cmap: str, caption: str) -> np.ndarray:
    """Append a colour strip 0..top and its labels below a colour-mapped picture."""
    from .metrics import colormap

    h, w = picture.shape[:2]
    w_out = max(w, 160)
    canvas = Image.new("RGB", (w_out, h + BAR_H + TEXT_H), (255, 255, 255))
    canvas.paste(Image.fromarray(picture), (0, 0))
    ramp = colormap(np.tile(np.linspace(0.0, 1.0, w_out), (BAR_H, 1)), 1.0, cmap)
    canvas.paste(Image.fromarray(ramp), (0, h))
    d = ImageDraw.Draw(canvas)
    font = _font()
    d.text((2, h + BAR_H + 1), "0", fill=(0, 0, 0), font=font)
    right = f"{top:g}"
    rw = d.textlength(right, font=font)
    d.text((w_out - rw - 2, h + BAR_H + 1), right, fill=(0, 0, 0), font=font)
    cw = d.textlength(caption, font=font)
    if cw + rw + 24 < w_out:
        d.text(((w_out - cw) / 2, h + BAR_H + 1), caption, fill=(0, 0, 0), font=font)
    return np.asarray(canvas)


def diff_picture(diff: np.ndarray, top: float) -> np.ndarray:
    from .metrics import colormap
    return with_scale(colormap(diff, top, "inferno"), top, "inferno", f"|diff| x{1 / top:g}")


def flip_picture(emap: np.ndarray) -> np.ndarray:
    from .metrics import colormap
    return with_scale(colormap(emap, 1.0, "magma"), 1.0, "magma", "FLIP")


def _labelled(picture: np.ndarray, label: str, width: int) -> Image.Image:
    im = Image.fromarray(picture)
    scale = width / im.width
    im = im.resize((width, max(1, round(im.height * scale))), Image.LANCZOS)
    tile = Image.new("RGB", (width, im.height + LABEL_H), (255, 255, 255))
    tile.paste(im, (0, LABEL_H))
    ImageDraw.Draw(tile).text((2, 1), label, fill=(0, 0, 0), font=_font())
    return tile


def grid(rows: list) -> np.ndarray:
    """rows: [[(label, uint8 RGB picture), ...], ...] -> one picture, tiles GRID_TILE_W wide."""
    tiles = [[_labelled(p, label, GRID_TILE_W) for label, p in row] for row in rows]
    ncols = max(len(r) for r in tiles)
    row_h = [max(t.height for t in r) for r in tiles]
    gap = 4
    out = Image.new("RGB", (ncols * (GRID_TILE_W + gap) + gap, sum(row_h) + gap * (len(rows) + 1)),
                    (255, 255, 255))
    y = gap
    for r, h in zip(tiles, row_h):
        for j, t in enumerate(r):
            out.paste(t, (gap + j * (GRID_TILE_W + gap), y))
        y += h + gap
    return np.asarray(out)
