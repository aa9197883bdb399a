#include "core/view/placement.h"

#include "core/model/lighttypes.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace core {

namespace {

Box grown(Box b, const Box &other)
{
    b.lo = glm::min(b.lo, other.lo);
    b.hi = glm::max(b.hi, other.hi);
    return b;
}

bool finiteBox(const Box &b)
{
    return std::isfinite(b.lo.x) && std::isfinite(b.lo.y) && std::isfinite(b.lo.z) && std::isfinite(b.hi.x) &&
           std::isfinite(b.hi.y) && std::isfinite(b.hi.z);
}

/// Whether the footprint (x, z) of `b` lies within that of `floor`.
bool onFloor(const Box &b, const Box &floor)
{
    return b.lo.x >= floor.lo.x && b.hi.x <= floor.hi.x && b.lo.z >= floor.lo.z && b.hi.z <= floor.hi.z;
}

}  // namespace

std::optional<size_t> floorObject(const Scene &scene, const MeshList &meshes)
{
    std::optional<size_t> best;
    double bestArea = 0.0;
    Box bestBox;
    for (size_t i = 0; i < scene.objects.size(); ++i) {
        const Object &o = scene.objects[i];
        if (o.geometry.kind != GeometryKind::Plane)
            continue;
        const glm::dvec3 n = normalMatrix(modelMatrix(o.transform)) * glm::dvec3(0.0, 1.0, 0.0);
        const double len = glm::length(n);
        if (!(len > 0.0) || !(n.y / len >= std::cos(glm::radians(30.0))))
            continue;
        const std::optional<Box> box = objectWorldBox(o, nullptr);
        if (!box || !finiteBox(*box))
            continue;
        const double area = (box->hi.x - box->lo.x) * (box->hi.z - box->lo.z);
        if (area > bestArea) {
            best = i;
            bestArea = area;
            bestBox = *box;
        }
    }
    if (!best)
        return std::nullopt;
    const double tolerance = 0.01 * std::max(bestBox.hi.x - bestBox.lo.x, bestBox.hi.z - bestBox.lo.z);
    for (size_t i = 0; i < scene.objects.size(); ++i) {
        if (i == *best)
            continue;
        const std::optional<Box> box = objectWorldBox(scene.objects[i], meshAt(meshes, i));
        if (box && box->lo.y < bestBox.hi.y - tolerance)
            return std::nullopt;  // something reaches below it: a wall or a tilted plane, not a floor
    }
    return best;
}

std::optional<Box> worldBoxWithout(const Scene &scene, const MeshList &meshes, std::optional<size_t> skip)
{
    std::optional<Box> all;
    for (size_t i = 0; i < scene.objects.size(); ++i) {
        if (skip && i == *skip)
            continue;
        const std::optional<Box> box = objectWorldBox(scene.objects[i], meshAt(meshes, i));
        if (!box || !finiteBox(*box))
            continue;
        all = all ? grown(*all, *box) : *box;
    }
    return all;
}

SceneSphere placementSubject(const Scene &scene, const MeshList &meshes, int selected)
{
    std::optional<Box> box;
    if (selected >= 0 && size_t(selected) < scene.objects.size())
        box = objectWorldBox(scene.objects[size_t(selected)], meshAt(meshes, size_t(selected)));
    if (!box || !finiteBox(*box))
        box = worldBoxWithout(scene, meshes, floorObject(scene, meshes));
    if (!box || !finiteBox(*box))
        return sceneSphere(scene, meshes);
    SceneSphere s;
    s.centre = 0.5 * (box->lo + box->hi);
    s.radius = std::max(0.5 * glm::length(box->hi - box->lo), 1e-3);
    return s;
}

Vec3 besideOthers(const Scene &scene, const MeshList &meshes, const Box &box, std::optional<size_t> skip)
{
    constexpr size_t kNone = std::numeric_limits<size_t>::max();
    const size_t skipped = skip.value_or(kNone);
    size_t floor = floorObject(scene, meshes).value_or(kNone);
    if (floor == skipped)
        floor = kNone;
    std::optional<Box> floorBox;
    if (floor != kNone)
        floorBox = objectWorldBox(scene.objects[floor], nullptr);
    // The others: every object but the floor and the one being placed.
    std::optional<Box> others;
    for (size_t i = 0; i < scene.objects.size(); ++i) {
        if (i == floor || i == skipped)
            continue;
        const std::optional<Box> b = objectWorldBox(scene.objects[i], meshAt(meshes, i));
        if (b && finiteBox(*b))
            others = others ? grown(*others, *b) : *b;
    }
    const Vec3 size = box.hi - box.lo, centre = 0.5 * (box.lo + box.hi);
    const double bottom = floorBox ? floorBox->hi.y : (others ? others->lo.y : centre.y - 0.5 * size.y);
    Vec3 target(0.0, bottom + 0.5 * size.y, 0.0);  // where the box's centre goes
    if (!others) {
        if (!floorBox)
            return -centre;  // nothing to stand beside or on: at the origin
        target =
            Vec3(0.5 * (floorBox->lo.x + floorBox->hi.x), target.y, 0.5 * (floorBox->lo.z + floorBox->hi.z));
        return target - centre;
    }
    const Vec3 o = others->hi - others->lo, oc = 0.5 * (others->lo + others->hi);
    const double gap = 0.25 * std::max({o.x, o.y, o.z, 1e-3});
    const std::array<Vec3, 4> candidates = {{
        {others->hi.x + gap + 0.5 * size.x, target.y, oc.z},  // right
        {others->lo.x - gap - 0.5 * size.x, target.y, oc.z},  // left
        {oc.x, target.y, others->lo.z - gap - 0.5 * size.z},  // behind
        {oc.x, target.y, others->hi.z + gap + 0.5 * size.z},  // in front
    }};
    for (const Vec3 &c : candidates) {
        const Box placed {box.lo + (c - centre), box.hi + (c - centre)};
        if (!floorBox || onFloor(placed, *floorBox))
            return c - centre;
    }
    return candidates[0] - centre;  // nothing fits on the floor: to the right all the same
}

Obstacles::Obstacles(const Scene &scene, const MeshList &meshes)
{
    const std::optional<size_t> floor = floorObject(scene, meshes);
    for (size_t i = 0; i < scene.objects.size(); ++i) {
        const std::optional<Box> b = objectWorldBox(scene.objects[i], meshAt(meshes, i));
        if (!b)
            continue;
        if (floor && i == *floor)
            m_floorTop = b->hi.y;
        else
            m_boxes.push_back(*b);
    }
}

bool Obstacles::outside(const Vec3 &p, double margin) const
{
    if (m_floorTop && !(p.y > *m_floorTop + margin))
        return false;
    for (const Box &b : m_boxes)
        if (glm::all(glm::greaterThan(p, b.lo - margin)) && glm::all(glm::lessThan(p, b.hi + margin)))
            return false;
    return true;
}

bool outsideObjects(const Scene &scene, const MeshList &meshes, const Vec3 &p, double margin)
{
    return Obstacles(scene, meshes).outside(p, margin);
}

std::optional<Vec3> lookAtTarget(const Light &light, const Scene &scene, const MeshList &meshes)
{
    if (!light.lookAt)
        return std::nullopt;
    if (light.lookAt->object.empty())
        return light.lookAt->point;
    for (size_t i = 0; i < scene.objects.size(); ++i)
        if (scene.objects[i].name == light.lookAt->object) {
            const std::optional<Box> b = objectWorldBox(scene.objects[i], meshAt(meshes, i));
            if (!b || !finiteBox(*b))
                return std::nullopt;
            return 0.5 * (b->lo + b->hi);
        }
    return std::nullopt;
}

bool aimAtLookAt(Scene &scene, const MeshList &meshes)
{
    bool changed = false;
    for (Light &l : scene.lights) {
        if (!l.lookAt || !usesField(l.type, kFieldDirection) || !usesField(l.type, kFieldPosition))
            continue;
        const std::optional<Vec3> target = lookAtTarget(l, scene, meshes);
        if (!target)
            continue;
        const Vec3 aim = *target - l.position;
        const double len = glm::length(aim);
        if (!(len > 0.0) || !std::isfinite(len))
            continue;  // the light at its target: no direction to take, the old one stays
        const Vec3 direction = aim / len;
        if (direction != l.direction) {
            l.direction = direction;
            changed = true;
        }
    }
    return changed;
}

}  // namespace core
