// core/view/shadowplan.h without GL: which part of the window a receiver's shadow lookups can
// find a caster in (receiverFootprint, the union of shadowFootprint over the lights), and
// which receivers keep their own soft terminator outside it.
#include "core/model/shadowcasters.h"
#include "core/view/scenebounds.h"
#include "core/view/shadowplan.h"

#include <gtest/gtest.h>

namespace {

constexpr int kW = 320, kH = 240;

/// A ball over a floor, lit by one shadowing point light of radius `radius` at `position`.
core::Scene ballOverFloor(double radius, core::Vec3 position = {1.0, 4.0, 1.0})
{
    core::Scene s;
    s.camera.eye = {0.0, 2.5, 5.0};
    s.camera.target = {0.0, 0.3, 0.0};
    core::Light light;
    light.type = core::LightType::Point;
    light.position = position;
    light.shadows = true;
    light.radius = radius;
    s.lights = {light};
    core::Object ball;
    ball.transform.translate = {0.0, 0.8, 0.0};
    ball.transform.scale = core::Vec3(0.8);
    core::Object floor;
    floor.geometry.kind = core::GeometryKind::Plane;
    floor.transform.scale = core::Vec3(4.0);
    s.objects = {ball, floor};
    return s;
}

std::vector<core::ShadowMapPlan> plansFor(const core::Scene &s)
{
    std::vector<core::BoundingSphere> spheres;
    for (const core::Object &o : s.objects)
        spheres.push_back(*core::worldBoundingSphere(o, nullptr));
    std::vector<core::ShadowMapPlan> plans;
    for (const core::Light &l : s.lights)
        plans.push_back(core::planShadowMap(l, core::shadowCasters(s, l, nullptr), spheres, 1024, -1, 0));
    return plans;
}

core::ReceiverFootprint footprintOf(const core::Scene &s, const std::vector<core::ShadowMapPlan> &plans,
                                    size_t object)
{
    const core::ClipPlanes clip = core::clipPlanes(s, {});
    const glm::dmat4 vp = core::projectionMatrix(s.camera, double(kW) / kH, clip.zNear, clip.zFar) *
                          core::viewMatrix(s.camera);
    const glm::dvec3 lo = s.objects[object].geometry.kind == core::GeometryKind::Plane ? glm::dvec3(-1, 0, -1)
                                                                                       : glm::dvec3(-1.0);
    const glm::dvec3 hi(1.0);
    return core::receiverFootprint(plans, s, nullptr, object, core::modelMatrix(s.objects[object].transform), lo,
                                   hi, vp, core::WindowRect {0, 0, kW, kH});
}

TEST(WindowRect, anEmptyRectIsTheUnitOfUniteAndPixelBoundsRoundOutwardsThenClamp)
{
    const core::WindowRect a {10, 20, 30, 40}, b {25, 5, 50, 35};
    EXPECT_EQ(core::unite(a, {}), a);
    EXPECT_EQ(core::unite({}, b), b);
    EXPECT_EQ(core::unite(a, b), (core::WindowRect {10, 5, 50, 40}));
    EXPECT_EQ(core::intersect(a, b), (core::WindowRect {25, 20, 30, 35}));
    // [10.5, 20.2] × [3.9, 7.0] widened by 2: floor − 2 and ceil + 2, then clamped to the view.
    const core::WindowRect view {0, 0, 21, 100};
    EXPECT_EQ(core::pixelBounds({10.5, 3.9}, {20.2, 7.0}, 2.0, view), (core::WindowRect {8, 1, 21, 9}));
}

TEST(ReceiverFootprint, aReceiverNoCasterCanReachHasNoFootprintAndTheFloorUnderTheBallHasOne)
{
    const core::Scene s = ballOverFloor(0.0);
    const std::vector<core::ShadowMapPlan> plans = plansFor(s);
    ASSERT_NE(plans[0].kind, core::ShadowMapKind::None);
    // The ball is convex and the only other object, the floor, lies below it, away from the
    // light: nothing can shadow the ball, so no lookup of it can find a caster.
    EXPECT_TRUE(footprintOf(s, plans, 0).box.empty());
    const core::WindowRect floor = footprintOf(s, plans, 1).box;
    ASSERT_FALSE(floor.empty());
    EXPECT_GE(floor.x0, 0);
    EXPECT_LE(floor.x1, kW);
    EXPECT_LT(floor.x1 - floor.x0, kW);  // the ball's shadow, not the whole floor
}

TEST(ReceiverFootprint, theFootprintOfTwoLightsIsTheUnionOfEachLightsFootprint)
{
    core::Scene s = ballOverFloor(0.0, {2.0, 4.0, 0.5});
    core::Light second = s.lights[0];
    second.position = {-2.0, 4.0, 0.5};
    s.lights.push_back(second);
    const std::vector<core::ShadowMapPlan> both = plansFor(s);
    const core::WindowRect u = footprintOf(s, both, 1).box;
    for (size_t li = 0; li < 2; ++li) {
        std::vector<core::ShadowMapPlan> one = both;
        one[1 - li] = {};
        const core::WindowRect b = footprintOf(s, one, 1).box;
        ASSERT_FALSE(b.empty());
        EXPECT_LE(u.x0, b.x0);
        EXPECT_LE(u.y0, b.y0);
        EXPECT_GE(u.x1, b.x1);
        EXPECT_GE(u.y1, b.y1);
    }
    const core::WindowRect left = footprintOf(s, {both[0], {}}, 1).box;
    const core::WindowRect right = footprintOf(s, {{}, both[1]}, 1).box;
    EXPECT_EQ(u.x0, std::min(left.x0, right.x0));
    EXPECT_EQ(u.x1, std::max(left.x1, right.x1));
}

TEST(ReceiverFootprint, aSphereKeepsItsOwnSoftTerminatorAndAPlaneHasNone)
{
    // A light whose sphere cuts the floor's plane: a sphere's tangent plane hides part of it
    // from the sphere itself, a plane hides none of it from itself (CONTRACT §4).
    const core::Scene soft = ballOverFloor(0.9, {1.6, 0.6, 0.5});
    const std::vector<core::ShadowMapPlan> plans = plansFor(soft);
    EXPECT_TRUE(footprintOf(soft, plans, 0).needsSelf);
    EXPECT_FALSE(footprintOf(soft, plans, 1).needsSelf);
    // A hard light: no soft terminator for anyone (n·l > 0 is the whole of it).
    const core::Scene hard = ballOverFloor(0.0);
    EXPECT_FALSE(footprintOf(hard, plansFor(hard), 0).needsSelf);
}

}  // namespace
