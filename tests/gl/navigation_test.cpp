// Navigating the editor as a user from other 3D tools expects (issue 28): the camera's fields,
// the keypad's axis views and orthographic toggle, saved views, Duplicate, the draggable A/B
// split, the ground grid, the spot cones behind the objects and the off-view light marker that
// brings its light into view. QTest on the real MainWindow (Xvfb).
#include "core/view/cameragestures.h"
#include "core/view/placement.h"
#include "support/gltestsupport.h"
#include "ui/editing/document.h"
#include "ui/editing/lightplacement.h"
#include "ui/editorpanels.h"
#include "ui/gl/gizmos.h"
#include "ui/mainwindow.h"
#include "ui/panels/lightspanel.h"
#include "ui/panels/scenepanel.h"
#include "ui/widgets/numberspinbox.h"
#include "ui/widgets/viewlabels.h"
#include "ui/widgets/viewport.h"

#include <QApplication>
#include <QComboBox>
#include <QLabel>
#include <QMouseEvent>
#include <QTest>
#include <QTreeWidget>
#include <QUndoStack>

#include <gtest/gtest.h>

namespace {

class Navigation : public ::testing::Test
{
protected:
    void SetUp() override
    {
        window.resize(1366, 768);
        gltest::showAndWaitForGl(window, *window.viewport());
        ASSERT_TRUE(window.viewport()->glReady()) << window.viewport()->glError().toStdString();
        QApplication::setActiveWindow(&window);
        panels = window.findChild<ui::EditorPanels *>();
        ASSERT_NE(panels, nullptr);
    }

    ui::Document *doc() { return window.document(); }
    const core::Camera &camera() { return doc()->scene().camera; }

    void press(QWidget *w, QEvent::Type type, QPointF at, Qt::MouseButton button, Qt::MouseButtons buttons)
    {
        QMouseEvent e(type, at, w->mapToGlobal(at), button, buttons, Qt::NoModifier);
        QApplication::sendEvent(w, &e);
    }

    ui::MainWindow window {nullptr, ui::ViewportHost::Widget};
    ui::EditorPanels *panels = nullptr;
};

/// A ball at the origin seen from +z, lit by an ambient light and an unshadowed spot behind it
/// (at z = −3, aimed away from the eye): the spot's whole cone lies behind the ball as seen.
core::Scene ballBeforeASpot()
{
    core::Scene s;
    s.camera.eye = {0.0, 0.0, 6.0};
    s.camera.target = {0.0, 0.0, 0.0};
    core::Light ambient = gltest::makeLight(core::LightType::Ambient, {0.3, 0.3, 0.3});
    core::Light spot = gltest::makeLight(core::LightType::Spot, {1.0, 1.0, 1.0});
    spot.position = {0.0, 0.0, -3.0};
    spot.direction = {0.0, 0.0, -1.0};
    spot.cutoffDeg = 30.0;
    s.lights = {ambient, spot};
    core::Object ball;
    ball.name = "ball";
    s.objects = {ball};
    return s;
}

/// Pixels of `a` and `b` that differ, among those at a distance in [inner, outer] from `centre`.
int differingPixels(const QImage &a, const QImage &b, QPointF centre, double inner, double outer)
{
    int n = 0;
    for (int y = 0; y < a.height(); ++y)
        for (int x = 0; x < a.width(); ++x) {
            const double d = std::hypot(x + 0.5 - centre.x(), y + 0.5 - centre.y());
            if (d >= inner && d <= outer && a.pixel(x, y) != b.pixel(x, y))
                ++n;
        }
    return n;
}

TEST_F(Navigation, aSpotsConeIsHiddenBehindTheBallAndGoesWithShowGizmos)
{
    doc()->setScene(ballBeforeASpot(), {});
    doc()->setSelectedObject(-1);  // no transform handles over the ball
    ui::Viewport *viewport = window.viewport();
    gltest::settle(*viewport);
    const QImage shown = viewport->grabFramebuffer();
    EXPECT_GT(viewport->renderer().lastDepthTestedOverlayVertexCount(), 0) << "the cone is drawn";
    viewport->setShowGizmos(false);
    gltest::settle(*viewport);
    const QImage hidden = viewport->grabFramebuffer();
    EXPECT_EQ(viewport->renderer().lastOverlayVertexCount(), 0) << "Show Gizmos off hides the cone";
    // The ball's silhouette: asin(1/6) from the view axis. Its pixels are the same with the
    // cone or without it, but for the marker and the axis arrow at the apex (drawn over
    // everything, at the centre).
    const double h = viewport->height();
    const double radius = std::tan(std::asin(1.0 / 6.0)) / std::tan(glm::radians(22.5)) * h / 2.0;
    const QPointF centre(viewport->width() / 2.0, h / 2.0);
    ASSERT_EQ(shown.size(), hidden.size());
    EXPECT_EQ(differingPixels(shown, hidden, centre, 30.0, 0.9 * radius), 0);
    EXPECT_GT(differingPixels(shown, hidden, centre, 0.0, 30.0), 0) << "the marker is over the ball";
}

// View → Reduced Resolution While Moving: the moving frame's scene is drawn at half size, and
// its depth (read by the cone's shader, not copied into the frame) still hides the cone, drawn
// at the full size, behind the ball where the ball has moved to, and nowhere else.
TEST_F(Navigation, aSpotsConeStaysHiddenBehindTheBallInAMovingFrameAtReducedResolution)
{
    // The ball at half its size, so that the cone's rim reaches past its silhouette.
    core::Scene scene = ballBeforeASpot();
    const double ballRadius = 0.5;
    scene.objects[0].transform.scale = glm::dvec3(ballRadius);
    doc()->setScene(scene, {});
    doc()->setSelectedObject(-1);
    ui::Viewport *viewport = window.viewport();
    viewport->setReducedWhileMoving(true);
    gltest::settle(*viewport);
    // A pan inside an open interaction: the ball a quarter of its size to the right.
    const QString key = QStringLiteral("camera");
    doc()->beginInteraction(key);
    core::Camera moved = camera();
    moved.eye.x -= 0.25;
    moved.target.x -= 0.25;
    ASSERT_TRUE(doc()->setCamera(moved, key));
    doc()->setSelectedObject(-1);  // an edit selects the object again: no handles over the ball
    ASSERT_NO_FATAL_FAILURE(gltest::waitForFrame(*viewport));
    ASSERT_EQ(viewport->renderer().lastSceneSize(),
              QSize((viewport->width() + 1) / 2, (viewport->height() + 1) / 2));
    EXPECT_GT(viewport->renderer().lastDepthTestedOverlayVertexCount(), 0) << "the cone is drawn";
    const QImage shown = viewport->grabFramebuffer();
    viewport->setShowGizmos(false);
    ASSERT_NO_FATAL_FAILURE(gltest::waitForFrame(*viewport));
    ASSERT_TRUE(viewport->lastFrameReduced());
    const QImage hidden = viewport->grabFramebuffer();
    doc()->endInteraction();
    const double h = viewport->height();
    const double radius = std::tan(std::asin(ballRadius / 6.0)) / std::tan(glm::radians(22.5)) * h / 2.0;
    const ui::ViewRect rect {0, 0, viewport->width(), viewport->height()};
    const std::optional<glm::dvec2> ball = ui::projectToRect(camera(), rect, glm::dvec3(0.0));
    ASSERT_TRUE(ball);
    ASSERT_EQ(shown.size(), hidden.size());
    EXPECT_EQ(differingPixels(shown, hidden, QPointF(ball->x, ball->y), 30.0, 0.8 * radius), 0);
    const int beside = differingPixels(shown, hidden, QPointF(ball->x, ball->y), 1.2 * radius, 1e9);
    std::printf("cone pixels beside the ball: %d\n", beside);
    EXPECT_GT(beside, 100) << "the cone is seen where the ball does not hide it";
}

TEST_F(Navigation, theGroundGridLiesOnTheFloorBehindTheBallAndNeverInAnExport)
{
    doc()->setSelectedObject(-1);
    ui::Viewport *viewport = window.viewport();
    viewport->setShowGizmos(false);
    gltest::settle(*viewport);
    const QImage without = viewport->grabFramebuffer();
    const ui::Outcome<core::Image> exportBefore = viewport->renderToImage(200, 150, 1);
    QAction *grid = window.findChild<QAction *>(QStringLiteral("groundGridAction"));
    ASSERT_NE(grid, nullptr);
    grid->trigger();
    EXPECT_TRUE(viewport->showGrid());
    gltest::settle(*viewport);
    const QImage with = viewport->grabFramebuffer();
    EXPECT_GT(viewport->renderer().lastDepthTestedOverlayVertexCount(), 0);
    // The grid changes the floor, not the ball: the ball's centre and the pixels about it.
    const core::Scene &s = doc()->scene();
    const ui::ViewRect rect {0, 0, viewport->width(), viewport->height()};
    const std::optional<glm::dvec2> ball =
        ui::projectToRect(s.camera, rect, s.objects[0].transform.translate);
    ASSERT_TRUE(ball);
    const double ballPixels =
        0.5 / core::worldPerPixel(s.camera, s.objects[0].transform.translate, rect.height, 1.0);
    EXPECT_EQ(differingPixels(with, without, QPointF(ball->x, ball->y), 0.0, ballPixels), 0);
    EXPECT_GT(differingPixels(with, without, QPointF(0.0, 0.0), 0.0, 1e9), 100) << "no grid drawn";
    const ui::Outcome<core::Image> exportAfter = viewport->renderToImage(200, 150, 1);
    ASSERT_TRUE(exportBefore.ok() && exportAfter.ok());
    EXPECT_EQ(exportAfter.value().rgba, exportBefore.value().rgba);
}

TEST_F(Navigation, keypadFiveDrawsAParallelProjectionAndKeepsTheScenesPerspectiveCamera)
{
    ui::Viewport *viewport = window.viewport();
    const core::Camera before = camera();
    const int steps = doc()->undoStack()->count();
    QTest::keyClick(&window, Qt::Key_5, Qt::KeypadModifier);
    ASSERT_TRUE(viewport->orthographic());
    EXPECT_EQ(camera(), before) << "a view setting: the scene's camera stays";
    EXPECT_EQ(doc()->undoStack()->count(), steps);
    // Parallel: a unit step across the view is as long on screen near the eye as at the target.
    const core::Camera &view = viewport->viewScene().camera;
    const ui::ViewRect rect {0, 0, viewport->width(), viewport->height()};
    const glm::dvec3 toEye = glm::normalize(before.eye - before.target);
    const glm::dvec3 across = glm::normalize(glm::cross(toEye, before.up));
    const auto screenLength = [&](const glm::dvec3 &at) {
        return glm::length(*ui::projectToRect(view, rect, at + across) - *ui::projectToRect(view, rect, at));
    };
    const double atTarget = screenLength(before.target);
    const double nearer = screenLength(before.target + 2.0 * toEye);
    EXPECT_NEAR(nearer / atTarget, 1.0, 2e-3);
    // The target's plane is framed as the perspective view frames it.
    EXPECT_NEAR(core::worldPerPixel(view, before.target, rect.height, 1.0),
                core::worldPerPixel(before, before.target, rect.height, 1.0), 1e-9);
    QTest::keyClick(&window, Qt::Key_5, Qt::KeypadModifier);
    EXPECT_FALSE(viewport->orthographic());
    EXPECT_EQ(viewport->viewScene().camera, before);
}

TEST_F(Navigation, theKeypadsAxisViewsPutTheEyeOnEachAxisOneUndoStepEach)
{
    const core::Camera before = camera();
    const double distance = glm::length(before.eye - before.target);
    QTest::keyClick(&window, Qt::Key_7, Qt::KeypadModifier);  // top
    EXPECT_EQ(camera().target, before.target);
    EXPECT_NEAR(glm::length(camera().eye - (before.target + core::Vec3(0.0, distance, 0.0))), 0.0, 1e-9);
    QTest::keyClick(&window, Qt::Key_3, Qt::ControlModifier | Qt::KeypadModifier);  // left
    EXPECT_NEAR(glm::length(camera().eye - (before.target + core::Vec3(-distance, 0.0, 0.0))), 0.0, 1e-9);
    QTest::keyClick(&window, Qt::Key_1, Qt::KeypadModifier);  // front
    EXPECT_NEAR(glm::length(camera().eye - (before.target + core::Vec3(0.0, 0.0, distance))), 0.0, 1e-9);
    doc()->undoStack()->undo();
    doc()->undoStack()->undo();
    doc()->undoStack()->undo();
    EXPECT_EQ(camera(), before);
}

TEST_F(Navigation, theCameraFieldsMoveTheCameraAndRefuseEyeAtTheTarget)
{
    ui::ScenePanel *scene = panels->scenePanel();
    ui::NumberSpinBox *eyeZ = scene->cameraField(0, 2);
    ASSERT_NE(eyeZ, nullptr);
    EXPECT_DOUBLE_EQ(eyeZ->value(), camera().eye.z);
    eyeZ->setFocus();
    QTest::keyClick(eyeZ, Qt::Key_A, Qt::ControlModifier);
    QTest::keyClicks(eyeZ, QStringLiteral("7.5"));
    QTest::keyClick(eyeZ, Qt::Key_Return);
    EXPECT_DOUBLE_EQ(camera().eye.z, 7.5);
    // The eye put on the target is refused: the camera stays, the box says why.
    core::Camera c = camera();
    c.eye = c.target + core::Vec3(0.0, 0.0, 3.0);
    ASSERT_TRUE(doc()->setCamera(c));
    doc()->endInteraction();
    eyeZ->setFocus();
    QTest::keyClick(eyeZ, Qt::Key_A, Qt::ControlModifier);
    QTest::keyClicks(eyeZ, QString::number(c.target.z));
    QTest::keyClick(eyeZ, Qt::Key_Return);
    EXPECT_EQ(camera(), c);
    EXPECT_TRUE(eyeZ->isInvalid());
}

TEST_F(Navigation, aSavedViewComesBackAndIsStoredInTheScene)
{
    const core::Camera saved = camera();
    panels->saveCurrentView(QStringLiteral("overview"));
    ASSERT_EQ(doc()->scene().views.size(), 1u);
    EXPECT_EQ(doc()->scene().views[0].name, "overview");
    EXPECT_EQ(doc()->scene().views[0].camera, saved);
    QTest::keyClick(&window, Qt::Key_7, Qt::KeypadModifier);
    EXPECT_NE(camera(), saved);
    panels->goToSavedView(0);
    EXPECT_EQ(camera(), saved);
    panels->saveCurrentView(QStringLiteral("overview"));  // the same name: replaced, not added
    EXPECT_EQ(doc()->scene().views.size(), 1u);
}

TEST_F(Navigation, ctrlDDuplicatesTheSelectedObjectBesideTheOthers)
{
    const size_t before = doc()->scene().objects.size();
    doc()->setSelectedObject(0);
    QTest::keyClick(&window, Qt::Key_D, Qt::ControlModifier);
    ASSERT_EQ(doc()->scene().objects.size(), before + 1);
    EXPECT_EQ(doc()->selectedObject(), 1);
    EXPECT_EQ(doc()->scene().objects[1].name, "ball copy");
}

TEST_F(Navigation, draggingTheSplitLineMovesTheABSplitAndDoesNotOrbit)
{
    ui::Viewport *viewport = window.viewport();
    viewport->setViewLayout(ui::ViewLayout::Compare);
    const core::Camera before = camera();
    const int w = viewport->width(), y = viewport->height() / 2;
    ASSERT_GT(w, 100);
    press(viewport, QEvent::MouseButtonPress, QPointF(w / 2, y), Qt::LeftButton, Qt::LeftButton);
    press(viewport, QEvent::MouseMove, QPointF(w / 4, y), Qt::NoButton, Qt::LeftButton);
    press(viewport, QEvent::MouseButtonRelease, QPointF(w / 4, y), Qt::LeftButton, Qt::NoButton);
    EXPECT_NEAR(viewport->compareSplit(), 0.25, 2.0 / w);
    EXPECT_EQ(camera(), before);
    // Away from the line a drag orbits, as before.
    press(viewport, QEvent::MouseButtonPress, QPointF(3 * w / 4, y), Qt::LeftButton, Qt::LeftButton);
    press(viewport, QEvent::MouseMove, QPointF(3 * w / 4 + 40, y), Qt::NoButton, Qt::LeftButton);
    press(viewport, QEvent::MouseButtonRelease, QPointF(3 * w / 4 + 40, y), Qt::LeftButton, Qt::NoButton);
    EXPECT_NE(camera(), before);
    EXPECT_NEAR(viewport->compareSplit(), 0.25, 2.0 / w);
}

TEST_F(Navigation, clickingAnOffViewLightsMarkerSelectsItAndBringsItIntoView)
{
    core::Scene s = core::ballScene();  // its key light sits beside and behind the eye
    doc()->setScene(s, {});
    doc()->setSelectedLight(-1);
    ui::Viewport *viewport = window.viewport();
    viewport->labels()->refresh();
    const std::vector<QLabel *> markers = viewport->labels()->lightMarkers();
    ASSERT_EQ(markers.size(), 1u);
    QTest::mouseClick(markers.front(), Qt::LeftButton);
    EXPECT_EQ(doc()->selectedLight(), 1);
    EXPECT_TRUE(ui::insideView(camera(), doc()->scene().lights[1].position, 1.0));
    viewport->labels()->refresh();
    EXPECT_TRUE(viewport->labels()->lightMarkers().empty());
    // Hidden gizmos hide the markers too.
    doc()->undoStack()->undo();
    viewport->labels()->refresh();
    ASSERT_EQ(viewport->labels()->lightMarkers().size(), 1u);
    viewport->setShowGizmos(false);
    EXPECT_TRUE(viewport->labels()->lightMarkers().empty());
}

TEST_F(Navigation, theLightListGrowsWithItsLightsAndShowsTheNewOne)
{
    QTreeWidget *list = panels->lightsPanel()->list();
    const int small = list->minimumHeight();
    for (int k = 0; k < 6; ++k)
        doc()->addLight(core::LightType::Point);
    EXPECT_GT(list->minimumHeight(), small);
    QApplication::processEvents();
    const QRect shown = list->visualItemRect(list->currentItem());
    EXPECT_TRUE(list->viewport()->rect().contains(shown)) << "the new light is scrolled out of view";
}

TEST_F(Navigation, aSpotsAimAtRowChoosesItsLookAt)
{
    doc()->setSelectedObject(0);
    const int spot = doc()->addLight(core::LightType::Spot);
    QComboBox *aim = panels->lightsPanel()->aimAtControl();
    ASSERT_TRUE(aim->isVisibleTo(panels->lightsPanel()));
    EXPECT_TRUE(aim->currentText().contains(QStringLiteral("ball"))) << aim->currentText().toStdString();
    aim->activated(0);  // free
    EXPECT_FALSE(doc()->scene().lights[size_t(spot)].lookAt);
    aim->activated(aim->count() - 1);  // the point it aims at now
    ASSERT_TRUE(doc()->scene().lights[size_t(spot)].lookAt);
    EXPECT_TRUE(doc()->scene().lights[size_t(spot)].lookAt->object.empty());
}

}  // namespace

int main(int argc, char **argv)
{
    return gltest::runGlTests(argc, argv, gltest::AppKind::Widgets, false, "navigation_test");
}
