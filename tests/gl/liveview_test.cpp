// The live viewport's own frame, once still, against the export of the same view
// (Viewport::renderToImage, the path of File → Export Image and `--screenshot`): one picture,
// whatever the host (QOpenGLWidget or the native QOpenGLWindow), the light and its shadows,
// the term view, the layout and the interpolation. The frame is read back from the window's
// own framebuffer (Viewport::grabFramebuffer), so a defect only the live path has shows here.
// Needs a display with OpenGL 3.3 (Xvfb).
#include "support/gltestsupport.h"

#include "core/model/scene.h"
#include "ui/editing/document.h"
#include "ui/widgets/viewport.h"

#include <QApplication>
#include <QDeadlineTimer>
#include <QImage>
#include <QTest>
#include <QUndoStack>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <string>

namespace {

/// A ball over a floor and one shadowing light of `type` (radius or angular size `size`),
/// plus an ambient light.
core::Scene ballOnFloor(core::LightType type, double size)
{
    core::Scene s;
    s.camera.eye = core::Vec3(0.0, 2.5, 5.0);
    s.camera.target = core::Vec3(0.0, 0.3, 0.0);
    s.lights.push_back(gltest::makeLight(core::LightType::Ambient, core::Color(0.1)));
    core::Light light = gltest::makeLight(type, core::Color(1.0));
    light.shadows = true;
    light.position = core::Vec3(1.0, 4.0, 1.0);
    light.direction = core::Vec3(-0.3, -1.0, -0.3);
    if (type == core::LightType::Spot) {
        light.direction = core::Vec3(-1.0, -4.0, -1.0);
        light.cutoffDeg = 35.0;
        light.exponent = 4.0;
    }
    if (type == core::LightType::Directional)
        light.angularDiameterDeg = size;
    else
        light.radius = size;
    s.lights.push_back(light);
    core::Object ball;
    ball.name = "ball";
    ball.geometry.kind = core::GeometryKind::Sphere;
    ball.geometry.segments = 48;
    ball.transform.translate = core::Vec3(0.0, 0.8, 0.0);
    ball.transform.scale = core::Vec3(0.8);
    ball.material.ka = core::Color(0.1, 0.0, 0.0);
    ball.material.kd = core::Color(0.6, 0.05, 0.05);
    ball.material.ks = core::Color(0.5);
    ball.material.shininess = 32.0;
    s.objects.push_back(ball);
    core::Object floor;
    floor.name = "floor";
    floor.geometry.kind = core::GeometryKind::Plane;
    floor.transform.scale = core::Vec3(4.0);
    floor.material.ka = core::Color(0.1);
    floor.material.kd = core::Color(0.6);
    floor.material.ks = core::Color(0.0);
    floor.material.shininess = 1.0;
    s.objects.push_back(floor);
    return s;
}

struct Difference
{
    int worst = 0;      ///< largest channel difference, 8-bit steps
    int differing = 0;  ///< pixels with any channel apart
};

/// The shown frame against the export, the export's float values as 8-bit (nearest).
Difference compare(const QImage &shown, const core::Image &exported)
{
    Difference d;
    for (int y = 0; y < shown.height(); ++y)
        for (int x = 0; x < shown.width(); ++x) {
            const QRgb s = shown.pixel(x, y);
            const float *e = exported.pixel(x, y);
            const int ref[3] = {int(std::floor(255.0f * std::clamp(e[0], 0.0f, 1.0f) + 0.5f)),
                                int(std::floor(255.0f * std::clamp(e[1], 0.0f, 1.0f) + 0.5f)),
                                int(std::floor(255.0f * std::clamp(e[2], 0.0f, 1.0f) + 0.5f))};
            const int worst = std::max({std::abs(qRed(s) - ref[0]), std::abs(qGreen(s) - ref[1]),
                                        std::abs(qBlue(s) - ref[2])});
            d.worst = std::max(d.worst, worst);
            d.differing += worst > 0 ? 1 : 0;
        }
    return d;
}

/// The pixels of two same-size frames whose channels are all within `tolerance` of each other.
int pixelsWithin(const QImage &a, const QImage &b, int tolerance)
{
    int n = 0;
    for (int y = 0; y < a.height(); ++y)
        for (int x = 0; x < a.width(); ++x) {
            const QRgb p = a.pixel(x, y), q = b.pixel(x, y);
            n += std::max({std::abs(qRed(p) - qRed(q)), std::abs(qGreen(p) - qGreen(q)),
                           std::abs(qBlue(p) - qBlue(q))}) <= tolerance ? 1 : 0;
        }
    return n;
}

struct Case
{
    std::string name;
    core::Scene scene;
    std::function<void(ui::Viewport &)> setUp;  ///< view state (term view, layout), or none
};

std::vector<Case> cases()
{
    using core::LightType;
    std::vector<Case> all;
    all.push_back({"hard point", ballOnFloor(LightType::Point, 0.0), {}});
    all.push_back({"hard sun", ballOnFloor(LightType::Directional, 0.0), {}});
    all.push_back({"hard spot", ballOnFloor(LightType::Spot, 0.0), {}});
    all.push_back({"soft point", ballOnFloor(LightType::Point, 0.3), {}});
    all.push_back({"soft sun", ballOnFloor(LightType::Directional, 6.0), {}});
    all.push_back({"soft spot", ballOnFloor(LightType::Spot, 0.3), {}});
    all.push_back({"hard point, visibility view", ballOnFloor(LightType::Point, 0.0),
                   [](ui::Viewport &v) { v.setTermView(core::TermView::Visibility); }});
    all.push_back({"soft point, visibility view", ballOnFloor(LightType::Point, 0.3),
                   [](ui::Viewport &v) { v.setTermView(core::TermView::Visibility); }});
    all.push_back({"hard sun, diffuse term", ballOnFloor(LightType::Directional, 0.0),
                   [](ui::Viewport &v) { v.setTermView(core::TermView::Diffuse); }});
    all.push_back({"hard point, four-up", ballOnFloor(LightType::Point, 0.0),
                   [](ui::Viewport &v) { v.setViewLayout(ui::ViewLayout::FourUp); }});
    all.push_back({"soft point, A/B compare", ballOnFloor(LightType::Point, 0.3),
                   [](ui::Viewport &v) { v.setViewLayout(ui::ViewLayout::Compare); }});
    // CONTRACT §3 in the still view: the mean of the passes over the light, then the clamp (in
    // the penumbra of a light six times too bright, clamping each pass first would darken it).
    core::Scene overexposed = ballOnFloor(LightType::Point, 0.3);
    overexposed.lights[1].intensity = core::Color(6.0);
    all.push_back({"soft point, overexposed", overexposed, {}});
    core::Scene flat = ballOnFloor(LightType::Point, 0.0);
    flat.shading.interpolation = core::Interpolation::Flat;
    all.push_back({"hard point, flat", flat, {}});
    core::Scene gouraud = ballOnFloor(LightType::Spot, 0.0);
    gouraud.shading.interpolation = core::Interpolation::Gouraud;
    gouraud.shading.reflection = core::Reflection::BlinnPhong;
    all.push_back({"hard spot, Gouraud Blinn-Phong", gouraud, {}});
    return all;
}

void expectShownIsExported(ui::ViewportHost host)
{
    for (const Case &c : cases()) {
        SCOPED_TRACE(c.name);
        ui::Document document;
        document.setScene(c.scene);
        ui::Viewport view(&document, nullptr, host);
        view.setShowGizmos(false);  // the editing aids are the one thing the export leaves out
        if (c.setUp)
            c.setUp(view);
        view.resize(320, 240);
        view.show();
        ASSERT_NO_FATAL_FAILURE(gltest::settle(view));
        const QImage shown = view.grabFramebuffer().convertToFormat(QImage::Format_RGB32);
        ASSERT_EQ(shown.size(), QSize(320, 240));
        const ui::Outcome<core::Image> exported = view.renderToImage(320, 240, 1);
        ASSERT_TRUE(exported) << exported.error().toStdString();
        const Difference d = compare(shown, exported.value());
        // 8-bit rounding of the same float values: the window's framebuffer rounds in GL, the
        // export in the test; a pixel may fall either side of a half step.
        EXPECT_LE(d.worst, 1) << d.differing << " pixels differ";
        EXPECT_LE(d.differing, shown.width() * shown.height() / 200);
    }
}

TEST(LiveView, theStillWidgetViewShowsWhatTheExportShowsForEveryLightViewAndLayout)
{
    expectShownIsExported(ui::ViewportHost::Widget);
}

TEST(LiveView, theStillNativeViewShowsWhatTheExportShowsForEveryLightViewAndLayout)
{
    expectShownIsExported(ui::ViewportHost::Native);
}

// View → Reduced Resolution While Moving (Viewport::kMovingDivisor): while a value is dragged,
// and in the first frames after an undo, the scene pass draws at half the width and height and
// the frame is its picture stretched (near the still picture, not black or stale); once still,
// the frame is the export's again. Off, a drag draws at the full size.
TEST(LiveView, whileMovingTheSceneIsDrawnAtHalfSizeAndOnceStillTheFrameIsTheExportAgain)
{
    for (ui::ViewportHost host : {ui::ViewportHost::Widget, ui::ViewportHost::Native}) {
        SCOPED_TRACE(ui::viewportHostName(host).toStdString());
        ui::Document document;
        document.setScene(ballOnFloor(core::LightType::Point, 0.3));
        ui::Viewport view(&document, nullptr, host);
        view.setShowGizmos(false);
        view.setReducedWhileMoving(true);
        view.resize(320, 240);
        view.show();
        ASSERT_NO_FATAL_FAILURE(gltest::settle(view));
        EXPECT_EQ(view.renderer().lastSceneSize(), QSize(320, 240));
        EXPECT_FALSE(view.lastFrameReduced());
        const QImage still = view.grabFramebuffer().convertToFormat(QImage::Format_RGB32);

        // An α drag: the ball's shininess moved inside an interaction, as the slider does.
        const QString key = QStringLiteral("material:0:shininess");
        document.beginInteraction(key);
        core::Material m = document.scene().objects[0].material;
        m.shininess = 40.0;
        ASSERT_TRUE(document.setMaterial(0, m, key));
        ASSERT_NO_FATAL_FAILURE(gltest::waitForFrame(view));
        EXPECT_EQ(view.renderer().lastSceneSize(), QSize(160, 120));
        EXPECT_TRUE(view.lastFrameReduced());
        // The frame is the stretched half-size picture: as large as the view and near the still
        // one (a highlight a little narrower, the edges softer), not a blank or a quarter.
        const QImage moving = view.grabFramebuffer().convertToFormat(QImage::Format_RGB32);
        ASSERT_EQ(moving.size(), QSize(320, 240));
        const int near = pixelsWithin(moving, still, 16);
        EXPECT_GE(near, moving.width() * moving.height() * 9 / 10) << near << " of " << moving.width() * moving.height();
        document.endInteraction();

        ASSERT_NO_FATAL_FAILURE(gltest::settle(view));
        EXPECT_EQ(view.renderer().lastSceneSize(), QSize(320, 240));
        const QImage shown = view.grabFramebuffer().convertToFormat(QImage::Format_RGB32);
        const ui::Outcome<core::Image> exported = view.renderToImage(320, 240, 1);
        ASSERT_TRUE(exported) << exported.error().toStdString();
        const Difference d = compare(shown, exported.value());
        EXPECT_LE(d.worst, 1) << d.differing << " pixels differ";
        EXPECT_LE(d.differing, shown.width() * shown.height() / 200);

        // The first frame after an undo is a moving one too.
        document.undoStack()->undo();
        ASSERT_NO_FATAL_FAILURE(gltest::waitForFrame(view));
        EXPECT_EQ(view.renderer().lastSceneSize(), QSize(160, 120));
        ASSERT_NO_FATAL_FAILURE(gltest::settle(view));

        // Off: the drag draws at the full size.
        view.setReducedWhileMoving(false);
        document.beginInteraction(key);
        m.shininess = 50.0;
        ASSERT_TRUE(document.setMaterial(0, m, key));
        ASSERT_NO_FATAL_FAILURE(gltest::waitForFrame(view));
        EXPECT_EQ(view.renderer().lastSceneSize(), QSize(320, 240));
        EXPECT_FALSE(view.lastFrameReduced());
        document.endInteraction();
    }
}

// Two soft-shadowed lights each evaluate their PCSS per pixel, so while moving the scene is
// drawn at a third of each side (Viewport::kMovingDivisorSoftLights); the rule counts only
// enabled lights with shadows on and a size, and the status bar's divisor is the frame's.
TEST(LiveView, withTwoSoftShadowedLightsTheMovingSceneIsDrawnAtAThirdOfEachSide)
{
    core::Scene one = ballOnFloor(core::LightType::Point, 0.3);
    EXPECT_EQ(ui::Viewport::movingDivisor(one), ui::Viewport::kMovingDivisor);
    core::Scene two = one;
    core::Light spot = ballOnFloor(core::LightType::Spot, 0.3).lights[1];
    spot.position = core::Vec3(-2.0, 4.0, 1.0);
    spot.direction = core::Vec3(2.0, -3.2, -1.0);
    two.lights.push_back(spot);
    EXPECT_EQ(ui::Viewport::movingDivisor(two), ui::Viewport::kMovingDivisorSoftLights);
    for (auto unsoft : {+[](core::Light &l) { l.enabled = false; }, +[](core::Light &l) { l.shadows = false; },
                        +[](core::Light &l) { l.radius = 0.0; }}) {
        core::Scene s = two;
        unsoft(s.lights[2]);
        EXPECT_EQ(ui::Viewport::movingDivisor(s), ui::Viewport::kMovingDivisor);
    }
    core::Scene sun = two;
    sun.lights[2] = ballOnFloor(core::LightType::Directional, 6.0).lights[1];
    EXPECT_EQ(ui::Viewport::movingDivisor(sun), ui::Viewport::kMovingDivisorSoftLights);

    for (ui::ViewportHost host : {ui::ViewportHost::Widget, ui::ViewportHost::Native}) {
        SCOPED_TRACE(ui::viewportHostName(host).toStdString());
        ui::Document document;
        document.setScene(two);
        ui::Viewport view(&document, nullptr, host);
        view.setShowGizmos(false);
        view.setReducedWhileMoving(true);
        view.resize(320, 240);
        view.show();
        ASSERT_NO_FATAL_FAILURE(gltest::settle(view));
        EXPECT_EQ(view.lastFrameDivisor(), 1);
        const QImage still = view.grabFramebuffer().convertToFormat(QImage::Format_RGB32);
        const QString key = QStringLiteral("material:0:shininess");
        document.beginInteraction(key);
        core::Material m = document.scene().objects[0].material;
        m.shininess = 40.0;
        ASSERT_TRUE(document.setMaterial(0, m, key));
        ASSERT_NO_FATAL_FAILURE(gltest::waitForFrame(view));
        EXPECT_EQ(view.renderer().lastSceneSize(), QSize(107, 80));
        EXPECT_EQ(view.lastFrameDivisor(), 3);
        // Stretched over the whole view and near the still picture, as at half size.
        const QImage moving = view.grabFramebuffer().convertToFormat(QImage::Format_RGB32);
        ASSERT_EQ(moving.size(), QSize(320, 240));
        const int near = pixelsWithin(moving, still, 16);
        EXPECT_GE(near, moving.width() * moving.height() * 9 / 10) << near << " of " << moving.width() * moving.height();
        document.endInteraction();
        ASSERT_NO_FATAL_FAILURE(gltest::settle(view));
        EXPECT_EQ(view.renderer().lastSceneSize(), QSize(320, 240));
        EXPECT_EQ(view.lastFrameDivisor(), 1);
    }
}

// The defect the comparison above was written for: a point light of radius 0 with shadows on
// (what ticking "shadows" gives) and a sun of angular diameter 0 cast their hard shadow in the
// live view. Its baked program, compiled in the background, was never sent the shadow
// uniforms, so the floor under the ball was lit as if nothing stood in the way.
TEST(LiveView, aHardShadowIsDarkUnderTheBallInTheShownFrameOfBothHosts)
{
    for (ui::ViewportHost host : {ui::ViewportHost::Widget, ui::ViewportHost::Native})
        for (core::LightType type : {core::LightType::Point, core::LightType::Directional}) {
            SCOPED_TRACE(std::string(ui::viewportHostName(host).toStdString()) +
                         (type == core::LightType::Point ? " point" : " sun"));
            ui::Document document;
            core::Scene scene = ballOnFloor(type, 0.0);
            document.setScene(scene);
            ui::Viewport view(&document, nullptr, host);
            view.resize(320, 240);
            view.show();
            ASSERT_NO_FATAL_FAILURE(gltest::settle(view));
            ASSERT_TRUE(view.renderer().lastSceneKey().shadows);
            EXPECT_GT(view.renderer().lastBakedDraws(), 0);  // the background-built program drew
            const QImage shown = view.grabFramebuffer().convertToFormat(QImage::Format_RGB32);
            scene.lights[1].shadows = false;
            document.setScene(scene);
            ASSERT_NO_FATAL_FAILURE(gltest::settle(view));
            const QImage unshadowed = view.grabFramebuffer().convertToFormat(QImage::Format_RGB32);
            // The floor in the ball's shadow: pixels of the open floor (lit without shadows, far
            // from red) that the shadow makes less than half as bright.
            int darkened = 0;
            for (int y = 0; y < shown.height(); ++y)
                for (int x = 0; x < shown.width(); ++x) {
                    const QRgb a = shown.pixel(x, y), b = unshadowed.pixel(x, y);
                    const bool floor = qGreen(b) > 100 && std::abs(qRed(b) - qGreen(b)) < 8;
                    darkened += floor && 2 * qGreen(a) < qGreen(b) ? 1 : 0;
                }
            EXPECT_GT(darkened, 1000) << "pixels of the floor in shadow";
        }
}

}  // namespace

int main(int argc, char **argv)
{
    return gltest::runGlTests(argc, argv, gltest::AppKind::Widgets, false, "liveview_test");
}
