// Shader variants against the uber shader, and no idle work (docs/variants.md). Needs an OpenGL
// 3.3 context: run under Xvfb (`xvfb-run -a ctest -L gl`). Own main: a QApplication (the
// viewport test shows a widget) and one offscreen context for the renderer tests.
#include "core/model/mesh.h"
#include "core/model/variantkey.h"
#include "support/gltestsupport.h"
#include "ui/editing/document.h"
#include "ui/gl/glrenderer.h"
#include "ui/widgets/viewport.h"

#include <QApplication>
#include <QElapsedTimer>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

namespace {

class VariantsTest : public gltest::RendererTest
{
protected:
    core::Image render(const core::Scene &scene, core::TermView view,
                       const std::optional<core::VariantKey> &forced)
    {
        ui::RenderOptions options;
        options.termView = view;
        options.forcedKey = forced;
        core::Image image = m_renderer.renderToImage(scene, 48, 36, 1, options);
        EXPECT_FALSE(image.empty()) << m_renderer.lastError().toStdString();
        return image;
    }
};

using gltest::makeLight;

// A sphere (closed: culled) resting on a plane (open: not culled), seen from above at an angle.
core::Scene baseScene()
{
    core::Scene s;
    s.camera.eye = {0.3, 2.2, 3.2};
    s.camera.target = {0.0, 0.3, 0.0};
    s.camera.fovYDeg = 45.0;
    s.background = {0.05, 0.05, 0.08};
    core::Object plane;
    plane.geometry.kind = core::GeometryKind::Plane;
    plane.transform.scale = {1.6, 1.0, 1.6};
    plane.material.ka = {0.3, 0.3, 0.3};
    plane.material.kd = {0.5, 0.4, 0.3};
    plane.material.ks = {0.6, 0.6, 0.6};
    plane.material.shininess = 20.0;
    core::Object ball;
    ball.geometry.kind = core::GeometryKind::Sphere;
    ball.geometry.segments = 32;
    ball.transform.translate = {0.0, 0.6, 0.0};
    ball.transform.scale = {0.6, 0.6, 0.6};
    ball.material.ka = {0.2, 0.1, 0.1};
    ball.material.kd = {0.7, 0.2, 0.2};
    ball.material.ks = {0.8, 0.8, 0.8};
    ball.material.shininess = 60.0;
    s.objects = {plane, ball};
    return s;
}

struct LightMix
{
    const char *name;
    std::vector<core::Light> lights;
    bool specularOff = false;
};

std::vector<LightMix> lightMixes()
{
    core::Light ambient = makeLight(core::LightType::Ambient, {0.2, 0.2, 0.2});
    core::Light point = makeLight(core::LightType::Point, {1.0, 0.9, 0.8});
    point.position = {0.8, 1.8, 0.9};
    core::Light pointAtt = point;
    pointAtt.attenuation = {1.0, 0.2, 0.1};
    core::Light directional = makeLight(core::LightType::Directional, {0.4, 0.4, 0.5});
    directional.direction = {-1.0, -2.0, -0.5};
    core::Light spot = makeLight(core::LightType::Spot, {1.2, 1.2, 1.0});
    spot.position = {-0.6, 2.0, 0.4};
    spot.direction = {0.3, -1.0, -0.2};
    spot.cutoffDeg = 35.0;
    core::Light spotExp = spot;
    spotExp.exponent = 8.0;
    spotExp.attenuation = {1.0, 0.0, 0.2};
    core::Light wideSpot = spot;
    wideSpot.cutoffDeg = 120.0;
    core::Light spot180 = spot;
    spot180.cutoffDeg = 180.0;
    core::Light disabled = point;
    disabled.enabled = false;
    return {
        {"no lights", {}},
        {"ambient only", {ambient}},
        {"ambient + point", {ambient, point}},
        {"point with attenuation", {pointAtt}},
        {"directional", {ambient, directional}},
        {"spot cone, no exponent", {spot}},
        {"spot cone with exponent and attenuation", {ambient, spotExp, wideSpot}},
        {"180 degree spot", {spot180, disabled}},
        {"two of each type", {ambient, ambient, point, pointAtt, directional, directional, spotExp, spot180}},
        {"specular off", {ambient, point, spot}, true},
    };
}

double maxDifference(const core::Image &a, const core::Image &b)
{
    if (a.rgba.size() != b.rgba.size())
        return 1e9;
    double d = 0.0;
    for (size_t i = 0; i < a.rgba.size(); ++i)
        d = std::max(d, double(std::abs(a.rgba[i] - b.rgba[i])));
    return d;
}

TEST_F(VariantsTest, everyVariantRendersTheSameImageAsTheUberShaderWithinOneLevel)
{
    // The matrix: 10 light mixes × (3 interpolations × 2 reflections × 4 term views × 2
    // encodings = 48 choices); each mix takes 6 choices with a stride that visits every value
    // of every axis, 60 pairs in all. The uber program is uberKey(2, choice): one per choice,
    // shared by every light mix (its runtime counts and flags come from the scene).
    const core::Interpolation interps[] = {core::Interpolation::Flat, core::Interpolation::Gouraud,
                                           core::Interpolation::Phong};
    const core::Reflection refls[] = {core::Reflection::Phong, core::Reflection::BlinnPhong};
    const core::TermView views[] = {core::TermView::Combined, core::TermView::Ambient,
                                    core::TermView::Diffuse, core::TermView::Specular};
    const core::Encoding encs[] = {core::Encoding::Direct, core::Encoding::Srgb};
    const std::vector<LightMix> mixes = lightMixes();
    int pairs = 0, nonBlank = 0;
    for (size_t m = 0; m < mixes.size(); ++m) {
        for (int j = 0; j < 6; ++j) {
            const int c = int((m * 7 + size_t(j) * 13) % 48);
            core::Scene scene = baseScene();
            scene.lights = mixes[m].lights;
            if (mixes[m].specularOff)
                for (core::Object &o : scene.objects)
                    o.material.ks = core::Color(0.0);
            scene.shading.interpolation = interps[c % 3];
            scene.shading.reflection = refls[(c / 3) % 2];
            scene.encoding = encs[(c / 6) % 2];
            const core::TermView view = views[(c / 12) % 4];
            const core::VariantKey key = core::variantKeyFor(scene, view);
            const core::Image specialised = render(scene, view, std::nullopt);
            const core::Image uber = render(scene, view, core::uberKey(2, key));
            ASSERT_FALSE(specialised.empty());
            ASSERT_FALSE(uber.empty());
            const double d = maxDifference(specialised, uber);
            EXPECT_LE(d, 1.0 / 255.0) << mixes[m].name << ", " << key.name() << ": " << 255.0 * d << "/255";
            ++pairs;
            // The comparison means something only where the scene is lit: count those.
            const float *centre = specialised.pixel(24, 16);
            nonBlank += std::max({centre[0], centre[1], centre[2]}) > 0.1f ? 1 : 0;
        }
    }
    EXPECT_EQ(pairs, 60);
    EXPECT_GT(nonBlank, 20);
}

TEST(VariantsSource, aSpecialisedVariantCallsEachLightOnceWithAConstantIndexAndUberLoops)
{
    core::VariantKey key;
    key.lights(core::LightType::Ambient) = 1;
    key.lights(core::LightType::Point) = 3;
    key.lights(core::LightType::Spot) = 2;
    const std::string source = ui::GlRenderer::shaderSource(key, true).toStdString();
    // One type-tagged array, grouped by type in core::lightTypes() order: each light is one
    // call of its type's function with its constant index.
    EXPECT_NE(
        source.find("#define FOR_EACH_LIGHT AMBIENT_LIGHT(0) POINT_LIGHT(1) POINT_LIGHT(2) POINT_LIGHT(3) "
                    "SPOT_LIGHT(4) SPOT_LIGHT(5)\n"),
        std::string::npos);
    EXPECT_NE(source.find("#define NUM_LIGHTS 6\n"), std::string::npos);
    // The uber program loops to its runtime counts instead: its list is empty.
    const std::string uber = ui::GlRenderer::shaderSource(core::uberKey(4), true, true).toStdString();
    EXPECT_NE(uber.find("#define UBER 1\n"), std::string::npos);
    EXPECT_NE(uber.find("#define FOR_EACH_LIGHT\n"), std::string::npos);
}

TEST_F(VariantsTest, oneUberProgramDrawsScenesWithAnyLightCountUpToItsMaxima)
{
    const core::VariantKey uber = core::uberKey(4);
    const std::vector<LightMix> mixes = lightMixes();
    ui::GlRenderer::Counters before {};
    for (size_t m = 0; m < mixes.size(); ++m) {
        core::Scene scene = baseScene();
        scene.lights = mixes[m].lights;
        const core::Image specialised = render(scene, core::TermView::Combined, std::nullopt);
        const core::Image viaUber = render(scene, core::TermView::Combined, uber);
        EXPECT_LE(maxDifference(specialised, viaUber), 1.0 / 255.0) << mixes[m].name;
        if (m == 0)
            before = m_renderer.counters();
    }
    // After the first mix, only specialised programs are new: the uber program is built once.
    long long specialisedKeys = 0;
    std::vector<std::string> seen {core::variantKeyFor([&] {
                                       core::Scene s = baseScene();
                                       s.lights = mixes[0].lights;
                                       return s;
                                   }())
                                       .name()};
    for (size_t m = 1; m < mixes.size(); ++m) {
        core::Scene s = baseScene();
        s.lights = mixes[m].lights;
        const std::string name = core::variantKeyFor(s).name();
        if (std::find(seen.begin(), seen.end(), name) == seen.end()) {
            seen.push_back(name);
            ++specialisedKeys;
        }
    }
    EXPECT_EQ(m_renderer.counters().programBuilds - before.programBuilds, specialisedKeys);
}

TEST_F(VariantsTest, uberShaderWithFewerSlotsThanTheSceneFailsWithAnError)
{
    core::Scene scene = baseScene();
    scene.lights = lightMixes()[8].lights;  // two of each type
    ui::RenderOptions options;
    options.forcedKey = core::uberKey(1);
    EXPECT_TRUE(m_renderer.renderToImage(scene, 16, 12, 1, options).empty());
    EXPECT_NE(m_renderer.lastError().indexOf("fewer light slots"), -1)
        << m_renderer.lastError().toStdString();
}

TEST_F(VariantsTest, reRenderingAnUnchangedSceneUploadsNothing)
{
    core::Scene scene = baseScene();
    scene.objects.resize(1);  // one object: its per-object uniforms stay put between frames
    scene.objects[0] = baseScene().objects[1];
    scene.lights = lightMixes()[6].lights;
    render(scene, core::TermView::Combined, std::nullopt);
    const ui::GlRenderer::Counters first = m_renderer.counters();
    EXPECT_EQ(first.programBuilds, 1);
    EXPECT_EQ(first.meshUploads, 1);
    EXPECT_GT(first.uniformUpdates, 5);
    render(scene, core::TermView::Combined, std::nullopt);
    render(scene, core::TermView::Combined, std::nullopt);
    EXPECT_EQ(m_renderer.counters().programBuilds, first.programBuilds);
    EXPECT_EQ(m_renderer.counters().meshUploads, first.meshUploads);
    EXPECT_EQ(m_renderer.counters().uniformUpdates, first.uniformUpdates);

    // A value edit sends that value (here k_d) and builds nothing.
    scene.objects[0].material.kd = {0.1, 0.6, 0.2};
    render(scene, core::TermView::Combined, std::nullopt);
    EXPECT_EQ(m_renderer.counters().uniformUpdates, first.uniformUpdates + 1);
    EXPECT_EQ(m_renderer.counters().programBuilds, first.programBuilds);
    // A key edit (k_s = 0 everywhere: no specular) builds one program, uploads no mesh.
    scene.objects[0].material.ks = core::Color(0.0);
    render(scene, core::TermView::Combined, std::nullopt);
    EXPECT_EQ(m_renderer.counters().programBuilds, first.programBuilds + 1);
    EXPECT_EQ(m_renderer.counters().meshUploads, first.meshUploads);
    EXPECT_FALSE(m_renderer.lastCompileKey().isEmpty());
    EXPECT_GT(m_renderer.lastCompileMs(), 0.0);
}

TEST_F(VariantsTest, handingOverTheSameModelMeshesUploadsNothingAndAChangedOneUploadsOnlyIt)
{
    core::Scene scene = baseScene();
    for (core::Object &o : scene.objects)
        o.geometry.kind = core::GeometryKind::File;
    std::vector<core::Mesh> meshes = {core::makeCube(), core::makeSphere(24)};
    m_renderer.setObjectMeshes(meshes);
    render(scene, core::TermView::Combined, std::nullopt);
    const long long uploads = m_renderer.counters().meshUploads;
    EXPECT_EQ(uploads, 2);
    m_renderer.setObjectMeshes(meshes);
    render(scene, core::TermView::Combined, std::nullopt);
    EXPECT_EQ(m_renderer.counters().meshUploads, uploads);
    meshes[1] = core::makeSphere(16);
    m_renderer.setObjectMeshes(meshes);
    render(scene, core::TermView::Combined, std::nullopt);
    EXPECT_EQ(m_renderer.counters().meshUploads, uploads + 1);
}

TEST_F(VariantsTest, theSameMeshSetAfterAMaterialEditUploadsNothingAndIsNotCompared)
{
    core::Scene scene = baseScene();
    for (core::Object &o : scene.objects)
        o.geometry.kind = core::GeometryKind::File;
    const core::MeshSet meshes =
        std::make_shared<const core::MeshList>(core::shareMeshes({core::makeCube(), core::makeSphere(24)}));
    m_renderer.setObjectMeshes(meshes);
    render(scene, core::TermView::Combined, std::nullopt);
    const long long uploads = m_renderer.counters().meshUploads;
    EXPECT_EQ(uploads, 2);
    // An edit of a material, as the editor makes it: the document keeps its set, the viewport
    // hands the same pointer over again.
    scene.objects[0].material.kd = {0.2, 0.7, 0.1};
    m_renderer.setObjectMeshes(meshes);
    render(scene, core::TermView::Combined, std::nullopt);
    EXPECT_EQ(m_renderer.counters().meshUploads, uploads);
    // A grown set (an object added) keeps the buffers of the meshes that stayed.
    core::MeshList grown = *meshes;
    grown.push_back(std::make_shared<const core::Mesh>(core::makeSphere(8)));
    scene.objects.push_back(scene.objects[1]);
    m_renderer.setObjectMeshes(std::make_shared<const core::MeshList>(std::move(grown)));
    render(scene, core::TermView::Combined, std::nullopt);
    EXPECT_EQ(m_renderer.counters().meshUploads, uploads + 1);
}

TEST_F(VariantsTest, addingAnObjectUploadsOnlyItsMeshAndRemovingOneUploadsNothing)
{
    // Three models; the document's edits make new sets of the same handles, shifted on removal.
    core::Scene scene = baseScene();
    scene.objects.resize(3, scene.objects[1]);
    for (size_t i = 0; i < scene.objects.size(); ++i) {
        scene.objects[i].geometry.kind = core::GeometryKind::File;
        scene.objects[i].transform.translate = {double(i) - 1.0, 0.0, 0.0};
        scene.objects[i].transform.scale = glm::dvec3(0.4);
    }
    const core::MeshList three =
        core::shareMeshes({core::makeCube(), core::makeSphere(24), core::makeSphere(12)});
    m_renderer.setObjectMeshes(std::make_shared<const core::MeshList>(three));
    render(scene, core::TermView::Combined, std::nullopt);
    const long long uploads = m_renderer.counters().meshUploads;
    EXPECT_EQ(uploads, 3);

    // Add a fourth: one upload, the new mesh's.
    core::MeshList four = three;
    four.push_back(std::make_shared<const core::Mesh>(core::makeSphere(6)));
    core::Scene added = scene;
    added.objects.push_back(scene.objects[0]);
    added.objects.back().transform.translate = {0.0, 1.0, 0.0};
    m_renderer.setObjectMeshes(std::make_shared<const core::MeshList>(four));
    render(added, core::TermView::Combined, std::nullopt);
    EXPECT_EQ(m_renderer.counters().meshUploads, uploads + 1);
    EXPECT_EQ(m_renderer.lastDraws(), 4);

    // Remove the first: every other mesh moves down one index and keeps its buffers.
    core::MeshList rest(four.begin() + 1, four.end());
    core::Scene removed = added;
    removed.objects.erase(removed.objects.begin());
    m_renderer.setObjectMeshes(std::make_shared<const core::MeshList>(rest));
    const core::Image afterRemoval = render(removed, core::TermView::Combined, std::nullopt);
    EXPECT_EQ(m_renderer.counters().meshUploads, uploads + 1);
    EXPECT_EQ(m_renderer.lastDraws(), 3);
    // ... and draws the image a renderer that never saw the removed object draws.
    ui::GlRenderer fresh;
    ASSERT_TRUE(fresh.initialize());
    fresh.setObjectMeshes(std::make_shared<const core::MeshList>(rest));
    const core::Image direct = fresh.renderToImage(removed, 48, 36, 1, {});
    fresh.releaseResources();
    ASSERT_FALSE(direct.empty());
    EXPECT_EQ(afterRemoval.rgba, direct.rgba);
}

TEST_F(VariantsTest, closedMeshesSeenFromOutsideAreCulledAndOthersAreNot)
{
    core::Scene scene = baseScene();
    scene.lights = lightMixes()[2].lights;
    render(scene, core::TermView::Combined, std::nullopt);
    EXPECT_EQ(m_renderer.lastDraws(), 2);
    EXPECT_EQ(m_renderer.lastCulledDraws(), 1);  // the sphere, not the plane

    // The eye inside a big sphere: nothing is culled, and its inside is lit (two-sided).
    core::Scene inside = scene;
    inside.objects.resize(1);
    inside.objects[0] = scene.objects[1];
    inside.objects[0].transform.translate = {0.0, 0.0, 0.0};
    inside.objects[0].transform.scale = {10.0, 10.0, 10.0};
    inside.camera.eye = {0.0, 0.0, 1.0};
    inside.camera.target = {0.0, 0.0, 0.0};
    inside.lights[1].position = {0.0, 0.0, 0.5};
    const core::Image img = render(inside, core::TermView::Combined, std::nullopt);
    EXPECT_EQ(m_renderer.lastCulledDraws(), 0);
    EXPECT_EQ(img.pixel(24, 18)[3], 1.0f);  // covered: the inner wall is drawn
    EXPECT_GT(img.pixel(24, 18)[0], 0.05f);

    // The whole scene mirrored in x (the sphere with scale −1 on x, so its winding turns): still
    // culled, and the image is the mirror image of the original, which it would not be if the
    // front faces had been culled (the inner far wall would show instead).
    core::Scene mirrored = scene;
    mirrored.objects[1].transform.scale.x = -mirrored.objects[1].transform.scale.x;
    mirrored.camera.eye.x = -mirrored.camera.eye.x;
    mirrored.lights[1].position.x = -mirrored.lights[1].position.x;
    const core::Image a = render(scene, core::TermView::Combined, std::nullopt);
    const core::Image b = render(mirrored, core::TermView::Combined, std::nullopt);
    EXPECT_EQ(m_renderer.lastCulledDraws(), 1);
    double sum = 0.0;
    for (int y = 0; y < a.height; ++y)
        for (int x = 0; x < a.width; ++x)
            for (int c = 0; c < 3; ++c)
                sum += std::abs(a.pixel(x, y)[c] - b.pixel(a.width - 1 - x, y)[c]);
    EXPECT_LT(sum / double(a.width * a.height * 3), 0.01);
}

// ---- the shown viewport -----------------------------------------------------------------

TEST(VariantsViewport, stillSceneDrawsNoFramesAndUploadsNothing)
{
    ui::Document document;
    document.setScene(core::ballScene(), {});  // the laws below are shown on the bare ball
    ui::Viewport viewport(&document);
    viewport.resize(200, 150);
    viewport.show();
    QElapsedTimer t;
    t.start();
    while (t.elapsed() < 3000 && viewport.paintCount() == 0)
        QCoreApplication::processEvents(QEventLoop::AllEvents, 20);
    ASSERT_TRUE(viewport.glReady()) << viewport.glError().toStdString();
    t.restart();
    while (t.elapsed() < 300)  // let the first expose settle
        QCoreApplication::processEvents(QEventLoop::AllEvents, 20);
    // The baked program (compiled in the background) arrives with one more frame.
    t.restart();
    while (!viewport.bakedAndSettled() && t.elapsed() < 60000)
        QCoreApplication::processEvents(QEventLoop::AllEvents, 20);
    ASSERT_TRUE(viewport.bakedAndSettled());
    t.restart();
    while (t.elapsed() < 100)
        QCoreApplication::processEvents(QEventLoop::AllEvents, 20);
    const int paints = viewport.paintCount();
    ASSERT_GT(paints, 0);
    t.restart();
    while (t.elapsed() < 500)
        QCoreApplication::processEvents(QEventLoop::AllEvents, 20);
    EXPECT_EQ(viewport.paintCount(), paints);
}

}  // namespace

int main(int argc, char **argv)
{
    return gltest::runGlTests(argc, argv, gltest::AppKind::Widgets, true, "variants_test");
}
