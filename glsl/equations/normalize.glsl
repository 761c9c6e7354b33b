// Eq. 2: N' = N / sqrt(N.N). The square root the paper sets out to avoid.
// Guarded: N = 0 inside a triangle with opposite corner normals (hard case opposite_normals).
vec3 eq02_normalize(vec3 N) { return N * safe_rsqrt(dot(N, N)); }
