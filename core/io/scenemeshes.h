#pragma once
// The one scene-to-meshes loader: the models of a scene's File objects, read through the one
// Assimp adapter in a child process (core::importModelIsolated), each path resolved by the one
// rule (resolveScenePath: relative to the scene file's folder). phong-render, phong-bench, the
// GL backend, the editor's start-up and its loader thread all load a scene's meshes here.
#include "core/io/error.h"
#include "core/io/isolatedimport.h"
#include "core/io/sceneio.h"
#include "core/model/meshset.h"
#include "core/model/scene.h"

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

namespace core {

struct SceneMeshOptions
{
    /// Caps, time and memory limits and the cancel flag of each import. Its import.progress
    /// is replaced by the loader (see `progress`).
    IsolatedImportOptions import;
    /// Called with the fraction of the scene's File objects done, in [0, 1]; false cancels.
    std::function<bool(float)> progress;
};

/// Which object failed and the path that was opened; `object` is kNoObject when the load was
/// cancelled between two models (nothing failed).
struct SceneMeshFailure
{
    static constexpr size_t kNoObject = static_cast<size_t>(-1);
    size_t object = kNoObject;
    std::string path;
};

/// `relative` as a program opens it, for a scene in `folder`: absolute paths and an empty
/// folder leave it unchanged, else folder/relative, lexically normalised.
std::string resolveInFolder(const std::string &folder, const std::string &relative);

/// One mesh handle per object of `scene` (index = object index; null for builtins), the File
/// objects' models read from resolveInFolder(sceneFolder, geometry.file). The first model that
/// cannot be read gives its Error (importModel's: the model's path, place and reason) and,
/// when `failure` is given, the object and path; a cancel gives the Error "cancelled".
Result<MeshList> loadSceneMeshes(const Scene &scene, const std::string &sceneFolder,
                                 const SceneMeshOptions &options = {}, SceneMeshFailure *failure = nullptr);

/// A scene file and its File models, as a program opens it.
struct OpenedScene
{
    Scene scene;
    MeshList meshes;  ///< loadSceneMeshes's: index = object index
};

/// The one way to open a scene file in one go: readSceneFile(path, resolver), then
/// loadSceneMeshes in the file's folder (made absolute). The first Error of either (the editor's
/// File → Open does the same two steps with the meshes on its loader thread).
Result<OpenedScene> openSceneFile(const std::string &path, const MaterialResolver &resolver = {},
                                  const SceneMeshOptions &options = {}, SceneMeshFailure *failure = nullptr);

}  // namespace core
