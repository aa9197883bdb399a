// core/view/meshculling.h: when back faces of a mesh may be culled, the runs of its triangles
// and which windings a run may show an eye.
#include "core/view/meshculling.h"
#include "support/cups.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace {

using testsupport::withoutTop;

std::vector<std::array<std::uint32_t, 3>> triangles(const std::vector<std::uint32_t> &indices)
{
    std::vector<std::array<std::uint32_t, 3>> t;
    for (size_t k = 0; k + 2 < indices.size(); k += 3)
        t.push_back({indices[k], indices[k + 1], indices[k + 2]});
    std::sort(t.begin(), t.end());
    return t;
}

/// Runs of at most kRunTriangles for all of `mesh`'s triangles, each cut short only where the
/// next face of the cube begins (six faces: at most five more runs than full ones would take),
/// its triangles' normals all through that one face.
void expectRunsOfOneFaceEach(const core::MeshCulling &c, const core::Mesh &mesh)
{
    const size_t k = size_t(core::MeshCulling::kRunTriangles);
    const size_t full = (mesh.triangleCount() + k - 1) / k;
    EXPECT_GE(c.runs.size(), full);
    EXPECT_LE(c.runs.size(), full + 5);
    int shortRuns = 0;
    for (const core::MeshCulling::Run &run : c.runs) {
        EXPECT_LE(run.indexCount, int(k) * 3);
        shortRuns += run.indexCount < int(k) * 3 ? 1 : 0;
        int face = -1;
        for (int i = run.firstIndex; i < run.firstIndex + run.indexCount; i += 3) {
            const glm::dvec3 a(mesh.positions[c.indices[size_t(i)]]), b(mesh.positions[c.indices[size_t(i) + 1]]),
                d(mesh.positions[c.indices[size_t(i) + 2]]);
            const glm::dvec3 f = glm::cross(b - a, d - a), m = glm::abs(f);
            const int axis = m.x >= m.y && m.x >= m.z ? 0 : m.y >= m.z ? 1 : 2;
            const int thisFace = axis * 2 + (f[axis] < 0.0 ? 1 : 0);
            EXPECT_TRUE(face < 0 || face == thisFace) << "run at " << run.firstIndex;
            face = thisFace;
        }
    }
    EXPECT_LE(shortRuns, 6);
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
    expectRunsOfOneFaceEach(c, ball);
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
    expectRunsOfOneFaceEach(c, cup);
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
    run.withArea = planes.size() >= 32 ? ~0u : (1u << planes.size()) - 1u;
    return planes;
}

TEST(MeshCulling, aRunShowsTheEyeOnlyTheWindingOfTheSideItIsOn)
{
    core::MeshCulling::Run run;
    const std::vector<glm::dvec4> planes = patchPlanes(4, run);
    const core::RunFacing front = core::runFacing(run, planes, {2.0, 2.0, 5.0});
    EXPECT_TRUE(front.mayCcw());
    EXPECT_FALSE(front.mayCw());
    const core::RunFacing back = core::runFacing(run, planes, {2.0, 2.0, -5.0});
    EXPECT_FALSE(back.mayCcw());
    EXPECT_TRUE(back.mayCw());
    // Far off to the side, still above the plane: the sign of the distance to the plane decides.
    const core::RunFacing grazing = core::runFacing(run, planes, {1e4, 0.0, 30.0});
    EXPECT_TRUE(grazing.mayCcw());
    EXPECT_FALSE(grazing.mayCw());
}

TEST(MeshCulling, aRunSeenNearlyEdgeOnMayShowEitherWindingAndAMixedRunShowsBoth)
{
    core::MeshCulling::Run run;
    std::vector<glm::dvec4> planes = patchPlanes(4, run);
    // Within kRunFacingMargin of the greatest distance to the run's box: both, since the
    // rasteriser takes the side of a triangle seen edge-on from snapped vertices.
    const glm::dvec3 eye(100.0, 2.0, 0.5 * core::kRunFacingMargin * 100.0);
    const core::RunFacing edgeOn = core::runFacing(run, planes, eye);
    EXPECT_TRUE(edgeOn.mayCcw());
    EXPECT_TRUE(edgeOn.mayCw());
    const core::RunFacing clear = core::runFacing(run, planes, {100.0, 2.0, 3.0 * core::kRunFacingMargin * 100.0});
    EXPECT_TRUE(clear.mayCcw());
    EXPECT_FALSE(clear.mayCw());
    // One triangle turned over: the run may show both windings from either side.
    planes[5] = -planes[5];
    for (const double z : {5.0, -5.0}) {
        const core::RunFacing mixed = core::runFacing(run, planes, {2.0, 2.0, z});
        EXPECT_TRUE(mixed.mayCcw() && mixed.mayCw()) << z;
    }
}

TEST(MeshCulling, trianglesWithoutAreaShowNothingAndAnEyeNotFiniteShowsBoth)
{
    core::MeshCulling::Run run;
    std::vector<glm::dvec4> planes = patchPlanes(2, run);
    std::fill(planes.begin(), planes.end(), glm::dvec4(0.0));
    run.withArea = 0;
    const core::RunFacing none = core::runFacing(run, planes, {1.0, 1.0, 5.0});
    EXPECT_FALSE(none.mayCcw() || none.mayCw()) << "a run of zero-area triangles: nothing to draw";
    planes = patchPlanes(2, run);
    for (const double bad : {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
        const core::RunFacing f = core::runFacing(run, planes, {1.0, bad, 5.0});
        EXPECT_TRUE(f.mayCcw() && f.mayCw()) << bad << ": never skipped on a NaN";
    }
    // An eye at 1e20 along the normal: still one winding, no overflow into a NaN.
    const core::RunFacing far = core::runFacing(run, planes, {1.0, 1.0, 1e20});
    EXPECT_TRUE(far.mayCcw());
    EXPECT_FALSE(far.mayCw());
}

/// runFacing's bits decided here, triangle by triangle from the rule (s = n · eye − w shows
/// counter-clockwise unless s ≤ −margin, clockwise unless s ≥ margin; a zero plane neither), as
/// a reference.
core::RunFacing facingOfEachTriangle(const core::MeshCulling::Run &run, const std::vector<glm::dvec4> &planes,
                                     const glm::dvec3 &eye)
{
    const glm::dvec3 far = glm::max(glm::abs(eye - run.lo), glm::abs(eye - run.hi));
    const double margin = core::kRunFacingMargin * glm::length(far);
    core::RunFacing f;
    for (int i = 0; i < run.indexCount / 3; ++i) {
        const glm::dvec4 &p = planes[size_t(run.firstIndex / 3 + i)];
        if (glm::dvec3(p) == glm::dvec3(0.0))
            continue;
        const double s = glm::dot(glm::dvec3(p), eye) - p.w;
        f.ccwTriangles |= !(s <= -margin) ? 1u << i : 0u;
        f.cwTriangles |= !(s >= margin) ? 1u << i : 0u;
    }
    return f;
}

void expectSameFacing(const core::RunFacing &f, const core::RunFacing &exact, int k)
{
    EXPECT_EQ(f.mayCcw(), exact.mayCcw()) << k;
    EXPECT_EQ(f.mayCw(), exact.mayCw()) << k;
    EXPECT_EQ(f.ccwTriangles, exact.ccwTriangles) << k;
    EXPECT_EQ(f.cwTriangles, exact.cwTriangles) << k;
}

TEST(MeshCulling, aRunsFacingHasABitForEachTriangleThatMayShowEachWinding)
{
    core::MeshCulling::Run run;
    std::vector<glm::dvec4> planes = patchPlanes(4, run);  // 32 triangles, ccw seen from +z
    planes[5] = -planes[5];
    planes[9] = -planes[9];
    planes[12] = glm::dvec4(0.0);  // no area: shows neither
    run.withArea &= ~(1u << 12);
    const std::uint32_t turned = (1u << 5) | (1u << 9), all = ~turned & ~(1u << 12);
    const core::RunFacing above = core::runFacing(run, planes, {2.0, 2.0, 5.0});
    EXPECT_EQ(above.ccwTriangles, all);
    EXPECT_EQ(above.cwTriangles, turned);
    const core::RunFacing below = core::runFacing(run, planes, {2.0, 2.0, -5.0});
    EXPECT_EQ(below.ccwTriangles, turned);
    EXPECT_EQ(below.cwTriangles, all);
    // Seen nearly edge-on, within the run's margin: every triangle with area, either way.
    const glm::dvec3 edgeOn(100.0, 2.0, 0.5 * core::kRunFacingMargin * 100.0);
    const core::RunFacing grazing = core::runFacing(run, planes, edgeOn);
    EXPECT_EQ(grazing.ccwTriangles, all | turned);
    EXPECT_EQ(grazing.cwTriangles, all | turned);
    // An eye not finite: every triangle with area, both ways.
    const core::RunFacing bad = core::runFacing(run, planes, {1.0, std::numeric_limits<double>::quiet_NaN(), 5.0});
    EXPECT_EQ(bad.ccwTriangles, all | turned);
    EXPECT_EQ(bad.cwTriangles, all | turned);
    // The same as the rule, over eyes all round the patch.
    for (int k = 0; k < 200; ++k) {
        const double a = 0.1 * k, z = 3.0 * std::sin(1.7 * k);
        const glm::dvec3 eye(2.0 + 10.0 * std::cos(a), 2.0 + 10.0 * std::sin(a), z);
        expectSameFacing(core::runFacing(run, planes, eye), facingOfEachTriangle(run, planes, eye), k);
    }
}

TEST(MeshCulling, aRunsConeOfNormalsDecidesItsFacingOnlyAsItsTrianglesWouldAndDecidesMostRunsSeenFromAfar)
{
    core::Mesh ball = core::makeSphere(48);
    for (glm::vec3 &p : ball.positions)
        p = glm::vec3(2.0f * p.x, p.y, 0.5f * p.z + 0.2f * p.x * p.y);  // not a ball: cones of all widths
    const core::MeshCulling c = core::prepareCulling(ball);
    ASSERT_GT(c.runs.size(), 50u);
    int decided = 0, total = 0;
    for (int k = 0; k < 60; ++k) {
        // Eyes all round, near and far, and some almost in the plane of a run's triangles.
        const double a = 0.37 * k, b = 0.23 * k, r = k % 3 == 0 ? 2.6 : k % 3 == 1 ? 12.0 : 1e6;
        const glm::dvec3 eye(r * std::cos(a) * std::cos(b), r * std::sin(b), r * std::sin(a) * std::cos(b));
        for (const core::MeshCulling::Run &run : c.runs) {
            ASSERT_LT(run.spread, 1.5) << "a run's normals point through one face of the cube";
            const core::RunFacing exact = facingOfEachTriangle(run, c.planes, eye);
            const std::optional<core::RunFacing> cone = core::coneFacing(run, eye);
            expectSameFacing(core::runFacing(run, c.planes, eye), exact, k);
            if (cone)
                expectSameFacing(*cone, exact, k);
            decided += cone ? 1 : 0;
            ++total;
        }
    }
    EXPECT_GT(decided, total / 2) << "the cone decides most runs, or it saves nothing";
    // Seen nearly edge-on (within the margin) the triangles say both; the cone must not decide.
    const core::MeshCulling::Run &run = c.runs.front();
    const glm::dvec4 plane = c.planes[size_t(run.firstIndex / 3)];
    const glm::dvec3 onPlane = glm::dvec3(plane) * plane.w + 50.0 * glm::normalize(glm::cross(glm::dvec3(plane), glm::dvec3(0.3, 0.5, 0.7)));
    EXPECT_FALSE(core::coneFacing(run, onPlane).has_value());
    // Not finite: no cone answer, and the triangles say both.
    const glm::dvec3 nan(std::numeric_limits<double>::quiet_NaN(), 0.0, 0.0);
    EXPECT_FALSE(core::coneFacing(run, nan).has_value());
    EXPECT_TRUE(core::runFacing(run, c.planes, nan).mayCcw() && core::runFacing(run, c.planes, nan).mayCw());
    // A run without a cone (all triangles without area) decides nothing by it.
    core::MeshCulling::Run flat;
    EXPECT_FALSE(core::coneFacing(flat, {0.0, 0.0, 5.0}).has_value());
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
