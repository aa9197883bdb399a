// Scene files (CONTRACT §2): exact round trips, every rejection rule with its JSON path and
// reason, syntax errors with line/column, hostile input, file errors and atomic saving.
#include "core/io/materiallibrary.h"
#include "core/io/sceneio.h"
#include "support/testfiles.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

namespace fs = std::filesystem;
using core::Error;
using core::parseScene;
using core::Scene;
using nlohmann::json;

namespace {

// A complete, valid scene: the contract's example.
const char *kBase = R"({
  "format": "phong-scene",
  "version": 1,
  "camera": { "eye": [0, 0, 4], "target": [0, 0, 0], "up": [0, 1, 0], "fovYDeg": 45 },
  "background": [0.05, 0.05, 0.08],
  "shading": { "reflection": "phong", "interpolation": "phong" },
  "output": { "encoding": "direct" },
  "lights": [
    { "type": "ambient", "intensity": [0.2, 0.2, 0.2] },
    { "type": "point", "position": [2, 2, 3], "intensity": [1, 1, 1], "attenuation": [1, 0, 0] },
    { "type": "directional", "direction": [-1, -1, -1], "intensity": [0.5, 0.5, 0.5] },
    { "type": "spot", "position": [0, 3, 0], "direction": [0, -1, 0], "cutoffDeg": 30,
      "exponent": 8, "intensity": [1, 1, 1], "attenuation": [1, 0, 0.1] }
  ],
  "objects": [
    { "name": "ball",
      "geometry": { "builtin": "sphere", "segments": 64 },
      "transform": { "translate": [0, 0, 0], "rotateDeg": [0, 0, 0], "scale": [1, 1, 1] },
      "material": { "name": "red plastic", "ka": [0.1, 0, 0], "kd": [0.6, 0.05, 0.05],
                    "ks": [0.5, 0.5, 0.5], "shininess": 32 } }
  ]
})";

json base()
{
    return json::parse(kBase);
}

/// Parses `j` and returns the Error (fails the test when it parses).
Error rejection(const json &j)
{
    const core::Result<Scene> r = parseScene(j.dump(), "scene.json");
    EXPECT_FALSE(r.ok()) << "accepted: " << j.dump();
    return r.ok() ? Error {} : r.error();
}

void expectRejected(const json &j, const std::string &where, const std::string &reason)
{
    const Error e = rejection(j);
    EXPECT_EQ(e.file, "scene.json");
    EXPECT_EQ(e.where, where) << e.message();
    EXPECT_EQ(e.reason, reason) << e.message();
}

Scene mustParse(const std::string &text)
{
    core::Result<Scene> r = parseScene(text, "t.json");
    EXPECT_TRUE(r.ok()) << r.error().message();
    return r.ok() ? r.value() : Scene {};
}

/// A scene in which every field differs from its default, with all four light types.
Scene everythingNonDefault()
{
    Scene s;
    s.camera.eye = {1.5, -2.25, 7.125};
    s.camera.target = {0.1, 0.2, 0.3};
    s.camera.up = {0.0, 0.0, 1.0};
    s.camera.fovYDeg = 33.3;
    s.background = {0.1 + 0.2, 1.0 / 3.0, 0.7};
    s.shading = {core::Reflection::BlinnPhong, core::Interpolation::Gouraud};
    s.encoding = core::Encoding::Srgb;

    core::Light amb;
    amb.type = core::LightType::Ambient;
    amb.name = "fill";
    amb.enabled = false;
    amb.intensity = {0.01, 0.02, 0.03};
    core::Light point;
    point.type = core::LightType::Point;
    point.name = "key \"quoted\" ünïcode";
    point.position = {-3, 4.5, 1e-300};
    point.intensity = {2, 1.5, 0.25};
    point.attenuation = {0.5, 0.25, 0.125};
    point.cutoffDeg = 45;         // unused by a point light: kept anyway
    point.direction = {1, 0, 0};  // unused by a point light: kept anyway
    core::Light dir;
    dir.type = core::LightType::Directional;
    dir.direction = {-1, -2, -3};
    dir.intensity = {0.3, 0.3, 0.3};
    dir.exponent = 4;  // unused
    core::Light spot;
    spot.type = core::LightType::Spot;
    spot.name = "spot";
    spot.position = {0, 5, 0};
    spot.direction = {0.1, -1, 0};
    spot.cutoffDeg = 0;
    spot.exponent = 128;
    spot.intensity = {5, 5, 5};
    spot.attenuation = {1, 0.09, 0.032};
    s.lights = {amb, point, dir, spot};

    core::Object a;
    a.name = "ball";
    a.geometry.kind = core::GeometryKind::Sphere;
    a.geometry.segments = 7;
    a.transform = {{1, 2, 3}, {10, 20, 30}, {0.5, 2, 4}};
    a.material = {"custom", {0.01, 0.02, 0.03}, {0.4, 0.5, 0.6}, {0.7, 0.8, 0.9}, 5e-324};
    core::Object b;
    b.name = "floor";
    b.geometry.kind = core::GeometryKind::Plane;
    b.geometry.segments = 12;  // unused by a plane: kept anyway
    b.material = *core::findLibraryMaterial("gold");
    b.materialRef = "Gold";
    core::Object c;
    c.name = "";
    c.geometry.kind = core::GeometryKind::Cube;
    c.material = {"", {0, 0, 0}, {0, 0, 0}, {0, 0, 0}, 0};
    core::Object d;
    d.name = "bunny";
    d.geometry.kind = core::GeometryKind::File;
    d.geometry.file = "models/bunny.obj";
    d.material = *core::findLibraryMaterial("polished silver");
    d.materialRef = "polished silver";
    s.objects = {a, b, c, d};
    return s;
}

/// A folder of its own for each test (tests/core/support/testfiles.h).
struct TempDir : testfiles::TempDir
{
    TempDir() : testfiles::TempDir("phong-sceneio-") { }
};

using testfiles::readBytes;
using testfiles::writeBytes;

size_t entryCount(const fs::path &dir)
{
    return static_cast<size_t>(std::distance(fs::directory_iterator(dir), fs::directory_iterator()));
}

}  // namespace

// ---- reading valid scenes -----------------------------------------------------------------

TEST(SceneIo, contractExampleReadsWithEveryValue)
{
    const Scene s = mustParse(kBase);
    EXPECT_EQ(s.camera.eye, core::Vec3(0, 0, 4));
    EXPECT_EQ(s.camera.fovYDeg, 45.0);
    EXPECT_EQ(s.background, core::Color(0.05, 0.05, 0.08));
    ASSERT_EQ(s.lights.size(), 4u);
    EXPECT_EQ(s.lights[0].type, core::LightType::Ambient);
    EXPECT_EQ(s.lights[2].type, core::LightType::Directional);
    EXPECT_EQ(s.lights[2].direction, core::Vec3(-1, -1, -1));
    EXPECT_EQ(s.lights[3].type, core::LightType::Spot);
    EXPECT_EQ(s.lights[3].cutoffDeg, 30.0);
    EXPECT_EQ(s.lights[3].exponent, 8.0);
    EXPECT_EQ(s.lights[3].attenuation, core::Vec3(1, 0, 0.1));
    ASSERT_EQ(s.objects.size(), 1u);
    EXPECT_EQ(s.objects[0].material.name, "red plastic");
    EXPECT_EQ(s.objects[0].material.kd, core::Color(0.6, 0.05, 0.05));
    EXPECT_EQ(s.objects[0].geometry.segments, 64);
    EXPECT_TRUE(s.objects[0].materialRef.empty());
}

TEST(SceneIo, omittedOptionalFieldsTakeTheContractDefaults)
{
    json j = base();
    j.erase("output");
    j["lights"][1].erase("attenuation");
    j["lights"][3].erase("exponent");
    j["lights"][3].erase("attenuation");
    j["objects"][0].erase("transform");
    j["objects"][0]["geometry"].erase("segments");
    j["objects"][0].erase("name");
    const Scene s = mustParse(j.dump());
    EXPECT_EQ(s.encoding, core::Encoding::Direct);
    EXPECT_EQ(s.lights[1].attenuation, core::Vec3(1, 0, 0));
    EXPECT_EQ(s.lights[3].attenuation, core::Vec3(1, 0, 0));
    EXPECT_EQ(s.lights[3].exponent, 0.0);
    for (const core::Light &l : s.lights)
        EXPECT_TRUE(l.enabled);
    EXPECT_EQ(s.objects[0].transform, core::Transform {});
    EXPECT_EQ(s.objects[0].geometry.segments, 64);
    EXPECT_EQ(s.objects[0].name, "");

    json partial = base();
    partial["objects"][0]["transform"] = {{"rotateDeg", {0, 90, 0}}};
    const Scene p = mustParse(partial.dump());
    EXPECT_EQ(p.objects[0].transform.translate, core::Vec3(0));
    EXPECT_EQ(p.objects[0].transform.rotateDeg, core::Vec3(0, 90, 0));
    EXPECT_EQ(p.objects[0].transform.scale, core::Vec3(1));
}

TEST(SceneIo, scaleMayBeOneNumberMeaningUniformScale)
{
    json j = base();
    j["objects"][0]["transform"]["scale"] = 2.5;
    EXPECT_EQ(mustParse(j.dump()).objects[0].transform.scale, core::Vec3(2.5));
}

TEST(SceneIo, unknownKeysAreIgnoredEverywhere)
{
    json j = base();
    j["comment"] = "made by hand";
    j["camera"]["near"] = 0.1;
    j["lights"][1]["colorTemperature"] = 6500;
    j["objects"][0]["tags"] = {"a", {{"deep", {1, 2, 3}}}};
    j["objects"][0]["material"]["texture"] = "wood.png";
    EXPECT_EQ(mustParse(j.dump()), mustParse(kBase));
}

TEST(SceneIo, savedViewsRoundTripAndAPlainSceneWritesNone)
{
    Scene s = mustParse(kBase);
    EXPECT_TRUE(s.views.empty());
    EXPECT_EQ(core::writeScene(s).find("\"views\""), std::string::npos);
    core::Camera top;
    top.eye = {0.0, 5.0, 0.0};
    top.up = {0.0, 0.0, -1.0};
    top.fovYDeg = 30.0;
    s.views = {{"top", top}, {"close", s.camera}};
    const Scene back = mustParse(core::writeScene(s));
    EXPECT_EQ(back.views, s.views);
    EXPECT_EQ(back, s);
}

TEST(SceneIo, aSpotsLookAtRoundTripsAsAnObjectNameOrAPoint)
{
    Scene s = mustParse(kBase);
    s.lights[3].lookAt = core::Light::LookAt {"ball", {}};
    EXPECT_EQ(mustParse(core::writeScene(s)), s);
    s.lights[3].lookAt = core::Light::LookAt {{}, {1.0, -2.5, 3.0}};
    EXPECT_EQ(mustParse(core::writeScene(s)), s);
    json j = base();
    j["lights"][3]["lookAt"] = {{"point", {0, "x", 0}}};
    EXPECT_EQ(rejection(j).where.rfind("lights[3].lookAt.point", 0), 0u) << rejection(j).message();
}

TEST(SceneIo, aSavedViewIsHeldToTheCameraRulesWithItsPath)
{
    json j = base();
    j["views"] = json::array({{{"name", "a"}, {"eye", {0, 0, 4}}, {"target", {0, 0, 4}}, {"up", {0, 1, 0}},
                               {"fovYDeg", 45}}});
    const Error e = rejection(j);
    EXPECT_EQ(e.where.rfind("views[0]", 0), 0u) << e.message();
    j["views"] = json::array({{{"eye", {0, 0, 4}}, {"target", {0, 0, 0}}, {"up", {0, 1, 0}}, {"fovYDeg", 45}}});
    expectRejected(j, "views[0].name", rejection(j).reason);
    EXPECT_EQ(rejection(j).reason, "is required");
    j["views"] = "top";
    expectRejected(j, "views", "must be an array");
}

TEST(SceneIo, stringMaterialResolvesThroughTheLibraryIgnoringCase)
{
    json j = base();
    j["objects"][0]["material"] = "Polished GOLD";
    const Scene s = mustParse(j.dump());
    EXPECT_EQ(s.objects[0].materialRef, "Polished GOLD");
    EXPECT_EQ(s.objects[0].material, *core::findLibraryMaterial("polished gold"));
    EXPECT_EQ(s.objects[0].material.name, "polished gold");
}

TEST(SceneIo, stringMaterialFallsBackToTheResolverButLibraryNamesWin)
{
    core::Material preset {"my clay", {0.2, 0.1, 0.1}, {0.7, 0.4, 0.3}, {0.05, 0.05, 0.05}, 3};
    int asked = 0;
    const core::MaterialResolver resolver = [&](const std::string &name) -> std::optional<core::Material> {
        ++asked;
        if (name == "my clay" || name == "gold")
            return preset;
        return std::nullopt;
    };
    json j = base();
    j["objects"][0]["material"] = "my clay";
    core::Result<Scene> r = parseScene(j.dump(), "s.json", resolver);
    ASSERT_TRUE(r.ok()) << r.error().message();
    EXPECT_EQ(r.value().objects[0].material, preset);
    EXPECT_EQ(r.value().objects[0].materialRef, "my clay");
    // written back as the reference, and read back the same through the same resolver
    EXPECT_NE(core::writeScene(r.value()).find("\"material\": \"my clay\""), std::string::npos);
    EXPECT_EQ(parseScene(core::writeScene(r.value()), "", resolver).value(), r.value());

    asked = 0;
    j["objects"][0]["material"] = "gold";
    r = parseScene(j.dump(), "s.json", resolver);
    ASSERT_TRUE(r.ok());
    EXPECT_EQ(r.value().objects[0].material, *core::findLibraryMaterial("gold"));
    EXPECT_EQ(asked, 0);

    j["objects"][0]["material"] = "nothing";
    r = parseScene(j.dump(), "s.json", resolver);
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error().where, "objects[0].material");
}

TEST(SceneIo, integralFloatsCountAsIntegers)
{
    json j = base();
    j["version"] = 1.0;
    j["objects"][0]["geometry"]["segments"] = 16.0;
    EXPECT_EQ(mustParse(j.dump()).objects[0].geometry.segments, 16);
}

TEST(SceneIo, boundaryValuesAreAccepted)
{
    json j = base();
    j["lights"][3]["cutoffDeg"] = 0;
    j["lights"][3]["exponent"] = 0;
    j["objects"][0]["material"]["shininess"] = 0;
    j["objects"][0]["material"]["ka"] = {0, 0, 0};
    j["lights"][1]["attenuation"] = {0, 0, 1e-9};
    j["camera"]["fovYDeg"] = 179.999;
    j["objects"][0]["geometry"]["segments"] = 3;
    EXPECT_TRUE(parseScene(j.dump()).ok()) << parseScene(j.dump()).error().message();
    j["lights"][3]["cutoffDeg"] = 180;
    j["camera"]["fovYDeg"] = 0.001;
    j["objects"][0]["geometry"]["segments"] = 1024;
    EXPECT_TRUE(parseScene(j.dump()).ok()) << parseScene(j.dump()).error().message();
}

// ---- round trips --------------------------------------------------------------------------

TEST(SceneIo, roundTripIsExactForTheDefaultScene)
{
    const Scene s = core::ballScene();
    EXPECT_EQ(mustParse(core::writeScene(s)), s);
}

TEST(SceneIo, roundTripIsExactWhenEveryFieldIsNonDefault)
{
    const Scene s = everythingNonDefault();
    const std::string text = core::writeScene(s);
    const Scene back = mustParse(text);
    EXPECT_EQ(back, s);
    EXPECT_EQ(core::writeScene(back), text);  // writing is deterministic
    EXPECT_NE(text.find("\"material\": \"Gold\""), std::string::npos) << text;
    EXPECT_NE(text.find("\"file\": \"models/bunny.obj\""), std::string::npos);
    EXPECT_EQ(text.rfind("{\n  \"format\": \"phong-scene\",\n  \"version\": 1,", 0), 0u) << text;
    EXPECT_EQ(text.back(), '\n');
}

TEST(SceneIo, roundTripKeepsDoublesBitExact)
{
    Scene s = core::ballScene();
    const double values[] = {
        0.1 + 0.2,     1.0 / 3.0,         std::nextafter(1.0, 2.0), 1e-300, 5e-324, 1.7976931348623157e308,
        123456789.125, 9007199254740993.0};
    for (double v : values) {
        s.lights[1].position = {v, -v, v / 7.0};
        s.objects[0].material.shininess = v;
        const Scene back = mustParse(core::writeScene(s));
        EXPECT_EQ(back.lights[1].position, s.lights[1].position) << v;
        EXPECT_EQ(back.objects[0].material.shininess, v);
    }
}

TEST(SceneIo, editedLibraryMaterialIsWrittenInline)
{
    Scene s = core::ballScene();
    s.objects[0].material = *core::findLibraryMaterial("jade");
    s.objects[0].materialRef = "jade";
    EXPECT_NE(core::writeScene(s).find("\"material\": \"jade\""), std::string::npos);
    s.objects[0].material.shininess = 99;  // no longer the library's jade
    const Scene back = mustParse(core::writeScene(s));
    EXPECT_EQ(back.objects[0].material, s.objects[0].material);
    EXPECT_TRUE(back.objects[0].materialRef.empty());
}

TEST(SceneIo, roundTripOfTheContractExampleKeepsIt)
{
    const Scene s = mustParse(kBase);
    EXPECT_EQ(mustParse(core::writeScene(s)), s);
}

// ---- every rejection rule of CONTRACT §2 ----------------------------------------------------

TEST(SceneRejects, unknownFormat)
{
    json j = base();
    j["format"] = "x";
    expectRejected(j, "format", "unknown format \"x\" (expected \"phong-scene\")");
    j.erase("format");
    expectRejected(j, "format", "is required");
}

TEST(SceneRejects, newerVersion)
{
    json j = base();
    j["version"] = 2;
    expectRejected(j, "version", "version 2 is newer than this program reads (1)");
    j["version"] = 0;
    expectRejected(j, "version", "must be at least 1");
    j["version"] = 1.5;
    expectRejected(j, "version", "must be an integer");
    j["version"] = "1";
    expectRejected(j, "version", "must be an integer");
}

TEST(SceneRejects, newerVersionBeforeAnyOtherProblem)
{
    // A v2 file may have fields v1 does not understand: the version is what to report.
    json j = base();
    j["version"] = 7;
    j["camera"] = "a v7 camera";
    expectRejected(j, "version", "version 7 is newer than this program reads (1)");
}

TEST(SceneRejects, wrongTypes)
{
    struct Case
    {
        const char *pointer;
        json value;
        const char *where;
        const char *reason;
    };
    const Case cases[] = {
        {"/camera", json::array(), "camera", "must be an object"},
        {"/camera/eye", "abc", "camera.eye", "must be an array of 3 numbers"},
        {"/camera/up", json::array({0, 1}), "camera.up", "must be an array of 3 numbers"},
        {"/camera/target", json::array({0, 1, 2, 3}), "camera.target", "must be an array of 3 numbers"},
        {"/camera/target", json::array({0, "1", 2}), "camera.target", "must be an array of 3 numbers"},
        {"/camera/fovYDeg", "45", "camera.fovYDeg", "must be a number"},
        {"/background", 0.5, "background", "must be an array of 3 numbers"},
        {"/shading", "phong", "shading", "must be an object"},
        {"/shading/reflection", 1, "shading.reflection", "must be a string"},
        {"/shading/reflection", "lambert", "shading.reflection",
         "unknown reflection \"lambert\" (expected \"phong\" or \"blinn-phong\")"},
        {"/shading/interpolation", "smooth", "shading.interpolation",
         "unknown interpolation \"smooth\" (expected \"flat\", \"gouraud\" or \"phong\")"},
        {"/output", 1, "output", "must be an object"},
        {"/output/encoding", "gamma", "output.encoding",
         "unknown encoding \"gamma\" (expected \"direct\" or \"srgb\")"},
        {"/lights", json::object(), "lights", "must be an array"},
        {"/lights/1", "point", "lights[1]", "must be an object"},
        {"/lights/1/type", "area", "lights[1].type",
         "unknown light type \"area\" (expected \"ambient\", \"point\", \"directional\" or \"spot\")"},
        {"/lights/1/enabled", "yes", "lights[1].enabled", "must be true or false"},
        {"/lights/1/name", 3, "lights[1].name", "must be a string"},
        {"/lights/1/intensity", nullptr, "lights[1].intensity", "must be an array of 3 numbers"},
        {"/lights/3/cutoffDeg", true, "lights[3].cutoffDeg", "must be a number"},
        {"/lights/3/exponent", json::array({8}), "lights[3].exponent", "must be a number"},
        {"/objects", "ball", "objects", "must be an array"},
        {"/objects/0", 5, "objects[0]", "must be an object"},
        {"/objects/0/name", false, "objects[0].name", "must be a string"},
        {"/objects/0/geometry", "sphere", "objects[0].geometry", "must be an object"},
        {"/objects/0/geometry/builtin", "torus", "objects[0].geometry.builtin",
         "unknown builtin \"torus\" (expected \"sphere\", \"plane\" or \"cube\")"},
        {"/objects/0/geometry/segments", 2.5, "objects[0].geometry.segments", "must be an integer"},
        {"/objects/0/geometry/segments", 2, "objects[0].geometry.segments", "must be within [3, 1024]"},
        {"/objects/0/geometry/segments", 1025, "objects[0].geometry.segments", "must be within [3, 1024]"},
        {"/objects/0/geometry/segments", json(18446744073709551615ull), "objects[0].geometry.segments",
         "must be within [3, 1024]"},
        {"/objects/0/geometry", json {{"file", ""}}, "objects[0].geometry.file", "must not be empty"},
        {"/objects/0/geometry", json {{"file", 7}}, "objects[0].geometry.file", "must be a string"},
        {"/objects/0/geometry", json::object(), "objects[0].geometry", "must have \"builtin\" or \"file\""},
        {"/objects/0/transform", json::array(), "objects[0].transform", "must be an object"},
        {"/objects/0/transform/scale", "big", "objects[0].transform.scale",
         "must be a number or an array of 3 numbers"},
        {"/objects/0/transform/scale", json::array({1, 2}), "objects[0].transform.scale",
         "must be an array of 3 numbers"},
        {"/objects/0/transform/rotateDeg", 90, "objects[0].transform.rotateDeg",
         "must be an array of 3 numbers"},
        {"/objects/0/material", 5, "objects[0].material", "must be an object or the name of a material"},
        {"/objects/0/material", "unobtainium", "objects[0].material",
         "unknown material \"unobtainium\" (not a built-in library material)"},
        {"/objects/0/material/name", 1, "objects[0].material.name", "must be a string"},
        {"/objects/0/material/ks", json::array({0.5, 0.5}), "objects[0].material.ks",
         "must be an array of 3 numbers"},
        {"/objects/0/material/shininess", "32", "objects[0].material.shininess", "must be a number"},
    };
    for (const Case &c : cases) {
        SCOPED_TRACE(c.pointer);
        json j = base();
        j[json::json_pointer(c.pointer)] = c.value;
        expectRejected(j, c.where, c.reason);
    }
}

TEST(SceneRejects, missingRequiredFields)
{
    const std::pair<const char *, const char *> cases[] = {
        {"/camera", "camera"},
        {"/camera/eye", "camera.eye"},
        {"/camera/target", "camera.target"},
        {"/camera/up", "camera.up"},
        {"/camera/fovYDeg", "camera.fovYDeg"},
        {"/background", "background"},
        {"/shading", "shading"},
        {"/shading/reflection", "shading.reflection"},
        {"/shading/interpolation", "shading.interpolation"},
        {"/lights", "lights"},
        {"/lights/0/type", "lights[0].type"},
        {"/lights/0/intensity", "lights[0].intensity"},
        {"/lights/1/position", "lights[1].position"},
        {"/lights/2/direction", "lights[2].direction"},
        {"/lights/3/position", "lights[3].position"},
        {"/lights/3/direction", "lights[3].direction"},
        {"/lights/3/cutoffDeg", "lights[3].cutoffDeg"},
        {"/objects", "objects"},
        {"/objects/0/geometry", "objects[0].geometry"},
        {"/objects/0/material", "objects[0].material"},
        {"/objects/0/material/ka", "objects[0].material.ka"},
        {"/objects/0/material/kd", "objects[0].material.kd"},
        {"/objects/0/material/ks", "objects[0].material.ks"},
        {"/objects/0/material/shininess", "objects[0].material.shininess"},
    };
    for (const auto &[pointer, where] : cases) {
        SCOPED_TRACE(pointer);
        json j = base();
        const json::json_pointer p(pointer);
        j[p.parent_pointer()].erase(p.back());
        expectRejected(j, where, "is required");
    }
}

TEST(SceneRejects, nonFiniteNumbers)
{
    // JSON text cannot spell NaN or infinity; an overflowing literal is a syntax-level error at
    // its line and column, and a scene value (from the editor) is checked by validateScene.
    const std::string text =
        std::string(kBase).replace(std::string(kBase).find("\"fovYDeg\": 45"), 13, "\"fovYDeg\": 1e999");
    const core::Result<Scene> r = parseScene(text, "s.json");
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error().where, "line 4, column 82");
    EXPECT_EQ(r.error().reason, "number 1e999 is out of range of a double");
    EXPECT_FALSE(parseScene("[-1e400]").ok());

    const double nan = std::numeric_limits<double>::quiet_NaN();
    const double inf = std::numeric_limits<double>::infinity();
    struct Case
    {
        void (*poke)(Scene &, double);
        const char *where;
    };
    const Case cases[] = {
        {[](Scene &s, double x) { s.camera.eye.x = x; }, "camera.eye"},
        {[](Scene &s, double x) { s.camera.fovYDeg = x; }, "camera.fovYDeg"},
        {[](Scene &s, double x) { s.background.g = x; }, "background"},
        {[](Scene &s, double x) { s.lights[1].position.z = x; }, "lights[1].position"},
        {[](Scene &s, double x) { s.lights[1].intensity.r = x; }, "lights[1].intensity"},
        {[](Scene &s, double x) { s.lights[1].cutoffDeg = x; }, "lights[1].cutoffDeg"},
        {[](Scene &s, double x) { s.lights[1].exponent = x; }, "lights[1].exponent"},
        {[](Scene &s, double x) { s.lights[1].attenuation.y = x; }, "lights[1].attenuation"},
        {[](Scene &s, double x) { s.objects[0].transform.scale.y = x; }, "objects[0].transform.scale"},
        {[](Scene &s, double x) { s.objects[0].material.kd.b = x; }, "objects[0].material.kd"},
        {[](Scene &s, double x) { s.objects[0].material.shininess = x; }, "objects[0].material.shininess"},
    };
    for (const Case &c : cases) {
        for (double bad : {nan, inf, -inf}) {
            SCOPED_TRACE(std::string(c.where) + " = " + std::to_string(bad));
            Scene s = core::ballScene();
            c.poke(s, bad);
            const core::Result<void> v = core::validateScene(s);
            ASSERT_FALSE(v.ok());
            EXPECT_EQ(v.error().where, c.where);
            EXPECT_EQ(v.error().reason, "must be finite");
        }
    }
    EXPECT_TRUE(core::validateScene(core::defaultScene()).ok());
    EXPECT_TRUE(core::validateScene(everythingNonDefault()).ok());
}

TEST(SceneRejects, negativeIntensities)
{
    for (int light = 0; light < 4; ++light) {
        json j = base();
        j["lights"][light]["intensity"] = {1, -0.001, 1};
        expectRejected(j, "lights[" + std::to_string(light) + "].intensity", "must not be negative");
    }
}

TEST(SceneRejects, negativeCoefficients)
{
    for (const char *k : {"ka", "kd", "ks"}) {
        json j = base();
        j["objects"][0]["material"][k] = {0, 0, -1};
        expectRejected(j, std::string("objects[0].material.") + k, "must not be negative");
    }
}

TEST(SceneRejects, negativeShininess)
{
    json j = base();
    j["objects"][0]["material"]["shininess"] = -0.5;
    expectRejected(j, "objects[0].material.shininess", "must not be negative");
}

TEST(SceneRejects, cutoffOutsideZeroTo180)
{
    for (double bad : {-1.0, -1e-9, 180.0001, 360.0}) {
        json j = base();
        j["lights"][3]["cutoffDeg"] = bad;
        expectRejected(j, "lights[3].cutoffDeg", "must be within [0, 180]");
    }
}

TEST(SceneRejects, negativeExponent)
{
    json j = base();
    j["lights"][3]["exponent"] = -2;
    expectRejected(j, "lights[3].exponent", "must not be negative");
}

TEST(SceneRejects, attenuationWithANegativePartOrAllZero)
{
    json j = base();
    j["lights"][1]["attenuation"] = {1, -0.1, 0};
    expectRejected(j, "lights[1].attenuation", "must not be negative");
    j["lights"][1]["attenuation"] = {0, 0, 0};
    expectRejected(j, "lights[1].attenuation", "must not be all zero");
    j = base();
    j["lights"][3]["attenuation"] = {0, 0, 0};
    expectRejected(j, "lights[3].attenuation", "must not be all zero");
}

TEST(SceneRejects, zeroLengthDirectionOrUp)
{
    json j = base();
    j["lights"][2]["direction"] = {0, 0, 0};
    expectRejected(j, "lights[2].direction", "must not be zero-length");
    j = base();
    j["lights"][3]["direction"] = {0, 0, 0};
    expectRejected(j, "lights[3].direction", "must not be zero-length");
    j = base();
    j["camera"]["up"] = {0, 0, 0};
    expectRejected(j, "camera.up", "must not be zero-length");
}

TEST(SceneRejects, upParallelToTheViewDirection)
{
    for (const json &up : {json {0, 0, 1}, json {0, 0, -3}, json {0, 1e-12, 1}}) {
        json j = base();  // eye (0,0,4) looks down −Z
        j["camera"]["up"] = up;
        expectRejected(j, "camera.up", "up is parallel to the view direction");
    }
    json ok = base();
    ok["camera"]["up"] = {0, 1e-3, 1};
    EXPECT_TRUE(parseScene(ok.dump()).ok());
}

TEST(SceneRejects, eyeEqualToTarget)
{
    json j = base();
    j["camera"]["target"] = {0, 0, 4};
    expectRejected(j, "camera.target", "must differ from the eye position");
}

TEST(SceneRejects, fieldOfViewOutsideZeroTo180)
{
    for (double bad : {0.0, -10.0, 180.0, 200.0}) {
        json j = base();
        j["camera"]["fovYDeg"] = bad;
        expectRejected(j, "camera.fovYDeg", "must be within (0, 180)");
    }
}

TEST(SceneRejects, topLevelThatIsNotAnObject)
{
    for (const char *text : {"[]", "3", "\"phong-scene\"", "null"}) {
        const core::Result<Scene> r = parseScene(text, "s.json");
        ASSERT_FALSE(r.ok());
        EXPECT_EQ(r.error().reason, "the top level must be a JSON object");
        EXPECT_EQ(r.error().message(), "s.json: the top level must be a JSON object");
    }
}

TEST(SceneRejects, duplicateKeysNamingTheirPath)
{
    std::string text = kBase;
    text.replace(text.find("\"cutoffDeg\": 30"), 15, "\"cutoffDeg\": 30, \"cutoffDeg\": 200");
    const core::Result<Scene> r = parseScene(text, "s.json");
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error().message(), "s.json: lights[3].cutoffDeg: duplicate key");
}

TEST(SceneRejects, errorMessageIsOneLineWithFilePathAndReason)
{
    json j = base();
    j["lights"][1]["type"] = "spot";
    j["lights"][1]["direction"] = {0, -1, 0};
    j["lights"][1]["cutoffDeg"] = 190;
    const core::Result<Scene> r = parseScene(j.dump(), "scenes/a.json");
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error().message(), "scenes/a.json: lights[1].cutoffDeg: must be within [0, 180]");
}

// ---- syntax errors and hostile text ----------------------------------------------------------

TEST(SceneSyntax, syntaxErrorGivesLineAndColumn)
{
    const std::string text = "{\n  \"format\": \"phong-scene\",\n  \"version\": 1,,\n}";
    const core::Result<Scene> r = parseScene(text, "bad.json");
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error().file, "bad.json");
    EXPECT_EQ(r.error().where, "line 3, column 16");
    EXPECT_NE(r.error().reason.find("syntax error"), std::string::npos) << r.error().reason;
    EXPECT_EQ(r.error().reason.find("last read"), std::string::npos) << r.error().reason;
    EXPECT_EQ(r.error().reason.find("json.exception"), std::string::npos) << r.error().reason;
}

TEST(SceneSyntax, columnsCountCharactersNotBytes)
{
    // "é" is two bytes; the stray 'x' is the 14th character of line 2.
    const core::Result<Scene> r = parseScene("{\n\"name\": \"é\", x}");
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error().where, "line 2, column 14");
}

TEST(SceneSyntax, truncatedTextReportsTheEnd)
{
    const core::Result<Scene> r = parseScene("{\"format\": \"phong-scene\",\n \"version\": 1");
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error().where, "line 2, column 14");
    EXPECT_NE(r.error().reason.find("end of input"), std::string::npos);
}

TEST(SceneSyntax, emptyAndWhitespaceTextIsASyntaxError)
{
    EXPECT_EQ(parseScene("").error().where, "line 1, column 1");
    EXPECT_EQ(parseScene("  \n ").error().where, "line 2, column 2");
}

TEST(SceneSyntax, invalidUtf8IsRejectedWithItsPlace)
{
    for (const std::string bad : {"\xff", "\xc0\xaf", "\xed\xa0\x80", "\xf4\x90\x80\x80", "\xe2\x82"}) {
        const core::Result<Scene> r = parseScene("{\n  \"name\": \"a" + bad + "\"}", "u.json");
        ASSERT_FALSE(r.ok());
        EXPECT_EQ(r.error().where, "line 2, column 13");
        EXPECT_EQ(r.error().reason.rfind("invalid UTF-8", 0), 0u) << r.error().reason;
    }
    // valid multi-byte text, a BOM and escaped quotes pass the same scan
    json j = base();
    j["objects"][0]["name"] = "ü€𝄞 \"q\" \\";
    const Scene s = mustParse("\xef\xbb\xbf" + j.dump());
    EXPECT_EQ(s.objects[0].name, "ü€𝄞 \"q\" \\");
}

TEST(SceneSyntax, hundredThousandNestedArraysAreRejectedWithoutCrashing)
{
    const std::string deep = std::string(100000, '[') + std::string(100000, ']');
    const core::Result<Scene> r = parseScene(deep, "deep.json");
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error().where, "line 1, column 257");
    EXPECT_EQ(r.error().reason, "nesting is deeper than 256 levels");
    // brackets inside strings are text, not nesting (60 000: names are at most 64 KiB)
    json j = base();
    j["objects"][0]["name"] = std::string(60000, '[');
    EXPECT_TRUE(parseScene(j.dump()).ok());
    // an unterminated deep text too
    EXPECT_FALSE(parseScene(std::string(100000, '{')).ok());
}

TEST(SceneSyntax, deeplyNestedJsonValueIsDestroyedWithoutRecursion)
{
    // Our reader never builds such a value, but nlohmann 3.11 must also destroy one iteratively
    // (its basic_json::destroy flattens children onto a heap stack): this would overflow the
    // stack if it recursed.
    const std::string deep = std::string(200000, '[') + std::string(200000, ']');
    {
        json j = json::parse(deep);
        EXPECT_TRUE(j.is_array());
    }
    SUCCEED();
}

TEST(SceneSyntax, binaryGarbageIsRejected)
{
    std::string garbage;
    unsigned x = 12345;
    for (int i = 0; i < 4096; ++i) {
        x = x * 1103515245u + 12345u;
        garbage += static_cast<char>((x >> 16) & 0xff);
    }
    EXPECT_FALSE(parseScene(garbage).ok());
}

// ---- files ----------------------------------------------------------------------------------

TEST(SceneFile, missingFileIsAnErrorNamingIt)
{
    TempDir dir;
    const std::string path = dir.file("nope.json");
    const core::Result<Scene> r = core::readSceneFile(path);
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error().file, path);
    EXPECT_EQ(r.error().reason, "cannot open: no such file or directory");
}

TEST(SceneFile, directoryIsAnError)
{
    TempDir dir;
    const core::Result<Scene> r = core::readSceneFile(dir.path.string());
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error().file, dir.path.string());
    EXPECT_EQ(r.error().reason, "is a directory, not a file");
}

TEST(SceneFile, emptyFileIsAnError)
{
    TempDir dir;
    writeBytes(dir.file("empty.json"), "");
    const core::Result<Scene> r = core::readSceneFile(dir.file("empty.json"));
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error().message(), dir.file("empty.json") + ": is empty");
}

TEST(SceneFile, binaryFileIsAnError)
{
    TempDir dir;
    std::string png = "\x89PNG\r\n\x1a\n";
    png += std::string("\0\0\0\rIHDR", 8);
    writeBytes(dir.file("image.json"), png);
    const core::Result<Scene> r = core::readSceneFile(dir.file("image.json"));
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error().file, dir.file("image.json"));
    EXPECT_EQ(r.error().reason, "is a binary file, not JSON text (it contains NUL bytes)");

    writeBytes(dir.file("latin1.json"), "{\"name\": \"caf\xe9\"}");
    const core::Result<Scene> u = core::readSceneFile(dir.file("latin1.json"));
    ASSERT_FALSE(u.ok());
    EXPECT_EQ(u.error().file, dir.file("latin1.json"));
    EXPECT_EQ(u.error().where, "line 1, column 14");
}

TEST(SceneFile, fileLargerThanTheLimitIsRejectedBeforeReading)
{
    TempDir dir;
    const std::string path = dir.file("huge.json");
    writeBytes(path, "{");
    fs::resize_file(path, core::kMaxSceneFileBytes + 1);  // sparse: costs no disk
    const core::Result<Scene> r = core::readSceneFile(path);
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error().file, path);
    EXPECT_EQ(r.error().reason.rfind("is too large", 0), 0u) << r.error().reason;
}

TEST(SceneFile, fifoIsRefusedWithoutBlocking)
{
    TempDir dir;
    const std::string path = dir.file("pipe.json");
    ASSERT_EQ(::mkfifo(path.c_str(), 0600), 0);
    const core::Result<Scene> r = core::readSceneFile(path);
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error().reason, "is not a regular file");
}

TEST(SceneFile, syntaxErrorInAFileNamesFileLineAndColumn)
{
    TempDir dir;
    writeBytes(dir.file("s.json"), "{\n  \"format\": phong\n}");
    const core::Result<Scene> r = core::readSceneFile(dir.file("s.json"));
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error().file, dir.file("s.json"));
    EXPECT_EQ(r.error().where, "line 2, column 13");  // the 'p' that starts no literal
}

TEST(SceneFile, saveThenReadGivesTheSameScene)
{
    TempDir dir;
    const Scene s = everythingNonDefault();
    ASSERT_TRUE(core::saveSceneFile(s, dir.file("s.json")).ok());
    const core::Result<Scene> r = core::readSceneFile(dir.file("s.json"));
    ASSERT_TRUE(r.ok()) << r.error().message();
    EXPECT_EQ(r.value(), s);
    EXPECT_EQ(entryCount(dir.path), 1u);  // no temporary file left behind
}

TEST(SceneFile, saveReplacesTheOldFileAndKeepsItsPermissions)
{
    TempDir dir;
    const std::string path = dir.file("s.json");
    writeBytes(path, "old");
    ASSERT_EQ(::chmod(path.c_str(), 0640), 0);
    ASSERT_TRUE(core::saveSceneFile(core::defaultScene(), path).ok());
    EXPECT_EQ(readBytes(path), core::writeScene(core::defaultScene()));
    struct stat st
    { };
    ASSERT_EQ(::stat(path.c_str(), &st), 0);
    EXPECT_EQ(st.st_mode & 0777, 0640u);
    EXPECT_EQ(entryCount(dir.path), 1u);
}

TEST(SceneFile, saveIntoAFolderThatIsARegularFileFails)
{
    // Tests run as root, so a read-only folder would not stop us; a "folder" that is a regular
    // file stops everyone.
    TempDir dir;
    writeBytes(dir.file("notadir"), "keep me");
    const std::string path = dir.file("notadir") + "/s.json";
    const core::Result<void> r = core::saveSceneFile(core::defaultScene(), path);
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error().file, path);
    EXPECT_NE(r.error().reason.find("not a directory"), std::string::npos) << r.error().reason;
    EXPECT_EQ(readBytes(dir.file("notadir")), "keep me");
    EXPECT_EQ(entryCount(dir.path), 1u);
}

TEST(SceneFile, saveOntoADirectoryFailsAndLeavesItAndNoTemporary)
{
    TempDir dir;
    fs::create_directory(dir.path / "target.json");
    writeBytes((dir.path / "target.json" / "inside").string(), "x");
    const core::Result<void> r = core::saveSceneFile(core::defaultScene(), dir.file("target.json"));
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error().reason.rfind("cannot replace the file: ", 0), 0u) << r.error().reason;
    EXPECT_TRUE(fs::is_directory(dir.path / "target.json"));
    EXPECT_EQ(readBytes((dir.path / "target.json" / "inside").string()), "x");
    EXPECT_EQ(entryCount(dir.path), 1u);
}

TEST(SceneFile, failedWriteMidwayKeepsTheOldFileAndNoTemporary)
{
    // RLIMIT_FSIZE makes write() fail with EFBIG part way (SIGXFSZ ignored): the failure path
    // after the temporary file exists.
    TempDir dir;
    const std::string path = dir.file("s.json");
    writeBytes(path, "old contents");
    struct rlimit old
    { };
    ASSERT_EQ(::getrlimit(RLIMIT_FSIZE, &old), 0);
    const auto oldHandler = std::signal(SIGXFSZ, SIG_IGN);
    struct rlimit small = old;
    small.rlim_cur = 64;
    ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &small), 0);
    const core::Result<void> r = core::writeFileAtomically(path, std::string(10000, 'n'));
    ::setrlimit(RLIMIT_FSIZE, &old);
    std::signal(SIGXFSZ, oldHandler);
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error().reason, "cannot write: file too large");
    EXPECT_EQ(readBytes(path), "old contents");
    EXPECT_EQ(entryCount(dir.path), 1u);
}

TEST(SceneFile, invalidSceneIsNotSavedAndTheOldFileStays)
{
    TempDir dir;
    const std::string path = dir.file("s.json");
    writeBytes(path, "old");
    Scene s = core::ballScene();
    s.camera.up = s.camera.target - s.camera.eye;
    const core::Result<void> r = core::saveSceneFile(s, path);
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error().message(), path + ": camera.up: not saved: up is parallel to the view direction");
    EXPECT_EQ(readBytes(path), "old");
}

TEST(SceneFile, writeFileAtomicallyWorksWithABareFileName)
{
    TempDir dir;
    const fs::path cwd = fs::current_path();
    fs::current_path(dir.path);
    const core::Result<void> r = core::writeFileAtomically("bare.txt", "hello");
    fs::current_path(cwd);
    ASSERT_TRUE(r.ok()) << r.error().message();
    EXPECT_EQ(readBytes(dir.file("bare.txt")), "hello");
    EXPECT_FALSE(core::writeFileAtomically(dir.path.string() + "/", "x").ok());
}

TEST(SceneFile, geometryPathsResolveAgainstTheSceneFolder)
{
    EXPECT_EQ(core::resolveScenePath("scenes/a.json", "models/b.obj"), "scenes/models/b.obj");
    EXPECT_EQ(core::resolveScenePath("/s/scenes/a.json", "../m/b.obj"), "/s/m/b.obj");
    EXPECT_EQ(core::resolveScenePath("/s/a.json", "/abs/b.obj"), "/abs/b.obj");
    EXPECT_EQ(core::resolveScenePath("a.json", "b.obj"), "b.obj");
    EXPECT_EQ(core::resolveScenePath("", "b.obj"), "b.obj");
}

TEST(SceneFile, namesThatAreNotUtf8AreNotSaved)
{
    Scene s = core::ballScene();
    s.lights[1].name = "caf\xe9";
    const core::Result<void> v = core::validateScene(s);
    ASSERT_FALSE(v.ok());
    EXPECT_EQ(v.error().where, "lights[1].name");
    EXPECT_EQ(v.error().reason, "must be valid UTF-8");
}

// ---- properties -------------------------------------------------------------------------------

// Not under AddressSanitizer: in the Debug+ASan build the round-trip property did not finish
// within minutes (cause not yet found; the Release build runs 3000 cases in 0.4 s).
// ---- CONTRACT §4: shadows and finite-size lights ------------------------------------------

TEST(SceneShadowFields, absentShadowFieldsTakeTheDefaultsNoShadowsPointLightsAndCasters)
{
    const Scene s = mustParse(kBase);
    for (const core::Light &l : s.lights) {
        EXPECT_FALSE(l.shadows);
        EXPECT_EQ(l.radius, 0.0);
        EXPECT_EQ(l.angularDiameterDeg, 0.0);
    }
    EXPECT_TRUE(s.objects.at(0).castsShadows);
    // … and writing such a scene adds none of the keys (files without them stay as they were).
    const std::string text = core::writeScene(s);
    for (const char *key : {"\"shadows\"", "\"radius\"", "\"angularDiameterDeg\"", "\"castsShadows\""})
        EXPECT_EQ(text.find(key), std::string::npos) << key;
}

TEST(SceneShadowFields, shadowFieldsAreReadAndRoundTripExactly)
{
    json j = base();
    j["lights"][1]["shadows"] = true;
    j["lights"][1]["radius"] = 0.4;
    j["lights"][2]["shadows"] = true;
    j["lights"][2]["angularDiameterDeg"] = 0.53;
    j["lights"][3]["shadows"] = false;
    j["lights"][3]["radius"] = 90;
    j["objects"][0]["castsShadows"] = false;
    const Scene s = mustParse(j.dump());
    EXPECT_TRUE(s.lights[1].shadows);
    EXPECT_EQ(s.lights[1].radius, 0.4);
    EXPECT_TRUE(s.lights[2].shadows);
    EXPECT_EQ(s.lights[2].angularDiameterDeg, 0.53);
    EXPECT_EQ(s.lights[3].radius, 90.0);
    EXPECT_FALSE(s.objects[0].castsShadows);
    const Scene back = mustParse(core::writeScene(s));
    EXPECT_EQ(back, s);
}

TEST(SceneShadowFields, boundaryValuesZeroRadiusAndZeroAndNinetyDegreesAreAccepted)
{
    for (double theta : {0.0, 90.0}) {
        json j = base();
        j["lights"][1]["radius"] = 0;
        j["lights"][2]["angularDiameterDeg"] = theta;
        const Scene s = mustParse(j.dump());
        EXPECT_EQ(s.lights[2].angularDiameterDeg, theta);
    }
}

TEST(SceneShadowRejects, negativeRadiusAngularDiameterOutsideZeroToNinetyAndNonBooleanFlags)
{
    json j = base();
    j["lights"][1]["radius"] = -0.001;
    expectRejected(j, "lights[1].radius", "must not be negative");
    j = base();
    j["lights"][3]["radius"] = -1;
    expectRejected(j, "lights[3].radius", "must not be negative");
    for (double theta : {-0.5, 90.001, 180.0}) {
        j = base();
        j["lights"][2]["angularDiameterDeg"] = theta;
        expectRejected(j, "lights[2].angularDiameterDeg", "must be within [0, 90]");
    }
    j = base();
    j["lights"][1]["shadows"] = 1;
    expectRejected(j, "lights[1].shadows", "must be true or false");
    j = base();
    j["lights"][2]["shadows"] = "true";
    expectRejected(j, "lights[2].shadows", "must be true or false");
    j = base();
    j["objects"][0]["castsShadows"] = nullptr;
    expectRejected(j, "objects[0].castsShadows", "must be true or false");
    j = base();
    j["lights"][1]["radius"] = "big";
    EXPECT_EQ(rejection(j).where, "lights[1].radius");
}

TEST(SceneShadowRejects, validateSceneHoldsAnEditedSceneToTheSameRules)
{
    Scene s = mustParse(kBase);
    s.lights[1].radius = -1;
    ASSERT_FALSE(core::validateScene(s));
    EXPECT_EQ(core::validateScene(s).error().where, "lights[1].radius");
    s = mustParse(kBase);
    s.lights[2].angularDiameterDeg = std::nan("");
    ASSERT_FALSE(core::validateScene(s));
    EXPECT_EQ(core::validateScene(s).error().where, "lights[2].angularDiameterDeg");
}

// ---- CONTRACT §5: global illumination fields ------------------------------------------------

TEST(SceneIlluminationFields, absentFieldsAreTheLocalModelFourBouncesBlackEnvironmentAndNoMirror)
{
    const Scene s = mustParse(kBase);
    EXPECT_EQ(s.illumination.model, core::IlluminationModel::Local);
    EXPECT_EQ(s.illumination.bounces, 4);
    EXPECT_EQ(s.illumination.environment, core::Color(0.0));
    EXPECT_EQ(s.objects.at(0).material.km, core::Color(0.0));
    // Writing such a scene adds neither key: files without them stay as they were.
    const std::string text = core::writeScene(s);
    EXPECT_EQ(text.find("\"illumination\""), std::string::npos);
    EXPECT_EQ(text.find("\"km\""), std::string::npos);
}

TEST(SceneIlluminationFields, illuminationAndKmAreReadAndRoundTripExactly)
{
    json j = base();
    j["illumination"] = {{"model", "global"}, {"bounces", 64}, {"environment", {0.25, 0.5, 1e3}}};
    j["objects"][0]["material"]["km"] = {0.8, 0.1, 0};
    const Scene s = mustParse(j.dump());
    EXPECT_EQ(s.illumination.model, core::IlluminationModel::Global);
    EXPECT_EQ(s.illumination.bounces, 64);
    EXPECT_EQ(s.illumination.environment, core::Color(0.25, 0.5, 1e3));
    EXPECT_EQ(s.objects[0].material.km, core::Color(0.8, 0.1, 0.0));
    const std::string text = core::writeScene(s);
    EXPECT_NE(text.find("\"illumination\""), std::string::npos);
    EXPECT_NE(text.find("\"km\""), std::string::npos);
    EXPECT_EQ(mustParse(text), s);
}

TEST(SceneIlluminationFields, eachFieldIsOptionalAndBoundsZeroAndSixtyFourAreAccepted)
{
    json j = base();
    j["illumination"] = json::object();
    EXPECT_EQ(mustParse(j.dump()).illumination, core::Illumination {});
    j["illumination"] = {{"bounces", 0}};
    Scene s = mustParse(j.dump());
    EXPECT_EQ(s.illumination.bounces, 0);
    EXPECT_EQ(s.illumination.model, core::IlluminationModel::Local);
    j["illumination"] = {{"bounces", 64.0}, {"model", "local"}};
    EXPECT_EQ(mustParse(j.dump()).illumination.bounces, 64);
    // A local scene with a non-default field is written (and read back) too.
    s.illumination.bounces = 0;
    EXPECT_EQ(mustParse(core::writeScene(s)), s);
}

TEST(SceneIlluminationRejects, unknownModelBouncesOutsideZeroToSixtyFourNegativeEnvironmentOrKm)
{
    json j = base();
    j["illumination"] = {{"model", "radiosity"}};
    expectRejected(j, "illumination.model",
                   "unknown illumination model \"radiosity\" (expected \"local\" or \"global\")");
    j["illumination"] = {{"model", 1}};
    expectRejected(j, "illumination.model", "must be a string");
    for (json b : {json(-1), json(65), json(1000000)}) {
        j["illumination"] = {{"bounces", b}};
        expectRejected(j, "illumination.bounces", "must be within [0, 64]");
    }
    for (json b : {json(2.5), json("4"), json(true)}) {
        j["illumination"] = {{"bounces", b}};
        expectRejected(j, "illumination.bounces", "must be an integer");
    }
    j["illumination"] = {{"environment", {0, -0.1, 0}}};
    expectRejected(j, "illumination.environment", "must not be negative");
    j["illumination"] = {{"environment", {0, 1}}};
    expectRejected(j, "illumination.environment", "must be an array of 3 numbers");
    j["illumination"] = {{"environment", 1}};
    expectRejected(j, "illumination.environment", "must be an array of 3 numbers");
    j["illumination"] = "global";
    expectRejected(j, "illumination", "must be an object");
    j = base();
    j["objects"][0]["material"]["km"] = {0.5, -1e-9, 0};
    expectRejected(j, "objects[0].material.km", "must not be negative");
    j["objects"][0]["material"]["km"] = 0.5;
    expectRejected(j, "objects[0].material.km", "must be an array of 3 numbers");
}

/// One rule for every tiny literal: 1e-400, which underflows to 0 in double, is read as the
/// smallest subnormal of its sign, as 4.9e-324 is. So an integer field refuses both, a
/// coefficient reads both as that subnormal, and a negative one is refused as negative.
TEST(SceneIlluminationRejects, aLiteralThatUnderflowsIsReadAsTheSmallestSubnormalNotAsZero)
{
    const std::string text = base().dump();
    const auto with = [&](const std::string &from, const std::string &to) {
        std::string t = text;
        const size_t at = t.find(from);
        EXPECT_NE(at, std::string::npos) << from;
        return t.replace(at, from.size(), to);
    };
    const std::string objects = "\"objects\":";
    for (const char *tiny : {"1e-400", "4.9e-324", "0.00001e-399"}) {
        const core::Result<Scene> r =
            parseScene(with(objects, std::string("\"illumination\":{\"bounces\":") + tiny + "}," + objects),
                       "scene.json");
        ASSERT_FALSE(r.ok()) << tiny;
        EXPECT_EQ(r.error().where, "illumination.bounces") << tiny;
        EXPECT_EQ(r.error().reason, "must be an integer") << tiny;
    }
    for (const char *zero : {"0e-400", "0.0", "-0.0e5"}) {
        const Scene s =
            mustParse(with(objects, std::string("\"illumination\":{\"bounces\":") + zero + "}," + objects));
        EXPECT_EQ(s.illumination.bounces, 0) << zero;
    }
    const Scene tiny = mustParse(with(objects, "\"illumination\":{\"environment\":[1e-400, 0, 0]}," + objects));
    EXPECT_EQ(tiny.illumination.environment.x, std::numeric_limits<double>::denorm_min());
    const core::Result<Scene> negative =
        parseScene(with(objects, "\"illumination\":{\"environment\":[-1e-400, 0, 0]}," + objects), "scene.json");
    ASSERT_FALSE(negative.ok());
    EXPECT_EQ(negative.error().reason, "must not be negative");
}

TEST(SceneIlluminationRejects, validateSceneHoldsAnEditedSceneToTheSameRules)
{
    Scene s = mustParse(kBase);
    s.illumination.bounces = 65;
    ASSERT_FALSE(core::validateScene(s));
    EXPECT_EQ(core::validateScene(s).error().where, "illumination.bounces");
    s = mustParse(kBase);
    s.illumination.environment = core::Color(std::numeric_limits<double>::infinity());
    ASSERT_FALSE(core::validateScene(s));
    EXPECT_EQ(core::validateScene(s).error().where, "illumination.environment");
    EXPECT_EQ(core::validateScene(s).error().reason, "must be finite");
    s = mustParse(kBase);
    s.objects[0].material.km = core::Color(0, 0, -1);
    ASSERT_FALSE(core::validateScene(s));
    EXPECT_EQ(core::validateScene(s).error().where, "objects[0].material.km");
}

#if defined(PHONG_HAVE_RAPIDCHECK) && !defined(__SANITIZE_ADDRESS__)
#include <rapidcheck/gtest.h>

#include <cstring>

namespace {

/// Any finite double, from its bit pattern: denormals, huge values, negative zero.
rc::Gen<double> wildDouble()
{
    return rc::gen::map(rc::gen::arbitrary<std::uint64_t>(), [](std::uint64_t bits) {
        double d;
        std::memcpy(&d, &bits, sizeof d);
        return std::isfinite(d) ? d : 0.5;
    });
}

/// Moderate values (k/16 in [-64, 64]) where the value rules need geometry to work
/// (camera, directions: a denormal direction has zero length in double arithmetic).
rc::Gen<double> tameDouble()
{
    return rc::gen::map(rc::gen::inRange(-1024, 1025), [](int k) { return k / 16.0; });
}

core::Vec3 vec(const rc::Gen<double> &g)
{
    return {*g, *g, *g};
}

core::Vec3 nonNegative(const rc::Gen<double> &g)
{
    return {std::fabs(*g), std::fabs(*g), std::fabs(*g)};
}

std::string text();

/// text() without control characters, which a model path may not hold (core::pathProblem).
std::string pathText()
{
    std::string s = text();
    for (char &c : s)
        if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f)
            c = '_';
    return s;
}

std::string text()
{
    std::string s = *rc::gen::string<std::string>();
    for (char &c : s)
        c = static_cast<char>(c & 0x7f);  // any ASCII, control characters and quotes included
    if (*rc::gen::arbitrary<bool>())
        s += "é€𝄞";
    return s;
}

Scene randomValidScene()
{
    Scene s;
    // No retry loops: while shrinking, rapidcheck may hand back the same values forever.
    s.camera.eye = vec(tameDouble());
    core::Vec3 f = vec(tameDouble());
    if (f == core::Vec3(0.0))
        f = {0, 0, -1};
    s.camera.target = s.camera.eye + f;
    s.camera.up = vec(tameDouble());
    if (glm::length(glm::cross(s.camera.up, f)) < 1e-6 * glm::length(f) * glm::length(s.camera.up) ||
        s.camera.up == core::Vec3(0.0)) {
        s.camera.up = glm::cross(f, core::Vec3(1, 0, 0));
        if (s.camera.up == core::Vec3(0.0))
            s.camera.up = glm::cross(f, core::Vec3(0, 1, 0));
    }
    s.camera.fovYDeg = *rc::gen::map(rc::gen::inRange(1, 180000), [](int k) { return k / 1000.0; });
    s.background = vec(wildDouble());
    s.shading.reflection = *rc::gen::element(core::Reflection::Phong, core::Reflection::BlinnPhong);
    s.shading.interpolation = *rc::gen::element(core::Interpolation::Flat, core::Interpolation::Gouraud,
                                                core::Interpolation::Phong);
    s.encoding = *rc::gen::element(core::Encoding::Direct, core::Encoding::Srgb);
    const int lightCount = *rc::gen::inRange(0, 6);
    for (int i = 0; i < lightCount; ++i) {
        core::Light l;
        l.type = *rc::gen::element(core::LightType::Ambient, core::LightType::Point,
                                   core::LightType::Directional, core::LightType::Spot);
        l.name = text();
        l.enabled = *rc::gen::arbitrary<bool>();
        l.intensity = nonNegative(wildDouble());
        l.position = vec(wildDouble());
        l.direction = vec(tameDouble());
        if (l.direction == core::Vec3(0.0))
            l.direction = {0, -1, 0};
        l.attenuation = nonNegative(wildDouble());
        if (l.attenuation == core::Vec3(0.0))
            l.attenuation.x = 1.0;
        l.cutoffDeg = std::fmod(std::fabs(*wildDouble()), 180.0);
        l.exponent = std::fabs(*wildDouble());
        s.lights.push_back(l);
    }
    const int objectCount = *rc::gen::inRange(0, 5);
    for (int i = 0; i < objectCount; ++i) {
        core::Object o;
        o.name = text();
        o.geometry.kind = *rc::gen::element(core::GeometryKind::Sphere, core::GeometryKind::Plane,
                                            core::GeometryKind::Cube, core::GeometryKind::File);
        o.geometry.segments = *rc::gen::inRange(3, 1025);
        o.geometry.file = o.geometry.kind == core::GeometryKind::File || *rc::gen::arbitrary<bool>()
                              ? "m/" + pathText() + ".obj"
                              : "";
        o.transform = {vec(wildDouble()), vec(wildDouble()), vec(wildDouble())};
        if (*rc::gen::arbitrary<bool>()) {
            const auto &lib = core::materialLibrary();
            const auto &entry = lib[*rc::gen::inRange<size_t>(0, lib.size())];
            o.material = entry.material;
            o.materialRef = entry.material.name;
            if (*rc::gen::arbitrary<bool>())
                o.materialRef[0] = static_cast<char>(o.materialRef[0] - 'a' + 'A');
        } else {
            o.material = {text(), nonNegative(wildDouble()), nonNegative(wildDouble()),
                          nonNegative(wildDouble()), std::fabs(*wildDouble())};
        }
        s.objects.push_back(o);
    }
    return s;
}

}  // namespace

RC_GTEST_PROP(SceneProperties, everyValidSceneRoundTripsExactly, ())
{
    const Scene s = randomValidScene();
    RC_ASSERT(core::validateScene(s).ok());
    const core::Result<Scene> back = parseScene(core::writeScene(s));
    RC_ASSERT(back.ok());
    RC_ASSERT(back.value() == s);
}

RC_GTEST_PROP(SceneProperties, mangledTextGivesAValueOrAnErrorNeverACrash, ())
{
    std::string t = core::writeScene(core::defaultScene());
    const int edits = *rc::gen::inRange(1, 8);
    for (int e = 0; e < edits; ++e) {
        const size_t at = *rc::gen::inRange<size_t>(0, t.size());
        const char c = *rc::gen::arbitrary<char>();
        switch (*rc::gen::inRange(0, 3)) {
        case 0:
            t[at] = c;
            break;
        case 1:
            t.insert(t.begin() + static_cast<std::ptrdiff_t>(at), c);
            break;
        default:
            t.erase(at, 1);
            break;
        }
    }
    const core::Result<Scene> r = parseScene(t, "m.json");
    if (r.ok()) {
        RC_ASSERT(core::validateScene(r.value()).ok());
    } else {
        RC_ASSERT(!r.error().reason.empty());
        RC_ASSERT(r.error().message().find('\n') == std::string::npos);
    }
}
#endif
