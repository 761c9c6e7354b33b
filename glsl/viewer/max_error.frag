// Viewer error pass: each output texel holds the largest max-channel
// |clamp(method) - clamp(phong)| over its BLOCK x BLOCK block of covered
// pixels, so only a small texture is read back (GPU float32 vs float32).
uniform sampler2D u_main;
uniform sampler2D u_ref;
uniform ivec2 u_size;            // render target size
out vec4 frag_color;

vec3 shown(vec4 c) {
    vec3 rgb = clamp(c.rgb, 0.0, 1.0);
    return mix(rgb, vec3(0.0), bvec3(isnan(c.r), isnan(c.g), isnan(c.b)));
}

void main() {
    ivec2 origin = ivec2(gl_FragCoord.xy) * BLOCK;
    float worst = 0.0;
    for (int y = 0; y < BLOCK; ++y) {
        for (int x = 0; x < BLOCK; ++x) {
            ivec2 p = origin + ivec2(x, y);
            if (p.x >= u_size.x || p.y >= u_size.y) continue;
            vec4 a = texelFetch(u_main, p, 0);
            vec4 b = texelFetch(u_ref, p, 0);
            if (a.a < 0.5 && b.a < 0.5) continue;
            vec3 d = abs(shown(a) - shown(b));
            worst = max(worst, max(d.r, max(d.g, d.b)));
        }
    }
    frag_color = vec4(worst, 0.0, 0.0, 1.0);
}
