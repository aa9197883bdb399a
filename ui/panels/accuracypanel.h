#pragma once
// The Accuracy dock: how far the viewport's GL image is from the exact CPU renderer, live.
// A measurement grabs the current GL frame (Viewport::renderToImage, the export path, at the
// viewport's size, 1 sample like the view) and renders the exact references of the same scene
// on a worker thread (core::renderCpu, double: point-sampled at 1 spp and, optionally, area-
// averaged at 64 stratified spp), then shows core::compareImages (8-bit) of the GL frame against
// each: RMSE, PSNR, max error, fractions over 1/255 and 2/255, all / interior / silhouette.
// The viewport never waits: the worker runs on its own thread with a cancel flag checked
// between stages (renderCpu itself cannot be interrupted, so progress is per stage and a
// cancelled stage finishes in the background, its result dropped); a newer request cancels
// the older. Document changes re-measure after a debounce. A chart (QtCharts, log-log)
// shows error over frame time for a trade-off sweep — a tradeoff.json of `phong-bench tradeoff`
// or a built-in sweep over segments × interpolation — with its Pareto front and the current
// configuration highlighted.
#include "core/analysis/metrics.h"
#include "core/model/image.h"
#include "core/model/scene.h"
#include "ui/base/outcome.h"

#include <QString>
#include <QThreadPool>
#include <QWidget>

#include <atomic>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

class QCheckBox;
class QComboBox;
class QLabel;
class QProgressBar;
class QPushButton;
class QTimer;

namespace ui {

class Document;
class GlRenderer;
class OffscreenContext;
class Viewport;

class AccuracyPanel : public QWidget
{
    Q_OBJECT
public:
    AccuracyPanel(Document *document, Viewport *viewport, QWidget *parent = nullptr);
    /// Cancels every running reference and joins its thread (waits for the current stage).
    ~AccuracyPanel() override;

    /// Starts a measurement of the current view now (cancels any older one).
    void measureNow();
    /// Cancels the running measurement; its results are dropped.
    void cancel();
    bool busy() const { return m_running; }
    /// Whether a measurement also renders the 64-sample area reference (slower).
    void setAreaReferenceEnabled(bool on);
    bool areaReferenceEnabled() const;

    /// The last completed measurement: the GL frame, the references and their metrics
    /// (compareImages, MetricsMode::Quantized8). Empty images / default metrics before one.
    const core::Image &testImage() const { return m_test; }
    const core::Image &pointReference() const { return m_point; }
    const core::Image &areaReference() const { return m_area; }
    const core::ImageMetrics &pointMetrics() const { return m_pointMetrics; }
    const core::ImageMetrics &areaMetrics() const { return m_areaMetrics; }

    /// One point of the trade-off chart.
    struct ChartPoint
    {
        QString label;
        double frameMs = 0.0;
        double rmse = 0.0;
        QString interpolation;  ///< "flat", "gouraud", "phong"
        QString reflection;     ///< "phong", "blinn-phong"
        int segments = 0;       ///< 0: not tessellated (CPU)
        int samples = 1;
        bool gl = true;
    };
    /// Reads the rows of reference "point" from a `phong-bench tradeoff` JSON file into the
    /// chart; on a bad file, the one-line error (file and reason).
    Outcome<> loadTradeoffJson(const QString &path);
    /// Measures segments {8 … 256} × interpolation {flat, gouraud, phong} with the scene's
    /// reflection in an own offscreen GL context (wall time of renderToImage, median of 3,
    /// readback included) against the last point reference, one configuration per event-loop
    /// turn, then draws the chart. Needs a completed measurement; false otherwise.
    bool runBuiltinSweep();
    const std::vector<ChartPoint> &chartPoints() const { return m_chart; }

signals:
    /// A measurement completed (the accessors hold it).
    void measured();
    void sweepFinished();

private:
    struct Job;
    void scheduleMeasure();
    void startJob();
    void finishJob(const std::shared_ptr<Job> &job);
    void showMetrics();
    void updateDifference();
    void rebuildChart();
    void sweepStep(size_t index);

    Document *m_document;
    Viewport *m_viewport;
    QCheckBox *m_auto;
    QCheckBox *m_areaBox;
    QCheckBox *m_diffBox;
    QComboBox *m_refBox;
    QPushButton *m_measureButton;
    QPushButton *m_cancelButton;
    QProgressBar *m_progress;
    QLabel *m_status;
    QLabel *m_table;
    QLabel *m_diffWindow = nullptr;
    QWidget *m_chartView = nullptr;
    QTimer *m_debounce;

    std::shared_ptr<Job> m_job;  ///< the newest request
    bool m_running = false;

    core::Image m_test, m_point, m_area;
    core::ImageMetrics m_pointMetrics, m_areaMetrics;
    core::Scene m_measuredScene;

    std::vector<ChartPoint> m_chart;
    std::vector<ChartPoint> m_sweepPlan;
    std::unique_ptr<OffscreenContext> m_sweepContext;
    std::unique_ptr<GlRenderer> m_sweepRenderer;
    /// The CPU references' workers. A newer request cancels the older without waiting for it
    /// (core::renderCpu cannot stop midway); the destructor waits for them all.
    QThreadPool m_pool;
};

}  // namespace ui
