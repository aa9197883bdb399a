// Navigating the editor as a user from other 3D tools expects (issue 28): the camera's fields,
// the keypad's axis views, saved views, Duplicate, the draggable A/B split and the off-view
// light marker that brings its light into view. QTest on the real MainWindow (Xvfb).
#include "core/view/placement.h"
#include "support/gltestsupport.h"
#include "ui/editing/document.h"
#include "ui/editing/lightplacement.h"
#include "ui/editorpanels.h"
#include "ui/mainwindow.h"
#include "ui/panels/lightspanel.h"
#include "ui/panels/scenepanel.h"
#include "ui/widgets/numberspinbox.h"
#include "ui/widgets/viewlabels.h"
#include "ui/widgets/viewport.h"

#include <QApplication>
#include <QComboBox>
#include <QDeadlineTimer>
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
        window.show();
        const QDeadlineTimer deadline(20000);
        while (!window.viewport()->glInitializeAttempted() && !deadline.hasExpired())
            QApplication::processEvents(QEventLoop::AllEvents, 50);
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
