#include "ui/editing/lightplacement.h"

#include "core/model/lighttypes.h"
#include "core/model/phongshading.h"
#include "core/view/placement.h"
#include "core/view/scenebounds.h"

#include <algorithm>
#include <cmath>
#include <optional>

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
                          int ordinal, int selected)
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
    if (!hasPosition) {
        // A light at infinity: the handle at c + 1.6 r · dir (gizmoAnchor, the scene's sphere)
        // with dir towards the eye and to the side.
        const core::SceneSphere bounds = core::sceneSphere(scene, meshes);
        glm::dvec3 dir = core::safeNormalize(side - f);
        for (double a = 1.0; a > 0.02; a *= 0.7) {
            dir = core::safeNormalize(a * side - f);
            if (insideView(cam, bounds.centre + 1.6 * bounds.radius * dir))
                break;
        }
        light.direction = -dir;  // from the handle into the scene
        return light;
    }
    // A light with a position: beside the subject (the selection, else the objects on the
    // floor) and towards the eye, far enough that a spot's cone covers the subject, in view and
    // outside every object. Directions in the upper half of the view are tried first, a spot
    // nearer (down to 0.4 of that distance) before the lower half: a spot below the subject lit it from
    // under the floor in the default view. A spot nearer than its distance gets a cone wide
    // enough to cover the subject.
    const core::SceneSphere subject = core::placementSubject(scene, meshes, selected);
    const glm::dvec3 c = subject.centre;
    const double r = subject.radius;
    double distance = 2.2 * r;
    if (hasDirection && light.cutoffDeg < 90.0) {
        const double t = std::tan(glm::radians(std::max(light.cutoffDeg, 5.0)));
        distance = std::max(distance, 1.6 * r / t);  // the lit patch a little wider than the subject
    }
    const double margin = 0.1 * r + light.radius;
    const core::Obstacles obstacles(scene, meshes);  // the boxes, once for every candidate
    std::optional<glm::dvec3> chosen, inView;
    for (int pass = 0; pass < 2 && !chosen; ++pass) {
        for (int step = 0; step < 9 && !chosen; ++step) {
            const double a = theta + glm::radians(40.0 * step);
            const glm::dvec3 around = std::cos(a) * right + std::sin(a) * up;
            if ((pass == 0) != (glm::dot(around, cam.up) >= -1e-9))
                continue;  // the upper half first, then the lower
            const glm::dvec3 dir = core::safeNormalize(1.3 * around - 0.5 * f);
            for (const double k : {1.0, 0.85, 0.7, 1.25, 1.5, 0.55, 0.5, 0.45, 0.4}) {
                if (k < 0.55 && !hasDirection)
                    break;  // a point light keeps its places; a spot may come nearer (its cone widens)
                const glm::dvec3 p = c + k * distance * dir;
                if (!insideView(cam, p))
                    continue;
                if (!inView)
                    inView = p;
                if (obstacles.outside(p, margin)) {
                    chosen = p;
                    break;
                }
            }
        }
    }
    if (!chosen)  // nothing both in view and outside: in view, else pulled in as before
        chosen = inView;
    if (!chosen) {
        glm::dvec3 p = c + 1.3 * r * side - 0.5 * r * f;
        for (double k = 1.0; k > 0.02; k *= 0.8) {
            p = c + k * (1.3 * r * side - 0.5 * r * f);
            if (insideView(cam, p))
                break;
        }
        chosen = p;
    }
    light.position = *chosen;
    if (hasDirection) {  // aimed at the subject
        const glm::dvec3 aim = c - light.position;
        light.direction = glm::dot(aim, aim) > 0.0 ? glm::normalize(aim) : glm::dvec3(0.0, -1.0, 0.0);
        const double d = glm::length(aim);
        if (light.cutoffDeg < 90.0 && d > 0.0)  // the cone's radius at the subject at least 1.2 r
            light.cutoffDeg = std::min(std::max(light.cutoffDeg, glm::degrees(std::atan(1.2 * r / d))), 75.0);
    }
    return light;
}

}  // namespace ui
