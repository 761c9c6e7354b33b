// One light as seen from one point: the unit vector L toward it and the
// radiance that reaches the point, intensity * color * spot * atten (docs/scene-format.md: shading).
struct LightSample { vec3 L; vec3 radiance; };

#if USE_ATTENUATION
// 1/(c0 + c1 d + c2 d^2). The denominator is floored at ATTEN_FLOOR (guards.glsl):
// a reflect-mode d can be negative, so it can reach 0 even with c0 > 0.
float attenuation(vec3 c, float d) { return atten_inv(c.x + d * (c.y + d * c.z)); }
#endif

#if NUM_DIR_LIGHTS > 0
LightSample directional_sample(int i) { return LightSample(u_dir_L[i], u_dir_radiance[i]); }
#endif

// d = |F - P| is recovered as (F - P).L / k without another square root: L is
// unit and along F - P (k = 1 for exact vectors).
#if NUM_POINT_LIGHTS > 0
LightSample point_sample_from(int i, vec3 FP, vec3 L, float k) {
    vec3 radiance = u_point_radiance[i];
#if USE_ATTENUATION
    if (ATTEN_ON) radiance *= attenuation(u_point_atten[i], dot(FP, L) / k);
#endif
    return LightSample(L, radiance);
}
#endif

#if NUM_SPOT_LIGHTS > 0
// Warn's spot factor (S.L)^n, base clamped to [0, 1].
LightSample spot_sample_from(int i, vec3 FP, vec3 L, float k, float SL) {
    vec3 radiance = u_spot_radiance[i] * pow01(SL, u_spot_exponent[i]);
#if USE_ATTENUATION
    if (ATTEN_ON) radiance *= attenuation(u_spot_atten[i], dot(FP, L) / k);
#endif
    return LightSample(L, radiance);
}
#endif
