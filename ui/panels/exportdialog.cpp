#include "ui/panels/exportdialog.h"

#include "core/io/imageio.h"
#include "core/io/sceneio.h"
#include "core/model/phongshading.h"
#include "ui/editing/document.h"
#include "ui/editing/settings.h"
#include "ui/widgets/viewport.h"

#include <QCheckBox>
#include <QClipboard>
#include <QComboBox>
#include <QDialogButtonBox>
#include <QCoreApplication>
#include <QDoubleSpinBox>
#include <QElapsedTimer>
#include <QEventLoop>
#include <QFileDialog>
#include <QFileInfo>
#include <QFormLayout>
#include <QGuiApplication>
#include <QHBoxLayout>
#include <QImageWriter>
#include <QLineEdit>
#include <QProgressDialog>
#include <QPushButton>
#include <QSaveFile>
#include <QSpinBox>
#include <QThreadPool>
#include <QTimer>

#include <algorithm>
#include <memory>
#include <mutex>

namespace ui {

bool formatSupportsAlpha(const QByteArray &format)
{
    const QByteArray f = format.toLower();
    return f == "png" || f == "tif" || f == "tiff" || f == "webp" || f == "exr";
}

bool isFloatFormat(const QByteArray &format)
{
    return core::isFloatImagePath("." + format.toStdString());
}

QList<QByteArray> writableImageFormats()
{
    QList<QByteArray> formats {"exr", "pfm"};
    for (const QByteArray &f : QImageWriter::supportedImageFormats())
        formats << f.toLower();
    std::sort(formats.begin(), formats.end());
    formats.erase(std::unique(formats.begin(), formats.end()), formats.end());
    return formats;
}

core::FloatImageInfo floatInfoOf(const core::Scene &scene, int width, int height, int samples, int strata)
{
    core::FloatImageInfo info;
    info.samples = samples;
    info.strata = strata;
    info.scene = core::sceneFingerprint(scene, width, height);
    info.encoding = scene.encoding;
    return info;
}

QImage toQImage(const core::Image &image, bool transparent)
{
    std::vector<std::uint8_t> rgba8 = image.toRgba8();
    // Opaque files, as phong-render's: CONTRACT §1 gives uncovered pixels the background colour,
    // and a viewer would show transparency there if alpha (the coverage) were kept.
    if (!transparent)
        for (size_t k = 3; k < rgba8.size(); k += 4)
            rgba8[k] = 255;
    const QImage wrapped(rgba8.data(), image.width, image.height, image.width * 4, QImage::Format_RGBA8888);
    // convertToFormat / copy detach from rgba8, which dies here.
    return transparent ? wrapped.copy() : wrapped.convertToFormat(QImage::Format_RGB888);
}

Outcome<> writeImageFile(const core::Image &image, const QString &path, const ImageWriteOptions &options)
{
    const auto fail = [&](const QString &why) { return Failure {QStringLiteral("%1: %2").arg(path, why)}; };
    if (image.empty())
        return fail(QStringLiteral("empty image"));
    const QByteArray format =
        options.format.isEmpty() ? QFileInfo(path).suffix().toLower().toLatin1() : options.format.toLower();
    if (!writableImageFormats().contains(format))
        return fail(QStringLiteral("unsupported image format '%1'").arg(QString::fromLatin1(format)));
    if (options.transparent && !formatSupportsAlpha(format))
        return fail(QStringLiteral("a transparent background needs PNG, TIFF, WebP or EXR, not '%1'")
                        .arg(QString::fromLatin1(format)));
    if (isFloatFormat(format)) {
        core::FloatImage linear {image.width, image.height, options.transparent ? 4 : 3, {}};
        const size_t pixels = size_t(image.width) * size_t(image.height);
        linear.data.resize(pixels * size_t(linear.channels));
        for (size_t p = 0; p < pixels; ++p)
            std::copy_n(image.rgba.data() + 4 * p, linear.channels, linear.data.data() + p * size_t(linear.channels));
        // core's writer (atomic itself) picks the format by the extension.
        const std::string target = path.toStdString();
        if (core::lowerExtension(target) != format.toStdString())
            return fail(QStringLiteral("a float image file must end in .%1").arg(QString::fromLatin1(format)));
        if (const core::Result<void> written = core::writeFloatImageFile(linear, target, options.floatInfo); !written)
            return Failure {QString::fromStdString(written.error().message())};
        return {};
    }
    QImage q = toQImage(image, options.transparent);
    if (!options.sceneJson.isEmpty())
        q.setText(QString::fromLatin1(kSceneTextKey), options.sceneJson);
    QSaveFile file(path);
    if (!file.open(QIODevice::WriteOnly))
        return fail(file.errorString());
    QImageWriter writer(&file, format);
    if (options.quality >= 0)
        writer.setQuality(options.quality);
    if (!writer.write(q)) {
        file.cancelWriting();
        return fail(writer.errorString());
    }
    if (!file.commit())
        return fail(file.errorString());
    return {};
}

ExportSettings loadExportSettings(const ExportSettings &defaults)
{
    const auto store = editorSettings();
    ExportSettings s = defaults;
    s.path = store->value(QStringLiteral("export/path"), s.path).toString();
    s.format = store->value(QStringLiteral("export/format"), s.format).toByteArray();
    s.width = std::clamp(store->value(QStringLiteral("export/width"), s.width).toInt(), 1, kMaxExportSide);
    s.height = std::clamp(store->value(QStringLiteral("export/height"), s.height).toInt(), 1, kMaxExportSide);
    s.samples = store->value(QStringLiteral("export/samples"), s.samples).toInt();
    s.transparent = store->value(QStringLiteral("export/transparent"), s.transparent).toBool();
    s.global = store->value(QStringLiteral("export/global"), s.global).toBool();
    s.paths = std::clamp(store->value(QStringLiteral("export/paths"), s.paths).toInt(), 1, kMaxExportPaths);
    s.targetNoise = std::max(0.0, store->value(QStringLiteral("export/targetNoise"), s.targetNoise).toDouble());
    return s;
}

void saveExportSettings(const ExportSettings &s)
{
    const auto store = editorSettings();
    store->setValue(QStringLiteral("export/path"), s.path);
    store->setValue(QStringLiteral("export/format"), s.format);
    store->setValue(QStringLiteral("export/width"), s.width);
    store->setValue(QStringLiteral("export/height"), s.height);
    store->setValue(QStringLiteral("export/samples"), s.samples);
    store->setValue(QStringLiteral("export/transparent"), s.transparent);
    store->setValue(QStringLiteral("export/global"), s.global);
    store->setValue(QStringLiteral("export/paths"), s.paths);
    store->setValue(QStringLiteral("export/targetNoise"), s.targetNoise);
}

bool runWithProgress(QWidget *parent, const QString &label, int total,
                     const std::function<void(const std::atomic<bool> &cancel, std::atomic<int> &done)> &work)
{
    std::atomic<bool> cancel {false};
    std::atomic<int> done {0};
    std::atomic<bool> finished {false};
    QThreadPool worker;  // one task; waited for below, before the locals it uses go
    worker.start([&] {
        work(cancel, done);
        finished = true;
    });
    QProgressDialog progress(label, QObject::tr("Cancel"), 0, total, parent);
    progress.setWindowModality(Qt::WindowModal);
    progress.setMinimumDuration(500);  // anything over half a second shows its progress
    progress.setValue(0);
    QEventLoop loop;
    QTimer poll;
    QElapsedTimer clock;
    clock.start();
    QObject::connect(&poll, &QTimer::timeout, &loop, [&] {
        if (!progress.isVisible() && clock.elapsed() >= 500)
            progress.show();  // a busy bar (total 0) never moves the value that would show it
        if (total > 0)
            progress.setValue(std::min(int(done), total - 1));
        else
            progress.setValue(0);
        if (progress.wasCanceled())
            cancel = true;
        if (finished)
            loop.quit();
    });
    poll.start(30);
    if (!finished)
        loop.exec();
    worker.waitForDone();
    return !cancel;
}

Outcome<> exportImage(Viewport *viewport, const Document &document, const ExportSettings &settings,
                      QWidget *parent)
{
    if (!core::imageSizeAllowed(settings.width, settings.height))
        return Failure {QStringLiteral("%1: size %2x%3 is outside 1..%4 a side or over %5 pixels")
                            .arg(settings.path)
                            .arg(settings.width)
                            .arg(settings.height)
                            .arg(kMaxExportSide)
                            .arg(core::kMaxImagePixels)};
    // The GL render runs on this thread (the viewport's context): its passes over the finite
    // lights move a bar from half a second on. The bar only repaints itself — no events are
    // processed mid-render, which would let the viewport draw with the renderer in use — so it
    // has no Cancel; the writing below has.
    std::unique_ptr<QProgressDialog> rendering;
    QElapsedTimer clock;
    clock.start();
    const auto renderProgress = [&](int done, int total) {
        if (!rendering && clock.elapsed() >= 500 && done < total) {
            rendering = std::make_unique<QProgressDialog>(
                QObject::tr("Rendering %1×%2 (soft shadows: %3 passes)…").arg(settings.width).arg(settings.height).arg(total),
                QString(), 0, total, parent);
            rendering->setCancelButton(nullptr);
            rendering->setMinimumDuration(0);
            rendering->show();
            QCoreApplication::processEvents(QEventLoop::ExcludeUserInputEvents | QEventLoop::ExcludeSocketNotifiers);
        }
        if (rendering) {
            rendering->setValue(done);
            rendering->repaint();
        }
    };
    const QByteArray format =
        settings.format.isEmpty() ? QFileInfo(settings.path).suffix().toLower().toLatin1() : settings.format;
    const bool linear = isFloatFormat(format);
    const Outcome<core::Image> image =
        viewport->renderToImage(settings.width, settings.height, settings.samples, renderProgress,
                                linear ? GlRenderer::ImageValues::Linear : GlRenderer::ImageValues::Encoded);
    rendering.reset();
    if (!image)
        return Failure {QStringLiteral("%1: cannot render: %2").arg(settings.path, image.error())};
    ImageWriteOptions options;
    options.format = settings.format;
    options.transparent = settings.transparent;
    options.sceneJson = QString::fromStdString(core::writeScene(document.scene()));
    options.floatInfo = floatInfoOf(document.scene(), settings.width, settings.height, settings.samples,
                                    settings.samples);
    // The encoding of a large image takes seconds: on a worker, with progress, and a Cancel
    // that leaves no file (QSaveFile is only committed at the end).
    Outcome<> written = Failure {QString()};
    const bool ran = runWithProgress(parent, QObject::tr("Writing %1…").arg(QFileInfo(settings.path).fileName()), 0,
                                     [&](const std::atomic<bool> &, std::atomic<int> &) {
                                         written = writeImageFile(image.value(), settings.path, options);
                                     });
    if (!ran) {
        QFile::remove(settings.path);  // written meanwhile: the user asked for no file
        return Failure {QObject::tr("%1: export cancelled; nothing was written").arg(settings.path)};
    }
    return written;
}

core::Image renderGlobalImage(const core::Scene &scene, const core::MeshList &meshes, int width, int height,
                              int paths, double targetNoise, const std::atomic<bool> *cancel,
                              const std::function<void(const core::PathTraceStats &)> &progress, bool linear)
{
    core::Scene global = scene;
    global.illumination.model = core::IlluminationModel::Global;
    core::PathTraceOptions po;
    po.width = width;
    po.height = height;
    po.samples = paths;
    po.meshes = &meshes;
    if (!(targetNoise > 0.0)) {
        // phong-render's own render (core::renderPathTracedRows: the same means to the bit as the
        // passes, in bounded memory: the image and a few rows per worker), row by row into the
        // image; `progress` hears the paths per pixel the rows done stand for.
        core::Image image(width, height);
        std::atomic<int> rowsDone {0};
        std::mutex progressMutex;
        const core::PathTraceStats st = core::renderPathTracedRows(
            global, po,
            [&](int j, const double *mean, const float *coverage) {
                for (int i = 0; i < width; ++i) {
                    float *out = image.pixel(i, j);
                    for (int c = 0; c < 3; ++c) {
                        const double v = mean[3 * size_t(i) + size_t(c)];
                        out[c] = float(linear ? v : core::encodeChannel(v, global.encoding));
                    }
                    out[3] = coverage[i];
                }
                if (progress) {
                    core::PathTraceStats partial;
                    partial.passes = int((long long)paths * ++rowsDone / height);
                    const std::lock_guard lock(progressMutex);
                    progress(partial);
                }
            },
            cancel);
        if (st.passes != std::max(1, paths) || (cancel && *cancel))
            return {};  // cancelled: no image
        if (progress)
            progress(st);
        return image;
    }
    // core::renderPathTraced's passes, so the same image; the noise target stops them as Cancel
    // does: the image is then of the passes done.
    std::atomic<bool> stop {false};
    core::PathTracer tracer(global, po);
    for (int k = 0; k < std::max(1, paths); ++k) {
        if (!tracer.pass(&stop))
            break;
        const core::PathTraceStats st = tracer.stats();
        if (progress)
            progress(st);
        if ((targetNoise > 0.0 && st.passes >= 4 && st.noise <= targetNoise) || (cancel && *cancel))
            stop = true;
    }
    if (cancel && *cancel)
        return {};  // cancelled: no image
    core::Image image = tracer.image();
    if (linear) {
        const std::vector<double> &mean = tracer.meanRadiance();
        for (size_t p = 0; p < size_t(width) * size_t(height); ++p)
            for (size_t c = 0; c < 3; ++c)
                image.rgba[4 * p + c] = float(mean[3 * p + c]);
    }
    return image;
}

Outcome<> writeGlobalImageFile(core::Image image, const QString &path)
{
    // The file is opaque, as phong-render's: the same bytes for the same scene, size and paths.
    for (size_t k = 3; k < image.rgba.size(); k += 4)
        image.rgba[k] = 1.0f;
    if (const core::Result<void> written = core::writeImageFile(image, path.toStdString()); !written)
        return Failure {QString::fromStdString(written.error().message())};
    return {};
}

Outcome<QString> exportGlobalImage(const Document &document, const ExportSettings &settings, QWidget *parent)
{
    if (!core::imageSizeAllowed(settings.width, settings.height))
        return Failure {
            QObject::tr("%1: size %2x%3 is too large").arg(settings.path).arg(settings.width).arg(settings.height)};
    const QByteArray format =
        settings.format.isEmpty() ? QFileInfo(settings.path).suffix().toLower().toLatin1() : settings.format;
    const core::Scene scene = document.scene();
    static const core::MeshList none;
    const core::MeshSet held = document.meshSet();  // kept for the export, whatever is edited meanwhile
    const core::MeshList &meshes = held ? *held : none;
    const int paths = std::clamp(settings.paths, 1, kMaxExportPaths);
    core::Image image;
    core::PathTraceStats last;
    std::mutex statsMutex;
    const QString label =
        settings.targetNoise > 0.0
            ? QObject::tr("Path tracing %1×%2 (at most %3 paths per pixel, or noise ≤ %4)…")
                  .arg(settings.width)
                  .arg(settings.height)
                  .arg(paths)
                  .arg(settings.targetNoise, 0, 'g', 3)
            : QObject::tr("Path tracing %1×%2 (%3 paths per pixel)…").arg(settings.width).arg(settings.height).arg(paths);
    const bool linear = isFloatFormat(format);
    const bool ran = runWithProgress(parent, label, paths, [&](const std::atomic<bool> &cancel, std::atomic<int> &done) {
        image = renderGlobalImage(scene, meshes, settings.width, settings.height, paths, settings.targetNoise, &cancel,
                                  [&](const core::PathTraceStats &st) {
                                      done = st.passes;
                                      const std::lock_guard lock(statsMutex);
                                      last = st;
                                  },
                                  linear);
    });
    if (!ran || image.empty())
        return Failure {QObject::tr("%1: export cancelled; nothing was written").arg(settings.path)};
    Outcome<> written = Failure {QString()};
    if (format == "png" || format == "jpg" || format == "jpeg") {
        written = writeGlobalImageFile(std::move(image), settings.path);  // phong-render's bytes
    } else {
        ImageWriteOptions options;
        options.format = format;
        options.transparent = settings.transparent;
        core::Scene global = scene;
        global.illumination.model = core::IlluminationModel::Global;
        // As phong-render's .exr: the paths it holds, of a sequence stratified over `paths` cells.
        options.floatInfo = floatInfoOf(global, settings.width, settings.height, last.passes, paths);
        written = writeImageFile(image, settings.path, options);
    }
    if (!written)
        return Failure {written.error()};
    return QObject::tr("%1 paths per pixel, noise %2").arg(last.passes).arg(last.noise, 0, 'g', 3);
}

Outcome<> copyImageToClipboard(Viewport *viewport)
{
    const qreal dpr = viewport->devicePixelRatioF();
    const Outcome<core::Image> image = viewport->renderToImage(std::max(1, int(viewport->width() * dpr)),
                                                               std::max(1, int(viewport->height() * dpr)), 1);
    if (!image)
        return Failure {QStringLiteral("cannot render: %1").arg(image.error())};
    QGuiApplication::clipboard()->setImage(toQImage(image.value(), false));
    return {};
}

ExportDialog::ExportDialog(const ExportSettings &initial, QWidget *parent) :
    QDialog(parent), m_path(new QLineEdit(initial.path, this)), m_format(new QComboBox(this)),
    m_width(new QSpinBox(this)), m_height(new QSpinBox(this)), m_illumination(new QComboBox(this)),
    m_samples(new QComboBox(this)), m_paths(new QSpinBox(this)), m_noise(new QDoubleSpinBox(this)),
    m_transparent(new QCheckBox(tr("Transparent background (alpha 0 where no object is)"), this))
{
    setWindowTitle(tr("Export Image"));
    auto *form = new QFormLayout(this);
    auto *pathRow = new QHBoxLayout;
    pathRow->addWidget(m_path);
    auto *browseButton = new QPushButton(tr("Browse…"), this);
    pathRow->addWidget(browseButton);
    form->addRow(tr("File:"), pathRow);

    for (const QByteArray &f : writableImageFormats())
        m_format->addItem(QString::fromLatin1(f).toUpper(), f);
    QByteArray format =
        initial.format.isEmpty() ? QFileInfo(initial.path).suffix().toLower().toLatin1() : initial.format;
    const int index = m_format->findData(format);
    m_format->setCurrentIndex(index >= 0 ? index : std::max(0, m_format->findData(QByteArray("png"))));
    form->addRow(tr("Format:"), m_format);

    for (QSpinBox *s : {m_width, m_height}) {
        s->setRange(1, kMaxExportSide);
        s->setSuffix(tr(" px"));
    }
    m_width->setValue(initial.width);
    m_height->setValue(initial.height);
    form->addRow(tr("Width:"), m_width);
    form->addRow(tr("Height:"), m_height);
    m_illumination->addItem(tr("local model (as the viewport shows it)"), false);
    m_illumination->addItem(tr("global illumination (path traced)"), true);
    m_illumination->setCurrentIndex(initial.global ? 1 : 0);
    m_illumination->setToolTip(tr("Global: CONTRACT §5 path traced on the CPU, the image phong-render "
                                  "--illumination global gives for the same size and paths per pixel"));
    form->addRow(tr("Illumination:"), m_illumination);
    for (int n : {1, 2, 4, 8})
        m_samples->addItem(n == 1 ? tr("off") : tr("%1×").arg(n), n);
    m_samples->setCurrentIndex(std::max(0, m_samples->findData(initial.samples)));
    form->addRow(tr("Multisampling:"), m_samples);
    m_paths->setRange(1, kMaxExportPaths);
    m_paths->setValue(std::clamp(initial.paths, 1, kMaxExportPaths));
    m_paths->setToolTip(tr("Paths per pixel of the path tracer (phong-render --samples)"));
    form->addRow(tr("Paths per pixel:"), m_paths);
    m_noise->setRange(0.0, 1.0);
    m_noise->setDecimals(4);
    m_noise->setSingleStep(0.001);
    m_noise->setSpecialValueText(tr("off (all paths)"));
    m_noise->setValue(std::max(0.0, initial.targetNoise));
    m_noise->setToolTip(tr("Stop before the last path once the noise estimate (RMS standard error of the "
                           "pixel means) is at most this; 0 = off"));
    form->addRow(tr("Or stop at noise ≤:"), m_noise);
    m_transparent->setChecked(initial.transparent);
    form->addRow(m_transparent);

    auto *buttons = new QDialogButtonBox(QDialogButtonBox::Save | QDialogButtonBox::Cancel, this);
    form->addRow(buttons);
    connect(buttons, &QDialogButtonBox::accepted, this, &QDialog::accept);
    connect(buttons, &QDialogButtonBox::rejected, this, &QDialog::reject);
    connect(browseButton, &QPushButton::clicked, this, &ExportDialog::browse);
    connect(m_format, &QComboBox::currentIndexChanged, this, &ExportDialog::formatChanged);
    connect(m_illumination, &QComboBox::currentIndexChanged, this, &ExportDialog::illuminationChanged);
    formatChanged();
    illuminationChanged();
}

void ExportDialog::illuminationChanged()
{
    const bool global = m_illumination->currentData().toBool();
    m_samples->setEnabled(!global);
    m_paths->setEnabled(global);
    m_noise->setEnabled(global);
}

void ExportDialog::formatChanged()
{
    const QByteArray format = m_format->currentData().toByteArray();
    const bool alpha = formatSupportsAlpha(format);
    m_transparent->setEnabled(alpha);
    if (!alpha)
        m_transparent->setChecked(false);
    // Keep the file name's suffix in step with the format.
    const QFileInfo info(m_path->text());
    if (!m_path->text().isEmpty() && info.suffix().toLower().toLatin1() != format)
        m_path->setText(info.path() + QLatin1Char('/') + info.completeBaseName() + QLatin1Char('.') +
                        QString::fromLatin1(format));
}

void ExportDialog::browse()
{
    const QString format = m_format->currentData().toString();
    const QString path = QFileDialog::getSaveFileName(this, tr("Export Image"), m_path->text(),
                                                      tr("%1 images (*.%2)").arg(format.toUpper(), format));
    if (!path.isEmpty())
        m_path->setText(path);
}

ExportSettings ExportDialog::settings() const
{
    ExportSettings s;
    s.path = m_path->text();
    s.format = m_format->currentData().toByteArray();
    s.width = m_width->value();
    s.height = m_height->value();
    s.samples = m_samples->currentData().toInt();
    s.global = m_illumination->currentData().toBool();
    s.paths = m_paths->value();
    s.targetNoise = m_noise->value();
    s.transparent = m_transparent->isChecked() && m_transparent->isEnabled();
    return s;
}

}  // namespace ui
