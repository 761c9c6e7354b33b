// Shared by the shading and G-buffer programs so both rasterize the same way.
in vec3 a_position;          // P - E, camera-relative world position
uniform mat4 u_view_proj;

vec4 clip_position(vec3 p) { return u_view_proj * vec4(p, 1.0); }
