// Everything interpolated between the stages. VARYING is `out` in the vertex
// shader and `in` in the fragment shader. Nothing here is normalized: the
// rasterizer interpolates N, H and F - P linearly (perspective-correct), as
// the paper's scan-line recurrences do.
#if NEEDS_N
VARYING vec3 v_N;            // N = sum b_i N_i, not unit length
#endif
#if NEEDS_H && FRAGMENT_LIGHTING
VARYING vec3 v_H;            // H = n + N, interpolated per Eq. 28
flat VARYING vec3 v_n;       // n: the triangle's unit face normal
#endif
#if VERTEX_LIGHTING
VARYING vec3 v_color;        // Gouraud colour, or hybrid's ambient + diffuse
#endif
#if TEXTURE && VERTEX_SPECULAR
VARYING vec3 v_specular;     // Gouraud's highlight apart (v_color is then ambient + diffuse)
#endif
#if FRAGMENT_LOCAL_VIEWER
VARYING vec3 v_EP;           // E - P (scaled by k_v per triangle in reflect mode)
#endif
#if NUM_POINT_LIGHTS > 0 && FRAGMENT_LIGHTING
VARYING vec3 v_point_FP[NUM_POINT_LIGHTS];        // F - P (times k in reflect mode)
#if VECTORS_REFLECT
flat VARYING vec4 v_point_frame[NUM_POINT_LIGHTS]; // xyz: wrap axis normalize(F - c); w: k
#endif
#endif
#if NUM_SPOT_LIGHTS > 0 && FRAGMENT_LIGHTING
VARYING vec3 v_spot_FP[NUM_SPOT_LIGHTS];
#if VECTORS_REFLECT
flat VARYING float v_spot_k[NUM_SPOT_LIGHTS];
#endif
#endif
#if DEPTH_OUTPUT
VARYING float v_depth;       // distance along the view axis: affine in P, so exact per pixel centre
#endif
#if ID_OUTPUT && OBJECT_IDS
flat VARYING float v_object; // the object's index in the scene
#endif
