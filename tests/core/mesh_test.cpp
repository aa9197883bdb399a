// Closedness of meshes (core::isClosedManifold) and their signed volume: the facts that make
// back-face culling exact in GlRenderer.
#include "core/model/mesh.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <utility>
#include <vector>

namespace {

core::Mesh withoutTriangle(core::Mesh m, size_t triangle)
{
    m.indices.erase(m.indices.begin() + std::ptrdiff_t(triangle * 3),
                    m.indices.begin() + std::ptrdiff_t(triangle * 3 + 3));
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
    EXPECT_FALSE(core::isClosedManifold(core::Mesh {}));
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

// ---- holes and their caps (core::surfaceTopology), what culling open meshes rests on --------

/// The cube without the triangles whose every vertex has coordinate `axis` at +1.
core::Mesh cubeWithoutFace(int axis)
{
    core::Mesh m = core::makeCube();
    std::vector<std::uint32_t> kept;
    for (size_t t = 0; t < m.triangleCount(); ++t) {
        bool onFace = true;
        for (int k = 0; k < 3; ++k)
            onFace = onFace && m.positions[m.indices[t * 3 + size_t(k)]][axis] > 0.99f;
        if (!onFace)
            kept.insert(kept.end(), m.indices.begin() + std::ptrdiff_t(t * 3),
                        m.indices.begin() + std::ptrdiff_t(t * 3 + 3));
    }
    m.indices = kept;
    return m;
}

/// Directed edges of a triangle list given as positions (three per triangle), keyed exactly.
using Edge = std::pair<std::array<float, 3>, std::array<float, 3>>;
std::map<Edge, int> directedEdges(const std::vector<glm::vec3> &triangles)
{
    std::map<Edge, int> edges;
    const auto key = [](const glm::vec3 &p) { return std::array<float, 3> {p.x, p.y, p.z}; };
    for (size_t t = 0; t + 2 < triangles.size(); t += 3)
        for (int e = 0; e < 3; ++e)
            ++edges[{key(triangles[t + size_t(e)]), key(triangles[t + size_t(e + 1) % 3])}];
    return edges;
}

std::vector<glm::vec3> trianglesOf(const core::Mesh &m)
{
    std::vector<glm::vec3> out;
    for (std::uint32_t i : m.indices)
        out.push_back(m.positions[i]);
    return out;
}

TEST(MeshHoles, aClosedMeshHasNoHoleAndNoCap)
{
    const core::SurfaceTopology t = core::surfaceTopology(core::makeSphere(24));
    EXPECT_TRUE(t.oriented);
    EXPECT_EQ(t.holes, 0);
    EXPECT_TRUE(t.caps.empty());
    EXPECT_NEAR(t.cappedVolume, core::signedVolume(core::makeSphere(24)), 1e-9);
}

TEST(MeshHoles, aCubeWithoutOneFaceHasOneHoleClosedByTwoCapTriangles)
{
    for (int axis = 0; axis < 3; ++axis) {
        const core::Mesh cup = cubeWithoutFace(axis);
        const core::SurfaceTopology t = core::surfaceTopology(cup);
        EXPECT_TRUE(t.oriented);
        EXPECT_EQ(t.holes, 1);
        ASSERT_EQ(t.caps.size(), 6u) << "axis " << axis;
        for (const glm::vec3 &p : t.caps)
            EXPECT_FLOAT_EQ(p[axis], 1.0f);      // the cap lies where the face was
        EXPECT_NEAR(t.cappedVolume, 8.0, 1e-5);  // mesh + cap encloses the cube, outward
        EXPECT_FALSE(core::isClosedManifold(cup));
    }
}

TEST(MeshHoles, meshPlusCapsTraversesEveryEdgeOnceEachWay)
{
    // The closing law, on the cube with triangles taken out of three faces (ragged holes,
    // two of them meeting at a corner): with the caps, every directed edge (by position)
    // occurs exactly once and so does its reverse. The cube's faces have their own vertices,
    // so positions, not indices, identify the edges, as the topology's welding does.
    for (const std::vector<size_t> &removed :
         {std::vector<size_t> {0}, std::vector<size_t> {0, 3, 6}, std::vector<size_t> {1, 4, 5, 10}}) {
        core::Mesh open = core::makeCube();
        std::vector<std::uint32_t> kept;
        for (size_t t = 0; t < open.triangleCount(); ++t)
            if (std::find(removed.begin(), removed.end(), t) == removed.end())
                kept.insert(kept.end(), open.indices.begin() + std::ptrdiff_t(t * 3),
                            open.indices.begin() + std::ptrdiff_t(t * 3 + 3));
        open.indices = kept;
        const core::SurfaceTopology t = core::surfaceTopology(open);
        ASSERT_TRUE(t.oriented);
        EXPECT_GE(t.holes, 1);
        std::vector<glm::vec3> all = trianglesOf(open);
        all.insert(all.end(), t.caps.begin(), t.caps.end());
        const std::map<Edge, int> edges = directedEdges(all);
        for (const auto &[edge, count] : edges) {
            EXPECT_EQ(count, 1) << removed.size() << " removed";
            const auto reverse = edges.find({edge.second, edge.first});
            EXPECT_TRUE(reverse != edges.end() && reverse->second == 1) << removed.size() << " removed";
        }
        if (removed.size() == 1)
            EXPECT_NEAR(t.cappedVolume, 8.0, 1e-5);  // the cap is the missing triangle
        else
            EXPECT_GT(t.cappedVolume, 0.0);  // a cap across two faces cuts a corner off
    }
}

TEST(MeshHoles, aConcaveHoleIsCappedWithoutFoldedTriangles)
{
    // A band of triangles in the plane y = 0 between two U-shaped loops (the outer one the
    // inner scaled 3x about (2, 1.5)). A U with a deep notch is star-shaped from none of its
    // corners, so a fan from any corner folds triangles back over each other; the caps must
    // instead lie in y = 0 with every triangle of one loop facing one way.
    const std::vector<glm::vec2> inner = {{0, 0},    {4, 0},    {4, 3}, {3, 3},
                                          {3, 0.5f}, {1, 0.5f}, {1, 3}, {0, 3}};
    core::Mesh band;
    for (const glm::vec2 &p : inner)
        band.positions.push_back({p.x, 0.0f, p.y});
    for (const glm::vec2 &p : inner)
        band.positions.push_back({2.0f + 3.0f * (p.x - 2.0f), 0.0f, 1.5f + 3.0f * (p.y - 1.5f)});
    band.normals.assign(band.positions.size(), glm::vec3(0, 1, 0));
    const std::uint32_t n = std::uint32_t(inner.size());
    for (std::uint32_t i = 0; i < n; ++i) {
        const std::uint32_t a = i, b = (i + 1) % n, c = n + (i + 1) % n, d = n + i;
        band.indices.insert(band.indices.end(), {a, c, d, a, b, c});
    }
    const core::SurfaceTopology t = core::surfaceTopology(band);
    ASSERT_TRUE(t.oriented);
    EXPECT_EQ(t.holes, 2);
    ASSERT_FALSE(t.caps.empty());
    double positive = 0.0, negative = 0.0;
    for (size_t k = 0; k + 2 < t.caps.size(); k += 3) {
        for (int v = 0; v < 3; ++v)
            EXPECT_EQ(t.caps[k + size_t(v)].y, 0.0f);
        const glm::vec3 normal = glm::cross(t.caps[k + 1] - t.caps[k], t.caps[k + 2] - t.caps[k]);
        (normal.y > 0 ? positive : negative) += std::abs(normal.y) / 2.0;
    }
    // The inner U (area 7) capped one way, the outer (area 63) the other, nothing folded.
    EXPECT_NEAR(std::min(positive, negative), 7.0, 1e-4);
    EXPECT_NEAR(std::max(positive, negative), 63.0, 1e-4);
}

TEST(MeshHoles, aHoleWithTwentyThousandCornersIsStillCapped)
{
    // Ear clipping costs O(k²) and more for k corners; past its budget a fan closes the loop.
    // A ring between two circles of 20 000 corners: both holes capped, areas exact.
    const int k = 20000;
    core::Mesh band;
    for (int ring = 0; ring < 2; ++ring)
        for (int i = 0; i < k; ++i) {
            const double a = 2.0 * M_PI * i / k, r = ring == 0 ? 1.0 : 2.0;
            band.positions.push_back({float(r * std::cos(a)), 0.0f, float(r * std::sin(a))});
        }
    band.normals.assign(band.positions.size(), glm::vec3(0, 1, 0));
    for (std::uint32_t i = 0; i < std::uint32_t(k); ++i) {
        const std::uint32_t a = i, b = (i + 1) % k, c = k + (i + 1) % k, d = k + i;
        band.indices.insert(band.indices.end(), {a, c, d, a, b, c});
    }
    const core::SurfaceTopology t = core::surfaceTopology(band);
    ASSERT_TRUE(t.oriented);
    EXPECT_EQ(t.holes, 2);
    EXPECT_EQ(t.caps.size(), size_t(2 * (k - 2) * 3));
    double area = 0.0;
    for (size_t q = 0; q + 2 < t.caps.size(); q += 3)
        area += std::abs(glm::cross(t.caps[q + 1] - t.caps[q], t.caps[q + 2] - t.caps[q]).y) / 2.0;
    EXPECT_NEAR(area, M_PI * (1.0 + 4.0), 1e-2);  // the two discs, nothing folded
}

TEST(MeshHoles, aPlaneIsOrientedButEnclosesNoVolume)
{
    const core::SurfaceTopology t = core::surfaceTopology(core::makePlane());
    EXPECT_TRUE(t.oriented);
    EXPECT_EQ(t.holes, 1);
    EXPECT_EQ(t.caps.size(), 6u);
    EXPECT_NEAR(t.cappedVolume, 0.0, 1e-12);
}

TEST(MeshHoles, anInconsistentOrientationHasNoCaps)
{
    core::Mesh cup = cubeWithoutFace(1);
    std::swap(cup.indices[1], cup.indices[2]);
    const core::SurfaceTopology t = core::surfaceTopology(cup);
    EXPECT_FALSE(t.oriented);
    EXPECT_TRUE(t.caps.empty());
}

}  // namespace

TEST(PositionBounds, areTheLeastAndGreatestOfEachCoordinatePassingOverNaNForEveryCount)
{
    const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
    std::vector<glm::vec3> positions;
    glm::vec3 lo, hi;
    core::positionBounds(positions, lo, hi);
    EXPECT_EQ(lo, glm::vec3(inf));
    EXPECT_EQ(hi, glm::vec3(-inf));
    // Every count from 1 to 40 (whole steps of four positions and the rest), the extremes
    // at every place in turn, NaN coordinates among them.
    for (size_t count = 1; count <= 40; ++count) {
        positions.clear();
        for (size_t i = 0; i < count; ++i)
            positions.push_back({std::sin(1.3f * float(i)), std::cos(0.7f * float(i)), 0.25f * float(i % 5)});
        for (size_t at = 0; at < count; ++at) {
            std::vector<glm::vec3> p = positions;
            p[at] = {-1e30f, 1e30f, nan};
            if (at + 1 < count)
                p[at + 1].x = nan;
            glm::vec3 want(inf), wantHi(-inf);
            for (const glm::vec3 &q : p)
                for (int c = 0; c < 3; ++c)
                    if (!std::isnan(q[c])) {
                        want[c] = std::min(want[c], q[c]);
                        wantHi[c] = std::max(wantHi[c], q[c]);
                    }
            core::positionBounds(p, lo, hi);
            EXPECT_EQ(lo, want) << count << " " << at;
            EXPECT_EQ(hi, wantHi) << count << " " << at;
            EXPECT_EQ(lo.x, -1e30f);
            EXPECT_EQ(hi.y, 1e30f);
        }
    }
    // Infinite coordinates are bounds like any other.
    positions = {{inf, 0.0f, -inf}, {1.0f, 2.0f, 3.0f}};
    core::positionBounds(positions, lo, hi);
    EXPECT_EQ(lo, glm::vec3(1.0f, 0.0f, -inf));
    EXPECT_EQ(hi, glm::vec3(inf, 2.0f, 3.0f));
}
