#version 330
// The paper's shading: lit per vertex, the light interpolated; back faces tinted by u_back. The light
// is passed without the albedo (diffuse x albedo + specular) so the fragment shader can take the
// albedo from the colour map, per pixel. ENCODE: see gouraud.frag.glsl. WRINKLES (the wrinkle
// program): also how the vertex's diffuse light changes with the wrinkle's height gradient.
// FOLDED (MAPPED 0, WRINKLES 0: the albedo is u_kd): v_front_d, v_back_d carry the whole colour
// (u_kd x diffuse + specular; the same after interpolation) and the specular outputs are gone:
// on llvmpipe every interpolated float costs every pixel.
#include "lighting.glsl"
uniform mat4 u_view;
uniform mat4 u_proj;
uniform bool u_ortho;
in vec3 in_pos;
in vec4 in_nrm;  // xyz normal, w ambient occlusion
in vec3 in_st;   // skin (s, t, side); zeros off the skin
#define FOLDED (MAPPED == 0 && WRINKLES == 0)
out vec3 v_front_d;
out vec3 v_back_d;
#if !FOLDED
out vec3 v_front_s;
out vec3 v_back_s;
out vec3 v_st;
#endif
#if WRINKLES
in vec3 in_tan_s;  // dP/dsigma and dP/dt (skin_tangents.py): sigma = side * s; cm per texture unit
in vec3 in_tan_t;
out vec3 v_dd_s;   // d(diffuse) / d(dh/dsigma) and d(diffuse) / d(dh/dt), to first order
out vec3 v_dd_t;

// The wrinkle's height h(sigma, t) tilts the normal by -grad h = -(dh/dsigma g_s + dh/dt g_t), with
// g_s, g_t the surface gradients of sigma and t: the dual basis of the tangents in N's tangent plane.
void wrinkle_response(vec3 N, vec3 ts, vec3 tt, float ao, out vec3 dd_s, out vec3 dd_t) {
    ts -= dot(ts, N) * N;
    tt -= dot(tt, N) * N;
    float a = dot(ts, ts), b = dot(ts, tt), c = dot(tt, tt);
    float det = a * c - b * b;
    if (det <= 1e-12 * a * c || det <= 0.0) {  // no frame here (off the skin, a degenerate ring)
        dd_s = dd_t = vec3(0.0);
        return;
    }
    vec3 gs = (c * ts - b * tt) / det, gt = (a * tt - b * ts) / det;
    dd_s = -diffuse_change(N, ao, gs);
    dd_t = -diffuse_change(N, ao, gt);
}
#endif
void main() {
    vec4 p = u_view * vec4(in_pos, 1.0);
    vec3 V = u_ortho ? vec3(0.0, 0.0, 1.0) : normalize(-p.xyz);
    vec3 N = safe_normal(mat3(u_view) * in_nrm.xyz, V);
    vec3 front_s, back_s;
    light_terms(N, V, in_nrm.w, v_front_d, front_s);
    light_terms(-N, V, in_nrm.w, v_back_d, back_s);
    v_back_d *= u_back;
    back_s *= u_back;
#if FOLDED
    v_front_d = u_kd * v_front_d + front_s;
    v_back_d = u_kd * v_back_d + back_s;
#else
    v_front_s = front_s;
    v_back_s = back_s;
    v_st = in_st;
#endif
#if WRINKLES
    wrinkle_response(N, mat3(u_view) * in_tan_s, mat3(u_view) * in_tan_t, in_nrm.w, v_dd_s, v_dd_t);
#endif
    gl_Position = u_proj * p;
}
