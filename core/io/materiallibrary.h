#pragma once
// The built-in material library: the 29 classic OpenGL materials of core/data/
// classic-materials.csv (the Red Book teapots.c table plus McReynolds & Blythe's SIGGRAPH '99
// table 7), compiled into the program so that a scene saying "material": "gold" means the same
// on every machine. Shininess is the CSV's value, already on OpenGL's 0–128 scale, used as the
// Phong exponent alpha unchanged (GL_SHININESS is that same exponent).
#include "core/model/scene.h"

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace core {

enum class MaterialGroup { Metals, Gems, Plastics, Rubbers };

struct LibraryMaterial
{
    Material material;    ///< name = the CSV name, lower case ("polished gold")
    MaterialGroup group;  ///< for grouping in the editor's list
    std::string source;   ///< the CSV's source column
};

/// The 29 materials in CSV order.
const std::vector<LibraryMaterial> &materialLibrary();
/// The library material whose name equals `name` ignoring ASCII case ("Gold" finds "gold").
std::optional<Material> findLibraryMaterial(std::string_view name);
/// "metals", "gems", "plastics", "rubbers".
std::string_view materialGroupName(MaterialGroup group);

}  // namespace core
