// Anchor, not in the paper: one Newton step for 1/sqrt(q) started from 1,
// y = (3 - q)/2, so N' = N (3 - N.N)/2. Good where |N| is near 1.
vec3 newton_normalize(vec3 N) { return N * (0.5 * (3.0 - dot(N, N))); }
