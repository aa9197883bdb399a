#pragma once
// The shadow-map pass (CONTRACT §4; docs/shadows.md "The GL side"). Reads: the scene's
// shadowed lights and their casters (core::planShadowMap), the meshes of the resource cache,
// RenderOptions::shadowMapSize and the frame's accumulation sample. Writes: one
// DEPTH_COMPONENT32F texture array of every shadowed light's layers (the casters' metric,
// shaders/shadowmetric.*) and the plans, which the scene pass consumes (bind, footprint).
// A light whose light, casters and map size did not change is not rendered again.
#include "ui/gl/frame.h"
#include "ui/gl/resourcecache.h"
#include "core/view/shadowplan.h"

#include <optional>
#include <vector>

namespace ui {

class ShadowMapPass : public FramePass
{
public:
    explicit ShadowMapPass(ResourceCache &cache) : m_cache(cache) {}
    bool run(const Frame &frame) override;
    void release() override;

    /// The maps of the last frame, by scene light index (kind None: unshadowed).
    const std::vector<core::ShadowMapPlan> &plans() const { return m_plans; }
    /// Some light has a map; some light with a map is finite (PCSS).
    bool anyMap() const { return m_anyMap; }
    bool anySoftMap() const { return m_anySoftMap; }

    /// Sends a HAS_SHADOWS program the maps' uniforms and binds the maps (texture units 1, 2).
    void bind(ProgramEntry &entry, const core::Scene &scene, int slotCount, const Accumulation &accumulation) const;
    /// Unbinds the raw sampler object after a scene pass (the unit's texture reads as before).
    void unbind() const;

    /// Where in the viewport object `objectIndex` can find a caster in this frame's maps, and
    /// whether it needs its own soft terminator outside that: core::receiverFootprint over the
    /// plans.
    core::ReceiverFootprint footprint(const core::Scene &scene, size_t objectIndex, const glm::dmat4 &model,
                                      const glm::dvec3 &lo, const glm::dvec3 &hi, const glm::dmat4 &viewProjection,
                                      const core::WindowRect &view) const;

private:
    /// The plans of every shadowed light; the layer count.
    int plan(const Frame &frame, int size);
    bool ensureTexture(const core::Scene &scene, int size, int layers);
    /// Renders the layers of light `li` unless its signature is the cached one; `bound` says
    /// whether the pass's state is set.
    void renderLight(const Frame &frame, size_t li, int size, ProgramEntry &entry, bool &bound);
    void releaseMaps();

    static constexpr int kShadowTextureUnit = 1;  // compared (sampler2DArrayShadow)
    static constexpr int kShadowRawUnit = 2;      // raw values (sampler2DArray, PCSS)
    ResourceCache &m_cache;
    // One DEPTH_COMPONENT32F texture array, a sampler object that reads it raw (no compare)
    // and a framebuffer.
    unsigned m_texture = 0, m_rawSampler = 0, m_fbo = 0;
    int m_textureSize = 0, m_textureLayers = 0;
    std::vector<core::ShadowMapPlan> m_plans;
    /// Per light what its layers were last rendered from, so that an unchanged light with
    /// unchanged casters is not rendered again.
    struct Signature
    {
        core::Light light;
        std::vector<std::pair<int, core::Object>> casters;  // material and name cleared
        int sample = -1, count = 0, size = 0, firstLayer = 0;
        long long meshGeneration = 0;
        bool operator==(const Signature &) const = default;
    };
    std::vector<std::optional<Signature>> m_signatures;  // by scene light index
    bool m_anyMap = false, m_anySoftMap = false;
};

}  // namespace ui
