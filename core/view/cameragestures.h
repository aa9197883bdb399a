#pragma once
// The camera moves of the editor's viewport and Scene panel as plain value functions: each takes
// a camera (and the scene it looks at) and returns the moved camera; the viewport only turns
// mouse and wheel events into their arguments.
#include "core/model/meshset.h"
#include "core/model/scene.h"

namespace core {

/// Orbits the camera's eye about its target: `yawRad` about `up`, `pitchRad` about the
/// horizontal axis, keeping the angle between view direction and up within [1°, 179°] so
/// that up never becomes parallel to the view (which CONTRACT §2 rejects). The distance to the
/// target and the target stay.
Camera orbitCamera(const Camera &camera, double yawRad, double pitchRad);
/// Moves the eye along the view ray: distance · factor, at least 1e-3 (factor ≤ 0 or eye on
/// the target: unchanged).
Camera zoomCamera(const Camera &camera, double factor);
/// Moves eye and target together by `right`·R + `up`·U in the view plane (R, U the camera's
/// unit right and up vectors), in world units.
Camera panCamera(const Camera &camera, double right, double up);

/// The orthographic view (View → Orthographic, keypad 5: an editor view setting, since CONTRACT
/// §2's camera is perspective only): the camera moved back along its view axis to
/// kOrthographicStandIn times its distance to the target, its field of view narrowed so that
/// the plane through the target is framed as before. Every renderer, pick and gizmo draws
/// through this camera unchanged, and the gestures keep moving the camera itself (zooming
/// scales the view). Parallel to within the depth over the distance: a point r nearer or
/// farther than the target plane is drawn scaled by 1 ± r / (k · distance).
Camera orthographicStandIn(const Camera &camera);
inline constexpr double kOrthographicStandIn = 1000.0;

/// World length that covers `pixels` screen pixels at `point` for a view `viewHeight` pixels
/// high: pixels · 2·depth·tan(fovY/2) / viewHeight (depth along the view axis, at least 1e-6).
double worldPerPixel(const Camera &camera, const Vec3 &point, int viewHeight, double pixels);

/// Frame all: the camera looking at the centre of the world box of every object (a File
/// object by its transformed mesh positions, a builtin by its transformed box corners) from
/// its present direction (+z when eye = target), at the distance where a sphere of half the
/// box diagonal (at least 1e-3) fills the vertical field of view, plus 5 %. No object to
/// frame: the camera unchanged.
Camera frameObjects(const Scene &scene, const MeshList &meshes);
/// Frame selected: frameObjects of object `object` alone; out of range: of every object.
Camera frameObject(const Scene &scene, const MeshList &meshes, int object);

}  // namespace core
