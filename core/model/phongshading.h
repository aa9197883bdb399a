#pragma once
// The shading equation of CONTRACT §1 (Phong 1975; Angel & Shreiner, Interactive Computer
// Graphics, §5.3), written as small pure functions with the lecture's names:
//   ka kd ks alpha  material;  l n v r h  unit vectors;  I  light intensity.
// Templated on the scalar so the same code runs in double (ground truth) and float (to measure
// what the GPU's precision costs). shaders/phong.frag follows the same names and term order.
#include "core/model/geometry.h"
#include "core/model/lighttypes.h"
#include "core/model/scene.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace core {

template<typename T>
using V3 = glm::vec<3, T, glm::defaultp>;

/// The three terms of the equation, kept apart so the editor can show each alone.
template<typename T>
struct Terms
{
    V3<T> ambient {T(0)};
    V3<T> diffuse {T(0)};
    V3<T> specular {T(0)};
    V3<T> sum() const { return ambient + diffuse + specular; }
};

/// Material in the evaluation precision.
template<typename T>
struct MaterialT
{
    V3<T> ka {T(0)}, kd {T(0)}, ks {T(0)};
    T alpha = T(0);
};

/// The shape of the light as seen from p (CONTRACT §4): the cone C of directions V averages over.
enum class ConeKind {
    None,    ///< no cone: an ambient light, or p inside or on a sphere light (d ≤ R: V = 1)
    Sphere,  ///< a point or spot light of radius R ≥ 0 at distance d > R: half-angle asin(R/d)
    Disc,    ///< a light at infinity of angular diameter θ ≥ 0: half-angle θ/2
};

/// The kind of cone a light of this type casts on a point outside it, from its type's fields
/// (core::lightTypes()): a sphere light (kFieldRadius), a disc of directions
/// (kFieldAngularDiameter) or none (ambient). The one place a type is given its shape.
inline ConeKind coneKindOf(LightType type)
{
    if (usesField(type, kFieldRadius))
        return ConeKind::Sphere;
    if (usesField(type, kFieldAngularDiameter))
        return ConeKind::Disc;
    return ConeKind::None;
}

/// Light in the evaluation precision, with the values the equation needs precomputed
/// (s = normalize(direction), cos(cutoff)).
template<typename T>
struct LightT
{
    LightType type = LightType::Point;
    V3<T> I {T(0)};
    V3<T> position {T(0)};
    V3<T> s {T(0), T(-1), T(0)};  ///< normalized direction
    V3<T> attenuation {T(1), T(0), T(0)};
    T cosCutoff = T(-1);
    bool isCone = false;  ///< spot with cutoff < 180°
    T exponent = T(0);
    /// The cone boundary as a squared chord, exact in either precision even for tiny cutoffs
    /// (cos(1e-4°) rounds to 1 in float, 4·sin²(1e-4°/2) = 3e-12 does not):
    /// cutoff ≤ 90°: 4·sin²(cutoff/2) = |s_boundary − s|²;  cutoff > 90°: 4·cos²(cutoff/2) = |s_boundary + s|².
    T coneChord2 = T(4);
    bool coneWide = false;  ///< cutoff > 90°: compare against −s (see spotFactor)
    /// The light's geometry, from its type's row of core::lightTypes() (toEval): ambient (no
    /// direction: k_a ⊙ I), positional (l, d and f_att from `position`) or else along −s.
    bool ambient = false;
    bool positional = true;
    T radius = T(0);         ///< CONTRACT §4: R of a sphere light (kFieldRadius), else 0
    T discHalfAngle = T(0);  ///< θ/2 in radians of a disc of directions (kFieldAngularDiameter)
    T discSinHalf = T(0);    ///< sin(θ/2)
    ConeKind cone = ConeKind::Sphere;  ///< coneKindOf(type): the shape incidentLight gives C
};

/// `x^a` for a cosine x, with the contract's `0^0 = 1` for every power: x ≤ 0 or NaN → 0
/// (unless a = 0), and x is clamped to ≤ 1 first, because rounding pushes the dot product of
/// two unit vectors past 1 (1 + 1.2e-7 in float) and (1 + ε)^1e6 would exceed the term's bound.
/// Evaluated as exp2(a·log2 x) so that it is the same formula as the GLSL's `powContract`.
/// The equation itself uses powCosine (below), which takes 1 − x and stays accurate in float
/// for large a; this form is for callers that only have the cosine.
template<typename T>
T powContract(T x, T a)
{
    if (a == T(0))
        return T(1);
    if (!(x > T(0)))
        return T(0);
    if (x >= T(1))
        return T(1);
    return std::exp2(a * std::log2(x));
}

/// 1 − a·b for unit vectors a and b, computed as |a − b|²/2. Near a·b = 1 (the peak of a
/// highlight or the axis of a spot) the dot product has an absolute rounding error of ~1e-7 in
/// float, while the chord's error shrinks with the angle; α·(1 − cos) is what a high power
/// sees, so this is what keeps float usable at α = 1e6.
template<typename T>
T oneMinusCos(V3<T> a, V3<T> b)
{
    const V3<T> d = a - b;
    return T(0.5) * glm::dot(d, d);
}

/// cos^a for cos = 1 − c given as its complement c = 1 − cos (from oneMinusCos), with the
/// contract's max(cos, 0) and 0^0 = 1: a = 0 → 1; c ≥ 1 (cos ≤ 0) or NaN → 0; c ≤ 0 (cos ≥ 1,
/// only by rounding) → 1. Otherwise exp2(a · log1p(−c) / ln 2): log1p keeps the exponent accurate
/// for small c, where log2(1 − c) would first round 1 − c.
template<typename T>
T powCosine(T c, T a)
{
    if (a == T(0))
        return T(1);
    if (!(c < T(1)))
        return T(0);
    if (!(c > T(0)))
        return T(1);
    return std::exp2(a * (std::log1p(-c) * T(1.4426950408889634)));
}

/// normalize(v), or the zero vector when v is zero or not finite. Scales by the largest
/// component first so that |v|² cannot overflow (a light at 1e20 in float) or underflow.
template<typename T>
V3<T> safeNormalize(V3<T> v)
{
    const T m = std::max({std::abs(v.x), std::abs(v.y), std::abs(v.z)});
    if (!(m > T(0)) || !std::isfinite(m))
        return V3<T>(T(0));
    v /= m;
    return v / std::sqrt(glm::dot(v, v));
}

/// |v| without overflow of the squares.
template<typename T>
T safeLength(V3<T> v)
{
    const T m = std::max({std::abs(v.x), std::abs(v.y), std::abs(v.z)});
    if (!(m > T(0)))
        return T(0);
    if (!std::isfinite(m))
        return std::numeric_limits<T>::infinity();
    v /= m;
    return m * std::sqrt(glm::dot(v, v));
}

/// Largest value attenuationFactor returns: the cap for a vanishing denominator.
inline constexpr double kMaxAttenuation = 1e12;

/// f_att = min(1 / (a + b·d + c·d²), 1e12) for a, b, c ≥ 0 and d ≥ 0 (d may be +inf).
/// A term whose coefficient is 0 is left out rather than multiplied, so d = inf never makes
/// 0·inf = NaN; c·d·d may overflow to inf (d = 1e20 in float), which correctly gives 0.
/// The cap keeps a zero denominator (a = 0 and the light on the surface) finite.
template<typename T>
T attenuationFactor(V3<T> abc, T d)
{
    T denom = abc.x;
    if (abc.y > T(0))
        denom += abc.y * d;
    if (abc.z > T(0))
        denom += abc.z * d * d;
    const T maxAtt = T(kMaxAttenuation);
    if (!(denom > T(1) / maxAtt))
        return maxAtt;
    return T(1) / denom;
}

/// Whether −l lies inside the light's spot cone (f_spot's test without its falloff): true for
/// a light without a cone (not a spot, or a 180° spot); false for a cone with no axis (s = 0)
/// or an undefined l (l = 0, light at p).
/// The test is done on chords, not cosines: with u = −l, cosγ < cos θ is the same as
/// |u − s|² > 4 sin²(θ/2) (θ ≤ 90°) and as |u + s|² < 4 cos²(θ/2) (θ > 90°); both sides stay
/// well-conditioned near the axis, where cosines of small angles all round to 1 in float.
template<typename T>
bool spotInside(const LightT<T> &light, V3<T> l)
{
    if (!light.isCone)
        return true;
    const V3<T> u = -l;
    if (glm::dot(light.s, light.s) == T(0) || glm::dot(u, u) == T(0))
        return false;
    return light.coneWide ? !(glm::dot(u + light.s, u + light.s) < light.coneChord2)
                          : !(glm::dot(u - light.s, u - light.s) > light.coneChord2);
}

/// f_spot of CONTRACT §1: 1 for a 180° spot; else 0 outside the cone (cosγ < cos cutoff, see
/// spotInside), max(cosγ, 0)^exponent inside, with cosγ = (−l)·s.
template<typename T>
T spotFactor(const LightT<T> &light, V3<T> l)
{
    if (!light.isCone)
        return T(1);
    if (!spotInside(light, l))
        return T(0);
    return powCosine(oneMinusCos(-l, light.s), light.exponent);
}

/// The light's cone of directions C seen from p (CONTRACT §4) and every operation on it that
/// the shadow tracer and the path tracer ask (core/cpu/shadows.cpp, core/cpu/pathtracer.cpp)
/// instead of knowing the light's shape: a new ConeKind is written here, and -Wswitch names
/// each shape-dependent operation (sample and spiral are written for a circular C).
template<typename T>
struct LightCone
{
    ConeKind kind = ConeKind::None;
    V3<T> axis {T(0)};       ///< l, the direction of the light's centre
    T sinHalfAngle = T(0);   ///< Sphere: R/d; Disc: sin(θ/2)
    T radius = T(0);         ///< Sphere: R (the rays end on the sphere); Disc: 0
    T discHalfAngle = T(0);  ///< Disc: θ/2
    T distance = T(0);       ///< d, from p to the light's centre (Disc: +inf)
    V3<T> centre {T(0)};     ///< Sphere: the light's position
    /// The half-angle α of C: asin(R/d) for a sphere, θ/2 for a disc, 0 for none.
    T halfAngle() const
    {
        switch (kind) {
        case ConeKind::Sphere:
            return std::asin(sinHalfAngle);
        case ConeKind::Disc:
        case ConeKind::None:
            break;
        }
        return discHalfAngle;
    }
    /// 1 − cos α without cancellation: sin²α / (1 + cos α) for a sphere, 2 sin²(α/2) for a disc.
    T oneMinusCosHalfAngle() const
    {
        switch (kind) {
        case ConeKind::Sphere:
            return sinHalfAngle * sinHalfAngle /
                   (T(1) + std::sqrt(std::max(T(0), T(1) - sinHalfAngle * sinHalfAngle)));
        case ConeKind::Disc:
        case ConeKind::None:
            break;
        }
        const T s = std::sin(T(0.5) * discHalfAngle);
        return T(2) * s * s;
    }
    /// Whether C is exactly the circular cone of half-angle halfAngle() about the axis, so that
    /// the shadow tracer may integrate over it in closed form; else it samples C (spiral).
    bool circular() const
    {
        switch (kind) {
        case ConeKind::None:
        case ConeKind::Sphere:
        case ConeKind::Disc:
            return true;
        }
        return true;
    }
    /// A direction of C for (u, v) uniform in [0, 1)², uniform by solid angle: 1 − cos θ
    /// uniform in [0, 1 − cos α], azimuth 2πv about the axis (core::around).
    V3<T> sample(T u, T v) const
    {
        return V3<T>(around(glm::dvec3(axis), double(oneMinusCosHalfAngle() * u), 2.0 * kPi * double(v)));
    }
    /// Point k of the N-point golden-angle spiral over C (r² = (k + ½)/N, φ = k·golden angle;
    /// equal areas of the unit disc are equal solid angles, docs/shadows.md): `oneMinusCos` =
    /// 1 − cos α and (e1, e2) a frame about the axis, both computed once per cone by the caller.
    V3<T> spiral(int k, int count, T oneMinusCos, const V3<T> &e1, const V3<T> &e2) const
    {
        const T golden = T(kPi) * (T(3) - std::sqrt(T(5)));
        const T r2 = (T(k) + T(0.5)) / T(count);
        const T phi = golden * T(k);
        const T omc = r2 * oneMinusCos;
        const T ct = T(1) - omc;
        const T st = std::sqrt(std::max(T(0), omc * (T(2) - omc)));
        return glm::normalize(ct * axis + st * (std::cos(phi) * e1 + std::sin(phi) * e2));
    }
    /// The length of the segment from p along the unit direction w of C to the light: the
    /// nearer intersection with a sphere light, +inf for a disc of directions.
    T reach(V3<T> w) const
    {
        switch (kind) {
        case ConeKind::Sphere:
            break;
        case ConeKind::Disc:
        case ConeKind::None:
            return std::numeric_limits<T>::infinity();
        }
        const T ct = glm::dot(w, axis);
        const V3<T> perp = w - ct * axis;
        const T st = std::sqrt(glm::dot(perp, perp));
        const T under = std::max(T(0), (radius - distance * st) * (radius + distance * st));
        return std::max(T(0), distance * ct - std::sqrt(under));
    }
    /// No segment from p into C is longer than this: d for a sphere (its nearer side), +inf.
    T maxReach() const
    {
        switch (kind) {
        case ConeKind::Sphere:
            return distance;
        case ConeKind::Disc:
        case ConeKind::None:
            break;
        }
        return std::numeric_limits<T>::infinity();
    }
    /// The plane (x − p)·axis = nearPlane() bounds the light: all of it lies at or beyond
    /// (d − R for a sphere; +inf for a light at infinity).
    T nearPlane() const
    {
        switch (kind) {
        case ConeKind::Sphere:
            return distance - radius;
        case ConeKind::Disc:
        case ConeKind::None:
            break;
        }
        return std::numeric_limits<T>::infinity();
    }
    /// Whether the half-space sign·(n·x − offset) ≥ 0, which holds p, holds all of the light:
    /// the sphere, or every direction of C (the angle of the axis to n at most π/2 − α).
    bool withinHalfSpace(const V3<T> &p, const V3<T> &n, T offset, T sign) const
    {
        switch (kind) {
        case ConeKind::Disc:
            return std::acos(std::clamp(sign * glm::dot(n, axis), T(-1), T(1))) <= T(0.5 * kPi) - discHalfAngle;
        case ConeKind::Sphere:
        case ConeKind::None:
            break;
        }
        const V3<T> c = p + distance * axis;
        return sign * (glm::dot(n, c) - offset) >= radius;
    }
    /// Whether a body within the sphere (c, r) has no point in common with the light.
    bool apartFrom(const V3<T> &c, T r) const
    {
        switch (kind) {
        case ConeKind::Sphere:
            return glm::length(centre - c) >= radius + r;
        case ConeKind::Disc:
        case ConeKind::None:
            break;
        }
        return true;
    }
};

/// What arrives at p from one light, its geometry in one place (CONTRACT §1 and §4):
///   l      unit vector from p towards the light's centre (−s at infinity; 0 for an ambient
///          light or a light at p)
///   d      |position − p| (+inf for a light at infinity, 0 for an ambient light)
///   fatt   attenuationFactor(attenuation, d) for a positional light, else 1
///   fspot  spotFactor(light, l)
///   inCone spotInside(light, l): −l within the spot's cone whatever its exponent
///   cone   the light's cone of directions seen from p
template<typename T>
struct IncidentLight
{
    bool ambient = false;  ///< no direction: the light adds k_a ⊙ I
    V3<T> l {T(0)};
    T d = T(0);
    T fatt = T(1);
    T fspot = T(1);
    bool inCone = true;
    LightCone<T> cone;
};

/// The incident light of `light` at p: the one place that derives l, d, f_att, f_spot and the
/// cone from the light's type (through LightT's geometry, set from core::lightTypes()).
template<typename T>
IncidentLight<T> incidentLight(const LightT<T> &light, V3<T> p)
{
    IncidentLight<T> e;
    if (light.ambient) {
        e.ambient = true;
        return e;
    }
    if (light.positional) {
        const V3<T> toLight = light.position - p;
        e.l = safeNormalize(toLight);
        e.d = safeLength(toLight);
        e.fatt = attenuationFactor(light.attenuation, e.d);
    } else {
        e.l = -light.s;
        e.d = std::numeric_limits<T>::infinity();
    }
    switch (light.cone) {
    case ConeKind::Sphere:
        if (e.d > light.radius) {
            e.cone.kind = ConeKind::Sphere;
            e.cone.radius = light.radius;
            e.cone.distance = e.d;
            e.cone.centre = light.position;
            e.cone.sinHalfAngle = light.radius > T(0) ? light.radius / e.d : T(0);
        }
        break;
    case ConeKind::Disc:
        e.cone.kind = ConeKind::Disc;
        e.cone.discHalfAngle = light.discHalfAngle;
        e.cone.sinHalfAngle = light.discSinHalf;
        e.cone.distance = e.d;
        break;
    case ConeKind::None:
        break;
    }
    e.cone.axis = e.l;
    e.fspot = spotFactor(light, e.l);
    e.inCone = spotInside(light, e.l);
    return e;
}

/// What one light contributes at point p with unit normal n (already flipped towards v) and
/// unit view vector v (v = 0, the eye at p, leaves the specular term undefined: it is 0):
///   ambient:  ka ⊙ I
///   others:   f_att · f_spot · ( kd ⊙ I · max(n·l, 0) + [n·l > 0] · ks ⊙ I · max(r·v, 0)^alpha )
/// with r = 2(n·l)n − l (Phong) or, for Blinn-Phong, max(n·h, 0)^alpha, h = normalize(l + v).
template<typename T>
Terms<T> shadeLight(const MaterialT<T> &m, const LightT<T> &light, V3<T> p, V3<T> n, V3<T> v,
                    Reflection reflection)
{
    Terms<T> t;
    const IncidentLight<T> in = incidentLight(light, p);
    if (in.ambient) {
        t.ambient = m.ka * light.I;
        return t;
    }
    const V3<T> l = in.l;
    const T fatt = in.fatt;
    const T fspot = in.fspot;
    const T nl = glm::dot(n, l);
    if (!(nl > T(0)) || fspot == T(0))
        return t;  // light behind the surface or outside the cone: no diffuse, no specular
    const T scale = fatt * fspot;
    if (!(scale > T(0)))
        return t;  // f_att underflowed: no light arrives (and 0 · (kd ⊙ I overflowed) is no NaN)
    t.diffuse = scale * (m.kd * light.I * nl);
    if (v == V3<T>(T(0)))
        return t;
    // 1 − cos of the specular angle: 1 − r·v (Phong) or 1 − n·h (Blinn-Phong), as a chord.
    T specC;
    if (reflection == Reflection::Phong) {
        const V3<T> r = T(2) * nl * n - l;
        specC = oneMinusCos(r, v);
    } else {
        const V3<T> h = safeNormalize(l + v);
        specC = h == V3<T>(T(0)) ? T(1) : oneMinusCos(n, h);
    }
    const T lobe = powCosine(specC, m.alpha);
    if (lobe > T(0))  // a zero lobe gives 0 even where ks ⊙ I overflowed to inf
        t.specular = scale * (m.ks * light.I * lobe);
    return t;
}

/// Two-sided lighting: the unit normal facing the viewer (−n when n·v < 0).
template<typename T>
V3<T> faceForward(V3<T> n, V3<T> v)
{
    return glm::dot(n, v) < T(0) ? -n : n;
}

/// The whole equation at p: Σ over enabled lights of shadeLight, with n made unit and
/// two-sided. n and v need not be unit on entry; zero vectors give ambient only.
template<typename T>
Terms<T> shade(const MaterialT<T> &m, const std::vector<LightT<T>> &lights, V3<T> p, V3<T> n, V3<T> v,
               Reflection reflection)
{
    v = safeNormalize(v);
    n = faceForward(safeNormalize(n), v);
    Terms<T> sum;
    for (const LightT<T> &light : lights) {
        const Terms<T> t = shadeLight(m, light, p, n, v, reflection);
        sum.ambient += t.ambient;
        sum.diffuse += t.diffuse;
        sum.specular += t.specular;
    }
    return sum;
}

template<typename T>
MaterialT<T> toEval(const Material &m)
{
    return {V3<T>(m.ka), V3<T>(m.kd), V3<T>(m.ks), T(m.shininess)};
}

template<typename T>
LightT<T> toEval(const Light &l)
{
    LightT<T> e;
    e.type = l.type;
    e.I = V3<T>(l.intensity);
    e.position = V3<T>(l.position);
    e.s = V3<T>(safeNormalize(l.direction));
    e.attenuation = V3<T>(l.attenuation);
    e.isCone = usesField(l.type, kFieldCone) && l.cutoffDeg < 180.0;
    const double cutoffDeg = std::clamp(l.cutoffDeg, 0.0, 180.0);
    const double theta = glm::radians(cutoffDeg);
    e.cosCutoff = T(std::cos(theta));
    e.coneWide = cutoffDeg > 90.0;
    e.coneChord2 =
        T(e.coneWide ? 4.0 * std::pow(std::cos(0.5 * theta), 2) : 4.0 * std::pow(std::sin(0.5 * theta), 2));
    e.exponent = T(l.exponent);
    e.positional = usesField(l.type, kFieldPosition);
    e.ambient = !e.positional && !usesField(l.type, kFieldDirection);
    e.cone = coneKindOf(l.type);
    switch (e.cone) {
    case ConeKind::Sphere:
        e.radius = T(std::max(0.0, l.radius));
        break;
    case ConeKind::Disc: {
        const double half = glm::radians(0.5 * std::clamp(l.angularDiameterDeg, 0.0, 90.0));
        e.discHalfAngle = T(half);
        e.discSinHalf = T(std::sin(half));
        break;
    }
    case ConeKind::None:
        break;
    }
    return e;
}

/// The enabled lights of a scene, ready for evaluation.
template<typename T>
std::vector<LightT<T>> enabledLights(const Scene &scene)
{
    std::vector<LightT<T>> out;
    for (const Light &l : scene.lights)
        if (l.enabled)
            out.push_back(toEval<T>(l));
    return out;
}

/// How the viewport's shadow maps look at a light whose cone is of this kind
/// (core::planShadowMap, docs/shadows.md "The GL side"): from a point of the light
/// (perspective or cube maps), along a direction of it (one orthographic map), or not at all.
enum class ShadowProjection { None, FromPoint, AlongDirection };
inline ShadowProjection shadowProjection(ConeKind kind)
{
    switch (kind) {
    case ConeKind::Sphere:
        return ShadowProjection::FromPoint;
    case ConeKind::Disc:
        return ShadowProjection::AlongDirection;
    case ConeKind::None:
        break;
    }
    return ShadowProjection::None;
}

/// The light's size as the viewport's soft shadows use it (shadowParamA.w of
/// shaders/shadows.glsl, the GLSL cone functions of phongshading.glsl): R of a sphere light,
/// tan(θ/2) of a disc of directions, 0 for a hard light.
inline double shadowSize(const Light &light)
{
    switch (coneKindOf(light.type)) {
    case ConeKind::Sphere:
        return light.radius > 0.0 ? light.radius : 0.0;
    case ConeKind::Disc:
        return light.angularDiameterDeg > 0.0
                   ? std::tan(0.5 * glm::radians(std::clamp(light.angularDiameterDeg, 0.0, 90.0)))
                   : 0.0;
    case ConeKind::None:
        break;
    }
    return 0.0;
}

/// The point (or direction) the map of a finite light is rendered from (core::planShadowMap)
/// for sample `sample` of `count` (sample < 0: the centre). Sphere lights: a point of the ball of radius R with
/// density ∝ 1/√(1 − (r/R)²), whose shadow along every direction is uniform on a disc of
/// radius R: along `towards` (unit) at r = R·√((k + ½)/N), φ = k·137.508°, lifted along it by
/// z = R·√(1 − (k + ½)/N)·cos(π·u_k), u_k the radical inverse of k in base 2. Sun: the
/// direction l_k within θ/2 of l, 1 − cos = (k + ½)/N · (1 − cos θ/2); returns the travel
/// direction −l_k.
inline glm::dvec3 lightSamplePoint(const Light &light, const glm::dvec3 &towards, int sample, int count)
{
    constexpr double kGoldenAngle = 2.399963229728653;  // π(3 − √5)
    switch (coneKindOf(light.type)) {
    case ConeKind::Sphere: {
        if (sample < 0 || count <= 0 || !(light.radius > 0.0))
            return light.position;
        // Points in the light's ball with density ∝ 1/√(1 − (r/R)²): every chord through
        // the ball at distance s from the centre integrates it to the same π, so the ball's
        // shadow along ANY direction is uniform on a disc of radius R — what each receiver
        // sees of the sphere (CONTRACT §4: the solid angle of its cone; the directions to a
        // uniform disc through the centre, up to O((R/d)²)). A disc facing the casters, as
        // before, is foreshortened by cos β for a receiver β off its axis: a smaller light
        // seen from there, a biased penumbra. Built as the disc's golden-angle spiral
        // (ρ² = (k + ½)/N, φ = k·137.5°: its projection along `towards` is exactly that
        // spiral) lifted by z = √(1 − ρ²)·cos(π·u_k), the arcsine law of the density along
        // the chord, u_k the base-2 radical inverse of k (stratified in z too).
        const glm::dvec3 w = safeUnit(towards, glm::dvec3(0.0, -1.0, 0.0));
        const glm::dvec3 u = anyPerpendicular(w);
        const glm::dvec3 v = glm::cross(w, u);
        const double rho2 = (double(sample) + 0.5) / double(count);
        const double r = light.radius * std::sqrt(rho2);
        const double phi = double(sample) * kGoldenAngle;
        double radicalInverse = 0.0;
        for (unsigned k = unsigned(sample), bit = 0; k != 0; k >>= 1, ++bit)
            if (k & 1u)
                radicalInverse += std::ldexp(1.0, -int(bit) - 1);
        const double uk = radicalInverse + 0.5 / double(count);
        const double z = light.radius * std::sqrt(std::max(0.0, 1.0 - rho2)) * std::cos(kPi * uk);
        return light.position + r * (std::cos(phi) * u + std::sin(phi) * v) + z * w;
    }
    case ConeKind::Disc:
    case ConeKind::None:
        break;
    }
    const glm::dvec3 s = safeUnit(light.direction, glm::dvec3(0.0, -1.0, 0.0));
    if (sample < 0 || count <= 0 || !(light.angularDiameterDeg > 0.0))
        return s;
    const glm::dvec3 l = -s;
    const double half = 0.5 * glm::radians(std::clamp(light.angularDiameterDeg, 0.0, 90.0));
    const double oneMinusCosHalf = 2.0 * std::sin(0.5 * half) * std::sin(0.5 * half);
    const double oneMinusCos = (double(sample) + 0.5) / double(count) * oneMinusCosHalf;
    const double cosT = 1.0 - oneMinusCos;
    const double sinT = std::sqrt(std::max(0.0, oneMinusCos * (2.0 - oneMinusCos)));
    const double phi = double(sample) * kGoldenAngle;
    const glm::dvec3 u = anyPerpendicular(l);
    const glm::dvec3 v = glm::cross(l, u);
    return -(cosT * l + sinT * (std::cos(phi) * u + std::sin(phi) * v));
}

/// Final pixel value of CONTRACT §1: clamp to [0, 1], NaN → 0.
inline double clamp01(double x)
{
    return x > 0.0 ? (x < 1.0 ? x : 1.0) : 0.0;
}
/// The sRGB transfer function (IEC 61966-2-1) for a value in [0, 1].
inline double srgbEncode(double x)
{
    return x <= 0.0031308 ? 12.92 * x : 1.055 * std::pow(x, 1.0 / 2.4) - 0.055;
}
/// Clamp then encode, per output.encoding.
inline double encodeChannel(double x, Encoding e)
{
    const double c = clamp01(x);
    return e == Encoding::Srgb ? srgbEncode(c) : c;
}
/// 8-bit output: floor(255·value + 0.5).
inline int quantize8(double value)
{
    return int(std::floor(255.0 * clamp01(value) + 0.5));
}

}  // namespace core
