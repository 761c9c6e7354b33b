// Prop. 2.1, Eq. 10: R = 2N (N.L)/(N.N) - L for N of any length, dotted with V:
// R.V = 2(N.L)(N.V)/(N.N) - L.V. Eq. 17 is its V = [0,0,-1] case. No square root.
// N.N guarded: opposite_normals, normals_away (N = 0 on a ring).
float eq10_rv_unnormalized(float NL, float NV, float NN, float LV) {
    return 2.0 * NL * NV * safe_inv(NN) - LV;
}
