#include "ui/panels/accuracypanel.h"

#include "core/analysis/tradeoff.h"
#include "core/cpu/cpurenderer.h"
#include "core/model/names.h"
#include "ui/editing/document.h"
#include "ui/gl/glrenderer.h"
#include "ui/gl/offscreencontext.h"
#include "ui/widgets/viewport.h"

#include <QChart>
#include <QChartView>
#include <QCheckBox>
#include <QComboBox>
#include <QElapsedTimer>
#include <QFile>
#include <QFileDialog>
#include <QFileInfo>
#include <QGridLayout>
#include <QHBoxLayout>
#include <QImage>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QLabel>
#include <QLineSeries>
#include <QLogValueAxis>
#include <QPixmap>
#include <QProgressBar>
#include <QPushButton>
#include <QScatterSeries>
#include <QThread>
#include <QTimer>
#include <QVBoxLayout>

#include <algorithm>
#include <cmath>

namespace ui {

namespace {

constexpr int kDebounceMs = 400;
constexpr int kAreaSamples = 64;
/// The false-colour scale: an error of this many 8-bit steps (or more) is red.
constexpr float kDiffScaleSteps = 8.0f;

// The scene file's words (core/model/names.h).
QString interpolationName(core::Interpolation i)
{
    return QString::fromUtf8(core::nameOf(i));
}

QString reflectionName(core::Reflection r)
{
    return QString::fromUtf8(core::nameOf(r));
}

/// The segments of the scene's first sphere (what the tessellation setting of the view is); 0 if none.
int firstSphereSegments(const core::Scene &s)
{
    for (const core::Object &o : s.objects)
        if (o.geometry.kind == core::GeometryKind::Sphere)
            return o.geometry.segments;
    return 0;
}

QImage toQImage(const core::Image &image)
{
    QImage q(image.width, image.height, QImage::Format_RGBA8888);
    const std::vector<std::uint8_t> rgba = image.toRgba8();
    for (int y = 0; y < image.height; ++y)
        std::copy_n(rgba.data() + size_t(y) * size_t(image.width) * 4, size_t(image.width) * 4,
                    q.scanLine(y));
    return q;
}

QString pct(double v)
{
    return std::isnan(v) ? QStringLiteral("–") : QString::number(100.0 * v, 'f', 2) + QStringLiteral(" %");
}

QString steps(double v)
{
    return std::isnan(v) ? QStringLiteral("–") : QString::number(255.0 * v, 'f', 1) + QStringLiteral("/255");
}

QString db(double v)
{
    if (std::isinf(v))
        return QStringLiteral("∞");
    return std::isnan(v) ? QStringLiteral("–") : QString::number(v, 'f', 1) + QStringLiteral(" dB");
}

}  // namespace

/// One measurement request: the scene snapshot and what the worker produces.
struct AccuracyPanel::Job
{
    core::Scene scene;
    core::MeshSet meshes;  // the document's set, shared (null: none)
    int width = 0;
    int height = 0;
    bool area = false;
    core::Image test;
    std::atomic<bool> cancelled {false};
    core::Image point;  // written by the worker, read after it posts completion
    core::Image areaImage;
};

AccuracyPanel::AccuracyPanel(Document *document, Viewport *viewport, QWidget *parent) :
    QWidget(parent), m_document(document), m_viewport(viewport),
    m_auto(new QCheckBox(tr("Re-measure on change"), this)),
    m_areaBox(new QCheckBox(tr("64-sample area reference"), this)),
    m_diffBox(new QCheckBox(tr("Show difference image"), this)), m_refBox(new QComboBox(this)),
    m_measureButton(new QPushButton(tr("Measure"), this)),
    m_cancelButton(new QPushButton(tr("Cancel"), this)), m_progress(new QProgressBar(this)),
    m_status(new QLabel(this)), m_table(new QLabel(this)), m_debounce(new QTimer(this))
{
    setObjectName(QStringLiteral("accuracyPanel"));
    // Room for the newest request beside superseded ones still in core::renderCpu.
    m_pool.setMaxThreadCount(8);
    m_auto->setChecked(true);
    m_refBox->addItem(tr("point reference (1 spp)"));
    m_refBox->addItem(tr("area reference (64 spp)"));
    m_cancelButton->setEnabled(false);
    m_progress->setRange(0, 2);
    m_progress->setValue(0);
    m_progress->setFormat(QStringLiteral("%v/%m"));
    m_table->setTextFormat(Qt::RichText);
    m_table->setTextInteractionFlags(Qt::TextSelectableByMouse);
    m_status->setWordWrap(true);
    m_debounce->setSingleShot(true);
    m_debounce->setInterval(kDebounceMs);

    auto *chart = new QChart;
    chart->setTitle(tr("Error over frame time"));
    chart->legend()->setAlignment(Qt::AlignBottom);
    auto *view = new QChartView(chart, this);
    view->setRenderHint(QPainter::Antialiasing);
    view->setMinimumHeight(260);
    m_chartView = view;
    auto *loadButton = new QPushButton(tr("Load tradeoff.json…"), this);
    auto *sweepButton = new QPushButton(tr("Run sweep"), this);
    sweepButton->setToolTip(tr("Segments 8–256 × flat/Gouraud/Phong with this scene's reflection"));

    auto *layout = new QVBoxLayout(this);
    auto *buttons = new QHBoxLayout;
    buttons->addWidget(m_measureButton);
    buttons->addWidget(m_cancelButton);
    buttons->addWidget(m_progress, 1);
    layout->addLayout(buttons);
    layout->addWidget(m_auto);
    layout->addWidget(m_areaBox);
    layout->addWidget(m_refBox);
    layout->addWidget(m_diffBox);
    layout->addWidget(m_status);
    layout->addWidget(m_table);
    auto *chartButtons = new QHBoxLayout;
    chartButtons->addWidget(loadButton);
    chartButtons->addWidget(sweepButton);
    layout->addLayout(chartButtons);
    layout->addWidget(view, 1);

    connect(m_measureButton, &QPushButton::clicked, this, &AccuracyPanel::measureNow);
    connect(m_cancelButton, &QPushButton::clicked, this, &AccuracyPanel::cancel);
    connect(m_debounce, &QTimer::timeout, this, &AccuracyPanel::startJob);
    connect(m_document, &Document::changed, this, &AccuracyPanel::scheduleMeasure);
    connect(m_areaBox, &QCheckBox::toggled, this, &AccuracyPanel::scheduleMeasure);
    connect(m_refBox, &QComboBox::currentIndexChanged, this, [this] {
        showMetrics();
        updateDifference();
    });
    connect(m_diffBox, &QCheckBox::toggled, this, &AccuracyPanel::updateDifference);
    connect(loadButton, &QPushButton::clicked, this, [this] {
        const QString path =
            QFileDialog::getOpenFileName(this, tr("Load trade-off sweep"), {}, tr("Trade-off JSON (*.json)"));
        if (path.isEmpty())
            return;
        if (const auto loaded = loadTradeoffJson(path); !loaded)
            m_status->setText(loaded.error());
    });
    connect(sweepButton, &QPushButton::clicked, this, [this] {
        if (!runBuiltinSweep())
            m_status->setText(tr("Measure first: the sweep compares against the point reference."));
    });
    showMetrics();
}

AccuracyPanel::~AccuracyPanel()
{
    if (m_job)
        m_job->cancelled = true;
    m_pool.waitForDone();  // a worker posts to this panel: none may outlive it
    if (m_sweepRenderer && m_sweepContext && m_sweepContext->makeCurrent()) {
        m_sweepRenderer->releaseResources();
        m_sweepContext->doneCurrent();
    }
    delete m_diffWindow;
}

void AccuracyPanel::setAreaReferenceEnabled(bool on)
{
    m_areaBox->setChecked(on);
}

bool AccuracyPanel::areaReferenceEnabled() const
{
    return m_areaBox->isChecked();
}

void AccuracyPanel::scheduleMeasure()
{
    // Only a visible panel measures on its own: a hidden one costs nothing.
    if (m_auto->isChecked() && isVisible())
        m_debounce->start();
}

void AccuracyPanel::measureNow()
{
    m_debounce->stop();
    startJob();
}

void AccuracyPanel::cancel()
{
    m_debounce->stop();
    if (m_job)
        m_job->cancelled = true;
    m_running = false;
    m_cancelButton->setEnabled(false);
    m_status->setText(tr("Cancelled."));
}

void AccuracyPanel::startJob()
{
    if (m_job)
        m_job->cancelled = true;  // a newer request cancels the older
    const int w = std::max(1, m_viewport->width());
    const int h = std::max(1, m_viewport->height());
    Outcome<core::Image> frame = m_viewport->renderToImage(w, h, 1);
    if (!frame) {
        m_running = false;
        m_status->setText(tr("No GL frame: %1").arg(frame.error()));
        return;
    }
    core::Image test = std::move(frame.value());
    auto job = std::make_shared<Job>();
    job->scene = m_document->scene();
    job->meshes = m_document->meshSet();
    job->width = w;
    job->height = h;
    job->area = m_areaBox->isChecked();
    job->test = std::move(test);
    m_job = job;
    m_running = true;
    m_cancelButton->setEnabled(true);
    m_progress->setRange(0, job->area ? 2 : 1);
    m_progress->setValue(0);
    m_status->setText(tr("Rendering the exact reference at %1x%2…").arg(w).arg(h));

    // Leave one core to the viewport (llvmpipe draws on the CPU too).
    const int threads = std::max(1, QThread::idealThreadCount() - 1);
    m_pool.start([this, job, threads] {
        core::CpuRenderOptions o;
        o.width = job->width;
        o.height = job->height;
        o.threads = threads;
        static const core::MeshList none;
        o.meshes = job->meshes ? job->meshes.get() : &none;
        o.samples = 1;
        if (!job->cancelled) {
            job->point = core::renderCpu(job->scene, o);
            QMetaObject::invokeMethod(
                this,
                [this, job] {
                    if (job == m_job && !job->cancelled)
                        m_progress->setValue(1);
                },
                Qt::QueuedConnection);
        }
        if (job->area && !job->cancelled) {
            o.samples = kAreaSamples;
            job->areaImage = core::renderCpu(job->scene, o);
        }
        QMetaObject::invokeMethod(
            this, [this, job] { finishJob(job); }, Qt::QueuedConnection);
    });
}

void AccuracyPanel::finishJob(const std::shared_ptr<Job> &job)
{
    if (job != m_job || job->cancelled)
        return;  // superseded or cancelled: its results are dropped
    m_running = false;
    m_cancelButton->setEnabled(false);
    m_progress->setValue(m_progress->maximum());
    m_test = job->test;
    m_point = job->point;
    m_area = job->area ? job->areaImage : core::Image();
    m_measuredScene = job->scene;
    const auto p = core::compareImages(m_test, m_point, core::MetricsMode::Quantized8);
    m_pointMetrics = p ? *p : core::ImageMetrics {};
    const auto a =
        m_area.empty() ? std::nullopt : core::compareImages(m_test, m_area, core::MetricsMode::Quantized8);
    m_areaMetrics = a ? *a : core::ImageMetrics {};
    m_status->setText(tr("GL frame %1x%2 (%3, %4) against the exact CPU renderer, 8-bit values.")
                          .arg(m_test.width)
                          .arg(m_test.height)
                          .arg(interpolationName(job->scene.shading.interpolation),
                               reflectionName(job->scene.shading.reflection)));
    showMetrics();
    updateDifference();
    rebuildChart();
    emit measured();
}

void AccuracyPanel::showMetrics()
{
    const bool area = m_refBox->currentIndex() == 1;
    if (m_test.empty() || (area && m_area.empty())) {
        m_table->setText(area ? tr("<i>No area reference (enable it and measure).</i>")
                              : tr("<i>Not measured yet.</i>"));
        return;
    }
    const core::ImageMetrics &m = area ? m_areaMetrics : m_pointMetrics;
    QString html = QStringLiteral("<table cellspacing=4><tr><th></th><th>RMSE</th><th>PSNR</th><th>max</th>"
                                  "<th>&gt;1/255</th><th>&gt;2/255</th><th>pixels</th></tr>");
    const std::pair<QString, const core::ErrorStats *> rows[] = {
        {tr("all"), &m.all}, {tr("interior"), &m.interior}, {tr("silhouette"), &m.silhouette}};
    for (const auto &[name, s] : rows)
        html +=
            QStringLiteral(
                "<tr><td><b>%1</b></td><td>%2</td><td>%3</td><td>%4</td><td>%5</td><td>%6</td><td>%7</td></tr>")
                .arg(name, QString::number(s->rmse, 'g', 3), db(s->psnrDb), steps(s->maxError),
                     pct(s->fracOver1), pct(s->fracOver2), QString::number(qulonglong(s->pixels)));
    html += QStringLiteral("</table>");
    m_table->setText(html);
}

void AccuracyPanel::updateDifference()
{
    const core::Image &ref = m_refBox->currentIndex() == 1 ? m_area : m_point;
    if (!m_diffBox->isChecked() || m_test.empty() || ref.empty()) {
        if (m_diffWindow)
            m_diffWindow->hide();
        return;
    }
    if (!m_diffWindow) {
        // A popup of its own: the viewport stays a plain view of the scene.
        m_diffWindow = new QLabel;
        m_diffWindow->setWindowFlag(Qt::Tool);
        m_diffWindow->setWindowTitle(
            tr("Difference to the exact renderer (red ≥ %1/255)").arg(kDiffScaleSteps));
    }
    const core::Image diff = core::differenceImage(m_test, ref, core::MetricsMode::Quantized8);
    const core::Image colours = core::falseColorImage(diff, kDiffScaleSteps / 255.0f);
    m_diffWindow->setPixmap(QPixmap::fromImage(toQImage(colours)));
    m_diffWindow->resize(colours.width, colours.height);
    m_diffWindow->show();
}

Outcome<> AccuracyPanel::loadTradeoffJson(const QString &path)
{
    QFile f(path);
    if (!f.open(QIODevice::ReadOnly))
        return Failure {path + QStringLiteral(": cannot open: ") + f.errorString()};
    QJsonParseError parse;
    const QJsonDocument doc = QJsonDocument::fromJson(f.readAll(), &parse);
    if (doc.isNull() || !doc.isObject() || doc.object().value("format").toString() != "phong-tradeoff")
        return Failure {path + QStringLiteral(": not a phong-tradeoff JSON file") +
                        (doc.isNull()
                             ? QStringLiteral(" (offset %1: %2)").arg(parse.offset).arg(parse.errorString())
                             : QString())};
    std::vector<ChartPoint> points;
    for (const QJsonValue &v : doc.object().value("rows").toArray()) {
        const QJsonObject r = v.toObject();
        if (r.value("reference").toString() != "point")
            continue;
        ChartPoint p;
        p.label = r.value("label").toString();
        p.frameMs = r.value("frame_ms").toDouble(std::nan(""));
        p.rmse = r.value("rmse").toDouble(std::nan(""));
        p.gl = r.value("backend").toString() == "gl";
        p.interpolation = r.value("interpolation").toString();
        p.reflection = r.value("reflection").toString();
        p.segments = r.value("segments").toInt(0);
        p.samples = r.value("samples").toInt(1);
        if (std::isfinite(p.frameMs) && std::isfinite(p.rmse))
            points.push_back(p);
    }
    if (points.empty())
        return Failure {path + QStringLiteral(": no rows against the point reference")};
    m_chart = std::move(points);
    rebuildChart();
    return {};
}

bool AccuracyPanel::runBuiltinSweep()
{
    if (m_point.empty() || !m_sweepPlan.empty())
        return false;
    if (!m_sweepContext) {
        m_sweepContext = std::make_unique<OffscreenContext>();
        if (!m_sweepContext->create())
            return false;
        m_sweepRenderer = std::make_unique<GlRenderer>();
        if (!m_sweepContext->makeCurrent() || !m_sweepRenderer->initialize()) {
            m_sweepRenderer.reset();
            return false;
        }
        m_sweepContext->doneCurrent();
    }
    if (!m_sweepRenderer)
        return false;
    m_chart.clear();
    for (core::Interpolation i :
         {core::Interpolation::Flat, core::Interpolation::Gouraud, core::Interpolation::Phong})
        for (int segments : {8, 16, 32, 64, 128, 256}) {
            ChartPoint p;
            p.interpolation = interpolationName(i);
            p.reflection = reflectionName(m_measuredScene.shading.reflection);
            p.segments = segments;
            p.label = QStringLiteral("%1 s%2").arg(p.interpolation).arg(segments);
            m_sweepPlan.push_back(p);
        }
    m_sweepRenderer->setObjectMeshes(m_document->meshSet());
    QTimer::singleShot(0, this, [this] { sweepStep(0); });
    return true;
}

void AccuracyPanel::sweepStep(size_t index)
{
    if (index >= m_sweepPlan.size()) {
        m_sweepPlan.clear();
        m_status->setText(tr("Sweep done: wall time of renderToImage (readback included), median of 3."));
        rebuildChart();
        emit sweepFinished();
        return;
    }
    ChartPoint p = m_sweepPlan[index];
    core::Scene s = m_measuredScene;
    s.shading.interpolation = core::fromName<core::Interpolation>(p.interpolation.toStdString())
                                  .value_or(core::Interpolation::Phong);
    for (core::Object &o : s.objects)
        if (o.geometry.kind == core::GeometryKind::Sphere)
            o.geometry.segments = p.segments;
    if (m_sweepContext->makeCurrent()) {
        std::vector<double> ms;
        core::Image image;
        for (int k = 0; k < 4; ++k) {  // the first run compiles and uploads: not timed
            QElapsedTimer t;
            t.start();
            image = m_sweepRenderer->renderToImage(s, m_point.width, m_point.height, 1);
            if (k > 0)
                ms.push_back(double(t.nsecsElapsed()) * 1e-6);
        }
        m_sweepContext->doneCurrent();
        const auto m = core::compareImages(image, m_point, core::MetricsMode::Quantized8);
        p.frameMs = core::median(ms);
        p.rmse = m ? m->all.rmse : std::nan("");
        if (std::isfinite(p.rmse))
            m_chart.push_back(p);
    }
    m_status->setText(tr("Sweep %1/%2: %3").arg(index + 1).arg(m_sweepPlan.size()).arg(p.label));
    QTimer::singleShot(0, this, [this, index] { sweepStep(index + 1); });
}

void AccuracyPanel::rebuildChart()
{
    auto *view = static_cast<QChartView *>(m_chartView);
    QChart *chart = view->chart();
    chart->removeAllSeries();
    for (QAbstractAxis *axis : chart->axes())
        chart->removeAxis(axis);

    auto *all = new QScatterSeries;
    all->setName(tr("configurations"));
    all->setMarkerSize(7);
    auto *front = new QLineSeries;
    front->setName(tr("Pareto front"));
    auto *current = new QScatterSeries;
    current->setName(tr("current configuration"));
    current->setMarkerSize(14);
    current->setColor(Qt::red);

    // Log axes cannot show 0: an exact row sits at a tenth of the smallest positive error.
    double minPositive = INFINITY;
    for (const ChartPoint &p : m_chart)
        if (p.rmse > 0.0)
            minPositive = std::min(minPositive, p.rmse);
    const double floorError = std::isfinite(minPositive) ? minPositive * 0.1 : 1e-6;
    std::vector<core::TradeoffPoint> pts;
    for (const ChartPoint &p : m_chart) {
        pts.push_back({p.frameMs, p.rmse});
        all->append(std::max(p.frameMs, 1e-3), std::max(p.rmse, floorError));
    }
    for (size_t k : core::paretoFront(pts))
        front->append(std::max(m_chart[k].frameMs, 1e-3), std::max(m_chart[k].rmse, floorError));

    const core::Scene &s = m_measuredScene;
    const QString interp = interpolationName(s.shading.interpolation);
    const QString refl = reflectionName(s.shading.reflection);
    const int segments = firstSphereSegments(s);
    for (const ChartPoint &p : m_chart)
        if (p.gl && p.interpolation == interp && p.reflection == refl && p.segments == segments &&
            p.samples == 1)
            current->append(std::max(p.frameMs, 1e-3), std::max(p.rmse, floorError));
    // The live view itself: the viewport's mean frame time and this measurement's error.
    if (!m_test.empty() && m_viewport->meanFrameMs() > 0.0 && m_pointMetrics.all.rmse > 0.0 &&
        !m_chart.empty())
        current->append(m_viewport->meanFrameMs(), m_pointMetrics.all.rmse);

    chart->addSeries(all);
    chart->addSeries(front);
    chart->addSeries(current);
    auto *x = new QLogValueAxis;
    x->setTitleText(tr("frame ms"));
    x->setLabelFormat(QStringLiteral("%g"));
    auto *y = new QLogValueAxis;
    y->setTitleText(tr("RMSE (point reference)"));
    y->setLabelFormat(QStringLiteral("%g"));
    chart->addAxis(x, Qt::AlignBottom);
    chart->addAxis(y, Qt::AlignLeft);
    for (QAbstractSeries *series : chart->series()) {
        series->attachAxis(x);
        series->attachAxis(y);
    }
}

}  // namespace ui
