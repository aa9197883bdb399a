#pragma once
// The "Global" view (CONTRACT §5): the document's current view path-traced progressively on a
// worker thread (core::PathTracer), beside the local model of the same view (core::renderCpu)
// with a draggable split line — the lecture's comparison of the local and the global model on
// the user's own scene. The picture has the aspect of the view it follows (the viewport:
// followView), letterboxed, so both show the same camera; each half is labelled in it. The
// status (statusText: paths per pixel, time, paths/s, noise and the time left to the target)
// is text beside the picture, never over it. Stops at a target sample count or noise; any edit
// cancels the running pass and restarts at once.
#include "core/model/image.h"
#include "core/model/meshset.h"
#include "core/model/scene.h"
#include "ui/base/outcome.h"

#include <QElapsedTimer>
#include <QImage>
#include <QThreadPool>
#include <QWidget>

#include <atomic>
#include <memory>
#include <mutex>
#include <vector>

namespace ui {

class Document;
struct ExportSettings;

class GlobalView : public QWidget
{
    Q_OBJECT
public:
    explicit GlobalView(Document *document, QWidget *parent = nullptr);
    ~GlobalView() override;

    /// Runs the path tracer while active (the dock is shown); stops and frees it otherwise.
    void setActive(bool active);
    bool isActive() const { return m_active; }

    /// Renders at the aspect of `view` (the viewport), following its resizes, so the picture
    /// frames what the viewport frames.
    void followView(QWidget *view);
    /// The rectangle the picture is drawn in (the widget, letterboxed to the followed aspect).
    QRect pictureRect() const;
    /// The size the path tracer renders at (half the picture's device pixels, at most 640 wide).
    QSize renderSize() const;
    /// Paths per pixel of the target, the time so far, paths/s, noise, and the time left to the
    /// target (estimated from the passes so far, noise falling as 1/√N).
    QString statusText() const;

    /// Where the split line is, as a fraction of the width: local to its left, global to its right.
    double split() const { return m_split; }
    void setSplit(double fraction);

    /// The largest sample-count target (core's --samples limit for paths).
    static constexpr int kMaxTargetSamples = 65536;
    int targetSamples() const { return m_targetSamples; }
    void setTargetSamples(int samples);
    /// Stop when the noise estimate falls to this or below, after at least 4 passes (0: only the
    /// sample count stops it). On screen: ui::GlobalTargets, beside the sample-count target.
    double targetNoise() const { return m_targetNoise; }
    void setTargetNoise(double noise);
    /// The noise estimate of the image shown (core::PathTraceStats::noise; 0 before 2 passes).
    double noise() const;

    /// Paths per pixel accumulated in the image shown (0 while none).
    int passes() const;
    /// How many renders were started (each edit while active starts one).
    int restarts() const { return m_restarts; }
    /// Whether the render reached its target (sample count or noise) for the current scene.
    bool converged() const;
    /// The global image shown (clamped, encoded; empty before the first pass).
    QImage globalImage() const;
    /// Waits (for tests and export) until the render is converged or `ms` passed; true if converged.
    bool waitConverged(int ms);

    /// The global export at the view's targets (paths per pixel, noise): ui::exportGlobalImage
    /// with them — the document's view path traced at the export size on a worker thread, a
    /// progress dialog with Cancel over `parent` — and writes that converged global image.
    /// A failure when cancelled or the file cannot be written (nothing is written then).
    Outcome<> exportConverged(const ExportSettings &settings, QWidget *parent) const;

    QSize sizeHint() const override { return {480, 360}; }

signals:
    /// After every pass and when a render restarts (the status text changed).
    void progressed();

protected:
    void paintEvent(QPaintEvent *) override;
    void resizeEvent(QResizeEvent *) override;
    void mousePressEvent(QMouseEvent *) override;
    void mouseMoveEvent(QMouseEvent *) override;
    bool eventFilter(QObject *watched, QEvent *event) override;

private:
    void restart();
    void stop();
    /// One render on a worker of m_pool: its own cancel flag, and whether it has returned.
    struct Run
    {
        std::shared_ptr<std::atomic<bool>> cancel;
        std::shared_ptr<std::atomic<bool>> finished;
    };
    void work(core::Scene scene, core::MeshSet meshes, int width, int height, int target, double targetNoise,
              std::shared_ptr<std::atomic<bool>> cancel, std::shared_ptr<std::atomic<bool>> finished,
              unsigned generation);
    void forgetFinishedRuns();

    Document *m_document;
    bool m_active = false;
    double m_split = 0.5;
    int m_targetSamples = 256;
    double m_targetNoise = 0.0;
    QWidget *m_followed = nullptr;
    double m_aspect = 0.0;  // of the followed view; 0: the widget's own

    // An edit cancels the current run and starts a new one at once, without waiting for the old
    // one (its local image, core::renderCpu, cannot stop midway): cancelled runs finish on their
    // own on m_pool, and stop() (the destructor too) waits for them all.
    std::vector<Run> m_runs;
    QThreadPool m_pool;
    mutable std::mutex m_mutex;  // guards the fields below, written by the current run
    QImage m_local, m_global;
    int m_passes = 0;
    double m_pathsPerSecond = 0.0;
    double m_seconds = 0.0;  // the current run's path tracing so far
    double m_noise = 0.0;
    long long m_nonFinite = 0;
    bool m_converged = false;
    int m_restarts = 0;
    unsigned m_generation = 0;  // the current run's; older runs' results are dropped
};

}  // namespace ui
