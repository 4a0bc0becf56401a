// The skin's appearance maps (docs/appearance.md): the colour map and the AU-driven wrinkle atlas.
//   v_st        (s, t, side): facs_engine.uv.skin_uv (image convention) and skin_side (+1 left half,
//               -1 right half, 0 midline), interpolated; zeros off the skin
//   MAPPED      (#defined by the loader) 1: the albedo from u_color (the skin of a face with
//               `appearance:`; a program of its own: llvmpipe fetches under a uniform branch too), 0: u_kd
//   u_color     the colour map (BakedAppearance.color, top row first): the view's mip level, RGBA8,
//               each texel sqrt(linear light) (skin_maps.SkinTextures)
//   u_wrinkles  the wrinkle atlas (WrinkleAtlas.texels, RGBA16F, uploaded as is),
//               texel = (dh/ds, dh/dt, darkening, height): the height gradient in texture units (cm)
//   WRINKLES    (#defined by the loader) the number of regions this draw sums: the wrinkle programs
//               draw only the triangles some active region can change, grouped by the set of regions
//               they meet (SkinMaps.groups), one program per set size; 0: no wrinkle code
//   u_weight_l[k], u_weight_r[k]   the draw's k-th region's .L and .R weights
//   u_skin_map[k]   its tile in skin (s, t) as (scale, offset): local = st * xy + zw, the tile is 0..1
//   u_atlas_rect[k] the tile in the atlas, x0 y0 x1 y1
// Gouraud stays the base (the paper's model): the vertex shader lights with the interpolated normal;
// the fragment shader adds the *difference* a wrinkle makes (Gouraud: the first-order change of the
// diffuse light, its response to the height gradient computed per vertex; Phong: the perturbed normal),
// so a frame with no active region (or a pixel outside every active tile) is exactly the plain image.

uniform sampler2D u_color;
uniform sampler2D u_wrinkles;
#if WRINKLES
uniform float u_weight_l[WRINKLES];
uniform float u_weight_r[WRINKLES];
uniform vec4 u_skin_map[WRINKLES];
uniform vec4 u_atlas_rect[WRINKLES];
#endif

// u_color is the view's level of the map alone (the renderer picks it from the view's scale), its
// texels the square root of linear light: llvmpipe's per-pixel level of detail costs more than the
// fetch (x1.3 the frame against x1.08).
vec3 skin_albedo(vec2 st) {
#if MAPPED
    vec3 c = textureLod(u_color, st, 0.0).rgb;
    return c * c;
#else
    return u_kd;
#endif
}

#if WRINKLES
// Sum of the draw's regions at st, each at this side's weight: (dh/ds, dh/dt, darkening).
// side in -1..1: the midline (0) takes half of each side's weight, as the muscles move it.
// Straight-line code, a constant count: on llvmpipe a loop of a uniform length, or a fetch under a
// branch, cost the wrinkled pixels about five times this. A pixel outside a tile fetches at its
// clamped edge and weighs that 0.
vec3 wrinkle_detail(vec2 st, float side) {
    float left = clamp(0.5 + 0.5 * side, 0.0, 1.0);
    vec3 acc = vec3(0.0);
    for (int k = 0; k < WRINKLES; ++k) {
        vec2 local = st * u_skin_map[k].xy + u_skin_map[k].zw;
        vec2 inner = clamp(local, 0.0, 1.0);
        float w = local == inner ? mix(u_weight_r[k], u_weight_l[k], left) : 0.0;
        vec4 a = u_atlas_rect[k];
        acc += w * textureLod(u_wrinkles, mix(a.xy, a.zw, inner), 0.0).xyz;
    }
    acc.z = clamp(acc.z, 0.0, 1.0);
    return acc;
}
#endif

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
