"""The named records the compiled engine takes: state crosses by name, never by slot number.

numba compiles a namedtuple of ints and arrays to a plain struct, so reading a field costs
what reading a local does; engine.prepare builds them once per frame, the raster and the
span dispatch read them by field.

- Config: the frame's switches (which loop, highlight, vectors, lights) and the offsets of
  each attribute in a triangle's plane row; ints, one record per frame (`mode` set per run).
- RasterInputs: everything raster.raster reads besides its Config and its outputs (numba's
  parallel loop takes no record nested in another, so the Config travels beside it).
- Scratch: one block of rows' work arrays, allocated inside the raster's parallel loop.
- Shaded: what raster.combine reads of them and of the inputs, exactly: a call passes every
  array of its records field by field, so combine takes this one and not all three (a frame
  5% slower at 960x540 with RasterInputs and Scratch passed to it per span).
- RepeatSpans: the break-even timer's spans (raster.repeat_spans): each span's N, the shared
  step, face, light and view, and the state and outputs every span reuses.
- VectorSpan: one span's inputs of the vector loop (passes.vector_passes), as the raster
  passes them and as the lab's counter and timer build them (pyrender_app/measure/).
"""

from __future__ import annotations

from collections import namedtuple

Config = namedtuple("Config", (
    "kind",           # kernels.VECTOR_LOOP, GOURAUD_LOOP or PAPER_LOOP
    "span",           # the paper loop's branch number (kernels.SPANS), -1 for none
    "span_diffuse",   # the method's diffuse paper loop, for a triangle without a highlight; -1 for none
    "surface",        # the vector loop's N' (kernels.PHONG, ...), -1 for none
    "modify",         # span ends: kernels.MODIFY_*
    "spec", "blinn", "wrapv", "local", "att", "prevl", "tex",   # 0 or 1
    "vertex_diffuse",  # 1: dv holds the interpolated vertex intensity (hybrid's diffuse), not N'.L
    "ndir", "npos",   # directional and positional lights
    "off_n", "off_ep", "off_fp", "off_idf", "off_rgb", "off_alb", "off_gspec",   # attribute offsets
    "mode",           # 0 all, 1 no combine, 2 no inner loop, 3 visibility only (engine.timings)
    "restart",        # > 0: a span set up afresh every `restart` pixels
))

RasterInputs = namedtuple("RasterInputs", (
    "W", "H", "rows_per_block",
    "xy", "org", "zp", "ap", "tc",   # per triangle: screen corners, origin, depth and attribute planes, constants
    "bin_start", "bin_items",        # the row blocks' triangles
    "c",                             # kernels.CONSTANTS in the state's dtype
    "Ldir", "Hb", "LV", "vdir", "rad", "spot", "S", "sexp", "att",   # the lights and the view
    "mat", "tmat",                   # the material table (raster.M_*) and each triangle's row
    "uvp", "ttex", "texels", "tinfo",   # textures (raster.texel_span)
))

Scratch = namedtuple("Scratch", (
    "depth", "m", "k",                # a row's depth; a span's attributes at its first pixel and their step
    "st", "vs",                       # a paper loop's state; the vector loop's span vectors (raster.V_*)
    "FPs", "dFPs", "axis", "kpos",    # per positional light: F - P, its step, the wrap axis, its scale
    "dv", "sb", "fac",                # per light and pixel: N'.L, the highlight's base, spot x attenuation
    "rgb", "alb", "sc", "w", "tx",    # Gouraud's colours, C per pixel, passes' rows, combine's rows, texels
))

Shaded = namedtuple("Shaded", (
    "c", "rad",                       # kernels.CONSTANTS and the lights' radiance (RasterInputs')
    "m", "k",                         # the span's attributes at its first pixel and their step (Scratch's)
    "dv", "sb", "fac", "rgb", "alb",  # per light and pixel: N'.L, the highlight's base, spot x attenuation;
                                      # Gouraud's colours, C per pixel (Scratch's)
    "w", "tx", "lit",                 # combine's rows, the texels (Scratch's), the lit pixels' indices (int64)
))

RepeatSpans = namedtuple("RepeatSpans", (
    "Ms", "k", "face",                # span j's N at its first pixel (row j), N's step, the face normal
    "L", "V", "Hb", "LV",             # one directional light, the view, Blinn's H, L.V
    "c", "st", "dv", "sb",            # kernels.CONSTANTS, the loop's state, its outputs (reused by every span)
))

VectorSpan = namedtuple("VectorSpan", (
    "meth", "spec", "blinn", "wrapv", "local", "useatt", "prevl", "ndir", "npos",
    "c", "N", "dN", "nf", "vdir", "EP", "dEP", "Ldir", "FP", "dFP", "spot", "S", "axis", "kpos",
    "sexp", "att", "idf", "didf",
))
