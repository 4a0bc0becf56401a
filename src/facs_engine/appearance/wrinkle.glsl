// NOT WIRED YET: the fragment-shader part of the appearance maps, for the renderer in plugins/gl/.
// See docs/appearance.md ("Integration"). GLSL 330. Inputs:
//   v_uv        skin texture coordinate (facs_engine.uv.uv_layout), interpolated
//   v_pos       view-space position, v_normal view-space interpolated normal (the Gouraud one)
//   u_color     the colour map (BakedAppearance.color, sRGB8_ALPHA8, uploaded flipped: np.flipud)
//   u_wrinkles  the wrinkle atlas (WrinkleAtlas.texels, RGBA32F or RGBA16F, uploaded flipped),
//               texel = (dh/ds, dh/dt, darkening, height): the height gradient in texture units (cm)
//   u_active    number of channels with a non-zero weight this frame (<= MAX_ACTIVE)
//   u_weight[k], u_skin_rect[k], u_atlas_rect[k]   weight and the two rects of the k-th active channel
//                (WrinkleAtlas.skin_rect / atlas_rect rows of the channels whose weight is not 0)
// Gouraud stays the base (the paper's model): the vertex shader lights with the interpolated
// normal; this adds the *difference* a wrinkle makes, lit per pixel, so with no active channel the
// image is exactly the Gouraud one.

#define MAX_ACTIVE 16

uniform sampler2D u_color;
uniform sampler2D u_wrinkles;
uniform int u_active;
uniform float u_weight[MAX_ACTIVE];
uniform vec4 u_skin_rect[MAX_ACTIVE];   // s0, t0, s1, t1 in skin texture coordinates
uniform vec4 u_atlas_rect[MAX_ACTIVE];  // the same tile in atlas coordinates

// Sum of the active channels at uv: (dh/ds, dh/dt, darkening).
vec3 wrinkle_detail(vec2 uv) {
    vec3 acc = vec3(0.0);
    for (int k = 0; k < u_active; ++k) {
        vec4 r = u_skin_rect[k];
        if (uv.x < r.x || uv.y < r.y || uv.x > r.z || uv.y > r.w) continue;
        vec2 local = (uv - r.xy) / (r.zw - r.xy);
        vec4 a = u_atlas_rect[k];
        acc += u_weight[k] * texture(u_wrinkles, mix(a.xy, a.zw, local)).xyz;
    }
    acc.z = clamp(acc.z, 0.0, 1.0);
    return acc;
}

// Perturbed normal from the height gradient in (s, t), without tangents (Mikkelsen 2010, "Bump
// mapping unparametrized surfaces on the GPU"): the surface gradient of s and t from screen-space
// derivatives of the position and of uv, so the frame follows the deforming mesh for free.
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
//   vec3 d = wrinkle_detail(v_uv);
//   vec3 N = normalize(v_normal);
//   vec3 Nw = perturb_normal(N, v_pos, v_uv, d.xy);
//   vec3 lit = gouraud_rgb + (shade_direct(Nw) - shade_direct(N));
//   frag = albedo * (1.0 - d.z) * lit;
