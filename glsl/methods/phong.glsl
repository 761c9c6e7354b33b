// phong: N' = N/|N| (Eq. 2), exact vectors: the reference.
#include "equations/normalize.glsl"
#include "methods/unit_normal.glsl"

Surface surface_at_fragment() { return Surface(eq02_normalize(v_N)); }
