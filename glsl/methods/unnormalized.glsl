// unnormalized: N used as it is; the error floor of doing nothing.
#include "methods/unit_normal.glsl"

Surface surface_at_fragment() { return Surface(v_N); }
