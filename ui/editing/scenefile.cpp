#include "ui/editing/scenefile.h"

#include "ui/editing/dialogs.h"
#include "ui/editing/document.h"
#include "ui/editing/modelloader.h"
#include "ui/editing/recoverystore.h"
#include "ui/editing/settings.h"

#include <QDir>
#include <QFileInfo>
#include <QMainWindow>
#include <QStatusBar>
#include <QTimer>

namespace ui {

namespace {

const QString kRecentKey = QStringLiteral("recentFiles");

bool hasFileObjects(const core::Scene &scene)
{
    for (const core::Object &o : scene.objects)
        if (o.geometry.kind == core::GeometryKind::File)
            return true;
    return false;
}

/// Calls `edit` on every path in `scene` that names a file relative to the scene's folder: the
/// File models and, by CONTRACT §6, the texture maps ("*N" names an image inside a model).
template <typename Edit>
void forEachFilePath(core::Scene &scene, const Edit &edit)
{
    for (core::Object &o : scene.objects) {
        if (o.geometry.kind == core::GeometryKind::File)
            edit(o.geometry.file);
        for (core::TextureMap *map : {&o.material.kdMap, &o.material.ksMap})
            if (!map->empty() && map->path[0] != '*')
                edit(map->path);
    }
}

}  // namespace

SceneFile::SceneFile(Document *document, ModelLoader *loader, QMainWindow *window) :
    QObject(window), m_window(window), m_document(document), m_loader(loader),
    m_recovery(new RecoveryStore(this)), m_autosave(new QTimer(this)), m_debounce(new QTimer(this)),
    m_savedScene(document->scene())
{
    m_path = m_document->filePath();
    m_docPathSeen = m_path;
    connect(m_document, &Document::changed, this, [this] {
        updateTitle();
        m_debounce->start();
    });
    connect(m_document, &Document::sceneReplaced, this, &SceneFile::documentReplaced);
    m_autosave->setInterval(kAutosaveIntervalMs);
    connect(m_autosave, &QTimer::timeout, this, &SceneFile::writeRecovery);
    m_autosave->start();
    m_debounce->setSingleShot(true);
    m_debounce->setInterval(kAutosaveDebounceMs);
    connect(m_debounce, &QTimer::timeout, this, &SceneFile::writeRecovery);
    // A failed autosave is said in the status bar, and in a box the first time in a row.
    connect(m_recovery, &RecoveryStore::writeFailed, this, [this](const QString &message) {
        const QString line = errorLine(tr("Autosave failed: %1").arg(message));
        m_window->statusBar()->showMessage(line);
        if (!m_autosaveFailing)
            showError(m_window, tr("Autosave failed"), line);
        m_autosaveFailing = true;
    });
    connect(m_recovery, &RecoveryStore::writeSucceeded, this, [this] {
        if (m_autosaveFailing)
            m_window->statusBar()->clearMessage();
        m_autosaveFailing = false;
    });
    updateTitle();
}

SceneFile::~SceneFile()
{
    removeRecovery();
}

bool SceneFile::isModified() const
{
    return m_forceModified || !(m_document->scene() == m_savedScene);
}

void SceneFile::updateTitle()
{
    const QString name = m_path.isEmpty() ? tr("Untitled") : QFileInfo(m_path).fileName();
    m_window->setWindowTitle(tr("%1[*] — Phong Editor").arg(name));
    m_window->setWindowModified(isModified());
}

void SceneFile::documentReplaced()
{
    // Someone else installed a scene from a file (MainWindow::openScene, main.cpp): that file
    // is now ours. Replacements that keep the path (undo of a structural edit) are edits.
    if (m_document->filePath() != m_docPathSeen)
        markSaved(m_document->filePath(), false);
    updateTitle();
}

void SceneFile::markSaved(const QString &path, bool dropRecovery)
{
    m_path = path;
    m_docPathSeen = m_document->filePath();
    m_savedScene = m_document->scene();
    m_forceModified = false;
    if (!path.isEmpty())
        addRecent(path);
    if (dropRecovery)
        removeRecovery();
    updateTitle();
}

bool SceneFile::maybeSave()
{
    if (!isModified())
        return true;
    const QString name = m_path.isEmpty() ? tr("Untitled") : QFileInfo(m_path).fileName();
    const DialogAnswer a =
        showDialog(m_window, {QMessageBox::Warning,
                              tr("Unsaved changes"),
                              tr("Save the changes to %1?").arg(name),
                              QMessageBox::Save | QMessageBox::Discard | QMessageBox::Cancel,
                              QMessageBox::Save,
                              {}});
    if (a.button == QMessageBox::Save)
        return save();
    return a.button == QMessageBox::Discard;
}

bool SceneFile::newSceneFrom(const core::Scene &scene)
{
    if (!maybeSave())
        return false;
    m_docPathSeen = QString();
    m_document->setScene(scene, {}, {});
    markSaved({});
    return true;
}

bool SceneFile::openScene(const QString &path)
{
    if (m_loader->busy()) {
        showError(m_window, tr("Cannot open scene"), tr("%1: a model is still loading").arg(path));
        return false;
    }
    if (!maybeSave())
        return false;
    const core::Result<core::Scene> scene = core::readSceneFile(path.toStdString(), m_resolver);
    if (!scene) {
        showError(m_window, tr("Cannot open scene"), QString::fromStdString(scene.error().message()));
        return false;
    }
    const QString absolute = QFileInfo(path).absoluteFilePath();
    if (!hasFileObjects(scene.value())) {
        m_docPathSeen = absolute;
        m_document->setScene(scene.value(), absolute, {});
        markSaved(absolute);
        return true;
    }
    m_docPathSeen = absolute;  // set before the loader installs the scene
    return m_loader->openScene(scene.value(), absolute, [this, absolute](bool ok) {
        if (ok)
            markSaved(absolute);
        else
            m_docPathSeen = m_document->filePath();
    });
}

bool SceneFile::save()
{
    if (!m_path.isEmpty())
        return saveAs(m_path);
    const QString path = m_savePathPrompt ? m_savePathPrompt() : QString();
    return !path.isEmpty() && saveAs(path);
}

bool SceneFile::saveAs(const QString &target)
{
    const QString path = QFileInfo(target).absoluteFilePath();
    core::Scene scene = m_document->scene();
    // Relative File paths follow the scene to its new folder: resolved against the old file,
    // then made relative to the new one (absolute when outside it).
    bool rebased = false;
    const QDir newDir = QFileInfo(path).absoluteDir();
    const auto rebase = [&](std::string &file) {
        if (QDir::isAbsolutePath(QString::fromStdString(file)))
            return;
        const QString abs =
            QFileInfo(QString::fromStdString(core::resolveScenePath(m_path.toStdString(), file))).absoluteFilePath();
        QString rel = newDir.relativeFilePath(abs);
        if (rel.startsWith(QLatin1String("..")))
            rel = abs;
        if (rel.toStdString() != file) {
            file = rel.toStdString();
            rebased = true;
        }
    };
    forEachFilePath(scene, rebase);
    const core::Result<void> saved = core::saveSceneFile(scene, path.toStdString());
    if (!saved) {
        showError(m_window, tr("Cannot save scene"), QString::fromStdString(saved.error().message()));
        return false;
    }
    if (rebased) {
        // The document must say what the file says (a new history: the paths changed meaning).
        m_docPathSeen = path;
        m_document->setSceneSharing(scene, path, m_document->meshSet());  // the same meshes, not a copy
    }
    markSaved(path);
    return true;
}

bool SceneFile::closing()
{
    if (!maybeSave())
        return false;
    removeRecovery();
    m_forceModified = false;
    return true;
}

QStringList SceneFile::recentFiles() const
{
    return editorSettings()->value(kRecentKey).toStringList();
}

void SceneFile::clearRecentFiles()
{
    editorSettings()->remove(kRecentKey);
}

void SceneFile::addRecent(const QString &path)
{
    QStringList list = recentFiles();
    list.removeAll(path);
    list.prepend(path);
    while (list.size() > kMaxRecentFiles)
        list.removeLast();
    editorSettings()->setValue(kRecentKey, list);
}

QString SceneFile::recoveryPath() const
{
    return m_recovery->path();
}

bool SceneFile::writeRecovery()
{
    if (!isModified()) {
        removeRecovery();
        return false;
    }
    // Absolute model paths: the recovery file lives elsewhere than the scene.
    core::Scene scene = m_document->scene();
    const auto absolute = [&](std::string &file) {
        file = QFileInfo(QString::fromStdString(core::resolveScenePath(m_path.toStdString(), file)))
                   .absoluteFilePath()
                   .toStdString();
    };
    forEachFilePath(scene, absolute);
    m_recovery->save(scene, m_path);  // serialised and written on the store's own thread
    return true;
}

void SceneFile::removeRecovery()
{
    m_recovery->remove();
}

void SceneFile::flushRecovery()
{
    m_recovery->flush();
}

bool SceneFile::offerRecovery()
{
    // Only files whose instance is gone: a live editor's autosave is its own business.
    const QList<RecoveryStore::Orphan> orphans = RecoveryStore::orphans();
    if (orphans.isEmpty())
        return false;
    const RecoveryStore::Orphan orphan = orphans.front();
    const QString origin = orphan.origin;
    const QString when = orphan.when.toString(Qt::TextDate);
    const DialogAnswer a = showDialog(
        m_window,
        {QMessageBox::Question,
         tr("Recover unsaved work"),
         tr("Phong Editor did not exit cleanly. Restore the unsaved scene%1 from %2?")
             .arg(origin.isEmpty() ? QString() : tr(" (%1)").arg(QFileInfo(origin).fileName()), when),
         QMessageBox::Yes | QMessageBox::No,
         QMessageBox::Yes,
         {}});
    if (a.button != QMessageBox::Yes) {
        RecoveryStore::discard(orphan.path);
        return false;
    }
    // A recovery that cannot be restored is kept (never offered again) and its place named.
    const auto keep = [this](const QString &path, const QString &why) {
        const QString kept = RecoveryStore::keepFailed(path);
        showError(m_window, tr("Cannot recover"),
                  kept.isEmpty() ? why : tr("The unsaved work is kept in %1. %2").arg(kept, why));
    };
    const core::Result<core::Scene> scene = core::readSceneFile(orphan.path.toStdString(), m_resolver);
    if (!scene) {
        keep(orphan.path, QString::fromStdString(scene.error().message()));
        return false;
    }
    const QString orphanPath = orphan.path;
    const auto restored = [this, origin, orphanPath] {
        markSaved(origin);
        // Not what the file holds: modified until saved; this instance's own autosave holds
        // it from now on, so the orphan goes.
        m_forceModified = true;
        writeRecovery();
        RecoveryStore::discard(orphanPath);
        updateTitle();
    };
    m_docPathSeen = origin;
    if (!hasFileObjects(scene.value())) {
        m_document->setScene(scene.value(), origin, {});
        restored();
        return true;
    }
    return m_loader->openScene(scene.value(), origin, [restored, keep, orphanPath](bool ok) {
        if (ok)
            restored();
        else
            keep(orphanPath, tr("its models could not be loaded"));
    });
}

}  // namespace ui
