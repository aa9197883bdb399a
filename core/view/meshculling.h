#pragma once
// What exact back-face culling of one mesh needs, prepared once when its buffers are made (a
// geometry change), not per frame: whether its back faces may be culled at all, which side is
// out, the caps that close its holes, and the draw order of its triangles in runs of nearby
// ones, each of which a frame draws only where some triangle of it faces the eye the way the
// pass keeps, and in the hole pass only where its bounds meet a hole (ui::GlRenderer's
// core::planObjectDraw, docs/performance.md "Culling open meshes", "Runs that face away"). No GL: the
// renderer uploads `indices` as they are.
#include "core/model/mesh.h"

#include <cstdint>
#include <limits>
#include <optional>
#include <vector>

namespace core {

struct MeshCulling
{
    /// Back faces may be culled: the surface is consistently oriented (surfaceTopology), its
    /// holes are few (cap triangles ≤ a quarter of the triangles) and mesh + caps encloses a
    /// volume (|capped volume| > 1e-6 · extent³) whose sign says which side is out.
    bool cullable = false;
    bool outward = true;          ///< capped volume ≥ 0: counter-clockwise from outside
    std::vector<glm::vec3> caps;  ///< SurfaceTopology::caps when cullable (empty: closed)
    /// When cullable, with caps or at least kMinRuns runs' worth of triangles: the triangles in runs of
    /// kRunTriangles nearby ones that face about the same way (sorted by the cube face their
    /// normal points through, then by the Morton code of their centroids), each with the object-space
    /// box of its vertices. A frame skips the runs that face the eye only the culled way
    /// (runFacing), and the hole pass draws only the runs whose bounds meet the hole window.
    struct Run
    {
        int firstIndex = 0, indexCount = 0;
        glm::dvec3 lo {0.0}, hi {0.0};
        /// The cone of the unit normals of its triangles with area (planes): every one lies
        /// within `spread` of the unit `axis` (|n − axis| ≤ spread). Infinite spread: no cone
        /// (none with area, or normals that cancel); coneFacing then decides nothing.
        glm::dvec3 axis {0.0};
        double spread = std::numeric_limits<double>::infinity();
        /// Bit i: triangle i of the run has a plane (area); runFacing shows no other. Whoever
        /// zeroes a plane clears its bit.
        std::uint32_t withArea = 0;
    };
    static constexpr int kRunTriangles = 32;
    static constexpr int kMinRuns = 2;
    std::vector<Run> runs;
    /// The triangles in draw order: mesh.indices, reordered into the runs when there are any.
    std::vector<std::uint32_t> indices;
    /// With runs: per triangle of `indices`, the plane of its counter-clockwise winding, unit
    /// normal n = (b − a) × (c − a) / |…| in xyz and n · a in w; all zero for a triangle without
    /// area (never rasterised; a caller may zero a triangle it draws elsewhere).
    std::vector<glm::dvec4> planes;
    glm::dvec3 lo {0.0}, hi {0.0};  ///< object-space bounds of the positions
};

/// The culling preparation of `mesh` (positions non-empty; an empty mesh gives a box of
/// infinities and no culling).
MeshCulling prepareCulling(const Mesh &mesh);

/// Which windings the triangles of one run may show an eye at `eye` (object space): a
/// triangle with s = n · eye − w shows it counter-clockwise when s > 0 and clockwise when
/// s < 0 (the window-space winding, up to a mirroring transform). Within
/// kRunFacingMargin · (the greatest distance from `eye` to the run's box) of 0 it counts as
/// both: the rasteriser decides the side of a triangle seen nearly edge-on from snapped
/// vertices, and a skipped run must hold no triangle it would draw. Triangles without area
/// (zero planes) count as neither. A pass that culls one winding draws a run only when it may
/// show the other, and of it only the triangles that may.
struct RunFacing
{
    /// Which of the run's triangles may show each winding: bit i for its triangle i (the one
    /// at firstIndex + 3i).
    std::uint32_t ccwTriangles = 0, cwTriangles = 0;
    bool mayCcw() const { return ccwTriangles != 0; }
    bool mayCw() const { return cwTriangles != 0; }
};
RunFacing runFacing(const MeshCulling::Run &run, const std::vector<glm::dvec4> &planes, const glm::dvec3 &eye);
constexpr double kRunFacingMargin = 1e-3;
static_assert(MeshCulling::kRunTriangles <= 32, "RunFacing holds a bit per triangle of a run");

/// runFacing's answer from the run's cone of normals and its box alone, in a few operations
/// instead of one per triangle, when they decide it: every triangle shows `eye` one winding
/// by more than the margin (a bound through |n − axis| ≤ spread and the box, with room for
/// rounding). Nothing when the cone straddles the eye, the run has no cone or the eye is not
/// finite; runFacing then tests each triangle. Never an answer the triangles would not give
/// (the bits of the triangles with area, MeshCulling::Run::withArea, on the side decided).
std::optional<RunFacing> coneFacing(const MeshCulling::Run &run, const glm::dvec3 &eye);

/// On which side of its triangles' winding a mesh's vertex normals lie. A triangle is on the
/// counter-clockwise side (+1) when all three of its vertex normals n satisfy
/// n · (b − a) × (c − a) > kNormalSideMargin · |(b − a) × (c − a)|, on the clockwise side (−1)
/// when all three satisfy the opposite, on neither otherwise (mixed, or a normal within the
/// margin of the triangle's plane). `side` is the side of all triangles but those listed in
/// `others` (triangle numbers, ascending), when at most kMaxNormalSideOthers of every
/// kNormalSideOthersPer triangles are on another side or none; 0 otherwise (`others` empty).
/// Triangles without area are skipped (never drawn). On a triangle of `side`, an
/// interpolated normal (a convex blend of its three) lies on that side too, so the fragment
/// stage may take the side the eye sees from gl_FrontFacing, with that side made the front
/// face, instead of from the plane of the triangle (ui::GlRenderer, shaders/phong.frag
/// SIDE_BY_WINDING); the `others` are drawn the plane's way.
struct NormalSide
{
    int side = 0;
    std::vector<std::uint32_t> others;
};
NormalSide normalSide(const Mesh &mesh);
/// The same for the triangles `indices` over mesh's vertices (mesh.indices reordered, say).
NormalSide normalSide(const Mesh &mesh, const std::vector<std::uint32_t> &indices);
constexpr double kNormalSideMargin = 1e-3;
constexpr std::size_t kMaxNormalSideOthers = 1;
constexpr std::size_t kNormalSideOthersPer = 64;

/// The low 21 bits of v spread to every third bit (one axis of a 63-bit Morton code).
std::uint64_t spreadBits(std::uint64_t v);

}  // namespace core
