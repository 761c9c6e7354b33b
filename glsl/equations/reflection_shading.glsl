// Reflection shading (Section 4).

// Eq. 28: interpolating H_i = n + N_i equals n + interpolated N, so H is a
// varying and no per-fragment add is needed.
vec3 eq28_halfway(vec3 n, vec3 Ni) { return n + Ni; }

// Eq. 27 and 29 share their denominator (Section 4.3: "the denominator will be
// the same"): w = 2(H.n)/(H.H), the one division per fragment. The guard gives
// w = 0, so N' = -n, at H = 0 (hard case: normals_away, vertex normals facing
// away from the face).
float eq27_wrap_factor(vec3 H, vec3 n) { return 2.0 * dot(H, n) * safe_inv(dot(H, H)); }

// Eq. 27: N' = 2H (H.n)/(H.H) - n = H w - n: the unit face normal n wrapped
// about H. |N'| = 1 for any H != 0.
vec3 eq27_wrap_normal(vec3 H, vec3 n, float w) { return H * w - n; }

// Eq. 29: N'.X = 2(H.X)(H.n)/(H.H) - n.X = (H.X) w - n.X, for X = L (diffuse)
// or the Blinn half vector (Section 4.3), without forming N'.
float eq29_wrapped_dot(vec3 H, vec3 n, vec3 X, float w) { return dot(H, X) * w - dot(n, X); }
