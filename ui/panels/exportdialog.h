#pragma once
// File → Export Image and Edit → Copy Image: the one image-writing path of the editor
// (MainWindow::writeImage and `phong-editor --screenshot` forward to writeImageFile).
// Images come from the viewport's export path (GlRenderer::renderToImage), so a file shows
// what phong-render --backend gl gives for the same scene and size.
#include "core/io/floatimage.h"
#include "core/model/image.h"
#include "ui/base/outcome.h"

#include "core/cpu/pathtracer.h"
#include "core/model/meshset.h"
#include "core/model/scene.h"

#include <QByteArray>
#include <QDialog>
#include <QImage>
#include <QString>

#include <atomic>
#include <functional>

class QCheckBox;
class QComboBox;
class QDoubleSpinBox;
class QLineEdit;
class QSpinBox;

namespace ui {

class Document;
class Viewport;

/// Largest exported side, in pixels.
inline constexpr int kMaxExportSide = core::kMaxImageSide;  // the one limit (core/model/image.h)
/// Most paths per pixel of a global export (phong-render's --samples limit under global).
inline constexpr int kMaxExportPaths = 65536;
/// Key of the PNG text chunk that holds the scene's JSON (core::writeScene).
inline constexpr char kSceneTextKey[] = "phong-scene";

struct ImageWriteOptions
{
    QByteArray format;         ///< QImageWriter format ("png", "jpeg", …); empty = from the suffix
    bool transparent = false;  ///< keep alpha (object coverage); PNG, TIFF and WebP only
    QString sceneJson;         ///< stored as the text chunk kSceneTextKey when not empty
    int quality = -1;          ///< QImageWriter quality, -1 = the format's default
    core::FloatImageInfo floatInfo;  ///< exr: what its header records (samples, scene, encoding)
};

/// True for formats whose files keep an alpha channel here: png, tif/tiff, webp, exr.
bool formatSupportsAlpha(const QByteArray &format);
/// True for exr and pfm: CONTRACT §3's float files, written from the linear, unclamped pixel
/// means (GlRenderer::ImageValues::Linear, PathTracer::meanRadiance) by core's writer.
bool isFloatFormat(const QByteArray &format);
/// What an .exr of `scene` at width × height records: `samples` per pixel of a sequence over
/// `strata` cells, the scene's fingerprint and encoding (phong-render's header for the same render).
core::FloatImageInfo floatInfoOf(const core::Scene &scene, int width, int height, int samples, int strata);
/// The formats QImageWriter can write and the float formats, lower case, sorted, without
/// duplicates.
QList<QByteArray> writableImageFormats();
/// 8-bit per CONTRACT §1 (floor(255·v + 0.5)); opaque RGB888 unless `transparent`, then RGBA8888
/// with alpha = coverage (0 where no object is, 255 on a fully covered pixel).
QImage toQImage(const core::Image &image, bool transparent);
/// Writes `image` atomically (QSaveFile: temporary file, then rename), so a failed write keeps
/// an old file at `path` intact. A failure says "PATH: reason". A float format (isFloatFormat)
/// writes the image's values as they are — the linear means — through core::writeFloatImageFile,
/// RGB, plus the coverage as A in an .exr when `transparent`.
Outcome<> writeImageFile(const core::Image &image, const QString &path, const ImageWriteOptions &options);

struct ExportSettings
{
    QString path;
    QByteArray format;  ///< empty = from the suffix of `path`
    int width = 800;
    int height = 600;
    int samples = 1;  ///< multisampling: 1, 2, 4 or 8
    bool transparent = false;
    /// CONTRACT §5: "global illumination (path traced)" instead of the viewport's local model.
    bool global = false;
    int paths = 256;           ///< global: paths per pixel (the most, with a noise target)
    double targetNoise = 0.0;  ///< global: stop once the noise estimate is at most this (0: off)
};

/// The settings File → Export Image opened with last time (the editor's settings store, keys
/// export/…), over `defaults` for what was never saved; and saving them for the next time.
ExportSettings loadExportSettings(const ExportSettings &defaults);
void saveExportSettings(const ExportSettings &settings);

/// Runs `work` on a worker thread while the GUI stays live; from half a second on a progress
/// dialog over `parent` shows `label`, `done()` of `total` (0: busy) and a Cancel button,
/// which sets the flag `work` is given. True if the work ran to its end (not cancelled).
bool runWithProgress(QWidget *parent, const QString &label, int total,
                     const std::function<void(const std::atomic<bool> &cancel, std::atomic<int> &done)> &work);

/// Renders the document's scene through the viewport's export path at settings' size and
/// samples and writes it with the scene's JSON in the text metadata (the writing on a worker,
/// with progress and Cancel over `parent` when it takes more than half a second).
Outcome<> exportImage(Viewport *viewport, const Document &document, const ExportSettings &settings,
                      QWidget *parent = nullptr);

/// CONTRACT §5: `scene` path traced at width × height with `paths` paths per pixel — the image
/// phong-render gives for the same scene, size and --samples. Without a noise target it is
/// phong-render's render, core::renderPathTracedRows (bounded memory: the image and a few rows;
/// `progress` hears the paths per pixel of the rows done, then the final stats); with
/// `targetNoise` > 0 core::PathTracer's passes (113 bytes a pixel), stopping once the noise
/// estimate is at most that (after 4 passes), `progress` after every pass. `cancel` stops
/// between rows.
/// `linear`: the pixels hold the mean linear radiance (PathTracer::meanRadiance), unclamped.
core::Image renderGlobalImage(const core::Scene &scene, const core::MeshList &meshes, int width, int height,
                              int paths, double targetNoise = 0.0, const std::atomic<bool> *cancel = nullptr,
                              const std::function<void(const core::PathTraceStats &)> &progress = {},
                              bool linear = false);
/// Writes a path-traced image as phong-render does (opaque, core::writeImageFile), so both
/// commands give the same file byte for byte.
Outcome<> writeGlobalImageFile(core::Image image, const QString &path);
/// File → Export Image with "global illumination (path traced)": the document's scene with
/// the global model at settings' size, paths and noise target, on a worker with progress and
/// Cancel over `parent`. Cancelled: nothing is written. Gives the summary line (paths, noise).
Outcome<QString> exportGlobalImage(const Document &document, const ExportSettings &settings, QWidget *parent);
/// Renders at the viewport's size (device pixels) and puts the image on the clipboard.
Outcome<> copyImageToClipboard(Viewport *viewport);

/// The options dialog of File → Export Image (path, format, size, illumination — local with
/// its multisampling, or global with paths per pixel and a noise target — and transparency).
class ExportDialog : public QDialog
{
    Q_OBJECT
public:
    ExportDialog(const ExportSettings &initial, QWidget *parent = nullptr);
    ExportSettings settings() const;

    QComboBox *illuminationControl() const { return m_illumination; }

private:
    void formatChanged();
    void illuminationChanged();
    void browse();

    QLineEdit *m_path;
    QComboBox *m_format;
    QSpinBox *m_width;
    QSpinBox *m_height;
    QComboBox *m_illumination;
    QComboBox *m_samples;
    QSpinBox *m_paths;
    QDoubleSpinBox *m_noise;
    QCheckBox *m_transparent;
};

}  // namespace ui
