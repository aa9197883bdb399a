#pragma once
// The one owner of editing state: holds the scene and tells its views when it changes.
// Minimal for now (no undo yet): every setter compares first and emits changed() only when a
// value really changes, so views redraw only on real edits.
#include "core/model/mesh.h"
#include "core/model/scene.h"

#include <QObject>
#include <QString>

#include <vector>

namespace ui {

class Document : public QObject
{
    Q_OBJECT
public:
    explicit Document(QObject *parent = nullptr);

    const core::Scene &scene() const { return m_scene; }
    /// The file the scene came from ("" for the default scene).
    QString filePath() const { return m_filePath; }
    /// Meshes for File geometry, index = object index (empty entries: not loaded).
    const std::vector<core::Mesh> &objectMeshes() const { return m_objectMeshes; }

    /// Replaces the whole scene (File→Open). Emits sceneReplaced() and changed() when the
    /// scene, path or meshes differ.
    void setScene(const core::Scene &scene, const QString &filePath = {},
                  std::vector<core::Mesh> objectMeshes = {});
    /// Sets object `index`'s material; false (no signal) when out of range or unchanged.
    bool setMaterial(int index, const core::Material &material);
    /// Sets the camera; false (no signal) when unchanged.
    bool setCamera(const core::Camera &camera);
    /// Sets reflection model and interpolation; false (no signal) when unchanged.
    bool setShading(const core::Shading &shading);

signals:
    void changed();
    /// The scene was replaced as a whole (panels re-read everything, meshes may differ).
    void sceneReplaced();

private:
    core::Scene m_scene = core::defaultScene();
    QString m_filePath;
    std::vector<core::Mesh> m_objectMeshes;
};

} // namespace ui
