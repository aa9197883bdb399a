// core/model/validation.h: the value rules of CONTRACT §2 on the value types, with no JSON in
// between — the same problems (place and reason) a scene file with those values gets.
#include "core/io/sceneio.h"
#include "core/model/validation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

TEST(Validation, defaultValuesBreakNoRule)
{
    EXPECT_FALSE(core::materialProblem(core::Material()));
    EXPECT_FALSE(core::lightProblem(core::Light()));
    EXPECT_FALSE(core::cameraProblem(core::Camera()));
    EXPECT_FALSE(core::objectProblem(core::Object()));
    EXPECT_FALSE(core::sceneProblem(core::defaultScene()));
}

TEST(Validation, aNegativeCoefficientIsNamedByItsField)
{
    core::Material m;
    m.kd = {0.5, -0.1, 0.5};
    EXPECT_EQ(core::materialProblem(m), (core::Problem {"kd", "must not be negative"}));
    m = core::Material();
    m.shininess = std::nan("");
    EXPECT_EQ(core::materialProblem(m), (core::Problem {"shininess", "must be finite"}));
}

TEST(Validation, theFirstBrokenRuleOfALightIsReportedInFieldOrder)
{
    core::Light l;
    l.attenuation = {0, 0, 0};
    l.cutoffDeg = 200;
    EXPECT_EQ(core::lightProblem(l), (core::Problem {"attenuation", "must not be all zero"}));
    l.attenuation = {1, 0, 0};
    EXPECT_EQ(core::lightProblem(l), (core::Problem {"cutoffDeg", "must be within [0, 180]"}));
    l.cutoffDeg = 180;
    l.direction = {0, 0, 0};
    EXPECT_EQ(core::lightProblem(l), (core::Problem {"direction", "must not be zero-length"}));
    l.direction = {0, -1, 0};
    l.angularDiameterDeg = 90.5;
    EXPECT_EQ(core::lightProblem(l), (core::Problem {"angularDiameterDeg", "must be within [0, 90]"}));
}

TEST(Validation, aLightTypesUnusedFieldsAreHeldToTheSameRules)
{
    core::Light ambient;
    ambient.type = core::LightType::Ambient;
    ambient.position = {kInf, 0, 0};  // an ambient light ignores its position, but keeps it
    EXPECT_EQ(core::lightProblem(ambient), (core::Problem {"position", "must be finite"}));
}

TEST(Validation, aCameraLookingAlongItsUpVectorIsRejectedAtUp)
{
    core::Camera c;
    c.eye = {0, 5, 0};
    c.target = {0, 0, 0};
    c.up = {0, 1, 0};
    EXPECT_EQ(core::cameraProblem(c), (core::Problem {"up", "up is parallel to the view direction"}));
    c.target = c.eye;
    EXPECT_EQ(core::cameraProblem(c), (core::Problem {"target", "must differ from the eye position"}));
    c = core::Camera();
    c.fovYDeg = 180;
    EXPECT_EQ(core::cameraProblem(c), (core::Problem {"fovYDeg", "must be within (0, 180)"}));
}

TEST(Validation, anObjectsMaterialProblemIsPlacedUnderMaterial)
{
    core::Object o;
    o.material.ks = {-1, 0, 0};
    EXPECT_EQ(core::objectProblem(o), (core::Problem {"material.ks", "must not be negative"}));
    o = core::Object();
    o.geometry.kind = core::GeometryKind::File;
    EXPECT_EQ(core::objectProblem(o), (core::Problem {"geometry.file", "must not be empty"}));
    o.geometry.file = std::string("a\0b.obj", 7);
    EXPECT_EQ(core::objectProblem(o),
              (core::Problem {"geometry.file", "the path has a NUL byte (\\x00) at byte 2"}));
    o = core::Object();
    o.geometry.segments = core::kMaxSphereSegments + 1;
    EXPECT_EQ(core::objectProblem(o), (core::Problem {"geometry.segments", "must be within [3, 1024]"}));
    o = core::Object();
    o.transform.scale = {1, kInf, 1};
    EXPECT_EQ(core::objectProblem(o), (core::Problem {"transform.scale", "must be finite"}));
}

TEST(Validation, aSceneProblemCarriesTheFullPathOfTheValue)
{
    core::Scene s = core::ballScene();
    ASSERT_GE(s.lights.size(), 2u);
    s.lights[1].exponent = -2;
    EXPECT_EQ(core::sceneProblem(s), (core::Problem {"lights[1].exponent", "must not be negative"}));
    s = core::defaultScene();
    ASSERT_FALSE(s.objects.empty());
    s.objects.back().name = "\xff";
    const std::string where = "objects[" + std::to_string(s.objects.size() - 1) + "].name";
    EXPECT_EQ(core::sceneProblem(s), (core::Problem {where, "must be valid UTF-8"}));
    s = core::defaultScene();
    s.camera.up = {0, 0, 0};
    EXPECT_EQ(core::sceneProblem(s), (core::Problem {"camera.up", "must not be zero-length"}));
}

TEST(Validation, aSceneFileWithTheSameValueFailsWithTheSameProblem)
{
    // One place for the rules: the reader reports what sceneProblem reports for that value.
    core::Scene s = core::ballScene();
    s.lights[0].cutoffDeg = 190;
    const std::optional<core::Problem> direct = core::sceneProblem(s);
    ASSERT_TRUE(direct);
    s.lights[0].cutoffDeg = 170;
    std::string text = core::writeScene(s);
    const size_t at = text.find("\"cutoffDeg\": 170");
    ASSERT_NE(at, std::string::npos);
    text.replace(at, 16, "\"cutoffDeg\": 190");
    const core::Result<core::Scene> read = core::parseScene(text, "x.json");
    ASSERT_FALSE(read);
    EXPECT_EQ(read.error().where, direct->where);
    EXPECT_EQ(read.error().reason, direct->reason);
}

TEST(Validation, utf8RulesRejectOverlongsSurrogatesAndTruncation)
{
    EXPECT_TRUE(core::isValidUtf8("caf\xc3\xa9 \xe2\x82\xac \xf0\x9f\x98\x80"));
    EXPECT_FALSE(core::isValidUtf8("\xc0\xaf"));          // overlong '/'
    EXPECT_FALSE(core::isValidUtf8("\xed\xa0\x80"));      // U+D800, a surrogate
    EXPECT_FALSE(core::isValidUtf8("\xf4\x90\x80\x80"));  // above U+10FFFF
    EXPECT_FALSE(core::isValidUtf8("\xe2\x82"));          // cut short
    char32_t cp = 0;
    EXPECT_EQ(core::decodeUtf8("\xe2\x82\xac", 0, cp), 3u);
    EXPECT_EQ(cp, U'\u20ac');
    EXPECT_EQ(core::utf8SequenceLength("a", 1), 0u);  // past the end
}

}  // namespace
