// Issue 6, numerical stability at the extremes (core side). One test per row of the catalogue in
// docs/numerics.md. Each test asserts (1) the defined answer, computed by hand or from the
// formula in double, and (2) that the float evaluation agrees with the double one, in output
// units (each channel clamped to [0, 1]) within the tolerance stated in the test:
//   kTight = 1e-5  — the default: far below one 8-bit step (1/255 ≈ 3.9e-3);
//   kRepr  = 1e-7  — same formula in both precisions, only the inputs' float rounding differs;
//   1e-4           — α or spot exponent ≥ 1e4, where float's 24-bit mantissa starts to show.
// Sign decisions (n·l > 0, n·v < 0, inside the cone) are exact in both precisions only away
// from the boundary by more than float rounding (~6e-8 relative); the tests stay ≥ 1e-6 away
// and docs/numerics.md gives the measured limits. NaN and Inf are never acceptable.
#include "core/model/phongshading.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

namespace {

using core::Light;
using core::LightType;
using core::Reflection;
using D3 = glm::dvec3;

constexpr double kTight = 1e-5;
/// For results that are the same formula in both precisions: only the float rounding of the
/// inputs (0.3f − 0.3 = 1.2e-8) separates them.
constexpr double kRepr = 1e-7;

struct Scenario
{
    core::Material m;
    std::vector<Light> lights;
    D3 p {0.0};
    D3 n {0.0, 0.0, 1.0};
    D3 v {0.0, 0.0, 1.0};
    Reflection refl = Reflection::Phong;
};

template<typename T>
core::Terms<T> eval(const Scenario &s)
{
    std::vector<core::LightT<T>> lights;
    for (const Light &l : s.lights)
        lights.push_back(core::toEval<T>(l));
    return core::shade(core::toEval<T>(s.m), lights, core::V3<T>(s.p), core::V3<T>(s.n), core::V3<T>(s.v),
                       s.refl);
}

template<typename T>
bool allFinite(const core::Terms<T> &t)
{
    for (const core::V3<T> &c : {t.ambient, t.diffuse, t.specular})
        for (int i = 0; i < 3; ++i)
            if (!std::isfinite(c[i]))
                return false;
    return true;
}

struct Both
{
    core::Terms<double> d;
    core::Terms<float> f;
    /// max over channels of |clamp(float sum) − clamp(double sum)|
    double deviation() const
    {
        double dev = 0.0;
        const D3 sd = d.sum();
        const glm::vec3 sf = f.sum();
        for (int i = 0; i < 3; ++i)
            dev = std::max(dev, std::abs(core::clamp01(double(sf[i])) - core::clamp01(sd[i])));
        return dev;
    }
};

/// Evaluates in both precisions and asserts finiteness and agreement within tol.
Both run(const Scenario &s, double tol = kTight)
{
    Both b {eval<double>(s), eval<float>(s)};
    EXPECT_TRUE(allFinite(b.d)) << "double result not finite";
    EXPECT_TRUE(allFinite(b.f)) << "float result not finite";
    EXPECT_LE(b.deviation(), tol) << "float vs double";
    return b;
}

void expectNear(D3 got, D3 want, double tol)
{
    EXPECT_NEAR(got.x, want.x, tol);
    EXPECT_NEAR(got.y, want.y, tol);
    EXPECT_NEAR(got.z, want.z, tol);
}

core::Material mat(double alpha, D3 ka = D3(0.1), D3 kd = D3(0.6), D3 ks = D3(0.3))
{
    core::Material m;
    m.ka = ka;
    m.kd = kd;
    m.ks = ks;
    m.shininess = alpha;
    return m;
}

Light ambientLight(D3 I = D3(1.0))
{
    Light l;
    l.type = LightType::Ambient;
    l.intensity = I;
    return l;
}

Light directionalTowards(D3 towards, D3 I = D3(1.0))
{
    Light l;
    l.type = LightType::Directional;
    l.direction = -towards;
    l.intensity = I;
    return l;
}

Light pointAt(D3 position, D3 abc = D3(1, 0, 0), D3 I = D3(1.0))
{
    Light l;
    l.type = LightType::Point;
    l.position = position;
    l.attenuation = abc;
    l.intensity = I;
    return l;
}

Light spotAt(D3 position, D3 direction, double cutoffDeg, double exponent)
{
    Light l;
    l.type = LightType::Spot;
    l.position = position;
    l.direction = direction;
    l.cutoffDeg = cutoffDeg;
    l.exponent = exponent;
    return l;
}

/// Unit vector at angle `rad` from +z in the xz plane.
D3 atAngle(double rad)
{
    return {std::sin(rad), 0.0, std::cos(rad)};
}

/// Light at 45° (l = atAngle(π/4)) and an eye `offRad` away from the mirror direction r, in
/// the plane of incidence, so that r·v = cos(offRad) exactly in real arithmetic.
Scenario specularScenario(double alpha, double offRad)
{
    Scenario s;
    s.m = mat(alpha);
    s.lights = {directionalTowards(atAngle(std::numbers::pi / 4))};
    s.v = atAngle(-std::numbers::pi / 4 + offRad);
    return s;
}

// --- shininess α ---------------------------------------------------------------------------

TEST(Numerics, alphaZeroGivesFullSpecularEvenWhereReflectionPointsAway)
{
    // α = 0, 0^0 = 1: specular = ks ⊙ I = 0.3 for every v while n·l > 0, also where r·v < 0.
    for (double off : {0.0, 0.5, 1.2, 2.0}) {
        const Both b = run(specularScenario(0.0, off), kRepr);
        expectNear(b.d.specular, D3(0.3), 1e-15);
    }
}

TEST(Numerics, alphaTinyIsNearlyFlatButZeroWhereReflectionPointsAway)
{
    // α = 1e-6: (r·v)^α = exp(1e-6·ln cos θ) ≈ 1 − 1e-6·|ln cos θ|: at θ = 1 rad, cos = 0.5403,
    // ln = −0.6156, so 0.3·(1 − 6.2e-7). Where r·v ≤ 0, max(r·v, 0)^α = 0^α = 0 (α ≠ 0).
    const Both near = run(specularScenario(1e-6, 1.0));
    EXPECT_NEAR(near.d.specular.x, 0.3 * std::exp(1e-6 * std::log(std::cos(1.0))), 1e-15);
    EXPECT_GT(near.d.specular.x, 0.3 * (1.0 - 1e-6));
    const Both away = run(specularScenario(1e-6, 1.9));  // r·v = cos 1.9 = −0.32
    EXPECT_EQ(away.d.specular.x, 0.0);
}

TEST(Numerics, alphaThousandFollowsCosinePower)
{
    // α = 1e3: at the mirror, 0.3; at 0.01 rad off, cos(0.01)^1000 = exp(1000·ln(0.99995)) =
    // exp(−0.0500004) = 0.951229, specular 0.285369. Float within kTight (measured 1.4e-6).
    const Both mirror = run(specularScenario(1e3, 0.0), kTight);
    EXPECT_NEAR(mirror.d.specular.x, 0.3, 1e-12);
    const Both off = run(specularScenario(1e3, 0.01), kTight);
    EXPECT_NEAR(off.d.specular.x, 0.3 * std::pow(std::cos(0.01), 1000.0), 1e-12);
    EXPECT_NEAR(off.d.specular.x, 0.285369, 1e-6);
}

TEST(Numerics, alphaTenThousandAgreesInFloat)
{
    // α = 1e4, 0.01 rad off the mirror: cos(0.01)^1e4 = exp(−0.500004) = 0.606526 → 0.181958.
    // Float within 1e-4 (measured 4.5e-6; a plain dot product would give ~1e-3).
    const Both mirror = run(specularScenario(1e4, 0.0), 1e-4);
    EXPECT_NEAR(mirror.d.specular.x, 0.3, 1e-12);
    for (double off : {0.003, 0.01, 0.02}) {
        const Both b = run(specularScenario(1e4, off), 1e-4);
        EXPECT_NEAR(b.d.specular.x, 0.3 * std::pow(std::cos(off), 1e4), 1e-10);
    }
}

TEST(Numerics, alphaMillionFollowsTheLobeInFloat)
{
    // α = 1e6: the lobe is ~1e-3 rad wide. A float dot product r·v has a rounding error of
    // ~1e-7 near 1, which α turns into ~0.1 of the lobe; computing 1 − r·v as |r − v|²/2
    // (oneMinusCos) and the power through log1p (powCosine) keeps float within 1e-4
    // (phong-numerics measures 4e-5 over the whole lobe, generic orientation).
    // Hand values: 0.3·exp(1e6·ln cos θ) ≈ 0.3·exp(−5e5·θ²): θ = 1e-3 → 0.3·e^−0.5 = 0.181959.
    const Both mirror = run(specularScenario(1e6, 0.0), 1e-4);
    EXPECT_NEAR(mirror.d.specular.x, 0.3, 1e-9);
    EXPECT_NEAR(mirror.f.specular.x, 0.3f, 1e-6f);
    for (double off : {1e-4, 5e-4, 1e-3, 2e-3}) {
        const Both b = run(specularScenario(1e6, off), 1e-4);
        EXPECT_NEAR(b.d.specular.x, 0.3 * std::exp(1e6 * std::log(std::cos(off))), 1e-9) << off;
        EXPECT_LE(b.f.specular.x, 0.3f * (1.0f + 1e-6f));
    }
    EXPECT_NEAR(run(specularScenario(1e6, 1e-3), 1e-4).d.specular.x, 0.181959, 1e-6);
    // Far outside the lobe (0.01 rad: exp(−50) ≈ 2e-22) both give 0.
    EXPECT_LT(run(specularScenario(1e6, 0.01), kTight).d.specular.x, 1e-20);
}

// --- coefficients and intensity ------------------------------------------------------------

TEST(Numerics, zeroCoefficientsGiveBlack)
{
    Scenario s = specularScenario(32.0, 0.0);
    s.m = mat(32.0, D3(0.0), D3(0.0), D3(0.0));
    s.lights.push_back(ambientLight());
    const Both b = run(s, kRepr);
    EXPECT_EQ(b.d.sum(), D3(0.0));
}

TEST(Numerics, coefficientsAboveOneSaturateAfterClamp)
{
    // kd = 3 at l = n: diffuse 3 (not clamped in the terms); clamped output 1 in both precisions.
    Scenario s;
    s.m = mat(32.0, D3(0.0), D3(3.0), D3(2.0));
    s.lights = {directionalTowards(D3(0, 0, 1))};
    const Both b = run(s, kRepr);
    expectNear(b.d.diffuse, D3(3.0), 1e-12);
    expectNear(b.d.specular, D3(2.0), 1e-12);  // v = r = n
    EXPECT_EQ(core::clamp01(b.d.sum().x), 1.0);
}

TEST(Numerics, zeroIntensityContributesNothing)
{
    Scenario s = specularScenario(8.0, 0.1);
    s.lights[0].intensity = D3(0.0);
    s.lights.push_back(ambientLight(D3(0.0)));
    const Both b = run(s, kRepr);
    EXPECT_EQ(b.d.sum(), D3(0.0));
}

TEST(Numerics, hugeIntensityStaysFiniteAndSaturates)
{
    // I = 1e6: diffuse = 0.6·1e6·cos45° = 424264.07; specular at 0.1 rad: 0.3e6·cos(0.1)^8.
    Scenario s = specularScenario(8.0, 0.1);
    s.lights[0].intensity = D3(1e6, 1e6, 0.0);
    const Both b = run(s, kRepr);
    EXPECT_NEAR(b.d.diffuse.x, 0.6e6 * std::cos(std::numbers::pi / 4), 1e-6);
    EXPECT_NEAR(b.d.specular.x, 0.3e6 * std::pow(std::cos(0.1), 8.0), 1e-6);
    EXPECT_EQ(core::clamp01(b.d.sum().x), 1.0);
    EXPECT_EQ(b.d.sum().z, 0.0);
}

// --- attenuation ---------------------------------------------------------------------------

TEST(Numerics, tinyAttenuationDenominatorIsCappedAt1e12)
{
    // f_att = min(1/(a + b·d + c·d²), 1e12): a = 1e-6 → 1e6; a = 1e-20 → 1e12 (cap);
    // a = 0, c = 1e-30, d = 1 → 1e30 → cap. Finite, clamped output 1.
    EXPECT_DOUBLE_EQ(core::attenuationFactor(D3(1e-6, 0, 0), 1.0), 1e6);
    EXPECT_EQ(core::attenuationFactor(D3(1e-20, 0, 0), 1.0), 1e12);
    EXPECT_EQ(core::attenuationFactor(D3(0, 0, 1e-30), 1.0), 1e12);
    EXPECT_EQ(core::attenuationFactor<float>(glm::vec3(1e-20f, 0, 0), 1.0f), 1e12f);
    for (D3 abc : {D3(1e-6, 0, 0), D3(1e-20, 0, 0), D3(0, 1e-30, 0), D3(0, 0, 1e-30)}) {
        Scenario s;
        s.lights = {pointAt(D3(0, 0, 1), abc)};
        const Both b = run(s, kRepr);
        EXPECT_EQ(core::clamp01(b.d.sum().x), 1.0);
    }
}

TEST(Numerics, lightOnTheSurfaceIsFiniteAndLightAtThePointGivesAmbientOnly)
{
    // Light 1e-30 above p: l = n (safeNormalize scales before squaring, 1e-60 would underflow
    // float), d = 1e-30. [1,0,0] → f_att = 1 → diffuse kd = 0.6; [0,0,1] → 1/1e-60 → cap 1e12.
    Scenario s;
    s.m = mat(16.0);
    s.lights = {pointAt(D3(0, 0, 1e-30))};
    const Both near = run(s);
    expectNear(near.d.diffuse, D3(0.6), 1e-12);
    expectNear(D3(near.f.diffuse), D3(0.6), 1e-6);
    s.lights = {pointAt(D3(0, 0, 1e-30), D3(0, 0, 1))};
    const Both capped = run(s);
    EXPECT_DOUBLE_EQ(capped.d.diffuse.x, 0.6e12);
    // A light on the surface but beside p (1e-30 along x): n·l = 0 → no direct light.
    s.lights = {pointAt(D3(1e-30, 0, 0))};
    EXPECT_EQ(run(s).d.diffuse, D3(0.0));
    // Exactly at p: l = normalize(0) is undefined → l = 0 → direct terms 0, ambient only.
    s.lights = {ambientLight(), pointAt(D3(0.0), D3(0, 0, 1))};
    s.p = D3(0.25, -0.5, 2.0);
    s.lights[1].position = s.p;
    const Both at = run(s, kRepr);
    EXPECT_EQ(at.d.diffuse, D3(0.0));
    EXPECT_EQ(at.d.specular, D3(0.0));
    expectNear(at.d.ambient, D3(0.1), 1e-15);
}

TEST(Numerics, distanceHugeInFloatAndDouble)
{
    // d = 1e20: d² = 1e40 overflows float (max 3.4e38). [1,0,0]: f_att = 1 and the light acts
    // like a directional one, l = n → diffuse 0.6; [0,0,1]: f_att = 1e-40 in double, 0 in float
    // (c·d·d → inf → 1/inf): both black after clamp. [0,1,0]: 1e-20.
    Scenario s;
    s.p = D3(0.5, -0.25, 0.0);
    s.lights = {pointAt(D3(0.5, -0.25, 1e20))};
    const Both unatt = run(s);
    expectNear(unatt.d.diffuse, D3(0.6), 1e-12);
    s.lights = {pointAt(D3(0.5, -0.25, 1e20), D3(0, 0, 1))};
    const Both quad = run(s);
    EXPECT_NEAR(quad.d.diffuse.x, 0.6e-40, 1e-52);
    EXPECT_EQ(quad.f.diffuse.x, 0.0f);
    s.lights = {pointAt(D3(0.5, -0.25, 1e20), D3(0, 1, 0))};
    EXPECT_NEAR(run(s).d.diffuse.x, 0.6e-20, 1e-32);
    // The mechanisms themselves: no overflow of the squares in safeLength / safeNormalize.
    const glm::vec3 big(1e20f, 1e20f, 1e20f);
    EXPECT_FLOAT_EQ(core::safeLength(big), 1.7320508e20f);
    EXPECT_FALSE(std::isfinite(glm::length(big)));  // what the guard avoids
    const glm::vec3 u = core::safeNormalize(glm::vec3(3e38f, 3e38f, 0.0f));
    EXPECT_FLOAT_EQ(u.x, 0.70710677f);
    EXPECT_FLOAT_EQ(u.y, 0.70710677f);
    EXPECT_EQ(core::attenuationFactor<float>(glm::vec3(0, 0, 1), 1e20f), 0.0f);
    EXPECT_EQ(core::attenuationFactor<float>(glm::vec3(1, 0, 0), std::numeric_limits<float>::infinity()),
              1.0f);
    EXPECT_EQ(core::attenuationFactor<float>(glm::vec3(1, 1, 0), std::numeric_limits<float>::infinity()),
              0.0f);
}

// --- spot cone -----------------------------------------------------------------------------

/// Spot at (0, 0, 1) pointing down; p on the plane z = 0 at angle `gammaRad` from the axis.
Scenario spotScenario(double cutoffDeg, double exponent, double gammaRad)
{
    Scenario s;
    s.m = mat(32.0, D3(0.0), D3(0.6), D3(0.0));
    s.lights = {spotAt(D3(0, 0, 1), D3(0, 0, -1), cutoffDeg, exponent)};
    s.p = D3(std::tan(gammaRad), 0.0, 0.0);
    return s;
}

/// The diffuse expected by hand for spotScenario: n·l = cos γ, f_att = 1, f_spot = cos^e γ or 0.
double spotDiffuse(double exponent, double gammaRad, bool inside)
{
    return inside ? 0.6 * std::cos(gammaRad) * std::pow(std::cos(gammaRad), exponent) : 0.0;
}

TEST(Numerics, spotCutoffZeroLightsOnlyTheExactAxis)
{
    // cos 0 = 1: lit only where γ = 0 exactly (p under the light): diffuse 0.6. At γ = 1e-7 rad
    // (p.x = 1e-7) both precisions give 0: the chord |u − s|² = γ² = 1e-14 > 0.
    expectNear(run(spotScenario(0.0, 1.0, 0.0), kRepr).d.diffuse, D3(0.6), 1e-15);
    EXPECT_EQ(run(spotScenario(0.0, 1.0, 1e-7), kRepr).d.diffuse, D3(0.0));
    EXPECT_EQ(run(spotScenario(0.0, 1.0, 1e-3), kRepr).d.diffuse, D3(0.0));
}

TEST(Numerics, spotCutoffTenThousandthDegreeIsResolvedInFloat)
{
    // 1e-4° = 1.745e-6 rad; cos of it rounds to 1 in float, so a cosine comparison would light
    // a ~3.5e-4 rad cone in float. The chord test (4 sin²(θ/2) = 3.05e-12) resolves it: lit at
    // γ = 1e-6 rad, dark at γ = 3e-6 rad, in both precisions (tolerance 0: the same decision).
    const double cutoffRad = 1e-4 * std::numbers::pi / 180.0;
    for (double g : {0.0, 1e-6, 1.7e-6}) {
        const Both b = run(spotScenario(1e-4, 0.0, g), kTight);
        EXPECT_NEAR(b.d.diffuse.x, spotDiffuse(0.0, g, true), 1e-12) << g;
        EXPECT_GT(b.f.diffuse.x, 0.59f) << g;
    }
    for (double g : {1.8e-6, 3e-6, 1e-5, 1e-4}) {
        ASSERT_GT(g, cutoffRad);
        const Both b = run(spotScenario(1e-4, 0.0, g), kRepr);
        EXPECT_EQ(b.d.diffuse.x, 0.0) << g;
        EXPECT_EQ(b.f.diffuse.x, 0.0f) << g;
    }
}

TEST(Numerics, spotCutoffNinetyLightsTheHalfSpaceInFront)
{
    // Spot at the origin pointing along +x, p on the unit circle in the xz plane at angle γ
    // from +x, normal facing the light (n = −p): n·l = 1, f_spot = 1 (exponent 0) inside.
    for (double gDeg : {0.0, 45.0, 89.9, 90.1, 135.0, 180.0}) {
        const double g = gDeg * std::numbers::pi / 180.0;
        Scenario s;
        s.m = mat(32.0, D3(0.0), D3(0.6), D3(0.0));
        s.lights = {spotAt(D3(0.0), D3(1, 0, 0), 90.0, 0.0)};
        s.p = D3(std::cos(g), 0.0, std::sin(g));
        s.n = -s.p;
        s.v = s.n;
        const Both b = run(s, kTight);
        EXPECT_NEAR(b.d.diffuse.x, gDeg < 90.0 ? 0.6 : 0.0, 1e-12) << gDeg;
    }
}

TEST(Numerics, spotCutoffBeyondNinetyAndNear180)
{
    // cutoff 120°, exponent 0: inside up to γ = 120° (f = 0^0 = 1 even beyond 90°), dark beyond.
    // cutoff 179.9°: everything except a 0.1° cone straight behind the spot is lit.
    for (auto [cutoff, gDeg, inside] : {std::tuple {120.0, 100.0, true},
                                        {120.0, 119.9, true},
                                        {120.0, 120.1, false},
                                        {179.9, 179.0, true},
                                        {179.9, 179.95, false},
                                        {179.9, 180.0, false}}) {
        const double g = gDeg * std::numbers::pi / 180.0;
        Scenario s;
        s.m = mat(32.0, D3(0.0), D3(0.6), D3(0.0));
        s.lights = {spotAt(D3(0.0), D3(1, 0, 0), cutoff, 0.0)};
        s.p = D3(std::cos(g), 0.0, std::sin(g));
        s.n = -s.p;
        s.v = s.n;
        const Both b = run(s, kTight);
        EXPECT_NEAR(b.d.diffuse.x, inside ? 0.6 : 0.0, 1e-12) << cutoff << " " << gDeg;
    }
}

TEST(Numerics, spotCutoff180IsAPointLightEvenStraightBehind)
{
    // cutoff 180°: f_spot = 1 for every direction, including γ = 180° exactly.
    Scenario s;
    s.m = mat(32.0, D3(0.0), D3(0.6), D3(0.0));
    s.lights = {spotAt(D3(0.0), D3(1, 0, 0), 180.0, 50.0)};
    s.p = D3(-2.0, 0.0, 0.0);
    s.n = D3(1, 0, 0);
    s.v = s.n;
    const Both b = run(s, kTight);
    EXPECT_NEAR(b.d.diffuse.x, 0.6, 1e-15);
}

TEST(Numerics, spotExponentZeroIsEvenAndTenThousandIsANarrowLobe)
{
    // exponent 0: f_spot = 1 across a 30° cone. exponent 1e4 at γ = 0.01 rad:
    // cos(0.01)^1e4 = exp(−0.500004) = 0.606526; diffuse = 0.6·cos γ·that. Float within 1e-4:
    // the power sees 1 − cosγ as the chord |u − s|²/2 (phong-numerics: < 1/255 up to 1.8e10).
    for (double g : {0.0, 0.2, 0.5})
        EXPECT_NEAR(run(spotScenario(30.0, 0.0, g)).d.diffuse.x, 0.6 * std::cos(g), 1e-12);
    for (double g : {0.0, 0.003, 0.01, 0.03}) {
        const Both b = run(spotScenario(30.0, 1e4, g), 1e-4);
        EXPECT_NEAR(b.d.diffuse.x, spotDiffuse(1e4, g, true), 1e-10) << g;
    }
    EXPECT_NEAR(run(spotScenario(30.0, 1e4, 0.01), 1e-4).d.diffuse.x, 0.6 * 0.99995 * 0.606526, 1e-6);
}

// --- degenerate vectors --------------------------------------------------------------------

TEST(Numerics, zeroLengthNormalGivesAmbientOnly)
{
    // n = 0: normalize(0) undefined → n = 0 → n·l = 0 → no direct light; ambient ka ⊙ I stays.
    Scenario s = specularScenario(0.0, 0.0);
    s.lights.push_back(ambientLight());
    s.lights.push_back(pointAt(D3(0, 0, 1)));
    s.n = D3(0.0);
    const Both b = run(s, kRepr);
    EXPECT_EQ(b.d.diffuse, D3(0.0));
    EXPECT_EQ(b.d.specular, D3(0.0));
    expectNear(b.d.ambient, D3(0.1), 1e-15);
}

TEST(Numerics, zeroViewVectorGivesNoSpecularButKeepsDiffuse)
{
    // v = 0 (eye at p): the specular term needs v and is 0 — also for α = 0 and Blinn-Phong;
    // diffuse (no v in it) stays kd·(n·l) = 0.6·cos45°, and n is not flipped.
    for (Reflection refl : {Reflection::Phong, Reflection::BlinnPhong})
        for (double alpha : {0.0, 1.0, 100.0}) {
            Scenario s = specularScenario(alpha, 0.0);
            s.v = D3(0.0);
            s.refl = refl;
            const Both b = run(s, kTight);
            EXPECT_EQ(b.d.specular, D3(0.0));
            EXPECT_EQ(b.f.specular, glm::vec3(0.0f));
            EXPECT_NEAR(b.d.diffuse.x, 0.6 * std::cos(std::numbers::pi / 4), 1e-12);
        }
}

TEST(Numerics, zeroDirectionLightsContributeNothingUnlessSpotIsAPointLight)
{
    // Directional with direction 0: l = 0 → n·l = 0 → nothing. A cone spot with direction 0 has
    // no axis → f_spot = 0. A 180° spot ignores its direction: point light, diffuse 0.6.
    Scenario s;
    Light dir = directionalTowards(D3(0.0));
    s.lights = {dir};
    EXPECT_EQ(run(s, kRepr).d.sum(), D3(0.0));
    for (double exponent : {0.0, 2.0}) {
        s.lights = {spotAt(D3(0, 0, 1), D3(0.0), 120.0, exponent)};
        EXPECT_EQ(run(s, kRepr).d.sum(), D3(0.0)) << exponent;
    }
    s.m = mat(32.0, D3(0.0), D3(0.6), D3(0.0));
    s.lights = {spotAt(D3(0, 0, 1), D3(0.0), 180.0, 2.0)};
    expectNear(run(s, kRepr).d.diffuse, D3(0.6), 1e-15);
    EXPECT_EQ(core::safeNormalize(glm::vec3(0.0f)), glm::vec3(0.0f));
    EXPECT_EQ(core::safeNormalize(D3(std::numeric_limits<double>::quiet_NaN(), 0, 0)), D3(0.0));
    EXPECT_EQ(core::safeLength(D3(0.0)), 0.0);
}

// --- grazing angles ------------------------------------------------------------------------

TEST(Numerics, grazingLightGivesVanishingDiffuseAndNoNan)
{
    // l at 1e-6 rad above the tangent plane: n·l = sin 1e-6 ≈ 1e-6: diffuse 6e-7; with v = n,
    // r·v = 2(n·l)² − ... = n·l·... ≈ 1e-6, (1e-6)^16 = 1e-96 → specular ≈ 0. Exactly in the
    // plane (n·l = 0) and 1e-6 below: nothing, [n·l > 0] = 0 even for α = 0.
    const double pi2 = std::numbers::pi / 2;
    Scenario s;
    s.m = mat(16.0);
    s.lights = {directionalTowards(atAngle(pi2 - 1e-6))};
    const Both above = run(s);
    EXPECT_NEAR(above.d.diffuse.x, 0.6 * std::sin(1e-6), 1e-15);
    EXPECT_LT(above.d.specular.x, 1e-90);
    s.m = mat(0.0);
    s.lights = {directionalTowards(D3(1, 0, 0))};
    EXPECT_EQ(run(s, kRepr).d.sum(), D3(0.0));
    s.lights = {directionalTowards(atAngle(pi2 + 1e-6))};
    EXPECT_EQ(run(s, kRepr).d.sum(), D3(0.0));
}

TEST(Numerics, grazingViewPicksTheSideBySignOfNormalDotView)
{
    // The light is above (+z). v 1e-6 rad above the tangent plane: n·v > 0, not flipped, lit:
    // diffuse 0.6. v exactly in the plane (n·v = 0): not flipped (the flip needs n·v < 0), lit.
    // v 1e-6 rad below: n flips to −z, the light is then behind → ambient only. Float agrees
    // once |n·v| is above float rounding (~1e-7): these use 1e-6.
    const double pi2 = std::numbers::pi / 2;
    Scenario s;
    s.m = mat(16.0);
    s.lights = {ambientLight(), directionalTowards(D3(0, 0, 1))};
    for (auto [angle, lit] : {std::pair {pi2 - 1e-6, true}, {pi2 + 1e-6, false}}) {
        s.v = atAngle(angle);
        const Both b = run(s, kTight);
        EXPECT_NEAR(b.d.diffuse.x, lit ? 0.6 : 0.0, 1e-12) << angle;
        expectNear(b.d.ambient, D3(0.1), 1e-15);
    }
    s.v = D3(1, 0, 0);
    EXPECT_NEAR(run(s, kTight).d.diffuse.x, 0.6, 1e-12);
}

TEST(Numerics, lightBehindGivesAmbientOnlyForEveryLightType)
{
    Scenario s;
    s.m = mat(0.0);
    s.lights = {ambientLight(D3(0.5)), directionalTowards(glm::normalize(D3(0.3, 0.1, -1))),
                pointAt(D3(0.2, 0.2, -1e-3)), spotAt(D3(0, 0, -1), D3(0, 0, 1), 30.0, 0.0)};
    for (Reflection refl : {Reflection::Phong, Reflection::BlinnPhong}) {
        s.refl = refl;
        const Both b = run(s, kRepr);
        EXPECT_EQ(b.d.diffuse, D3(0.0));
        EXPECT_EQ(b.d.specular, D3(0.0));
        expectNear(b.d.ambient, D3(0.05), 1e-15);
    }
}

// --- no NaN / Inf anywhere -----------------------------------------------------------------

TEST(Numerics, noNanOrInfOverTheGridOfExtremes)
{
    // Every combination of the catalogue's extreme values, both reflection models, both
    // precisions: all terms finite and ≥ 0, and the clamped output in [0, 1].
    const double alphas[] = {0.0, 1e-6, 1.0, 1e3, 1e6};
    const double intens[] = {0.0, 1e-6, 1.0, 1e6};
    const D3 atts[] = {D3(1, 0, 0), D3(0, 0, 1), D3(1e-20, 0, 0), D3(0, 1e-30, 1e-30)};
    const double dists[] = {0.0, 1e-30, 1e-6, 1.0, 1e6, 1e20};
    const double cutoffs[] = {0.0, 1e-4, 90.0, 120.0, 180.0};
    const double exps[] = {0.0, 1e4};
    const D3 normals[] = {D3(0, 0, 1), D3(0.0), atAngle(std::numbers::pi / 2 - 1e-7)};
    const D3 views[] = {D3(0, 0, 1), D3(0.0), atAngle(-std::numbers::pi / 2 + 1e-7), D3(1, 0, 0)};
    int cases = 0;
    for (double a : alphas)
        for (double I : intens)
            for (const D3 &att : atts)
                for (double d : dists)
                    for (double cut : cutoffs)
                        for (double e : exps)
                            for (const D3 &n : normals)
                                for (const D3 &v : views) {
                                    Scenario s;
                                    s.m = mat(a, D3(0.1), D3(0.6), D3(2.0));
                                    const D3 lightPos = glm::normalize(D3(0.3, 0.2, 1.0)) * d;
                                    Light sp = spotAt(lightPos, -lightPos + D3(0, 0, 1e-9), cut, e);
                                    sp.attenuation = att;
                                    sp.intensity = D3(I);
                                    s.lights = {ambientLight(D3(I)), pointAt(lightPos, att, D3(I)), sp,
                                                directionalTowards(atAngle(1.5), D3(I))};
                                    s.n = n;
                                    s.v = v;
                                    s.refl = (cases & 1) ? Reflection::BlinnPhong : Reflection::Phong;
                                    const auto td = eval<double>(s);
                                    const auto tf = eval<float>(s);
                                    ASSERT_TRUE(allFinite(td)) << cases;
                                    ASSERT_TRUE(allFinite(tf)) << cases;
                                    for (int i = 0; i < 3; ++i) {
                                        ASSERT_GE(td.sum()[i], 0.0);
                                        ASSERT_GE(tf.sum()[i], 0.0f);
                                    }
                                    ++cases;
                                }
    EXPECT_EQ(cases, 5 * 4 * 4 * 6 * 5 * 2 * 3 * 4);
}

}  // namespace
