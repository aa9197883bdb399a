// Texture maps (CONTRACT §6): the builtins' coordinates, the bilinear lookup with wrapping, the
// scene format's kdMap and ksMap, hostile texture files, and the law that a constant map of
// colour c renders exactly as the material with kd ⊙ c (CPU renderer and path tracer).
#include "core/cpu/cpurenderer.h"
#include "core/cpu/pathtracer.h"
#include "core/io/imageio.h"
#include "core/io/isolatedimport.h"
#include "core/io/presetio.h"
#include "core/io/sceneio.h"
#include "core/io/textureio.h"
#include "core/model/mesh.h"
#include "core/model/texturelookup.h"
#include "tests/core/support/testfiles.h"
#include "tests/core/support/textures.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <string>

namespace {

using testtextures::solid;

/// A 2×2 texture: red, green on the top row; blue, white below.
core::Texture quad()
{
    core::Texture t;
    t.width = t.height = 2;
    t.rgb = {255, 0, 0, 0, 255, 0, 0, 0, 255, 255, 255, 255};
    return t;
}

/// Writes `t` as a PNG (alpha 1).
void writeTexturePng(const core::Texture &t, const std::string &path)
{
    core::Image img(t.width, t.height);
    for (int j = 0; j < t.height; ++j)
        for (int i = 0; i < t.width; ++i)
            for (int k = 0; k < 4; ++k)
                img.pixel(i, j)[k] = k == 3 ? 1.0f : float(t.texel(i, j)[k]) / 255.0f;
    ASSERT_TRUE(core::writeImageFile(img, path).ok());
}

core::Scene planeScene()
{
    core::Scene s;
    s.camera.eye = {0.0, 2.5, 1.5};
    s.camera.target = {0.0, 0.0, 0.0};
    s.lights = {core::Light {core::LightType::Ambient, "", true, {0.2, 0.2, 0.2}},
                core::Light {core::LightType::Point, "", true, {1.0, 1.0, 1.0}, {1.0, 2.0, 1.5}}};
    core::Object plane;
    plane.geometry.kind = core::GeometryKind::Plane;
    plane.material.kd = {0.5, 0.75, 0.25};
    plane.material.ks = {0.5, 0.5, 0.5};
    core::Object ball;
    ball.geometry.kind = core::GeometryKind::Sphere;
    ball.transform.translate = {0.3, 0.4, 0.0};
    ball.transform.scale = {0.4, 0.4, 0.4};
    ball.material = plane.material;
    core::Object box;
    box.geometry.kind = core::GeometryKind::Cube;
    box.transform.translate = {-0.5, 0.25, 0.3};
    box.transform.scale = {0.25, 0.25, 0.25};
    box.material = plane.material;
    s.objects = {plane, ball, box};
    return s;
}

std::string sceneText(const std::string &material)
{
    return R"({"format": "phong-scene", "version": 1,
      "camera": {"eye": [0, 0, 4], "target": [0, 0, 0], "up": [0, 1, 0], "fovYDeg": 45},
      "background": [0, 0, 0], "shading": {"reflection": "phong", "interpolation": "phong"},
      "lights": [], "objects": [{"geometry": {"builtin": "plane"}, "material": )" +
           material + "}]}";
}

const std::string kMaterial = R"({"ka": [0, 0, 0], "kd": [1, 1, 1], "ks": [0, 0, 0], "shininess": 1)";

TEST(TextureLookup, texelCentresGiveTheirTexelsAndMidpointsTheMean)
{
    const core::Texture t = quad();
    // Texel (i, j) is at u = (i + 0.5)/W, v = 1 − (j + 0.5)/H.
    EXPECT_EQ(core::textureAt(t, {0.25, 0.75}, core::Encoding::Direct), glm::dvec3(1, 0, 0));
    EXPECT_EQ(core::textureAt(t, {0.75, 0.75}, core::Encoding::Direct), glm::dvec3(0, 1, 0));
    EXPECT_EQ(core::textureAt(t, {0.25, 0.25}, core::Encoding::Direct), glm::dvec3(0, 0, 1));
    EXPECT_EQ(core::textureAt(t, {0.75, 0.25}, core::Encoding::Direct), glm::dvec3(1, 1, 1));
    const glm::dvec3 mid = core::textureAt(t, {0.5, 0.5}, core::Encoding::Direct);
    EXPECT_NEAR(mid.r, 0.5, 1e-15);
    EXPECT_NEAR(mid.g, 0.5, 1e-15);
    EXPECT_NEAR(mid.b, 0.5, 1e-15);
}

TEST(TextureLookup, coordinatesWrapAndTheEdgesBlendWithTheOppositeSide)
{
    const core::Texture t = quad();
    for (const glm::dvec2 uv : {glm::dvec2(0.3, 0.6), glm::dvec2(0.9, 0.1), glm::dvec2(0.01, 0.99)}) {
        const glm::dvec3 a = core::textureAt(t, uv, core::Encoding::Direct);
        for (const glm::dvec2 shift : {glm::dvec2(1, 0), glm::dvec2(-3, 2), glm::dvec2(40, -7)}) {
            const glm::dvec3 b = core::textureAt(t, uv + shift, core::Encoding::Direct);
            for (int k = 0; k < 3; ++k)
                EXPECT_NEAR(a[k], b[k], 1e-12);
        }
    }
    // u = 0 lies halfway between the last column and the first: red and green mixed.
    const glm::dvec3 edge = core::textureAt(t, {0.0, 0.75}, core::Encoding::Direct);
    EXPECT_NEAR(edge.r, 0.5, 1e-15);
    EXPECT_NEAR(edge.g, 0.5, 1e-15);
    EXPECT_EQ(core::textureAt(t, {NAN, INFINITY}, core::Encoding::Direct),
              core::textureAt(t, {0.0, 0.0}, core::Encoding::Direct));
}

TEST(TextureLookup, srgbEncodingDecodesTexelsBeforeTheyAreBlended)
{
    const core::Texture t = solid(1, 1, 128, 0, 255);
    const glm::dvec3 d = core::textureAt(t, {0.2, 0.2}, core::Encoding::Srgb);
    EXPECT_NEAR(d.r, std::pow((128.0 / 255.0 + 0.055) / 1.055, 2.4), 1e-15);
    EXPECT_EQ(d.g, 0.0);
    EXPECT_EQ(d.b, 1.0);
    EXPECT_EQ(core::textureAt(t, {0.2, 0.2}, core::Encoding::Direct).r, 128.0 / 255.0);
    // The sRGB decode applies to the texels, not to their blend.
    core::Texture two = solid(2, 1, 0, 0, 0);
    two.rgb[3] = 255;
    EXPECT_NEAR(core::textureAt(two, {0.5, 0.5}, core::Encoding::Srgb).r, 0.5, 1e-15);
}

TEST(BuiltinUvs, followTheContractsFormulas)
{
    EXPECT_EQ(core::planeUv({-1, 0, 1}), glm::dvec2(0, 0));
    EXPECT_EQ(core::planeUv({1, 0, -1}), glm::dvec2(1, 1));
    // Sphere: +z is u = 0.5, +x is u = 0.75, the poles v = 1 and 0.
    EXPECT_NEAR(core::sphereUv({0, 0, 1}).x, 0.5, 1e-15);
    EXPECT_NEAR(core::sphereUv({1, 0, 0}).x, 0.75, 1e-15);
    EXPECT_NEAR(core::sphereUv({0, 1, 0}).y, 1.0, 1e-15);
    EXPECT_NEAR(core::sphereUv({0, -2, 0}).y, 0.0, 1e-15);
    // Cube, seen from outside each face: +z face u along +x, v along +y.
    EXPECT_EQ(core::cubeUv({1, 1, 1}, {0, 0, 1}), glm::dvec2(1, 1));
    EXPECT_EQ(core::cubeUv({1, -1, -1}, {0, 0, -1}), glm::dvec2(0, 0));  // back: right is −x
    EXPECT_EQ(core::cubeUv({1, 1, -1}, {1, 0, 0}), glm::dvec2(1, 1));    // +x: right is −z
    EXPECT_EQ(core::cubeUv({-1, 1, -1}, {0, 1, 0}), glm::dvec2(0, 1));   // top: up is −z
    EXPECT_EQ(core::cubeUv({-1, -1, 1}, {0, -1, 0}), glm::dvec2(0, 1));  // bottom: up is +z
}

TEST(BuiltinUvs, meshVerticesCarryTheAnalyticCoordinates)
{
    for (const core::Mesh &m : {core::makePlane(), core::makeCube(), core::makeSphere(16)}) {
        ASSERT_TRUE(m.hasUvs());
        const bool sphere = m.positions.size() > 24;
        for (size_t k = 0; k < m.positions.size(); ++k) {
            const glm::dvec3 p(m.positions[k]);
            if (sphere && std::abs(p.y) > 0.9999)
                continue;  // a pole: its u is its triangle's
            const glm::dvec2 want = sphere                 ? core::sphereUv(p)
                                    : m.positions.size() == 4 ? core::planeUv(p)
                                                              : core::cubeUv(p, glm::dvec3(m.normals[k]));
            const glm::dvec2 got(m.uvs[k]);
            // The sphere's u is unwrapped: equal modulo 1.
            EXPECT_NEAR(std::remainder(got.x - want.x, 1.0), 0.0, 1e-6) << k;
            EXPECT_NEAR(got.y, want.y, 1e-6) << k;
        }
    }
}

TEST(SceneTextureMaps, kdMapAndKsMapRoundTripAndNonStringsAreRejected)
{
    const auto r = core::parseScene(sceneText(kMaterial + R"(, "kdMap": "wood.png", "ksMap": "spec.jpg"})"));
    ASSERT_TRUE(r.ok()) << r.error().message();
    EXPECT_EQ(r.value().objects[0].material.kdMap.path, "wood.png");
    EXPECT_EQ(r.value().objects[0].material.ksMap.path, "spec.jpg");
    const std::string written = core::writeScene(r.value());
    EXPECT_NE(written.find("\"kdMap\": \"wood.png\""), std::string::npos);
    EXPECT_EQ(core::parseScene(written).value(), r.value());
    // Without maps nothing is written.
    EXPECT_EQ(core::writeScene(core::defaultScene()).find("Map"), std::string::npos);

    const auto bad = core::parseScene(sceneText(kMaterial + R"(, "kdMap": 3})"), "s.json");
    ASSERT_FALSE(bad.ok());
    EXPECT_EQ(bad.error().message(), "s.json: objects[0].material.kdMap: must be a string");
    const auto ctl = core::parseScene(sceneText(kMaterial + R"(, "ksMap": "a\u001b[2Jb.png"})"), "s.json");
    ASSERT_FALSE(ctl.ok());
    EXPECT_EQ(ctl.error().where, "objects[0].material.ksMap");
    EXPECT_EQ(ctl.error().message().find('\x1b'), std::string::npos);
}

TEST(SceneTextureMaps, readSceneFileLoadsMapsRelativeToTheSceneFolder)
{
    testfiles::TempDir dir("phong-texture-");
    std::filesystem::create_directories(dir.path / "textures");
    writeTexturePng(quad(), dir.file("textures/q.png"));
    testfiles::writeBytes(dir.file("s.json"), sceneText(kMaterial + R"(, "kdMap": "textures/q.png",
                                                                      "ksMap": "textures/q.png"})"));
    const auto r = core::readSceneFile(dir.file("s.json"));
    ASSERT_TRUE(r.ok()) << r.error().message();
    const core::Material &m = r.value().objects[0].material;
    ASSERT_TRUE(m.kdMap.loaded());
    EXPECT_EQ(m.kdMap.texture, m.ksMap.texture);  // one file, one texture
    EXPECT_EQ(m.kdMap.texture->rgb, quad().rgb);
}

TEST(SceneTextureMaps, hostileTextureFilesGiveOneErrorLineNamingTheMap)
{
    testfiles::TempDir dir("phong-texture-");
    const std::string png(core::encodePng(core::Rgba8Image::fromImage(core::Image(4, 4))).view());
    ASSERT_GT(png.size(), 33u);
    // A header claiming 100000 × 100000 texels, then nothing.
    std::string huge = png.substr(0, 33);
    for (int k : {16, 20}) {
        huge[size_t(k)] = 0;
        huge[size_t(k) + 1] = 0x01;
        huge[size_t(k) + 2] = char(0x86);
        huge[size_t(k) + 3] = char(0xA0);
    }
    testfiles::writeBytes(dir.file("huge.png"), huge + png.substr(33));
    testfiles::writeBytes(dir.file("truncated.png"), png.substr(0, png.size() / 2));
    testfiles::writeBytes(dir.file("garbage.png"), "this is not an image at all");
    testfiles::writeBytes(dir.file("empty.png"), "");
    std::filesystem::create_directories(dir.path / "folder.png");
    for (const std::string name : {"huge.png", "truncated.png", "garbage.png", "empty.png", "folder.png",
                                   "missing.png"}) {
        testfiles::writeBytes(dir.file("s.json"), sceneText(kMaterial + R"(, "kdMap": ")" + name + "\"}"));
        const auto r = core::readSceneFile(dir.file("s.json"));
        ASSERT_FALSE(r.ok()) << name;
        EXPECT_EQ(r.error().where, "objects[0].material.kdMap") << name;
        EXPECT_NE(r.error().reason.find(name), std::string::npos) << r.error().message();
        EXPECT_EQ(r.error().message().find('\n'), std::string::npos);
    }
    const auto huge2 = core::decodeTexture(huge + png.substr(33), "huge.png");
    ASSERT_FALSE(huge2.ok());
    EXPECT_NE(huge2.error().reason.find("100000x100000"), std::string::npos) << huge2.error().reason;
}

/// CONTRACT §6's law: a map of one colour c is the material with kd ⊙ c (and ks ⊙ c), exactly.
core::Scene constantMapped(core::Scene s, const core::Texture &t, bool ks)
{
    const auto handle = std::make_shared<const core::Texture>(t);
    for (core::Object &o : s.objects) {
        o.material.kdMap = core::TextureMap("c.png", handle);
        if (ks)
            o.material.ksMap = core::TextureMap("c.png", handle);
    }
    return s;
}

core::Scene premultiplied(core::Scene s, const glm::dvec3 &c, bool ks)
{
    for (core::Object &o : s.objects) {
        o.material.kd *= c;
        if (ks)
            o.material.ks *= c;
    }
    return s;
}

TEST(TextureRendering, constantKdMapRendersExactlyAsKdTimesItsColourOnTheCpu)
{
    const core::Texture t = solid(3, 5, 204, 51, 153);
    for (const core::Encoding e : {core::Encoding::Direct, core::Encoding::Srgb})
        for (const bool ks : {false, true}) {
            core::Scene s = planeScene();
            s.encoding = e;
            const glm::dvec3 c = core::textureAt(t, {0.3, 0.3}, e);
            core::CpuRenderOptions o;
            o.width = 96;
            o.height = 64;
            o.samples = 4;
            const core::Image a = core::renderCpu(constantMapped(s, t, ks), o);
            const core::Image b = core::renderCpu(premultiplied(s, c, ks), o);
            EXPECT_EQ(a.rgba, b.rgba);
            EXPECT_NE(a.rgba, core::renderCpu(s, o).rgba);  // the map does change the picture
        }
}

TEST(TextureRendering, constantKdMapTracesExactlyAsKdTimesItsColour)
{
    const core::Texture t = solid(2, 2, 204, 51, 153);
    core::Scene s = planeScene();
    s.illumination.model = core::IlluminationModel::Global;
    s.illumination.bounces = 2;
    const glm::dvec3 c = core::textureAt(t, {0.3, 0.3}, s.encoding);
    core::PathTraceOptions o;
    o.width = 48;
    o.height = 32;
    o.samples = 4;
    core::PathTracer a(constantMapped(s, t, true), o), b(premultiplied(s, c, true), o);
    for (int k = 0; k < 4; ++k) {
        a.pass();
        b.pass();
    }
    EXPECT_EQ(a.meanRadiance(), b.meanRadiance());
}

TEST(TextureRendering, aMeshWithoutUvsHasNoMapApplied)
{
    core::Scene s = planeScene();
    s.objects.resize(1);
    s.objects[0].geometry.kind = core::GeometryKind::File;
    s.objects[0].geometry.file = "plane.obj";
    core::Mesh mesh = core::makePlane();
    core::Mesh bare = mesh;
    bare.uvs.clear();
    const core::MeshList withUvs = core::shareMeshes({mesh}), without = core::shareMeshes({bare});
    core::CpuRenderOptions o;
    o.width = 64;
    o.height = 48;
    o.meshes = &without;
    const core::Texture t = solid(1, 1, 10, 200, 30);
    const core::Image plain = core::renderCpu(s, o);
    EXPECT_EQ(core::renderCpu(constantMapped(s, t, false), o).rgba, plain.rgba);
    o.meshes = &withUvs;
    const core::Image mapped = core::renderCpu(constantMapped(s, t, false), o);
    EXPECT_EQ(mapped.rgba, core::renderCpu(premultiplied(s, core::textureAt(t, {0, 0}, s.encoding), false), o).rgba);
}

}  // namespace

namespace {

TEST(PresetTextureMaps, aPresetsMapsAreReadFromItsFolderAndKeptAbsolute)
{
    testfiles::TempDir dir("phong-texture-");
    writeTexturePng(quad(), dir.file("q.png"));
    core::Material m;
    m.name = "tiles";
    m.kdMap = core::TextureMap("q.png");
    ASSERT_TRUE(core::saveMaterialPresetFile(m, dir.file("tiles.json")).ok());
    const auto r = core::readMaterialPresetFile(dir.file("tiles.json"));
    ASSERT_TRUE(r.ok()) << r.error().message();
    ASSERT_TRUE(r.value().kdMap.loaded());
    EXPECT_EQ(r.value().kdMap.path, dir.file("q.png"));
    std::filesystem::remove(dir.file("q.png"));
    const auto gone = core::readMaterialPresetFile(dir.file("tiles.json"));
    ASSERT_FALSE(gone.ok());
    EXPECT_EQ(gone.error().where, "material.kdMap");
    EXPECT_NE(gone.error().reason.find("q.png"), std::string::npos);
}

TEST(ModelTextureMaps, aGltfBaseColourTextureAndItsUvsArriveWithTheModel)
{
    for (const char *model : {"textured-quad.gltf", "textured-quad-embedded.gltf"}) {
        const auto r = core::importModelIsolated(std::string(PHONG_TEST_DATA_DIR) + "/models/" + model);
        ASSERT_TRUE(r.ok()) << r.error().message();
        const core::ImportedModel &m = r.value();
        ASSERT_TRUE(m.mesh.hasUvs());
        ASSERT_EQ(m.materials.size(), 1u);
        const core::TextureMap &map = m.materials[0].kdMap;
        ASSERT_TRUE(map.loaded()) << model;
        EXPECT_EQ(map.texture->width, 8);
        EXPECT_EQ(map.texture->texel(0, 0)[0], 220);  // the image's top-left texel: red
        EXPECT_TRUE(m.materials[0].ksMap.empty());
        // The corner at (−1, 1) (the quad's top left) has (u, v) = (0, 1): the image's top left.
        for (size_t k = 0; k < m.mesh.positions.size(); ++k) {
            if (m.mesh.positions[k] == glm::vec3(-1, 1, 0)) {
                EXPECT_EQ(m.mesh.uvs[k], glm::vec2(0, 1)) << model;
            }
        }
        if (std::string(model).find("embedded") != std::string::npos) {
            EXPECT_EQ(map.path, "*0");
            ASSERT_EQ(m.mesh.embeddedTextures.size(), 1u);
            EXPECT_EQ(m.mesh.embeddedTextures[0], map.texture);
        } else {
            EXPECT_EQ(map.path, std::string(PHONG_TEST_DATA_DIR) + "/models/checker-8x8.png");
        }
    }
    // A texture the model names but that is not there: the model imports without the map.
    testfiles::TempDir dir("phong-texture-");
    std::filesystem::copy_file(std::string(PHONG_TEST_DATA_DIR) + "/models/textured-quad.gltf",
                               dir.file("alone.gltf"));
    const auto alone = core::importModelIsolated(dir.file("alone.gltf"));
    ASSERT_TRUE(alone.ok()) << alone.error().message();
    EXPECT_TRUE(alone.value().materials.at(0).kdMap.empty());
}

}  // namespace
