// The native viewport host (ui::ViewportHost::Native: a QOpenGLWindow in a window container)
// against the default one (a QOpenGLWidget): the same picture for the same scene, the same
// camera after the same gestures, and the preference that chooses it.
#include "support/gltestsupport.h"

#include "core/model/scene.h"
#include "ui/editing/document.h"
#include "ui/editing/settings.h"
#include "ui/mainwindow.h"
#include "ui/widgets/viewport.h"

#include <QAction>
#include <QApplication>
#include <QDeadlineTimer>
#include <QFile>
#include <QLabel>
#include <QMenu>
#include <QScreen>
#include <QStatusBar>
#include <QTest>
#include <QUndoStack>
#include <QWheelEvent>
#include <QWindow>

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <memory>

namespace {

/// A shown top-level viewport of `host` on its own document, drawn and settled (the baked
/// program in use), or a failed assertion.
struct ShownView
{
    explicit ShownView(ui::ViewportHost host) : view(&document, nullptr, host)
    {
        document.setScene(core::ballScene(), {});  // no soft shadow to accumulate before it settles
        view.resize(320, 240);
        view.show();
    }
    ui::Document document;
    ui::Viewport view;
};

/// An empty settings store of this process's own for the scope's life, then removed: ctest
/// runs this binary's tests in parallel processes, which must not see each other's preference.
struct OwnSettingsStore
{
    OwnSettingsStore()
    {
        ui::setEditorSettingsApplication(
            QStringLiteral("phong-nativeviewport-test-%1").arg(QCoreApplication::applicationPid()));
        ui::editorSettings()->clear();
    }
    ~OwnSettingsStore()
    {
        QFile::remove(ui::editorSettings()->fileName());
        ui::setEditorSettingsApplication({});
    }
};

/// A left drag in the view through the window its input arrives at (as the platform sends it).
void orbitDrag(ui::Viewport &view, QPoint from, QPoint by, int steps)
{
    QPointF at;
    QWindow *window = view.inputWindow(from, at);
    ASSERT_NE(window, nullptr);
    const QPoint start = at.toPoint();
    QTest::mousePress(window, Qt::LeftButton, Qt::NoModifier, start);
    for (int k = 1; k <= steps; ++k)
        QTest::mouseMove(window, start + by * k / steps);
    QTest::mouseRelease(window, Qt::LeftButton, Qt::NoModifier, start + by);
}

int maxChannelDifference(const QImage &a, const QImage &b)
{
    int worst = 0;
    for (int y = 0; y < a.height(); ++y)
        for (int x = 0; x < a.width(); ++x) {
            const QRgb p = a.pixel(x, y), q = b.pixel(x, y);
            worst = std::max({worst, std::abs(qRed(p) - qRed(q)), std::abs(qGreen(p) - qGreen(q)),
                              std::abs(qBlue(p) - qBlue(q))});
        }
    return worst;
}

TEST(NativeViewport, drawsTheSamePictureAsTheWidgetHostForTheSameScene)
{
    ShownView widget(ui::ViewportHost::Widget);
    ShownView native(ui::ViewportHost::Native);
    ASSERT_NO_FATAL_FAILURE(gltest::settle(widget.view));
    ASSERT_NO_FATAL_FAILURE(gltest::settle(native.view));
    EXPECT_EQ(native.view.host(), ui::ViewportHost::Native);
    const QImage a = widget.view.grabFramebuffer().convertToFormat(QImage::Format_RGB32);
    const QImage b = native.view.grabFramebuffer().convertToFormat(QImage::Format_RGB32);
    ASSERT_EQ(a.size(), QSize(320, 240));
    ASSERT_EQ(b.size(), a.size());
    // The picture is not empty (the red sphere fills the middle), and both hosts agree on it.
    const QRgb lit = a.pixel(130, 140);  // on the sphere, off its handles
    EXPECT_GT(qRed(lit), 2 * qGreen(lit) + 20);
    // The same renderer, program and scene draw both; what differs is the target (the widget's
    // framebuffer object, the window's back buffer). Measured: 7 of 76,800 pixels 1/255 apart
    // (a handle line on a half-pixel column, one sphere pixel), the rest equal.
    int differing = 0;
    for (int y = 0; y < a.height(); ++y)
        for (int x = 0; x < a.width(); ++x)
            differing += a.pixel(x, y) != b.pixel(x, y) ? 1 : 0;
    EXPECT_LE(maxChannelDifference(a, b), 1);
    EXPECT_LE(differing, a.width() * a.height() / 1000) << differing << " pixels differ";
}

/// On a software rasteriser the native host draws straight into the window's back buffer
/// (QOpenGLWindow::NoPartialUpdate) and an expose draws nothing: the swap shows the kept back
/// buffer again. Read off the X server, the live window's pixels after a window covered it
/// and went away are the frame's, and no frame was drawn for it.
TEST(NativeViewport, anExposeShowsTheLastFrameAgainInTheLiveWindowWithoutDrawingIt)
{
    // It reads the X server's pixels, where another test's window over this one would be read
    // instead: ctest runs it on an Xvfb of its own (nativeviewport-live-window in
    // tests/CMakeLists.txt, which sets PHONG_OWN_DISPLAY), and skips it in the shared run.
    if (qEnvironmentVariableIsEmpty("PHONG_OWN_DISPLAY"))
        GTEST_SKIP() << "runs on a display of its own: ctest -R nativeviewport-live-window";
    if (ui::softwareOpenGlRenderer().isEmpty())
        GTEST_SKIP() << "a hardware driver: the host keeps its frame in a framebuffer object";
    ShownView native(ui::ViewportHost::Native);
    ASSERT_NO_FATAL_FAILURE(gltest::settle(native.view));
    QPointF at;
    QWindow *window = native.view.inputWindow(QPointF(10, 10), at);
    ASSERT_NE(window, nullptr);
    QScreen *screen = window->screen();
    ASSERT_NE(screen, nullptr);
    const auto live = [&] {
        return screen->grabWindow(window->winId()).toImage().convertToFormat(QImage::Format_RGB32);
    };
    const QImage before = live();
    ASSERT_EQ(before.size(), QSize(320, 240));
    const QRgb lit = before.pixel(130, 140);  // the red sphere, as in the test above
    ASSERT_GT(qRed(lit), 2 * qGreen(lit) + 20) << "the live window shows the frame";
    const int paints = native.view.paintCount();
    int swaps = 0;
    QObject::connect(&native.view, &ui::Viewport::frameSwapped, [&swaps] { ++swaps; });

    QWidget cover;  // a top-level window over the view, then gone: the view is exposed
    cover.setWindowFlags(Qt::FramelessWindowHint);
    cover.setGeometry(QRect(native.view.mapToGlobal(QPoint(0, 0)), QSize(320, 240)));
    cover.setStyleSheet(QStringLiteral("background: #00ff00"));
    cover.show();
    ASSERT_TRUE(QTest::qWaitForWindowExposed(&cover));
    QTest::qWait(100);
    cover.hide();
    const QDeadlineTimer deadline(5000);
    while (swaps == 0 && !deadline.hasExpired())
        QTest::qWait(20);
    QTest::qWait(100);
    EXPECT_GT(swaps, 0) << "the expose was answered with a swap";
    EXPECT_EQ(native.view.paintCount(), paints) << "and with no frame drawn";
    const QImage after = live();
    ASSERT_EQ(after.size(), before.size());
    EXPECT_EQ(maxChannelDifference(before, after), 0) << "the live window shows the same frame again";
}

TEST(NativeViewport, anOrbitDragTurnsTheCameraExactlyAsInTheWidgetHost)
{
    ShownView widget(ui::ViewportHost::Widget);
    ShownView native(ui::ViewportHost::Native);
    ASSERT_NO_FATAL_FAILURE(gltest::settle(widget.view));
    ASSERT_NO_FATAL_FAILURE(gltest::settle(native.view));
    const core::Camera before = widget.document.scene().camera;
    ASSERT_EQ(native.document.scene().camera, before);
    // From the left of the sphere, clear of the handles of the selected ball.
    ASSERT_NO_FATAL_FAILURE(orbitDrag(widget.view, QPoint(40, 60), QPoint(90, 30), 6));
    ASSERT_NO_FATAL_FAILURE(orbitDrag(native.view, QPoint(40, 60), QPoint(90, 30), 6));
    const core::Camera &w = widget.document.scene().camera;
    const core::Camera &n = native.document.scene().camera;
    EXPECT_NE(w.eye, before.eye);  // the drag orbited
    EXPECT_EQ(n, w);
    EXPECT_EQ(native.document.undoStack()->count(), widget.document.undoStack()->count());
}

TEST(NativeViewport, aWheelNotchZoomsAsInTheWidgetHost)
{
    ShownView widget(ui::ViewportHost::Widget);
    ShownView native(ui::ViewportHost::Native);
    ASSERT_NO_FATAL_FAILURE(gltest::settle(widget.view));
    ASSERT_NO_FATAL_FAILURE(gltest::settle(native.view));
    for (ShownView *v : {&widget, &native}) {
        QPointF at;
        QWindow *window = v->view.inputWindow(QPointF(160, 120), at);
        QWheelEvent wheel(at, window->mapToGlobal(at), QPoint(), QPoint(0, 120), Qt::NoButton, Qt::NoModifier,
                          Qt::NoScrollPhase, false);
        QApplication::sendEvent(window, &wheel);
    }
    EXPECT_EQ(native.document.scene().camera, widget.document.scene().camera);
    EXPECT_NE(native.document.scene().camera, core::ballScene().camera);
}

TEST(NativeViewport, onASoftwareRasteriserTheDefaultIsTheNativeViewportAndItIsSaid)
{
    const OwnSettingsStore store;
    // These machines draw with Mesa's llvmpipe (no GPU): a software rasteriser.
    ASSERT_TRUE(ui::softwareOpenGlRenderer().contains(QStringLiteral("llvmpipe")))
        << ui::softwareOpenGlRenderer().toStdString();
    EXPECT_EQ(ui::defaultViewportHost(), ui::ViewportHost::Native);
    EXPECT_EQ(ui::savedViewportHost(), ui::ViewportHost::Native);  // nothing saved: the default
    ui::MainWindow window;
    EXPECT_EQ(window.viewport()->host(), ui::ViewportHost::Native);
    auto *action = window.findChild<QAction *>(QStringLiteral("nativeViewportAction"));
    ASSERT_NE(action, nullptr);
    EXPECT_TRUE(action->isChecked());
    EXPECT_TRUE(action->text().contains(QStringLiteral("default on software OpenGL")));
}

TEST(NativeViewport, thePreferenceChoosesTheHostOfTheNextWindowAndIsKept)
{
    const OwnSettingsStore store;
    ui::saveViewportHost(ui::ViewportHost::Widget);  // the hardware default, chosen
    EXPECT_EQ(ui::savedViewportHost(), ui::ViewportHost::Widget);
    {
        ui::MainWindow window;
        EXPECT_EQ(window.viewport()->host(), ui::ViewportHost::Widget);
        auto *action = window.findChild<QAction *>(QStringLiteral("nativeViewportAction"));
        ASSERT_NE(action, nullptr);
        EXPECT_FALSE(action->isChecked());
        action->trigger();                                               // View → Native Viewport Window
        EXPECT_EQ(window.viewport()->host(), ui::ViewportHost::Widget);  // from the next start
    }
    EXPECT_EQ(ui::savedViewportHost(), ui::ViewportHost::Native);
    {
        ui::MainWindow window;
        EXPECT_EQ(window.viewport()->host(), ui::ViewportHost::Native);
        EXPECT_TRUE(window.findChild<QAction *>(QStringLiteral("nativeViewportAction"))->isChecked());
        // The command line's choice wins over the preference.
        ui::MainWindow forced(nullptr, ui::ViewportHost::Widget);
        EXPECT_EQ(forced.viewport()->host(), ui::ViewportHost::Widget);
    }
}

// View → Reduced Resolution While Moving: on by default on a software rasteriser, said in the
// menu, applied to the window's viewport at once, kept for the next window; the status bar
// says so while a moving frame is drawn at the reduced size.
TEST(NativeViewport, reducedResolutionWhileMovingIsOnBySoftwareDefaultShownInViewAndKept)
{
    const OwnSettingsStore store;
    ASSERT_FALSE(ui::softwareOpenGlRenderer().isEmpty());
    EXPECT_TRUE(ui::defaultReducedWhileMoving());
    EXPECT_TRUE(ui::savedReducedWhileMoving());  // nothing saved: the default
    {
        ui::MainWindow window;
        EXPECT_TRUE(window.viewport()->reducedWhileMoving());
        auto *action = window.findChild<QAction *>(QStringLiteral("reducedResolutionAction"));
        ASSERT_NE(action, nullptr);
        EXPECT_TRUE(action->isChecked());
        EXPECT_TRUE(action->text().contains(QStringLiteral("default on software OpenGL")));
        auto *viewMenu = window.findChild<QMenu *>(QStringLiteral("viewMenu"));
        ASSERT_NE(viewMenu, nullptr);
        EXPECT_TRUE(viewMenu->actions().contains(action));
        action->trigger();  // off, at once
        EXPECT_FALSE(window.viewport()->reducedWhileMoving());
    }
    EXPECT_FALSE(ui::savedReducedWhileMoving());
    {
        ui::MainWindow window;
        EXPECT_FALSE(window.viewport()->reducedWhileMoving());
        EXPECT_FALSE(window.findChild<QAction *>(QStringLiteral("reducedResolutionAction"))->isChecked());
    }
}

TEST(NativeViewport, theStatusBarSaysWhenAMovingFrameIsDrawnAtReducedResolution)
{
    const OwnSettingsStore store;
    ui::MainWindow window;
    window.document()->setScene(core::ballScene(), {});
    window.resize(900, 600);
    window.show();
    ui::Viewport &view = *window.viewport();
    ASSERT_NO_FATAL_FAILURE(gltest::settle(view));
    const auto statusText = [&window] {
        QString all;
        for (const QLabel *label : window.statusBar()->findChildren<QLabel *>())
            all += label->text() + QLatin1Char('\n');
        return all;
    };
    const QString said = QStringLiteral("resolution while moving");
    EXPECT_FALSE(statusText().contains(said));
    const QString key = QStringLiteral("material:0:shininess");
    window.document()->beginInteraction(key);
    core::Material m = window.document()->scene().objects[0].material;
    m.shininess = 40.0;
    ASSERT_TRUE(window.document()->setMaterial(0, m, key));
    const QDeadlineTimer deadline(20000);
    while (!statusText().contains(said) && !deadline.hasExpired())
        QApplication::processEvents(QEventLoop::AllEvents, 10);
    EXPECT_TRUE(view.lastFrameReduced());
    EXPECT_TRUE(statusText().contains(said)) << statusText().toStdString();
    window.document()->endInteraction();
    ASSERT_NO_FATAL_FAILURE(gltest::settle(view));
    QTest::qWait(2 * ui::Viewport::kStatsIntervalMs);  // the last frame's text
    EXPECT_FALSE(statusText().contains(said)) << statusText().toStdString();
}

}  // namespace

int main(int argc, char **argv)
{
    return gltest::runGlTests(argc, argv, gltest::AppKind::Widgets, false, "nativeviewport_test");
}
