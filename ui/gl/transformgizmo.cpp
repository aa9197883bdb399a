#include "ui/gl/transformgizmo.h"

#include "core/model/geometry.h"

#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

namespace ui {

namespace {

const glm::vec3 kAxisColour[3] = {{0.95f, 0.25f, 0.25f}, {0.3f, 0.9f, 0.3f}, {0.35f, 0.5f, 1.0f}};

glm::dmat3 rotationOf(const glm::dvec3 &deg)
{
    const glm::dmat4 rz = glm::rotate(glm::dmat4(1.0), glm::radians(deg.z), glm::dvec3(0, 0, 1));
    const glm::dmat4 ry = glm::rotate(glm::dmat4(1.0), glm::radians(deg.y), glm::dvec3(0, 1, 0));
    const glm::dmat4 rx = glm::rotate(glm::dmat4(1.0), glm::radians(deg.x), glm::dvec3(1, 0, 0));
    return glm::dmat3(rz * ry * rx);
}

glm::dvec3 unit(int axis)
{
    glm::dvec3 e(0.0);
    e[axis] = 1.0;
    return e;
}

double segmentDistance(const glm::dvec2 &p, const glm::dvec2 &a, const glm::dvec2 &b)
{
    const glm::dvec2 ab = b - a;
    const double len2 = glm::dot(ab, ab);
    const double t = len2 > 0.0 ? std::clamp(glm::dot(p - a, ab) / len2, 0.0, 1.0) : 0.0;
    return glm::length(p - (a + t * ab));
}

}  // namespace

glm::dvec3 handleAxis(const core::Transform &transform, GizmoMode mode, int axis)
{
    switch (mode) {
    case GizmoMode::Move:
        return unit(axis);
    case GizmoMode::Scale:
        return glm::normalize(rotationOf(transform.rotateDeg) * unit(axis));
    case GizmoMode::Rotate: {
        const glm::dvec3 &d = transform.rotateDeg;
        const glm::dmat4 rz = glm::rotate(glm::dmat4(1.0), glm::radians(d.z), glm::dvec3(0, 0, 1));
        const glm::dmat4 ry = glm::rotate(glm::dmat4(1.0), glm::radians(d.y), glm::dvec3(0, 1, 0));
        if (axis == 2)
            return {0, 0, 1};
        if (axis == 1)
            return glm::normalize(glm::dmat3(rz) * glm::dvec3(0, 1, 0));
        return glm::normalize(glm::dmat3(rz * ry) * glm::dvec3(1, 0, 0));
    }
    }
    return unit(axis);
}

std::vector<std::vector<glm::dvec3>> transformHandles(const core::Transform &transform, GizmoMode mode,
                                                      double length)
{
    const glm::dvec3 c = transform.translate;
    std::vector<std::vector<glm::dvec3>> out(3);
    for (int axis = 0; axis < 3; ++axis) {
        const glm::dvec3 a = handleAxis(transform, mode, axis);
        if (mode == GizmoMode::Rotate) {
            // A ring in the plane perpendicular to the axis.
            glm::dvec3 u, w;
            core::orthonormalBasis(a, u, w);
            const int n = 48;
            for (int k = 0; k <= n; ++k) {
                const double t = 2.0 * M_PI * k / n;
                out[size_t(axis)].push_back(c + length * (std::cos(t) * u + std::sin(t) * w));
            }
        } else {
            out[size_t(axis)] = {c, c + length * a};
        }
    }
    return out;
}

void appendTransformGizmo(const core::Transform &transform, GizmoMode mode, double length, int hotAxis,
                          OverlayLines &out)
{
    const auto handles = transformHandles(transform, mode, length);
    for (int axis = 0; axis < 3; ++axis) {
        const glm::vec3 colour = axis == hotAxis ? glm::vec3(1.0f, 1.0f, 0.4f) : kAxisColour[axis];
        const auto &line = handles[size_t(axis)];
        if (mode == GizmoMode::Move) {
            out.addArrow(line[0], line[1], colour, 0.18 * length);
            continue;
        }
        for (size_t k = 1; k < line.size(); ++k)
            out.add(line[k - 1], line[k], colour);
        if (mode == GizmoMode::Scale) {
            // A small square across the end, in the plane of the two other axes.
            const glm::dvec3 u = handleAxis(transform, mode, (axis + 1) % 3) * (0.07 * length);
            const glm::dvec3 v = handleAxis(transform, mode, (axis + 2) % 3) * (0.07 * length);
            const glm::dvec3 e = line[1];
            out.add(e - u - v, e + u - v, colour);
            out.add(e + u - v, e + u + v, colour);
            out.add(e + u + v, e - u + v, colour);
            out.add(e - u + v, e - u - v, colour);
        }
    }
}

double handleLength(const core::Camera &camera, const core::Transform &transform, int viewHeight)
{
    return core::worldPerPixel(camera, transform.translate, std::max(viewHeight, 1), kHandlePixels);
}

int pickTransformHandle(const core::Camera &camera, const ViewRect &rect, const core::Transform &transform,
                        GizmoMode mode, double length, const QPointF &pos, double radius)
{
    const glm::dvec2 p(pos.x(), pos.y());
    int best = -1;
    double bestDistance = radius;
    const auto handles = transformHandles(transform, mode, length);
    for (int axis = 0; axis < 3; ++axis) {
        const auto &line = handles[size_t(axis)];
        // Move and scale: the outer 80 % of the line (the centre, where all three meet, is
        // ambiguous); rotate: the whole ring.
        const size_t first = 0;
        for (size_t k = first + 1; k < line.size(); ++k) {
            glm::dvec3 a = line[k - 1];
            if (mode != GizmoMode::Rotate)
                a = line[0] + 0.2 * (line[1] - line[0]);
            const std::optional<glm::dvec2> pa = projectToRect(camera, rect, a);
            const std::optional<glm::dvec2> pb = projectToRect(camera, rect, line[k]);
            if (!pa || !pb)
                continue;
            const double d = segmentDistance(p, *pa, *pb);
            if (d < bestDistance) {
                bestDistance = d;
                best = axis;
            }
        }
    }
    return best;
}

core::Transform dragTransform(const core::Camera &camera, const ViewRect &rect, const core::Transform &start,
                              GizmoMode mode, int axis, double length, const QPointF &from, const QPointF &to,
                              bool uniform)
{
    core::Transform t = start;
    if (axis < 0 || axis > 2)
        return t;
    const glm::dvec3 c = start.translate;
    const glm::dvec3 a = handleAxis(start, mode, axis);
    const std::optional<glm::dvec2> pc = projectToRect(camera, rect, c);
    const std::optional<glm::dvec2> pe = projectToRect(camera, rect, c + length * a);
    if (!pc || !pe)
        return t;
    const glm::dvec2 f(from.x(), from.y()), g(to.x(), to.y());
    if (mode == GizmoMode::Rotate) {
        const glm::dvec2 u = f - *pc, w = g - *pc;
        if (glm::length(u) < 1.0 || glm::length(w) < 1.0)
            return t;
        double sweep = std::atan2(u.x * w.y - u.y * w.x, glm::dot(u, w));  // screen angle, y down
        // Screen y points down, so a positive sweep is clockwise as seen. Seen from the axis'
        // positive end (it points at the eye), counter-clockwise is positive: flip then.
        const glm::dvec3 toEye = camera.eye - c;
        if (glm::dot(a, toEye) > 0.0)
            sweep = -sweep;
        t.rotateDeg[axis] = start.rotateDeg[axis] + glm::degrees(sweep);
        return t;
    }
    const glm::dvec2 screenAxis = *pe - *pc;  // pixels for `length` world units
    const double pixels = glm::length(screenAxis);
    if (pixels < 1e-6)
        return t;  // the axis points at the eye: nothing to drag along
    const double along = glm::dot(g - f, screenAxis) / (pixels * pixels);  // in units of `length`
    if (mode == GizmoMode::Move) {
        t.translate = start.translate + a * (along * length);
        return t;
    }
    // Scale: the handle's end follows the cursor, so the factor is (1 + along).
    const double factor = std::max(1.0 + along, 1e-3);
    if (uniform)
        t.scale = start.scale * factor;
    else
        t.scale[axis] = start.scale[axis] * factor;
    return t;
}

}  // namespace ui
