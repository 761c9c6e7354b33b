"""The frame's vector passes (scanline/passes.py): with no dependence between pixels, a pass
compiles to packed SIMD. (Their values are held by the raw outputs and the float64 twin's
image tests; their counts and the counted Python's values: tests/test_scanline_counts.py.)"""

from __future__ import annotations

import numpy as np

from pyrender_app.scanline import kernels as K
from pyrender_app.scanline import passes as P


def _fresh_asm(f, *args):
    """f's machine code, compiled afresh (numba does not disassemble cached code)."""
    import numba

    g = numba.njit(**dict(K.FLAGS, cache=False))(getattr(f, "py_func", f))
    g(*args)
    return g.inspect_asm(g.signatures[0])


def test_the_per_pixel_passes_compile_to_packed_simd():
    """What makes the passes fast: with no dependence between pixels, the float32 normalize,
    wrap and highlight passes compile to packed square roots and divisions (sqrtps, divps;
    8 lanes with AVX): a pixel-at-a-time loop's square roots stay scalar (sqrtss)."""
    import re

    f32 = np.float32
    n = 64
    x = np.ones((P.ROWS, n), f32)
    c = np.array(K.CONSTANTS, f32)
    a = np.ones(3, f32)
    cases = {"unit": (P.unit, (n, f32(1), f32(1e-30), x[0], x[1], x[2], x[3], x[4], x[5]), ("sqrtps", "divps")),
             "wrap": (P.wrap, (n, c, a, x[0], x[1], x[2], x[3], x[4], x[5], x[6], True), ("divps",)),
             "shade": (P.shade, (n, c, True, True, False, x, x[7], x[8]), ("sqrtps", "divps"))}
    for name, (f, args, ops) in cases.items():
        asm = _fresh_asm(f, *args)
        for op in ops:
            assert re.search(rf"\bv?{op}\b", asm), (name, op)
    # while a loop carrying its state from pixel to pixel stays scalar: the paper's N advanced
    # as a vector and normalized per pixel (kernels.phong_vector_span)
    st = np.zeros(K.STATE, f32)
    st[0:3] = 1
    asm = _fresh_asm(K.phong_vector_span, n, st, c, x[0], x[1])
    assert re.search(r"\bv?sqrtss\b", asm) and not re.search(r"\bv?sqrtps\b", asm)
