#pragma once
// The File menu over ui::SceneFile (ui/editing/scenefile.h: the document's file, saving,
// recent files, the title and crash recovery, tested without GL): New, New from Preset, Open,
// Save, Save As, Open Recent, Import Model, Export Image, Quit; Edit → Copy Image; the Presets
// dock; drag and drop of scenes, presets, MTL and model files onto the window; the
// unsaved-changes prompt when the window closes. It stays in the window's target because
// it needs the panels (the preset browser, the Global view) and the viewport (exports).
#include "core/model/scene.h"
#include "ui/editing/scenefile.h"
#include "ui/windowparts.h"

#include <QObject>
#include <QString>
#include <QStringList>

class QAction;
class QMenu;

namespace ui {

class Document;
class GlobalView;
class ModelLoader;
class PresetBrowser;
class SceneFile;

class FileController : public QObject
{
    Q_OBJECT
public:
    /// Fills `parts.fileMenu` (and Edit → Copy Image), adds the Presets dock beside
    /// `parts.materialDock` and the model loader, and accepts drops on `parts.window`.
    explicit FileController(const WindowParts &parts);
    /// The Global view, whose converged image File → Export Image writes while it is shown.
    void setGlobalView(const GlobalView *global) { m_global = global; }
    /// A clean end: the SceneFile it owns removes the recovery file.
    ~FileController() override;

    static constexpr int kMaxRecentFiles = SceneFile::kMaxRecentFiles;
    static constexpr int kAutosaveIntervalMs = SceneFile::kAutosaveIntervalMs;
    static constexpr int kAutosaveDebounceMs = SceneFile::kAutosaveDebounceMs;

    /// The document's file (path, saving, recent files, recovery).
    SceneFile *sceneFile() const { return m_file; }
    ModelLoader *modelLoader() const { return m_loader; }
    PresetBrowser *presetBrowser() const { return m_presets; }

    // The SceneFile's operations, as the menus call them (see ui/editing/scenefile.h).
    QString currentPath() const;
    bool isModified() const;
    QStringList recentFiles() const;
    QString recoveryPath() const;
    void flushRecovery();
    bool maybeSave();
    bool newScene();
    bool newSceneFrom(const core::Scene &scene);
    bool openScene(const QString &path);
    bool save();
    bool saveAs(const QString &path);
    bool writeRecovery();
    void removeRecovery();
    bool offerRecovery();

    /// A dropped (or otherwise given) file: scene → open, material/light preset → import and
    /// apply, .mtl → import as presets, a model extension → import model. False with a box.
    bool openFile(const QString &path);

protected:
    bool eventFilter(QObject *watched, QEvent *event) override;

private:
    void buildMenus();
    void rebuildRecentMenu();
    void openDialog();
    QString savePathDialog();
    bool saveAsDialog();
    void importModelDialog();
    void exportImageDialog();
    void copyImage();

    QMainWindow *m_window;
    Viewport *m_viewport;
    QMenu *m_fileMenu;
    QMenu *m_editMenu;
    const GlobalView *m_global = nullptr;
    Document *m_document;
    PresetBrowser *m_presets;
    ModelLoader *m_loader;
    SceneFile *m_file;
    QMenu *m_recentMenu = nullptr;
    QString m_lastExportPath;
};

}  // namespace ui
