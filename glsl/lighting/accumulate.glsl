#if SPLIT_SPECULAR
vec3 g_specular_sum = vec3(0.0);   // the highlights, summed apart (a textured Gouraud)
#endif
// Eq. 1, I = Kd(N.L) + Ks(R.V)^n, for one light as docs/scene-format.md (shading) writes it:
// radiance * (kd C diff + ks C_s spec), diff = max(N'.L, 0) and
// spec = (R.V or N'.H_b)^n only where N'.L > 0; accumulate_lights sums it.
// STAGE_NEEDS_* say which terms this stage computes (hybrid splits them).
vec3 eq01_light_term(Surface s, LightSample ls, vec3 V) {
    float NL = surface_diffuse(s, ls.L);
    vec3 c = vec3(0.0);
#if STAGE_NEEDS_DIFFUSE
    c += MAT_KD * MAT_COLOR * max(NL, 0.0);
#endif
#if USE_SPECULAR && STAGE_NEEDS_SPECULAR
    if (SPECULAR_ON) {
        float gate = float(NL > 0.0);
        vec3 highlight = gate * MAT_KS * MAT_SPECULAR_COLOR
             * pow01(surface_highlight(s, ls.L, V, NL), MAT_SHININESS * HIGHLIGHT_EXPONENT_SCALE);
#if SPLIT_SPECULAR
        g_specular_sum += ls.radiance * highlight;
#else
        c += highlight;
#endif
    }
#endif
    return ls.radiance * c;
}

vec3 accumulate_lights(Surface s, vec3 V) {
    vec3 sum = vec3(0.0);
#if NUM_DIR_LIGHTS > 0
    for (int i = 0; i < DIR_COUNT; ++i) sum += eq01_light_term(s, directional_sample(i), V);
#endif
#if NUM_POINT_LIGHTS > 0
    for (int i = 0; i < POINT_COUNT; ++i) sum += eq01_light_term(s, point_sample(i), V);
#endif
#if NUM_SPOT_LIGHTS > 0
    for (int i = 0; i < SPOT_COUNT; ++i) sum += eq01_light_term(s, spot_sample(i), V);
#endif
    return sum;
}
