"""Pictures of `compare`: heat maps with their colour scale, a grid.

Heat maps keep the render's pixels one to one; the colour scale is a strip
drawn below them, so a reader knows what full brightness means.
"""

from __future__ import annotations

import numpy as np
from PIL import Image, ImageDraw, ImageFont

from .images import BACKGROUND8, to_rgba8

FONT_PX = 15        # every label, legible at 100% (Pillow's scalable default font)
BAR_H = 14
TEXT_H = FONT_PX + 5
LABEL_H = FONT_PX + 6
GRID_TILE_W = 320   # half the demo's width: a grid row of three fits a 1024-pixel screen
ROUNDING = 5e-4     # exact methods below this differ by float32 rounding only: float32 R.V magnified
                    # by the highlight exponent (demo, n = 40: ~7e-5) stays far below it
ROUNDING_CAPTION = "float32 rounding only"


def _font(size: int = FONT_PX):
    return ImageFont.load_default(size=size)


def rgb8(img: np.ndarray) -> np.ndarray:
    """Float (H, W, 4) render -> uint8 RGB as the PNG shows it, BACKGROUND where uncovered."""
    rgba = to_rgba8(img)
    return np.where(rgba[..., 3:] > 0, rgba[..., :3], np.array(BACKGROUND8, np.uint8))


def heat(values: np.ndarray, top: float, cmap: str, covered: np.ndarray | None = None) -> np.ndarray:
    """(H, W) values 0..top -> uint8 RGB through cmap, BACKGROUND where not covered."""
    from ..analysis.metrics import colormap

    rgb = colormap(values, top, cmap)
    if covered is not None:
        rgb[~covered] = BACKGROUND8
    return rgb


def with_scale(picture: np.ndarray, top: float, cmap: str, caption: str) -> np.ndarray:
    """Append a colour strip 0..top and its labels below a colour-mapped picture."""
    from ..analysis.metrics import colormap

    h, w = picture.shape[:2]
    w_out = max(w, 200)
    canvas = Image.new("RGB", (w_out, h + BAR_H + TEXT_H), (255, 255, 255))
    canvas.paste(Image.fromarray(picture), (0, 0))
    ramp = colormap(np.tile(np.linspace(0.0, 1.0, w_out), (BAR_H, 1)), 1.0, cmap)
    canvas.paste(Image.fromarray(ramp), (0, h))
    d = ImageDraw.Draw(canvas)
    font = _font()
    y = h + BAR_H + 2
    d.text((2, y), "0", fill=(0, 0, 0), font=font)
    right = f"{top:g}"
    rw = d.textlength(right, font=font)
    d.text((w_out - rw - 2, y), right, fill=(0, 0, 0), font=font)
    # the caption fits between "0" and the top value, or is shortened to fit
    room = w_out - rw - 2 * d.textlength("0 ", font=font) - 8
    while caption and d.textlength(caption, font=font) > room:
        caption = caption[:-2] + "…" if len(caption) > 2 else ""
    cw = d.textlength(caption, font=font)
    d.text(((w_out - cw) / 2, y), caption, fill=(0, 0, 0), font=font)
    return np.asarray(canvas)


def diff_caption(top: float, exact: bool, max_error: float) -> str:
    """What a difference map shows: an exact method's is float32 rounding, said so."""
    if exact and max_error < ROUNDING:
        return ROUNDING_CAPTION
    return f"|diff| x{1 / top:g}"


def diff_picture(diff: np.ndarray, top: float, covered: np.ndarray | None = None,
                 caption: str | None = None) -> np.ndarray:
    return with_scale(heat(diff, top, "inferno", covered), top, "inferno", caption or diff_caption(top, False, 0.0))


def flip_picture(emap: np.ndarray, covered: np.ndarray | None = None) -> np.ndarray:
    return with_scale(heat(emap, 1.0, "magma", covered), 1.0, "magma", "FLIP")


def _labelled(picture: np.ndarray, label: str, width: int, scale=None) -> Image.Image:
    """A tile: label above, the picture resized to width, then (top, cmap, caption)'s colour
    strip drawn at the tile's own size so its text stays legible."""
    im = Image.fromarray(picture)
    im = im.resize((width, max(1, round(im.height * width / im.width))), Image.LANCZOS)
    if scale is not None:
        im = Image.fromarray(with_scale(np.asarray(im), *scale))
    tile = Image.new("RGB", (width, im.height + LABEL_H), (255, 255, 255))
    tile.paste(im, (0, LABEL_H))
    ImageDraw.Draw(tile).text((2, 2), label, fill=(0, 0, 0), font=_font())
    return tile


def grid(rows: list) -> np.ndarray:
    """rows: [[(label, uint8 RGB picture[, (top, cmap, caption)]), ...], ...] -> one picture,
    tiles GRID_TILE_W wide; a tile with a scale gets its colour strip after resizing."""
    tiles = [[_labelled(t[1], t[0], GRID_TILE_W, *t[2:]) for t in row] for row in rows]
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
