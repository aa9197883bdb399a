#pragma once
// Ray queries against a render's triangle meshes (File geometry): Embree 3, reached through
// the phong_embree module, which is loaded (and libembree mapped) the first time a mesh is
// added: a scene of builtins never loads it. The CPU renderer, ShadowTracer and the path tracer
// trace meshes here and nowhere else.
//
// Embree is float. So that a mesh far from the origin is traced as exactly as one at it, the
// triangles are stored relative to a local origin (the centre of the first mesh's box, which
// moves with the scene): every position, origin and start offset below is in double world
// coordinates and is made relative in double before it is rounded to float, so the rounding
// scales with the scene's size, not with its distance from the origin (docs/numerics.md,
// "Meshes far from the origin").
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
    bool add(unsigned id, const std::vector<glm::dvec3> &positions, const std::vector<std::uint32_t> &indices,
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
    /// The nearest hit with t in [tnear, tfar] (tfar may be +inf).
    bool intersect(const glm::dvec3 &org, const glm::dvec3 &dir, double tnear, double tfar, unsigned mask,
                   Hit &hit) const;
    /// Whether any triangle meets the ray with t in [tnear, tfar].
    bool occluded(const glm::dvec3 &org, const glm::dvec3 &dir, double tnear, double tfar,
                  unsigned mask = ~0u) const;

    /// The tnear of a ray that starts on a mesh at p (unit direction), so that the float rounding
    /// of the triangles and of p cannot make the start count as a hit: 1e-5 · (|p − origin|∞ +
    /// the largest |coordinate − origin| of any vertex). Invariant under moving the scene.
    double startOffset(const glm::dvec3 &p) const;
    /// p in the float frame of the stored triangles (for occludedMany's origins).
    glm::vec3 local(const glm::dvec3 &p) const;

    /// How occludedMany asks Embree (docs/performance.md, "Embree packets"): one rtcOccluded1
    /// per ray, one rtcOccluded1M stream, or packets of 4, 8 or 16.
    enum class Batch { Single = 1, Stream = 0, Packet4 = 4, Packet8 = 8, Packet16 = 16 };
    /// occluded() for `count` rays at once: hit[i] = 1 when ray i (origins in the frame of
    /// local(), directions: 3 floats each) meets a triangle with t in [tnear[i], tfar[i]], else 0.
    void occludedMany(size_t count, const float *org, const float *dir, const float *tnear, const float *tfar,
                      unsigned char *hit, Batch batch, unsigned mask = ~0u) const;

private:
    void *m_scene = nullptr;  ///< the module's
    bool m_any = false;
    glm::dvec3 m_origin {0.0};  ///< the float frame's origin: the first mesh's box centre
    double m_extent = 0.0;      ///< largest |coordinate − m_origin| of any vertex
};

}  // namespace core
