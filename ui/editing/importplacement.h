#pragma once
// The normalise-and-frame step of File → Import Model (on by default, File → Normalise
// Imported Models turns it off; QSettings key kNormaliseImportsKey):
// - Up axis: the one the import reports (core::ModelUpAxis: glTF +Y, Collada's up_axis, FBX's
//   UpAxis, STL taken as Z-up, 3DS turned by Assimp, the rest +Y), or the one chosen under
//   File → Import Up Axis (QSettings key kImportUpAxisKey: auto, +Y, +Z), turned onto the
//   editor's +Y. Edit → Turn Upright turns a model ±90° about its X axis afterwards.
// - Size to the scene: scaled uniformly so that its largest extent is 2, the size of a
//   builtin ([−1, 1]³), whatever units the file used (glmark2's cat is 100 times that).
// - Placed beside what the scene holds (core::besideOthers): standing on the floor when there
//   is one, to the right (+X) of the other objects, a quarter of their size apart (else left,
//   behind or in front, whichever lies on the floor); bottoms level without a floor; at the
//   origin in an empty scene.
// Then ModelLoader frames everything (core::frameBox of core::sceneWorldBox, core/view) and
// selects the new object.
#include "core/io/modelimport.h"
#include "core/model/meshset.h"
#include "core/model/scene.h"

#include <string>
#include <vector>

namespace ui {

inline constexpr const char *kNormaliseImportsKey = "import/normalise";
/// QSettings key of File → Import Up Axis: "auto" (default), "+y" or "+z".
inline constexpr const char *kImportUpAxisKey = "import/upAxis";
/// QSettings key of File → Import Crease Angle: degrees in [0, 180] (default
/// core::kDefaultCreaseAngleDeg), written into the new object's geometry.creaseAngleDeg.
inline constexpr const char *kImportCreaseAngleKey = "import/creaseAngleDeg";

/// File → Import Up Axis: the model's own (Auto) or the one the user says.
enum class ImportUpAxis { Auto, PosY, PosZ };

/// The setting's value as stored ("auto", "+y", "+z"); anything else is Auto.
ImportUpAxis importUpAxisFromName(const std::string &name);
std::string importUpAxisName(ImportUpAxis option);

/// The up axis an import uses: the model's under Auto, else +Y or +Z said by the option.
core::ModelUpAxis chosenUpAxis(ImportUpAxis option, const core::ModelUpAxis &model);

/// The rotation (Transform::rotateDeg, M = Rz·Ry·Rx) that turns `axis` onto +Y: +Z by −90°
/// about X, −Z by +90°, −Y by 180°, +X by +90° about Z, −X by −90°.
glm::dvec3 uprightRotationDeg(core::ModelAxis axis);

/// Edit → Turn Upright: `t` turned by 90° (sign > 0) or −90° about the object's own X axis,
/// which M = T·Rz·Ry·Rx·S makes rotateDeg.x ± 90 (kept within (−180, 180]).
core::Transform turnedUpright(const core::Transform &t, int sign);

/// The transform of a model whose object-space bounds are [lo, hi], whose `up` axis becomes
/// +Y, imported into `scene` (whose objects and File meshes `meshes` stay as they are).
core::Transform normalisedPlacement(const core::Scene &scene, const core::MeshList &meshes,
                                    const glm::dvec3 &lo, const glm::dvec3 &hi, core::ModelAxis up);

}  // namespace ui
