// Vertex stage of every shading method. Gouraud and hybrid light here
// (exact vectors, unit N_i); the others only pass varyings on, unnormalized.
#define VARYING out
#define STAGE_FRAGMENT 0
#define SPLIT_SPECULAR (TEXTURE && VERTEX_SPECULAR)   // Gouraud's highlight apart from the textured terms
#define STAGE_LIGHTS VERTEX_LIGHTING
#define STAGE_POSITIONAL_VARYINGS FRAGMENT_LIGHTING
#define STAGE_NEEDS_DIFFUSE VERTEX_LIGHTING
#define STAGE_NEEDS_SPECULAR VERTEX_SPECULAR
#define STAGE_NEEDS_VIEW VERTEX_SPECULAR
#include "common/defines.glsl"
#include "common/guards.glsl"
#include "common/uniforms.glsl"
#include "common/varyings.glsl"
#include "common/transform.glsl"

#if NEEDS_N || VERTEX_LIGHTING || NEEDS_H
in vec3 a_normal;            // N_i, unit length (docs/scene-format.md)
#endif
#if MATERIAL_TABLE
in float a_material;                // the vertex's object's row of u_materials
#endif
#if VERTEX_ALBEDO
in vec3 a_albedo;                   // C of the vertex
#endif
#if TEXTURE
in vec2 a_uv;                       // texture coordinates of the vertex
#endif
#if DEPTH_OUTPUT
uniform vec3 u_forward;             // the unit view axis, normalize(T - E)
#endif
#if ID_OUTPUT && OBJECT_IDS
in float a_object;                  // the vertex's object's index in the scene
#endif
#if (NEEDS_H && FRAGMENT_LIGHTING) || VECTORS_REFLECT
#include "common/triangle_data.glsl"
#endif
#if NEEDS_H && FRAGMENT_LIGHTING
uniform sampler2D u_face_normals;   // n of each triangle
vec3 face_normal;                   // n of this corner's triangle
#include "equations/reflection_shading.glsl"
#endif
#if VECTORS_REFLECT
uniform sampler2D u_centroids;      // c of each triangle, camera-relative
vec3 face_centroid;                 // c of this corner's triangle
// k = 1/|X - c|: one scale per triangle, so k(X - P) still interpolates
// linearly and its length stays near 1 over the triangle.
float triangle_scale(vec3 X) {
#if VECTORS_LITERAL
    return 1.0;              // the paper's literal L = F - P, V = E - P
#else
    vec3 d = X - face_centroid;
    return dist_rsqrt(dot(d, d));
#endif
}
#endif

#if VERTEX_LIGHTING
#include "methods/unit_normal.glsl"
#include "lighting/light_sample.glsl"
#include "lighting/vertex_lights.glsl"
#include "lighting/accumulate.glsl"
#endif

void main() {
#if MATERIAL_TABLE
    v_material = a_material;
#if VERTEX_LIGHTING
    load_material(a_material);
#endif
#endif
#if VERTEX_ALBEDO
    v_albedo = a_albedo;
#endif
#if TEXTURE
    v_uv = a_uv;
#endif
#if NEEDS_H && FRAGMENT_LIGHTING
    face_normal = triangle_value(u_face_normals);
#endif
#if VECTORS_REFLECT
    face_centroid = triangle_value(u_centroids);
#endif
    gl_Position = clip_position(a_position);
#if DEPTH_OUTPUT
    v_depth = dot(a_position, u_forward);     // (P - E) along the view axis
#endif
#if ID_OUTPUT && OBJECT_IDS
    v_object = a_object;
#endif
#if NEEDS_N
    v_N = a_normal;                       // interpolated, never normalized here
#endif
#if NEEDS_H && FRAGMENT_LIGHTING
    v_H = eq28_halfway(face_normal, a_normal);
    v_n = face_normal;
#endif
#if FRAGMENT_LOCAL_VIEWER
#if VECTORS_REFLECT
    v_EP = -a_position * triangle_scale(vec3(0.0));
#else
    v_EP = -a_position;                   // E - P with E = 0
#endif
#endif
#if NUM_POINT_LIGHTS > 0 && FRAGMENT_LIGHTING
    for (int i = 0; i < POINT_COUNT; ++i) {
#if VECTORS_REFLECT
        float k = triangle_scale(u_point_pos[i]);
        vec3 Fc = u_point_pos[i] - face_centroid;
        v_point_FP[i] = k * (u_point_pos[i] - a_position);
        v_point_frame[i] = vec4(Fc * dist_rsqrt(dot(Fc, Fc)), k);
#else
        v_point_FP[i] = u_point_pos[i] - a_position;
#endif
    }
#endif
#if NUM_SPOT_LIGHTS > 0 && FRAGMENT_LIGHTING
    for (int i = 0; i < SPOT_COUNT; ++i) {
#if VECTORS_REFLECT
        float k = triangle_scale(u_spot_pos[i]);
        v_spot_FP[i] = k * (u_spot_pos[i] - a_position);
        v_spot_k[i] = k;
#else
        v_spot_FP[i] = u_spot_pos[i] - a_position;
#endif
    }
#endif
#if VERTEX_LIGHTING
    g_position = a_position;
    v_color = MAT_KA * MAT_COLOR + accumulate_lights(Surface(a_normal), view_vector());
#if SPLIT_SPECULAR
    v_specular = g_specular_sum;
#endif
#endif
}
