#pragma once
// File → Export Image and Edit → Copy Image: the one image-writing path of the editor
// (MainWindow::writeImage and `phong-editor --screenshot` forward to writeImageFile).
// Images come from the viewport's export path (GlRenderer::renderToImage), so a file shows
// what phong-render --backend gl gives for the same scene and size.
#include "core/model/image.h"
#include "ui/base/outcome.h"

#include <QByteArray>
#include <QDialog>
#include <QImage>
#include <QString>

class QCheckBox;
class QComboBox;
class QLineEdit;
class QSpinBox;

namespace ui {

class Document;
class Viewport;

/// Largest exported side, in pixels.
inline constexpr int kMaxExportSide = core::kMaxImageSide;  // the one limit (core/model/image.h)
/// Key of the PNG text chunk that holds the scene's JSON (core::writeScene).
inline constexpr char kSceneTextKey[] = "phong-scene";

struct ImageWriteOptions
{
    QByteArray format;         ///< QImageWriter format ("png", "jpeg", …); empty = from the suffix
    bool transparent = false;  ///< keep alpha (object coverage); PNG, TIFF and WebP only
    QString sceneJson;         ///< stored as the text chunk kSceneTextKey when not empty
    int quality = -1;          ///< QImageWriter quality, -1 = the format's default
};

/// True for formats whose files keep an alpha channel here: png, tif/tiff, webp.
bool formatSupportsAlpha(const QByteArray &format);
/// The formats QImageWriter can write, lower case, sorted, without duplicates.
QList<QByteArray> writableImageFormats();
/// 8-bit per CONTRACT §1 (floor(255·v + 0.5)); opaque RGB888 unless `transparent`, then RGBA8888
/// with alpha = coverage (0 where no object is, 255 on a fully covered pixel).
QImage toQImage(const core::Image &image, bool transparent);
/// Writes `image` atomically (QSaveFile: temporary file, then rename), so a failed write keeps
/// an old file at `path` intact. A failure says "PATH: reason".
Outcome<> writeImageFile(const core::Image &image, const QString &path, const ImageWriteOptions &options);

struct ExportSettings
{
    QString path;
    QByteArray format;  ///< empty = from the suffix of `path`
    int width = 800;
    int height = 600;
    int samples = 1;  ///< multisampling: 1, 2, 4 or 8
    bool transparent = false;
};

/// Renders the document's scene through the viewport's export path at settings' size and
/// samples and writes it with the scene's JSON in the text metadata.
Outcome<> exportImage(Viewport *viewport, const Document &document, const ExportSettings &settings);
/// Renders at the viewport's size (device pixels) and puts the image on the clipboard.
Outcome<> copyImageToClipboard(Viewport *viewport);

/// The options dialog of File → Export Image (path, format, size, samples, transparency).
class ExportDialog : public QDialog
{
    Q_OBJECT
public:
    ExportDialog(const ExportSettings &initial, QWidget *parent = nullptr);
    ExportSettings settings() const;

private:
    void formatChanged();
    void browse();

    QLineEdit *m_path;
    QComboBox *m_format;
    QSpinBox *m_width;
    QSpinBox *m_height;
    QComboBox *m_samples;
    QCheckBox *m_transparent;
};

}  // namespace ui
