// Sections 5.1 and 6: unit vectors from unnormalized ones by the Eq. 27 wrap.
// H.H guarded: H = S + L = 0 when a spot points away (hard case spot_pointing_away),
// H = v + V = 0 when V = -v.

// Eq. 36: L' = 2H (H.S)/(H.H) - S, H = S + L: S wrapped about H.
vec3 eq36_wrap_light(vec3 H, vec3 S) {
    return 2.0 * H * (dot(H, S) * safe_inv(dot(H, H))) - S;
}

// Eq. 37: S.L' = 2(H.S)^2/(H.H) - 1: the spot factor's base without L'.
float eq37_spot_base(vec3 H, vec3 S) {
    float HS = dot(H, S);
    return 2.0 * HS * HS * safe_inv(dot(H, H)) - 1.0;
}

// Eq. 38: V' = 2H (H.v)/(H.H) - v, H = v + V, v = normalize(E - T).
vec3 eq38_wrap_view(vec3 H, vec3 v) {
    return 2.0 * H * (dot(H, v) * safe_inv(dot(H, H))) - v;
}
