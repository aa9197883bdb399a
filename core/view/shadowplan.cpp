#include "core/view/shadowplan.h"

#include "core/model/geometry.h"
#include "core/model/lighttypes.h"

#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

namespace core {

namespace {

using core::kPi;
/// Widest half-angle one perspective map covers before a cube is cheaper and sharper.
constexpr double kMaxConeHalfAngle = 60.0 * kPi / 180.0;
/// Texels of margin around the fitted casters, so that the 4 × 4 filter never reads past them.
constexpr double kMarginTexels = 3.0;

}  // namespace

ShadowMapPlan planShadowMap(const core::Light &light, const std::vector<int> &casters,
                            const std::vector<core::BoundingSphere> &spheres, int mapSize, int sample,
                            int count)
{
    ShadowMapPlan plan;
    plan.casters = casters;
    if (casters.empty() || mapSize <= 0)
        return plan;
    const double texels = double(mapSize);
    // The casters' centre, for the disc a sphere light is sampled on.
    glm::dvec3 centroid(0.0);
    for (int c : casters)
        centroid += spheres[size_t(c)].centre;
    centroid /= double(casters.size());

    const ShadowProjection looks = shadowProjection(coneKindOf(light.type));
    if (looks == ShadowProjection::None)
        return plan;
    if (looks == ShadowProjection::AlongDirection) {
        // A light at infinity: orthographic, looking along s_k, square around the casters' spheres.
        const glm::dvec3 s = lightSamplePoint(light, {}, sample, count);
        const glm::dvec3 up = anyPerpendicular(s);
        const glm::dmat4 view = glm::lookAt(centroid - s, centroid, up);
        double half = 0.0, zMin = std::numeric_limits<double>::infinity(), zMax = -zMin;
        double nearMetric = std::numeric_limits<double>::infinity(), radial = 0.0;
        for (int c : casters) {
            const core::BoundingSphere &b = spheres[size_t(c)];
            const glm::dvec3 q(view * glm::dvec4(b.centre, 1.0));
            half = std::max({half, std::abs(q.x) + b.radius, std::abs(q.y) + b.radius});
            radial = std::max(radial, std::hypot(q.x, q.y) + b.radius);
            zMin = std::min(zMin, -q.z - b.radius);
            zMax = std::max(zMax, -q.z + b.radius);
            nearMetric = std::min(nearMetric, glm::dot(b.centre, s) - b.radius);
        }
        half = std::max(half, 1e-9) * (1.0 + 2.0 * kMarginTexels / texels);
        const double depthPad = 1e-3 * (zMax - zMin) + 1e-9;
        plan.kind = ShadowMapKind::Ortho;
        plan.origin = s;
        plan.texel = 2.0 * half / texels;
        plan.reach = radial / half;
        plan.mapTexels = mapSize;
        plan.size = shadowSize(light);
        plan.nearMetric = nearMetric;
        // dot(p, s) of the casters spans [nearMetric, nearMetric + zMax − zMin].
        plan.depthOffset = nearMetric - depthPad;
        plan.depthRange = (zMax - zMin) + 2.0 * depthPad;
        plan.layers = {glm::ortho(-half, half, -half, half, zMin - depthPad, zMax + depthPad) * view};
        return plan;
    }

    const glm::dvec3 towards = safeUnit(centroid - light.position, glm::dvec3(0.0, -1.0, 0.0));
    const glm::dvec3 eye = lightSamplePoint(light, towards, sample, count);
    plan.origin = eye;
    plan.size = shadowSize(light);
    double nearest = std::numeric_limits<double>::infinity(), farthest = 0.0;
    bool inside = false;
    glm::dvec3 axisSum(0.0);
    for (int c : casters) {
        const core::BoundingSphere &b = spheres[size_t(c)];
        const double d = glm::length(b.centre - eye);
        nearest = std::min(nearest, d - b.radius);
        farthest = std::max(farthest, d + b.radius);
        if (d <= b.radius * 1.0001)
            inside = true;
        else
            axisSum += (b.centre - eye) / d;
    }
    farthest = std::max(farthest, 1e-9);
    const double zNear = std::max(nearest, farthest * 1e-4);
    const double zFar = farthest * 1.001;
    plan.nearMetric = std::max(nearest, 0.0);
    plan.depthOffset = 0.0;
    plan.depthRange = zFar;  // |p − eye| of a caster is below the far plane

    // One cone over the casters: axis the mean direction, half-angle the widest caster edge.
    double halfAngle = 4.0;  // > π: none yet
    glm::dvec3 axis = safeUnit(axisSum, towards);
    if (!inside) {
        halfAngle = 0.0;
        for (int c : casters) {
            const core::BoundingSphere &b = spheres[size_t(c)];
            const glm::dvec3 w = b.centre - eye;
            const double d = glm::length(w);
            const double angle = std::acos(std::clamp(glm::dot(axis, w / d), -1.0, 1.0));
            halfAngle = std::max(halfAngle, angle + std::asin(std::min(1.0, b.radius / d)));
        }
    }
    // A spot's own cone, when narrower, bounds what it can light (nothing outside is lit, so
    // nothing outside needs a shadow).
    if (core::usesField(light.type, core::kFieldCone) && light.cutoffDeg < 80.0) {
        const double cutoff = glm::radians(std::max(light.cutoffDeg, 0.1));
        if (cutoff < halfAngle) {
            halfAngle = cutoff;
            axis = safeUnit(light.direction, axis);
        }
    }
    if (halfAngle <= kMaxConeHalfAngle) {
        const double tanHalf = std::tan(std::max(halfAngle, 1e-6)) * (1.0 + 2.0 * kMarginTexels / texels);
        plan.kind = ShadowMapKind::Perspective;
        plan.texel = 2.0 * tanHalf / texels;
        plan.reach = std::tan(std::max(halfAngle, 1e-6)) / tanHalf;
        plan.mapTexels = mapSize;
        plan.layers = {glm::perspective(2.0 * std::atan(tanHalf), 1.0, zNear, zFar) *
                       glm::lookAt(eye, eye + axis, anyPerpendicular(axis))};
        return plan;
    }
    // Cube: six faces, each 90° widened by the margin so that the filter stays on one face.
    const double tanHalf = 1.0 + 2.0 * kMarginTexels / texels;
    const glm::dmat4 projection = glm::perspective(2.0 * std::atan(tanHalf), 1.0, zNear, zFar);
    static const glm::dvec3 dirs[6] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
    static const glm::dvec3 ups[6] = {{0, -1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}, {0, -1, 0}, {0, -1, 0}};
    plan.kind = ShadowMapKind::Cube;
    plan.texel = 2.0 * tanHalf / texels;
    for (int f = 0; f < 6; ++f)
        plan.layers.push_back(projection * glm::lookAt(eye, eye + dirs[f], ups[f]));
    return plan;
}

WindowRect shadowFootprint(const ShadowMapPlan &plan, const glm::dmat4 &model, const glm::dvec3 &lo,
                          const glm::dvec3 &hi, const glm::dmat4 &viewProjection, int x, int y, int width,
                          int height)
{
    const WindowRect whole {x, y, x + width, y + height};
    if (plan.kind == ShadowMapKind::None || plan.layers.empty())
        return {};
    if (plan.kind == ShadowMapKind::Cube || plan.layers.size() != 1)
        return whole;
    // The frustum's planes as (a, b, c, d), inside where a·x + b·y + c·z + d ≥ 0: w ± x ≥ 0,
    // w ± y ≥ 0 and, for a perspective map, w ≥ 0 (in front of its eye).
    const glm::dmat4 &m = plan.layers.front();
    const auto row = [&](int k) { return glm::dvec4(m[0][k], m[1][k], m[2][k], m[3][k]); };
    std::vector<glm::dvec4> planes = {row(3) + row(0), row(3) - row(0), row(3) + row(1), row(3) - row(1)};
    if (plan.kind == ShadowMapKind::Perspective)
        planes.push_back(row(3));
    // The casters lie in a disc of the map (reach): a lookup farther from it than its filter
    // reads finds none. A 16-gon about that disc, where it is tighter than the square (an
    // oblique square's window bounds are up to twice the disc's).
    if (plan.mapTexels > 0) {
        const double r = plan.reach + 2.0 * (plan.size > 0.0 ? 36.0 : 3.0) / double(plan.mapTexels);
        if (r < std::sqrt(2.0))
            for (int k = 0; k < 16; ++k) {
                const double a = double(k) * kPi / 8.0;
                planes.push_back(r * row(3) - std::cos(a) * row(0) - std::sin(a) * row(1));
            }
    }
    // The box's six faces in world space, each clipped by every plane (Sutherland–Hodgman):
    // the clipped faces' vertices, with the map's eye when it lies in the box, are the
    // vertices of box ∩ frustum.
    glm::dvec3 corner[8];
    for (int c = 0; c < 8; ++c)
        corner[c] = glm::dvec3(
            model * glm::dvec4((c & 1) ? hi.x : lo.x, (c & 2) ? hi.y : lo.y, (c & 4) ? hi.z : lo.z, 1.0));
    static const int faces[6][4] = {{0, 1, 3, 2}, {4, 5, 7, 6}, {0, 1, 5, 4},
                                    {2, 3, 7, 6}, {0, 2, 6, 4}, {1, 3, 7, 5}};
    std::vector<glm::dvec3> points;
    for (const auto &face : faces) {
        std::vector<glm::dvec3> poly = {corner[face[0]], corner[face[1]], corner[face[2]], corner[face[3]]};
        for (const glm::dvec4 &pl : planes) {
            std::vector<glm::dvec3> out;
            for (size_t k = 0; k < poly.size(); ++k) {
                const glm::dvec3 &a = poly[k];
                const glm::dvec3 &b = poly[(k + 1) % poly.size()];
                const double da = glm::dot(glm::dvec3(pl), a) + pl.w;
                const double db = glm::dot(glm::dvec3(pl), b) + pl.w;
                if (da >= 0.0)
                    out.push_back(a);
                if ((da >= 0.0) != (db >= 0.0))
                    out.push_back(a + (b - a) * (da / (da - db)));
            }
            poly = std::move(out);
            if (poly.empty())
                break;
        }
        points.insert(points.end(), poly.begin(), poly.end());
    }
    if (plan.kind == ShadowMapKind::Perspective) {
        const glm::dmat4 inverse = glm::inverse(model);
        const glm::dvec3 q(inverse * glm::dvec4(plan.origin, 1.0));
        if (glm::all(glm::greaterThanEqual(q, glm::min(lo, hi))) &&
            glm::all(glm::lessThanEqual(q, glm::max(lo, hi))))
            points.push_back(plan.origin);
    }
    if (points.empty())
        return {};
    glm::dvec2 wlo(std::numeric_limits<double>::infinity()), whi = -wlo;
    for (const glm::dvec3 &p : points) {
        const glm::dvec4 clip = viewProjection * glm::dvec4(p, 1.0);
        if (!(clip.w > 1e-9 * (std::abs(clip.x) + std::abs(clip.y) + std::abs(clip.z) + 1e-300)))
            return whole;  // at or behind the eye: no window bounds
        const glm::dvec2 w(x + (clip.x / clip.w + 1.0) * 0.5 * width,
                           y + (clip.y / clip.w + 1.0) * 0.5 * height);
        wlo = glm::min(wlo, w);
        whi = glm::max(whi, w);
    }
    if (!std::isfinite(wlo.x) || !std::isfinite(wlo.y) || !std::isfinite(whi.x) || !std::isfinite(whi.y))
        return whole;
    const WindowRect r = pixelBounds(wlo, whi, 2.0, whole);
    return r.empty() ? WindowRect {} : r;
}

ReceiverFootprint receiverFootprint(const std::vector<ShadowMapPlan> &plans, const Scene &scene,
                                    const MeshList *meshes, size_t objectIndex, const glm::dmat4 &model,
                                    const glm::dvec3 &lo, const glm::dvec3 &hi, const glm::dmat4 &viewProjection,
                                    const WindowRect &view)
{
    ReceiverFootprint out;
    const Object &o = scene.objects[objectIndex];
    std::vector<bool> onlyThis(scene.objects.size(), false);
    onlyThis[objectIndex] = true;
    for (size_t li = 0; li < plans.size() && li < scene.lights.size(); ++li) {
        const ShadowMapPlan &plan = plans[li];
        if (plan.kind == ShadowMapKind::None)
            continue;
        if (plan.size > 0.0 && isClosedConvexBuiltin(o))
            out.needsSelf = true;
        if (shadowCasters(scene, scene.lights[li], meshes, &onlyThis).empty())
            continue;
        const WindowRect f = shadowFootprint(plan, model, lo, hi, viewProjection, view.x0, view.y0,
                                            view.x1 - view.x0, view.y1 - view.y0);
        out.box = unite(out.box, f);
    }
    return out;
}

bool sphereInView(const core::Camera &camera, double aspect, const core::BoundingSphere &sphere)
{
    const glm::dvec3 q(core::viewMatrix(camera) * glm::dvec4(sphere.centre, 1.0));
    const double r = sphere.radius;
    if (-q.z + r < 0.0)
        return false;  // wholly behind the eye
    const double tanY = std::tan(0.5 * glm::radians(camera.fovYDeg));
    const double tanX = tanY * std::max(aspect, 1e-6);
    // Side planes through the eye: a point is inside when |x| ≤ −z·tanX; the plane's unit
    // normal is (1, 0, tanX)/√(1 + tanX²) (and the mirrored ones).
    const auto outside = [&](double coord, double t) {
        return (std::abs(coord) + q.z * t) / std::sqrt(1.0 + t * t) > r;
    };
    return !outside(q.x, tanX) && !outside(q.y, tanY);
}

}  // namespace core
