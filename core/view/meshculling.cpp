#include "core/view/meshculling.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <tuple>
#include <utility>

namespace core {

std::uint64_t spreadBits(std::uint64_t v)
{
    v &= 0x1fffff;
    v = (v | v << 32) & 0x1f00000000ffffULL;
    v = (v | v << 16) & 0x1f0000ff0000ffULL;
    v = (v | v << 8) & 0x100f00f00f00f00fULL;
    v = (v | v << 4) & 0x10c30c30c30c30c3ULL;
    v = (v | v << 2) & 0x1249249249249249ULL;
    return v;
}

MeshCulling prepareCulling(const Mesh &mesh)
{
    MeshCulling g;
    glm::vec3 lo, hi;
    positionBounds(mesh.positions, lo, hi);
    g.lo = glm::dvec3(lo);
    g.hi = glm::dvec3(hi);
    // A surface without volume (a plane: mesh + cap enclose nothing) has no outside to cull
    // from, and one with many holes would have its second pass cover most of it.
    SurfaceTopology topology = surfaceTopology(mesh);
    const glm::dvec3 size = g.hi - g.lo;
    const double extent = std::max({size.x, size.y, size.z});
    const double minVolume = 1e-6 * extent * extent * extent;
    g.cullable = topology.oriented && std::abs(topology.cappedVolume) > minVolume &&
                 topology.caps.size() / 3 <= mesh.triangleCount() / 4;
    g.outward = topology.cappedVolume >= 0.0;
    g.indices = mesh.indices;
    if (g.cullable)
        g.caps = std::move(topology.caps);
    const size_t n = mesh.triangleCount();
    if (g.cullable && (!g.caps.empty() || n >= size_t(MeshCulling::kMinRuns * MeshCulling::kRunTriangles))) {
        // Runs of nearby triangles: sort by the direction the triangle faces, then by the
        // Morton code of its centroid.
        std::vector<std::tuple<int, std::uint64_t, std::uint32_t>> order(n);
        std::vector<glm::dvec4> planeOf(n, glm::dvec4(0.0));  // by the mesh's own triangle order
        const glm::dvec3 scale = 2097151.0 / glm::max(size, glm::dvec3(1e-30));
        for (size_t t = 0; t < n; ++t) {
            glm::dvec3 c(0.0);
            for (int k = 0; k < 3; ++k)
                c += glm::dvec3(mesh.positions[mesh.indices[t * 3 + size_t(k)]]);
            const glm::dvec3 q = glm::clamp((c / 3.0 - g.lo) * scale, 0.0, 2097151.0);
            // The face of the cube its normal points through (±x, ±y, ±z), before the Morton code:
            // a run then holds nearby triangles that face about the same way, so more runs face
            // the eye one way only (runFacing) than runs by position alone.
            const glm::dvec3 a(mesh.positions[mesh.indices[t * 3]]), b(mesh.positions[mesh.indices[t * 3 + 1]]),
                d(mesh.positions[mesh.indices[t * 3 + 2]]);
            const glm::dvec3 f = glm::cross(b - a, d - a), m = glm::abs(f);
            const double length = glm::length(f);
            if (length > 0.0 && std::isfinite(length))
                planeOf[t] = glm::dvec4(f / length, glm::dot(f / length, a));
            const int axis = m.x >= m.y && m.x >= m.z ? 0 : m.y >= m.z ? 1 : 2;
            const int bucket = axis * 2 + (f[axis] < 0.0 ? 1 : 0);
            order[t] = {bucket, spreadBits(std::uint64_t(q.x)) | spreadBits(std::uint64_t(q.y)) << 1 |
                            spreadBits(std::uint64_t(q.z)) << 2,
                        std::uint32_t(t)};
        }
        std::sort(order.begin(), order.end());
        for (size_t k = 0; k < n; ++k)
            for (int v = 0; v < 3; ++v)
                g.indices[k * 3 + size_t(v)] = mesh.indices[size_t(std::get<2>(order[k])) * 3 + size_t(v)];
        // A run ends at kRunTriangles or where the next face of the cube begins, so that its
        // normals stay within one face's cone.
        for (size_t first = 0, end = 0; first < n; first = end) {
            end = first + 1;
            while (end < n && end - first < size_t(MeshCulling::kRunTriangles) &&
                   std::get<0>(order[end]) == std::get<0>(order[first]))
                ++end;
            MeshCulling::Run run;
            run.firstIndex = int(first * 3);
            run.indexCount = int((end - first) * 3);
            run.lo = glm::dvec3(std::numeric_limits<double>::infinity());
            run.hi = -run.lo;
            for (int i = 0; i < run.indexCount; ++i) {
                const glm::dvec3 p(mesh.positions[g.indices[size_t(run.firstIndex + i)]]);
                run.lo = glm::min(run.lo, p);
                run.hi = glm::max(run.hi, p);
            }
            g.runs.push_back(run);
        }
        g.planes.resize(n);
        for (size_t k = 0; k < n; ++k)
            g.planes[k] = planeOf[std::get<2>(order[k])];
        // Each run's cone of normals: the mean direction of its triangles' unit normals and
        // how far the farthest strays from it.
        for (MeshCulling::Run &run : g.runs) {
            const size_t first = size_t(run.firstIndex / 3), last = first + size_t(run.indexCount / 3);
            glm::dvec3 sum(0.0);
            for (size_t t = first; t < last; ++t) {
                sum += glm::dvec3(g.planes[t]);
                if (glm::dvec3(g.planes[t]) != glm::dvec3(0.0))
                    run.withArea |= std::uint32_t(1) << (t - first);
            }
            const double length = glm::length(sum);
            if (!(length > 0.0))
                continue;  // no triangle with area, or normals that cancel: no cone
            run.axis = sum / length;
            double spread = 0.0;
            for (size_t t = first; t < last; ++t) {
                const glm::dvec3 normal(g.planes[t]);
                if (normal != glm::dvec3(0.0))
                    spread = std::max(spread, glm::length(normal - run.axis));
            }
            run.spread = spread * (1.0 + 1e-12) + 1e-15;
        }
    }
    return g;
}

namespace {

/// The greatest distance from `eye` to a corner of the run's box (runFacing's margin is
/// kRunFacingMargin times it).
double farthestCorner(const MeshCulling::Run &run, const glm::dvec3 &eye)
{
    return glm::length(glm::max(glm::abs(eye - run.lo), glm::abs(eye - run.hi)));
}

}  // namespace

std::optional<RunFacing> coneFacing(const MeshCulling::Run &run, const glm::dvec3 &eye)
{
    if (!(run.spread < 1.0))
        return std::nullopt;
    // A triangle of the run with plane (n, w) through its vertex a: s = n · eye − w
    // = n · (eye − a), with n = axis + d, |d| ≤ spread, and a in the run's box, so
    // axis · eye − max over the box of axis · p − spread · |eye − a| ≤ s ≤ the same with min, +.
    const glm::dvec3 centre = 0.5 * (run.lo + run.hi), half = 0.5 * (run.hi - run.lo);
    const double reach = glm::dot(glm::abs(run.axis), half);
    const double along = glm::dot(run.axis, eye - centre);
    const double distance = farthestCorner(run, eye);
    const double margin = kRunFacingMargin * distance;
    // Rounding of the stored planes and of s (relative 1e-16), with room to spare.
    const double slack = 1e-9 * (distance + glm::length(glm::abs(eye)) +
                                 glm::length(glm::max(glm::abs(run.lo), glm::abs(run.hi))));
    const double lower = along - reach - run.spread * distance;
    const double upper = along + reach + run.spread * distance;
    if (lower > margin + slack)
        return RunFacing {run.withArea, 0};
    if (upper < -(margin + slack))
        return RunFacing {0, run.withArea};
    return std::nullopt;  // not finite, or the cone straddles the eye: triangle by triangle
}

RunFacing runFacing(const MeshCulling::Run &run, const std::vector<glm::dvec4> &planes, const glm::dvec3 &eye)
{
    if (const std::optional<RunFacing> byCone = coneFacing(run, eye))
        return *byCone;
    RunFacing facing;
    const double margin = kRunFacingMargin * farthestCorner(run, eye);
    const size_t first = size_t(run.firstIndex / 3);
    const size_t count = std::min(size_t(run.indexCount / 3), planes.size() - std::min(first, planes.size()));
    std::uint32_t ccw = 0, cw = 0;
    for (size_t i = 0; i < count; ++i) {
        const glm::dvec4 &p = planes[first + i];
        const double s = p.x * eye.x + p.y * eye.y + p.z * eye.z - p.w;
        const std::uint32_t bit = std::uint32_t(1) << i;
        if (s >= margin) {
            ccw |= bit;
        } else if (s <= -margin) {
            cw |= bit;
        } else {  // within the margin of edge-on, or a NaN (an eye not finite): both
            ccw |= bit;
            cw |= bit;
        }
    }
    facing.ccwTriangles = ccw & run.withArea;
    facing.cwTriangles = cw & run.withArea;
    return facing;
}

NormalSide normalSide(const Mesh &mesh)
{
    return normalSide(mesh, mesh.indices);
}

NormalSide normalSide(const Mesh &mesh, const std::vector<std::uint32_t> &indices)
{
    NormalSide result;
    if (mesh.normals.size() != mesh.positions.size())
        return result;
    std::vector<std::uint32_t> ccwOthers, cwOthers;  // the triangles not on each side
    size_t counted = 0;
    const size_t n = indices.size() / 3;
    for (size_t t = 0; t < n; ++t) {
        const std::uint32_t i[3] = {indices[t * 3], indices[t * 3 + 1], indices[t * 3 + 2]};
        if (i[0] >= mesh.positions.size() || i[1] >= mesh.positions.size() || i[2] >= mesh.positions.size())
            return result;
        const glm::dvec3 a(mesh.positions[i[0]]), b(mesh.positions[i[1]]), c(mesh.positions[i[2]]);
        const glm::dvec3 f = glm::cross(b - a, c - a);
        const double area2 = glm::length(f);
        if (!(area2 > 0.0) || !std::isfinite(area2))
            continue;  // no area: never rasterised
        ++counted;
        bool ccw = true, cw = true;
        for (const std::uint32_t v : i) {
            const double s = glm::dot(glm::dvec3(mesh.normals[v]), f);
            ccw = ccw && s > kNormalSideMargin * area2;
            cw = cw && s < -kNormalSideMargin * area2;
        }
        if (!ccw)
            ccwOthers.push_back(std::uint32_t(t));
        if (!cw)
            cwOthers.push_back(std::uint32_t(t));
    }
    if (counted == 0)
        return result;
    const size_t allowed = counted / kNormalSideOthersPer * kMaxNormalSideOthers;
    if (ccwOthers.size() <= allowed && ccwOthers.size() <= cwOthers.size()) {
        result.side = 1;
        result.others = std::move(ccwOthers);
    } else if (cwOthers.size() <= allowed) {
        result.side = -1;
        result.others = std::move(cwOthers);
    }
    return result;
}

}  // namespace core
