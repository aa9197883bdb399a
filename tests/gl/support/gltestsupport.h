// Set-up shared by the GL tests (tests/gl/*_test.cpp): the main() that creates the Qt
// application and, when asked, one offscreen OpenGL 3.3 context for every renderer test; a
// fixture that makes that context current around a ui::GlRenderer; small scene builders.
#pragma once

#include "core/model/scene.h"
#include "ui/gl/glrenderer.h"

#include <gtest/gtest.h>

class QOffscreenSurface;
class QWidget;
namespace ui {
class Viewport;
}
class QOpenGLContext;

namespace gltest {

/// Which Qt application main() creates: QGuiApplication suffices for offscreen rendering,
/// QApplication is needed as soon as a test shows a widget.
enum class AppKind { Gui, Widgets };

/// The offscreen context made by runGlTests, or nullptr when none (or none of at least
/// OpenGL 3.3) could be created or none was asked for.
QOpenGLContext *sharedContext();
/// The offscreen surface matching sharedContext().
QOffscreenSurface *sharedSurface();

/// The body of a GL test's main(): parses gtest's flags; when only listing tests (discovery)
/// runs them without a display; otherwise sets ui::Viewport::requestedFormat() as the default
/// format, creates the application of kind `app` and, if `withContext`, one offscreen context
/// of that format (a line naming `testName` on stderr when it cannot be OpenGL 3.3), then
/// returns RUN_ALL_TESTS().
int runGlTests(int argc, char **argv, AppKind app, bool withContext, const char *testName);

/// Fixture for renderer tests: each test runs with sharedContext() current and a freshly
/// initialized m_renderer, whose GL objects are released before the context is let go.
class RendererTest : public ::testing::Test
{
protected:
    void SetUp() override;
    void TearDown() override;
    ui::GlRenderer m_renderer;
};

/// Shows `window` and waits (at most 20 s) until `viewport`, in it or the window itself, has
/// tried to initialise GL (ui::Viewport::glInitializeAttempted). Asserts nothing: the caller
/// asserts glReady() where it needs GL.
void showAndWaitForGl(QWidget &window, ui::Viewport &viewport);

/// Waits (bounded) until `view`, shown, is still: GL up, no compile pending, the baked programs
/// in use or the progressive passes all in, and no frame drawn for 300 ms after that. A
/// failed assertion when it does not settle within a minute.
void settle(ui::Viewport &view);
/// Processes events until `view` has drawn one frame more: a failed assertion when it draws
/// none within 20 s.
void waitForFrame(ui::Viewport &view);

/// A light of the given type and intensity, every other field at its default.
core::Light makeLight(core::LightType type, core::Color intensity);

}  // namespace gltest
