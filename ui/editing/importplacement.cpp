#include "ui/editing/importplacement.h"

#include "core/view/placement.h"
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
    // Beside the others, standing on the floor when there is one (core/view/placement.h).
    t.translate = core::besideOthers(scene, meshes, core::Box {mlo, mhi});
    return t;
}

}  // namespace ui
