#pragma once
// The one OpenGL context set-up of the project. Every GL surface asks for glSurfaceFormat()
// (the viewport's QOpenGLWidget, the offscreen contexts of phong-render --backend gl, the
// editor's start-up check and --screenshot, phong-bench, the Accuracy panel's sweep, the GL
// tests), and every offscreen user makes its context through OffscreenContext.
#include "ui/base/outcome.h"

#include <QOffscreenSurface>
#include <QOpenGLContext>
#include <QString>
#include <QSurfaceFormat>

namespace ui {

/// OpenGL 3.3 core, 24-bit depth, 8-bit stencil, no multisampling (exports multisample in
/// their own FBO).
QSurfaceFormat glSurfaceFormat();

/// An OpenGL 3.3 core context on an offscreen surface. Needs a QGuiApplication and the GUI
/// thread. Destroyed in order: context, then surface (the context is released first).
class OffscreenContext
{
public:
    OffscreenContext() = default;
    ~OffscreenContext();
    OffscreenContext(const OffscreenContext &) = delete;
    OffscreenContext &operator=(const OffscreenContext &) = delete;

    /// Creates the context (glSurfaceFormat(); OpenGL ES or a version below 3.3 is refused)
    /// and its surface, and makes it current. A failure carries a one-line reason:
    /// "cannot create an OpenGL context", "OpenGL M.N only, 3.3 core needed" or
    /// "cannot make an OpenGL context current".
    Outcome<> create();
    bool isValid() const { return m_valid; }
    bool makeCurrent();
    void doneCurrent();
    QOpenGLContext *context() { return &m_context; }
    QOffscreenSurface *surface() { return &m_surface; }

private:
    QOffscreenSurface m_surface;  // declared first: destroyed after the context
    QOpenGLContext m_context;
    bool m_valid = false;
};

}  // namespace ui
