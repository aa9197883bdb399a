// core/cpu/builtinhits.h: the one ray-against-builtin code of the CPU renderer, the shadow
// tracer and the path tracer. The laws: the root is the analytic distance to the unit sphere,
// the square y = 0 and the cube [−1, 1]³, the nearest one in (0, tMax); from a point on the
// object (`self`) the start never counts; the cube's normal is the face hit, outwards; float
// and double find the same root to float precision.
#include "core/cpu/builtinhits.h"

#include <gtest/gtest.h>

#include <glm/geometric.hpp>

#include <cmath>
#include <limits>
#include <random>
#include <utility>
#include <vector>

namespace {

using glm::dvec3;
namespace builtin = core::builtin;
constexpr double kInf = std::numeric_limits<double>::infinity();

/// The analytic nearest positive root of |o + t·d| = 1 (NaN when none).
double sphereDistance(const dvec3 &o, const dvec3 &d)
{
    const double a = glm::dot(d, d), b = glm::dot(o, d), c = glm::dot(o, o) - 1.0;
    const double disc = b * b - a * c;
    if (disc < 0.0)
        return std::nan("");
    const double t0 = (-b - std::sqrt(disc)) / a, t1 = (-b + std::sqrt(disc)) / a;
    return t0 > 0.0 ? t0 : t1 > 0.0 ? t1 : std::nan("");
}

using Ray = std::pair<dvec3, dvec3>;  // origin, direction

/// `n` rays with origin and direction uniform in [−3, 3]³: they start inside and outside.
std::vector<Ray> randomRays(unsigned seed, int n)
{
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(-3.0, 3.0);
    std::vector<Ray> rays;
    for (int k = 0; k < n; ++k) {
        const dvec3 o(u(rng), u(rng), u(rng));
        rays.emplace_back(o, dvec3(u(rng), u(rng), u(rng)));
    }
    return rays;
}

TEST(BuiltinHits, sphereRootIsTheAnalyticDistanceForRandomRays)
{
    const std::vector<Ray> rays = randomRays(4, 20000);
    int hits = 0;
    for (size_t k = 0; k < rays.size(); ++k) {
        const auto &[o, d] = rays[k];
        const double expected = sphereDistance(o, d);
        double t = -1.0;
        const bool hit = builtin::sphereRoot(o, d, kInf, false, t);
        ASSERT_EQ(hit, !std::isnan(expected)) << k;
        if (hit) {
            ++hits;
            EXPECT_NEAR(t, expected, 1e-9 * (1.0 + expected)) << k;
            EXPECT_NEAR(glm::length(o + t * d), 1.0, 1e-9) << k;
        }
    }
    EXPECT_GT(hits, 1000);
}

TEST(BuiltinHits, sphereRootFromOutsideOnTheAxisIsDistanceMinusRadius)
{
    double t = 0.0;
    ASSERT_TRUE(builtin::sphereRoot(dvec3(0.0, 0.0, 4.0), dvec3(0.0, 0.0, -1.0), kInf, false, t));
    EXPECT_EQ(t, 3.0);
    // tMax is exclusive: a root at or beyond it is not a hit.
    EXPECT_FALSE(builtin::sphereRoot(dvec3(0.0, 0.0, 4.0), dvec3(0.0, 0.0, -1.0), 3.0, false, t));
    // From inside, the far side.
    ASSERT_TRUE(builtin::sphereRoot(dvec3(0.0, 0.5, 0.0), dvec3(0.0, 1.0, 0.0), kInf, false, t));
    EXPECT_DOUBLE_EQ(t, 0.5);
    // Behind the ray: nothing.
    EXPECT_FALSE(builtin::sphereRoot(dvec3(0.0, 0.0, 4.0), dvec3(0.0, 0.0, 1.0), kInf, false, t));
}

TEST(BuiltinHits, sphereRootFromItsOwnSurfaceIsTheChordsFarEndOrNothing)
{
    const dvec3 p = glm::normalize(dvec3(1.0, 2.0, 2.0));
    const dvec3 inwards = glm::normalize(dvec3(-1.0, -0.3, -0.2));
    double t = 0.0;
    ASSERT_TRUE(builtin::sphereRoot(p, inwards, kInf, true, t));
    EXPECT_NEAR(t, -2.0 * glm::dot(p, inwards), 1e-12);  // the chord's length
    EXPECT_FALSE(builtin::sphereRoot(p, -inwards, kInf, true, t));
}

TEST(BuiltinHits, planeRootIsTheDistanceToYZeroInsideTheSquareOnly)
{
    double t = 0.0;
    ASSERT_TRUE(builtin::planeRoot(dvec3(0.5, 2.0, -0.5), dvec3(0.0, -0.5, 0.0), kInf, false, t));
    EXPECT_EQ(t, 4.0);
    ASSERT_TRUE(builtin::planeRoot(dvec3(0.0, -1.0, 0.0), dvec3(0.5, 1.0, 0.5), kInf, false, t));
    EXPECT_EQ(t, 1.0);
    EXPECT_FALSE(builtin::planeRoot(dvec3(1.5, 2.0, 0.0), dvec3(0.0, -1.0, 0.0), kInf, false, t));
    EXPECT_FALSE(builtin::planeRoot(dvec3(0.0, 2.0, 0.0), dvec3(1.0, 0.0, 0.0), kInf, false, t));
    EXPECT_FALSE(builtin::planeRoot(dvec3(0.0, 2.0, 0.0), dvec3(0.0, 1.0, 0.0), kInf, false, t));
    EXPECT_FALSE(builtin::planeRoot(dvec3(0.0, 2.0, 0.0), dvec3(0.0, -1.0, 0.0), 2.0, false, t));
    EXPECT_FALSE(builtin::planeRoot(dvec3(0.0, 2.0, 0.0), dvec3(0.0, -1.0, 0.0), kInf, true, t));
}

TEST(BuiltinHits, cubeRootIsTheSlabDistanceWithTheFaceNormal)
{
    double t = 0.0;
    dvec3 n(0.0);
    // From outside along −x: the +x face at distance 2, normal +x.
    ASSERT_TRUE(builtin::cubeRoot(dvec3(3.0, 0.2, -0.4), dvec3(-1.0, 0.0, 0.0), kInf, false, t, n));
    EXPECT_EQ(t, 2.0);
    EXPECT_EQ(n, dvec3(1.0, 0.0, 0.0));
    // Diagonal, entering through the −y face (y = −1 at t = 1.5, x = z = 0.375 there).
    ASSERT_TRUE(builtin::cubeRoot(dvec3(0.0, -4.0, 0.0), dvec3(0.25, 2.0, 0.25), kInf, false, t, n));
    EXPECT_DOUBLE_EQ(t, 1.5);
    EXPECT_EQ(n, dvec3(0.0, -1.0, 0.0));
    // From inside: the face it leaves through, normal outwards.
    ASSERT_TRUE(builtin::cubeRoot(dvec3(0.0, 0.0, 0.5), dvec3(0.0, 0.0, 2.0), kInf, false, t, n));
    EXPECT_DOUBLE_EQ(t, 0.25);
    EXPECT_EQ(n, dvec3(0.0, 0.0, 1.0));
    // Missing it, and behind the ray.
    EXPECT_FALSE(builtin::cubeRoot(dvec3(3.0, 1.5, 0.0), dvec3(-1.0, 0.0, 0.0), kInf, false, t, n));
    EXPECT_FALSE(builtin::cubeRoot(dvec3(3.0, 0.0, 0.0), dvec3(1.0, 0.0, 0.0), kInf, false, t, n));
    // From a point on its +z face going in: the −z face, 2 away, normal −z; going out: nothing.
    ASSERT_TRUE(builtin::cubeRoot(dvec3(0.3, -0.2, 1.0), dvec3(0.0, 0.0, -1.0), kInf, true, t, n));
    EXPECT_EQ(t, 2.0);
    EXPECT_EQ(n, dvec3(0.0, 0.0, -1.0));
    EXPECT_FALSE(builtin::cubeRoot(dvec3(0.3, -0.2, 1.0), dvec3(0.0, 0.0, 1.0), kInf, true, t, n));
}

TEST(BuiltinHits, cubeRootLandsOnTheFaceItsNormalNames)
{
    const std::vector<Ray> rays = randomRays(9, 20000);
    int hits = 0;
    for (size_t k = 0; k < rays.size(); ++k) {
        const auto &[o, d] = rays[k];
        double t = 0.0;
        dvec3 n(0.0);
        if (!builtin::cubeRoot(o, d, kInf, false, t, n))
            continue;
        ++hits;
        const dvec3 p = o + t * d;
        const int axis = n.x != 0.0 ? 0 : n.y != 0.0 ? 1 : 2;
        EXPECT_NEAR(p[axis], n[axis], 1e-9) << k;  // on the face the normal names
        for (int j = 0; j < 3; ++j)
            EXPECT_LE(std::abs(p[j]), 1.0 + 1e-9) << k;
    }
    EXPECT_GT(hits, 1000);
}

TEST(BuiltinHits, floatAndDoubleFindTheSameRoots)
{
    // Rays well away from grazing (where a root is ill-conditioned in either precision).
    std::mt19937_64 rng(12);
    std::uniform_real_distribution<double> u(-3.0, 3.0);
    int compared = 0;
    for (int k = 0; k < 5000; ++k) {
        const dvec3 o(u(rng), u(rng), 4.0), d(0.1 * u(rng), 0.1 * u(rng), -1.0);
        const double lineDistance = glm::length(glm::cross(o, d)) / glm::length(d);
        if (std::abs(lineDistance - 1.0) < 0.05)
            continue;
        double td = 0.0;
        float tf = 0.0f;
        const glm::vec3 of(o), df(d);
        const bool hd = builtin::sphereRoot(o, d, kInf, false, td);
        ASSERT_EQ(builtin::sphereRoot(of, df, std::numeric_limits<float>::infinity(), false, tf), hd) << k;
        if (hd) {
            ++compared;
            EXPECT_NEAR(double(tf), td, 1e-5 * td) << k;
        }
    }
    EXPECT_GT(compared, 100);
}

}  // namespace
