#version 330
// Lit per fragment with the same model as the Gouraud program; wrinkles perturb the normal directly.
// ENCODE as there.
#include "lighting.glsl"
#include "appearance.glsl"
#include "srgb.glsl"
uniform bool u_ortho;
in vec3 v_pos;
in vec3 v_nrm;
in vec3 v_st;
in float v_ao;
out vec4 f_color;
void main() {
    vec3 V = u_ortho ? vec3(0.0, 0.0, 1.0) : normalize(-v_pos);
    vec3 N = safe_normal(v_nrm, V);
    vec3 albedo = skin_albedo(v_st.xy);
#if WRINKLES  // a program of its own, drawn only where an active region can change the pixel
    vec3 gs, gt;
    st_gradients(N, v_pos, v_st.xy, gs, gt);
    vec3 w = wrinkle_detail(v_st.xy, v_st.z);
    if (w != vec3(0.0)) {
        N = perturb_normal(N, w.xy, gs, gt);
        albedo *= 1.0 - w.z;
    }
#endif
    vec3 d, s;
    light_terms(gl_FrontFacing ? N : -N, V, v_ao, d, s);
    vec3 c = albedo * d + s;
    c = gl_FrontFacing ? c : c * u_back;
#if ENCODE
    c = srgb_encode(c);
#endif
    f_color = vec4(c, 1.0);
}
