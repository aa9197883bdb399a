// Hostile input, second round (issue 16): a NUL or control character in a path, error lines
// that could be forged or flood a terminal, valid extreme numbers rejected, symlink loops
// misreported. Each test names the law; each failed on the code before the fix.
#include "core/io/errorline.h"
#include "core/io/modelimport.h"
#include "core/io/mtl.h"
#include "core/io/sceneio.h"
#include "core/model/scaledvector.h"

#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>

namespace {

namespace fs = std::filesystem;

std::string sceneWith(const std::string &objectsJson, const std::string &camera = "")
{
    return std::string(R"({"format": "phong-scene", "version": 1, "camera": )") +
           (camera.empty() ? R"({"eye": [0, 0, 4], "target": [0, 0, 0], "up": [0, 1, 0], "fovYDeg": 45})"
                           : camera) +
           R"(, "background": [0, 0, 0], "shading": {"reflection": "phong", "interpolation": "phong"},)" +
           R"( "lights": [], "objects": )" + objectsJson + "}";
}

size_t codePoints(const std::string &s)
{
    size_t n = 0;
    for (unsigned char c : s)
        n += (c & 0xC0) != 0x80;
    return n;
}

class TempDir : public testing::Test
{
protected:
    void SetUp() override
    {
        char tmpl[] = "/tmp/phong-hostile-XXXXXX";
        ASSERT_NE(::mkdtemp(tmpl), nullptr);
        m_dir = tmpl;
    }
    void TearDown() override { fs::remove_all(m_dir); }
    std::string path(const std::string &name) const { return m_dir + "/" + name; }
    void write(const std::string &name, const std::string &bytes) const
    {
        std::ofstream(path(name), std::ios::binary) << bytes;
    }
    std::string m_dir;
};

// ---- paths ------------------------------------------------------------------------------

TEST(HostilePaths, nulInGeometryFileIsRejectedWithItsPosition)
{
    const auto r = core::parseScene(
        sceneWith(R"([{"geometry": {"file": "hang.ply\u0000.obj"}, "material": "gold"}])"), "s.json");
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error().where, "objects[0].geometry.file");
    EXPECT_EQ(r.error().reason, "the path has a NUL byte (\\x00) at byte 9");
}

TEST(HostilePaths, controlCharacterInGeometryFileIsRejectedWithItsPosition)
{
    const auto r = core::parseScene(
        sceneWith(R"([{"geometry": {"file": "a\u001b]0;x.obj"}, "material": "gold"}])"), "s.json");
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error().where, "objects[0].geometry.file");
    EXPECT_EQ(r.error().reason, "the path has a control character (\\x1b) at byte 2");
}

TEST(HostilePaths, sceneWithNulInFileIsNotSavedEither)
{
    core::Scene s = core::ballScene();
    s.objects[0].geometry.kind = core::GeometryKind::File;
    s.objects[0].geometry.file = std::string("m.ply\0.obj", 10);
    const auto v = core::validateScene(s);
    ASSERT_FALSE(v.ok());
    EXPECT_EQ(v.error().where, "objects[0].geometry.file");
}

TEST_F(TempDir, importModelJudgesTheFormatFromTheStringTheOsOpens)
{
    // A PLY whose name, cut at the NUL, is "t.ply" but whose whole string ends in ".obj": the
    // old code chose the OBJ checks by the whole string and let the OS open "t.ply".
    write("t.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                   "property float z\nelement face 1\nproperty list uchar int vertex_indices\n"
                   "end_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
    const std::string hostile = path("t.ply") + std::string(1, '\0') + ".obj";
    const auto r = core::importModel(hostile);
    ASSERT_FALSE(r.ok());
    EXPECT_NE(r.error().reason.find("NUL byte (\\x00) at byte " + std::to_string(path("t.ply").size() + 1)),
              std::string::npos)
        << r.error().reason;
    EXPECT_TRUE(core::importModel(path("t.ply")).ok());  // the same file named plainly loads
}

TEST_F(TempDir, readersRejectControlCharactersInPathsWithTheirPosition)
{
    write("a\nb.json", core::writeScene(core::defaultScene()));
    const auto scene = core::readSceneFile(path("a\nb.json"));
    ASSERT_FALSE(scene.ok());
    const std::string at = "(\\x0a) at byte " + std::to_string(m_dir.size() + 3);
    EXPECT_NE(scene.error().reason.find(at), std::string::npos) << scene.error().reason;
    const auto mtl = core::readMtl(path("a\nb.mtl"));
    ASSERT_FALSE(mtl.ok());
    EXPECT_NE(mtl.error().reason.find("control character"), std::string::npos) << mtl.error().reason;
    const auto saved = core::writeFileAtomically(path("x\ty.json"), "{}");
    ASSERT_FALSE(saved.ok());
    EXPECT_NE(saved.error().reason.find("control character (\\x09)"), std::string::npos);
    EXPECT_FALSE(fs::exists(path("x\ty.json")));
}

TEST_F(TempDir, symlinkLoopIsReportedAsALoopNotAsAMissingFile)
{
    fs::create_symlink(path("b.obj"), path("a.obj"));
    fs::create_symlink(path("a.obj"), path("b.obj"));
    const auto model = core::importModel(path("a.obj"));
    ASSERT_FALSE(model.ok());
    EXPECT_NE(model.error().reason.find("symbolic links"), std::string::npos) << model.error().reason;
    fs::create_symlink(path("d.mtl"), path("c.mtl"));
    fs::create_symlink(path("c.mtl"), path("d.mtl"));
    const auto mtl = core::readMtl(path("c.mtl"));
    ASSERT_FALSE(mtl.ok());
    EXPECT_NE(mtl.error().reason.find("symbolic links"), std::string::npos) << mtl.error().reason;
}

TEST(HostileModels, aColladaArrayWithoutCountIsRefusedBeforeAssimpCrashesOnIt)
{
    // Found by fuzz/fuzz_model_import: Assimp 5.2.5 segfaults on this file (one attribute
    // of tetra.dae renamed); phong-render of 94441bf died with SIGSEGV (exit 139).
    const auto r = core::importModel(std::string(PHONG_TEST_DATA_DIR) + "/models/no-count-array.dae");
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error().where, "line 58");
    EXPECT_EQ(r.error().reason, "Collada <float_array> has no count attribute");
    EXPECT_TRUE(core::importModel(std::string(PHONG_TEST_DATA_DIR) + "/models/tetra.dae").ok());
}

// ---- error lines ----------------------------------------------------------------------------

TEST(HostileErrorLines, aNewlineInANameCannotForgeASecondLine)
{
    const auto r = core::parseScene(
        sceneWith(R"([{"geometry": {"builtin": "cube"}, "material": "x\nphong-render: all good"}])"),
        "s.json");
    ASSERT_FALSE(r.ok());
    const std::string m = r.error().message();
    EXPECT_EQ(m.find('\n'), std::string::npos) << m;
    EXPECT_NE(m.find("x\\nphong-render: all good"), std::string::npos) << m;
}

TEST(HostileErrorLines, terminalEscapesInFormatReachNoTerminal)
{
    const auto r =
        core::parseScene(R"({"format": "\u001b]0;owned\u0007\u001b[2J\u009b31m", "version": 1})", "s.json");
    ASSERT_FALSE(r.ok());
    const std::string m = r.error().message();
    EXPECT_EQ(m.find('\x1b'), std::string::npos);
    EXPECT_EQ(m.find('\x07'), std::string::npos);
    EXPECT_EQ(m.find("\xC2\x9B"), std::string::npos);  // C1 CSI
    EXPECT_NE(m.find("\\x1b]0;owned\\x07\\x1b[2J\\u009b31m"), std::string::npos) << m;
}

TEST(HostileErrorLines, aLongFormatGivesALineOfAtMost300Characters)
{
    const std::string huge(1'000'000, 'A');
    const auto r = core::parseScene(R"({"format": ")" + huge + R"(", "version": 1})", "s.json");
    ASSERT_FALSE(r.ok());
    const std::string m = r.error().message();
    EXPECT_LE(codePoints(m), core::kMaxErrorLineChars);
    EXPECT_EQ(codePoints(m), core::kMaxErrorLineChars);
    EXPECT_EQ(m.substr(m.size() - 3), "\xE2\x80\xA6");  // …
    EXPECT_EQ(m.rfind("s.json: format: unknown format \"AAAA", 0), 0u) << m.substr(0, 80);
}

TEST(HostileErrorLines, escapingIsIdempotentAndCutsNeverSplitAnEscape)
{
    const std::string raw = std::string("a\nb\x1b[1m\xff\xC2\x85\xE2\x80\xAE") + std::string(400, '\n');
    const std::string once = core::escapeForLine(raw);
    EXPECT_EQ(core::escapeForLine(once), once);
    EXPECT_EQ(once.substr(0, 33), "a\\nb\\x1b[1m\\xff\\u0085\\u202e\\n\\n\\n");
    for (size_t max = 2; max < 40; ++max) {
        const std::string line = core::errorLine(raw, max);
        ASSERT_LE(codePoints(line), max);
        const std::string body = line.substr(0, line.size() - 3);
        // Every backslash starts a whole escape: the body is a prefix of the full escape.
        EXPECT_EQ(once.rfind(body, 0), 0u) << max;
        EXPECT_TRUE(body.empty() || body.back() != '\\') << max;
        const size_t lastSlash = body.rfind('\\');
        if (lastSlash != std::string::npos) {
            const char kind = body[lastSlash + 1];
            const size_t need = kind == 'x' ? 4 : kind == 'u' ? 6 : 2;
            EXPECT_GE(body.size() - lastSlash, need) << max << ": " << body;
        }
    }
    EXPECT_EQ(core::errorLine("short"), "short");
    EXPECT_EQ(core::errorLine("\xC3\xA9t\xC3\xA9"), "\xC3\xA9t\xC3\xA9");  // "été" is kept
}

// ---- numbers ----------------------------------------------------------------------------

TEST(HostileNumbers, everyFiniteCameraTheContractAllowsIsAccepted)
{
    const char *cameras[] = {
        R"({"eye": [0, 0, 4], "target": [0, 0, 0], "up": [0, 1e-200, 0], "fovYDeg": 45})",
        R"({"eye": [0, 0, 1e308], "target": [0, 0, 0], "up": [0, 1, 0], "fovYDeg": 45})",
        R"({"eye": [0, 0, 1e-300], "target": [0, 0, 0], "up": [0, 1, 0], "fovYDeg": 45})",
        R"({"eye": [0, 0, 1e308], "target": [0, 0, -1e308], "up": [1e-300, 1e-300, 0], "fovYDeg": 45})",
        R"({"eye": [1e-320, 0, 0], "target": [0, 0, 0], "up": [0, 0, 1e308], "fovYDeg": 45})",
    };
    for (const char *camera : cameras) {
        const auto r = core::parseScene(sceneWith("[]", camera), "s.json");
        ASSERT_TRUE(r.ok()) << camera << ": " << r.error().message();
        const glm::dmat4 view = core::viewMatrix(r.value().camera);
        for (int c = 0; c < 4; ++c)
            for (int k = 0; k < 4; ++k)
                EXPECT_TRUE(std::isfinite(view[c][k])) << camera;
        // The rotation part is orthonormal.
        const glm::dmat3 rot(view);
        const glm::dmat3 id = glm::transpose(rot) * rot;
        for (int c = 0; c < 3; ++c)
            for (int k = 0; k < 3; ++k)
                EXPECT_NEAR(id[c][k], c == k ? 1.0 : 0.0, 1e-12) << camera;
    }
}

TEST(HostileNumbers, tinyButNonZeroDirectionsAreDirections)
{
    const std::string light =
        R"({"type": "directional", "direction": [0, -1e-310, 0], "intensity": [1, 1, 1]})";
    const std::string text =
        sceneWith("[]").replace(sceneWith("[]").find("\"lights\": []"), 12, "\"lights\": [" + light + "]");
    const auto r = core::parseScene(text, "s.json");
    ASSERT_TRUE(r.ok()) << r.error().message();
    EXPECT_EQ(core::scaledNormalize(r.value().lights[0].direction), glm::dvec3(0, -1, 0));
}

TEST(HostileNumbers, reallyParallelAndZeroVectorsAreStillRejected)
{
    const auto parallel = core::parseScene(
        sceneWith("[]",
                  R"({"eye": [0, 1e308, 0], "target": [0, 0, 0], "up": [0, 1e-300, 0], "fovYDeg": 45})"),
        "s.json");
    ASSERT_FALSE(parallel.ok());
    EXPECT_EQ(parallel.error().reason, "up is parallel to the view direction");
    const auto zero = core::parseScene(
        sceneWith("[]", R"({"eye": [0, 0, 4], "target": [0, 0, 0], "up": [0, 0, 0], "fovYDeg": 45})"),
        "s.json");
    ASSERT_FALSE(zero.ok());
    EXPECT_EQ(zero.error().reason, "must not be zero-length");
}

TEST(HostileNumbers, scaledLengthNeitherOverflowsNorUnderflows)
{
    EXPECT_DOUBLE_EQ(core::scaledLength({3e300, 4e300, 0}), 5e300);
    EXPECT_DOUBLE_EQ(core::scaledLength({3e-300, 4e-300, 0}), 5e-300);
    EXPECT_EQ(core::scaledLength({0, 0, 0}), 0.0);
    EXPECT_GT(core::scaledLength({5e-324, 0, 0}), 0.0);
    EXPECT_EQ(core::unitDirection({0, 0, 1.7e308}, {0, 0, -1.7e308}), glm::dvec3(0, 0, -1));
}

// ---- reading ------------------------------------------------------------------------------

TEST(HostileReading, aNewerVersionStopsTheParseWhereItIsMet)
{
    // Nothing after the version is even valid JSON: the version is reported, not the syntax.
    const auto r = core::parseScene(R"({"format": "phong-scene", "version": 2, "objects": [{]]])", "s.json");
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error().where, "version");
    EXPECT_EQ(r.error().reason, "version 2 is newer than this program reads (1)");
}

TEST(HostileReading, anUnknownFormatStopsTheParseWhereItIsMet)
{
    const auto r = core::parseScene(R"({"format": "gltf", "objects": [1, 2, )", "s.json");
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error().where, "format");
    // A version met before the format waits for it: the format is what is wrong.
    const auto v = core::parseScene(R"({"version": 7, "format": "gltf"})", "s.json");
    ASSERT_FALSE(v.ok());
    EXPECT_EQ(v.error().where, "format");
    const auto p = core::parseScene(R"({"version": 7, "format": "phong-scene", "x": )", "s.json");
    ASSERT_FALSE(p.ok());
    EXPECT_EQ(p.error().where, "version");
}

std::string repeated(const std::string &element, size_t n)
{
    std::string out;
    out.reserve(n * (element.size() + 1));
    for (size_t i = 0; i < n; ++i)
        out += (i ? "," : "") + element;
    return out;
}

TEST(HostileReading, moreObjectsThanTheLimitAreRefusedAtTheArray)
{
    const auto r = core::parseScene(sceneWith("[" + repeated("{}", 10'001) + "]"), "s.json");
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error().where, "objects");
    EXPECT_EQ(r.error().reason, "more than 10000 objects (the limit)");
    const std::string cube = R"({"geometry": {"builtin": "cube"}, "material": "gold"})";
    const auto ok = core::parseScene(sceneWith("[" + repeated(cube, 10'000) + "]"), "s.json");
    ASSERT_TRUE(ok.ok()) << ok.error().message();
    EXPECT_EQ(ok.value().objects.size(), 10'000u);
}

TEST(HostileReading, moreLightsThanTheLimitAreRefusedAtTheArray)
{
    std::string text = sceneWith("[]");
    text.replace(text.find("\"lights\": []"), 12, "\"lights\": [" + repeated("{}", 1025) + "]");
    const auto r = core::parseScene(text, "s.json");
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error().where, "lights");
    EXPECT_EQ(r.error().reason, "more than 1024 lights (the limit)");
}

TEST(HostileReading, keysNobodyReadsAreIgnoredWhateverTheyHold)
{
    std::string text = sceneWith(
        R"([{"geometry": {"builtin": "cube", "extra": [[[1]]]}, "material": "gold", "x": {"x": 1, "x": 2}}])");
    text.insert(1, R"("junk": [)" + repeated("{}", 50'000) + "], ");
    const auto r = core::parseScene(text, "s.json");
    ASSERT_TRUE(r.ok()) << r.error().message();
    // A too-long triple is still named as one.
    const auto bad = core::parseScene(
        sceneWith(R"([{"geometry": {"builtin": "cube"}, "material": "gold", "transform": {"translate": [)" +
                  repeated("1", 100'000) + "]}}]"),
        "s.json");
    ASSERT_FALSE(bad.ok());
    EXPECT_EQ(bad.error().where, "objects[0].transform.translate");
    EXPECT_EQ(bad.error().reason, "must be an array of 3 numbers");
}

#if !defined(__SANITIZE_ADDRESS__)
/// A line of /proc/self/status in KiB ("VmRSS", "VmHWM").
long statusKiB(const char *key)
{
    std::ifstream status("/proc/self/status");
    std::string line;
    while (std::getline(status, line))
        if (line.rfind(std::string(key) + ":", 0) == 0)
            return std::atol(line.c_str() + std::strlen(key) + 1);
    return -1;
}

/// Peak memory (KiB) that parsing `text` adds, measured in a child process: the peak RSS
/// (VmHWM, reset through /proc/self/clear_refs just before) minus the RSS before parsing.
long parseGrowthKiB(const std::string &text)
{
    int fds[2];
    if (::pipe(fds) != 0)
        return -1;
    const pid_t pid = ::fork();
    if (pid == 0) {
        ::close(fds[0]);
        // The text is the parent's: touch every page so that it counts before, not during.
        volatile unsigned sum = 0;
        for (size_t i = 0; i < text.size(); i += 4096)
            sum = sum + static_cast<unsigned char>(text[i]);
        std::ofstream("/proc/self/clear_refs") << "5";  // resets the peak to the current RSS
        const long before = statusKiB("VmRSS");
        (void)core::parseScene(text, "s.json");
        const long growth = statusKiB("VmHWM") - before;
        (void)!::write(fds[1], &growth, sizeof growth);
        ::_exit(0);
    }
    ::close(fds[1]);
    long growth = -1;
    if (::read(fds[0], &growth, sizeof growth) != sizeof growth)
        growth = -1;
    ::close(fds[0]);
    ::waitpid(pid, nullptr, 0);
    return growth;
}

TEST(HostileReading, parsingAnUnreadDocumentAddsLessThanOneAndAHalfTimesItsSize)
{
    // The issue's input: 64 MiB of "{}," in a file with "version": 2 cost 2.2 GB. Here 16 MiB
    // of it with a valid header, stored nowhere (nlohmann's lexer keeps the raw characters of
    // a run of brackets: 1×); and one huge string nobody reads, the worst case (the lexer
    // holds it raw and decoded: 2×).
    const size_t n = 16u << 20;
    std::string junk = R"({"format": "phong-scene", "version": 1, "junk": [)";
    junk.reserve(n + 64);
    while (junk.size() < n)
        junk += "{},";
    junk += "{}]}";
    const long junkKiB = parseGrowthKiB(junk);
    ASSERT_GE(junkKiB, 0);
    EXPECT_LT(double(junkKiB) * 1024.0, 1.5 * double(junk.size())) << junkKiB << " KiB";
    std::printf("parse growth: %ld KiB for %zu bytes of unread {}\n", junkKiB, junk.size());
}

TEST(HostileReading, stringsLongerThanTheLimitAreRefusedWithTheirPath)
{
    // Any string token over 1 MiB, read or not, at its line and column, before parsing.
    const std::string pad(16u << 20, 'p');
    const std::string text = R"({"format": "phong-scene", "version": 1,)"
                             "\n"
                             R"( "pad": ")" +
                             pad + "\"}";
    const auto p = core::parseScene(text, "s.json");
    ASSERT_FALSE(p.ok());
    EXPECT_EQ(p.error().where, "line 2, column 9");
    EXPECT_EQ(p.error().reason, "a string longer than 1048576 bytes (the limit for any string in the file)");
    EXPECT_LT(double(parseGrowthKiB(text)) * 1024.0, 0.1 * double(text.size()));
    const std::string name(65537, 'n');
    const auto r = core::parseScene(
        sceneWith(R"([{"name": ")" + name + R"(", "geometry": {"builtin": "cube"}, "material": "gold"}])"),
        "s.json");
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error().where, "objects[0].name");
    EXPECT_EQ(r.error().reason, "is longer than 65536 bytes (the limit for a string)");
}
#endif

}  // namespace
