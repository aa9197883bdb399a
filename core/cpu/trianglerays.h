#pragma once
// Ray queries against a render's triangle meshes (File geometry): Embree 3, reached through
// the phong_embree module, which is loaded (and libembree mapped) the first time a mesh is
// added: a scene of builtins never loads it. The CPU renderer, ShadowTracer and the path tracer
// trace meshes here and nowhere else.
#include <glm/vec3.hpp>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace core {

class TriangleRays
{
public:
    TriangleRays() = default;
    ~TriangleRays();
    TriangleRays(const TriangleRays &) = delete;
    TriangleRays &operator=(const TriangleRays &) = delete;

    /// Why meshes cannot be traced in this process (the module or Embree's device is missing),
    /// as one line; nullopt when they can. Loads the module.
    static std::optional<std::string> unavailable();

    /// Adds the triangles (3 indices each, every index < positions.size()) as geometry `id`,
    /// seen by rays whose mask shares a bit with `mask`. False, with nothing added, when the
    /// module cannot be loaded (see unavailable()) or Embree refuses the geometry.
    bool add(unsigned id, const std::vector<glm::vec3> &positions, const std::vector<std::uint32_t> &indices,
             unsigned mask = ~0u);
    /// Builds the scene after the last add(); queries come after it, from any thread.
    void commit();
    /// No geometry was added.
    bool empty() const { return !m_any; }

    struct Hit
    {
        unsigned geomId = 0;
        unsigned primId = 0;
        float t = 0.0f, u = 0.0f, v = 0.0f;  ///< ray parameter; Embree's barycentrics of vertices 1 and 2
    };
    /// The nearest hit with t in [tnear, tfar].
    bool intersect(const glm::vec3 &org, const glm::vec3 &dir, float tnear, float tfar, unsigned mask,
                   Hit &hit) const;
    /// Whether any triangle meets the ray with t in [tnear, tfar].
    bool occluded(const glm::vec3 &org, const glm::vec3 &dir, float tnear, float tfar,
                  unsigned mask = ~0u) const;

    /// How occludedMany asks Embree (docs/performance.md, "Embree packets"): one rtcOccluded1
    /// per ray, one rtcOccluded1M stream, or packets of 4, 8 or 16.
    enum class Batch { Single = 1, Stream = 0, Packet4 = 4, Packet8 = 8, Packet16 = 16 };
    /// occluded() for `count` rays at once: hit[i] = 1 when ray i (origins, directions: 3
    /// floats each) meets a triangle with t in [tnear[i], tfar[i]], else 0.
    void occludedMany(size_t count, const float *org, const float *dir, const float *tnear, const float *tfar,
                      unsigned char *hit, Batch batch, unsigned mask = ~0u) const;

private:
    void *m_scene = nullptr;  ///< the module's
    bool m_any = false;
};

}  // namespace core
