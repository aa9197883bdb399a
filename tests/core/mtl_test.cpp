// Wavefront MTL: exact round trips, the library survives MTL, bad input names its line.
#include "core/io/materiallibrary.h"
#include "core/io/mtl.h"
#include "support/testfiles.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <string>

#include <unistd.h>

namespace fs = std::filesystem;
using core::Material;
using core::parseMtl;
using core::writeMtl;

namespace {

fs::path scratchDir()
{
    static const fs::path dir = testfiles::makeScratchDir("phong-mtl-");
    return dir;
}

/// Removes the scratch folder when the whole run ends.
[[maybe_unused]] ::testing::Environment *const kScratchCleanup =
    ::testing::AddGlobalTestEnvironment(new testfiles::RemoveAtEnd(scratchDir));

Material make(const std::string &name, core::Color ka, core::Color kd, core::Color ks, double ns)
{
    Material m;
    m.name = name;
    m.ka = ka;
    m.kd = kd;
    m.ks = ks;
    m.shininess = ns;
    return m;
}

/// parseMtl must fail with "line N" and a reason containing `part`.
void expectLineError(const std::string &text, int line, const std::string &part)
{
    SCOPED_TRACE(text);
    auto r = parseMtl(text, "test.mtl");
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error().file, "test.mtl");
    EXPECT_EQ(r.error().where, "line " + std::to_string(line));
    EXPECT_NE(r.error().reason.find(part), std::string::npos) << r.error().reason;
}

}  // namespace

TEST(Mtl, roundTripKeepsEveryValueExactly)
{
    std::mt19937_64 rng(42);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    std::vector<Material> in;
    for (int i = 0; i < 200; ++i)
        in.push_back(make("random " + std::to_string(i), {unit(rng), unit(rng), unit(rng)},
                          {unit(rng), unit(rng), unit(rng)}, {unit(rng), unit(rng), unit(rng)},
                          unit(rng) * 1000.0));
    // Values that printing with too few digits, or in fixed notation, would change.
    in.push_back(make("awkward", {0.1, 1.0 / 3.0, std::numeric_limits<double>::denorm_min()},
                      {1e-300, 0.0, std::nextafter(1.0, 2.0)}, {123456789.125, 5e-324, 0.7}, 1e6));
    auto out = parseMtl(writeMtl(in));
    ASSERT_TRUE(out.ok()) << out.error().message();
    ASSERT_EQ(out.value().size(), in.size());
    for (size_t i = 0; i < in.size(); ++i)
        EXPECT_EQ(out.value()[i], in[i]) << in[i].name;
}

TEST(Mtl, everyLibraryMaterialSurvivesMtl)
{
    std::vector<Material> library;
    for (const core::LibraryMaterial &lm : core::materialLibrary())
        library.push_back(lm.material);
    ASSERT_EQ(library.size(), 29u);
    auto back = parseMtl(writeMtl(library));
    ASSERT_TRUE(back.ok()) << back.error().message();
    EXPECT_EQ(back.value(), library);  // names with spaces ("polished gold") included
}

TEST(Mtl, nsMapsToShininessOneToOneAndAbove1000IsKept)
{
    auto r = parseMtl("newmtl a\nNs 96.078431\nnewmtl b\nNs 1000\nnewmtl c\nNs 4096\n");
    ASSERT_TRUE(r.ok()) << r.error().message();
    EXPECT_EQ(r.value()[0].shininess, 96.078431);
    EXPECT_EQ(r.value()[1].shininess, 1000.0);
    EXPECT_EQ(r.value()[2].shininess, 4096.0);
    EXPECT_NE(writeMtl(r.value()).find("Ns 4096\n"), std::string::npos);
}

TEST(Mtl, readsABlenderStyleFileAndIgnoresOtherKeys)
{
    const std::string text = "# Blender MTL File: 'scene.blend'\r\n"
                             "# Material Count: 2\r\n"
                             "\r\n"
                             "newmtl Material.001\r\n"
                             "Ns 250.000000\r\n"
                             "Ka 1.000000 1.000000 1.000000\r\n"
                             "Kd 0.800000 0.000000 0.020000   # red\r\n"
                             "Ks 0.500000 0.500000 0.500000\r\n"
                             "Ke 0.000000 0.000000 0.000000\r\n"
                             "Ni 1.450000\r\n"
                             "d 1.000000\r\n"
                             "illum 2\r\n"
                             "map_Kd textures/wood#2.png\r\n"
                             "\tnewmtl   second  material  \r\n"
                             "KD 0.25\r\n";
    auto r = parseMtl(text);
    ASSERT_TRUE(r.ok()) << r.error().message();
    ASSERT_EQ(r.value().size(), 2u);
    const Material &a = r.value()[0];
    EXPECT_EQ(a.name, "Material.001");
    EXPECT_EQ(a.shininess, 250.0);
    EXPECT_EQ(a.ka, core::Color(1, 1, 1));
    EXPECT_EQ(a.kd, core::Color(0.8, 0.0, 0.02));
    EXPECT_EQ(a.ks, core::Color(0.5, 0.5, 0.5));
    const Material &b = r.value()[1];
    EXPECT_EQ(b.name, "second  material");
    EXPECT_EQ(b.kd, core::Color(0.25, 0.25, 0.25)) << "one number means grey";
    const Material defaults;
    EXPECT_EQ(b.ka, defaults.ka) << "keys a material lacks keep Material's defaults";
    EXPECT_EQ(b.shininess, defaults.shininess);
}

TEST(Mtl, textWithoutNewmtlIsAnEmptyLibrary)
{
    auto r = parseMtl("# nothing here\n\n");
    ASSERT_TRUE(r.ok());
    EXPECT_TRUE(r.value().empty());
}

TEST(Mtl, nonNumericValueNamesItsLine)
{
    expectLineError("newmtl a\nKa 0 0 0\nKd 0.5 red 0.5\n", 3, "Kd: 'red' is not a number");
}

TEST(Mtl, wrongCountNamesItsLine)
{
    expectLineError("# c\n\nnewmtl a\nKa 0 0 0\nKs 1 1 1\n\nKd 0.5 0.5\n", 7, "Kd needs 3 numbers");
    expectLineError("newmtl a\nNs 1 2\n", 2, "Ns needs 1 number");
    expectLineError("newmtl a\nKs\n", 2, "Ks needs 3 numbers");
}

TEST(Mtl, negativeValueNamesItsLine)
{
    expectLineError("newmtl a\nKs 0.5 -0.1 0.5\n", 2, "Ks must not be negative");
    expectLineError("newmtl a\nNs -1\n", 2, "Ns must not be negative");
}

TEST(Mtl, colourBeforeNewmtlNamesItsLine)
{
    expectLineError("# header\nKa 0.1 0.1 0.1\nnewmtl a\n", 2, "Ka before any newmtl");
    expectLineError("Ns 10\n", 1, "Ns before any newmtl");
}

TEST(Mtl, nanAndInfinityNameTheirLine)
{
    expectLineError("newmtl a\nKd nan 0 0\n", 2, "Kd: 'nan' is not a finite number");
    expectLineError("newmtl a\nNs inf\n", 2, "Ns: 'inf' is not a finite number");
    expectLineError("newmtl a\nKa 1e999 0 0\n", 2, "'1e999' is not a finite number");
}

TEST(Mtl, newmtlWithoutNameAndSpectralColoursAreErrors)
{
    expectLineError("newmtl   \n", 1, "newmtl needs a name");
    expectLineError("newmtl a\nKd spectral ident.rfl 1.0\n", 2, "not supported");
}

TEST(Mtl, writerCleansNamesItCannotRoundTrip)
{
    auto r = parseMtl(writeMtl({make("two\nlines", {0, 0, 0}, {0, 0, 0}, {0, 0, 0}, 1),
                                make("  ", {0, 0, 0}, {0, 0, 0}, {0, 0, 0}, 1)}));
    ASSERT_TRUE(r.ok()) << r.error().message();
    EXPECT_EQ(r.value()[0].name, "two lines");
    EXPECT_EQ(r.value()[1].name, "unnamed");
}

TEST(Mtl, saveThenReadGivesTheSameMaterials)
{
    const std::string path = (scratchDir() / "saved.mtl").string();
    const std::vector<Material> in = {make("x", {0.1, 0.2, 0.3}, {0.4, 0.5, 0.6}, {0.7, 0.8, 0.9}, 12.5)};
    auto saved = core::saveMtl(in, path);
    ASSERT_TRUE(saved.ok()) << saved.error().message();
    auto back = core::readMtl(path);
    ASSERT_TRUE(back.ok()) << back.error().message();
    EXPECT_EQ(back.value(), in);
}

TEST(Mtl, readMtlRejectsMissingDirectoryAndBinaryFiles)
{
    auto missing = core::readMtl((scratchDir() / "none.mtl").string());
    ASSERT_FALSE(missing.ok());
    EXPECT_EQ(missing.error().reason, "no such file");
    auto dir = core::readMtl(scratchDir().string());
    ASSERT_FALSE(dir.ok());
    EXPECT_NE(dir.error().reason.find("directory"), std::string::npos);
    const std::string bin = (scratchDir() / "binary.mtl").string();
    std::ofstream(bin, std::ios::binary) << std::string("newmtl a\n\0\1\2", 12);
    auto b = core::readMtl(bin);
    ASSERT_FALSE(b.ok());
    EXPECT_NE(b.error().reason.find("NUL byte at offset 9"), std::string::npos) << b.error().reason;
}

TEST(Mtl, readMtlErrorsCarryThePathAndLine)
{
    const std::string path = (scratchDir() / "bad.mtl").string();
    std::ofstream(path) << "newmtl a\nKa 0 0 0\nKd 1 x 1\n";
    auto r = core::readMtl(path);
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error().message(), path + ": line 3: Kd: 'x' is not a number");
}

TEST(Mtl, modelTestMaterialFileReads)
{
    auto r = core::readMtl(std::string(PHONG_TEST_DATA_DIR) + "/models/tetra-material.mtl");
    ASSERT_TRUE(r.ok()) << r.error().message();
    ASSERT_EQ(r.value().size(), 1u);
    EXPECT_EQ(r.value()[0], make("brass", {0.25, 0.125, 0.0625}, {0.5, 0.375, 0.25}, {0.75, 0.75, 0.5}, 64));
}

TEST(MtlTextureMaps, mapKdAndMapKsAreReadWithTheirOptionsDroppedAndWrittenBack)
{
    const auto r = core::parseMtl("newmtl wood\nKd 1 1 1\nmap_Kd -s 2 2 1 -clamp on textures/oak grain.png\n"
                                  "map_Ks spec.jpg\nmap_Ka ignored.png\n",
                                  "w.mtl");
    ASSERT_TRUE(r.ok()) << r.error().message();
    ASSERT_EQ(r.value().size(), 1u);
    EXPECT_EQ(r.value()[0].kdMap.path, "textures/oak grain.png");
    EXPECT_EQ(r.value()[0].ksMap.path, "spec.jpg");
    const auto back = core::parseMtl(core::writeMtl(r.value()));
    ASSERT_TRUE(back.ok());
    EXPECT_EQ(back.value(), r.value());
}

TEST(MtlTextureMaps, aMapWithoutAFileOrWithAControlCharacterIsOneErrorLine)
{
    const auto none = core::parseMtl("newmtl a\nmap_Kd -o 1 1\n", "w.mtl");
    ASSERT_FALSE(none.ok());
    EXPECT_EQ(none.error().message(), "w.mtl: line 2: map_Kd: needs a file name");
    const auto ctl = core::parseMtl("newmtl a\nmap_Ks a\x1b[2Jb.png\n", "w.mtl");
    ASSERT_FALSE(ctl.ok());
    EXPECT_EQ(ctl.error().where, "line 2");
    EXPECT_EQ(ctl.error().message().find('\x1b'), std::string::npos);
    EXPECT_FALSE(core::parseMtl("map_Kd x.png\n").ok());  // before any newmtl
}
