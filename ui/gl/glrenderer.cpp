#include "ui/gl/glrenderer.h"

#include "core/model/lighttypes.h"
#include "core/model/phongshading.h"

#include <QOpenGLContext>
#include <QOpenGLFramebufferObject>
#include <QOpenGLVersionFunctionsFactory>

#include <algorithm>
#include <array>

namespace ui {

namespace {

constexpr GLenum kFloatFormat = GL_RGBA32F;

/// What the overlay pass sees after the scene: the whole target, no accumulation, and the
/// scene's depth where the target holds none of it (renderReduced).
Frame overlayFrame(const core::Scene &scene, int width, int height, const RenderOptions &options,
                   SceneDepth depth = {})
{
    return {scene, width, height, options, viewRects(options.layout, width, height, options.termView),
            Accumulation {}, depth};
}

bool sameMesh(const core::Mesh &a, const core::Mesh &b)
{
    return a.positions == b.positions && a.normals == b.normals && a.indices == b.indices;
}

}  // namespace

GlRenderer::GlRenderer() = default;
GlRenderer::~GlRenderer() = default;

Outcome<> GlRenderer::initialize()
{
    QOpenGLContext *ctx = QOpenGLContext::currentContext();
    const auto fail = [&](const QString &why) {
        m_cache.setError(why);
        return Failure {why};
    };
    if (!ctx)
        return fail(QStringLiteral("no current OpenGL context"));
    const QSurfaceFormat f = ctx->format();
    if (ctx->isOpenGLES() || f.version() < qMakePair(3, 3))
        return fail(QStringLiteral("OpenGL 3.3 core needed, the context has %1.%2")
                        .arg(f.majorVersion())
                        .arg(f.minorVersion()));
    m_gl = QOpenGLVersionFunctionsFactory::get<QOpenGLFunctions_3_3_Core>(ctx);
    if (!m_gl || !m_gl->initializeOpenGLFunctions())
        return fail(QStringLiteral("the context does not provide the OpenGL 3.3 core functions"));
    m_rendererName = QString::fromLatin1(reinterpret_cast<const char *>(m_gl->glGetString(GL_RENDERER)));
    m_cache.initialize(m_gl);
    m_initialized = true;
    return {};
}

Outcome<> GlRenderer::setBackgroundCompile(std::function<void()> ready)
{
    if (!m_initialized)
        return Failure {QStringLiteral("renderer not initialized")};
    return m_cache.setBackgroundCompile(std::move(ready));
}

int GlRenderer::pendingBackgroundCompiles() const
{
    return m_cache.pendingBackgroundCompiles();
}

void GlRenderer::setObjectMeshes(std::vector<core::Mesh> meshes)
{
    // Not shared yet: a mesh equal to the one held for its index keeps that handle.
    core::MeshList next = core::shareMeshes(std::move(meshes));
    const core::MeshList &held = m_cache.objectMeshes();
    for (size_t i = 0; i < next.size() && i < held.size(); ++i)
        if (next[i] && held[i] && sameMesh(*next[i], *held[i]))
            next[i] = held[i];
    setObjectMeshes(std::move(next));
}

void GlRenderer::setObjectMeshes(core::MeshList meshes)
{
    setObjectMeshes(std::make_shared<const core::MeshList>(std::move(meshes)));
}

void GlRenderer::setObjectMeshes(core::MeshSet meshes)
{
    m_cache.setObjectMeshes(std::move(meshes));
}

bool GlRenderer::isUberKey(const core::VariantKey &key)
{
    return ui::isUberKey(key);
}

QByteArray GlRenderer::shaderSource(const core::VariantKey &key, bool fragmentStage, bool uber,
                                    const std::string &baked, bool accumulate, bool selfOnly)
{
    return sceneShaderSource(key, fragmentStage, uber, baked, accumulate, selfOnly);
}

bool GlRenderer::render(const core::Scene &scene, int width, int height, const RenderOptions &options)
{
    if (!m_initialized || width <= 0 || height <= 0)
        return false;
    if (options.softShadows == RenderOptions::SoftShadows::Progressive) {
        if (options.shadowSamples > 1 &&
            core::variantKeyFor(scene, core::TermView::Combined, &m_cache.objectMeshes()).softShadows)
            return renderProgressive(scene, width, height, options);
        m_accumulator.stopProgressive();  // nothing to converge: the one-pass picture is exact
    }
    if (options.sceneDivisor > 1)
        return renderReduced(scene, width, height, options);
    return drawFrame(scene, width, height, options, {});
}

bool GlRenderer::renderReduced(const core::Scene &scene, int width, int height, const RenderOptions &options)
{
    const int d = options.sceneDivisor;
    const QSize reduced((width + d - 1) / d, (height + d - 1) / d);
    GLint target = 0;
    m_gl->glGetIntegerv(GL_FRAMEBUFFER_BINDING, &target);
    if (!ensureReducedTarget(reduced)) {
        m_gl->glBindFramebuffer(GL_FRAMEBUFFER, GLuint(target));
        m_cache.setError(
            QStringLiteral("cannot make a %1x%2 scene target").arg(reduced.width()).arg(reduced.height()));
        return false;
    }
    RenderOptions sceneOptions = options;
    sceneOptions.overlays = false;
    sceneOptions.groundGrid = false;
    sceneOptions.overlayLines.clear();
    m_reduced.colour->bind();
    bool ok = drawFrame(scene, reduced.width(), reduced.height(), sceneOptions, {});
    // Stretched over the frame, each reduced pixel a block (GL_NEAREST: on llvmpipe a linear
    // filter cost 3-4 ms more of one thread's time at 1079x1034, docs/tradeoff.md "The
    // moving view's resolution"). The depth stays in its texture: the depth-tested overlays
    // read it there (SceneDepth), where a stretched copy into the frame's depth cost about as
    // much again as the colour's (docs/performance.md).
    m_gl->glBindFramebuffer(GL_READ_FRAMEBUFFER, m_reduced.colour->handle());
    m_gl->glBindFramebuffer(GL_DRAW_FRAMEBUFFER, GLuint(target));
    m_gl->glDisable(GL_SCISSOR_TEST);
    m_gl->glBlitFramebuffer(0, 0, reduced.width(), reduced.height(), 0, 0, width, height, GL_COLOR_BUFFER_BIT,
                            GL_NEAREST);
    m_gl->glBindFramebuffer(GL_FRAMEBUFFER, GLuint(target));
    m_gl->glViewport(0, 0, width, height);
    if (options.overlays || options.groundGrid) {
        const SceneDepth depth {m_reduced.depth, reduced.width(), reduced.height()};
        ok = m_overlays.run(overlayFrame(scene, width, height, options, depth)) && ok;
        m_gl->glViewport(0, 0, width, height);
    }
    return ok;
}

bool GlRenderer::ensureReducedTarget(const QSize &size)
{
    if (m_reduced.colour && m_reduced.colour->size() == size)
        return true;
    releaseReducedTarget();
    m_reduced.colour = std::make_unique<QOpenGLFramebufferObject>(
        size, QOpenGLFramebufferObject::NoAttachment, GL_TEXTURE_2D, GL_RGBA8);
    if (!m_reduced.colour->isValid()) {
        releaseReducedTarget();
        return false;
    }
    m_gl->glGenTextures(1, &m_reduced.depth);
    m_gl->glBindTexture(GL_TEXTURE_2D, m_reduced.depth);
    m_gl->glTexImage2D(GL_TEXTURE_2D, 0, GL_DEPTH_COMPONENT24, size.width(), size.height(), 0,
                       GL_DEPTH_COMPONENT, GL_UNSIGNED_INT, nullptr);
    m_gl->glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    m_gl->glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    m_gl->glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    m_gl->glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    m_gl->glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_COMPARE_MODE, GL_NONE);
    m_gl->glBindTexture(GL_TEXTURE_2D, 0);
    m_reduced.colour->bind();
    m_gl->glFramebufferTexture2D(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_TEXTURE_2D, m_reduced.depth, 0);
    const bool complete = m_gl->glCheckFramebufferStatus(GL_FRAMEBUFFER) == GL_FRAMEBUFFER_COMPLETE;
    m_reduced.colour->release();
    if (!complete)
        releaseReducedTarget();
    return complete;
}

void GlRenderer::releaseReducedTarget()
{
    m_reduced.colour.reset();
    if (m_reduced.depth && m_gl)
        m_gl->glDeleteTextures(1, &m_reduced.depth);
    m_reduced.depth = 0;
}

bool GlRenderer::drawFrame(const core::Scene &scene, int width, int height, const RenderOptions &options,
                           const Accumulation &accumulation)
{
    m_cache.beginFrame();
    m_lastSceneSize = QSize(width, height);
    m_gl->glViewport(0, 0, width, height);
    m_gl->glDisable(GL_SCISSOR_TEST);
    const glm::vec3 bg = accumulation.active ? glm::vec3(0.0f) : encodedBackground(scene);
    m_gl->glClearColor(bg.r, bg.g, bg.b, 0.0f);
    m_gl->glClearDepth(1.0);
    m_gl->glDepthMask(GL_TRUE);
    m_gl->glDisable(GL_BLEND);
    m_gl->glDisable(GL_FRAMEBUFFER_SRGB);  // encoding is the shader's job (ENCODE_SRGB)
    m_gl->glDisable(GL_CULL_FACE);         // two-sided lighting: culled per object by the scene pass
    m_scene.resetCounters();
    m_gl->glEnable(GL_DEPTH_TEST);
    m_gl->glDepthFunc(GL_LESS);
    // An accumulation pass after the first adds to the colour so far (ui::Accumulator).
    m_gl->glClear(accumulation.active && accumulation.sample > 0 ? GL_DEPTH_BUFFER_BIT
                                                                 : GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);

    const Frame frame {scene,
                       width,
                       height,
                       options,
                       viewRects(options.layout, width, height, options.termView),
                       accumulation,
                       SceneDepth {}};
    bool ok = true;
    for (FramePass *pass : m_passes)
        ok = pass->run(frame) && ok;
    m_gl->glViewport(0, 0, width, height);
    return ok;
}

bool GlRenderer::renderProgressive(const core::Scene &scene, int width, int height,
                                   const RenderOptions &options)
{
    // The passes of renderToImage's accumulation, a few per frame, uniforms only (no baked
    // compile stalls a frame).
    RenderOptions passOptions = options;
    passOptions.overlays = false;
    passOptions.softShadows = RenderOptions::SoftShadows::Accumulated;
    passOptions.bake = RenderOptions::Bake::Off;
    const auto pass = [&](const Accumulation &accumulation) {
        return drawFrame(scene, width, height, passOptions, accumulation);
    };
    // Until the passes are all in, the drag's picture: PCSS in one pass, a baked program if
    // one is ready (no compile for a preview).
    RenderOptions previewOptions = options;
    previewOptions.overlays = false;
    previewOptions.softShadows = RenderOptions::SoftShadows::Pcss;
    if (previewOptions.bake != RenderOptions::Bake::Off)
        previewOptions.bake = RenderOptions::Bake::IfReady;
    const auto preview = [&] { return drawFrame(scene, width, height, previewOptions, {}); };
    if (!m_accumulator.addProgressivePasses(scene, width, height, options, pass, preview))
        return false;
    if (!m_accumulator.drawProgressive(scene, width, height))
        return false;
    if (options.overlays || options.groundGrid)
        m_accumulator.copyDepth(width, height);  // the grid and the cones hide behind the objects
    const bool ok = m_overlays.run(overlayFrame(scene, width, height, options));
    m_gl->glViewport(0, 0, width, height);
    return ok;
}

bool GlRenderer::ensureFramebuffers(int width, int height, int samples)
{
    GLint maxSamples = 0;
    m_gl->glGetIntegerv(GL_MAX_SAMPLES, &maxSamples);
    samples = samples > 1 ? std::min(samples, int(maxSamples)) : 0;
    const QSize size(width, height);
    if (m_targets.render && m_targets.render->size() == size && m_targets.samples == samples)
        return true;
    m_targets.render.reset();
    m_targets.resolve.reset();
    QOpenGLFramebufferObjectFormat format;
    format.setAttachment(QOpenGLFramebufferObject::Depth);
    format.setInternalTextureFormat(kFloatFormat);
    format.setSamples(samples);
    m_targets.render = std::make_unique<QOpenGLFramebufferObject>(size, format);
    if (!m_targets.render->isValid()) {
        m_targets.render.reset();
        m_cache.setError(QStringLiteral("cannot make a %1x%2 float framebuffer with %3 samples")
                             .arg(width)
                             .arg(height)
                             .arg(samples));
        return false;
    }
    if (samples > 1) {
        QOpenGLFramebufferObjectFormat resolveFormat;
        resolveFormat.setAttachment(QOpenGLFramebufferObject::NoAttachment);
        resolveFormat.setInternalTextureFormat(kFloatFormat);
        m_targets.resolve = std::make_unique<QOpenGLFramebufferObject>(size, resolveFormat);
        if (!m_targets.resolve->isValid()) {
            m_targets.render.reset();
            m_targets.resolve.reset();
            m_cache.setError(
                QStringLiteral("cannot make a %1x%2 float resolve framebuffer").arg(width).arg(height));
            return false;
        }
    }
    m_targets.samples = samples;
    return true;
}

core::Image GlRenderer::renderToImage(const core::Scene &scene, int width, int height, int samples,
                                      const RenderOptions &options, ImageValues values)
{
    if (!m_initialized) {
        m_cache.setError(QStringLiteral("renderer not initialized"));
        return {};
    }
    if (values == ImageValues::Linear && options.overlays) {
        m_cache.setError(QStringLiteral("linear image values are of the scene alone: overlays must be off"));
        return {};
    }
    GLint maxSize = 0;
    m_gl->glGetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &maxSize);
    if (width <= 0 || height <= 0 || width > maxSize || height > maxSize) {
        m_cache.setError(
            QStringLiteral("image size %1x%2 outside 1..%3").arg(width).arg(height).arg(maxSize));
        return {};
    }
    GLint previousFbo = 0;
    std::array<GLint, 4> previousViewport {};
    m_gl->glGetIntegerv(GL_FRAMEBUFFER_BINDING, &previousFbo);
    m_gl->glGetIntegerv(GL_VIEWPORT, previousViewport.data());
    const auto restore = [&] {
        m_gl->glBindFramebuffer(GL_FRAMEBUFFER, GLuint(previousFbo));
        m_gl->glViewport(previousViewport[0], previousViewport[1], previousViewport[2], previousViewport[3]);
    };

    if (!ensureFramebuffers(width, height, samples)) {
        restore();
        return {};
    }
    m_targets.render->bind();
    // Finite lights, converged: the picture from `shadowSamples` points of each such light,
    // averaged in linear light before the clamp (V enters the sum linearly, so the mean of
    // the passes is the picture with the mean V), then clamped and encoded below.
    const bool softShadows =
        core::variantKeyFor(scene, core::TermView::Combined, &m_cache.objectMeshes()).softShadows;
    const bool accumulate = options.softShadows == RenderOptions::SoftShadows::Accumulated &&
                            !options.overlays && options.shadowSamples > 1 && softShadows;
    // CONTRACT §3, multisampling (or linear values asked for): the samples' linear colours are
    // averaged before the clamp and the encoding, as one accumulation pass of weight 1 (linear
    // colour, coverage in alpha) resolved below. A single pass stands for the whole of each
    // finite light (Accumulation::overLightPoints): the one-pass picture, in linear light.
    const bool linearSamples =
        !accumulate && !options.overlays && (m_targets.resolve || values == ImageValues::Linear);
    bool ok = true;
    m_accumulator.setLastPasses(1);
    if (accumulate || linearSamples) {
        const int passes = accumulate ? std::min(options.shadowSamples, 4096) : 1;
        int done = 0;
        ok = m_accumulator.accumulate(passes, [&](const Accumulation &a) {
            const bool drawn = drawFrame(scene, width, height, options, a);
            if (m_exportProgress) {
                m_exportProgress(++done, passes);
                m_targets.render->bind();  // the callback may have let Qt bind its own
            }
            return drawn;
        });
    } else {
        RenderOptions full = options;
        full.sceneDivisor = 1;  // an export is always at its full resolution
        ok = render(scene, width, height, full);
    }
    QOpenGLFramebufferObject *source = m_targets.render.get();
    if (ok && m_targets.resolve) {
        QOpenGLFramebufferObject::blitFramebuffer(m_targets.resolve.get(), m_targets.render.get(),
                                                  GL_COLOR_BUFFER_BIT, GL_NEAREST);
        source = m_targets.resolve.get();
    }
    core::Image image;
    if (ok) {
        source->bind();
        std::vector<float> rows(size_t(width) * size_t(height) * 4);
        m_gl->glPixelStorei(GL_PACK_ALIGNMENT, 4);
        m_gl->glReadPixels(0, 0, width, height, GL_RGBA, GL_FLOAT, rows.data());
        image = core::Image(width, height);
        const size_t rowFloats = size_t(width) * 4;
        for (int j = 0; j < height; ++j)  // GL's row 0 is the bottom
            std::copy_n(rows.data() + size_t(height - 1 - j) * rowFloats, rowFloats,
                        image.rgba.data() + size_t(j) * rowFloats);
        if (accumulate || linearSamples)
            Accumulator::resolveImage(image, scene, values == ImageValues::Linear);
    }
    restore();
    return image;
}

void GlRenderer::releaseResources()
{
    if (!m_initialized)
        return;
    m_targets.render.reset();
    m_targets.resolve.reset();
    m_targets.samples = 0;
    releaseReducedTarget();
    m_accumulator.release();
    for (FramePass *pass : m_passes)
        pass->release();
    m_cache.release();
    m_initialized = false;
    m_gl = nullptr;
}

}  // namespace ui
