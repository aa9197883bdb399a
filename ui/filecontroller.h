#pragma once
// Everything File: New, Open, Save, Save As, Open Recent, Import Model, Export Image, Quit,
// drag and drop of scenes, presets, MTL and model files onto the window, the prompt on
// unsaved changes, the window title ("name[*] — Phong Editor") and crash recovery.
//
// Saving never loses data: core::saveSceneFile writes a temporary file beside the target and
// renames it, so a failed save (no permission, a folder in the way, a parent that is a file,
// a full disk) leaves the old file as it was and a box says why.
//
// Recovery: while the scene has unsaved changes it is written (atomically, on a thread of its
// own: ui::RecoveryStore) to this instance's AppDataLocation/recovery/recovery-PID-N.json,
// locked with a QLockFile, every 30 s and 2 s after the last edit; a failed write is shown in
// the status bar (and a box, the first time in a row). A clean end (the window closes, the
// controller is destroyed, the scene is saved or discarded) removes the file. At start only
// files whose instance is gone are offered; one that fails to load is kept and its place named.
#include "core/model/scene.h"
#include "ui/windowparts.h"

#include <QObject>
#include <QString>
#include <QStringList>

class QAction;
class QMenu;
class QTimer;

namespace ui {

class Document;
class GlobalView;
class ModelLoader;
class PresetBrowser;
class RecoveryStore;

class FileController : public QObject
{
    Q_OBJECT
public:
    /// Fills `parts.fileMenu` (and Edit → Copy Image), adds the Presets dock beside
    /// `parts.materialDock` and the model loader, and accepts drops on `parts.window`.
    explicit FileController(const WindowParts &parts);
    /// The Global view, whose converged image File → Export Image writes while it is shown.
    void setGlobalView(const GlobalView *global) { m_global = global; }
    /// A clean end: removes the recovery file.
    ~FileController() override;

    static constexpr int kMaxRecentFiles = 8;
    static constexpr int kAutosaveIntervalMs = 30000;
    static constexpr int kAutosaveDebounceMs = 2000;

    /// The scene's file ("" while untitled).
    QString currentPath() const { return m_path; }
    /// True when the scene differs from the file (or was restored from recovery).
    bool isModified() const;
    QStringList recentFiles() const;
    /// This instance's recovery file.
    QString recoveryPath() const;
    /// Waits until the autosave writes asked so far are on disk (tests).
    void flushRecovery();
    ModelLoader *modelLoader() const { return m_loader; }
    PresetBrowser *presetBrowser() const { return m_presets; }

    /// Asks Save / Discard / Cancel when there are unsaved changes; true when the caller may go
    /// on (saved, discarded or nothing to save).
    bool maybeSave();
    /// File → New: after maybeSave(), the default scene, untitled.
    bool newScene();
    /// A new untitled document holding `scene` (File → New from Preset); asks to save first.
    bool newSceneFrom(const core::Scene &scene);
    /// File → Open: after maybeSave(), reads `path` (core::readSceneFile; string materials
    /// also from the user's presets); File geometry loads on the model worker and the scene
    /// is installed when it all loaded. Errors: a box, the previous scene kept. True when the
    /// scene was installed or its models are loading.
    bool openScene(const QString &path);
    /// File → Save (Save As when untitled).
    bool save();
    /// Writes the scene to `path` atomically; relative File paths are rewritten for the new
    /// folder. On failure a box gives the reason and the old file (if any) is untouched.
    bool saveAs(const QString &path);
    /// A dropped (or otherwise given) file: scene → open, material/light preset → import and
    /// apply, .mtl → import as presets, a model extension → import model. False with a box.
    bool openFile(const QString &path);

    /// Writes the recovery file now when there are unsaved changes, else removes it.
    bool writeRecovery();
    void removeRecovery();
    /// If a recovery file exists, asks whether to restore it; Yes installs it (modified, with
    /// the original file name), No deletes it. True when restored.
    bool offerRecovery();

protected:
    bool eventFilter(QObject *watched, QEvent *event) override;

private:
    void buildMenus();
    void updateTitle();
    /// The scene now matches `path`; `dropRecovery` false when the user did not save or
    /// discard (a scene installed from outside, e.g. main.cpp, before offerRecovery()).
    void markSaved(const QString &path, bool dropRecovery = true);
    void addRecent(const QString &path);
    void rebuildRecentMenu();
    void openDialog();
    bool saveAsDialog();
    void importModelDialog();
    void exportImageDialog();
    void copyImage();
    void documentReplaced();

    QMainWindow *m_window;
    Viewport *m_viewport;
    QMenu *m_fileMenu;
    QMenu *m_editMenu;
    const GlobalView *m_global = nullptr;
    Document *m_document;
    PresetBrowser *m_presets;
    ModelLoader *m_loader;
    QMenu *m_recentMenu = nullptr;
    RecoveryStore *m_recovery;
    QTimer *m_autosave;
    QTimer *m_debounce;
    QString m_path;
    QString m_docPathSeen;     // Document::filePath() when we last installed a scene
    core::Scene m_savedScene;  // the scene as it is in m_path (or the default)
    bool m_forceModified = false;
    bool m_autosaveFailing =
        false;  // the last autosave failed (shown once per streak)     // restored from recovery: modified until saved
    QString m_lastExportPath;
};

}  // namespace ui
