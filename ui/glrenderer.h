#pragma once
// The one OpenGL drawing path of the project. GlRenderer owns every GL object (meshes,
// programs, framebuffers) and draws a core::Scene per CONTRACT §1–2 into the current
// framebuffer (the viewport) or into an offscreen float framebuffer (image export,
// `phong-editor --screenshot`, `phong-render --backend gl`), so all of them give the same image.
// Every call needs a current OpenGL 3.3 core context; the same context for its whole life.
#include "core/model/image.h"
#include "core/model/mesh.h"
#include "core/model/scene.h"
#include "core/model/variantkey.h"

#include <QOpenGLFunctions_3_3_Core>
#include <QString>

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
    /// scene needs). Light slots beyond the scene's lights are not set: they keep the values
    /// last set in that program (zero, i.e. no light, until a scene with more lights used it).
    std::optional<core::VariantKey> forcedKey;
};

/// Clip planes chosen from the scene: the view-space depth range of the objects' world
/// bounding boxes, widened by 1 % each way; near is at least far · 1e-4 (the eye may sit
/// inside the bounds) so the 24-bit depth buffer keeps its resolution. An empty scene gives
/// [0.1, 100].
struct ClipPlanes
{
    double zNear = 0.1;
    double zFar = 100.0;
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

    /// Resolves the GL 3.3 core functions of the current context. False (with `error`) when
    /// the context cannot give them.
    bool initialize(QString *error = nullptr);
    bool isInitialized() const { return m_initialized; }
    /// GL_RENDERER of the context, e.g. "llvmpipe (LLVM 15.0.6, 256 bits)".
    QString rendererName() const { return m_rendererName; }
    /// The last compile/link/framebuffer error ("" if none).
    QString lastError() const { return m_lastError; }

    /// Meshes for File geometry, index = object index (as core::CpuRenderOptions::meshes);
    /// objects with no or an empty mesh are not drawn. Uploaded on the next render.
    void setObjectMeshes(std::vector<core::Mesh> meshes);

    /// Draws the scene into the currently bound framebuffer, viewport (0, 0, w, h): clears to
    /// the clamped and encoded background (alpha 0), then every object with the program of
    /// core::variantKeyFor(scene, options.termView) (alpha 1). False if the program fails.
    bool render(const core::Scene &scene, int width, int height, const RenderOptions &options = {});

    /// Renders into an offscreen RGBA32F framebuffer (samples > 1: multisampled, resolved by a
    /// blit) and reads it back, row 0 at the top. The previously bound framebuffer and viewport
    /// are restored. Empty image (and lastError) on failure or a size beyond the GL's limits.
    core::Image renderToImage(const core::Scene &scene, int width, int height, int samples = 1,
                              const RenderOptions &options = {});

    /// Frees every GL object; needs the renderer's context current. Idempotent.
    void releaseResources();

    /// The program source of one stage for a key (for tests and the docs).
    static QByteArray shaderSource(const core::VariantKey &key, bool fragmentStage);
    /// Near and far planes for a scene (see ClipPlanes).
    static ClipPlanes clipPlanes(const core::Scene &scene, const std::vector<core::Mesh> &meshes);

private:
    struct GpuMesh
    {
        unsigned vao = 0, vbo = 0, ibo = 0;
        int indexCount = 0;
    };

    const GpuMesh *meshFor(size_t objectIndex, const core::Object &object);
    GpuMesh upload(const core::Mesh &mesh);
    void freeMesh(GpuMesh &mesh);
    QOpenGLShaderProgram *programFor(const core::VariantKey &key);
    void setLightUniforms(QOpenGLShaderProgram &program, const core::Scene &scene);
    bool ensureFramebuffers(int width, int height, int samples);

    QOpenGLFunctions_3_3_Core *m_gl = nullptr;
    bool m_initialized = false;
    QString m_rendererName;
    QString m_lastError;
    std::map<std::string, GpuMesh> m_builtinMeshes;            // by "sphere:64", "plane", "cube"
    std::vector<core::Mesh> m_objectMeshes;                    // File geometry, by object index
    std::map<size_t, GpuMesh> m_fileMeshes;                    // uploaded m_objectMeshes
    bool m_fileMeshesDirty = false;
    std::map<std::string, std::unique_ptr<QOpenGLShaderProgram>> m_programs;  // by key name
    std::unique_ptr<QOpenGLFramebufferObject> m_renderFbo;     // RGBA32F + depth, maybe MSAA
    std::unique_ptr<QOpenGLFramebufferObject> m_resolveFbo;    // RGBA32F, single sample
    int m_fboSamples = 0;
};

} // namespace ui
