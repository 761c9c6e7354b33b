// G-buffer for the float64 reference: perspective-correct barycentrics.
#include "common/transform.glsl"
out vec3 v_bary;             // (1,0,0), (0,1,0), (0,0,1) at the three corners

// Meshes are drawn de-indexed, three vertices a triangle: the corner is gl_VertexID % 3
// (no per-corner attribute: 36 bytes a triangle less to build and upload).

void main() {
    gl_Position = clip_position(a_position);
    int k = gl_VertexID % 3;
    v_bary = vec3(k == 0, k == 1, k == 2);
}
