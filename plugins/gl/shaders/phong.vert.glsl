#version 330
uniform mat4 u_view;
uniform mat4 u_proj;
in vec3 in_pos;
in vec4 in_nrm;  // xyz normal, w ambient occlusion
in vec3 in_st;   // skin (s, t, side); zeros off the skin
out vec3 v_pos;
out vec3 v_nrm;
out vec3 v_st;
out float v_ao;
void main() {
    vec4 p = u_view * vec4(in_pos, 1.0);
    v_pos = p.xyz;
    v_nrm = mat3(u_view) * in_nrm.xyz;
    v_st = in_st;
    v_ao = in_nrm.w;
    gl_Position = u_proj * p;
}
