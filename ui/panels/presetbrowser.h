#pragma once
// The "Presets" dock: the built-in library (29 classic materials in four groups), the user's
// material and light-rig presets (files in QStandardPaths::AppDataLocation/presets/) and the
// materials of the last imported models, each material with a rendered thumbnail. Applying an
// entry is one undo step. Save, rename, delete, import (validated, then copied in), export,
// and Wavefront MTL import/export.
#include "core/model/scene.h"
#include "ui/base/outcome.h"

#include <QHash>
#include <QImage>
#include <QThreadPool>
#include <QWidget>

#include <optional>
#include <vector>

class QTreeWidget;
class QTreeWidgetItem;

namespace ui {

class Document;

class PresetBrowser : public QWidget
{
    Q_OBJECT
public:
    enum class Kind { Library, UserMaterial, UserLights, ModelMaterial };

    struct Preset
    {
        Kind kind = Kind::UserMaterial;
        QString name;  ///< shown name (material name, or the rig's file base name)
        QString path;  ///< file of a user preset ("" otherwise)
        core::Material material;
        std::vector<core::Light> lights;
    };

    explicit PresetBrowser(Document *document, QWidget *parent = nullptr);
    /// Waits for thumbnail renders still running.
    ~PresetBrowser() override;

    /// AppDataLocation/presets (created on demand).
    static QString presetDirectory();
    /// The file a user preset of `kind` named `name` is stored in: NAME.material.json or
    /// NAME.lights.json, characters outside [A-Za-z0-9 _.-] replaced by '_'.
    static QString presetPath(Kind kind, const QString &name);

    /// Re-reads the preset folder (unreadable files are skipped and listed in lastSkipped()).
    void reload();
    /// All entries: library, user materials, user light rigs, model materials, in that order.
    const std::vector<Preset> &presets() const { return m_presets; }
    const Preset *find(Kind kind, const QString &name) const;
    QStringList lastSkipped() const { return m_skipped; }
    /// A user material preset named `name` (for scenes that say "material": "NAME").
    std::optional<core::Material> findUserMaterial(const std::string &name) const;

    /// Applies a material to the selected object (Document::setMaterial, one undo step), or a
    /// light rig as the scene's lights (one undo step: a QUndoStack macro). False if nothing
    /// changed (no object selected, same values).
    bool apply(const Preset &preset);
    bool applyLibraryMaterial(const QString &name);

    /// Saves the selected object's material / the scene's lights as a user preset called
    /// `name` (atomically; an existing preset of that name is replaced).
    Outcome<> saveCurrentMaterial(const QString &name);
    Outcome<> saveCurrentLights(const QString &name);
    /// Renames a user preset; fails if `newName` is taken or empty.
    Outcome<> renamePreset(Kind kind, const QString &name, const QString &newName);
    /// Deletes a user preset's file.
    Outcome<> deletePreset(Kind kind, const QString &name);
    /// Reads `path` as a material or light-rig preset (as strictly as a scene); if valid, writes
    /// it into the preset folder (a taken name gets " 2", " 3", …). Gives the name it got.
    Outcome<QString> importPresetFile(const QString &path);
    /// Writes a user preset to `path` (atomically).
    Outcome<> exportPreset(Kind kind, const QString &name, const QString &path);
    /// Each material of an MTL file becomes a user material preset (taken names numbered).
    /// Gives how many were added.
    Outcome<int> importMtl(const QString &path);
    /// Writes materials as MTL (core::saveMtl, atomic).
    static Outcome<> exportMtl(const std::vector<core::Material> &materials, const QString &path);
    /// Export MTL…: writes the selected object's material (whatever rows the list has
    /// selected) and gives the line that says so, naming the material, the object and the file.
    Outcome<QString> exportSelectedObjectMtl(const QString &path);
    /// The file Export MTL… suggests: MATERIAL NAME.mtl beside the scene file (else in home).
    QString suggestedMtlPath() const;

    /// Shows a model's own materials in a group "From FILE" (not saved until the user does).
    void addModelMaterials(const QString &modelFile, const std::vector<core::Material> &materials);

    /// A 64×64 sphere in `material` lit by the default scene's lights, from core::renderCpu.
    static QImage renderThumbnail(const core::Material &material, int size = 64);
    /// The cached thumbnail (null until its render finished; asks for it then).
    QImage thumbnail(const core::Material &material);
    /// Thumbnail renders queued or running.
    int pendingThumbnails() const { return m_pending.size(); }
    QTreeWidget *tree() const { return m_tree; }

signals:
    /// A thumbnail finished (the list's icon is updated).
    void thumbnailReady();
    /// The list of presets changed (reload, save, import, …).
    void presetsChanged();
    /// A line for the window's status bar ("Wrote material … to FILE").
    void statusMessage(const QString &text);

private:
    void rebuildTree();
    const Preset *selectedPreset() const;
    QString uniqueName(Kind kind, const QString &base) const;
    void buildActions();
    void askApply();
    void askSaveMaterial();
    void askSaveLights();
    void askRename();
    void askDelete();
    void askImport();
    void askExport();
    void askImportMtl();
    void askExportMtl();

    Document *m_document;
    QTreeWidget *m_tree;
    std::vector<Preset> m_presets;
    std::vector<std::pair<QString, std::vector<core::Material>>> m_modelMaterials;
    QStringList m_skipped;
    QHash<QString, QImage> m_thumbnails;  // by materialKey()
    QHash<QString, bool> m_pending;
    QThreadPool m_pool;    // one worker: thumbnails never crowd the UI
    int m_applyCount = 0;  // unique merge keys: two applies are two steps
};

}  // namespace ui
