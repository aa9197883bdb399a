#pragma once
// Where a scene value leaves the range in which the GPU's float evaluation stays within one
// 8-bit level of the double ground truth (docs/numerics.md, "Measured float-vs-double limits"
// and "GLSL"). The editor warns — it does not refuse — when a value passes one of these limits:
// the value is valid by CONTRACT §2 and is rendered, but the viewport may show it differently
// from `phong-render --backend cpu`.
#include "core/model/scene.h"

#include <string>
#include <vector>

namespace core {

/// Shininess α up to which the GLSL highlight was measured within 1/255 of double
/// (`phong-bench numerics`, sweep "alpha": 3.4e-3 at 1e10, 5.0e-3 at 1.8e10; the C++ float
/// sweep first passes 1/255 at 5.6e9).
inline constexpr double kStableShininessMax = 1e10;
/// Spot exponent up to which the GLSL lobe was measured within 1/255 (sweep "exponent": never
/// passed up to its end, 1e12, 3.5e-3 there; the C++ float sweep passes 1/255 at 1.8e10).
inline constexpr double kStableSpotExponentMax = 1e12;
/// A spot cutoff in (0°, this) is a cone the GLSL cannot resolve to 1 % (sweep "cutoff":
/// 1.2e-7 at 3.16e-5°, the cone lost at 1.78e-5°; the C++ float sweep loses it at 1e-4°).
/// 0° itself is exact (only the axis is lit).
inline constexpr double kStableCutoffMinDeg = 3.16e-5;
/// 180° − cutoff in (0°, this): the dark cone behind the spot is too narrow for the GLSL
/// (sweep "cutoff_180_minus": fine at 3.16e-5°, lost at 1.78e-5°; C++ float at 1e-4°);
/// 180° itself is exact (a point light).
inline constexpr double kStableCutoffBehindMinDeg = 3.16e-5;
/// Intensity channels above float's largest value (3.4e38) are +inf in float: the first
/// deviation of sweep "intensity" (1e39).
inline constexpr double kStableIntensityMax = 3.4028234663852886e38;
/// Float's smallest normal value: a positive attenuation coefficient below it is subnormal
/// or 0 in float (sweep "distance_c_scaled" fails from c = 1e-44), and an attenuation factor
/// below it underflows (the light is black in float, not quite in double).
inline constexpr double kFloatMinNormal = 1.1754943508222875e-38;

struct StabilityWarning
{
    std::string path;     ///< the value's place in the scene file, e.g. "objects[0].material.shininess"
    std::string message;  ///< one line: what passes which limit and what the viewport does then
};

/// Every value of `scene` outside its stable range, in scene-file order (objects, then lights):
/// - objects[i].material.shininess > kStableShininessMax;
/// - lights[j].intensity with a channel > kStableIntensityMax;
/// - an ambient light whose ka ⊙ I alone is ≥ 1 in every channel of every object (clamping
///   hides all shading: every object is flat at full brightness);
/// - spot lights[j].exponent > kStableSpotExponentMax (only for a cone, cutoff < 180°);
/// - spot lights[j].cutoffDeg in (0, kStableCutoffMinDeg) or in (180 − kStableCutoffBehindMinDeg, 180);
/// - point/spot lights[j].attenuation with b or c in (0, kFloatMinNormal);
/// - point/spot lights[j].position so far from every object's centre that the attenuation
///   1/(a + b·d + c·d²) < kFloatMinNormal at the nearest one (it underflows in float).
std::vector<StabilityWarning> stabilityWarnings(const Scene &scene);

}  // namespace core
