// Baked constants (core/model/bakedconstants.h, RenderOptions::bake): the program with the
// scene's lights, materials and eye as GLSL const draws the uniform program's image byte for
// byte, is keyed by what it baked, and in the background mode never makes a frame wait for it;
// while the camera moves, the program without the eye baked draws.
// Needs an OpenGL 3.3 context: run under Xvfb (`xvfb-run -a ctest -L gl`).
#include "support/gltestsupport.h"
#include "ui/gl/glrenderer.h"

#include <QCoreApplication>
#include <QElapsedTimer>
#include <QOpenGLContext>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

namespace {

using gltest::makeLight;

class BakedTest : public gltest::RendererTest
{
protected:
    /// Waits (at most a minute) until the background worker has reported `count` programs.
    static void waitForBuilds(const int &ready, int count)
    {
        QElapsedTimer timer;
        timer.start();
        while (ready < count && timer.elapsed() < 60000)
            QCoreApplication::processEvents(QEventLoop::AllEvents, 20);
        ASSERT_EQ(ready, count) << "the worker reports each program on this thread";
    }

    core::Image render(const core::Scene &scene, ui::RenderOptions::Bake bake,
                       core::TermView view = core::TermView::Combined)
    {
        ui::RenderOptions options;
        options.bake = bake;
        options.termView = view;
        core::Image image = m_renderer.renderToImage(scene, 64, 48, 1, options);
        EXPECT_FALSE(image.empty()) << m_renderer.lastError().toStdString();
        return image;
    }
};

// Two spheres and a plane with three different materials, seen from above at an angle.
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
    ball.transform.translate = {-0.4, 0.6, 0.0};
    ball.transform.scale = {0.5, 0.5, 0.5};
    ball.material.ka = {0.2, 0.1, 0.1};
    ball.material.kd = {0.7, 0.2, 0.2};
    ball.material.ks = {0.8, 0.8, 0.8};
    ball.material.shininess = 60.0;
    core::Object metal = ball;
    metal.transform.translate = {0.6, 0.4, 0.3};
    metal.transform.scale = {0.35, 0.35, 0.35};
    metal.material.kd = {0.1, 0.1, 0.12};
    metal.material.ks = {0.9, 0.85, 0.7};
    metal.material.shininess = 3000.0;  // HAS_STEEP_POWER
    s.objects = {plane, ball, metal};
    return s;
}

core::Scene oneLightScene()
{
    core::Scene s = baseScene();
    core::Light point = makeLight(core::LightType::Point, {0.8, 0.8, 0.8});
    point.position = {0.8, 1.8, 0.9};
    s.lights = {makeLight(core::LightType::Ambient, {0.1, 0.1, 0.1}), point};
    return s;
}

/// oneLightScene with a second point light 1e20 away: its |toLight|² overflows float, so both
/// programs take the scaled safeNormalize (VariantKey::extremeGeometry, HAS_EXTREME_GEOMETRY).
core::Scene farLightScene()
{
    core::Scene s = oneLightScene();
    core::Light far = makeLight(core::LightType::Point, {0.5, 0.5, 0.5});
    far.position = 1e20 * glm::normalize(glm::dvec3(-0.4, 1.0, 0.3));
    s.lights.push_back(far);
    return s;
}

/// 16 lights of every type and feature: attenuation, cones (narrow, wide, 180°), exponents.
core::Scene sixteenLightScene()
{
    core::Scene s = baseScene();
    s.lights.push_back(makeLight(core::LightType::Ambient, {0.05, 0.04, 0.03}));
    s.lights.push_back(makeLight(core::LightType::Ambient, {0.03, 0.05, 0.02}));
    for (int i = 0; i < 14; ++i) {
        const double a = 0.45 * i;
        const core::LightType type = i % 3 == 0   ? core::LightType::Point
                                     : i % 3 == 1 ? core::LightType::Spot
                                                  : core::LightType::Directional;
        core::Light l = makeLight(type, {0.1 + 0.02 * i, 0.2, 0.3 - 0.01 * i});
        l.position = {1.5 * std::cos(a), 1.2 + 0.1 * i, 1.5 * std::sin(a)};
        l.direction = {-std::cos(a), -1.5, -std::sin(a)};
        if (i % 2 == 0)
            l.attenuation = {1.0, 0.1 * (i % 4), 0.05};
        l.cutoffDeg = i == 1 ? 180.0 : 25.0 + 9.0 * i;
        l.exponent = i % 4 == 1 ? 0.0 : 0.5 * i;
        s.lights.push_back(l);
    }
    return s;
}

/// "n of N values differ, by at most d" (for failure messages).
std::string differences(const core::Image &a, const core::Image &b)
{
    if (a.rgba.size() != b.rgba.size())
        return "sizes differ";
    int n = 0;
    double d = 0.0;
    for (size_t i = 0; i < a.rgba.size(); ++i)
        if (std::memcmp(&a.rgba[i], &b.rgba[i], sizeof(float)) != 0) {
            ++n;
            d = std::max(d, double(std::abs(a.rgba[i] - b.rgba[i])));
        }
    return std::to_string(n) + " of " + std::to_string(a.rgba.size()) + " values differ, by at most " +
           std::to_string(d * 255.0) + "/255";
}

/// The images as saved (CONTRACT §1's 8-bit quantisation) are byte for byte the same, and the
/// float values within 5e-3/255: llvmpipe compiles the arithmetic around a constant a little
/// differently (a fused or reassociated product rounds otherwise: at most 3e-5/255 seen per
/// pixel, 1.4e-3/255 for Gouraud's per-vertex colours), so the floats are not promised bit for
/// bit; the pictures are.
bool sameImage(const core::Image &a, const core::Image &b)
{
    if (a.empty() || a.width != b.width || a.height != b.height || a.toRgba8() != b.toRgba8())
        return false;
    for (size_t i = 0; i < a.rgba.size(); ++i)
        if (!(std::abs(a.rgba[i] - b.rgba[i]) <= 5e-3f / 255.0f))
            return false;
    return true;
}

/// Pixels that are not the background: the test means something only when it draws.
int litPixels(const core::Image &image, const core::Image &background)
{
    int n = 0;
    for (size_t i = 0; i + 3 < image.rgba.size(); i += 4)
        n += image.rgba[i] != background.rgba[i] || image.rgba[i + 2] != background.rgba[i + 2];
    return n;
}

TEST_F(BakedTest, bakedProgramDrawsTheUniformProgramsImageByteForByteAtOneAndSixteenLightsAndWithALightAt1e20)
{
    core::Scene empty = baseScene();
    empty.objects.clear();
    const core::Image background = render(empty, ui::RenderOptions::Bake::Off);
    ASSERT_FALSE(core::variantKeyFor(oneLightScene()).extremeGeometry);
    ASSERT_FALSE(core::variantKeyFor(sixteenLightScene()).extremeGeometry);
    ASSERT_TRUE(core::variantKeyFor(farLightScene()).extremeGeometry);
    for (const core::Scene &scene : {oneLightScene(), sixteenLightScene(), farLightScene()}) {
        for (core::TermView view :
             {core::TermView::Combined, core::TermView::Ambient, core::TermView::Specular}) {
            const core::Image uniforms = render(scene, ui::RenderOptions::Bake::Off, view);
            EXPECT_EQ(m_renderer.lastBakedDraws(), 0);
            const core::Image baked = render(scene, ui::RenderOptions::Bake::Now, view);
            EXPECT_EQ(m_renderer.lastBakedDraws(), 3) << "every object drawn by a baked program";
            EXPECT_TRUE(sameImage(uniforms, baked)) << scene.lights.size() << " lights, term view "
                                                    << int(view) << ": " << differences(uniforms, baked);
            EXPECT_GT(litPixels(baked, background), 500);
        }
    }
}

TEST_F(BakedTest, bakedImageStaysIdenticalForBlinnPhongGouraudFlatAndSrgb)
{
    core::Scene scene = sixteenLightScene();
    const std::pair<core::Interpolation, core::Reflection> modes[] = {
        {core::Interpolation::Phong, core::Reflection::BlinnPhong},
        {core::Interpolation::Gouraud, core::Reflection::Phong},
        {core::Interpolation::Flat, core::Reflection::Phong},
    };
    for (const auto &[interpolation, reflection] : modes) {
        scene.shading.interpolation = interpolation;
        scene.shading.reflection = reflection;
        scene.encoding = core::Encoding::Srgb;
        const core::Image uniforms = render(scene, ui::RenderOptions::Bake::Off);
        const core::Image baked = render(scene, ui::RenderOptions::Bake::Now);
        const std::vector<std::uint8_t> a = uniforms.toRgba8(), b = baked.toRgba8();
        int bytes = 0;
        for (size_t i = 0; i < a.size(); ++i)
            bytes += a[i] != b[i];
        EXPECT_TRUE(sameImage(uniforms, baked))
            << int(interpolation) << " " << int(reflection) << ": " << differences(uniforms, baked)
            << "; bytes differing " << bytes;
    }
}

TEST_F(BakedTest, bakedProgramIsKeyedByTheValuesItBaked)
{
    core::Scene scene = oneLightScene();
    const core::Image first = render(scene, ui::RenderOptions::Bake::Now);
    const long long builds = m_renderer.counters().programBuilds;
    // The same values again: the cached program, no build.
    EXPECT_TRUE(sameImage(render(scene, ui::RenderOptions::Bake::Now), first));
    EXPECT_EQ(m_renderer.counters().programBuilds, builds);
    // A new light intensity: a new program (one light set, three materials), and its image is
    // the uniform program's for the new values, not the stale one.
    scene.lights[1].intensity = {0.3, 0.9, 0.2};
    const core::Image changed = render(scene, ui::RenderOptions::Bake::Now);
    EXPECT_EQ(m_renderer.counters().programBuilds, builds + 3);
    EXPECT_FALSE(sameImage(changed, first));
    EXPECT_TRUE(sameImage(changed, render(scene, ui::RenderOptions::Bake::Off)));
    // A new material on one object: one new program only (the others are cached).
    const long long before = m_renderer.counters().programBuilds;
    scene.objects[1].material.kd = {0.1, 0.6, 0.1};
    EXPECT_TRUE(
        sameImage(render(scene, ui::RenderOptions::Bake::Now), render(scene, ui::RenderOptions::Bake::Off)));
    EXPECT_EQ(m_renderer.counters().programBuilds, before + 1 + 0);
}

TEST_F(BakedTest, manyDistinctMaterialsKeepMaterialsUniformButStillBakeTheLights)
{
    core::Scene scene = oneLightScene();
    const core::Object ball = scene.objects[1];
    scene.objects.clear();
    for (int i = 0; i < ui::GlRenderer::kMaxBakedMaterials + 2; ++i) {
        core::Object o = ball;
        o.transform.translate = {-1.2 + 0.25 * i, 0.5, 0.0};
        o.transform.scale = {0.12, 0.12, 0.12};
        o.material.kd = {0.05 * i, 0.3, 0.5};
        scene.objects.push_back(o);
    }
    const long long builds = m_renderer.counters().programBuilds;
    const core::Image baked = render(scene, ui::RenderOptions::Bake::Now);
    EXPECT_EQ(m_renderer.counters().programBuilds, builds + 1)
        << "one program: lights baked, materials uniform";
    EXPECT_EQ(m_renderer.lastBakedDraws(), int(scene.objects.size()));
    EXPECT_TRUE(sameImage(baked, render(scene, ui::RenderOptions::Bake::Off)));
}

TEST_F(BakedTest, uberProgramNeverBakes)
{
    const core::Scene scene = oneLightScene();
    ui::RenderOptions options;
    options.bake = ui::RenderOptions::Bake::Now;
    options.forcedKey = core::uberKey(2, core::variantKeyFor(scene));
    EXPECT_FALSE(m_renderer.renderToImage(scene, 32, 24, 1, options).empty());
    EXPECT_EQ(m_renderer.lastBakedDraws(), 0);
    EXPECT_EQ(m_renderer.lastDraws(), 3);
}

TEST_F(BakedTest, backgroundBakeDrawsWithUniformsUntilTheBakedProgramIsReadyThenSwapsItIn)
{
    int ready = 0;
    const ui::Outcome<> started = m_renderer.setBackgroundCompile([&ready] { ++ready; });
    ASSERT_TRUE(started) << started.error().toStdString();
    const core::Scene scene = sixteenLightScene();
    const core::Image uniforms = render(scene, ui::RenderOptions::Bake::Off);
    // The first background frame: drawn at once with the uniform program; seven baked programs
    // are requested, not built on this thread: per material, one with the eye baked and the
    // one without it that draws while the camera moves, and one with the lights alone that
    // draws while a material changes.
    const long long builds = m_renderer.counters().programBuilds;
    const core::Image first = render(scene, ui::RenderOptions::Bake::Background);
    EXPECT_EQ(m_renderer.lastBakedDraws(), 0);
    EXPECT_EQ(m_renderer.counters().programBuilds, builds) << "no compile on the drawing thread";
    EXPECT_TRUE(sameImage(first, uniforms));
    EXPECT_EQ(m_renderer.pendingBackgroundCompiles(), 7);
    // A second frame before they are ready does not ask again.
    render(scene, ui::RenderOptions::Bake::Background);
    EXPECT_LE(m_renderer.pendingBackgroundCompiles(), 7);
    waitForBuilds(ready, 7);
    // The next frame takes them into use: every object baked, the same image.
    const core::Image swapped = render(scene, ui::RenderOptions::Bake::Background);
    EXPECT_EQ(m_renderer.pendingBackgroundCompiles(), 0);
    EXPECT_EQ(m_renderer.lastBakedDraws(), 3);
    EXPECT_EQ(m_renderer.counters().programBuilds, builds + 7);
    EXPECT_TRUE(sameImage(swapped, uniforms)) << m_renderer.lastError().toStdString();
}

TEST_F(BakedTest, aMovedCameraDrawsWithLightsAndMaterialsStillBakedWhileItsOwnProgramCompiles)
{
    int ready = 0;
    const ui::Outcome<> started = m_renderer.setBackgroundCompile([&ready] { ++ready; });
    ASSERT_TRUE(started) << started.error().toStdString();
    core::Scene scene = oneLightScene();
    render(scene, ui::RenderOptions::Bake::Background);
    ASSERT_EQ(m_renderer.pendingBackgroundCompiles(), 7);
    waitForBuilds(ready, 7);
    render(scene, ui::RenderOptions::Bake::Background);
    ASSERT_EQ(m_renderer.lastBakedDraws(), 3);

    // The camera orbits (the editor draws with IfReady while anything is dragged): no program
    // is built or requested, and every object still draws with its lights and material baked,
    // the uniform program's picture from the new eye.
    scene.camera.eye = {-1.9, 1.4, 2.6};
    const long long builds = m_renderer.counters().programBuilds;
    const core::Image moving = render(scene, ui::RenderOptions::Bake::IfReady);
    EXPECT_EQ(m_renderer.counters().programBuilds, builds);
    EXPECT_EQ(m_renderer.pendingBackgroundCompiles(), 0);
    EXPECT_EQ(m_renderer.lastBakedDraws(), 3) << "the programs without the eye baked";
    const core::Image uniforms = render(scene, ui::RenderOptions::Bake::Off);
    EXPECT_TRUE(sameImage(moving, uniforms)) << differences(moving, uniforms);

    // It settles: only the three programs for the new eye are requested.
    render(scene, ui::RenderOptions::Bake::Background);
    EXPECT_EQ(m_renderer.pendingBackgroundCompiles(), 3);
    EXPECT_EQ(m_renderer.lastBakedDraws(), 3);
    waitForBuilds(ready, 10);
    const core::Image settled = render(scene, ui::RenderOptions::Bake::Background);
    EXPECT_EQ(m_renderer.pendingBackgroundCompiles(), 0);
    EXPECT_TRUE(sameImage(settled, uniforms)) << differences(settled, uniforms);
}

TEST_F(BakedTest, aChangedMaterialDrawsWithTheLightsStillBakedWhileItsOwnProgramsCompile)
{
    int ready = 0;
    const ui::Outcome<> started = m_renderer.setBackgroundCompile([&ready] { ++ready; });
    ASSERT_TRUE(started) << started.error().toStdString();
    core::Scene scene = oneLightScene();
    render(scene, ui::RenderOptions::Bake::Background);
    waitForBuilds(ready, 7);
    render(scene, ui::RenderOptions::Bake::Background);
    ASSERT_EQ(m_renderer.lastBakedDraws(), 3);

    // An α drag on the first object (IfReady): neither of its programs with the material baked
    // is ready, so it draws with the lights alone baked; the others keep theirs. Nothing is
    // built or requested, and the picture is the uniform program's.
    scene.objects[0].material.shininess *= 3.0;
    const long long builds = m_renderer.counters().programBuilds;
    const core::Image dragged = render(scene, ui::RenderOptions::Bake::IfReady);
    EXPECT_EQ(m_renderer.counters().programBuilds, builds);
    EXPECT_EQ(m_renderer.pendingBackgroundCompiles(), 0);
    EXPECT_EQ(m_renderer.lastBakedDraws(), 3) << "the changed object with its lights baked";
    const core::Image uniforms = render(scene, ui::RenderOptions::Bake::Off);
    EXPECT_TRUE(sameImage(dragged, uniforms)) << differences(dragged, uniforms);

    // It settles: the changed object's two programs with its new material are requested.
    render(scene, ui::RenderOptions::Bake::Background);
    EXPECT_EQ(m_renderer.pendingBackgroundCompiles(), 2);
    waitForBuilds(ready, 9);
    const core::Image settled = render(scene, ui::RenderOptions::Bake::Background);
    EXPECT_EQ(m_renderer.lastBakedDraws(), 3);
    EXPECT_TRUE(sameImage(settled, uniforms)) << differences(settled, uniforms);
}

}  // namespace

int main(int argc, char **argv)
{
    return gltest::runGlTests(argc, argv, gltest::AppKind::Gui, true, "baked_test");
}
