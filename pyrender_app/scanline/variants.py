"""Which inner loop runs each method in the scan-line engine, and the methods only it runs.

`kind`: the paper's scalar recurrence (kernels.DUFF_LOOP, ...), used when every
light is directional and the viewer is infinite (or not needed), so L and V
are constant and every dot product with N is a polynomial in x. `surface`:
the vector loop's N' (kernels.PHONG, ...), used otherwise (F - P and E - P
interpolated, Sections 5-6). A method with only one of the two refuses the
other case with a one-line error.

SCANLINE_ONLY is the table the method registry takes over: name, summary,
equations, engines and the inner loop's name.
"""

from __future__ import annotations

from dataclasses import dataclass

from . import kernels as K



@dataclass(frozen=True)
class EngineMethod:
    name: str
    summary: str
    equations: tuple
    loop: str                       # the kernels.py function that runs its pixels
    kind: int | None                # recurrence loop (directional lights, infinite viewer)
    surface: int | None             # vector loop's N'
    modify: int = K.MODIFY_NONE
    default_vectors: str = "exact"
    engines: tuple = ("gl", "scanline")
    prev_light: bool = False        # reflect vectors wrap the previous pixel's L' (Section 5.1)


GL_METHODS = (
    EngineMethod("phong", "N' = N/|N| per pixel, N advanced by 3 adds", ("Eq. 2", "Eq. 9"),
                 "vector_span", None, K.PHONG),
    EngineMethod("gouraud", "vertex colours interpolated", ("Eq. 1 at the vertices",),
                 "gouraud_span", K.GOURAUD_LOOP, None),
    EngineMethod("duff", "Duff's p/sqrt(q), highlight by Eq. 34", ("Eq. 3-8", "Eq. 34"),
                 "duff_span", K.DUFF_LOOP, K.DUFF),
    EngineMethod("hybrid", "interpolated vertex diffuse; R.V = p/q", ("Eq. 18-26",),
                 "hybrid_span", K.HYBRID_LOOP, K.HYBRID),
    EngineMethod("reflection", "N'.L = p/q with H = n + N", ("Eq. 27-32", "Eq. 34"),
                 "reflection_span", K.REFLECTION_LOOP, K.REFLECTION, default_vectors="reflect"),
    EngineMethod("newton", "N' = N(3 - N.N)/2", ("one Newton step",), "vector_span", None, K.NEWTON),
    EngineMethod("unnormalized", "N as it is", ("none",), "vector_span", None, K.UNNORMALIZED),
)

SCANLINE_ONLY = (
    EngineMethod("reflection-prev",
                 "reflection shading wrapping the previous pixel's N' instead of the face normal: "
                 "H = N'(previous pixel) + N, no face normal needed (first pixel: N/|N|)",
                 ("Section 4.1 H = N'_{n-1} + N_n", "Eq. 27 N' = 2H(H.N'_{n-1})/(H.H) - N'_{n-1}"),
                 "vector_span", None, K.REFLECTION_PREV, default_vectors="reflect", engines=("scanline",)),
    EngineMethod("reflection-prevl",
                 "reflection shading whose point and spot L' wrap the previous pixel's L' instead "
                 "of S: H = L'(previous pixel) + L (first pixel: (F - P)/|F - P|); spot base S.L'",
                 ("Section 5.1 H = L'_{n-1} + L_n", "Eq. 36 with L'_{n-1} for S"),
                 "vector_span", None, K.REFLECTION, default_vectors="reflect", prev_light=True,
                 engines=("scanline",)),
    EngineMethod("reflection-edges",
                 "reflection shading with the edge normals wrapped too: each span runs between "
                 "unit normals 2H(H.n)/(H.H) - n at its ends (Fig. 3)",
                 ("Fig. 3", "Eq. 27 at the span ends", "Eq. 28-32 along the span"),
                 "reflection_span", K.REFLECTION_LOOP, K.REFLECTION, modify=K.MODIFY_WRAP,
                 default_vectors="reflect", engines=("scanline",)),
    EngineMethod("hybrid-f1",
                 "hybrid with normalized edge normals, so q0 = F = 1 (Section 3)",
                 ("Section 3 'we could set F = 1'", "Eq. 18-26"),
                 "hybrid_span", K.HYBRID_LOOP, K.HYBRID, modify=K.MODIFY_NORMALIZE, engines=("scanline",)),
    EngineMethod("duff-eq33",
                 "Duff's diffuse with R.V = r p/q - L.V: a second division instead of Eq. 34's "
                 "multiplications", ("Eq. 3-8", "Eq. 33"),
                 "duff_eq33_span", K.EQ33_LOOP, None, engines=("scanline",)),
    EngineMethod("duff-eq17",
                 "Duff's diffuse with R.V by Eq. 17's fast form u/q (Section 4.2: 5 adds, 2 divs, 1 sqrt)",
                 ("Eq. 3-8", "Eq. 17 via Eq. 22-26"),
                 "duff_eq17_span", K.EQ17_LOOP, None, engines=("scanline",)),
    EngineMethod("reflection-fastrv",
                 "reflection diffuse with R.V by Eq. 18-26 on N = H - n (Section 4.3: 8 adds, 2 divs)",
                 ("Eq. 30-32", "Eq. 18-26"),
                 "reflection_fastrv_span", K.FASTRV_LOOP, None, engines=("scanline",)),
    EngineMethod("equal-angle",
                 "Barrera, Hast, Bengtsson 2004: unit normals at equal angles between the span's "
                 "normalized ends, dot products by the Chebyshev recurrence x' = 2cos(t) x - x_prev",
                 ("N(i+1) = 2 cos(t) N(i) - N(i-1)",),
                 "equal_angle_span", K.EQUAL_ANGLE_LOOP, None, engines=("scanline",)),
    EngineMethod("taylor",
                 "Bishop and Weimer 1986: N'.L and N'.H_b by their second-order Taylor series "
                 "(about the span's centre), 2 adds each; highlight Blinn's",
                 ("N'.L ~ f(c) + f'(c) t + f''(c) t^2/2",),
                 "taylor_span", K.TAYLOR_LOOP, None, engines=("scanline",)),
)

BY_NAME = {m.name: m for m in GL_METHODS + SCANLINE_ONLY}
