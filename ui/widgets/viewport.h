#pragma once
// The editor's 3D view: a thin GL surface that forwards to GlRenderer (which owns every GL
// object), and one set of input handling that turns mouse input into edits on the Document:
// left drag orbits, middle drag (or Shift + left drag) pans, the wheel zooms, a left press on a
// light gizmo drags that light, Ctrl + left click (or any left click with the probe tool on)
// places the probe. It redraws only when the document, the selection or a view setting
// changes, or the widget resizes; there is no redraw loop.
//
// The surface is a QOpenGLWidget (ViewportHost::Widget, the default), or a QOpenGLWindow in
// QWidget::createWindowContainer (ViewportHost::Native, `phong-editor --viewport native`):
// with a QOpenGLWidget Qt composes the whole top-level window through OpenGL at every frame,
// which on a software rasteriser costs more than the drawing (docs/performance.md, "The
// editor's real frame"). Both hosts call the same initializeGl/paintGl and hand their input
// events to the same handlers of this widget.
#include "ui/base/outcome.h"
#include "ui/gl/glrenderer.h"
#include "ui/gl/transformgizmo.h"
#include "ui/widgets/probe.h"

#include <QElapsedTimer>
#include <QImage>
#include <QPoint>
#include <QTimer>
#include <QWidget>

#include <deque>
#include <functional>
#include <optional>

class QWindow;

namespace ui {

class Document;
class ViewLabels;
class ViewSurface;

/// What the viewport draws into (see the top of this file).
enum class ViewportHost { Widget, Native };
/// "widget" / "native", and back (nullopt for anything else).
QString viewportHostName(ViewportHost host);
std::optional<ViewportHost> viewportHostFromName(const QString &name);
/// The name of the OpenGL renderer when it is a software rasteriser (llvmpipe, softpipe,
/// swrast), else empty. Probed once on an offscreen context; needs a QGuiApplication.
QString softwareOpenGlRenderer();
/// Native on a software rasteriser, where QOpenGLWidget's composition of the whole window
/// costs about as much as the frame (docs/performance.md), else Widget.
ViewportHost defaultViewportHost();
/// The View menu's preference (editorSettings() "view/viewport"), defaultViewportHost() when
/// unset; the editor reads it at start unless `--viewport` is given.
ViewportHost savedViewportHost();
void saveViewportHost(ViewportHost host);
/// View → Reduced Resolution While Moving (Viewport::setReducedWhileMoving): on by default on a
/// software rasteriser, where a frame costs in proportion to its pixels, off with a hardware
/// driver. The preference is editorSettings() "view/reducedWhileMoving", the default when unset.
bool defaultReducedWhileMoving();
bool savedReducedWhileMoving();
void saveReducedWhileMoving(bool on);

class Viewport : public QWidget
{
    Q_OBJECT
public:
    explicit Viewport(Document *document, QWidget *parent = nullptr,
                      ViewportHost host = ViewportHost::Widget);
    ~Viewport() override;

    ViewportHost host() const { return m_host; }
    /// The widget the surface lives in (the QOpenGLWidget, or the native window's container).
    QWidget *surfaceWidget() const;
    /// The QWindow pointer input for the view arrives at, and `local` (viewport coordinates)
    /// in it: the native host's QOpenGLWindow, else the nearest native ancestor's window.
    QWindow *inputWindow(QPointF local, QPointF &inWindow) const;
    /// Schedules one frame (the surface's update()); QWidget::update() would repaint nothing.
    void requestFrame();
    /// The last frame as shown, read back from the surface's framebuffer.
    QImage grabFramebuffer();

    /// The format every GL surface of the project asks for: OpenGL 3.3 core, 24-bit depth,
    /// no multisampling in the interactive view (llvmpipe pays per sample).
    static QSurfaceFormat requestedFormat();

    /// Renders the document's scene offscreen at width×height with `samples`× MSAA through
    /// GlRenderer::renderToImage (the export path): the current term view and layout (four-up,
    /// A/B compare), never the overlays (gizmos, probe): the image, or why there is none.
    /// `progress`, when given, hears (passes done, passes in all) of a soft-shadow export's
    /// accumulation; it must not draw with the viewport. `values`: encoded 8-bit-ready pixels,
    /// or the linear unclamped means (an .exr or .pfm export).
    Outcome<core::Image> renderToImage(int width, int height, int samples,
                                       const std::function<void(int, int)> &progress = {},
                                       GlRenderer::ImageValues values = GlRenderer::ImageValues::Encoded);
    /// True once initializeGL succeeded; glError() says why not otherwise.
    bool glReady() const { return m_renderer.isInitialized(); }
    bool glInitializeAttempted() const { return m_initAttempted; }
    QString glError() const { return m_glError; }
    QString glRendererName() const { return m_renderer.rendererName(); }
    /// The renderer, read-only: its counters and last compile (for the status bar and tests).
    const GlRenderer &renderer() const { return m_renderer; }
    core::TermView termView() const { return m_options.termView; }
    void setTermView(core::TermView view);

    // ---- view modes (view state, not in the document or the file) ------------------------
    ViewLayout viewLayout() const { return m_options.layout; }
    void setViewLayout(ViewLayout layout);
    /// The material the selected object wears on the right half of the A/B compare view
    /// (default: the library's "chrome", a metal against the default scene's red plastic).
    const core::Material &compareMaterial() const { return m_options.compareMaterial; }
    void setCompareMaterial(const core::Material &material);
    /// The A/B split's place as a fraction of the width (0.5 by default; dragging the line in
    /// the viewport moves it; kept within [0.02, 0.98]). A view option: not saved, not undone.
    double compareSplit() const { return m_options.compareSplit; }
    void setCompareSplit(double fraction);
    /// The term views' exposure (RenderOptions::termExposure), > 0; default 1.
    double termExposure() const { return m_options.termExposure; }
    void setTermExposure(double exposure);
    /// The editing aids drawn over the picture (light gizmos and spot cones, the selected
    /// object's handles, the probe's arrows; RenderOptions::overlays). On by default; off, the
    /// still view is the export's picture (tests/gl/liveview_test.cpp).
    bool showGizmos() const { return m_showGizmos; }
    void setShowGizmos(bool on);
    /// View → Orthographic (keypad 5): the view drawn, picked and dragged through
    /// core::orthographicStandIn of the document's camera, a parallel projection of the plane
    /// through the target as the perspective view frames it. A view option like the layout: the
    /// scene file, the undo history and exports keep the perspective camera (CONTRACT §2 has
    /// no other). The gestures still move the document's camera.
    bool orthographic() const { return m_orthographic; }
    void setOrthographic(bool on);
    /// The scene as the view draws it: the document's, with the orthographic stand-in camera
    /// when orthographic() (a copy made per call then).
    const core::Scene &viewScene() const;
    /// viewScene()'s camera, without copying the scene.
    core::Camera viewCamera() const;
    /// The ground grid under the scene (RenderOptions::groundGrid, View → Ground Grid): off by
    /// default, hidden behind the objects, never in exports. A view option: not saved, not undone.
    bool showGrid() const { return m_options.groundGrid; }
    void setShowGrid(bool on);
    /// While anything moves (the frames that draw the drag's soft shadow), the shadow maps are
    /// drawn this many texels a side at most, then at RenderOptions::shadowMapSize once the
    /// edit settles: cheaper to redraw as a light or an object moves, and PCSS on them is no
    /// farther from the settled picture (docs/tradeoff.md, "The drag's soft shadow").
    static constexpr int kDragShadowMapSize = 512;
    /// While anything moves (as kDragShadowMapSize) and reducedWhileMoving(), the scene is drawn
    /// at 1/movingDivisor(scene) of the width and height and stretched over the view, the gizmos
    /// at the full size on top (RenderOptions::sceneDivisor); the still view is drawn at the full
    /// size, the export's picture (docs/tradeoff.md, "The moving view's resolution"). Off by
    /// default here; the window applies the saved preference (savedReducedWhileMoving).
    static constexpr int kMovingDivisor = 2;
    /// The divisor with two soft-shadowed lights or more: each evaluates its PCSS per pixel, so
    /// the moving frame is drawn at a third of each side (a ninth of the pixels, not a quarter).
    static constexpr int kMovingDivisorSoftLights = 3;
    /// kMovingDivisorSoftLights when at least two enabled lights cast soft shadows (shadows on,
    /// core::hasSoftShadows), else kMovingDivisor.
    static int movingDivisor(const core::Scene &scene);
    bool reducedWhileMoving() const { return m_reducedWhileMoving; }
    void setReducedWhileMoving(bool on);
    /// Whether the last frame drew its scene at the reduced size (for the status bar).
    bool lastFrameReduced() const { return m_lastFrameDivisor > 1; }
    /// The last frame's divisor: 1 at the full size, else movingDivisor() of its scene.
    int lastFrameDivisor() const { return m_lastFrameDivisor; }
    /// The labels drawn over the picture (four-up quadrants, A/B halves, term view).
    ViewLabels *labels() const { return m_labels; }

    // ---- selection -----------------------------------------------------------------------
    /// The object seen at widget position `pos` (the exact renderer's ray cast), −1 for none.
    /// A left click that does not drag selects it (or the light whose gizmo is under it).
    int objectAt(const QPointF &pos) const;

    // ---- probe ---------------------------------------------------------------------------
    /// With the tool on, a plain left click probes; off, Ctrl + left click does.
    bool probeTool() const { return m_probeTool; }
    void setProbeTool(bool on);
    /// The current probe (valid = false when none). Re-evaluated after every document change
    /// at the same surface point and normal (lights, material and eye as they are now).
    const Probe &probe() const { return m_probe; }
    /// Probes the surface under widget position `pos` (what a Ctrl + click does); false and
    /// no probe when nothing is hit.
    bool probeAt(const QPointF &pos);
    void clearProbe();

    // ---- gizmos --------------------------------------------------------------------------
    /// Widget position of light `index`'s gizmo in the view rectangle containing `near`
    /// (default: the first one); nullopt for ambient lights or when behind the eye.
    std::optional<QPointF> gizmoPosition(int index, const QPointF &near = QPointF(0, 0)) const;
    /// The light whose gizmo is within kPickRadius pixels of `pos` (nearest), −1 when none.
    int gizmoAt(const QPointF &pos) const;
    static constexpr double kPickRadius = 10.0;
    /// A left press that moves less than this (Manhattan pixels) before release is a click.
    static constexpr int kClickSlop = 4;

    // ---- the selected object's move / rotate / scale handles (ui/transformgizmo.h) ---------
    GizmoMode gizmoMode() const { return m_gizmoMode; }
    /// W move, E rotate, R scale (keys on the viewport, View → Transform).
    void setGizmoMode(GizmoMode mode);
    /// The axis (0 x, 1 y, 2 z) of the selected object's handle within kPickRadius of `pos`,
    /// −1 when none (or no object, or the four-up layout, which draws no handles).
    int transformHandleAt(const QPointF &pos) const;
    /// Where handle `axis`'s far end (move, scale) or a point of its ring (rotate) is drawn.
    std::optional<QPointF> transformHandlePosition(int axis) const;

    // ---- statistics ----------------------------------------------------------------------
    /// paintGL calls so far (a still scene adds none).
    int paintCount() const { return m_paintCount; }
    /// Mean draw time over the last kStatFrames frames (ms, GlRenderer::render + glFinish); 0
    /// before any. Not the frame rate: Qt composes the window and swaps after it.
    double meanFrameMs() const;
    /// The last frame's draw time (ms), as meanFrameMs.
    double lastFrameMs() const { return m_frameTimes.empty() ? 0.0 : m_frameTimes.back(); }
    /// Median interval between the starts of consecutive frames while the view redraws
    /// continuously (intervals above kIdleGapMs are pauses, not frames), over the last
    /// kStatFrames intervals: the real frame interval, composition and swap included. 0 before two.
    double frameIntervalMs() const;
    /// 1000 / frameIntervalMs(): the frames per second the view really shows (0 before two).
    double framesPerSecond() const;
    static constexpr int kStatFrames = 30;
    static constexpr double kIdleGapMs = 500.0;
    /// statsChanged() is emitted at most this often (the status text at about 4 Hz: setting a
    /// label every frame made Qt compose the window again, about 3 ms a frame).
    static constexpr int kStatsIntervalMs = 250;
    /// Baked constants (RenderOptions::Bake): the view draws with the program that has the
    /// scene's lights and materials as GLSL const once an edit has settled — no slider or
    /// gizmo held, no viewport drag, no document change for kBakeSettleMs. That program is
    /// compiled in the background (GlRenderer::setBackgroundCompile) and taken into use on the
    /// next frame after it is ready; until then, and while a value is being dragged, the
    /// uniform program draws (a camera orbit keeps the baked one: the camera is not baked).
    static constexpr int kBakeSettleMs = 250;
    /// True when the last frame was drawn with baked programs only and no compile is pending.
    bool bakedAndSettled() const;

    QSize sizeHint() const override { return {800, 600}; }
    QSize minimumSizeHint() const override { return {64, 48}; }

signals:
    /// The surface's swap returned (QOpenGLWidget::frameSwapped, which follows every
    /// composition of the window; QOpenGLWindow::frameSwapped, which follows our frames only).
    void frameSwapped();
    /// After each paint: the time GlRenderer::render took, glFinish included (ms).
    void frameRendered(double milliseconds);
    /// The frame statistics changed; at most once per kStatsIntervalMs (the last frame of a
    /// burst is reported when the interval ends). For status text.
    void statsChanged();
    /// initializeGL finished; ok false when no usable 3.3 context.
    void glInitialized(bool ok);
    /// The probe was placed, moved, re-evaluated or cleared.
    void probeChanged();
    void viewLayoutChanged(ViewLayout layout);
    void termExposureChanged(double exposure);
    void termViewChanged(core::TermView view);
    void gizmoModeChanged(GizmoMode mode);
    void probeToolChanged(bool on);
    void showGizmosChanged(bool on);
    void showGridChanged(bool on);
    void orthographicChanged(bool on);
    void reducedWhileMovingChanged(bool on);

protected:
    void resizeEvent(QResizeEvent *event) override;
    void mousePressEvent(QMouseEvent *event) override;
    void mouseMoveEvent(QMouseEvent *event) override;
    void mouseReleaseEvent(QMouseEvent *event) override;
    void wheelEvent(QWheelEvent *event) override;
    void keyPressEvent(QKeyEvent *event) override;

private:
    enum class Drag { None, Orbit, Pan, Gizmo, Probe, Transform, Split };
    /// Pixels either side of the A/B split line that grab it.
    static constexpr int kSplitGrab = 5;
    friend class WidgetSurface;
    friend class NativeSurface;

    /// Called by the surface with its context current.
    void initializeGl();
    void paintGl();
    void releaseGl();
    void syncMeshes();
    std::vector<ViewRect> rects() const;
    /// The rectangle holding `pos` (the first one if none does).
    ViewRect rectAt(const QPointF &pos) const;
    void reevaluateProbe();
    void dragGizmoTo(const QPointF &pos);
    void endDrag();

    Document *m_document;
    ViewportHost m_host;
    ViewSurface *m_surface = nullptr;
    ViewLabels *m_labels = nullptr;
    GlRenderer m_renderer;
    RenderOptions m_options;
    bool m_exporting = false;  // inside renderToImage
    bool m_initAttempted = false;
    bool m_meshesDirty = true;
    QString m_glError;
    Drag m_drag = Drag::None;
    QPoint m_lastPos;
    QPointF m_pressPos;      ///< where the left button went down (a click selects)
    bool m_dragged = false;  ///< the press moved more than a few pixels
    QMetaObject::Connection m_contextConnection;
    // Gizmo drag: the light, its rectangle, and anchor − grab point (no jump on the first move).
    int m_dragLight = -1;
    ViewRect m_dragRect;
    glm::dvec3 m_grabOffset {0.0};
    core::SceneSphere m_dragBounds;
    // Probe: where it was placed (surface point and raw normal), and on which compare side.
    bool m_probeTool = false;
    bool m_showGizmos = true;
    bool m_orthographic = false;
    bool m_reducedWhileMoving = false;
    int m_lastFrameDivisor = 1;
    mutable core::Scene m_viewScene;  ///< viewScene()'s copy when orthographic
    Probe m_probe;
    glm::dvec3 m_probeNormal {0.0};
    bool m_probeOnCompareSide = false;
    // Transform drag: the object, its axis, its transform and the cursor at the press.
    GizmoMode m_gizmoMode = GizmoMode::Move;
    int m_dragObject = -1;
    int m_dragAxis = -1;
    core::Transform m_dragStart;
    QPointF m_dragFrom;
    double m_dragLength = 1.0;
    int m_paintCount = 0;
    bool m_frameWanted = true;  ///< requestFrame() since the last frame (the native host skips exposes)
    QSize m_lastFrameSize;
    std::deque<double> m_frameTimes;
    std::deque<double> m_frameIntervals;
    QElapsedTimer m_clock;
    double m_lastFrameStart = -1.0;
    QTimer m_statsTimer;
    bool m_statsPending = false;
    QTimer m_bakeSettle;  ///< runs for kBakeSettleMs after each document change
};

}  // namespace ui
