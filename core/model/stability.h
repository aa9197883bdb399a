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

/// Shininess α above which the GLSL highlight first deviates by more than 1/255 from double
/// (phong-bench numerics, sweep "alpha"; the C++ float limit is 5.6e9).
inline constexpr double kStableShininessMax = 1e8;
/// Spot exponent above which the GLSL lobe first deviates by more than 1/255 (sweep "exponent").
inline constexpr double kStableSpotExponentMax = 1e8;
/// A spot cutoff in (0°, this) is a cone float cannot resolve to 1 % (sweep "cutoff": the
/// first deviation past 1/255 at 1e-6° in both C++ float and GLSL, 1e-4° still agrees).
/// 0° itself is exact (only the axis is lit).
inline constexpr double kStableCutoffMinDeg = 1e-4;
/// 180° − cutoff in (0°, this): the dark cone behind the spot is too narrow for float
/// (sweep "cutoff_180_minus"); 180° itself is exact (a point light).
inline constexpr double kStableCutoffBehindMinDeg = 1e-4;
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

} // namespace core
