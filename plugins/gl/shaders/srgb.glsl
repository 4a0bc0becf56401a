// sRGB encoding of linear light (clamped to 0..1), for passes that write an 8-bit target directly.
// Above the linear toe, a degree-4 polynomial in sqrt(c) (a minimax fit, within 0.2 of an 8-bit
// level of 1.055 c^(1/2.4) - 0.055): on llvmpipe pow() is a log2 and an exp2 in software, and the
// encoding was a sixth of the scene pass.
vec3 srgb_encode(vec3 c) {
    c = clamp(c, 0.0, 1.0);
    vec3 s = sqrt(c);
    vec3 p = -0.0369990688 + s * (1.4478274353 + s * (-0.9446116255 + s * (0.8424831020 + s * -0.3094501485)));
    return mix(c * 12.92, p, step(vec3(0.0031308), c));
}
