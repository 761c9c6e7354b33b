// A surface given by a normal N' that is treated as unit length: the exact
// normal at a vertex (Gouraud, hybrid's diffuse), or per fragment phong's
// normalized N, newton's one-step N' and unnormalized's raw N.
#if USE_SPECULAR && STAGE_NEEDS_SPECULAR
#include "equations/reflect.glsl"
#endif

#define HIGHLIGHT_EXPONENT_SCALE 1.0
struct Surface { vec3 Nu; };

float surface_diffuse(Surface s, vec3 L) { return dot(s.Nu, L); }

#if USE_SPECULAR && STAGE_NEEDS_SPECULAR   // no highlight code when ks = 0
float surface_highlight(Surface s, vec3 L, vec3 V, float NL) {
#if HIGHLIGHT_BLINN
    return dot(s.Nu, safe_normalize(L + V));   // Section 4.2: N'.H_b
#else
    return eq09_reflect_dot(s.Nu, L, V);
#endif
}
#endif
