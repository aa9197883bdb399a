#pragma once
// The scenes the editor offers under File → New from Preset, as plain values. The first is the
// default scene (core::defaultScene); the others show one part of the lecture each.
#include "core/model/scene.h"

#include <string_view>
#include <vector>

namespace core {

struct ScenePreset
{
    std::string_view name;  ///< as the menu shows it ("Cornell box")
    std::string_view what;  ///< one sentence: what the scene shows
    Scene (*make)();
};

/// Every preset scene, in menu order.
const std::vector<ScenePreset> &scenePresets();

/// The Cornell box (Goral, Torrance, Greenberg & Battaile 1984): a white room open towards the
/// camera, its left wall red and its right wall green, a tall box and a ball on the floor, a
/// sphere light (R = 0.12) under the ceiling, global illumination with 4 bounces, sRGB output.
/// Under the global model the red wall bleeds red onto the white floor and the box beside it;
/// the local model shows none of it. Its ambient light is present but disabled: enable it to
/// compare the lecture's stand-in with the computed interreflection (docs/tradeoff.md).
Scene cornellBoxScene();

}  // namespace core
