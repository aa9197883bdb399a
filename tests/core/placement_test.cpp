// core/view/placement.h: the floor, the subject of a new light, and where a new object goes.
#include "core/view/placement.h"

#include <gtest/gtest.h>

namespace {

core::Object builtin(core::GeometryKind kind, glm::dvec3 at, double scale = 1.0)
{
    core::Object o;
    o.geometry.kind = kind;
    o.transform.translate = at;
    o.transform.scale = glm::dvec3(scale);
    return o;
}

core::Box worldBox(const core::Object &o)
{
    return *core::objectWorldBox(o, nullptr);
}

bool overlaps(const core::Box &a, const core::Box &b)
{
    return glm::all(glm::lessThan(a.lo, b.hi)) && glm::all(glm::lessThan(b.lo, a.hi));
}

TEST(Placement, theDefaultScenesFloorIsTheWidePlaneUnderTheBall)
{
    const core::Scene s = core::defaultScene();
    const std::optional<size_t> floor = core::floorObject(s, {});
    ASSERT_TRUE(floor);
    EXPECT_EQ(s.objects[*floor].name, "floor");
    EXPECT_FALSE(core::floorObject(core::ballScene(), {}));  // no plane: no floor
}

TEST(Placement, aPlaneThatSomethingReachesBelowOrThatIsTiltedIsNoFloor)
{
    core::Scene s = core::ballScene();
    s.objects.push_back(builtin(core::GeometryKind::Plane, {0.0, 0.0, 0.0}, 4.0));  // through the ball
    EXPECT_FALSE(core::floorObject(s, {}));
    s.objects.back().transform.translate.y = -1.0;
    EXPECT_TRUE(core::floorObject(s, {}));
    s.objects.back().transform.rotateDeg = {90.0, 0.0, 0.0};  // a wall
    EXPECT_FALSE(core::floorObject(s, {}));
}

TEST(Placement, aNewObjectStandsOnTheFloorBesideTheOthersAndInsideNone)
{
    const core::Scene s = core::defaultScene();
    const core::Object cube = builtin(core::GeometryKind::Cube, {0.0, 0.0, 0.0});
    const glm::dvec3 offset = core::besideOthers(s, {}, worldBox(cube));
    core::Object placed = cube;
    placed.transform.translate += offset;
    const core::Box box = worldBox(placed);
    EXPECT_DOUBLE_EQ(box.lo.y, -1.0);  // on the floor's top
    for (const core::Object &o : s.objects) {
        if (o.geometry.kind != core::GeometryKind::Plane) {
            EXPECT_FALSE(overlaps(box, worldBox(o))) << o.name;
        }
    }
    const core::Box floor = worldBox(s.objects[*core::floorObject(s, {})]);
    EXPECT_GE(box.lo.x, floor.lo.x);
    EXPECT_LE(box.hi.x, floor.hi.x);
    EXPECT_GT(box.lo.x, 1.0);  // to the right of the ball
}

TEST(Placement, whenTheRightSideIsOffTheFloorTheObjectGoesLeftOrBehind)
{
    core::Scene s;
    s.objects.push_back(builtin(core::GeometryKind::Plane, {0.0, -1.0, 0.0}, 2.0));  // [−2, 2]²
    s.objects.push_back(builtin(core::GeometryKind::Sphere, {1.0, 0.0, 0.0}));       // at the right edge
    const core::Object cube = builtin(core::GeometryKind::Cube, {0.0, 0.0, 0.0}, 0.5);
    core::Object placed = cube;
    placed.transform.translate += core::besideOthers(s, {}, worldBox(cube));
    const core::Box box = worldBox(placed);
    EXPECT_LT(box.hi.x, 0.0);  // left of the ball: the right side has no floor
    EXPECT_GE(box.lo.x, -2.0);
    EXPECT_DOUBLE_EQ(box.lo.y, -1.0);
}

TEST(Placement, inAnEmptySceneTheObjectIsCentredAtTheOrigin)
{
    const core::Object cube = builtin(core::GeometryKind::Cube, {3.0, 4.0, 5.0});
    EXPECT_EQ(core::besideOthers(core::Scene {}, {}, worldBox(cube)), glm::dvec3(-3.0, -4.0, -5.0));
}

TEST(Placement, theSubjectIsTheSelectionElseTheObjectsOnTheFloor)
{
    core::Scene s = core::defaultScene();
    s.objects.push_back(builtin(core::GeometryKind::Cube, {3.0, 0.0, 0.0}));
    const core::SceneSphere selected = core::placementSubject(s, {}, 2);
    EXPECT_EQ(selected.centre, glm::dvec3(3.0, 0.0, 0.0));
    EXPECT_DOUBLE_EQ(selected.radius, std::sqrt(3.0));
    const core::SceneSphere all = core::placementSubject(s, {}, -1);  // ball and cube, not the floor
    EXPECT_EQ(all.centre, glm::dvec3(1.5, 0.0, 0.0));
}

TEST(Placement, aPointIsOutsideWhenItIsInNoObjectsBoxAndAboveTheFloor)
{
    const core::Scene s = core::defaultScene();
    EXPECT_FALSE(core::outsideObjects(s, {}, {0.0, 0.0, 0.0}, 0.1));   // in the ball
    EXPECT_FALSE(core::outsideObjects(s, {}, {3.0, -1.5, 0.0}, 0.1));  // under the floor
    EXPECT_FALSE(core::outsideObjects(s, {}, {0.0, 1.05, 0.0}, 0.1));  // within the margin
    EXPECT_TRUE(core::outsideObjects(s, {}, {0.0, 1.5, 0.0}, 0.1));
}

TEST(Placement, aSpotWithALookAtIsAimedAtTheCentreOfItsObjectOrAtItsPoint)
{
    core::Scene s = core::defaultScene();
    core::Light spot;
    spot.type = core::LightType::Spot;
    spot.position = {3.0, 4.0, 0.0};
    spot.lookAt = core::Light::LookAt {"ball", {}};
    s.lights.push_back(spot);
    EXPECT_TRUE(core::aimAtLookAt(s, {}));
    EXPECT_NEAR(glm::length(s.lights.back().direction - glm::normalize(glm::dvec3(-3.0, -4.0, 0.0))), 0.0,
                1e-15);
    EXPECT_FALSE(core::aimAtLookAt(s, {}));              // aimed already: nothing changes
    s.objects[0].transform.translate = {3.0, 0.0, 0.0};  // the ball moves under the spot
    EXPECT_TRUE(core::aimAtLookAt(s, {}));
    EXPECT_EQ(s.lights.back().direction, glm::dvec3(0.0, -1.0, 0.0));
    s.lights.back().lookAt = core::Light::LookAt {{}, {3.0, 4.0, 2.0}};  // a point
    EXPECT_TRUE(core::aimAtLookAt(s, {}));
    EXPECT_EQ(s.lights.back().direction, glm::dvec3(0.0, 0.0, 1.0));
    // At its own target, or aimed at an object that is not there: the direction stays.
    s.lights.back().lookAt = core::Light::LookAt {{}, spot.position};
    EXPECT_FALSE(core::aimAtLookAt(s, {}));
    s.lights.back().lookAt = core::Light::LookAt {"no such object", {}};
    EXPECT_FALSE(core::aimAtLookAt(s, {}));
    EXPECT_EQ(s.lights.back().direction, glm::dvec3(0.0, 0.0, 1.0));
}

}  // namespace
