// NOT WIRED YET: the fragment-shader part of the appearance maps, for the renderer in plugins/gl/.
// See docs/appearance.md ("Integration"). GLSL 330. Inputs:
//   v_uv        skin texture coordinate (facs_engine.uv.skin_uv, image convention), interpolated
//   v_side      facs_engine.uv.skin_side (+1 left half, -1 right half, 0 midline), interpolated
//   v_pos       view-space position, v_normal view-space interpolated normal (the Gouraud one)
//   u_color     the colour map (BakedAppearance.color, sRGB8_ALPHA8, uploaded top row first, as is)
//   u_wrinkles  the wrinkle atlas (WrinkleAtlas.texels, RGBA32F or RGBA16F, uploaded as is),
//               texel = (dh/ds, dh/dt, darkening, height): the height gradient in texture units (cm)
//   u_active    number of regions with a non-zero weight on either side this frame (<= MAX_ACTIVE)
//   u_weight_l[k], u_weight_r[k]       the k-th active region's .L and .R weights (weights[2r], [2r+1])
//   u_skin_rect[k], u_atlas_rect[k]    its tile in skin (s, t) and in the atlas (WrinkleAtlas rows r)
// Gouraud stays the base (the paper's model): the vertex shader lights with the interpolated
// normal; this adds the *difference* a wrinkle makes, lit per pixel, so with no active region the
// image is exactly the Gouraud one.

#define MAX_ACTIVE 16

uniform sampler2D u_color;
uniform sampler2D u_wrinkles;
uniform int u_active;
uniform float u_weight_l[MAX_ACTIVE];
uniform float u_weight_r[MAX_ACTIVE];
uniform vec4 u_skin_rect[MAX_ACTIVE];   // s0, t0, s1, t1 in skin texture coordinates
uniform vec4 u_atlas_rect[MAX_ACTIVE];  // the same tile in atlas coordinates

// Sum of the active regions at uv, each at this side's weight: (dh/ds, dh/dt, darkening).
// side in -1..1: the midline (0) takes half of each side's weight, as the muscles move it.
vec3 wrinkle_detail(vec2 uv, float side) {
    float left = clamp(0.5 + 0.5 * side, 0.0, 1.0);
    vec3 acc = vec3(0.0);
    for (int k = 0; k < u_active; ++k) {
        vec4 r = u_skin_rect[k];
        if (uv.x < r.x || uv.y < r.y || uv.x > r.z || uv.y > r.w) continue;
        vec2 local = (uv - r.xy) / (r.zw - r.xy);
        vec4 a = u_atlas_rect[k];
        float w = mix(u_weight_r[k], u_weight_l[k], left);
        acc += w * texture(u_wrinkles, mix(a.xy, a.zw, local)).xyz;
    }
    acc.z = clamp(acc.z, 0.0, 1.0);
    return acc;
}

// Perturbed normal from the height gradient in (s, t), without tangents (Mikkelsen 2010, "Bump
// mapping unparametrized surfaces on the GPU"): the surface gradients of s and t from screen-space
// derivatives of the position and of uv, so the frame follows the deforming mesh, and the mirrored
// half (whose uv runs the other way) needs nothing special.
vec3 perturb_normal(vec3 N, vec3 pos, vec2 uv, vec2 dh_dst) {
    vec3 sx = dFdx(pos), sy = dFdy(pos);
    vec3 r1 = cross(sy, N), r2 = cross(N, sx);
    float det = dot(sx, r1);
    if (abs(det) < 1e-20) return N;
    vec2 ux = dFdx(uv), uy = dFdy(uv);
    vec3 grad_s = (r1 * ux.x + r2 * uy.x) / det;   // surface gradient of s, 1/cm
    vec3 grad_t = (r1 * ux.y + r2 * uy.y) / det;   // surface gradient of t
    vec3 surf_grad = dh_dst.x * grad_s + dh_dst.y * grad_t;  // of h, dimensionless
    return normalize(N - surf_grad);
}

// Use in the skin fragment shader (gouraud_rgb = the interpolated vertex lighting *without* albedo,
// shade_direct(N) = the diffuse + specular of the preset's lights for a normal, as the vertex shader):
//   vec3 albedo = texture(u_color, v_uv).rgb;              // sRGB8 texture: already linear
//   vec3 d = wrinkle_detail(v_uv, v_side);
//   vec3 N = normalize(v_normal);
//   vec3 Nw = perturb_normal(N, v_pos, v_uv, d.xy);
//   vec3 lit = gouraud_rgb + (shade_direct(Nw) - shade_direct(N));
//   frag = albedo * (1.0 - d.z) * lit;
