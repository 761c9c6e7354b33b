// hybrid (Section 3): ambient and diffuse come interpolated from the vertices
// (v_color); per fragment only the highlight, from the unnormalized N by
// Prop. 2.1 / Eq. 10. No square root.
#include "equations/unnormalized_reflect.glsl"

struct Surface { vec3 N; float NN; };

Surface surface_at_fragment() { return Surface(v_N, dot(v_N, v_N)); }

// Only its sign is used here: it gates the highlight (N.L > 0 iff N'.L > 0).
float surface_diffuse(Surface s, vec3 L) { return dot(s.N, L); }

#if HIGHLIGHT_BLINN
// (N'.H_b)^n = ((N.H_b)^2/(N.N))^(n/2) for N.H_b > 0: Blinn without a sqrt.
#define HIGHLIGHT_EXPONENT_SCALE 0.5
float surface_highlight(Surface s, vec3 L, vec3 V, float NL) {
    float NH = dot(s.N, safe_normalize(L + V));
    return max(NH, 0.0) * NH * safe_inv(s.NN);
}
#else
#define HIGHLIGHT_EXPONENT_SCALE 1.0
float surface_highlight(Surface s, vec3 L, vec3 V, float NL) {
    return eq10_rv_unnormalized(NL, dot(s.N, V), s.NN, dot(L, V));
}
#endif
