// The lighting model shared by the Gouraud (per-vertex) and Phong (per-fragment) programs.
uniform vec3 u_kd;
uniform float u_ks;
uniform float u_shin;
uniform vec3 u_back;
uniform float u_occlusion;

uniform vec3 KEY_DIR;    // unit vectors toward the lights, view space
uniform vec3 FILL_DIR;
const vec3 RIM_DIR = normalize(vec3(0.10, 0.40, -0.90));
const vec3 KEY = vec3(1.00, 0.97, 0.92) * 1.15;
const vec3 FILL = vec3(0.85, 0.90, 1.00) * 0.35;
const vec3 RIM = vec3(1.0) * 0.25;
const vec3 SKY = vec3(0.30, 0.32, 0.36);
const vec3 GROUND = vec3(0.14, 0.12, 0.11);

// N, V unit vectors in view space; ao in 0..1 (1 = open to the sky).
vec3 shade(vec3 N, vec3 V, float ao) {
    float occ = mix(1.0, ao, u_occlusion);
    float direct = occ * occ;
    vec3 ambient = mix(GROUND, SKY, 0.5 + 0.5 * N.y) * occ;
    vec3 diffuse = KEY * max(dot(N, KEY_DIR), 0.0) + FILL * max(dot(N, FILL_DIR), 0.0)
                 + RIM * max(dot(N, RIM_DIR), 0.0);
    vec3 H = normalize(KEY_DIR + V);
    float spec = dot(N, KEY_DIR) > 0.0 ? pow(max(dot(N, H), 0.0), u_shin) : 0.0;
    return u_kd * (ambient + diffuse * direct) + KEY * (u_ks * spec * direct);
}

vec3 safe_normal(vec3 n, vec3 fallback) {
    float l = length(n);
    return l > 1e-12 ? n / l : fallback;
}
