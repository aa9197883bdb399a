// The shading equation of CONTRACT §1 in GLSL: the same functions, names (ka kd ks alpha,
// l n v r h, I) and term order as core/model/phongshading.h, which is the reference. Included
// by phong.vert and phong.frag after `#version 330 core` and the variant's #defines
// (core::glslDefines): NUM_LIGHTS sizes the one light array, NUM_<TYPE>_LIGHTS say how many
// of each type it holds; HAS_* and REFLECT_*, TERM_*, ENCODE_SRGB switch features.
//
// Lights are one std140 array of type-tagged structs, `lights` in the uniform block
// LightBlock, filled from core::gpuLights (core/model/gpulight.h, the same byte layout):
// grouped by type in core::lightTypes() order (ambient, point, directional, spot) and summed
// in that order; addition commutes, so only rounding can differ from the file order.
//
// Two ways to compile it:
// - a specialised variant (the scene's own key): code for an absent feature is removed by the
//   preprocessor and each light is one call of its type's function with a constant index
//   (FOR_EACH_LIGHT, written by ui::GlRenderer: e.g. AMBIENT_LIGHT(0) POINT_LIGHT(1));
// - UBER (ui::GlRenderer, when RenderOptions::forcedKey is a core::uberKey): the array is
//   sized by the key's maxima, one loop per type runs over that type's range of the array
//   (lightFirst, lightCount at run time), and each feature is switched by a runtime bool
//   (useAttenuation, useSpotCone, useSpotExponent, useSpecular). One such program draws any
//   scene up to its maxima: the fair comparison.
// llvmpipe (the renderer of the build machines) runs both sides of a branch under a mask, so
// what makes a variant cheap is the code it does not contain, not the branches it skips.

#ifndef NUM_LIGHTS
#define NUM_LIGHTS 0
#endif
#ifndef NUM_AMBIENT_LIGHTS
#define NUM_AMBIENT_LIGHTS 0
#endif
#ifndef NUM_POINT_LIGHTS
#define NUM_POINT_LIGHTS 0
#endif
#ifndef NUM_DIRECTIONAL_LIGHTS
#define NUM_DIRECTIONAL_LIGHTS 0
#endif
#ifndef NUM_SPOT_LIGHTS
#define NUM_SPOT_LIGHTS 0
#endif
#ifndef FOR_EACH_LIGHT
#define FOR_EACH_LIGHT
#endif

// Material (the lecture's names). k_a is not read here: every ambient light adds k_a ⊙ I_a,
// so the renderer hands over their sum ambientTerm = k_a ⊙ ΣI_a (core::ambientTerm), one vec3
// where k_a and three scalars per ambient light were read per pixel.
// BAKED_MATERIAL (core::glslBakedMaterial): the object's values are compile-time constants.
// llvmpipe gathers every uniform scalar a fragment shader reads per 8 pixels; a constant is
// free (docs/performance.md).
#ifdef BAKED_MATERIAL
const vec3 kd = BAKED_KD;
const vec3 ks = BAKED_KS;
const float alpha = BAKED_ALPHA;
const vec3 ambientTerm = BAKED_AMBIENT;
#else
uniform vec3 kd;
uniform vec3 ks;
uniform float alpha;
uniform vec3 ambientTerm;
#endif

// One light, std140 (core::GpuLight): four 16-byte rows. s is already normalized.
struct Light
{
    vec3 position;
    int type;           // core::LightType
    vec3 s;
    float coneChord2;   // see spotFactor
    vec3 I;
    float exponent;
    vec3 attenuation;
    int flags;          // 1: a cone (cutoff < 180°), 2: a wide cone (cutoff > 90°), 4: positional
};

#if NUM_LIGHTS > 0
#ifdef BAKED_LIGHTS
// The scene's lights as constants (core::glslBakedLights: the same values, the same order).
const Light lights[NUM_LIGHTS] = BAKED_LIGHTS;
#else
layout(std140) uniform LightBlock
{
    Light lights[NUM_LIGHTS];
};
#endif
#endif

#ifdef UBER
// The scene's own counts and features, at run time (≤ the maxima NUM_*_LIGHTS): type t's
// lights are lights[lightFirst[t]] … lights[lightFirst[t] + lightCount[t] − 1].
uniform int lightFirst[4];
uniform int lightCount[4];
uniform bool useAttenuation;
uniform bool useSpotCone;
uniform bool useSpotExponent;
uniform bool useSpecular;
#endif

struct Terms
{
    vec3 ambient;
    vec3 diffuse;
    vec3 specular;
};


bool isFiniteFloat(float x)
{
    return !isinf(x) && !isnan(x);
}

// x^a for a cosine x, with 0^0 = 1: x <= 0 or NaN -> 0 (unless a = 0), x clamped to <= 1
// (rounding pushes unit dot products past 1); exp2(a·log2 x) as in the C++.
float powContract(float x, float a)
{
    if (a == 0.0)
        return 1.0;
    if (!(x > 0.0))
        return 0.0;
    if (x >= 1.0)
        return 1.0;
    return exp2(a * log2(x));
}

// 1 − a·b for unit vectors as |a − b|²/2: accurate near a·b = 1, where a high power looks.
float oneMinusCos(vec3 a, vec3 b)
{
    vec3 d = a - b;
    return 0.5 * dot(d, d);
}

// log(1 + x), accurate for small |x| (GLSL has no log1p). For |x| < 0.25 the series
// log(1 + x) = 2·atanh(z) = 2(z + z³/3 + z⁵/5 + z⁷/7 + z⁹/9 + …), z = x/(2 + x) (|z| < 0.143,
// truncation < 4e-10 relative), because a GPU's log() is only accurate to an absolute ~1e-7
// near 1 (llvmpipe's is a polynomial): Goldberg's log(u)·x/(u − 1) inherited that error, 1 %
// of log(1 − 1e-5), which α = 1e6 turned into a 6 % wrong highlight (numerics_gl_test).
// Beyond, |log(1 + x)| > 0.28 and log()'s error is relatively small.
float log1pAccurate(float x)
{
    if (abs(x) < 0.25) {
        float z = x / (2.0 + x);
        float z2 = z * z;
        return 2.0 * z * (1.0 + z2 * (1.0 / 3.0 + z2 * (0.2 + z2 * (1.0 / 7.0 + z2 * (1.0 / 9.0)))));
    }
    return log(1.0 + x);
}

// cos^a for cos = 1 − c given as c = 1 − cos, with max(cos, 0) and 0^0 = 1:
// a = 0 -> 1; c >= 1 or NaN -> 0; c <= 0 -> 1; else exp2(a · log1p(−c) / ln 2).
// Without HAS_STEEP_POWER (every exponent of the variant below core::kSteepPower = 1000)
// log2(1 − c) is used instead of the series: its error (about 1.2e-7 absolute, from rounding
// 1 − c and from log2 near 1) times a < 1000 changes cos^a by under 1.2e-4 of itself.
float powCosine(float c, float a)
{
    if (a == 0.0)
        return 1.0;
    if (!(c < 1.0))
        return 0.0;
    if (!(c > 0.0))
        return 1.0;
#ifdef HAS_STEEP_POWER
    return exp2(a * (log1pAccurate(-c) * 1.4426950408889634));
#else
    return exp2(a * log2(1.0 - c));
#endif
}

// normalize(v), or 0 for a zero or non-finite v; scaled by the largest component first so
// that dot(v, v) cannot overflow or underflow. Written without branches (one reciprocal, one
// inversesqrt, a select): the same result as the C++'s guard, in fewer operations.
vec3 safeNormalize(vec3 v)
{
    float m = max(max(abs(v.x), abs(v.y)), abs(v.z));
    vec3 u = v * (1.0 / m);
    vec3 r = u * inversesqrt(dot(u, u));
    // m > 0 and finite; NaN fails both comparisons.
    return (m > 0.0 && m <= 3.40282347e38) ? r : vec3(0.0);
}

// l for a point or spot light: the scaled safeNormalize only when some light, object or the eye
// lies where |toLight|² could overflow or underflow float (HAS_EXTREME_GEOMETRY, core::VariantKey::
// extremeGeometry, docs/numerics.md "Plain normalize of l, v and n"); otherwise plain normalize,
// which gives the same l there and saves a max, a reciprocal and a select per light.
vec3 lightVector(vec3 toLight)
{
#ifdef HAS_EXTREME_GEOMETRY
    return safeNormalize(toLight);
#else
    return normalize(toLight);
#endif
}

// v = eye − p and the interpolated normal n of the fragment stage, made unit once per pixel:
// the scaled safeNormalize under HAS_EXTREME_GEOMETRY; otherwise dot(x, x) lies in
// [FLT_MIN, FLT_MAX] wherever x ≠ 0 (the eye's coordinates and the scene within the bounds of
// docs/numerics.md, the normal matrix scaled to a largest entry of 1 and every object's
// scale within a ratio of 1e15), so x·inversesqrt(dot(x, x)) is the same direction; the max
// keeps x = 0 at 0, as safeNormalize does, instead of NaN.
vec3 unitVector(vec3 x)
{
#ifdef HAS_EXTREME_GEOMETRY
    return safeNormalize(x);
#else
    return x * inversesqrt(max(dot(x, x), 1.17549435e-38));
#endif
}

// |v| without overflow of the squares.
float safeLength(vec3 v)
{
    float m = max(max(abs(v.x), abs(v.y)), abs(v.z));
    if (!(m > 0.0))
        return 0.0;
    if (!isFiniteFloat(m))
        return 1.0 / 0.0;
    v /= m;
    return m * sqrt(dot(v, v));
}

// f_att = min(1 / (a + b·d + c·d²), 1e12); a term with a zero coefficient is left out, so
// d = inf never gives 0·inf = NaN. The cap keeps a zero denominator finite.
float attenuationFactor(vec3 abc, float d)
{
    float denom = abc.x;
    if (abc.y > 0.0)
        denom += abc.y * d;
    if (abc.z > 0.0)
        denom += abc.z * d * d;
    const float maxAtt = 1e12;
    if (!(denom > 1.0 / maxAtt))
        return maxAtt;
    return 1.0 / denom;
}

// Whether −l lies inside the spot's cone (f_spot's test without its falloff): true without a
// cone; false with no axis (s = 0) or no l (light at p). On chords (u = −l):
// cutoff <= 90°: outside when |u − s|² > coneChord2 = 4 sin²(cutoff/2);
// cutoff > 90° (coneWide): outside when |u + s|² < coneChord2 = 4 cos²(cutoff/2).
bool spotInside(bool isCone, vec3 s, bool coneWide, float coneChord2, vec3 l)
{
    if (!isCone)
        return true;
    vec3 u = -l;
    if (dot(s, s) == 0.0 || dot(u, u) == 0.0)
        return false;
    return coneWide ? !(dot(u + s, u + s) < coneChord2) : !(dot(u - s, u - s) > coneChord2);
}

// f_spot: 1 for a 180° spot; 0 outside the cone (spotInside); max(cosγ, 0)^exponent inside,
// cosγ = (−l)·s.
float spotFactor(bool isCone, vec3 s, bool coneWide, float coneChord2, float exponent, vec3 l)
{
    if (!isCone)
        return 1.0;
    if (!spotInside(isCone, s, coneWide, coneChord2, l))
        return 0.0;
    return powCosine(oneMinusCos(-l, s), exponent);
}

// What arrives at p from one light (core::incidentLight, the reference): l towards its centre,
// d = |position − p| (+inf at infinity), fatt, fspot and inCone (spotInside). The cone of
// directions of CONTRACT §4 is the shadow plan's here (shaders/shadows.glsl: shadowParamA).
// The tuned per-type functions below do not call it; the visibility view does.
struct IncidentLight
{
    vec3 l;
    float d;
    float fatt;
    float fspot;
    bool inCone;
};

#if NUM_LIGHTS > 0
IncidentLight incidentLight(int i, vec3 p)
{
    IncidentLight e = IncidentLight(-lights[i].s, 1.0 / 0.0, 1.0, 1.0, true);
    int flags = lights[i].flags;
    if ((flags & 4) != 0) {
        vec3 toLight = lights[i].position - p;
        e.l = safeNormalize(toLight);
        e.d = safeLength(toLight);
        e.fatt = attenuationFactor(lights[i].attenuation, e.d);
    }
    e.fspot = spotFactor((flags & 1) != 0, lights[i].s, (flags & 2) != 0, lights[i].coneChord2,
                         lights[i].exponent, e.l);
    e.inCone = spotInside((flags & 1) != 0, lights[i].s, (flags & 2) != 0, lights[i].coneChord2, e.l);
    return e;
}
#endif

// The light's cone of directions C seen from p (core::LightCone) as the viewport's shadows know
// it: `disc` a light at infinity of size tan(θ/2), else a sphere of radius `size` at distance d
// (size as core::shadowSize, shadowParamA.w of shadows.glsl). A new shape of C is written here.
#ifdef HAS_SHADOWS
// withinLight: p inside or on a sphere light, where C is none and V = 1 (CONTRACT §4).
bool withinLight(bool disc, float size, float d)
{
    return !disc && size > 0.0 && d <= size;
}

// sin α of C: sin(θ/2) of a disc of directions, R/d of a sphere (at most 1).
float coneSinHalfAngle(bool disc, float size, float d)
{
    return disc ? size / sqrt(1.0 + size * size) : min(size / max(d, 1e-30), 1.0);
}

// Whether the plane through p at which |n·l| = nl cuts C (|n·l| < sin α): part of the light is
// then below the receiver's tangent plane.
bool coneCutBy(bool disc, float size, float d, float nl)
{
    return disc ? nl < size / sqrt(1.0 + size * size) : nl * d < size;
}
#endif

// The non-ambient part of shadeLight():
//   scale · ( kd ⊙ I · max(n·l, 0) + [n·l > 0] · ks ⊙ I · max(r·v, 0)^alpha ),  scale = f_att · f_spot
// r = 2(n·l)n − l (Phong) or max(n·h, 0)^alpha with h = normalize(l + v) (Blinn-Phong); the
// power is taken of 1 − cos as a chord (powCosine). hasV false (eye at p): no specular.
// The C++ also returns early when f_spot = 0; here scale = 0 then, and 0 · (finite) adds 0.
// A specialised variant passes scale as the literal 1.0 when it has no attenuation and no
// cone, so the multiplication folds away.
void shadeDirectLight(inout Terms t, vec3 I, vec3 l, float scale, vec3 n, vec3 v, bool hasV)
{
    float nl = dot(n, l);
    if (!(nl > 0.0))
        return;  // light behind the surface: no diffuse, no specular
    t.diffuse += scale * (kd * I * nl);
#ifdef HAS_SPECULAR
#ifdef UBER
    if (!useSpecular)
        return;
#endif
    if (!hasV)
        return;
#ifdef REFLECT_BLINN_PHONG
    vec3 h = safeNormalize(l + v);
    float specC = h == vec3(0.0) ? 1.0 : oneMinusCos(n, h);
#else
    vec3 r = 2.0 * nl * n - l;
    float specC = oneMinusCos(r, v);
#endif
    t.specular += scale * (ks * I * powCosine(specC, alpha));
#endif
}

// Two-sided lighting: the normal facing the viewer.
vec3 faceForward(vec3 n, vec3 v)
{
    return dot(n, v) < 0.0 ? -n : n;
}

#ifdef HAS_SHADOWS
// V of CONTRACT §4 for light i at p, n the normal facing the viewer, l and d the light
// centre's direction and distance (d unused for a directional light): shaders/shadows.glsl.
float visibility(int i, vec3 p, vec3 n, vec3 l, float d);
#endif

// One function per light type, called with the light's index in `lights`. A specialised
// variant calls them with constant indices (FOR_EACH_LIGHT): every field is then read
// directly, where a loop over an array index would have llvmpipe gather it per pixel (a
// quarter of the frame at 16 lights). UBER loops instead.
#if NUM_POINT_LIGHTS > 0
void pointLight(inout Terms t, int i, vec3 p, vec3 n, vec3 v, bool hasV)
{
    vec3 toLight = lights[i].position - p;
    vec3 l = lightVector(toLight);
#ifdef HAS_ATTENUATION
    float fatt = attenuationFactor(lights[i].attenuation, safeLength(toLight));
#ifdef UBER
    fatt = useAttenuation ? fatt : 1.0;
#endif
#else
    float fatt = 1.0;
#endif
#ifdef HAS_SHADOWS
    fatt *= visibility(i, p, n, l, safeLength(toLight));
#endif
    shadeDirectLight(t, lights[i].I, l, fatt, n, v, hasV);
}
#endif

#if NUM_DIRECTIONAL_LIGHTS > 0
void directionalLight(inout Terms t, int i, vec3 p, vec3 n, vec3 v, bool hasV)
{
    // No distance, no attenuation: s is already unit, l = −s.
#ifdef HAS_SHADOWS
    shadeDirectLight(t, lights[i].I, -lights[i].s, visibility(i, p, n, -lights[i].s, 0.0), n, v, hasV);
#else
    shadeDirectLight(t, lights[i].I, -lights[i].s, 1.0, n, v, hasV);
#endif
}
#endif

#if NUM_SPOT_LIGHTS > 0
void spotLight(inout Terms t, int i, vec3 p, vec3 n, vec3 v, bool hasV)
{
    vec3 toLight = lights[i].position - p;
    vec3 l = lightVector(toLight);
    float scale = 1.0;
#ifdef HAS_ATTENUATION
    float fatt = attenuationFactor(lights[i].attenuation, safeLength(toLight));
#ifdef UBER
    fatt = useAttenuation ? fatt : 1.0;
#endif
    scale = fatt;
#endif
#ifdef HAS_SPOT_CONE
#ifdef HAS_SPOT_EXPONENT
    float exponent = lights[i].exponent;
#ifdef UBER
    exponent = useSpotExponent ? exponent : 0.0;
#endif
#else
    float exponent = 0.0;
#endif
    int flags = lights[i].flags;
    float fspot = spotFactor((flags & 1) != 0, lights[i].s, (flags & 2) != 0, lights[i].coneChord2, exponent, l);
#ifdef UBER
    fspot = useSpotCone ? fspot : 1.0;
#endif
    scale *= fspot;
#endif
#ifdef HAS_SHADOWS
    scale *= visibility(i, p, n, l, safeLength(toLight));
#endif
    shadeDirectLight(t, lights[i].I, l, scale, n, v, hasV);
}
#endif

// Ambient lights are summed once, in ambientTerm (see the material above).
#define AMBIENT_LIGHT(i)
#define POINT_LIGHT(i) pointLight(t, i, p, n, v, hasV);
#define DIRECTIONAL_LIGHT(i) directionalLight(t, i, p, n, v, hasV);
#define SPOT_LIGHT(i) spotLight(t, i, p, n, v, hasV);

// The whole equation at p with n already on the viewer's side (unit or zero) and v unit
// (or zero): the two-sided flip of CONTRACT §1 is the caller's (shade() or phong.frag).
Terms shadeFacing(vec3 p, vec3 n, vec3 v)
{
    bool hasV = v != vec3(0.0);
    Terms t = Terms(vec3(0.0), vec3(0.0), vec3(0.0));
#if NUM_AMBIENT_LIGHTS > 0
    t.ambient = ambientTerm;
#endif
#ifdef UBER
    // One loop per type over its range; the type index is core::LightType (ambient lights
    // are in ambientTerm).
#if NUM_POINT_LIGHTS > 0
    for (int i = 0; i < NUM_POINT_LIGHTS && i < lightCount[1]; ++i)
        POINT_LIGHT(lightFirst[1] + i)
#endif
#if NUM_DIRECTIONAL_LIGHTS > 0
    for (int i = 0; i < NUM_DIRECTIONAL_LIGHTS && i < lightCount[2]; ++i)
        DIRECTIONAL_LIGHT(lightFirst[2] + i)
#endif
#if NUM_SPOT_LIGHTS > 0
    for (int i = 0; i < NUM_SPOT_LIGHTS && i < lightCount[3]; ++i)
        SPOT_LIGHT(lightFirst[3] + i)
#endif
#else
    FOR_EACH_LIGHT
#endif
    return t;
}

// The whole equation at p; n and v need not be unit (zero vectors give ambient only).
// Two-sided by CONTRACT §1: n is turned towards v.
Terms shade(vec3 p, vec3 n, vec3 v)
{
    v = safeNormalize(v);
    return shadeFacing(p, faceForward(safeNormalize(n), v), v);
}

#ifdef TERM_VISIBILITY
// The visibility view (core::renderCpu's TermView::Visibility): V of light VISIBILITY_LIGHT
// (its index in `lights`; absent: no light shown or its shadows off, V = 1) where its centre
// is above the surface (n·l > 0, n facing the viewer) and, for a spot, inside the cone; 0
// where no light of it arrives whatever V is.
float visibilityView(vec3 p, vec3 n)
{
#ifdef VISIBILITY_LIGHT
    const int i = VISIBILITY_LIGHT;
    IncidentLight e = incidentLight(i, p);
    if (!(dot(n, e.l) > 0.0) || !e.inCone)
        return 0.0;
#ifdef HAS_SHADOWS
    return visibility(i, p, n, e.l, e.d);
#else
    return 1.0;  // no caster can reach a receiver: V = 1
#endif
#else
    return 1.0;
#endif
}
#endif

// The term the view shows (absent TERM_* = the combined colour).
vec3 selectTerm(Terms t)
{
#if defined(TERM_AMBIENT)
    return t.ambient;
#elif defined(TERM_DIFFUSE)
    return t.diffuse;
#elif defined(TERM_SPECULAR)
    return t.specular;
#else
    return t.ambient + t.diffuse + t.specular;
#endif
}

// Clamp to [0, 1] with NaN -> 0 (GLSL's clamp() leaves NaN undefined).
float clamp01(float x)
{
    return x > 0.0 ? (x < 1.0 ? x : 1.0) : 0.0;
}

// The sRGB transfer function (IEC 61966-2-1) for x in [0, 1].
float srgbEncode(float x)
{
    return x <= 0.0031308 ? 12.92 * x : 1.055 * pow(x, 1.0 / 2.4) - 0.055;
}

// Final pixel value: clamp, then encode per output.encoding.
vec3 encodeOutput(vec3 c)
{
    c = vec3(clamp01(c.r), clamp01(c.g), clamp01(c.b));
#ifdef ENCODE_SRGB
    c = vec3(srgbEncode(c.r), srgbEncode(c.g), srgbEncode(c.b));
#endif
    return c;
}
