#include "gltestsupport.h"

#include "ui/viewport.h"

#include <QApplication>
#include <QGuiApplication>
#include <QOffscreenSurface>
#include <QOpenGLContext>

#include <cstdio>
#include <memory>

namespace gltest {

namespace {
QOpenGLContext *g_context = nullptr;
QOffscreenSurface *g_surface = nullptr;
} // namespace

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
    QSurfaceFormat::setDefaultFormat(ui::Viewport::requestedFormat());
    std::unique_ptr<QGuiApplication> application;
    if (app == AppKind::Widgets)
        application = std::make_unique<QApplication>(argc, argv);
    else
        application = std::make_unique<QGuiApplication>(argc, argv);
    // Declared after the application so that they are destroyed before it.
    QOpenGLContext context;
    QOffscreenSurface surface;
    if (withContext) {
        context.setFormat(ui::Viewport::requestedFormat());
        if (context.create() && context.format().version() >= qMakePair(3, 3)) {
            surface.setFormat(context.format());
            surface.create();
            g_context = &context;
            g_surface = &surface;
        } else {
            std::fprintf(stderr, "%s: cannot create an OpenGL 3.3 context\n", testName);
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
    QString error;
    ASSERT_TRUE(m_renderer.initialize(&error)) << error.toStdString();
}

void RendererTest::TearDown()
{
    m_renderer.releaseResources();
    g_context->doneCurrent();
}

core::Light makeLight(core::LightType type, core::Color intensity)
{
    core::Light l;
    l.type = type;
    l.intensity = intensity;
    return l;
}

} // namespace gltest
