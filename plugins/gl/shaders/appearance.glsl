// The skin's appearance maps (docs/appearance.md): the colour map and the AU-driven wrinkle atlas.
//   v_st        (s, t, side): facs_engine.uv.skin_uv (image convention) and skin_side (+1 left half,
//               -1 right half, 0 midline), interpolated; zeros off the skin
//   u_mapped    this draw range takes its albedo from u_color (the skin of a face with `appearance:`)
//   u_color     the colour map (BakedAppearance.color decoded to linear, RGBA16F, top row first, as is)
//   u_wrinkles  the wrinkle atlas (WrinkleAtlas.texels, RGBA16F, uploaded as is),
//               texel = (dh/ds, dh/dt, darkening, height): the height gradient in texture units (cm)
//   u_active    number of regions with a non-zero weight on either side this frame (<= MAX_ACTIVE)
//   u_weight_l[k], u_weight_r[k]       the k-th active region's .L and .R weights
//   u_skin_rect[k], u_atlas_rect[k]    its tile in skin (s, t) and in the atlas
// Gouraud stays the base (the paper's model): the vertex shader lights with the interpolated normal;
// the fragment shader adds the *difference* a wrinkle makes, lit per pixel, so a frame with no active
// region (or a pixel outside every active tile) is exactly the Gouraud image.

#define MAX_ACTIVE 16

uniform bool u_mapped;
uniform sampler2D u_color;
uniform sampler2D u_wrinkles;
uniform int u_active;
uniform float u_weight_l[MAX_ACTIVE];
uniform float u_weight_r[MAX_ACTIVE];
uniform vec4 u_skin_rect[MAX_ACTIVE];   // s0, t0, s1, t1 in skin texture coordinates
uniform vec4 u_atlas_rect[MAX_ACTIVE];  // the same tile in atlas coordinates

uniform float u_color_lod;  // the colour map's mip level for this view (texels per pixel, log2)

// An explicit level, not texture(): llvmpipe's per-pixel level of detail costs more than the fetch
// (x1.3 the frame against x1.08). The renderer picks the level from the view's scale.
vec3 skin_albedo(vec2 st) {
    return u_mapped ? textureLod(u_color, st, u_color_lod).rgb : u_kd;  // the map is stored linear
}

bool wrinkles_on() {
    return u_mapped && u_active > 0;
}

// Sum of the active regions at st, each at this side's weight: (dh/ds, dh/dt, darkening).
// side in -1..1: the midline (0) takes half of each side's weight, as the muscles move it.
vec3 wrinkle_detail(vec2 st, float side) {
    float left = clamp(0.5 + 0.5 * side, 0.0, 1.0);
    vec3 acc = vec3(0.0);
    for (int k = 0; k < u_active; ++k) {
        vec4 r = u_skin_rect[k];
        if (st.x < r.x || st.y < r.y || st.x > r.z || st.y > r.w) continue;
        vec2 local = (st - r.xy) / (r.zw - r.xy);
        vec4 a = u_atlas_rect[k];
        float w = mix(u_weight_r[k], u_weight_l[k], left);
        // textureLod: this runs in non-uniform control flow, where implicit derivatives are undefined
        acc += w * textureLod(u_wrinkles, mix(a.xy, a.zw, local), 0.0).xyz;
    }
    acc.z = clamp(acc.z, 0.0, 1.0);
    return acc;
}

// The surface gradients of s and t (1/cm) from screen-space derivatives of the position and of st,
// without tangents (Mikkelsen 2010, "Bump mapping unparametrized surfaces on the GPU"), so the frame
// follows the deforming mesh and the mirrored half (whose s runs the other way) needs nothing special.
// Call in uniform control flow (derivatives).
void st_gradients(vec3 N, vec3 pos, vec2 st, out vec3 grad_s, out vec3 grad_t) {
    vec3 sx = dFdx(pos), sy = dFdy(pos);
    vec2 ux = dFdx(st), uy = dFdy(st);
    vec3 r1 = cross(sy, N), r2 = cross(N, sx);
    float det = dot(sx, r1);
    if (abs(det) < 1e-20) {
        grad_s = grad_t = vec3(0.0);
        return;
    }
    grad_s = (r1 * ux.x + r2 * uy.x) / det;
    grad_t = (r1 * ux.y + r2 * uy.y) / det;
}

// The detail normal: n' = normalize(n - (dh/ds grad_s + dh/dt grad_t)).
vec3 perturb_normal(vec3 N, vec2 dh_dst, vec3 grad_s, vec3 grad_t) {
    return normalize(N - (dh_dst.x * grad_s + dh_dst.y * grad_t));
}
