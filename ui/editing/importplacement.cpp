#include "ui/editing/importplacement.h"

#include "core/view/scenebounds.h"

#include <algorithm>
#include <cctype>
#include <limits>

namespace ui {

bool isZUpFormat(const std::string &path)
{
    const size_t dot = path.find_last_of('.');
    if (dot == std::string::npos)
        return false;
    std::string ext = path.substr(dot + 1);
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return char(std::tolower(c)); });
    return ext == "3ds" || ext == "stl";
}

core::Transform normalisedPlacement(const core::Scene &scene, const core::MeshList &meshes,
                                    const glm::dvec3 &lo, const glm::dvec3 &hi, const std::string &path)
{
    core::Transform t;
    if (isZUpFormat(path))
        t.rotateDeg = glm::dvec3(-90.0, 0.0, 0.0);
    const glm::dvec3 extent = hi - lo;
    const double largest = std::max({extent.x, extent.y, extent.z});
    const double s = largest > 0.0 && std::isfinite(largest) ? 2.0 / largest : 1.0;
    t.scale = glm::dvec3(s);
    // World box of the model with rotation and scale (translation 0), from its corners.
    const glm::dmat4 m = core::modelMatrix(t);
    glm::dvec3 mlo(std::numeric_limits<double>::infinity()), mhi(-std::numeric_limits<double>::infinity());
    for (int c = 0; c < 8; ++c) {
        const glm::dvec3 corner((c & 1) ? hi.x : lo.x, (c & 2) ? hi.y : lo.y, (c & 4) ? hi.z : lo.z);
        const glm::dvec3 w(m * glm::dvec4(corner, 1.0));
        mlo = glm::min(mlo, w);
        mhi = glm::max(mhi, w);
    }
    // The other objects' world box.
    glm::dvec3 slo(std::numeric_limits<double>::infinity()), shi(-std::numeric_limits<double>::infinity());
    if (const std::optional<core::Box> box = core::sceneWorldBox(scene, meshes)) {
        slo = box->lo;
        shi = box->hi;
    }
    const glm::dvec3 modelCentre = 0.5 * (mlo + mhi);
    glm::dvec3 target(0.0);  // where the model's box centre goes
    if (slo.x <= shi.x) {
        const glm::dvec3 size = shi - slo;
        const double gap = 0.25 * std::max({size.x, size.y, size.z, 1e-3});
        target.x = shi.x + gap + 0.5 * (mhi.x - mlo.x);
        target.y = slo.y + 0.5 * (mhi.y - mlo.y);  // bottoms level
        target.z = 0.5 * (slo.z + shi.z);
    }
    t.translate = target - modelCentre;
    return t;
}

}  // namespace ui
