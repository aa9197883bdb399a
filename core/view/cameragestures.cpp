#include "core/view/cameragestures.h"

#include "core/model/phongshading.h"

#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

namespace core {

Camera orbitCamera(const Camera &camera, double yawRad, double pitchRad)
{
    Camera c = camera;
    const glm::dvec3 up = glm::normalize(camera.up);
    glm::dvec3 offset = camera.eye - camera.target;
    const double distance = glm::length(offset);
    if (!(distance > 0.0))
        return camera;
    offset = glm::dvec3(glm::rotate(glm::dmat4(1.0), yawRad, up) * glm::dvec4(offset, 0.0));
    // Angle between up and the offset (eye side); pitch moves it, clamped to [1°, 179°].
    const double current = std::acos(std::clamp(glm::dot(up, offset / distance), -1.0, 1.0));
    const double wanted = std::clamp(current - pitchRad, glm::radians(1.0), glm::radians(179.0));
    const glm::dvec3 axis = glm::cross(up, offset);
    if (glm::length(axis) > 0.0)
        offset = glm::dvec3(glm::rotate(glm::dmat4(1.0), wanted - current, glm::normalize(axis)) *
                            glm::dvec4(offset, 0.0));
    c.eye = camera.target + offset;
    return c;
}

Camera orthographicStandIn(const Camera &camera)
{
    const glm::dvec3 offset = camera.eye - camera.target;
    if (!(glm::length(offset) > 0.0))
        return camera;
    Camera c = camera;
    c.eye = camera.target + kOrthographicStandIn * offset;
    c.fovYDeg = 2.0 * glm::degrees(std::atan(std::tan(glm::radians(camera.fovYDeg) / 2.0) / kOrthographicStandIn));
    return c;
}

Camera panCamera(const Camera &camera, double right, double up)
{
    const glm::dmat4 invView = glm::inverse(viewMatrix(camera));
    const glm::dvec3 shift = right * glm::dvec3(invView[0]) + up * glm::dvec3(invView[1]);
    Camera c = camera;
    c.eye += shift;
    c.target += shift;
    return c;
}

Camera zoomCamera(const Camera &camera, double factor)
{
    Camera c = camera;
    const glm::dvec3 offset = camera.eye - camera.target;
    const double distance = glm::length(offset);
    if (!(distance > 0.0) || !(factor > 0.0))
        return camera;
    c.eye = camera.target + offset * (std::max(distance * factor, 1e-3) / distance);
    return c;
}

double worldPerPixel(const Camera &camera, const Vec3 &point, int viewHeight, double pixels)
{
    const glm::dvec3 forward = safeNormalize(camera.target - camera.eye);
    const double depth = std::max(glm::dot(point - camera.eye, forward), 1e-6);
    return pixels * 2.0 * depth * std::tan(glm::radians(camera.fovYDeg) / 2.0) /
           double(std::max(viewHeight, 1));
}

Camera frameObjects(const Scene &scene, const MeshList &meshes)
{
    glm::dvec3 lo(std::numeric_limits<double>::infinity()), hi(-std::numeric_limits<double>::infinity());
    for (size_t k = 0; k < scene.objects.size(); ++k) {
        const Object &o = scene.objects[k];
        const glm::dmat4 m = modelMatrix(o.transform);
        const auto add = [&](const glm::dvec3 &p) {
            const glm::dvec3 w(m * glm::dvec4(p, 1.0));
            lo = glm::min(lo, w);
            hi = glm::max(hi, w);
        };
        if (o.geometry.kind == GeometryKind::File) {
            if (const Mesh *mesh = meshAt(meshes, k))
                for (const glm::vec3 &p : mesh->positions)
                    add(glm::dvec3(p));
            continue;
        }
        const double yExtent = o.geometry.kind == GeometryKind::Plane ? 0.0 : 1.0;
        for (int corner = 0; corner < 8; ++corner)
            add({corner & 1 ? 1.0 : -1.0, corner & 2 ? yExtent : -yExtent, corner & 4 ? 1.0 : -1.0});
    }
    Camera c = scene.camera;
    if (!(lo.x <= hi.x))
        return c;  // nothing to frame
    const glm::dvec3 centre = 0.5 * (lo + hi);
    const double radius = std::max(0.5 * glm::length(hi - lo), 1e-3);
    glm::dvec3 back = c.eye - c.target;
    back = glm::length(back) > 0.0 ? glm::normalize(back) : glm::dvec3(0.0, 0.0, 1.0);
    const double distance = radius / std::sin(glm::radians(c.fovYDeg) / 2.0) * 1.05;
    c.target = centre;
    c.eye = centre + back * distance;
    return c;
}

Camera frameObject(const Scene &scene, const MeshList &meshes, int object)
{
    if (object < 0 || object >= int(scene.objects.size()))
        return frameObjects(scene, meshes);
    Scene only = scene;
    only.objects = {scene.objects[size_t(object)]};
    MeshList mesh;
    if (size_t(object) < meshes.size())
        mesh.push_back(meshes[size_t(object)]);
    return frameObjects(only, mesh);
}

}  // namespace core
