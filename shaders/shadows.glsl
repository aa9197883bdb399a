// The visibility V of CONTRACT §4 from shadow maps (docs/shadows.md "The GL side"). Compiled
// after phongshading.glsl, which declares visibility() and calls it per light under
// HAS_SHADOWS; ui::GlRenderer renders the maps (its shadow pass) and sets these uniforms.
//
// shadowMaps: one RG32F texture array; each texel holds the nearest caster's metric (the
// distance |p − origin| from a perspective or cube map's eye, or dot(p, s) along a sun's
// travel direction s) and the caster's object index + 1 (0: no caster).
// Light i (its index in `lights`): shadowParamA[i] = (kind, first layer, texel, size),
// shadowParamB[i] = (origin, nearest caster's metric); kind 0 none, 1 ortho, 2 perspective,
// 3 cube (layers +x −x +y −y +z −z); texel = a texel's world size (ortho) or its size per unit
// of distance; size = R of a sphere light or tan(θ/2) of a sun (0: hard).
//
// Bias is automatic: an object that is convex by construction (builtin sphere, cube, plane:
// shadowSelfConvex) never hides its own lit side, so its own texels are skipped and need no
// bias at all (no acne at any angle, and a caster touching the receiver keeps its contact
// shadow); a mesh's own texels are compared with a slope-scaled bias of 2.5 texels ·
// tan(angle between n and the light), and other objects' with 1e-5 of the metric.

#ifdef HAS_SHADOWS
#ifndef MAX_SHADOW_LAYERS
#define MAX_SHADOW_LAYERS 24
#endif

uniform sampler2DArray shadowMaps;
uniform mat4 shadowMatrix[MAX_SHADOW_LAYERS];
uniform vec4 shadowParamA[NUM_LIGHTS];
uniform vec4 shadowParamB[NUM_LIGHTS];
uniform int shadowSelf;        // the receiver's object index + 1
uniform int shadowSelfConvex;  // 1: its own texels never occlude it

struct ShadowLookup
{
    vec2 uv;         // in [0, 1]² on the layer
    int layer;
    float metric;    // the receiver's metric, as the map's
    float texelAtP;  // world size of a texel at the receiver
    vec3 toOrigin;   // unit, from p towards the map's eye (ortho: −s)
    bool inside;     // false: outside the map, where no caster is
};

ShadowLookup shadowLookup(int i, vec3 p)
{
    vec4 a = shadowParamA[i];
    vec4 b = shadowParamB[i];
    ShadowLookup s;
    s.layer = int(a.y + 0.5);
    if (int(a.x + 0.5) == 1) {
        s.metric = dot(p, b.xyz);
        s.texelAtP = a.z;
        s.toOrigin = -b.xyz;
    } else {
        vec3 w = p - b.xyz;
        s.metric = length(w);
        s.texelAtP = a.z * s.metric;
        s.toOrigin = -w / max(s.metric, 1e-30);
        if (int(a.x + 0.5) == 3) {
            vec3 aw = abs(w);
            int face = aw.x >= aw.y && aw.x >= aw.z ? (w.x < 0.0 ? 1 : 0)
                       : aw.y >= aw.z              ? (w.y < 0.0 ? 3 : 2)
                                                   : (w.z < 0.0 ? 5 : 4);
            s.layer += face;
        }
    }
    vec4 c = shadowMatrix[s.layer] * vec4(p, 1.0);
    s.uv = c.xy / c.w * 0.5 + 0.5;
    s.inside = c.w > 0.0 && s.uv.x >= 0.0 && s.uv.y >= 0.0 && s.uv.x <= 1.0 && s.uv.y <= 1.0;
    return s;
}

// 1 where texel `at` holds no occluder of the receiver, else 0.
float texelLit(ivec3 at, float metric, float selfBias, float otherBias)
{
    vec2 t = texelFetch(shadowMaps, at, 0).rg;
    int id = int(t.g + 0.5);
    if (id == 0)
        return 1.0;
    if (id == shadowSelf)
        return shadowSelfConvex != 0 ? 1.0 : (t.r < metric - selfBias ? 0.0 : 1.0);
    return t.r < metric - otherBias ? 0.0 : 1.0;
}

// PCF: the bilinear weights of the 2 × 2 texels around the lookup, each texel's compare
// (what GL_LINEAR depth compare does in hardware). On llvmpipe every texelFetch is CPU work
// per pixel, so the kernel is the smallest that filters (docs/performance.md).
float shadowPcf(ShadowLookup s, float selfBias, float otherBias)
{
    int size = textureSize(shadowMaps, 0).x;
    vec2 xy = s.uv * float(size) - 0.5;
    vec2 base = floor(xy);
    vec2 f = xy - base;
    ivec2 b0 = clamp(ivec2(base), ivec2(0), ivec2(size - 1));
    ivec2 b1 = clamp(ivec2(base) + 1, ivec2(0), ivec2(size - 1));
    float v00 = texelLit(ivec3(b0.x, b0.y, s.layer), s.metric, selfBias, otherBias);
    float v10 = texelLit(ivec3(b1.x, b0.y, s.layer), s.metric, selfBias, otherBias);
    float v01 = texelLit(ivec3(b0.x, b1.y, s.layer), s.metric, selfBias, otherBias);
    float v11 = texelLit(ivec3(b1.x, b1.y, s.layer), s.metric, selfBias, otherBias);
    return mix(mix(v00, v10, f.x), mix(v01, v11, f.x), f.y);
}

#if defined(HAS_SOFT_SHADOWS) && !defined(ACCUMULATE)
// PCSS (Fernando 2005): the mean depth of the blockers in the region of the map the light can
// be seen through, then a filter as wide as the penumbra those blockers cast there.
// World sizes at the receiver: sun, search tan(θ/2)·(m − near), penumbra tan(θ/2)·(m − d_b);
// sphere light, search R·(m − near)/near, penumbra R·(m − d_b)/d_b.
float shadowPcss(ShadowLookup s, bool ortho, float size, float nearMetric, float selfBias, float otherBias)
{
    int mapSize = textureSize(shadowMaps, 0).x;
    vec2 centre = s.uv * float(mapSize);
    float nearM = max(nearMetric, 1e-30);
    float searchWorld = ortho ? size * (s.metric - nearM) : size * (s.metric - nearM) / nearM;
    float search = clamp(searchWorld / s.texelAtP, 1.0, 32.0);
    float blockers = 0.0, blockerSum = 0.0;
    for (int y = 0; y < 4; ++y)
        for (int x = 0; x < 4; ++x) {
            vec2 o = (vec2(x, y) - 1.5) / 1.5 * search;
            ivec2 at = clamp(ivec2(floor(centre + o)), ivec2(0), ivec2(mapSize - 1));
            vec2 t = texelFetch(shadowMaps, ivec3(at, s.layer), 0).rg;
            int id = int(t.g + 0.5);
            bool self = id == shadowSelf;
            float bias = self ? selfBias : otherBias;
            if (id != 0 && !(self && shadowSelfConvex != 0) && t.r < s.metric - bias) {
                blockers += 1.0;
                blockerSum += t.r;
            }
        }
    if (blockers == 0.0)
        return 1.0;
    float db = max(blockerSum / blockers, nearM);
    float penumbraWorld = ortho ? size * (s.metric - db) : size * (s.metric - db) / db;
    float radius = clamp(penumbraWorld / s.texelAtP, 1.0, 32.0);
    // A disc of the 5 × 5 taps in a square of side 2·radius (the 21 inside the disc), each the
    // nearest texel's compare.
    float lit = 0.0, taps = 0.0;
    for (int y = 0; y < 5; ++y)
        for (int x = 0; x < 5; ++x) {
            vec2 q = (vec2(x, y) - 2.0) / 2.0;
            if (dot(q, q) > 1.25)
                continue;
            ivec2 at = clamp(ivec2(floor(centre + q * radius)), ivec2(0), ivec2(mapSize - 1));
            lit += texelLit(ivec3(at, s.layer), s.metric, selfBias, otherBias);
            taps += 1.0;
        }
    return lit / taps;
}

// The part of a light of angular radius asin(sinAlpha) above the tangent plane of a convex
// receiver, n·l = cos of the angle between them: the disc cut by a line (exact as α → 0).
float convexSelfVisibility(float nl, float sinAlpha)
{
    float x = clamp(nl / max(sinAlpha, 1e-30), -1.0, 1.0);
    return 0.5 + (x * sqrt(1.0 - x * x) + asin(x)) / 3.14159265358979;
}
#endif

float visibility(int i, vec3 p, vec3 n, vec3 l, float d)
{
    vec4 a = shadowParamA[i];
    int kind = int(a.x + 0.5);
    if (kind == 0)
        return 1.0;
    float size = a.w;
    // CONTRACT §4: V = 1 within a sphere light.
    if (kind != 1 && size > 0.0 && d <= size)
        return 1.0;
    // Behind the surface the term is 0 whatever V is (shadeDirectLight): no lookups there.
    if (!(dot(n, l) > 0.0))
        return 1.0;
    ShadowLookup s = shadowLookup(i, p);
    float c = abs(dot(n, s.toOrigin));
    float tanTheta = min(sqrt(max(1.0 - c * c, 0.0)) / max(c, 1e-6), 50.0);
    float selfBias = s.texelAtP * 2.5 * tanTheta + 1e-5 * abs(s.metric);
    float otherBias = 1e-5 * abs(s.metric) + 1e-6 * s.texelAtP;
#ifdef HAS_SOFT_SHADOWS
    if (size > 0.0) {
#ifdef ACCUMULATE
        // This pass's map looks from one point of the light: a convex receiver hides it exactly
        // when the point lies below its tangent plane.
        if (shadowSelfConvex != 0 && dot(n, s.toOrigin) <= 0.0)
            return 0.0;
        return s.inside ? shadowPcf(s, selfBias, otherBias) : 1.0;
#else
        float sinAlpha = kind == 1 ? size / sqrt(1.0 + size * size) : size / d;
        float self = shadowSelfConvex != 0 ? convexSelfVisibility(dot(n, l), sinAlpha) : 1.0;
        return s.inside ? self * shadowPcss(s, kind == 1, size, shadowParamB[i].w, selfBias, otherBias) : self;
#endif
    }
#endif
    return s.inside ? shadowPcf(s, selfBias, otherBias) : 1.0;
}
#endif
