// Eq. 35: L = (F - P)/|F - P|, the exact light vector of a point or spot light.
// Guarded for F = P (light on the surface, hard case point_light_on_vertex): L = 0 there.
vec3 eq35_light_vector(vec3 FP) { return FP * safe_rsqrt(dot(FP, FP)); }
