// Material, camera and lights. Only what the scene calls for is declared.
// The material is read through MAT_*: uniforms for a scene of one material, or
// (MATERIAL_TABLE) the vertex's object's row of u_materials, its index passed on
// flat and the row fetched by each stage that shades (one varying, not ten: the
// rasterizer sets up every varying of every triangle); C (VERTEX_ALBEDO) per vertex.
#if MATERIAL_TABLE
flat VARYING float v_material;   // the row of u_materials (main.vert writes it)
uniform sampler2D u_materials;   // per material: (C, ka), (C_s, kd), (ks, n, 0, 0)
vec4 g_mat0, g_mat1, g_mat2;     // the row of this vertex or fragment
void load_material(float row) {
    int r = int(row);
    g_mat0 = texelFetch(u_materials, ivec2(0, r), 0);
    g_mat1 = texelFetch(u_materials, ivec2(1, r), 0);
    g_mat2 = texelFetch(u_materials, ivec2(2, r), 0);
}
#define MAT_KA g_mat0.a
#define MAT_KD g_mat1.a
#define MAT_SPECULAR_COLOR g_mat1.rgb
#define MAT_KS g_mat2.x
#define MAT_SHININESS g_mat2.y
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
#define MAT_BASE_COLOR v_albedo
#elif MATERIAL_TABLE
#define MAT_BASE_COLOR g_mat0.rgb
#else
uniform vec3 u_color;            // C: diffuse and ambient albedo
#define MAT_BASE_COLOR u_color
#endif
#if TEXTURE
#include "common/texture.glsl"
#else
#define MAT_COLOR MAT_BASE_COLOR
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
