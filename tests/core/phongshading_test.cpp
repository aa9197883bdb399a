// Each term of CONTRACT §1 against values worked out by hand from the formulas. The arithmetic
// is in the comments; the configurations are chosen so that every vector is exact or nearly so.
// Geometry used throughout: surface point p = 0, normal n = +z, eye above (v = +z) unless stated.
#include "core/model/phongshading.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace {

using core::LightType;
using core::Reflection;
using D3 = glm::dvec3;

constexpr double kTol = 1e-12;
const double kDeg = std::numbers::pi / 180.0;

core::MaterialT<double> material(double alpha = 2.0)
{
    // ka = (0.1, 0.2, 0.3), kd = (0.6, 0.5, 0.4), ks = (0.5, 0.5, 0.5)
    return {D3(0.1, 0.2, 0.3), D3(0.6, 0.5, 0.4), D3(0.5), alpha};
}

core::LightT<double> ambient(D3 I)
{
    core::Light l;
    l.type = LightType::Ambient;
    l.intensity = I;
    return core::toEval<double>(l);
}

/// A directional light shining so that the unit vector towards it is `towards`.
core::LightT<double> directionalTowards(D3 towards, D3 I = D3(1.0))
{
    core::Light l;
    l.type = LightType::Directional;
    l.direction = -towards;
    l.intensity = I;
    return core::toEval<double>(l);
}

core::LightT<double> point(D3 position, D3 abc = D3(1, 0, 0), D3 I = D3(1.0))
{
    core::Light l;
    l.type = LightType::Point;
    l.position = position;
    l.attenuation = abc;
    l.intensity = I;
    return core::toEval<double>(l);
}

core::LightT<double> spot(D3 position, D3 direction, double cutoffDeg, double exponent)
{
    core::Light l;
    l.type = LightType::Spot;
    l.position = position;
    l.direction = direction;
    l.cutoffDeg = cutoffDeg;
    l.exponent = exponent;
    return core::toEval<double>(l);
}

/// The unit vector at angle `deg` from +z, in the xz plane, on the +x side.
D3 atAngle(double deg)
{
    return {std::sin(deg * kDeg), 0.0, std::cos(deg * kDeg)};
}

core::Terms<double> shadeOne(const core::MaterialT<double> &m, const core::LightT<double> &light,
                             D3 v = D3(0, 0, 1), D3 n = D3(0, 0, 1), Reflection refl = Reflection::Phong,
                             D3 p = D3(0.0))
{
    return core::shade(m, std::vector<core::LightT<double>> {light}, p, n, v, refl);
}

void expectNear(D3 got, D3 want, double tol = kTol)
{
    EXPECT_NEAR(got.x, want.x, tol);
    EXPECT_NEAR(got.y, want.y, tol);
    EXPECT_NEAR(got.z, want.z, tol);
}

// --- ambient -------------------------------------------------------------------------------

TEST(PhongShading, ambientIsKaTimesIntensityPerChannel)
{
    // ka ⊙ I = (0.1·0.5, 0.2·1, 0.3·2) = (0.05, 0.2, 0.6); no diffuse, no specular.
    const auto t = shadeOne(material(), ambient(D3(0.5, 1.0, 2.0)));
    expectNear(t.ambient, D3(0.05, 0.2, 0.6));
    expectNear(t.diffuse, D3(0.0));
    expectNear(t.specular, D3(0.0));
}

TEST(PhongShading, ambientDoesNotDependOnNormalOrView)
{
    const auto a = shadeOne(material(), ambient(D3(1.0)), D3(1, 0, 0), D3(0, 1, 0));
    expectNear(a.ambient, D3(0.1, 0.2, 0.3));
}

// --- diffuse: Lambert's cosine -------------------------------------------------------------

TEST(PhongShading, diffuseAtZeroDegreesIsKdTimesIntensity)
{
    // l = n: max(n·l, 0) = 1, diffuse = kd ⊙ I = (0.6, 0.5, 0.4)
    const auto t = shadeOne(material(), directionalTowards(atAngle(0.0)));
    expectNear(t.diffuse, D3(0.6, 0.5, 0.4));
}

TEST(PhongShading, diffuseAtSixtyDegreesIsHalf)
{
    // n·l = cos 60° = 0.5: diffuse = 0.5 · (0.6, 0.5, 0.4) = (0.3, 0.25, 0.2)
    const auto t = shadeOne(material(), directionalTowards(atAngle(60.0)));
    expectNear(t.diffuse, D3(0.3, 0.25, 0.2));
}

TEST(PhongShading, diffuseAndSpecularVanishAtNinetyDegrees)
{
    // l = (1, 0, 0): n·l = 0, so max(n·l, 0) = 0 and [n·l > 0] = 0 — even with α = 0.
    core::LightT<double> light = directionalTowards(D3(1, 0, 0));
    const auto t = shadeOne(material(0.0), light);
    expectNear(t.diffuse, D3(0.0));
    expectNear(t.specular, D3(0.0));
}

TEST(PhongShading, diffuseFollowsIntensityPerChannel)
{
    // I = (1, 2, 0.5) at 60°: 0.5 · (0.6·1, 0.5·2, 0.4·0.5) = (0.3, 0.5, 0.1)
    const auto t = shadeOne(material(), directionalTowards(atAngle(60.0), D3(1.0, 2.0, 0.5)));
    expectNear(t.diffuse, D3(0.3, 0.5, 0.1));
}

// --- specular: Phong and Blinn-Phong -------------------------------------------------------

TEST(PhongShading, phongSpecularAtMirrorDirectionIsKsTimesIntensity)
{
    // l at 60°: r = 2(n·l)n − l = 2·0.5·(0,0,1) − (sin60, 0, 0.5) = (−sin60, 0, 0.5).
    // v = r: r·v = 1, 1^α = 1 for any α: specular = ks ⊙ I = 0.5.
    const D3 r(-std::sin(60.0 * kDeg), 0.0, 0.5);
    for (double alpha : {1.0, 10.0, 128.0}) {
        const auto t = shadeOne(material(alpha), directionalTowards(atAngle(60.0)), r);
        expectNear(t.specular, D3(0.5), 1e-12);
    }
}

TEST(PhongShading, phongSpecularOffMirrorIsCosinePowered)
{
    // l at 60°, v = n = +z: r·v = 0.5 (r = (−sin60, 0, 0.5)).
    // α = 2: 0.5² = 0.25, specular = 0.5·0.25 = 0.125;  α = 10: 0.5·0.5^10 = 0.5/1024 = 4.8828125e-4
    expectNear(shadeOne(material(2.0), directionalTowards(atAngle(60.0))).specular, D3(0.125));
    expectNear(shadeOne(material(10.0), directionalTowards(atAngle(60.0))).specular, D3(4.8828125e-4));
}

TEST(PhongShading, blinnPhongUsesHalfVector)
{
    // l at 60°, v = +z: l + v = (sin60, 0, 1.5), |l + v|² = 0.75 + 2.25 = 3, so
    // h = (sin60, 0, 1.5)/√3 = (0.5, 0, √3/2) = atAngle(30°); n·h = cos 30° = √3/2.
    // α = 2: (n·h)² = 0.75, specular = 0.5·0.75 = 0.375.
    const auto t = shadeOne(material(2.0), directionalTowards(atAngle(60.0)), D3(0, 0, 1), D3(0, 0, 1),
                            Reflection::BlinnPhong);
    expectNear(t.specular, D3(0.375));
    // Diffuse is the same for both reflection models: 0.5·kd.
    expectNear(t.diffuse, D3(0.3, 0.25, 0.2));
}

TEST(PhongShading, phongAndBlinnPhongAgreeAtTheMirrorConfiguration)
{
    // v = r: h = normalize(l + r) = n (since l + r = 2(n·l)n), so n·h = r·v = 1 and both
    // specular terms are ks ⊙ I, for every incidence angle and α.
    for (double deg : {0.0, 15.0, 45.0, 80.0}) {
        const D3 l = atAngle(deg);
        const D3 r = 2.0 * l.z * D3(0, 0, 1) - l;
        for (double alpha : {0.5, 8.0, 200.0}) {
            const auto phong = shadeOne(material(alpha), directionalTowards(l), r);
            const auto blinn =
                shadeOne(material(alpha), directionalTowards(l), r, D3(0, 0, 1), Reflection::BlinnPhong);
            expectNear(phong.specular, D3(0.5), 1e-12);
            expectNear(blinn.specular, phong.specular, 1e-12);
        }
    }
}

TEST(PhongShading, inPlaneOfIncidenceReflectionAngleIsTwiceHalfVectorAngle)
{
    // The law, precisely: for v in the plane of n and l, ∠(r, v) = 2·∠(n, h), hence
    // r·v = 2(n·h)² − 1 ≤ n·h and, for every α ≥ 0, Phong's (r·v)^α ≤ Blinn's (n·h)^α — the
    // Blinn-Phong lobe is wider (twice as wide in angle at equal α), equal only at v = r.
    // (Out of the plane the inequality can fail at grazing angles, so it is not claimed there.)
    // With l at 40° and v at angle φ on the other side: r is at −40°, so ∠(r, v) = |φ − 40°|,
    // and h is at (40° − φ)/2, so ∠(n, h) = |40° − φ|/2.
    const D3 l = atAngle(40.0);
    const D3 n(0, 0, 1);
    for (double phi = 0.0; phi < 89.0; phi += 7.0) {
        const D3 v = atAngle(-phi);
        const D3 r = 2.0 * glm::dot(n, l) * n - l;
        const D3 h = glm::normalize(l + v);
        const double rv = glm::dot(r, v), nh = glm::dot(n, h);
        EXPECT_NEAR(std::acos(std::min(rv, 1.0)), 2.0 * std::acos(std::min(nh, 1.0)), 1e-7);
        EXPECT_NEAR(rv, 2.0 * nh * nh - 1.0, 1e-12);
        EXPECT_NEAR(rv, std::cos((phi - 40.0) * kDeg), 1e-12);
        for (double alpha : {1.0, 5.0, 50.0}) {
            const auto phong = shadeOne(material(alpha), directionalTowards(l), v);
            const auto blinn = shadeOne(material(alpha), directionalTowards(l), v, n, Reflection::BlinnPhong);
            EXPECT_LE(phong.specular.x, blinn.specular.x + 1e-15) << "phi=" << phi;
            if (std::abs(phi - 40.0) > 1.0) {
                EXPECT_LT(phong.specular.x, blinn.specular.x) << "phi=" << phi;
            }
        }
    }
}

TEST(PhongShading, alphaZeroGivesKsTimesIntensityWhereverLightIsInFront)
{
    // α = 0 and 0^0 = 1: specular = ks ⊙ I = 0.5 wherever n·l > 0, whatever v —
    // including v = l (l at 60°): r·v = (−sin60·sin60 + 0.5·0.5) = −0.75 + 0.25 = −0.5, max → 0, 0^0 = 1.
    const D3 l = atAngle(60.0);
    for (D3 v : {D3(0, 0, 1), l, D3(-std::sin(60.0 * kDeg), 0, 0.5), glm::normalize(D3(0, 1, 0.01))}) {
        for (Reflection refl : {Reflection::Phong, Reflection::BlinnPhong}) {
            const auto t = shadeOne(material(0.0), directionalTowards(l), v, D3(0, 0, 1), refl);
            expectNear(t.specular, D3(0.5), 1e-12);
        }
    }
    // ... and only there: at n·l < 0 it is 0.
    const auto behind = shadeOne(material(0.0), directionalTowards(atAngle(120.0)));
    expectNear(behind.specular, D3(0.0));
}

// --- spot cone -----------------------------------------------------------------------------
// spotFactor(light, l): u = −l is the direction from the light to p, cosγ = u·s.

/// l such that the angle between −l and the spot axis s = −z is `gammaDeg`.
D3 lForGamma(double gammaDeg)
{
    return -D3(std::sin(gammaDeg * kDeg), 0.0, -std::cos(gammaDeg * kDeg));
}

TEST(PhongShading, spotCutoffZeroLightsOnlyTheAxis)
{
    // cos 0° = 1: cosγ < 1 is outside, so only γ = 0 exactly is lit (f = 1^e = 1).
    const auto s = spot(D3(0, 0, 2), D3(0, 0, -1), 0.0, 1.0);
    EXPECT_DOUBLE_EQ(core::spotFactor(s, D3(0, 0, 1)), 1.0);
    EXPECT_EQ(core::spotFactor(s, lForGamma(0.01)), 0.0);
    EXPECT_EQ(core::spotFactor(s, lForGamma(1.0)), 0.0);
}

TEST(PhongShading, spotCutoffThirtyLightsInsideOnly)
{
    // exponent 2: γ = 20°: cos²20° = 0.9396926² = 0.8830222; γ = 29°: cos²29° = 0.7649596;
    // γ = 31° and 60°: cos γ < cos 30° → 0.
    const auto s = spot(D3(0, 0, 2), D3(0, 0, -1), 30.0, 2.0);
    EXPECT_NEAR(core::spotFactor(s, lForGamma(20.0)), 0.8830222216, 1e-9);
    EXPECT_NEAR(core::spotFactor(s, lForGamma(29.0)), 0.7649596321, 1e-9);
    EXPECT_EQ(core::spotFactor(s, lForGamma(31.0)), 0.0);
    EXPECT_EQ(core::spotFactor(s, lForGamma(60.0)), 0.0);
}

TEST(PhongShading, spotCutoffNinetyLightsTheFrontHemisphere)
{
    // exponent 1: γ = 60° → cos 60° = 0.5; γ = 89° → cos 89° = 0.0174524; γ = 91° → outside.
    const auto s = spot(D3(0, 0, 2), D3(0, 0, -1), 90.0, 1.0);
    EXPECT_NEAR(core::spotFactor(s, lForGamma(60.0)), 0.5, 1e-12);
    EXPECT_NEAR(core::spotFactor(s, lForGamma(89.0)), 0.0174524064, 1e-9);
    EXPECT_EQ(core::spotFactor(s, lForGamma(91.0)), 0.0);
}

TEST(PhongShading, spotCutoffBeyondNinetyUsesMaxOfCosineAndZero)
{
    // cutoff 120°: γ = 110° is inside (cos110° = −0.342 ≥ cos120° = −0.5) but max(cosγ, 0) = 0,
    // so f = 0^e: 0 for e = 1 and 1 for e = 0 (0^0 = 1). γ = 130° is outside: 0 for any e.
    const auto s1 = spot(D3(0, 0, 2), D3(0, 0, -1), 120.0, 1.0);
    const auto s0 = spot(D3(0, 0, 2), D3(0, 0, -1), 120.0, 0.0);
    EXPECT_EQ(core::spotFactor(s1, lForGamma(110.0)), 0.0);
    EXPECT_EQ(core::spotFactor(s0, lForGamma(110.0)), 1.0);
    EXPECT_EQ(core::spotFactor(s0, lForGamma(130.0)), 0.0);
    EXPECT_NEAR(core::spotFactor(s1, lForGamma(45.0)), std::cos(45.0 * kDeg), 1e-12);
}

TEST(PhongShading, spotCutoff180EqualsPointLightInEveryDirection)
{
    // cutoff 180°: f_spot = 1 (the spot is a point light), whatever its axis and exponent —
    // compared on a sphere of surface points around the light, both reflection models.
    core::Light sl;
    sl.type = LightType::Spot;
    sl.position = D3(0.3, -0.2, 0.5);
    sl.direction = D3(1, 2, -3);
    sl.cutoffDeg = 180.0;
    sl.exponent = 7.0;
    sl.attenuation = D3(1, 0.2, 0.05);
    sl.intensity = D3(0.9, 0.7, 0.5);
    core::Light pl = sl;
    pl.type = LightType::Point;
    const auto spotE = core::toEval<double>(sl), pointE = core::toEval<double>(pl);
    const auto m = material(16.0);
    int lit = 0;
    for (int i = 0; i < 24; ++i)
        for (int j = 0; j <= 12; ++j) {
            const double th = j * 15.0 * kDeg, ph = i * 15.0 * kDeg;
            const D3 dir(std::sin(th) * std::cos(ph), std::sin(th) * std::sin(ph), std::cos(th));
            const D3 p = sl.position + 1.5 * dir;
            for (Reflection refl : {Reflection::Phong, Reflection::BlinnPhong}) {
                const auto a = shadeOne(m, spotE, D3(0, 0, 1), -dir, refl, p);
                const auto b = shadeOne(m, pointE, D3(0, 0, 1), -dir, refl, p);
                EXPECT_EQ(a.diffuse, b.diffuse);
                EXPECT_EQ(a.specular, b.specular);
                lit += a.diffuse.x > 0.0;
            }
        }
    EXPECT_GT(lit, 100);  // the comparison is not vacuous
}

TEST(PhongShading, spotExponentZeroLightsTheConeEvenly)
{
    // exponent 0: f = max(cosγ, 0)^0 = 1 at every γ inside the 45° cone, 0 outside.
    const auto s = spot(D3(0, 0, 2), D3(0, 0, -1), 45.0, 0.0);
    for (double g : {0.0, 10.0, 30.0, 44.9})
        EXPECT_EQ(core::spotFactor(s, lForGamma(g)), 1.0) << g;
    EXPECT_EQ(core::spotFactor(s, lForGamma(45.1)), 0.0);
}

TEST(PhongShading, spotThroughShadeMultipliesDiffuse)
{
    // Spot at (0, 0, 2) pointing down, cutoff 60°, exponent 2, attenuation [1, 0, 0].
    // p = (2, 0, 0): toLight = (−2, 0, 2), d = 2√2, l = (−1, 0, 1)/√2, n·l = 1/√2;
    // u = −l, cosγ = u·(0,0,−1) = 1/√2 (γ = 45° < 60°), f_spot = (1/√2)² = 0.5.
    // diffuse = 0.5 · kd · (1/√2) = (0.6, 0.5, 0.4)·0.35355339 = (0.21213203, 0.1767767, 0.14142136)
    const auto t = shadeOne(material(), spot(D3(0, 0, 2), D3(0, 0, -1), 60.0, 2.0), D3(0, 0, 1), D3(0, 0, 1),
                            Reflection::Phong, D3(2, 0, 0));
    expectNear(t.diffuse, D3(0.21213203436, 0.17677669530, 0.14142135624), 1e-10);
}

// --- attenuation ---------------------------------------------------------------------------

TEST(PhongShading, attenuationIsOneOverQuadraticInDistance)
{
    struct Row
    {
        D3 abc;
        double d, want;
    };
    const Row rows[] = {
        {D3(1, 0, 0), 7.0, 1.0},                // 1/1
        {D3(2, 0, 0), 0.0, 0.5},                // 1/2
        {D3(0, 1, 0), 2.0, 0.5},                // 1/(1·2)
        {D3(0, 0, 1), 2.0, 0.25},               // 1/(1·4)
        {D3(1, 0.5, 0.25), 2.0, 1.0 / 3.0},     // 1/(1 + 1 + 1)
        {D3(1, 0.09, 0.032), 10.0, 1.0 / 5.1},  // 1/(1 + 0.9 + 3.2) = 0.19607843
        {D3(0.5, 0, 2), 0.5, 1.0},              // 1/(0.5 + 2·0.25)
        {D3(0, 0, 1), 1000.0, 1e-6},            // 1/1e6
    };
    for (const Row &r : rows)
        EXPECT_NEAR(core::attenuationFactor(r.abc, r.d), r.want, 1e-15)
            << r.abc.x << " " << r.abc.y << " " << r.abc.z << " d=" << r.d;
}

TEST(PhongShading, attenuationScalesDiffuseOfPointLight)
{
    // Point light at (0, 0, 2), [1, 0.5, 0.25]: d = 2, f_att = 1/(1 + 1 + 1) = 1/3, n·l = 1:
    // diffuse = kd/3 = (0.2, 0.1666…, 0.1333…); v = +z = r, so specular = ks/3 = 0.1666….
    const auto t = shadeOne(material(), point(D3(0, 0, 2), D3(1, 0.5, 0.25)));
    expectNear(t.diffuse, D3(0.2, 0.5 / 3.0, 0.4 / 3.0));
    expectNear(t.specular, D3(0.5 / 3.0));
}

TEST(PhongShading, directionalLightIsNotAttenuated)
{
    // f_att = 1 for directional lights even though their LightT carries an attenuation.
    auto d = directionalTowards(D3(0, 0, 1));
    d.attenuation = D3(0, 0, 100);
    expectNear(shadeOne(material(), d).diffuse, D3(0.6, 0.5, 0.4));
}

// --- two-sided lighting, light behind, disabled lights -------------------------------------

TEST(PhongShading, twoSidedLightingFlipsNormalAwayFromViewer)
{
    // n = −z given, v = +z: n·v = −1 < 0, so −n = +z is used; the light at +z then gives
    // diffuse kd and (v = r) specular ks, exactly as with n = +z.
    const auto flipped = shadeOne(material(), directionalTowards(D3(0, 0, 1)), D3(0, 0, 1), D3(0, 0, -1));
    const auto front = shadeOne(material(), directionalTowards(D3(0, 0, 1)), D3(0, 0, 1), D3(0, 0, 1));
    expectNear(flipped.diffuse, D3(0.6, 0.5, 0.4));
    expectNear(flipped.specular, front.specular);
    EXPECT_EQ(core::faceForward(D3(0, 0, -1), D3(0, 0, 1)), D3(0, 0, 1));
    EXPECT_EQ(core::faceForward(D3(0, 0, 1), D3(0, 0, 1)), D3(0, 0, 1));
}

TEST(PhongShading, specularVanishesWhenLightIsBehindSurface)
{
    // The light at −z, the viewer at +z: n (facing the viewer) = +z, n·l = −1 → ambient only.
    std::vector<core::LightT<double>> lights {ambient(D3(1.0)), directionalTowards(D3(0, 0, -1)),
                                              point(D3(0.5, 0.5, -3.0))};
    for (Reflection refl : {Reflection::Phong, Reflection::BlinnPhong}) {
        const auto t = core::shade(material(0.0), lights, D3(0.0), D3(0, 0, 1), D3(0, 0, 1), refl);
        expectNear(t.ambient, D3(0.1, 0.2, 0.3));
        EXPECT_EQ(t.diffuse, D3(0.0));
        EXPECT_EQ(t.specular, D3(0.0));
    }
}

TEST(PhongShading, disabledLightsContributeNothing)
{
    core::Scene scene;
    core::Light amb;
    amb.type = LightType::Ambient;
    amb.intensity = D3(1.0);
    core::Light key;
    key.type = LightType::Point;
    key.position = D3(0, 0, 3);
    core::Light off = key;
    off.enabled = false;
    off.intensity = D3(5.0);
    core::Light offAmb = amb;
    offAmb.enabled = false;
    scene.lights = {amb, off, key, offAmb};
    const auto lights = core::enabledLights<double>(scene);
    ASSERT_EQ(lights.size(), 2u);
    EXPECT_EQ(lights[0].type, LightType::Ambient);
    EXPECT_EQ(lights[1].type, LightType::Point);
    const auto with = core::shade(material(), lights, D3(0.0), D3(0, 0, 1), D3(0, 0, 1), Reflection::Phong);
    // ambient 1·ka, key light: d = 3, f_att = 1, n·l = 1 → kd; r = v → ks. The disabled
    // light (I = 5) would have added 5·kd: it does not.
    expectNear(with.ambient, D3(0.1, 0.2, 0.3));
    expectNear(with.diffuse, D3(0.6, 0.5, 0.4));
    expectNear(with.specular, D3(0.5));
    scene.lights[1].enabled = true;
    EXPECT_EQ(core::enabledLights<double>(scene).size(), 3u);
}

// --- output encoding -----------------------------------------------------------------------

TEST(PhongShading, srgbEncodeAtKnownValues)
{
    // Linear part: 12.92·x for x ≤ 0.0031308: 12.92·0.001 = 0.01292, 12.92·0.0031308 = 0.040449936.
    // Power part: 1.055·x^(1/2.4) − 0.055: x = 0.5: 0.5^0.416667 = 0.7491535, ·1.055 = 0.7903570,
    // − 0.055 = 0.7353570; x = 0.2: 0.2^0.416667 = 0.5114021, → 0.4845292; x = 1: 1.055 − 0.055 = 1.
    EXPECT_EQ(core::srgbEncode(0.0), 0.0);
    EXPECT_NEAR(core::srgbEncode(0.001), 0.01292, 1e-12);
    EXPECT_NEAR(core::srgbEncode(0.0031308), 0.040449936, 1e-12);
    EXPECT_NEAR(core::srgbEncode(0.2), 0.4845292, 1e-6);
    EXPECT_NEAR(core::srgbEncode(0.5), 0.7353570, 1e-6);
    EXPECT_NEAR(core::srgbEncode(1.0), 1.0, 1e-12);
    // encodeChannel clamps first: 2 → 1, −1 → 0, NaN → 0.
    EXPECT_NEAR(core::encodeChannel(2.0, core::Encoding::Srgb), 1.0, 1e-12);
    EXPECT_EQ(core::encodeChannel(-1.0, core::Encoding::Srgb), 0.0);
    EXPECT_EQ(core::encodeChannel(std::nan(""), core::Encoding::Direct), 0.0);
    EXPECT_EQ(core::encodeChannel(0.3, core::Encoding::Direct), 0.3);
}

TEST(PhongShading, quantize8RoundsToNearestWithHalvesUp)
{
    // floor(255·v + 0.5): 0 → 0; 1 → 255; 0.2 → floor(51.5) = 51; 0.5 → floor(128.0) = 128;
    // halves go up (not to even): 126.5/255 → floor(127.0) = 127, 2.5/255 → 3, 254.5/255 → 255;
    // just below a half goes down: 126.49/255 → 126. Clamped: −0.5 → 0, 1.5 → 255, NaN → 0.
    EXPECT_EQ(core::quantize8(0.0), 0);
    EXPECT_EQ(core::quantize8(1.0), 255);
    EXPECT_EQ(core::quantize8(0.2), 51);
    EXPECT_EQ(core::quantize8(0.5), 128);
    EXPECT_EQ(core::quantize8(126.5 / 255.0), 127);
    EXPECT_EQ(core::quantize8(2.5 / 255.0), 3);
    EXPECT_EQ(core::quantize8(254.5 / 255.0), 255);
    EXPECT_EQ(core::quantize8(126.49 / 255.0), 126);
    EXPECT_EQ(core::quantize8(-0.5), 0);
    EXPECT_EQ(core::quantize8(1.5), 255);
    EXPECT_EQ(core::quantize8(std::nan("")), 0);
    // sRGB then quantize: 0.5 → 0.735357·255 = 187.516 → 188.
    EXPECT_EQ(core::quantize8(core::encodeChannel(0.5, core::Encoding::Srgb)), 188);
}

}  // namespace
