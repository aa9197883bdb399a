#pragma once
// A scene's File meshes as one shared, immutable set (index = object index): the editor's
// document, its undo steps, the GL renderer and the analysis jobs hold the same set by this
// handle and compare sets by identity (the pointer), never element by element; an edit that
// changes a mesh makes a new set. Null means no meshes.
#include "core/model/mesh.h"

#include <memory>
#include <vector>

namespace core {

using MeshSet = std::shared_ptr<const std::vector<Mesh>>;

}  // namespace core
