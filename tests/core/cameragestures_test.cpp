// core/view/cameragestures.h: the viewport's orbit, pan and zoom and the Scene panel's frame
// all / frame selected, as laws of the camera they return.
#include "core/view/cameragestures.h"
#include "core/view/scenebounds.h"

#include <gtest/gtest.h>

#include <cmath>

namespace {

core::Scene twoObjects()
{
    core::Scene s = core::ballScene();
    s.objects.resize(2);
    s.objects[0].geometry.kind = core::GeometryKind::Sphere;
    s.objects[0].transform.translate = {-3.0, 0.5, 1.0};
    s.objects[1].geometry.kind = core::GeometryKind::File;
    s.objects[1].transform.translate = {4.0, -1.0, -2.0};
    s.objects[1].transform.scale = glm::dvec3(2.0);
    return s;
}

/// NDC of a world point for a camera at aspect 1 (x, y), w ≤ 0 behind the eye.
glm::dvec3 ndc(const core::Camera &c, const glm::dvec3 &p)
{
    const glm::dvec4 clip =
        core::projectionMatrix(c, 1.0, 0.01, 1000.0) * core::viewMatrix(c) * glm::dvec4(p, 1.0);
    return {clip.x / clip.w, clip.y / clip.w, clip.w};
}

TEST(CameraGestures, orbitKeepsDistanceToTargetAndNeverAlignsViewWithUp)
{
    core::Camera cam;  // eye (0, 0, 4), target 0, up +Y
    for (int i = 0; i < 50; ++i) {
        cam = core::orbitCamera(cam, 0.1, 0.2);  // keeps pitching up, past the pole if unclamped
        EXPECT_NEAR(glm::length(cam.eye - cam.target), 4.0, 1e-9);
        const double cosUp = glm::dot(glm::normalize(cam.eye - cam.target), glm::normalize(cam.up));
        EXPECT_LT(cosUp, std::cos(glm::radians(0.99)));
    }
    EXPECT_EQ(cam.target, core::Vec3(0.0));
}

TEST(CameraGestures, yawAloneTurnsAboutUpAndKeepsTheEyeHeight)
{
    core::Camera cam;
    cam.eye = {1.0, 2.0, 3.0};
    const core::Camera turned = core::orbitCamera(cam, glm::radians(90.0), 0.0);
    EXPECT_NEAR(turned.eye.y, 2.0, 1e-12);
    // A quarter turn about +Y maps (x, z) = (1, 3) to (3, −1).
    EXPECT_NEAR(turned.eye.x, 3.0, 1e-12);
    EXPECT_NEAR(turned.eye.z, -1.0, 1e-12);
}

TEST(CameraGestures, zoomScalesTheEyeDistanceAndInverseZoomRestoresIt)
{
    core::Camera cam;
    const core::Camera in = core::zoomCamera(cam, 0.5);
    EXPECT_NEAR(glm::length(in.eye - in.target), 2.0, 1e-12);
    const core::Camera back = core::zoomCamera(in, 2.0);
    EXPECT_NEAR(back.eye.z, 4.0, 1e-12);
    EXPECT_GE(glm::length(core::zoomCamera(cam, 1e-9).eye - cam.target), 1e-3);  // never onto the target
    EXPECT_EQ(core::zoomCamera(cam, 0.0).eye, cam.eye);                          // no factor: no move
}

TEST(CameraGestures, panMovesEyeAndTargetTogetherWithinTheViewPlane)
{
    core::Camera cam;
    cam.eye = {2.0, 1.0, 3.0};
    cam.target = {0.0, 0.5, 0.0};
    const core::Camera moved = core::panCamera(cam, 0.3, -0.4);
    const glm::dvec3 shift = moved.eye - cam.eye;
    EXPECT_NEAR(glm::length(moved.target - cam.target - shift), 0.0, 1e-12);         // both by the same shift
    EXPECT_NEAR(glm::length(shift), 0.5, 1e-12);                                     // √(0.3² + 0.4²)
    EXPECT_NEAR(glm::dot(shift, glm::normalize(cam.target - cam.eye)), 0.0, 1e-12);  // not along the view
    // The target stays at the centre of the view.
    const glm::dvec3 centre = ndc(moved, moved.target);
    EXPECT_NEAR(centre.x, 0.0, 1e-12);
    EXPECT_NEAR(centre.y, 0.0, 1e-12);
}

TEST(CameraGestures, worldPerPixelTimesTheViewHeightSpansTheFrustumAtThatDepth)
{
    core::Camera cam;  // 4 from the target, 45°
    const double spanned = core::worldPerPixel(cam, cam.target, 600, 600.0);
    EXPECT_NEAR(spanned, 2.0 * 4.0 * std::tan(glm::radians(22.5)), 1e-12);
    // Twice as deep: twice as much world per pixel.
    EXPECT_NEAR(core::worldPerPixel(cam, {0.0, 0.0, -4.0}, 600, 1.0), 2.0 * spanned / 600.0, 1e-12);
}

TEST(CameraGestures, frameAllPutsEveryObjectInsideTheViewAndKeepsItsDirection)
{
    const core::Scene s = twoObjects();
    const core::MeshList meshes = core::shareMeshes({{}, core::makeCube()});
    const core::Camera c = core::frameObjects(s, meshes);
    const glm::dvec3 before = glm::normalize(s.camera.eye - s.camera.target);
    EXPECT_NEAR(glm::length(glm::normalize(c.eye - c.target) - before), 0.0, 1e-12);
    for (size_t k = 0; k < s.objects.size(); ++k) {
        const std::optional<core::Box> b = core::objectWorldBox(s.objects[k], core::meshAt(meshes, k));
        ASSERT_TRUE(b);
        for (int corner = 0; corner < 8; ++corner) {
            const glm::dvec3 p((corner & 1) ? b->hi.x : b->lo.x, (corner & 2) ? b->hi.y : b->lo.y,
                               (corner & 4) ? b->hi.z : b->lo.z);
            const glm::dvec3 q = ndc(c, p);
            EXPECT_GT(q.z, 0.0);
            EXPECT_LE(std::abs(q.x), 1.0) << k << " " << corner;
            EXPECT_LE(std::abs(q.y), 1.0) << k << " " << corner;
        }
    }
}

TEST(CameraGestures, frameAllOfNothingKeepsTheCameraAndFrameSelectedLooksAtThatObject)
{
    core::Scene empty = core::ballScene();
    empty.objects.clear();
    EXPECT_EQ(core::frameObjects(empty, {}), empty.camera);
    // A File object without a mesh has nothing to frame either.
    core::Scene unloaded = twoObjects();
    unloaded.objects.erase(unloaded.objects.begin());
    EXPECT_EQ(core::frameObjects(unloaded, {}), unloaded.camera);

    const core::Scene s = twoObjects();
    const core::Camera sphere = core::frameObject(s, {}, 0);
    EXPECT_NEAR(glm::length(sphere.target - s.objects[0].transform.translate), 0.0, 1e-12);
    // Out of range: every object, as frame all.
    EXPECT_EQ(core::frameObject(s, {}, 7), core::frameObjects(s, {}));
}

}  // namespace
