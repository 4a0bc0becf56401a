#version 330
// Post-process anti-aliasing of the sRGB-encoded scene image: FXAA after T. Lottes (the "console"
// variant of FXAA 3.11), chosen over the "quality" variant's edge search because on llvmpipe every
// texture tap costs about as much as a copy pass (the search doubled the pass for a 7 % smaller
// edge error). Four bilinear taps at the pixel's corners give the local luma gradient; on an edge
// the pixel becomes a blend of taps along the edge (perpendicular to the gradient), the shorter span
// when the longer one overshoots the neighbourhood's luma range. Flat areas keep their colour.
// FLIP (#defined by the loader) writes the image upside down for a top-row-first readback.
// EDGES (#defined): 1 is the first of two passes on llvmpipe, which runs the edge code on every pixel
// however few take it: it writes the flat pixels' colour and depth 0, and leaves the edge pixels at
// the cleared depth 1, where the second pass (EDGES 0, depth-tested) is all the fragments it shades.
// u_tex needs linear filtering and clamp-to-edge.
uniform sampler2D u_tex;
uniform ivec2 u_origin;
uniform ivec2 u_size;  // the output image, pixels
out vec4 f_color;

const float EDGE_THRESHOLD = 1.0 / 16.0;  // least local contrast, relative to the brightest luma
const float EDGE_THRESHOLD_MIN = 1.0 / 32.0;
const float REDUCE_MUL = 1.0 / 8.0;
const float REDUCE_MIN = 1.0 / 128.0;
const float SPAN_MAX = 8.0;               // texels

float luma(vec3 c) { return dot(c, vec3(0.299, 0.587, 0.114)); }

void main() {
    vec2 px = gl_FragCoord.xy - vec2(u_origin);
#if FLIP
    px.y = float(u_size.y) - px.y;
#endif
    vec2 rcp = 1.0 / vec2(textureSize(u_tex, 0));
    vec2 uv = px * rcp;
    vec3 rgbM = texelFetch(u_tex, ivec2(px), 0).rgb;  // the texel centre: what the bilinear tap gives
    float lM = luma(rgbM);
    float lNW = luma(texture(u_tex, uv + vec2(-0.5, -0.5) * rcp).rgb);
    float lNE = luma(texture(u_tex, uv + vec2(0.5, -0.5) * rcp).rgb);
    float lSW = luma(texture(u_tex, uv + vec2(-0.5, 0.5) * rcp).rgb);
    float lSE = luma(texture(u_tex, uv + vec2(0.5, 0.5) * rcp).rgb);
    float lMin = min(lM, min(min(lNW, lNE), min(lSW, lSE)));
    float lMax = max(lM, max(max(lNW, lNE), max(lSW, lSE)));
    bool plain = lMax - lMin < max(EDGE_THRESHOLD_MIN, lMax * EDGE_THRESHOLD);
#if EDGES
    f_color = vec4(rgbM, 1.0);
    gl_FragDepth = plain ? 0.0 : 1.0;
    return;
#endif
    if (plain) {
        f_color = vec4(rgbM, 1.0);
        return;
    }
    vec2 dir = vec2((lSW + lSE) - (lNW + lNE), (lNW + lSW) - (lNE + lSE));
    float reduce = max((lNW + lNE + lSW + lSE) * (0.25 * REDUCE_MUL), REDUCE_MIN);
    float rcpMin = 1.0 / (min(abs(dir.x), abs(dir.y)) + reduce);
    dir = clamp(dir * rcpMin, -SPAN_MAX, SPAN_MAX) * rcp;
    vec3 rgbA = 0.5 * (texture(u_tex, uv + dir * (1.0 / 3.0 - 0.5)).rgb
                     + texture(u_tex, uv + dir * (2.0 / 3.0 - 0.5)).rgb);
    vec3 rgbB = 0.5 * rgbA + 0.25 * (texture(u_tex, uv - 0.5 * dir).rgb + texture(u_tex, uv + 0.5 * dir).rgb);
    float lB = luma(rgbB);
    f_color = vec4((lB < lMin || lB > lMax) ? rgbA : rgbB, 1.0);
}
