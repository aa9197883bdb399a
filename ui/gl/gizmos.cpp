#include "ui/gl/gizmos.h"

#include "core/model/geometry.h"
#include "core/model/lighttypes.h"
#include "core/model/phongshading.h"
#include "core/view/placement.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace ui {

namespace {

glm::vec3 lightColour(const core::Light &light, bool selected)
{
    if (selected)
        return glm::vec3(1.0f);
    if (!light.enabled)
        return glm::vec3(0.45f);
    const double m = std::max({light.intensity.r, light.intensity.g, light.intensity.b});
    // A dim or black light is still drawn: scale to a maximum of 1, never darker than 0.25.
    const glm::dvec3 c = m > 0.0 ? light.intensity / m : glm::dvec3(1.0);
    return glm::vec3(glm::max(c, glm::dvec3(0.25)));
}

void addMarker(OverlayLines &out, const glm::dvec3 &p, double size, const glm::vec3 &colour)
{
    const glm::dvec3 axes[3] = {{size, 0, 0}, {0, size, 0}, {0, 0, size}};
    // Octahedron: every pair of tips on different axes is an edge.
    for (int a = 0; a < 3; ++a)
        for (int b = a + 1; b < 3; ++b)
            for (int sa = -1; sa <= 1; sa += 2)
                for (int sb = -1; sb <= 1; sb += 2)
                    out.add(p + double(sa) * axes[a], p + double(sb) * axes[b], colour);
    for (int a = 0; a < 3; ++a)  // ticks through the centre
        out.add(p - 0.4 * axes[a], p + 0.4 * axes[a], colour);
}

}  // namespace

void OverlayLines::add(const glm::dvec3 &a, const glm::dvec3 &b, const glm::vec3 &colour)
{
    vertices.push_back({glm::vec3(a), colour});
    vertices.push_back({glm::vec3(b), colour});
}

void OverlayLines::addArrow(const glm::dvec3 &from, const glm::dvec3 &to, const glm::vec3 &colour,
                            double head)
{
    const glm::dvec3 d = to - from;
    const double len = glm::length(d);
    if (!(len > 0.0) || !std::isfinite(len))
        return;
    add(from, to, colour);
    const glm::dvec3 a = d / len;
    head = std::min(head, 0.35 * len);
    glm::dvec3 u, w;
    core::orthonormalBasis(a, u, w);
    const glm::dvec3 base = to - a * head;
    for (const glm::dvec3 &side : {u, -u, w, -w})
        add(to, base + side * (0.4 * head), colour);
}

std::vector<ViewRect> viewRects(ViewLayout layout, int width, int height, core::TermView single)
{
    if (layout != ViewLayout::FourUp)
        return {ViewRect {0, 0, width, height, single}};
    const int w0 = width / 2, h0 = height / 2;
    return {ViewRect {0, 0, w0, h0, core::TermView::Combined},
            ViewRect {w0, 0, width - w0, h0, core::TermView::Ambient},
            ViewRect {0, h0, w0, height - h0, core::TermView::Diffuse},
            ViewRect {w0, h0, width - w0, height - h0, core::TermView::Specular}};
}

std::optional<glm::dvec3> gizmoAnchor(const core::Scene &scene, const core::SceneSphere &bounds,
                                      int lightIndex)
{
    if (lightIndex < 0 || size_t(lightIndex) >= scene.lights.size())
        return std::nullopt;
    const core::Light &l = scene.lights[size_t(lightIndex)];
    switch (core::lightTypeInfo(l.type).gizmo) {
    case core::GizmoKind::None:
        return std::nullopt;
    case core::GizmoKind::Marker:
    case core::GizmoKind::Cone:
        return l.position;
    case core::GizmoKind::Arrow: {
        const glm::dvec3 s = core::safeNormalize(l.direction);
        return bounds.centre - s * (1.6 * bounds.radius);
    }
    }
    return std::nullopt;
}

core::Light moveGizmo(const core::Light &light, const core::SceneSphere &bounds, const glm::dvec3 &anchor)
{
    core::Light l = light;
    switch (core::lightTypeInfo(l.type).gizmo) {
    case core::GizmoKind::None:
        break;
    case core::GizmoKind::Marker:
    case core::GizmoKind::Cone:
        l.position = anchor;
        break;
    case core::GizmoKind::Arrow: {
        const glm::dvec3 s = core::safeNormalize(bounds.centre - anchor);
        if (s != glm::dvec3(0.0))
            l.direction = s;
        break;
    }
    }
    return l;
}

namespace {

/// A circle of `radius` around `centre` in the plane spanned by the unit vectors u, w.
void addCircle(OverlayLines &out, const glm::dvec3 &centre, const glm::dvec3 &u, const glm::dvec3 &w,
               double radius, const glm::vec3 &colour)
{
    constexpr int kSegments = 32;
    glm::dvec3 previous = centre + radius * u;
    for (int k = 1; k <= kSegments; ++k) {
        const double phi = 2.0 * M_PI * double(k) / kSegments;
        const glm::dvec3 next = centre + radius * (std::cos(phi) * u + std::sin(phi) * w);
        out.add(previous, next, colour);
        previous = next;
    }
}

}  // namespace

void appendLightGizmos(const core::Scene &scene, const core::SceneSphere &bounds, int selectedLight,
                       int viewHeight, OverlayLines &out, OverlayLines *cones)
{
    for (size_t i = 0; i < scene.lights.size(); ++i) {
        const core::Light &l = scene.lights[i];
        const std::optional<glm::dvec3> anchor = gizmoAnchor(scene, bounds, int(i));
        if (!anchor)
            continue;
        const bool selected = int(i) == selectedLight;
        const glm::vec3 colour = lightColour(l, selected);
        const double px = core::worldPerPixel(scene.camera, *anchor, viewHeight, 1.0);
        const double marker = (selected ? 11.0 : 8.0) * px;
        const core::GizmoKind kind = core::lightTypeInfo(l.type).gizmo;
        if (kind == core::GizmoKind::Arrow) {
            const glm::dvec3 s = core::safeNormalize(l.direction);
            const glm::dvec3 head = bounds.centre - s * (1.1 * bounds.radius);
            out.addArrow(*anchor, head, colour, 14.0 * px);
            addMarker(out, *anchor, 0.6 * marker, colour);  // the handle
            // A sun's size (CONTRACT §4): its disc as seen from the scene's centre, drawn at
            // the handle, perpendicular to the light.
            if (l.angularDiameterDeg > 0.0 && s != glm::dvec3(0.0)) {
                glm::dvec3 u, w;
                core::orthonormalBasis(s, u, w);
                const double half = 0.5 * glm::radians(std::clamp(l.angularDiameterDeg, 0.0, 90.0));
                addCircle(out, *anchor, u, w, glm::length(*anchor - bounds.centre) * std::tan(half), colour);
            }
            continue;
        }
        addMarker(out, *anchor, marker, colour);
        // A sphere light's size (CONTRACT §4): three great circles of radius R.
        if (core::usesField(l.type, core::kFieldRadius) && l.radius > 0.0) {
            const glm::dvec3 x(1.0, 0.0, 0.0), y(0.0, 1.0, 0.0), z(0.0, 0.0, 1.0);
            addCircle(out, *anchor, x, y, l.radius, colour);
            addCircle(out, *anchor, y, z, l.radius, colour);
            addCircle(out, *anchor, z, x, l.radius, colour);
        }
        if (kind != core::GizmoKind::Cone)
            continue;
        const glm::dvec3 s = core::safeNormalize(l.direction);
        if (s == glm::dvec3(0.0))
            continue;
        const double length =
            std::clamp(glm::length(bounds.centre - *anchor), 0.5 * bounds.radius, 4.0 * bounds.radius);
        out.addArrow(*anchor, *anchor + s * (0.35 * length), colour, 10.0 * px);
        if (l.cutoffDeg >= 180.0)
            continue;  // a 180° spot lights every direction: no cone to draw
        OverlayLines &cone = cones ? *cones : out;
        const double theta = glm::radians(std::clamp(l.cutoffDeg, 0.0, 180.0));
        glm::dvec3 u, w;
        core::orthonormalBasis(s, u, w);
        constexpr int kLines = 16;
        glm::dvec3 previous {0.0};
        for (int k = 0; k <= kLines; ++k) {
            const double phi = 2.0 * M_PI * double(k) / kLines;
            const glm::dvec3 dir =
                std::cos(theta) * s + std::sin(theta) * (std::cos(phi) * u + std::sin(phi) * w);
            const glm::dvec3 end = *anchor + dir * length;
            if (k < kLines)
                cone.add(*anchor, end, colour);
            if (k > 0)
                cone.add(previous, end, colour);
            previous = end;
        }
    }
}

void appendGroundGrid(const core::Scene &scene, const core::MeshList &meshes, const core::SceneSphere &bounds,
                      OverlayLines &out)
{
    double y = 0.0;
    const std::optional<size_t> floor = core::floorObject(scene, meshes);
    const std::optional<core::Box> floorBox =
        floor ? core::objectWorldBox(scene.objects[*floor], core::meshAt(meshes, *floor)) : std::nullopt;
    if (floorBox)
        y = floorBox->hi.y;
    else if (const std::optional<core::Box> box = core::sceneWorldBox(scene, meshes))
        y = box->lo.y;
    const double radius = std::isfinite(bounds.radius) && bounds.radius > 0.0 ? bounds.radius : 1.0;
    const double step = std::pow(10.0, std::round(std::log10(0.25 * radius)));
    const int half = int(std::ceil(radius / step));
    const double cx = std::round(bounds.centre.x / step) * step, cz = std::round(bounds.centre.z / step) * step;
    const double extent = double(half) * step;
    const glm::vec3 grey(0.35f), xAxis(0.6f, 0.25f, 0.25f), zAxis(0.25f, 0.3f, 0.65f);
    for (int k = -half; k <= half; ++k) {
        const double o = double(k) * step;
        out.add({cx - extent, y, cz + o}, {cx + extent, y, cz + o}, k == 0 ? xAxis : grey);
        out.add({cx + o, y, cz - extent}, {cx + o, y, cz + extent}, k == 0 ? zAxis : grey);
    }
}

glm::dvec2 rectNdc(const ViewRect &rect, double px, double py)
{
    return {2.0 * (px - rect.x) / double(std::max(rect.width, 1)) - 1.0,
            1.0 - 2.0 * (py - rect.y) / double(std::max(rect.height, 1))};
}

Ray cameraRay(const core::Camera &camera, const ViewRect &rect, double px, double py)
{
    // The CPU renderer's basis: from the inverse of lookAt, scaled by tan(fov/2) and aspect.
    const glm::dmat4 invView = glm::inverse(core::viewMatrix(camera));
    const double tanHalf = std::tan(glm::radians(camera.fovYDeg) / 2.0);
    const double aspect = double(std::max(rect.width, 1)) / double(std::max(rect.height, 1));
    const glm::dvec2 ndc = rectNdc(rect, px, py);
    const glm::dvec3 d = -glm::dvec3(invView[2]) + ndc.x * tanHalf * aspect * glm::dvec3(invView[0]) +
                         ndc.y * tanHalf * glm::dvec3(invView[1]);
    return {glm::dvec3(invView[3]), glm::normalize(d)};
}

std::optional<glm::dvec2> projectToRect(const core::Camera &camera, const ViewRect &rect,
                                        const glm::dvec3 &world)
{
    const glm::dvec4 e = core::viewMatrix(camera) * glm::dvec4(world, 1.0);
    if (!(-e.z > 1e-9))
        return std::nullopt;
    const double tanHalf = std::tan(glm::radians(camera.fovYDeg) / 2.0);
    const double aspect = double(std::max(rect.width, 1)) / double(std::max(rect.height, 1));
    const double x = e.x / (-e.z * tanHalf * aspect), y = e.y / (-e.z * tanHalf);
    return glm::dvec2(rect.x + 0.5 * (x + 1.0) * rect.width, rect.y + 0.5 * (1.0 - y) * rect.height);
}

std::optional<glm::dvec3> intersectViewPlane(const core::Camera &camera, const glm::dvec3 &point,
                                             const Ray &ray)
{
    const glm::dvec3 f = core::safeNormalize(camera.target - camera.eye);
    const double denom = glm::dot(ray.direction, f);
    if (!(std::abs(denom) > 1e-12))
        return std::nullopt;
    const double t = glm::dot(point - ray.origin, f) / denom;
    if (!(t > 0.0) || !std::isfinite(t))
        return std::nullopt;
    return ray.origin + t * ray.direction;
}

}  // namespace ui
