#include "core/model/lighttypes.h"

namespace core {

namespace {

Light makeDefaults(LightType type, Color intensity, Vec3 position, Vec3 direction, Vec3 attenuation,
                   double cutoffDeg, double exponent)
{
    Light l;
    l.type = type;
    l.intensity = intensity;
    l.position = position;
    l.direction = direction;
    l.attenuation = attenuation;
    l.cutoffDeg = cutoffDeg;
    l.exponent = exponent;
    return l;
}

const Light kBase;  // the contract's field defaults

const auto kTable = std::to_array<LightTypeInfo>({
    {LightType::Ambient, "ambient", "AMBIENT", 'A', 0u, GizmoKind::None,
     makeDefaults(LightType::Ambient, Color(0.2), kBase.position, kBase.direction, kBase.attenuation,
                  kBase.cutoffDeg, kBase.exponent)},
    {LightType::Point, "point", "POINT", 'P',
     kFieldPosition | kFieldAttenuation | kFieldShadows | kFieldRadius, GizmoKind::Marker,
     makeDefaults(LightType::Point, kBase.intensity, Vec3(2.0, 2.0, 3.0), kBase.direction, kBase.attenuation,
                  kBase.cutoffDeg, kBase.exponent)},
    {LightType::Directional, "directional", "DIRECTIONAL", 'D',
     kFieldDirection | kFieldShadows | kFieldAngularDiameter, GizmoKind::Arrow,
     makeDefaults(LightType::Directional, Color(0.5), kBase.position, Vec3(-1.0, -1.0, -1.0),
                  kBase.attenuation, kBase.cutoffDeg, kBase.exponent)},
    {LightType::Spot, "spot", "SPOT", 'S',
     kFieldPosition | kFieldDirection | kFieldAttenuation | kFieldCone | kFieldShadows | kFieldRadius,
     GizmoKind::Cone,
     makeDefaults(LightType::Spot, kBase.intensity, Vec3(0.0, 3.0, 0.0), Vec3(0.0, -1.0, 0.0),
                  Vec3(1.0, 0.0, 0.1), 30.0, 8.0)},
});
static_assert(std::tuple_size_v<decltype(kTable)> == kLightTypeCount, "one row per LightType");

}  // namespace

std::span<const LightTypeInfo, kLightTypeCount> lightTypes()
{
    return kTable;
}

const LightTypeInfo &lightTypeInfo(LightType type)
{
    const auto i = static_cast<std::size_t>(type);
    return kTable[i < kLightTypeCount ? i : std::size_t(LightType::Point)];
}

std::optional<LightType> lightTypeFromName(std::string_view name)
{
    for (const LightTypeInfo &info : kTable)
        if (info.name == name)
            return info.type;
    return std::nullopt;
}

}  // namespace core
