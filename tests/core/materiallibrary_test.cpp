// The built-in library equals core/data/classic-materials.csv row by row (the CSV is parsed
// here at test time, independently of the CMake code that compiles it in).
#include "core/io/materiallibrary.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

namespace {

struct CsvRow
{
    std::vector<std::string> fields;
};

std::vector<CsvRow> readCsv()
{
    std::ifstream in(std::string(PHONG_SOURCE_DIR) + "/core/data/classic-materials.csv");
    EXPECT_TRUE(in.good());
    std::vector<CsvRow> rows;
    std::string line;
    std::getline(in, line);  // header
    while (std::getline(in, line)) {
        if (!line.empty() && line.back() == '\r')
            line.pop_back();
        if (line.empty())
            continue;
        CsvRow row;
        std::stringstream ss(line);
        std::string field;
        while (std::getline(ss, field, ','))
            row.fields.push_back(field);
        rows.push_back(row);
    }
    return rows;
}

double num(const std::string &s)
{
    return std::strtod(s.c_str(), nullptr);
}

}  // namespace

TEST(MaterialLibrary, equalsTheCsvRowByRow)
{
    const std::vector<CsvRow> rows = readCsv();
    const auto &lib = core::materialLibrary();
    ASSERT_EQ(rows.size(), 29u);
    ASSERT_EQ(lib.size(), rows.size());
    for (size_t i = 0; i < rows.size(); ++i) {
        const auto &f = rows[i].fields;
        ASSERT_EQ(f.size(), 12u);
        const core::Material &m = lib[i].material;
        SCOPED_TRACE(f[0]);
        EXPECT_EQ(m.name, f[0]);
        EXPECT_EQ(m.ka, core::Color(num(f[1]), num(f[2]), num(f[3])));
        EXPECT_EQ(m.kd, core::Color(num(f[4]), num(f[5]), num(f[6])));
        EXPECT_EQ(m.ks, core::Color(num(f[7]), num(f[8]), num(f[9])));
        // OpenGL's 0–128 shininess is the Phong exponent itself: used unchanged.
        EXPECT_EQ(m.shininess, num(f[10]));
        EXPECT_EQ(lib[i].source, f[11]);
    }
}

TEST(MaterialLibrary, everyEntryIsAValidMaterialWithAUniqueName)
{
    std::set<std::string> names;
    for (const auto &e : core::materialLibrary()) {
        const core::Material &m = e.material;
        EXPECT_TRUE(names.insert(m.name).second) << m.name;
        for (const core::Color &c : {m.ka, m.kd, m.ks})
            for (int k = 0; k < 3; ++k) {
                EXPECT_GE(c[k], 0.0) << m.name;
                EXPECT_LE(c[k], 1.0) << m.name;
            }
        EXPECT_GT(m.shininess, 0.0) << m.name;
        EXPECT_LE(m.shininess, 128.0) << m.name;
    }
}

TEST(MaterialLibrary, groupsAreMetalsGemsPlasticsRubbers)
{
    std::map<core::MaterialGroup, std::set<std::string>> byGroup;
    for (const auto &e : core::materialLibrary())
        byGroup[e.group].insert(e.material.name);
    const std::set<std::string> metals = {
        "brass",           "bronze",          "chrome",        "copper",          "gold",  "silver",
        "polished bronze", "polished copper", "polished gold", "polished silver", "pewter"};
    const std::set<std::string> gems = {"emerald", "jade", "obsidian", "pearl", "ruby", "turquoise"};
    EXPECT_EQ(byGroup[core::MaterialGroup::Metals], metals);
    EXPECT_EQ(byGroup[core::MaterialGroup::Gems], gems);
    EXPECT_EQ(byGroup[core::MaterialGroup::Plastics].size(), 6u);
    EXPECT_EQ(byGroup[core::MaterialGroup::Rubbers].size(), 6u);
    for (const std::string &n : byGroup[core::MaterialGroup::Plastics])
        EXPECT_NE(n.find("plastic"), std::string::npos);
    for (const std::string &n : byGroup[core::MaterialGroup::Rubbers])
        EXPECT_NE(n.find("rubber"), std::string::npos);
    EXPECT_EQ(core::materialGroupName(core::MaterialGroup::Metals), "metals");
    EXPECT_EQ(core::materialGroupName(core::MaterialGroup::Gems), "gems");
    EXPECT_EQ(core::materialGroupName(core::MaterialGroup::Plastics), "plastics");
    EXPECT_EQ(core::materialGroupName(core::MaterialGroup::Rubbers), "rubbers");
}

TEST(MaterialLibrary, lookupIgnoresCaseButNotSpelling)
{
    const auto gold = core::findLibraryMaterial("gold");
    ASSERT_TRUE(gold.has_value());
    EXPECT_EQ(gold->kd, core::Color(0.75164, 0.60648, 0.22648));
    EXPECT_EQ(gold->shininess, 51.2);
    EXPECT_EQ(core::findLibraryMaterial("GOLD"), gold);
    EXPECT_EQ(core::findLibraryMaterial("Polished Silver")->name, "polished silver");
    EXPECT_FALSE(core::findLibraryMaterial("gold ").has_value());
    EXPECT_FALSE(core::findLibraryMaterial("polishedsilver").has_value());
    EXPECT_FALSE(core::findLibraryMaterial("").has_value());
    EXPECT_FALSE(core::findLibraryMaterial("unobtainium").has_value());
}

TEST(MaterialLibrary, metalsAreShinierThanRubbersAsTheLectureSays)
{
    // Lecture guidance: alpha 5–10 looks like plastic/rubber, 100–200 like metal; the classic
    // table keeps every rubber at 10 and every polished metal above 50.
    for (const auto &e : core::materialLibrary()) {
        if (e.group == core::MaterialGroup::Rubbers) {
            EXPECT_EQ(e.material.shininess, 10.0) << e.material.name;
        }
        if (e.material.name.rfind("polished", 0) == 0) {
            EXPECT_GT(e.material.shininess, 50.0) << e.material.name;
        }
    }
}
