#include "core/model/mesh.h"

#include <algorithm>
#include <cmath>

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

} // namespace core
