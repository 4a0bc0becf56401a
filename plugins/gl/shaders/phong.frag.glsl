#version 330
// Lit per fragment with the same model as the Gouraud program; ENCODE as there.
#include "lighting.glsl"
#include "srgb.glsl"
uniform bool u_ortho;
in vec3 v_pos;
in vec3 v_nrm;
in float v_ao;
out vec4 f_color;
void main() {
    vec3 V = u_ortho ? vec3(0.0, 0.0, 1.0) : normalize(-v_pos);
    vec3 N = safe_normal(v_nrm, V);
    vec3 c = gl_FrontFacing ? shade(N, V, v_ao) : shade(-N, V, v_ao) * u_back;
#if ENCODE
    c = srgb_encode(c);
#endif
    f_color = vec4(c, 1.0);
}
