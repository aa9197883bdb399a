#include "core/io/scenemeshes.h"

#include <filesystem>

namespace core {

std::string resolveInFolder(const std::string &folder, const std::string &relative)
{
    namespace fs = std::filesystem;
    const fs::path rel(relative);
    if (rel.is_absolute() || folder.empty())
        return relative;
    return (fs::path(folder) / rel).lexically_normal().string();
}

Result<MeshList> loadSceneMeshes(const Scene &scene, const std::string &sceneFolder,
                                 const SceneMeshOptions &options, SceneMeshFailure *failure)
{
    size_t files = 0;
    for (const Object &o : scene.objects)
        files += o.geometry.kind == GeometryKind::File;
    MeshList meshes(scene.objects.size());
    size_t done = 0;
    for (size_t i = 0; i < scene.objects.size(); ++i) {
        const Geometry &g = scene.objects[i].geometry;
        if (g.kind != GeometryKind::File)
            continue;
        if (options.import.cancel && options.import.cancel->load()) {
            if (failure)
                *failure = SceneMeshFailure {};
            return Error {"", "", "cancelled"};
        }
        const std::string path = resolveInFolder(sceneFolder, g.file);
        IsolatedImportOptions iso = options.import;
        iso.import.creaseAngleDeg = g.creaseAngleDeg;  // the scene's, for this object
        if (options.progress)
            iso.import.progress = [&options, done, files](float f) {
                return options.progress(float((double(done) + f) / double(files)));
            };
        Result<ImportedModel> model =
            importModelIsolated(path, iso);  // a hanging or crashing Assimp is stopped
        if (!model) {
            if (failure)
                *failure = SceneMeshFailure {i, path};
            return model.error();
        }
        meshes[i] = std::make_shared<const Mesh>(std::move(model.value().mesh));
        ++done;
    }
    return meshes;
}

Result<OpenedScene> openSceneFile(const std::string &path, const MaterialResolver &resolver,
                                  const SceneMeshOptions &options, SceneMeshFailure *failure)
{
    Result<Scene> scene = readSceneFile(path, resolver);
    if (!scene)
        return scene.error();
    std::error_code ec;
    std::filesystem::path folder = std::filesystem::absolute(path, ec).parent_path();
    if (ec)
        folder = std::filesystem::path(path).parent_path();
    Result<MeshList> meshes = loadSceneMeshes(scene.value(), folder.string(), options, failure);
    if (!meshes)
        return meshes.error();
    return OpenedScene {std::move(scene).value(), std::move(meshes).value()};
}

}  // namespace core
