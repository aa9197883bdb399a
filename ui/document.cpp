#include "ui/document.h"

namespace ui {

Document::Document(QObject *parent) : QObject(parent) {}

void Document::setScene(const core::Scene &scene, const QString &filePath,
                        std::vector<core::Mesh> objectMeshes)
{
    // Meshes have no equality; a new mesh list counts as a change whenever it is non-empty.
    if (scene == m_scene && filePath == m_filePath && objectMeshes.empty() && m_objectMeshes.empty())
        return;
    m_scene = scene;
    m_filePath = filePath;
    m_objectMeshes = std::move(objectMeshes);
    emit sceneReplaced();
    emit changed();
}

bool Document::setMaterial(int index, const core::Material &material)
{
    if (index < 0 || size_t(index) >= m_scene.objects.size())
        return false;
    core::Material &m = m_scene.objects[size_t(index)].material;
    if (m == material)
        return false;
    m = material;
    emit changed();
    return true;
}

bool Document::setCamera(const core::Camera &camera)
{
    if (camera == m_scene.camera)
        return false;
    m_scene.camera = camera;
    emit changed();
    return true;
}

bool Document::setShading(const core::Shading &shading)
{
    if (shading == m_scene.shading)
        return false;
    m_scene.shading = shading;
    emit changed();
    return true;
}

} // namespace ui
