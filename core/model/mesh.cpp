#include "core/model/mesh.h"

#include <algorithm>
#include <array>
#include <cmath>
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
        // Orient each triangle so its geometric normal agrees with n.
        const glm::vec3 g = glm::cross(m.positions[base + 1] - m.positions[base], m.positions[base + 2] - m.positions[base]);
        if (glm::dot(g, n) > 0)
            m.indices.insert(m.indices.end(), {base, base + 1, base + 2, base, base + 2, base + 3});
        else
            m.indices.insert(m.indices.end(), {base, base + 2, base + 1, base, base + 3, base + 2});
    }
    return m;
}

Mesh makeBuiltin(const Geometry &g)
{
    switch (g.kind) {
    case GeometryKind::Sphere: return makeSphere(g.segments);
    case GeometryKind::Plane: return makePlane();
    case GeometryKind::Cube: return makeCube();
    case GeometryKind::File: break;
    }
    return {};
}

bool isClosedManifold(const Mesh &mesh)
{
    if (mesh.indices.empty() || mesh.indices.size() % 3 != 0)
        return false;
    for (std::uint32_t i : mesh.indices)
        if (i >= mesh.positions.size())
            return false;
    // Weld by position on a grid of 1e-6 of the largest coordinate: exact duplicates (and
    // -0 vs +0) always weld; a UV seam whose positions differ in the last bits (sin 2π ≠ 0)
    // welds too. Two points straddling a cell border stay apart: the mesh is then called open,
    // which only costs the culling, never correctness.
    double extent = 0.0;
    for (const glm::vec3 &p : mesh.positions)
        extent = std::max({extent, std::abs(double(p.x)), std::abs(double(p.y)), std::abs(double(p.z))});
    if (!std::isfinite(extent))
        return false;
    const double cell = extent > 0.0 ? extent * 1e-6 : 1.0;
    std::map<std::array<long long, 3>, std::uint32_t> ids;
    std::vector<std::uint32_t> weld(mesh.positions.size());
    for (size_t i = 0; i < mesh.positions.size(); ++i) {
        const glm::vec3 &p = mesh.positions[i];
        const std::array<long long, 3> key{std::llround(double(p.x) / cell), std::llround(double(p.y) / cell),
                                           std::llround(double(p.z) / cell)};
        weld[i] = ids.emplace(key, std::uint32_t(ids.size())).first->second;
    }
    std::vector<std::uint64_t> edges;
    edges.reserve(mesh.indices.size());
    for (size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
        const std::uint32_t v[3] = {weld[mesh.indices[t]], weld[mesh.indices[t + 1]], weld[mesh.indices[t + 2]]};
        if (v[0] == v[1] || v[1] == v[2] || v[2] == v[0])
            continue;  // collapsed (e.g. at a UV sphere's pole): covers no area, bounds nothing
        for (int e = 0; e < 3; ++e)
            edges.push_back((std::uint64_t(v[e]) << 32) | v[(e + 1) % 3]);
    }
    if (edges.empty())
        return false;
    std::sort(edges.begin(), edges.end());
    for (size_t i = 0; i < edges.size(); ++i) {
        if (i + 1 < edges.size() && edges[i + 1] == edges[i])
            return false;  // the same directed edge twice: inconsistent orientation or > 2 faces
        const std::uint64_t reverse = (edges[i] << 32) | (edges[i] >> 32);
        if (!std::binary_search(edges.begin(), edges.end(), reverse))
            return false;  // a border edge (or one traversed twice the same way)
    }
    return true;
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

} // namespace core
