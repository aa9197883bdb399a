// Assimp and Embree are modules loaded at run time (core/module/runtimemodule.h): the path of
// phong-render --backend cpu (scene, meshes, 8-bit render, PNG) maps neither library for a
// scene of builtins, and maps each once a scene has a model file. /proc/self/maps lists every
// object mapped into this process. ctest runs each test in a process of its own; run as one
// binary, the builtin test comes first, before anything has loaded a module.
#include "core/cpu/cpurenderer.h"
#include "core/cpu/trianglerays.h"
#include "core/io/imageio.h"
#include "core/io/modelimport.h"
#include "core/io/scenemeshes.h"
#include "core/module/runtimemodule.h"

#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <iterator>
#include <string>

namespace {

const std::string kModels = std::string(PHONG_TEST_DATA_DIR) + "/models";

std::string maps()
{
    std::ifstream in("/proc/self/maps");
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

bool mapped(const std::string &library)
{
    return maps().find(library) != std::string::npos;
}

/// What phong-render does for a local scene on the cpu backend, to a file.
void renderLikePhongRender(const core::Scene &scene, const std::string &folder)
{
    const core::Result<core::MeshList> meshes = core::loadSceneMeshes(scene, folder);
    ASSERT_TRUE(meshes) << meshes.error().rawMessage();
    core::CpuRenderOptions o;
    o.width = 48;
    o.height = 32;
    o.meshes = &meshes.value();
    const std::string out = "/tmp/phong-runtimemodules-" + std::to_string(::getpid()) + ".png";
    ASSERT_TRUE(core::writeImageFile(core::renderCpuRgba8(scene, o, true), out));
    std::remove(out.c_str());
}

TEST(RuntimeModules, aSceneOfBuiltinsMapsNeitherAssimpNorEmbree)
{
    ASSERT_TRUE(mapped("libc.so")) << "not a maps listing";  // the check can see a library
    core::Scene s = core::ballScene();
    core::Object cube;
    cube.geometry.kind = core::GeometryKind::Cube;
    cube.castsShadows = true;
    s.objects.push_back(cube);
    s.lights[1].shadows = true;  // ShadowTracer too: builtins only
    renderLikePhongRender(s, kModels);
    for (const char *lib : {"libassimp", "libembree", "libphong_assimp", "libphong_embree", "libdraco"})
        EXPECT_FALSE(mapped(lib)) << lib << " is mapped:\n" << maps();
}

TEST(RuntimeModules, aModelFileMapsAssimpAndEmbreeThroughTheirModules)
{
    core::Scene s = core::ballScene();
    core::Object tetra;
    tetra.geometry.kind = core::GeometryKind::File;
    tetra.geometry.file = "tetra.obj";
    s.objects.push_back(tetra);
    s.lights[1].shadows = true;
    renderLikePhongRender(s, kModels);
    for (const char *lib : {"libphong_assimp.so", "libassimp", "libphong_embree.so", "libembree"})
        EXPECT_TRUE(mapped(lib)) << lib << " is not mapped:\n" << maps();
    EXPECT_EQ(core::TriangleRays::unavailable(), std::nullopt);
}

TEST(RuntimeModules, modulesComeFromTheLibFolderBesideTheExecutable)
{
    const std::string dir = core::runtimeModuleDirectory();
    EXPECT_EQ(dir, std::string(PHONG_BIN_DIR) + "/../lib");
    const core::RuntimeModule &m = core::loadRuntimeModule("phong_embree");
    ASSERT_TRUE(m) << m.problem;
    EXPECT_NE(m.symbol("phongRaysIntersect"), nullptr);
    EXPECT_EQ(&core::loadRuntimeModule("phong_embree"), &m);  // loaded once
    const core::RuntimeModule &missing = core::loadRuntimeModule("phong_no_such_module");
    EXPECT_FALSE(missing);
    EXPECT_NE(missing.problem.find("libphong_no_such_module.so"), std::string::npos) << missing.problem;
}

TEST(RuntimeModules, theAssimpModuleAnswersForModelImport)
{
    EXPECT_TRUE(core::isModelFileSupported("a.obj"));
    EXPECT_NE(core::supportedModelExtensions().find("*.ply"), std::string::npos);
    EXPECT_EQ(core::assimpVersion().rfind("5.", 0), 0u) << core::assimpVersion();
    EXPECT_TRUE(mapped("libphong_assimp.so"));
}

}  // namespace
