// The alpha slider's scale: pure functions of the material panel, no window needed. (The
// camera gestures are core's: tests/core/cameragestures_test.cpp.)
#include "ui/panels/materialpanel.h"

#include <QCoreApplication>

#include <gtest/gtest.h>

#include <cmath>

namespace {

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
