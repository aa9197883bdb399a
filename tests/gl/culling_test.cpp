// Back-face culling changes no pixel: closed meshes, open meshes whose holes the second pass
// draws through (ui::GlRenderer::drawObjects), and real models no one here wrote, each drawn
// with RenderOptions::cullHidden on and off and compared pixel for pixel. Needs an OpenGL 3.3
// context: run under Xvfb (`xvfb-run -a ctest -L gl`).
#include "core/io/modelimport.h"
#include "core/model/mesh.h"
#include "core/view/meshculling.h"
#include "support/gltestsupport.h"
#include "ui/gl/glrenderer.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

namespace {

using gltest::makeLight;

/// The builtin cube without its top face (+y): a cup, open at the top.
core::Mesh cup()
{
    core::Mesh m = core::makeCube();
    std::vector<std::uint32_t> kept;
    for (size_t t = 0; t < m.triangleCount(); ++t) {
        bool top = true;
        for (int k = 0; k < 3; ++k)
            top = top && m.positions[m.indices[t * 3 + size_t(k)]].y > 0.99f;
        if (!top)
            kept.insert(kept.end(), m.indices.begin() + std::ptrdiff_t(t * 3),
                        m.indices.begin() + std::ptrdiff_t(t * 3 + 3));
    }
    m.indices = kept;
    return m;
}

core::Scene oneFileObject(const core::Vec3 &eye)
{
    core::Scene s;
    s.camera.eye = eye;
    s.camera.target = {0.0, 0.0, 0.0};
    s.camera.fovYDeg = 40.0;
    s.background = {0.05, 0.05, 0.08};
    s.lights = {makeLight(core::LightType::Ambient, {0.2, 0.2, 0.2}),
                makeLight(core::LightType::Point, {0.9, 0.9, 0.9})};
    s.lights[1].position = {1.5, 4.0, 2.5};
    core::Object o;
    o.geometry.kind = core::GeometryKind::File;
    o.material.ka = {0.3, 0.3, 0.3};
    o.material.kd = {0.2, 0.5, 0.8};
    o.material.ks = {0.8, 0.8, 0.8};
    o.material.shininess = 30.0;
    s.objects = {o};
    return s;
}

/// oneFileObject with `model` centred at the origin and scaled into the unit ball.
core::Scene unitModelScene(const core::ImportedModel &model)
{
    const glm::dvec3 centre = 0.5 * (model.boundsMin + model.boundsMax);
    const double radius = 0.5 * glm::length(model.boundsMax - model.boundsMin);
    core::Scene scene = oneFileObject({0.0, 0.0, 0.0});
    scene.objects[0].transform.translate = {-centre.x / radius, -centre.y / radius, -centre.z / radius};
    scene.objects[0].transform.scale = {1.0 / radius, 1.0 / radius, 1.0 / radius};
    return scene;
}

class CullingTest : public gltest::RendererTest
{
protected:
    core::Image render(const core::Scene &scene, bool cull, int w = 96, int h = 72,
                       ui::ViewLayout layout = ui::ViewLayout::Single)
    {
        ui::RenderOptions options;
        options.cullHidden = cull;
        options.layout = layout;
        options.compareObject = 0;
        options.compareMaterial = scene.objects.empty() ? core::Material {} : scene.objects[0].material;
        options.compareMaterial.kd = {0.8, 0.3, 0.1};
        core::Image image = m_renderer.renderToImage(scene, w, h, 1, options);
        EXPECT_FALSE(image.empty()) << m_renderer.lastError().toStdString();
        return image;
    }

    /// Pixels whose RGBA differ at all between the two images.
    static int differingPixels(const core::Image &a, const core::Image &b) { return compare(a, b).differing; }

    struct Comparison
    {
        int differing = 0;        ///< pixels with any channel different
        int coverageDiffers = 0;  ///< pixels covered in one image and not in the other
    };
    static Comparison compare(const core::Image &a, const core::Image &b)
    {
        Comparison r;
        if (a.width != b.width || a.height != b.height)
            return {-1, -1};  // fails every check
        for (int y = 0; y < a.height; ++y)
            for (int x = 0; x < a.width; ++x) {
                bool differs = false;
                for (int c = 0; c < 4; ++c)
                    differs = differs || a.pixel(x, y)[c] != b.pixel(x, y)[c];
                r.differing += differs ? 1 : 0;
                r.coverageDiffers += a.pixel(x, y)[3] != b.pixel(x, y)[3] ? 1 : 0;
            }
        return r;
    }
};

TEST_F(CullingTest, aCupSeenIntoThroughItsMouthIsTheSameImageCulledAndUnculled)
{
    m_renderer.setObjectMeshes({cup()});
    const core::Scene scene = oneFileObject({0.8, 4.0, 2.0});
    const core::Image unculled = render(scene, false);
    EXPECT_EQ(m_renderer.lastCulledDraws(), 0);
    const core::Image culled = render(scene, true);
    EXPECT_EQ(m_renderer.lastCulledDraws(), 1);
    EXPECT_EQ(m_renderer.lastHoleDraws(), 1);  // the inside is seen through the mouth
    EXPECT_EQ(differingPixels(culled, unculled), 0);

    // The centre ray passes the mouth and meets the floor from inside, a back face: covered,
    // so the hole pass drew it (culling alone would show the background there).
    EXPECT_EQ(culled.pixel(48, 36)[3], 1.0f);
}

TEST_F(CullingTest, aCupWhoseMouthFacesAwayNeedsNoHolePass)
{
    m_renderer.setObjectMeshes({cup()});
    const core::Scene scene = oneFileObject({0.8, -4.0, 2.0});
    const core::Image unculled = render(scene, false);
    const core::Image culled = render(scene, true);
    EXPECT_EQ(m_renderer.lastCulledDraws(), 1);
    EXPECT_EQ(m_renderer.lastHoleDraws(), 0);
    EXPECT_EQ(differingPixels(culled, unculled), 0);
}

TEST_F(CullingTest, aCupSeenEdgeOnFromTheSideIsTheSameImageCulledAndUnculled)
{
    m_renderer.setObjectMeshes({cup()});
    for (double y : {0.9, 1.0, 1.1, 1.4}) {
        const core::Scene scene = oneFileObject({0.5, y, 4.5});
        const core::Image unculled = render(scene, false);
        const core::Image culled = render(scene, true);
        EXPECT_EQ(differingPixels(culled, unculled), 0) << "eye height " << y;
    }
}

TEST_F(CullingTest, theCompareSplitKeepsEachHalfsHolePassInsideItsHalf)
{
    m_renderer.setObjectMeshes({cup()});
    const core::Scene scene = oneFileObject({0.3, 4.0, 1.5});
    const core::Image unculled = render(scene, false, 96, 72, ui::ViewLayout::Compare);
    const core::Image culled = render(scene, true, 96, 72, ui::ViewLayout::Compare);
    EXPECT_EQ(m_renderer.lastHoleDraws(), 2);  // once per half
    EXPECT_EQ(differingPixels(culled, unculled), 0);
}

TEST_F(CullingTest, aMirroredCupIsStillTheSameImageCulledAndUnculled)
{
    m_renderer.setObjectMeshes({cup()});
    core::Scene scene = oneFileObject({0.8, 4.0, 2.0});
    scene.objects[0].transform.scale = {-1.0, 1.0, 1.0};
    const core::Image unculled = render(scene, false);
    const core::Image culled = render(scene, true);
    EXPECT_EQ(m_renderer.lastHoleDraws(), 1);
    EXPECT_EQ(differingPixels(culled, unculled), 0);
}

TEST_F(CullingTest, aPlaneHasNoOutsideAndIsNeverCulled)
{
    m_renderer.setObjectMeshes({core::makePlane()});
    for (double y : {2.0, -2.0}) {
        const core::Scene scene = oneFileObject({0.3, y, 2.0});
        const core::Image unculled = render(scene, false);
        const core::Image culled = render(scene, true);
        EXPECT_EQ(m_renderer.lastCulledDraws(), 0);
        EXPECT_EQ(differingPixels(culled, unculled), 0);
    }
}

// Models from Debian's glmark2-data, turned all the way round and seen from above, level and
// below: culling changes no pixel's coverage. The cat is open (five holes: its eyes and its
// flat underside), so it needs the hole pass wherever its eyes face the camera. Where two
// triangles meet at a silhouette edge at the same depth, which one a pixel shows depends on
// the drawing order (the one-pass image itself changes with it); where the two have different
// vertex normals (the 3DS loader splits them by smoothing group) the colour differs, by at
// most 2.3/255 here. That happens in single edge pixels: up to 3 of the 10 800 are allowed.
TEST_F(CullingTest, realModelsFromEveryAngleCoverTheSamePixelsCulledAndUnculled)
{
    const std::string dir = "/usr/share/glmark2/models/";
    ASSERT_TRUE(std::filesystem::exists(dir + "cat.3ds")) << "glmark2-data is needed";
    struct Expect
    {
        const char *name;
        bool cullable;
    };
    // The horse has 26 edges that two of its triangles traverse the same way (its orientation
    // is not consistent), so it is drawn in one pass, every face.
    const Expect models[] = {
        {"cat.3ds", true}, {"horse.3ds", false}, {"asteroid-low.3ds", true}, {"cube.3ds", true}};
    int catHoleDraws = 0;
    for (const Expect &m : models) {
        auto imported = core::importModel(dir + m.name);
        ASSERT_TRUE(imported) << m.name << ": " << imported.error().message();
        const core::ImportedModel &model = imported.value();
        m_renderer.setObjectMeshes(std::vector<core::Mesh> {model.mesh});
        core::Scene scene = unitModelScene(model);
        for (int turn = 0; turn < 12; ++turn) {
            for (double elevation : {-0.6, 0.0, 0.7}) {
                const double a = turn * M_PI / 6.0;
                scene.camera.eye = {3.2 * std::sin(a), 3.2 * elevation, 3.2 * std::cos(a)};
                const core::Image unculled = render(scene, false, 120, 90);
                const core::Image culled = render(scene, true, 120, 90);
                EXPECT_EQ(m_renderer.lastCulledDraws(), m.cullable ? 1 : 0) << m.name;
                if (std::string(m.name) == "cat.3ds")
                    catHoleDraws += m_renderer.lastHoleDraws();
                const Comparison c = compare(culled, unculled);
                const std::string where = std::string(m.name) + " turn " + std::to_string(turn) +
                                          " elevation " + std::to_string(elevation);
                EXPECT_EQ(c.coverageDiffers, 0) << where;
                EXPECT_LE(c.differing, 3) << where;
            }
        }
    }
    EXPECT_GT(catHoleDraws, 0);
}

// RenderOptions::skipFacingAway: the runs of a mesh's triangles that face the eye only the
// culled way (core::runFacing) are not drawn at all, in the first pass and in the hole pass,
// and of the others only the triangles that may show the winding the pass keeps (in the hole
// pass, also within the hole window) are submitted. GL would have culled (or scissored away)
// every triangle left out, so the picture is the same byte for byte: the cat, the asteroid and
// a finely tessellated ball from 18 views each, a mirrored ball, and the cat seen through its
// holes; and runs and triangles are left out, or the test would not test anything.
TEST_F(CullingTest, runsAndTrianglesThatFaceTheEyeOnlyTheCulledWayAreNotSubmittedAndNoPixelChanges)
{
    long long allTriangles = 0, keptTriangles = 0;  // submitted, over the views of one model
    const auto expectSame = [&](const core::Scene &scene, int w, int h, const std::string &where) {
        ui::RenderOptions all, skipping;
        all.skipFacingAway = false;
        const core::Image a = m_renderer.renderToImage(scene, w, h, 1, all);
        EXPECT_EQ(m_renderer.lastSkippedRuns(), 0) << where;
        const long long submittedAll = m_renderer.lastSubmittedTriangles();
        const core::Image b = m_renderer.renderToImage(scene, w, h, 1, skipping);
        EXPECT_FALSE(a.empty()) << where;
        EXPECT_EQ(compare(a, b).differing, 0) << where;
        // Only the triangles that may show the winding a pass keeps are submitted at all.
        EXPECT_LT(m_renderer.lastSubmittedTriangles(), submittedAll) << where;
        allTriangles += submittedAll;
        keptTriangles += m_renderer.lastSubmittedTriangles();
        return m_renderer.lastSkippedRuns();
    };
    const std::string dir = "/usr/share/glmark2/models/";
    ASSERT_TRUE(std::filesystem::exists(dir + "cat.3ds")) << "glmark2-data is needed";
    for (const char *name : {"cat.3ds", "asteroid-low.3ds"}) {
        auto imported = core::importModel(dir + name);
        ASSERT_TRUE(imported) << name << ": " << imported.error().message();
        m_renderer.setObjectMeshes(std::vector<core::Mesh> {imported.value().mesh});
        core::Scene scene = unitModelScene(imported.value());
        int skipped = 0, holeDraws = 0;
        allTriangles = keptTriangles = 0;
        for (int turn = 0; turn < 6; ++turn)
            for (double elevation : {-0.6, 0.0, 0.7}) {
                const double a = turn * M_PI / 3.0;
                scene.camera.eye = {3.2 * std::sin(a), 3.2 * elevation, 3.2 * std::cos(a)};
                skipped += expectSame(scene, 120, 90,
                                      std::string(name) + " turn " + std::to_string(turn) + " elevation " +
                                          std::to_string(elevation));
                holeDraws += m_renderer.lastHoleDraws();
            }
        EXPECT_GT(skipped, 18) << name;
        // About half of a closed surface faces the eye: well under the whole mesh per view.
        EXPECT_LT(keptTriangles, allTriangles * 3 / 4) << name;
        if (std::string(name) == "cat.3ds") {
            EXPECT_GT(holeDraws, 0) << "the cat is seen through its holes";
        }
    }

    core::Scene ball = oneFileObject({1.5, 2.0, 4.0});
    ball.objects[0].geometry.kind = core::GeometryKind::Sphere;
    ball.objects[0].geometry.segments = 96;
    EXPECT_GT(expectSame(ball, 96, 72, "ball"), 0);
    ball.objects[0].transform.scale = {-1.0, 1.0, 1.0};
    EXPECT_GT(expectSame(ball, 96, 72, "mirrored ball"), 0);
}

// SIDE_BY_WINDING (RenderOptions::sideByWinding): where the vertex normals of a mesh lie on one
// side of its triangles but a few (core::normalSide), the side the eye sees comes from gl_FrontFacing
// with that side made the front face, not from the plane of the triangle by derivatives. Both
// name the same side of every triangle, so the picture is the same: builtins, a cup seen into
// (the hole pass), mirrored, a plane from below and real models all the way round. Where the two
// could differ is a triangle seen exactly edge-on (its plane through the eye), which covers no
// pixel centre; up to 2 of 10 800 pixels are allowed for such slivers.
TEST_F(CullingTest, theSideTheEyeSeesByWindingIsTheSideByThePlaneOfTheTriangle)
{
    const auto expectSame = [this](const core::Scene &scene, bool windingExpected, int w, int h,
                                   int allowed, const std::string &where) {
        ui::RenderOptions byPlane, byWinding;
        byPlane.sideByWinding = false;
        const core::Image a = m_renderer.renderToImage(scene, w, h, 1, byPlane);
        EXPECT_EQ(m_renderer.lastWindingDraws(), 0) << where;
        const core::Image b = m_renderer.renderToImage(scene, w, h, 1, byWinding);
        EXPECT_EQ(m_renderer.lastWindingDraws() > 0, windingExpected) << where;
        const Comparison c = compare(a, b);
        EXPECT_EQ(c.coverageDiffers, 0) << where;
        EXPECT_LE(c.differing, allowed) << where;
    };
    m_renderer.setObjectMeshes({cup()});
    core::Scene cupScene = oneFileObject({0.8, 4.0, 2.0});
    expectSame(cupScene, true, 96, 72, 0, "cup seen into");
    EXPECT_EQ(m_renderer.lastHoleDraws(), 1);
    cupScene.objects[0].transform.scale = {-1.0, 1.0, 1.0};
    expectSame(cupScene, true, 96, 72, 0, "mirrored cup");
    cupScene.camera.eye = {0.8, -4.0, 2.0};
    expectSame(cupScene, true, 96, 72, 0, "mirrored cup from below");

    m_renderer.setObjectMeshes({core::makePlane()});
    for (double y : {2.0, -2.0})
        expectSame(oneFileObject({0.3, y, 2.0}), true, 96, 72, 0, "plane, eye at y " + std::to_string(y));

    core::Scene builtins = oneFileObject({1.5, 2.0, 4.0});
    builtins.objects[0].geometry.kind = core::GeometryKind::Sphere;
    core::Object cube = builtins.objects[0];
    cube.geometry.kind = core::GeometryKind::Cube;
    cube.transform.translate = {1.6, 0.0, -0.5};
    cube.transform.rotateDeg = {20.0, 35.0, 0.0};
    cube.transform.scale = {0.6, -0.5, 0.7};  // mirrored
    builtins.objects.push_back(cube);
    expectSame(builtins, true, 96, 72, 0, "sphere and mirrored cube");

    // A turned winding on a mesh whose normals still point out: the normals' side is clockwise.
    core::Mesh inward = cup();
    for (size_t k = 0; k + 2 < inward.indices.size(); k += 3)
        std::swap(inward.indices[k + 1], inward.indices[k + 2]);
    ASSERT_EQ(core::normalSide(inward).side, -1);
    m_renderer.setObjectMeshes({inward});
    expectSame(oneFileObject({0.8, 4.0, 2.0}), true, 96, 72, 0, "cup wound clockwise");

    // A few triangles off the normals' side (turned here) are drawn apart, by the plane,
    // every face: a closed sphere (culled, no holes) and an open one (the hole pass).
    for (const bool open : {false, true}) {
        core::Mesh sphere = open ? cup() : core::makeSphere(48);
        if (!open)
            for (size_t t : {7u, 300u, 1201u})
                std::swap(sphere.indices[3 * t + 1], sphere.indices[3 * t + 2]);
        else
            std::swap(sphere.indices[1], sphere.indices[2]);
        const core::NormalSide side = core::normalSide(sphere);
        ASSERT_EQ(side.side, open ? 0 : 1);  // the cup has 10 triangles: none may be off
        m_renderer.setObjectMeshes({sphere});
        expectSame(oneFileObject({0.8, 2.5, 2.0}), !open, 96, 72, 0,
                   open ? "cup with a turned triangle" : "sphere with three turned triangles");
    }

    const std::string dir = "/usr/share/glmark2/models/";
    ASSERT_TRUE(std::filesystem::exists(dir + "cat.3ds")) << "glmark2-data is needed";
    for (const char *name : {"cat.3ds", "asteroid-low.3ds"}) {
        auto imported = core::importModel(dir + name);
        ASSERT_TRUE(imported) << name << ": " << imported.error().message();
        const core::ImportedModel &model = imported.value();
        const core::NormalSide normals = core::normalSide(model.mesh);
        const int side = normals.side;
        std::printf("%s: normal side %d, %zu triangles off it\n", name, side, normals.others.size());
        m_renderer.setObjectMeshes(std::vector<core::Mesh> {model.mesh});
        core::Scene scene = unitModelScene(model);
        for (int turn = 0; turn < 12; turn += 2)
            for (double elevation : {-0.6, 0.0, 0.7}) {
                const double a = turn * M_PI / 6.0;
                scene.camera.eye = {3.2 * std::sin(a), 3.2 * elevation, 3.2 * std::cos(a)};
                expectSame(scene, side != 0, 120, 90, 2,
                           std::string(name) + " turn " + std::to_string(turn) + " elevation " +
                               std::to_string(elevation));
            }
    }
}

}  // namespace

int main(int argc, char **argv)
{
    return gltest::runGlTests(argc, argv, gltest::AppKind::Gui, true, "culling_test");
}
