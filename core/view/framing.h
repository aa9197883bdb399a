#pragma once
// The camera fitted to a box: File → Import Model frames the new model, or the whole scene
// when it normalised the import (ui::ModelLoader). Frame all / frame selected are
// cameragestures.h's frameObjects / frameObject.
#include "core/model/scene.h"
#include "core/view/scenebounds.h"

namespace core {

/// The camera moved along its current view direction (−z when eye = target) so that the
/// bounding sphere of `box` fills the vertical field of view with a 10 % margin: target = the
/// centre c, eye = c − d·dir with d = 1.1 · r / sin(fovY/2), r = half the diagonal (at least
/// 1e-6). `up` is kept (replaced by +z or +y if it is parallel to the view).
Camera frameBox(const Camera &camera, const Box &box);

/// The six views along the axes (Blender's numeric keypad 1, 3, 7 and, with Ctrl, the opposite):
/// the eye on the axis through the target, on the side named (Front: +Z, Right: +X, Top: +Y).
enum class AxisView { Front, Back, Right, Left, Top, Bottom };
/// `camera` turned to `view`: target and field of view kept, the eye at the same distance
/// (4 when eye = target) on that side; up +Y, or −Z looking down (Top) and +Z looking up
/// (Bottom), so that the front stays at the bottom of the picture seen from above.
Camera axisView(const Camera &camera, AxisView view);

}  // namespace core
