#version 330
// The paper's shading: lit per vertex, colours interpolated; back faces tinted by u_back.
// ENCODE (#defined by the loader): 1 writes sRGB-encoded colours to a plain 8-bit target (the
// colours are then interpolated encoded); 0 writes linear light to an sRGB target.
#include "lighting.glsl"
#include "srgb.glsl"
uniform mat4 u_view;
uniform mat4 u_proj;
uniform bool u_ortho;
in vec3 in_pos;
in vec4 in_nrm;  // xyz normal, w ambient occlusion
out vec3 v_front;
out vec3 v_back;
void main() {
    vec4 p = u_view * vec4(in_pos, 1.0);
    vec3 V = u_ortho ? vec3(0.0, 0.0, 1.0) : normalize(-p.xyz);
    vec3 N = safe_normal(mat3(u_view) * in_nrm.xyz, V);
    v_front = shade(N, V, in_nrm.w);
    v_back = shade(-N, V, in_nrm.w) * u_back;
#if ENCODE
    v_front = srgb_encode(v_front);
    v_back = srgb_encode(v_back);
#endif
    gl_Position = u_proj * p;
}
