#pragma once
// The normalise-and-frame step of File → Import Model (on by default, File → Normalise
// Imported Models turns it off; QSettings key kNormaliseImportsKey):
// - Z-up detection: 3DS and STL files are Z-up by the convention of the tools that write them
//   (3ds Max, CAD); they are turned −90° about X so that their +Z becomes the editor's +Y.
//   Other formats are Y-up or are converted by Assimp itself (Collada's and FBX's up axis).
// - Size to the scene: scaled uniformly so that its largest extent is 2, the size of a
//   builtin ([−1, 1]³), whatever units the file used (glmark2's cat is 100 times that).
// - Placed beside what the scene holds (core::besideOthers): standing on the floor when there
//   is one, to the right (+X) of the other objects, a quarter of their size apart (else left,
//   behind or in front, whichever lies on the floor); bottoms level without a floor; at the
//   origin in an empty scene.
// Then ModelLoader frames everything (core::frameBox of core::sceneWorldBox, core/view) and
// selects the new object.
#include "core/model/meshset.h"
#include "core/model/scene.h"

#include <string>
#include <vector>

namespace ui {

inline constexpr const char *kNormaliseImportsKey = "import/normalise";

/// True for the formats treated as Z-up (by extension, case-insensitive: .3ds, .stl).
bool isZUpFormat(const std::string &path);

/// The transform of a model whose object-space bounds are [lo, hi], imported from `path`
/// into `scene` (whose objects and File meshes `meshes` stay as they are).
core::Transform normalisedPlacement(const core::Scene &scene, const core::MeshList &meshes,
                                    const glm::dvec3 &lo, const glm::dvec3 &hi, const std::string &path);

}  // namespace ui
