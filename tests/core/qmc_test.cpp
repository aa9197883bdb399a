// The path tracer's randomised quasi-Monte Carlo sampler (core/cpu/qmc.h): the nested
// permutation keeps aligned blocks (so the shuffled index is progressive), the first 2^m points
// of every randomised sequence are a (0, m, 2)-net, and each point on its own is uniform over
// the keys (the unbiasedness the path tracer relies on).
#include "core/cpu/qmc.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <set>
#include <vector>

namespace {

namespace qmc = core::qmc;

/// True when the points form a (0, m, 2)-net: N = 2^m points, exactly one in every dyadic
/// box of area 1/N (2^a × 2^(m−a) cells, for every a).
bool isNet(const std::vector<qmc::Point2> &pts, int m)
{
    const size_t n = size_t(1) << m;
    if (pts.size() != n)
        return false;
    for (int a = 0; a <= m; ++a) {
        std::vector<int> hits(n, 0);
        const double cu = double(1 << a), cv = double(1 << (m - a));
        for (const qmc::Point2 &p : pts) {
            const int i = int(p.u * cu), j = int(p.v * cv);
            if (++hits[size_t(i) * size_t(1 << (m - a)) + size_t(j)] > 1)
                return false;
        }
    }
    return true;
}

TEST(QmcSampler, theNestedPermutationMapsTheFirstPowerOfTwoIndicesOntoOneAlignedBlock)
{
    for (std::uint64_t key : {0ull, 1ull, 0x123456789ABCDEFull, ~0ull}) {
        for (int m = 0; m <= 12; ++m) {
            const std::uint32_t n = 1u << m;
            std::set<std::uint32_t> image;
            for (std::uint32_t k = 0; k < n; ++k)
                image.insert(qmc::nestedPermutation(k, key));
            ASSERT_EQ(image.size(), n) << "not a bijection, m " << m;
            const std::uint32_t block = *image.begin() >> m;
            EXPECT_EQ(*image.begin(), block << m) << "m " << m;
            EXPECT_EQ(*image.rbegin(), (block << m) + (n - 1)) << "m " << m;
        }
    }
}

TEST(QmcSampler, theUnscrambledSequenceIsTheBaseTwoZeroTwoSequence)
{
    // The first four points of Sobol's first two dimensions: (0, 0), (½, ½), (¼, ¾), (¾, ¼).
    const double expected[4][2] = {{0.0, 0.0}, {0.5, 0.5}, {0.25, 0.75}, {0.75, 0.25}};
    for (std::uint32_t k = 0; k < 4; ++k) {
        std::uint32_t x, y;
        qmc::sequencePoint(k, x, y);
        EXPECT_EQ(double(x) * 0x1.0p-32, expected[k][0]);
        EXPECT_EQ(double(y) * 0x1.0p-32, expected[k][1]);
    }
}

TEST(QmcSampler, aPointIsTheShuffledIndexsSequencePointWithBothCoordinatesScrambled)
{
    // scrambledPoint works on reversed bits to save reversals: it must equal the definition.
    for (std::uint64_t key : {1ull, 0xC0FFEEull, 0x8000000000000001ull}) {
        const qmc::SubKeys k = qmc::subKeys(key);
        for (std::uint32_t index : {0u, 1u, 2u, 3u, 17u, 1000u, 65535u, 0xFFFFFFFFu}) {
            std::uint32_t x, y;
            qmc::sequencePoint(qmc::nestedPermutation(index, key), x, y);
            const qmc::Point2 p = qmc::scrambledPoint(index, key);
            EXPECT_EQ(std::uint32_t(p.u * 0x1.0p32), qmc::nestedPermutation(x, k.x)) << index;
            EXPECT_EQ(std::uint32_t(p.v * 0x1.0p32), qmc::nestedPermutation(y, k.y)) << index;
        }
    }
}

TEST(QmcSampler, everyAlignedBlockOfEveryRandomisedSequenceIsAZeroMTwoNet)
{
    for (std::uint64_t key : {3ull, 77ull, 0xDEADBEEFull, 0xFEDCBA9876543210ull}) {
        for (int m = 0; m <= 10; ++m) {
            const std::uint32_t n = 1u << m;
            for (std::uint32_t block : {0u, 1u, 5u}) {
                std::vector<qmc::Point2> pts;
                for (std::uint32_t k = block * n; k < (block + 1) * n; ++k)
                    pts.push_back(qmc::scrambledPoint(k, key));
                EXPECT_TRUE(isNet(pts, m)) << "key " << key << " m " << m << " block " << block;
            }
        }
    }
}

TEST(QmcSampler, eachPointIsUniformOverTheKeysAndTwoPairsAreUncorrelated)
{
    // Over 2^16 keys, point 5 of pair 0 and of pair 1: the histogram of u (16 bins) passes a
    // chi-square bound, the means are ½, and u of one pair is uncorrelated with u of the other.
    const int keys = 1 << 16, bins = 16;
    std::vector<int> hist(bins, 0);
    double su = 0.0, sv = 0.0, suu = 0.0, s01 = 0.0;
    for (int k = 0; k < keys; ++k) {
        const std::uint64_t stream = qmc::mix64(std::uint64_t(k));
        const qmc::Point2 a = qmc::scrambledPoint(5, qmc::pairKey(stream, 0));
        const qmc::Point2 b = qmc::scrambledPoint(5, qmc::pairKey(stream, 1));
        ASSERT_TRUE(a.u >= 0.0 && a.u < 1.0 && a.v >= 0.0 && a.v < 1.0);
        ++hist[size_t(a.u * bins)];
        su += a.u;
        sv += a.v;
        suu += a.u * a.u;
        s01 += (a.u - 0.5) * (b.u - 0.5);
    }
    double chi2 = 0.0;
    const double e = double(keys) / bins;
    for (int h : hist)
        chi2 += (h - e) * (h - e) / e;
    EXPECT_LT(chi2, 40.0);  // 15 degrees of freedom: P(χ² > 40) < 0.001
    // Standard error of a mean of 2^16 uniforms: 1/√(12·2^16) ≈ 0.0011.
    EXPECT_NEAR(su / keys, 0.5, 0.005);
    EXPECT_NEAR(sv / keys, 0.5, 0.005);
    EXPECT_NEAR(suu / keys, 1.0 / 3.0, 0.005);
    EXPECT_NEAR(s01 / keys, 0.0, 0.002);  // covariance; its standard error ≈ 1/12/256 ≈ 0.0003
}

TEST(QmcSampler, theStratifiedMeanOfASmoothIntegrandConvergesFasterThanIndependentSamples)
{
    // ∫∫ u·v du dv = ¼. Over 256 keys, the RMS error of the mean of 64 points of one randomised
    // sequence is far below independent sampling's σ/√64 (σ² = 7/144): a net integrates this
    // function to O(N^−1.5) in RMS. The RMS of the mean over keys is also ¼ (unbiased).
    const int keys = 256, n = 64;
    double se = 0.0, sum = 0.0;
    for (int k = 0; k < keys; ++k) {
        double m = 0.0;
        for (int i = 0; i < n; ++i) {
            const qmc::Point2 p = qmc::scrambledPoint(std::uint32_t(i), qmc::mix64(std::uint64_t(k) + 11));
            m += p.u * p.v;
        }
        m /= n;
        se += (m - 0.25) * (m - 0.25);
        sum += m;
    }
    const double rmse = std::sqrt(se / keys);
    const double independent = std::sqrt(7.0 / 144.0 / n);
    EXPECT_LT(rmse, independent / 8.0);
    EXPECT_NEAR(sum / keys, 0.25, 3.0 * rmse / std::sqrt(double(keys)) + 1e-12);
}

}  // namespace
