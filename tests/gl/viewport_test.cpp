// The viewport's editing aids as a user drives them (QTest mouse events), and the view modes'
// images against single renders. Needs a display with OpenGL 3.3 (Xvfb). Own main: a
// QApplication; renderer tests use one offscreen context, widget tests their own.
#include "core/cpu/cpurenderer.h"
#include "core/io/materiallibrary.h"
#include "core/model/phongshading.h"
#include "support/gltestsupport.h"
#include "tests/core/support/textures.h"
#include "ui/editing/document.h"
#include "ui/gl/gizmos.h"
#include "ui/gl/glrenderer.h"
#include "ui/mainwindow.h"
#include "ui/panels/probepanel.h"
#include "ui/widgets/probe.h"
#include "ui/widgets/viewport.h"

#include <QAction>
#include <QApplication>
#include <QElapsedTimer>
#include <QTableWidget>
#include <QTest>
#include <QUndoStack>

#include <glm/gtc/matrix_transform.hpp>
#include <gtest/gtest.h>

#include <cmath>

namespace {

constexpr float kTol = 1.0f / 255.0f;

// The default scene (red plastic unit sphere, eye at (0, 0, 4)) with its key light moved to
// (1.2, 0.9, 1.5), where its gizmo is in view and not over the sphere's centre.
core::Scene gizmoScene()
{
    core::Scene s = core::ballScene();
    s.lights[1].position = core::Vec3(1.2, 0.9, 1.5);
    return s;
}

void spin(int ms)
{
    QElapsedTimer t;
    t.start();
    while (t.elapsed() < ms)
        QApplication::processEvents(QEventLoop::AllEvents, 10);
}

// ---- gizmos -----------------------------------------------------------------------------

TEST(ViewportGizmo, draggingAPointLightGizmoMovesTheLightWithTheCursorInTheViewPlaneAsOneUndoStep)
{
    ui::Document document;
    document.setScene(gizmoScene());
    ui::Viewport viewport(&document);
    viewport.resize(400, 300);
    viewport.show();
    const std::optional<QPointF> at = viewport.gizmoPosition(1);
    ASSERT_TRUE(at);
    ASSERT_EQ(viewport.gizmoAt(*at), 1);
    const int stepsBefore = document.undoStack()->count();
    const QPoint press = at->toPoint();
    QTest::mousePress(&viewport, Qt::LeftButton, Qt::NoModifier, press);
    QTest::mouseMove(&viewport, press + QPoint(20, -10));
    QTest::mouseMove(&viewport, press + QPoint(40, -20));
    QTest::mouseRelease(&viewport, Qt::LeftButton, Qt::NoModifier, press + QPoint(40, -20));

    const core::Light moved = document.scene().lights[1];
    // In the plane through the light parallel to the view plane: the depth (z, as the camera
    // looks along −z) is kept, x grows and y grows (screen up).
    EXPECT_NEAR(moved.position.z, 1.5, 1e-9);
    EXPECT_GT(moved.position.x, 1.2);
    EXPECT_GT(moved.position.y, 0.9);
    // The gizmo followed the cursor exactly: 40 px right, 20 px up of where it was.
    const std::optional<QPointF> now = viewport.gizmoPosition(1);
    ASSERT_TRUE(now);
    EXPECT_NEAR(now->x() - at->x(), 40.0, 1e-6);
    EXPECT_NEAR(now->y() - at->y(), -20.0, 1e-6);
    EXPECT_EQ(document.selectedLight(), 1);
    // One drag, one step; undo puts the light back.
    EXPECT_EQ(document.undoStack()->count(), stepsBefore + 1);
    document.undoStack()->undo();
    EXPECT_EQ(document.scene().lights[1].position, core::Vec3(1.2, 0.9, 1.5));
}

TEST(ViewportGizmo, pressAwayFromEveryGizmoOrbitsAndMovesNoLight)
{
    ui::Document document;
    document.setScene(gizmoScene());
    ui::Viewport viewport(&document);
    viewport.resize(400, 300);
    viewport.show();
    const core::Camera before = document.scene().camera;
    QTest::mousePress(&viewport, Qt::LeftButton, Qt::NoModifier, QPoint(30, 250));
    QTest::mouseMove(&viewport, QPoint(70, 260));
    QTest::mouseRelease(&viewport, Qt::LeftButton, Qt::NoModifier, QPoint(70, 260));
    EXPECT_EQ(document.scene().lights, gizmoScene().lights);
    EXPECT_NE(document.scene().camera.eye, before.eye);
}

TEST(ViewportGizmo, draggingADirectionalArrowRotatesItsDirectionTowardsTheSceneCentre)
{
    core::Scene s = core::ballScene();
    core::Light sun;
    sun.type = core::LightType::Directional;
    sun.direction = glm::normalize(core::Vec3(-1.0, -0.5, -1.0));
    s.lights.push_back(sun);
    ui::Document document;
    document.setScene(s);
    ui::Viewport viewport(&document);
    viewport.resize(400, 300);
    viewport.show();
    const std::optional<QPointF> at = viewport.gizmoPosition(2);
    ASSERT_TRUE(at);
    ASSERT_EQ(viewport.gizmoAt(*at), 2);
    const QPoint press = at->toPoint();
    QTest::mousePress(&viewport, Qt::LeftButton, Qt::NoModifier, press);
    QTest::mouseMove(&viewport, press + QPoint(-30, 0));
    QTest::mouseRelease(&viewport, Qt::LeftButton, Qt::NoModifier, press + QPoint(-30, 0));
    const core::Light after = document.scene().lights[2];
    EXPECT_NE(after.direction, sun.direction);
    EXPECT_NEAR(glm::length(after.direction), 1.0, 1e-12);
    EXPECT_EQ(after.position, sun.position);  // only the direction is the directional's state
    // The handle moved left on screen, so the light now comes more from the left: s.x grows.
    EXPECT_GT(after.direction.x, sun.direction.x);
}

TEST(Gizmos, spotConeLinesLeaveTheApexAtTheCutoffAngle)
{
    core::Scene s = core::ballScene();
    core::Light spot;
    spot.type = core::LightType::Spot;
    spot.position = core::Vec3(0.0, 3.0, 0.0);
    spot.direction = core::Vec3(0.0, -1.0, 0.0);
    spot.cutoffDeg = 25.0;
    s.lights = {spot};
    ui::OverlayLines lines;
    ui::appendLightGizmos(s, core::sceneSphere(s, {}), -1, 300, lines);
    int atCutoff = 0;
    for (size_t k = 0; k + 1 < lines.vertices.size(); k += 2) {
        const glm::dvec3 a(lines.vertices[k].position), b(lines.vertices[k + 1].position);
        if (glm::length(a - glm::dvec3(spot.position)) > 1e-6 || glm::length(b - a) < 0.5)
            continue;
        const double angle =
            glm::degrees(std::acos(glm::dot(glm::normalize(b - a), glm::dvec3(spot.direction))));
        if (std::abs(angle - 25.0) < 1e-3)
            ++atCutoff;
    }
    EXPECT_EQ(atCutoff, 16);
}

// ---- probe ------------------------------------------------------------------------------

TEST(ViewportProbe, ctrlClickProbesAndItsNumbersEqualCoreShadeAtTheRayHitAndTheCpuPixel)
{
    core::Scene s = core::ballScene();
    core::Light fill;
    fill.type = core::LightType::Directional;
    fill.direction = core::Vec3(1.0, -0.2, -0.6);
    fill.intensity = core::Color(0.3, 0.4, 0.5);
    s.lights.push_back(fill);
    ui::Document document;
    document.setScene(s);
    ui::Viewport viewport(&document);
    viewport.resize(400, 300);
    viewport.show();
    const QPoint click(230, 120);
    QTest::mouseClick(&viewport, Qt::LeftButton, Qt::ControlModifier, click);
    const ui::Probe &probe = viewport.probe();
    ASSERT_TRUE(probe.valid);
    EXPECT_EQ(probe.objectIndex, 0);
    EXPECT_EQ(document.scene().camera, s.camera);  // a probe click does not orbit

    // Independently: the ray through the click by inverting projection · view, met with the
    // unit sphere |x| = 1 (the smaller root), n = p.
    const glm::dmat4 inv =
        glm::inverse(core::projectionMatrix(s.camera, 400.0 / 300.0, 0.5, 50.0) * core::viewMatrix(s.camera));
    const double x = 2.0 * click.x() / 400.0 - 1.0, y = 1.0 - 2.0 * click.y() / 300.0;
    const glm::dvec4 nearH = inv * glm::dvec4(x, y, -1.0, 1.0), farH = inv * glm::dvec4(x, y, 1.0, 1.0);
    const glm::dvec3 o = s.camera.eye;
    const glm::dvec3 d = glm::normalize(glm::dvec3(farH) / farH.w - glm::dvec3(nearH) / nearH.w);
    const double b = glm::dot(o, d), c = glm::dot(o, o) - 1.0;
    const double t = -b - std::sqrt(b * b - c);
    const glm::dvec3 p = o + t * d;
    EXPECT_NEAR(glm::length(probe.p - p), 0.0, 1e-9);
    EXPECT_NEAR(glm::length(probe.n - p), 0.0, 1e-9);

    const core::Terms<double> expected =
        core::shade(core::toEval<double>(s.objects[0].material), core::enabledLights<double>(s), p, p, o - p,
                    s.shading.reflection);
    for (int k = 0; k < 3; ++k) {
        EXPECT_NEAR(probe.total.ambient[k], expected.ambient[k], 1e-9);
        EXPECT_NEAR(probe.total.diffuse[k], expected.diffuse[k], 1e-9);
        EXPECT_NEAR(probe.total.specular[k], expected.specular[k], 1e-9);
    }
    ASSERT_EQ(probe.lights.size(), 3u);
    EXPECT_GT(probe.lights[1].terms.specular.r + probe.lights[1].terms.diffuse.r, 0.0);
    // …and the CPU renderer's pixel there is that sum, clamped (pixel centre = the click + ½).
    QTest::mouseClick(&viewport, Qt::LeftButton, Qt::ControlModifier, click);
    core::CpuRenderOptions cpu;
    cpu.width = 400;
    cpu.height = 300;
    const ui::Probe centre =
        ui::probeAt(s, {}, ui::ViewRect {0, 0, 400, 300}, click.x() + 0.5, click.y() + 0.5);
    const core::Image image = core::renderCpu(s, cpu);
    for (int k = 0; k < 3; ++k)
        EXPECT_NEAR(image.pixel(click.x(), click.y())[k], core::clamp01(centre.total.sum()[k]), 1e-6);
}

TEST(ViewportProbe, probeFollowsLightEditsAndClearsOnAMiss)
{
    ui::Document document;
    document.setScene(core::ballScene(), {});  // the laws below are shown on the bare ball
    ui::Viewport viewport(&document);
    viewport.resize(400, 300);
    viewport.show();
    ASSERT_TRUE(viewport.probeAt(QPointF(200, 150)));
    const double before = viewport.probe().total.diffuse.r;
    core::Light key = document.scene().lights[1];
    key.intensity = core::Color(2.0);
    ASSERT_TRUE(document.setLight(1, key));
    EXPECT_NEAR(viewport.probe().total.diffuse.r, 2.0 * before, 1e-12);  // diffuse is linear in I
    viewport.setProbeTool(true);
    QTest::mouseClick(&viewport, Qt::LeftButton, Qt::NoModifier, QPoint(5, 5));  // background
    EXPECT_FALSE(viewport.probe().valid);
}

TEST(ViewportProbe, ctrlClickOnAMappedSurfaceGivesTAtItsUvAndKeepsItAfterEdits)
{
    // CONTRACT §6: the probe's terms take k_d ⊙ T(p); the equation panel prints T(p).
    ui::Document document;
    core::Material m = document.scene().objects[0].material;
    m.kdMap = core::TextureMap("c.png", std::make_shared<const core::Texture>(testtextures::solid(2, 2, 51, 102, 204)));
    ASSERT_TRUE(document.setMaterial(0, m));
    ui::Viewport viewport(&document);
    viewport.resize(400, 300);
    viewport.show();
    ASSERT_TRUE(viewport.probeAt(QPointF(200, 150)));
    ASSERT_TRUE(viewport.probe().textured);
    EXPECT_NEAR(viewport.probe().tkd.g, 102.0 / 255.0, 1e-12);
    EXPECT_EQ(viewport.probe().tks, glm::dvec3(1.0));
    core::Light key = document.scene().lights[1];
    key.intensity = core::Color(2.0);
    ASSERT_TRUE(document.setLight(1, key));  // re-evaluated: still at the same (u, v)
    EXPECT_TRUE(viewport.probe().textured);
    EXPECT_NEAR(viewport.probe().tkd.b, 204.0 / 255.0, 1e-12);
}

TEST(ViewportProbe, probePanelShowsOneRowPerEnabledLightAndTheTotalOfTheProbe)
{
    ui::Document document;
    document.setScene(core::ballScene(), {});  // the laws below are shown on the bare ball
    ui::Viewport viewport(&document);
    viewport.resize(400, 300);
    ui::ProbePanel panel(&document, &viewport);
    EXPECT_EQ(panel.table()->rowCount(), 0);
    ASSERT_TRUE(viewport.probeAt(QPointF(210, 140)));
    const ui::Probe &probe = viewport.probe();
    ASSERT_EQ(panel.table()->rowCount(), int(probe.lights.size()) + 1);
    const QStringList total =
        panel.table()->item(int(probe.lights.size()), 4)->text().split(QLatin1Char(' '), Qt::SkipEmptyParts);
    ASSERT_EQ(total.size(), 3);
    for (int k = 0; k < 3; ++k)
        EXPECT_NEAR(total[k].toDouble(), probe.total.sum()[k], 5e-5);
    const QStringList diffuse = panel.table()->item(1, 2)->text().split(QLatin1Char(' '), Qt::SkipEmptyParts);
    EXPECT_NEAR(diffuse[0].toDouble(), probe.lights[1].terms.diffuse.r, 5e-5);
    viewport.clearProbe();
    EXPECT_EQ(panel.table()->rowCount(), 0);
}

TEST(Probe, reflectedVectorMirrorsLAboutNAndHalfVectorAppearsOnlyForBlinnPhong)
{
    core::Scene s = core::ballScene();
    const ui::Probe probe =
        ui::evaluateProbe(s, 0, s.objects[0].material, core::Vec3(0.0, 0.6, 0.8), core::Vec3(0.0, 0.6, 0.8));
    const ui::ProbeLight &key = probe.lights[1];
    EXPECT_NEAR(glm::dot(key.r, probe.n), glm::dot(key.l, probe.n), 1e-12);
    EXPECT_NEAR(glm::length(key.r), 1.0, 1e-12);
    EXPECT_NEAR(glm::length(glm::cross(key.r + key.l, probe.n)), 0.0, 1e-12);  // r + l ∥ n
    const auto hasColour = [](const ui::OverlayLines &lines, const glm::vec3 &c) {
        for (const ui::OverlayVertex &v : lines.vertices)
            if (v.colour == c)
                return true;
        return false;
    };
    ui::OverlayLines phong;
    ui::appendProbeArrows(probe, s, 1, 0.5, phong);
    EXPECT_TRUE(hasColour(phong, ui::kProbeR));
    EXPECT_FALSE(hasColour(phong, ui::kProbeH));
    s.shading.reflection = core::Reflection::BlinnPhong;
    ui::OverlayLines blinn;
    ui::appendProbeArrows(ui::evaluateProbe(s, 0, s.objects[0].material, probe.p, probe.n), s, 1, 0.5, blinn);
    EXPECT_TRUE(hasColour(blinn, ui::kProbeH));
}

// ---- view modes (renderer, offscreen context) ------------------------------------------

class ViewModes : public gltest::RendererTest
{
protected:
    core::Image render(const core::Scene &scene, int w, int h, const ui::RenderOptions &options = {})
    {
        core::Image image = m_renderer.renderToImage(scene, w, h, 1, options);
        EXPECT_FALSE(image.empty()) << m_renderer.lastError().toStdString();
        return image;
    }
};

float maxDifference(const core::Image &a, int ax, int ay, const core::Image &b, int bx, int by, int w, int h)
{
    float worst = 0.0f;
    for (int j = 0; j < h; ++j)
        for (int i = 0; i < w; ++i)
            for (int k = 0; k < 4; ++k)
                worst = std::max(worst, std::abs(a.pixel(ax + i, ay + j)[k] - b.pixel(bx + i, by + j)[k]));
    return worst;
}

float maxChannel(const core::Image &a, int x0, int y0, int w, int h)
{
    float m = 0.0f;
    for (int j = 0; j < h; ++j)
        for (int i = 0; i < w; ++i)
            for (int k = 0; k < 3; ++k)
                m = std::max(m, a.pixel(x0 + i, y0 + j)[k]);
    return m;
}

TEST_F(ViewModes, fourUpQuadrantsEqualTheSingleTermViewRendersAtQuadrantSize)
{
    const core::Scene s = core::ballScene();
    ui::RenderOptions four;
    four.layout = ui::ViewLayout::FourUp;
    const core::Image all = render(s, 200, 150, four);
    ASSERT_FALSE(all.empty());
    const int qx[4] = {0, 100, 0, 100}, qy[4] = {0, 0, 75, 75};
    const core::TermView terms[4] = {core::TermView::Combined, core::TermView::Ambient,
                                     core::TermView::Diffuse, core::TermView::Specular};
    float peak[4];
    for (int q = 0; q < 4; ++q) {
        ui::RenderOptions single;
        single.termView = terms[q];
        const core::Image one = render(s, 100, 75, single);
        ASSERT_FALSE(one.empty());
        EXPECT_LE(maxDifference(all, qx[q], qy[q], one, 0, 0, 100, 75), kTol) << "quadrant " << q;
        peak[q] = maxChannel(one, 0, 0, 100, 75);
    }
    // The lecture's four spheres: ambient is a flat disc k_a·I_a = (0.02, 0, 0) without a
    // highlight, the specular quadrant has one, the combined one is brightest.
    int covered = 0;
    for (int j = 0; j < 75; ++j)
        for (int i = 100; i < 200; ++i)
            if (all.pixel(i, j)[3] == 1.0f) {
                ++covered;
                EXPECT_NEAR(all.pixel(i, j)[0], 0.02f, 1e-6f);
                EXPECT_NEAR(all.pixel(i, j)[1], 0.0f, 1e-6f);
            }
    EXPECT_GT(covered, 500);
    EXPECT_GT(maxChannel(all, 100, 75, 100, 75), 0.3f);
    EXPECT_GE(peak[0], peak[1]);
    EXPECT_GE(peak[0], peak[2]);
}

TEST_F(ViewModes, compareSplitShowsMaterialAOnTheLeftAndTheCompareMaterialOnTheRight)
{
    const core::Scene a = core::ballScene();
    core::Scene b = a;
    const std::optional<core::Material> chrome = core::findLibraryMaterial("chrome");
    ASSERT_TRUE(chrome);
    b.objects[0].material = *chrome;
    ui::RenderOptions split;
    split.layout = ui::ViewLayout::Compare;
    split.compareObject = 0;
    split.compareMaterial = *chrome;
    const core::Image ab = render(a, 200, 150, split);
    const core::Image onlyA = render(a, 200, 150);
    const core::Image onlyB = render(b, 200, 150);
    ASSERT_FALSE(ab.empty());
    EXPECT_LE(maxDifference(ab, 0, 0, onlyA, 0, 0, 99, 150), kTol);
    EXPECT_LE(maxDifference(ab, 101, 0, onlyB, 101, 0, 99, 150), kTol);
    EXPECT_GT(maxDifference(onlyA, 101, 0, onlyB, 101, 0, 99, 150), 0.1f);  // the halves really differ
}

TEST_F(ViewModes, overlaysAreDrawnOnlyWhenAskedSoExportsHaveNoGizmos)
{
    const core::Scene s = gizmoScene();
    const core::Image plain = render(s, 200, 150);
    ui::RenderOptions off;
    off.overlays = false;
    off.selectedLight = 1;
    EXPECT_EQ(render(s, 200, 150, off).rgba, plain.rgba);
    EXPECT_EQ(m_renderer.lastOverlayVertexCount(), 0);
    ui::RenderOptions on = off;
    on.overlays = true;
    const core::Image withGizmos = render(s, 200, 150, on);
    EXPECT_GT(m_renderer.lastOverlayVertexCount(), 0);
    // Around the light's projection the gizmo lines replace the background.
    const std::optional<glm::dvec2> at =
        ui::projectToRect(s.camera, ui::ViewRect {0, 0, 200, 150}, s.lights[1].position);
    ASSERT_TRUE(at);
    EXPECT_GT(maxDifference(withGizmos, int(at->x) - 4, int(at->y) - 4, plain, int(at->x) - 4, int(at->y) - 4,
                            9, 9),
              0.2f);
}

// ---- the shown viewport -----------------------------------------------------------------

TEST(ViewportShown, stillSceneSchedulesNoRepaintsAndAnEditSchedulesOne)
{
    ui::Document document;
    document.setScene(core::ballScene(), {});  // the laws below are shown on the bare ball
    ui::Viewport viewport(&document);
    viewport.resize(320, 240);
    gltest::showAndWaitForGl(viewport, viewport);
    ASSERT_TRUE(viewport.glReady()) << viewport.glError().toStdString();
    spin(300);  // first expose and paint
    ASSERT_GT(viewport.paintCount(), 0);
    // The first frames draw with uniforms and ask for the baked program; its arrival is one
    // more frame (Viewport::kBakeSettleMs). After that the scene is still.
    QElapsedTimer baking;
    baking.start();
    while (!viewport.bakedAndSettled() && baking.elapsed() < 60000)
        spin(20);
    ASSERT_TRUE(viewport.bakedAndSettled());
    spin(100);
    const int still = viewport.paintCount();
    spin(500);
    EXPECT_EQ(viewport.paintCount(), still);
    core::Light key = document.scene().lights[1];
    key.position.x += 0.5;
    ASSERT_TRUE(document.setLight(1, key));
    spin(200);
    EXPECT_GT(viewport.paintCount(), still);
    EXPECT_GT(viewport.meanFrameMs(), 0.0);
}

TEST(ViewportShown, aStillViewWithASoftShadowConvergesOverFramesAndThenRepaintsNoMore)
{
    // A sphere light with shadows: once the view is still the viewport accumulates the passes
    // over points of the light frame by frame (GlRenderer's SoftShadows::Progressive) and, when
    // they are all in, stops asking for frames: no repaint loop after convergence.
    ui::Document document;
    core::Scene scene = document.scene();
    scene.camera.eye = {0.0, 4.0, 6.5};
    scene.camera.target = {0.0, 0.4, 0.0};
    core::Light light;
    light.type = core::LightType::Point;
    light.position = {1.2, 5.0, 0.8};
    light.shadows = true;
    light.radius = 0.3;
    scene.lights = {light};
    core::Object ball;
    ball.transform.translate = {0.0, 1.0, 0.0};
    core::Object floor;
    floor.geometry.kind = core::GeometryKind::Plane;
    floor.transform.scale = {4.0, 1.0, 4.0};
    scene.objects = {ball, floor};
    document.setScene(scene);
    ui::Viewport viewport(&document);
    viewport.resize(320, 240);
    gltest::showAndWaitForGl(viewport, viewport);
    ASSERT_TRUE(viewport.glReady()) << viewport.glError().toStdString();
    QElapsedTimer t;
    t.start();
    while ((viewport.renderer().progressivePending() || viewport.renderer().progressivePasses() == 0) &&
           t.elapsed() < 120000)
        spin(20);
    ASSERT_TRUE(viewport.renderer().lastSceneKey().softShadows);
    ASSERT_FALSE(viewport.renderer().progressivePending());
    EXPECT_EQ(viewport.renderer().progressivePasses(), ui::RenderOptions {}.shadowSamples);
    spin(100);
    const int still = viewport.paintCount();
    spin(500);
    EXPECT_EQ(viewport.paintCount(), still) << "a converged still view draws no frames";
    // An edit starts the accumulation again, over several frames.
    core::Object o = document.scene().objects[0];
    o.transform.translate.x += 0.1;
    ASSERT_TRUE(document.setObject(0, o));
    spin(200);
    EXPECT_GT(viewport.paintCount(), still);
}

TEST(ViewportShown, fpsReadoutCountsRealFrameIntervalsNotDrawTime)
{
    ui::Document document;
    document.setScene(core::ballScene(), {});  // the laws below are shown on the bare ball
    ui::Viewport viewport(&document);
    viewport.resize(160, 120);
    gltest::showAndWaitForGl(viewport, viewport);
    ASSERT_TRUE(viewport.glReady()) << viewport.glError().toStdString();
    spin(300);
    // Twelve edits 80 ms apart: twelve frames, each interval about 80 ms however cheap the draw.
    core::Light key = document.scene().lights[1];
    for (int i = 0; i < 12; ++i) {
        key.position.x += 0.05;
        ASSERT_TRUE(document.setLight(1, key));
        spin(80);
    }
    ASSERT_GT(viewport.frameIntervalMs(), 0.0);
    EXPECT_GE(viewport.frameIntervalMs(), 70.0);
    EXPECT_LT(viewport.framesPerSecond(), 1000.0 / 70.0);
    EXPECT_NEAR(viewport.framesPerSecond() * viewport.frameIntervalMs(), 1000.0, 1e-6);
    // The draw alone is far shorter than the interval: the old readout (1000 / draw time)
    // would have claimed a higher rate than the view showed.
    EXPECT_LT(viewport.meanFrameMs(), viewport.frameIntervalMs());
}

TEST(ViewportShown, shownFrameHasTheGizmoAndTheExportOfTheSameViewDoesNot)
{
    ui::Document document;
    document.setScene(gizmoScene());
    ui::Viewport viewport(&document);
    viewport.resize(320, 240);
    gltest::showAndWaitForGl(viewport, viewport);
    ASSERT_TRUE(viewport.glReady()) << viewport.glError().toStdString();
    const QImage frame = viewport.grabFramebuffer();
    const ui::Outcome<core::Image> rendered = viewport.renderToImage(viewport.width(), viewport.height(), 1);
    ASSERT_TRUE(rendered) << rendered.error().toStdString();
    const core::Image &exported = rendered.value();
    ASSERT_FALSE(exported.empty());
    const std::optional<QPointF> at = viewport.gizmoPosition(1);
    ASSERT_TRUE(at);
    const core::Color bg = document.scene().background;
    int gizmoPixels = 0, exportedNonBackground = 0;
    for (int dy = -4; dy <= 4; ++dy)
        for (int dx = -4; dx <= 4; ++dx) {
            const int x = int(at->x()) + dx, y = int(at->y()) + dy;
            const QColor c = frame.pixelColor(x, y);
            if (std::abs(c.redF() - bg.r) > 0.1 || std::abs(c.greenF() - bg.g) > 0.1)
                ++gizmoPixels;
            const float *p = exported.pixel(x, y);
            if (std::abs(p[0] - float(bg.r)) > kTol || std::abs(p[1] - float(bg.g)) > kTol)
                ++exportedNonBackground;
        }
    EXPECT_GT(gizmoPixels, 3);
    EXPECT_EQ(exportedNonBackground, 0);
}

TEST(ViewportShown, viewMenuSwitchesBetweenSingleFourUpAndCompareExclusively)
{
    ui::MainWindow window;
    QAction *fourUp = nullptr, *compare = nullptr, *probeTool = nullptr;
    for (QAction *a : window.findChildren<QAction *>()) {
        if (a->text().startsWith(QStringLiteral("&Four-Up")))
            fourUp = a;
        else if (a->text().startsWith(QStringLiteral("A/B &Compare")))
            compare = a;
        else if (a->text().startsWith(QStringLiteral("&Probe Tool")))
            probeTool = a;
    }
    ASSERT_TRUE(fourUp && compare && probeTool);
    ui::Viewport *viewport = window.viewport();
    fourUp->trigger();
    EXPECT_EQ(viewport->viewLayout(), ui::ViewLayout::FourUp);
    compare->trigger();
    EXPECT_EQ(viewport->viewLayout(), ui::ViewLayout::Compare);
    EXPECT_FALSE(fourUp->isChecked());
    compare->trigger();
    EXPECT_EQ(viewport->viewLayout(), ui::ViewLayout::Single);
    probeTool->trigger();
    EXPECT_TRUE(viewport->probeTool());
}

}  // namespace

int main(int argc, char **argv)
{
    return gltest::runGlTests(argc, argv, gltest::AppKind::Widgets, true, "viewport_test");
}
