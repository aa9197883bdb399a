#pragma once
// Triangle meshes for rasterizers: the builtin geometry of CONTRACT §2 tessellated, and the
// container that model import fills. Positions and normals in object space.
#include "core/model/scene.h"
#include "core/model/texture.h"

#include <cstdint>
#include <vector>

namespace core {

struct Mesh
{
    std::vector<glm::vec3> positions;
    std::vector<glm::vec3> normals;      ///< per vertex, unit length
    std::vector<std::uint32_t> indices;  ///< triangles, counter-clockwise seen from outside
    /// CONTRACT §6 texture coordinates (u, v) per vertex: a model's first set (Assimp's channel
    /// 0), the builtins' as the contract defines them; empty when the mesh has none.
    std::vector<glm::vec2> uvs;
    bool hasUvs() const { return !uvs.empty() && uvs.size() == positions.size(); }
    /// CONTRACT §6: the images embedded in the model file, by Assimp's index (null: one that
    /// could not be decoded); a map "*N" of the object names image N (core::mapTexture).
    std::vector<TextureHandle> embeddedTextures;
    size_t triangleCount() const { return indices.size() / 3; }
};

/// Unit UV sphere at the origin: `segments` longitudes and segments/2 latitudes (segments ≥ 3;
/// odd counts round the latitudes down, at least 2), exact normals (= positions) at vertices.
/// Its uvs are core::sphereUv's, unwrapped along each row (u runs from 0.75 to 1.75: the
/// lookup repeats), and each pole vertex takes the u of the middle of its one triangle.
Mesh makeSphere(int segments);
/// The square [−1, 1]² in the XZ plane at y = 0, normal +Y (two triangles), uvs core::planeUv's.
Mesh makePlane();
/// The cube [−1, 1]³ with face normals (24 vertices, 12 triangles), uvs core::cubeUv's.
Mesh makeCube();
/// The mesh for a builtin geometry (Sphere, Plane, Cube); File geometry is not builtin and
/// yields an empty mesh (model import fills it).
Mesh makeBuiltin(const Geometry &g);

/// Per coordinate, the least and the greatest of `positions` (a NaN coordinate is passed
/// over; none: lo = +∞, hi = −∞). Exact, in float, and written so that the compiler can run it
/// on four floats at once: the scene's boxes and the variant key read it every frame.
void positionBounds(const std::vector<glm::vec3> &positions, glm::vec3 &lo, glm::vec3 &hi);

/// True when the mesh is a closed, consistently oriented surface: after welding vertices at
/// the same position (to within 1e-6 of the largest coordinate, so a UV seam or a split
/// vertex of an imported model counts as one vertex) and dropping triangles that collapse to
/// an edge or a point, every directed edge a→b occurs exactly once and its reverse b→a exactly
/// once (each edge shared by exactly two triangles that traverse it in opposite directions).
/// Empty meshes are not closed. Seen from outside such a surface, a back face is always hidden
/// behind a front face of the same mesh, which is what makes back-face culling exact.
bool isClosedManifold(const Mesh &mesh);

/// What exact back-face culling needs to know about a mesh (ui::GlRenderer, docs/performance.md
/// "Culling open meshes"), computed on the welded surface of isClosedManifold.
struct SurfaceTopology
{
    /// Every directed edge a→b occurs at most once and the mesh has a triangle with area: the
    /// triangles are consistently oriented and no edge is shared by more than two of them.
    bool oriented = false;
    /// Triangles (three positions each) that close every hole: the border edges (those whose
    /// reverse no triangle has) decompose into loops v0→v1→…→v0, and each loop is closed by the
    /// fan (v0, v[i+1], v[i]), wound against the loop, so mesh + caps is a closed, consistently
    /// oriented surface. Empty for a closed mesh, and when `oriented` is false.
    std::vector<glm::vec3> caps;
    /// Number of holes (loops).
    int holes = 0;
    /// signedVolume of mesh + caps: its sign says which side of the capped surface is out.
    double cappedVolume = 0.0;
};
SurfaceTopology surfaceTopology(const Mesh &mesh);
/// Signed volume Σ p0·(p1 × p2) / 6 over the triangles: positive when a closed mesh's
/// triangles are counter-clockwise seen from outside (its front faces face out), negative when
/// they face in.
double signedVolume(const Mesh &mesh);

}  // namespace core
