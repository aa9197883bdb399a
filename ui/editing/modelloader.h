#pragma once
// Loads model files (File → Import Model, dropped files, File geometry of an opened scene)
// through core::importModelIsolated (Assimp in a child process with a time limit) on a worker
// thread, with a progress dialog whose Cancel kills the import at once. The editor stays responsive; the document changes only
// when everything loaded, so a bad or cancelled model keeps the previous scene.
#include "core/io/modelimport.h"
#include "core/model/scene.h"

#include <QObject>
#include <QPointer>
#include <QString>
#include <QThreadPool>

#include <functional>
#include <memory>
#include <vector>

class QProgressDialog;
class QTimer;
class QWidget;

namespace ui {

class Document;

/// QSettings key of the model size cap in bytes (default core::defaultMaxModelFileBytes()).
inline constexpr char kMaxModelBytesKey[] = "models/maxFileBytes";

class ModelLoader : public QObject
{
    Q_OBJECT
public:
    /// Boxes (progress, errors) are parented to `dialogParent`.
    ModelLoader(Document *document, QWidget *dialogParent);
    /// Cancels a running import and waits for the worker, which returns within one poll
    /// (50 ms): Assimp runs in a child process (core::importModelIsolated) that is killed.
    ~ModelLoader() override;

    /// The size cap in force: QSettings kMaxModelBytesKey, else core::defaultMaxModelFileBytes().
    static std::uint64_t maxFileBytes();
    /// The crease angle of the next import: QSettings kImportCreaseAngleKey when within
    /// [0, 180], else core::kDefaultCreaseAngleDeg (30°). The new object's geometry keeps it.
    static double importCreaseAngleDeg();

    /// Imports `path` on the worker. Success: the document gets a new object with File geometry
    /// (path relative to the folder of `scenePath`, the scene's file, when below it, else
    /// absolute), the file's first
    /// material (or the default one), and the camera frames it (Document::setCamera); the
    /// file's own materials are announced by modelMaterials(). Failure: a box naming the file
    /// and Assimp's reason; a file above the size cap offers "Load anyway". False when a load
    /// is already running (nothing started).
    bool importModel(const QString &path, const QString &scenePath = {});
    /// Loads the meshes of every File object of `scene` (read from `scenePath`, against whose
    /// folder relative paths resolve) on the worker, then Document::setScene(scene, scenePath,
    /// meshes). Failure or cancel: a box (not for cancel), document unchanged. `done(ok)` is
    /// called in every case once the load ended. False when a load is already running.
    bool openScene(const core::Scene &scene, const QString &scenePath, std::function<void(bool)> done = {});

    bool busy() const { return m_job != nullptr; }
    /// Asks the running load to stop; its result is discarded even if it finished meanwhile.
    void cancel();
    /// The progress dialog of the running load (nullptr when idle).
    QProgressDialog *progressDialog() const { return m_progress; }

signals:
    /// A load ended: ok, or the one-line error ("cancelled" after cancel()).
    void finished(bool ok, const QString &error);
    /// A model was imported: the line for the status bar, naming the up axis used and why.
    void modelImported(const QString &statusLine);
    /// A model's own materials (non-empty list), offered as presets.
    void modelMaterials(const QString &modelFile, const std::vector<core::Material> &materials);

private:
    struct Job;
    static void runJob(Job *job);  // on the worker: touches nothing but the job
    bool start(std::shared_ptr<Job> job);
    void jobEnded();
    void fail(const QString &title, const QString &message, bool overCap);

    Document *m_document;
    QPointer<QWidget> m_dialogParent;
    std::shared_ptr<Job> m_job;
    QThreadPool m_pool;  // one worker: one load at a time (busy() refuses a second)
    QProgressDialog *m_progress = nullptr;
    QTimer *m_poll;
    /// A window-modal QProgressDialog::setValue runs the event loop, where the worker's queued
    /// finished() may arrive: jobEnded then waits (m_endPending) until setValue has returned,
    /// instead of deleting the dialog under it.
    bool m_inSetValue = false;
    bool m_endPending = false;
};

}  // namespace ui
