#pragma once
// The editor's 3D view: a thin QOpenGLWidget that forwards to GlRenderer (which owns every GL
// object) and turns mouse input into camera edits on the Document. It redraws only when the
// document changes or the widget resizes; there is no redraw loop.
#include "ui/glrenderer.h"

#include <QOpenGLWidget>
#include <QPoint>

namespace ui {

class Document;

class Viewport : public QOpenGLWidget
{
    Q_OBJECT
public:
    explicit Viewport(Document *document, QWidget *parent = nullptr);
    ~Viewport() override;

    /// The format every GL surface of the project asks for: OpenGL 3.3 core, 24-bit depth,
    /// no multisampling in the interactive view (llvmpipe pays per sample).
    static QSurfaceFormat requestedFormat();

    /// Renders the document's scene offscreen at width×height with `samples`× MSAA through
    /// GlRenderer::renderToImage (the export path). Empty image and `error` on failure.
    core::Image renderToImage(int width, int height, int samples, QString *error = nullptr);
    /// True once initializeGL succeeded; glError() says why not otherwise.
    bool glReady() const { return m_renderer.isInitialized(); }
    bool glInitializeAttempted() const { return m_initAttempted; }
    QString glError() const { return m_glError; }
    QString glRendererName() const { return m_renderer.rendererName(); }
    core::TermView termView() const { return m_options.termView; }
    void setTermView(core::TermView view);

    QSize sizeHint() const override { return {800, 600}; }
    QSize minimumSizeHint() const override { return {64, 48}; }

signals:
    /// After each paint: the time GlRenderer::render took, glFinish included (ms).
    void frameRendered(double milliseconds);
    /// initializeGL finished; ok false when no usable 3.3 context.
    void glInitialized(bool ok);

protected:
    void initializeGL() override;
    void paintGL() override;
    void resizeGL(int w, int h) override;
    void mousePressEvent(QMouseEvent *event) override;
    void mouseMoveEvent(QMouseEvent *event) override;
    void mouseReleaseEvent(QMouseEvent *event) override;
    void wheelEvent(QWheelEvent *event) override;

private:
    void releaseGl();
    void syncMeshes();

    Document *m_document;
    GlRenderer m_renderer;
    RenderOptions m_options;
    bool m_initAttempted = false;
    bool m_meshesDirty = true;
    QString m_glError;
    bool m_dragging = false;
    QPoint m_lastPos;
    QMetaObject::Connection m_contextConnection;
};

/// Orbits the camera's eye about its target: `yawRad` about `up`, `pitchRad` about the
/// horizontal axis, keeping the angle between view direction and up within [1°, 179°] so
/// that up never becomes parallel to the view (which CONTRACT §2 rejects).
core::Camera orbitCamera(const core::Camera &camera, double yawRad, double pitchRad);
/// Moves the eye along the view ray: distance · factor, at least 1e-3.
core::Camera zoomCamera(const core::Camera &camera, double factor);

} // namespace ui
