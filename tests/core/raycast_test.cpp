// core::castRay: the primary ray of the CPU renderer, one at a time.
#include "core/cpu/raycast.h"
#include "core/model/phongshading.h"

#include <gtest/gtest.h>

namespace {

core::Scene sphereScene()
{
    core::Scene s = core::ballScene();  // unit sphere at the origin, eye at (0, 0, 4)
    return s;
}

TEST(CastRay, centreRayHitsTheUnitSphereAtItsNearPoleWithTheOutwardNormal)
{
    core::CpuRenderOptions o;
    o.width = 80;
    o.height = 60;
    const core::RayHit hit = core::castRay(sphereScene(), o, 0.0, 0.0);
    ASSERT_TRUE(hit.hit);
    EXPECT_EQ(hit.objectIndex, 0);
    EXPECT_NEAR(hit.p.x, 0.0, 1e-12);
    EXPECT_NEAR(hit.p.z, 1.0, 1e-12);
    EXPECT_NEAR(hit.n.z, 1.0, 1e-12);
}

TEST(CastRay, hitPointLiesOnTheSurfaceAndOnTheRayThroughThePixel)
{
    core::CpuRenderOptions o;
    o.width = 80;
    o.height = 60;
    const core::Scene s = sphereScene();
    const core::RayHit hit = core::castPixelRay(s, o, 47.5, 22.5);
    ASSERT_TRUE(hit.hit);
    EXPECT_NEAR(glm::length(hit.p), 1.0, 1e-12);      // on the unit sphere
    EXPECT_NEAR(glm::dot(hit.n, hit.p), 1.0, 1e-12);  // outward unit normal
    // Projected back, the point lands on the pixel centre it was cast through.
    const glm::dvec4 clip = core::projectionMatrix(s.camera, 80.0 / 60.0, 0.1, 100.0) *
                            core::viewMatrix(s.camera) * glm::dvec4(hit.p, 1.0);
    EXPECT_NEAR((clip.x / clip.w + 1.0) * 0.5 * 80.0, 47.5, 1e-9);
    EXPECT_NEAR((1.0 - clip.y / clip.w) * 0.5 * 60.0, 22.5, 1e-9);
}

TEST(CastRay, rayPastEveryObjectMissesAndNearerObjectWins)
{
    core::CpuRenderOptions o;
    o.width = 80;
    o.height = 60;
    core::Scene s = sphereScene();
    EXPECT_FALSE(core::castRay(s, o, 0.95, 0.95).hit);
    core::Object front = s.objects[0];
    front.transform.translate = core::Vec3(0.0, 0.0, 2.0);
    front.transform.scale = core::Vec3(0.25);
    s.objects.push_back(front);
    const core::RayHit hit = core::castRay(s, o, 0.0, 0.0);
    ASSERT_TRUE(hit.hit);
    EXPECT_EQ(hit.objectIndex, 1);
    EXPECT_NEAR(hit.p.z, 2.25, 1e-12);
}

}  // namespace
