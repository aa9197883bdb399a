#pragma once
// A scene's File meshes as shared, immutable handles, compared by identity (the pointer), never
// element by element:
// - MeshHandle: one mesh. The GL renderer's mesh cache keys its buffers by it, so a list that
//   gains or loses an object uploads only the mesh it has not seen.
// - MeshList: one handle per object (index = object index; null: the object has no mesh, a
//   builtin or a model not loaded). Copying a list copies handles, not meshes.
// - MeshSet: one list shared as a whole (null: no meshes). The editor's document, its undo
//   steps, the renderer and the analysis jobs hold the same set; the same set again means
//   nothing changed. An edit that changes the list makes a new set of the same handles.
#include "core/model/mesh.h"

#include <memory>
#include <vector>

namespace core {

using MeshHandle = std::shared_ptr<const Mesh>;
using MeshList = std::vector<MeshHandle>;
using MeshSet = std::shared_ptr<const MeshList>;

/// The mesh of object `index` (null: no list, or no mesh for that object).
inline const Mesh *meshAt(const MeshList *meshes, size_t index)
{
    return meshes && index < meshes->size() ? (*meshes)[index].get() : nullptr;
}
inline const Mesh *meshAt(const MeshList &meshes, size_t index)
{
    return meshAt(&meshes, index);
}

/// Meshes not yet shared (a test's, a generator's) as a list: each mesh with a vertex or an
/// index in a handle of its own, an empty one as a null handle.
inline MeshList shareMeshes(std::vector<Mesh> meshes)
{
    MeshList list(meshes.size());
    for (size_t i = 0; i < meshes.size(); ++i)
        if (!meshes[i].positions.empty() || !meshes[i].indices.empty())
            list[i] = std::make_shared<const Mesh>(std::move(meshes[i]));
    return list;
}

}  // namespace core
