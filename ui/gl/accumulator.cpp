#include "ui/gl/accumulator.h"

#include "core/model/phongshading.h"

#include <QElapsedTimer>
#include <QOpenGLFramebufferObject>

#include <glm/gtc/type_ptr.hpp>

#include <algorithm>

namespace ui {

namespace {

/// Whether two option sets draw the same picture (the overlays aside).
bool samePicture(const RenderOptions &a, const RenderOptions &b)
{
    return a.termView == b.termView && a.forcedKey == b.forcedKey && a.layout == b.layout &&
           a.compareObject == b.compareObject && a.compareMaterial == b.compareMaterial &&
           a.cullHidden == b.cullHidden && a.sideByWinding == b.sideByWinding &&
           a.termExposure == b.termExposure &&
           a.shadowMapSize == b.shadowMapSize && a.shadowSamples == b.shadowSamples &&
           a.dragShadows == b.dragShadows &&
           // the visibility view shows the selected light's V; the highlight alone is an overlay
           (a.termView != core::TermView::Visibility || a.selectedLight == b.selectedLight);
}

}  // namespace

Accumulator::Accumulator(ResourceCache &cache) : m_cache(cache) {}
Accumulator::~Accumulator() = default;

bool Accumulator::accumulate(int count, const DrawPass &pass)
{
    Accumulation acc;
    acc.active = true;
    acc.count = count;
    acc.weight = 1.0f / float(count);
    bool ok = true;
    for (int k = 0; k < count && ok; ++k) {
        acc.sample = k;
        ok = pass(acc);
    }
    m_lastPasses = count;
    return ok;
}

void Accumulator::resolveImage(core::Image &image, const core::Scene &scene, bool linear)
{
    // Each pixel holds the mean over its samples of Σ w·(colour, 1), an uncovered sample adding
    // 0: the coverage a and the sum of the covered samples' linear colours over all samples.
    // CONTRACT §3: the pixel is the mean of every sample's linear value, the uncovered ones the
    // background's, clamped and encoded after the mean.
    const glm::vec3 bg = encodedBackground(scene);
    for (size_t p = 0; p < size_t(image.width) * size_t(image.height); ++p) {
        float *px = image.rgba.data() + p * 4;
        const double a = std::clamp(double(px[3]), 0.0, 1.0);
        for (int c = 0; c < 3; ++c) {
            const double covered = a > 0.0 ? a * double(px[c]) / double(px[3]) : 0.0;  // Σ w = 1 up to rounding
            const double mean = covered + (1.0 - a) * scene.background[c];
            if (linear)
                px[c] = float(mean);
            else
                px[c] = a == 0.0 ? bg[c] : float(core::encodeChannel(mean, scene.encoding));
        }
        px[3] = float(a);
    }
}

bool Accumulator::addProgressivePasses(const core::Scene &scene, int width, int height,
                                       const RenderOptions &options, const DrawPass &pass,
                                       const DrawPreview &preview)
{
    QOpenGLFunctions_3_3_Core *gl = m_cache.gl();
    GLint previousFbo = 0;
    gl->glGetIntegerv(GL_FRAMEBUFFER_BINDING, &previousFbo);
    ProgressiveState &p = m_progressive;
    const QSize size(width, height);
    if (!p.target || p.target->size() != size) {
        QOpenGLFramebufferObjectFormat format;
        format.setAttachment(QOpenGLFramebufferObject::CombinedDepthStencil);  // as the window's (copyDepth)
        format.setInternalTextureFormat(GL_RGBA32F);
        p.target = std::make_unique<QOpenGLFramebufferObject>(size, format);
        p.active = false;
        if (!p.target->isValid()) {
            p.target.reset();
            gl->glBindFramebuffer(GL_FRAMEBUFFER, GLuint(previousFbo));
            m_cache.setError(QStringLiteral("cannot make a %1x%2 float framebuffer").arg(width).arg(height));
            return false;
        }
    }
    if (!p.active || !(p.scene == scene) || !samePicture(p.options, options) || p.width != width ||
        p.height != height || p.meshGeneration != m_cache.meshGeneration()) {
        p.active = true;
        p.scene = scene;
        p.options = options;
        p.width = width;
        p.height = height;
        p.meshGeneration = m_cache.meshGeneration();
        p.passes = 0;
        p.total = std::min(options.shadowSamples, 4096);
        p.previewValid = false;
    }
    bool ok = true;
    if (p.passes < p.total && !p.previewValid) {
        if (!p.preview || p.preview->size() != size) {
            QOpenGLFramebufferObjectFormat format;
            format.setAttachment(QOpenGLFramebufferObject::CombinedDepthStencil);  // as the window's (copyDepth)
            format.setInternalTextureFormat(GL_RGBA8);
            p.preview = std::make_unique<QOpenGLFramebufferObject>(size, format);
        }
        if (p.preview->isValid()) {
            p.preview->bind();
            p.previewValid = preview();
            gl->glBindFramebuffer(GL_FRAMEBUFFER, GLuint(previousFbo));
        }
    }
    if (p.passes < p.total) {
        // Weight 1 each: the mean is Σ / passes.
        p.target->bind();
        Accumulation acc;
        acc.active = true;
        acc.count = p.total;
        acc.weight = 1.0f;
        QElapsedTimer timer;
        timer.start();
        // The budget counts finished passes: the driver may only queue a pass's commands (a
        // software rasteriser draws them later), and a frame that queued many would hold the
        // next input back for all of them.
        do {
            acc.sample = p.passes;
            ok = pass(acc);
            ++p.passes;
            if (ok && p.passes < p.total)
                gl->glFinish();
        } while (ok && p.passes < p.total && double(timer.nsecsElapsed()) / 1e6 < kProgressiveBudgetMs);
        gl->glBindFramebuffer(GL_FRAMEBUFFER, GLuint(previousFbo));
        if (!ok) {
            p.active = false;
            return false;
        }
    }
    m_lastPasses = p.passes;
    return true;
}

bool Accumulator::drawProgressive(const core::Scene &scene, int width, int height)
{
    const ProgressiveState &p = m_progressive;
    if (!(p.passes < p.total && p.previewValid))
        return drawMean(scene, width, height);
    QOpenGLFunctions_3_3_Core *gl = m_cache.gl();
    GLint target = 0;
    gl->glGetIntegerv(GL_FRAMEBUFFER_BINDING, &target);
    gl->glBindFramebuffer(GL_READ_FRAMEBUFFER, p.preview->handle());
    gl->glBindFramebuffer(GL_DRAW_FRAMEBUFFER, GLuint(target));
    gl->glDisable(GL_SCISSOR_TEST);
    gl->glBlitFramebuffer(0, 0, width, height, 0, 0, width, height, GL_COLOR_BUFFER_BIT, GL_NEAREST);
    gl->glBindFramebuffer(GL_FRAMEBUFFER, GLuint(target));
    gl->glViewport(0, 0, width, height);
    return true;
}

void Accumulator::copyDepth(int width, int height)
{
    const ProgressiveState &p = m_progressive;
    QOpenGLFramebufferObject *source = p.passes < p.total && p.previewValid ? p.preview.get() : p.target.get();
    if (!source)
        return;
    QOpenGLFunctions_3_3_Core *gl = m_cache.gl();
    GLint target = 0;
    gl->glGetIntegerv(GL_FRAMEBUFFER_BINDING, &target);
    gl->glBindFramebuffer(GL_READ_FRAMEBUFFER, source->handle());
    gl->glBindFramebuffer(GL_DRAW_FRAMEBUFFER, GLuint(target));
    gl->glDisable(GL_SCISSOR_TEST);
    gl->glBlitFramebuffer(0, 0, width, height, 0, 0, width, height, GL_DEPTH_BUFFER_BIT, GL_NEAREST);
    gl->glBindFramebuffer(GL_FRAMEBUFFER, GLuint(target));
}

bool Accumulator::drawMean(const core::Scene &scene, int width, int height)
{
    // The mean of the passes, clamped, encoded and laid over the background by the coverage,
    // as resolveImage does on the CPU.
    ProgramEntry *entry = m_cache.helperProgram("scene:resolve", "resolve.vert", "resolve.frag", "resolve", true);
    if (!entry)
        return false;
    QOpenGLFunctions_3_3_Core *gl = m_cache.gl();
    if (!m_resolveVao)
        gl->glGenVertexArrays(1, &m_resolveVao);
    gl->glViewport(0, 0, width, height);
    gl->glDisable(GL_SCISSOR_TEST);
    gl->glDisable(GL_BLEND);
    gl->glDisable(GL_DEPTH_TEST);
    gl->glDisable(GL_CULL_FACE);
    gl->glUseProgram(entry->id);
    const GLint unit = 0;
    const GLfloat passes = GLfloat(std::max(m_progressive.passes, 1));
    const glm::vec3 bg = encodedBackground(scene);
    const GLint srgb = scene.encoding == core::Encoding::Srgb ? 1 : 0;
    m_cache.setUniform(*entry, "sums", UniformKind::Int, &unit);
    m_cache.setUniform(*entry, "passes", UniformKind::Float, &passes);
    m_cache.setUniform(*entry, "background", UniformKind::Vec3, glm::value_ptr(bg));
    const glm::vec3 bgLinear(scene.background);
    m_cache.setUniform(*entry, "backgroundLinear", UniformKind::Vec3, glm::value_ptr(bgLinear));
    m_cache.setUniform(*entry, "srgb", UniformKind::Int, &srgb);
    gl->glActiveTexture(GL_TEXTURE0);
    gl->glBindTexture(GL_TEXTURE_2D, m_progressive.target->texture());
    gl->glBindVertexArray(m_resolveVao);
    gl->glDrawArrays(GL_TRIANGLES, 0, 3);
    gl->glBindVertexArray(0);
    gl->glBindTexture(GL_TEXTURE_2D, 0);
    gl->glUseProgram(0);
    gl->glEnable(GL_DEPTH_TEST);
    return true;
}

void Accumulator::release()
{
    m_progressive = ProgressiveState {};
    if (QOpenGLFunctions_3_3_Core *gl = m_cache.gl(); gl && m_resolveVao)
        gl->glDeleteVertexArrays(1, &m_resolveVao);
    m_resolveVao = 0;
}

}  // namespace ui
