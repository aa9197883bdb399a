#pragma once
// ui::GlRenderer's resource cache: the GL objects that outlive a frame and that every pass
// shares — meshes (builtin and File, by identity), programs (the scene variants, baked or
// not, the helper programs of shaders/) with the uniform values each holds, the background
// compiler of baked programs, and the light uniform buffer. It draws nothing. Needs the
// renderer's context current for every call but the constructor and destructor.
#include "core/model/gpulight.h"
#include "core/model/meshset.h"
#include "core/model/scene.h"
#include "core/model/variantkey.h"
#include "core/view/drawplan.h"
#include "ui/base/outcome.h"
#include "ui/gl/renderoptions.h"

#include <QOpenGLFunctions_3_3_Core>
#include <QString>

#include <array>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <span>
#include <vector>

namespace ui {

/// Layers of the shadow-map array at most (ShadowMapPass; MAX_SHADOW_LAYERS in the shaders).
constexpr int kMaxShadowLayers = 24;

/// Work done so far (GlRenderer::Counters): meshUploads = vertex/index buffers created;
/// uniformUpdates = glUniform* calls made (an upload of the light uniform buffer counts as
/// one; a value equal to the one the program already holds is not sent again); programBuilds =
/// shader programs compiled and linked (one per new key); shadowMapRenders = shadow-map layers
/// rendered (a cube is six; a cached map is not rendered again).
struct RenderCounters
{
    long long meshUploads = 0;
    long long uniformUpdates = 0;
    long long programBuilds = 0;
    long long shadowMapRenders = 0;
};

/// A mesh in GL buffers, with what its draws plan from (core::DrawMesh; `indices` and
/// `positions` kept only with runs, trimmed to [0, mainCount)).
struct GpuMesh : core::DrawMesh
{
    unsigned vao = 0, vbo = 0, ibo = 0;
    int indexCount = 0;
    /// With runs: the vertex array the scene pass draws its per-frame triangle lists through
    /// (the same vertices, an index buffer of its own).
    unsigned listVao = 0;
    /// CONTRACT §6: the mesh's uvs (attribute 2) when it has them; else no map applies to it.
    unsigned uvVbo = 0;
    bool hasUvs = false;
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
    /// The flags of the program built for these arguments of ResourceCache::sceneProgram (no
    /// id yet): the one description a build on this thread and a background build both take,
    /// so a background-built program is sent the same uniforms (a baked HAS_SHADOWS program
    /// without its shadow uniforms drew no shadow in the still viewport).
    static ProgramEntry describing(const core::VariantKey &key, bool uber, const std::string &baked,
                                   bool accumulate);
};
enum class UniformKind { Float, Vec2, Vec3, Vec4, Mat3, Mat4, Int };

/// GlRenderer::isUberKey: every HAS_* flag on and the same count n ≥ 1 for every light type.
bool isUberKey(const core::VariantKey &key);
/// A file of the shaders/ resources (":/shaders/NAME"), empty when missing.
QByteArray shaderResource(const char *name);
/// The scene program's source of one stage (GlRenderer::shaderSource).
/// shadowDefines: #define lines for shaders/shadows.glsl after the variant's (ScenePass: which
/// lights have shadows and soft shadows, the drag's filter), "" for none.
QByteArray sceneShaderSource(const core::VariantKey &key, bool fragmentStage, bool uber, const std::string &baked,
                             bool accumulate, bool selfOnly, const std::string &shadowDefines = {});

class ResourceCache
{
public:
    ResourceCache();
    ~ResourceCache();
    ResourceCache(const ResourceCache &) = delete;
    ResourceCache &operator=(const ResourceCache &) = delete;
    /// Baked programs kept at most (least recently used ones are deleted beyond).
    static constexpr int kMaxBakedPrograms = 32;
    /// Distinct materials of a frame baked at most (beyond, materials stay uniforms).
    static constexpr int kMaxBakedMaterials = 8;

    void initialize(QOpenGLFunctions_3_3_Core *gl) { m_gl = gl; }
    QOpenGLFunctions_3_3_Core *gl() const { return m_gl; }
    /// A frame begins: baked programs finished since the last one are taken into use.
    void beginFrame();
    long long frameCounter() const { return m_frameCounter; }

    // ---- meshes ----
    /// As GlRenderer::setObjectMeshes (a set): nothing for the set held; else the meshes no
    /// longer held are freed on the next draw, and meshGeneration moves when an object's mesh
    /// changed (the shadow maps drawn with the old one are stale).
    void setObjectMeshes(core::MeshSet meshes);
    const core::MeshList &objectMeshes() const;
    long long meshGeneration() const { return m_meshGeneration; }
    /// The buffers of object `objectIndex`, uploaded when first needed; null for no mesh.
    const GpuMesh *meshFor(size_t objectIndex, const core::Object &object);

    // ---- textures (CONTRACT §6) ----
    /// The GL texture of `texture` read in `encoding` (GL_SRGB8 for "srgb", so that filtering
    /// blends decoded values as the CPU does; GL_RGB8 for "direct"), its rows in image order
    /// (GL's t = 1 − v) with a full mipmap chain; uploaded when first asked for and freed at the
    /// first frame after no scene holds its handle. Null or empty: a 1×1 white texture (T = 1).
    unsigned textureFor(const core::TextureHandle &texture, core::Encoding encoding);
    /// The sampler object of a filter (GL_REPEAT both ways; RenderOptions::TextureFilter).
    unsigned textureSampler(RenderOptions::TextureFilter filter);
    /// The anisotropy the Anisotropic filter uses: the driver's maximum, 1 without the extension.
    float maxAnisotropy();

    // ---- programs ----
    /// By "PASS:NAME"; null when not cached (an entry with id 0 is a failed build).
    ProgramEntry *cachedProgram(const std::string &name);
    /// A helper program from two files of shaders/, built once under `name` ("overlay:lines"):
    /// null when its build failed (lastError names it as `what`, and it is not rebuilt).
    /// `counted`: the build counts in programBuilds.
    ProgramEntry *helperProgram(const std::string &name, const char *vertexFile, const char *fragmentFile,
                                const char *what, bool counted);
    /// The scene program for a key and baked constants ("" for none). While the baked one is
    /// not ready (IfReady, Background) it answers with the first of `bakedFallbacks` (fewer
    /// constants each: the lights and material without the eye, then the lights alone) that
    /// is ready, else with the uniform program; Background requests each one down the list
    /// that is missing. Null when the build failed.
    /// accumulate: the ACCUMULATE program (always built at once). selfOnly: SHADOW_SELF_ONLY.
    /// shadowDefines: as sceneShaderSource's (part of the program's cache name).
    ProgramEntry *sceneProgram(const core::VariantKey &key, bool uber, const std::string &baked = {},
                               RenderOptions::Bake mode = RenderOptions::Bake::Off, bool accumulate = false,
                               bool selfOnly = false, std::span<const std::string> bakedFallbacks = {},
                               const std::string &shadowDefines = {});
    /// Sends `count` values of `kind` to uniform `name` unless the program already holds them.
    void setUniform(ProgramEntry &entry, const char *name, UniformKind kind, const void *data, int count = 1);
    /// Uploads the scene's lights (core::gpuLights, std140) into the light uniform buffer, which
    /// every program's LightBlock reads, unless it holds them already (padded to `slotCount`,
    /// the program's NUM_LIGHTS); for the uber program also its per-type ranges.
    void setLights(ProgramEntry &entry, const core::Scene &scene, int slotCount);
    Outcome<> setBackgroundCompile(std::function<void()> ready);
    int pendingBackgroundCompiles() const;

    RenderCounters &counters() { return m_counters; }
    const RenderCounters &counters() const { return m_counters; }
    /// The last compile/link/framebuffer error of any pass ("" if none).
    const QString &lastError() const { return m_lastError; }
    void setError(const QString &error) { m_lastError = error; }
    double lastCompileMs() const { return m_lastCompileMs; }
    const QString &lastCompileKey() const { return m_lastCompileKey; }

    /// Frees every GL object; needs the context current.
    void release();

private:
    GpuMesh upload(const core::Mesh &mesh);
    void freeMesh(GpuMesh &mesh);
    void adoptBackgroundBuilds();
    void evictBakedPrograms();

    QOpenGLFunctions_3_3_Core *m_gl = nullptr;
    QString m_lastError;
    RenderCounters m_counters;
    double m_lastCompileMs = 0.0;
    QString m_lastCompileKey;
    long long m_frameCounter = 0;

    std::map<std::string, GpuMesh> m_builtinMeshes;  // by "sphere:64", "plane", "cube"
    core::MeshSet m_meshSet;                         // File geometry, by object index (null: none)
    /// The uploaded File meshes by identity; each entry holds its handle, so no other mesh
    /// can take its address while it is here.
    struct FileMesh
    {
        core::MeshHandle mesh;
        GpuMesh gpu;
    };
    std::map<const core::Mesh *, FileMesh> m_fileMeshes;
    std::vector<const core::Mesh *> m_staleFileMeshes;  // in m_fileMeshes, no longer held: freed on the next draw
    long long m_meshGeneration = 0;                     // bumped when a File mesh changes

    struct GpuTexture
    {
        core::TextureHandle texture;  // held, so that no other texture takes its address
        unsigned id = 0;
    };
    std::map<std::pair<const core::Texture *, core::Encoding>, GpuTexture> m_textures;
    unsigned m_whiteTexture = 0;
    std::array<unsigned, 3> m_textureSamplers {};
    float m_maxAnisotropy = 0.0f;  // 0: not asked yet
    void freeUnheldTextures();

    std::map<std::string, ProgramEntry> m_programs;  // by "PASS:NAME"; id 0: failed
    class BackgroundCompiler;
    std::unique_ptr<BackgroundCompiler> m_compiler;  // Bake::Background's worker (or none)

    static constexpr unsigned kLightBlockBinding = 0;  // buildProgram binds LightBlock to 0
    unsigned m_lightUbo = 0;                           // LightBlock's buffer
    std::vector<core::GpuLight> m_lightUboContents;    // what it holds
    bool m_lightUboValid = false;
};

}  // namespace ui
