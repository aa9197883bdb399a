#pragma once
// Triangle meshes for rasterizers: the builtin geometry of CONTRACT §2 tessellated, and the
// container that model import fills. Positions and normals in object space.
#include "core/model/scene.h"

#include <cstdint>
#include <vector>

namespace core {

struct Mesh
{
    std::vector<glm::vec3> positions;
    std::vector<glm::vec3> normals;      ///< per vertex, unit length
    std::vector<std::uint32_t> indices;  ///< triangles, counter-clockwise seen from outside
    size_t triangleCount() const { return indices.size() / 3; }
};

/// Unit UV sphere at the origin: `segments` longitudes and segments/2 latitudes (segments ≥ 3;
/// odd counts round the latitudes down, at least 2), exact normals (= positions) at vertices.
Mesh makeSphere(int segments);
/// The square [−1, 1]² in the XZ plane at y = 0, normal +Y (two triangles).
Mesh makePlane();
/// The cube [−1, 1]³ with face normals (24 vertices, 12 triangles).
Mesh makeCube();
/// The mesh for a builtin geometry (Sphere, Plane, Cube); File geometry is not builtin and
/// yields an empty mesh (model import fills it).
Mesh makeBuiltin(const Geometry &g);

} // namespace core
