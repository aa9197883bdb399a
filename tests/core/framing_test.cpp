// core/view/framing.h: the camera fitted to a box (File → Import Model's frame).
#include "core/view/framing.h"

#include <gtest/gtest.h>

#include <cmath>

namespace {

TEST(Framing, frameBoxLooksAtTheBoxCentreAlongTheSameDirectionFromTheFittingDistance)
{
    core::Camera cam;
    cam.eye = {3.0, 2.0, 5.0};
    cam.target = {0.0, 0.5, 0.0};
    cam.fovYDeg = 40.0;
    const core::Box box {{-1.0, 0.0, -2.0}, {3.0, 2.0, 0.0}};
    const core::Camera c = core::frameBox(cam, box);
    EXPECT_EQ(c.target, glm::dvec3(1.0, 1.0, -1.0));
    const glm::dvec3 before = glm::normalize(cam.target - cam.eye);
    EXPECT_NEAR(glm::length(glm::normalize(c.target - c.eye) - before), 0.0, 1e-12);
    // The box's sphere (radius half its diagonal) fills the vertical field of view, +10 %.
    const double r = 0.5 * glm::length(box.hi - box.lo);
    EXPECT_NEAR(glm::length(c.eye - c.target), 1.1 * r / std::sin(glm::radians(20.0)), 1e-12);
    EXPECT_EQ(c.up, cam.up);
    EXPECT_EQ(c.fovYDeg, cam.fovYDeg);
}

TEST(Framing, frameBoxOfAPointKeepsADistanceAndAnUpParallelToTheViewIsReplaced)
{
    core::Camera down;
    down.eye = {0.0, 5.0, 0.0};
    down.target = {0.0, 0.0, 0.0};
    down.up = {0.0, 1.0, 0.0};  // along the view: a camera CONTRACT §2 would reject
    const core::Camera c = core::frameBox(down, {glm::dvec3(2.0), glm::dvec3(2.0)});
    EXPECT_EQ(c.target, glm::dvec3(2.0));
    EXPECT_GT(glm::length(c.eye - c.target), 0.0);  // radius at least 1e-6: not onto the target
    EXPECT_EQ(c.up, glm::dvec3(0.0, 0.0, 1.0));
    // Eye on the target: the view direction becomes −z.
    core::Camera onTarget;
    onTarget.eye = onTarget.target;
    const core::Camera f = core::frameBox(onTarget, {glm::dvec3(-1.0), glm::dvec3(1.0)});
    EXPECT_GT(f.eye.z, f.target.z);
    EXPECT_EQ(f.eye.x, f.target.x);
}

TEST(Framing, anAxisViewPutsTheEyeOnThatAxisAtTheSameDistanceAndKeepsTheTarget)
{
    core::Camera cam;
    cam.eye = {3.0, 2.0, 5.0};
    cam.target = {1.0, 0.5, -1.0};
    cam.fovYDeg = 40.0;
    const double d = glm::length(cam.eye - cam.target);
    const struct
    {
        core::AxisView view;
        glm::dvec3 side, up;
    } cases[] = {
        {core::AxisView::Front, {0, 0, 1}, {0, 1, 0}}, {core::AxisView::Back, {0, 0, -1}, {0, 1, 0}},
        {core::AxisView::Right, {1, 0, 0}, {0, 1, 0}}, {core::AxisView::Left, {-1, 0, 0}, {0, 1, 0}},
        {core::AxisView::Top, {0, 1, 0}, {0, 0, -1}},  {core::AxisView::Bottom, {0, -1, 0}, {0, 0, 1}},
    };
    for (const auto &c : cases) {
        const core::Camera v = core::axisView(cam, c.view);
        EXPECT_EQ(v.target, cam.target);
        EXPECT_EQ(v.fovYDeg, cam.fovYDeg);
        EXPECT_NEAR(glm::length(v.eye - (cam.target + d * c.side)), 0.0, 1e-12);
        EXPECT_EQ(v.up, c.up);
        EXPECT_GT(glm::length(glm::cross(v.up, v.target - v.eye)), 0.0);  // a valid camera
    }
    core::Camera at = cam;
    at.eye = at.target;  // no distance: 4
    EXPECT_NEAR(glm::length(core::axisView(at, core::AxisView::Front).eye - at.target), 4.0, 1e-12);
}

}  // namespace
