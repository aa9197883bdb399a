// The GLSL text of baked constants (core/model/bakedconstants.h): exact literals and the
// folded ambient term. The images themselves are compared in tests/gl/baked_test.cpp.
#include "core/model/bakedconstants.h"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <random>
#include <string>

namespace {

TEST(BakedConstants, everyFiniteFloatLiteralReadsBackAsExactlyTheSameBits)
{
    std::mt19937 rng(14);
    std::uniform_int_distribution<std::uint32_t> bits;
    int checked = 0;
    for (int i = 0; i < 200000; ++i) {
        const float x = std::bit_cast<float>(bits(rng));
        if (!std::isfinite(x))
            continue;
        const std::optional<std::string> s = core::glslFloatLiteral(x);
        ASSERT_TRUE(s);
        const float back = std::strtof(s->c_str(), nullptr);
        ASSERT_EQ(std::bit_cast<std::uint32_t>(back), std::bit_cast<std::uint32_t>(x)) << *s;
        ++checked;
    }
    EXPECT_GT(checked, 190000);
    for (float x : {0.0f, -0.0f, 1.0f, 0.1f, 1e30f, std::numeric_limits<float>::denorm_min(),
                    std::numeric_limits<float>::max()})
        EXPECT_EQ(std::bit_cast<std::uint32_t>(std::strtof(core::glslFloatLiteral(x)->c_str(), nullptr)),
                  std::bit_cast<std::uint32_t>(x));
}

TEST(BakedConstants, literalsAreFloatsNotIntsAndNonFiniteValuesHaveNone)
{
    EXPECT_EQ(*core::glslFloatLiteral(1.0f), "1.0");
    EXPECT_EQ(*core::glslFloatLiteral(-0.0f), "-0.0");
    EXPECT_EQ(*core::glslFloatLiteral(100.0f), "100.0");
    EXPECT_EQ(*core::glslFloatLiteral(0.5f), "0.5");
    EXPECT_NE(core::glslFloatLiteral(1e30f)->find('e'), std::string::npos);
    EXPECT_FALSE(core::glslFloatLiteral(std::numeric_limits<float>::infinity()));
    EXPECT_FALSE(core::glslFloatLiteral(std::numeric_limits<float>::quiet_NaN()));
}

core::Scene twoAmbientsAndAPoint()
{
    core::Scene s;
    core::Light a;
    a.type = core::LightType::Ambient;
    a.intensity = {0.1, 0.2, 0.3};
    core::Light p;
    p.type = core::LightType::Point;
    p.intensity = {0.8, 0.8, 0.8};
    p.position = {0.0, 1.0, 0.0};
    core::Light b = a;
    b.intensity = {0.05, 0.0, 0.5};
    s.lights = {a, p, b};
    return s;
}

TEST(BakedConstants, ambientTermIsKaTimesTheSumOfTheAmbientIntensitiesAndIgnoresOtherLights)
{
    const core::Scene s = twoAmbientsAndAPoint();
    core::MaterialT<float> m;
    m.ka = {0.5f, 0.25f, 1.0f};
    const glm::vec3 t = core::ambientTerm(m, core::gpuLights(s));
    // Summed per light in float as the shader did: 0.5·0.1 + 0.5·0.05, … (exact here up to rounding).
    EXPECT_FLOAT_EQ(t.x, 0.5f * 0.1f + 0.5f * 0.05f);
    EXPECT_FLOAT_EQ(t.y, 0.25f * 0.2f);
    EXPECT_FLOAT_EQ(t.z, 1.0f * 0.3f + 1.0f * 0.5f);
    core::Scene none = s;
    none.lights.erase(none.lights.begin());
    none.lights.pop_back();
    EXPECT_EQ(core::ambientTerm(m, core::gpuLights(none)), glm::vec3(0.0f));
}

TEST(BakedConstants, bakedLightsListEveryLightInTheArraysOrderAndMaterialHasItsFourConstants)
{
    const core::GpuLights lights = core::gpuLights(twoAmbientsAndAPoint());
    const std::string text = core::glslBakedLights(lights);
    EXPECT_EQ(text.rfind("#define BAKED_LIGHTS Light[3](", 0), 0u) << text;
    // Ambient lights first (core::gpuLights' order), type 0; then the point light, type 1.
    const size_t firstPoint = text.find("Light(vec3(0.0, 1.0, 0.0), 1,");
    EXPECT_NE(firstPoint, std::string::npos) << text;
    EXPECT_LT(text.find("), 0, "), firstPoint);
    EXPECT_EQ(text.back(), '\n');
    EXPECT_EQ(core::glslBakedLights(core::GpuLights {}), "");

    core::MaterialT<float> m;
    m.kd = {0.0f, 0.0f, 1.0f};
    m.ks = {1.0f, 1.0f, 1.0f};
    m.alpha = 100.0f;
    const std::string mat = core::glslBakedMaterial(m, glm::vec3(0.02f));
    EXPECT_NE(mat.find("#define BAKED_KD vec3(0.0, 0.0, 1.0)\n"), std::string::npos) << mat;
    EXPECT_NE(mat.find("#define BAKED_ALPHA 100.0\n"), std::string::npos) << mat;
    EXPECT_NE(mat.find("#define BAKED_AMBIENT vec3(0.02, 0.02, 0.02)\n"), std::string::npos) << mat;
    m.alpha = std::numeric_limits<float>::infinity();
    EXPECT_EQ(core::glslBakedMaterial(m, glm::vec3(0.0f)), "") << "no literal: the material stays uniform";
}

TEST(BakedConstants, bakedEyeIsTheCameraPositionAndNoneWithoutALiteral)
{
    EXPECT_EQ(core::glslBakedEye(glm::vec3(0.3f, -2.0f, 1e20f)), "#define BAKED_EYE vec3(0.3, -2.0, 1e+20)\n");
    EXPECT_EQ(core::glslBakedEye(glm::vec3(0.0f, std::numeric_limits<float>::quiet_NaN(), 0.0f)), "")
        << "no literal: the eye stays a uniform";
    EXPECT_EQ(core::glslBakedEye(glm::vec3(std::numeric_limits<float>::infinity(), 0.0f, 0.0f)), "");
}

}  // namespace
