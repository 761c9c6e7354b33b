// Viewer screen pass: shows the method's float32 render clamped to [0, 1] and
// sRGB-encoded (as the PNG stores it, docs/scene-format.md), or its magnified difference from phong as
// a heat map, optionally split with phong on the right. The render targets
// are the size of the window, so texel = pixel (texelFetch, no filtering); they hold
// the image's top row first (the renderer's readback layout), the window its bottom row.
uniform sampler2D u_main;        // the method, float32 RGB + coverage
uniform sampler2D u_ref;         // phong, same view
uniform sampler2D u_heat;        // 256 x 1 colour map, linear filtering
uniform bool u_diff;
uniform bool u_split;
uniform int u_split_x;           // first column of the right half
uniform float u_gain;
uniform vec3 u_background;
out vec4 frag_color;

vec3 shown(vec4 c) {
    vec3 rgb = clamp(c.rgb, 0.0, 1.0);
    return mix(rgb, vec3(0.0), bvec3(isnan(c.r), isnan(c.g), isnan(c.b)));  // NaN -> 0, as images.to_rgba8
}

vec3 srgb_encode(vec3 c) {   // IEC 61966-2-1, as images.srgb_encode
    return mix(1.055 * pow(c, vec3(1.0 / 2.4)) - 0.055, c * 12.92, lessThanEqual(c, vec3(0.0031308)));
}

void main() {
    ivec2 p = ivec2(gl_FragCoord.xy);
    ivec2 t = ivec2(p.x, textureSize(u_main, 0).y - 1 - p.y);
    vec4 a = texelFetch(u_main, t, 0);
    vec4 b = texelFetch(u_ref, t, 0);
    bool right = u_split && p.x >= u_split_x;
    vec4 s = right ? b : a;
    vec3 rgb;
    if (s.a < 0.5) {
        rgb = u_background;
    } else if (u_diff && !right) {
        vec3 d = abs(shown(a) - shown(b));
        float e = clamp(max(d.r, max(d.g, d.b)) * u_gain, 0.0, 1.0);
        rgb = texture(u_heat, vec2((e * 255.0 + 0.5) / 256.0, 0.5)).rgb;  // texel centres 0 .. 255
    } else {
        rgb = srgb_encode(shown(s));
    }
    if (u_split && p.x == u_split_x - 1) rgb = vec3(1.0);  // the divider
    frag_color = vec4(rgb, 1.0);
}
