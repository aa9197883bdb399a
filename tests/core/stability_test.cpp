// core::stabilityWarnings: a warning appears exactly past each documented limit, not before,
// with the value's scene-file path.
#include "core/analysis/stability.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace {

core::Scene oneSphere()
{
    core::Scene s;
    core::Object o;
    o.name = "ball";
    s.objects = {o};
    return s;
}

core::Light spot(double cutoffDeg, double exponent)
{
    core::Light l;
    l.type = core::LightType::Spot;
    l.position = {0.0, 3.0, 0.0};
    l.cutoffDeg = cutoffDeg;
    l.exponent = exponent;
    return l;
}

std::vector<std::string> paths(const core::Scene &s)
{
    std::vector<std::string> out;
    for (const core::StabilityWarning &w : core::stabilityWarnings(s)) {
        EXPECT_FALSE(w.message.empty());
        out.push_back(w.path);
    }
    return out;
}

double justAbove(double x)
{
    return std::nextafter(x, std::numeric_limits<double>::infinity());
}
double justBelow(double x)
{
    return std::nextafter(x, -std::numeric_limits<double>::infinity());
}

using Paths = std::vector<std::string>;

TEST(Stability, defaultSceneHasNoWarning)
{
    EXPECT_TRUE(core::stabilityWarnings(core::defaultScene()).empty());
}

TEST(Stability, shininessWarnsExactlyAboveTheLimit)
{
    core::Scene s = oneSphere();
    s.objects.push_back(s.objects[0]);
    s.objects[1].material.shininess = core::kStableShininessMax;
    EXPECT_EQ(paths(s), Paths {});
    s.objects[1].material.shininess = justAbove(core::kStableShininessMax);
    EXPECT_EQ(paths(s), Paths {"objects[1].material.shininess"});
}

TEST(Stability, spotExponentWarnsExactlyAboveTheLimitAndOnlyForACone)
{
    core::Scene s = oneSphere();
    s.lights = {spot(30.0, core::kStableSpotExponentMax)};
    EXPECT_EQ(paths(s), Paths {});
    s.lights[0].exponent = justAbove(core::kStableSpotExponentMax);
    EXPECT_EQ(paths(s), Paths {"lights[0].exponent"});
    s.lights[0].cutoffDeg = 180.0;  // a point light: the exponent is not used
    EXPECT_EQ(paths(s), Paths {});
}

TEST(Stability, narrowCutoffWarnsBelowTheLimitButNotAtZero)
{
    core::Scene s = oneSphere();
    s.lights = {spot(core::kStableCutoffMinDeg, 0.0)};
    EXPECT_EQ(paths(s), Paths {});
    s.lights[0].cutoffDeg = justBelow(core::kStableCutoffMinDeg);
    EXPECT_EQ(paths(s), Paths {"lights[0].cutoffDeg"});
    s.lights[0].cutoffDeg = 0.0;  // exact: only the axis is lit, in every precision
    EXPECT_EQ(paths(s), Paths {});
}

TEST(Stability, cutoffNear180WarnsInsideTheLimitButNotAt180)
{
    core::Scene s = oneSphere();
    s.lights = {spot(180.0 - core::kStableCutoffBehindMinDeg, 0.0)};
    EXPECT_EQ(paths(s), Paths {});
    s.lights[0].cutoffDeg = justAbove(180.0 - core::kStableCutoffBehindMinDeg);
    EXPECT_EQ(paths(s), Paths {"lights[0].cutoffDeg"});
    s.lights[0].cutoffDeg = 180.0;
    EXPECT_EQ(paths(s), Paths {});
}

TEST(Stability, intensityWarnsBeyondFloatRange)
{
    core::Scene s = oneSphere();
    core::Light l;
    l.type = core::LightType::Directional;
    l.intensity = {1.0, core::kStableIntensityMax, 1.0};
    s.lights = {l};
    EXPECT_EQ(paths(s), Paths {});
    s.lights[0].intensity.g = justAbove(core::kStableIntensityMax);
    EXPECT_EQ(paths(s), Paths {"lights[0].intensity"});
    s.lights[0].enabled = false;  // a disabled light is not drawn
    EXPECT_EQ(paths(s), Paths {});
}

TEST(Stability, ambientThatSaturatesEveryObjectWarns)
{
    core::Scene s = oneSphere();
    s.objects[0].material.ka = {0.5, 0.25, 0.1};
    core::Light a;
    a.type = core::LightType::Ambient;
    a.intensity = {2.0, 4.0, justBelow(10.0)};
    s.lights = {a};
    EXPECT_EQ(paths(s), Paths {});  // blue 0.1·(10 − ε) < 1: shading still shows in blue
    s.lights[0].intensity.b = 10.0;
    EXPECT_EQ(paths(s), Paths {"lights[0].intensity"});
    s.objects.push_back(s.objects[0]);
    s.objects[1].material.ka = {0.0, 1.0, 1.0};  // one object still shaded: no warning
    EXPECT_EQ(paths(s), Paths {});
}

TEST(Stability, attenuationCoefficientBelowFloatNormalRangeWarns)
{
    core::Scene s = oneSphere();
    core::Light p;
    p.type = core::LightType::Point;
    p.position = {0.0, 2.0, 0.0};
    p.attenuation = {1.0, 0.0, core::kFloatMinNormal};
    s.lights = {p};
    EXPECT_EQ(paths(s), Paths {});
    s.lights[0].attenuation.z = justBelow(core::kFloatMinNormal);
    EXPECT_EQ(paths(s), Paths {"lights[0].attenuation"});
    s.lights[0].attenuation = {1.0, justBelow(core::kFloatMinNormal), 0.0};
    EXPECT_EQ(paths(s), Paths {"lights[0].attenuation"});
}

TEST(Stability, lightSoFarThatAttenuationUnderflowsWarns)
{
    // c = 1: f_att = 1/(1 + d²) < 1.18e-38 from d ≈ 9.2e18 on.
    core::Scene s = oneSphere();
    core::Light p;
    p.type = core::LightType::Point;
    p.attenuation = {1.0, 0.0, 1.0};
    const double dLimit = std::sqrt(1.0 / core::kFloatMinNormal - 1.0);
    p.position = {0.0, 0.999 * dLimit, 0.0};
    s.lights = {p};
    EXPECT_EQ(paths(s), Paths {});
    s.lights[0].position.y = 1.001 * dLimit;
    EXPECT_EQ(paths(s), Paths {"lights[0].position"});
    s.lights[0].attenuation = {1.0, 0.0, 0.0};  // no fall-off: a far light is a directional one
    EXPECT_EQ(paths(s), Paths {});
}

}  // namespace
