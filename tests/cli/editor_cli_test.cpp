// phong-editor --screenshot under the global model (CONTRACT §3 and §5): the editor writes the
// same file, byte for byte, as phong-render for the same scene, size and paths per pixel — on
// scenes with a mirror (km), an environment, soft (finite) lights and a mesh, from the same
// build. Both commands run as a user runs them; the editor needs a display (skipped without).
#include "core/model/scenepresets.h"
#include "core/io/sceneio.h"

#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

namespace {

const std::string kBin = PHONG_BIN_DIR;

std::string readAll(const std::string &path)
{
    std::ifstream in(path, std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

int run(const std::string &command)
{
    const int status = std::system(command.c_str());
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// A floor, a mirror ball (km), a cube and a mesh under a sphere light and a sun disc, with an
// environment colour.
const char *const kMirrorScene = R"({
  "format": "phong-scene", "version": 1,
  "camera": { "eye": [0, 1.5, 5], "target": [0, 0, 0], "up": [0, 1, 0], "fovYDeg": 45 },
  "background": [0.05, 0.05, 0.08],
  "shading": { "reflection": "phong", "interpolation": "phong" },
  "illumination": { "model": "local", "bounces": 3, "environment": [0.2, 0.25, 0.35] },
  "lights": [
    { "type": "ambient", "intensity": [0.1, 0.1, 0.1] },
    { "type": "point", "position": [2, 3, 2], "intensity": [1, 1, 1], "shadows": true, "radius": 0.4 },
    { "type": "directional", "direction": [-1, -2, -1], "intensity": [0.4, 0.4, 0.4],
      "shadows": true, "angularDiameterDeg": 2 }
  ],
  "objects": [
    { "name": "floor", "geometry": { "builtin": "plane" },
      "transform": { "translate": [0, -1, 0], "scale": [4, 1, 4] },
      "material": { "ka": [0.1, 0.1, 0.1], "kd": [0.6, 0.6, 0.6], "ks": [0, 0, 0], "shininess": 1 } },
    { "name": "mirror ball", "geometry": { "builtin": "sphere", "segments": 48 },
      "transform": { "translate": [-0.8, 0, 0] },
      "material": { "ka": [0, 0, 0], "kd": [0.05, 0.05, 0.05], "ks": [0.5, 0.5, 0.5], "shininess": 200,
                    "km": [0.85, 0.85, 0.85] } },
    { "name": "box", "geometry": { "builtin": "cube" },
      "transform": { "translate": [1.2, -0.5, -0.5], "rotateDeg": [0, 30, 0], "scale": 0.5 },
      "material": { "ka": [0.1, 0, 0], "kd": [0.7, 0.1, 0.1], "ks": [0.2, 0.2, 0.2], "shininess": 16 } },
    { "name": "tetra", "geometry": { "file": "tetra.obj" },
      "transform": { "translate": [0.6, -0.6, 1.2], "scale": 0.3 },
      "material": { "ka": [0, 0.1, 0], "kd": [0.1, 0.6, 0.1], "ks": [0.3, 0.3, 0.3], "shininess": 32,
                    "km": [0.2, 0.2, 0.2] } }
  ]
})";

class EditorCli : public testing::Test
{
protected:
    void SetUp() override
    {
        if (std::getenv("DISPLAY") == nullptr || *std::getenv("DISPLAY") == '\0')
            GTEST_SKIP() << "phong-editor needs a display";
        char tmpl[] = "/tmp/phong-editor-cli-XXXXXX";
        ASSERT_NE(mkdtemp(tmpl), nullptr);
        m_dir = tmpl;
        std::filesystem::copy_file(std::string(PHONG_TEST_DATA_DIR) + "/models/tetra.obj", m_dir + "/tetra.obj");
    }
    void TearDown() override
    {
        if (!m_dir.empty())
            std::filesystem::remove_all(m_dir);
    }
    std::string write(const std::string &name, const std::string &json)
    {
        std::ofstream(m_dir + "/" + name, std::ios::binary) << json;
        return m_dir + "/" + name;
    }
    /// Both commands on `scene` with `options`; the two files' bytes.
    std::pair<std::string, std::string> both(const std::string &scene, const std::string &options,
                                             const std::string &ext = ".png")
    {
        const std::string editorOut = m_dir + "/editor" + ext, renderOut = m_dir + "/render" + ext;
        // A home of its own: the editor reads and writes its settings there.
        const std::string home = "HOME='" + m_dir + "/home' ";
        EXPECT_EQ(run(home + "'" + kBin + "/phong-editor' '" + scene + "' --screenshot '" + editorOut + "' " +
                      options + " 2>/dev/null"),
                  0);
        EXPECT_EQ(run("'" + kBin + "/phong-render' '" + scene + "' -o '" + renderOut + "' " + options +
                      " 2>/dev/null"),
                  0);
        return {readAll(editorOut), readAll(renderOut)};
    }
    std::string m_dir;
};

TEST_F(EditorCli, globalScreenshotIsByteIdenticalToPhongRenderWithMirrorsEnvironmentSoftLightsAndMeshes)
{
    const std::string scene = write("mirrors.json", kMirrorScene);
    const auto [editor, render] = both(scene, "--illumination global --samples 64 --size 160x120");
    ASSERT_FALSE(render.empty());
    EXPECT_EQ(editor.size(), render.size());
    EXPECT_TRUE(editor == render) << "phong-editor --screenshot and phong-render wrote different files";
}

TEST_F(EditorCli, aGlobalSceneFileAndTheBouncesOverrideGiveTheSameFileAsPhongRender)
{
    // The Cornell box preset says "global" itself; a mirror ball in it, two bounces.
    core::Scene cornell = core::cornellBoxScene();
    cornell.objects.back().material.km = core::Color(0.9, 0.9, 0.9);
    const std::string scene = write("cornell.json", core::writeScene(cornell));
    const auto [editor, render] = both(scene, "--bounces 2 --samples 16 --size 96x72");
    ASSERT_FALSE(render.empty());
    EXPECT_TRUE(editor == render) << "phong-editor --screenshot and phong-render wrote different files";
}

TEST_F(EditorCli, aGlobalFloatScreenshotIsPhongRendersFloatFileByteForByte)
{
    // CONTRACT §3: the path tracer's unclamped means; an .exr with phong-render's header too.
    const std::string scene = write("mirrors.json", kMirrorScene);
    for (const std::string ext : {".pfm", ".exr"}) {
        const auto [editor, render] = both(scene, "--illumination global --samples 16 --size 96x72", ext);
        ASSERT_FALSE(render.empty()) << ext;
        EXPECT_TRUE(editor == render) << ext << ": phong-editor --screenshot and phong-render wrote different files";
    }
}

}  // namespace
