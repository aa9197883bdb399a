#pragma once
// The GL parts shared by the benchmarks (`phong-bench frame`, `phong-bench tradeoff`): a Qt
// application on a platform that has OpenGL here, an offscreen OpenGL 3.3 core context with
// ui::GlRenderer initialised in it, and a frame timer (GL_TIME_ELAPSED query + wall clock up to
// the end of glFinish).
#include "ui/gl/glrenderer.h"
#include "ui/gl/offscreencontext.h"

#include <QGuiApplication>
#include <QOpenGLFunctions_3_3_Core>

#include <functional>
#include <memory>
#include <string>

namespace bench {

/// Makes the QGuiApplication on the xcb platform (QT_QPA_PLATFORM unset) with the viewport's
/// surface format as default. Qt's xcb platform aborts the process without a display, so a
/// missing DISPLAY is checked first: false with `why` then.
bool makeGlApplication(std::unique_ptr<QGuiApplication> &app, int &argc, char **argv, std::string &why);

/// An offscreen OpenGL 3.3 core context (the viewport's format), current after create(), with
/// a GlRenderer initialised in it. Release order on destruction: renderer, then context.
class OffscreenGl
{
public:
    OffscreenGl() = default;
    ~OffscreenGl();
    OffscreenGl(const OffscreenGl &) = delete;
    OffscreenGl &operator=(const OffscreenGl &) = delete;

    /// Creates the context and surface, makes them current and initialises the renderer.
    /// False with a one-line reason when any of that fails (e.g. no OpenGL 3.3).
    bool create(std::string &why);
    ui::GlRenderer &renderer() { return m_renderer; }
    QOpenGLFunctions_3_3_Core *gl() const { return m_gl; }

private:
    ui::OffscreenContext m_context;
    ui::GlRenderer m_renderer;
    QOpenGLFunctions_3_3_Core *m_gl = nullptr;
    bool m_current = false;
};

/// Times frames: each frame's work between a GL_TIME_ELAPSED query (the GPU's time for the
/// commands issued, glFinish inside the query so a deferring rasteriser such as llvmpipe
/// draws before it ends; read back with GL_QUERY_RESULT) and the wall clock from before the
/// first command to the end of glFinish (everything the frame costs, CPU side included).
class GlFrameTimer
{
public:
    /// Needs the context of `gl` current for its whole life.
    explicit GlFrameTimer(QOpenGLFunctions_3_3_Core *gl);
    ~GlFrameTimer();
    GlFrameTimer(const GlFrameTimer &) = delete;
    GlFrameTimer &operator=(const GlFrameTimer &) = delete;

    struct Times
    {
        double gpuMs = 0.0;
        double wallMs = 0.0;
        /// CPU time of the whole process over the frame (every thread: a software
        /// rasteriser's workers included), which a loaded machine inflates far less than
        /// the wall clock.
        double cpuMs = 0.0;
    };
    /// Runs `draw` once, timed; returns draw's result (false: the frame failed, times unset).
    bool time(const std::function<bool()> &draw, Times &times);

private:
    QOpenGLFunctions_3_3_Core *m_gl;
    unsigned m_query = 0;
};

}  // namespace bench
