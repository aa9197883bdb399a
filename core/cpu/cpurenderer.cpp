#include "core/cpu/cpurenderer.h"
#include "core/cpu/builtinhits.h"
#include "core/cpu/raycast.h"
#include "core/cpu/shadows.h"
#include "core/cpu/trianglerays.h"

#include "core/model/lighttypes.h"
#include "core/model/phongshading.h"
#include "core/model/texturelookup.h"
#include "core/model/variantkey.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>

#include <tbb/blocked_range.h>
#include <tbb/info.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

// The exact renderer: one primary ray per sample, nearest hit over all objects, CONTRACT §1 at
// the hit. Builtins are intersected analytically in object space (the world ray mapped by M⁻¹;
// the ray parameter t is the same in both spaces because M is affine), so a sphere is a sphere
// whatever its `segments`. File meshes go through Embree (core::TriangleRays: float geometry,
// built once per render; its module is loaded only when there is a mesh).
//
// Interpolation: the analytic builtins have an exact normal at every point, so they are always
// shaded per pixel with it (the ground truth that "phong" interpolation approximates; a cube and a
// plane look the same under every mode). Meshes follow shading.interpolation: "phong" interpolates
// the vertex normals, "flat" uses the triangle's geometric normal, "gouraud" evaluates the
// equation at the three vertices and interpolates the (unclamped) terms.

namespace core {

std::vector<glm::dvec2> stratifiedSamples(int n)
{
    n = std::clamp(n, 1, kMaxCpuSamples);
    const int rows = int(std::ceil(std::sqrt(double(n)) - 1e-9));
    std::vector<glm::dvec2> out;
    out.reserve(size_t(n));
    double top = 0.0;
    for (int r = 0; r < rows; ++r) {
        // Equal-area cells: a row with k cells is k/n high, each cell 1/k wide.
        const int k = int((long long)(r + 1) * n / rows - (long long)r * n / rows);
        const double height = double(k) / double(n);
        for (int c = 0; c < k; ++c)
            out.emplace_back((double(c) + 0.5) / double(k), top + 0.5 * height);
        top += height;
    }
    return out;
}

namespace {

template<typename T>
using M3 = glm::mat<3, 3, T, glm::defaultp>;
template<typename T>
using M4 = glm::mat<4, 4, T, glm::defaultp>;

/// A builtin object prepared for intersection.
template<typename T>
struct AnalyticObject
{
    GeometryKind kind = GeometryKind::Sphere;
    V3<T> eyeObj {T(0)};     ///< the eye in object space (every primary ray starts there)
    M3<T> invLinear {T(1)};  ///< upper 3×3 of M⁻¹, maps world directions to object space
    M3<T> normalMat {T(1)};
    MaterialT<T> material;
    SurfaceMaps maps;      ///< CONTRACT §6: the material's loaded maps
    int objectIndex = -1;  ///< index into scene.objects (for core::castRay)
    /// Conservative screen bounds in NDC (the projected corners of the object's box); rays
    /// outside skip the object. Infinite when part of the box is behind the eye.
    double minX = -HUGE_VAL, maxX = HUGE_VAL, minY = -HUGE_VAL, maxY = HUGE_VAL;
};

/// A triangle mesh in world space (positions and normals already transformed).
template<typename T>
struct WorldMesh
{
    std::vector<V3<T>> positions;
    std::vector<V3<T>> normals;  // empty when the mesh has none: the geometric normal is used
    std::vector<std::uint32_t> indices;
    MaterialT<T> material;
    SurfaceMaps maps;            ///< CONTRACT §6: none when the mesh has no uvs
    std::vector<glm::vec2> uvs;  ///< the mesh's, when it has maps
    int objectIndex = -1;
};

/// What a ray hit: the parameter t along the world ray, the world-space normal (not unit) and
/// the point. For Gouraud meshes the interpolated terms come with it.
/// (No initializers on the vectors: one Hit is made per sample, and zeroing it cost more than
/// the sphere test. They are written before they are read, whenever `material` is set.)
template<typename T>
struct Hit
{
    T t = std::numeric_limits<T>::infinity();
    const MaterialT<T> *material = nullptr;
    const SurfaceMaps *maps = nullptr;  ///< CONTRACT §6: set when the object has maps, with uv
    glm::dvec2 uv;
    int objectIndex = -1;
    bool hasTerms = false;
    const WorldMesh<T> *mesh = nullptr;  ///< the mesh hit (Gouraud with shadows recomputes per light)
    unsigned prim = 0;
    T u = T(0), v = T(0);
    V3<T> p;
    V3<T> n;
    V3<T> ambient, diffuse, specular;  // the interpolated Gouraud terms when hasTerms
};

template<typename T>
class Renderer
{
public:
    Renderer(const Scene &scene, const CpuRenderOptions &options) : m_scene(scene), m_options(options)
    {
        m_lights = enabledLights<T>(scene);
        for (const Light &l : scene.lights)
            if (l.enabled) {
                m_sceneLights.push_back(&l);
                m_anyShadows = m_anyShadows || (l.shadows && usesField(l.type, kFieldShadows));
            }
        // The visibility view's light (−1: V = 1 everywhere), as a position in m_lights.
        if (options.termView == TermView::Visibility) {
            const int shown = visibilityViewLight(scene, options.visibilityLight);
            for (size_t k = 0; k < m_sceneLights.size(); ++k)
                if (shown >= 0 && m_sceneLights[k] == &scene.lights[size_t(shown)] &&
                    m_sceneLights[k]->shadows && usesField(m_sceneLights[k]->type, kFieldShadows))
                    m_visibilityLight = int(k);
        }
        // CONTRACT §4: occluders only when some light casts shadows (a scene without them
        // renders exactly as before, at the same cost).
        if (m_anyShadows) {
            m_shadows = std::make_unique<ShadowTracer>(scene, options.meshes);
            m_shadowLights = enabledLights<double>(scene);
        }
        m_reflection = scene.shading.reflection;
        m_interpolation = scene.shading.interpolation;

        // Camera basis from the inverse of lookAt, so the rays agree with the rasterizer's view.
        const glm::dmat4 invView = glm::inverse(viewMatrix(scene.camera));
        m_tanHalf = std::tan(glm::radians(scene.camera.fovYDeg) / 2.0);
        m_aspect = double(options.width) / double(options.height);
        m_eye = V3<T>(glm::dvec3(invView[3]));
        m_right = V3<T>(glm::dvec3(invView[0]) * (m_tanHalf * m_aspect));
        m_up = V3<T>(glm::dvec3(invView[1]) * m_tanHalf);
        m_forward = V3<T>(-glm::dvec3(invView[2]));

        for (size_t i = 0; i < scene.objects.size(); ++i)
            addObject(i, scene.objects[i]);
        m_meshRays.commit();

        for (int k = 0; k < 3; ++k)
            m_background[k] = encodeChannel(scene.background[k], scene.encoding);
        m_samples = stratifiedSamples(options.samples);
        // NDC x = 2(i+0.5)/W − 1 (CONTRACT §2) for every column and sample, computed once.
        m_ndcX.resize(size_t(options.width) * m_samples.size());
        for (int i = 0; i < options.width; ++i)
            for (size_t k = 0; k < m_samples.size(); ++k)
                m_ndcX[size_t(i) * m_samples.size() + k] =
                    2.0 * (double(i) + m_samples[k].x) / double(options.width) - 1.0;
    }

    Image render()
    {
        Image image(m_options.width, m_options.height);
        forEachRow([&](int j) { renderRow(image.pixel(0, j), j); });
        return image;
    }

    /// The image quantised row by row on the thread that renders the row: no float image.
    Rgba8Image renderRgba8(bool opaque)
    {
        Rgba8Image out = Rgba8Image::uninitialized(m_options.width, m_options.height);
        const size_t n = 4 * size_t(m_options.width);
        forEachRow([&](int j) {
            thread_local std::vector<float> row;
            row.resize(n);
            renderRow(row.data(), j);
            if (opaque)
                for (size_t k = 3; k < n; k += 4)
                    row[k] = 1.0f;
            quantizeRgba8(row.data(), out.row(j), n);
        });
        return out;
    }

    /// The nearest hit of the primary ray through NDC (x, y): what renderRow shades there.
    bool castRay(double x, double y, Hit<T> &hit) const
    {
        return trace(m_forward + T(x) * m_right + T(y) * m_up, x, y, hit);
    }

private:
    /// fn(j) for every row j on TBB's workers (at most options.threads of them when > 0). Each
    /// pixel depends on nothing but its own rays, so the image is the same for every split.
    template<typename RowFn>
    void forEachRow(const RowFn &fn) const
    {
        const auto body = [&] {
            tbb::parallel_for(tbb::blocked_range<int>(0, m_options.height, 1),
                              [&](const tbb::blocked_range<int> &rows) {
                                  for (int j = rows.begin(); j != rows.end(); ++j)
                                      fn(j);
                              });
        };
        if (m_options.threads > 0) {
            // More threads than TBB has workers for is only a warning on stderr: cap it.
            tbb::task_arena arena(std::min(m_options.threads, tbb::info::default_concurrency()));
            arena.execute(body);
        } else {
            body();
        }
    }

    void addObject(size_t index, const Object &object)
    {
        Transform tf = object.transform;
        // A plane squashed along y is still the same square; keep M invertible for it.
        if (object.geometry.kind == GeometryKind::Plane && tf.scale.y == 0.0)
            tf.scale.y = 1.0;
        const glm::dmat4 model = modelMatrix(tf);
        const double det = glm::determinant(glm::dmat3(model));
        if (!(std::abs(det) > 1e-300) || !std::isfinite(det))
            return;  // zero volume (a zero scale): nothing to see
        const glm::dmat3 nm = normalMatrix(model);
        const MaterialT<T> material = toEval<T>(object.material);

        if (object.geometry.kind != GeometryKind::File) {
            AnalyticObject<T> a;
            a.kind = object.geometry.kind;
            const glm::dmat4 inv = glm::inverse(model);
            a.eyeObj = V3<T>(glm::dvec3(inv * glm::dvec4(scene().camera.eye, 1.0)));
            a.invLinear = M3<T>(glm::dmat3(inv));
            a.normalMat = M3<T>(nm);
            a.material = material;
            a.maps = surfaceMaps(object.material, m_scene.encoding);
            a.objectIndex = int(index);
            screenBounds(model, object.geometry.kind == GeometryKind::Plane, a);
            m_analytic.push_back(a);
            return;
        }
        const Mesh *handle = meshAt(m_options.meshes, index);
        if (!handle)
            return;
        const Mesh &mesh = *handle;
        WorldMesh<T> w;
        w.material = material;
        w.objectIndex = int(index);
        if (mesh.hasUvs()) {  // CONTRACT §6: a mesh without coordinates has no maps applied
            w.maps = surfaceMaps(object.material, m_scene.encoding, &mesh);
            if (w.maps.any())
                w.uvs = mesh.uvs;
        }
        const bool hasNormals = mesh.normals.size() == mesh.positions.size();
        std::vector<glm::dvec3> embreePositions;
        embreePositions.reserve(mesh.positions.size());
        for (size_t k = 0; k < mesh.positions.size(); ++k) {
            const glm::dvec3 p = glm::dvec3(model * glm::dvec4(glm::dvec3(mesh.positions[k]), 1.0));
            w.positions.emplace_back(p);
            embreePositions.emplace_back(p);
            if (hasNormals)
                w.normals.emplace_back(nm * glm::dvec3(mesh.normals[k]));
        }
        // Triangles that name a missing vertex are dropped rather than read out of bounds.
        for (size_t k = 0; k + 2 < mesh.indices.size(); k += 3) {
            if (mesh.indices[k] < mesh.positions.size() && mesh.indices[k + 1] < mesh.positions.size() &&
                mesh.indices[k + 2] < mesh.positions.size())
                w.indices.insert(w.indices.end(), mesh.indices.begin() + std::ptrdiff_t(k),
                                 mesh.indices.begin() + std::ptrdiff_t(k + 3));
        }
        if (w.indices.empty())
            return;
        if (m_meshRays.add(unsigned(m_meshes.size()), embreePositions, w.indices))
            m_meshes.push_back(std::move(w));
    }

    /// The NDC rectangle that holds the projection of the object's box (its 8 corners; a
    /// perspective image of a convex hull is the hull of the images while all are in front).
    void screenBounds(const glm::dmat4 &model, bool flat, AnalyticObject<T> &a) const
    {
        const glm::dmat4 view = viewMatrix(m_scene.camera);
        double minX = HUGE_VAL, maxX = -HUGE_VAL, minY = HUGE_VAL, maxY = -HUGE_VAL;
        for (int c = 0; c < 8; ++c) {
            const glm::dvec4 corner((c & 1) ? 1.0 : -1.0, flat ? 0.0 : ((c & 2) ? 1.0 : -1.0),
                                    (c & 4) ? 1.0 : -1.0, 1.0);
            const glm::dvec4 e = view * model * corner;
            if (!(-e.z > 1e-9 * (1.0 + std::abs(e.x) + std::abs(e.y))))
                return;  // a corner at or behind the eye plane: no bounds
            const double x = e.x / (-e.z * m_tanHalf * m_aspect), y = e.y / (-e.z * m_tanHalf);
            minX = std::min(minX, x);
            maxX = std::max(maxX, x);
            minY = std::min(minY, y);
            maxY = std::max(maxY, y);
        }
        // A margin far above rounding so that culling never removes a true hit.
        const double margin =
            1e-6 * (1.0 + std::max({std::abs(minX), std::abs(maxX), std::abs(minY), std::abs(maxY)}));
        a.minX = minX - margin;
        a.maxX = maxX + margin;
        a.minY = minY - margin;
        a.maxY = maxY + margin;
    }

    /// Nearest hit along eye + t·d, t > 0; (x, y) is the ray's NDC position.
    bool trace(V3<T> d, double x, double y, Hit<T> &hit) const
    {
        const AnalyticObject<T> *best = nullptr;
        V3<T> bestNormalObj {T(0)};
        for (const AnalyticObject<T> &a : m_analytic) {
            if (x < a.minX || x > a.maxX || y < a.minY || y > a.maxY)
                continue;
            const V3<T> &o = a.eyeObj;
            const V3<T> od = a.invLinear * d;
            T t;
            V3<T> nObj;
            bool ok = false;
            switch (a.kind) {
            case GeometryKind::Sphere:
                ok = builtin::sphereRoot(o, od, hit.t, false, t);
                if (ok)
                    nObj = o + t * od;
                break;
            case GeometryKind::Plane:
                ok = builtin::planeRoot(o, od, hit.t, false, t);
                nObj = V3<T>(T(0), T(1), T(0));
                break;
            case GeometryKind::Cube:
                ok = builtin::cubeRoot(o, od, hit.t, false, t, nObj);
                break;
            case GeometryKind::File:
                break;
            }
            if (ok) {
                hit.t = t;
                best = &a;
                bestNormalObj = nObj;
            }
        }
        if (best) {
            hit.p = m_eye + hit.t * d;
            hit.n = best->normalMat * bestNormalObj;
            hit.material = &best->material;
            hit.objectIndex = best->objectIndex;
            if (best->maps.any()) {
                hit.maps = &best->maps;
                hit.uv = builtinUv(best->kind, glm::dvec3(best->eyeObj + hit.t * (best->invLinear * d)),
                                   glm::dvec3(bestNormalObj));
            }
        }
        if (!m_meshRays.empty()) {
            TriangleRays::Hit h;
            if (m_meshRays.intersect(glm::dvec3(m_eye), glm::dvec3(d), 0.0, double(hit.t), ~0u, h) &&
                h.geomId < m_meshes.size() && T(h.t) < hit.t) {
                meshHit(m_meshes[h.geomId], h.primId, T(h.u), T(h.v), T(h.t), hit);
                best = nullptr;
                return true;
            }
        }
        return best != nullptr;
    }

    void meshHit(const WorldMesh<T> &m, unsigned prim, T u, T v, T t, Hit<T> &hit) const
    {
        const std::uint32_t i0 = m.indices[3 * size_t(prim)], i1 = m.indices[3 * size_t(prim) + 1],
                            i2 = m.indices[3 * size_t(prim) + 2];
        const T w = T(1) - u - v;
        const V3<T> &p0 = m.positions[i0], &p1 = m.positions[i1], &p2 = m.positions[i2];
        hit.t = t;
        hit.p = w * p0 + u * p1 + v * p2;
        hit.mesh = &m;
        hit.prim = prim;
        hit.u = u;
        hit.v = v;
        hit.material = &m.material;
        hit.objectIndex = m.objectIndex;
        if (m.maps.any()) {
            hit.maps = &m.maps;
            hit.uv = double(w) * glm::dvec2(m.uvs[i0]) + double(u) * glm::dvec2(m.uvs[i1]) +
                     double(v) * glm::dvec2(m.uvs[i2]);
        } else {
            hit.maps = nullptr;
        }
        const V3<T> faceNormal = glm::cross(p1 - p0, p2 - p0);
        if (m.normals.empty() || m_interpolation == Interpolation::Flat) {
            hit.n = faceNormal;
            return;
        }
        if (m_interpolation == Interpolation::Phong) {
            hit.n = w * m.normals[i0] + u * m.normals[i1] + v * m.normals[i2];
            return;
        }
        // Gouraud: the equation at the vertices, each seen from the eye; terms interpolated.
        // The interpolated normal is not shaded with; it is kept for core::castRay.
        hit.n = w * m.normals[i0] + u * m.normals[i1] + v * m.normals[i2];
        const V3<T> *ps[3] = {&p0, &p1, &p2};
        const V3<T> *ns[3] = {&m.normals[i0], &m.normals[i1], &m.normals[i2]};
        const T ws[3] = {w, u, v};
        hit.hasTerms = true;
        hit.ambient = hit.diffuse = hit.specular = V3<T>(T(0));
        for (int k = 0; k < 3; ++k) {
            const Terms<T> tk = shade(m.material, m_lights, *ps[k], *ns[k], m_eye - *ps[k], m_reflection);
            hit.ambient += ws[k] * tk.ambient;
            hit.diffuse += ws[k] * tk.diffuse;
            hit.specular += ws[k] * tk.specular;
        }
        texturedTerms(hit, hit.diffuse, hit.specular);
    }

    const Scene &scene() const { return m_scene; }

    /// Light `i`'s term at the hit without V: shadeLight at p, or for Gouraud meshes the
    /// light's terms at the three vertices interpolated (as meshHit does for the sum).
    Terms<T> lightTerms(const Hit<T> &hit, size_t i, V3<T> n, V3<T> v) const
    {
        if (!hit.hasTerms || !hit.mesh)
            return shadeLight(*hit.material, m_lights[i], hit.p, n, v, m_reflection);
        const WorldMesh<T> &m = *hit.mesh;
        const std::uint32_t *ix = &m.indices[3 * size_t(hit.prim)];
        const T ws[3] = {T(1) - hit.u - hit.v, hit.u, hit.v};
        Terms<T> sum;
        for (int k = 0; k < 3; ++k) {
            const V3<T> &pk = m.positions[ix[k]];
            const V3<T> vk = safeNormalize(V3<T>(m_eye - pk));
            const V3<T> nk = faceForward(safeNormalize(m.normals[ix[k]]), vk);
            const Terms<T> t = shadeLight(m.material, m_lights[i], pk, nk, vk, m_reflection);
            sum.ambient += ws[k] * t.ambient;
            sum.diffuse += ws[k] * t.diffuse;
            sum.specular += ws[k] * t.specular;
        }
        texturedTerms(hit, sum.diffuse, sum.specular);
        return sum;
    }

    /// CONTRACT §6 at the hit: its material becomes the one at its (u, v) (kept in `storage`).
    /// Gouraud's interpolated terms, made with the vertices' untextured coefficients, are
    /// multiplied by the maps' T at the point where they are made (texturedTerms).
    void applyMaps(Hit<T> &hit, MaterialT<T> &storage) const
    {
        if (!hit.maps)
            return;
        storage = materialAt(*hit.material, *hit.maps, hit.uv);
        hit.material = &storage;
    }

    /// Terms made with the untextured coefficients, times the maps' T at the hit.
    static void texturedTerms(const Hit<T> &hit, V3<T> &diffuse, V3<T> &specular)
    {
        if (!hit.maps)
            return;
        if (hit.maps->kd)
            diffuse *= V3<T>(textureAt(*hit.maps->kd, hit.uv, hit.maps->encoding));
        if (hit.maps->ks)
            specular *= V3<T>(textureAt(*hit.maps->ks, hit.uv, hit.maps->encoding));
    }

    /// CONTRACT §4: Σ over lights of V · (the light's term). V is asked for only where the term
    /// can show; its tolerance splits the 8-bit bound among the lights whose V is not exact:
    /// |Σ term_i · δV_i| < 1/255 divided by the encoding's steepest slope (12.92 for sRGB) keeps
    /// every 8-bit value within 1 of the exact V's.
    Terms<T> shadeWithShadows(const Hit<T> &hit) const
    {
        const V3<T> v = safeNormalize(V3<T>(m_eye - hit.p));
        const V3<T> n = faceForward(safeNormalize(hit.n), v);
        thread_local std::vector<Terms<T>> perLight;
        perLight.resize(m_lights.size());
        int soft = 0;
        for (size_t i = 0; i < m_lights.size(); ++i) {
            perLight[i] = lightTerms(hit, i, n, v);
            const Light &l = *m_sceneLights[i];
            if (l.shadows && (l.radius > 0.0 || l.angularDiameterDeg > 0.0))
                ++soft;
        }
        const double slope = m_scene.encoding == Encoding::Srgb ? 12.92 : 1.0;
        const Vec3 p(hit.p);
        const Vec3 nOut = safeNormalize(Vec3(hit.n));  // outward, as the geometry gives it
        Terms<T> sum;
        for (size_t i = 0; i < m_lights.size(); ++i) {
            Terms<T> &t = perLight[i];
            const Light &l = *m_sceneLights[i];
            if (l.shadows && usesField(l.type, kFieldShadows)) {
                const V3<T> shown = selectTerm(Terms<T> {V3<T>(T(0)), t.diffuse, t.specular});
                const double magnitude = std::max({double(shown.x), double(shown.y), double(shown.z)});
                if (magnitude > 0.0) {
                    const double tolerance = 0.9 / (255.0 * slope * magnitude * std::max(soft, 1));
                    const T vis =
                        T(m_shadows->visibility(m_shadowLights[i], p, nOut, hit.objectIndex, tolerance).v);
                    t.diffuse *= vis;
                    t.specular *= vis;
                }
            }
            sum.ambient += t.ambient;
            sum.diffuse += t.diffuse;
            sum.specular += t.specular;
        }
        return sum;
    }

    /// The visibility view at a hit (renderCpu): V of the shown light where its light arrives.
    double shownVisibility(const Hit<T> &hit) const
    {
        if (m_visibilityLight < 0)
            return 1.0;  // no light shown, or its shadows are off: V = 1
        const LightT<T> &light = m_lights[size_t(m_visibilityLight)];
        const V3<T> v = safeNormalize(V3<T>(m_eye - hit.p));
        const V3<T> n = faceForward(safeNormalize(hit.n), v);
        const IncidentLight<T> in = incidentLight(light, hit.p);
        if (!(glm::dot(n, in.l) > T(0)))
            return 0.0;  // the surface faces away from the light's centre: its term is 0
        if (!in.inCone)
            return 0.0;  // outside the spot's cone, whatever its falloff exponent
        const double slope = m_scene.encoding == Encoding::Srgb ? 12.92 : 1.0;
        return m_shadows
            ->visibility(m_shadowLights[size_t(m_visibilityLight)], Vec3(hit.p), safeNormalize(Vec3(hit.n)),
                         hit.objectIndex, 0.9 / (255.0 * slope))
            .v;
    }

    V3<T> selectTerm(const Terms<T> &t) const
    {
        switch (m_options.termView) {
        case TermView::Visibility:  // not a term: renderRow asks shownVisibility
            break;
        case TermView::Ambient:
            return t.ambient;
        case TermView::Diffuse:
            return t.diffuse;
        case TermView::Specular:
            return t.specular;
        case TermView::Combined:
            break;
        }
        return t.sum();
    }

    /// Row j's final values (CONTRACT §1: clamped, encoded, not quantised) into 4·width floats.
    void renderRow(float *out, int j) const
    {
        const double h = double(m_options.height);
        const size_t ns = m_samples.size();
        const double invN = 1.0 / double(ns);
        // CONTRACT §2: NDC y = 1 − 2(j+0.5)/H for the pixel centre; here for each sample's row.
        std::vector<double> ys(ns);
        for (size_t k = 0; k < ns; ++k)
            ys[k] = 1.0 - 2.0 * (double(j) + m_samples[k].y) / h;
        // The pixel's NDC extent (a hair wider than its samples can round to): where it meets no
        // object's screen bounds, every sample would miss every object, so it is background.
        const double eps = 1e-12;
        const double yTop = 1.0 - 2.0 * double(j) / h + eps, yBottom = 1.0 - 2.0 * double(j + 1) / h - eps;
        const double w = double(m_options.width);
        bool rowMeetsAnything = !m_meshRays.empty();
        for (const AnalyticObject<T> &a : m_analytic)
            rowMeetsAnything = rowMeetsAnything || (yTop >= a.minY && yBottom <= a.maxY);
        for (int i = 0; i < m_options.width; ++i) {
            float *px = out + 4 * size_t(i);
            bool pixelMeetsAnything = !m_meshRays.empty();
            if (rowMeetsAnything && !pixelMeetsAnything) {
                const double xLeft = 2.0 * double(i) / w - 1.0 - eps,
                             xRight = 2.0 * double(i + 1) / w - 1.0 + eps;
                for (const AnalyticObject<T> &a : m_analytic)
                    if (xRight >= a.minX && xLeft <= a.maxX && yTop >= a.minY && yBottom <= a.maxY) {
                        pixelMeetsAnything = true;
                        break;
                    }
            }
            if (!pixelMeetsAnything) {
                for (int k = 0; k < 3; ++k)
                    px[k] = float(m_options.linear ? m_scene.background[k] : m_background[k]);
                px[3] = 0.0f;
                continue;
            }
            double acc[3] = {0.0, 0.0, 0.0};
            double covered = 0.0;
            const double *xs = &m_ndcX[size_t(i) * ns];
            for (size_t k = 0; k < ns; ++k) {
                const double x = xs[k], y = ys[k];
                const V3<T> d = m_forward + T(x) * m_right + T(y) * m_up;
                Hit<T> hit;
                if (!trace(d, x, y, hit)) {
                    for (int c = 0; c < 3; ++c)
                        acc[c] += m_scene.background[c];
                    continue;
                }
                covered += 1.0;
                MaterialT<T> textured;
                applyMaps(hit, textured);
                if (m_options.termView == TermView::Visibility) {
                    const double vis = shownVisibility(hit);
                    for (int c = 0; c < 3; ++c)
                        acc[c] += vis;
                    continue;
                }
                Terms<T> terms;
                if (m_anyShadows) {
                    terms = shadeWithShadows(hit);
                } else if (hit.hasTerms) {
                    terms.ambient = hit.ambient;
                    terms.diffuse = hit.diffuse;
                    terms.specular = hit.specular;
                } else {
                    terms = shade(*hit.material, m_lights, hit.p, hit.n, m_eye - hit.p, m_reflection);
                }
                const V3<T> value = selectTerm(terms);
                for (int c = 0; c < 3; ++c)
                    acc[c] += double(value[c]);
            }
            // CONTRACT §3: the mean of the samples' linear values, then clamped and encoded.
            for (int k = 0; k < 3; ++k)
                px[k] = float(m_options.linear ? acc[k] * invN : encodeChannel(acc[k] * invN, m_scene.encoding));
            px[3] = float(covered * invN);
        }
    }

    const Scene &m_scene;
    const CpuRenderOptions &m_options;
    std::vector<LightT<T>> m_lights;
    std::vector<const Light *> m_sceneLights;    ///< the enabled lights, parallel to m_lights
    std::vector<LightT<double>> m_shadowLights;  ///< m_lights in double for the ShadowTracer
    bool m_anyShadows = false;
    int m_visibilityLight = -1;  ///< TermView::Visibility: the shown light in m_lights (−1: V = 1)
    std::unique_ptr<ShadowTracer> m_shadows;
    Reflection m_reflection = Reflection::Phong;
    Interpolation m_interpolation = Interpolation::Phong;
    double m_tanHalf = 1.0, m_aspect = 1.0;
    V3<T> m_eye {T(0)}, m_right {T(0)}, m_up {T(0)}, m_forward {T(0)};
    std::vector<AnalyticObject<T>> m_analytic;
    std::vector<WorldMesh<T>> m_meshes;
    TriangleRays m_meshRays;
    double m_background[3] = {0.0, 0.0, 0.0};
    std::vector<glm::dvec2> m_samples;
    std::vector<double> m_ndcX;
};

}  // namespace

Image renderCpu(const Scene &scene, const CpuRenderOptions &options)
{
    if (options.width <= 0 || options.height <= 0)
        return Image();
    if (options.floatPrecision)
        return Renderer<float>(scene, options).render();
    return Renderer<double>(scene, options).render();
}

Rgba8Image renderCpuRgba8(const Scene &scene, const CpuRenderOptions &options, bool opaque)
{
    if (options.width <= 0 || options.height <= 0)
        return Rgba8Image();
    if (options.floatPrecision)
        return Renderer<float>(scene, options).renderRgba8(opaque);
    return Renderer<double>(scene, options).renderRgba8(opaque);
}

RayHit castRay(const Scene &scene, const CpuRenderOptions &options, double ndcX, double ndcY)
{
    RayHit out;
    if (options.width <= 0 || options.height <= 0)
        return out;
    CpuRenderOptions one = options;
    one.samples = 1;  // width and height give the aspect ratio; one sample keeps the tables small
    const Renderer<double> renderer(scene, one);
    Hit<double> hit;
    if (!renderer.castRay(ndcX, ndcY, hit))
        return out;
    out.hit = true;
    out.objectIndex = hit.objectIndex;
    out.t = hit.t;
    out.p = hit.p;
    out.n = safeNormalize(hit.n);
    out.hasUv = hit.maps != nullptr;
    if (out.hasUv)
        out.uv = hit.uv;
    return out;
}

}  // namespace core
