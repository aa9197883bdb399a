#pragma once
// Meshes for a scene's File geometry, read through core's model import (the one Assimp
// adapter), for the renderers: index = object index, empty for builtin objects.
#include "core/io/error.h"
#include "core/model/mesh.h"
#include "core/model/scene.h"

#include <string>
#include <vector>

namespace ui {

/// Reads every File object's model, the path relative to `sceneDir` unless absolute.
/// The first unreadable model gives its Error (file and reason); builtins get empty meshes.
core::Result<std::vector<core::Mesh>> loadObjectMeshes(const core::Scene &scene, const std::string &sceneDir);

}  // namespace ui
