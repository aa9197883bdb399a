// The visibility V of CONTRACT §4 from shadow maps (docs/shadows.md "The GL side"). Compiled
// after phongshading.glsl, which declares visibility() and calls it per light under
// HAS_SHADOWS; ui::GlRenderer renders the maps (its shadow pass) and sets these uniforms.
//
// The maps: one DEPTH_COMPONENT32F texture array; each texel holds the nearest caster's
// metric (the distance |p − origin| from a perspective or cube map's eye, or dot(p, s) along a
// sun's travel direction s), stored as (metric − m0) / range in [0, 1] (1: no caster). It is
// read twice: `shadowMaps` compares in hardware (GL_LINEAR: the bilinear weights of the 2 × 2
// compares around the lookup, one fetch), `shadowDepths` reads the raw values (PCSS's blocker
// search) through a second sampler object on the same texture.
// Light i (its index in `lights`): shadowParamA[i] = (kind, first layer, texel, size),
// shadowParamB[i] = (origin, nearest caster's metric), shadowParamC[i] = (m0, 1 / range);
// kind 0 none, 1 ortho, 2 perspective, 3 cube (layers +x −x +y −y +z −z); texel = a texel's
// world size (ortho) or its size per unit of distance; size = R of a sphere light or tan(θ/2)
// of a sun (0: hard).
//
// Bias is automatic: a closed convex builtin (sphere, cube) is drawn into the maps by its
// faces turned away from the light only, which lie behind its own lit side along every ray
// from the light, so it never hides its lit side from itself and a caster touching a receiver
// keeps its contact shadow; every receiver compares with a slope-scaled bias of 2.5 texels ·
// tan(angle between n and the light) (a mesh's and a plane's own texels are its own depth).
//
// SHADOW_SELF_ONLY (with HAS_SOFT_SHADOWS): the variant GlRenderer draws a sphere or a cube
// with outside the footprint of every other caster: its own soft terminator, no lookup.

#ifdef HAS_SHADOWS
#ifndef MAX_SHADOW_LAYERS
#define MAX_SHADOW_LAYERS 24
#endif

uniform sampler2DArrayShadow shadowMaps;
uniform sampler2DArray shadowDepths;
uniform mat4 shadowMatrix[MAX_SHADOW_LAYERS];
uniform vec4 shadowParamA[NUM_LIGHTS];
uniform vec4 shadowParamB[NUM_LIGHTS];
uniform vec2 shadowParamC[NUM_LIGHTS];
uniform int shadowSelfConvex;  // 1: the receiver is a closed convex builtin (its own terminator)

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

// PCF: one hardware-compared fetch (GL_LINEAR on a depth texture: the bilinear weights of the
// 2 × 2 texels around uv, each 1 where the texel is not nearer than `ref`).
float shadowPcf(vec2 uv, int layer, float ref)
{
    return texture(shadowMaps, vec4(uv, float(layer), ref));
}

#if defined(HAS_SOFT_SHADOWS)
#ifdef ACCUMULATE
// The part of the light each accumulated pass stands for, as a fraction of its size (R, or
// tan(θ/2) of a sun): κ/√N for N passes (κ = 1.5). Each pass filters its map over the penumbra
// of that part (PCSS of a light that small) instead of a hard compare, so that the mean of the
// N passes is a smooth V rather than a staircase of N steps of 1/N (at N = 64 a step is 4/255).
uniform float shadowSubLight;
#endif
// Where light i's map sees the point q: its uv on `layer` and its metric.
vec3 shadowProject(int i, int layer, vec3 q)
{
    vec4 b = shadowParamB[i];
    float metric = int(shadowParamA[i].x + 0.5) == 1 ? dot(q, b.xyz) : length(q - b.xyz);
    vec4 c = shadowMatrix[layer] * vec4(q, 1.0);
    return vec3(c.xy / c.w * 0.5 + 0.5, metric);
}

// The receiver's own tangent plane in the map (receiver-plane depth bias, Isidoro 2006): at
// uv + δ the plane through p with normal n has the stored depth ref + dot(g, δ), to first
// order; g from two points a texel away from p along the plane. PCSS's search and filter
// reach up to 32 texels: without it a receiver seen at a slant found its own nearer texels
// there as blockers and shadowed itself (a floor under a light near it: V ≈ 0.84 everywhere).
vec2 receiverPlaneGradient(int i, ShadowLookup s, vec3 p, vec3 n, vec2 c)
{
    vec3 t1 = normalize(cross(n, abs(n.x) < 0.9 ? vec3(1.0, 0.0, 0.0) : vec3(0.0, 1.0, 0.0)));
    vec3 t2 = cross(n, t1);
    float eps = max(s.texelAtP, 1e-30);
    vec3 a = shadowProject(i, s.layer, p + eps * t1);
    vec3 b = shadowProject(i, s.layer, p + eps * t2);
    mat2 J = mat2(a.xy - s.uv, b.xy - s.uv);  // columns: uv per step along t1, t2
    float det = determinant(J);
    if (!(abs(det) > 1e-20))
        return vec2(0.0);
    // δ = J·k for steps k along (t1, t2), the metric changes by dm·k = dot(J⁻ᵀ·dm, δ).
    vec2 dm = vec2(a.z - s.metric, b.z - s.metric);
    vec2 g = transpose(inverse(J)) * dm * c.y;
    return all(lessThan(abs(g), vec2(1e30))) ? g : vec2(0.0);
}

// PCSS (Fernando 2005): the mean depth of the blockers in the region of the map the light can
// be seen through, then a filter as wide as the penumbra those blockers cast there. g: the
// receiver's plane (receiverPlaneGradient), so that its own texels are never blockers.
// World sizes at the receiver: sun, search tan(θ/2)·(m − near), penumbra tan(θ/2)·(m − d_b);
// sphere light, search R·(m − near)/near, penumbra R·(m − d_b)/d_b. `ref` and the raw values
// are stored depths ((metric − m0) / range); c = (m0, 1 / range).
float shadowPcss(ShadowLookup s, bool ortho, float size, float nearMetric, vec2 c, float ref, vec2 g)
{
    float mapSize = float(textureSize(shadowDepths, 0).x);
    float nearM = max(nearMetric, 1e-30);
    float searchWorld = ortho ? size * (s.metric - nearM) : size * (s.metric - nearM) / nearM;
    float search = clamp(searchWorld / s.texelAtP, 1.0, 32.0) / mapSize;
    // A 2 × 2 blocker search, at (±½, ±½) of the square of half-side `search` (uv).
    float blockers = 0.0, blockerSum = 0.0;
    for (int y = 0; y < 2; ++y)
        for (int x = 0; x < 2; ++x) {
            vec2 o = (vec2(x, y) - 0.5) * search;
            float t = textureLod(shadowDepths, vec3(s.uv + o, float(s.layer)), 0.0).r;
            if (t < ref + dot(g, o)) {
                blockers += 1.0;
                blockerSum += t;
            }
        }
    if (blockers == 0.0)
        return 1.0;
    float db = max(blockerSum / blockers / c.y + c.x, nearM);
    float penumbraWorld = ortho ? size * (s.metric - db) : size * (s.metric - db) / db;
    float radius = clamp(penumbraWorld / s.texelAtP, 1.0, 32.0) / mapSize;
    // 9 bilinear compares over the penumbra's disc: the centre and 8 on a ring at 0.95 of its
    // radius (each compare is already 2 × 2 texels wide). On llvmpipe every fetch is paid per
    // pixel, taken or not; this many kept the penumbra as close to the exact V as the 21
    // nearest-texel taps before them (tests/gl/shadows_gl_test.cpp, docs/performance.md).
    float lit = shadowPcf(s.uv, s.layer, ref);
#ifdef SHADOW_DRAG
    // The drag's filter (ui::RenderOptions::dragShadows): the centre and 4 compares on the
    // diagonals at 0.75 of the radius, 9 fetches a pixel instead of 13; the still view and
    // every export keep the 9-compare filter below (docs/tradeoff.md, "The drag's soft shadow").
    const int kRing = 4;
    float r = 0.75 * radius;
    const vec2 outer[4] = vec2[4](vec2(0.707, 0.707), vec2(-0.707, 0.707), vec2(-0.707, -0.707), vec2(0.707, -0.707));
#else
    const int kRing = 8;
    float r = 0.95 * radius;
    const vec2 outer[8] = vec2[8](vec2(0.924, 0.383), vec2(0.383, 0.924), vec2(-0.383, 0.924), vec2(-0.924, 0.383),
                                  vec2(-0.924, -0.383), vec2(-0.383, -0.924), vec2(0.383, -0.924), vec2(0.924, -0.383));
#endif
    for (int k = 0; k < kRing; ++k)
        lit += shadowPcf(s.uv + outer[k] * r, s.layer, clamp(ref + r * dot(g, outer[k]), 0.0, 1.0));
    return lit / float(kRing + 1);
}

// The part of a light of angular radius asin(sinAlpha) above the tangent plane of a convex
// receiver, n·l = cos of the angle between them: the disc cut by a line (exact as α → 0).
float convexSelfVisibility(float nl, float sinAlpha)
{
    float x = clamp(nl / max(sinAlpha, 1e-30), -1.0, 1.0);
    return 0.5 + (x * sqrt(1.0 - x * x) + asin(x)) / 3.14159265358979;
}

// A closed convex receiver's own terminator (a sphere, a cube; not a plane, which hides nothing
// of a light from itself): the part of light i (kind, size as shadowParamA) below its tangent
// plane is hidden by the receiver itself. While dragging the whole light from its
// centre (l, d); in an accumulated pass the share of it that the pass's point stands for (size
// size·shadowSubLight around that point: a hard 0 or 1 as the share shrinks). 1 for other
// receivers and hard lights.
float selfVisibility(int i, vec3 p, vec3 n, vec3 l, float d, int kind, float size)
{
    if (!(size > 0.0) || shadowSelfConvex == 0)
        return 1.0;
#ifdef ACCUMULATE
    vec3 w = shadowParamB[i].xyz - p;
    float dist = kind == 1 ? 1.0 : length(w);
    vec3 toOrigin = kind == 1 ? -shadowParamB[i].xyz : w / max(dist, 1e-30);
    return convexSelfVisibility(dot(n, toOrigin), coneSinHalfAngle(kind == 1, size * shadowSubLight, dist));
#else
    return convexSelfVisibility(dot(n, l), coneSinHalfAngle(kind == 1, size, d));
#endif
}
#endif

float visibility(int i, vec3 p, vec3 n, vec3 l, float d)
{
#ifdef SHADOW_LIGHTS
    // Bits of the lights with shadows, and with soft ones (ui::ScenePass::shadowDefines): with
    // i constant the code of every other light folds away, which V = 1 (no map) and the hard
    // path (size 0) give anyway.
    if (((SHADOW_LIGHTS >> i) & 1) == 0)
        return 1.0;
    bool softLight = ((SOFT_SHADOW_LIGHTS >> i) & 1) != 0;
#else
    bool softLight = true;
#endif
    vec4 a = shadowParamA[i];
    int kind = int(a.x + 0.5);
    if (kind == 0)
        return 1.0;
    float size = a.w;
    // An orthographic map is a light at infinity (core::shadowProjection): its C a disc.
    bool disc = kind == 1;
    if (withinLight(disc, size, d))
        return 1.0;
    // Behind the surface the term is 0 whatever V is (shadeDirectLight): no lookups there.
    if (!(dot(n, l) > 0.0))
        return 1.0;
#ifdef HAS_SOFT_SHADOWS
    float self = softLight ? selfVisibility(i, p, n, l, d, kind, size) : 1.0;
#ifdef SHADOW_SELF_ONLY
    // Drawn where no caster's map can reach this receiver (GlRenderer::drawObjects, the
    // footprint): every lookup would find V = 1, so there is none; the terminator stays.
    return self;
#endif
#endif
    ShadowLookup s = shadowLookup(i, p);
    // Outside the map no caster is: no fetch there.
    if (!s.inside) {
#if defined(HAS_SOFT_SHADOWS)
        return self;
#else
        return 1.0;
#endif
    }
    float cn = abs(dot(n, s.toOrigin));
    float tanTheta = min(sqrt(max(1.0 - cn * cn, 0.0)) / max(cn, 1e-6), 50.0);
    float bias = s.texelAtP * 2.5 * tanTheta + 1e-5 * abs(s.metric);
    vec2 c = shadowParamC[i];
    float ref = clamp((s.metric - bias - c.x) * c.y, 0.0, 1.0);
#ifdef HAS_SOFT_SHADOWS
    if (softLight && size > 0.0) {
        // Only where the receiver's plane cuts the light (its sphere; a sun's cone): there part
        // of the light sees the receiver edge-on and PCSS's wide search met its own texels. A
        // sphere's or a cube's own surface is never in front of it in the map (their faces
        // turned to the light are not drawn; selfVisibility is their own shadow).
        float nl = abs(dot(n, l));
        bool cut = coneCutBy(disc, size, d, nl);
        vec2 g = shadowSelfConvex == 0 && cut ? receiverPlaneGradient(i, s, p, n, c) : vec2(0.0);
#ifndef ACCUMULATE
        return self * shadowPcss(s, kind == 1, size, shadowParamB[i].w, c, ref, g);
#else
        return self * shadowPcss(s, kind == 1, size * shadowSubLight, shadowParamB[i].w, c, ref, g);
#endif
    }
#endif
    return shadowPcf(s.uv, s.layer, ref);
}
#endif
