#include "ui/widgets/viewport.h"

#include "ui/gl/offscreencontext.h"
#include "ui/widgets/startupmeasure.h"

#include "core/cpu/raycast.h"
#include "core/io/materiallibrary.h"
#include "core/model/lighttypes.h"
#include "core/model/shadowcasters.h"
#include "core/view/cameragestures.h"
#include "ui/editing/document.h"
#include "ui/editing/settings.h"
#include "ui/widgets/viewlabels.h"

#include <QCoreApplication>
#include <QElapsedTimer>
#include <QKeyEvent>
#include <QMouseEvent>
#include <QOpenGLContext>
#include <QOpenGLFunctions>
#include <QOpenGLWidget>
#include <QOpenGLWindow>
#include <QWheelEvent>
#include <QWindow>

#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <cmath>

namespace ui {

namespace {

core::Material defaultCompareMaterial()
{
    if (std::optional<core::Material> m = core::findLibraryMaterial("chrome"))
        return *m;
    core::Material metal;  // the lecture's metal: dark diffuse, strong narrow highlight
    metal.name = "metal";
    metal.ka = core::Color(0.05);
    metal.kd = core::Color(0.2);
    metal.ks = core::Color(0.8);
    metal.shininess = 150.0;
    return metal;
}

}  // namespace

QString viewportHostName(ViewportHost host)
{
    return host == ViewportHost::Native ? QStringLiteral("native") : QStringLiteral("widget");
}

std::optional<ViewportHost> viewportHostFromName(const QString &name)
{
    if (name == QLatin1String("widget"))
        return ViewportHost::Widget;
    if (name == QLatin1String("native"))
        return ViewportHost::Native;
    return std::nullopt;
}

QString softwareOpenGlRenderer()
{
    // Probed once, on a context of its own (before any window exists).
    static const QString name = [] {
        OffscreenContext context;
        if (!context.create().ok())
            return QString();
        const auto *r =
            reinterpret_cast<const char *>(context.context()->functions()->glGetString(GL_RENDERER));
        const QString renderer = r ? QString::fromLatin1(r) : QString();
        context.doneCurrent();
        for (const char *software : {"llvmpipe", "softpipe", "swrast", "Software Rasterizer"})
            if (renderer.contains(QLatin1String(software), Qt::CaseInsensitive))
                return renderer;
        return QString();
    }();
    return name;
}

ViewportHost defaultViewportHost()
{
    return softwareOpenGlRenderer().isEmpty() ? ViewportHost::Widget : ViewportHost::Native;
}

ViewportHost savedViewportHost()
{
    return viewportHostFromName(editorSettings()->value(QStringLiteral("view/viewport")).toString())
        .value_or(defaultViewportHost());
}

void saveViewportHost(ViewportHost host)
{
    editorSettings()->setValue(QStringLiteral("view/viewport"), viewportHostName(host));
}

bool defaultReducedWhileMoving()
{
    return !softwareOpenGlRenderer().isEmpty();
}

bool savedReducedWhileMoving()
{
    return editorSettings()
        ->value(QStringLiteral("view/reducedWhileMoving"), defaultReducedWhileMoving())
        .toBool();
}

void saveReducedWhileMoving(bool on)
{
    editorSettings()->setValue(QStringLiteral("view/reducedWhileMoving"), on);
}

/// What both hosts give the Viewport: a context to make current, a frame to schedule, the
/// last frame read back, and the widget that sits in the Viewport.
class ViewSurface
{
public:
    virtual ~ViewSurface() = default;
    virtual QWidget *widget() = 0;
    virtual QOpenGLContext *glContext() const = 0;
    virtual void makeGlCurrent() = 0;
    virtual void doneGlCurrent() = 0;
    virtual void scheduleFrame() = 0;
    virtual QImage grabFrame() = 0;
    virtual void setSurfaceCursor(const QCursor &cursor) = 0;
};

/// Both hosts hand their input to the Viewport's handlers, the one input handling of the view
/// (positions need no mapping: the surface fills the Viewport from its corner).
void forwardInput(Viewport *view, QEvent *e)
{
    if (e->type() == QEvent::MouseButtonPress)
        view->setFocus(Qt::MouseFocusReason);  // W/E/R go to the view it was clicked
    QCoreApplication::sendEvent(view, e);
}

/// The default host: a QOpenGLWidget child filling the Viewport.
class WidgetSurface final : public QOpenGLWidget, public ViewSurface
{
public:
    explicit WidgetSurface(Viewport *view) : QOpenGLWidget(view), m_view(view)
    {
        setFormat(Viewport::requestedFormat());
        setFocusPolicy(Qt::NoFocus);  // a click gives the focus to the Viewport
        connect(this, &QOpenGLWidget::frameSwapped, view, &Viewport::frameSwapped);
    }
    QWidget *widget() override { return this; }
    QOpenGLContext *glContext() const override { return context(); }
    void makeGlCurrent() override { makeCurrent(); }
    void doneGlCurrent() override { doneCurrent(); }
    void scheduleFrame() override { update(); }
    QImage grabFrame() override { return grabFramebuffer(); }
    void setSurfaceCursor(const QCursor &) override { }  // the Viewport's cursor is inherited

protected:
    void initializeGL() override { m_view->initializeGl(); }
    void paintGL() override { m_view->paintGl(); }
    void mousePressEvent(QMouseEvent *e) override { forwardInput(m_view, e); }
    void mouseMoveEvent(QMouseEvent *e) override { forwardInput(m_view, e); }
    void mouseReleaseEvent(QMouseEvent *e) override { forwardInput(m_view, e); }
    void wheelEvent(QWheelEvent *e) override { forwardInput(m_view, e); }

private:
    Viewport *m_view;
};

/// The native host: a QOpenGLWindow in a window container. A QWindow's input does not pass
/// through the widget tree, so it is handed to the Viewport's own handlers (positions are the
/// same: the container fills the Viewport).
class NativeSurface final : public QOpenGLWindow, public ViewSurface
{
public:
    // An expose alone (a label window moving over the view as the camera turns) must show the
    // last frame again without drawing it: Viewport::paintGl draws nothing when nothing changed.
    // On a software rasteriser the frame is drawn straight into the window's back buffer,
    // which Mesa's software swap copies to the window and keeps, so swapping it again shows
    // the same frame (NoPartialUpdate). That saves a full-size copy per frame, a quarter of
    // the moving frame's cost (docs/performance.md). Other drivers may discard the back buffer
    // at a swap, so there the frame is kept in a framebuffer object and blitted to the window
    // (PartialUpdateBlit).
    explicit NativeSurface(Viewport *view) :
        QOpenGLWindow(keepsBackBuffer() ? QOpenGLWindow::NoPartialUpdate : QOpenGLWindow::PartialUpdateBlit),
        m_view(view)
    {
        setFormat(Viewport::requestedFormat());
        m_container = QWidget::createWindowContainer(this, view);  // owns this window
        m_container->setFocusPolicy(Qt::NoFocus);
        QObject::connect(this, &QOpenGLWindow::frameSwapped, view, &Viewport::frameSwapped);
    }
    QWidget *widget() override { return m_container; }
    QOpenGLContext *glContext() const override { return context(); }
    void makeGlCurrent() override { makeCurrent(); }
    void doneGlCurrent() override { doneCurrent(); }
    void scheduleFrame() override { update(); }
    QImage grabFrame() override { return grabFramebuffer(); }
    void setSurfaceCursor(const QCursor &cursor) override { setCursor(cursor); }

protected:
    void initializeGL() override { m_view->initializeGl(); }
    void paintGL() override { m_view->paintGl(); }
    void mousePressEvent(QMouseEvent *e) override { forwardInput(m_view, e); }
    void mouseMoveEvent(QMouseEvent *e) override { forwardInput(m_view, e); }
    void mouseReleaseEvent(QMouseEvent *e) override { forwardInput(m_view, e); }
    void wheelEvent(QWheelEvent *e) override { forwardInput(m_view, e); }
    void keyPressEvent(QKeyEvent *e) override { forwardInput(m_view, e); }  // it may have the focus

private:
    static bool keepsBackBuffer() { return !softwareOpenGlRenderer().isEmpty(); }

    Viewport *m_view;
    QWidget *m_container = nullptr;
};

Viewport::Viewport(Document *document, QWidget *parent, ViewportHost host) :
    QWidget(parent), m_document(document), m_host(host)
{
    if (host == ViewportHost::Native)
        m_surface = new NativeSurface(this);
    else
        m_surface = new WidgetSurface(this);
    m_surface->widget()->setGeometry(rect());
    setFocusPolicy(Qt::StrongFocus);
    m_options.compareMaterial = defaultCompareMaterial();
    m_options.compareObject = m_document->selectedObject();
    m_options.selectedLight = m_document->selectedLight();
    m_labels = new ViewLabels(this, m_document);
    m_clock.start();
    m_statsTimer.setSingleShot(true);
    m_statsTimer.setInterval(kStatsIntervalMs);
    connect(&m_statsTimer, &QTimer::timeout, this, [this] {
        if (!m_statsPending)
            return;
        m_statsPending = false;
        emit statsChanged();
        m_statsTimer.start();
    });
    m_bakeSettle.setSingleShot(true);
    m_bakeSettle.setInterval(kBakeSettleMs);
    connect(&m_bakeSettle, &QTimer::timeout, this, &Viewport::requestFrame);
    connect(m_document, &Document::interactionEnded, &m_bakeSettle, qOverload<>(&QTimer::start));
    connect(m_document, &Document::changed, this, [this] {
        reevaluateProbe();
        m_labels->refresh();
        m_bakeSettle.start();
        requestFrame();
    });
    connect(m_document, &Document::sceneReplaced, this, [this] {
        m_meshesDirty = true;
        clearProbe();
    });
    connect(m_document, &Document::selectedLightChanged, this, [this](int index) {
        m_options.selectedLight = index;
        m_labels->refresh();  // the visibility view's label names the selected light
        requestFrame();
    });
    connect(m_document, &Document::selectedObjectChanged, this, [this](int index) {
        m_options.compareObject = index;
        m_labels->refresh();
        requestFrame();  // the transform handles follow the selection
    });
}

Viewport::~Viewport()
{
    // The surface's destructor destroys the context: free the GL objects now, while it can
    // still be made current and our members exist, drop the hook, then delete the surface.
    disconnect(m_contextConnection);
    if (m_surface->glContext() && m_renderer.isInitialized()) {
        m_surface->makeGlCurrent();
        releaseGl();
        m_surface->doneGlCurrent();
    }
    delete m_surface->widget();  // the QOpenGLWidget, or the container that owns the window
    m_surface = nullptr;
}

QWidget *Viewport::surfaceWidget() const
{
    return m_surface->widget();
}

QWindow *Viewport::inputWindow(QPointF local, QPointF &inWindow) const
{
    if (m_host == ViewportHost::Native) {
        inWindow = local;
        return static_cast<NativeSurface *>(m_surface);
    }
    const QWidget *host = internalWinId() ? this : nativeParentWidget();
    if (!host)
        host = window();
    inWindow = host == this ? local : QPointF(mapTo(host, local.toPoint()));
    return host->windowHandle();
}

int Viewport::movingDivisor(const core::Scene &scene)
{
    // The lights whose PCSS the program compiles in (ScenePass's SOFT_SHADOW_LIGHTS): by their
    // fields, so the divisor does not change as casters move in and out of view.
    const auto soft = std::count_if(scene.lights.begin(), scene.lights.end(), [](const core::Light &l) {
        return l.enabled && l.shadows && core::usesField(l.type, core::kFieldShadows) && core::hasSoftShadows(l);
    });
    return soft >= 2 ? kMovingDivisorSoftLights : kMovingDivisor;
}

void Viewport::requestFrame()
{
    m_frameWanted = true;
    m_surface->scheduleFrame();
}

QImage Viewport::grabFramebuffer()
{
    return m_surface->grabFrame();
}

QSurfaceFormat Viewport::requestedFormat()
{
    return glSurfaceFormat();
}

void Viewport::setTermView(core::TermView view)
{
    if (view == m_options.termView)
        return;
    m_options.termView = view;
    m_labels->refresh();
    emit termViewChanged(view);
    requestFrame();
}

void Viewport::setShowGizmos(bool on)
{
    if (on == m_showGizmos)
        return;
    m_showGizmos = on;
    m_labels->refresh();  // the off-view light markers go with the gizmos
    emit showGizmosChanged(on);
    requestFrame();
}

const core::Scene &Viewport::viewScene() const
{
    if (!m_orthographic)
        return m_document->scene();
    m_viewScene = m_document->scene();
    m_viewScene.camera = core::orthographicStandIn(m_viewScene.camera);
    return m_viewScene;
}

core::Camera Viewport::viewCamera() const
{
    const core::Camera &camera = m_document->scene().camera;
    return m_orthographic ? core::orthographicStandIn(camera) : camera;
}

void Viewport::setOrthographic(bool on)
{
    if (on == m_orthographic)
        return;
    m_orthographic = on;
    clearProbe();  // it was placed through the other projection
    m_labels->refresh();
    emit orthographicChanged(on);
    requestFrame();
}

void Viewport::setReducedWhileMoving(bool on)
{
    if (on == m_reducedWhileMoving)
        return;
    m_reducedWhileMoving = on;
    emit reducedWhileMovingChanged(on);
}

void Viewport::setShowGrid(bool on)
{
    if (on == m_options.groundGrid)
        return;
    m_options.groundGrid = on;
    emit showGridChanged(on);
    requestFrame();
}

void Viewport::setTermExposure(double exposure)
{
    if (!(exposure > 0.0) || !std::isfinite(exposure) || float(exposure) == m_options.termExposure)
        return;
    m_options.termExposure = float(exposure);
    m_labels->refresh();
    emit termExposureChanged(exposure);
    requestFrame();
}

void Viewport::setGizmoMode(GizmoMode mode)
{
    if (mode == m_gizmoMode)
        return;
    m_gizmoMode = mode;
    emit gizmoModeChanged(mode);
    requestFrame();
}

int Viewport::transformHandleAt(const QPointF &pos) const
{
    const int object = m_document->selectedObject();
    if (!m_showGizmos || object < 0 || object >= int(m_document->scene().objects.size()) ||
        m_options.layout == ViewLayout::FourUp)
        return -1;  // hidden handles are not grabbed
    const ViewRect r = rects().front();
    const core::Camera camera = viewCamera();
    const core::Transform &t = m_document->scene().objects[size_t(object)].transform;
    return pickTransformHandle(camera, r, t, m_gizmoMode, handleLength(camera, t, r.height), pos,
                               kPickRadius);
}

std::optional<QPointF> Viewport::transformHandlePosition(int axis) const
{
    const int object = m_document->selectedObject();
    if (object < 0 || object >= int(m_document->scene().objects.size()) || axis < 0 || axis > 2)
        return std::nullopt;
    const ViewRect r = rects().front();
    const core::Camera camera = viewCamera();
    const core::Transform &t = m_document->scene().objects[size_t(object)].transform;
    const auto handles = transformHandles(t, m_gizmoMode, handleLength(camera, t, r.height));
    const auto &line = handles[size_t(axis)];
    const glm::dvec3 at = m_gizmoMode == GizmoMode::Rotate ? line[line.size() / 8] : line.back();
    const std::optional<glm::dvec2> p = projectToRect(camera, r, at);
    if (!p)
        return std::nullopt;
    return QPointF(p->x, p->y);
}

void Viewport::keyPressEvent(QKeyEvent *event)
{
    switch (event->key()) {
    case Qt::Key_W:
        setGizmoMode(GizmoMode::Move);
        return;
    case Qt::Key_E:
        setGizmoMode(GizmoMode::Rotate);
        return;
    case Qt::Key_R:
        setGizmoMode(GizmoMode::Scale);
        return;
    default:
        QWidget::keyPressEvent(event);
    }
}

void Viewport::resizeEvent(QResizeEvent *event)
{
    QWidget::resizeEvent(event);
    m_surface->widget()->setGeometry(rect());
    m_labels->refresh();
    requestFrame();
}

int Viewport::objectAt(const QPointF &pos) const
{
    const ViewRect r = rectAt(pos);
    const Probe hit = ui::probeAt(viewScene(), m_document->objectMeshes(), r, pos.x(), pos.y());
    return hit.valid ? hit.objectIndex : -1;
}

void Viewport::setViewLayout(ViewLayout layout)
{
    if (layout == m_options.layout)
        return;
    m_options.layout = layout;
    // A probe placed in one layout names a point seen through a rectangle that is gone.
    clearProbe();
    emit viewLayoutChanged(layout);
    m_labels->refresh();
    requestFrame();
}

void Viewport::setCompareMaterial(const core::Material &material)
{
    if (material == m_options.compareMaterial)
        return;
    m_options.compareMaterial = material;
    m_labels->refresh();
    reevaluateProbe();
    if (m_options.layout == ViewLayout::Compare)
        requestFrame();
}

void Viewport::setCompareSplit(double fraction)
{
    fraction = std::clamp(std::isfinite(fraction) ? fraction : 0.5, 0.02, 0.98);
    if (fraction == m_options.compareSplit)
        return;
    m_options.compareSplit = fraction;
    m_labels->refresh();
    if (m_options.layout == ViewLayout::Compare)
        requestFrame();
}

void Viewport::setProbeTool(bool on)
{
    if (on == m_probeTool)
        return;
    m_probeTool = on;
    setCursor(on ? Qt::CrossCursor : Qt::ArrowCursor);
    m_surface->setSurfaceCursor(cursor());
    emit probeToolChanged(on);
}

void Viewport::releaseGl()
{
    m_renderer.releaseResources();
}

void Viewport::syncMeshes()
{
    if (!m_meshesDirty)
        return;
    m_renderer.setObjectMeshes(m_document->meshSet());  // shared: no copy
    m_meshesDirty = false;
}

std::vector<ViewRect> Viewport::rects() const
{
    return viewRects(m_options.layout, width(), height(), m_options.termView);
}

ViewRect Viewport::rectAt(const QPointF &pos) const
{
    const std::vector<ViewRect> all = rects();
    for (const ViewRect &r : all)
        if (r.contains(pos.x(), pos.y()))
            return r;
    return all.front();
}

void Viewport::initializeGl()
{
    m_initAttempted = true;
    // GL objects go with the context: free them when it is about to be destroyed (the widget
    // may be reparented or closed), never in a destructor without a current context.
    disconnect(m_contextConnection);
    m_contextConnection = connect(m_surface->glContext(), &QOpenGLContext::aboutToBeDestroyed, this, [this] {
        m_surface->makeGlCurrent();
        releaseGl();
        m_surface->doneGlCurrent();
    });
    const Outcome<> initialized = m_renderer.initialize();
    m_glError = initialized.error();
    const bool ok = initialized.ok();
    // Baked programs compile on a context shared with this one; a ready one repaints the view.
    // Without it (no shared context) RenderOptions::Bake::Background compiles on this thread.
    if (ok)
        m_renderer.setBackgroundCompile([this] { requestFrame(); });
    m_meshesDirty = true;
    emit glInitialized(ok);
}

void Viewport::paintGl()
{
    if (m_exporting)
        return;  // an export's progress bar let Qt paint mid-export: the renderer is busy
    // The native host keeps its last frame (PartialUpdateBlit): a paint that nobody asked for
    // at an unchanged size is an expose, and the kept frame is shown again as it is.
    const QSize size = this->size();
    if (m_host == ViewportHost::Native && !m_frameWanted && size == m_lastFrameSize &&
        m_renderer.isInitialized() && m_paintCount > 0)
        return;
    m_frameWanted = false;
    m_lastFrameSize = size;
    ++m_paintCount;
    const double start = double(m_clock.nsecsElapsed()) / 1e6;
    if (m_lastFrameStart >= 0.0 && start - m_lastFrameStart <= kIdleGapMs) {
        m_frameIntervals.push_back(start - m_lastFrameStart);
        while (m_frameIntervals.size() > size_t(kStatFrames))
            m_frameIntervals.pop_front();
    }
    m_lastFrameStart = start;
    if (!m_renderer.isInitialized())
        return;
    syncMeshes();
    const qreal dpr = devicePixelRatioF();
    RenderOptions options = m_options;
    options.overlays = m_showGizmos;
    const bool settled =
        !m_bakeSettle.isActive() && m_drag == Drag::None && m_document->interactionKey().isEmpty();
    options.bake = settled ? RenderOptions::Bake::Background : RenderOptions::Bake::IfReady;
    // Finite lights: PCSS while anything moves; once the view is still, the passes over points
    // of each light accumulate over the next frames until the picture converges to the
    // contract's V (RenderOptions::SoftShadows::Progressive), then no frame is drawn until
    // something changes.
    options.softShadows =
        settled ? RenderOptions::SoftShadows::Progressive : RenderOptions::SoftShadows::Pcss;
    // The drag's cheaper soft shadow (docs/tradeoff.md, "The drag's soft shadow"): the PCSS
    // filter with fewer compares on maps of at most kDragShadowMapSize, which a moving light or
    // object redraws every frame. Its first frame redraws the maps anyway (the still view's
    // last pass drew them from a point of the light, not its centre). The settled picture is
    // the export's.
    options.dragShadows = !settled;
    if (!settled)
        options.shadowMapSize = std::min(options.shadowMapSize, kDragShadowMapSize);
    // And at a reduced resolution, the gizmos at the full one (docs/tradeoff.md, "The moving
    // view's resolution"); the first frame after a document change too (an undo).
    options.sceneDivisor = !settled && m_reducedWhileMoving ? movingDivisor(m_document->scene()) : 1;
    m_lastFrameDivisor = options.sceneDivisor;
    // The editing aids' lines only when they are shown (RenderOptions::overlays).
    const core::Scene &scene = viewScene();
    if (m_showGizmos && m_probe.valid) {
        // Arrows about 60 pixels long in the (first) view rectangle.
        const ViewRect r = rects().front();
        OverlayLines arrows;
        appendProbeArrows(m_probe, scene, probeFocusLight(m_probe, m_options.selectedLight),
                          core::worldPerPixel(scene.camera, m_probe.p, r.height, 60.0), arrows);
        options.overlayLines = std::move(arrows.vertices);
    }
    if (const int object = m_document->selectedObject(); m_showGizmos && object >= 0 &&
                                                         object < int(m_document->scene().objects.size()) &&
                                                         m_options.layout != ViewLayout::FourUp) {
        const ViewRect r = rects().front();
        const core::Transform &t = m_document->scene().objects[size_t(object)].transform;
        OverlayLines handles;
        appendTransformGizmo(t, m_gizmoMode, handleLength(scene.camera, t, r.height),
                             m_drag == Drag::Transform ? m_dragAxis : -1, handles);
        options.overlayLines.insert(options.overlayLines.end(), handles.vertices.begin(),
                                    handles.vertices.end());
    }
    QElapsedTimer timer;
    timer.start();
    if (!m_renderer.render(scene, int(std::lround(width() * dpr)),
                           int(std::lround(height() * dpr)), options))
        m_glError = m_renderer.lastError();
    // glFinish so the figure is the frame's cost, not the time to queue commands.
    m_surface->glContext()->functions()->glFinish();
    // The still view's next passes; none once they are all in, and none after a moving frame
    // (the passes it left pending start again when the view is still).
    if (options.softShadows == RenderOptions::SoftShadows::Progressive && m_renderer.progressivePending())
        requestFrame();
    const double ms = double(timer.nsecsElapsed()) / 1e6;
    reportStartupOnce();  // PHONG_MEASURE_STARTUP (ui/widgets/startupmeasure.h)
    m_frameTimes.push_back(ms);
    while (m_frameTimes.size() > size_t(kStatFrames))
        m_frameTimes.pop_front();
    emit frameRendered(ms);
    if (m_statsTimer.isActive()) {
        m_statsPending = true;
    } else {
        emit statsChanged();
        m_statsTimer.start();
    }
}

double Viewport::meanFrameMs() const
{
    if (m_frameTimes.empty())
        return 0.0;
    double sum = 0.0;
    for (double t : m_frameTimes)
        sum += t;
    return sum / double(m_frameTimes.size());
}

double Viewport::frameIntervalMs() const
{
    if (m_frameIntervals.empty())
        return 0.0;
    std::vector<double> v(m_frameIntervals.begin(), m_frameIntervals.end());
    std::sort(v.begin(), v.end());
    const size_t n = v.size();
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

double Viewport::framesPerSecond() const
{
    const double ms = frameIntervalMs();
    return ms > 0.0 ? 1000.0 / ms : 0.0;
}

Outcome<core::Image> Viewport::renderToImage(int width, int height, int samples,
                                             const std::function<void(int, int)> &progress,
                                             GlRenderer::ImageValues values)
{
    if (!m_renderer.isInitialized())
        return Failure {m_glError.isEmpty() ? QStringLiteral("OpenGL is not initialized") : m_glError};
    m_surface->makeGlCurrent();
    syncMeshes();
    RenderOptions options = m_options;
    options.overlays = false;  // exports show the scene, never the editing aids
    options.groundGrid = false;
    // The progress bar may let Qt paint; the viewport then draws nothing (m_exporting) and the
    // context is made current again for the export's next pass.
    if (progress)
        m_renderer.setExportProgress([this, &progress](int done, int total) {
            progress(done, total);
            m_surface->makeGlCurrent();
        });
    m_exporting = true;
    core::Image image = m_renderer.renderToImage(m_document->scene(), width, height, samples, options, values);
    m_exporting = false;
    m_renderer.setExportProgress({});
    m_surface->doneGlCurrent();
    if (image.empty())
        return Failure {m_renderer.lastError()};
    return image;
}

// ---- probe ------------------------------------------------------------------------------

bool Viewport::probeAt(const QPointF &pos)
{
    const ViewRect r = rectAt(pos);
    const core::Scene &scene = viewScene();
    core::CpuRenderOptions o;
    o.width = std::max(r.width, 1);
    o.height = std::max(r.height, 1);
    o.meshes = &m_document->objectMeshes();
    const glm::dvec2 ndc = rectNdc(r, pos.x(), pos.y());
    const core::RayHit hit = core::castRay(scene, o, ndc.x, ndc.y);
    if (!hit.hit || hit.objectIndex < 0 || size_t(hit.objectIndex) >= scene.objects.size()) {
        clearProbe();
        return false;
    }
    // Kept: the point and the normal before face-forwarding, to re-evaluate after edits.
    m_probeNormal = hit.n;
    m_probeOnCompareSide =
        m_options.layout == ViewLayout::Compare && pos.x() >= compareSplitX(m_options, width());
    m_probe.valid = true;
    m_probe.objectIndex = hit.objectIndex;
    m_probe.p = hit.p;
    m_probe.textured = hit.hasUv;  // CONTRACT §6: the point's (u, v) for its maps
    m_probe.uv = hit.uv;
    reevaluateProbe();
    requestFrame();
    return true;
}

void Viewport::clearProbe()
{
    if (!m_probe.valid)
        return;
    m_probe = {};
    emit probeChanged();
    requestFrame();
}

void Viewport::reevaluateProbe()
{
    if (!m_probe.valid)
        return;
    const core::Scene &scene = viewScene();
    const int object = m_probe.objectIndex;
    if (object < 0 || size_t(object) >= scene.objects.size()) {
        clearProbe();
        return;
    }
    const bool compare =
        m_probeOnCompareSide && m_options.layout == ViewLayout::Compare && object == m_options.compareObject;
    const glm::dvec2 uv = m_probe.uv;  // CONTRACT §6: the point keeps its coordinates
    m_probe = evaluateMappedProbe(scene, m_document->objectMeshes(), object,
                                  compare ? m_options.compareMaterial : scene.objects[size_t(object)].material,
                                  m_probe.p, m_probeNormal, m_probe.textured ? &uv : nullptr);
    emit probeChanged();
}

// ---- gizmos -----------------------------------------------------------------------------

std::optional<QPointF> Viewport::gizmoPosition(int index, const QPointF &near) const
{
    const core::Scene &scene = viewScene();
    const std::optional<glm::dvec3> anchor =
        gizmoAnchor(scene, core::sceneSphere(scene, m_document->objectMeshes()), index);
    if (!anchor)
        return std::nullopt;
    const std::optional<glm::dvec2> p = projectToRect(scene.camera, rectAt(near), *anchor);
    if (!p)
        return std::nullopt;
    return QPointF(p->x, p->y);
}

int Viewport::gizmoAt(const QPointF &pos) const
{
    if (!m_showGizmos)
        return -1;  // hidden gizmos are not grabbed
    int best = -1;
    double bestDistance = kPickRadius;
    for (size_t i = 0; i < m_document->scene().lights.size(); ++i) {
        const std::optional<QPointF> p = gizmoPosition(int(i), pos);
        if (!p)
            continue;
        const double d = std::hypot(p->x() - pos.x(), p->y() - pos.y());
        if (d <= bestDistance) {
            bestDistance = d;
            best = int(i);
        }
    }
    return best;
}

void Viewport::dragGizmoTo(const QPointF &pos)
{
    const core::Scene &scene = viewScene();
    if (m_dragLight < 0 || size_t(m_dragLight) >= scene.lights.size())
        return;
    const core::Light &light = scene.lights[size_t(m_dragLight)];
    const std::optional<glm::dvec3> anchor = gizmoAnchor(scene, m_dragBounds, m_dragLight);
    if (!anchor)
        return;
    // The plane through the gizmo parallel to the view plane; keep the grab offset.
    const std::optional<glm::dvec3> hit =
        intersectViewPlane(scene.camera, *anchor, cameraRay(scene.camera, m_dragRect, pos.x(), pos.y()));
    if (!hit)
        return;
    m_document->setLight(m_dragLight, moveGizmo(light, m_dragBounds, *hit + m_grabOffset),
                         QStringLiteral("gizmo:%1").arg(m_dragLight));
}

bool Viewport::bakedAndSettled() const
{
    return m_renderer.pendingBackgroundCompiles() == 0 && m_renderer.lastDraws() > 0 &&
           m_renderer.lastBakedDraws() == m_renderer.lastDraws() && !m_bakeSettle.isActive();
}

void Viewport::endDrag()
{
    if (m_drag != Drag::None && m_dragged)
        m_bakeSettle.start();  // the bake is asked for once the drag has settled
    if (m_drag == Drag::Gizmo || m_drag == Drag::Transform)
        m_document->endInteraction();
    if (m_drag == Drag::Transform)
        requestFrame();
    if (m_drag == Drag::Split)
        unsetCursor();
    m_dragObject = -1;
    m_dragAxis = -1;
    m_drag = Drag::None;
    m_dragLight = -1;
}

// ---- mouse ------------------------------------------------------------------------------

void Viewport::mousePressEvent(QMouseEvent *event)
{
    if (m_drag != Drag::None)
        return;  // one drag at a time; a second button changes nothing
    const QPointF pos = event->position();
    m_lastPos = pos.toPoint();
    if (event->button() == Qt::MiddleButton ||
        (event->button() == Qt::LeftButton && (event->modifiers() & Qt::ShiftModifier))) {
        m_drag = Drag::Pan;
        return;
    }
    if (event->button() != Qt::LeftButton)
        return;
    if (m_options.layout == ViewLayout::Compare &&
        std::abs(pos.x() - compareSplitX(m_options, width())) <= kSplitGrab) {
        m_drag = Drag::Split;  // the A/B split line: drag it sideways
        setCursor(Qt::SplitHCursor);
        return;
    }
    if (const int axis = transformHandleAt(pos); axis >= 0 && !(event->modifiers() & Qt::ControlModifier)) {
        // The selected object's handle: one drag, one undo step.
        m_dragObject = m_document->selectedObject();
        m_dragAxis = axis;
        m_dragRect = rects().front();
        m_dragStart = m_document->scene().objects[size_t(m_dragObject)].transform;
        m_dragFrom = pos;
        m_dragLength = handleLength(viewCamera(), m_dragStart, m_dragRect.height);
        m_document->beginInteraction(QStringLiteral("transform:%1").arg(m_dragObject));
        m_drag = Drag::Transform;
        requestFrame();
        return;
    }
    const int light = gizmoAt(pos);
    if (light >= 0) {
        const core::Scene &scene = viewScene();
        m_dragLight = light;
        m_dragRect = rectAt(pos);
        m_dragBounds = core::sceneSphere(scene, m_document->objectMeshes());
        const glm::dvec3 anchor = *gizmoAnchor(scene, m_dragBounds, light);
        const std::optional<glm::dvec3> grab =
            intersectViewPlane(scene.camera, anchor, cameraRay(scene.camera, m_dragRect, pos.x(), pos.y()));
        m_grabOffset = grab ? anchor - *grab : glm::dvec3(0.0);
        m_document->setSelectedLight(light);
        // One drag, one undo step.
        m_document->beginInteraction(QStringLiteral("gizmo:%1").arg(light));
        m_drag = Drag::Gizmo;
        return;
    }
    if (m_probeTool || (event->modifiers() & Qt::ControlModifier)) {
        probeAt(pos);
        m_drag = Drag::Probe;  // dragging slides the probe over the surface
        return;
    }
    m_drag = Drag::Orbit;
    m_pressPos = pos;
    m_dragged = false;
}

void Viewport::mouseMoveEvent(QMouseEvent *event)
{
    const QPointF posF = event->position();
    const QPoint pos = posF.toPoint();
    const QPoint delta = pos - m_lastPos;
    m_lastPos = pos;
    switch (m_drag) {
    case Drag::None:
        return;
    case Drag::Gizmo:
        dragGizmoTo(posF);
        return;
    case Drag::Probe:
        probeAt(posF);
        return;
    case Drag::Split:
        setCompareSplit(posF.x() / std::max(width(), 1));
        return;
    case Drag::Transform: {
        if (m_dragObject < 0 || m_dragObject >= int(m_document->scene().objects.size()))
            return;
        core::Object o = m_document->scene().objects[size_t(m_dragObject)];
        o.transform =
            dragTransform(viewCamera(), m_dragRect, m_dragStart, m_gizmoMode, m_dragAxis,
                          m_dragLength, m_dragFrom, posF, event->modifiers() & Qt::ShiftModifier);
        m_document->setObject(m_dragObject, o, QStringLiteral("transform:%1").arg(m_dragObject));
        return;
    }
    case Drag::Pan: {
        // The target's plane follows the cursor: world units per pixel at the target's depth.
        const core::Camera &c = m_document->scene().camera;
        const double perPixel = core::worldPerPixel(c, c.target, rectAt(posF).height, 1.0);
        m_document->setCamera(core::panCamera(c, -delta.x() * perPixel, delta.y() * perPixel));
        return;
    }
    case Drag::Orbit: {
        // A press that has not moved a few pixels yet may still be a click (select).
        if (!m_dragged && (posF - m_pressPos).manhattanLength() < kClickSlop)
            return;
        m_dragged = true;
        // Half a turn per viewport width.
        const double radiansPerPixel = M_PI / std::max(width(), 1);
        m_document->setCamera(core::orbitCamera(m_document->scene().camera, -delta.x() * radiansPerPixel,
                                                -delta.y() * radiansPerPixel));
        return;
    }
    }
}

void Viewport::mouseReleaseEvent(QMouseEvent *event)
{
    const bool panButton = event->button() == Qt::MiddleButton || event->button() == Qt::LeftButton;
    if (m_drag == Drag::Orbit && event->button() == Qt::LeftButton && !m_dragged) {
        // A click, not a drag: select what is under it (nothing there keeps the selection).
        const int object = objectAt(event->position());
        if (object >= 0)
            m_document->setSelectedObject(object);
    }
    if (m_drag != Drag::None && panButton)
        endDrag();
}

void Viewport::wheelEvent(QWheelEvent *event)
{
    // One notch (120) moves the eye 10 % closer; the inverse factor moves it back exactly.
    const double notches = event->angleDelta().y() / 120.0;
    if (notches != 0.0)
        m_document->setCamera(core::zoomCamera(m_document->scene().camera, std::pow(0.9, notches)));
    event->accept();
}

}  // namespace ui
