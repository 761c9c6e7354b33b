// Viewer overlay: the help / status text, drawn with Pillow into an RGBA
// texture the size of the window and blended over the picture.
uniform sampler2D u_text;
out vec4 frag_color;

void main() {
    ivec2 size = textureSize(u_text, 0);
    ivec2 p = ivec2(gl_FragCoord.xy);
    frag_color = texelFetch(u_text, ivec2(p.x, size.y - 1 - p.y), 0);  // the image's row 0 is the top
}
