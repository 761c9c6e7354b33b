// reflection (Section 4): H = n + N arrives interpolated (Eq. 28); N' by
// Eq. 27, diffuse by Eq. 29, highlight from N' by Eq. 34 with s = 1 (N' is
// unit length by construction), or Eq. 29 with H_b for Blinn (Section 4.3).
#include "equations/reflection_shading.glsl"
#include "equations/duff.glsl"

#define HIGHLIGHT_EXPONENT_SCALE 1.0
struct Surface { vec3 H; vec3 n; float w; };   // w = 2(H.n)/(H.H), shared by Eq. 27 and 29

Surface surface_at_fragment() { return Surface(v_H, v_n, eq27_wrap_factor(v_H, v_n)); }

float surface_diffuse(Surface s, vec3 L) { return eq29_wrapped_dot(s.H, s.n, L, s.w); }

float surface_highlight(Surface s, vec3 L, vec3 V, float NL) {
#if HIGHLIGHT_BLINN
    return eq29_wrapped_dot(s.H, s.n, safe_normalize(L + V), s.w);
#else
    vec3 Nw = eq27_wrap_normal(s.H, s.n, s.w);
    return eq34_rv_shared_rsqrt(NL, dot(Nw, V), 1.0, dot(L, V));
#endif
}
