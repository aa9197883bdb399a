// Camera gestures and the alpha slider's scale: pure functions of the viewport and the
// material panel, no window needed.
#include "ui/panels/materialpanel.h"
#include "ui/widgets/viewport.h"

#include <QCoreApplication>

#include <gtest/gtest.h>

#include <cmath>

namespace {

TEST(Viewport, orbitKeepsTargetAndDistanceAndNeverAlignsViewWithUp)
{
    core::Camera cam;  // eye (0, 0, 4), target 0, up +Y
    for (int i = 0; i < 50; ++i) {
        cam = ui::orbitCamera(cam, 0.1, 0.2);  // keeps pitching up, past the pole if unclamped
        EXPECT_NEAR(glm::length(cam.eye - cam.target), 4.0, 1e-9);
        const double cosUp = glm::dot(glm::normalize(cam.eye - cam.target), glm::normalize(cam.up));
        EXPECT_LT(cosUp, std::cos(glm::radians(0.99)));
    }
    EXPECT_EQ(cam.target, core::Vec3(0.0));
}

TEST(Viewport, zoomScalesTheEyeDistanceAndInverseZoomRestoresIt)
{
    core::Camera cam;
    const core::Camera in = ui::zoomCamera(cam, 0.5);
    EXPECT_NEAR(glm::length(in.eye - in.target), 2.0, 1e-12);
    const core::Camera back = ui::zoomCamera(in, 2.0);
    EXPECT_NEAR(back.eye.z, 4.0, 1e-12);
    EXPECT_GE(glm::length(ui::zoomCamera(cam, 1e-9).eye - cam.target), 1e-3);  // never onto the target
}

TEST(MaterialPanel, logarithmicAlphaSliderCoversZeroToTenThousandMonotonically)
{
    EXPECT_EQ(ui::MaterialPanel::alphaFromSlider(0), 0.0);
    EXPECT_NEAR(ui::MaterialPanel::alphaFromSlider(ui::MaterialPanel::kAlphaSteps), 1e4, 1e-6);
    double previous = -1.0;
    for (int t = 0; t <= ui::MaterialPanel::kAlphaSteps; ++t) {
        const double a = ui::MaterialPanel::alphaFromSlider(t);
        EXPECT_GT(a, previous);
        EXPECT_EQ(ui::MaterialPanel::sliderFromAlpha(a), t);  // round trip
        previous = a;
    }
    EXPECT_EQ(ui::MaterialPanel::sliderFromAlpha(1e9), ui::MaterialPanel::kAlphaSteps);  // beyond: top
}

}  // namespace

int main(int argc, char **argv)
{
    QCoreApplication app(argc, argv);
    ::testing::InitGoogleTest(&argc, argv);
    return RUN_ALL_TESTS();
}
