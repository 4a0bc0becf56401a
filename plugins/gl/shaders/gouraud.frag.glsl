#version 330
// ENCODE (#defined by the loader): 1 writes sRGB-encoded colours to a plain 8-bit target (encoded
// per fragment: the albedo is per pixel); 0 writes linear light to an sRGB target.
#include "lighting.glsl"
#include "appearance.glsl"
#include "srgb.glsl"
#define FOLDED (MAPPED == 0 && WRINKLES == 0)  // see gouraud.vert.glsl
in vec3 v_front_d;
in vec3 v_back_d;
#if !FOLDED
in vec3 v_front_s;
in vec3 v_back_s;
in vec3 v_st;
#endif
#if WRINKLES
in vec3 v_dd_s;
in vec3 v_dd_t;
#endif
out vec4 f_color;
void main() {
#if FOLDED
    vec3 c = max(gl_FrontFacing ? v_front_d : v_back_d, 0.0);
#else
    vec3 albedo = skin_albedo(v_st.xy);
    vec3 d = v_front_d, s = v_front_s;
#if WRINKLES  // a program of its own, drawn only where an active region can change the pixel
    // Gouraud + the first-order change of the diffuse light with the wrinkle's normal, its response
    // interpolated from the vertices like the light itself (the specular is left as is).
    // dh/ds becomes dh/dsigma on the mirrored half (sigma = side * s).
    vec3 w = wrinkle_detail(v_st.xy, v_st.z);
    d += (v_st.z < 0.0 ? -w.x : w.x) * v_dd_s + w.y * v_dd_t;
    albedo *= 1.0 - w.z;
#endif
    vec3 c = max(gl_FrontFacing ? albedo * d + s : albedo * v_back_d + v_back_s, 0.0);
#endif
#if ENCODE
    c = srgb_encode(c);
#endif
    f_color = vec4(c, 1.0);
}
