#include "ui/panels/globalview.h"

#include "core/cpu/cpurenderer.h"
#include "core/cpu/pathtracer.h"
#include "core/io/sceneio.h"
#include "core/model/phongshading.h"
#include "ui/editing/document.h"
#include "ui/panels/exportdialog.h"

#include <QApplication>
#include <QEventLoop>
#include <QProgressDialog>
#include <QTimer>

#include <QMouseEvent>
#include <QPainter>
#include <QThread>

#include <algorithm>
#include <chrono>
#include <cmath>

namespace ui {

namespace {

/// A clamped, encoded core image as an opaque 8-bit QImage (CONTRACT §1's quantisation).
QImage toQImage(const core::Image &img)
{
    QImage out(img.width, img.height, QImage::Format_RGB888);
    for (int j = 0; j < img.height; ++j) {
        uchar *line = out.scanLine(j);
        for (int i = 0; i < img.width; ++i) {
            const float *p = img.pixel(i, j);
            for (int c = 0; c < 3; ++c)
                line[3 * i + c] = uchar(core::quantize8(p[c]));
        }
    }
    return out;
}

/// The mean of `means`' paths, clamped, encoded and quantised as PathTracer::image() and
/// toQImage make it, as an opaque 8-bit QImage.
QImage toQImage(const core::ReplicateMeans &means, int width, int height, core::Encoding encoding)
{
    QImage out(width, height, QImage::Format_RGB888);
    for (int j = 0; j < height; ++j) {
        uchar *line = out.scanLine(j);
        for (int i = 0; i < width; ++i)
            for (int c = 0; c < 3; ++c)
                line[3 * i + c] = uchar(core::quantize8(
                    float(core::encodeChannel(means.mean(size_t(j) * size_t(width) + size_t(i), c), encoding))));
    }
    return out;
}

}  // namespace

GlobalView::GlobalView(Document *document, QWidget *parent) : QWidget(parent), m_document(document)
{
    setObjectName(QStringLiteral("globalView"));
    m_pool.setMaxThreadCount(16);  // a new run never queues behind cancelled ones
    setMinimumSize(160, 120);
    setMouseTracking(false);
    setToolTip(tr("Local model (left) | global illumination, path traced (right): drag the line"));
    // Any edit: cancel the pass in flight and start over (the cancel is seen within a row).
    connect(document, &Document::changed, this, &GlobalView::restart);
    connect(document, &Document::sceneReplaced, this, &GlobalView::restart);
}

GlobalView::~GlobalView()
{
    stop();
}

void GlobalView::setActive(bool active)
{
    if (active == m_active)
        return;
    m_active = active;
    if (active)
        restart();
    else
        stop();
    update();
}

void GlobalView::setSplit(double fraction)
{
    m_split = std::clamp(fraction, 0.0, 1.0);
    update();
}

void GlobalView::setTargetSamples(int samples)
{
    const int target = std::clamp(samples, 1, kMaxTargetSamples);
    if (target == m_targetSamples)
        return;
    m_targetSamples = target;
    restart();
}

void GlobalView::setTargetNoise(double noise)
{
    const double target = std::isfinite(noise) ? std::max(0.0, noise) : 0.0;
    if (target == m_targetNoise)
        return;
    m_targetNoise = target;
    restart();
}

double GlobalView::noise() const
{
    std::lock_guard lock(m_mutex);
    return m_noise;
}

int GlobalView::passes() const
{
    std::lock_guard lock(m_mutex);
    return m_passes;
}

bool GlobalView::converged() const
{
    std::lock_guard lock(m_mutex);
    return m_converged;
}

QImage GlobalView::globalImage() const
{
    std::lock_guard lock(m_mutex);
    return m_global;
}

bool GlobalView::waitConverged(int ms)
{
    QElapsedTimer t;
    t.start();
    while (!converged() && t.elapsed() < ms && !m_runs.empty() && !m_runs.back().finished->load())
        QThread::msleep(5);
    return converged();
}

void GlobalView::followView(QWidget *view)
{
    if (m_followed)
        m_followed->removeEventFilter(this);
    m_followed = view;
    if (view) {
        view->installEventFilter(this);
        m_aspect = view->height() > 0 ? double(view->width()) / double(view->height()) : 0.0;
    }
    if (m_active)
        restart();
}

bool GlobalView::eventFilter(QObject *watched, QEvent *event)
{
    if (watched == m_followed && event->type() == QEvent::Resize) {
        const double aspect =
            m_followed->height() > 0 ? double(m_followed->width()) / double(m_followed->height()) : 0.0;
        if (std::abs(aspect - m_aspect) > 1e-3) {
            m_aspect = aspect;
            if (m_active)
                restart();
            update();
        }
    }
    return QWidget::eventFilter(watched, event);
}

QRect GlobalView::pictureRect() const
{
    const QRect r = rect();
    if (!(m_aspect > 0.0) || r.isEmpty())
        return r;
    // Letterboxed: the viewport's aspect, as large as fits.
    int w = r.width(), h = int(std::lround(double(w) / m_aspect));
    if (h > r.height()) {
        h = r.height();
        w = int(std::lround(double(h) * m_aspect));
    }
    return QRect(r.x() + (r.width() - w) / 2, r.y() + (r.height() - h) / 2, std::max(w, 1), std::max(h, 1));
}

QSize GlobalView::renderSize() const
{
    // Half the device pixels, at most 640 wide: a path tracer's image converges 4× sooner at
    // half the resolution, and the view scales it up.
    const QSize s = pictureRect().size() * devicePixelRatioF();
    int w = std::clamp(s.width() / 2, 16, 640);
    int h = std::max(12, int(double(w) * double(s.height()) / double(std::max(s.width(), 1))));
    return {w, h};
}

QString GlobalView::statusText() const
{
    if (!m_active)
        return tr("The global view renders while it is shown.");
    int passes;
    double pps, noise, seconds;
    long long bad;
    bool done;
    {
        std::lock_guard lock(m_mutex);
        passes = m_passes;
        pps = m_pathsPerSecond;
        noise = m_noise;
        seconds = m_seconds;
        bad = m_nonFinite;
        done = m_converged;
    }
    QString line = tr("%1 / %2 paths per pixel · %3 s · %4 paths/s")
                       .arg(passes)
                       .arg(m_targetSamples)
                       .arg(seconds, 0, 'f', 1)
                       .arg(pps, 0, 'g', 3);
    line += QLatin1Char('\n');
    line += passes >= 2 ? tr("noise %1").arg(noise, 0, 'g', 3) : tr("noise: after 2 passes");
    if (m_targetNoise > 0.0)
        line += tr(" (stop at ≤ %1)").arg(m_targetNoise, 0, 'g', 3);
    if (done) {
        line += tr(" · converged");
    } else if (passes > 0 && seconds > 0.0) {
        // Time left to the target: passes go at a steady rate; noise falls as 1/√N.
        double needed = double(m_targetSamples);
        if (m_targetNoise > 0.0 && passes >= 2 && noise > 0.0)
            needed = std::min(needed, std::max(4.0, double(passes) * (noise / m_targetNoise) * (noise / m_targetNoise)));
        const double left = std::max(0.0, (needed - double(passes)) * seconds / double(passes));
        line += left < 60.0 ? tr(" · about %1 s left").arg(left, 0, 'f', 0)
                            : tr(" · about %1 min left").arg(left / 60.0, 0, 'f', 1);
    } else {
        line += tr(" · starting");
    }
    if (bad > 0)
        line += tr(" · %1 non-finite paths (a bug)").arg(bad);
    return line;
}

void GlobalView::stop()
{
    for (Run &r : m_runs)
        *r.cancel = true;
    m_pool.waitForDone();
    m_runs.clear();
}

void GlobalView::forgetFinishedRuns()
{
    m_runs.erase(
        std::remove_if(m_runs.begin(), m_runs.end(), [](const Run &r) { return r.finished->load(); }),
        m_runs.end());
}

void GlobalView::restart()
{
    for (Run &r : m_runs)
        *r.cancel = true;  // seen within a row of the current pass
    forgetFinishedRuns();
    unsigned generation;
    {
        std::lock_guard lock(m_mutex);
        generation = ++m_generation;
        m_passes = 0;
        m_converged = false;
        m_pathsPerSecond = 0.0;
        m_seconds = 0.0;
        m_noise = 0.0;
        m_nonFinite = 0;
        m_global = QImage();
    }
    if (!m_active)
        return;
    ++m_restarts;
    const QSize s = renderSize();
    core::Scene scene = m_document->scene();
    scene.illumination.model = core::IlluminationModel::Global;
    core::MeshSet meshes = m_document->meshSet();  // shared with the document: no copy
    if (!meshes)
        meshes = std::make_shared<const core::MeshList>();
    Run run;
    run.cancel = std::make_shared<std::atomic<bool>>(false);
    run.finished = std::make_shared<std::atomic<bool>>(false);
    m_pool.start([this, scene = std::move(scene), meshes = std::move(meshes), w = s.width(), h = s.height(),
                  target = m_targetSamples, noise = m_targetNoise, cancel = run.cancel,
                  finished = run.finished, generation]() mutable {
        work(std::move(scene), std::move(meshes), w, h, target, noise, cancel, finished, generation);
    });
    m_runs.push_back(std::move(run));
    emit progressed();
    update();
}

void GlobalView::work(core::Scene scene, core::MeshSet meshes, int width, int height, int target,
                      double targetNoise, std::shared_ptr<std::atomic<bool>> cancel,
                      std::shared_ptr<std::atomic<bool>> finished, unsigned generation)
{
    struct Finish
    {
        std::atomic<bool> &flag;
        ~Finish() { flag = true; }
    } finish {*finished};
    // The local model of the same view (sections 1 and 4), as the editor's ground truth draws it.
    core::CpuRenderOptions ro;
    ro.width = width;
    ro.height = height;
    ro.meshes = meshes.get();
    const QImage local = toQImage(core::renderCpu(scene, ro));
    if (*cancel)
        return;
    {
        std::lock_guard lock(m_mutex);
        if (generation != m_generation)
            return;
        m_local = local;
    }
    // The paths of core::PathTracer's passes (the same sequence, over `target` cells), one per
    // pixel a pass, their means in 24 bytes a pixel (core::ReplicateMeans; PathTracer keeps
    // 113), so the view's memory is bounded as phong-render's global render is.
    core::PathTraceOptions po;
    po.width = width;
    po.height = height;
    po.samples = target;
    po.meshes = meshes.get();
    const core::PathTraceRows rows(scene, po);
    core::ReplicateMeans means(width, height);
    core::PathTraceStats st;
    const auto start = std::chrono::steady_clock::now();
    for (int k = 0; k < target; ++k) {
        const core::PathTraceStats pass = rows.trace(
            k, 1, [&](int j, const double *rgb, const float *) { means.addRow(k, j, rgb); }, cancel.get());
        if (*cancel || pass.passes != 1)
            return;  // a cancelled pass leaves rows of its path: the run is dropped with it
        means.finishPass();
        st.passes = means.passes();
        st.paths += pass.paths;
        st.nonFinitePaths += pass.nonFinitePaths;
        st.noise = means.noise();
        const double seconds =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        const bool done =
            st.passes >= target || (targetNoise > 0.0 && st.passes >= 4 && st.noise <= targetNoise);
        const QImage image = toQImage(means, width, height, scene.encoding);
        {
            std::lock_guard lock(m_mutex);
            if (generation != m_generation)
                return;
            m_global = image;
            m_passes = st.passes;
            m_noise = st.noise;
            m_nonFinite = st.nonFinitePaths;
            m_pathsPerSecond = seconds > 0.0 ? double(st.paths) / seconds : 0.0;
            m_seconds = seconds;
            m_converged = done;
        }
        QMetaObject::invokeMethod(
            this,
            [this] {
                update();
                emit progressed();
            },
            Qt::QueuedConnection);
        if (done)
            return;
    }
}

Outcome<> GlobalView::exportConverged(const ExportSettings &settings, QWidget *parent) const
{
    ExportSettings s = settings;
    s.global = true;
    s.paths = m_targetSamples;
    s.targetNoise = m_targetNoise;
    const Outcome<QString> exported = exportGlobalImage(*m_document, s, parent);
    if (!exported)
        return Failure {exported.error()};
    return {};
}

void GlobalView::paintEvent(QPaintEvent *)
{
    QPainter p(this);
    p.fillRect(rect(), QColor(32, 32, 36));
    if (!m_active) {
        p.setPen(Qt::white);
        p.drawText(rect(), Qt::AlignCenter | Qt::TextWordWrap, statusText());
        return;
    }
    QImage local, global;
    {
        std::lock_guard lock(m_mutex);
        local = m_local;
        global = m_global;
    }
    const QRect r = pictureRect();
    const int splitX = r.left() + int(std::lround(m_split * r.width()));
    p.setRenderHint(QPainter::SmoothPixmapTransform);
    if (!local.isNull())
        p.drawImage(r, local);
    if (!global.isNull()) {
        p.save();
        p.setClipRect(QRect(splitX, r.top(), r.right() + 1 - splitX, r.height()));
        p.drawImage(r, global);
        p.restore();
    }
    p.setPen(QPen(Qt::white, 2));
    p.drawLine(splitX, r.top(), splitX, r.bottom());
    // Each half named in its top corner (the status is text beside the picture: statusText).
    const QFontMetrics fm(font());
    auto label = [&](const QString &text, int x, Qt::Alignment align) {
        const QString shown = fm.elidedText(text, Qt::ElideRight, std::max(r.width() / 2 - 12, 24));
        QRect box = fm.boundingRect(shown).adjusted(-4, -2, 4, 2);
        box.moveTop(r.top() + 6);
        if (align & Qt::AlignRight)
            box.moveRight(x);
        else
            box.moveLeft(x);
        p.fillRect(box, QColor(0, 0, 0, 160));
        p.setPen(Qt::white);
        p.drawText(box, Qt::AlignCenter, shown);
    };
    label(tr("local model"), r.left() + 6, Qt::AlignLeft);
    label(tr("global (path traced)"), r.right() - 6, Qt::AlignRight);
}

void GlobalView::resizeEvent(QResizeEvent *)
{
    QSize shown;
    {
        std::lock_guard lock(m_mutex);
        shown = m_local.size();
    }
    if (m_active && renderSize() != shown)
        restart();
}

void GlobalView::mousePressEvent(QMouseEvent *e)
{
    const QRect r = pictureRect();
    setSplit((e->position().x() - r.left()) / std::max(1, r.width()));
}

void GlobalView::mouseMoveEvent(QMouseEvent *e)
{
    if (e->buttons() & Qt::LeftButton)
        mousePressEvent(e);
}

}  // namespace ui
