// The lighting model shared by the Gouraud (per-vertex) and Phong (per-fragment) programs: a
// lighting preset (facs_engine.models.lighting.Lighting) as uniforms. Lights a preset leaves out have
// zero radiance; u_ks already carries the preset's specular multiplier.
uniform vec3 u_kd;
uniform float u_ks;
uniform float u_shin;
uniform vec3 u_back;
uniform float u_occlusion;

uniform vec3 KEY_DIR;    // unit vectors toward the lights, view space
uniform vec3 FILL_DIR;
uniform vec3 RIM_DIR;
uniform vec3 KEY;        // radiance, linear RGB
uniform vec3 FILL;
uniform vec3 RIM;
uniform vec3 SKY;
uniform vec3 GROUND;

// The light reaching a surface of normal N, without the albedo: `diffuse` (multiplied by the albedo)
// and `spec` (added). N, V unit vectors in view space; ao in 0..1 (1 = open to the sky).
void light_terms(vec3 N, vec3 V, float ao, out vec3 diffuse, out vec3 spec) {
    float occ = mix(1.0, ao, u_occlusion);
    float direct = occ * occ;
    vec3 ambient = mix(GROUND, SKY, 0.5 + 0.5 * N.y) * occ;
    vec3 lights = KEY * max(dot(N, KEY_DIR), 0.0) + FILL * max(dot(N, FILL_DIR), 0.0)
                + RIM * max(dot(N, RIM_DIR), 0.0);
    vec3 H = normalize(KEY_DIR + V);
    float s = dot(N, KEY_DIR) > 0.0 ? pow(max(dot(N, H), 0.0), u_shin) : 0.0;
    diffuse = ambient + lights * direct;
    spec = KEY * (u_ks * s * direct);
}

// The first-order change of light_terms' `diffuse` when N moves by a small dN (tangent to N), each
// light's clamp held: d(diffuse) = diffuse_change(N, ao, dN). Linear in dN.
vec3 diffuse_change(vec3 N, float ao, vec3 dN) {
    float occ = mix(1.0, ao, u_occlusion);
    vec3 lights = KEY * (dot(N, KEY_DIR) > 0.0 ? dot(dN, KEY_DIR) : 0.0)
                + FILL * (dot(N, FILL_DIR) > 0.0 ? dot(dN, FILL_DIR) : 0.0)
                + RIM * (dot(N, RIM_DIR) > 0.0 ? dot(dN, RIM_DIR) : 0.0);
    return (0.5 * dN.y) * (SKY - GROUND) * occ + lights * (occ * occ);
}

vec3 shade(vec3 N, vec3 V, float ao) {
    vec3 d, s;
    light_terms(N, V, ao, d, s);
    return u_kd * d + s;
}

vec3 safe_normal(vec3 n, vec3 fallback) {
    float l = length(n);
    return l > 1e-12 ? n / l : fallback;
}
