// Light types as data: the one table (core/model/lighttypes.h) and the std140 GPU layout
// built from it (core/model/gpulight.h).
#include "core/io/sceneio.h"
#include "core/model/gpulight.h"
#include "core/model/lighttypes.h"
#include "core/model/phongshading.h"

#include <gtest/gtest.h>

#include <set>
#include <string>

namespace {

using core::LightType;

TEST(LightTypes, rowIOfTheTableDescribesLightTypeIWithAUniqueNameAndLetter)
{
    std::set<std::string> names;
    std::set<char> letters;
    for (size_t i = 0; i < core::lightTypes().size(); ++i) {
        const core::LightTypeInfo &info = core::lightTypes()[i];
        EXPECT_EQ(info.type, LightType(i));
        EXPECT_EQ(&core::lightTypeInfo(info.type), &info);
        EXPECT_EQ(info.defaults.type, info.type) << info.name;
        names.insert(std::string(info.name));
        letters.insert(info.keyLetter);
    }
    EXPECT_EQ(names.size(), core::kLightTypeCount);
    EXPECT_EQ(letters.size(), core::kLightTypeCount);
}

TEST(LightTypes, aNameMapsBackToItsTypeAndAnUnknownNameToNone)
{
    for (const core::LightTypeInfo &info : core::lightTypes())
        EXPECT_EQ(core::lightTypeFromName(info.name), info.type);
    EXPECT_EQ(core::lightTypeFromName("area"), std::nullopt);
    EXPECT_EQ(core::lightTypeFromName("Point"), std::nullopt);  // names are exact
}

TEST(LightTypes, fieldsAreTheLecturesPositionForPointAndSpotDirectionForDirectionalAndSpotConeForSpot)
{
    EXPECT_EQ(core::lightTypeInfo(LightType::Ambient).fields, 0u);
    EXPECT_TRUE(core::usesField(LightType::Point, core::kFieldPosition));
    EXPECT_TRUE(core::usesField(LightType::Point, core::kFieldAttenuation));
    EXPECT_FALSE(core::usesField(LightType::Point, core::kFieldDirection));
    EXPECT_TRUE(core::usesField(LightType::Directional, core::kFieldDirection));
    EXPECT_FALSE(core::usesField(LightType::Directional, core::kFieldAttenuation));
    EXPECT_TRUE(core::usesField(LightType::Spot, core::kFieldCone));
    EXPECT_FALSE(core::usesField(LightType::Point, core::kFieldCone));
}

TEST(LightTypes, theSceneReaderAcceptsEveryNameOfTheTableAndListsThemForAnUnknownOne)
{
    for (const core::LightTypeInfo &info : core::lightTypes()) {
        core::Scene scene = core::ballScene();
        core::Light l = info.defaults;
        scene.lights = {l};
        const std::string text = core::writeScene(scene);
        const core::Result<core::Scene> back = core::parseScene(text, "t.json");
        ASSERT_TRUE(back) << info.name << ": " << back.error().message();
        EXPECT_EQ(back.value().lights.at(0), l) << info.name;
    }
    std::string text = core::writeScene(core::defaultScene());
    text.replace(text.find("\"point\""), 7, "\"area\"");
    const core::Result<core::Scene> bad = core::parseScene(text, "t.json");
    ASSERT_FALSE(bad);
    EXPECT_NE(bad.error().message().find("(expected \"ambient\", \"point\", \"directional\" or \"spot\")"),
              std::string::npos)
        << bad.error().message();
}

core::Light makeLight(LightType type, double value)
{
    core::Light l = core::lightTypeInfo(type).defaults;
    l.intensity = core::Color(value);
    return l;
}

TEST(GpuLights, enabledLightsAreGroupedByTypeInTableOrderKeepingSceneOrderWithinAType)
{
    core::Scene scene = core::ballScene();
    scene.lights = {makeLight(LightType::Spot, 0.1),        makeLight(LightType::Point, 0.2),
                    makeLight(LightType::Ambient, 0.3),     makeLight(LightType::Point, 0.4),
                    makeLight(LightType::Directional, 0.5), makeLight(LightType::Point, 0.6)};
    scene.lights[3].enabled = false;
    const core::GpuLights gpu = core::gpuLights(scene);
    ASSERT_EQ(gpu.lights.size(), 5u);
    const float expectedI[5] = {0.3f, 0.2f, 0.6f, 0.5f, 0.1f};
    const LightType expectedType[5] = {LightType::Ambient, LightType::Point, LightType::Point,
                                       LightType::Directional, LightType::Spot};
    for (size_t i = 0; i < 5; ++i) {
        EXPECT_EQ(gpu.lights[i].I[0], expectedI[i]) << i;
        EXPECT_EQ(gpu.lights[i].type, int(expectedType[i])) << i;
    }
    EXPECT_EQ(gpu.first, (std::array<int, 4> {0, 1, 3, 4}));
    EXPECT_EQ(gpu.count, (std::array<int, 4> {1, 2, 1, 1}));
}

TEST(GpuLights, fieldsAreTheCpusFloatConversionBitForBit)
{
    core::Scene scene = core::ballScene();
    core::Light spot = makeLight(LightType::Spot, 0.7);
    spot.direction = {0.3, -2.0, 0.1};
    spot.cutoffDeg = 120.0;  // a wide cone
    spot.exponent = 3.5;
    scene.lights = {spot};
    const core::LightT<float> e = core::toEval<float>(spot);
    const core::GpuLight g = core::gpuLights(scene).lights.at(0);
    EXPECT_EQ(g.s[0], e.s.x);
    EXPECT_EQ(g.s[1], e.s.y);
    EXPECT_EQ(g.s[2], e.s.z);
    EXPECT_EQ(g.position[1], e.position.y);
    EXPECT_EQ(g.attenuation[2], e.attenuation.z);
    EXPECT_EQ(g.coneChord2, e.coneChord2);
    EXPECT_EQ(g.exponent, e.exponent);
    EXPECT_EQ(g.flags, core::kGpuLightIsCone | core::kGpuLightConeWide | core::kGpuLightPositional);
    spot.cutoffDeg = 180.0;  // no cone at all (the wide bit is then never read)
    scene.lights = {spot};
    EXPECT_EQ(core::gpuLights(scene).lights.at(0).flags & core::kGpuLightIsCone, 0);
}

}  // namespace
