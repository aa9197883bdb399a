#pragma once
// The scene pass: the lit objects, one view per ui::ViewRect (FourUp: four term views) or the
// A/B halves of Compare through two scissors. Reads: the scene, the options, the resource
// cache's meshes and programs, and the shadow-map pass's maps and plans (a receiver's pixels
// outside every map's footprint draw without shadow code). Writes: the colour and depth of
// the bound framebuffer (an accumulation pass adds its weighted colour, see run). What each
// object submits is planned without GL by core::planObjectDraw (core/view/drawplan.h).
#include "core/view/drawplan.h"
#include "ui/gl/frame.h"
#include "ui/gl/resourcecache.h"
#include "ui/gl/shadowmappass.h"

#include <array>
#include <optional>
#include <vector>

namespace ui {

class ScenePass : public FramePass
{
public:
    ScenePass(ResourceCache &cache, const ShadowMapPass &shadows) : m_cache(cache), m_shadows(shadows) {}
    bool run(const Frame &frame) override;
    void release() override {}

    /// The draws of the frame so far (GlRenderer::lastDraws … lastSubmittedTriangles; reset
    /// when a frame begins).
    struct Counters
    {
        int draws = 0, bakedDraws = 0, culledDraws = 0, holeDraws = 0, windingDraws = 0, skippedRuns = 0;
        long long submittedTriangles = 0;
    };
    const Counters &counters() const { return m_counters; }
    void resetCounters() { m_counters = {}; }
    /// Of the last view drawn: pixels inside the receivers' shadow footprints, draws with the
    /// SHADOW_SELF_ONLY program, and the key of its view (GlRenderer::lastShadowedPixels …).
    long long shadowedPixels() const { return m_shadowedPixels; }
    int selfOnlyDraws() const { return m_selfOnlyDraws; }
    const core::VariantKey &lastSceneKey() const { return m_lastSceneKey; }

private:
    struct View;
    struct ObjectDraw;
    using Scissor = std::array<int, 4>;  // x, y, width, height (GL's origin)
    bool drawScene(const Frame &frame);
    /// The objects into viewport (x, y, w, h) (GL's bottom-left origin), no clear, with the
    /// term view of the view rect.
    bool drawObjects(const Frame &frame, const core::Scene &scene, int x, int y, int width, int height,
                     core::TermView termView);
    bool prepareView(View &view);
    bool drawObject(View &view, size_t index);
    /// With a footprint smaller than the view: the shadowed program inside it, the plain one
    /// (or SHADOW_SELF_ONLY) around it.
    bool drawSplit(View &view, ObjectDraw &od, const core::WindowRect &footprint, bool needsSelf);
    /// The program for `key`, in use with this object's uniforms; `counted` for the draw counters.
    bool bindProgram(View &view, ObjectDraw &od, const core::VariantKey &key, bool selfOnly, bool counted);
    /// The #defines of shaders/shadows.glsl for this view's program of `key`: which lights
    /// have shadows and soft shadows (SHADOW_LIGHTS, SOFT_SHADOW_LIGHTS), the drag's filter.
    static std::string shadowDefines(const View &view, const core::VariantKey &key, bool selfOnly);
    /// CONTRACT §6: the object's kdMap and ksMap on kKdMapUnit and kKsMapUnit (HAS_TEXTURES).
    void bindMaps(View &view, ObjectDraw &od, ProgramEntry &entry);
    static constexpr int kKdMapUnit = 3;  // the shadow maps take units 1 and 2; 5 and 6: the
    static constexpr int kKsMapUnit = 4;  // same maps, trilinear, where they are magnified
    /// One draw of the object (both culling passes) with the program of `drawKey`.
    bool drawWith(View &view, ObjectDraw &od, const core::VariantKey &drawKey, bool selfOnly = false);
    /// The hole pass of a culled open mesh: its back faces through the hole window.
    void drawHoles(View &view, ObjectDraw &od);
    /// The triangles off the normals' side: every face, the side by the plane.
    bool drawOthers(View &view, ObjectDraw &od, core::VariantKey key, bool selfOnly);
    /// Binds `entry` with the view's uniforms (eye, exposure, lights, shadows) unless it is bound.
    void useProgram(ProgramEntry &entry, const View &view, int slotCount);

    ResourceCache &m_cache;
    const ShadowMapPass &m_shadows;
    Counters m_counters;
    long long m_shadowedPixels = 0;
    int m_selfOnlyDraws = 0;
    core::VariantKey m_lastSceneKey;
    ProgramEntry *m_boundProgram = nullptr;  // during drawObjects
    /// The scissor set around the draws (Compare halves, footprints), else none.
    std::optional<Scissor> m_scissor;
    std::vector<core::RunFacing> m_runFacings;  // planObjectDraw's scratch, kept
    std::vector<std::uint32_t> m_triangleList;  // its triangle lists, likewise
    std::vector<GLsizei> m_runCounts;           // the hole pass's glMultiDrawElements lists, kept
    std::vector<const void *> m_runStarts;      // to spare an allocation per draw
};

}  // namespace ui
