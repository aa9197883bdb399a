// core/io/scenemeshes.h: the one scene-to-meshes loader and its one path rule.
#include "core/io/sceneio.h"
#include "core/io/scenemeshes.h"

#include <gtest/gtest.h>

#include <atomic>
#include <filesystem>

#include <unistd.h>

namespace {

const std::string kModels = std::string(PHONG_TEST_DATA_DIR) + "/models";

core::Scene sceneWithModel(const std::string &file)
{
    core::Scene s = core::ballScene();
    core::Object o;
    o.name = "tetra";
    o.geometry.kind = core::GeometryKind::File;
    o.geometry.file = file;
    s.objects.push_back(o);
    return s;
}

TEST(SceneMeshes, pathsAreRelativeToTheSceneFolderAndAbsolutePathsStay)
{
    EXPECT_EQ(core::resolveInFolder("/data/scenes", "models/a.obj"), "/data/scenes/models/a.obj");
    EXPECT_EQ(core::resolveInFolder("/data/scenes", "../models/a.obj"), "/data/models/a.obj");
    EXPECT_EQ(core::resolveInFolder("/data/scenes", "/abs/a.obj"), "/abs/a.obj");
    EXPECT_EQ(core::resolveInFolder("", "a.obj"), "a.obj");
    EXPECT_EQ(core::resolveInFolder(".", "a.obj"), "a.obj");
    // The scene file's own rule is the same one, through its folder.
    EXPECT_EQ(core::resolveScenePath("/data/scenes/s.json", "models/a.obj"),
              core::resolveInFolder("/data/scenes", "models/a.obj"));
    EXPECT_EQ(core::resolveScenePath("s.json", "a.obj"), "a.obj");
}

TEST(SceneMeshes, aFileObjectGetsItsModelAndBuiltinsGetEmptyMeshes)
{
    const core::Scene s = sceneWithModel("tetra.obj");
    const core::Result<core::MeshList> meshes = core::loadSceneMeshes(s, kModels);
    ASSERT_TRUE(meshes) << meshes.error().rawMessage();
    ASSERT_EQ(meshes.value().size(), s.objects.size());
    for (size_t i = 0; i + 1 < s.objects.size(); ++i)
        EXPECT_EQ(meshes.value()[i], nullptr) << "builtin object " << i;
    ASSERT_NE(meshes.value().back(), nullptr);
    EXPECT_EQ(meshes.value().back()->triangleCount(), 4u);  // a tetrahedron
}

TEST(SceneMeshes, theFirstUnreadableModelNamesItsObjectAndThePathOpened)
{
    core::Scene s = sceneWithModel("tetra.obj");
    s.objects.push_back(sceneWithModel("missing/none.obj").objects.back());
    core::SceneMeshFailure failed;
    const core::Result<core::MeshList> meshes = core::loadSceneMeshes(s, kModels, {}, &failed);
    ASSERT_FALSE(meshes);
    EXPECT_EQ(failed.object, s.objects.size() - 1);
    EXPECT_EQ(failed.path, std::string(kModels) + "/missing/none.obj");
    EXPECT_EQ(meshes.error().file, failed.path);
}

TEST(SceneMeshes, progressRisesToOneAndACancelStopsBeforeTheNextModel)
{
    core::Scene s = sceneWithModel("tetra.obj");
    s.objects.push_back(sceneWithModel("tetra-ascii.ply").objects.back());
    std::vector<float> seen;
    core::SceneMeshOptions options;
    options.progress = [&](float f) {
        seen.push_back(f);
        return true;
    };
    ASSERT_TRUE(core::loadSceneMeshes(s, kModels, options));
    ASSERT_FALSE(seen.empty());
    for (size_t i = 1; i < seen.size(); ++i)
        EXPECT_GE(seen[i], seen[i - 1]);
    EXPECT_FLOAT_EQ(seen.back(), 1.0f);

    std::atomic<bool> cancel {true};
    core::SceneMeshOptions cancelled;
    cancelled.import.cancel = &cancel;
    core::SceneMeshFailure failed;
    const auto r = core::loadSceneMeshes(s, kModels, cancelled, &failed);
    ASSERT_FALSE(r);
    EXPECT_EQ(r.error().reason, "cancelled");
    EXPECT_EQ(failed.object, core::SceneMeshFailure::kNoObject);
}

}  // namespace

namespace {

TEST(SceneMeshes, openingASceneFileReadsItsModelsFromTheFilesFolder)
{
    const std::filesystem::path dir =
        std::filesystem::temp_directory_path() / ("scenemeshes_test-" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir / "sub");
    std::filesystem::copy_file(kModels + "/tetra.obj", dir / "sub" / "tetra.obj",
                               std::filesystem::copy_options::overwrite_existing);
    const std::string file = (dir / "scene.json").string();
    ASSERT_TRUE(core::writeFileAtomically(file, core::writeScene(sceneWithModel("sub/tetra.obj"))));
    const core::Result<core::OpenedScene> opened = core::openSceneFile(file);
    ASSERT_TRUE(opened) << opened.error().rawMessage();
    EXPECT_EQ(opened.value().scene, sceneWithModel("sub/tetra.obj"));
    ASSERT_EQ(opened.value().meshes.size(), opened.value().scene.objects.size());
    ASSERT_NE(opened.value().meshes.back(), nullptr);
    EXPECT_EQ(opened.value().meshes.back()->triangleCount(), 4u);

    // A model that is not there: the model's error, the scene not half-opened.
    ASSERT_TRUE(core::writeFileAtomically(file, core::writeScene(sceneWithModel("sub/gone.obj"))));
    const core::Result<core::OpenedScene> missing = core::openSceneFile(file);
    ASSERT_FALSE(missing);
    EXPECT_EQ(missing.error().file, (dir / "sub" / "gone.obj").string());
    std::filesystem::remove_all(dir);
}

}  // namespace
