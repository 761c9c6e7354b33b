// Per-triangle values (n, c) from a float32 RGB texture, one texel a triangle,
// rows of textureSize().x texels: meshes are drawn de-indexed, so corner
// gl_VertexID belongs to triangle gl_VertexID / 3. Served per triangle instead
// of repeated onto each corner: a third of their memory and upload.
vec3 triangle_value(sampler2D values) {
    int t = gl_VertexID / 3;
    int width = textureSize(values, 0).x;
    return texelFetch(values, ivec2(t % width, t / width), 0).xyz;
}
