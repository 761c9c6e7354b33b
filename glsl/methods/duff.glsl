// duff: diffuse by Eq. 5, highlight by Eq. 34; one 1/sqrt(N.N) shared.
#include "equations/duff.glsl"

#define HIGHLIGHT_EXPONENT_SCALE 1.0
struct Surface { vec3 N; float s; };   // s = 1/sqrt(N.N)

Surface surface_at_fragment() { return Surface(v_N, safe_rsqrt(dot(v_N, v_N))); }

float surface_diffuse(Surface s, vec3 L) { return eq05_duff_diffuse(dot(s.N, L), s.s); }

float surface_highlight(Surface s, vec3 L, vec3 V, float NL) {
#if HIGHLIGHT_BLINN
    return dot(s.N, safe_normalize(L + V)) * s.s;   // Section 4.2: N.H s
#else
    return eq34_rv_shared_rsqrt(dot(s.N, L), dot(s.N, V), s.s, dot(L, V));
#endif
}
