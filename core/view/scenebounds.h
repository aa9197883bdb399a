#pragma once
// Boxes and spheres around a scene's objects, and the clip planes that fit them, with no GL:
// where new lights and imported models go (the editor's document), how far a directional
// light's gizmo sits, and the near and far planes of the GL renderer. A builtin is bounded by
// its object box ([−1, 1]³, the plane flat in y), a File object by its mesh positions; a world
// box is the box around the eight transformed corners of the object box.
#include "core/model/meshset.h"
#include "core/model/scene.h"

#include <optional>

namespace core {

/// An axis-aligned box, lo ≤ hi in each coordinate.
struct Box
{
    Vec3 lo {0.0};
    Vec3 hi {0.0};
};

/// The object-space box of `object` (`mesh`: its File geometry, may be null); nullopt when
/// there is nothing to bound (a File object without a mesh, or with an empty one).
std::optional<Box> objectBox(const Object &object, const Mesh *mesh);
/// The world box of `object`: the box around the corners of objectBox through its transform.
std::optional<Box> objectWorldBox(const Object &object, const Mesh *mesh);
/// The box around the world box of every object (mesh of object k: meshAt(meshes, k));
/// nullopt when no object has one.
std::optional<Box> sceneWorldBox(const Scene &scene, const MeshList &meshes);

/// The objects' world bounding sphere: the centre of sceneWorldBox, radius half its diagonal
/// (at least 1e-3); no box (or one of infinite size): the camera target with radius 1.
struct SceneSphere
{
    Vec3 centre {0.0};
    double radius = 1.0;
};
SceneSphere sceneSphere(const Scene &scene, const MeshList &meshes);

/// Clip planes chosen from the scene: the view-space depth range of the objects' world
/// bounding boxes, widened by 1 % each way; near is at least far · 1e-4 (the eye may sit
/// inside the bounds) so a 24-bit depth buffer keeps its resolution. Nothing in front of the
/// eye gives [0.1, 100].
struct ClipPlanes
{
    double zNear = 0.1;
    double zFar = 100.0;
};
ClipPlanes clipPlanes(const Scene &scene, const MeshList &meshes);

}  // namespace core
