#pragma once
// World-space bounds of a scene's objects for the editing side (where new lights and imported
// models go), with no GL: builtins are [−1, 1]³ (the plane flat in y), File objects their mesh
// positions, both through the object's transform (corners of the object box).
#include "core/model/mesh.h"
#include "core/model/scene.h"

#include <vector>

namespace ui {

/// The world box of `object` (mesh: its File geometry, may be null); false when there is
/// nothing to bound.
bool objectWorldBox(const core::Object &object, const core::Mesh *mesh, glm::dvec3 &lo, glm::dvec3 &hi);
/// The world box of every object (index = mesh index); false for an empty scene.
bool sceneWorldBox(const core::Scene &scene, const std::vector<core::Mesh> &meshes, glm::dvec3 &lo,
                   glm::dvec3 &hi);

}  // namespace ui
