#include "ui/filecontroller.h"

#include "core/io/modelimport.h"
#include "core/io/sceneio.h"
#include "core/model/scenepresets.h"
#include "ui/editing/dialogs.h"
#include "ui/editing/document.h"
#include "ui/editing/importplacement.h"
#include "ui/editing/modelloader.h"
#include "ui/editing/scenefile.h"
#include "ui/editing/settings.h"
#include "ui/panels/exportdialog.h"
#include "ui/panels/globalview.h"
#include "ui/panels/presetbrowser.h"
#include "ui/widgets/viewport.h"

#include <QActionGroup>
#include <QApplication>
#include <QDir>
#include <QDockWidget>
#include <QDragEnterEvent>
#include <QDropEvent>
#include <QFile>
#include <QFileDialog>
#include <QFileInfo>
#include <QInputDialog>
#include <QJsonDocument>
#include <QJsonObject>
#include <QMainWindow>
#include <QMenu>
#include <QMimeData>
#include <QStatusBar>

namespace ui {

namespace {

// The "format" member of a JSON object file ("" otherwise); reads at most the scene cap.
QString jsonFormat(const QString &path)
{
    QFile f(path);
    if (!f.open(QIODevice::ReadOnly))
        return {};
    const QJsonDocument doc = QJsonDocument::fromJson(f.read(qint64(core::kMaxSceneFileBytes) + 1));
    return doc.isObject() ? doc.object().value(QStringLiteral("format")).toString() : QString();
}

}  // namespace

FileController::FileController(const WindowParts &parts) :
    QObject(parts.window), m_window(parts.window), m_viewport(parts.viewport), m_fileMenu(parts.fileMenu),
    m_editMenu(parts.editMenu), m_document(parts.document),
    m_presets(new PresetBrowser(parts.document, parts.window)),
    m_loader(new ModelLoader(parts.document, parts.window)),
    m_file(new SceneFile(parts.document, m_loader, parts.window))
{
    m_file->setParent(this);  // goes with the controller, and with it the recovery file
    m_file->setMaterialResolver(
        [presets = m_presets](const std::string &name) { return presets->findUserMaterial(name); });
    m_file->setSavePathPrompt([this] { return savePathDialog(); });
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
    connect(m_loader, &ModelLoader::modelImported, this,
            [this](const QString &line) { m_window->statusBar()->showMessage(line, 20000); });
    connect(m_presets, &PresetBrowser::statusMessage, this,
            [this](const QString &text) { m_window->statusBar()->showMessage(text, 15000); });
}

FileController::~FileController() = default;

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
        tr("On import: turn the model's up axis (Import Up Axis) onto +Y, size it like the scene's "
           "objects, place it beside them, frame the view and select the model"));
    connect(normalise, &QAction::toggled, this,
            [](bool on) { editorSettings()->setValue(QLatin1String(kNormaliseImportsKey), on); });
    QMenu *upMenu = file->addMenu(tr("Import &Up Axis"));
    upMenu->setObjectName(QStringLiteral("importUpAxisMenu"));
    auto *upGroup = new QActionGroup(upMenu);
    const ImportUpAxis current = importUpAxisFromName(
        editorSettings()->value(QLatin1String(kImportUpAxisKey), QStringLiteral("auto")).toString().toStdString());
    const std::pair<ImportUpAxis, QString> upChoices[] = {
        {ImportUpAxis::Auto, tr("&Auto (the file's, else its format's convention)")},
        {ImportUpAxis::PosY, tr("+&Y")},
        {ImportUpAxis::PosZ, tr("+&Z")}};
    for (const auto &[option, text] : upChoices) {
        QAction *a = upMenu->addAction(text);
        const QString name = QString::fromStdString(importUpAxisName(option));
        a->setObjectName(QStringLiteral("importUpAxis:") + name);
        a->setCheckable(true);
        a->setChecked(option == current);
        upGroup->addAction(a);
        connect(a, &QAction::triggered, this,
                [name] { editorSettings()->setValue(QLatin1String(kImportUpAxisKey), name); });
    }
    QAction *crease = file->addAction(tr("Import &Crease Angle…"));
    crease->setObjectName(QStringLiteral("importCreaseAngleAction"));
    crease->setToolTip(tr("For models without normals: edges sharper than this stay hard (30° like "
                          "Blender's auto-smooth; 180° smooths everything). Kept in the object's geometry."));
    connect(crease, &QAction::triggered, this, [this] {
        bool ok = false;
        const double deg = QInputDialog::getDouble(m_window, tr("Import Crease Angle"), tr("Crease angle (°):"),
                                                   ModelLoader::importCreaseAngleDeg(), 0.0, 180.0, 1, &ok);
        if (ok)
            editorSettings()->setValue(QLatin1String(kImportCreaseAngleKey), deg);
    });
    file->addAction(tr("&Export Image…"), QKeySequence(tr("Ctrl+E")), this,
                    &FileController::exportImageDialog);
    file->addSeparator();
    // close() rather than quit(): the close event brings the unsaved-changes prompt.
    file->addAction(tr("&Quit"), QKeySequence::Quit, m_window, &QWidget::close);
    m_editMenu->addAction(tr("&Copy Image"), QKeySequence(tr("Ctrl+Shift+C")), this,
                          &FileController::copyImage);
    for (const int sign : {1, -1}) {
        QAction *turn = m_editMenu->addAction(sign > 0 ? tr("Turn Upright +90° about X") : tr("Turn Upright −90° about X"));
        turn->setObjectName(sign > 0 ? QStringLiteral("turnUprightPlusAction") : QStringLiteral("turnUprightMinusAction"));
        turn->setToolTip(tr("Turn the selected object 90° about its own X axis (one undo step)"));
        connect(turn, &QAction::triggered, this, [this, sign] {
            const int index = m_document->selectedObject();
            if (index < 0 || index >= int(m_document->scene().objects.size()))
                return;
            core::Object object = m_document->scene().objects[size_t(index)];
            object.transform = turnedUpright(object.transform, sign);
            m_document->endInteraction();
            m_document->setObject(index, object);
        });
    }
}

QString FileController::currentPath() const
{
    return m_file->currentPath();
}

bool FileController::isModified() const
{
    return m_file->isModified();
}

QStringList FileController::recentFiles() const
{
    return m_file->recentFiles();
}

QString FileController::recoveryPath() const
{
    return m_file->recoveryPath();
}

void FileController::flushRecovery()
{
    m_file->flushRecovery();
}

bool FileController::maybeSave()
{
    return m_file->maybeSave();
}

bool FileController::newScene()
{
    return m_file->newSceneFrom(core::defaultScene());
}

bool FileController::newSceneFrom(const core::Scene &scene)
{
    return m_file->newSceneFrom(scene);
}

bool FileController::openScene(const QString &path)
{
    return m_file->openScene(path);
}

bool FileController::save()
{
    return m_file->save();
}

bool FileController::saveAs(const QString &path)
{
    return m_file->saveAs(path);
}

bool FileController::writeRecovery()
{
    return m_file->writeRecovery();
}

void FileController::removeRecovery()
{
    m_file->removeRecovery();
}

bool FileController::offerRecovery()
{
    return m_file->offerRecovery();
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
        return m_loader->importModel(path, currentPath());
    showError(m_window, tr("Cannot open file"),
              tr("%1: unsupported file type (scenes and presets .json, materials .mtl, models %2)")
                  .arg(path, QString::fromStdString(core::supportedModelExtensions())));
    return false;
}

void FileController::rebuildRecentMenu()
{
    m_recentMenu->clear();
    const QStringList list = m_file->recentFiles();
    for (int i = 0; i < list.size(); ++i) {
        const QString path = list[i];
        QAction *a =
            m_recentMenu->addAction(QStringLiteral("&%1 %2").arg(i + 1).arg(QFileInfo(path).fileName()));
        a->setToolTip(path);
        connect(a, &QAction::triggered, this, [this, path] { openScene(path); });
    }
    if (!list.isEmpty())
        m_recentMenu->addSeparator();
    QAction *clear = m_recentMenu->addAction(tr("Clear List"), this, [] { SceneFile::clearRecentFiles(); });
    clear->setEnabled(!list.isEmpty());
}

bool FileController::eventFilter(QObject *watched, QEvent *event)
{
    if (watched == m_window) {
        switch (event->type()) {
        case QEvent::Close:
            if (!m_file->closing()) {
                event->ignore();
                return true;
            }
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
        QFileDialog::getOpenFileName(m_window, tr("Open Scene"), QFileInfo(currentPath()).absolutePath(),
                                     tr("Phong scenes (*.json);;All files (*)"));
    if (!path.isEmpty())
        openScene(path);
}

QString FileController::savePathDialog()
{
    const QString path = currentPath();
    return QFileDialog::getSaveFileName(m_window, tr("Save Scene As"),
                                        path.isEmpty() ? QStringLiteral("scene.json") : path,
                                        tr("Phong scenes (*.json)"));
}

bool FileController::saveAsDialog()
{
    const QString path = savePathDialog();
    return !path.isEmpty() && saveAs(path);
}

void FileController::importModelDialog()
{
    const QString scenePath = currentPath();
    QString filter = QString::fromStdString(core::supportedModelExtensions());
    filter.replace(QLatin1Char(';'), QLatin1Char(' '));
    const QString path =
        QFileDialog::getOpenFileName(m_window, tr("Import Model"), QFileInfo(scenePath).absolutePath(),
                                     tr("Models (%1);;All files (*)").arg(filter));
    if (!path.isEmpty())
        m_loader->importModel(path, scenePath);
}

void FileController::exportImageDialog()
{
    const QString scenePath = currentPath();
    ExportSettings initial;
    const qreal dpr = m_viewport->devicePixelRatioF();
    initial.width = std::clamp(int(m_viewport->width() * dpr), 1, kMaxExportSide);
    initial.height = std::clamp(int(m_viewport->height() * dpr), 1, kMaxExportSide);
    initial.path = scenePath.isEmpty()
                       ? QDir::home().filePath(QStringLiteral("render.png"))
                       : QFileInfo(scenePath).absoluteDir().filePath(QFileInfo(scenePath).completeBaseName() +
                                                                     QStringLiteral(".png"));
    // A global scene, or the Global view on screen, suggests the path-traced export.
    const GlobalView *global = m_global;
    initial.global = m_document->scene().illumination.model == core::IlluminationModel::Global ||
                     (global && global->isActive());
    if (global) {
        initial.paths = global->targetSamples();
        initial.targetNoise = global->targetNoise();
    }
    // What the dialog had last time (the editor's settings store), over those defaults.
    initial = loadExportSettings(initial);
    ExportDialog dialog(initial, m_window);
    if (dialog.exec() != QDialog::Accepted)
        return;
    const ExportSettings s = dialog.settings();
    saveExportSettings(s);
    QString detail;
    Outcome<> exported;
    if (s.global) {
        const Outcome<QString> done = exportGlobalImage(*m_document, s, m_window);
        exported = done ? Outcome<>() : Outcome<>(Failure {done.error()});
        if (done)
            detail = tr("global illumination, %1").arg(done.value());
    } else {
        exported = exportImage(m_viewport, *m_document, s, m_window);
        detail = s.samples > 1 ? tr("local model, %1× multisampling").arg(s.samples) : tr("local model");
    }
    if (!exported) {
        showError(m_window, tr("Cannot export image"), exported.error());
        return;
    }
    m_lastExportPath = s.path;
    m_window->statusBar()->showMessage(tr("Saved %1×%2 image (%3) to %4")
                                           .arg(s.width)
                                           .arg(s.height)
                                           .arg(detail, QDir::toNativeSeparators(s.path)),
                                       20000);
}

void FileController::copyImage()
{
    if (const Outcome<> copied = copyImageToClipboard(m_viewport); !copied)
        showError(m_window, tr("Cannot copy image"), copied.error());
}

}  // namespace ui
