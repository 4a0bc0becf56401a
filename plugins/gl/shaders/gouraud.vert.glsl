#version 330
// The paper's shading: lit per vertex, the light interpolated; back faces tinted by u_back. The light
// is passed without the albedo (diffuse x albedo + specular) so the fragment shader can take the
// albedo from the colour map, per pixel. ENCODE: see gouraud.frag.glsl.
#include "lighting.glsl"
uniform mat4 u_view;
uniform mat4 u_proj;
uniform bool u_ortho;
in vec3 in_pos;
in vec4 in_nrm;  // xyz normal, w ambient occlusion
in vec3 in_st;   // skin (s, t, side); zeros off the skin
out vec3 v_front_d;
out vec3 v_front_s;
out vec3 v_back_d;
out vec3 v_back_s;
out vec3 v_st;
out vec3 v_pos;
out vec3 v_nrm;
out float v_ao;
void main() {
    vec4 p = u_view * vec4(in_pos, 1.0);
    vec3 V = u_ortho ? vec3(0.0, 0.0, 1.0) : normalize(-p.xyz);
    vec3 N = safe_normal(mat3(u_view) * in_nrm.xyz, V);
    light_terms(N, V, in_nrm.w, v_front_d, v_front_s);
    light_terms(-N, V, in_nrm.w, v_back_d, v_back_s);
    v_back_d *= u_back;
    v_back_s *= u_back;
    v_st = in_st;
    v_pos = p.xyz;
    v_nrm = N;
    v_ao = in_nrm.w;
    gl_Position = u_proj * p;
}
