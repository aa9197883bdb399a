#include "ui/editing/modelloader.h"

#include "core/io/isolatedimport.h"
#include "core/io/sceneio.h"
#include "core/io/scenemeshes.h"
#include "core/view/framing.h"
#include "core/view/placement.h"
#include "core/view/scenebounds.h"
#include "ui/editing/dialogs.h"
#include "ui/editing/document.h"
#include "ui/editing/importplacement.h"
#include "ui/editing/settings.h"

#include <QDir>
#include <QFileInfo>
#include <QMetaObject>
#include <QProgressDialog>
#include <QTimer>

#include <atomic>
#include <cmath>
#include <filesystem>
#include <limits>

namespace ui {

struct ModelLoader::Job
{
    bool importOne = true;  // true: importModel; false: File objects of `scene`
    QString path;           // the model (import) or the scene file (scene)
    QString scenePath;      // import: the scene file relative paths are written against
    core::Scene scene;
    std::function<void(bool)> done;
    std::uint64_t maxBytes = core::defaultMaxModelFileBytes();
    double creaseAngleDeg = core::kDefaultCreaseAngleDeg;  // import: File > Import Crease Angle
    std::atomic<bool> cancel {false};
    std::atomic<int> permille {0};
    // Results, written by the worker, read after it finished.
    bool ok = false;
    QString error;
    QString failedFile;
    core::ImportedModel model;
    core::MeshList meshes;
};

std::uint64_t ModelLoader::maxFileBytes()
{
    const QVariant v = editorSettings()->value(QString::fromLatin1(kMaxModelBytesKey));
    bool ok = false;
    const qulonglong bytes = v.toULongLong(&ok);
    return ok && bytes > 0 ? std::uint64_t(bytes) : core::defaultMaxModelFileBytes();
}

double ModelLoader::importCreaseAngleDeg()
{
    bool ok = false;
    const double deg = editorSettings()->value(QLatin1String(kImportCreaseAngleKey)).toDouble(&ok);
    return ok && deg >= 0.0 && deg <= 180.0 ? deg : core::kDefaultCreaseAngleDeg;
}

ModelLoader::ModelLoader(Document *document, QWidget *dialogParent) :
    QObject(dialogParent), m_document(document), m_dialogParent(dialogParent), m_poll(new QTimer(this))
{
    m_pool.setMaxThreadCount(1);
    m_poll->setInterval(50);
    connect(m_poll, &QTimer::timeout, this, [this] {
        if (!m_job || !m_progress || m_inSetValue)
            return;
        m_inSetValue = true;
        m_progress->setValue(m_job->permille.load());
        m_inSetValue = false;
        if (m_endPending) {
            m_endPending = false;
            jobEnded();
        }
    });
}

ModelLoader::~ModelLoader()
{
    if (m_job)
        m_job->cancel = true;  // kills the import's child process: the worker ends at once
    m_pool.waitForDone();
}

bool ModelLoader::importModel(const QString &path, const QString &scenePath)
{
    auto job = std::make_shared<Job>();
    job->importOne = true;
    job->path = path;
    job->scenePath = scenePath;
    job->creaseAngleDeg = importCreaseAngleDeg();
    return start(std::move(job));
}

bool ModelLoader::openScene(const core::Scene &scene, const QString &scenePath,
                            std::function<void(bool)> done)
{
    auto job = std::make_shared<Job>();
    job->importOne = false;
    job->path = scenePath;
    job->scene = scene;
    job->done = std::move(done);
    return start(std::move(job));
}

void ModelLoader::cancel()
{
    if (m_job)
        m_job->cancel = true;
}

bool ModelLoader::start(std::shared_ptr<Job> job)
{
    if (m_job) {
        showError(m_dialogParent, tr("Model import"),
                  tr("%1: another model is still loading").arg(job->path));
        if (job->done)
            job->done(false);
        return false;
    }
    if (job->maxBytes == core::defaultMaxModelFileBytes())
        job->maxBytes = maxFileBytes();
    m_job = std::move(job);
    const QString name = QFileInfo(m_job->path).fileName();
    m_progress = new QProgressDialog(tr("Loading %1…").arg(name), tr("Cancel"), 0, 1000, m_dialogParent);
    m_progress->setWindowTitle(tr("Loading model"));
    m_progress->setWindowModality(Qt::WindowModal);
    m_progress->setMinimumDuration(300);  // fast loads never flash a dialog
    m_progress->setAutoReset(false);
    m_progress->setAutoClose(false);
    m_progress->setValue(0);
    connect(m_progress, &QProgressDialog::canceled, this, &ModelLoader::cancel);
    Job *raw = m_job.get();
    m_poll->start();
    m_pool.start([this, raw] {
        ModelLoader::runJob(raw);
        // Queued: jobEnded runs on this (the GUI) thread; the destructor waits for this task.
        QMetaObject::invokeMethod(this, &ModelLoader::jobEnded, Qt::QueuedConnection);
    });
    return true;
}

void ModelLoader::jobEnded()
{
    if (m_inSetValue) {
        m_endPending = true;  // finished() arrived inside setValue's event loop: end after it
        return;
    }
    m_poll->stop();
    m_pool.waitForDone();  // the task has posted its end: only its return is left
    delete m_progress;
    m_progress = nullptr;
    std::shared_ptr<Job> job = std::move(m_job);
    m_job.reset();

    bool ok = job->ok && !job->cancel;
    QString error = job->cancel ? QStringLiteral("cancelled") : job->error;
    if (!job->cancel && !ok) {
        const bool overCap = !job->failedFile.isEmpty() && QFileInfo(job->failedFile).size() >= 0 &&
                             std::uint64_t(QFileInfo(job->failedFile).size()) > job->maxBytes;
        const QString title = job->importOne ? tr("Cannot import model") : tr("Cannot open scene");
        if (overCap) {
            const DialogAnswer a = showDialog(
                m_dialogParent, {QMessageBox::Warning, title, errorLine(error), QMessageBox::Ok,
                                 QMessageBox::Ok, tr("Load anyway (ignore the size cap this once)")});
            if (a.checked) {
                auto retry = std::make_shared<Job>();
                retry->importOne = job->importOne;
                retry->path = job->path;
                retry->scenePath = job->scenePath;
                retry->scene = job->scene;
                retry->done = std::move(job->done);
                retry->maxBytes = std::numeric_limits<std::uint64_t>::max();
                retry->creaseAngleDeg = job->creaseAngleDeg;
                start(std::move(retry));
                return;
            }
        } else {
            showError(m_dialogParent, title, error);
        }
    }
    if (ok && job->importOne) {
        core::Scene scene = m_document->scene();
        core::MeshList meshes = m_document->objectMeshes();  // handles: the other meshes stay shared
        meshes.resize(scene.objects.size());
        core::Object object;
        const QFileInfo info(job->path);
        object.name = info.completeBaseName().toStdString();
        object.geometry.kind = core::GeometryKind::File;
        // Relative to the scene's folder when the model lies below it, so the pair can move.
        QString file = info.absoluteFilePath();
        if (!job->scenePath.isEmpty()) {
            const QDir sceneDir = QFileInfo(job->scenePath).absoluteDir();
            const QString rel = sceneDir.relativeFilePath(file);
            if (!rel.startsWith(QLatin1String("..")))
                file = rel;
        }
        object.geometry.file = file.toStdString();
        object.geometry.creaseAngleDeg = job->creaseAngleDeg;
        if (!job->model.materials.empty())
            object.material = job->model.materials.front();
        // CONTRACT §6: the model's texture files as the model's path (its "*N" images stay).
        for (core::TextureMap *map : {&object.material.kdMap, &object.material.ksMap})
            if (!map->empty() && map->path[0] != '*' && !job->scenePath.isEmpty()) {
                const QString rel = QFileInfo(job->scenePath)
                                        .absoluteDir()
                                        .relativeFilePath(QString::fromStdString(map->path));
                if (!rel.startsWith(QLatin1String("..")))
                    map->path = rel.toStdString();
            }
        // Normalise and frame (ui/importplacement.h), unless the user turned it off.
        const bool normalise = editorSettings()->value(QLatin1String(kNormaliseImportsKey), true).toBool();
        const core::ModelUpAxis up = chosenUpAxis(
            importUpAxisFromName(
                editorSettings()->value(QLatin1String(kImportUpAxisKey), QStringLiteral("auto")).toString().toStdString()),
            job->model.up);
        if (normalise)
            object.transform =
                normalisedPlacement(scene, meshes, job->model.boundsMin, job->model.boundsMax, up.axis);
        scene.objects.push_back(object);
        meshes.push_back(std::make_shared<const core::Mesh>(std::move(job->model.mesh)));
        m_document->setScene(scene, m_document->filePath(), std::move(meshes));
        // Framed with what it stands beside: every object but the floor (a floor several times
        // the size of the objects would make them look tiny).
        const core::Scene &placed = m_document->scene();
        const std::optional<core::Box> all =
            normalise ? core::worldBoxWithout(placed, m_document->objectMeshes(),
                                              core::floorObject(placed, m_document->objectMeshes()))
                      : std::nullopt;
        if (all)
            m_document->setCamera(core::frameBox(m_document->scene().camera, *all));  // all but the floor
        else
            m_document->setCamera(
                core::frameBox(m_document->scene().camera, {job->model.boundsMin, job->model.boundsMax}));
        m_document->setSelectedObject(int(m_document->scene().objects.size()) - 1);
        if (!job->model.materials.empty())
            emit modelMaterials(info.fileName(), job->model.materials);
        emit modelImported(normalise ? tr("Imported %1: up axis %2 (%3)")
                                           .arg(info.fileName(), QString::fromStdString(core::axisName(up.axis)),
                                                QString::fromStdString(up.source))
                                     : tr("Imported %1 as the file has it (Normalise Imported Models is off; "
                                          "its up axis would be %2: %3)")
                                           .arg(info.fileName(), QString::fromStdString(core::axisName(up.axis)),
                                                QString::fromStdString(up.source)));
    } else if (ok) {
        m_document->setScene(job->scene, job->path, std::move(job->meshes));
    }
    if (job->done)
        job->done(ok);
    emit finished(ok, ok ? QString() : error);
}

void ModelLoader::runJob(Job *job)
{
    core::ImportOptions options;
    options.maxFileBytes = job->maxBytes;
    options.creaseAngleDeg = job->creaseAngleDeg;
    if (job->importOne) {
        options.progress = [job](float f) {
            job->permille = int(std::lround(1000.0f * f));
            return !job->cancel.load();
        };
        core::IsolatedImportOptions iso;
        iso.import = options;
        iso.cancel = &job->cancel;
        auto model = core::importModelIsolated(job->path.toStdString(), iso);
        if (!model) {
            job->error = QString::fromStdString(model.error().message());
            job->failedFile = job->path;
            return;
        }
        job->model = std::move(model.value());
        job->ok = true;
        return;
    }
    core::SceneMeshOptions load;
    load.import.import = options;
    load.import.cancel = &job->cancel;
    load.progress = [job](float f) {
        job->permille = int(std::lround(1000.0 * double(f)));
        return !job->cancel.load();
    };
    core::SceneMeshFailure failed;
    core::Result<core::MeshList> meshes = core::loadSceneMeshes(
        job->scene, std::filesystem::path(job->path.toStdString()).parent_path().string(), load, &failed);
    if (!meshes) {
        if (failed.object == core::SceneMeshFailure::kNoObject)
            return;  // cancelled between two models: nothing failed
        job->error = QString::fromStdString(meshes.error().message());
        job->failedFile = QString::fromStdString(failed.path);
        return;
    }
    job->meshes = std::move(meshes).value();
    job->ok = true;
}

}  // namespace ui
