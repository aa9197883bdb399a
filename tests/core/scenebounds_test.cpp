// core/view/scenebounds.h: object and scene boxes, the scene's sphere and the clip planes.
#include "core/view/scenebounds.h"

#include <gtest/gtest.h>

#include <cmath>

namespace {

core::Scene threeObjects()
{
    core::Scene s = core::ballScene();
    s.objects.resize(3);
    s.objects[0].geometry.kind = core::GeometryKind::Sphere;
    s.objects[0].transform.translate = {-2.0, 0.0, 0.0};
    s.objects[1].geometry.kind = core::GeometryKind::Plane;
    s.objects[1].transform.scale = glm::dvec3(3.0);
    s.objects[1].transform.rotateDeg = {0.0, 30.0, 0.0};
    s.objects[2].geometry.kind = core::GeometryKind::File;
    s.objects[2].transform.translate = {1.0, 2.0, -1.0};
    return s;
}

glm::dvec3 corner(const core::Box &b, int c)
{
    return {(c & 1) ? b.hi.x : b.lo.x, (c & 2) ? b.hi.y : b.lo.y, (c & 4) ? b.hi.z : b.lo.z};
}

bool contains(const core::Box &outer, const core::Box &inner)
{
    return glm::all(glm::lessThanEqual(outer.lo, inner.lo)) &&
           glm::all(glm::lessThanEqual(inner.hi, outer.hi));
}

TEST(SceneBounds, objectBoxesAreTheBuiltinCubeTheFlatPlaneAndTheMeshPositions)
{
    core::Object o;
    o.geometry.kind = core::GeometryKind::Cube;
    EXPECT_EQ(core::objectBox(o, nullptr)->lo, glm::dvec3(-1.0));
    o.geometry.kind = core::GeometryKind::Plane;
    EXPECT_EQ(core::objectBox(o, nullptr)->hi, glm::dvec3(1.0, 0.0, 1.0));
    o.geometry.kind = core::GeometryKind::File;
    EXPECT_FALSE(core::objectBox(o, nullptr));  // not loaded: nothing to bound
    core::Mesh m;
    m.positions = {{0.5f, -2.0f, 1.0f}, {-1.0f, 3.0f, 0.0f}};
    const std::optional<core::Box> b = core::objectBox(o, &m);
    ASSERT_TRUE(b);
    EXPECT_EQ(b->lo, glm::dvec3(-1.0, -2.0, 0.0));
    EXPECT_EQ(b->hi, glm::dvec3(0.5, 3.0, 1.0));
}

TEST(SceneBounds, sceneBoundsContainEveryObject)
{
    const core::Scene s = threeObjects();
    const core::MeshList meshes = core::shareMeshes({{}, {}, core::makeSphere(12)});
    const std::optional<core::Box> all = core::sceneWorldBox(s, meshes);
    ASSERT_TRUE(all);
    const core::SceneSphere sphere = core::sceneSphere(s, meshes);
    for (size_t k = 0; k < s.objects.size(); ++k) {
        const std::optional<core::Box> b = core::objectWorldBox(s.objects[k], core::meshAt(meshes, k));
        ASSERT_TRUE(b) << k;
        EXPECT_TRUE(contains(*all, *b)) << k;
        for (int c = 0; c < 8; ++c)
            EXPECT_LE(glm::length(corner(*b, c) - sphere.centre), sphere.radius * (1.0 + 1e-12)) << k;
    }
    // The box is tight: each face touches some object.
    EXPECT_EQ(all->lo.x, core::objectWorldBox(s.objects[1], nullptr)->lo.x);  // the turned plane
    EXPECT_EQ(all->hi.y, 3.0);                                                // the model's top
}

TEST(SceneBounds, anObjectWithoutAMeshAddsNothingAndAnEmptySceneHasItsSphereAtTheTarget)
{
    const core::Scene s = threeObjects();
    const std::optional<core::Box> unloaded = core::sceneWorldBox(s, {});
    core::Scene builtins = s;
    builtins.objects.pop_back();
    EXPECT_EQ(unloaded->lo, core::sceneWorldBox(builtins, {})->lo);
    EXPECT_EQ(unloaded->hi, core::sceneWorldBox(builtins, {})->hi);

    core::Scene empty = s;
    empty.objects.clear();
    empty.camera.target = {1.0, 2.0, 3.0};
    EXPECT_FALSE(core::sceneWorldBox(empty, {}));
    const core::SceneSphere none = core::sceneSphere(empty, {});
    EXPECT_EQ(none.centre, empty.camera.target);
    EXPECT_EQ(none.radius, 1.0);
}

TEST(SceneBounds, clipPlanesEncloseTheDepthOfEveryObjectCorner)
{
    core::Scene s = threeObjects();
    s.camera.eye = {1.0, 3.0, 12.0};  // every object in front of the eye
    const core::MeshList meshes = core::shareMeshes({{}, {}, core::makeSphere(12)});
    const core::ClipPlanes planes = core::clipPlanes(s, meshes);
    const glm::dmat4 view = core::viewMatrix(s.camera);
    for (size_t k = 0; k < s.objects.size(); ++k) {
        const core::Box b = *core::objectBox(s.objects[k], core::meshAt(meshes, k));
        const glm::dmat4 mv = view * core::modelMatrix(s.objects[k].transform);
        for (int c = 0; c < 8; ++c) {
            const double depth = -(mv * glm::dvec4(corner(b, c), 1.0)).z;
            EXPECT_LT(depth, planes.zFar) << k << " " << c;
            EXPECT_GT(depth, planes.zNear) << k << " " << c;  // every object is in front here
        }
    }
    EXPECT_GE(planes.zNear, planes.zFar * 1e-4);

    // The eye among the objects: near is far · 1e-4, not at or behind the eye.
    s.camera.eye = {0.0, 0.5, 0.5};
    const core::ClipPlanes inside = core::clipPlanes(s, meshes);
    EXPECT_EQ(inside.zNear, inside.zFar * 1e-4);
}

TEST(SceneBounds, nothingInFrontOfTheEyeGivesTheDefaultPlanes)
{
    core::Scene s = threeObjects();
    s.camera.eye = {0.0, 0.0, 50.0};
    s.camera.target = {0.0, 0.0, 100.0};  // looking away from every object
    const core::ClipPlanes planes = core::clipPlanes(s, {});
    EXPECT_EQ(planes.zNear, 0.1);
    EXPECT_EQ(planes.zFar, 100.0);
}

}  // namespace
