#include "core/io/materiallibrary.h"

namespace core {

namespace {

struct CsvRow
{
    const char *name;
    double v[10];  // ka rgb, kd rgb, ks rgb, shininess
    const char *source;
};

constexpr CsvRow kRows[] = {
#include "core/io/classicmaterials.inc"
};

/// Every library name ends in its group's noun or is one of the listed gems; the rest are
/// metals (brass, bronze, chrome, copper, gold, silver, pewter and the polished ones).
MaterialGroup groupOf(std::string_view name)
{
    auto endsWith = [&](std::string_view suffix) {
        return name.size() >= suffix.size() && name.substr(name.size() - suffix.size()) == suffix;
    };
    if (endsWith("plastic"))
        return MaterialGroup::Plastics;
    if (endsWith("rubber"))
        return MaterialGroup::Rubbers;
    for (std::string_view gem : {"emerald", "jade", "obsidian", "pearl", "ruby", "turquoise"})
        if (name == gem)
            return MaterialGroup::Gems;
    return MaterialGroup::Metals;
}

bool equalsIgnoringCase(std::string_view a, std::string_view b)
{
    if (a.size() != b.size())
        return false;
    for (size_t i = 0; i < a.size(); ++i) {
        auto lower = [](char c) { return c >= 'A' && c <= 'Z' ? static_cast<char>(c - 'A' + 'a') : c; };
        if (lower(a[i]) != lower(b[i]))
            return false;
    }
    return true;
}

}  // namespace

const std::vector<LibraryMaterial> &materialLibrary()
{
    static const std::vector<LibraryMaterial> library = [] {
        std::vector<LibraryMaterial> out;
        for (const CsvRow &r : kRows) {
            Material m;
            m.name = r.name;
            m.ka = Color(r.v[0], r.v[1], r.v[2]);
            m.kd = Color(r.v[3], r.v[4], r.v[5]);
            m.ks = Color(r.v[6], r.v[7], r.v[8]);
            m.shininess = r.v[9];
            out.push_back(LibraryMaterial {m, groupOf(r.name), r.source});
        }
        return out;
    }();
    return library;
}

std::optional<Material> findLibraryMaterial(std::string_view name)
{
    for (const LibraryMaterial &entry : materialLibrary())
        if (equalsIgnoringCase(entry.material.name, name))
            return entry.material;
    return std::nullopt;
}

std::string_view materialGroupName(MaterialGroup group)
{
    switch (group) {
    case MaterialGroup::Metals:
        return "metals";
    case MaterialGroup::Gems:
        return "gems";
    case MaterialGroup::Plastics:
        return "plastics";
    case MaterialGroup::Rubbers:
        return "rubbers";
    }
    return "metals";
}

}  // namespace core
