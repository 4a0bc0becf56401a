#version 330
// ENCODE (#defined by the loader): 1 writes sRGB-encoded colours to a plain 8-bit target (encoded
// per fragment: the albedo is per pixel); 0 writes linear light to an sRGB target.
#include "lighting.glsl"
#include "appearance.glsl"
#include "srgb.glsl"
uniform bool u_ortho;
in vec3 v_front_d;
in vec3 v_front_s;
in vec3 v_back_d;
in vec3 v_back_s;
in vec3 v_st;
in vec3 v_pos;
in vec3 v_nrm;
in float v_ao;
out vec4 f_color;
void main() {
    vec3 albedo = skin_albedo(v_st.xy);
    vec3 d = v_front_d, s = v_front_s;
#if WRINKLES  // a separate program: llvmpipe pays for this code even where the branch is skipped
    if (wrinkles_on()) {  // uniform
        vec3 V = u_ortho ? vec3(0.0, 0.0, 1.0) : normalize(-v_pos);
        vec3 N = safe_normal(v_nrm, V);
        vec3 gs, gt;
        st_gradients(N, v_pos, v_st.xy, gs, gt);
        vec3 w = wrinkle_detail(v_st.xy, v_st.z);
        if (w != vec3(0.0)) {  // Gouraud + (shade(n') - shade(n)), lit per pixel
            vec3 d0, s0, d1, s1;
            light_terms(N, V, v_ao, d0, s0);
            light_terms(perturb_normal(N, w.xy, gs, gt), V, v_ao, d1, s1);
            d += d1 - d0;
            s += s1 - s0;
            albedo *= 1.0 - w.z;
        }
    }
#endif
    vec3 c = max(gl_FrontFacing ? albedo * d + s : albedo * v_back_d + v_back_s, 0.0);
#if ENCODE
    c = srgb_encode(c);
#endif
    f_color = vec4(c, 1.0);
}
