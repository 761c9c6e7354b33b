// Light and view vectors at a vertex: always exact (nothing is interpolated).
#if NUM_POINT_LIGHTS > 0 || NUM_SPOT_LIGHTS > 0
#include "equations/point_light.glsl"
#endif

vec3 g_position;   // P - E of the vertex being lit

#if NUM_POINT_LIGHTS > 0
LightSample point_sample(int i) {
    vec3 FP = u_point_pos[i] - g_position;
    return point_sample_from(i, FP, eq35_light_vector(FP), 1.0);
}
#endif

#if NUM_SPOT_LIGHTS > 0
LightSample spot_sample(int i) {
    vec3 FP = u_spot_pos[i] - g_position;
    vec3 L = eq35_light_vector(FP);
    return spot_sample_from(i, FP, L, 1.0, dot(u_spot_S[i], L));
}
#endif

vec3 view_vector() {
#if LOCAL_VIEWER && STAGE_NEEDS_VIEW
    if (LOCAL_VIEWER_ON) return safe_normalize(-g_position);   // E - P, E = 0
#endif
    return INFINITE_VIEW;
}
