// core/model/names.h: one names table per enum, read by the scene reader and writer, the
// variant key, the trade-off CSV, the panels and the commands.
#include "core/io/sceneio.h"
#include "core/model/lighttypes.h"
#include "core/model/names.h"

#include <gtest/gtest.h>

#include <set>
#include <string>

namespace {

template<typename Enum>
void expectRoundTripAndDistinct()
{
    std::set<std::string_view> seen;
    for (const core::EnumName<Enum> &n : core::enumNames<Enum>()) {
        EXPECT_FALSE(n.name.empty());
        EXPECT_TRUE(seen.insert(n.name).second) << "two values named " << n.name;
        EXPECT_EQ(core::nameOf(n.value), n.name);
        EXPECT_EQ(core::fromName<Enum>(n.name), n.value);
    }
}

TEST(Names, everyNameReadsBackToItsValueAndNoTwoValuesShareAName)
{
    expectRoundTripAndDistinct<core::Reflection>();
    expectRoundTripAndDistinct<core::Interpolation>();
    expectRoundTripAndDistinct<core::Encoding>();
    expectRoundTripAndDistinct<core::GeometryKind>();
    expectRoundTripAndDistinct<core::TermView>();
    expectRoundTripAndDistinct<core::LightType>();
    expectRoundTripAndDistinct<core::IlluminationModel>();
}

TEST(Names, everyValueOfTheEnumsHasARowInEnumOrder)
{
    const auto check = [](auto names, int count) {
        ASSERT_EQ(int(names.size()), count);
        for (int i = 0; i < count; ++i)
            EXPECT_EQ(int(names[size_t(i)].value), i);
    };
    check(core::enumNames<core::Reflection>(), 2);
    check(core::enumNames<core::Interpolation>(), 3);
    check(core::enumNames<core::Encoding>(), 2);
    check(core::enumNames<core::TermView>(), 5);
    check(core::enumNames<core::IlluminationModel>(), 2);
    check(core::enumNames<core::LightType>(), int(core::kLightTypeCount));
    check(core::enumNames<core::GeometryKind>(), 3);  // the builtins; File has no name
    EXPECT_EQ(core::nameOf(core::GeometryKind::File), "");
}

TEST(Names, lightTypeNamesAreTheLightTypeTables)
{
    for (const core::LightTypeInfo &info : core::lightTypes())
        EXPECT_EQ(core::nameOf(info.type), info.name);
}

TEST(Names, namesAreExactAndUnknownNamesGiveNothing)
{
    EXPECT_EQ(core::fromName<core::Reflection>("Phong"), std::nullopt);
    EXPECT_EQ(core::fromName<core::Reflection>("blinn"), std::nullopt);  // the variant key's word only
    EXPECT_EQ(core::fromName<core::Interpolation>(""), std::nullopt);
    EXPECT_EQ(core::fromName<core::GeometryKind>("file"), std::nullopt);
}

TEST(Names, theExpectedListIsWhatTheReaderSays)
{
    EXPECT_EQ(core::expectedNames<core::Interpolation>(), "\"flat\", \"gouraud\" or \"phong\"");
    EXPECT_EQ(core::expectedNames<core::TermView>(0), "combined, ambient, diffuse, specular or visibility");
    core::Scene s = core::ballScene();
    std::string text = core::writeScene(s);
    const std::string written =
        "\"interpolation\": \"" + std::string(core::nameOf(s.shading.interpolation)) + "\"";
    const size_t at = text.find(written);
    ASSERT_NE(at, std::string::npos);
    text.replace(at, written.size(), "\"interpolation\": \"smooth\"");
    const core::Result<core::Scene> read = core::parseScene(text);
    ASSERT_FALSE(read);
    EXPECT_EQ(read.error().where, "shading.interpolation");
    EXPECT_EQ(read.error().reason, "unknown interpolation \"smooth\" (expected " +
                                       core::expectedNames<core::Interpolation>() + ")");
}

TEST(Names, theSceneFileSpellsEachValueByTheTable)
{
    core::Scene s = core::ballScene();
    s.shading.reflection = core::Reflection::BlinnPhong;
    s.shading.interpolation = core::Interpolation::Gouraud;
    s.encoding = core::Encoding::Srgb;
    const std::string text = core::writeScene(s);
    EXPECT_NE(text.find("\"reflection\": \"blinn-phong\""), std::string::npos);
    EXPECT_NE(text.find("\"interpolation\": \"gouraud\""), std::string::npos);
    EXPECT_NE(text.find("\"encoding\": \"srgb\""), std::string::npos);
    const core::Result<core::Scene> back = core::parseScene(text);
    ASSERT_TRUE(back);
    EXPECT_EQ(back.value(), s);
}

}  // namespace
