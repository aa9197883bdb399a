#include "ui/gl/scenepass.h"

#include "core/model/bakedconstants.h"
#include "core/model/lighttypes.h"
#include "core/model/phongshading.h"
#include "core/model/shadowcasters.h"
#include "core/model/texturelookup.h"

#include <glm/gtc/type_ptr.hpp>

#include <algorithm>
#include <cmath>
#include <set>
#include <string>
#include <tuple>

namespace ui {

namespace {

/// The normal matrix divided by its largest |entry| (in double, before rounding to float): the
/// fragment stage only wants n's direction, and at a largest entry of 1 a unit normal keeps a
/// length in [1/ratio of the scale's components, √3], so its square neither overflows nor
/// underflows float (docs/numerics.md, "Plain normalize of l, v and n"). A matrix with no finite
/// positive largest entry (a zero scale) is passed on as it is.
glm::dmat3 directionNormalMatrix(const glm::dmat4 &model)
{
    const glm::dmat3 nm = core::normalMatrix(model);
    double big = 0.0;
    for (int c = 0; c < 3; ++c)
        for (int r = 0; r < 3; ++r)
            big = std::max(big, std::abs(nm[c][r]));
    return big > 0.0 && std::isfinite(big) ? nm * (1.0 / big) : nm;
}

/// Deletes a per-object index buffer when the object is drawn (llvmpipe reads the indices at
/// the draw call; a driver that reads them later keeps the storage alive until then).
struct ListBufferGuard
{
    QOpenGLFunctions_3_3_Core *gl;
    unsigned id;
    ~ListBufferGuard()
    {
        if (id)
            gl->glDeleteBuffers(1, &id);
    }
};

}  // namespace

/// What every object of one drawObjects call shares.
struct ScenePass::View
{
    View(const Frame &f, const core::Scene &s, int vx, int vy, int vw, int vh, core::TermView t)
        : frame(f), scene(s), x(vx), y(vy), width(vw), height(vh), termView(t)
    {
    }
    const Frame &frame;
    const core::Scene &scene;
    int x, y, width, height;
    core::TermView termView;
    core::VariantKey sceneKey, plainKey;
    const core::VariantKey *programKey = nullptr;
    bool uber = false;
    RenderOptions::Bake bake = RenderOptions::Bake::Off;
    core::GpuLights gpu;
    std::string bakedLights, bakedEye;
    std::vector<std::string> bakedMaterials;  // per object, empty beyond kMaxBakedMaterials
    core::ObjectView objectView;              // model set per object
    glm::vec3 eye {0.0f};
    bool splitShadows = false;
    core::WindowRect wholeView;
};

/// One object of a view.
struct ScenePass::ObjectDraw
{
    const core::Object &o;
    const GpuMesh *mesh;
    core::MaterialT<float> m;
    glm::vec3 ambient;
    std::string baked;
    std::vector<std::string> bakedFallbacks;  // ResourceCache::sceneProgram's
    glm::mat4 modelF, mvp;
    glm::mat3 normalF;
    core::ObjectDrawPlan plan;
    ProgramEntry *entry = nullptr;
};

bool ScenePass::run(const Frame &frame)
{
    QOpenGLFunctions_3_3_Core *gl = m_cache.gl();
    bool ok = true;
    // An accumulation pass adds its colour to the passes before it (GL_ONE, GL_ONE), so each
    // pixel must receive the nearest surface only: with blending, a wall drawn before the box
    // in front of it would be added too. A depth-only pass first (the same programs, so the
    // same depths), then the colour with GL_LEQUAL and the depth buffer kept.
    if (frame.accumulation.active) {
        const Counters counters = m_counters;
        gl->glColorMask(GL_FALSE, GL_FALSE, GL_FALSE, GL_FALSE);
        ok = drawScene(frame) && ok;
        gl->glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
        m_counters = counters;
        gl->glEnable(GL_BLEND);
        gl->glBlendFunc(GL_ONE, GL_ONE);
        gl->glDepthFunc(GL_LEQUAL);
        gl->glDepthMask(GL_FALSE);
    }
    ok = drawScene(frame) && ok;
    gl->glDisable(GL_BLEND);
    gl->glDepthFunc(GL_LESS);
    gl->glDepthMask(GL_TRUE);
    return ok;
}

/// One view per ViewRect, or Compare's two halves.
bool ScenePass::drawScene(const Frame &frame)
{
    const core::Scene &scene = frame.scene;
    const RenderOptions &options = frame.options;
    const int width = frame.width, height = frame.height;
    QOpenGLFunctions_3_3_Core *gl = m_cache.gl();
    bool ok = true;
    if (options.layout == ViewLayout::Compare) {
        const int split = compareSplitX(options, width);
        core::Scene b = scene;
        if (options.compareObject >= 0 && size_t(options.compareObject) < b.objects.size())
            b.objects[size_t(options.compareObject)].material = options.compareMaterial;
        gl->glEnable(GL_SCISSOR_TEST);
        m_scissor = Scissor {0, 0, split, height};
        gl->glScissor(0, 0, split, height);
        ok = drawObjects(frame, scene, 0, 0, width, height, options.termView);
        m_scissor = Scissor {split, 0, width - split, height};
        gl->glScissor(split, 0, width - split, height);
        ok = drawObjects(frame, b, 0, 0, width, height, options.termView) && ok;
        m_scissor.reset();
        gl->glDisable(GL_SCISSOR_TEST);
    } else {
        for (const ViewRect &r : frame.rects)
            ok = drawObjects(frame, scene, r.x, frame.glY(r), r.width, r.height, r.termView) && ok;
    }
    return ok;
}

/// The view's key (after the shadow pass's test), programs' baked constants and matrices;
/// false when a forced uber key has too few slots.
bool ScenePass::prepareView(View &v)
{
    const RenderOptions &options = v.frame.options;
    const core::Scene &scene = v.scene;
    const core::MeshList &meshes = m_cache.objectMeshes();
    v.sceneKey = core::variantKeyFor(scene, v.termView, &meshes, options.selectedLight);
    // The shadow pass knows which receivers are in view: no map, no shadow code.
    v.sceneKey.shadows = v.sceneKey.shadows && m_shadows.anyMap();
    v.sceneKey.softShadows = v.sceneKey.shadows && v.sceneKey.softShadows && m_shadows.anySoftMap();
    m_lastSceneKey = v.sceneKey;
    const std::optional<core::VariantKey> &forcedKey = options.forcedKey;
    v.uber = forcedKey && isUberKey(*forcedKey);
    if (v.uber) {
        const core::VariantKey &k = *forcedKey;
        bool fits = true;
        for (size_t t = 0; t < core::kLightTypeCount; ++t)
            fits = fits && v.sceneKey.lightCounts[t] <= k.lightCounts[t];
        if (!fits) {
            m_cache.setError(QStringLiteral("the uber shader %1 has fewer light slots than the scene (%2)")
                                 .arg(QString::fromStdString(k.name()), QString::fromStdString(v.sceneKey.name())));
            return false;
        }
    }
    v.programKey = forcedKey ? &*forcedKey : &v.sceneKey;
    // Baked constants (RenderOptions::bake): the lights once per frame, the material per object
    // while the scene has at most kMaxBakedMaterials distinct ones. UBER never bakes: it is the
    // comparison of one program for every scene.
    v.bake = v.uber ? RenderOptions::Bake::Off : options.bake;
    v.gpu = core::gpuLights(scene);
    if (v.bake != RenderOptions::Bake::Off) {
        v.bakedLights = core::glslBakedLights(v.gpu);
        v.bakedEye = core::glslBakedEye(glm::vec3(scene.camera.eye));
        for (const core::Object &o : scene.objects) {
            const core::MaterialT<float> m = core::toEval<float>(o.material);
            v.bakedMaterials.push_back(core::glslBakedMaterial(m, core::ambientTerm(m, v.gpu)));
        }
        if (int(std::set<std::string>(v.bakedMaterials.begin(), v.bakedMaterials.end()).size()) > ResourceCache::kMaxBakedMaterials)
            v.bakedMaterials.clear();
    }
    const core::ClipPlanes planes = core::clipPlanes(scene, meshes);
    core::ObjectView &ov = v.objectView;
    ov.view = core::viewMatrix(scene.camera);
    ov.viewProjection =
        core::projectionMatrix(scene.camera, double(v.width) / double(v.height), planes.zNear, planes.zFar) * ov.view;
    ov.zNear = planes.zNear;
    ov.eye = scene.camera.eye;
    ov.viewport = {v.x, v.y, v.x + v.width, v.y + v.height};
    ov.cullHidden = options.cullHidden;
    ov.skipFacingAway = options.skipFacingAway;
    ov.sideByWinding = options.sideByWinding && v.programKey->interpolation == core::Interpolation::Phong &&
                       v.termView != core::TermView::Visibility;
    v.eye = glm::vec3(scene.camera.eye);
    // Shadow code only where a lookup can find a caster: a receiver's pixels outside every
    // map's frustum (core::shadowFootprint) are drawn with the same variant without shadows,
    // whose V = 1 is what the lookup would give there (drawSplit).
    v.plainKey = v.sceneKey;
    v.plainKey.shadows = v.plainKey.softShadows = false;
    v.splitShadows = !forcedKey && v.sceneKey.shadows;
    v.wholeView = {v.x, v.y, v.x + v.width, v.y + v.height};
    return true;
}

bool ScenePass::drawObjects(const Frame &frame, const core::Scene &scene, int x, int y, int width, int height,
                            core::TermView termView)
{
    if (scene.objects.empty() || width <= 0 || height <= 0)
        return true;
    QOpenGLFunctions_3_3_Core *gl = m_cache.gl();
    gl->glViewport(x, y, width, height);
    gl->glEnable(GL_DEPTH_TEST);
    View view(frame, scene, x, y, width, height, termView);
    if (!prepareView(view))
        return false;
    m_boundProgram = nullptr;
    m_shadowedPixels = 0;
    m_selfOnlyDraws = 0;
    for (size_t i = 0; i < scene.objects.size(); ++i)
        if (!drawObject(view, i))
            return false;
    gl->glBindVertexArray(0);
    gl->glDisable(GL_CULL_FACE);
    gl->glFrontFace(GL_CCW);
    gl->glUseProgram(0);
    m_shadows.unbind();
    m_boundProgram = nullptr;
    return true;
}

bool ScenePass::drawObject(View &v, size_t i)
{
    const core::Object &o = v.scene.objects[i];
    const GpuMesh *mesh = m_cache.meshFor(i, o);
    if (!mesh)
        return true;
    const core::MaterialT<float> m = core::toEval<float>(o.material);
    // The eye last: the program without it draws while the camera moves; the one with the
    // lights alone while a material changes (an α drag), where the others are not ready.
    std::string withMaterial = v.bakedLights + (v.bakedMaterials.empty() ? std::string() : v.bakedMaterials[i]);
    std::string baked = withMaterial.empty() ? std::string() : withMaterial + v.bakedEye;
    std::vector<std::string> bakedFallbacks;
    if (!withMaterial.empty())
        bakedFallbacks.push_back(withMaterial);
    if (!v.bakedLights.empty() && !v.bakedMaterials.empty())
        bakedFallbacks.push_back(v.bakedLights);
    const glm::dmat4 model = core::modelMatrix(o.transform);
    core::WindowRect footprint = v.wholeView;
    bool needsSelf = false;  // outside the footprint: its own soft terminator
    if (v.splitShadows) {
        const core::ReceiverFootprint f = m_shadows.footprint(v.scene, i, model, mesh->lo, mesh->hi,
                                                               v.objectView.viewProjection, v.wholeView);
        footprint = f.box;
        needsSelf = f.needsSelf;
    }
    m_shadowedPixels +=
        footprint.empty() ? 0 : (long long)(footprint.x1 - footprint.x0) * (footprint.y1 - footprint.y0);
    v.objectView.model = model;
    ObjectDraw od {o,
                   mesh,
                   m,
                   core::ambientTerm(m, v.gpu),
                   std::move(baked),
                   std::move(bakedFallbacks),
                   glm::mat4(model),
                   glm::mat4(1.0f),
                   glm::mat3(directionNormalMatrix(model)),
                   core::planObjectDraw(*mesh, v.objectView, m_triangleList, m_runFacings),
                   nullptr};
    m_counters.skippedRuns += od.plan.skippedRuns;
    od.mvp = glm::mat4(od.plan.objectToClip);  // multiplied in double, then rounded
    // The planned triangle lists: one index buffer per object and frame holds both, a new one
    // each time, so that no write waits on a draw still queued.
    QOpenGLFunctions_3_3_Core *gl = m_cache.gl();
    unsigned listBuffer = 0;
    const size_t used = od.plan.frontCount + od.plan.holeCount;
    if (od.plan.skipRuns && used > 0) {
        gl->glBindVertexArray(mesh->listVao);
        gl->glGenBuffers(1, &listBuffer);
        gl->glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, listBuffer);
        gl->glBufferData(GL_ELEMENT_ARRAY_BUFFER, GLsizeiptr(used * sizeof(std::uint32_t)), m_triangleList.data(),
                         GL_STREAM_DRAW);
    }
    const ListBufferGuard listBufferGuard {gl, listBuffer};
    if (footprint.empty())
        return needsSelf ? drawWith(v, od, *v.programKey, true) : drawWith(v, od, v.plainKey);
    if (footprint == v.wholeView)
        return drawWith(v, od, *v.programKey);
    return drawSplit(v, od, footprint, needsSelf);
}

bool ScenePass::drawSplit(View &v, ObjectDraw &od, const core::WindowRect &footprint, bool needsSelf)
{
    // The shadowed program draws first, scissored to the footprint; the plain one then draws
    // the rest, where the depth test (LESS against the equal depth of the same triangles,
    // gl_Position is invariant) keeps the footprint's pixels. A sphere or a cube under a finite
    // light draws the rest with the SHADOW_SELF_ONLY variant instead: its own soft terminator,
    // no lookup (a plane has none: core::isClosedConvexBuiltin).
    QOpenGLFunctions_3_3_Core *gl = m_cache.gl();
    const std::optional<Scissor> outer = m_scissor;
    Scissor box {footprint.x0, footprint.y0, footprint.x1 - footprint.x0, footprint.y1 - footprint.y0};
    if (outer) {
        const Scissor &sc = *outer;
        const int x0 = std::max(box[0], sc[0]), y0 = std::max(box[1], sc[1]);
        const int x1 = std::min(box[0] + box[2], sc[0] + sc[2]), y1 = std::min(box[1] + box[3], sc[1] + sc[3]);
        box = {x0, y0, std::max(x1 - x0, 0), std::max(y1 - y0, 0)};
    }
    // Draws under the scissor `sc` (inside the outer one), then restores the outer.
    const auto drawScissored = [&](const Scissor &sc, const auto &draw) -> bool {
        if (sc[2] <= 0 || sc[3] <= 0)
            return true;
        m_scissor = sc;
        gl->glEnable(GL_SCISSOR_TEST);
        gl->glScissor(sc[0], sc[1], sc[2], sc[3]);
        const bool drawn = draw();
        m_scissor = outer;
        if (outer)
            gl->glScissor((*outer)[0], (*outer)[1], (*outer)[2], (*outer)[3]);
        else
            gl->glDisable(GL_SCISSOR_TEST);
        return drawn;
    };
    const auto drawPlain = [&] { return needsSelf ? drawWith(v, od, *v.programKey, true) : drawWith(v, od, v.plainKey); };
    if (!drawScissored(box, [&] { return drawWith(v, od, *v.programKey); }))
        return false;
    if (!v.frame.accumulation.active || box[2] <= 0 || box[3] <= 0)
        return drawPlain();
    // An accumulation pass draws with GL_LEQUAL after a depth-only pass (run), so the depth
    // test cannot keep the footprint's pixels: the rest is drawn in the four strips around the
    // footprint instead.
    const Scissor r = outer ? *outer : Scissor {v.x, v.y, v.width, v.height};
    const Scissor strips[4] = {{r[0], r[1], r[2], box[1] - r[1]},
                               {r[0], box[1] + box[3], r[2], r[1] + r[3] - (box[1] + box[3])},
                               {r[0], box[1], box[0] - r[0], box[3]},
                               {box[0] + box[2], box[1], r[0] + r[2] - (box[0] + box[2]), box[3]}};
    for (const Scissor &strip : strips)
        if (!drawScissored(strip, drawPlain))
            return false;
    return true;
}

std::string ScenePass::shadowDefines(const View &v, const core::VariantKey &key, bool selfOnly)
{
    if (!key.shadows)
        return {};
    std::string defines;
    // The lights with shadows, and with soft ones, as bits of their index in `lights` (the GPU
    // order: core::gpuLights, grouped by type in table order, enabled only): a specialised
    // program calls visibility() with constant indices, so the code of every other light
    // folds away (llvmpipe pays for the code of a branch not taken). From the lights' own
    // fields, not this frame's plans, so that a program is not rebuilt as casters move in and
    // out of view. UBER loops over indices, and more than 31 lights need no help: neither.
    if (!v.uber) {
        unsigned shadowed = 0, soft = 0;
        int g = 0;
        for (const core::LightTypeInfo &info : core::lightTypes())
            for (const core::Light &light : v.frame.scene.lights) {
                if (!light.enabled || light.type != info.type)
                    continue;
                const bool casts = light.shadows && core::usesField(light.type, core::kFieldShadows);
                if (g < 31) {
                    shadowed |= casts ? 1u << g : 0u;
                    soft |= casts && core::hasSoftShadows(light) ? 1u << g : 0u;
                }
                ++g;
            }
        if (g <= 31)
            defines = "#define SHADOW_LIGHTS " + std::to_string(shadowed) + "\n#define SOFT_SHADOW_LIGHTS " +
                      std::to_string(soft) + "\n";
    }
    // The drag's cheaper filter (RenderOptions::dragShadows): never in an accumulated pass,
    // and a self-only program has no filter.
    if (v.frame.options.dragShadows && key.softShadows && !v.frame.accumulation.active && !selfOnly)
        defines += "#define SHADOW_DRAG 1\n";
    return defines;
}

bool ScenePass::bindProgram(View &v, ObjectDraw &od, const core::VariantKey &key, bool selfOnly, bool counted)
{
    od.entry = m_cache.sceneProgram(key, v.uber, od.baked, v.bake, v.frame.accumulation.active, selfOnly,
                                    od.bakedFallbacks, shadowDefines(v, key, selfOnly));
    m_selfOnlyDraws += selfOnly && counted ? 1 : 0;
    if (!od.entry)
        return false;
    ProgramEntry &entry = *od.entry;
    useProgram(entry, v, key.totalLights());
    m_counters.bakedDraws += entry.baked && counted ? 1 : 0;
    m_cache.setUniform(entry, "modelMatrix", UniformKind::Mat4, glm::value_ptr(od.modelF));
    m_cache.setUniform(entry, "modelViewProjection", UniformKind::Mat4, glm::value_ptr(od.mvp));
    m_cache.setUniform(entry, "normalMatrix", UniformKind::Mat3, glm::value_ptr(od.normalF));
    // Inactive in a program with the material baked (or without ambient lights): not sent.
    m_cache.setUniform(entry, "ambientTerm", UniformKind::Vec3, glm::value_ptr(od.ambient));
    m_cache.setUniform(entry, "kd", UniformKind::Vec3, glm::value_ptr(od.m.kd));
    m_cache.setUniform(entry, "ks", UniformKind::Vec3, glm::value_ptr(od.m.ks));
    m_cache.setUniform(entry, "alpha", UniformKind::Float, &od.m.alpha);
    if (entry.shadows) {
        const GLint convex = core::isClosedConvexBuiltin(od.o) ? 1 : 0;
        m_cache.setUniform(entry, "shadowSelfConvex", UniformKind::Int, &convex);
    }
    if (key.textures)
        bindMaps(v, od, entry);
    return true;
}

void ScenePass::bindMaps(View &v, ObjectDraw &od, ProgramEntry &entry)
{
    // CONTRACT §6: the object's maps on their units (white, T = 1, for a map not given and for
    // a mesh without uvs, which has no maps applied), filtered as the options say.
    const core::Material &m = od.o.material;
    const bool uvs = od.mesh->hasUvs;
    const size_t index = size_t(&od.o - v.scene.objects.data());
    const core::Mesh *model = core::meshAt(m_cache.objectMeshes(), index);
    using Filter = RenderOptions::TextureFilter;
    const Filter filter = v.frame.options.textureFilter;
    const unsigned sampler = m_cache.textureSampler(filter);
    // Where the map is magnified: trilinear instead of anisotropic (phong.frag, textureAt).
    const unsigned near = m_cache.textureSampler(filter == Filter::Anisotropic ? Filter::Trilinear : filter);
    const struct
    {
        const char *name, *nearName;
        GLint unit, nearUnit;
        const core::TextureMap &map;
    } maps[2] = {{"kdMap", "kdMapNear", kKdMapUnit, kKdMapUnit + 2, m.kdMap},
                 {"ksMap", "ksMapNear", kKsMapUnit, kKsMapUnit + 2, m.ksMap}};
    QOpenGLFunctions_3_3_Core *gl = m_cache.gl();
    for (const auto &map : maps) {
        const core::TextureHandle t = uvs ? core::mapTexture(map.map, model) : nullptr;
        const unsigned id = m_cache.textureFor(t, v.scene.encoding);
        for (const auto &[unit, s, name] : {std::tuple {map.unit, sampler, map.name},
                                            std::tuple {map.nearUnit, near, map.nearName}}) {
            gl->glActiveTexture(GL_TEXTURE0 + GLenum(unit));
            gl->glBindTexture(GL_TEXTURE_2D, id);
            gl->glBindSampler(GLuint(unit), s);
            m_cache.setUniform(entry, name, UniformKind::Int, &unit);
        }
    }
    gl->glActiveTexture(GL_TEXTURE0);
}

bool ScenePass::drawOthers(View &v, ObjectDraw &od, core::VariantKey key, bool selfOnly)
{
    const GpuMesh &mesh = *od.mesh;
    if (mesh.indexCount == mesh.mainCount)
        return true;
    if (od.plan.byWinding) {
        key.sideByWinding = false;
        if (!bindProgram(v, od, key, selfOnly, false))
            return false;
    }
    QOpenGLFunctions_3_3_Core *gl = m_cache.gl();
    gl->glDisable(GL_CULL_FACE);
    gl->glBindVertexArray(mesh.vao);
    gl->glDrawElements(GL_TRIANGLES, mesh.indexCount - mesh.mainCount, GL_UNSIGNED_INT,
                       reinterpret_cast<const void *>(size_t(mesh.mainCount) * sizeof(std::uint32_t)));
    return true;
}

bool ScenePass::drawWith(View &v, ObjectDraw &od, const core::VariantKey &drawKey, bool selfOnly)
{
    const core::ObjectDrawPlan &plan = od.plan;
    const GpuMesh &mesh = *od.mesh;
    core::VariantKey key = drawKey;
    key.sideByWinding = plan.byWinding;
    if (!bindProgram(v, od, key, selfOnly, true))
        return false;
    m_counters.windingDraws += plan.byWinding ? 1 : 0;
    ++m_counters.draws;
    QOpenGLFunctions_3_3_Core *gl = m_cache.gl();
    gl->glBindVertexArray(mesh.vao);
    if (!plan.cull) {
        gl->glDisable(GL_CULL_FACE);
        if (plan.byWinding)
            gl->glFrontFace(plan.normalSideCcw ? GL_CCW : GL_CW);
        gl->glDrawElements(GL_TRIANGLES, mesh.mainCount, GL_UNSIGNED_INT, nullptr);
        return drawOthers(v, od, key, selfOnly);
    }
    const GLenum outside = plan.outsideIsFront ? GL_FRONT : GL_BACK;
    const GLenum inside = outside == GL_FRONT ? GL_BACK : GL_FRONT;
    gl->glEnable(GL_CULL_FACE);
    gl->glFrontFace(plan.frontCcw ? GL_CCW : GL_CW);
    gl->glCullFace(inside);
    if (plan.skipRuns) {
        if (plan.frontCount > 0) {
            gl->glBindVertexArray(mesh.listVao);
            gl->glDrawElements(GL_TRIANGLES, GLsizei(plan.frontCount), GL_UNSIGNED_INT, nullptr);
            m_counters.submittedTriangles += (long long)(plan.frontCount / 3);
        }
    } else {
        gl->glDrawElements(GL_TRIANGLES, mesh.mainCount, GL_UNSIGNED_INT, nullptr);
        m_counters.submittedTriangles += mesh.mainCount / 3;
    }
    ++m_counters.culledDraws;
    if (!mesh.caps.empty())
        drawHoles(v, od);
    return drawOthers(v, od, key, selfOnly);
}

void ScenePass::drawHoles(View &v, ObjectDraw &od)
{
    const core::ObjectDrawPlan &plan = od.plan;
    const GpuMesh &mesh = *od.mesh;
    const core::WindowRect viewport = v.objectView.viewport;
    core::WindowRect bounds = viewport;
    if (m_scissor) {
        const Scissor &sc = *m_scissor;
        bounds = core::intersect(bounds, {sc[0], sc[1], sc[0] + sc[2], sc[1] + sc[3]});
    }
    if (bounds.empty() || (plan.skipRuns && plan.holeCount == 0))
        return;
    const core::WindowRect hole =
        core::holeWindow(mesh.caps, mesh.outward, plan.eyeObject, plan.objectToClip, viewport, bounds);
    if (hole.empty())
        return;
    QOpenGLFunctions_3_3_Core *gl = m_cache.gl();
    const GLenum outside = plan.outsideIsFront ? GL_FRONT : GL_BACK;
    const GLenum inside = outside == GL_FRONT ? GL_BACK : GL_FRONT;
    gl->glEnable(GL_SCISSOR_TEST);
    gl->glScissor(hole.x0, hole.y0, hole.x1 - hole.x0, hole.y1 - hole.y0);
    gl->glCullFace(outside);
    if (plan.skipRuns) {
        gl->glBindVertexArray(mesh.listVao);
        gl->glDrawElements(GL_TRIANGLES, GLsizei(plan.holeCount), GL_UNSIGNED_INT,
                           reinterpret_cast<const void *>(plan.frontCount * sizeof(std::uint32_t)));
        m_counters.submittedTriangles += (long long)(plan.holeCount / 3);
    } else {
        // Only the runs of triangles whose window bounds meet the hole window, contiguous runs
        // in one list.
        m_runCounts.clear();
        m_runStarts.clear();
        for (const core::IndexRange &range :
             core::runsMeeting(mesh.runs, core::WindowPlanes(plan.objectToClip, viewport, hole))) {
            m_runCounts.push_back(range.count);
            m_runStarts.push_back(reinterpret_cast<const void *>(size_t(range.first) * sizeof(std::uint32_t)));
            m_counters.submittedTriangles += range.count / 3;
        }
        if (!m_runCounts.empty())
            gl->glMultiDrawElements(GL_TRIANGLES, m_runCounts.data(), GL_UNSIGNED_INT, m_runStarts.data(),
                                    GLsizei(m_runCounts.size()));
    }
    gl->glCullFace(inside);
    if (m_scissor) {
        const Scissor &sc = *m_scissor;
        gl->glScissor(sc[0], sc[1], sc[2], sc[3]);
    } else {
        gl->glDisable(GL_SCISSOR_TEST);
    }
    ++m_counters.holeDraws;
}

void ScenePass::useProgram(ProgramEntry &entry, const View &v, int slotCount)
{
    if (m_boundProgram == &entry)
        return;
    m_boundProgram = &entry;
    m_cache.gl()->glUseProgram(entry.id);
    if (!entry.bakedLights)
        m_cache.setLights(entry, v.scene, slotCount);
    if (entry.uber) {
        // The scene's own features as runtime values (see phongshading.glsl); its per-type
        // ranges of the light array were set by setLights.
        const GLint flags[4] = {v.sceneKey.attenuation, v.sceneKey.spotCone, v.sceneKey.spotExponent,
                                v.sceneKey.specular};
        m_cache.setUniform(entry, "useAttenuation", UniformKind::Int, &flags[0]);
        m_cache.setUniform(entry, "useSpotCone", UniformKind::Int, &flags[1]);
        m_cache.setUniform(entry, "useSpotExponent", UniformKind::Int, &flags[2]);
        m_cache.setUniform(entry, "useSpecular", UniformKind::Int, &flags[3]);
    }
    if (entry.shadows)
        m_shadows.bind(entry, v.scene, slotCount, v.frame.accumulation);
    if (entry.accumulate)
        m_cache.setUniform(entry, "accumWeight", UniformKind::Float, &v.frame.accumulation.weight);
    m_cache.setUniform(entry, "eye", UniformKind::Vec3, glm::value_ptr(v.eye));
    m_cache.setUniform(entry, "exposure", UniformKind::Float, &v.frame.options.termExposure);  // term variants only
}

}  // namespace ui
