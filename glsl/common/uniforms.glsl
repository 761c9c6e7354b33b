// Material, camera and lights. Only what the scene calls for is declared.
// The material is read through MAT_*: uniforms for a scene of one material, or
// (MATERIAL_TABLE) the vertex's object's row of u_materials, fetched in the
// vertex stage (main.vert) and passed on flat; C (VERTEX_ALBEDO) per vertex.
#if MATERIAL_TABLE
flat VARYING vec4 v_mat0;        // C, ka
flat VARYING vec4 v_mat1;        // C_s, kd
flat VARYING vec2 v_mat2;        // ks, n
#define MAT_KA v_mat0.a
#define MAT_KD v_mat1.a
#define MAT_SPECULAR_COLOR v_mat1.rgb
#define MAT_KS v_mat2.x
#define MAT_SHININESS v_mat2.y
#else
uniform float u_ka;
#define MAT_KA u_ka
#if STAGE_NEEDS_DIFFUSE
uniform float u_kd;
#define MAT_KD u_kd
#endif
#if USE_SPECULAR && STAGE_NEEDS_SPECULAR
uniform vec3 u_specular_color;
uniform float u_ks;
uniform float u_shininess;       // n of Eq. 1
#define MAT_SPECULAR_COLOR u_specular_color
#define MAT_KS u_ks
#define MAT_SHININESS u_shininess
#endif
#endif
#if VERTEX_ALBEDO
VARYING vec3 v_albedo;           // C: the vertex colour (or its object's), interpolated
#define MAT_COLOR v_albedo
#elif MATERIAL_TABLE
#define MAT_COLOR v_mat0.rgb
#else
uniform vec3 u_color;            // C: diffuse and ambient albedo
#define MAT_COLOR u_color
#endif
#if STAGE_NEEDS_VIEW
uniform vec3 u_view_dir;         // v = normalize(E - T): V of an infinite viewer, axis of Eq. 38
#define INFINITE_VIEW u_view_dir
#else
#define INFINITE_VIEW vec3(0.0)   // this stage computes no highlight: V is unused
#endif

#if NUM_DIR_LIGHTS > 0 && STAGE_LIGHTS
uniform vec3 u_dir_L[NUM_DIR_LIGHTS];         // -normalize(direction): toward the light
uniform vec3 u_dir_radiance[NUM_DIR_LIGHTS];  // intensity * color
#endif
#if NUM_POINT_LIGHTS > 0 && (STAGE_LIGHTS || STAGE_POSITIONAL_VARYINGS)
uniform vec3 u_point_pos[NUM_POINT_LIGHTS];   // F - E (camera-relative)
#endif
#if NUM_POINT_LIGHTS > 0 && STAGE_LIGHTS
uniform vec3 u_point_radiance[NUM_POINT_LIGHTS];
#if USE_ATTENUATION
uniform vec3 u_point_atten[NUM_POINT_LIGHTS]; // c0, c1, c2
#endif
#endif
#if NUM_SPOT_LIGHTS > 0 && (STAGE_LIGHTS || STAGE_POSITIONAL_VARYINGS)
uniform vec3 u_spot_pos[NUM_SPOT_LIGHTS];     // F - E
#endif
#if NUM_SPOT_LIGHTS > 0 && STAGE_LIGHTS
uniform vec3 u_spot_S[NUM_SPOT_LIGHTS];       // S = -normalize(direction)
uniform float u_spot_exponent[NUM_SPOT_LIGHTS];
uniform vec3 u_spot_radiance[NUM_SPOT_LIGHTS];
#if USE_ATTENUATION
uniform vec3 u_spot_atten[NUM_SPOT_LIGHTS];
#endif
#endif
