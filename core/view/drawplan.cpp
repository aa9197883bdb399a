#include "core/view/drawplan.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>

namespace core {

DrawMesh prepareDrawMesh(const Mesh &mesh)
{
    DrawMesh g;
    // Orientation, holes and the runs of the hole pass once per upload (a geometry change),
    // not per frame.
    MeshCulling culling = prepareCulling(mesh);
    g.cullable = culling.cullable;
    g.outward = culling.outward;
    g.caps = std::move(culling.caps);
    g.runs = std::move(culling.runs);
    g.planes = std::move(culling.planes);
    g.lo = culling.lo;
    g.hi = culling.hi;
    // The side of the normals over the triangles in draw order; the others move to the end.
    std::vector<std::uint32_t> indices = std::move(culling.indices);
    const NormalSide side = normalSide(mesh, indices);
    g.normalSide = side.side;
    g.mainCount = int(indices.size());
    for (const std::uint32_t t : side.others) {
        const std::uint32_t a = indices[size_t(t) * 3], b = indices[size_t(t) * 3 + 1], c = indices[size_t(t) * 3 + 2];
        indices.insert(indices.end(), {a, b, c});
        indices[size_t(t) * 3 + 1] = indices[size_t(t) * 3 + 2] = indices[size_t(t) * 3];  // no area
        if (size_t(t) < g.planes.size())
            g.planes[t] = glm::dvec4(0.0);  // drawn with the others, not in its run
    }
    for (MeshCulling::Run &run : g.runs)
        for (int i = 0; i < run.indexCount / 3; ++i)
            if (g.planes[size_t(run.firstIndex / 3 + i)] == glm::dvec4(0.0))
                run.withArea &= ~(std::uint32_t(1) << i);
    g.indices = std::move(indices);
    if (!g.runs.empty() && !g.caps.empty())
        g.positions = mesh.positions;
    return g;
}

namespace {

/// Window coordinates (GL's bottom-left origin) of object-space point p in `viewport`; false
/// when p is at or behind the eye (clip w ≤ 0) and has none.
bool toWindow(const glm::dmat4 &objectToClip, const WindowRect &viewport, const glm::dvec3 &p, glm::dvec2 &w)
{
    const glm::dvec4 clip = objectToClip * glm::dvec4(p, 1.0);
    if (!(clip.w > 0.0))
        return false;
    w.x = viewport.x0 + (clip.x / clip.w + 1.0) * 0.5 * (viewport.x1 - viewport.x0);
    w.y = viewport.y0 + (clip.y / clip.w + 1.0) * 0.5 * (viewport.y1 - viewport.y0);
    return true;
}

}  // namespace

WindowRect holeWindow(const std::vector<glm::vec3> &caps, bool outward, const glm::dvec3 &eyeObject,
                      const glm::dmat4 &objectToClip, const WindowRect &viewport, const WindowRect &within)
{
    glm::dvec2 lo(std::numeric_limits<double>::infinity()), hi = -lo;
    const double side = outward ? 1.0 : -1.0;
    for (size_t t = 0; t + 2 < caps.size(); t += 3) {
        const glm::dvec3 a(caps[t]), b(caps[t + 1]), c(caps[t + 2]);
        const glm::dvec3 n = glm::cross(b - a, c - a) * side;  // outward for the capped surface
        const glm::dvec3 toEye = eyeObject - a;
        // Seen from its inner side a cap lets no ray in; edge-on (within rounding) counts as seen.
        if (glm::dot(n, toEye) < -1e-9 * glm::length(n) * glm::length(toEye))
            continue;
        for (const glm::dvec3 &p : {a, b, c}) {
            glm::dvec2 w;
            if (!toWindow(objectToClip, viewport, p, w))
                return within;
            lo = glm::min(lo, w);
            hi = glm::max(hi, w);
        }
    }
    if (!(lo.x <= hi.x) || !(lo.y <= hi.y))
        return {};  // no cap faces the eye
    return pixelBounds(lo, hi, 1.0, within);
}

WindowPlanes::WindowPlanes(const glm::dmat4 &objectToClip, const WindowRect &viewport, const WindowRect &rect)
{
    const glm::dmat4 m = glm::transpose(objectToClip);  // m[i]: row i of objectToClip
    const double sx = 2.0 / double(viewport.x1 - viewport.x0), sy = 2.0 / double(viewport.y1 - viewport.y0);
    const double ux0 = (rect.x0 - 1.0 - viewport.x0) * sx - 1.0, ux1 = (rect.x1 + 1.0 - viewport.x0) * sx - 1.0;
    const double uy0 = (rect.y0 - 1.0 - viewport.y0) * sy - 1.0, uy1 = (rect.y1 + 1.0 - viewport.y0) * sy - 1.0;
    m_planes = {m[0] - ux0 * m[3], ux1 * m[3] - m[0], m[1] - uy0 * m[3], uy1 * m[3] - m[1], m[3]};
}

namespace {

/// Whether every corner of the box [lo, hi] lies beyond the near plane under `modelView`.
bool beyondNear(const glm::dvec3 &lo, const glm::dvec3 &hi, const glm::dmat4 &modelView, double zNear)
{
    double nearest = std::numeric_limits<double>::infinity();
    for (int c = 0; c < 8; ++c) {
        const glm::dvec3 corner((c & 1) ? hi.x : lo.x, (c & 2) ? hi.y : lo.y, (c & 4) ? hi.z : lo.z);
        nearest = std::min(nearest, -(modelView * glm::dvec4(corner, 1.0)).z);
    }
    return nearest > zNear;
}

/// Appends the triangles of `run` whose bits are set in `bits`, in order.
void appendTriangles(const std::uint32_t *indices, const MeshCulling::Run &run, std::uint32_t bits,
                     std::uint32_t *list, std::size_t &used)
{
    const std::uint32_t *first = indices + run.firstIndex;
    for (; bits != 0; bits &= bits - 1) {
        std::copy_n(first + 3 * std::countr_zero(bits), 3, list + used);
        used += 3;
    }
}

/// planObjectDraw's lists: pass 1's triangles that may show the eye the winding it keeps (a
/// run all of whose triangles with area may, whole), then the hole pass's that may show the
/// other winding and whose window bounds meet the hole window.
void listTriangles(const DrawMesh &mesh, const ObjectView &view, bool keepCcw, ObjectDrawPlan &plan,
                   std::vector<std::uint32_t> &list, std::vector<RunFacing> &facings)
{
    facings.clear();
    for (const MeshCulling::Run &run : mesh.runs)
        facings.push_back(runFacing(run, mesh.planes, plan.eyeObject));
    if (list.size() < size_t(mesh.mainCount) * 2)
        list.resize(size_t(mesh.mainCount) * 2);  // at most every triangle in each pass; kept
    std::size_t used = 0;
    const std::uint32_t *const indices = mesh.indices.data();
    for (size_t r = 0; r < mesh.runs.size(); ++r) {
        const MeshCulling::Run &run = mesh.runs[r];
        const std::uint32_t keeps = keepCcw ? facings[r].ccwTriangles : facings[r].cwTriangles;
        if (keeps == 0) {
            ++plan.skippedRuns;
        } else if (keeps == run.withArea) {
            std::copy_n(indices + run.firstIndex, run.indexCount, list.data() + used);
            used += size_t(run.indexCount);
        } else {
            appendTriangles(indices, run, keeps, list.data(), used);
        }
    }
    plan.frontCount = used;
    const WindowRect hole = mesh.caps.empty() ? WindowRect {}
                                              : holeWindow(mesh.caps, mesh.outward, plan.eyeObject,
                                                           plan.objectToClip, view.viewport, view.viewport);
    if (!hole.empty()) {
        const WindowPlanes window(plan.objectToClip, view.viewport, hole);
        for (size_t r = 0; r < mesh.runs.size(); ++r) {
            const MeshCulling::Run &run = mesh.runs[r];
            std::uint32_t shows = keepCcw ? facings[r].cwTriangles : facings[r].ccwTriangles;
            if (shows == 0) {
                ++plan.skippedRuns;
                continue;
            }
            if (!window.meetsBox(run.lo, run.hi))
                continue;
            for (std::uint32_t bits = shows; bits != 0; bits &= bits - 1) {
                const int k = std::countr_zero(bits);
                const std::uint32_t *v = indices + run.firstIndex + 3 * k;
                if (!window.meetsTriangle(mesh.positions[v[0]], mesh.positions[v[1]], mesh.positions[v[2]]))
                    shows &= ~(std::uint32_t(1) << k);
            }
            appendTriangles(indices, run, shows, list.data(), used);
        }
    }
    plan.holeCount = used - plan.frontCount;
}

}  // namespace

ObjectDrawPlan planObjectDraw(const DrawMesh &mesh, const ObjectView &view, std::vector<std::uint32_t> &list,
                              std::vector<RunFacing> &facings)
{
    ObjectDrawPlan plan;
    const glm::dmat4 &model = view.model;
    plan.objectToClip = view.viewProjection * model;
    // The side the eye sees by the winding where the mesh's normals lie on one side of all its
    // triangles but a few (those few are drawn apart, by the plane): that side, mirrored by a
    // transform with det < 0, is the front face.
    const double det = glm::determinant(glm::dmat3(model));
    const bool flat = !std::isfinite(det) || det == 0.0;
    plan.byWinding = view.sideByWinding && mesh.normalSide != 0 && !flat;
    plan.normalSideCcw = (mesh.normalSide > 0) == (det > 0.0);
    // Back-face culling where it changes no pixel. Take mesh + caps (its holes closed,
    // core::SurfaceTopology): a closed, consistently oriented surface. Along a ray from an eye
    // outside its bounds the first crossing enters it, through a front face or through a cap
    // from outside; so a back face that is the nearest hit of the mesh lies behind a cap that
    // faces the eye, inside the window bounds of that cap. Pass 1 draws the front faces; pass
    // 2 the back faces, scissored to those bounds (none when every hole faces away; a closed
    // mesh has no caps). Both passes keep the nearest fragment, so the image is the one-pass
    // image. This assumes the capped surface does not pass through itself inside out;
    // tests/gl/culling_test.cpp holds the images equal on the builtins, on cups seen into and
    // on real models (docs/performance.md). Otherwise (no volume, many holes, the eye inside
    // the bounds) every face is drawn.
    plan.cull = view.cullHidden && mesh.cullable && !flat &&
                beyondNear(mesh.lo, mesh.hi, view.view * model, view.zNear);
    // A mirroring transform (det < 0) or an inward-facing mesh turns the winding. The front
    // face is the outside, or with SIDE_BY_WINDING the normals' side.
    const bool ccwOutside = mesh.outward == (det > 0.0);
    plan.frontCcw = plan.byWinding ? plan.normalSideCcw : ccwOutside;
    plan.outsideIsFront = plan.frontCcw == ccwOutside;
    if (!plan.cull)
        return plan;
    plan.eyeObject = glm::dvec3(glm::inverse(model) * glm::dvec4(view.eye, 1.0));
    // The runs that face the eye only the culled way are not drawn at all: the culling would
    // drop every triangle of them, but only after the vertex stage, clipping and triangle setup
    // (the main thread's work under llvmpipe). Pass 1 keeps the outside faces; in object space
    // (a mirroring model turns the winding) those are the ones wound keepCcw as the eye sees them.
    const bool keepCcw = (plan.outsideIsFront == plan.frontCcw) != (det < 0.0);
    plan.skipRuns = view.skipFacingAway && !mesh.runs.empty();
    if (plan.skipRuns)
        listTriangles(mesh, view, keepCcw, plan, list, facings);
    return plan;
}

std::vector<IndexRange> runsMeeting(const std::vector<MeshCulling::Run> &runs, const WindowPlanes &window)
{
    std::vector<IndexRange> ranges;
    int end = -1;
    for (const MeshCulling::Run &run : runs) {
        if (!window.meetsBox(run.lo, run.hi))
            continue;
        if (run.firstIndex == end)
            ranges.back().count += run.indexCount;
        else
            ranges.push_back({run.firstIndex, run.indexCount});
        end = run.firstIndex + run.indexCount;
    }
    return ranges;
}

}  // namespace core
