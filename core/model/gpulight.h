#pragma once
// The GPU's light layout, without GL: one std140 array of type-tagged lights, the
// `LightBlock` uniform block of shaders/phongshading.glsl. Modelled on Magnum's
// PhongLightUniform: the CPU side fills plain structs whose byte layout is the block's, and
// the renderer uploads them as they are (one uniform buffer, shared by every program).
//
// std140: a vec3 takes 16 bytes' alignment, and the scalar after it fills its fourth slot;
// a struct in an array is padded to 16 bytes. So one light is four vec4-sized rows:
//   row 0: position (vec3), type (int)        row 2: I (vec3), exponent (float)
//   row 1: s (vec3), coneChord2 (float)       row 3: attenuation (vec3), flags (int)
#include "core/model/lighttypes.h"
#include "core/model/scene.h"

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace core {

/// Bits of GpuLight::flags.
enum GpuLightFlag : std::int32_t {
    kGpuLightIsCone = 1 << 0,      ///< spot with cutoff < 180° (LightT::isCone)
    kGpuLightConeWide = 1 << 1,    ///< cutoff > 90° (LightT::coneWide)
    kGpuLightPositional = 1 << 2,  ///< l, d and f_att from the position (LightT::positional)
};

struct GpuLight
{
    float position[3];
    std::int32_t type;  ///< LightType as an int
    float s[3];         ///< normalized direction
    float coneChord2;
    float I[3];
    float exponent;
    float attenuation[3];
    std::int32_t flags;  ///< GpuLightFlag bits
};
static_assert(sizeof(GpuLight) == 64, "std140: four 16-byte rows per light");
static_assert(offsetof(GpuLight, type) == 12 && offsetof(GpuLight, s) == 16 &&
                  offsetof(GpuLight, coneChord2) == 28 && offsetof(GpuLight, I) == 32 &&
                  offsetof(GpuLight, exponent) == 44 && offsetof(GpuLight, attenuation) == 48 &&
                  offsetof(GpuLight, flags) == 60,
              "GpuLight must match the std140 layout of phongshading.glsl's struct Light");

struct GpuLights
{
    /// The enabled lights in float (core::toEval<float>, as the CPU's float path), grouped by
    /// type in lightTypes() order and in scene order within a type: the order the GPU sums
    /// them, so a specialised variant knows each light's type from its index.
    std::vector<GpuLight> lights;
    std::array<int, kLightTypeCount> first {};  ///< index of each type's first light
    std::array<int, kLightTypeCount> count {};  ///< enabled lights of each type
};

GpuLights gpuLights(const Scene &scene);

/// The index in gpuLights(scene).lights of scene.lights[sceneIndex]; −1 when it is out of
/// range or disabled (a disabled light is not in the array).
int gpuLightIndex(const Scene &scene, int sceneIndex);

}  // namespace core
