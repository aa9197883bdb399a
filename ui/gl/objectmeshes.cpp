#include "ui/gl/objectmeshes.h"

#include "core/io/isolatedimport.h"

namespace ui {

core::Result<std::vector<core::Mesh>> loadObjectMeshes(const core::Scene &scene, const std::string &sceneDir)
{
    std::vector<core::Mesh> meshes(scene.objects.size());
    for (size_t i = 0; i < scene.objects.size(); ++i) {
        const core::Geometry &g = scene.objects[i].geometry;
        if (g.kind != core::GeometryKind::File)
            continue;
        const std::string path =
            (!g.file.empty() && g.file[0] == '/') || sceneDir.empty() ? g.file : sceneDir + "/" + g.file;
        auto model = core::importModelIsolated(path);  // a hanging or crashing Assimp is stopped
        if (!model)
            return model.error();
        meshes[i] = std::move(model.value().mesh);
    }
    return meshes;
}

}  // namespace ui
