#include "ui/panels/exportdialog.h"

#include "core/io/sceneio.h"
#include "ui/editing/document.h"
#include "ui/widgets/viewport.h"

#include <QCheckBox>
#include <QClipboard>
#include <QComboBox>
#include <QDialogButtonBox>
#include <QFileDialog>
#include <QFileInfo>
#include <QFormLayout>
#include <QGuiApplication>
#include <QHBoxLayout>
#include <QImageWriter>
#include <QLineEdit>
#include <QPushButton>
#include <QSaveFile>
#include <QSpinBox>

#include <algorithm>

namespace ui {

bool formatSupportsAlpha(const QByteArray &format)
{
    const QByteArray f = format.toLower();
    return f == "png" || f == "tif" || f == "tiff" || f == "webp";
}

QList<QByteArray> writableImageFormats()
{
    QList<QByteArray> formats;
    for (const QByteArray &f : QImageWriter::supportedImageFormats())
        formats << f.toLower();
    std::sort(formats.begin(), formats.end());
    formats.erase(std::unique(formats.begin(), formats.end()), formats.end());
    return formats;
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
        return fail(QStringLiteral("a transparent background needs PNG, TIFF or WebP, not '%1'")
                        .arg(QString::fromLatin1(format)));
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

Outcome<> exportImage(Viewport *viewport, const Document &document, const ExportSettings &settings)
{
    if (!core::imageSizeAllowed(settings.width, settings.height))
        return Failure {QStringLiteral("%1: size %2x%3 is outside 1..%4 a side or over %5 pixels")
                            .arg(settings.path)
                            .arg(settings.width)
                            .arg(settings.height)
                            .arg(kMaxExportSide)
                            .arg(core::kMaxImagePixels)};
    const Outcome<core::Image> image =
        viewport->renderToImage(settings.width, settings.height, settings.samples);
    if (!image)
        return Failure {QStringLiteral("%1: cannot render: %2").arg(settings.path, image.error())};
    ImageWriteOptions options;
    options.format = settings.format;
    options.transparent = settings.transparent;
    options.sceneJson = QString::fromStdString(core::writeScene(document.scene()));
    return writeImageFile(image.value(), settings.path, options);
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
    m_width(new QSpinBox(this)), m_height(new QSpinBox(this)), m_samples(new QComboBox(this)),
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
    for (int n : {1, 2, 4, 8})
        m_samples->addItem(n == 1 ? tr("off") : tr("%1×").arg(n), n);
    m_samples->setCurrentIndex(std::max(0, m_samples->findData(initial.samples)));
    form->addRow(tr("Multisampling:"), m_samples);
    m_transparent->setChecked(initial.transparent);
    form->addRow(m_transparent);

    auto *buttons = new QDialogButtonBox(QDialogButtonBox::Save | QDialogButtonBox::Cancel, this);
    form->addRow(buttons);
    connect(buttons, &QDialogButtonBox::accepted, this, &QDialog::accept);
    connect(buttons, &QDialogButtonBox::rejected, this, &QDialog::reject);
    connect(browseButton, &QPushButton::clicked, this, &ExportDialog::browse);
    connect(m_format, &QComboBox::currentIndexChanged, this, &ExportDialog::formatChanged);
    formatChanged();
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
    s.transparent = m_transparent->isChecked() && m_transparent->isEnabled();
    return s;
}

}  // namespace ui
