#include "ui/filecontroller.h"

#include "ui/editing/recoverystore.h"

#include "core/io/modelimport.h"
#include "core/io/sceneio.h"
#include "core/model/scenepresets.h"
#include "ui/editing/dialogs.h"
#include "ui/editing/document.h"
#include "ui/editing/importplacement.h"
#include "ui/editing/modelloader.h"
#include "ui/editing/settings.h"
#include "ui/panels/exportdialog.h"
#include "ui/panels/globalview.h"
#include "ui/panels/presetbrowser.h"
#include "ui/widgets/viewport.h"

#include <QApplication>
#include <QDateTime>
#include <QDir>
#include <QDockWidget>
#include <QDragEnterEvent>
#include <QDropEvent>
#include <QFile>
#include <QFileDialog>
#include <QFileInfo>
#include <QJsonDocument>
#include <QJsonObject>
#include <QMainWindow>
#include <QMenu>
#include <QMimeData>
#include <QStandardPaths>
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

// The "format" member of a JSON object file ("" otherwise); reads at most the scene cap.
QString jsonFormat(const QString &path)
{
    QFile f(path);
    if (!f.open(QIODevice::ReadOnly))
        return {};
    const QJsonDocument doc = QJsonDocument::fromJson(f.read(qint64(core::kMaxSceneFileBytes) + 1));
    return doc.isObject() ? doc.object().value(QStringLiteral("format")).toString() : QString();
}

// The menu of the menu bar titled `title` (ignoring '&'), created when there is none.
}  // namespace

FileController::FileController(const WindowParts &parts) :
    QObject(parts.window), m_window(parts.window), m_viewport(parts.viewport), m_fileMenu(parts.fileMenu),
    m_editMenu(parts.editMenu), m_document(parts.document),
    m_presets(new PresetBrowser(parts.document, parts.window)),
    m_loader(new ModelLoader(parts.document, parts.window)), m_recovery(new RecoveryStore(this)),
    m_autosave(new QTimer(this)), m_debounce(new QTimer(this)), m_savedScene(parts.document->scene())
{
    m_path = m_document->filePath();
    m_docPathSeen = m_path;
    auto *dock = new QDockWidget(tr("Presets"), parts.window);
    dock->setObjectName(QStringLiteral("presetDock"));
    dock->setWidget(m_presets);
    parts.window->addDockWidget(Qt::RightDockWidgetArea, dock);
    // A tab beside the Material dock: stacked, it would make the window taller than the
    // viewport's 800x600 size hint asks for.
    if (QDockWidget *material = parts.materialDock) {
        parts.window->tabifyDockWidget(material, dock);
        material->raise();
    }

    buildMenus();
    parts.window->setAcceptDrops(true);
    parts.window->installEventFilter(this);

    connect(m_loader, &ModelLoader::modelMaterials, m_presets, &PresetBrowser::addModelMaterials);
    connect(m_document, &Document::changed, this, [this] {
        updateTitle();
        m_debounce->start();
    });
    connect(m_document, &Document::sceneReplaced, this, &FileController::documentReplaced);
    m_autosave->setInterval(kAutosaveIntervalMs);
    connect(m_autosave, &QTimer::timeout, this, &FileController::writeRecovery);
    m_autosave->start();
    m_debounce->setSingleShot(true);
    m_debounce->setInterval(kAutosaveDebounceMs);
    connect(m_debounce, &QTimer::timeout, this, &FileController::writeRecovery);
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

FileController::~FileController()
{
    removeRecovery();
}

void FileController::buildMenus()
{
    QMenu *file = m_fileMenu;
    file->addAction(tr("&New"), QKeySequence::New, this, &FileController::newScene);
    QMenu *presets = file->addMenu(tr("New from &Preset"));
    presets->setObjectName(QStringLiteral("scenePresetMenu"));
    for (const core::ScenePreset &p : core::scenePresets()) {
        QAction *a = presets->addAction(QString::fromUtf8(p.name.data(), qsizetype(p.name.size())));
        a->setToolTip(QString::fromUtf8(p.what.data(), qsizetype(p.what.size())));
        a->setStatusTip(a->toolTip());
        connect(a, &QAction::triggered, this, [this, make = p.make] { newSceneFrom(make()); });
    }
    file->addAction(tr("&Open…"), QKeySequence::Open, this, &FileController::openDialog);
    m_recentMenu = file->addMenu(tr("Open &Recent"));
    connect(m_recentMenu, &QMenu::aboutToShow, this, &FileController::rebuildRecentMenu);
    rebuildRecentMenu();
    file->addAction(tr("&Save"), QKeySequence::Save, this, &FileController::save);
    file->addAction(tr("Save &As…"), QKeySequence::SaveAs, this, &FileController::saveAsDialog);
    file->addSeparator();
    file->addAction(tr("&Import Model…"), QKeySequence(tr("Ctrl+I")), this,
                    &FileController::importModelDialog);
    QAction *normalise = file->addAction(tr("&Normalise Imported Models"));
    normalise->setObjectName(QStringLiteral("normaliseImportsAction"));
    normalise->setCheckable(true);
    normalise->setChecked(editorSettings()->value(QLatin1String(kNormaliseImportsKey), true).toBool());
    normalise->setToolTip(
        tr("On import: turn Z-up models (3DS, STL) upright, size them like the scene's objects, "
           "place them beside them, frame the view and select the model"));
    connect(normalise, &QAction::toggled, this,
            [](bool on) { editorSettings()->setValue(QLatin1String(kNormaliseImportsKey), on); });
    file->addAction(tr("&Export Image…"), QKeySequence(tr("Ctrl+E")), this,
                    &FileController::exportImageDialog);
    file->addSeparator();
    // close() rather than quit(): the close event brings the unsaved-changes prompt.
    file->addAction(tr("&Quit"), QKeySequence::Quit, m_window, &QWidget::close);
    m_editMenu->addAction(tr("&Copy Image"), QKeySequence(tr("Ctrl+Shift+C")), this,
                          &FileController::copyImage);
}

bool FileController::isModified() const
{
    return m_forceModified || !(m_document->scene() == m_savedScene);
}

void FileController::updateTitle()
{
    const QString name = m_path.isEmpty() ? tr("Untitled") : QFileInfo(m_path).fileName();
    m_window->setWindowTitle(tr("%1[*] — Phong Editor").arg(name));
    m_window->setWindowModified(isModified());
}

void FileController::documentReplaced()
{
    // Someone else installed a scene from a file (MainWindow::openScene, main.cpp): that file
    // is now ours. Replacements that keep the path (undo of a structural edit) are edits.
    if (m_document->filePath() != m_docPathSeen)
        markSaved(m_document->filePath(), false);
    updateTitle();
}

void FileController::markSaved(const QString &path, bool dropRecovery)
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

bool FileController::maybeSave()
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

bool FileController::newScene()
{
    return newSceneFrom(core::defaultScene());
}

bool FileController::newSceneFrom(const core::Scene &scene)
{
    if (!maybeSave())
        return false;
    m_docPathSeen = QString();
    m_document->setScene(scene, {}, {});
    markSaved({});
    return true;
}

bool FileController::openScene(const QString &path)
{
    if (m_loader->busy()) {
        showError(m_window, tr("Cannot open scene"), tr("%1: a model is still loading").arg(path));
        return false;
    }
    if (!maybeSave())
        return false;
    const core::MaterialResolver resolver = [this](const std::string &name) {
        return m_presets->findUserMaterial(name);
    };
    const core::Result<core::Scene> scene = core::readSceneFile(path.toStdString(), resolver);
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

bool FileController::save()
{
    if (m_path.isEmpty())
        return saveAsDialog();
    return saveAs(m_path);
}

bool FileController::saveAs(const QString &target)
{
    const QString path = QFileInfo(target).absoluteFilePath();
    core::Scene scene = m_document->scene();
    // Relative File paths follow the scene to its new folder: resolved against the old file,
    // then made relative to the new one (absolute when outside it).
    bool rebased = false;
    const QDir newDir = QFileInfo(path).absoluteDir();
    for (core::Object &o : scene.objects) {
        if (o.geometry.kind != core::GeometryKind::File ||
            QDir::isAbsolutePath(QString::fromStdString(o.geometry.file)))
            continue;
        const QString abs =
            QFileInfo(QString::fromStdString(core::resolveScenePath(m_path.toStdString(), o.geometry.file)))
                .absoluteFilePath();
        QString rel = newDir.relativeFilePath(abs);
        if (rel.startsWith(QLatin1String("..")))
            rel = abs;
        if (rel.toStdString() != o.geometry.file) {
            o.geometry.file = rel.toStdString();
            rebased = true;
        }
    }
    const core::Result<void> saved = core::saveSceneFile(scene, path.toStdString());
    if (!saved) {
        showError(m_window, tr("Cannot save scene"), QString::fromStdString(saved.error().message()));
        return false;
    }
    if (rebased) {
        // The document must say what the file says (a new history: the paths changed meaning).
        m_docPathSeen = path;
        m_document->setScene(scene, path, m_document->objectMeshes());
    }
    markSaved(path);
    return true;
}

bool FileController::openFile(const QString &path)
{
    const QFileInfo info(path);
    const QString suffix = info.suffix().toLower();
    if (!info.isFile()) {
        showError(m_window, tr("Cannot open file"), tr("%1: not a readable file").arg(path));
        return false;
    }
    if (suffix == QLatin1String("json")) {
        const QString format = jsonFormat(path);
        if (format == QLatin1String("phong-scene"))
            return openScene(path);
        if (format == QLatin1String("phong-material") || format == QLatin1String("phong-lights")) {
            const auto imported = m_presets->importPresetFile(path);
            if (!imported) {
                showError(m_window, tr("Cannot import preset"), imported.error());
                return false;
            }
            const auto kind = format == QLatin1String("phong-lights") ? PresetBrowser::Kind::UserLights
                                                                      : PresetBrowser::Kind::UserMaterial;
            if (const PresetBrowser::Preset *p = m_presets->find(kind, imported.value()))
                m_presets->apply(*p);
            return true;
        }
        showError(m_window, tr("Cannot open file"),
                  format.isEmpty()
                      ? tr("%1: not a JSON object with a \"format\"").arg(path)
                      : tr("%1: format \"%2\" is not phong-scene, phong-material or phong-lights")
                            .arg(path, format));
        return false;
    }
    if (suffix == QLatin1String("mtl")) {
        if (const auto imported = m_presets->importMtl(path); !imported) {
            showError(m_window, tr("Cannot import MTL"), imported.error());
            return false;
        }
        return true;
    }
    if (core::isModelFileSupported(path.toStdString()))
        return m_loader->importModel(path, m_path);
    showError(m_window, tr("Cannot open file"),
              tr("%1: unsupported file type (scenes and presets .json, materials .mtl, models %2)")
                  .arg(path, QString::fromStdString(core::supportedModelExtensions())));
    return false;
}

QStringList FileController::recentFiles() const
{
    return editorSettings()->value(kRecentKey).toStringList();
}

void FileController::addRecent(const QString &path)
{
    QStringList list = recentFiles();
    list.removeAll(path);
    list.prepend(path);
    while (list.size() > kMaxRecentFiles)
        list.removeLast();
    editorSettings()->setValue(kRecentKey, list);
}

void FileController::rebuildRecentMenu()
{
    m_recentMenu->clear();
    const QStringList list = recentFiles();
    for (int i = 0; i < list.size(); ++i) {
        const QString path = list[i];
        QAction *a =
            m_recentMenu->addAction(QStringLiteral("&%1 %2").arg(i + 1).arg(QFileInfo(path).fileName()));
        a->setToolTip(path);
        connect(a, &QAction::triggered, this, [this, path] { openScene(path); });
    }
    if (!list.isEmpty())
        m_recentMenu->addSeparator();
    QAction *clear =
        m_recentMenu->addAction(tr("Clear List"), this, [] { editorSettings()->remove(kRecentKey); });
    clear->setEnabled(!list.isEmpty());
}

QString FileController::recoveryPath() const
{
    return m_recovery->path();
}

bool FileController::writeRecovery()
{
    if (!isModified()) {
        removeRecovery();
        return false;
    }
    // Absolute model paths: the recovery file lives elsewhere than the scene.
    core::Scene scene = m_document->scene();
    for (core::Object &o : scene.objects)
        if (o.geometry.kind == core::GeometryKind::File)
            o.geometry.file = QFileInfo(QString::fromStdString(
                                            core::resolveScenePath(m_path.toStdString(), o.geometry.file)))
                                  .absoluteFilePath()
                                  .toStdString();
    m_recovery->save(scene, m_path);  // serialised and written on the store's own thread
    return true;
}

void FileController::removeRecovery()
{
    m_recovery->remove();
}

void FileController::flushRecovery()
{
    m_recovery->flush();
}

bool FileController::offerRecovery()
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
    const core::MaterialResolver resolver = [this](const std::string &name) {
        return m_presets->findUserMaterial(name);
    };
    const core::Result<core::Scene> scene = core::readSceneFile(orphan.path.toStdString(), resolver);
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

bool FileController::eventFilter(QObject *watched, QEvent *event)
{
    if (watched == m_window) {
        switch (event->type()) {
        case QEvent::Close:
            if (!maybeSave()) {
                event->ignore();
                return true;
            }
            removeRecovery();
            m_forceModified = false;
            break;
        case QEvent::DragEnter: {
            auto *e = static_cast<QDragEnterEvent *>(event);
            if (e->mimeData()->hasUrls()) {
                for (const QUrl &url : e->mimeData()->urls())
                    if (url.isLocalFile()) {
                        e->acceptProposedAction();
                        return true;
                    }
            }
            break;
        }
        case QEvent::Drop: {
            auto *e = static_cast<QDropEvent *>(event);
            if (!e->mimeData()->hasUrls())
                break;
            e->acceptProposedAction();
            for (const QUrl &url : e->mimeData()->urls())
                if (url.isLocalFile())
                    openFile(url.toLocalFile());
            return true;
        }
        default:
            break;
        }
    }
    return QObject::eventFilter(watched, event);
}

void FileController::openDialog()
{
    const QString path =
        QFileDialog::getOpenFileName(m_window, tr("Open Scene"), QFileInfo(m_path).absolutePath(),
                                     tr("Phong scenes (*.json);;All files (*)"));
    if (!path.isEmpty())
        openScene(path);
}

bool FileController::saveAsDialog()
{
    const QString path = QFileDialog::getSaveFileName(
        m_window, tr("Save Scene As"), m_path.isEmpty() ? QStringLiteral("scene.json") : m_path,
        tr("Phong scenes (*.json)"));
    return !path.isEmpty() && saveAs(path);
}

void FileController::importModelDialog()
{
    QString filter = QString::fromStdString(core::supportedModelExtensions());
    filter.replace(QLatin1Char(';'), QLatin1Char(' '));
    const QString path =
        QFileDialog::getOpenFileName(m_window, tr("Import Model"), QFileInfo(m_path).absolutePath(),
                                     tr("Models (%1);;All files (*)").arg(filter));
    if (!path.isEmpty())
        m_loader->importModel(path, m_path);
}

void FileController::exportImageDialog()
{
    ExportSettings initial;
    const qreal dpr = m_viewport->devicePixelRatioF();
    initial.width = std::clamp(int(m_viewport->width() * dpr), 1, kMaxExportSide);
    initial.height = std::clamp(int(m_viewport->height() * dpr), 1, kMaxExportSide);
    initial.path = !m_lastExportPath.isEmpty() ? m_lastExportPath
                   : m_path.isEmpty()          ? QDir::home().filePath(QStringLiteral("render.png"))
                                               : QFileInfo(m_path).absoluteDir().filePath(
                                                     QFileInfo(m_path).completeBaseName() + QStringLiteral(".png"));
    ExportDialog dialog(initial, m_window);
    if (dialog.exec() != QDialog::Accepted)
        return;
    const ExportSettings s = dialog.settings();
    // While the Global view is shown, the export is its converged global image (CONTRACT §5).
    const GlobalView *global = m_global;
    const Outcome<> exported = global && global->isActive() ? global->exportConverged(s, m_window)
                                                            : exportImage(m_viewport, *m_document, s);
    if (!exported)
        showError(m_window, tr("Cannot export image"), exported.error());
    else
        m_lastExportPath = s.path;
}

void FileController::copyImage()
{
    if (const Outcome<> copied = copyImageToClipboard(m_viewport); !copied)
        showError(m_window, tr("Cannot copy image"), copied.error());
}

}  // namespace ui
