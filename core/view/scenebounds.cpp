#include "core/view/scenebounds.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace core {

namespace {

Vec3 corner(const Box &b, int c)
{
    return Vec3((c & 1) ? b.hi.x : b.lo.x, (c & 2) ? b.hi.y : b.lo.y, (c & 4) ? b.hi.z : b.lo.z);
}

}  // namespace

std::optional<Box> objectBox(const Object &object, const Mesh *mesh)
{
    switch (object.geometry.kind) {
    case GeometryKind::Sphere:
    case GeometryKind::Cube:
        return Box {Vec3(-1.0), Vec3(1.0)};
    case GeometryKind::Plane:
        return Box {Vec3(-1.0, 0.0, -1.0), Vec3(1.0, 0.0, 1.0)};
    case GeometryKind::File: {
        if (!mesh || mesh->positions.empty())
            return std::nullopt;
        glm::vec3 lo, hi;
        positionBounds(mesh->positions, lo, hi);
        return Box {Vec3(lo), Vec3(hi)};
    }
    }
    return std::nullopt;
}

std::optional<Box> objectWorldBox(const Object &object, const Mesh *mesh)
{
    const std::optional<Box> local = objectBox(object, mesh);
    if (!local)
        return std::nullopt;
    const glm::dmat4 m = modelMatrix(object.transform);
    Box w {Vec3(std::numeric_limits<double>::infinity()), Vec3(-std::numeric_limits<double>::infinity())};
    for (int c = 0; c < 8; ++c) {
        const Vec3 p(m * glm::dvec4(corner(*local, c), 1.0));
        w.lo = glm::min(w.lo, p);
        w.hi = glm::max(w.hi, p);
    }
    return w;
}

std::optional<Box> sceneWorldBox(const Scene &scene, const MeshList &meshes)
{
    std::optional<Box> all;
    for (size_t k = 0; k < scene.objects.size(); ++k) {
        const std::optional<Box> b = objectWorldBox(scene.objects[k], meshAt(meshes, k));
        if (!b)
            continue;
        if (!all)
            all = b;
        all->lo = glm::min(all->lo, b->lo);
        all->hi = glm::max(all->hi, b->hi);
    }
    return all;
}

SceneSphere sceneSphere(const Scene &scene, const MeshList &meshes)
{
    SceneSphere s;
    const std::optional<Box> b = sceneWorldBox(scene, meshes);
    if (!b || !(b->lo.x <= b->hi.x) || !std::isfinite(glm::length(b->hi - b->lo))) {
        s.centre = scene.camera.target;
        return s;
    }
    s.centre = 0.5 * (b->lo + b->hi);
    s.radius = std::max(0.5 * glm::length(b->hi - b->lo), 1e-3);
    return s;
}

ClipPlanes clipPlanes(const Scene &scene, const MeshList &meshes)
{
    const glm::dmat4 view = viewMatrix(scene.camera);
    double minDepth = std::numeric_limits<double>::infinity();
    double maxDepth = -minDepth;
    for (size_t i = 0; i < scene.objects.size(); ++i) {
        const Object &o = scene.objects[i];
        const std::optional<Box> b = objectBox(o, meshAt(meshes, i));
        if (!b)
            continue;
        const glm::dmat4 mv = view * modelMatrix(o.transform);
        for (int c = 0; c < 8; ++c) {
            const double depth = -(mv * glm::dvec4(corner(*b, c), 1.0)).z;  // the camera looks along −z
            minDepth = std::min(minDepth, depth);
            maxDepth = std::max(maxDepth, depth);
        }
    }
    ClipPlanes planes;
    if (!(maxDepth > 0.0) || !std::isfinite(maxDepth))
        return planes;  // nothing in front of the eye
    planes.zFar = maxDepth * 1.01;
    planes.zNear = std::max(minDepth * 0.99, planes.zFar * 1e-4);
    return planes;
}

}  // namespace core
