// core/view/meshculling.h: when back faces of a mesh may be culled, the runs of its triangles
// and which windings a run may show an eye.
#include "core/view/meshculling.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <limits>

namespace {

/// `mesh` without the triangles whose three vertices have y above `cut`: an open cup.
core::Mesh withoutTop(core::Mesh mesh, float cut)
{
    std::vector<std::uint32_t> kept;
    for (size_t t = 0; t < mesh.triangleCount(); ++t) {
        bool top = true;
        for (int k = 0; k < 3; ++k)
            top = top && mesh.positions[mesh.indices[t * 3 + size_t(k)]].y > cut;
        if (!top)
            kept.insert(kept.end(), mesh.indices.begin() + std::ptrdiff_t(t * 3),
                        mesh.indices.begin() + std::ptrdiff_t(t * 3 + 3));
    }
    mesh.indices = kept;
    return mesh;
}

std::vector<std::array<std::uint32_t, 3>> triangles(const std::vector<std::uint32_t> &indices)
{
    std::vector<std::array<std::uint32_t, 3>> t;
    for (size_t k = 0; k + 2 < indices.size(); k += 3)
        t.push_back({indices[k], indices[k + 1], indices[k + 2]});
    std::sort(t.begin(), t.end());
    return t;
}

/// Runs of kRunTriangles (the last one shorter) for all of `mesh`'s triangles.
size_t runCount(const core::Mesh &mesh)
{
    const size_t k = size_t(core::MeshCulling::kRunTriangles);
    return (mesh.triangleCount() + k - 1) / k;
}

/// The mean diagonal of the boxes of runs of kRunTriangles consecutive triangles of `indices`.
double meanRunDiagonal(const core::Mesh &mesh, const std::vector<std::uint32_t> &indices)
{
    const size_t run = size_t(core::MeshCulling::kRunTriangles) * 3;
    double sum = 0.0;
    int runs = 0;
    for (size_t first = 0; first < indices.size(); first += run, ++runs) {
        glm::dvec3 lo(1e300), hi(-1e300);
        for (size_t i = first; i < std::min(first + run, indices.size()); ++i) {
            lo = glm::min(lo, glm::dvec3(mesh.positions[indices[i]]));
            hi = glm::max(hi, glm::dvec3(mesh.positions[indices[i]]));
        }
        sum += glm::length(hi - lo);
    }
    return sum / runs;
}

TEST(MeshCulling, aSmallClosedMeshIsCullableWithoutCapsOrRunsAndKeepsItsOrder)
{
    const core::Mesh cube = core::makeCube();
    ASSERT_LT(cube.triangleCount(), size_t(core::MeshCulling::kMinRuns * core::MeshCulling::kRunTriangles));
    const core::MeshCulling c = core::prepareCulling(cube);
    EXPECT_TRUE(c.cullable);
    EXPECT_TRUE(c.outward);  // counter-clockwise from outside
    EXPECT_TRUE(c.caps.empty());
    EXPECT_TRUE(c.runs.empty());
    EXPECT_TRUE(c.planes.empty());
    EXPECT_EQ(c.indices, cube.indices);
    EXPECT_EQ(c.lo, glm::dvec3(-1.0));
    EXPECT_EQ(c.hi, glm::dvec3(1.0));
}

TEST(MeshCulling, aLargerClosedMeshGetsRunsWithoutCapsAndAPlanePerTriangle)
{
    const core::Mesh ball = core::makeSphere(24);
    const core::MeshCulling c = core::prepareCulling(ball);
    EXPECT_TRUE(c.cullable);
    EXPECT_TRUE(c.caps.empty());
    EXPECT_EQ(triangles(c.indices), triangles(ball.indices));
    ASSERT_EQ(c.runs.size(), runCount(ball));
    ASSERT_EQ(c.planes.size(), ball.triangleCount());
    // Each plane holds its triangle's three vertices and has the counter-clockwise normal:
    // on a ball wound counter-clockwise from outside, it points away from the centre.
    for (size_t t = 0; t < ball.triangleCount(); ++t) {
        const glm::dvec4 &p = c.planes[t];
        if (p == glm::dvec4(0.0))
            continue;  // a triangle without area at a pole
        EXPECT_NEAR(glm::length(glm::dvec3(p)), 1.0, 1e-12);
        glm::dvec3 centroid(0.0);
        for (int k = 0; k < 3; ++k) {
            const glm::dvec3 v(ball.positions[c.indices[t * 3 + size_t(k)]]);
            EXPECT_NEAR(glm::dot(glm::dvec3(p), v), p.w, 1e-6);
            centroid += v / 3.0;
        }
        EXPECT_GT(glm::dot(glm::dvec3(p), centroid), 0.0);
    }
}

TEST(MeshCulling, aSurfaceWithoutVolumeIsNotCullable)
{
    const core::MeshCulling c = core::prepareCulling(core::makePlane());
    EXPECT_FALSE(c.cullable);  // mesh + cap enclose nothing: no outside to cull from
    EXPECT_TRUE(c.caps.empty());
    EXPECT_EQ(c.indices, core::makePlane().indices);
}

TEST(MeshCulling, aMeshTurnedInsideOutCullsTheOtherSide)
{
    core::Mesh ball = core::makeSphere(16);
    for (size_t t = 0; t < ball.triangleCount(); ++t)
        std::swap(ball.indices[t * 3 + 1], ball.indices[t * 3 + 2]);
    const core::MeshCulling c = core::prepareCulling(ball);
    EXPECT_TRUE(c.cullable);
    EXPECT_FALSE(c.outward);
}

TEST(MeshCulling, anOpenMeshGetsCapsAndRunsThatHoldEveryTriangleOnceInsideTheirBoxes)
{
    const core::Mesh cup = withoutTop(core::makeSphere(48), 0.95f);
    const core::MeshCulling c = core::prepareCulling(cup);
    ASSERT_TRUE(c.cullable);
    EXPECT_FALSE(c.caps.empty());
    // The same triangles, reordered.
    EXPECT_EQ(triangles(c.indices), triangles(cup.indices));
    // Runs of kRunTriangles (the last one shorter) that tile the index list.
    ASSERT_EQ(c.runs.size(), runCount(cup));
    int next = 0;
    for (const core::MeshCulling::Run &run : c.runs) {
        EXPECT_EQ(run.firstIndex, next);
        next += run.indexCount;
        for (int i = 0; i < run.indexCount; ++i) {
            const glm::dvec3 p(cup.positions[c.indices[size_t(run.firstIndex + i)]]);
            EXPECT_TRUE(glm::all(glm::lessThanEqual(run.lo, p)) && glm::all(glm::lessThanEqual(p, run.hi)));
        }
    }
    EXPECT_EQ(next, int(cup.indices.size()));
    // Nearby triangles: the runs' boxes are smaller than runs of the mesh's own order would be.
    double mean = 0.0;
    for (const core::MeshCulling::Run &run : c.runs)
        mean += glm::length(run.hi - run.lo) / double(c.runs.size());
    EXPECT_LT(mean, meanRunDiagonal(cup, cup.indices));
}

/// A flat patch of `n` × `n` unit squares in z = 0, each two triangles wound counter-clockwise
/// seen from +z, as one run.
std::vector<glm::dvec4> patchPlanes(int n, core::MeshCulling::Run &run, double z = 0.0)
{
    std::vector<glm::dvec4> planes(size_t(2 * n * n), glm::dvec4(0.0, 0.0, 1.0, z));
    run.firstIndex = 0;
    run.indexCount = int(planes.size()) * 3;
    run.lo = glm::dvec3(0.0, 0.0, z);
    run.hi = glm::dvec3(n, n, z);
    return planes;
}

TEST(MeshCulling, aRunShowsTheEyeOnlyTheWindingOfTheSideItIsOn)
{
    core::MeshCulling::Run run;
    const std::vector<glm::dvec4> planes = patchPlanes(4, run);
    const core::RunFacing front = core::runFacing(run, planes, {2.0, 2.0, 5.0});
    EXPECT_TRUE(front.mayCcw);
    EXPECT_FALSE(front.mayCw);
    const core::RunFacing back = core::runFacing(run, planes, {2.0, 2.0, -5.0});
    EXPECT_FALSE(back.mayCcw);
    EXPECT_TRUE(back.mayCw);
    // Far off to the side, still above the plane: the sign of the distance to the plane decides.
    const core::RunFacing grazing = core::runFacing(run, planes, {1e4, 0.0, 30.0});
    EXPECT_TRUE(grazing.mayCcw);
    EXPECT_FALSE(grazing.mayCw);
}

TEST(MeshCulling, aRunSeenNearlyEdgeOnMayShowEitherWindingAndAMixedRunShowsBoth)
{
    core::MeshCulling::Run run;
    std::vector<glm::dvec4> planes = patchPlanes(4, run);
    // Within kRunFacingMargin of the greatest distance to the run's box: both, since the
    // rasteriser takes the side of a triangle seen edge-on from snapped vertices.
    const glm::dvec3 eye(100.0, 2.0, 0.5 * core::kRunFacingMargin * 100.0);
    const core::RunFacing edgeOn = core::runFacing(run, planes, eye);
    EXPECT_TRUE(edgeOn.mayCcw);
    EXPECT_TRUE(edgeOn.mayCw);
    const core::RunFacing clear = core::runFacing(run, planes, {100.0, 2.0, 3.0 * core::kRunFacingMargin * 100.0});
    EXPECT_TRUE(clear.mayCcw);
    EXPECT_FALSE(clear.mayCw);
    // One triangle turned over: the run may show both windings from either side.
    planes[5] = -planes[5];
    for (const double z : {5.0, -5.0}) {
        const core::RunFacing mixed = core::runFacing(run, planes, {2.0, 2.0, z});
        EXPECT_TRUE(mixed.mayCcw && mixed.mayCw) << z;
    }
}

TEST(MeshCulling, trianglesWithoutAreaShowNothingAndAnEyeNotFiniteShowsBoth)
{
    core::MeshCulling::Run run;
    std::vector<glm::dvec4> planes = patchPlanes(2, run);
    std::fill(planes.begin(), planes.end(), glm::dvec4(0.0));
    const core::RunFacing none = core::runFacing(run, planes, {1.0, 1.0, 5.0});
    EXPECT_FALSE(none.mayCcw || none.mayCw) << "a run of zero-area triangles: nothing to draw";
    planes = patchPlanes(2, run);
    for (const double bad : {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
        const core::RunFacing f = core::runFacing(run, planes, {1.0, bad, 5.0});
        EXPECT_TRUE(f.mayCcw && f.mayCw) << bad << ": never skipped on a NaN";
    }
    // An eye at 1e20 along the normal: still one winding, no overflow into a NaN.
    const core::RunFacing far = core::runFacing(run, planes, {1.0, 1.0, 1e20});
    EXPECT_TRUE(far.mayCcw);
    EXPECT_FALSE(far.mayCw);
}

TEST(MeshCulling, aMeshWithManyHolesIsNotCulled)
{
    // Every other triangle gone: the caps would cover as much as the mesh.
    core::Mesh sieve = core::makeSphere(16);
    std::vector<std::uint32_t> kept;
    for (size_t t = 0; t < sieve.triangleCount(); t += 2)
        kept.insert(kept.end(), sieve.indices.begin() + std::ptrdiff_t(t * 3),
                    sieve.indices.begin() + std::ptrdiff_t(t * 3 + 3));
    sieve.indices = kept;
    EXPECT_FALSE(core::prepareCulling(sieve).cullable);
}

TEST(MeshCulling, spreadBitsPutsBitKOfTheInputAtBit3K)
{
    EXPECT_EQ(core::spreadBits(0), 0u);
    EXPECT_EQ(core::spreadBits(1), 1u);
    EXPECT_EQ(core::spreadBits(0b101), 0b1000001u);
    EXPECT_EQ(core::spreadBits(0x1fffff), 0x1249249249249249ULL);
    EXPECT_EQ(core::spreadBits(0x200000), 0u);  // above 21 bits: dropped
}

}  // namespace

namespace {

/// `mesh` with every triangle's winding turned (b and c swapped).
core::Mesh withWindingTurned(core::Mesh mesh)
{
    for (size_t k = 0; k + 2 < mesh.indices.size(); k += 3)
        std::swap(mesh.indices[k + 1], mesh.indices[k + 2]);
    return mesh;
}

}  // namespace

/// The side, when every triangle is on it (no others).
int sideOfEvery(const core::Mesh &mesh)
{
    const core::NormalSide s = core::normalSide(mesh);
    return s.others.empty() ? s.side : 99;
}

TEST(NormalSide, builtinNormalsLieOnTheCounterClockwiseSideOfEveryTriangle)
{
    EXPECT_EQ(sideOfEvery(core::makeSphere(64)), 1);
    EXPECT_EQ(sideOfEvery(core::makeSphere(5)), 1);
    EXPECT_EQ(sideOfEvery(core::makeCube()), 1);
    EXPECT_EQ(sideOfEvery(core::makePlane()), 1);
    EXPECT_EQ(sideOfEvery(withoutTop(core::makeSphere(32), 0.5f)), 1);  // open: still one side
}

TEST(NormalSide, turnedWindingPutsTheNormalsOnTheClockwiseSide)
{
    EXPECT_EQ(sideOfEvery(withWindingTurned(core::makeSphere(32))), -1);
    EXPECT_EQ(sideOfEvery(withWindingTurned(core::makeCube())), -1);
}

TEST(NormalSide, aFewTrianglesTheOtherWayAreListedAndMoreThanOneIn64MakeNoSide)
{
    core::Mesh sphere = core::makeSphere(64);
    const size_t n = sphere.triangleCount();
    std::swap(sphere.indices[3 * 100 + 1], sphere.indices[3 * 100 + 2]);  // triangle 100 turned
    core::NormalSide s = core::normalSide(sphere);
    EXPECT_EQ(s.side, 1);
    EXPECT_EQ(s.others, std::vector<std::uint32_t> {100});
    const core::NormalSide turned = core::normalSide(withWindingTurned(sphere));
    EXPECT_EQ(turned.side, -1);
    EXPECT_EQ(turned.others, std::vector<std::uint32_t> {100});
    for (size_t t = 0; t <= n / core::kNormalSideOthersPer; ++t)  // one more than allowed
        std::swap(sphere.indices[3 * (t * 7 + 1) + 1], sphere.indices[3 * (t * 7 + 1) + 2]);
    s = core::normalSide(sphere);
    EXPECT_EQ(s.side, 0);
    EXPECT_TRUE(s.others.empty());
    core::Mesh mixed = core::makeCube();  // 12 triangles: none may be another way
    std::swap(mixed.indices[1], mixed.indices[2]);
    EXPECT_EQ(core::normalSide(mixed).side, 0);
}

TEST(NormalSide, aNormalInThePlaneOfItsTriangleIsOnNoSide)
{
    core::Mesh grazing = core::makePlane();
    // A normal at 0.05° to the plane of its triangles: inside the margin, no side.
    grazing.normals[0] = glm::normalize(glm::vec3(1.0f, 1e-3f * 0.8f, 0.0f));
    EXPECT_EQ(core::normalSide(grazing).side, 0);
    grazing.normals[0] = glm::normalize(glm::vec3(1.0f, 0.01f, 0.0f));  // 0.6°: a side
    EXPECT_EQ(sideOfEvery(grazing), 1);
}

TEST(NormalSide, trianglesWithoutAreaAreSkippedAndAMeshWithoutAnyHasNoSide)
{
    core::Mesh m = core::makePlane();
    const std::uint32_t a = m.indices[0];
    m.indices.insert(m.indices.end(), {a, a, a});  // degenerate, never drawn
    EXPECT_EQ(sideOfEvery(m), 1);
    core::Mesh flat;
    flat.positions = {glm::vec3(0.0f), glm::vec3(1.0f, 0.0f, 0.0f), glm::vec3(2.0f, 0.0f, 0.0f)};
    flat.normals = {glm::vec3(0.0f, 1.0f, 0.0f), glm::vec3(0.0f, 1.0f, 0.0f), glm::vec3(0.0f, 1.0f, 0.0f)};
    flat.indices = {0, 1, 2};
    EXPECT_EQ(core::normalSide(flat).side, 0);
    flat.normals.pop_back();  // normals do not match the positions
    EXPECT_EQ(core::normalSide(flat).side, 0);
}
