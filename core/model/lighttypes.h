#pragma once
// Light types as data: the one table every reader of a light's type consults — the scene
// JSON reader and writer, the Lights panel (type menu, which fields it shows), the Document
// (a new light's name and defaults), the Probe panel, the variant key (its per-type counts and
// letters), the gizmos (their kind) and core::toEval (the geometry core::incidentLight reads).
// A new light type is one row here plus its geometry (docs/architecture.md "How to add a light
// type").
#include "core/model/scene.h"

#include <array>
#include <cstddef>
#include <optional>
#include <span>
#include <string_view>

namespace core {

/// The fields of core::Light a type uses (a bit set). Intensity and enabled belong to every
/// type. Cone = cutoffDeg and exponent.
enum LightField : unsigned {
    kFieldPosition = 1u << 0,
    kFieldDirection = 1u << 1,
    kFieldAttenuation = 1u << 2,
    kFieldCone = 1u << 3,
    kFieldShadows = 1u << 4,          ///< "shadows" (CONTRACT §4)
    kFieldRadius = 1u << 5,           ///< "radius": a sphere light
    kFieldAngularDiameter = 1u << 6,  ///< "angularDiameterDeg": a disc of directions
};

/// How the viewport draws and drags a light (ui/gl/gizmos): None, a marker at the position,
/// a handle with an arrow along the direction, or a marker with its cone.
enum class GizmoKind { None, Marker, Arrow, Cone };

struct LightTypeInfo
{
    LightType type;
    /// The scene format's name ("type": "spot"), also the UI's label and the default name.
    std::string_view name;
    /// Upper-case name for the GLSL: NUM_<GLSL>_LIGHTS, <GLSL>_LIGHT(i) (shaders/phongshading.glsl).
    std::string_view glsl;
    /// The variant key's letter ("A1P2D0S1").
    char keyLetter;
    unsigned fields;  ///< LightField bits
    GizmoKind gizmo;
    /// A new light of this type (Document::addLight), before it gets its name.
    Light defaults;
};

/// The table, one row per LightType in enum order (row i has type LightType(i)), kLightTypeCount
/// rows (core/model/scene.h). Lights are summed per type in this order on the GPU
/// (docs/variants.md).
std::span<const LightTypeInfo, kLightTypeCount> lightTypes();
const LightTypeInfo &lightTypeInfo(LightType type);
/// The type whose name is `name`, if any.
std::optional<LightType> lightTypeFromName(std::string_view name);
inline bool usesField(LightType type, LightField field)
{
    return (lightTypeInfo(type).fields & field) != 0;
}

}  // namespace core
