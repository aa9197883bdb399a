#include "ui/editing/scenebounds.h"

#include <limits>

namespace ui {

bool objectWorldBox(const core::Object &object, const core::Mesh *mesh, glm::dvec3 &lo, glm::dvec3 &hi)
{
    glm::dvec3 olo, ohi;
    if (object.geometry.kind == core::GeometryKind::File) {
        if (!mesh || mesh->positions.empty())
            return false;
        olo = glm::dvec3(std::numeric_limits<double>::infinity());
        ohi = -olo;
        for (const glm::vec3 &p : mesh->positions) {
            olo = glm::min(olo, glm::dvec3(p));
            ohi = glm::max(ohi, glm::dvec3(p));
        }
    } else {
        const double y = object.geometry.kind == core::GeometryKind::Plane ? 0.0 : 1.0;
        olo = glm::dvec3(-1.0, -y, -1.0);
        ohi = glm::dvec3(1.0, y, 1.0);
    }
    const glm::dmat4 m = core::modelMatrix(object.transform);
    lo = glm::dvec3(std::numeric_limits<double>::infinity());
    hi = -lo;
    for (int c = 0; c < 8; ++c) {
        const glm::dvec3 corner((c & 1) ? ohi.x : olo.x, (c & 2) ? ohi.y : olo.y, (c & 4) ? ohi.z : olo.z);
        const glm::dvec3 w(m * glm::dvec4(corner, 1.0));
        lo = glm::min(lo, w);
        hi = glm::max(hi, w);
    }
    return true;
}

bool sceneWorldBox(const core::Scene &scene, const std::vector<core::Mesh> &meshes, glm::dvec3 &lo,
                   glm::dvec3 &hi)
{
    bool any = false;
    lo = glm::dvec3(std::numeric_limits<double>::infinity());
    hi = -lo;
    for (size_t k = 0; k < scene.objects.size(); ++k) {
        glm::dvec3 olo, ohi;
        if (!objectWorldBox(scene.objects[k], k < meshes.size() ? &meshes[k] : nullptr, olo, ohi))
            continue;
        lo = glm::min(lo, olo);
        hi = glm::max(hi, ohi);
        any = true;
    }
    return any;
}

}  // namespace ui
