// The editor's Global view (ui/panels/globalview): the document's view path-traced on a worker
// thread beside the local model, restarted by every edit, stopped at its target, cancelled on
// hide. It needs a QApplication (a widget) but no GL context.
#include "support/gltestsupport.h"

#include "core/cpu/pathtracer.h"
#include "core/model/phongshading.h"
#include "core/model/scenepresets.h"
#include "ui/editing/document.h"
#include "ui/editing/settings.h"
#include "ui/filecontroller.h"
#include "ui/mainwindow.h"
#include "ui/panels/exportdialog.h"
#include "ui/panels/globaltargets.h"
#include "ui/panels/globalview.h"
#include "ui/widgets/viewport.h"

#include <QImage>
#include <QTemporaryDir>

#include <QApplication>
#include <QCoreApplication>
#include <QDockWidget>
#include <QDoubleSpinBox>
#include <QElapsedTimer>
#include <QFile>
#include <QLabel>
#include <QSignalSpy>
#include <QSpinBox>
#include <QTest>

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>

namespace {

core::Scene smallCornell()
{
    core::Scene s = core::cornellBoxScene();
    s.illumination.bounces = 2;
    return s;
}

/// Processes events until `done` or `ms` passed.
template<typename F>
bool waitFor(F done, int ms)
{
    QElapsedTimer t;
    t.start();
    while (!done() && t.elapsed() < ms)
        QTest::qWait(5);
    return done();
}

TEST(GlobalView, rendersProgressivelyWhileActiveAndStopsAtTheTargetSampleCount)
{
    ui::Document doc;
    doc.setScene(smallCornell());
    ui::GlobalView view(&doc);
    view.resize(200, 150);
    view.setTargetSamples(6);
    EXPECT_EQ(view.passes(), 0);  // inactive: nothing runs
    view.setActive(true);
    ASSERT_TRUE(view.waitConverged(60000));
    EXPECT_EQ(view.passes(), 6);
    const QImage img = view.globalImage();
    ASSERT_FALSE(img.isNull());
    EXPECT_EQ(img.width(), int(view.width() * view.devicePixelRatioF()) / 2);  // half the widget's pixels
    // Colour bleed on screen: the floor beside the red wall (lower left) is redder than green.
    const QColor floor = img.pixelColor(img.width() * 23 / 100, img.height() * 91 / 100);
    EXPECT_GT(floor.red(), floor.green());
    // The view keeps float means (core::ReplicateMeans, 24 bytes a pixel) of PathTracer's paths:
    // its picture is PathTracer's within one 8-bit step.
    core::Scene global = doc.scene();
    global.illumination.model = core::IlluminationModel::Global;
    core::PathTraceOptions po;
    po.width = img.width();
    po.height = img.height();
    po.samples = 6;
    const core::Image traced = core::renderPathTraced(global, po);
    int worst = 0;
    for (int j = 0; j < img.height(); ++j)
        for (int i = 0; i < img.width(); ++i) {
            const QColor shown = img.pixelColor(i, j);
            const int rgb[3] = {shown.red(), shown.green(), shown.blue()};
            for (int c = 0; c < 3; ++c)
                worst = std::max(worst, std::abs(rgb[c] - core::quantize8(traced.pixel(i, j)[c])));
        }
    EXPECT_LE(worst, 1);
}

TEST(GlobalView, anEditCancelsTheRunningRenderAndRestartsItOnTheNewScene)
{
    ui::Document doc;
    doc.setScene(smallCornell());
    ui::GlobalView view(&doc);
    view.resize(200, 150);
    view.setTargetSamples(100);
    view.setActive(true);
    ASSERT_TRUE(waitFor([&] { return view.passes() >= 1; }, 60000));
    // An edit: the ball turns black. The running pass is cancelled and the count starts again
    // from 0 at once (the restart is synchronous with the edit: well within 100 ms).
    core::Material m = doc.scene().objects.back().material;
    m.kd = core::Color(0.0);
    const int restarts = view.restarts();
    QElapsedTimer t;
    t.start();
    ASSERT_TRUE(doc.setMaterial(int(doc.scene().objects.size()) - 1, m));
    EXPECT_EQ(view.restarts(), restarts + 1);  // restarted inside the edit's own signal
    EXPECT_LT(t.elapsed(), 1000);  // generous on a loaded machine; the cancel is seen within a row
    ASSERT_TRUE(waitFor([&] { return view.passes() >= 1; }, 60000));
    // Hiding stops the worker (setActive(false) joins it) and keeps the last image.
    view.setActive(false);
    const int passes = view.passes();
    QTest::qWait(50);
    EXPECT_EQ(view.passes(), passes);
}

TEST(GlobalView, aViewDestroyedWhileItsRunsAreInFlightWaitsForThemAndNothingReachesItAfterwards)
{
    ui::Document doc;
    doc.setScene(smallCornell());
    auto *view = new ui::GlobalView(&doc);
    view->resize(200, 150);
    view->setTargetSamples(1000);
    view->setActive(true);
    ASSERT_TRUE(waitFor([&] { return view->passes() >= 1; }, 60000));
    // Three edits: three cancelled runs that may still be in their local image, and a live one.
    for (int i = 0; i < 3; ++i) {
        core::Material m = doc.scene().objects.back().material;
        m.shininess += 1.0;
        ASSERT_TRUE(doc.setMaterial(int(doc.scene().objects.size()) - 1, m));
    }
    QSignalSpy destroyed(view, &QObject::destroyed);
    delete view;  // waits for every worker; their queued repaints die with the view
    EXPECT_EQ(destroyed.count(), 1);
    QTest::qWait(100);  // a worker still posting to the dead view would crash here
    core::Material m = doc.scene().objects.back().material;
    m.shininess += 1.0;
    EXPECT_TRUE(doc.setMaterial(int(doc.scene().objects.size()) - 1, m));  // no view hears it
}

TEST(GlobalView, theExportWhileActiveIsTheConvergedGlobalImageAtTheExportSize)
{
    ui::Document doc;
    doc.setScene(smallCornell());
    ui::GlobalView view(&doc);
    view.setTargetSamples(8);
    QTemporaryDir dir;
    ui::ExportSettings s;
    s.path = dir.filePath(QStringLiteral("global.png"));
    s.width = 64;
    s.height = 48;
    const ui::Outcome<> exported = view.exportConverged(s, nullptr);
    ASSERT_TRUE(exported) << exported.error().toStdString();
    const QImage img(s.path);
    ASSERT_FALSE(img.isNull());
    EXPECT_EQ(img.size(), QSize(64, 48));
    const QColor floor = img.pixelColor(64 * 23 / 100, 48 * 91 / 100);
    EXPECT_GT(floor.red(), floor.green());  // the bleed, which the GL viewport's local model lacks
}

TEST(GlobalView, theSplitLineFollowsTheMouseAndStaysWithinTheView)
{
    ui::Document doc;
    ui::GlobalView view(&doc);
    view.resize(200, 100);
    view.setSplit(2.0);
    EXPECT_EQ(view.split(), 1.0);
    QTest::mousePress(&view, Qt::LeftButton, {}, QPoint(50, 50));
    EXPECT_NEAR(view.split(), 0.25, 1e-9);
    QMouseEvent move(QEvent::MouseMove, QPointF(150, 50), QPointF(150, 50), Qt::NoButton, Qt::LeftButton, {});
    QApplication::sendEvent(&view, &move);
    EXPECT_NEAR(view.split(), 0.75, 1e-9);
}

TEST(GlobalView, theNoiseTargetSetOnScreenStopsTheRenderOnceTheEstimateFallsToIt)
{
    ui::Document doc;
    doc.setScene(smallCornell());
    ui::GlobalView view(&doc);
    view.resize(200, 150);
    ui::GlobalTargets targets(&view);
    // The sample count alone would run far longer than the test waits.
    targets.samplesBox()->setValue(ui::GlobalView::kMaxTargetSamples);
    EXPECT_EQ(view.targetSamples(), ui::GlobalView::kMaxTargetSamples);
    // A noise the 100x75 Cornell box reaches after a few dozen paths per pixel.
    const double target = 0.03;
    targets.noiseBox()->setValue(target);
    EXPECT_DOUBLE_EQ(view.targetNoise(), target);
    view.setActive(true);
    ASSERT_TRUE(view.waitConverged(120000));
    // Stopped by the noise, not the count: below the target, after at least 4 passes and far
    // short of the sample-count target.
    EXPECT_LE(view.noise(), target);
    EXPECT_GT(view.noise(), 0.0);
    EXPECT_GE(view.passes(), 4);
    EXPECT_LT(view.passes(), 1000);
    const int passes = view.passes();
    QTest::qWait(100);
    EXPECT_EQ(view.passes(), passes);  // and it stays stopped
    view.setActive(false);
}

TEST(GlobalView, theTargetsOnScreenAreKeptInTheSettingsAndReadBackByTheNextEditor)
{
    ui::Document doc;
    {
        ui::GlobalView view(&doc);
        ui::GlobalTargets targets(&view);
        targets.samplesBox()->setValue(300);
        targets.noiseBox()->setValue(0.0125);
    }
    ui::GlobalView view(&doc);
    ui::GlobalTargets targets(&view);
    EXPECT_EQ(targets.samplesBox()->value(), 300);
    EXPECT_DOUBLE_EQ(targets.noiseBox()->value(), 0.0125);
    EXPECT_EQ(view.targetSamples(), 300);  // applied to the view, not only shown
    EXPECT_DOUBLE_EQ(view.targetNoise(), 0.0125);
    // A value that is not a number or out of range falls back to the view's own default.
    ui::editorSettings()->setValue(QString::fromLatin1(ui::GlobalTargets::kSamplesKey),
                                   QStringLiteral("many"));
    ui::editorSettings()->setValue(QString::fromLatin1(ui::GlobalTargets::kNoiseKey), -1.0);
    ui::GlobalView fresh(&doc);
    ui::GlobalTargets back(&fresh);
    EXPECT_EQ(back.samplesBox()->value(), 256);
    EXPECT_EQ(back.noiseBox()->value(), 0.0);
}

TEST(GlobalView, docksBesideTheViewportAndFollowsItsCameraAndAspectAfterAPreset)
{
    ui::MainWindow window;
    window.resize(1366, 740);
    window.show();
    ASSERT_TRUE(QTest::qWaitForWindowExposed(&window));
    auto *dock = window.findChild<QDockWidget *>(QStringLiteral("globalDock"));
    ASSERT_NE(dock, nullptr);
    ui::GlobalView *view = window.findChild<ui::GlobalView *>();
    ASSERT_NE(view, nullptr);
    view->setTargetSamples(4);
    dock->toggleViewAction()->trigger();
    QTest::qWait(100);
    ASSERT_TRUE(view->isActive());
    // Docked, beside the viewport, not a strip: at least a third of the viewport's size each way.
    EXPECT_FALSE(dock->isFloating());
    const QRect docked(dock->mapTo(&window, QPoint(0, 0)), dock->size());
    const QRect viewport(window.viewport()->mapTo(&window, QPoint(0, 0)), window.viewport()->size());
    EXPECT_FALSE(docked.intersects(viewport));
    EXPECT_LE(std::abs(docked.right() + 1 - viewport.left()), 8) << "not beside the viewport";
    EXPECT_GE(view->height(), viewport.height() / 2);
    EXPECT_GE(view->width(), viewport.width() / 3);
    // File → New from Preset → Cornell box: the same camera and the same shape as the viewport.
    ASSERT_TRUE(window.fileController()->newSceneFrom(core::cornellBoxScene()));
    QTest::qWait(50);
    const QSize render = view->renderSize();
    const double viewportAspect = double(window.viewport()->width()) / window.viewport()->height();
    EXPECT_NEAR(double(render.width()) / render.height(), viewportAspect, 2.0 / render.height());
    const QRect picture = view->pictureRect();
    EXPECT_NEAR(double(picture.width()) / picture.height(), viewportAspect, 2.0 / picture.height());
    ASSERT_TRUE(waitFor([&] { return view->converged(); }, 60000));
    // The preset's own camera, with no Reset Camera (Ctrl+0) needed.
    EXPECT_EQ(window.document()->scene().camera, core::cornellBoxScene().camera);
    // The status is text of its own (word-wrapped, never painted over the picture), with the
    // paths per pixel, the time, the noise and the time left.
    auto *status = window.findChild<QLabel *>(QStringLiteral("globalStatus"));
    ASSERT_NE(status, nullptr);
    EXPECT_TRUE(status->wordWrap());
    EXPECT_FALSE(QRect(status->mapTo(&window, QPoint(0, 0)), status->size())
                     .intersects(QRect(view->mapTo(&window, picture.topLeft()), picture.size())));
    const QString text = view->statusText();
    EXPECT_TRUE(text.contains(QStringLiteral("4 / 4 paths per pixel"))) << text.toStdString();
    EXPECT_TRUE(text.contains(QStringLiteral(" s ·"))) << text.toStdString();
    EXPECT_TRUE(text.contains(QStringLiteral("noise"))) << text.toStdString();
    EXPECT_TRUE(text.contains(QStringLiteral("converged"))) << text.toStdString();
    // While it runs, the time left to the target.
    view->setTargetSamples(4096);
    ASSERT_TRUE(waitFor([&] { return view->passes() >= 2; }, 60000));
    EXPECT_TRUE(view->statusText().contains(QStringLiteral("left"))) << view->statusText().toStdString();
    // Undocked, the same view, whole.
    dock->setFloating(true);
    QTest::qWait(50);
    EXPECT_TRUE(view->isActive());
    dock->hide();
}

}  // namespace

int main(int argc, char **argv)
{
    // A settings store of this process's own (the targets are kept there), removed at the end.
    ui::setEditorSettingsApplication(
        QStringLiteral("phong-globalview-test-%1").arg(QCoreApplication::applicationPid()));
    const int status = gltest::runGlTests(argc, argv, gltest::AppKind::Widgets, false, "globalview_test");
    QFile::remove(ui::editorSettings()->fileName());
    ui::setEditorSettingsApplication(QString());
    return status;
}
