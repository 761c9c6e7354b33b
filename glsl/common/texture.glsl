// The base-colour texture (docs/scene-format.md: textures), compiled only for a scene
// with one. u, v interpolate perspective-correctly (a plain varying); the sampler is
// an sRGB texture, decoded to linear before its bilinear, mipmapped filter, with the
// file's wrap modes. The texel multiplies C in the ambient and diffuse terms only.
VARYING vec2 v_uv;
#if STAGE_FRAGMENT
uniform sampler2D u_base_color;
vec3 g_texel;                    // this fragment's texel (main.frag samples it first)
#define MAT_COLOR (MAT_BASE_COLOR * g_texel)
#else
#define MAT_COLOR MAT_BASE_COLOR // the vertex stage lights with C; main.frag multiplies in the texel
#endif
