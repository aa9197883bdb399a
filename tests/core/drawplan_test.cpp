// core/view/drawplan.h: what the scene pass submits of one object in one view — culling,
// the front face, the triangle lists of the front and hole passes — from plain data.
#include "core/view/drawplan.h"

#include "core/model/mesh.h"
#include "core/model/scene.h"
#include "support/cups.h"

#include <glm/gtc/matrix_transform.hpp>
#include <gtest/gtest.h>

#include <set>

namespace {

using testsupport::withoutTop;

/// A 400x300 view of an object under `model` from `eye`, looking at the origin.
core::ObjectView viewFrom(const glm::dvec3 &eye, const glm::dmat4 &model = glm::dmat4(1.0))
{
    core::Camera camera;
    camera.eye = eye;
    camera.target = glm::dvec3(0.0);
    core::ObjectView v;
    v.model = model;
    v.view = core::viewMatrix(camera);
    v.zNear = 0.1;
    v.viewProjection = core::projectionMatrix(camera, 400.0 / 300.0, v.zNear, 100.0) * v.view;
    v.eye = eye;
    v.viewport = {0, 0, 400, 300};
    return v;
}

core::ObjectDrawPlan plan(const core::DrawMesh &mesh, const core::ObjectView &view)
{
    std::vector<std::uint32_t> list;
    std::vector<core::RunFacing> facings;
    return core::planObjectDraw(mesh, view, list, facings);
}

/// The triangles (as index triples) of list[first, first + count).
std::set<std::array<std::uint32_t, 3>> triangles(const std::vector<std::uint32_t> &list, size_t first, size_t count)
{
    std::set<std::array<std::uint32_t, 3>> out;
    for (size_t k = first; k + 3 <= first + count; k += 3)
        out.insert({list[k], list[k + 1], list[k + 2]});
    return out;
}

}  // namespace

TEST(DrawPlan, aClosedMeshInFrontOfTheNearPlaneIsCulledAndOneAroundTheEyeIsNot)
{
    const core::DrawMesh sphere = core::prepareDrawMesh(core::makeSphere(64));
    ASSERT_TRUE(sphere.cullable);
    EXPECT_TRUE(plan(sphere, viewFrom({0.0, 0.0, 4.0})).cull);
    // The eye inside the bounds: a back face may be the nearest thing seen.
    EXPECT_FALSE(plan(sphere, viewFrom({0.0, 0.0, 0.5})).cull);
    core::ObjectView off = viewFrom({0.0, 0.0, 4.0});
    off.cullHidden = false;
    const core::ObjectDrawPlan p = plan(sphere, off);
    EXPECT_FALSE(p.cull);
    EXPECT_FALSE(p.skipRuns);
    EXPECT_EQ(p.frontCount + p.holeCount, 0u);
}

TEST(DrawPlan, aMirroringTransformTurnsTheFrontFaceAndAFlatOneIsNeverCulled)
{
    core::Geometry cubeGeometry;
    cubeGeometry.kind = core::GeometryKind::Cube;
    const core::DrawMesh cube = core::prepareDrawMesh(core::makeBuiltin(cubeGeometry));
    const core::ObjectDrawPlan plain = plan(cube, viewFrom({1.0, 2.0, 5.0}));
    const core::ObjectDrawPlan mirrored =
        plan(cube, viewFrom({1.0, 2.0, 5.0}, glm::scale(glm::dmat4(1.0), glm::dvec3(-1.0, 1.0, 1.0))));
    ASSERT_TRUE(plain.cull);
    ASSERT_TRUE(mirrored.cull);
    EXPECT_NE(plain.frontCcw, mirrored.frontCcw);
    EXPECT_NE(plain.normalSideCcw, mirrored.normalSideCcw);
    const core::ObjectDrawPlan flat = plan(cube, viewFrom({1.0, 2.0, 5.0}, glm::scale(glm::dmat4(1.0), glm::dvec3(1.0, 0.0, 1.0))));
    EXPECT_FALSE(flat.cull);
    EXPECT_FALSE(flat.byWinding);
}

TEST(DrawPlan, theSideByTheWindingOnlyWhereTheViewAsksAndTheNormalsLieOnOneSide)
{
    const core::DrawMesh sphere = core::prepareDrawMesh(core::makeSphere(32));
    ASSERT_NE(sphere.normalSide, 0);
    core::ObjectView v = viewFrom({0.0, 1.0, 4.0});
    EXPECT_TRUE(plan(sphere, v).byWinding);
    v.sideByWinding = false;
    EXPECT_FALSE(plan(sphere, v).byWinding);
}

TEST(DrawPlan, theFrontListHoldsEveryTriangleThatFacesTheEyeAndNoneThatFacesClearlyAway)
{
    const core::DrawMesh sphere = core::prepareDrawMesh(core::makeSphere(64));
    ASSERT_FALSE(sphere.runs.empty());
    const core::ObjectView v = viewFrom({0.5, 1.0, 4.0});
    std::vector<std::uint32_t> list;
    std::vector<core::RunFacing> facings;
    const core::ObjectDrawPlan p = core::planObjectDraw(sphere, v, list, facings);
    ASSERT_TRUE(p.skipRuns);
    EXPECT_GT(p.skippedRuns, 0);
    EXPECT_EQ(p.holeCount, 0u);  // closed: no hole pass
    const auto front = triangles(list, 0, p.frontCount);
    EXPECT_EQ(front.size() * 3, p.frontCount);
    // The sphere's triangles are counter-clockwise from outside: the eye sees the outside.
    int facing = 0;
    for (size_t t = 0; t < sphere.planes.size(); ++t) {
        const glm::dvec4 &q = sphere.planes[t];
        if (q == glm::dvec4(0.0))
            continue;
        const double s = glm::dot(glm::dvec3(q), v.eye) - q.w;
        const std::array<std::uint32_t, 3> tri {sphere.indices[t * 3], sphere.indices[t * 3 + 1],
                                                sphere.indices[t * 3 + 2]};
        if (s > 0.1) {
            EXPECT_TRUE(front.count(tri)) << "triangle " << t << " faces the eye";
            ++facing;
        } else if (s < -0.1) {
            EXPECT_FALSE(front.count(tri)) << "triangle " << t << " faces away";
        }
    }
    EXPECT_GT(facing, 0);
}

TEST(DrawPlan, anOpenCupSeenFromAboveListsBackFacesForItsHoleAndNoneFromBelow)
{
    const core::DrawMesh cup = core::prepareDrawMesh(withoutTop(core::makeSphere(48), 0.95f));
    ASSERT_TRUE(cup.cullable);
    ASSERT_FALSE(cup.caps.empty());
    const core::ObjectDrawPlan above = plan(cup, viewFrom({0.0, 4.0, 1.0}));
    ASSERT_TRUE(above.cull);
    EXPECT_GT(above.holeCount, 0u);
    const core::ObjectDrawPlan below = plan(cup, viewFrom({0.0, -4.0, 1.0}));
    ASSERT_TRUE(below.cull);
    EXPECT_EQ(below.holeCount, 0u);  // the hole faces away
    EXPECT_TRUE(core::holeWindow(cup.caps, cup.outward, below.eyeObject, below.objectToClip, {0, 0, 400, 300},
                                 {0, 0, 400, 300})
                    .empty());
}

TEST(DrawPlan, windowPlanesMeetWhatLiesInTheRectAndEverythingBehindTheEye)
{
    const core::ObjectView v = viewFrom({0.0, 0.0, 4.0});
    const core::WindowRect viewport {0, 0, 400, 300};
    // The left half of the window.
    const core::WindowPlanes left(v.viewProjection, viewport, {0, 0, 200, 300});
    EXPECT_TRUE(left.meetsBox({-1.0, -0.1, -0.1}, {-0.8, 0.1, 0.1}));
    EXPECT_FALSE(left.meetsBox({0.8, -0.1, -0.1}, {1.0, 0.1, 0.1}));
    EXPECT_TRUE(left.meetsBox({0.8, -0.1, 5.0}, {1.0, 0.1, 6.0}));  // behind the eye
    EXPECT_FALSE(left.meetsTriangle({0.8, 0.0, 0.0}, {1.0, 0.0, 0.0}, {0.9, 0.1, 0.0}));
    EXPECT_TRUE(left.meetsTriangle({-0.8, 0.0, 0.0}, {1.0, 0.0, 0.0}, {0.9, 0.1, 0.0}));
}

TEST(DrawPlan, runsMeetingMergesRunsThatFollowEachOther)
{
    const core::ObjectView v = viewFrom({0.0, 0.0, 4.0});
    const core::WindowPlanes all(v.viewProjection, {0, 0, 400, 300}, {0, 0, 400, 300});
    std::vector<core::MeshCulling::Run> runs(3);
    for (int r = 0; r < 3; ++r) {
        runs[size_t(r)].firstIndex = r * 9;
        runs[size_t(r)].indexCount = 9;
        runs[size_t(r)].lo = glm::dvec3(-0.1);
        runs[size_t(r)].hi = glm::dvec3(0.1);
    }
    runs[2].lo = glm::dvec3(50.0, 0.0, 0.0);  // far off to the right
    runs[2].hi = glm::dvec3(51.0, 0.1, 0.1);
    const std::vector<core::IndexRange> ranges = core::runsMeeting(runs, all);
    ASSERT_EQ(ranges.size(), 1u);
    EXPECT_EQ(ranges[0], (core::IndexRange {0, 18}));
}
