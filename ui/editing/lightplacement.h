#pragma once
// Where a new light goes and what it is called, so that a user who adds lights sees each one
// and can tell them apart: point and spot lights sit beside the subject (the selected object,
// else the objects standing on the floor: core::placementSubject) and towards the eye, each
// new one a further 100° around the view axis, well inside the default view (80 % of the
// frustum at aspect 4:3) and outside every object; a spot stands far enough back that its
// cone covers the subject, and aims at it; a directional light's handle (centre − 1.6·r·s, see
// gizmoAnchor) is placed the same way.
// Names are unique in the scene ("Point 2", "Key copy 2").
#include "core/model/meshset.h"
#include "core/model/scene.h"

#include <string>
#include <vector>

namespace ui {

/// Whether placeNewLight places a light of `type`: it has a position or a direction
/// (core::lightTypes()' fields; an ambient light has neither).
bool isPlaced(core::LightType type);

/// `light` (type and intensity already set) with position/direction chosen as above for the
/// `ordinal`-th light added (0, 1, …).
/// `meshes`: the File meshes (index = object index), for the scene's bounds; `selected`: the
/// selected object (−1: none).
core::Light placeNewLight(core::Light light, const core::Scene &scene, const core::MeshList &meshes,
                          int ordinal, int selected = -1);
/// `base` if no item (a light or an object) has that name, else "base 2", "base 3", … the
/// first free one.
template<typename Named>
std::string uniqueName(const std::vector<Named> &items, const std::string &base)
{
    const auto taken = [&](const std::string &name) {
        for (const Named &item : items)
            if (item.name == name)
                return true;
        return false;
    };
    std::string candidate = base;
    for (int n = 2; taken(candidate); ++n)
        candidate = base + " " + std::to_string(n);
    return candidate;
}
inline std::string uniqueLightName(const core::Scene &scene, const std::string &base)
{
    return uniqueName(scene.lights, base);
}
/// True when world point `p` projects inside `fraction` of the camera's view (aspect 4:3) and
/// lies in front of the eye.
bool insideView(const core::Camera &camera, const glm::dvec3 &p, double fraction = 0.8);

}  // namespace ui
