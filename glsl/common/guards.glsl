// Guards for the denominators of the paper's formulas and for every pow base.
// Each is one max(), clamp() or select, branch-free, and only matters in a hard case
// of the stress catalogue (pyrender_app/analysis/hardcases.py). The floors are
// #defines written by the preprocessor from pyrender_app/constants.py, which
// the float64 twin (pyrender_app/shading/reference.py) reads too.
//
// UNGUARDED = 1 compiles the formulas as the paper writes them, for the stress
// report's demonstration rows only (Options(guards=False)); never the default.

// TINY2: smallest squared length we divide by (float32 normal range starts at 1e-38).
// N.N: opposite_normals (N = 0 inside a triangle), phong Eq. 2, duff Eq. 5/34,
//   hybrid Eq. 10.
// H.H of Eq. 27/29: normals_away (H = n + N = 0 at a vertex).
// H.H of Eq. 36/37/38: spot_pointing_away (H = S + L = 0).
// |F - P|^2 of Eq. 35: point_light_on_vertex (F = P at a vertex).
// L + V of Blinn's half vector: backlight (L = -V exactly).

// TINY_DIST2: squared-distance floor for the per-triangle scale k = 1/|F - c| (and
// 1/|E - c|) of reflect vectors: point_light_at_centroid (F = c gives k = inf
// and k (F - P) = inf or NaN over the whole triangle); k stays <= 1e6.

// TINY: floor of a pow base, float32's smallest normal: pow(0, 0) = exp2(0 * log2(0))
// is NaN, so a spot light with exponent 0 lighting a point outside its cone
// (spot_exponent_zero) needs base >= TINY to give 0^0 = 1; below it GL flushes to 0.
// A base <= 0 with an exponent > 0 is 0 exactly, whatever the exponent: TINY^0.01
// is 0.42: a highlight where R.V < 0 at shininess 0.01 (tests/test_pow_exact.py).

// ATTEN_FLOOR: attenuation denominator floor, 1/(c0 + c1 d + c2 d^2): with --vectors reflect
// the recovered d = (F - P).L' may be negative where L' is far from F - P
// (literal wrap on scaled_1e-4 / point_light_at_centroid), so the denominator
// can reach 0 even though c0 > 0.


#if UNGUARDED
float guard_floor(float x, float lo) { return x; }
// The lighting formula's max(base, 0) stays (it is the formula); the [TINY, 1] clamp goes:
// R.V a rounding step above 1 (rv_above_one) then gives pow(1 + ulp, n) > 1.
float pow01(float base, float e) { return pow(max(base, 0.0), e); }
#else
float guard_floor(float x, float lo) { return max(x, lo); }
// Every base of a power is clamped to [0, 1] first (docs/scene-format.md: shading): R.V a rounding
// step above 1 (rv_above_one, shininess_10000) would otherwise exceed the
// largest highlight, and the TINY floor keeps pow(0, 0) = 1; (base <= 0)^(e > 0) is 0.
float pow01(float base, float e) {
    float p = pow(clamp(base, TINY, 1.0), e);
    return base <= 0.0 && e > 0.0 ? 0.0 : p;
}
#endif

// 1/sqrt(x) of a squared length that may be 0: 0 * (1/sqrt(TINY2)) = 0, not NaN.
float safe_rsqrt(float x) { return inversesqrt(guard_floor(x, TINY2)); }

// 1/x of a squared length that may be 0.
float safe_inv(float x) { return 1.0 / guard_floor(x, TINY2); }

// 1/|X - c| for the per-triangle scale k of reflect vectors.
float dist_rsqrt(float d2) { return inversesqrt(guard_floor(d2, TINY_DIST2)); }

// 1/(attenuation denominator).
float atten_inv(float denom) { return 1.0 / guard_floor(denom, ATTEN_FLOOR); }

// normalize() that returns 0 for the zero vector (Blinn's L + V with L = -V,
// an exact local V with E = P).
vec3 safe_normalize(vec3 v) { return v * safe_rsqrt(dot(v, v)); }
