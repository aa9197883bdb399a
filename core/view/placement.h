#pragma once
// Where new things go, so that they appear where a user wants them (docs/user-guide.md,
// "Where new things appear"), with no Qt and no GL:
// - the floor: the scene's widest builtin plane that faces up, when every other object stands
//   on or above it;
// - the subject: what a new light is for (the selected object, else every object but the
//   floor, else the whole scene), as a bounding sphere;
// - beside the others: where an object of a given world box goes, standing on the floor when
//   there is one, to the right of (else left of, behind or in front of) the other objects,
//   on the floor where it fits.
#include "core/model/meshset.h"
#include "core/model/scene.h"
#include "core/view/scenebounds.h"

#include <optional>
#include <vector>

namespace core {

/// The index of the object a user sees as the floor: a builtin plane whose world normal is
/// within 30° of +Y and whose world box is the widest of those, with every other object's
/// box bottom no lower than its top (up to 1 % of its size). nullopt when there is none.
std::optional<size_t> floorObject(const Scene &scene, const MeshList &meshes);

/// The box around the world boxes of every object but `skip` (nullopt: none skipped).
std::optional<Box> worldBoxWithout(const Scene &scene, const MeshList &meshes, std::optional<size_t> skip);

/// The bounding sphere of what a new light is for: the selected object (`selected` ≥ 0),
/// else every object but the floor, else the whole scene (sceneSphere).
SceneSphere placementSubject(const Scene &scene, const MeshList &meshes, int selected);

/// The offset to add to the translation of an object whose world box is now `box`, so that
/// it stands beside the others: its bottom on the floor's top when there is a floor, else
/// level with the others' bottom; to the right (+X) of the other objects (the floor excluded),
/// a quarter of their size apart, else left of, behind or in front of them, the first of those
/// whose box lies on the floor; centred at the origin (on the floor) when there are no others.
/// `skip`: an object not to count (the one being placed, when it is in `scene` already).
Vec3 besideOthers(const Scene &scene, const MeshList &meshes, const Box &box,
                  std::optional<size_t> skip = std::nullopt);

/// The objects' world boxes and the floor's top, found once for many points (a new light's
/// candidate places).
class Obstacles
{
public:
    Obstacles(const Scene &scene, const MeshList &meshes);
    /// Whether `p` lies outside every object's world box grown by `margin`, and above the
    /// floor's top by `margin` when there is a floor.
    bool outside(const Vec3 &p, double margin) const;

private:
    std::vector<Box> m_boxes;  ///< every object's but the floor's
    std::optional<double> m_floorTop;
};

/// Obstacles(scene, meshes).outside(p, margin), for one point.
bool outsideObjects(const Scene &scene, const MeshList &meshes, const Vec3 &p, double margin);

/// The point light `light`'s lookAt names: the centre of the world box of the first object
/// of that name, else the point; nullopt without a lookAt, or when the object is not found.
std::optional<Vec3> lookAtTarget(const Light &light, const Scene &scene, const MeshList &meshes);

/// Re-aims every light that has a lookAt and a direction (spots): direction = the unit vector
/// from its position to lookAtTarget, where that is defined and not the position itself.
/// True when a direction changed. The editor's document calls it after every edit, so a spot
/// follows its target as either moves.
bool aimAtLookAt(Scene &scene, const MeshList &meshes);

}  // namespace core
