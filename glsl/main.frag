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

// linear RGB before clamping; alpha = coverage, or (DEPTH_OUTPUT) s / the view-axis distance
// (s a power of two <= near / 2: program.depth_scale), 0 (the clear) where nothing is drawn:
// the readback makes it the distance (inf where 0) and the coverage again (renderer.read_frame).
// No target of its own: on llvmpipe each one more costs ~0.1x of a render (docs/benchmarks.md)
layout(location = 0) out vec4 f_color;
#if ID_OUTPUT
// (the object's index + 1) / ID_SCALE: a unorm target (ID_SCALE its largest value) stores the
// index + 1 exactly, a float one (ID_SCALE 1) the number; cleared to 0 where nothing is drawn
layout(location = 1) out float f_object;
#endif
#if DEPTH_OUTPUT
uniform float u_depth_scale;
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
#if DEPTH_OUTPUT
    f_color = vec4(color, u_depth_scale * (1.0 / v_depth));
#else
    f_color = vec4(color, 1.0);
#endif
#if ID_OUTPUT && OBJECT_IDS
    f_object = (v_object + 1.0) / float(ID_SCALE);
#elif ID_OUTPUT
    f_object = 1.0 / float(ID_SCALE);
#endif
}
