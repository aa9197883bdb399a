// core/model/geometry.h: the one frame around a unit vector and π. The laws: (e1, e2, a) is
// orthonormal and right-handed (e1 × e2 = a) for every unit a, near the axes where a helper-axis
// construction switches and where Duff's sign flips (a.z = ±0), and for random directions.
#include "core/model/geometry.h"

#include <gtest/gtest.h>

#include <glm/geometric.hpp>

#include <cmath>
#include <numbers>
#include <random>

namespace {

void expectRightHandedOrthonormal(const glm::dvec3 &a)
{
    glm::dvec3 e1(0.0), e2(0.0);
    core::orthonormalBasis(a, e1, e2);
    const double tol = 1e-14;
    EXPECT_NEAR(glm::length(e1), 1.0, tol) << a.x << " " << a.y << " " << a.z;
    EXPECT_NEAR(glm::length(e2), 1.0, tol) << a.x << " " << a.y << " " << a.z;
    EXPECT_NEAR(glm::dot(e1, e2), 0.0, tol) << a.x << " " << a.y << " " << a.z;
    EXPECT_NEAR(glm::dot(e1, a), 0.0, tol) << a.x << " " << a.y << " " << a.z;
    EXPECT_NEAR(glm::dot(e2, a), 0.0, tol) << a.x << " " << a.y << " " << a.z;
    const glm::dvec3 c = glm::cross(e1, e2);  // right-handed: e1 × e2 = a
    EXPECT_NEAR(glm::length(c - a), 0.0, 1e-14) << a.x << " " << a.y << " " << a.z;
}

TEST(OrthonormalBasis, isOrthonormalAndRightHandedOnAndNearEveryAxis)
{
    const double nudges[] = {0.0, 1e-300, 1e-12, 1e-6, 1e-3, 0.1, 0.45};
    for (int axis = 0; axis < 3; ++axis)
        for (double sign : {1.0, -1.0})
            for (double nudge : nudges)
                for (int other = 0; other < 3; ++other) {
                    glm::dvec3 a(0.0);
                    a[axis] = sign;
                    a[other] += nudge;
                    a[(other + 1) % 3] -= 0.5 * nudge;
                    expectRightHandedOrthonormal(glm::normalize(a));
                }
    // Across Duff's sign switch: a.z = +0 and −0 exactly.
    expectRightHandedOrthonormal(glm::dvec3(1.0, 0.0, -0.0));
    expectRightHandedOrthonormal(glm::dvec3(0.0, -1.0, -0.0));
    expectRightHandedOrthonormal(glm::normalize(glm::dvec3(1.0, 1.0, 0.0)));
}

TEST(OrthonormalBasis, isOrthonormalAndRightHandedForRandomUnitVectors)
{
    std::mt19937_64 rng(26);
    std::normal_distribution<double> gauss;
    for (int k = 0; k < 20000; ++k) {
        const glm::dvec3 a = glm::normalize(glm::dvec3(gauss(rng), gauss(rng), gauss(rng)));
        expectRightHandedOrthonormal(a);
    }
}

TEST(OrthonormalBasis, isTheIdentityFrameAroundPlusZ)
{
    glm::dvec3 e1, e2;
    core::orthonormalBasis(glm::dvec3(0.0, 0.0, 1.0), e1, e2);
    EXPECT_EQ(e1, glm::dvec3(1.0, 0.0, 0.0));
    EXPECT_EQ(e2, glm::dvec3(0.0, 1.0, 0.0));
}

TEST(Pi, isTheDoubleNearestPiAsEveryFormerCopyHadIt)
{
    EXPECT_EQ(core::kPi, 3.14159265358979323846);
    EXPECT_EQ(core::kPi, std::numbers::pi);
    EXPECT_NEAR(std::sin(core::kPi), 0.0, 1e-15);
}

}  // namespace
