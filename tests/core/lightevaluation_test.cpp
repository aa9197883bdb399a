// core::evaluateLights: the one per-light loop of the Probe and Equation docks. Its terms sum
// to core::shade, its intermediate values are incidentLight's, and r, h are the lecture's.
#include "core/model/lightevaluation.h"

#include <gtest/gtest.h>

namespace {

using core::LightType;
using D3 = glm::dvec3;

core::Scene fourLights()
{
    core::Scene s;
    core::Light a;
    a.type = LightType::Ambient;
    a.intensity = {0.2, 0.2, 0.2};
    core::Light p;
    p.type = LightType::Point;
    p.position = {1.0, 2.0, 2.0};
    p.attenuation = {1.0, 0.1, 0.05};
    core::Light d;
    d.type = LightType::Directional;
    d.direction = {-1.0, -1.0, -0.3};
    core::Light s1;
    s1.type = LightType::Spot;
    s1.position = {0.0, 3.0, 0.5};
    s1.direction = {0.0, -1.0, 0.0};
    s1.cutoffDeg = 35.0;
    s1.exponent = 2.0;
    core::Light off = p;
    off.enabled = false;
    s.lights = {a, p, off, d, s1};
    return s;
}

core::Material plastic()
{
    core::Material m;
    m.ka = {0.1, 0.1, 0.1};
    m.kd = {0.6, 0.2, 0.2};
    m.ks = {0.5, 0.5, 0.5};
    m.shininess = 16.0;
    return m;
}

const D3 kP {0.1, 0.0, 0.2};
const D3 kN {0.0, 1.0, 0.0};
const D3 kV = glm::normalize(D3(0.2, 1.0, 1.5));

}  // namespace

TEST(LightEvaluation, termsSumToShadeOverTheEnabledLightsInOrder)
{
    const core::Scene s = fourLights();
    const std::vector<core::LightEvaluation> q = core::evaluateLights(s, plastic(), kP, kN, kV);
    ASSERT_EQ(q.size(), 4u);
    EXPECT_EQ(q[0].lightIndex, 0);
    EXPECT_EQ(q[1].lightIndex, 1);
    EXPECT_EQ(q[2].lightIndex, 3);  // the disabled light is skipped
    EXPECT_EQ(q[3].lightIndex, 4);
    D3 sum(0.0);
    for (const core::LightEvaluation &e : q)
        sum += e.terms.sum();
    const core::Terms<double> whole = core::shade(
        core::toEval<double>(plastic()), core::enabledLights<double>(s), kP, kN, kV, s.shading.reflection);
    EXPECT_NEAR(glm::length(sum - whole.sum()), 0.0, 1e-15);
}

TEST(LightEvaluation, factorsAreIncidentLightsAndCosinesUseItsL)
{
    const core::Scene s = fourLights();
    for (const core::LightEvaluation &e : core::evaluateLights(s, plastic(), kP, kN, kV)) {
        const core::LightT<double> t = core::toEval<double>(s.lights[size_t(e.lightIndex)]);
        const core::IncidentLight<double> in = core::incidentLight(t, kP);
        EXPECT_EQ(e.incident.l, in.l);
        EXPECT_EQ(e.incident.fatt, in.fatt);
        EXPECT_EQ(e.incident.fspot, in.fspot);
        EXPECT_EQ(e.positional, t.positional);
        EXPECT_EQ(e.isCone, t.isCone);
        if (in.ambient) {
            EXPECT_EQ(e.nl, 0.0);
            EXPECT_EQ(e.r, D3(0.0));
            continue;
        }
        EXPECT_EQ(e.nl, glm::dot(kN, in.l));
        EXPECT_NEAR(glm::dot(e.r, kN), e.nl, 1e-15);  // r mirrors l about n
        EXPECT_NEAR(glm::length(glm::cross(e.r + in.l, kN)), 0.0, 1e-15);
        EXPECT_NEAR(e.rv, glm::dot(e.r, kV), 1e-15);
        EXPECT_NEAR(glm::length(e.h - glm::normalize(in.l + kV)), 0.0, 1e-15);
        EXPECT_EQ(e.cosGamma, e.isCone ? glm::dot(-in.l, t.s) : 1.0);
    }
}

TEST(LightEvaluation, blinnPhongReportsNDotH)
{
    core::Scene s = fourLights();
    s.shading.reflection = core::Reflection::BlinnPhong;
    for (const core::LightEvaluation &e : core::evaluateLights(s, plastic(), kP, kN, kV))
        if (!e.incident.ambient) {
            EXPECT_NEAR(e.rv, glm::dot(kN, e.h), 1e-15);
        }
}
