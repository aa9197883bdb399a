// The preset scenes of File → New from Preset (core/model/scenepresets): each is a valid v1
// scene that round-trips, and the Cornell box shows what it is there for, colour bleed.
#include "core/cpu/pathtracer.h"
#include "core/io/sceneio.h"
#include "core/model/scenepresets.h"

#include <gtest/gtest.h>

#include <fstream>
#include <iterator>
#include <set>
#include <string>

namespace {

TEST(ScenePresets, everyPresetIsAValidSceneThatRoundTripsAndTheFirstIsTheDefault)
{
    const auto &presets = core::scenePresets();
    ASSERT_GE(presets.size(), 2u);
    EXPECT_EQ(presets.front().make(), core::defaultScene());
    std::set<std::string> names;
    for (const core::ScenePreset &p : presets) {
        SCOPED_TRACE(std::string(p.name));
        EXPECT_TRUE(names.insert(std::string(p.name)).second);
        EXPECT_FALSE(p.what.empty());
        const core::Scene s = p.make();
        ASSERT_TRUE(core::validateScene(s).ok()) << core::validateScene(s).error().message();
        const core::Result<core::Scene> back = core::parseScene(core::writeScene(s), "preset.json");
        ASSERT_TRUE(back.ok()) << back.error().message();
        EXPECT_EQ(back.value(), s);
    }
}

TEST(ScenePresets, theShippedCornellBoxFileIsThePresetForTheCommandLine)
{
    // app/bench/configs/cornell-box.json (`phong-gi-tradeoff --print-cornell-box`) is what phong-render
    // and the benchmarks read: it must stay the editor's preset.
    std::ifstream in(std::string(PHONG_SOURCE_DIR) + "/app/bench/configs/cornell-box.json");
    ASSERT_TRUE(in.good());
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    EXPECT_EQ(text, core::writeScene(core::cornellBoxScene()));
}

TEST(ScenePresets, theCornellBoxIsGlobalAndItsRedWallBleedsOntoTheWhiteFloorWhichTheLocalModelLeavesWhite)
{
    const core::Scene s = core::cornellBoxScene();
    EXPECT_EQ(s.illumination.model, core::IlluminationModel::Global);
    // A floor point near the foot of the red wall (lower left of the picture).
    const int w = 48, h = 36, i = 11, j = 32;
    auto radiance = [&](const core::Scene &scene, int paths) {
        core::PathTraceOptions o;
        o.width = w;
        o.height = h;
        o.samples = paths;
        core::PathTracer t(scene, o);
        for (int k = 0; k < paths; ++k)
            t.pass();
        const size_t px = size_t(j) * size_t(w) + size_t(i);
        return core::Color(t.meanRadiance()[3 * px], t.meanRadiance()[3 * px + 1], t.meanRadiance()[3 * px + 2]);
    };
    const core::Color global = radiance(s, 128);
    core::Scene local = s;
    local.illumination.bounces = 0;
    const core::Color direct = radiance(local, 128);
    EXPECT_NEAR(direct.x, direct.y, 1e-12);            // white floor, white light: grey
    EXPECT_GT(global.x - global.y, 0.02) << global.x;  // red light from the wall
    EXPECT_GT(global.x, direct.x);                     // and more light than the direct alone
}

}  // namespace
