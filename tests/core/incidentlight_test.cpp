// core::incidentLight: the one place a light's l, d, f_att, f_spot and cone are derived
// (CONTRACT §1 and §4). Laws, not snapshots: l is unit and points at the light, d is the
// distance, the factors are the equation's own functions, the cone is the one §4 describes,
// and no placement of the light gives a NaN.
#include "core/model/phongshading.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace {

using core::ConeKind;
using core::LightType;
using D3 = glm::dvec3;

core::Light light(LightType type)
{
    core::Light l;
    l.type = type;
    l.position = {1.0, 2.0, 3.0};
    l.direction = {-1.0, -2.0, -0.5};
    l.attenuation = {1.0, 0.3, 0.2};
    return l;
}

template<typename T>
bool finite(const core::IncidentLight<T> &in)
{
    return std::isfinite(in.l.x) && std::isfinite(in.l.y) && std::isfinite(in.l.z) &&
           std::isfinite(in.fatt) && std::isfinite(in.fspot) && std::isfinite(in.cone.halfAngle()) &&
           std::isfinite(in.cone.oneMinusCosHalfAngle()) && !std::isnan(in.d);
}

const D3 kP {0.2, -0.4, 0.7};

/// A spot 3 above the origin, aimed straight down.
core::Light spotDown(double cutoffDeg, double exponent)
{
    core::Light s = light(LightType::Spot);
    s.position = {0.0, 3.0, 0.0};
    s.direction = {0.0, -1.0, 0.0};
    s.cutoffDeg = cutoffDeg;
    s.exponent = exponent;
    return s;
}

}  // namespace

TEST(IncidentLight, lIsUnitAndPointsAtThePositionOfAPositionalLight)
{
    for (LightType t : {LightType::Point, LightType::Spot}) {
        const core::Light l = light(t);
        const auto in = core::incidentLight(core::toEval<double>(l), kP);
        EXPECT_NEAR(glm::length(in.l), 1.0, 1e-15);
        EXPECT_NEAR(glm::length(glm::cross(in.l, l.position - kP)), 0.0, 1e-15);
        EXPECT_GT(glm::dot(in.l, l.position - kP), 0.0);
    }
}

TEST(IncidentLight, lIsMinusTheNormalizedDirectionOfADirectionalLight)
{
    const core::Light l = light(LightType::Directional);
    const auto in = core::incidentLight(core::toEval<double>(l), kP);
    EXPECT_NEAR(glm::length(in.l + glm::normalize(l.direction)), 0.0, 1e-15);
    EXPECT_EQ(in.d, std::numeric_limits<double>::infinity());
    EXPECT_EQ(in.fatt, 1.0);
    EXPECT_EQ(in.fspot, 1.0);
}

TEST(IncidentLight, dIsTheDistanceToThePosition)
{
    const core::Light l = light(LightType::Point);
    EXPECT_NEAR(core::incidentLight(core::toEval<double>(l), kP).d, glm::length(l.position - kP), 1e-15);
}

TEST(IncidentLight, fattIsAttenuationFactorAtD)
{
    const core::Light l = light(LightType::Point);
    const auto in = core::incidentLight(core::toEval<double>(l), kP);
    EXPECT_EQ(in.fatt, core::attenuationFactor(l.attenuation, in.d));
    EXPECT_LT(in.fatt, 1.0);  // the attenuation is really applied
}

TEST(IncidentLight, fspotIsOneAtCutoff180AndZeroOutsideTheCone)
{
    core::Light s = spotDown(180.0, 4.0);
    const D3 aside {3.0, 0.0, 0.0};  // 45° off the axis
    auto in = core::incidentLight(core::toEval<double>(s), aside);
    EXPECT_EQ(in.fspot, 1.0);
    EXPECT_TRUE(in.inCone);
    s.cutoffDeg = 30.0;
    in = core::incidentLight(core::toEval<double>(s), aside);
    EXPECT_EQ(in.fspot, 0.0);
    EXPECT_FALSE(in.inCone);
    in = core::incidentLight(core::toEval<double>(s), D3(0.5, 0.0, 0.0));  // 9.5° off: inside
    EXPECT_GT(in.fspot, 0.0);
    EXPECT_TRUE(in.inCone);
    EXPECT_EQ(in.fspot, core::spotFactor(core::toEval<double>(s), in.l));
}

TEST(IncidentLight, inConeIgnoresTheExponentWhereFspotUnderflows)
{
    const core::Light s = spotDown(60.0, 1e6);
    const auto in = core::incidentLight(core::toEval<double>(s), D3(1.5, 0.0, 0.0));
    EXPECT_EQ(in.fspot, 0.0);
    EXPECT_TRUE(in.inCone);
}

TEST(IncidentLight, sphereConeHalfAngleIsAsinROverDOutsideTheSphere)
{
    core::Light l = light(LightType::Point);
    l.radius = 0.5;
    const auto in = core::incidentLight(core::toEval<double>(l), kP);
    ASSERT_EQ(in.cone.kind, ConeKind::Sphere);
    EXPECT_EQ(in.cone.halfAngle(), std::asin(0.5 / in.d));
    EXPECT_EQ(in.cone.radius, 0.5);
    EXPECT_EQ(in.cone.axis, in.l);
    EXPECT_NEAR(in.cone.oneMinusCosHalfAngle(), 1.0 - std::cos(in.cone.halfAngle()), 1e-15);
}

TEST(IncidentLight, coneSamplesLieWithinTheHalfAngleAndReachEndsOnTheLight)
{
    core::Light sphere = light(LightType::Point);
    sphere.radius = 0.5;
    core::Light sun = light(LightType::Directional);
    sun.angularDiameterDeg = 20.0;
    for (const core::Light &l : {sphere, sun}) {
        const auto in = core::incidentLight(core::toEval<double>(l), kP);
        const double cosAlpha = std::cos(in.cone.halfAngle());
        for (double u : {0.0, 0.3, 0.999})
            for (double v : {0.0, 0.25, 0.7}) {
                const D3 w = in.cone.sample(u, v);
                EXPECT_NEAR(glm::length(w), 1.0, 1e-14);
                EXPECT_GE(glm::dot(w, in.cone.axis), cosAlpha - 1e-14);
                const double t = in.cone.reach(w);
                if (in.cone.kind == ConeKind::Disc) {
                    EXPECT_EQ(t, std::numeric_limits<double>::infinity());
                } else {  // the segment ends on the light's sphere, its nearer side
                    EXPECT_NEAR(glm::length(kP + t * w - l.position), sphere.radius, 1e-12);
                }
            }
        // u = 0 is the axis: the nearest point of the sphere, d − R away.
        if (in.cone.kind == ConeKind::Sphere) {
            EXPECT_NEAR(in.cone.reach(in.cone.sample(0.0, 0.0)), in.d - sphere.radius, 1e-12);
        }
    }
}

TEST(IncidentLight, noConeWithinOrOnTheSphere)
{
    core::Light l = light(LightType::Spot);
    l.radius = 2.0;
    const D3 inside = l.position + D3(0.0, 1.0, 0.0);
    EXPECT_EQ(core::incidentLight(core::toEval<double>(l), inside).cone.kind, ConeKind::None);
    const D3 on = l.position + D3(0.0, 2.0, 0.0);
    EXPECT_EQ(core::incidentLight(core::toEval<double>(l), on).cone.kind, ConeKind::None);
    EXPECT_EQ(core::incidentLight(core::toEval<double>(l), on + D3(0.0, 0.1, 0.0)).cone.kind,
              ConeKind::Sphere);
}

TEST(IncidentLight, aHardPositionalLightIsASphereOfZeroHalfAngle)
{
    const auto in = core::incidentLight(core::toEval<double>(light(LightType::Point)), kP);
    EXPECT_EQ(in.cone.kind, ConeKind::Sphere);
    EXPECT_EQ(in.cone.halfAngle(), 0.0);
}

TEST(IncidentLight, discConeHalfAngleIsHalfTheAngularDiameter)
{
    core::Light l = light(LightType::Directional);
    l.angularDiameterDeg = 0.53;
    const auto in = core::incidentLight(core::toEval<double>(l), kP);
    ASSERT_EQ(in.cone.kind, ConeKind::Disc);
    EXPECT_NEAR(in.cone.halfAngle(), glm::radians(0.265), 1e-17);
    EXPECT_NEAR(in.cone.sinHalfAngle, std::sin(glm::radians(0.265)), 1e-17);
    EXPECT_NEAR(in.cone.oneMinusCosHalfAngle(), 1.0 - std::cos(glm::radians(0.265)),
                1e-15);  // 1 − cos cancels
}

TEST(IncidentLight, anAmbientLightHasNoDirectionAndNoCone)
{
    const auto in = core::incidentLight(core::toEval<double>(light(LightType::Ambient)), kP);
    EXPECT_TRUE(in.ambient);
    EXPECT_EQ(in.l, D3(0.0));
    EXPECT_EQ(in.cone.kind, ConeKind::None);
    EXPECT_FALSE(core::incidentLight(core::toEval<double>(light(LightType::Point)), kP).ambient);
}

TEST(IncidentLight, aLightFarAwayOrAtPGivesFiniteValuesInBothPrecisions)
{
    for (LightType t : {LightType::Point, LightType::Spot}) {
        core::Light l = light(t);
        l.radius = 0.25;
        l.position = {1e20, -1e20, 1e20};
        const auto farD = core::incidentLight(core::toEval<double>(l), kP);
        const auto farF = core::incidentLight(core::toEval<float>(l), glm::vec3(kP));
        EXPECT_TRUE(finite(farD));
        EXPECT_TRUE(finite(farF));
        EXPECT_NEAR(glm::length(farF.l), 1.0f, 1e-6f);
        EXPECT_TRUE(std::isfinite(farD.d));
        l.position = kP;
        const auto atP = core::incidentLight(core::toEval<double>(l), kP);
        const auto atPF = core::incidentLight(core::toEval<float>(l), glm::vec3(kP));
        EXPECT_TRUE(finite(atP));
        EXPECT_TRUE(finite(atPF));
        EXPECT_EQ(atP.d, 0.0);
        EXPECT_EQ(atP.cone.kind, ConeKind::None);  // d ≤ R: V = 1
        l.radius = 0.0;
        EXPECT_EQ(core::incidentLight(core::toEval<double>(l), kP).cone.kind, ConeKind::None);
    }
}

TEST(IncidentLight, shadeLightUsesItsFactors)
{
    // The diffuse term is f_att · f_spot · kd ⊙ I · n·l with incidentLight's own values.
    core::Light s = spotDown(40.0, 3.0);
    s.direction = {0.2, -1.0, 0.0};
    s.intensity = {1.0, 1.0, 1.0};
    const core::LightT<double> e = core::toEval<double>(s);
    const core::MaterialT<double> m {D3(0.0), D3(0.5), D3(0.0), 1.0};
    const D3 p {0.3, 0.0, 0.1}, n {0.0, 1.0, 0.0};
    const auto in = core::incidentLight(e, p);
    const core::Terms<double> t = core::shadeLight(m, e, p, n, n, core::Reflection::Phong);
    EXPECT_NEAR(t.diffuse.x, in.fatt * in.fspot * 0.5 * glm::dot(n, in.l), 1e-15);
    EXPECT_GT(t.diffuse.x, 0.0);
}
