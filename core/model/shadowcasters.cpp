#include "core/model/shadowcasters.h"

#include "core/model/lighttypes.h"
#include "core/model/phongshading.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace core {

std::optional<BoundingSphere> worldBoundingSphere(const Object &object, const Mesh *mesh)
{
    Vec3 lo(-1.0), hi(1.0);
    switch (object.geometry.kind) {
    case GeometryKind::Sphere:
    case GeometryKind::Cube:
        break;
    case GeometryKind::Plane:
        lo.y = hi.y = 0.0;
        break;
    case GeometryKind::File: {
        if (!mesh || mesh->positions.empty())
            return std::nullopt;
        glm::vec3 meshLo, meshHi;
        positionBounds(mesh->positions, meshLo, meshHi);
        lo = Vec3(meshLo);
        hi = Vec3(meshHi);
        break;
    }
    }
    const glm::dmat4 m = modelMatrix(object.transform);
    if (object.geometry.kind == GeometryKind::Sphere) {
        // The unit sphere under M = T·R·S: an ellipsoid within the sphere of its longest axis.
        const double r = std::max({std::abs(object.transform.scale.x), std::abs(object.transform.scale.y),
                                   std::abs(object.transform.scale.z)});
        const Vec3 c(m * glm::dvec4(0.0, 0.0, 0.0, 1.0));
        if (!std::isfinite(r) || !std::isfinite(glm::length(c)))
            return std::nullopt;
        return BoundingSphere {c, r};
    }
    Vec3 wlo(std::numeric_limits<double>::infinity()), whi = -wlo;
    for (int c = 0; c < 8; ++c) {
        const Vec3 corner((c & 1) ? hi.x : lo.x, (c & 2) ? hi.y : lo.y, (c & 4) ? hi.z : lo.z);
        const Vec3 w(m * glm::dvec4(corner, 1.0));
        wlo = glm::min(wlo, w);
        whi = glm::max(whi, w);
    }
    BoundingSphere s;
    s.centre = 0.5 * (wlo + whi);
    s.radius = 0.5 * glm::length(whi - wlo);
    if (!std::isfinite(s.radius) || !std::isfinite(glm::length(s.centre)))
        return std::nullopt;
    return s;
}

bool isConvexBuiltin(const Object &object)
{
    return object.geometry.kind != GeometryKind::File;
}

bool isClosedConvexBuiltin(const Object &object)
{
    return object.geometry.kind == GeometryKind::Sphere || object.geometry.kind == GeometryKind::Cube;
}

bool hasSoftShadows(const Light &light)
{
    const LightT<double> e = toEval<double>(light);
    return e.radius > 0.0 || e.discHalfAngle > 0.0;
}

namespace {

/// Distance from c to the segment a→b (b may be at infinity along `dir` when `ray`); `t` gets
/// the parameter along the unit direction of the nearest point.
double distanceToSegment(const Vec3 &c, const Vec3 &a, const Vec3 &dir, double length, double &t)
{
    t = std::clamp(glm::dot(c - a, dir), 0.0, length);
    return glm::length(c - (a + t * dir));
}

// The light's body as core::toEval gives it (the one place that reads it from the type): a
// sphere of radius `radius` about `position` when positional, else the disc of directions of
// half-angle `discHalfAngle` about −direction. Every test below bounds the light by it.

bool canShadow(const Light &light, const LightT<double> &body, const BoundingSphere &caster,
               const BoundingSphere &receiver)
{
    const double slack = caster.radius + receiver.radius;
    if (body.positional) {
        const Vec3 axis = light.position - receiver.centre;
        const double length = glm::length(axis);
        const double R = body.radius;
        if (!(length > 0.0))
            return glm::length(caster.centre - receiver.centre) <= slack + R;
        double t = 0.0;
        const double dist = distanceToSegment(caster.centre, receiver.centre, axis / length, length, t);
        // The hull of the receiver's sphere and the light's lies within the capsule of radius
        // max(r, R) around the segment between the centres.
        return dist <= caster.radius + std::max(receiver.radius, R);
    }
    // Directional: rays from the receiver along l = −direction, the cone widening by tan(θ/2).
    const double len = glm::length(light.direction);
    if (!(len > 0.0))
        return false;
    const Vec3 l = -light.direction / len;
    const double halfAngle = body.discHalfAngle;
    double t = 0.0;
    const double dist =
        distanceToSegment(caster.centre, receiver.centre, l, std::numeric_limits<double>::infinity(), t);
    return dist <= slack + t * std::tan(halfAngle);
}

/// A plane caster lies wholly on one side of neither the receiver nor the light: false when
/// the receiver's sphere and the light (its sphere, or a directional light's rays leaving the
/// receiver) are on the same side of the plane's supporting plane, so no segment between them
/// crosses it.
bool planeCanShadow(const Object &plane, const Light &light, const LightT<double> &body,
                    const BoundingSphere &receiver)
{
    const glm::dmat4 m = modelMatrix(plane.transform);
    const Vec3 p0(m * glm::dvec4(0.0, 0.0, 0.0, 1.0));
    const Vec3 n = normalMatrix(m) * Vec3(0.0, 1.0, 0.0);
    const double len = glm::length(n);
    if (!(len > 0.0) || !std::isfinite(len))
        return true;
    const Vec3 u = n / len;
    const double dr = glm::dot(u, receiver.centre - p0);
    if (std::abs(dr) < receiver.radius)
        return true;  // the receiver reaches across the plane (touching it does not count)
    const double side = dr > 0.0 ? 1.0 : -1.0;
    if (body.positional)
        return !(side * glm::dot(u, light.position - p0) > body.radius);
    const Vec3 l = -light.direction;
    // Rays along l leave the plane's side, or run parallel to it: they never reach it. A sun's
    // cone of rays within θ/2 of l, likewise when l points away by more than θ/2.
    const double ll = glm::length(l);
    if (!(ll > 0.0))
        return false;
    return !(side * glm::dot(u, l / ll) >= std::sin(body.discHalfAngle));
}

}  // namespace

bool canShadow(const Light &light, const BoundingSphere &caster, const BoundingSphere &receiver)
{
    return usesField(light.type, kFieldShadows) && canShadow(light, toEval<double>(light), caster, receiver);
}

std::vector<int> shadowCasters(const Scene &scene, const Light &light, const MeshList *meshes,
                               const std::vector<bool> *receivers)
{
    std::vector<int> casters;
    if (!light.enabled || !light.shadows || !usesField(light.type, kFieldShadows))
        return casters;
    const LightT<double> body = toEval<double>(light);
    const size_t n = scene.objects.size();
    std::vector<std::optional<BoundingSphere>> spheres(n);
    for (size_t i = 0; i < n; ++i)
        spheres[i] = worldBoundingSphere(scene.objects[i], meshAt(meshes, i));
    for (size_t c = 0; c < n; ++c) {
        if (!scene.objects[c].castsShadows || !spheres[c])
            continue;
        for (size_t r = 0; r < n; ++r) {
            if (!spheres[r] || (receivers && (r >= receivers->size() || !(*receivers)[r])))
                continue;
            // A convex builtin's own shadow is its terminator (n·l ≤ 0; a finite light's by
            // the tangent plane), which needs no map.
            if (r == c && isConvexBuiltin(scene.objects[c]))
                continue;
            if (scene.objects[c].geometry.kind == GeometryKind::Plane &&
                !planeCanShadow(scene.objects[c], light, body, *spheres[r]))
                continue;
            if (canShadow(light, body, *spheres[c], *spheres[r])) {
                casters.push_back(int(c));
                break;
            }
        }
    }
    return casters;
}

}  // namespace core
