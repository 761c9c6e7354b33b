"""Which engine draws a picture: the GL renderer or the CPU scan-line engine.

Both give float32 (H, W, 4), linear RGB before clamping, coverage in alpha,
row 0 at the top, so the commands write the same raw and PNG files. The
scan-line engine (pyrender_app/scanline/) is imported only when it draws:
`--engine gl` never loads numba.
"""

from __future__ import annotations

from . import methods as M


def draw(renderer, scene, options):
    """options.engine's image of the scene (renderer: the GL one, also used for references)."""
    if options.engine == M.SCANLINE:
        from . import scanline
        return scanline.render(scene, options)
    return renderer.render(scene, options)
