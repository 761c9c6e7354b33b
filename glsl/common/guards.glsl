// Guards for the denominators of the paper's formulas. Each is one max(),
// branch-free, and only matters in a hard case (stress catalogue, issue 5).

// Smallest squared length we divide by. N = 0 (opposite vertex normals on one
// triangle), H = n + N = 0 (normals facing away from the face) and F - P = 0
// (light on the surface) give 0 / TINY2 = 0 instead of 0/0 = NaN.
const float TINY2 = 1e-30;

// Squared distance floor for the per-triangle scale k = 1/|F - c| of reflect
// vectors: k stays <= 1e6 when a light sits on a triangle's centroid, so k(F - P)
// cannot overflow float32 when squared.
const float TINY_DIST2 = 1e-12;

// 1/sqrt(x) of a squared length that may be 0.
float safe_rsqrt(float x) { return inversesqrt(max(x, TINY2)); }

// 1/x of a squared length that may be 0.
float safe_inv(float x) { return 1.0 / max(x, TINY2); }

// Every base of a power is clamped to [0, 1] first (SPEC 3): R.V a rounding
// step above 1 would otherwise blow up at shininess 10000, and pow(x < 0) is
// undefined. The floor TINY keeps pow(0, 0) = 1 (spot exponent 0) rather
// than exp2(0 * -inf) = NaN.
const float TINY = 1e-30;
float pow01(float base, float e) { return pow(clamp(base, TINY, 1.0), e); }

// normalize() that returns 0 for the zero vector (Blinn's L + V with L = -V).
vec3 safe_normalize(vec3 v) { return v * safe_rsqrt(dot(v, v)); }
