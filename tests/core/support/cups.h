#pragma once
// Open meshes for the culling tests (meshculling_test, drawplan_test).
#include "core/model/mesh.h"

#include <cstddef>
#include <cstdint>
#include <vector>

namespace testsupport {

/// `mesh` without the triangles whose three vertices have y above `cut`: an open cup.
inline core::Mesh withoutTop(core::Mesh mesh, float cut)
{
    std::vector<std::uint32_t> kept;
    for (size_t t = 0; t < mesh.triangleCount(); ++t) {
        bool top = true;
        for (int k = 0; k < 3; ++k)
            top = top && mesh.positions[mesh.indices[t * 3 + size_t(k)]].y > cut;
        if (!top)
            kept.insert(kept.end(), mesh.indices.begin() + std::ptrdiff_t(t * 3),
                        mesh.indices.begin() + std::ptrdiff_t(t * 3 + 3));
    }
    mesh.indices = kept;
    return mesh;
}

}  // namespace testsupport
