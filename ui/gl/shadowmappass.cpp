#include "ui/gl/shadowmappass.h"

#include "core/model/shadowcasters.h"

#include <glm/gtc/type_ptr.hpp>

#include <algorithm>
#include <array>
#include <cmath>

namespace ui {

namespace {

/// κ of shadows.glsl's shadowSubLight: an accumulated pass of N filters over the penumbra of
/// a part of size κ/√N of its light (a part of area 1/N has κ = 1; wider smooths the mean of
/// the passes further, docs/shadows.md has the figures).
constexpr double kShadowSubLightScale = 1.5;

bool castsShadows(const core::Light &l)
{
    return l.enabled && l.shadows && core::usesField(l.type, core::kFieldShadows);
}

}  // namespace

void ShadowMapPass::releaseMaps()
{
    if (QOpenGLFunctions_3_3_Core *gl = m_cache.gl()) {
        if (m_texture)
            gl->glDeleteTextures(1, &m_texture);
        if (m_rawSampler)
            gl->glDeleteSamplers(1, &m_rawSampler);
        if (m_fbo)
            gl->glDeleteFramebuffers(1, &m_fbo);
    }
    m_texture = m_rawSampler = m_fbo = 0;
    m_textureSize = m_textureLayers = 0;
    m_signatures.clear();
    m_plans.clear();
    m_anyMap = m_anySoftMap = false;
}

void ShadowMapPass::release()
{
    releaseMaps();
}

int ShadowMapPass::plan(const Frame &frame, int size)
{
    const core::Scene &scene = frame.scene;
    const core::MeshList &meshes = m_cache.objectMeshes();
    // Receivers in view, and every object's bounding sphere.
    const size_t n = scene.objects.size();
    std::vector<core::BoundingSphere> spheres(n);
    std::vector<bool> inView(n, false);
    const double aspect = double(frame.width) / double(std::max(frame.height, 1));
    for (size_t i = 0; i < n; ++i) {
        const auto b = core::worldBoundingSphere(scene.objects[i], core::meshAt(meshes, i));
        if (!b)
            continue;
        spheres[i] = *b;
        inView[i] = core::sphereInView(scene.camera, aspect, *b);
    }
    const Accumulation &acc = frame.accumulation;
    int layers = 0;
    for (size_t li = 0; li < scene.lights.size(); ++li) {
        const core::Light &light = scene.lights[li];
        if (!castsShadows(light)) {
            m_signatures[li].reset();
            continue;
        }
        const std::vector<int> casters = core::shadowCasters(scene, light, &meshes, &inView);
        const bool soft = core::hasSoftShadows(light);
        const int sample = soft && acc.overLightPoints() ? acc.sample : -1;
        const int count = soft && acc.overLightPoints() ? acc.count : 0;
        core::ShadowMapPlan plan = core::planShadowMap(light, casters, spheres, size, sample, count);
        if (plan.kind == core::ShadowMapKind::None || layers + int(plan.layers.size()) > kMaxShadowLayers) {
            if (plan.kind != core::ShadowMapKind::None)
                m_cache.setError(QStringLiteral("more than %1 shadow-map layers: light %2 drawn unshadowed")
                                     .arg(kMaxShadowLayers)
                                     .arg(li));
            m_signatures[li].reset();
            continue;
        }
        plan.firstLayer = layers;
        layers += int(plan.layers.size());
        m_plans[li] = std::move(plan);
    }
    return layers;
}

bool ShadowMapPass::ensureTexture(const core::Scene &scene, int size, int layers)
{
    if (m_fbo && m_textureSize == size && m_textureLayers >= layers)
        return true;
    QOpenGLFunctions_3_3_Core *gl = m_cache.gl();
    GLint previousFbo = 0;
    gl->glGetIntegerv(GL_FRAMEBUFFER_BINDING, &previousFbo);
    // New storage: every map is drawn again (the cache goes), the plans stay.
    std::vector<core::ShadowMapPlan> plans = std::move(m_plans);
    releaseMaps();
    m_plans = std::move(plans);
    m_signatures.resize(scene.lights.size());
    gl->glGenTextures(1, &m_texture);
    // A depth texture: the scene pass's compares are the hardware's (GL_LINEAR: the bilinear
    // weights of 2 × 2 compares in one fetch); the raw sampler reads the values.
    gl->glBindTexture(GL_TEXTURE_2D_ARRAY, m_texture);
    gl->glTexImage3D(GL_TEXTURE_2D_ARRAY, 0, GL_DEPTH_COMPONENT32F, size, size, layers, 0, GL_DEPTH_COMPONENT,
                     GL_FLOAT, nullptr);
    gl->glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    gl->glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    gl->glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_MAX_LEVEL, 0);
    gl->glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    gl->glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    gl->glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_COMPARE_MODE, GL_COMPARE_REF_TO_TEXTURE);
    gl->glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_COMPARE_FUNC, GL_LEQUAL);
    gl->glBindTexture(GL_TEXTURE_2D_ARRAY, 0);
    gl->glGenSamplers(1, &m_rawSampler);
    gl->glSamplerParameteri(m_rawSampler, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    gl->glSamplerParameteri(m_rawSampler, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    gl->glSamplerParameteri(m_rawSampler, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    gl->glSamplerParameteri(m_rawSampler, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    gl->glSamplerParameteri(m_rawSampler, GL_TEXTURE_COMPARE_MODE, GL_NONE);
    gl->glGenFramebuffers(1, &m_fbo);
    gl->glBindFramebuffer(GL_FRAMEBUFFER, m_fbo);
    gl->glFramebufferTextureLayer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, m_texture, 0, 0);
    gl->glDrawBuffer(GL_NONE);
    gl->glReadBuffer(GL_NONE);
    const GLenum status = gl->glCheckFramebufferStatus(GL_FRAMEBUFFER);
    gl->glBindFramebuffer(GL_FRAMEBUFFER, GLuint(previousFbo));
    if (status != GL_FRAMEBUFFER_COMPLETE) {
        m_cache.setError(QStringLiteral("cannot make a %1x%1 shadow-map array of %2 layers").arg(size).arg(layers));
        releaseMaps();
        m_plans.assign(scene.lights.size(), core::ShadowMapPlan {});
        return false;
    }
    m_textureSize = size;
    m_textureLayers = layers;
    return true;
}

bool ShadowMapPass::run(const Frame &frame)
{
    const core::Scene &scene = frame.scene;
    m_anyMap = m_anySoftMap = false;
    m_plans.assign(scene.lights.size(), core::ShadowMapPlan {});
    m_signatures.resize(scene.lights.size());
    if (!std::any_of(scene.lights.begin(), scene.lights.end(), castsShadows) || scene.objects.empty())
        return true;
    const int size = std::clamp(frame.options.shadowMapSize, 16, 8192);
    const int layers = plan(frame, size);
    if (layers == 0)
        return true;
    QOpenGLFunctions_3_3_Core *gl = m_cache.gl();
    GLint previousFbo = 0;
    std::array<GLint, 4> previousViewport {};
    gl->glGetIntegerv(GL_FRAMEBUFFER_BINDING, &previousFbo);
    gl->glGetIntegerv(GL_VIEWPORT, previousViewport.data());
    if (!ensureTexture(scene, size, layers))
        return false;
    ProgramEntry *entry = m_cache.helperProgram("shadow:metric", "shadowmetric.vert", "shadowmetric.frag", "shadow", true);
    if (!entry)
        return false;
    bool bound = false;
    for (size_t li = 0; li < scene.lights.size(); ++li) {
        if (m_plans[li].kind == core::ShadowMapKind::None)
            continue;
        m_anyMap = true;
        m_anySoftMap = m_anySoftMap || m_plans[li].size > 0.0;
        renderLight(frame, li, size, *entry, bound);
    }
    if (bound) {
        gl->glDisable(GL_CULL_FACE);
        gl->glFrontFace(GL_CCW);
        gl->glCullFace(GL_BACK);
        gl->glBindVertexArray(0);
        gl->glUseProgram(0);
        gl->glBindFramebuffer(GL_FRAMEBUFFER, GLuint(previousFbo));
        gl->glViewport(previousViewport[0], previousViewport[1], previousViewport[2], previousViewport[3]);
    }
    return true;
}

void ShadowMapPass::renderLight(const Frame &frame, size_t li, int size, ProgramEntry &entry, bool &bound)
{
    const core::Scene &scene = frame.scene;
    const core::ShadowMapPlan &plan = m_plans[li];
    // What the layers would be drawn from; equal to the last drawing: nothing to do.
    Signature sig;
    sig.light = scene.lights[li];
    sig.light.name.clear();
    sig.light.intensity = core::Color(0.0);  // V does not depend on these
    for (int c : plan.casters) {
        core::Object o = scene.objects[size_t(c)];
        o.name.clear();
        o.material = {};
        o.materialRef.clear();
        sig.casters.emplace_back(c, std::move(o));
    }
    const bool soft = plan.size > 0.0;
    sig.sample = soft && frame.accumulation.overLightPoints() ? frame.accumulation.sample : -1;
    sig.count = soft && frame.accumulation.overLightPoints() ? frame.accumulation.count : 0;
    sig.size = size;
    sig.firstLayer = plan.firstLayer;
    sig.meshGeneration = m_cache.meshGeneration();
    if (m_signatures[li] && *m_signatures[li] == sig)
        return;
    QOpenGLFunctions_3_3_Core *gl = m_cache.gl();
    if (!bound) {
        gl->glBindFramebuffer(GL_FRAMEBUFFER, m_fbo);
        gl->glViewport(0, 0, size, size);
        gl->glDisable(GL_BLEND);
        gl->glDisable(GL_SCISSOR_TEST);
        gl->glDisable(GL_CULL_FACE);  // both faces: the nearest surface, whichever side
        gl->glEnable(GL_DEPTH_TEST);
        gl->glDepthFunc(GL_LESS);
        gl->glDepthMask(GL_TRUE);
        gl->glUseProgram(entry.id);
        bound = true;
    }
    const glm::vec3 origin(plan.origin);
    const GLint ortho = plan.kind == core::ShadowMapKind::Ortho ? 1 : 0;
    const GLfloat depthMap[2] = {GLfloat(plan.depthOffset), GLfloat(1.0 / plan.depthRange)};
    m_cache.setUniform(entry, "origin", UniformKind::Vec3, glm::value_ptr(origin));
    m_cache.setUniform(entry, "ortho", UniformKind::Int, &ortho);
    m_cache.setUniform(entry, "depthMap", UniformKind::Vec2, depthMap);
    for (size_t layer = 0; layer < plan.layers.size(); ++layer) {
        gl->glFramebufferTextureLayer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, m_texture, 0,
                                      GLint(plan.firstLayer + int(layer)));
        gl->glClear(GL_DEPTH_BUFFER_BIT);  // 1: no caster
        const glm::mat4 layerMatrix(plan.layers[layer]);
        m_cache.setUniform(entry, "layerMatrix", UniformKind::Mat4, glm::value_ptr(layerMatrix));
        for (int c : plan.casters) {
            const core::Object &o = scene.objects[size_t(c)];
            const GpuMesh *mesh = m_cache.meshFor(size_t(c), o);
            if (!mesh)
                continue;
            const glm::dmat4 model = core::modelMatrix(o.transform);
            const glm::mat4 modelF(model);
            m_cache.setUniform(entry, "modelMatrix", UniformKind::Mat4, glm::value_ptr(modelF));
            // A closed convex builtin (sphere, cube) by its faces turned away from the light
            // only: they lie behind its lit side along every ray from the light, so it never
            // hides that side from itself, and its outline (its shadow) is the same.
            const double det = glm::determinant(glm::dmat3(model));
            const bool backOnly =
                core::isClosedConvexBuiltin(o) && mesh->cullable && std::isfinite(det) && det != 0.0;
            if (backOnly) {
                gl->glEnable(GL_CULL_FACE);
                gl->glFrontFace(mesh->outward == (det > 0.0) ? GL_CCW : GL_CW);
                gl->glCullFace(GL_FRONT);
            } else {
                gl->glDisable(GL_CULL_FACE);
            }
            gl->glBindVertexArray(mesh->vao);
            gl->glDrawElements(GL_TRIANGLES, mesh->indexCount, GL_UNSIGNED_INT, nullptr);
        }
        ++m_cache.counters().shadowMapRenders;
    }
    m_signatures[li] = std::move(sig);
}

core::ReceiverFootprint ShadowMapPass::footprint(const core::Scene &scene, size_t objectIndex,
                                                 const glm::dmat4 &model, const glm::dvec3 &lo,
                                                 const glm::dvec3 &hi, const glm::dmat4 &viewProjection,
                                                 const core::WindowRect &view) const
{
    return core::receiverFootprint(m_plans, scene, &m_cache.objectMeshes(), objectIndex, model, lo, hi,
                                   viewProjection, view);
}

void ShadowMapPass::bind(ProgramEntry &entry, const core::Scene &scene, int slotCount,
                         const Accumulation &accumulation) const
{
    // Per light in the GPU's order (core::gpuLights: grouped by type in table order, scene
    // order within a type, enabled only).
    std::vector<GLfloat> a(size_t(std::max(slotCount, 1)) * 4, 0.0f), b(a.size(), 0.0f),
        c(size_t(std::max(slotCount, 1)) * 2, 0.0f);
    int g = 0;
    for (const core::LightTypeInfo &info : core::lightTypes())
        for (size_t li = 0; li < scene.lights.size(); ++li) {
            const core::Light &light = scene.lights[li];
            if (!light.enabled || light.type != info.type)
                continue;
            if (g >= slotCount)
                break;
            if (li < m_plans.size() && m_plans[li].kind != core::ShadowMapKind::None) {
                const core::ShadowMapPlan &plan = m_plans[li];
                GLfloat *pa = &a[size_t(g) * 4];
                GLfloat *pb = &b[size_t(g) * 4];
                pa[0] = GLfloat(int(plan.kind));
                pa[1] = GLfloat(plan.firstLayer);
                pa[2] = GLfloat(plan.texel);
                pa[3] = GLfloat(plan.size);
                pb[0] = GLfloat(plan.origin.x);
                pb[1] = GLfloat(plan.origin.y);
                pb[2] = GLfloat(plan.origin.z);
                pb[3] = GLfloat(plan.nearMetric);
                c[size_t(g) * 2] = GLfloat(plan.depthOffset);
                c[size_t(g) * 2 + 1] = GLfloat(1.0 / plan.depthRange);
            }
            ++g;
        }
    std::vector<GLfloat> matrices(size_t(kMaxShadowLayers) * 16, 0.0f);
    for (const core::ShadowMapPlan &plan : m_plans)
        for (size_t layer = 0; layer < plan.layers.size(); ++layer) {
            const glm::mat4 m(plan.layers[layer]);
            std::copy_n(glm::value_ptr(m), 16, matrices.data() + size_t(plan.firstLayer + int(layer)) * 16);
        }
    m_cache.setUniform(entry, "shadowParamA", UniformKind::Vec4, a.data(), slotCount);
    m_cache.setUniform(entry, "shadowParamB", UniformKind::Vec4, b.data(), slotCount);
    m_cache.setUniform(entry, "shadowParamC", UniformKind::Vec2, c.data(), slotCount);
    m_cache.setUniform(entry, "shadowMatrix", UniformKind::Mat4, matrices.data(), kMaxShadowLayers);
    // An accumulated pass stands for 1/N of the light: it filters over the penumbra of a part of
    // size κ/√N of it (shadows.glsl; κ = 1.5, the figures in docs/shadows.md).
    const GLfloat subLight = accumulation.overLightPoints()
                                 ? GLfloat(kShadowSubLightScale / std::sqrt(double(accumulation.count)))
                                 : 0.0f;
    m_cache.setUniform(entry, "shadowSubLight", UniformKind::Float, &subLight);
    const GLint units[2] = {kShadowTextureUnit, kShadowRawUnit};
    m_cache.setUniform(entry, "shadowMaps", UniformKind::Int, &units[0]);
    m_cache.setUniform(entry, "shadowDepths", UniformKind::Int, &units[1]);
    // One texture on two units: compared (its own state) and raw (the sampler object's).
    QOpenGLFunctions_3_3_Core *gl = m_cache.gl();
    gl->glActiveTexture(GL_TEXTURE0 + kShadowTextureUnit);
    gl->glBindTexture(GL_TEXTURE_2D_ARRAY, m_texture);
    gl->glActiveTexture(GL_TEXTURE0 + kShadowRawUnit);
    gl->glBindTexture(GL_TEXTURE_2D_ARRAY, m_texture);
    gl->glBindSampler(GLuint(kShadowRawUnit), m_rawSampler);
    gl->glActiveTexture(GL_TEXTURE0);
}

void ShadowMapPass::unbind() const
{
    if (m_rawSampler)
        m_cache.gl()->glBindSampler(GLuint(kShadowRawUnit), 0);
}

}  // namespace ui
