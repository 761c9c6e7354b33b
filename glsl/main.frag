// Fragment stage of every shading method: the method's Surface (methods/)
// lit by each light with exact or wrapped vectors (lighting/).
#define VARYING in
#define STAGE_FRAGMENT 1
#define SPLIT_SPECULAR 0
#define STAGE_LIGHTS FRAGMENT_LIGHTING
#define STAGE_POSITIONAL_VARYINGS 0
#define STAGE_NEEDS_DIFFUSE FRAGMENT_DIFFUSE
#define STAGE_NEEDS_SPECULAR FRAGMENT_SPECULAR
#define STAGE_NEEDS_VIEW FRAGMENT_SPECULAR
#include "common/defines.glsl"
#include "common/guards.glsl"
#include "common/uniforms.glsl"
#include "common/varyings.glsl"

#if FRAGMENT_LIGHTING
#include METHOD_SURFACE         // the method's chunk, named by its registry record
#include "lighting/light_sample.glsl"
#include "lighting/fragment_lights.glsl"
#include "lighting/accumulate.glsl"
#endif

layout(location = 0) out vec4 f_color;   // linear RGB before clamping; alpha = coverage
#if EXTRA_OUTPUTS
// the same draw's depth and object, each cleared to 0 where nothing is drawn: 1 / the view-axis
// distance and the object's index + 1; the readback turns them into inf / the distance and -1 /
// the index, each in place in the array it returns (renderer.read_extra)
layout(location = 1) out float f_inverse_depth;
layout(location = 2) out float f_object;
#endif

void main() {
#if MATERIAL_TABLE
    load_material(v_material);
#endif
#if TEXTURE
    g_texel = texture(u_base_color, v_uv).rgb;   // before anything reads MAT_COLOR
#endif
#if VERTEX_LIGHTING && TEXTURE
    vec3 color = v_color * g_texel;       // the texel times the vertex stage's ambient + diffuse
#if VERTEX_SPECULAR
    color += v_specular;                  // Gouraud's highlight, not textured
#endif
#elif VERTEX_LIGHTING
    vec3 color = v_color;                 // ambient (+ diffuse, + highlight for Gouraud)
#else
    vec3 color = MAT_KA * MAT_COLOR;
#endif
#if FRAGMENT_LIGHTING
    color += accumulate_lights(surface_at_fragment(), view_vector());
#endif
    f_color = vec4(color, 1.0);
#if EXTRA_OUTPUTS && OBJECT_IDS
    f_inverse_depth = 1.0 / v_depth;
    f_object = v_object + 1.0;
#elif EXTRA_OUTPUTS
    f_inverse_depth = 1.0 / v_depth;
    f_object = 1.0;
#endif
}
