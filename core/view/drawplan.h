#pragma once
// What the scene pass draws of one object in one view, decided from plain data before any GL
// call (ui::ScenePass, docs/performance.md "Culling open meshes", "Runs that face away"):
// whether its back faces may be culled, which winding is the front face, which triangles the
// front pass and the hole pass submit, and the window through which the hole pass can see
// in. The mesh side (DrawMesh) is prepared once per upload; the plan (planObjectDraw) per
// object and view. No GL; tests in tests/core/drawplan_test.cpp.
#include "core/model/mesh.h"
#include "core/view/meshculling.h"
#include "core/view/windowrect.h"

#include <glm/glm.hpp>

#include <array>
#include <cstdint>
#include <vector>

namespace core {

/// A mesh as the scene pass draws it: core::prepareCulling's runs, with the triangles whose
/// vertex normals are off the mesh's side (core::normalSide's others) moved to the end.
struct DrawMesh
{
    /// Back faces may be culled (core::MeshCulling::cullable).
    bool cullable = false;
    bool outward = true;          ///< capped volume > 0: counter-clockwise from outside
    std::vector<glm::vec3> caps;  ///< core::SurfaceTopology::caps (empty: closed)
    /// Runs of nearby triangles (Morton order of their centroids) and a plane per triangle;
    /// the triangles off the normals' side have a zero plane and no bit in their run's withArea.
    std::vector<MeshCulling::Run> runs;
    std::vector<glm::dvec4> planes;
    glm::dvec3 lo {0.0}, hi {0.0};  ///< object-space bounds of the positions
    /// core::normalSide: +1 / −1 the vertex normals on the counter-clockwise / clockwise side
    /// of the triangles in [0, mainCount) (drawn with SIDE_BY_WINDING, that side the front
    /// face), 0 not. The triangles off that side are stored in [mainCount, indices.size()) and
    /// replaced by triangles without area in [0, mainCount), so the runs keep their offsets.
    int normalSide = 0;
    int mainCount = 0;
    std::vector<std::uint32_t> indices;  ///< every triangle, in draw order
    std::vector<glm::vec3> positions;    ///< with caps: the hole pass's window test
};

/// The draw preparation of `mesh` (positions, normals of the same count and indices
/// non-empty).
DrawMesh prepareDrawMesh(const Mesh &mesh);


/// The window rectangle through which a ray from the eye can enter an open mesh: the union of
/// the window bounds of the cap triangles whose outer side faces the eye (`eyeObject`, object
/// space), widened by a pixel for rounding, clipped to `within` (the viewport, or less under
/// a scissor). Empty when every hole faces away; all of `within` when a cap vertex cannot be
/// projected (at or behind the eye).
WindowRect holeWindow(const std::vector<glm::vec3> &caps, bool outward, const glm::dvec3 &eyeObject,
                      const glm::dmat4 &objectToClip, const WindowRect &viewport, const WindowRect &within);

/// Whether the window bounds of a box or a triangle (object space) meet one rect, without a
/// division: a point in front of the eye (clip w > 0) has its window x ≥ X exactly when
/// (row 0 − u · row 3) · (p, 1) ≥ 0, u the clip x/w of X; likewise for the other three edges.
/// Each edge is widened by a pixel, since a pixel is covered when its centre (i + 0.5) is
/// inside. Points meet the rect unless all are in front of the eye and all beyond one edge
/// (so a point behind the eye, which has no window position, meets it).
class WindowPlanes
{
public:
    WindowPlanes(const glm::dmat4 &objectToClip, const WindowRect &viewport, const WindowRect &rect);
    bool meetsTriangle(const glm::dvec3 &a, const glm::dvec3 &b, const glm::dvec3 &c) const;
    bool meetsBox(const glm::dvec3 &lo, const glm::dvec3 &hi) const;

private:
    std::array<glm::dvec4, 5> m_planes;
};

// Defined here, inline: planObjectDraw calls them per triangle and per run of every culled
// mesh each frame, and out of line they cost the frame 44 k instructions (the cat at 1 light).
inline bool WindowPlanes::meetsTriangle(const glm::dvec3 &a, const glm::dvec3 &b, const glm::dvec3 &c) const
{
    const glm::dvec4 pa(a, 1.0), pb(b, 1.0), pc(c, 1.0);
    const glm::dvec4 &w = m_planes[4];
    if (!(glm::dot(w, pa) > 0.0 && glm::dot(w, pb) > 0.0 && glm::dot(w, pc) > 0.0))
        return true;
    for (size_t e = 0; e < 4; ++e) {
        const glm::dvec4 &q = m_planes[e];
        if (glm::dot(q, pa) < 0.0 && glm::dot(q, pb) < 0.0 && glm::dot(q, pc) < 0.0)
            return false;
    }
    return true;
}

inline bool WindowPlanes::meetsBox(const glm::dvec3 &lo, const glm::dvec3 &hi) const
{
    const glm::dvec3 centre = 0.5 * (lo + hi), half = 0.5 * (hi - lo);
    const auto least = [&](const glm::dvec4 &q) {
        return glm::dot(glm::dvec3(q), centre) + q.w - glm::dot(glm::abs(glm::dvec3(q)), half);
    };
    const auto most = [&](const glm::dvec4 &q) {
        return glm::dot(glm::dvec3(q), centre) + q.w + glm::dot(glm::abs(glm::dvec3(q)), half);
    };
    if (!(least(m_planes[4]) > 0.0))
        return true;
    for (size_t e = 0; e < 4; ++e)
        if (most(m_planes[e]) < 0.0)
            return false;
    return true;
}

/// One object in one view.
struct ObjectView
{
    glm::dmat4 model {1.0};
    glm::dmat4 view {1.0};            ///< world → eye
    glm::dmat4 viewProjection {1.0};  ///< world → clip
    double zNear = 0.1;
    glm::dvec3 eye {0.0};  ///< world
    WindowRect viewport;
    bool cullHidden = true;      ///< RenderOptions::cullHidden
    bool skipFacingAway = true;  ///< RenderOptions::skipFacingAway
    /// RenderOptions::sideByWinding, and the view's program takes the side per pixel (Phong
    /// interpolation, not the visibility view).
    bool sideByWinding = true;
};

/// How the scene pass draws one object in one view.
struct ObjectDrawPlan
{
    glm::dmat4 objectToClip {1.0};
    /// The triangles [0, mainCount) take the side the eye sees from the winding
    /// (SIDE_BY_WINDING): the mesh's normals lie on one side, and the model does not flatten.
    bool byWinding = false;
    bool normalSideCcw = true;  ///< that side is counter-clockwise in window space
    /// Back faces culled where that changes no pixel: a cullable mesh wholly in front of the
    /// near plane. Then `frontCcw` is the front face's winding, and the faces whose outside
    /// the eye sees (kept by the front pass, culled by the hole pass) are the front faces
    /// when `outsideIsFront`, else the back faces.
    bool cull = false;
    bool frontCcw = true;
    bool outsideIsFront = true;
    glm::dvec3 eyeObject {0.0};  ///< with cull: the eye in object space
    /// With cull, skipFacingAway and runs: the front pass submits list[0, frontCount), the
    /// hole pass list[frontCount, frontCount + holeCount) (planObjectDraw's `list`).
    bool skipRuns = false;
    std::size_t frontCount = 0, holeCount = 0;
    /// Runs left out because they face the eye only the culled way (both passes).
    int skippedRuns = 0;
};

/// The plan of `mesh` in `view`. With skipRuns, the triangle lists are written to `list`
/// (grown as needed, kept by the caller to spare an allocation per object): of the runs that
/// may show the winding the front pass keeps (core::runFacing), the triangles that may; for
/// the hole pass, of those that may show the other winding, the ones whose window bounds meet
/// the hole window of the whole viewport. `facings` is scratch space likewise.
ObjectDrawPlan planObjectDraw(const DrawMesh &mesh, const ObjectView &view, std::vector<std::uint32_t> &list,
                              std::vector<RunFacing> &facings);

/// A range of indices.
struct IndexRange
{
    int first = 0, count = 0;
    bool operator==(const IndexRange &) const = default;
};
/// The hole pass without per-frame lists: the runs whose window bounds meet `window`, runs
/// that follow each other merged into one range.
std::vector<IndexRange> runsMeeting(const std::vector<MeshCulling::Run> &runs, const WindowPlanes &window);

}  // namespace core
