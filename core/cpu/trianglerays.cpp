#include "core/cpu/trianglerays.h"

#include "core/cpu/embreeabi.h"
#include "core/module/runtimemodule.h"

#include <algorithm>
#include <mutex>

namespace core {

namespace {

/// The module's entry points, looked up once.
struct RaysApi
{
    decltype(&phongRaysCreate) create = nullptr;
    decltype(&phongRaysDestroy) destroy = nullptr;
    decltype(&phongRaysAddTriangles) add = nullptr;
    decltype(&phongRaysCommit) commit = nullptr;
    decltype(&phongRaysIntersect) intersect = nullptr;
    decltype(&phongRaysOccluded) occluded = nullptr;
    decltype(&phongRaysOccludedMany) occludedMany = nullptr;
    std::string problem;  ///< why there is none
};

const RaysApi &api()
{
    static RaysApi a;
    static std::once_flag once;
    std::call_once(once, [] {
        const RuntimeModule &m = loadRuntimeModule("phong_embree");
        if (!m) {
            a.problem = "the Embree module (meshes in the CPU renderer) cannot be loaded: " + m.problem;
            return;
        }
        a.create = reinterpret_cast<decltype(a.create)>(m.symbol("phongRaysCreate"));
        a.destroy = reinterpret_cast<decltype(a.destroy)>(m.symbol("phongRaysDestroy"));
        a.add = reinterpret_cast<decltype(a.add)>(m.symbol("phongRaysAddTriangles"));
        a.commit = reinterpret_cast<decltype(a.commit)>(m.symbol("phongRaysCommit"));
        a.intersect = reinterpret_cast<decltype(a.intersect)>(m.symbol("phongRaysIntersect"));
        a.occluded = reinterpret_cast<decltype(a.occluded)>(m.symbol("phongRaysOccluded"));
        a.occludedMany = reinterpret_cast<decltype(a.occludedMany)>(m.symbol("phongRaysOccludedMany"));
        if (!a.create || !a.destroy || !a.add || !a.commit || !a.intersect || !a.occluded ||
            !a.occludedMany) {
            a.problem = "the Embree module lacks its entry points";
            a.create = nullptr;
        }
    });
    return a;
}

}  // namespace

TriangleRays::~TriangleRays()
{
    if (m_scene)
        api().destroy(m_scene);
}

std::optional<std::string> TriangleRays::unavailable()
{
    const RaysApi &a = api();
    if (!a.create)
        return a.problem;
    void *probe = a.create();
    if (!probe)
        return std::string("Embree cannot create a device here");
    a.destroy(probe);
    return std::nullopt;
}

bool TriangleRays::add(unsigned id, const std::vector<glm::vec3> &positions,
                       const std::vector<std::uint32_t> &indices, unsigned mask)
{
    const RaysApi &a = api();
    if (!a.create || positions.empty() || indices.size() < 3)
        return false;
    if (!m_scene && !(m_scene = a.create()))
        return false;
    static_assert(sizeof(glm::vec3) == 3 * sizeof(float));
    static_assert(sizeof(std::uint32_t) == sizeof(unsigned));
    if (!a.add(m_scene, id, &positions[0].x, positions.size(), indices.data(), indices.size() / 3, mask))
        return false;
    m_any = true;
    return true;
}

void TriangleRays::commit()
{
    if (m_scene)
        api().commit(m_scene);
}

bool TriangleRays::intersect(const glm::vec3 &org, const glm::vec3 &dir, float tnear, float tfar,
                             unsigned mask, Hit &hit) const
{
    if (!m_any)
        return false;
    PhongRaysHit h;
    if (!api().intersect(m_scene, &org.x, &dir.x, tnear, tfar, mask, &h))
        return false;
    hit = Hit {h.geomId, h.primId, h.t, h.u, h.v};
    return true;
}

bool TriangleRays::occluded(const glm::vec3 &org, const glm::vec3 &dir, float tnear, float tfar,
                            unsigned mask) const
{
    return m_any && api().occluded(m_scene, &org.x, &dir.x, tnear, tfar, mask) != 0;
}

void TriangleRays::occludedMany(size_t count, const float *org, const float *dir, const float *tnear,
                                const float *tfar, unsigned char *hit, Batch batch, unsigned mask) const
{
    if (!m_any) {
        std::fill(hit, hit + count, static_cast<unsigned char>(0));
        return;
    }
    api().occludedMany(m_scene, count, org, dir, tnear, tfar, mask, int(batch), hit);
}

}  // namespace core
