#include "ui/viewport.h"

#include "ui/document.h"

#include <QElapsedTimer>
#include <QMouseEvent>
#include <QOpenGLContext>
#include <QOpenGLFunctions>
#include <QWheelEvent>

#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <cmath>

namespace ui {

core::Camera orbitCamera(const core::Camera &camera, double yawRad, double pitchRad)
{
    core::Camera c = camera;
    const glm::dvec3 up = glm::normalize(camera.up);
    glm::dvec3 offset = camera.eye - camera.target;
    const double distance = glm::length(offset);
    if (!(distance > 0.0))
        return camera;
    offset = glm::dvec3(glm::rotate(glm::dmat4(1.0), yawRad, up) * glm::dvec4(offset, 0.0));
    // Angle between up and the offset (eye side); pitch moves it, clamped to [1°, 179°].
    const double current = std::acos(std::clamp(glm::dot(up, offset / distance), -1.0, 1.0));
    const double wanted = std::clamp(current - pitchRad, glm::radians(1.0), glm::radians(179.0));
    const glm::dvec3 axis = glm::cross(up, offset);
    if (glm::length(axis) > 0.0)
        offset = glm::dvec3(glm::rotate(glm::dmat4(1.0), wanted - current, glm::normalize(axis))
                            * glm::dvec4(offset, 0.0));
    c.eye = camera.target + offset;
    return c;
}

core::Camera zoomCamera(const core::Camera &camera, double factor)
{
    core::Camera c = camera;
    const glm::dvec3 offset = camera.eye - camera.target;
    const double distance = glm::length(offset);
    if (!(distance > 0.0) || !(factor > 0.0))
        return camera;
    c.eye = camera.target + offset * (std::max(distance * factor, 1e-3) / distance);
    return c;
}

Viewport::Viewport(Document *document, QWidget *parent) : QOpenGLWidget(parent), m_document(document)
{
    setFormat(requestedFormat());
    setFocusPolicy(Qt::StrongFocus);
    connect(m_document, &Document::changed, this, qOverload<>(&QWidget::update));
    connect(m_document, &Document::sceneReplaced, this, [this] { m_meshesDirty = true; });
}

Viewport::~Viewport()
{
    // QOpenGLWidget's destructor destroys the context after our members are gone: free the GL
    // objects now, while the context can still be made current, and drop the hook first.
    disconnect(m_contextConnection);
    if (context() && m_renderer.isInitialized()) {
        makeCurrent();
        releaseGl();
        doneCurrent();
    }
}

QSurfaceFormat Viewport::requestedFormat()
{
    QSurfaceFormat f;
    f.setRenderableType(QSurfaceFormat::OpenGL);
    f.setVersion(3, 3);
    f.setProfile(QSurfaceFormat::CoreProfile);
    f.setDepthBufferSize(24);
    f.setSamples(0);
    return f;
}

void Viewport::setTermView(core::TermView view)
{
    if (view == m_options.termView)
        return;
    m_options.termView = view;
    update();
}

void Viewport::releaseGl()
{
    m_renderer.releaseResources();
}

void Viewport::syncMeshes()
{
    if (!m_meshesDirty)
        return;
    m_renderer.setObjectMeshes(m_document->objectMeshes());
    m_meshesDirty = false;
}

void Viewport::initializeGL()
{
    m_initAttempted = true;
    // GL objects go with the context: free them when it is about to be destroyed (the widget
    // may be reparented or closed), never in a destructor without a current context.
    disconnect(m_contextConnection);
    m_contextConnection = connect(context(), &QOpenGLContext::aboutToBeDestroyed, this, [this] {
        makeCurrent();
        releaseGl();
        doneCurrent();
    });
    const bool ok = m_renderer.initialize(&m_glError);
    m_meshesDirty = true;
    emit glInitialized(ok);
}

void Viewport::resizeGL(int, int) {}

void Viewport::paintGL()
{
    if (!m_renderer.isInitialized())
        return;
    syncMeshes();
    const qreal dpr = devicePixelRatioF();
    QElapsedTimer timer;
    timer.start();
    if (!m_renderer.render(m_document->scene(), int(std::lround(width() * dpr)),
                           int(std::lround(height() * dpr)), m_options))
        m_glError = m_renderer.lastError();
    // glFinish so the figure is the frame's cost, not the time to queue commands.
    context()->functions()->glFinish();
    emit frameRendered(double(timer.nsecsElapsed()) / 1e6);
}

core::Image Viewport::renderToImage(int width, int height, int samples, QString *error)
{
    if (!m_renderer.isInitialized()) {
        if (error)
            *error = m_glError.isEmpty() ? QStringLiteral("OpenGL is not initialized") : m_glError;
        return {};
    }
    makeCurrent();
    syncMeshes();
    core::Image image = m_renderer.renderToImage(m_document->scene(), width, height, samples, m_options);
    doneCurrent();
    if (image.empty() && error)
        *error = m_renderer.lastError();
    return image;
}

void Viewport::mousePressEvent(QMouseEvent *event)
{
    if (event->button() == Qt::LeftButton) {
        m_dragging = true;
        m_lastPos = event->position().toPoint();
    }
}

void Viewport::mouseMoveEvent(QMouseEvent *event)
{
    if (!m_dragging)
        return;
    const QPoint pos = event->position().toPoint();
    const QPoint delta = pos - m_lastPos;
    m_lastPos = pos;
    // Half a turn per viewport width.
    const double radiansPerPixel = M_PI / std::max(width(), 1);
    m_document->setCamera(orbitCamera(m_document->scene().camera, -delta.x() * radiansPerPixel,
                                      -delta.y() * radiansPerPixel));
}

void Viewport::mouseReleaseEvent(QMouseEvent *event)
{
    if (event->button() == Qt::LeftButton)
        m_dragging = false;
}

void Viewport::wheelEvent(QWheelEvent *event)
{
    // One notch (120) moves the eye 10 % closer; the inverse factor moves it back exactly.
    const double notches = event->angleDelta().y() / 120.0;
    if (notches != 0.0)
        m_document->setCamera(zoomCamera(m_document->scene().camera, std::pow(0.9, notches)));
    event->accept();
}

} // namespace ui
