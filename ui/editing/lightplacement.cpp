#include "ui/editing/lightplacement.h"

#include "core/model/lighttypes.h"
#include "core/model/phongshading.h"
#include "core/view/scenebounds.h"

#include <algorithm>
#include <cmath>

namespace ui {

bool insideView(const core::Camera &camera, const glm::dvec3 &p, double fraction)
{
    const glm::dmat4 view = core::viewMatrix(camera);
    const glm::dvec4 q = view * glm::dvec4(p, 1.0);
    if (!(-q.z > 1e-6))
        return false;  // behind the eye
    const double t = std::tan(glm::radians(camera.fovYDeg) / 2.0);
    const double aspect = 4.0 / 3.0;
    const double x = q.x / (-q.z * t * aspect), y = q.y / (-q.z * t);
    return std::abs(x) <= fraction && std::abs(y) <= fraction;
}

bool isPlaced(core::LightType type)
{
    return core::usesField(type, core::kFieldPosition) || core::usesField(type, core::kFieldDirection);
}

core::Light placeNewLight(core::Light light, const core::Scene &scene, const core::MeshList &meshes,
                          int ordinal)
{
    // What to place follows the type's fields (core::lightTypes()): a position, a direction, both or neither.
    if (!isPlaced(light.type))
        return light;
    const bool hasPosition = core::usesField(light.type, core::kFieldPosition);
    const bool hasDirection = core::usesField(light.type, core::kFieldDirection);
    const core::Camera &cam = scene.camera;
    const glm::dvec3 f = core::safeNormalize(cam.target - cam.eye);
    glm::dvec3 right = core::safeNormalize(glm::cross(f, cam.up));
    if (right == glm::dvec3(0.0))
        right = glm::dvec3(1.0, 0.0, 0.0);
    const glm::dvec3 up = glm::cross(right, f);
    // Up-right first (the lecture's key light), then 100° further round each time.
    const double theta = glm::radians(45.0 + 100.0 * ordinal);
    const glm::dvec3 side = std::cos(theta) * right + std::sin(theta) * up;
    // The scene's bounding sphere (the box's centre and half diagonal), as gizmoAnchor uses.
    glm::dvec3 c = cam.target;
    double r = 1.0;
    if (const std::optional<core::Box> box = core::sceneWorldBox(scene, meshes)) {
        c = 0.5 * (box->lo + box->hi);
        r = std::max(0.5 * glm::length(box->hi - box->lo), 1e-6);
    }
    if (!hasPosition) {
        // A light at infinity: the handle at c + 1.6 r · dir with dir towards the eye and to the side.
        glm::dvec3 dir = core::safeNormalize(side - f);
        for (double a = 1.0; a > 0.02; a *= 0.7) {
            dir = core::safeNormalize(a * side - f);
            if (insideView(cam, c + 1.6 * r * dir))
                break;
        }
        light.direction = -dir;  // from the handle into the scene
        return light;
    }
    // A light with a position: beside the centre and half a radius towards the eye, pulled in until
    // it is inside the view.
    glm::dvec3 p = c + 1.3 * r * side - 0.5 * r * f;
    for (double k = 1.0; k > 0.02; k *= 0.8) {
        p = c + k * (1.3 * r * side - 0.5 * r * f);
        if (insideView(cam, p))
            break;
    }
    light.position = p;
    if (hasDirection) {  // aimed at the centre
        const glm::dvec3 aim = c - p;
        light.direction = glm::dot(aim, aim) > 0.0 ? glm::normalize(aim) : glm::dvec3(0.0, -1.0, 0.0);
    }
    return light;
}

std::string uniqueLightName(const core::Scene &scene, const std::string &base)
{
    const auto taken = [&](const std::string &name) {
        for (const core::Light &l : scene.lights)
            if (l.name == name)
                return true;
        return false;
    };
    if (!taken(base))
        return base;
    for (int n = 2;; ++n) {
        const std::string candidate = base + " " + std::to_string(n);
        if (!taken(candidate))
            return candidate;
    }
}

}  // namespace ui
