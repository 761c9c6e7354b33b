// Light and view vectors per fragment from interpolated F - P and E - P
// (Section 5: interpolating F - P is exact, Eq. 28's argument). `exact`
// normalizes them (Eq. 35); `reflect` wraps a unit axis about them (Eq. 36-38).
#if NUM_POINT_LIGHTS > 0 || NUM_SPOT_LIGHTS > 0
#include "equations/point_light.glsl"
#endif
#if VECTORS_REFLECT
#include "equations/wraps.glsl"
#endif

#if NUM_POINT_LIGHTS > 0
LightSample point_sample(int i) {
    vec3 FP = v_point_FP[i];
#if VECTORS_REFLECT
    // A point light has no S: wrap about the triangle's own direction to the
    // light, normalize(F - c). With k(F - P) of length ~1, H is nearly halfway.
    vec3 axis = v_point_frame[i].xyz;
    return point_sample_from(i, FP, eq36_wrap_light(axis + FP, axis), v_point_frame[i].w);
#else
    return point_sample_from(i, FP, eq35_light_vector(FP), 1.0);
#endif
}
#endif

#if NUM_SPOT_LIGHTS > 0
LightSample spot_sample(int i) {
    vec3 FP = v_spot_FP[i];
    vec3 S = u_spot_S[i];
#if VECTORS_REFLECT
    vec3 H = S + FP;                       // near 0 when the spot points away
    return spot_sample_from(i, FP, eq36_wrap_light(H, S), v_spot_k[i], eq37_spot_base(H, S));
#else
    vec3 L = eq35_light_vector(FP);
    return spot_sample_from(i, FP, L, 1.0, dot(S, L));
#endif
}
#endif

vec3 view_vector() {
#if FRAGMENT_LOCAL_VIEWER
    if (LOCAL_VIEWER_ON) {
#if VECTORS_REFLECT
        return eq38_wrap_view(u_view_dir + v_EP, u_view_dir);
#else
        return safe_normalize(v_EP);
#endif
    }
#endif
    return INFINITE_VIEW;
}
