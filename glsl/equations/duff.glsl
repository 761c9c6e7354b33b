// Eq. 5 (Duff): N.L / |N| = p / sqrt(q), p = N.L, q = N.N. The caller passes
// s = 1/sqrt(q) so that Eq. 34 can share it (safe_rsqrt: N = 0 in opposite_normals).
float eq05_duff_diffuse(float p, float s) { return p * s; }

// Eq. 34: I_s = L_z - r s p s, written for any V (the paper takes V = [0,0,-1],
// r = 2N_z): R.V = (2 N.V s)(p s) - L.V. Uses the same s as Eq. 5, so diffuse
// and specular share one 1/sqrt.
float eq34_rv_shared_rsqrt(float p, float NV, float s, float LV) {
    return (2.0 * NV * s) * (p * s) - LV;
}
