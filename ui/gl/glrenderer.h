#pragma once
// The one OpenGL drawing path of the project. GlRenderer owns every GL object (meshes,
// programs, framebuffers) and draws a core::Scene per CONTRACT §1–2 into the current
// framebuffer (the viewport) or into an offscreen float framebuffer (image export,
// `phong-editor --screenshot`, `phong-render --backend gl`), so all of them give the same image.
// Every call needs a current OpenGL 3.3 core context; the same context for its whole life.
//
// It is a thin facade: a ResourceCache (meshes, programs, the light buffer), the passes of a
// frame (ShadowMapPass → ScenePass → OverlayPass, each saying what it reads and writes, run in
// the order of m_passes) and the Accumulator that the export and the still view share.
#include "core/model/image.h"
#include "core/model/meshset.h"
#include "core/model/scene.h"
#include "core/model/variantkey.h"
#include "core/view/shadowplan.h"
#include "ui/base/outcome.h"
#include "ui/gl/accumulator.h"
#include "ui/gl/overlaypass.h"
#include "ui/gl/renderoptions.h"
#include "ui/gl/resourcecache.h"
#include "ui/gl/scenepass.h"
#include "ui/gl/shadowmappass.h"

#include <QOpenGLFunctions_3_3_Core>
#include <QSize>
#include <QString>

#include <array>
#include <functional>
#include <memory>
#include <string>
#include <vector>

class QOpenGLFramebufferObject;

namespace ui {

class GlRenderer
{
public:
    GlRenderer();
    /// Does not free GL objects (there may be no current context): call releaseResources()
    /// first, e.g. from QOpenGLContext::aboutToBeDestroyed.
    ~GlRenderer();
    GlRenderer(const GlRenderer &) = delete;
    GlRenderer &operator=(const GlRenderer &) = delete;

    /// Resolves the GL 3.3 core functions of the current context. A failure (also kept as
    /// lastError()) when the context cannot give them.
    Outcome<> initialize();
    bool isInitialized() const { return m_initialized; }
    /// GL_RENDERER of the context, e.g. "llvmpipe (LLVM 15.0.6, 256 bits)".
    QString rendererName() const { return m_rendererName; }
    /// The last compile/link/framebuffer error ("" if none).
    QString lastError() const { return m_cache.lastError(); }
    /// The anisotropy of RenderOptions::TextureFilter::Anisotropic (1: the driver has none);
    /// needs the renderer's context current.
    float maxTextureAnisotropy() { return m_cache.maxAnisotropy(); }

    /// Meshes for File geometry, index = object index (as core::CpuRenderOptions::meshes);
    /// objects with no or an empty mesh are not drawn. Uploaded on the next render. Both the
    /// set and each mesh are compared by identity (core/model/meshset.h): the same set again
    /// costs nothing, not even a comparison; a new set uploads only the meshes (handles) the
    /// renderer has not uploaded yet, wherever they sit in the list, and frees those it no
    /// longer holds, so adding or removing an object uploads nothing for the others.
    void setObjectMeshes(core::MeshSet meshes);
    /// The same for a list (phong-render, phong-bench, the GL backend): a new set.
    void setObjectMeshes(core::MeshList meshes);
    /// The same for meshes not yet shared (tests): a mesh equal, element by element, to the
    /// one held for its index keeps that handle (and its buffers); the others get new ones.
    void setObjectMeshes(std::vector<core::Mesh> meshes);

    /// Draws the scene into the currently bound framebuffer, viewport (0, 0, w, h): clears to
    /// the clamped and encoded background (alpha 0), then every object with the program of
    /// core::variantKeyFor(scene, options.termView) (alpha 1). FourUp draws the scene four
    /// times into the quadrants of ui::viewRects with their term views; Compare draws it twice
    /// through scissor halves (see RenderOptions). Then the overlays when asked (alpha 1).
    /// False if a program fails.
    bool render(const core::Scene &scene, int width, int height, const RenderOptions &options = {});

    /// Called after each pass of renderToImage's accumulation with (passes done, passes in
    /// all): the export's progress bar. It must not draw with this renderer. Empty: none.
    void setExportProgress(std::function<void(int, int)> progress) { m_exportProgress = std::move(progress); }

    /// What renderToImage's pixels hold: CONTRACT §1's clamped, encoded values, or the linear,
    /// unclamped means before that (an .exr or .pfm, CONTRACT §3).
    enum class ImageValues { Encoded, Linear };
    /// Renders into an offscreen RGBA32F framebuffer (samples > 1: multisampled, resolved by a
    /// blit) and reads it back, row 0 at the top. The previously bound framebuffer and viewport
    /// are restored. Empty image (and lastError) on failure or a size beyond the GL's limits.
    /// CONTRACT §3: every pixel is the mean of its samples' linear values (an uncovered one the
    /// background's), then clamped and encoded (`Encoded`) or not (`Linear`, which refuses
    /// `options.overlays`: the editing aids have no linear value); alpha = coverage.
    core::Image renderToImage(const core::Scene &scene, int width, int height, int samples = 1,
                              const RenderOptions &options = {}, ImageValues values = ImageValues::Encoded);

    /// Frees every GL object; needs the renderer's context current. Idempotent.
    void releaseResources();

    /// The program source of one stage for a key (for tests and the docs).
    /// uber: with `#define UBER 1` (see RenderOptions::forcedKey). baked: the #defines of
    /// core::glslBakedLights / glslBakedMaterial, after the variant's. accumulate: with
    /// `#define ACCUMULATE 1` (the passes over points of a finite light). selfOnly:
    /// `#define SHADOW_SELF_ONLY 1` (a convex builtin's own soft terminator, no map lookup:
    /// drawn outside the footprint of every other caster).
    static QByteArray shaderSource(const core::VariantKey &key, bool fragmentStage, bool uber = false,
                                   const std::string &baked = {}, bool accumulate = false,
                                   bool selfOnly = false);
    /// Baked programs kept at most (least recently used ones are deleted beyond).
    static constexpr int kMaxBakedPrograms = ResourceCache::kMaxBakedPrograms;
    static constexpr int kMaxBakedMaterials = ResourceCache::kMaxBakedMaterials;
    /// Enables RenderOptions::Bake::Background: baked programs are compiled on a context
    /// shared with the current one, in a worker thread; `ready` is called on this (the GUI)
    /// thread when one is ready, e.g. to schedule a repaint (it is taken into use on the next
    /// render). Needs the renderer's context current. A failure when no shared context can be
    /// made; Background then compiles as Now does.
    Outcome<> setBackgroundCompile(std::function<void()> ready);
    /// Baked programs requested from the worker and not yet taken into use (for tests).
    int pendingBackgroundCompiles() const;
    /// Number of overlay vertices the last render drew (0 without overlays; for tests).
    int lastOverlayVertexCount() const { return m_overlays.lastVertexCount(); }
    /// Of those, the depth-tested ones (the ground grid, the spots' cones; for tests).
    int lastDepthTestedOverlayVertexCount() const { return m_overlays.lastDepthTestedVertexCount(); }

    /// True for a key of the form core::uberKey(n, base): every HAS_* flag on and the same
    /// count n ≥ 1 for every light type. As RenderOptions::forcedKey it selects the UBER program.
    static bool isUberKey(const core::VariantKey &key);
    /// Work done so far, for tests and the status bar ("no idle work" is checked on these):
    /// meshUploads = vertex/index buffers created; uniformUpdates = glUniform* calls made
    /// (an upload of the light uniform buffer counts as one)
    /// (a value equal to the one the program already holds is not sent again);
    /// programBuilds = shader programs compiled and linked (one per new key).
    /// (ui::RenderCounters).
    using Counters = RenderCounters;
    const Counters &counters() const { return m_cache.counters(); }
    /// Compile + link time of the last scene program built (ms; llvmpipe's JIT at the first
    /// draw is not in it), and its key's name with "+uber" for an UBER program ("" before any).
    double lastCompileMs() const { return m_cache.lastCompileMs(); }
    QString lastCompileKey() const { return m_cache.lastCompileKey(); }
    /// Objects the last render drew with back faces culled (closed mesh, wholly in front of the
    /// near plane; core::planObjectDraw), and all objects it drew; for tests.
    int lastCulledDraws() const { return m_scene.counters().culledDraws; }
    /// Of those, the draws of back faces seen through a hole (the second pass of an open mesh,
    /// scissored to its holes; see core::planObjectDraw); for tests.
    int lastHoleDraws() const { return m_scene.counters().holeDraws; }
    /// Of all draws, those whose program took the side the eye sees from the winding
    /// (SIDE_BY_WINDING, RenderOptions::sideByWinding); for tests.
    int lastWindingDraws() const { return m_scene.counters().windingDraws; }
    /// Runs of triangles the last render skipped because they face the eye only the culled
    /// way (RenderOptions::skipFacingAway; both passes of an open mesh); for tests.
    int lastSkippedRuns() const { return m_scene.counters().skippedRuns; }
    /// Triangles the last render submitted in the culled draws (pass 1 and the hole pass).
    /// With skipFacingAway only those of the runs kept that may show the winding each pass
    /// keeps, and in the hole pass only those whose window bounds meet the hole window; for
    /// tests and the performance notes.
    long long lastSubmittedTriangles() const { return m_scene.counters().submittedTriangles; }
    int lastDraws() const { return m_scene.counters().draws; }
    /// The shadow maps of the last frame, by scene light index (kind None: unshadowed), and
    /// how many passes over points of the lights the last renderToImage accumulated (1: none).
    const std::vector<core::ShadowMapPlan> &lastShadowPlans() const { return m_shadowMaps.plans(); }
    int lastAccumulatedPasses() const { return m_accumulator.lastPasses(); }
    /// SoftShadows::Progressive: passes accumulated so far for the picture last shown, and
    /// whether more are due (the caller schedules another frame while this holds; false once
    /// converged, and for a frame without finite lights).
    int progressivePasses() const { return m_accumulator.progressivePasses(); }
    bool progressivePending() const { return m_accumulator.progressivePending(); }
    /// The key the last frame's single view drew with (after the renderer's own shadow test:
    /// HAS_SHADOWS only when a caster can reach a receiver in view).
    const core::VariantKey &lastSceneKey() const { return m_scene.lastSceneKey(); }
    /// Of those, the draws with a baked program (RenderOptions::bake); for tests.
    int lastBakedDraws() const { return m_scene.counters().bakedDraws; }
    /// Pixels of the last view's viewport inside the receivers' shadow footprints
    /// (core::shadowFootprint: where the shadowed program draws; summed over objects, so
    /// overlapping objects count twice); the rest of a shadowed scene is drawn without shadow
    /// code. For tests and the performance notes.
    long long lastShadowedPixels() const { return m_scene.shadowedPixels(); }
    /// Draws of the last view with the SHADOW_SELF_ONLY program (a convex builtin's own
    /// soft terminator outside every other caster's footprint); for tests.
    int lastSelfOnlyDraws() const { return m_scene.selfOnlyDraws(); }
    /// The size the last frame's scene pass drew at (RenderOptions::sceneDivisor: smaller than
    /// the frame while the editor's view moves); for tests and the status bar.
    QSize lastSceneSize() const { return m_lastSceneSize; }

private:
    /// One frame with `accumulation` into the bound framebuffer: clears it (an accumulation
    /// pass after the first keeps the colour so far) and runs m_passes in order.
    bool drawFrame(const core::Scene &scene, int width, int height, const RenderOptions &options,
                   const Accumulation &accumulation);
    /// SoftShadows::Progressive: adds passes into the accumulator's target, then draws their
    /// mean into the bound framebuffer and the overlays on top.
    bool renderProgressive(const core::Scene &scene, int width, int height, const RenderOptions &options);
    /// RenderOptions::sceneDivisor > 1: the scene into m_reduced, stretched over the bound
    /// framebuffer, then the overlays at the full size, depth-tested against m_reduced's depth.
    bool renderReduced(const core::Scene &scene, int width, int height, const RenderOptions &options);
    /// m_reduced at `size` (made anew when the size changes); false when the driver cannot.
    bool ensureReducedTarget(const QSize &size);
    void releaseReducedTarget();
    bool ensureFramebuffers(int width, int height, int samples);

    QOpenGLFunctions_3_3_Core *m_gl = nullptr;
    bool m_initialized = false;
    QString m_rendererName;
    ResourceCache m_cache;
    ShadowMapPass m_shadowMaps {m_cache};
    ScenePass m_scene {m_cache, m_shadowMaps};
    OverlayPass m_overlays {m_cache};
    /// The frame: its passes in order. A new pass is one member above and one entry here.
    std::array<FramePass *, 3> m_passes {&m_shadowMaps, &m_scene, &m_overlays};
    Accumulator m_accumulator {m_cache};
    std::function<void(int, int)> m_exportProgress;
    /// The frame targets of renderToImage (a window's frame draws into the window's own).
    struct FrameTargets
    {
        std::unique_ptr<QOpenGLFramebufferObject> render;   ///< RGBA32F + depth, maybe MSAA
        std::unique_ptr<QOpenGLFramebufferObject> resolve;  ///< RGBA32F, single sample
        int samples = 0;
    };
    FrameTargets m_targets;
    /// The reduced scene target of renderReduced: RGBA8 colour, and its depth in a texture
    /// (DEPTH_COMPONENT24) that the overlays read (SceneDepth).
    struct ReducedTarget
    {
        std::unique_ptr<QOpenGLFramebufferObject> colour;  ///< with `depth` attached
        unsigned depth = 0;
    };
    ReducedTarget m_reduced;
    QSize m_lastSceneSize;
};

}  // namespace ui
