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

}  // namespace core
