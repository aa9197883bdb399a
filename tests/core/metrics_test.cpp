// Image metrics on synthetic images whose answers are known in closed form.
#include "core/analysis/metrics.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace core;

namespace {

/// A w×h image filled with one colour and coverage.
Image filled(int w, int h, float r, float g, float b, float a = 1.0f)
{
    Image img(w, h);
    for (int j = 0; j < h; ++j) {
        for (int i = 0; i < w; ++i) {
            float *p = img.pixel(i, j);
            p[0] = r;
            p[1] = g;
            p[2] = b;
            p[3] = a;
        }
    }
    return img;
}

/// An 8×8 background image (alpha 0) with a covered square [2, 5]² in colour (0.5, 0.5, 0.5).
Image squareImage()
{
    Image img = filled(8, 8, 0.1f, 0.1f, 0.1f, 0.0f);
    for (int j = 2; j <= 5; ++j) {
        for (int i = 2; i <= 5; ++i) {
            float *p = img.pixel(i, j);
            p[0] = p[1] = p[2] = 0.5f;
            p[3] = 1.0f;
        }
    }
    return img;
}

float step(int k)
{
    return float(k) / 255.0f;
}

}  // namespace

TEST(Metrics, identicalImagesHaveZeroErrorAndInfinitePsnr)
{
    const Image a = squareImage();
    for (MetricsMode mode : {MetricsMode::Float, MetricsMode::Quantized8}) {
        const auto m = compareImages(a, a, mode);
        ASSERT_TRUE(m.has_value());
        EXPECT_EQ(m->all.rmse, 0.0);
        EXPECT_TRUE(std::isinf(m->all.psnrDb) && m->all.psnrDb > 0.0);
        EXPECT_EQ(m->all.maxError, 0.0);
        EXPECT_EQ(m->all.fracOver1, 0.0);
        EXPECT_EQ(m->all.fracOver2, 0.0);
        EXPECT_EQ(m->interior.rmse, 0.0);
        EXPECT_TRUE(std::isinf(m->interior.psnrDb));
        EXPECT_EQ(m->counts.coverageMismatch, 0u);
    }
}

TEST(Metrics, constantOffsetOfOneTenthGivesRmseOneTenthAndPsnrTwentyDb)
{
    const Image ref = filled(16, 12, 0.5f, 0.2f, 0.7f);
    const Image test = filled(16, 12, 0.6f, 0.3f, 0.8f);
    const auto m = compareImages(test, ref);
    ASSERT_TRUE(m.has_value());
    // 0.1 is not a float: the offsets are 0.1 to within a few 1e-8.
    EXPECT_NEAR(m->all.rmse, 0.1, 1e-7);
    EXPECT_NEAR(m->all.psnrDb, 20.0, 1e-5);
    EXPECT_NEAR(m->all.maxError, 0.1, 1e-7);
    EXPECT_NEAR(m->all.meanError, 0.1, 1e-7);
    EXPECT_EQ(m->all.fracOver1, 1.0);
    EXPECT_EQ(m->all.fracOver2, 1.0);
    // Fully covered everywhere: every pixel is interior (out-of-image neighbours don't count).
    EXPECT_EQ(m->counts.interior, 16u * 12u);
    EXPECT_EQ(m->counts.silhouette, 0u);
    EXPECT_NEAR(m->interior.psnrDb, 20.0, 1e-5);
}

TEST(Metrics, errorIsSymmetricInTestAndReference)
{
    Image a = squareImage();
    Image b = squareImage();
    b.pixel(3, 3)[0] = 0.9f;
    b.pixel(0, 0)[2] = 0.4f;
    const auto ab = compareImages(a, b);
    const auto ba = compareImages(b, a);
    ASSERT_TRUE(ab && ba);
    EXPECT_EQ(ab->all.rmse, ba->all.rmse);
    EXPECT_EQ(ab->all.maxError, ba->all.maxError);
    EXPECT_EQ(ab->interior.rmse, ba->interior.rmse);
}

TEST(Metrics, onePixelOffByThreeStepsGivesExactMaxAndFractions)
{
    const Image ref = filled(10, 10, step(100), step(50), step(200));
    Image test = ref;
    test.pixel(4, 7)[1] = step(53);
    const auto m = compareImages(test, ref, MetricsMode::Quantized8);
    ASSERT_TRUE(m.has_value());
    EXPECT_EQ(m->interior.pixels, 100u);
    EXPECT_DOUBLE_EQ(m->interior.maxError, 3.0 / 255.0);
    EXPECT_DOUBLE_EQ(m->interior.fracOver1, 0.01);
    EXPECT_DOUBLE_EQ(m->interior.fracOver2, 0.01);
    // One colour sample of 300 differs by 3/255.
    EXPECT_DOUBLE_EQ(m->interior.rmse, std::sqrt((3.0 / 255.0) * (3.0 / 255.0) / 300.0));
    EXPECT_DOUBLE_EQ(m->interior.meanError, 0.03 / 255.0);
}

TEST(Metrics, fractionsCountStrictlyMoreThanOneAndTwoSteps)
{
    const Image ref = filled(4, 1, step(10), step(10), step(10));
    Image test = ref;
    test.pixel(1, 0)[0] = step(11);  // 1 step: in neither fraction
    test.pixel(2, 0)[0] = step(12);  // 2 steps: over 1 only
    test.pixel(3, 0)[2] = step(7);   // 3 steps: over 1 and over 2
    const auto m = compareImages(test, ref, MetricsMode::Quantized8);
    ASSERT_TRUE(m.has_value());
    EXPECT_DOUBLE_EQ(m->all.fracOver1, 2.0 / 4.0);
    EXPECT_DOUBLE_EQ(m->all.fracOver2, 1.0 / 4.0);
    EXPECT_DOUBLE_EQ(m->all.maxError, 3.0 / 255.0);
}

TEST(Metrics, quantizedModeIgnoresDifferencesBelowHalfAStep)
{
    const Image ref = filled(3, 3, 0.5f, 0.5f, 0.5f);
    // 0.5 → floor(127.5 + 0.5) = 128 and 0.5 + 0.3/255 → floor(128.3) = 128: the same byte.
    const Image test = filled(3, 3, 0.5f + 0.3f / 255.0f, 0.5f, 0.5f);
    const auto q = compareImages(test, ref, MetricsMode::Quantized8);
    const auto f = compareImages(test, ref, MetricsMode::Float);
    ASSERT_TRUE(q && f);
    EXPECT_EQ(q->all.rmse, 0.0);
    EXPECT_GT(f->all.rmse, 0.0);
    EXPECT_NEAR(f->all.maxError, 0.3 / 255.0, 1e-7);
}

TEST(Metrics, coverageEdgeBandSplitsPixelsIntoInteriorSilhouetteAndBackground)
{
    const Image a = squareImage();
    const std::vector<PixelRegion> regions = classifyPixels(a, a);
    ASSERT_EQ(regions.size(), 64u);
    auto at = [&](int i, int j) { return regions[size_t(j) * 8 + size_t(i)]; };
    EXPECT_EQ(at(3, 3), PixelRegion::Interior);
    EXPECT_EQ(at(4, 4), PixelRegion::Interior);
    EXPECT_EQ(at(2, 3), PixelRegion::Silhouette);  // covered, next to empty
    EXPECT_EQ(at(1, 3), PixelRegion::Silhouette);  // empty, next to covered
    EXPECT_EQ(at(0, 3), PixelRegion::Background);
    EXPECT_EQ(at(6, 6), PixelRegion::Silhouette);  // diagonal neighbour (5, 5) is covered
    EXPECT_EQ(at(7, 7), PixelRegion::Background);

    const auto m = compareImages(a, a);
    ASSERT_TRUE(m.has_value());
    // Interior: the inner 2×2. Background: pixels with no neighbour in [2, 5]², i.e. outside
    // [1, 6]² (64 − 36 = 28). Silhouette: the rest.
    EXPECT_EQ(m->counts.total, 64u);
    EXPECT_EQ(m->counts.interior, 4u);
    EXPECT_EQ(m->counts.background, 28u);
    EXPECT_EQ(m->counts.silhouette, 32u);
}

TEST(Metrics, silhouetteErrorIsExcludedFromInteriorAndCountedInSilhouette)
{
    const Image ref = squareImage();
    Image test = ref;
    test.pixel(2, 4)[0] = 1.0f;   // an edge pixel of the square: off by 0.5
    test.pixel(3, 4)[1] = 0.55f;  // an interior pixel: off by 0.05
    const auto m = compareImages(test, ref);
    ASSERT_TRUE(m.has_value());
    EXPECT_NEAR(m->interior.maxError, 0.05, 1e-6);
    EXPECT_NEAR(m->silhouette.maxError, 0.5, 1e-6);
    EXPECT_NEAR(m->all.maxError, 0.5, 1e-6);
    EXPECT_DOUBLE_EQ(m->interior.fracOver2, 1.0 / 4.0);
    EXPECT_DOUBLE_EQ(m->silhouette.fracOver2, 1.0 / 32.0);
    EXPECT_EQ(m->background.maxError, 0.0);
}

TEST(Metrics, partialCoverageMakesThePixelAndItsNeighboursSilhouette)
{
    const Image ref = filled(5, 5, 0.3f, 0.3f, 0.3f);
    Image test = ref;
    test.pixel(2, 2)[3] = 0.5f;  // an antialiased pixel
    const auto regions = classifyPixels(test, ref);
    ASSERT_EQ(regions.size(), 25u);
    for (int j = 0; j < 5; ++j) {
        for (int i = 0; i < 5; ++i) {
            const bool near = std::abs(i - 2) <= 1 && std::abs(j - 2) <= 1;
            EXPECT_EQ(regions[size_t(j) * 5 + size_t(i)],
                      near ? PixelRegion::Silhouette : PixelRegion::Interior)
                << i << "," << j;
        }
    }
    const auto m = compareImages(test, ref);
    ASSERT_TRUE(m.has_value());
    EXPECT_EQ(m->counts.partial, 1u);
    EXPECT_EQ(m->counts.coverageMismatch, 0u);
    EXPECT_EQ(m->counts.silhouette, 9u);
    EXPECT_EQ(m->counts.interior, 16u);
}

TEST(Metrics, alphaThatRoundsToFullOrEmptyIn8BitsKeepsItsClass)
{
    // 254.6/255 rounds to 255 (full) and 0.4/255 to 0 (empty), as an 8-bit file would store them.
    const Image ref = filled(3, 3, 0.3f, 0.3f, 0.3f);
    Image nearlyFull = ref;
    nearlyFull.pixel(1, 1)[3] = 254.6f / 255.0f;
    EXPECT_EQ(compareImages(nearlyFull, ref)->counts.interior, 9u);

    const Image bg = filled(3, 3, 0.3f, 0.3f, 0.3f, 0.0f);
    Image nearlyEmpty = bg;
    nearlyEmpty.pixel(1, 1)[3] = 0.4f / 255.0f;
    EXPECT_EQ(compareImages(nearlyEmpty, bg)->counts.background, 9u);
    nearlyEmpty.pixel(1, 1)[3] = 0.6f / 255.0f;
    EXPECT_EQ(compareImages(nearlyEmpty, bg)->counts.partial, 1u);
}

TEST(Metrics, coverageMismatchIsCountedAsSilhouette)
{
    const Image ref = squareImage();
    Image test = ref;
    // The test image also covers (6, 3): an outline one pixel wider than the reference's.
    float *p = test.pixel(6, 3);
    p[0] = p[1] = p[2] = 0.5f;
    p[3] = 1.0f;
    const auto m = compareImages(test, ref);
    ASSERT_TRUE(m.has_value());
    EXPECT_EQ(m->counts.coverageMismatch, 1u);
    EXPECT_EQ(m->counts.interior, 4u);               // unchanged: (6, 3) is outside the reference's square
    EXPECT_NEAR(m->silhouette.maxError, 0.4, 1e-6);  // 0.5 against the background's 0.1
    EXPECT_EQ(m->interior.maxError, 0.0);
    EXPECT_EQ(m->counts.interior + m->counts.silhouette + m->counts.background, m->counts.total);
}

TEST(Metrics, differentSizesGiveNoMetrics)
{
    EXPECT_FALSE(compareImages(Image(4, 4), Image(4, 5)).has_value());
    EXPECT_TRUE(classifyPixels(Image(4, 4), Image(5, 4)).empty());
    EXPECT_TRUE(differenceImage(Image(4, 4), Image(5, 4)).empty());
}

TEST(Metrics, emptyRegionHasNaNStatistics)
{
    const Image a = filled(4, 4, 0.2f, 0.2f, 0.2f);  // all covered: no silhouette, no background
    const auto m = compareImages(a, a);
    ASSERT_TRUE(m.has_value());
    EXPECT_EQ(m->silhouette.pixels, 0u);
    EXPECT_TRUE(std::isnan(m->silhouette.rmse));
    EXPECT_TRUE(std::isnan(m->silhouette.psnrDb));
    EXPECT_TRUE(std::isnan(m->background.fracOver1));
}

TEST(Metrics, differenceImageHoldsTheLargestChannelDifference)
{
    const Image ref = filled(2, 1, 0.2f, 0.4f, 0.6f);
    Image test = ref;
    test.pixel(1, 0)[0] = 0.25f;  // 0.05
    test.pixel(1, 0)[2] = 0.4f;   // 0.2: the largest
    const Image d = differenceImage(test, ref);
    ASSERT_EQ(d.width, 2);
    EXPECT_EQ(d.pixel(0, 0)[0], 0.0f);
    EXPECT_NEAR(d.pixel(1, 0)[0], 0.2f, 1e-6f);
    EXPECT_EQ(d.pixel(1, 0)[1], d.pixel(1, 0)[0]);
    EXPECT_EQ(d.pixel(1, 0)[3], 1.0f);
    const Image dq = differenceImage(test, ref, MetricsMode::Quantized8);
    EXPECT_EQ(dq.toRgba8()[4], 51);  // |102 − 153| steps
}

TEST(Metrics, colormapRunsFromBlackThroughBlueGreenYellowToRed)
{
    EXPECT_EQ(errorColormap(0.0f), glm::vec3(0, 0, 0));
    EXPECT_EQ(errorColormap(0.25f), glm::vec3(0, 0, 1));
    EXPECT_EQ(errorColormap(0.5f), glm::vec3(0, 1, 0));
    EXPECT_EQ(errorColormap(0.75f), glm::vec3(1, 1, 0));
    EXPECT_EQ(errorColormap(1.0f), glm::vec3(1, 0, 0));
    EXPECT_EQ(errorColormap(-1.0f), glm::vec3(0, 0, 0));
    EXPECT_EQ(errorColormap(7.0f), glm::vec3(1, 0, 0));
    EXPECT_EQ(errorColormap(std::nanf("")), glm::vec3(1, 0, 0));
    const glm::vec3 mid = errorColormap(0.125f);  // halfway black → blue
    EXPECT_NEAR(mid.b, 0.5f, 1e-6f);
    EXPECT_EQ(mid.r, 0.0f);
}

TEST(Metrics, falseColorMapsZeroToBlackAndScaleOrMoreToRed)
{
    Image err(4, 1);
    const float scale = 8.0f / 255.0f;
    const float values[4] = {0.0f, scale * 0.5f, scale, 1.0f};
    for (int i = 0; i < 4; ++i)
        err.pixel(i, 0)[0] = values[i];
    const Image fc = falseColorImage(err, scale);
    auto rgb = [&](int i) { return glm::vec3(fc.pixel(i, 0)[0], fc.pixel(i, 0)[1], fc.pixel(i, 0)[2]); };
    EXPECT_EQ(rgb(0), glm::vec3(0, 0, 0));
    EXPECT_NEAR(rgb(1).g, 1.0f, 1e-5f);  // half the scale: green
    EXPECT_EQ(rgb(2), glm::vec3(1, 0, 0));
    EXPECT_EQ(rgb(3), glm::vec3(1, 0, 0));
    EXPECT_EQ(fc.pixel(1, 0)[3], 1.0f);

    const Image zeroScale = falseColorImage(err, 0.0f);
    EXPECT_EQ(zeroScale.pixel(0, 0)[0], 0.0f);
    EXPECT_EQ(zeroScale.pixel(1, 0)[0], 1.0f);
}
