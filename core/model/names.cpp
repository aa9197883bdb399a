#include "core/model/names.h"

#include "core/model/lighttypes.h"

#include <array>

namespace core {

namespace {

constexpr EnumName<Reflection> kReflections[] = {{Reflection::Phong, "phong"},
                                                 {Reflection::BlinnPhong, "blinn-phong"}};
constexpr EnumName<Interpolation> kInterpolations[] = {
    {Interpolation::Flat, "flat"}, {Interpolation::Gouraud, "gouraud"}, {Interpolation::Phong, "phong"}};
constexpr EnumName<Encoding> kEncodings[] = {{Encoding::Direct, "direct"}, {Encoding::Srgb, "srgb"}};
constexpr EnumName<GeometryKind> kBuiltins[] = {
    {GeometryKind::Sphere, "sphere"}, {GeometryKind::Plane, "plane"}, {GeometryKind::Cube, "cube"}};
constexpr EnumName<TermView> kTermViews[] = {{TermView::Combined, "combined"},
                                             {TermView::Ambient, "ambient"},
                                             {TermView::Diffuse, "diffuse"},
                                             {TermView::Specular, "specular"},
                                             {TermView::Visibility, "visibility"}};
constexpr EnumName<IlluminationModel> kIlluminationModels[] = {{IlluminationModel::Local, "local"},
                                                               {IlluminationModel::Global, "global"}};

/// LightType's names are the light-type table's (lighttypes.cpp), in the same order.
std::array<EnumName<LightType>, kLightTypeCount> lightTypeNames()
{
    std::array<EnumName<LightType>, kLightTypeCount> names {};
    for (size_t i = 0; i < kLightTypeCount; ++i)
        names[i] = {lightTypes()[i].type, lightTypes()[i].name};
    return names;
}

}  // namespace

template<>
std::span<const EnumName<Reflection>> enumNames<Reflection>()
{
    return kReflections;
}

template<>
std::span<const EnumName<Interpolation>> enumNames<Interpolation>()
{
    return kInterpolations;
}

template<>
std::span<const EnumName<Encoding>> enumNames<Encoding>()
{
    return kEncodings;
}

template<>
std::span<const EnumName<GeometryKind>> enumNames<GeometryKind>()
{
    return kBuiltins;
}

template<>
std::span<const EnumName<TermView>> enumNames<TermView>()
{
    return kTermViews;
}

template<>
std::span<const EnumName<IlluminationModel>> enumNames<IlluminationModel>()
{
    return kIlluminationModels;
}

template<>
std::span<const EnumName<LightType>> enumNames<LightType>()
{
    static const std::array<EnumName<LightType>, kLightTypeCount> names = lightTypeNames();
    return names;
}

}  // namespace core
