#pragma once
// The document's file: which file the scene is ("" while untitled), whether the scene differs
// from it, New / Open / Save / Save As with their boxes, the recent files, the window title
// ("name[*] — Phong Editor") and crash recovery. No GL, no panel: the window's FileController
// builds the menus, the drops, the file pickers and the exports on top of it.
//
// Saving never loses data: core::saveSceneFile writes a temporary file beside the target and
// renames it, so a failed save (no permission, a folder in the way, a parent that is a file,
// a full disk) leaves the old file as it was and a box says why.
//
// Recovery: while the scene has unsaved changes it is written (atomically, on a thread of its
// own: ui::RecoveryStore) to this instance's AppDataLocation/recovery/recovery-PID-N.json,
// locked with a QLockFile, every 30 s and 2 s after the last edit; a failed write is shown in
// the status bar (and a box, the first time in a row). A clean end (the window closes, the
// file is destroyed, the scene is saved or discarded) removes the file. At start only files
// whose instance is gone are offered; one that fails to load is kept and its place named.
#include "core/io/sceneio.h"
#include "core/model/scene.h"

#include <QObject>
#include <QString>
#include <QStringList>

#include <functional>

class QMainWindow;
class QTimer;

namespace ui {

class Document;
class ModelLoader;
class RecoveryStore;

class SceneFile : public QObject
{
    Q_OBJECT
public:
    /// Boxes, the title and the autosave's status line go to `window`; File geometry loads
    /// through `loader`.
    SceneFile(Document *document, ModelLoader *loader, QMainWindow *window);
    /// A clean end: removes the recovery file.
    ~SceneFile() override;

    static constexpr int kMaxRecentFiles = 8;
    static constexpr int kAutosaveIntervalMs = 30000;
    static constexpr int kAutosaveDebounceMs = 2000;

    /// Names a string material of a scene file from the user's presets (File → Open).
    void setMaterialResolver(core::MaterialResolver resolver) { m_resolver = std::move(resolver); }
    /// Asks where an untitled scene goes on Save ("" = cancelled); without one Save of an
    /// untitled scene saves nothing.
    void setSavePathPrompt(std::function<QString()> prompt) { m_savePathPrompt = std::move(prompt); }

    /// The scene's file ("" while untitled).
    QString currentPath() const { return m_path; }
    /// True when the scene differs from the file (or was restored from recovery).
    bool isModified() const;
    QStringList recentFiles() const;
    static void clearRecentFiles();
    /// This instance's recovery file.
    QString recoveryPath() const;
    /// Waits until the autosave writes asked so far are on disk (tests).
    void flushRecovery();

    /// Asks Save / Discard / Cancel when there are unsaved changes; true when the caller may go
    /// on (saved, discarded or nothing to save).
    bool maybeSave();
    /// A new untitled document holding `scene` (File → New, New from Preset); asks to save first.
    bool newSceneFrom(const core::Scene &scene);
    /// File → Open: after maybeSave(), reads `path` (core::readSceneFile with the material
    /// resolver); File geometry loads on the model worker and the scene is installed when it
    /// all loaded. Errors: a box, the previous scene kept. True when the scene was installed
    /// or its models are loading.
    bool openScene(const QString &path);
    /// File → Save (the save-path prompt when untitled).
    bool save();
    /// Writes the scene to `path` atomically; relative File paths are rewritten for the new
    /// folder. On failure a box gives the reason and the old file (if any) is untouched.
    bool saveAs(const QString &path);
    /// The window is closing: false (stay open) when the user cancelled the save prompt;
    /// otherwise the recovery file goes.
    bool closing();

    /// Writes the recovery file now when there are unsaved changes, else removes it.
    bool writeRecovery();
    void removeRecovery();
    /// If a recovery file exists, asks whether to restore it; Yes installs it (modified, with
    /// the original file name), No deletes it. True when restored.
    bool offerRecovery();

private:
    void updateTitle();
    /// The scene now matches `path`; `dropRecovery` false when the user did not save or
    /// discard (a scene installed from outside, e.g. main.cpp, before offerRecovery()).
    void markSaved(const QString &path, bool dropRecovery = true);
    void addRecent(const QString &path);
    void documentReplaced();

    QMainWindow *m_window;
    Document *m_document;
    ModelLoader *m_loader;
    RecoveryStore *m_recovery;
    QTimer *m_autosave;
    QTimer *m_debounce;
    core::MaterialResolver m_resolver;
    std::function<QString()> m_savePathPrompt;
    QString m_path;
    QString m_docPathSeen;           // Document::filePath() when we last installed a scene
    core::Scene m_savedScene;        // the scene as it is in m_path (or the default)
    bool m_forceModified = false;    // restored from recovery: modified until saved
    bool m_autosaveFailing = false;  // the last autosave failed (shown once per streak)
};

}  // namespace ui
