// b (interpolated perspective-correctly, as every varying is) and the
// triangle id; the id is exact in float32 up to 2^24 triangles.
in vec3 v_bary;
layout(location = 0) out vec4 f_gbuffer;

void main() {
    f_gbuffer = vec4(v_bary, float(gl_PrimitiveID + 1));   // 0 = background
}
