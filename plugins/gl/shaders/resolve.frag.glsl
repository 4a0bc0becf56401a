#version 330
// Box-filter SS x SS linear texels, optionally sRGB-encode. SS and ENCODE are #defined by the loader:
// a constant SS lets llvmpipe unroll the loops.
uniform sampler2D u_tex;
uniform ivec2 u_origin;
out vec4 f_color;
void main() {
    ivec2 base = (ivec2(gl_FragCoord.xy) - u_origin) * SS;
    vec3 sum = vec3(0.0);
    for (int j = 0; j < SS; ++j)
        for (int i = 0; i < SS; ++i)
            sum += texelFetch(u_tex, base + ivec2(i, j), 0).rgb;
    vec3 c = clamp(sum / float(SS * SS), 0.0, 1.0);
#if ENCODE
    c = mix(c * 12.92, 1.055 * pow(c, vec3(1.0 / 2.4)) - 0.055, step(vec3(0.0031308), c));
#endif
    f_color = vec4(c, 1.0);
}
