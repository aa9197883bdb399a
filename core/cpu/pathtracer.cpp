#include "core/cpu/pathtracer.h"

#include "core/cpu/builtinhits.h"
#include "core/cpu/cpurenderer.h"
#include "core/cpu/qmc.h"
#include "core/cpu/shadows.h"
#include "core/cpu/trianglerays.h"
#include "core/model/geometry.h"
#include "core/model/phongshading.h"
#include "core/model/shadowcasters.h"
#include "core/model/texturelookup.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

// The estimator (docs/global-illumination.md). One path per pixel and pass, from the camera:
//   at every vertex   L += β ⊙ local(p, v), each non-ambient light's term times a one-sample
//                     estimate of V (§4): exact for hard lights (one segment, ShadowTracer), a
//                     uniformly drawn direction of the light's cone C otherwise (E[V̂] = V);
//   below depth B     one of the two integral terms is drawn with probability proportional to
//                     max(k_d) and max(k_m): diffuse by cosine-weighted sampling (the pdf
//                     (n·ω)/π cancels the cosine and the 1/π), the mirror along 2(n·v)n − v;
//                     β ⊙= k / P(lobe), so that E[β] is the exact product of both terms;
//   Russian roulette  where max(β) < 1/4 the path goes on with probability q = 4·max(β) and
//                     β /= q: unbiased (E[β/q · 1{survive}] = β), it only adds variance;
//   a miss            adds β ⊙ environment and ends the path; at depth 0 a miss is `background`.
// Nothing is clamped below the largest double: products are taken with 0 · x = 0 (times), so no
// path is NaN, and a radiance beyond the largest double is that double (saturated), which
// clamps to 1 as the contract says (docs/numerics.md). A non-finite path value would be a bug:
// it is counted and left out of the mean.

namespace core {

namespace {

constexpr double kRouletteBelow = 0.25;
/// Independent randomisations of the sampler, interleaved over the passes (path k of a pixel
/// belongs to replicate k mod 2): the spread between their means is the noise estimate.
constexpr int kReplicates = 2;

/// The random numbers of one path: randomised QMC (core/cpu/qmc.h). Path k of a pixel is
/// point k / R of replicate k mod R's sequences, one sequence per dimension pair of the path,
/// each keyed by (seed, pixel, replicate, pair): the R replicates are independent
/// randomisations, which is what the noise estimate needs (PathTraceStats::noise).
struct PathSamples
{
    std::uint64_t stream;
    std::uint32_t index;  ///< reversed: qmc::scrambledPointReversed
    int stride;           ///< dimension pairs per depth: one per light, the diffuse direction, the choices
    PathSamples(std::uint64_t seed, std::uint64_t pixel, int sample, int pairsPerDepth) :
        stream(qmc::mix64(qmc::mix64(seed ^ 0xA0761D6478BD642Full) + 0x9E3779B97F4A7C15ull * (pixel + 1)) ^
               (0xD1B54A32D192ED03ull * std::uint64_t(sample % kReplicates + 1))),
        index(qmc::reverseBits(std::uint32_t(sample / kReplicates))), stride(pairsPerDepth)
    { }
    /// Pair `slot` of depth `depth`: slot i < lights for light i's sample, then kDirection, kChoice.
    qmc::Point2 at(int depth, int slot) const
    {
        return qmc::scrambledPointReversed(index, qmc::pairKey(stream, std::uint32_t(depth * stride + slot)));
    }
};

double maxComponent(const Color &c)
{
    return std::max({c.x, c.y, c.z});
}

/// a ⊙ b per channel with 0 · x = 0 for every x: a zero factor (no reflectance, no throughput,
/// no visibility) passes no light, whatever the other factor overflowed to. So a path's value
/// is never NaN; a product beyond the largest double is +inf, saturated at the end of the path.
Color times(const Color &a, const Color &b)
{
    Color out(0.0);
    for (int c = 0; c < 3; ++c)
        out[c] = a[c] == 0.0 || b[c] == 0.0 ? 0.0 : a[c] * b[c];
    return out;
}

/// A path's value as the contract reads it: a radiance beyond the largest double is that
/// double (it clamps to 1 like any value above 1), so every path has a finite value and the
/// running means stay finite.
Color saturated(const Color &c)
{
    const double top = std::numeric_limits<double>::max();
    return Color(std::min(c.x, top), std::min(c.y, top), std::min(c.z, top));
}

struct Surface
{
    GeometryKind kind = GeometryKind::Sphere;
    glm::dmat4 inv {1.0};
    glm::dmat3 invLinear {1.0};
    glm::dmat3 normalMat {1.0};
    Vec3 eyeObj {0.0};  ///< the eye in object space (camera rays, as the CPU renderer)
    Vec3 centre {0.0};  ///< world bounding sphere (cull test for secondary rays)
    double boundRadius = HUGE_VAL;
    MaterialT<double> material;
    SurfaceMaps maps;  ///< CONTRACT §6
    Color km {0.0};
    int objectIndex = -1;
    bool casts = true;
};

struct MeshData
{
    std::vector<Vec3> positions, normals;
    std::vector<std::uint32_t> indices;
    MaterialT<double> material;
    SurfaceMaps maps;            ///< CONTRACT §6: none when the mesh has no uvs
    std::vector<glm::vec2> uvs;  ///< the mesh's, when it has maps
    Color km {0.0};
    int objectIndex = -1;
};

struct Hit
{
    double t = HUGE_VAL;
    Vec3 p {0.0};
    Vec3 n {0.0};  ///< not unit, not turned towards the viewer
    const MaterialT<double> *material = nullptr;
    const SurfaceMaps *maps = nullptr;  ///< CONTRACT §6: set when the object has maps, with uv
    glm::dvec2 uv {0.0};
    const Color *km = nullptr;
    int objectIndex = -1;
};

}  // namespace

std::vector<int> stratumOrder(int n)
{
    n = std::clamp(n, 1, kMaxCpuSamples);
    int g = std::max(1, int(std::lround(double(n) * 0.6180339887498949)));
    while (std::gcd(g, n) != 1)
        ++g;
    std::vector<int> order(static_cast<size_t>(n));
    for (int k = 0; k < n; ++k)
        order[size_t(k)] = int((long long)k * g % n);
    return order;
}

struct PathTracer::Impl
{
    Scene scene;
    PathTraceOptions options;
    int bounces = 4;
    std::unique_ptr<ShadowTracer> shadows;
    std::vector<LightT<double>> lights;
    std::vector<char> softLight;  ///< a sphere or disc light: V is sampled over its cone
    std::vector<Surface> surfaces;
    std::vector<MeshData> meshes;
    TriangleRays meshRays;
    Vec3 eye {0.0}, right {0.0}, up {0.0}, forward {0.0};
    std::vector<glm::dvec2> cells;
    std::vector<int> order;

    // The accumulated estimate, per pixel: the running mean of the linear radiance over every
    // path (Welford's update), the running mean of each replicate's paths (repMean[r], the
    // noise estimate), the paths accumulated (all, per replicate), those whose camera ray met
    // an object.
    std::vector<double> mean;
    std::vector<double> repMean[kReplicates];
    std::vector<int> count, covered;
    std::vector<int> repCount[kReplicates];
    // One pass's values before they are merged (a cancelled pass leaves no trace).
    std::vector<double> passValue;
    std::vector<unsigned char> passState;  // 0 miss, 1 hit, 2 non-finite
    int passes = 0;
    long long paths = 0;
    long long nonFinite = 0;

    void prepare()
    {
        prepareScene();
        const size_t n = size_t(options.width) * size_t(options.height);
        mean.assign(3 * n, 0.0);
        for (int r = 0; r < kReplicates; ++r) {
            repMean[r].assign(3 * n, 0.0);
            repCount[r].assign(n, 0);
        }
        count.assign(n, 0);
        covered.assign(n, 0);
        passValue.assign(3 * n, 0.0);
        passState.assign(n, 0);
    }

    /// Everything but the per-pixel accumulation: the lights, the surfaces, the camera, the cells.
    void prepareScene()
    {
        bounces = options.bounces >= 0 ? std::min(options.bounces, kMaxBounces) : scene.illumination.bounces;
        bounces = std::clamp(bounces, 0, kMaxBounces);
        // A light of intensity 0 adds exactly 0 (shadeLight's terms are products with I): it is
        // left out, so that it takes no sampler dimension and leaves the noise pattern as it was.
        for (const Light &l : scene.lights)
            if (l.enabled && l.intensity != Color(0.0)) {
                lights.push_back(toEval<double>(l));
                softLight.push_back(hasSoftShadows(l));
            }
        // ShadowTracer keeps references into the scene: ours, which lives as long as it does.
        shadows = std::make_unique<ShadowTracer>(scene, options.meshes);

        const glm::dmat4 invView = glm::inverse(viewMatrix(scene.camera));
        const double tanHalf = std::tan(glm::radians(scene.camera.fovYDeg) / 2.0);
        const double aspect = double(options.width) / double(options.height);
        eye = Vec3(invView[3]);
        right = Vec3(invView[0]) * (tanHalf * aspect);
        up = Vec3(invView[1]) * tanHalf;
        forward = -Vec3(invView[2]);

        for (size_t i = 0; i < scene.objects.size(); ++i)
            addObject(i, scene.objects[i]);
        meshRays.commit();

        cells = stratifiedSamples(options.strata > 0 ? options.strata : options.firstSample + options.samples);
        order = stratumOrder(int(cells.size()));
    }

    void addObject(size_t index, const Object &object)
    {
        Transform tf = object.transform;
        if (object.geometry.kind == GeometryKind::Plane && tf.scale.y == 0.0)
            tf.scale.y = 1.0;  // as the CPU renderer: the same square
        const glm::dmat4 model = modelMatrix(tf);
        const double det = glm::determinant(glm::dmat3(model));
        if (!(std::abs(det) > 1e-300) || !std::isfinite(det))
            return;
        const glm::dmat3 nm = normalMatrix(model);
        if (object.geometry.kind != GeometryKind::File) {
            Surface s;
            s.kind = object.geometry.kind;
            s.inv = glm::inverse(model);
            s.invLinear = glm::dmat3(s.inv);
            s.normalMat = nm;
            s.eyeObj = Vec3(s.inv * glm::dvec4(scene.camera.eye, 1.0));
            s.material = toEval<double>(object.material);
            s.maps = surfaceMaps(object.material, scene.encoding);
            s.km = object.material.km;
            s.objectIndex = int(index);
            s.casts = object.castsShadows;
            const glm::dmat3 lin(model);
            const double sx = glm::length(lin[0]), sy = glm::length(lin[1]), sz = glm::length(lin[2]);
            s.centre = Vec3(model[3]);
            s.boundRadius = (s.kind == GeometryKind::Sphere  ? std::max({sx, sy, sz})
                             : s.kind == GeometryKind::Plane ? std::sqrt(sx * sx + sz * sz)
                                                             : std::sqrt(sx * sx + sy * sy + sz * sz)) *
                            (1.0 + 1e-9);
            surfaces.push_back(s);
            return;
        }
        const Mesh *handle = meshAt(options.meshes, index);
        if (!handle)
            return;
        const Mesh &mesh = *handle;
        MeshData m;
        m.material = toEval<double>(object.material);
        m.km = object.material.km;
        m.objectIndex = int(index);
        if (mesh.hasUvs()) {  // CONTRACT §6: a mesh without coordinates has no maps applied
            m.maps = surfaceMaps(object.material, scene.encoding, &mesh);
            if (m.maps.any())
                m.uvs = mesh.uvs;
        }
        const bool hasNormals = mesh.normals.size() == mesh.positions.size();
        for (size_t k = 0; k < mesh.positions.size(); ++k) {
            m.positions.push_back(Vec3(model * glm::dvec4(Vec3(mesh.positions[k]), 1.0)));
            if (hasNormals)
                m.normals.push_back(nm * Vec3(mesh.normals[k]));
        }
        for (size_t k = 0; k + 2 < mesh.indices.size(); k += 3)
            if (mesh.indices[k] < mesh.positions.size() && mesh.indices[k + 1] < mesh.positions.size() &&
                mesh.indices[k + 2] < mesh.positions.size())
                m.indices.insert(m.indices.end(),
                                 {mesh.indices[k], mesh.indices[k + 1], mesh.indices[k + 2]});
        if (m.indices.empty())
            return;
        // Mask bit 1: seen by camera rays; bit 2: a surface for L_in (castsShadows, §5).
        if (!meshRays.add(unsigned(meshes.size()), m.positions, m.indices, object.castsShadows ? 3u : 1u))
            return;
        meshes.push_back(std::move(m));
    }

    /// Nearest surface along o + t·d. Camera rays (`camera`, o = the eye, d unnormalised as the
    /// CPU renderer makes it) see every object; the others only castsShadows ones (§5), and not
    /// the start point on object `self`.
    bool intersect(const Vec3 &o, const Vec3 &d, bool camera, int self, Hit &hit) const
    {
        const Surface *best = nullptr;
        Vec3 bestN(0.0);
        for (const Surface &s : surfaces) {
            if (!camera) {
                if (!s.casts)
                    continue;
                // Cull by the bounding sphere (d is unit here).
                const Vec3 c = s.centre - o;
                const double along = glm::dot(c, d);
                if (along - s.boundRadius > hit.t)
                    continue;  // the whole sphere lies beyond the nearest hit so far
                const Vec3 off = c - std::max(along, 0.0) * d;  // nearest point of the ray
                if (glm::dot(off, off) > s.boundRadius * s.boundRadius)
                    continue;
            }
            const bool isSelf = s.objectIndex == self;
            if (s.kind == GeometryKind::Plane) {
                // A plane is never met again from itself; else its root t = −o_y/d_y in object
                // space needs only the y rows: reject before the whole transform.
                if (isSelf)
                    continue;
                const double oy =
                    camera ? s.eyeObj.y
                           : s.inv[0][1] * o.x + s.inv[1][1] * o.y + s.inv[2][1] * o.z + s.inv[3][1];
                const double dy = s.invLinear[0][1] * d.x + s.invLinear[1][1] * d.y + s.invLinear[2][1] * d.z;
                const double t = -oy / dy;
                if (!(t > 0.0) || !(t < hit.t))
                    continue;
            }
            const Vec3 oo = camera ? s.eyeObj : Vec3(s.inv * glm::dvec4(o, 1.0));
            const Vec3 od = s.invLinear * d;
            double t = 0.0;
            Vec3 nObj(0.0);
            bool ok = false;
            switch (s.kind) {
            case GeometryKind::Sphere:
                ok = builtin::sphereRoot(oo, od, hit.t, isSelf, t);
                if (ok)
                    nObj = oo + t * od;
                break;
            case GeometryKind::Plane:
                ok = builtin::planeRoot(oo, od, hit.t, isSelf, t);
                nObj = Vec3(0.0, 1.0, 0.0);
                break;
            case GeometryKind::Cube:
                ok = builtin::cubeRoot(oo, od, hit.t, isSelf, t, nObj);
                break;
            case GeometryKind::File:
                break;
            }
            if (ok) {
                hit.t = t;
                best = &s;
                bestN = nObj;
                if (s.maps.any())
                    hit.uv = builtinUv(s.kind, oo + t * od, nObj);
            }
        }
        if (best) {
            hit.p = o + hit.t * d;
            hit.n = best->normalMat * bestN;
            hit.maps = best->maps.any() ? &best->maps : nullptr;
            hit.material = &best->material;
            hit.km = &best->km;
            hit.objectIndex = best->objectIndex;
        }
        if (!meshRays.empty() && intersectMeshes(o, d, camera, hit))
            return true;
        return best != nullptr;
    }

    bool intersectMeshes(const Vec3 &o, const Vec3 &d, bool camera, Hit &hit) const
    {
        // Embree is float: a secondary ray starts a little off its surface (as ShadowTracer's).
        const double tnear = camera ? 0.0 : meshRays.startOffset(o);
        TriangleRays::Hit rh;
        if (!meshRays.intersect(o, d, tnear, hit.t, camera ? 1u : 2u, rh) ||
            rh.geomId >= meshes.size() || !(rh.t < hit.t))
            return false;
        const MeshData &m = meshes[rh.geomId];
        const std::uint32_t *ix = &m.indices[3 * size_t(rh.primId)];
        const double u = rh.u, v = rh.v, w = 1.0 - u - v;
        const Vec3 &p0 = m.positions[ix[0]], &p1 = m.positions[ix[1]], &p2 = m.positions[ix[2]];
        hit.t = rh.t;
        hit.p = w * p0 + u * p1 + v * p2;
        if (m.normals.empty() || scene.shading.interpolation == Interpolation::Flat)
            hit.n = glm::cross(p1 - p0, p2 - p0);
        else  // phong and gouraud: the interpolated normal (the path tracer shades per point)
            hit.n = w * m.normals[ix[0]] + u * m.normals[ix[1]] + v * m.normals[ix[2]];
        hit.material = &m.material;
        hit.maps = m.maps.any() ? &m.maps : nullptr;
        if (hit.maps)
            hit.uv = w * glm::dvec2(m.uvs[ix[0]]) + u * glm::dvec2(m.uvs[ix[1]]) + v * glm::dvec2(m.uvs[ix[2]]);
        hit.km = &m.km;
        hit.objectIndex = m.objectIndex;
        return true;
    }

    /// A one-sample estimate of light i's V at p (CONTRACT §4): exact for a hard light, else
    /// 1 or 0 for one direction drawn uniformly (by solid angle) from the light's cone C.
    /// `nUnit`: the unit normal at p (not turned to the viewer).
    double visibility(size_t i, const Hit &hit, const Vec3 &nUnit, const qmc::Point2 &xi) const
    {
        if (!softLight[i])
            return shadows->visibility(lights[i], hit.p, nUnit, hit.objectIndex, 1.0).v;
        const IncidentLight<double> in = incidentLight(lights[i], hit.p);
        const LightCone<double> &cone = in.cone;
        if (cone.kind == ConeKind::None)
            return 1.0;  // p inside or on the light's sphere: V = 1
        const Vec3 w = cone.sample(xi.u, xi.v);
        return shadows->occluded(hit.p, w, cone.reach(w), hit.objectIndex) ? 0.0 : 1.0;
    }

    /// local(p, v) of §5: §1 with every non-ambient light's term times V. `n`: the unit normal
    /// turned to v; `nUnit` as it was.
    Color local(const Hit &hit, const Vec3 &n, const Vec3 &nUnit, const Vec3 &v, const PathSamples &xi,
                int depth) const
    {
        // Without k_s the specular term is 0 whatever v: shadeLight skips it (and its power) for v = 0.
        const MaterialT<double> &m = *hit.material;
        const Vec3 vLit = m.ks == Color(0.0) ? Vec3(0.0) : v;
        Color ambient(0.0), direct(0.0);
        for (size_t i = 0; i < lights.size(); ++i) {
            const Terms<double> t = shadeLight(m, lights[i], hit.p, n, vLit, scene.shading.reflection);
            if (lights[i].ambient) {
                ambient += t.ambient;
                continue;
            }
            const Color term = t.diffuse + t.specular;
            if (!(maxComponent(term) > 0.0))
                continue;  // nothing to shadow (V is asked for only where the term shows, as §4's renderer)
            const double vis = visibility(i, hit, nUnit, xi.at(depth, int(i)));
            if (vis > 0.0)  // 0 · (a term that overflowed) is no light, not NaN
                direct += vis * term;
        }
        return ambient + direct;
    }

    /// One path through NDC (x, y); `state` 0 when the camera ray met nothing.
    Color tracePath(double x, double y, const PathSamples &xi, unsigned char &state) const
    {
        const Vec3 d = forward + x * right + y * up;
        Hit hit;
        if (!intersect(eye, d, true, -1, hit)) {
            state = 0;
            return scene.background;
        }
        state = 1;
        Color L(0.0), beta(1.0);
        Vec3 v = safeNormalize(Vec3(eye - hit.p));
        const int directionSlot = int(lights.size()), choiceSlot = directionSlot + 1;
        MaterialT<double> textured;
        for (int depth = 0;; ++depth) {
            if (hit.maps) {  // CONTRACT §6: kd and ks at the hit's (u, v), for every term below
                textured = materialAt(*hit.material, *hit.maps, hit.uv);
                hit.material = &textured;
            }
            const Vec3 nUnit = safeNormalize(hit.n);
            const Vec3 n = faceForward(nUnit, v);
            L += times(beta, local(hit, n, nUnit, v, xi, depth));
            if (depth >= bounces || n == Vec3(0.0))
                break;  // at depth B the integral terms are left out; no normal, no hemisphere
            const Color &kd = hit.material->kd;
            const Color &km = *hit.km;
            double wd = maxComponent(kd), wm = maxComponent(km);
            if (!std::isfinite(wd + wm)) {  // kd and km of 1e308 each: the weights scaled by the larger
                const double top = std::max(wd, wm);
                wd /= top;
                wm /= top;
            }
            if (!(wd + wm > 0.0))
                break;
            // The pair (which lobe, Russian roulette) is drawn only when one of them is a choice.
            qmc::Point2 choice {0.0, 0.0};
            bool chosen = false;
            auto choose = [&] {
                if (!chosen)
                    choice = xi.at(depth, choiceSlot);
                chosen = true;
                return choice;
            };
            Vec3 w;
            if (wm == 0.0 || (wd > 0.0 && choose().u * (wd + wm) < wd)) {
                // Cosine-weighted: the pdf (n·ω)/π cancels (1/π)(n·ω); β ⊙= k_d / P(diffuse).
                const qmc::Point2 dir = xi.at(depth, directionSlot);
                w = around(n, 1.0 - std::sqrt(1.0 - dir.u), 2.0 * kPi * dir.v);
                beta = times(beta, kd * ((wd + wm) / wd));
            } else {
                w = 2.0 * glm::dot(n, v) * n - v;
                beta = times(beta, km * ((wd + wm) / wm));
            }
            const double b = maxComponent(beta);
            if (!(b > 0.0))
                break;
            if (b < kRouletteBelow) {
                const double q = b / kRouletteBelow;
                if (choose().v >= q)
                    break;
                beta /= q;
            }
            const Vec3 origin = hit.p;
            const int self = hit.objectIndex;
            hit = Hit {};
            if (!intersect(origin, w, false, self, hit)) {
                L += times(beta, scene.illumination.environment);
                break;
            }
            v = -w;
        }
        return saturated(L);
    }

    /// Path `sample` of pixel (i, j) (its cell, its random numbers); `state` 2 when non-finite.
    Color pathAt(int i, int j, int sample, unsigned char &state) const
    {
        const glm::dvec2 cell = cells[size_t(order[size_t(sample % int(cells.size()))])];
        const double y = 1.0 - 2.0 * (double(j) + cell.y) / double(options.height);
        const size_t px = size_t(j) * size_t(options.width) + size_t(i);
        const double x = 2.0 * (double(i) + cell.x) / double(options.width) - 1.0;
        const PathSamples xi(options.seed, px, sample, int(lights.size()) + 2);
        const Color c = tracePath(x, y, xi, state);
        if (!std::isfinite(c.x) || !std::isfinite(c.y) || !std::isfinite(c.z))
            state = 2;
        return c;
    }

    void traceRow(int j, int sample)
    {
        for (int i = 0; i < options.width; ++i) {
            const size_t px = size_t(j) * size_t(options.width) + size_t(i);
            unsigned char state = 0;
            const Color c = pathAt(i, j, sample, state);
            passState[px] = state;
            passValue[3 * px] = c.x;
            passValue[3 * px + 1] = c.y;
            passValue[3 * px + 2] = c.z;
        }
    }

    bool runPass(const std::atomic<bool> *cancel)
    {
        const int sample = options.firstSample + passes;
        std::atomic<bool> stopped {false};
        auto body = [&](const tbb::blocked_range<int> &rows) {
            for (int j = rows.begin(); j != rows.end(); ++j) {
                if (cancel && cancel->load(std::memory_order_relaxed)) {
                    stopped.store(true, std::memory_order_relaxed);
                    return;
                }
                traceRow(j, sample);
            }
        };
        if (options.threads > 0) {
            tbb::task_arena arena(options.threads);
            arena.execute([&] { tbb::parallel_for(tbb::blocked_range<int>(0, options.height, 1), body); });
        } else {
            tbb::parallel_for(tbb::blocked_range<int>(0, options.height, 1), body);
        }
        if (stopped.load() || (cancel && cancel->load()))
            return false;
        // Merge: running means per pixel, in pixel order (deterministic).
        const size_t n = count.size();
        std::vector<double> &rm = repMean[sample % kReplicates];
        std::vector<int> &rc = repCount[sample % kReplicates];
        for (size_t px = 0; px < n; ++px) {
            if (passState[px] == 2) {
                ++nonFinite;
                continue;
            }
            const int k = ++count[px];
            const int kr = ++rc[px];
            covered[px] += passState[px];
            for (size_t c = 0; c < 3; ++c) {
                const double x = passValue[3 * px + c];
                mean[3 * px + c] += (x - mean[3 * px + c]) / double(k);
                rm[3 * px + c] += (x - rm[3 * px + c]) / double(kr);
            }
        }
        ++passes;
        paths += (long long)n;
        return true;
    }
};

PathTracer::PathTracer(const Scene &scene, const PathTraceOptions &options) : m_impl(std::make_unique<Impl>())
{
    m_impl->scene = scene;
    m_impl->options = options;
    m_impl->options.width = std::max(options.width, 1);
    m_impl->options.height = std::max(options.height, 1);
    m_impl->prepare();
}

PathTracer::~PathTracer() = default;

bool PathTracer::pass(const std::atomic<bool> *cancel)
{
    return m_impl->runPass(cancel);
}

Image PathTracer::image() const
{
    const Impl &m = *m_impl;
    Image image(m.options.width, m.options.height);
    for (int j = 0; j < m.options.height; ++j)
        for (int i = 0; i < m.options.width; ++i) {
            const size_t px = size_t(j) * size_t(m.options.width) + size_t(i);
            float *out = image.pixel(i, j);
            const bool any = m.count[px] > 0;
            for (int c = 0; c < 3; ++c)
                out[c] = float(encodeChannel(any ? m.mean[3 * px + size_t(c)] : m.scene.background[c],
                                             m.scene.encoding));
            out[3] = any ? float(double(m.covered[px]) / double(m.count[px])) : 0.0f;
        }
    return image;
}

const std::vector<double> &PathTracer::meanRadiance() const
{
    return m_impl->mean;
}

PathTraceStats PathTracer::stats() const
{
    const Impl &m = *m_impl;
    PathTraceStats s;
    s.passes = m.passes;
    s.paths = m.paths;
    s.nonFinitePaths = m.nonFinite;
    // The mean of two independent estimates m0 (n0 paths) and m1 (n1) is (n0 m0 + n1 m1)/n;
    // with Var(m_r) = c/n_r, E[(m0 − m1)²] = c n/(n0 n1), so (m0 − m1)² n0 n1/n² is an unbiased
    // estimate of its variance c/n. For n0 = n1 (an even number of passes) it is (m0 − m1)²/4,
    // unbiased whatever the rate at which Var(m_r) falls, i.e. also under RQMC.
    static_assert(kReplicates == 2, "the noise estimate below is written for two replicates");
    double sum = 0.0;
    size_t terms = 0;
    for (size_t px = 0; px < m.count.size(); ++px) {
        const double n0 = m.repCount[0][px], n1 = m.repCount[1][px];
        if (!(n0 > 0.0 && n1 > 0.0))
            continue;
        const double n = n0 + n1;
        for (size_t c = 0; c < 3; ++c) {
            const double d = m.repMean[0][3 * px + c] - m.repMean[1][3 * px + c];
            sum += d * d * (n0 * n1) / (n * n);
        }
        terms += 3;
    }
    s.noise = terms ? std::sqrt(sum / double(terms)) : 0.0;
    return s;
}

int PathTracer::width() const
{
    return m_impl->options.width;
}

int PathTracer::height() const
{
    return m_impl->options.height;
}

PathTraceStats renderPathTracedRows(const Scene &scene, const PathTraceOptions &options,
                                    const PathTraceRowSink &sink, const std::atomic<bool> *cancel)
{
    return PathTraceRows(scene, options).trace(options.firstSample, options.samples, sink, cancel);
}

PathTraceRows::PathTraceRows(const Scene &scene, const PathTraceOptions &options) :
    m_impl(std::make_unique<PathTracer::Impl>())
{
    PathTracer::Impl &m = *m_impl;
    m.scene = scene;
    m.options = options;
    m.options.width = std::max(options.width, 1);
    m.options.height = std::max(options.height, 1);
    m.prepareScene();
}

PathTraceRows::~PathTraceRows() = default;

PathTraceStats PathTraceRows::trace(int firstSample, int samples, const PathTraceRowSink &sink,
                                    const std::atomic<bool> *cancel) const
{
    const PathTracer::Impl &m = *m_impl;
    const Scene &scene = m.scene;
    const PathTraceOptions &options = m.options;
    const int w = m.options.width, h = m.options.height;
    const int first = std::max(0, firstSample), n = std::max(1, samples);
    std::vector<double> rowNoise(size_t(h), 0.0);
    std::vector<long long> rowTerms(size_t(h), 0);
    std::atomic<long long> nonFinite {0};
    std::atomic<int> rowsDone {0};
    auto body = [&](const tbb::blocked_range<int> &rows) {
        thread_local std::vector<double> means;
        thread_local std::vector<float> coverage;
        means.resize(3 * size_t(w));
        coverage.resize(size_t(w));
        for (int j = rows.begin(); j != rows.end(); ++j) {
            if (cancel && cancel->load(std::memory_order_relaxed))
                return;
            long long bad = 0;
            for (int i = 0; i < w; ++i) {
                // As PathTracer's passes, per pixel: Welford's running means over every path and
                // over each replicate's, in path order, so the means are the same to the bit.
                double mean[3] = {0.0, 0.0, 0.0}, rep[kReplicates][3] = {};
                int count = 0, covered = 0, repCount[kReplicates] = {};
                for (int k = first; k < first + n; ++k) {
                    unsigned char state = 0;
                    const Color c = m.pathAt(i, j, k, state);
                    if (state == 2) {
                        ++bad;
                        continue;
                    }
                    const int kr = ++repCount[k % kReplicates];
                    ++count;
                    covered += state;
                    for (int ch = 0; ch < 3; ++ch) {
                        mean[ch] += (c[ch] - mean[ch]) / double(count);
                        rep[k % kReplicates][ch] += (c[ch] - rep[k % kReplicates][ch]) / double(kr);
                    }
                }
                for (int ch = 0; ch < 3; ++ch)
                    means[3 * size_t(i) + size_t(ch)] = count > 0 ? mean[ch] : scene.background[ch];
                coverage[size_t(i)] = count > 0 ? float(double(covered) / double(count)) : 0.0f;
                const double n0 = repCount[0], n1 = repCount[1];
                if (n0 > 0.0 && n1 > 0.0) {
                    for (int ch = 0; ch < 3; ++ch) {
                        const double d = rep[0][ch] - rep[1][ch];
                        rowNoise[size_t(j)] += d * d * (n0 * n1) / ((n0 + n1) * (n0 + n1));
                    }
                    rowTerms[size_t(j)] += 3;
                }
            }
            nonFinite += bad;
            sink(j, means.data(), coverage.data());
            ++rowsDone;
        }
    };
    if (options.threads > 0) {
        tbb::task_arena arena(options.threads);
        arena.execute([&] { tbb::parallel_for(tbb::blocked_range<int>(0, h, 1), body); });
    } else {
        tbb::parallel_for(tbb::blocked_range<int>(0, h, 1), body);
    }
    PathTraceStats st;
    const bool complete = rowsDone.load() == h;
    st.passes = complete ? n : 0;
    st.paths = (long long)rowsDone.load() * w * n;
    st.nonFinitePaths = nonFinite.load();
    double sum = 0.0;
    long long terms = 0;
    for (int j = 0; j < h; ++j) {
        sum += rowNoise[size_t(j)];
        terms += rowTerms[size_t(j)];
    }
    st.noise = terms ? std::sqrt(sum / double(terms)) : 0.0;
    return st;
}

ReplicateMeans::ReplicateMeans(int width, int height) : m_width(std::max(width, 1))
{
    const size_t n = 3 * size_t(m_width) * size_t(std::max(height, 1));
    m_rep[0].assign(n, 0.0f);
    m_rep[1].assign(n, 0.0f);
}

void ReplicateMeans::addRow(int sample, int j, const double *rgb)
{
    // Welford's update, in double, of the replicate's mean over its sample / 2 + 1 paths.
    std::vector<float> &rep = m_rep[sample % kReplicates];
    const double k = double(sample / kReplicates + 1);
    float *row = rep.data() + 3 * size_t(j) * size_t(m_width);
    for (size_t x = 0; x < 3 * size_t(m_width); ++x)
        row[x] = float(double(row[x]) + (rgb[x] - double(row[x])) / k);
}

double ReplicateMeans::mean(size_t p, int c) const
{
    const double n0 = double((m_passes + 1) / 2), n1 = double(m_passes / 2);
    if (m_passes == 0)
        return 0.0;
    const size_t x = 3 * p + size_t(c);
    return (n0 * double(m_rep[0][x]) + n1 * double(m_rep[1][x])) / (n0 + n1);
}

double ReplicateMeans::noise() const
{
    // PathTracer::stats' estimate, every pixel holding n0 and n1 paths.
    if (m_passes < 2)
        return 0.0;
    const double n0 = double((m_passes + 1) / 2), n1 = double(m_passes / 2), n = n0 + n1;
    double sum = 0.0;
    for (size_t x = 0; x < m_rep[0].size(); ++x) {
        const double d = double(m_rep[0][x]) - double(m_rep[1][x]);
        sum += d * d;
    }
    return std::sqrt(sum * (n0 * n1) / (n * n) / double(m_rep[0].size()));
}

Image renderPathTraced(const Scene &scene, const PathTraceOptions &options, PathTraceStats *stats,
                       const std::atomic<bool> *cancel, const PathTraceProgress &progress)
{
    if (options.width <= 0 || options.height <= 0)
        return Image();
    PathTracer tracer(scene, options);
    const int passes = std::max(1, options.samples);
    for (int k = 0; k < passes; ++k) {
        if (!tracer.pass(cancel))
            break;
        if (progress)
            progress(tracer.stats());
    }
    if (stats)
        *stats = tracer.stats();
    return tracer.image();
}

}  // namespace core
