#include "core/cpu/trianglerays.h"

#include "core/cpu/embreeabi.h"
#include "core/module/runtimemodule.h"

#include <glm/common.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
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

bool TriangleRays::add(unsigned id, const std::vector<glm::dvec3> &positions,
                       const std::vector<std::uint32_t> &indices, unsigned mask)
{
    const RaysApi &a = api();
    if (!a.create || positions.empty() || indices.size() < 3)
        return false;
    if (!m_scene && !(m_scene = a.create()))
        return false;
    if (!m_any) {
        glm::dvec3 lo(HUGE_VAL), hi(-HUGE_VAL);
        for (const glm::dvec3 &p : positions) {
            lo = glm::min(lo, p);
            hi = glm::max(hi, p);
        }
        m_origin = 0.5 * (lo + hi);
    }
    std::vector<glm::vec3> xyz;
    xyz.reserve(positions.size());
    double extent = m_extent;
    for (const glm::dvec3 &p : positions) {
        const glm::dvec3 r = p - m_origin;
        extent = std::max({extent, std::abs(r.x), std::abs(r.y), std::abs(r.z)});
        xyz.emplace_back(r);
    }
    static_assert(sizeof(glm::vec3) == 3 * sizeof(float));
    static_assert(sizeof(std::uint32_t) == sizeof(unsigned));
    if (!a.add(m_scene, id, &xyz[0].x, xyz.size(), indices.data(), indices.size() / 3, mask))
        return false;
    m_any = true;
    m_extent = extent;
    return true;
}

double TriangleRays::startOffset(const glm::dvec3 &p) const
{
    const glm::dvec3 r = p - m_origin;
    return 1e-5 * (std::max({std::abs(r.x), std::abs(r.y), std::abs(r.z)}) + m_extent);
}

glm::vec3 TriangleRays::local(const glm::dvec3 &p) const
{
    return glm::vec3(p - m_origin);
}

void TriangleRays::commit()
{
    if (m_scene)
        api().commit(m_scene);
}

namespace {

/// A ray parameter as Embree's float: +inf stays +inf.
float toFloatT(double t)
{
    return std::isfinite(t) ? float(t) : std::numeric_limits<float>::infinity();
}

}  // namespace

bool TriangleRays::intersect(const glm::dvec3 &org, const glm::dvec3 &dir, double tnear, double tfar,
                             unsigned mask, Hit &hit) const
{
    if (!m_any)
        return false;
    PhongRaysHit h;
    const glm::vec3 o = local(org), d(dir);
    if (!api().intersect(m_scene, &o.x, &d.x, float(tnear), toFloatT(tfar), mask, &h))
        return false;
    hit = Hit {h.geomId, h.primId, h.t, h.u, h.v};
    return true;
}

bool TriangleRays::occluded(const glm::dvec3 &org, const glm::dvec3 &dir, double tnear, double tfar,
                            unsigned mask) const
{
    if (!m_any)
        return false;
    const glm::vec3 o = local(org), d(dir);
    return api().occluded(m_scene, &o.x, &d.x, float(tnear), toFloatT(tfar), mask) != 0;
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
