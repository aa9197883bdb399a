#include "gltestsupport.h"

#include "ui/gl/offscreencontext.h"
#include "ui/widgets/viewport.h"

#include <QApplication>
#include <QDeadlineTimer>
#include <QTest>
#include <QGuiApplication>

#include <cstdio>
#include <memory>

namespace gltest {

namespace {
QOpenGLContext *g_context = nullptr;
QOffscreenSurface *g_surface = nullptr;
}  // namespace

QOpenGLContext *sharedContext()
{
    return g_context;
}

QOffscreenSurface *sharedSurface()
{
    return g_surface;
}

int runGlTests(int argc, char **argv, AppKind app, bool withContext, const char *testName)
{
    ::testing::InitGoogleTest(&argc, argv);
    if (::testing::GTEST_FLAG(list_tests))
        return RUN_ALL_TESTS();  // test discovery needs no display
    QSurfaceFormat::setDefaultFormat(ui::glSurfaceFormat());
    std::unique_ptr<QGuiApplication> application;
    if (app == AppKind::Widgets)
        application = std::make_unique<QApplication>(argc, argv);
    else
        application = std::make_unique<QGuiApplication>(argc, argv);
    // Declared after the application so that it is destroyed before it.
    ui::OffscreenContext context;
    if (withContext) {
        if (const ui::Outcome<> created = context.create(); created) {
            context.doneCurrent();
            g_context = context.context();
            g_surface = context.surface();
        } else {
            std::fprintf(stderr, "%s: %s\n", testName, qPrintable(created.error()));
        }
    }
    const int result = RUN_ALL_TESTS();
    g_context = nullptr;
    g_surface = nullptr;
    return result;
}

void RendererTest::SetUp()
{
    ASSERT_NE(g_context, nullptr) << "no OpenGL 3.3 context";
    ASSERT_TRUE(g_context->makeCurrent(g_surface));
    const ui::Outcome<> initialized = m_renderer.initialize();
    ASSERT_TRUE(initialized) << initialized.error().toStdString();
}

void RendererTest::TearDown()
{
    m_renderer.releaseResources();
    g_context->doneCurrent();
}

void showAndWaitForGl(QWidget &window, ui::Viewport &viewport)
{
    window.show();
    const QDeadlineTimer deadline(20000);
    while (!viewport.glInitializeAttempted() && !deadline.hasExpired())
        QApplication::processEvents(QEventLoop::AllEvents, 50);
}

void settle(ui::Viewport &view)
{
    ASSERT_TRUE(QTest::qWaitForWindowExposed(&view, 20000));
    const QDeadlineTimer deadline(60000);
    while (!view.glInitializeAttempted() && !deadline.hasExpired())
        QApplication::processEvents(QEventLoop::AllEvents, 20);
    ASSERT_TRUE(view.glReady()) << view.glError().toStdString();
    const auto still = [&view] {
        const ui::GlRenderer &r = view.renderer();
        const bool converged = r.progressivePasses() > 0 && !r.progressivePending();
        return r.pendingBackgroundCompiles() == 0 && (view.bakedAndSettled() || converged);
    };
    int quiet = 0;  // frames of 20 ms in a row with no paint and still
    while (quiet < 15 && !deadline.hasExpired()) {
        const int painted = view.paintCount();
        QApplication::processEvents(QEventLoop::AllEvents, 20);
        QTest::qWait(20);
        quiet = still() && view.paintCount() == painted ? quiet + 1 : 0;
    }
    ASSERT_EQ(quiet, 15) << "the view did not settle";
}

void waitForFrame(ui::Viewport &view)
{
    const int before = view.paintCount();
    const QDeadlineTimer deadline(20000);
    while (view.paintCount() == before && !deadline.hasExpired())
        QApplication::processEvents(QEventLoop::AllEvents, 10);
    ASSERT_GT(view.paintCount(), before) << "no frame drawn";
}

core::Light makeLight(core::LightType type, core::Color intensity)
{
    core::Light l;
    l.type = type;
    l.intensity = intensity;
    return l;
}

}  // namespace gltest
