#include "app/bench/glbench.h"

#include "ui/gl/qtenvironment.h"

#include <QOpenGLVersionFunctionsFactory>

#include <chrono>

#include <time.h>

namespace bench {

bool makeGlApplication(std::unique_ptr<QGuiApplication> &app, int &argc, char **argv, std::string &why)
{
    const QByteArray platform = qgetenv("QT_QPA_PLATFORM");
    if (platform.isEmpty())
        qputenv("QT_QPA_PLATFORM", "xcb");  // the offscreen/minimal platforms have no GL here
    if ((platform.isEmpty() || platform.startsWith("xcb")) && qEnvironmentVariableIsEmpty("DISPLAY")) {
        why = "no display (DISPLAY is not set; run under xvfb-run -a)";
        return false;
    }
    QSurfaceFormat::setDefaultFormat(ui::glSurfaceFormat());
    ui::prepareQtEnvironment();
    app = std::make_unique<QGuiApplication>(argc, argv);
    return true;
}

OffscreenGl::~OffscreenGl()
{
    if (m_current) {
        m_renderer.releaseResources();
        m_context.doneCurrent();
    }
}

bool OffscreenGl::create(std::string &why)
{
    if (const ui::Outcome<> created = m_context.create(); !created) {
        why = created.error().toStdString();
        return false;
    }
    m_current = true;
    if (const ui::Outcome<> initialized = m_renderer.initialize(); !initialized) {
        why = initialized.error().toStdString();
        return false;
    }
    m_gl = QOpenGLVersionFunctionsFactory::get<QOpenGLFunctions_3_3_Core>(m_context.context());
    if (!m_gl) {
        why = "no OpenGL 3.3 core functions";
        return false;
    }
    return true;
}

GlFrameTimer::GlFrameTimer(QOpenGLFunctions_3_3_Core *gl) : m_gl(gl)
{
    GLuint q = 0;
    m_gl->glGenQueries(1, &q);
    m_query = q;
}

GlFrameTimer::~GlFrameTimer()
{
    const GLuint q = m_query;
    m_gl->glDeleteQueries(1, &q);
}

bool GlFrameTimer::time(const std::function<bool()> &draw, Times &times)
{
    using Clock = std::chrono::steady_clock;
    const auto processCpuMs = [] {
        timespec ts {};
        clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
        return double(ts.tv_sec) * 1e3 + double(ts.tv_nsec) * 1e-6;
    };
    const double cpuStart = processCpuMs();
    const Clock::time_point start = Clock::now();
    m_gl->glBeginQuery(GL_TIME_ELAPSED, m_query);
    const bool ok = draw();
    // Finish inside the query: llvmpipe defers rasterisation to the flush, so without this
    // the query would end before the frame's pixels are drawn (0 ms without MSAA). On a GPU
    // it changes nothing: the query still times the commands, and glFinish waits for them.
    m_gl->glFinish();
    m_gl->glEndQuery(GL_TIME_ELAPSED);
    m_gl->glFinish();
    const Clock::time_point end = Clock::now();
    const double cpuEnd = processCpuMs();
    GLuint64 elapsedNs = 0;
    m_gl->glGetQueryObjectui64v(m_query, GL_QUERY_RESULT, &elapsedNs);  // always read: keeps the query free
    if (!ok)
        return false;
    times.gpuMs = double(elapsedNs) * 1e-6;
    times.wallMs = std::chrono::duration<double, std::milli>(end - start).count();
    times.cpuMs = cpuEnd - cpuStart;
    return true;
}

}  // namespace bench
