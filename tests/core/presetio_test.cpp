// Material and light-rig presets: exact round trips, the scene reader's rules and messages,
// file errors and atomic saving.
#include "core/io/materiallibrary.h"
#include "core/io/presetio.h"
#include "core/io/sceneio.h"
#include "support/testfiles.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

std::vector<core::Light> allKindsOfLight()
{
    core::Light amb;
    amb.type = core::LightType::Ambient;
    amb.intensity = {0.1, 0.2, 0.3};
    core::Light point;
    point.name = "key";
    point.position = {1, 2, 3.5};
    point.attenuation = {1, 0.5, 0.25};
    core::Light dir;
    dir.type = core::LightType::Directional;
    dir.enabled = false;
    dir.direction = {1.0 / 3.0, -1, 0};
    core::Light spot;
    spot.type = core::LightType::Spot;
    spot.position = {0, 4, 0};
    spot.direction = {0, -1, 0.25};
    spot.cutoffDeg = 22.5;
    spot.exponent = 0.1 + 0.2;
    return {amb, point, dir, spot};
}

json materialPreset()
{
    return json::parse(R"({"format": "phong-material", "version": 1,
        "material": {"name": "clay", "ka": [0.1, 0.05, 0.05], "kd": [0.7, 0.4, 0.3],
                     "ks": [0.05, 0.05, 0.05], "shininess": 4}})");
}

json lightPreset()
{
    return json::parse(core::writeLightRigPreset(allKindsOfLight()));
}

/// A folder of its own for each test (tests/core/support/testfiles.h).
struct TempDir : testfiles::TempDir
{
    TempDir() : testfiles::TempDir("phong-presetio-") { }
};

using testfiles::readBytes;

}  // namespace

TEST(MaterialPreset, roundTripIsExactForEveryLibraryMaterialAndOddDoubles)
{
    for (const auto &e : core::materialLibrary()) {
        const auto r = core::parseMaterialPreset(core::writeMaterialPreset(e.material));
        ASSERT_TRUE(r.ok()) << r.error().message();
        EXPECT_EQ(r.value(), e.material);
    }
    const core::Material odd {
        "ünïcode \"name\"", {1e-300, 0.1 + 0.2, 0}, {1.0 / 3.0, 2, 3}, {0, 0, 5e-324}, 1e300};
    EXPECT_EQ(core::parseMaterialPreset(core::writeMaterialPreset(odd)).value(), odd);
}

TEST(MaterialPreset, writtenPresetStartsWithItsFormatAndVersion)
{
    const std::string text = core::writeMaterialPreset(*core::findLibraryMaterial("ruby"));
    EXPECT_EQ(text.rfind("{\n  \"format\": \"phong-material\",\n  \"version\": 1,\n  \"material\": {", 0), 0u)
        << text;
}

TEST(MaterialPreset, readsAHandWrittenPreset)
{
    const auto r = core::parseMaterialPreset(materialPreset().dump());
    ASSERT_TRUE(r.ok()) << r.error().message();
    EXPECT_EQ(r.value().name, "clay");
    EXPECT_EQ(r.value().kd, core::Color(0.7, 0.4, 0.3));
    EXPECT_EQ(r.value().shininess, 4.0);
}

TEST(MaterialPreset, rejectsWithTheSceneReadersPathsAndMessages)
{
    struct Case
    {
        const char *pointer;
        json value;
        const char *where;
        const char *reason;
    };
    const Case cases[] = {
        {"/format", "phong-scene", "format", "unknown format \"phong-scene\" (expected \"phong-material\")"},
        {"/version", 2, "version", "version 2 is newer than this program reads (1)"},
        {"/material", "gold", "material", "must be an object"},
        {"/material/ks", json {0.5, -0.5, 0.5}, "material.ks", "must not be negative"},
        {"/material/ka", json {0.5, 0.5}, "material.ka", "must be an array of 3 numbers"},
        {"/material/shininess", -1, "material.shininess", "must not be negative"},
        {"/material/shininess", "shiny", "material.shininess", "must be a number"},
        {"/material/name", 3, "material.name", "must be a string"},
    };
    for (const Case &c : cases) {
        SCOPED_TRACE(c.pointer);
        json j = materialPreset();
        j[json::json_pointer(c.pointer)] = c.value;
        const auto r = core::parseMaterialPreset(j.dump(), "p.json");
        ASSERT_FALSE(r.ok());
        EXPECT_EQ(r.error().file, "p.json");
        EXPECT_EQ(r.error().where, c.where);
        EXPECT_EQ(r.error().reason, c.reason);
    }
    json j = materialPreset();
    j.erase("material");
    EXPECT_EQ(core::parseMaterialPreset(j.dump()).error().message(), "material: is required");
    j = materialPreset();
    j["material"].erase("kd");
    EXPECT_EQ(core::parseMaterialPreset(j.dump()).error().message(), "material.kd: is required");
    j = materialPreset();
    j["comment"] = "unknown keys are ignored";
    j["material"]["texture"] = "x.png";
    EXPECT_TRUE(core::parseMaterialPreset(j.dump()).ok());
}

TEST(MaterialPreset, syntaxErrorsAndHostileTextGiveLineAndColumn)
{
    auto r = core::parseMaterialPreset("{\"format\": \"phong-material\",\n\"version\": 1e999}", "p.json");
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error().message(), "p.json: line 2, column 12: number 1e999 is out of range of a double");
    r = core::parseMaterialPreset(std::string(100000, '[') + std::string(100000, ']'));
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error().reason, "nesting is deeper than 256 levels");
    r = core::parseMaterialPreset("[]");
    EXPECT_EQ(r.error().reason, "the top level must be a JSON object");
}

TEST(LightRigPreset, roundTripIsExactForAllLightTypes)
{
    const std::vector<core::Light> lights = allKindsOfLight();
    const std::string text = core::writeLightRigPreset(lights);
    const auto r = core::parseLightRigPreset(text);
    ASSERT_TRUE(r.ok()) << r.error().message();
    EXPECT_EQ(r.value(), lights);
    EXPECT_EQ(text.rfind("{\n  \"format\": \"phong-lights\",\n  \"version\": 1,\n  \"lights\": [", 0), 0u);
    EXPECT_TRUE(core::parseLightRigPreset(core::writeLightRigPreset({})).value().empty());
}

TEST(LightRigPreset, rejectsWithTheSceneReadersPathsAndMessages)
{
    struct Case
    {
        const char *pointer;
        json value;
        const char *where;
        const char *reason;
    };
    const Case cases[] = {
        {"/format", "phong-material", "format",
         "unknown format \"phong-material\" (expected \"phong-lights\")"},
        {"/lights", json::object(), "lights", "must be an array"},
        {"/lights/3/cutoffDeg", 181, "lights[3].cutoffDeg", "must be within [0, 180]"},
        {"/lights/3/exponent", -1, "lights[3].exponent", "must not be negative"},
        {"/lights/1/attenuation", json {0, 0, 0}, "lights[1].attenuation", "must not be all zero"},
        {"/lights/2/direction", json {0, 0, 0}, "lights[2].direction", "must not be zero-length"},
        {"/lights/0/intensity", json {-1, 0, 0}, "lights[0].intensity", "must not be negative"},
        {"/lights/0/type", "laser", "lights[0].type",
         "unknown light type \"laser\" (expected \"ambient\", \"point\", \"directional\" or \"spot\")"},
        // The shadow fields of CONTRACT section 4.
        {"/lights/1/radius", -0.001, "lights[1].radius", "must not be negative"},
        {"/lights/3/radius", -1, "lights[3].radius", "must not be negative"},
        {"/lights/2/angularDiameterDeg", 90.5, "lights[2].angularDiameterDeg", "must be within [0, 90]"},
        {"/lights/2/angularDiameterDeg", -1, "lights[2].angularDiameterDeg", "must be within [0, 90]"},
        {"/lights/1/shadows", "yes", "lights[1].shadows", "must be true or false"},
        {"/lights/2/shadows", 1, "lights[2].shadows", "must be true or false"},
    };
    for (const Case &c : cases) {
        SCOPED_TRACE(c.pointer);
        json j = lightPreset();
        j[json::json_pointer(c.pointer)] = c.value;
        const auto r = core::parseLightRigPreset(j.dump(), "rig.json");
        ASSERT_FALSE(r.ok());
        EXPECT_EQ(r.error().file, "rig.json");
        EXPECT_EQ(r.error().where, c.where);
        EXPECT_EQ(r.error().reason, c.reason);
        EXPECT_NE(r.error().message().find("rig.json"), std::string::npos) << r.error().message();
    }
}

TEST(LightRigPreset, savingARigWithABadShadowFieldIsRefusedByTheSameRuleAndWritesNothing)
{
    std::vector<core::Light> lights = allKindsOfLight();
    lights[1].radius = -2.0;
    TempDir dir;
    const std::string path = (dir.path / "bad.json").string();
    const auto saved = core::saveLightRigPresetFile(lights, path);
    ASSERT_FALSE(saved.ok());
    EXPECT_EQ(saved.error().where, "lights[1].radius");
    EXPECT_FALSE(fs::exists(path));
}

TEST(LightRigPreset, sameLightTextReadsTheSameInASceneAndInARig)
{
    // One reader for both: the rig's lights placed into a scene come back identical.
    const json rig = lightPreset();
    json scene = json::parse(core::writeScene(core::defaultScene()));
    scene["lights"] = rig["lights"];
    const auto s = core::parseScene(scene.dump());
    ASSERT_TRUE(s.ok()) << s.error().message();
    EXPECT_EQ(s.value().lights, core::parseLightRigPreset(rig.dump()).value());
}

TEST(LightRigPreset, carriesShadowsRadiusAndAngularDiameterExactly)
{
    // CONTRACT §4's optional fields go into a rig and come back bit for bit; the rig reader is
    // the scene's (core::jsonio::readLights), so a rig light reads as the same light in a scene.
    std::vector<core::Light> lights = allKindsOfLight();
    lights[1].shadows = true;
    lights[1].radius = 0.4;
    lights[2].shadows = true;
    lights[2].angularDiameterDeg = 0.53;
    lights[3].shadows = true;
    lights[3].radius = 1.0 / 3.0;
    const std::string text = core::writeLightRigPreset(lights);
    for (const char *key : {"\"shadows\": true", "\"radius\": 0.4", "\"angularDiameterDeg\": 0.53"})
        EXPECT_NE(text.find(key), std::string::npos) << key;
    const auto r = core::parseLightRigPreset(text, "rig.json");
    ASSERT_TRUE(r.ok()) << r.error().message();
    EXPECT_EQ(r.value(), lights);
    json scene = json::parse(core::writeScene(core::defaultScene()));
    scene["lights"] = json::parse(text)["lights"];
    const auto s = core::parseScene(scene.dump());
    ASSERT_TRUE(s.ok()) << s.error().message();
    EXPECT_EQ(s.value().lights, r.value());
}

TEST(LightRigPreset, anOldRigWithoutTheShadowFieldsLoadsUnchangedAndIsWrittenAsBefore)
{
    // A rig written before CONTRACT §4 (no shadows, radius, angularDiameterDeg): hard, unshadowed
    // lights, and writing them back adds none of the fields.
    const std::string old = R"({"format": "phong-lights", "version": 1, "lights": [
        {"type": "ambient", "intensity": [0.1, 0.1, 0.1]},
        {"type": "point", "position": [1, 4, 2], "intensity": [1, 1, 1]},
        {"type": "directional", "direction": [0, -1, 0], "intensity": [0.5, 0.5, 0.5]},
        {"type": "spot", "position": [0, 4, 0], "direction": [0, -1, 0], "intensity": [1, 1, 1],
         "cutoffDeg": 30, "exponent": 2}]})";
    const auto r = core::parseLightRigPreset(old, "old.json");
    ASSERT_TRUE(r.ok()) << r.error().message();
    ASSERT_EQ(r.value().size(), 4u);
    for (const core::Light &l : r.value()) {
        EXPECT_FALSE(l.shadows);
        EXPECT_EQ(l.radius, 0.0);
        EXPECT_EQ(l.angularDiameterDeg, 0.0);
    }
    const std::string written = core::writeLightRigPreset(r.value());
    for (const char *key : {"\"shadows\"", "\"radius\"", "\"angularDiameterDeg\""})
        EXPECT_EQ(written.find(key), std::string::npos) << key;
}

TEST(PresetFile, saveThenReadGivesTheSameValues)
{
    TempDir dir;
    const core::Material gold = *core::findLibraryMaterial("gold");
    ASSERT_TRUE(core::saveMaterialPresetFile(gold, dir.file("gold.json")).ok());
    EXPECT_EQ(core::readMaterialPresetFile(dir.file("gold.json")).value(), gold);
    ASSERT_TRUE(core::saveLightRigPresetFile(allKindsOfLight(), dir.file("rig.json")).ok());
    EXPECT_EQ(core::readLightRigPresetFile(dir.file("rig.json")).value(), allKindsOfLight());
    EXPECT_EQ(std::distance(fs::directory_iterator(dir.path), fs::directory_iterator()), 2);
}

TEST(PresetFile, fileErrorsNameTheFile)
{
    TempDir dir;
    auto r = core::readMaterialPresetFile(dir.file("missing.json"));
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error().message(), dir.file("missing.json") + ": cannot open: no such file or directory");
    EXPECT_EQ(core::readLightRigPresetFile(dir.path.string()).error().reason, "is a directory, not a file");
    std::ofstream(dir.file("empty.json")).close();
    EXPECT_EQ(core::readMaterialPresetFile(dir.file("empty.json")).error().reason, "is empty");
    const std::string big = dir.file("big.json");
    std::ofstream(big) << "{";
    fs::resize_file(big, core::kMaxPresetFileBytes + 1);
    EXPECT_EQ(core::readLightRigPresetFile(big).error().reason.rfind("is too large", 0), 0u);
    std::ofstream(dir.file("bin.json"), std::ios::binary) << std::string("\x7f"
                                                                         "ELF\0\0\0",
                                                                         7);
    EXPECT_EQ(core::readMaterialPresetFile(dir.file("bin.json")).error().reason,
              "is a binary file, not JSON text (it contains NUL bytes)");
    // a scene file is not a material preset
    ASSERT_TRUE(core::saveSceneFile(core::defaultScene(), dir.file("scene.json")).ok());
    EXPECT_EQ(core::readMaterialPresetFile(dir.file("scene.json")).error().message(),
              dir.file("scene.json") +
                  ": format: unknown format \"phong-scene\" (expected \"phong-material\")");
}

TEST(PresetFile, invalidValuesAreNotSavedAndTheOldFileStays)
{
    TempDir dir;
    const std::string path = dir.file("p.json");
    std::ofstream(path) << "old";
    core::Material bad = *core::findLibraryMaterial("jade");
    bad.kd.g = -0.25;
    auto r = core::saveMaterialPresetFile(bad, path);
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error().message(), path + ": material.kd: not saved: must not be negative");
    std::vector<core::Light> lights = allKindsOfLight();
    lights[3].cutoffDeg = 200;
    r = core::saveLightRigPresetFile(lights, path);
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error().where, "lights[3].cutoffDeg");
    EXPECT_EQ(readBytes(path), "old");
}

TEST(PresetFile, saveIntoAFolderThatIsARegularFileFailsAndLeavesItIntact)
{
    TempDir dir;
    std::ofstream(dir.file("file")) << "keep";
    const auto r = core::saveMaterialPresetFile(core::Material {}, dir.file("file") + "/p.json");
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(readBytes(dir.file("file")), "keep");
}
