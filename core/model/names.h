#pragma once
// One names table for every enum of the domain: the words the scene file, the commands'
// options, the CSV columns and the panels use for a value ("blinn-phong", "gouraud", "srgb",
// "sphere", "specular", "spot"). Every enum ↔ string mapping reads these tables; the light
// types' names come from their own table (lighttypes.h). The shader-variant key spells
// Blinn-Phong "blinn" ('-' separates its parts) and says so where it does.
#include "core/model/scene.h"

#include <optional>
#include <span>
#include <string>
#include <string_view>

namespace core {

template<typename Enum>
struct EnumName
{
    Enum value;
    std::string_view name;
};

/// The table of an enum, in enum order: Reflection {phong, blinn-phong}, Interpolation {flat,
/// gouraud, phong}, Encoding {direct, srgb}, GeometryKind's builtins {sphere, plane, cube}
/// (File has no name: a file geometry is written as its path), TermView {combined, ambient,
/// diffuse, specular, visibility}, LightType {ambient, point, directional, spot}, IlluminationModel {local,
/// global}.
template<typename Enum>
std::span<const EnumName<Enum>> enumNames();

template<>
std::span<const EnumName<Reflection>> enumNames<Reflection>();
template<>
std::span<const EnumName<Interpolation>> enumNames<Interpolation>();
template<>
std::span<const EnumName<Encoding>> enumNames<Encoding>();
template<>
std::span<const EnumName<GeometryKind>> enumNames<GeometryKind>();
template<>
std::span<const EnumName<TermView>> enumNames<TermView>();
template<>
std::span<const EnumName<LightType>> enumNames<LightType>();
template<>
std::span<const EnumName<IlluminationModel>> enumNames<IlluminationModel>();

/// The name of `e`; "" for a value the table has no row for (GeometryKind::File).
template<typename Enum>
std::string_view nameOf(Enum e)
{
    for (const EnumName<Enum> &n : enumNames<Enum>())
        if (n.value == e)
            return n.name;
    return {};
}

/// The value named `name` exactly (case matters), if any.
template<typename Enum>
std::optional<Enum> fromName(std::string_view name)
{
    for (const EnumName<Enum> &n : enumNames<Enum>())
        if (n.name == name)
            return n.value;
    return std::nullopt;
}

/// The names as a list for a message: `"a", "b" or "c"` (quote '"'), `a, b or c` (quote 0).
template<typename Enum>
std::string expectedNames(char quote = '"')
{
    const auto names = enumNames<Enum>();
    std::string out;
    for (size_t i = 0; i < names.size(); ++i) {
        if (i > 0)
            out += i + 1 == names.size() ? " or " : ", ";
        if (quote)
            out += quote;
        out += names[i].name;
        if (quote)
            out += quote;
    }
    return out;
}

}  // namespace core
