// newton: N' = N (3 - N.N)/2, one Newton step instead of the square root.
#include "equations/newton.glsl"
#include "methods/unit_normal.glsl"

Surface surface_at_fragment() { return Surface(newton_normalize(v_N)); }
