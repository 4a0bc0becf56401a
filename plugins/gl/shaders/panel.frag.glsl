#version 330
// u < 0: a solid rectangle; else the font atlas texel (u, v) is the coverage.
uniform sampler2D u_font;
in vec2 v_uv;
in vec4 v_color;
out vec4 f_color;
void main() {
    float ink = v_uv.x < 0.0 ? 1.0 : texelFetch(u_font, ivec2(v_uv), 0).r;
    f_color = vec4(v_color.rgb, v_color.a * ink);
}
