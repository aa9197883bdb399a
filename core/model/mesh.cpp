#include "core/model/mesh.h"

#include "core/model/geometry.h"
#include "core/model/texturelookup.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <map>

namespace core {

Mesh makeSphere(int segments)
{
    const int slices = std::max(segments, 3);
    const int stacks = std::max(slices / 2, 2);
    Mesh m;
    // (slices + 1) columns so the seam has its own vertices with the same position.
    for (int j = 0; j <= stacks; ++j) {
        const double theta = M_PI * double(j) / double(stacks);  // 0 at +Y pole
        for (int i = 0; i <= slices; ++i) {
            const double phi = 2.0 * M_PI * double(i) / double(slices);
            const glm::dvec3 p(std::sin(theta) * std::cos(phi), std::cos(theta),
                               -std::sin(theta) * std::sin(phi));
            m.positions.emplace_back(p);
            m.normals.emplace_back(p);
            // sphereUv of p without its wrap: atan2(x, z) = φ + π/2 here. A pole vertex serves
            // one triangle, the one to its left at the top and to its right at the bottom.
            const double column = j == 0 ? double(i) - 0.5 : j == stacks ? double(i) + 0.5 : double(i);
            m.uvs.emplace_back(0.75 + column / double(slices), 1.0 - double(j) / double(stacks));
        }
    }
    const auto at = [slices](int i, int j) { return std::uint32_t(j * (slices + 1) + i); };
    for (int j = 0; j < stacks; ++j) {
        for (int i = 0; i < slices; ++i) {
            const std::uint32_t a = at(i, j), b = at(i, j + 1), c = at(i + 1, j + 1), d = at(i + 1, j);
            if (j != 0)
                m.indices.insert(m.indices.end(), {a, b, d});
            if (j != stacks - 1)
                m.indices.insert(m.indices.end(), {d, b, c});
        }
    }
    return m;
}

Mesh makePlane()
{
    Mesh m;
    m.positions = {{-1, 0, -1}, {-1, 0, 1}, {1, 0, 1}, {1, 0, -1}};
    m.normals.assign(4, glm::vec3(0, 1, 0));
    m.indices = {0, 1, 2, 0, 2, 3};
    for (const glm::vec3 &p : m.positions)
        m.uvs.emplace_back(planeUv(p));
    return m;
}

Mesh makeCube()
{
    Mesh m;
    const glm::vec3 normals[6] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
    for (const glm::vec3 &n : normals) {
        const glm::vec3 uu = std::abs(n.x) > 0.5f ? glm::vec3(0, 1, 0) : glm::vec3(1, 0, 0);
        const glm::vec3 w = glm::cross(n, uu);
        const std::uint32_t base = std::uint32_t(m.positions.size());
        m.positions.push_back(n - uu - w);
        m.positions.push_back(n + uu - w);
        m.positions.push_back(n + uu + w);
        m.positions.push_back(n - uu + w);
        m.normals.insert(m.normals.end(), 4, n);
        for (std::uint32_t k = base; k < base + 4; ++k)
            m.uvs.emplace_back(cubeUv(m.positions[k], n));
        // Orient each triangle so its geometric normal agrees with n.
        const glm::vec3 g =
            glm::cross(m.positions[base + 1] - m.positions[base], m.positions[base + 2] - m.positions[base]);
        if (glm::dot(g, n) > 0)
            m.indices.insert(m.indices.end(), {base, base + 1, base + 2, base, base + 2, base + 3});
        else
            m.indices.insert(m.indices.end(), {base, base + 2, base + 1, base, base + 3, base + 2});
    }
    return m;
}

void positionBounds(const std::vector<glm::vec3> &positions, glm::vec3 &lo, glm::vec3 &hi)
{
    // Four positions (twelve floats) per step into three vectors of four running bounds each
    // (GCC's and Clang's vector extension: one compare and one select per four floats); lane
    // j of vector w holds coordinate (4w + j) % 3. Then the lanes of each coordinate
    // together, and the last positions one by one. `x < b ? x : b` never lets a NaN in.
    using Float4 = float __attribute__((vector_size(16)));
    const float inf = std::numeric_limits<float>::infinity();
    Float4 least[3], most[3];
    for (int w = 0; w < 3; ++w) {
        least[w] = Float4 {inf, inf, inf, inf};
        most[w] = -least[w];
    }
    static_assert(sizeof(glm::vec3) == 3 * sizeof(float), "positions are packed floats");
    const float *f = positions.empty() ? nullptr : &positions[0].x;
    const size_t n = positions.size() * 3, whole = n / 12 * 12;
    for (size_t i = 0; i < whole; i += 12)
        for (int w = 0; w < 3; ++w) {
            Float4 x;
            std::memcpy(&x, f + i + size_t(4 * w), sizeof(x));
            least[w] = x < least[w] ? x : least[w];
            most[w] = most[w] < x ? x : most[w];
        }
    lo = glm::vec3(inf);
    hi = glm::vec3(-inf);
    for (int w = 0; w < 3; ++w)
        for (int j = 0; j < 4; ++j) {
            const int c = (4 * w + j) % 3;
            lo[c] = least[w][j] < lo[c] ? least[w][j] : lo[c];
            hi[c] = hi[c] < most[w][j] ? most[w][j] : hi[c];
        }
    for (size_t i = whole; i < n; ++i) {
        const int c = int(i % 3);
        lo[c] = f[i] < lo[c] ? f[i] : lo[c];
        hi[c] = hi[c] < f[i] ? f[i] : hi[c];
    }
}

Mesh makeBuiltin(const Geometry &g)
{
    switch (g.kind) {
    case GeometryKind::Sphere:
        return makeSphere(g.segments);
    case GeometryKind::Plane:
        return makePlane();
    case GeometryKind::Cube:
        return makeCube();
    case GeometryKind::File:
        break;
    }
    return {};
}

namespace {

/// Directed edges of the welded, non-collapsed triangles (a << 32 | b), sorted, and the welded
/// vertex of each position with one representative position per welded vertex. Empty when an
/// index is out of range or a coordinate is not finite.
struct WeldedEdges
{
    std::vector<std::uint64_t> edges;
    std::vector<glm::vec3> position;  ///< by welded id: the first position welded to it
};

WeldedEdges weldedEdges(const Mesh &mesh)
{
    WeldedEdges out;
    if (mesh.indices.empty() || mesh.indices.size() % 3 != 0)
        return out;
    for (std::uint32_t i : mesh.indices)
        if (i >= mesh.positions.size())
            return out;
    // Weld by position on a grid of 1e-6 of the largest coordinate: exact duplicates (and
    // -0 vs +0) always weld; a UV seam whose positions differ in the last bits (sin 2π ≠ 0)
    // welds too. Two points straddling a cell border stay apart: the mesh then has a hole
    // there, which only costs culling work, never correctness.
    double extent = 0.0;
    for (const glm::vec3 &p : mesh.positions)
        extent = std::max({extent, std::abs(double(p.x)), std::abs(double(p.y)), std::abs(double(p.z))});
    if (!std::isfinite(extent))
        return out;
    const double cell = extent > 0.0 ? extent * 1e-6 : 1.0;
    std::map<std::array<long long, 3>, std::uint32_t> ids;
    std::vector<std::uint32_t> weld(mesh.positions.size());
    for (size_t i = 0; i < mesh.positions.size(); ++i) {
        const glm::vec3 &p = mesh.positions[i];
        const std::array<long long, 3> key {std::llround(double(p.x) / cell),
                                            std::llround(double(p.y) / cell),
                                            std::llround(double(p.z) / cell)};
        const auto [it, added] = ids.emplace(key, std::uint32_t(ids.size()));
        if (added)
            out.position.push_back(p);
        weld[i] = it->second;
    }
    out.edges.reserve(mesh.indices.size());
    for (size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
        const std::uint32_t v[3] = {weld[mesh.indices[t]], weld[mesh.indices[t + 1]],
                                    weld[mesh.indices[t + 2]]};
        if (v[0] == v[1] || v[1] == v[2] || v[2] == v[0])
            continue;  // collapsed (e.g. at a UV sphere's pole): covers no area, bounds nothing
        for (int e = 0; e < 3; ++e)
            out.edges.push_back((std::uint64_t(v[e]) << 32) | v[(e + 1) % 3]);
    }
    std::sort(out.edges.begin(), out.edges.end());
    return out;
}

std::uint64_t reversed(std::uint64_t edge)
{
    return (edge << 32) | (edge >> 32);
}

double cross2(const glm::dvec2 &a, const glm::dvec2 &b, const glm::dvec2 &c)
{
    return (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
}

/// Corner tests the ear clipping of one mesh's holes may spend (a fraction of a second): it is
/// quadratic in the corners for a nice loop and cubic for a hostile one, so a huge or
/// pathological loop stops here and is capped by a fan instead. That closes the hole too: for
/// a flat loop every cap gives the same winding off its plane, so only the hole window gets
/// wider (folded fan triangles face the eye); a twisted loop rests on the same assumption as
/// any cap (core::planObjectDraw: mesh + caps never inside out).
constexpr long long kEarClipBudget = 50'000'000;

/// Triangles (corner indices into `loop`) of the polygon `loop` by ear clipping in the plane
/// of its Newell normal, each counter-clockwise there as the loop is; empty when the
/// projected polygon has no ear left (it crosses itself, or the loop is degenerate) or the
/// work done so far for the mesh (`work`, shared by its loops) exceeds kEarClipBudget.
std::vector<std::array<size_t, 3>> earClip(const std::vector<glm::dvec3> &loop, long long &work)
{
    const size_t n = loop.size();
    glm::dvec3 normal(0.0);
    for (size_t i = 0; i < n; ++i)
        normal += glm::cross(loop[i], loop[(i + 1) % n]);
    const double area2 = glm::length(normal);
    if (!(area2 > 0.0) || !std::isfinite(area2))
        return {};
    normal /= area2;
    glm::dvec3 u, w;
    orthonormalBasis(normal, u, w);  // (u, w, normal) right-handed: the loop runs CCW in (u, w)
    std::vector<glm::dvec2> p(n);
    for (size_t i = 0; i < n; ++i)
        p[i] = {glm::dot(loop[i], u), glm::dot(loop[i], w)};
    std::vector<size_t> left(n);
    for (size_t i = 0; i < n; ++i)
        left[i] = i;
    std::vector<std::array<size_t, 3>> out;
    while (left.size() > 3) {
        if (work > kEarClipBudget)
            return {};
        bool clipped = false;
        for (size_t k = 0; k < left.size() && !clipped; ++k) {
            ++work;
            const size_t a = left[(k + left.size() - 1) % left.size()], b = left[k],
                         c = left[(k + 1) % left.size()];
            if (!(cross2(p[a], p[b], p[c]) > 0.0))
                continue;  // reflex or flat corner
            bool empty = true;
            work += (long long)left.size();
            for (size_t q : left) {
                if (q == a || q == b || q == c || p[q] == p[a] || p[q] == p[b] || p[q] == p[c])
                    continue;
                if (cross2(p[a], p[b], p[q]) >= 0.0 && cross2(p[b], p[c], p[q]) >= 0.0 &&
                    cross2(p[c], p[a], p[q]) >= 0.0) {
                    empty = false;
                    break;
                }
            }
            if (!empty)
                continue;
            out.push_back({a, b, c});
            left.erase(left.begin() + std::ptrdiff_t(k));
            clipped = true;
        }
        if (!clipped)
            return {};
    }
    if (!(cross2(p[left[0]], p[left[1]], p[left[2]]) > 0.0))
        return {};
    out.push_back({left[0], left[1], left[2]});
    return out;
}

}  // namespace

bool isClosedManifold(const Mesh &mesh)
{
    const SurfaceTopology t = surfaceTopology(mesh);
    return t.oriented && t.holes == 0;
}

SurfaceTopology surfaceTopology(const Mesh &mesh)
{
    SurfaceTopology out;
    const WeldedEdges w = weldedEdges(mesh);
    if (w.edges.empty())
        return out;
    // Border edges, grouped by their start vertex (already sorted by it).
    std::vector<std::uint64_t> border;
    for (size_t i = 0; i < w.edges.size(); ++i) {
        if (i + 1 < w.edges.size() && w.edges[i + 1] == w.edges[i])
            return out;  // the same directed edge twice: inconsistent orientation or > 2 faces
        if (!std::binary_search(w.edges.begin(), w.edges.end(), reversed(w.edges[i])))
            border.push_back(w.edges[i]);
    }
    out.oriented = true;
    // Every triangle enters and leaves each of its vertices once and the paired edges cancel,
    // so at every vertex as many border edges start as end: following unused border edges
    // from a start vertex can only stop back at that vertex. Each walk is one loop.
    std::vector<bool> used(border.size(), false);
    const auto firstFrom = [&](std::uint32_t v) {
        return size_t(std::lower_bound(border.begin(), border.end(), std::uint64_t(v) << 32) -
                      border.begin());
    };
    double volume = signedVolume(mesh);
    long long earClipWork = 0;
    for (size_t start = 0; start < border.size(); ++start) {
        if (used[start])
            continue;
        std::vector<std::uint32_t> loop;
        size_t e = start;
        const std::uint32_t origin = std::uint32_t(border[start] >> 32);
        while (true) {
            used[e] = true;
            loop.push_back(std::uint32_t(border[e] >> 32));
            const std::uint32_t next = std::uint32_t(border[e] & 0xffffffffu);
            if (next == origin)
                break;
            size_t k = firstFrom(next);
            while (k < border.size() && (border[k] >> 32) == next && used[k])
                ++k;
            if (k >= border.size() || (border[k] >> 32) != next)
                return SurfaceTopology {};  // cannot happen for the edges above; refuse rather than guess
            e = k;
        }
        ++out.holes;
        // The cap: the loop ear-clipped in its own plane, so no cap triangle is folded back
        // (a fan over a concave loop would be, and would face the eye from a hole's inside);
        // a fan from v0 when the loop is too twisted to clip. Either closes the hole.
        std::vector<glm::dvec3> corners;
        for (std::uint32_t v : loop)
            corners.emplace_back(w.position[v]);
        std::vector<std::array<size_t, 3>> triangles = earClip(corners, earClipWork);
        if (triangles.empty())
            for (size_t i = 1; i + 1 < loop.size(); ++i)
                triangles.push_back({0, i, i + 1});
        for (const std::array<size_t, 3> &t : triangles) {
            // Against the loop's direction (the mesh runs along it): c, b, a.
            const glm::vec3 a = w.position[loop[t[2]]], b = w.position[loop[t[1]]],
                            c = w.position[loop[t[0]]];
            out.caps.insert(out.caps.end(), {a, b, c});
            volume += glm::dot(glm::dvec3(a), glm::cross(glm::dvec3(b), glm::dvec3(c))) / 6.0;
        }
    }
    out.cappedVolume = volume;
    return out;
}

double signedVolume(const Mesh &mesh)
{
    double v = 0.0;
    for (size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
        const std::uint32_t a = mesh.indices[t], b = mesh.indices[t + 1], c = mesh.indices[t + 2];
        if (a >= mesh.positions.size() || b >= mesh.positions.size() || c >= mesh.positions.size())
            continue;
        const glm::dvec3 p0(mesh.positions[a]), p1(mesh.positions[b]), p2(mesh.positions[c]);
        v += glm::dot(p0, glm::cross(p1, p2));
    }
    return v / 6.0;
}

}  // namespace core
