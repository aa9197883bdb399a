// phong-render as a user runs it (CONTRACT §3): build/bin/phong-render started with
// posix_spawn, its exit status, stdout and stderr captured. Every failure must exit 2 with one
// stderr line naming the file, and never leave an OUT file behind (nor touch an existing one).
#include "core/io/floatimage.h"
#include "core/io/imageio.h"
#include "core/io/isolatedimport.h"
#include "core/io/sceneio.h"
#include "core/model/phongshading.h"

#include <gtest/gtest.h>

#include <fcntl.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

extern char **environ;

namespace {

const std::string kRender = std::string(PHONG_BIN_DIR) + "/phong-render";

struct RunResult
{
    int status = -1;  // exit status, or 128 + signal
    std::string out;
    std::string err;
};

std::string readAll(const std::string &path)
{
    std::ifstream in(path, std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

void writeAll(const std::string &path, const std::string &bytes)
{
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out << bytes;
}

bool exists(const std::string &path)
{
    struct stat st;
    return ::stat(path.c_str(), &st) == 0;
}

class RenderCli : public testing::Test
{
protected:
    void SetUp() override
    {
        char tmpl[] = "/tmp/phong-render-cli-XXXXXX";
        ASSERT_NE(mkdtemp(tmpl), nullptr);
        m_dir = tmpl;
    }
    void TearDown() override
    {
        const std::string cmd = "rm -rf '" + m_dir + "'";
        EXPECT_EQ(std::system(cmd.c_str()), 0);
    }

    std::string path(const std::string &name) const { return m_dir + "/" + name; }

    /// Runs phong-render with `args`; `unset` names environment variables to remove and `set`
    /// holds "NAME=value" entries to add.
    RunResult run(const std::vector<std::string> &args, const std::vector<std::string> &unset = {},
                  const std::vector<std::string> &set = {}) const
    {
        return runProgram(kRender, args, unset, set);
    }

    /// As run(), for the executable at `program`.
    RunResult runProgram(const std::string &program, const std::vector<std::string> &args,
                         const std::vector<std::string> &unset = {},
                         const std::vector<std::string> &set = {}) const
    {
        std::vector<std::string> env;
        for (char **e = environ; *e; ++e) {
            const std::string entry = *e;
            const std::string name = entry.substr(0, entry.find('='));
            const bool drop = std::find(unset.begin(), unset.end(), name) != unset.end() ||
                              std::any_of(set.begin(), set.end(),
                                          [&](const std::string &s) { return s.rfind(name + "=", 0) == 0; });
            if (!drop)
                env.push_back(entry);
        }
        env.insert(env.end(), set.begin(), set.end());
        std::vector<char *> envp, argv;
        for (std::string &e : env)
            envp.push_back(e.data());
        envp.push_back(nullptr);
        std::vector<std::string> all = {program};
        all.insert(all.end(), args.begin(), args.end());
        for (std::string &a : all)
            argv.push_back(a.data());
        argv.push_back(nullptr);

        const std::string outFile = path(".stdout"), errFile = path(".stderr");
        posix_spawn_file_actions_t fa;
        posix_spawn_file_actions_init(&fa);
        posix_spawn_file_actions_addopen(&fa, 1, outFile.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
        posix_spawn_file_actions_addopen(&fa, 2, errFile.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
        pid_t pid = 0;
        RunResult r;
        const int rc = posix_spawn(&pid, program.c_str(), &fa, nullptr, argv.data(), envp.data());
        posix_spawn_file_actions_destroy(&fa);
        if (rc != 0) {
            r.err = std::string("posix_spawn failed: ") + std::strerror(rc);
            return r;
        }
        int st = 0;
        waitpid(pid, &st, 0);
        r.status = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
        r.out = readAll(outFile);
        r.err = readAll(errFile);
        std::remove(outFile.c_str());
        std::remove(errFile.c_str());
        return r;
    }

    std::string ballScenePath()
    {
        const std::string p = path("default.json");
        writeAll(p, core::writeScene(core::ballScene()));
        return p;
    }

    /// A failing run: exit 2, exactly one stderr line containing `mustContain`, and no OUT
    /// (a fresh one is not created; an existing one keeps its bytes).
    void expectBadInput(const std::vector<std::string> &args, const std::string &out,
                        const std::string &mustContain)
    {
        std::remove(out.c_str());
        RunResult r = run(args);
        EXPECT_EQ(r.status, 2) << r.err;
        EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
        EXPECT_FALSE(r.err.empty() || r.err.back() != '\n') << r.err;
        EXPECT_NE(r.err.find(mustContain), std::string::npos)
            << "stderr: " << r.err << " wanted: " << mustContain;
        EXPECT_FALSE(exists(out)) << out;

        writeAll(out, "previous contents");
        r = run(args);
        EXPECT_EQ(r.status, 2) << r.err;
        EXPECT_EQ(readAll(out), "previous contents");
        std::remove(out.c_str());
    }

    std::string m_dir;
};

TEST_F(RenderCli, rendersPngOfRequestedSize)
{
    const std::string scene = ballScenePath(), out = path("out.png");
    const RunResult r = run({scene, "-o", out, "--size", "320x240", "--backend", "cpu"});
    ASSERT_EQ(r.status, 0) << r.err;
    const core::Result<core::Image> img = core::readImageFile(out);
    ASSERT_TRUE(img.ok()) << img.error().message();
    EXPECT_EQ(img.value().width, 320);
    EXPECT_EQ(img.value().height, 240);
    // The corner is the background (opaque), the centre the red ball.
    const float *corner = img.value().pixel(0, 0);
    EXPECT_EQ(int(std::lround(corner[0] * 255)), 13);  // floor(255 · 0.05 + 0.5)
    EXPECT_EQ(int(std::lround(corner[2] * 255)), 20);  // floor(255 · 0.08 + 0.5)
    EXPECT_EQ(corner[3], 1.0f);
    const float *centre = img.value().pixel(160, 120);
    EXPECT_GT(centre[0], centre[1] + 0.1f);
    EXPECT_EQ(r.out, "");
}

TEST_F(RenderCli, rendersJpegOfRequestedSizeWithSamples)
{
    const std::string scene = ballScenePath();
    for (const char *name : {"out.jpg", "out.JPEG"}) {
        const std::string out = path(name);
        const RunResult r = run({scene, "-o", out, "--size", "64x48", "--backend", "cpu", "--samples", "4"});
        ASSERT_EQ(r.status, 0) << r.err;
        EXPECT_EQ(readAll(out).substr(0, 3), std::string("\xFF\xD8\xFF"));  // JPEG SOI marker
        const core::Result<core::Image> img = core::readImageFile(out);
        ASSERT_TRUE(img.ok()) << img.error().message();
        EXPECT_EQ(img.value().width, 64);
        EXPECT_EQ(img.value().height, 48);
    }
}

TEST_F(RenderCli, defaultSizeIs800x600)
{
    const std::string scene = ballScenePath(), out = path("out.png");
    const RunResult r = run({scene, "-o", out, "--backend", "cpu"});
    ASSERT_EQ(r.status, 0) << r.err;
    const core::Result<core::Image> img = core::readImageFile(out);
    ASSERT_TRUE(img.ok());
    EXPECT_EQ(img.value().width, 800);
    EXPECT_EQ(img.value().height, 600);
}

TEST_F(RenderCli, printDefaultSceneIsTheDefaultSceneAsValidV1)
{
    const RunResult r = run({"--print-default-scene"});
    ASSERT_EQ(r.status, 0) << r.err;
    const core::Result<core::Scene> s = core::parseScene(r.out, "stdout");
    ASSERT_TRUE(s.ok()) << s.error().message();
    EXPECT_EQ(s.value(), core::defaultScene());
}

TEST_F(RenderCli, helpAndVersionExitZero)
{
    RunResult r = run({"--help"});
    EXPECT_EQ(r.status, 0);
    EXPECT_NE(r.out.find("--backend"), std::string::npos);
    r = run({"--version"});
    EXPECT_EQ(r.status, 0);
    EXPECT_EQ(r.out.rfind("phong-render ", 0), 0u) << r.out;
}

TEST_F(RenderCli, unreadableScenesExitTwoNamingTheFile)
{
    const std::string out = path("out.png");
    const std::string missing = path("missing.json");
    expectBadInput({missing, "-o", out, "--backend", "cpu"}, out, missing);

    expectBadInput({m_dir, "-o", out, "--backend", "cpu"}, out, m_dir);

    const std::string empty = path("empty.json");
    writeAll(empty, "");
    expectBadInput({empty, "-o", out, "--backend", "cpu"}, out, empty);

    const std::string garbage = path("garbage.json");
    std::string bytes;
    for (int k = 0; k < 4096; ++k)
        bytes.push_back(char((k * 7919 + 13) & 0xFF));
    writeAll(garbage, bytes);
    expectBadInput({garbage, "-o", out, "--backend", "cpu"}, out, garbage);

    const std::string nested = path("nested.json");
    writeAll(nested, std::string(100000, '[') + std::string(100000, ']'));
    expectBadInput({nested, "-o", out, "--backend", "cpu"}, out, nested);

    const std::string syntax = path("syntax.json");
    writeAll(syntax, "{\n  \"format\": \"phong-scene\",\n  \"version\": 1,,\n}\n");
    expectBadInput({syntax, "-o", out, "--backend", "cpu"}, out, "line 3");
}

/// The ball scene's JSON with one textual replacement applied.
std::string ballSceneWith(const std::string &from, const std::string &to)
{
    std::string text = core::writeScene(core::ballScene());
    const size_t at = text.find(from);
    if (at == std::string::npos)
        return "";
    return text.replace(at, from.size(), to);
}

TEST_F(RenderCli, invalidSceneValuesExitTwoWithTheJsonPath)
{
    const std::string out = path("out.png");
    struct Case
    {
        const char *name, *from, *to, *expect;
    };
    const Case cases[] = {
        {"huge.json", "\"fovYDeg\": 45", "\"fovYDeg\": 1e999", "column"},  // a syntax-level error: its place
        {"fov.json", "\"fovYDeg\": 45", "\"fovYDeg\": 180", "camera.fovYDeg"},
        {"format.json", "\"phong-scene\"", "\"other-format\"", "format"},
        {"version.json", "\"version\": 1", "\"version\": 2", "version"},
        {"shininess.json", "\"shininess\": 32", "\"shininess\": -1", "objects[0].material.shininess"},
        {"type.json", "\"fovYDeg\": 45", "\"fovYDeg\": \"wide\"", "camera.fovYDeg"},
        // CONTRACT §4
        {"radius.json", "\"name\": \"key\",", "\"name\": \"key\", \"radius\": -0.5,", "lights[1].radius"},
        {"shadows.json", "\"name\": \"key\",", "\"name\": \"key\", \"shadows\": \"yes\",",
         "lights[1].shadows"},
        {"casts.json", "\"name\": \"ball\",", "\"name\": \"ball\", \"castsShadows\": 0,",
         "objects[0].castsShadows"},
    };
    for (const Case &c : cases) {
        const std::string text = ballSceneWith(c.from, c.to);
        ASSERT_FALSE(text.empty()) << c.from;
        const std::string file = path(c.name);
        writeAll(file, text);
        SCOPED_TRACE(c.name);
        expectBadInput({file, "-o", out, "--backend", "cpu"}, out, file);
        expectBadInput({file, "-o", out, "--backend", "cpu"}, out, c.expect);
    }
}

TEST_F(RenderCli, badArgumentsExitTwoWithUsage)
{
    const std::string scene = ballScenePath(), out = path("out.png");
    const std::vector<std::vector<std::string>> cases = {
        {scene, "-o", out, "--size", "0x10"},
        {scene, "-o", out, "--size", "800"},
        {scene, "-o", out, "--size", "axb"},
        {scene, "-o", out, "--size", "100000x100000"},
        {scene, "-o", out, "--size"},
        {scene, "-o", out, "--frobnicate"},
        {scene, "-o", out, "--backend", "vulkan"},
        {scene, "-o", out, "--samples", "0"},
        {scene, "-o", out, "--samples", "many"},
        {scene},
        {"-o", out},
        {scene, "extra.json", "-o", out},
    };
    for (const auto &args : cases) {
        SCOPED_TRACE(args.back());
        expectBadInput(args, out, "usage: phong-render");
    }
    const std::string bmp = path("out.bmp");
    expectBadInput({scene, "-o", bmp, "--backend", "cpu"}, bmp, "out.bmp");
    const std::string noExt = path("out");
    expectBadInput({scene, "-o", noExt, "--backend", "cpu"}, noExt, "unsupported output format");
}

TEST_F(RenderCli, badArgumentsAreNamedAsTyped)
{
    // The command-line layer (app/common/commandline.h): the problem names the argument as the
    // user wrote it, whichever spelling of the option was used.
    const std::string scene = ballScenePath(), out = path("out.png");
    expectBadInput({scene, "--backend", "cpu", "-o"}, out, "option -o needs a value");
    expectBadInput({scene, "-o", out, "--backend=vulkan"}, out, "bad --backend 'vulkan': expected gl or cpu");
    expectBadInput({scene, "-o", out, "--frobnicate=1"}, out, "unknown option '--frobnicate=1'");
    expectBadInput({scene, "-o", out, "--bounces", "-1"}, out, "bad --bounces '-1': expected 0 to 64");
    expectBadInput({scene, "extra.json", "-o", out}, out, "unexpected argument 'extra.json'");
    expectBadInput({scene, "-o", out, "--print-default-scene"}, out,
                   "--print-default-scene takes no other arguments");
}

TEST_F(RenderCli, optionValuesMayFollowAnEqualsSign)
{
    const std::string scene = ballScenePath(), out = path("out.png");
    const RunResult r = run({scene, "--output=" + out, "--size=40x30", "--backend=cpu", "--samples=2"});
    ASSERT_EQ(r.status, 0) << r.err;
    const core::Result<core::Image> img = core::readImageFile(out);
    ASSERT_TRUE(img.ok()) << img.error().message();
    EXPECT_EQ(img.value().width, 40);
    EXPECT_EQ(img.value().height, 30);
}

TEST_F(RenderCli, unwritableOutputExitsTwoNamingIt)
{
    const std::string scene = ballScenePath();
    const std::string out = path("no-such-folder/out.png");
    const RunResult r = run({scene, "-o", out, "--backend", "cpu", "--size", "16x16"});
    EXPECT_EQ(r.status, 2);
    EXPECT_NE(r.err.find(out), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
}

bool mentionsGlLibrary(const std::string &trace, std::string &which)
{
    for (const char *lib : {"libGL", "libEGL", "libOpenGL", "libGLX", "libQt", "libgbm", "phong_glbackend"}) {
        if (trace.find(lib) != std::string::npos) {
            which = lib;
            return true;
        }
    }
    return false;
}

TEST_F(RenderCli, cpuBackendNeedsNoDisplayAndLoadsNoGlLibrary)
{
    const std::string scene = ballScenePath(), out = path("out.png");
    const RunResult r = run({scene, "-o", out, "--backend", "cpu", "--size", "64x48"},
                            {"DISPLAY", "WAYLAND_DISPLAY"}, {"LD_DEBUG=files"});
    ASSERT_EQ(r.status, 0) << r.err;
    // The dynamic loader's trace lists every object it loads; make sure it really is a trace.
    ASSERT_NE(r.err.find("file="), std::string::npos) << r.err.substr(0, 500);
    EXPECT_NE(r.err.find("libc.so"), std::string::npos);
    std::string which;
    EXPECT_FALSE(mentionsGlLibrary(r.err, which)) << which;
    EXPECT_TRUE(exists(out));
}

/// The libraries of the Assimp and Embree modules that a trace names, if any.
std::string mentionedMeshLibraries(const std::string &trace)
{
    std::string which;
    for (const char *lib : {"libassimp", "libembree", "libphong_assimp", "libphong_embree", "libdraco"})
        if (trace.find(lib) != std::string::npos)
            which += std::string(which.empty() ? "" : ", ") + lib;
    return which;
}

TEST_F(RenderCli, cpuBackendOnBuiltinsLoadsNeitherAssimpNorEmbree)
{
    // Assimp and Embree are modules loaded at run time, only for a scene with a model file.
    const std::string scene = ballScenePath(), out = path("out.png");
    const RunResult r = run({scene, "-o", out, "--backend", "cpu", "--size", "64x48"},
                            {"DISPLAY", "WAYLAND_DISPLAY"}, {"LD_DEBUG=files"});
    ASSERT_EQ(r.status, 0) << r.err;
    ASSERT_NE(r.err.find("file="), std::string::npos) << r.err.substr(0, 500);
    EXPECT_EQ(mentionedMeshLibraries(r.err), "");
    EXPECT_TRUE(exists(out));

    // The same trace with a model in the scene names both modules and both libraries.
    core::Scene s = core::ballScene();
    core::Object tetra;
    tetra.geometry.kind = core::GeometryKind::File;
    tetra.geometry.file = std::string(PHONG_TEST_DATA_DIR) + "/models/tetra.obj";
    s.objects.push_back(tetra);
    writeAll(path("model.json"), core::writeScene(s));
    const RunResult m = run({path("model.json"), "-o", out, "--backend", "cpu", "--size", "64x48"},
                            {"DISPLAY", "WAYLAND_DISPLAY"}, {"LD_DEBUG=files"});
    ASSERT_EQ(m.status, 0) << m.err.substr(m.err.size() > 2000 ? m.err.size() - 2000 : 0);
    for (const char *lib : {"libassimp", "libembree", "libphong_assimp", "libphong_embree"})
        EXPECT_NE(m.err.find(lib), std::string::npos) << lib;
}

TEST_F(RenderCli, missingModulesAreOneClearLineAndBuiltinsStillRender)
{
    // phong-render copied into a tree of its own without lib/: no module can be found.
    const std::string bin = path("tree/bin");
    ASSERT_EQ(std::system(("mkdir -p '" + bin + "' && cp '" + kRender + "' '" + bin + "/'").c_str()), 0);
    const std::string lonely = bin + "/phong-render", out = path("out.png");
    const RunResult ok =
        runProgram(lonely, {ballScenePath(), "-o", out, "--backend", "cpu", "--size", "32x24"});
    EXPECT_EQ(ok.status, 0) << ok.err;
    EXPECT_TRUE(exists(out));

    core::Scene s = core::ballScene();
    s.objects[0].geometry.kind = core::GeometryKind::File;
    s.objects[0].geometry.file = std::string(PHONG_TEST_DATA_DIR) + "/models/tetra.obj";
    writeAll(path("model.json"), core::writeScene(s));
    std::remove(out.c_str());
    const RunResult r =
        runProgram(lonely, {path("model.json"), "-o", out, "--backend", "cpu", "--size", "32x24"});
    EXPECT_EQ(r.status, 2) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_NE(r.err.find("objects[0].geometry.file"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("the Assimp module cannot be loaded"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("libphong_assimp.so"), std::string::npos) << r.err;
    EXPECT_FALSE(exists(out));
}

TEST_F(RenderCli, theNaiveLoopOfTheBenchmarkGivesPhongRendersPixels)
{
    // phong-naive-loop is the floor of docs/performance.md: it must render the same image.
    const std::string ppm = path("naive.ppm"), png = path("render.png");
    const RunResult n = runProgram(std::string(PHONG_BIN_DIR) + "/phong-naive-loop", {ppm, "800x600"});
    ASSERT_EQ(n.status, 0) << n.err;
    const RunResult r = run({ballScenePath(), "-o", png, "--backend", "cpu", "--size", "800x600"});
    ASSERT_EQ(r.status, 0) << r.err;
    const std::string bytes = readAll(ppm);
    const std::string header = "P6\n800 600\n255\n";
    ASSERT_EQ(bytes.compare(0, header.size(), header), 0);
    ASSERT_EQ(bytes.size(), header.size() + 800u * 600u * 3u);
    const auto image = core::readImageFile(png);
    ASSERT_TRUE(image) << image.error().rawMessage();
    const std::vector<std::uint8_t> rgba = image.value().toRgba8();
    size_t differ = 0, lit = 0;
    for (size_t k = 0; k < 800u * 600u; ++k) {
        bool same = true;
        for (int c = 0; c < 3; ++c)
            same = same && std::uint8_t(bytes[header.size() + 3 * k + size_t(c)]) == rgba[4 * k + size_t(c)];
        differ += !same;
        lit += rgba[4 * k] > 40;  // the red sphere, not the background (13, 13, 20)
    }
    EXPECT_EQ(differ, 0u);
    EXPECT_GT(lit, 20000u);
}

TEST_F(RenderCli, withoutDisplayDefaultBackendIsCpuAndSaysSo)
{
    const std::string scene = ballScenePath(), out = path("out.png");
    const RunResult r =
        run({scene, "-o", out, "--size", "32x24"}, {"DISPLAY", "WAYLAND_DISPLAY", "QT_QPA_PLATFORM"});
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_EQ(r.err.rfind("phong-render: using the cpu backend (no OpenGL 3.3 context: ", 0), 0u) << r.err;
    EXPECT_TRUE(exists(out));
}

TEST_F(RenderCli, withoutBackendBadInputIsStillOneLine)
{
    // The backend note must not come on top of the error line.
    core::Scene s = core::ballScene();
    s.objects[0].geometry.kind = core::GeometryKind::File;
    s.objects[0].geometry.file = "absent.obj";
    writeAll(path("absent.json"), core::writeScene(s));
    const std::string out = path("out.png");
    const RunResult r = run({path("absent.json"), "-o", out, "--size", "16x16"},
                            {"DISPLAY", "WAYLAND_DISPLAY", "QT_QPA_PLATFORM"});
    EXPECT_EQ(r.status, 2);
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_NE(r.err.find("absent.obj"), std::string::npos) << r.err;
    EXPECT_FALSE(exists(out));
}

TEST_F(RenderCli, glBackendWithoutContextExitsThree)
{
    const std::string scene = ballScenePath(), out = path("out.png");
    const RunResult r = run({scene, "-o", out, "--backend", "gl", "--size", "32x24"},
                            {"DISPLAY", "WAYLAND_DISPLAY", "QT_QPA_PLATFORM"});
    EXPECT_EQ(r.status, 3) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_FALSE(exists(out));
}

/// The cube [−1, 1]³ as an OBJ with face normals (what the builtin cube is).
std::string cubeObj()
{
    std::ostringstream o;
    const int axes[6][3] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
    int v = 1;
    for (int f = 0; f < 6; ++f) {
        const int *n = axes[f];
        // Two tangents u, w with u × w = n, so the corners run counter-clockwise seen from outside.
        int u[3] = {0, 0, 0}, w[3] = {0, 0, 0};
        const int a = n[0] != 0 ? 0 : (n[1] != 0 ? 1 : 2);
        const int b = (a + 1) % 3, c = (a + 2) % 3;
        u[b] = 1;
        w[c] = n[a];  // (e_b × e_c) = e_a, flipped with the normal's sign
        const int corners[4][2] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
        for (const auto &k : corners) {
            int p[3] = {n[0], n[1], n[2]};
            for (int d = 0; d < 3; ++d)
                p[d] += k[0] * u[d] + k[1] * w[d];
            o << "v " << p[0] << " " << p[1] << " " << p[2] << "\n";
        }
        o << "vn " << n[0] << " " << n[1] << " " << n[2] << "\n";
        o << "f " << v << "//" << f + 1 << " " << v + 1 << "//" << f + 1 << " " << v + 2 << "//" << f + 1
          << "\n";
        o << "f " << v << "//" << f + 1 << " " << v + 2 << "//" << f + 1 << " " << v + 3 << "//" << f + 1
          << "\n";
        v += 4;
    }
    return o.str();
}

TEST_F(RenderCli, fileGeometryRendersLikeTheBuiltinCube)
{
    writeAll(path("cube.obj"), cubeObj());
    core::Scene s = core::ballScene();
    s.objects[0].geometry.kind = core::GeometryKind::Cube;
    s.objects[0].transform.rotateDeg = {25, 40, 0};
    s.objects[0].transform.scale = core::Vec3(0.8);
    writeAll(path("builtin.json"), core::writeScene(s));
    s.objects[0].geometry.kind = core::GeometryKind::File;
    s.objects[0].geometry.file = "cube.obj";
    writeAll(path("file.json"), core::writeScene(s));

    RunResult r =
        run({path("builtin.json"), "-o", path("builtin.png"), "--backend", "cpu", "--size", "160x120"});
    ASSERT_EQ(r.status, 0) << r.err;
    r = run({path("file.json"), "-o", path("file.png"), "--backend", "cpu", "--size", "160x120"});
    ASSERT_EQ(r.status, 0) << r.err;
    const core::Result<core::Image> a = core::readImageFile(path("builtin.png"));
    const core::Result<core::Image> b = core::readImageFile(path("file.png"));
    ASSERT_TRUE(a.ok() && b.ok());
    const std::vector<std::uint8_t> pa = a.value().toRgba8(), pb = b.value().toRgba8();
    int differ = 0, maxDiff = 0;
    for (size_t k = 0; k < pa.size(); k += 4) {
        int d = 0;
        for (size_t c = 0; c < 3; ++c)
            d = std::max(d, std::abs(int(pa[k + c]) - int(pb[k + c])));
        if (d > 1)
            ++differ;  // silhouette pixels, where float and double geometry may part ways
        else
            maxDiff = std::max(maxDiff, d);
    }
    EXPECT_LE(differ, 12);
    EXPECT_LE(maxDiff, 1);
    EXPECT_NE(pa, std::vector<std::uint8_t>(pa.size(), pa[0]));  // something was drawn

    // A missing model is bad input naming the scene and the model.
    s.objects[0].geometry.file = "nowhere.obj";
    writeAll(path("missing-model.json"), core::writeScene(s));
    const std::string out = path("missing.png");
    expectBadInput({path("missing-model.json"), "-o", out, "--backend", "cpu"}, out, "nowhere.obj");
}

/// The largest difference of any channel between two 8-bit renders, and how many pixels
/// differ by more than 1.
std::pair<int, int> imageDifference(const std::string &a, const std::string &b)
{
    const core::Result<core::Image> ia = core::readImageFile(a), ib = core::readImageFile(b);
    if (!ia.ok() || !ib.ok())
        return {256, -1};
    const std::vector<std::uint8_t> pa = ia.value().toRgba8(), pb = ib.value().toRgba8();
    if (pa.size() != pb.size())
        return {256, -1};
    int maxDiff = 0, over = 0;
    for (size_t k = 0; k < pa.size(); k += 4) {
        int d = 0;
        for (size_t c = 0; c < 3; ++c)
            d = std::max(d, std::abs(int(pa[k + c]) - int(pb[k + c])));
        maxDiff = std::max(maxDiff, d);
        over += d > 1 ? 1 : 0;
    }
    return {maxDiff, over};
}

TEST_F(RenderCli, aMillimetreCubeRendersLikeItsMetreTwinScaledUp)
{
    // docs/models.md "Degenerate triangles": Assimp's absolute area test refused the 1 mm cube.
    const std::string models = std::string(PHONG_TEST_DATA_DIR) + "/models/";
    core::Scene s = core::defaultScene();
    s.objects[0].geometry.kind = core::GeometryKind::File;
    s.objects[0].geometry.file = models + "cube-1m.obj";
    s.objects[0].transform.rotateDeg = {25, 40, 0};
    writeAll(path("metre.json"), core::writeScene(s));
    s.objects[0].geometry.file = models + "cube-1mm.obj";
    s.objects[0].transform.scale = core::Vec3(1000.0);
    writeAll(path("millimetre.json"), core::writeScene(s));
    for (const char *name : {"metre", "millimetre"}) {
        const RunResult r = run({path(std::string(name) + ".json"), "-o", path(std::string(name) + ".png"),
                                 "--backend", "cpu", "--size", "160x120"});
        ASSERT_EQ(r.status, 0) << r.err;
    }
    const auto [maxDiff, over] = imageDifference(path("metre.png"), path("millimetre.png"));
    EXPECT_LE(maxDiff, 1);
    EXPECT_EQ(over, 0);
}

TEST_F(RenderCli, aModelWhoseParserPrintsOnStderrStillGivesOnlyOurLine)
{
    // Assimp's OpenGEX reader parses with OpenDDL, which writes "nullptr returned by creating
    // DDLNode." to std::cerr past Assimp's logger; the import's child process sends it nowhere.
    core::Scene s = core::defaultScene();
    s.objects[0].geometry.kind = core::GeometryKind::File;
    s.objects[0].geometry.file = std::string(PHONG_TEST_DATA_DIR) + "/models/no-node.ogex";
    writeAll(path("ogex.json"), core::writeScene(s));
    const std::string out = path("ogex.png");
    const RunResult r = run({path("ogex.json"), "-o", out, "--backend", "cpu"});
    EXPECT_EQ(r.status, 2);
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_EQ(r.err.rfind("phong-render: ", 0), 0u) << r.err;
    EXPECT_NE(r.err.find("no-node.ogex"), std::string::npos) << r.err;
    EXPECT_EQ(r.err.find("DDLNode"), std::string::npos) << r.err;
    EXPECT_EQ(r.out, "");
    EXPECT_FALSE(exists(out));
}

}  // namespace

// ---- CONTRACT §5: global illumination on the command line ---------------------------------------

namespace {

/// The default scene under global illumination (model, bounces), as a file's text.
std::string globalSceneText(int bounces)
{
    core::Scene s = core::ballScene();
    s.illumination.model = core::IlluminationModel::Global;
    s.illumination.bounces = bounces;
    return core::writeScene(s);
}

}  // namespace

TEST_F(RenderCli, aGlobalSceneIsPathTracedOnTheCpuWithOneSummaryLine)
{
    const std::string scene = path("global.json"), out = path("out.png");
    writeAll(scene, globalSceneText(2));
    // No --backend: the cpu is the default for a global scene, said on stderr (no display asked).
    const RunResult r = run({scene, "-o", out, "--size", "40x30", "--samples", "8"});
    ASSERT_EQ(r.status, 0) << r.err;
    const core::Result<core::Image> img = core::readImageFile(out);
    ASSERT_TRUE(img.ok());
    EXPECT_EQ(img.value().width, 40);
    EXPECT_NE(r.err.find("using the cpu backend"), std::string::npos) << r.err;
    // The summary: time, paths/s and the noise estimate, on one line (stderr is no terminal
    // here, so no progress bar).
    EXPECT_NE(r.err.find("8 paths per pixel, 2 bounces"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(" paths/s"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("noise "), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("0 non-finite paths"), std::string::npos) << r.err;
    EXPECT_EQ(r.err.find('\r'), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 2) << r.err;
}

TEST_F(RenderCli, illuminationAndBouncesOverrideTheFileAndBouncesZeroIsTheShadowedLocalModel)
{
    // The default scene with its key light shadowed renders the same locally and with
    // --illumination global --bounces 0 (one path per pixel: the pixel centre, as --samples 1).
    core::Scene s = core::ballScene();
    for (core::Light &l : s.lights)
        l.shadows = true;
    const std::string scene = path("local.json"), a = path("a.png"), b = path("b.png");
    writeAll(scene, core::writeScene(s));
    RunResult r = run({scene, "-o", a, "--size", "48x36", "--backend", "cpu"});
    ASSERT_EQ(r.status, 0) << r.err;
    r = run({scene, "-o", b, "--size", "48x36", "--illumination", "global", "--bounces", "0"});
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_NE(r.err.find("0 bounces"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("noise unknown"), std::string::npos) << r.err;  // one path: no variance
    EXPECT_EQ(readAll(a), readAll(b));
    // --illumination local turns a global file back into the local model (no summary line).
    const std::string g = path("global.json"), c = path("c.png");
    writeAll(g, globalSceneText(4));
    r = run({g, "-o", c, "--size", "48x36", "--backend", "cpu", "--illumination", "local"});
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_EQ(r.err, "");
}

TEST_F(RenderCli, theGlBackendWithAGlobalSceneExitsTwoSayingItNeedsTheCpu)
{
    const std::string scene = path("global.json"), out = path("out.png");
    writeAll(scene, globalSceneText(4));
    expectBadInput({scene, "-o", out, "--backend", "gl"}, out, "global illumination needs --backend cpu");
    const std::string local = ballScenePath();
    expectBadInput({local, "-o", out, "--backend", "gl", "--illumination", "global"}, out,
                   "global illumination needs --backend cpu");
}

TEST_F(RenderCli, badIlluminationFieldsExitTwoWithTheJsonPathAndWriteNothing)
{
    const std::string out = path("out.png");
    struct Case
    {
        const char *name, *from, *to, *expect;
    };
    const Case cases[] = {
        {"model.json", "\"output\":", "\"illumination\": {\"model\": \"radiosity\"}, \"output\":",
         "illumination.model: unknown illumination model"},
        {"bounces.json", "\"output\":", "\"illumination\": {\"bounces\": 65}, \"output\":",
         "illumination.bounces: must be within [0, 64]"},
        {"fraction.json", "\"output\":", "\"illumination\": {\"bounces\": 1.5}, \"output\":",
         "illumination.bounces: must be an integer"},
        {"environment.json", "\"output\":", "\"illumination\": {\"environment\": [0, -1, 0]}, \"output\":",
         "illumination.environment: must not be negative"},
        {"object.json", "\"output\":", "\"illumination\": 4, \"output\":", "illumination: must be an object"},
        {"km.json", "\"shininess\": 32", "\"shininess\": 32, \"km\": [1, 1]",
         "objects[0].material.km: must be an array of 3 numbers"},
        {"kmneg.json", "\"shininess\": 32", "\"shininess\": 32, \"km\": [1, -1, 0]",
         "objects[0].material.km: must not be negative"},
    };
    for (const Case &c : cases) {
        const std::string text = ballSceneWith(c.from, c.to);
        ASSERT_FALSE(text.empty()) << c.from;
        const std::string file = path(c.name);
        writeAll(file, text);
        SCOPED_TRACE(c.name);
        expectBadInput({file, "-o", out, "--backend", "cpu"}, out, c.expect);
        expectBadInput({file, "-o", out}, out, file);
    }
}

TEST_F(RenderCli, badIlluminationArgumentsExitTwoWithUsage)
{
    const std::string scene = ballScenePath(), out = path("out.png");
    for (const std::vector<std::string> &args : std::vector<std::vector<std::string>> {
             {scene, "-o", out, "--illumination", "radiosity"},
             {scene, "-o", out, "--illumination"},
             {scene, "-o", out, "--bounces", "65"},
             {scene, "-o", out, "--bounces", "-1"},
             {scene, "-o", out, "--bounces", "two"},
             {scene, "-o", out, "--samples", "65537", "--illumination", "global"},
             {scene, "-o", out, "--samples", "257", "--backend", "cpu"},  // local: at most 256
         }) {
        const RunResult r = run(args);
        EXPECT_EQ(r.status, 2) << args[3];
        EXPECT_NE(r.err.find("usage:"), std::string::npos) << r.err;
        EXPECT_FALSE(exists(out));
    }
}

namespace {

/// The default scene under global illumination with a sphere light casting soft shadows: noisy
/// at 64 paths, so that a split whose paths were not the single render's would show.
std::string noisyGlobalSceneText()
{
    core::Scene s = core::ballScene();
    s.illumination.model = core::IlluminationModel::Global;
    s.illumination.bounces = 2;
    for (core::Light &l : s.lights)
        if (l.type == core::LightType::Point) {
            l.shadows = true;
            l.radius = 0.5;
        }
    return core::writeScene(s);
}

int largestDifference(const core::Image &a, const core::Image &b)
{
    const std::vector<std::uint8_t> x = a.toRgba8(), y = b.toRgba8();
    int worst = x.size() == y.size() ? 0 : 255;
    for (size_t k = 0; k < std::min(x.size(), y.size()); ++k)
        worst = std::max(worst, std::abs(int(x[k]) - int(y[k])));
    return worst;
}

}  // namespace

/// CONTRACT §5: the halves 0–31 and 32–63 of a 64-path render, made as separate runs and
/// merged, give the single 64-path render within one 8-bit step; parts that overlap, or of
/// another size or scene, exit 2.
TEST_F(RenderCli, mergingTwoHalvesOfASixtyFourPathRenderEqualsTheSingleRender)
{
    const std::string scene = path("global.json");
    writeAll(scene, noisyGlobalSceneText());
    const std::vector<std::string> common = {"--size", "48x36"};
    auto render = [&](std::vector<std::string> args) {
        args.insert(args.begin(), scene);
        args.insert(args.end(), common.begin(), common.end());
        const RunResult r = run(args);
        EXPECT_EQ(r.status, 0) << r.err;
    };
    render({"-o", path("full.png"), "--samples", "64"});
    render({"-o", path("a.exr"), "--samples", "32", "--total-samples", "64"});
    render({"-o", path("b.exr"), "--samples", "32", "--first-sample", "32"});
    RunResult r = run({"--merge", path("a.exr"), path("b.exr"), "-o", path("merged.png")});
    ASSERT_EQ(r.status, 0) << r.err;
    const core::Result<core::Image> full = core::readImageFile(path("full.png")),
                                    merged = core::readImageFile(path("merged.png"));
    ASSERT_TRUE(full.ok() && merged.ok());
    EXPECT_LE(largestDifference(full.value(), merged.value()), 1);
    // A half alone is visibly another estimate: the split is what makes them agree.
    r = run({"--merge", path("a.exr"), "-o", path("half.png")});
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_GT(largestDifference(full.value(), core::readImageFile(path("half.png")).value()), 1);
    // The merged .exr records the whole range.
    ASSERT_EQ(run({"--merge", path("b.exr"), path("a.exr"), "-o", path("merged.exr")}).status, 0);
    core::FloatImageInfo info;
    ASSERT_TRUE(core::readExrFile(path("merged.exr"), info).ok());
    EXPECT_EQ(info.samples, 64);
    EXPECT_EQ(info.firstSample, 0);

    expectBadInput({"--merge", path("a.exr"), path("a.exr"), "-o", path("x.exr")}, path("x.exr"), "overlap");
    ASSERT_EQ(run({scene, "-o", path("c.exr"), "--samples", "4", "--first-sample", "64", "--size", "48x30"}).status, 0);
    expectBadInput({"--merge", path("a.exr"), path("c.exr"), "-o", path("x.exr")}, path("x.exr"), "not the 48x36");
    writeAll(path("other.json"), globalSceneText(3));
    ASSERT_EQ(run({path("other.json"), "-o", path("d.exr"), "--samples", "4", "--first-sample", "64", "--size",
                   "48x36"})
                  .status,
              0);
    expectBadInput({"--merge", path("a.exr"), path("d.exr"), "-o", path("x.exr")}, path("x.exr"), "another scene");
}

/// CONTRACT §3: a .pfm holds the pixel means before clamping and encoding. Where no channel
/// clips, clamping and encoding its values gives the .png of the same render; elsewhere it
/// holds values above 1. For the local CPU renderer (4 samples) and the path tracer alike.
TEST_F(RenderCli, pfmValuesAreTheUnclampedMeansOfWhatThePngShows)
{
    core::Scene s = core::ballScene();
    s.encoding = core::Encoding::Srgb;
    for (core::Light &l : s.lights)
        l.intensity *= 2.0;  // some highlights clip
    const std::string scene = path("bright.json");
    writeAll(scene, core::writeScene(s));
    for (const char *model : {"local", "global"}) {
        const std::vector<std::string> common = {"--size", "40x30", "--samples", "4", "--illumination", model,
                                                 "--backend", "cpu"};
        std::vector<std::string> a = {scene, "-o", path("x.pfm")}, b = {scene, "-o", path("x.png")};
        a.insert(a.end(), common.begin(), common.end());
        b.insert(b.end(), common.begin(), common.end());
        ASSERT_EQ(run(a).status, 0) << model;
        ASSERT_EQ(run(b).status, 0) << model;
        const core::Result<core::FloatImage> pfm = core::readPfmFile(path("x.pfm"));
        const core::Result<core::Image> png = core::readImageFile(path("x.png"));
        ASSERT_TRUE(pfm.ok() && png.ok()) << model;
        ASSERT_EQ(pfm.value().width, 40);
        ASSERT_EQ(pfm.value().height, 30);
        const std::vector<std::uint8_t> shown = png.value().toRgba8();
        int compared = 0, clipped = 0, off = 0;
        for (size_t p = 0; p < 40 * 30; ++p) {
            const float *v = &pfm.value().data[3 * p];
            if (std::max({v[0], v[1], v[2]}) > 1.0f) {
                ++clipped;
                for (int c = 0; c < 3; ++c)
                    EXPECT_TRUE(v[c] <= 1.0f || shown[4 * p + size_t(c)] == 255) << model << " pixel " << p;
                continue;
            }
            for (int c = 0; c < 3; ++c) {
                const double expected = std::floor(255.0 * core::encodeChannel(double(v[c]), s.encoding) + 0.5);
                const int d = std::abs(int(expected) - int(shown[4 * p + size_t(c)]));
                EXPECT_LE(d, 1) << model << " pixel " << p;
                off += d;  // a float mean may round the other way at a half step: rarely
            }
            ++compared;
        }
        EXPECT_GT(clipped, 10) << model;
        EXPECT_GT(compared, 600) << model;
        EXPECT_LE(off, 3) << model;
    }
}

/// A global render checks its memory before the first path: under an address-space limit too
/// small for the image (ulimit -v 1 GB, an 8192² float image: ~1.6 GB), one line saying what
/// it needs and what is available, exit 2, no file.
TEST_F(RenderCli, aGlobalRenderThatCannotFitInMemoryIsRefusedBeforeItStarts)
{
    const std::string scene = path("global.json"), out = path("big.exr");
    writeAll(scene, globalSceneText(1));
    const RunResult r = runProgram("/bin/sh", {"-c", "ulimit -v 1000000 && exec " + kRender + " " + scene + " -o " +
                                                         out + " --size 8192x8192"});
    EXPECT_EQ(r.status, 2) << r.err;
    EXPECT_NE(r.err.find("--size 8192x8192 needs about"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("MiB available"), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_FALSE(exists(out));
}
/// CONTRACT §6 on import: a glTF's base-colour texture (a file beside it, or embedded as a data
/// URI) becomes the object's kdMap, and phong-render shows it on both backends: under a light
/// along the view (kd = 1, n·l = 1) each pixel is the texture's colour, the red and white
/// squares of tests/data/models/checker-8x8.png where they lie on the quad.
TEST_F(RenderCli, importedTexturedModelShowsItsTextureOnBothBackends)
{
    for (const char *model : {"textured-quad.gltf", "textured-quad-embedded.gltf"}) {
        const std::string file = std::string(PHONG_TEST_DATA_DIR) + "/models/" + model;
        const core::Result<core::ImportedModel> imported = core::importModelIsolated(file);
        ASSERT_TRUE(imported.ok()) << imported.error().message();
        ASSERT_TRUE(imported.value().mesh.hasUvs()) << model;
        ASSERT_FALSE(imported.value().materials.empty()) << model;
        const core::Material &m = imported.value().materials.front();
        ASSERT_TRUE(m.kdMap.loaded()) << model << ": " << m.kdMap.path;
        core::Scene s;
        s.camera.eye = {0, 0, 3};  // the quad spans NDC ±0.80; a square 8 pixels of 64
        s.background = {0, 0, 0};
        core::Light light;
        light.type = core::LightType::Directional;
        light.direction = {0, 0, -1};
        s.lights = {light};
        core::Object o;
        o.geometry.kind = core::GeometryKind::File;
        o.geometry.file = file;
        o.material = m;
        o.material.ka = o.material.ks = {0, 0, 0};
        o.material.kd = {1, 1, 1};
        s.objects = {o};
        const std::string scene = path("scene.json");
        writeAll(scene, core::writeScene(s));
        for (const char *backend : {"cpu", "gl"}) {
            const std::string out = path(std::string(backend) + ".png");
            const RunResult r = run({scene, "-o", out, "--backend", backend, "--size", "64x64"});
            if (r.status == 3 && std::string(backend) == "gl")
                continue;  // no OpenGL here: the cpu half still holds
            ASSERT_EQ(r.status, 0) << model << " " << backend << ": " << r.err;
            const core::Result<core::Image> img = core::readImageFile(out);
            ASSERT_TRUE(img.ok());
            const auto at = [&](int i, int j) {
                const float *p = img.value().pixel(i, j);
                return std::vector<int> {int(std::lround(255 * p[0])), int(std::lround(255 * p[1])),
                                         int(std::lround(255 * p[2]))};
            };
            // The top-left square is red, the ones beside and below it white, the next red: the
            // pixels chosen sample between two texels of one square.
            const std::vector<int> red {220, 30, 30}, white {240, 240, 240};
            for (int c = 0; c < 3; ++c) {
                EXPECT_NEAR(at(12, 12)[size_t(c)], red[size_t(c)], 1) << model << " " << backend;
                EXPECT_NEAR(at(25, 12)[size_t(c)], white[size_t(c)], 1) << model << " " << backend;
                EXPECT_NEAR(at(12, 25)[size_t(c)], white[size_t(c)], 1) << model << " " << backend;
                EXPECT_NEAR(at(25, 25)[size_t(c)], red[size_t(c)], 1) << model << " " << backend;
            }
        }
    }
}
