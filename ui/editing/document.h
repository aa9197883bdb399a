#pragma once
// The one owner of editing state: holds the scene, records every edit on a QUndoStack and
// tells its views when something changes. Every setter compares first: an edit that changes
// nothing (or that CONTRACT §2 would reject) pushes no command and emits no signal.
//
// Undo model (see also ui/README.md):
// - Each edit is a SceneCommand holding the whole scene before and after (scenes are small;
//   a snapshot makes undo restore *exactly* the earlier state, so the earlier image).
//   Structural object edits also snapshot the File meshes (index = object index).
// - Continuous edits merge into one step. A command carries a merge key: the caller's
//   (a panel passes one per control, e.g. "light:2:intensity") or, when none is given, the
//   setter's name and index ("light:2"). A new edit merges into the top command when it has
//   the same key, that command was the last one pushed (no undo/redo/other edit since), and
//   either an interaction with that key is open (beginInteraction … endInteraction, e.g.
//   slider press … release, gizmo press … release) or the previous edit with that key was at
//   most kMergeWindowMs ago (keyboard steps, typing into a spin box). A merge that returns
//   to the state before the step removes the step.
// - Selection (selectedObject/selectedLight) is view state: not undoable, own signals; it is
//   kept in range after every change (undo of an add, remove, reset): one is selected whenever
//   the scene has any (undoing the removal of the last light selects the restored one).
// - setScene (File→Open) starts a new history (clears the stack); resetToDefaults is undoable.
#include "core/model/meshset.h"
#include "core/model/scene.h"

#include <QElapsedTimer>
#include <QObject>
#include <QString>

#include <functional>
#include <memory>
#include <string>
#include <vector>

class QUndoStack;

namespace ui {

class SceneCommand;

class Document : public QObject
{
    Q_OBJECT
public:
    explicit Document(QObject *parent = nullptr);
    ~Document() override;

    /// Edits closer together than this (same key, no interaction open) are one undo step.
    static constexpr qint64 kMergeWindowMs = 750;
    /// Sphere segments from here up to core::kMaxSphereSegments (core/model/validation.h), the
    /// most a scene file may hold: a file's sphere opens, and is edited, as it is.
    static constexpr int kMinSegments = 4;

    const core::Scene &scene() const { return m_scene; }
    /// The file the scene came from ("" for the default scene).
    QString filePath() const { return m_filePath; }
    /// Meshes for File geometry, index = object index (null handles: builtins, not loaded).
    const core::MeshList &objectMeshes() const;
    /// The same meshes as the shared, immutable set the undo steps, the renderer and the
    /// analysis jobs hold (null: none). An edit that keeps the meshes keeps the pointer; one
    /// that adds or removes an object makes a new set of the same mesh handles.
    const core::MeshSet &meshSet() const { return m_meshes; }
    /// The history of edits; MainWindow makes its Undo/Redo actions from it.
    QUndoStack *undoStack() const { return m_undoStack; }

    /// Replaces the whole scene (File→Open). Emits sceneReplaced() and changed() when the
    /// scene, path or meshes differ. Not undoable: clears the undo stack (a new document).
    void setScene(const core::Scene &scene, const QString &filePath = {}, core::MeshList objectMeshes = {});
    /// The same, sharing a set already held (Save As that rewrote paths keeps the meshes).
    void setSceneSharing(const core::Scene &scene, const QString &filePath, core::MeshSet objectMeshes);
    /// Undoable: the scene becomes core::defaultScene() (no File meshes); false if it is already.
    bool resetToDefaults();

    // ---- continuous edits ----------------------------------------------------------------
    /// Opens an interaction (e.g. a slider press): every edit with `mergeKey` until
    /// endInteraction() is one undo step, however far apart in time.
    void beginInteraction(const QString &mergeKey);
    /// Closes the interaction and the current step: the next edit starts a new step.
    void endInteraction();
    QString interactionKey() const { return m_interactionKey; }

    // ---- scene edits (undoable; false and no signal when out of range, invalid or unchanged)
    /// Object `index`'s material. A changed material drops the object's materialRef (the
    /// values no longer are the named library material).
    bool setMaterial(int index, const core::Material &material, const QString &mergeKey = {});
    /// Whether a material name is shared — the built-in library's, or (set by the Presets
    /// dock) a user preset's. An edit of a shared material's values that keeps its name makes
    /// the material the object's own: "gold" becomes "gold (edited)" (the user may rename it).
    void setSharedMaterialName(std::function<bool(const std::string &)> isShared);
    bool isSharedMaterialName(const std::string &name) const;
    /// The name an edit of `name`'s values gets: "NAME (edited)" for a shared name, else `name`.
    std::string editedMaterialName(const std::string &name) const;
    /// Light `index` (any field, type included). Rejected when CONTRACT §2 would reject it.
    bool setLight(int index, const core::Light &light, const QString &mergeKey = {});
    /// Appends a light of `type` with the contract example's values (ambient 0.2; directional
    /// at 0.5; spot cutoff 30°, exponent 8, attenuation (1, 0, 0.1)), placed where the view
    /// shows it and named uniquely (ui/lightplacement.h), selects it and returns its index.
    int addLight(core::LightType type);
    /// Removes light `index`; the selection moves to the light now at that place (or the last).
    bool removeLight(int index);
    /// Inserts a copy of light `index` after it (name + " copy"), selects it; its index or −1.
    int duplicateLight(int index);
    bool setLightEnabled(int index, bool enabled);
    bool renameLight(int index, const QString &name);
    /// Appends a builtin object (Sphere 64 segments, Plane, Cube; not File) at the origin with
    /// the default material, selects it and returns its index (−1 for File).
    int addObject(core::GeometryKind builtin);
    /// Removes object `index` (and its File mesh); the selection moves as for removeLight.
    /// Undoable: a copy of object `index` (named "NAME copy", sharing its mesh) inserted after
    /// it, placed beside the others (core::besideOthers) and selected; its index, or −1.
    int duplicateObject(int index);
    bool removeObject(int index);
    /// Object `index` (name, geometry, transform, material). Sphere segments are clamped to
    /// [kMinSegments, core::kMaxSphereSegments]; a File geometry must stay the file it is (no mesh else).
    bool setObject(int index, const core::Object &object, const QString &mergeKey = {});
    bool setCamera(const core::Camera &camera, const QString &mergeKey = {});
    bool setBackground(const core::Color &background, const QString &mergeKey = {});
    /// Undoable: the scene's saved views (the optional "views"); `label` names the undo step.
    bool setViews(const std::vector<core::SavedView> &views, const QString &label);
    /// Sets reflection model and interpolation.
    bool setShading(const core::Shading &shading);
    bool setEncoding(core::Encoding encoding);
    /// CONTRACT §5: model (local/global), bounces and environment; merge key as setBackground.
    bool setIllumination(const core::Illumination &illumination, const QString &mergeKey = {});

    // ---- selection (not undoable) ---------------------------------------------------------
    /// The object the Material panel edits; −1 when the scene has none.
    int selectedObject() const { return m_selectedObject; }
    /// The light the Lights panel edits and the viewport's gizmo drags; −1 when none.
    int selectedLight() const { return m_selectedLight; }
    /// Index clamped to [−1, count − 1]; signal only on a real change.
    void setSelectedObject(int index);
    void setSelectedLight(int index);

signals:
    void changed();
    /// The scene was replaced as a whole, or the File mesh list changed (panels re-read
    /// everything, the viewport re-uploads meshes).
    void sceneReplaced();
    void selectedObjectChanged(int index);
    void selectedLightChanged(int index);
    /// endInteraction() closed an open interaction (a slider or gizmo was let go).
    void interactionEnded();

private:
    friend class SceneCommand;
    /// Validates `after`, then pushes a command (or merges it into the top one).
    bool pushEdit(const QString &text, const QString &key, const core::Scene &after,
                  core::MeshSet meshesAfter = nullptr);
    /// Called by SceneCommand::redo/undo: installs a state and emits the signals.
    void applyState(const core::Scene &scene, const core::MeshSet &meshes);
    void clampSelection();

    core::Scene m_scene = core::defaultScene();
    QString m_filePath;
    core::MeshSet m_meshes;  // null: no File meshes
    QUndoStack *m_undoStack;
    int m_selectedObject = 0;
    int m_selectedLight = 0;
    QString m_interactionKey;
    /// The command the next edit may merge into (the last pushed; null after undo/redo/end).
    const SceneCommand *m_mergeTarget = nullptr;
    bool m_pushing = false;
    QElapsedTimer m_clock;
    std::function<bool(const std::string &)> m_isSharedName;
};

}  // namespace ui
