// G-buffer for the float64 reference: perspective-correct barycentrics.
#include "common/transform.glsl"
in vec3 a_bary;              // (1,0,0), (0,1,0), (0,0,1) at the three corners
out vec3 v_bary;

void main() {
    gl_Position = clip_position(a_position);
    v_bary = a_bary;
}
