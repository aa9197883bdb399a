#pragma once
// The one OpenGL drawing path of the project. GlRenderer owns every GL object (meshes,
// programs, framebuffers) and draws a core::Scene per CONTRACT §1–2 into the current
// framebuffer (the viewport) or into an offscreen float framebuffer (image export,
// `phong-editor --screenshot`, `phong-render --backend gl`), so all of them give the same image.
// Every call needs a current OpenGL 3.3 core context; the same context for its whole life.
#include "core/model/gpulight.h"
#include "core/model/image.h"
#include "core/model/meshset.h"
#include "core/model/scene.h"
#include "core/model/variantkey.h"
#include "core/view/meshculling.h"
#include "core/view/scenebounds.h"
#include "ui/base/outcome.h"
#include "ui/gl/gizmos.h"
#include "ui/gl/shadowplan.h"

#include <QOpenGLFunctions_3_3_Core>
#include <QString>

#include <array>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

class QOpenGLShaderProgram;
class QOpenGLFramebufferObject;

namespace ui {

struct RenderOptions
{
    core::TermView termView = core::TermView::Combined;
    /// When set, draw with this key's program instead of core::variantKeyFor(scene, termView),
    /// e.g. core::uberKey(n, key) for the uber-shader comparison of `phong-bench frame --uber`.
    /// The key must cover the scene (at least as many lights of each type, every flag the
    /// scene needs), else render() fails. A key for which GlRenderer::isUberKey holds is
    /// compiled with UBER: the loops stop at the scene's light counts and every feature is a
    /// runtime bool set from the scene's own key, so one program draws any scene up to its
    /// maxima and no stale light slot is ever read.
    std::optional<core::VariantKey> forcedKey;

    /// Baked constants (core/model/bakedconstants.h): a specialised program with the scene's
    /// lights and the object's material as GLSL `const` instead of uniforms, the same image
    /// bit for bit but cheaper per pixel on llvmpipe. One program per light set and material
    /// (at most kMaxBakedMaterials distinct materials per frame are baked; beyond, materials
    /// stay uniforms). Never for UBER keys.
    ///   Off:        uniforms only (one program per variant key);
    ///   Now:        baked, compiled when first needed (phong-render, phong-bench);
    ///   Background: baked, compiled on a shared context in a worker thread
    ///               (GlRenderer::setBackgroundCompile); until it is ready the uniform program
    ///               draws, so no frame waits on a compile (the editor once an edit settles);
    ///   IfReady:    the baked program if it is ready, else the uniform one, and nothing is
    ///               requested (the editor while a value is dragged: it stays a uniform).
    enum class Bake { Off, Now, Background, IfReady };
    Bake bake = Bake::Off;

    /// Single (the default), FourUp (combined/ambient/diffuse/specular quadrants, termView
    /// unused) or Compare (A/B split, see ui::ViewLayout).
    ViewLayout layout = ViewLayout::Single;
    /// Compare: object `compareObject` wears `compareMaterial` on the right half
    /// (x ≥ ⌊width/2⌋); the left half shows the scene as it is. Out of range: both halves alike.
    int compareObject = 0;
    core::Material compareMaterial;

    /// Cull back faces where that changes no pixel (closed meshes, and open ones whose holes
    /// are drawn through; see GlRenderer::drawObjects). False draws every face of every
    /// object in one pass, for the tests that hold the two images equal.
    bool cullHidden = true;
    /// Take the side the eye sees from the winding (gl_FrontFacing, SIDE_BY_WINDING) for a mesh
    /// whose normals lie on one side of all its triangles but a few (core::normalSide; those
    /// few are drawn the other way), instead of from
    /// the plane of each triangle by derivatives. The same picture (tests/gl/culling_test.cpp);
    /// false is for the tests and `phong-bench frame --no-winding`.
    bool sideByWinding = true;
    /// With cullHidden: skip the runs of a mesh's triangles (core::MeshCulling::runs) that
    /// face the eye only the culled way (core::runFacing), and of the other runs submit only
    /// the triangles that may show the winding each pass keeps (the hole pass: also only those
    /// within the hole window), before the vertex stage rather than after it. The same picture
    /// (tests/gl/culling_test.cpp); false is for the tests and `phong-bench frame --no-run-cull`.
    bool skipFacingAway = true;

    /// Interactive overlays, drawn after the scene in the same pass with the depth test off:
    /// the light gizmos (ui::appendLightGizmos), `overlayLines` and, in Compare, the split
    /// line. Off by default, so exports (renderToImage) never show them unless asked.
    bool overlays = false;
    /// The light drawn highlighted (−1: none), and the one whose V the visibility term view
    /// shows (core::visibilityViewLight: with none, or an ambient one, the first light with
    /// shadows on).
    int selectedLight = -1;
    /// Extra world-space line pairs drawn with the overlays, e.g. the probe's arrows.
    std::vector<OverlayVertex> overlayLines;
    /// Exposure of the term views (ambient, diffuse, specular; the single view and the
    /// four-up quadrants): the term is multiplied by it before clamping, so a dim ambient term
    /// becomes visible. The combined view is never scaled. 1 = the term as it is.
    float termExposure = 1.0f;

    /// Shadow maps (CONTRACT §4, docs/shadows.md): texels a side of every map (512 … 4096).
    int shadowMapSize = 1024;
    /// Finite lights (radius, angular diameter): Accumulated renders the picture from
    /// `shadowSamples` points spread over each such light and averages it, converging to the
    /// contract's V (renderToImage only: export, --screenshot, phong-render; it needs the
    /// float target); Pcss filters one map from the light's centre by the penumbra its
    /// blockers cast (the viewport, and renderToImage with overlays).
    ///   Progressive (the viewport while the view is still): render() accumulates the same
    ///   passes as Accumulated into a float target it keeps across frames, a few per call
    ///   (GlRenderer::progressivePending); until the last is in it shows the one-pass Pcss
    ///   picture (drawn once, kept in 8 bits), then their mean; any change of the scene, the
    ///   options or the size starts again; once `shadowSamples` passes are in, a render()
    ///   adds none and only shows the result.
    enum class SoftShadows { Accumulated, Pcss, Progressive };
    SoftShadows softShadows = SoftShadows::Accumulated;
    int shadowSamples = 64;
};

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
    QString lastError() const { return m_lastError; }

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

    /// Renders into an offscreen RGBA32F framebuffer (samples > 1: multisampled, resolved by a
    /// blit) and reads it back, row 0 at the top. The previously bound framebuffer and viewport
    /// are restored. Empty image (and lastError) on failure or a size beyond the GL's limits.
    core::Image renderToImage(const core::Scene &scene, int width, int height, int samples = 1,
                              const RenderOptions &options = {});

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
    static constexpr int kMaxBakedPrograms = 32;
    static constexpr int kMaxBakedMaterials = 8;
    /// Enables RenderOptions::Bake::Background: baked programs are compiled on a context
    /// shared with the current one, in a worker thread; `ready` is called on this (the GUI)
    /// thread when one is ready, e.g. to schedule a repaint (it is taken into use on the next
    /// render). Needs the renderer's context current. A failure when no shared context can be
    /// made; Background then compiles as Now does.
    Outcome<> setBackgroundCompile(std::function<void()> ready);
    /// Baked programs requested from the worker and not yet taken into use (for tests).
    int pendingBackgroundCompiles() const;
    /// Number of overlay vertices the last render drew (0 without overlays; for tests).
    int lastOverlayVertexCount() const { return m_lastOverlayVertices; }

    /// True for a key of the form core::uberKey(n, base): every HAS_* flag on and the same
    /// count n ≥ 1 for every light type. As RenderOptions::forcedKey it selects the UBER program.
    static bool isUberKey(const core::VariantKey &key);
    /// Work done so far, for tests and the status bar ("no idle work" is checked on these):
    /// meshUploads = vertex/index buffers created; uniformUpdates = glUniform* calls made
    /// (an upload of the light uniform buffer counts as one)
    /// (a value equal to the one the program already holds is not sent again);
    /// programBuilds = shader programs compiled and linked (one per new key).
    struct Counters
    {
        long long meshUploads = 0;
        long long uniformUpdates = 0;
        long long programBuilds = 0;
        /// Shadow-map layers rendered (a cube is six); a cached map is not rendered again.
        long long shadowMapRenders = 0;
    };
    const Counters &counters() const { return m_counters; }
    /// Compile + link time of the last scene program built (ms; llvmpipe's JIT at the first
    /// draw is not in it), and its key's name with "+uber" for an UBER program ("" before any).
    double lastCompileMs() const { return m_lastCompileMs; }
    QString lastCompileKey() const { return m_lastCompileKey; }
    /// Objects the last render drew with back faces culled (closed mesh, wholly in front of the
    /// near plane), and all objects it drew; for tests.
    int lastCulledDraws() const { return m_lastCulledDraws; }
    /// Of those, the draws of back faces seen through a hole (the second pass of an open mesh,
    /// scissored to its holes; see drawObjects); for tests.
    int lastHoleDraws() const { return m_lastHoleDraws; }
    /// Of all draws, those whose program took the side the eye sees from the winding
    /// (SIDE_BY_WINDING, RenderOptions::sideByWinding); for tests.
    int lastWindingDraws() const { return m_lastWindingDraws; }
    /// Runs of triangles the last render skipped because they face the eye only the culled
    /// way (RenderOptions::skipFacingAway; both passes of an open mesh); for tests.
    int lastSkippedRuns() const { return m_lastSkippedRuns; }
    /// Triangles the last render submitted in the culled draws (pass 1 and the hole pass).
    /// With skipFacingAway only those of the runs kept that may show the winding each pass
    /// keeps, and in the hole pass only those whose window bounds meet the hole window; for
    /// tests and the performance notes.
    long long lastSubmittedTriangles() const { return m_lastSubmittedTriangles; }
    int lastDraws() const { return m_lastDraws; }
    /// The shadow maps of the last frame, by scene light index (kind None: unshadowed), and
    /// how many passes over points of the lights the last renderToImage accumulated (1: none).
    const std::vector<ShadowMapPlan> &lastShadowPlans() const { return m_shadowPlans; }
    int lastAccumulatedPasses() const { return m_lastAccumulatedPasses; }
    /// SoftShadows::Progressive: passes accumulated so far for the picture last shown, and
    /// whether more are due (the caller schedules another frame while this holds; false once
    /// converged, and for a frame without finite lights).
    int progressivePasses() const { return m_progressive.passes; }
    bool progressivePending() const
    {
        return m_progressive.active && m_progressive.passes < m_progressive.total;
    }
    /// The key the last frame's single view drew with (after the renderer's own shadow test:
    /// HAS_SHADOWS only when a caster can reach a receiver in view).
    const core::VariantKey &lastSceneKey() const { return m_lastSceneKey; }
    /// Of those, the draws with a baked program (RenderOptions::bake); for tests.
    int lastBakedDraws() const { return m_lastBakedDraws; }
    /// Pixels of the last drawObjects' viewports inside the receivers' shadow footprints
    /// (ui::shadowFootprint: where the shadowed program draws; summed over objects, so
    /// overlapping objects count twice); the rest of a shadowed scene is drawn without shadow
    /// code. For tests and the performance notes.
    long long lastShadowedPixels() const { return m_lastShadowedPixels; }
    /// Draws of the last drawObjects with the SHADOW_SELF_ONLY program (a convex builtin's own
    /// soft terminator outside every other caster's footprint); for tests.
    int lastSelfOnlyDraws() const { return m_lastSelfOnlyDraws; }

private:
    struct GpuMesh
    {
        unsigned vao = 0, vbo = 0, ibo = 0;
        int indexCount = 0;
        /// Back faces may be culled (see drawObjects; core::prepareCulling says when).
        bool cullable = false;
        bool outward = true;          ///< capped volume > 0: counter-clockwise from outside
        std::vector<glm::vec3> caps;  ///< core::SurfaceTopology::caps (empty: closed)
        /// With caps: the triangles are stored in runs of nearby ones (Morton order of their
        /// centroids), so the hole pass draws only the runs whose bounds meet the hole window.
        using Run = core::MeshCulling::Run;
        std::vector<Run> runs;
        std::vector<glm::dvec4> planes;  ///< core::MeshCulling::planes, zero for the others below
        glm::dvec3 lo {0.0}, hi {0.0};  ///< object-space bounds of the positions
        /// core::normalSide: +1 / −1 the vertex normals on the counter-clockwise / clockwise
        /// side of the triangles in [0, mainCount) (drawn with SIDE_BY_WINDING, that side the
        /// front face), 0 not. The triangles off that side (NormalSide::others) are stored in
        /// [mainCount, indexCount) and replaced by triangles without area in [0, mainCount), so
        /// the culling runs keep their offsets; they are drawn every face, by the plane.
        int normalSide = 0;
        int mainCount = 0;
        /// With runs: the vertex array drawObjects draws its per-frame triangle lists through
        /// (the same vertices, an index buffer of its own), the triangles [0, mainCount) in
        /// draw order, and with caps the positions (the hole pass's window test).
        unsigned listVao = 0;
        std::vector<std::uint32_t> indices;
        std::vector<glm::vec3> positions;
    };
    /// A program and the uniform state it holds, so that an unchanged value is not sent again.
    struct ProgramEntry
    {
        unsigned id = 0;  ///< the GL program (0: a failed build)
        bool uber = false;
        bool baked = false;                    ///< built with baked constants
        bool bakedLights = false;              ///< the light array is const: no LightBlock
        bool shadows = false;                  ///< built with HAS_SHADOWS: reads the shadow uniforms
        bool accumulate = false;               ///< built with ACCUMULATE: reads accumWeight
        long long lastUse = 0;                 ///< frame counter of the last draw (baked programs' LRU)
        std::map<std::string, int> locations;  ///< by uniform name (−1: not active)
        std::map<int, std::vector<unsigned char>> values;  ///< by location: bytes last sent
        /// The flags of the program built for these arguments of programFor (no id yet): the
        /// one description a build on this thread and a background build both take, so a
        /// background-built program is sent the same uniforms (a baked HAS_SHADOWS program
        /// without its shadow uniforms drew no shadow in the still viewport).
        static ProgramEntry describing(const core::VariantKey &key, bool uber, const std::string &baked,
                                       bool accumulate);
    };
    enum class UniformKind { Float, Vec2, Vec3, Vec4, Mat3, Mat4, Int };

    /// The passes of a frame, run in this order by render(); each draws into the bound
    /// framebuffer (the frame's targets: the window's, or FrameTargets for renderToImage).
    /// A new pass (shadow maps) is one enumerator, one entry here and one function; the
    /// others do not change. Programs are cached per pass and variant (programFor).
    enum class Pass { Shadow, Scene, Overlay };
    static constexpr std::array<Pass, 3> kFramePasses {Pass::Shadow, Pass::Scene, Pass::Overlay};
    static const char *passName(Pass pass);
    /// What every pass of one frame sees.
    struct Frame
    {
        const core::Scene &scene;
        int width, height;
        const RenderOptions &options;
        std::vector<ViewRect> rects;  ///< ui::viewRects of the layout, widget pixels from the top
    };
    bool runPass(Pass pass, const Frame &frame);
    /// The shadow maps of every shadowed light (planShadowMap), rendered only when their
    /// light, their casters or the map size changed (m_shadowCache), into m_shadowTexture.
    bool shadowPass(const Frame &frame);
    bool scenePass(const Frame &frame);
    bool drawScene(const Frame &frame);
    /// SoftShadows::Progressive: adds passes into m_progressive's target (restarting it when
    /// what it shows changed), then draws their mean into the bound framebuffer and the
    /// overlays on top.
    bool renderProgressive(const core::Scene &scene, int width, int height, const RenderOptions &options);
    bool overlayPass(const Frame &frame);
    /// GL's bottom-left y of a view rect.
    static int glY(const Frame &frame, const ViewRect &r);
    /// The program cache: one program per (pass, variant), by "PASS:NAME" ("scene:A1P1…",
    /// "scene:…+uber", "overlay:lines"); a null program is a failed build, not rebuilt.
    ProgramEntry *cachedProgram(const std::string &name);
    /// Sends `count` values of `kind` to uniform `name` unless the program already holds them.
    void setUniform(ProgramEntry &entry, const char *name, UniformKind kind, const void *data, int count = 1);

    const GpuMesh *meshFor(size_t objectIndex, const core::Object &object);
    GpuMesh upload(const core::Mesh &mesh);
    void freeMesh(GpuMesh &mesh);
    /// The program for a key and baked constants ("" for none). While the baked one is not
    /// ready (IfReady, Background) it answers with the program for `bakedFallback` (fewer
    /// constants: the lights and material without the eye) if that one is ready, else with the
    /// uniform program; Background requests both when missing. Null when the build failed.
    /// accumulate: the ACCUMULATE program of renderToImage's passes over a finite light (always
    /// built at once: its fallback is the accumulating uniform program, never the viewport's).
    /// selfOnly: the SHADOW_SELF_ONLY program of a key with soft shadows (shaderSource).
    ProgramEntry *programFor(const core::VariantKey &key, bool uber, const std::string &baked = {},
                             RenderOptions::Bake mode = RenderOptions::Bake::Off, bool accumulate = false,
                             bool selfOnly = false, const std::string &bakedFallback = {});
    ProgramEntry *shadowProgram();
    /// Sends the shadow uniforms of the frame's plans (when the key has HAS_SHADOWS).
    void setShadowUniforms(ProgramEntry &entry, const core::Scene &scene, int slotCount);
    void releaseShadowMaps();
    /// Takes finished background builds into the cache; deletes the least recently used baked
    /// programs beyond kMaxBakedPrograms.
    void adoptBackgroundBuilds();
    void evictBakedPrograms();
    /// Binds `entry` with the frame's uniforms (eye, exposure, lights) unless it is bound.
    void useProgram(ProgramEntry &entry, const core::Scene &scene, int slotCount,
                    const core::VariantKey &sceneKey);
    /// Uploads the scene's lights (core::gpuLights, std140) into the light uniform buffer,
    /// which every program's LightBlock reads (binding kLightBlockBinding), unless it holds
    /// them already (padded to `slotCount`, the program's NUM_LIGHTS); for the uber program also
    /// its per-type ranges. Returns the lights.
    core::GpuLights setLights(ProgramEntry &entry, const core::Scene &scene, int slotCount);
    bool ensureFramebuffers(int width, int height, int samples);
    /// The objects into viewport (x, y, w, h) (GL's bottom-left origin), no clear.
    /// termView is the view's (a ViewRect's may differ from options.termView); forcedKey,
    /// cullHidden and sideByWinding come from `options`.
    bool drawObjects(const core::Scene &scene, int x, int y, int width, int height, core::TermView termView,
                     const RenderOptions &options);
    /// Overlay lines into viewport (x, y, w, h) with the scene camera, depth test off.
    bool drawOverlays(const core::Scene &scene, const std::vector<OverlayVertex> &lines, int x, int y,
                      int width, int height);

    QOpenGLFunctions_3_3_Core *m_gl = nullptr;
    bool m_initialized = false;
    QString m_rendererName;
    QString m_lastError;
    std::map<std::string, GpuMesh> m_builtinMeshes;  // by "sphere:64", "plane", "cube"
    core::MeshSet m_meshSet;                         // File geometry, by object index (null: none)
    const core::MeshList &objectMeshes() const;
    /// The uploaded File meshes by identity; each entry holds its handle, so no other mesh
    /// can take its address while it is here.
    struct FileMesh
    {
        core::MeshHandle mesh;
        GpuMesh gpu;
    };
    std::map<const core::Mesh *, FileMesh> m_fileMeshes;
    std::vector<const core::Mesh *>
        m_staleFileMeshes;  // in m_fileMeshes, no longer held: freed on the next draw
    std::map<std::string, ProgramEntry> m_programs;  // by "PASS:NAME" (cachedProgram); id 0: failed
    class BackgroundCompiler;
    std::unique_ptr<BackgroundCompiler> m_compiler;  // Bake::Background's worker (or none)
    long long m_frameCounter = 0;
    ProgramEntry *m_boundProgram = nullptr;  // during drawObjects
    glm::vec3 m_eye {0.0f};                  // of the frame being drawn
    Counters m_counters;
    double m_lastCompileMs = 0.0;
    QString m_lastCompileKey;
    int m_lastCulledDraws = 0;
    int m_lastWindingDraws = 0;
    int m_lastHoleDraws = 0;
    int m_lastSkippedRuns = 0;
    long long m_lastSubmittedTriangles = 0;
    std::vector<core::RunFacing> m_runFacings;  // drawObjects' per run, kept likewise
    std::vector<std::uint32_t> m_triangleList;  // its triangle lists, likewise
    std::vector<GLsizei> m_runCounts;      // the hole pass's glMultiDrawElements lists, kept to
    std::vector<const void *> m_runStarts;  // spare an allocation per draw
    /// The scissor box render() has set around drawObjects (Compare halves), else none.
    std::optional<std::array<int, 4>> m_scissor;
    int m_lastDraws = 0;
    int m_lastBakedDraws = 0;
    long long m_lastShadowedPixels = 0;
    int m_lastSelfOnlyDraws = 0;
    float m_termExposure = 1.0f;  ///< RenderOptions::termExposure of the frame being drawn
    int m_selectedLight = -1;     ///< RenderOptions::selectedLight of the frame being drawn
    RenderOptions::Bake m_bake = RenderOptions::Bake::Off;  ///< of the frame being drawn
    /// The frame targets of renderToImage (a window's frame draws into the window's own).
    struct FrameTargets
    {
        std::unique_ptr<QOpenGLFramebufferObject> render;   ///< RGBA32F + depth, maybe MSAA
        std::unique_ptr<QOpenGLFramebufferObject> resolve;  ///< RGBA32F, single sample
        int samples = 0;
    };
    FrameTargets m_targets;
    unsigned m_overlayVao = 0, m_overlayVbo = 0;
    static constexpr unsigned kLightBlockBinding = 0;  // buildProgram binds LightBlock to 0
    unsigned m_lightUbo = 0;                           // LightBlock's buffer
    std::vector<core::GpuLight> m_lightUboContents;    // what it holds
    bool m_lightUboValid = false;
    int m_lastOverlayVertices = 0;

    // Shadow maps: one DEPTH_COMPONENT32F texture array (the casters' metric, mapped to [0, 1]),
    // a sampler object that reads it raw (no compare) and a framebuffer; m_shadowPlans by scene light index; per light what its layers were last
    // rendered from, so that an unchanged light with unchanged casters is not rendered again.
    static constexpr int kMaxShadowLayers = 24;
    static constexpr int kShadowTextureUnit = 1;  // compared (sampler2DArrayShadow)
    static constexpr int kShadowRawUnit = 2;      // raw values (sampler2DArray, PCSS)
    unsigned m_shadowTexture = 0, m_shadowRawSampler = 0, m_shadowFbo = 0;
    int m_shadowTextureSize = 0, m_shadowTextureLayers = 0;
    std::vector<ShadowMapPlan> m_shadowPlans;
    struct ShadowSignature
    {
        core::Light light;
        std::vector<std::pair<int, core::Object>> casters;  // material and name cleared
        int sample = -1, count = 0, size = 0, firstLayer = 0;
        long long meshGeneration = 0;
        bool operator==(const ShadowSignature &) const = default;
    };
    std::vector<std::optional<ShadowSignature>> m_shadowCache;  // by scene light index
    long long m_meshGeneration = 0;                             // bumped when a File mesh changes
    bool m_anyShadowMap = false, m_anySoftShadowMap = false;
    /// Accumulation over points of finite lights (renderToImage): the pass's sample, or −1.
    int m_shadowSample = -1, m_shadowSampleCount = 0;
    bool m_accumulating = false;
    float m_accumWeight = 1.0f;
    int m_lastAccumulatedPasses = 1;
    core::VariantKey m_lastSceneKey;
    /// The viewport's still-view accumulation (SoftShadows::Progressive).
    struct ProgressiveState
    {
        std::unique_ptr<QOpenGLFramebufferObject> target;  ///< RGBA32F + depth: Σ (colour, 1)
        /// RGBA8 + depth: the one-pass PCSS picture shown until the passes are all in.
        std::unique_ptr<QOpenGLFramebufferObject> preview;
        bool previewValid = false;
        bool active = false;
        core::Scene scene;
        RenderOptions options;  ///< the fields that change the picture (overlays excluded)
        int width = 0, height = 0;
        long long meshGeneration = -1;
        int passes = 0, total = 0;
    };
    ProgressiveState m_progressive;
    unsigned m_resolveVao = 0;
    /// Milliseconds of passes one Progressive render() adds at most (at least one pass).
    static constexpr double kProgressiveBudgetMs = 30.0;
};

}  // namespace ui
