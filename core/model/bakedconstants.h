#pragma once
// Baked constants: a scene's constant values written into the program as GLSL `const`.
// llvmpipe (Mesa 22.3, the renderer of the build machines) turns every uniform scalar a
// fragment shader reads into a bounds-checked 8-lane gather, about 0.05 ms a frame each at
// 800x600; a compile-time constant costs nothing (glmark2's shaders read no uniforms in the
// fragment stage). So a specialised program can also carry the scene's lights and an
// object's material as constants; ui::GlRenderer puts these #defines after the variant's and
// phongshading.glsl declares `const` instead of `uniform` where they are present. The
// literals round-trip exactly (shortest form that parses back to the same float), so the
// image is the uniform program's, bit for bit (tests/gl/baked_test.cpp).
#include "core/model/gpulight.h"
#include "core/model/phongshading.h"

#include <optional>
#include <string>

namespace core {

/// The shortest GLSL float literal that reads back as exactly x ("1.0", "0.1", "1e+10",
/// "-0.0"); nullopt for infinities and NaN (GLSL has no literal for them).
std::optional<std::string> glslFloatLiteral(float x);

/// The ambient term every ambient light adds, k_a ⊙ ΣI_a, summed in core::gpuLights' order in
/// float as the shader summed it before (one vec3 uniform or constant instead of k_a and
/// three scalars per ambient light).
glm::vec3 ambientTerm(const MaterialT<float> &m, const GpuLights &lights);

/// `#define BAKED_LIGHTS Light[N](Light(…), …)` for the light array (non-ambient lights
/// included as they sit in the array; ambient ones are read through ambientTerm); "" when
/// there are no lights or a value has no literal (then the lights stay a uniform block).
std::string glslBakedLights(const GpuLights &lights);

/// `#define BAKED_MATERIAL` with BAKED_KD, BAKED_KS, BAKED_ALPHA and BAKED_AMBIENT (the
/// ambientTerm of this material and these lights); "" when a value has no literal.
std::string glslBakedMaterial(const MaterialT<float> &m, const glm::vec3 &ambient);

/// `#define BAKED_EYE vec3(…)`: the eye of the frame (the fragment stage's v = eye − p reads
/// three uniform scalars per pixel otherwise); "" when a coordinate has no literal. A program
/// with it is specialised to one camera position, so the renderer keeps the program without
/// it to draw with while the camera moves (ui::GlRenderer::programFor's fallback).
std::string glslBakedEye(const glm::vec3 &eye);

}  // namespace core
