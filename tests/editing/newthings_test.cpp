// Where the Document puts what a user adds (ui/editing/lightplacement.h, core/view/placement.h):
// in view, outside every object, aimed at the selection, beside the others on the floor.
#include "core/view/placement.h"
#include "ui/editing/document.h"
#include "ui/editing/lightplacement.h"

#include <QCoreApplication>
#include <QUndoStack>

#include <gtest/gtest.h>

namespace {

core::Box boxOf(const ui::Document &doc, int object)
{
    return *core::objectWorldBox(doc.scene().objects[size_t(object)], nullptr);
}

bool overlaps(const core::Box &a, const core::Box &b)
{
    return glm::all(glm::lessThan(a.lo, b.hi)) && glm::all(glm::lessThan(b.lo, a.hi));
}

TEST(NewThings, theDefaultScenesKeyLightIsInViewAndCastsASoftShadowOnAFloor)
{
    const core::Scene s = core::defaultScene();
    const core::Light &key = s.lights[1];
    EXPECT_TRUE(ui::insideView(s.camera, key.position));
    EXPECT_TRUE(key.shadows);
    EXPECT_GT(key.radius, 0.0);
    EXPECT_TRUE(core::floorObject(s, {}));
}

TEST(NewThings, aNewObjectIsNotPlacedInsideTheBallButOnTheFloorBesideIt)
{
    ui::Document doc;  // the default scene: a ball on a floor
    const int cube = doc.addObject(core::GeometryKind::Cube);
    ASSERT_GE(cube, 0);
    const core::Box box = boxOf(doc, cube);
    EXPECT_FALSE(overlaps(box, boxOf(doc, 0))) << "inside the ball";
    EXPECT_DOUBLE_EQ(box.lo.y, -1.0);  // standing on the floor
    EXPECT_EQ(doc.selectedObject(), cube);
    doc.undoStack()->undo();  // one step
    EXPECT_EQ(doc.scene(), core::defaultScene());
}

TEST(NewThings, aNewSpotIsInViewOutsideEveryObjectFarEnoughAndAimedAtTheSelection)
{
    ui::Document doc;
    const int cube = doc.addObject(core::GeometryKind::Cube);  // selected
    const core::Vec3 centre = 0.5 * (boxOf(doc, cube).lo + boxOf(doc, cube).hi);
    const int spot = doc.addLight(core::LightType::Spot);
    ASSERT_GE(spot, 0);
    const core::Light &l = doc.scene().lights[size_t(spot)];
    EXPECT_TRUE(ui::insideView(doc.scene().camera, l.position));
    EXPECT_TRUE(core::outsideObjects(doc.scene(), {}, l.position, 0.1));
    // Aimed at the selected cube, from far enough that its cone covers the cube (radius √3).
    EXPECT_GT(glm::dot(glm::normalize(l.direction), glm::normalize(centre - l.position)), 0.9999);
    const double d = glm::length(centre - l.position);
    EXPECT_GE(d * std::tan(glm::radians(l.cutoffDeg)), std::sqrt(3.0));
}

TEST(NewThings, aNewSpotInTheDefaultViewLightsTheBallFromAboveItWithAConeThatCoversIt)
{
    ui::Document doc;  // the default scene, the ball selected
    doc.setSelectedObject(0);
    const int spot = doc.addLight(core::LightType::Spot);
    ASSERT_GE(spot, 0);
    const core::Light &l = doc.scene().lights[size_t(spot)];
    const core::Vec3 centre = 0.5 * (boxOf(doc, 0).lo + boxOf(doc, 0).hi);
    EXPECT_TRUE(ui::insideView(doc.scene().camera, l.position));
    EXPECT_TRUE(core::outsideObjects(doc.scene(), {}, l.position, 0.1)) << "above the floor, outside the ball";
    EXPECT_GT(l.position.y, centre.y + 0.5) << "from above, so the shadow falls on the floor";
    const double d = glm::length(centre - l.position);
    EXPECT_GE(d * std::tan(glm::radians(l.cutoffDeg)), std::sqrt(3.0));
}

TEST(NewThings, everyNewPointLightIsInViewAndOutsideEveryObject)
{
    ui::Document doc;
    for (int k = 0; k < 6; ++k) {
        const int i = doc.addLight(core::LightType::Point);
        ASSERT_GE(i, 0);
        const core::Vec3 p = doc.scene().lights[size_t(i)].position;
        EXPECT_TRUE(ui::insideView(doc.scene().camera, p)) << k;
        EXPECT_TRUE(core::outsideObjects(doc.scene(), {}, p, 0.1)) << k;
    }
}

TEST(NewThings, aNewSpotKeepsAimingAtTheSelectedObjectAsEitherMovesUntilItsDirectionIsTyped)
{
    ui::Document doc;
    doc.setSelectedObject(0);  // the ball
    const int spot = doc.addLight(core::LightType::Spot);
    ASSERT_GE(spot, 0);
    ASSERT_TRUE(doc.scene().lights[size_t(spot)].lookAt);
    EXPECT_EQ(doc.scene().lights[size_t(spot)].lookAt->object, "ball");
    const auto aimedAtBall = [&] {
        const core::Light &l = doc.scene().lights[size_t(spot)];
        const core::Vec3 centre = 0.5 * (boxOf(doc, 0).lo + boxOf(doc, 0).hi);
        return glm::dot(glm::normalize(l.direction), glm::normalize(centre - l.position)) > 1.0 - 1e-12;
    };
    EXPECT_TRUE(aimedAtBall());
    core::Light moved = doc.scene().lights[size_t(spot)];
    moved.position += core::Vec3(1.5, 0.5, -1.0);  // the spot moves (a gizmo drag)
    ASSERT_TRUE(doc.setLight(spot, moved));
    EXPECT_TRUE(aimedAtBall());
    core::Object ball = doc.scene().objects[0];
    ball.transform.translate.x -= 1.0;  // the ball moves
    ASSERT_TRUE(doc.setObject(0, ball));
    EXPECT_TRUE(aimedAtBall());
    core::Light typed = doc.scene().lights[size_t(spot)];
    typed.direction = {0.0, -1.0, 0.0};  // a typed direction frees it
    ASSERT_TRUE(doc.setLight(spot, typed));
    EXPECT_FALSE(doc.scene().lights[size_t(spot)].lookAt);
    EXPECT_EQ(doc.scene().lights[size_t(spot)].direction, core::Vec3(0.0, -1.0, 0.0));
}

TEST(NewThings, duplicateMakesOneUndoableCopyBesideTheOthersAndSelectsIt)
{
    ui::Document doc;
    const int copy = doc.duplicateObject(0);  // the ball
    ASSERT_EQ(copy, 1);
    const core::Object &o = doc.scene().objects[1];
    EXPECT_EQ(o.name, "ball copy");
    EXPECT_EQ(o.material, doc.scene().objects[0].material);
    EXPECT_FALSE(overlaps(boxOf(doc, 1), boxOf(doc, 0)));
    EXPECT_DOUBLE_EQ(boxOf(doc, 1).lo.y, -1.0);
    EXPECT_EQ(doc.selectedObject(), 1);
    EXPECT_EQ(doc.duplicateObject(0), 1);
    EXPECT_EQ(doc.scene().objects[1].name, "ball copy 2");
    doc.undoStack()->undo();
    doc.undoStack()->undo();
    EXPECT_EQ(doc.scene(), core::defaultScene());
    EXPECT_EQ(doc.duplicateObject(7), -1);
}

}  // namespace

int main(int argc, char **argv)
{
    QCoreApplication app(argc, argv);
    ::testing::InitGoogleTest(&argc, argv);
    return RUN_ALL_TESTS();
}
