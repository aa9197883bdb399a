// phong-gi-tradeoff --render N --pfm OUT (the peer anchors' renders, docs/performance.md): the
// PFM holds the path tracer's mean linear radiance, rows bottom to top, and encodes to exactly
// the image phong-render writes for the same scene, size, paths and seed; bad arguments exit 2
// and write nothing.
#include "core/io/imageio.h"
#include "core/io/sceneio.h"
#include "core/model/phongshading.h"
#include "core/model/scenepresets.h"

#include <gtest/gtest.h>

#include <fcntl.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

extern char **environ;

namespace {

const std::string kBin = std::string(PHONG_BIN_DIR);

std::string readAll(const std::string &path)
{
    std::ifstream in(path, std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

bool exists(const std::string &path)
{
    struct stat st;
    return ::stat(path.c_str(), &st) == 0;
}

class GiTradeoffCli : public testing::Test
{
protected:
    void SetUp() override
    {
        char tmpl[] = "/tmp/phong-gi-cli-XXXXXX";
        ASSERT_NE(mkdtemp(tmpl), nullptr);
        m_dir = tmpl;
        m_scene = path("cornell.json");
        core::Scene s = core::cornellBoxScene();
        s.illumination.bounces = 2;
        std::ofstream(m_scene) << core::writeScene(s);
    }
    void TearDown() override { EXPECT_EQ(std::system(("rm -rf '" + m_dir + "'").c_str()), 0); }

    std::string path(const std::string &name) const { return m_dir + "/" + name; }

    /// Runs build/bin/`exe` with `args`: exit status (or 128 + signal) and stdout.
    int run(const std::string &exe, std::vector<std::string> args, std::string *out = nullptr) const
    {
        const std::string program = kBin + "/" + exe, outFile = path(".out");
        args.insert(args.begin(), program);
        std::vector<char *> argv;
        for (std::string &a : args)
            argv.push_back(a.data());
        argv.push_back(nullptr);
        posix_spawn_file_actions_t fa;
        posix_spawn_file_actions_init(&fa);
        posix_spawn_file_actions_addopen(&fa, 1, outFile.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
        posix_spawn_file_actions_addopen(&fa, 2, "/dev/null", O_WRONLY, 0);
        pid_t pid = 0;
        const int rc = posix_spawn(&pid, program.c_str(), &fa, nullptr, argv.data(), environ);
        posix_spawn_file_actions_destroy(&fa);
        if (rc != 0)
            return -1;
        int st = 0;
        waitpid(pid, &st, 0);
        if (out)
            *out = readAll(outFile);
        std::remove(outFile.c_str());
        return WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
    }

    std::string m_dir, m_scene;
};

/// The PFM's header and floats (rows as stored: bottom first).
struct Pfm
{
    std::string header;
    std::vector<float> values;
};

Pfm readPfm(const std::string &file, size_t floats)
{
    const std::string bytes = readAll(file);
    Pfm p;
    size_t pos = 0;
    for (int lines = 0; lines < 3 && pos < bytes.size(); ++pos)
        if (bytes[pos] == '\n')
            ++lines;
    p.header = bytes.substr(0, pos);
    if (bytes.size() - pos == floats * sizeof(float)) {
        p.values.resize(floats);
        std::memcpy(p.values.data(), bytes.data() + pos, floats * sizeof(float));
    }
    return p;
}

TEST_F(GiTradeoffCli, thePfmIsTheLinearRadianceThatPhongRenderEncodesRowsBottomToTop)
{
    const int w = 24, h = 18, n = 3;
    std::string out;
    ASSERT_EQ(run("phong-gi-tradeoff",
                  {m_scene, "--size", "24x18", "--render", "3", "--seed", "0", "--pfm", path("r.pfm")}, &out),
              0);
    EXPECT_EQ(out.rfind("seconds ", 0), 0u) << out;
    EXPECT_NE(out.find(" paths " + std::to_string(w * h * n) + " "), std::string::npos) << out;
    const Pfm pfm = readPfm(path("r.pfm"), size_t(w) * h * 3);
    EXPECT_EQ(pfm.header, "PF\n24 18\n-1.0\n");
    ASSERT_EQ(pfm.values.size(), size_t(w) * h * 3);
    // phong-render draws the same paths (seed 0, the same size and count): its PNG is our
    // radiance clamped, encoded and quantised (CONTRACT §1) — row j of the picture is PFM row h−1−j.
    ASSERT_EQ(run("phong-render", {m_scene, "-o", path("r.png"), "--size", "24x18", "--samples", "3"}), 0);
    const core::Result<core::Image> png = core::readImageFile(path("r.png"));
    ASSERT_TRUE(png);
    const core::Encoding enc = core::cornellBoxScene().encoding;
    int differ = 0;
    double brightest = 0.0;
    for (int j = 0; j < h; ++j)
        for (int i = 0; i < w; ++i)
            for (int c = 0; c < 3; ++c) {
                const float v = pfm.values[(size_t(h - 1 - j) * w + i) * 3 + c];
                ASSERT_TRUE(std::isfinite(v));
                ASSERT_GE(v, 0.0f);
                brightest = std::max(brightest, double(v));
                const int fromPfm = core::quantize8(core::encodeChannel(v, enc));
                const int fromPng = core::quantize8(png.value().pixel(i, j)[c]);
                differ += std::abs(fromPfm - fromPng) > 1 ? 1 : 0;  // float vs double rounding: ±1
            }
    EXPECT_EQ(differ, 0);
    EXPECT_GT(brightest, 0.1);
    // Deterministic for a seed; another seed draws other paths.
    ASSERT_EQ(run("phong-gi-tradeoff",
                  {m_scene, "--size", "24x18", "--render", "3", "--seed", "0", "--pfm", path("again.pfm")}),
              0);
    EXPECT_EQ(readAll(path("again.pfm")), readAll(path("r.pfm")));
    ASSERT_EQ(run("phong-gi-tradeoff",
                  {m_scene, "--size", "24x18", "--render", "3", "--seed", "5", "--pfm", path("other.pfm")}),
              0);
    EXPECT_NE(readAll(path("other.pfm")), readAll(path("r.pfm")));
}

TEST_F(GiTradeoffCli, badRenderArgumentsExitTwoAndAnUnwritablePfmExitsOneWritingNothing)
{
    EXPECT_EQ(run("phong-gi-tradeoff", {m_scene, "--render", "0", "--pfm", path("a.pfm")}), 2);
    EXPECT_EQ(run("phong-gi-tradeoff", {m_scene, "--render", "many", "--pfm", path("a.pfm")}), 2);
    EXPECT_EQ(run("phong-gi-tradeoff", {m_scene, "--size", "8x6", "--render", "2"}), 2);  // no --pfm
    EXPECT_EQ(run("phong-gi-tradeoff", {m_scene, "--size", "8x6", "--pfm", path("a.pfm")}),
              2);  // no --render
    EXPECT_FALSE(exists(path("a.pfm")));
    EXPECT_EQ(
        run("phong-gi-tradeoff", {m_scene, "--size", "8x6", "--render", "1", "--pfm", path("no/such/a.pfm")}),
        1);
    EXPECT_FALSE(exists(path("no/such/a.pfm")));
    EXPECT_FALSE(exists(path("no/such/a.pfm.tmp")));
}

/// A scene's {"file": …} objects are traced, not dropped: with a box model in the Cornell box,
/// phong-gi-tradeoff's PFM is phong-render's (the same paths, byte for byte) and differs from
/// the box without its model; a model that cannot be read exits 2 and writes nothing.
TEST_F(GiTradeoffCli, fileObjectsAreTracedAsPhongRenderTracesThemOrRefusedWithExitTwo)
{
    std::ofstream(path("box.obj")) << "v -1 -1 -1\nv 1 -1 -1\nv 1 1 -1\nv -1 1 -1\n"
                                      "v -1 -1 1\nv 1 -1 1\nv 1 1 1\nv -1 1 1\n"
                                      "f 1 3 2\nf 1 4 3\nf 5 6 7\nf 5 7 8\nf 1 2 6\nf 1 6 5\n"
                                      "f 4 7 3\nf 4 8 7\nf 1 5 8\nf 1 8 4\nf 2 3 7\nf 2 7 6\n";
    core::Scene s = core::cornellBoxScene();
    s.illumination.bounces = 2;
    core::Object box;
    box.name = "box";
    box.geometry.kind = core::GeometryKind::File;
    box.geometry.file = "box.obj";
    box.transform.translate = glm::dvec3(0.0, -0.6, 0.0);
    box.transform.scale = glm::dvec3(0.35);
    s.objects.push_back(box);
    std::ofstream(path("withbox.json")) << core::writeScene(s);
    ASSERT_EQ(run("phong-gi-tradeoff", {path("withbox.json"), "--size", "24x18", "--render", "2", "--seed", "0",
                                        "--pfm", path("gi.pfm")}),
              0);
    ASSERT_EQ(run("phong-render", {path("withbox.json"), "-o", path("render.pfm"), "--size", "24x18", "--samples",
                                   "2"}),
              0);
    EXPECT_EQ(readAll(path("gi.pfm")), readAll(path("render.pfm")));
    ASSERT_EQ(run("phong-gi-tradeoff",
                  {m_scene, "--size", "24x18", "--render", "2", "--seed", "0", "--pfm", path("nobox.pfm")}),
              0);
    EXPECT_NE(readAll(path("gi.pfm")), readAll(path("nobox.pfm")));

    s.objects.back().geometry.file = "missing.obj";
    std::ofstream(path("missing.json")) << core::writeScene(s);
    EXPECT_EQ(run("phong-gi-tradeoff", {path("missing.json"), "--size", "8x6", "--render", "1", "--pfm",
                                        path("m.pfm")}),
              2);
    EXPECT_FALSE(exists(path("m.pfm")));
}

}  // namespace
