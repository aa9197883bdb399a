#pragma once
// Passes over points of the finite lights (CONTRACT §4, docs/shadows.md), summed in linear
// light in a float target: each pass is one frame (the passes of GlRenderer) with an
// Accumulation, its colour weighted and added (GL_ONE, GL_ONE), so the mean of the passes is
// the picture with the mean V. Two users: the export (GlRenderer::renderToImage: all N passes
// of weight 1/N into its own target, the mean resolved on the CPU, resolveImage) and the
// still view (SoftShadows::Progressive: weight 1 into a target kept across frames, a few
// passes per render, the mean drawn by shaders/resolve.*, drawMean).
#include "core/model/image.h"
#include "ui/gl/frame.h"
#include "ui/gl/resourcecache.h"

#include <functional>
#include <memory>

class QOpenGLFramebufferObject;

namespace ui {

class Accumulator
{
public:
    explicit Accumulator(ResourceCache &cache);
    ~Accumulator();
    /// One pass of the frame with `accumulation`, into the bound framebuffer; false on failure.
    using DrawPass = std::function<bool(const Accumulation &accumulation)>;

    /// The export: `count` passes of weight 1/count into the bound framebuffer (cleared by
    /// the first pass), stopping at the first failure.
    bool accumulate(int count, const DrawPass &pass);
    /// An exported image of accumulated passes: each pixel holds Σ w·(colour, 1) over its
    /// covered samples; becomes the clamped, encoded mean over the encoded background, or with
    /// `linear` the mean itself (the linear background where nothing is covered).
    static void resolveImage(core::Image &image, const core::Scene &scene, bool linear = false);

    /// The still view: restarts when the picture changed (scene, picture options, size, File
    /// meshes), then adds passes into the kept target, a few per call (kProgressiveBudgetMs),
    /// and rebinds the framebuffer bound before. After a restart `preview` draws, once, the
    /// picture shown until the last pass is in (the drag's one-pass PCSS picture) into an 8-bit
    /// target kept beside it: the mean of the first few passes is a staircase of hard shadows
    /// from a few points of the light (stepped, ringed penumbrae for seconds after a drag).
    /// False when a target cannot be made or a pass fails.
    using DrawPreview = std::function<bool()>;
    bool addProgressivePasses(const core::Scene &scene, int width, int height, const RenderOptions &options,
                              const DrawPass &pass, const DrawPreview &preview);
    /// Until the passes are all in, the preview into the bound framebuffer (a copy), else the
    /// mean of the still view's passes (drawMean).
    bool drawProgressive(const core::Scene &scene, int width, int height);
    /// The depth of the picture drawProgressive shows (the preview's, else the last pass's: the
    /// scene's depth) into the bound framebuffer, for the depth-tested overlays. Both targets
    /// have a packed depth-stencil buffer, as Qt's window framebuffers do, so the blit copies.
    void copyDepth(int width, int height);
    /// The mean of the still view's passes into the bound framebuffer, viewport (0, 0, w, h).
    bool drawMean(const core::Scene &scene, int width, int height);
    /// The one-pass picture is exact (no finite light): the still view stops.
    void stopProgressive() { m_progressive.active = false; }
    int progressivePasses() const { return m_progressive.passes; }
    bool progressivePending() const { return m_progressive.active && m_progressive.passes < m_progressive.total; }

    /// Passes the last export or still view accumulated (1: none).
    int lastPasses() const { return m_lastPasses; }
    void setLastPasses(int passes) { m_lastPasses = passes; }

    void release();

private:
    ResourceCache &m_cache;
    int m_lastPasses = 1;
    struct ProgressiveState
    {
        std::unique_ptr<QOpenGLFramebufferObject> target;  ///< RGBA32F + depth: Σ (colour, 1)
        /// RGBA8 + depth (as the window's own framebuffer): the picture shown until converged.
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
