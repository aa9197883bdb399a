#include "core/view/framing.h"

#include <algorithm>
#include <cmath>

namespace core {

Camera frameBox(const Camera &camera, const Box &box)
{
    const glm::dvec3 c = 0.5 * (box.lo + box.hi);
    const double r = std::max(0.5 * glm::length(box.hi - box.lo), 1e-6);
    glm::dvec3 dir = camera.target - camera.eye;
    dir = glm::length(dir) > 0.0 ? glm::normalize(dir) : glm::dvec3(0.0, 0.0, -1.0);
    const double halfFov = 0.5 * glm::radians(camera.fovYDeg);
    const double d = 1.1 * r / std::sin(halfFov);
    Camera out = camera;
    out.target = c;
    out.eye = c - d * dir;
    if (glm::length(glm::cross(dir, glm::normalize(out.up))) < 1e-6)
        out.up = std::abs(dir.y) > 0.9 ? glm::dvec3(0.0, 0.0, 1.0) : glm::dvec3(0.0, 1.0, 0.0);
    return out;
}

Camera axisView(const Camera &camera, AxisView view)
{
    double d = glm::length(camera.eye - camera.target);
    if (!(d > 0.0) || !std::isfinite(d))
        d = 4.0;
    glm::dvec3 side(0.0, 0.0, 1.0), up(0.0, 1.0, 0.0);
    switch (view) {
    case AxisView::Front:
        break;
    case AxisView::Back:
        side = {0.0, 0.0, -1.0};
        break;
    case AxisView::Right:
        side = {1.0, 0.0, 0.0};
        break;
    case AxisView::Left:
        side = {-1.0, 0.0, 0.0};
        break;
    case AxisView::Top:
        side = {0.0, 1.0, 0.0};
        up = {0.0, 0.0, -1.0};
        break;
    case AxisView::Bottom:
        side = {0.0, -1.0, 0.0};
        up = {0.0, 0.0, 1.0};
        break;
    }
    Camera out = camera;
    out.eye = camera.target + d * side;
    out.up = up;
    return out;
}

}  // namespace core
