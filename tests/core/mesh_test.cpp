// Closedness of meshes (core::isClosedManifold) and their signed volume: the facts that make
// back-face culling exact in GlRenderer.
#include "core/model/mesh.h"

#include <gtest/gtest.h>

#include <cmath>

namespace {

core::Mesh withoutTriangle(core::Mesh m, size_t triangle)
{
    m.indices.erase(m.indices.begin() + std::ptrdiff_t(triangle * 3), m.indices.begin() + std::ptrdiff_t(triangle * 3 + 3));
    return m;
}

TEST(MeshClosed, builtinSpheresAreClosedAtEveryTessellation)
{
    for (int segments : {3, 4, 7, 16, 64, 128})
        EXPECT_TRUE(core::isClosedManifold(core::makeSphere(segments))) << segments << " segments";
}

TEST(MeshClosed, builtinCubeIsClosedAlthoughItsFacesHaveTheirOwnVertices)
{
    EXPECT_TRUE(core::isClosedManifold(core::makeCube()));
}

TEST(MeshClosed, planeIsOpen)
{
    EXPECT_FALSE(core::isClosedManifold(core::makePlane()));
}

TEST(MeshClosed, removingAnyOneTriangleOpensTheCube)
{
    const core::Mesh cube = core::makeCube();
    for (size_t t = 0; t < cube.triangleCount(); ++t)
        EXPECT_FALSE(core::isClosedManifold(withoutTriangle(cube, t))) << "triangle " << t;
}

TEST(MeshClosed, removingATriangleOpensTheSphere)
{
    EXPECT_FALSE(core::isClosedManifold(withoutTriangle(core::makeSphere(32), 100)));
}

TEST(MeshClosed, oneFlippedTriangleMakesTheOrientationInconsistent)
{
    core::Mesh cube = core::makeCube();
    std::swap(cube.indices[1], cube.indices[2]);
    EXPECT_FALSE(core::isClosedManifold(cube));
}

TEST(MeshClosed, aCubeTurnedInsideOutIsStillClosed)
{
    core::Mesh cube = core::makeCube();
    for (size_t t = 0; t < cube.triangleCount(); ++t)
        std::swap(cube.indices[t * 3 + 1], cube.indices[t * 3 + 2]);
    EXPECT_TRUE(core::isClosedManifold(cube));
    EXPECT_LT(core::signedVolume(cube), 0.0);
}

TEST(MeshClosed, aDuplicatedTriangleIsNotAManifold)
{
    core::Mesh cube = core::makeCube();
    cube.indices.insert(cube.indices.end(), cube.indices.begin(), cube.indices.begin() + 3);
    EXPECT_FALSE(core::isClosedManifold(cube));
}

TEST(MeshClosed, emptyOrOutOfRangeMeshesAreNotClosed)
{
    EXPECT_FALSE(core::isClosedManifold(core::Mesh{}));
    core::Mesh cube = core::makeCube();
    cube.indices[0] = std::uint32_t(cube.positions.size());
    EXPECT_FALSE(core::isClosedManifold(cube));
}

TEST(MeshVolume, builtinsHaveTheirVolumePositiveBecauseTheyAreCounterClockwiseFromOutside)
{
    EXPECT_NEAR(core::signedVolume(core::makeCube()), 8.0, 1e-5);
    // A UV sphere with 128 segments is inscribed in the unit sphere: slightly less than 4π/3.
    const double v = core::signedVolume(core::makeSphere(128));
    EXPECT_LT(v, 4.0 * M_PI / 3.0);
    EXPECT_GT(v, 0.99 * 4.0 * M_PI / 3.0);
    EXPECT_NEAR(core::signedVolume(core::makePlane()), 0.0, 1e-12);
}

} // namespace
