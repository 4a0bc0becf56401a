#version 330
// Box-filter SS x SS linear texels, optionally sRGB-encode. SS, ENCODE and FLIP are #defined by the
// loader (a constant SS lets llvmpipe unroll the loops); FLIP writes the image upside down, so that
// reading the target back gives the top row first.
#include "srgb.glsl"
uniform sampler2D u_tex;
uniform ivec2 u_origin;
uniform ivec2 u_size;  // the output image, pixels
out vec4 f_color;
void main() {
    ivec2 px = ivec2(gl_FragCoord.xy) - u_origin;
#if FLIP
    px.y = u_size.y - 1 - px.y;
#endif
    ivec2 base = px * SS;
    vec3 sum = vec3(0.0);
    for (int j = 0; j < SS; ++j)
        for (int i = 0; i < SS; ++i)
            sum += texelFetch(u_tex, base + ivec2(i, j), 0).rgb;
    vec3 c = clamp(sum / float(SS * SS), 0.0, 1.0);
#if ENCODE
    c = srgb_encode(c);
#endif
    f_color = vec4(c, 1.0);
}
