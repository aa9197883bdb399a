#include "ui/editing/importplacement.h"

#include "core/view/placement.h"
#include "core/view/scenebounds.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace ui {

ImportUpAxis importUpAxisFromName(const std::string &name)
{
    if (name == "+y")
        return ImportUpAxis::PosY;
    if (name == "+z")
        return ImportUpAxis::PosZ;
    return ImportUpAxis::Auto;
}

std::string importUpAxisName(ImportUpAxis option)
{
    switch (option) {
    case ImportUpAxis::PosY: return "+y";
    case ImportUpAxis::PosZ: return "+z";
    case ImportUpAxis::Auto: break;
    }
    return "auto";
}

core::ModelUpAxis chosenUpAxis(ImportUpAxis option, const core::ModelUpAxis &model)
{
    switch (option) {
    case ImportUpAxis::PosY: return {core::ModelAxis::PosY, false, "File > Import Up Axis"};
    case ImportUpAxis::PosZ: return {core::ModelAxis::PosZ, false, "File > Import Up Axis"};
    case ImportUpAxis::Auto: break;
    }
    return model;
}

glm::dvec3 uprightRotationDeg(core::ModelAxis axis)
{
    switch (axis) {
    case core::ModelAxis::PosY: break;
    case core::ModelAxis::NegY: return {180.0, 0.0, 0.0};
    case core::ModelAxis::PosZ: return {-90.0, 0.0, 0.0};
    case core::ModelAxis::NegZ: return {90.0, 0.0, 0.0};
    case core::ModelAxis::PosX: return {0.0, 0.0, 90.0};
    case core::ModelAxis::NegX: return {0.0, 0.0, -90.0};
    }
    return {0.0, 0.0, 0.0};
}

core::Transform turnedUpright(const core::Transform &t, int sign)
{
    core::Transform out = t;
    double x = std::fmod(t.rotateDeg.x + (sign > 0 ? 90.0 : -90.0), 360.0);
    if (x > 180.0)
        x -= 360.0;
    else if (x <= -180.0)
        x += 360.0;
    out.rotateDeg.x = x;
    return out;
}

core::Transform normalisedPlacement(const core::Scene &scene, const core::MeshList &meshes,
                                    const glm::dvec3 &lo, const glm::dvec3 &hi, core::ModelAxis up)
{
    core::Transform t;
    t.rotateDeg = uprightRotationDeg(up);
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
