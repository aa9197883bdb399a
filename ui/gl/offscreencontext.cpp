#include "ui/gl/offscreencontext.h"

namespace ui {

QSurfaceFormat glSurfaceFormat()
{
    QSurfaceFormat f;
    f.setRenderableType(QSurfaceFormat::OpenGL);
    f.setVersion(3, 3);
    f.setProfile(QSurfaceFormat::CoreProfile);
    f.setDepthBufferSize(24);
    // Depth and stencil as the framebuffer objects' (CombinedDepthStencil): a depth blit from
    // one into the native viewport's window needs the same depth format.
    f.setStencilBufferSize(8);
    f.setSamples(0);
    return f;
}

OffscreenContext::~OffscreenContext()
{
    if (m_valid && QOpenGLContext::currentContext() == &m_context)
        m_context.doneCurrent();
}

Outcome<> OffscreenContext::create()
{
    const auto fail = [](const QString &reason) { return Failure {reason}; };
    m_valid = false;
    m_context.setFormat(glSurfaceFormat());
    if (!m_context.create())
        return fail(QStringLiteral("cannot create an OpenGL context"));
    if (m_context.isOpenGLES() || m_context.format().version() < qMakePair(3, 3))
        return fail(QStringLiteral("OpenGL %1.%2 only, 3.3 core needed")
                        .arg(m_context.format().majorVersion())
                        .arg(m_context.format().minorVersion()));
    m_surface.setFormat(m_context.format());
    m_surface.create();
    if (!m_surface.isValid() || !m_context.makeCurrent(&m_surface))
        return fail(QStringLiteral("cannot make an OpenGL context current"));
    m_valid = true;
    return {};
}

bool OffscreenContext::makeCurrent()
{
    return m_valid && m_context.makeCurrent(&m_surface);
}

void OffscreenContext::doneCurrent()
{
    if (m_valid)
        m_context.doneCurrent();
}

}  // namespace ui
