// Shadow maps in the GL renderer (CONTRACT §4, docs/shadows.md "The GL side") against the
// exact CPU renderer and against their own laws: hard shadows with PCF from orthographic,
// perspective and cube maps; finite lights accumulated over points of the light (export) or
// filtered by PCSS (dragging); no acne down to grazing light; the contact shadow under a
// sphere resting on the floor; maps cached across camera orbits; no shadow code when nothing
// can shadow. Needs an OpenGL 3.3 context (Xvfb).
#include "core/cpu/cpurenderer.h"
#include "core/model/mesh.h"
#include "core/model/names.h"
#include "support/gltestsupport.h"
#include "ui/gl/glrenderer.h"
#include "core/view/shadowplan.h"
#include "ui/widgets/probe.h"

#include <QOpenGLContext>
#include <QOpenGLFramebufferObject>
#include <QOpenGLFunctions>

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

namespace {

using gltest::makeLight;

constexpr int kW = 200, kH = 150;

/// A unit sphere resting on a 4 × 4 floor (touching it at the origin), one ambient light and
/// one shadowed light of `type` above and to the side.
core::Scene sphereOnFloor(core::LightType type)
{
    core::Scene s;
    s.camera.eye = {0.0, 4.0, 6.5};
    s.camera.target = {0.0, 0.4, 0.0};
    s.camera.fovYDeg = 45.0;
    core::Light ambient = makeLight(core::LightType::Ambient, {0.15, 0.15, 0.15});
    core::Light light = makeLight(type, {0.9, 0.9, 0.9});
    light.position = {1.2, 5.0, 0.8};
    light.direction =
        type == core::LightType::Spot ? glm::dvec3(-1.2, -5.0, -0.8) : glm::dvec3(-0.4, -1.0, -0.3);
    if (type == core::LightType::Spot)
        light.cutoffDeg = 45.0;
    light.shadows = true;
    s.lights = {ambient, light};
    core::Object ball;
    ball.name = "ball";
    ball.transform.translate = {0.0, 1.0, 0.0};
    ball.material.kd = {0.7, 0.3, 0.3};
    ball.material.ks = {0.3, 0.3, 0.3};
    ball.material.shininess = 20.0;
    core::Object floor;
    floor.name = "floor";
    floor.geometry.kind = core::GeometryKind::Plane;
    floor.transform.scale = {4.0, 1.0, 4.0};
    floor.material.kd = {0.6, 0.6, 0.6};
    floor.material.ks = {0.0, 0.0, 0.0};
    s.objects = {ball, floor};
    return s;
}

struct Agreement
{
    double fractionWithin = 0.0;
    double maxDiff = 0.0;
};

/// Per pixel the largest |a − b| over r, g, b; the fraction within `tolerance`.
Agreement compare(const core::Image &a, const core::Image &b, double tolerance)
{
    Agreement r;
    size_t within = 0;
    const size_t n = size_t(a.width) * size_t(a.height);
    for (size_t p = 0; p < n; ++p) {
        double d = 0.0;
        for (int c = 0; c < 3; ++c)
            d = std::max(d, double(std::abs(a.rgba[p * 4 + size_t(c)] - b.rgba[p * 4 + size_t(c)])));
        r.maxDiff = std::max(r.maxDiff, d);
        within += d <= tolerance ? 1 : 0;
    }
    r.fractionWithin = double(within) / double(n);
    return r;
}

/// Fraction of pixels whose r, g or b differ by more than `threshold`.
double fractionDiffering(const core::Image &a, const core::Image &b, double threshold)
{
    return 1.0 - compare(a, b, threshold).fractionWithin;
}

core::Image cpuImage(const core::Scene &scene, const core::MeshList *meshes = nullptr)
{
    core::CpuRenderOptions o;
    o.width = kW;
    o.height = kH;
    o.meshes = meshes;
    return core::renderCpu(scene, o);
}

core::Scene withoutShadows(core::Scene s)
{
    for (core::Light &l : s.lights)
        l.shadows = false;
    return s;
}

class ShadowsGlTest : public gltest::RendererTest
{
protected:
    core::Image gl(const core::Scene &scene, ui::RenderOptions options = {})
    {
        core::Image image = m_renderer.renderToImage(scene, kW, kH, 1, options);
        EXPECT_FALSE(image.empty()) << m_renderer.lastError().toStdString();
        return image;
    }

    /// GL against the CPU, printed, with the law that the shadow is in the picture at all.
    Agreement expectAgreement(const core::Scene &scene, const char *what, double fraction,
                              const core::MeshList *meshes = nullptr, ui::RenderOptions options = {})
    {
        const core::Image g = gl(scene, options);
        const core::Image c = cpuImage(scene, meshes);
        const core::Image unshadowed = cpuImage(withoutShadows(scene), meshes);
        const double shadowed = fractionDiffering(c, unshadowed, 10.0 / 255.0);
        const Agreement a = compare(g, c, 4.0 / 255.0);
        std::printf("%s: %.2f %% of pixels within 4/255 of the CPU (max %.1f/255); the shadow changes "
                    "%.1f %% of the picture\n",
                    what, 100.0 * a.fractionWithin, 255.0 * a.maxDiff, 100.0 * shadowed);
        EXPECT_GT(shadowed, 0.01) << what << ": no shadow in the picture, the comparison says nothing";
        EXPECT_GE(a.fractionWithin, fraction) << what;
        return a;
    }
};

TEST_F(ShadowsGlTest, hardShadowsOfPointSpotAndDirectionalLightsMatchTheCpuOn98PercentOfPixels)
{
    for (core::LightType type :
         {core::LightType::Point, core::LightType::Spot, core::LightType::Directional}) {
        const core::Scene s = sphereOnFloor(type);
        const std::string what = std::string("hard ") + std::string(core::lightTypeInfo(type).name);
        expectAgreement(s, what.c_str(), 0.98);
        const core::ShadowMapKind kind = m_renderer.lastShadowPlans()[1].kind;
        EXPECT_EQ(kind, type == core::LightType::Directional ? core::ShadowMapKind::Ortho
                                                             : core::ShadowMapKind::Perspective)
            << what;
    }
}

TEST_F(ShadowsGlTest, aPointLightAmongItsCastersUsesACubeMapAndMatchesTheCpu)
{
    core::Scene s = sphereOnFloor(core::LightType::Point);
    // The light low between two balls: they lie on opposite sides, no one cone holds both.
    s.lights[1].position = {0.0, 1.0, 0.0};
    s.objects[0].transform.translate = {-1.6, 0.6, 0.0};
    s.objects[0].transform.scale = glm::dvec3(0.6);
    core::Object other = s.objects[0];
    other.transform.translate = {1.6, 0.6, 0.0};
    s.objects.push_back(other);
    expectAgreement(s, "hard point, cube map", 0.98);
    EXPECT_EQ(m_renderer.lastShadowPlans()[1].kind, core::ShadowMapKind::Cube);
    EXPECT_EQ(m_renderer.lastShadowPlans()[1].layers.size(), 6u);
}

TEST_F(ShadowsGlTest, noAcneOnBuiltinsOrMeshesDownToGrazingLight)
{
    // A sun ever lower over the floor, the ball and a mesh ball (the mesh path: its own
    // texels are compared with the slope-scaled bias). Acne would darken lit pixels.
    const core::Mesh ballMesh = core::makeBuiltin(core::Geometry {});
    for (double elevationDeg : {30.0, 10.0, 3.0, 1.0}) {
        core::Scene s = sphereOnFloor(core::LightType::Directional);
        const double e = glm::radians(elevationDeg);
        s.lights[1].direction = {-std::cos(e), -std::sin(e), -0.3 * std::cos(e)};
        core::Object meshBall = s.objects[0];
        meshBall.geometry.kind = core::GeometryKind::File;
        meshBall.geometry.file = "ball.obj";
        meshBall.transform.translate = {1.5, 0.5, 1.5};
        meshBall.transform.scale = glm::dvec3(0.5);
        s.objects.push_back(meshBall);
        const core::MeshList meshes = core::shareMeshes({{}, {}, ballMesh});
        m_renderer.setObjectMeshes(meshes);
        const core::Image g = gl(s);
        ASSERT_TRUE(m_renderer.lastSceneKey().shadows);
        const core::Image c = cpuImage(s, &meshes);
        const core::Image unshadowed = cpuImage(withoutShadows(s), &meshes);
        // Lit in the exact renderer (its V = 1 there) but darker in GL by more than 4/255.
        size_t lit = 0, acne = 0;
        for (size_t p = 0; p < size_t(kW) * size_t(kH); ++p) {
            bool isLit = true, darker = false;
            for (int k = 0; k < 3; ++k) {
                const size_t i = p * 4 + size_t(k);
                isLit = isLit && c.rgba[i] == unshadowed.rgba[i];
                darker = darker || g.rgba[i] < c.rgba[i] - 4.0f / 255.0f;
            }
            lit += isLit && c.rgba[p * 4 + 3] > 0.5f ? 1 : 0;
            acne += isLit && c.rgba[p * 4 + 3] > 0.5f && darker ? 1 : 0;
        }
        std::printf("sun at %.0f deg: %zu of %zu lit pixels darker in GL by > 4/255\n", elevationDeg, acne,
                    lit);
        EXPECT_GT(lit, size_t(kW) * size_t(kH) / 4);
        // The shadow's edge is a few pixels PCF-soft; acne would cover whole faces.
        EXPECT_LE(double(acne), 0.01 * double(lit)) << "sun at " << elevationDeg << " deg";
    }
}

TEST_F(ShadowsGlTest, aSphereRestingOnTheFloorKeepsItsContactShadowWithoutLeak)
{
    // Seen from low at the side, so that the floor under the ball, up to the contact point,
    // is in the picture; the light straight above puts that floor in the umbra.
    core::Scene s = sphereOnFloor(core::LightType::Point);
    s.lights[1].position = {0.0, 6.0, 0.0};
    s.camera.eye = {3.0, 0.35, 3.0};
    s.camera.target = {0.0, 0.25, 0.0};
    s.camera.fovYDeg = 30.0;
    const core::Image g = gl(s);
    const core::Image c = cpuImage(s);
    const core::Image unshadowed = cpuImage(withoutShadows(s));
    size_t umbra = 0, leaks = 0;
    for (size_t p = 0; p < size_t(kW) * size_t(kH); ++p) {
        // The floor's umbra: where the light would add much but the exact V is 0 (the floor
        // is grey; its ambient-only value is 0.15 · 0.1).
        const size_t i = p * 4;
        const bool inUmbra =
            std::abs(c.rgba[i] - 0.015f) < 0.5f / 255.0f && unshadowed.rgba[i] > c.rgba[i] + 0.1f;
        umbra += inUmbra ? 1 : 0;
        const bool leak = inUmbra && g.rgba[i] > c.rgba[i] + 4.0f / 255.0f;
        leaks += leak ? 1 : 0;
        if (leak && leaks < 20)
            std::printf("  leak at (%zu, %zu): GL %.4f CPU %.4f\n", p % kW, p / kW, g.rgba[i], c.rgba[i]);
    }
    std::printf("contact: %zu umbra pixels of the floor, %zu of them lit in GL\n", umbra, leaks);
    EXPECT_GT(umbra, size_t(500)) << "the floor under the ball must be in the picture";
    EXPECT_LE(double(leaks), 0.01 * double(umbra));
}

TEST_F(ShadowsGlTest, mapsAreRenderedOnceAndNotAgainWhenTheCameraOrbits)
{
    core::Scene s = sphereOnFloor(core::LightType::Point);
    ASSERT_FALSE(gl(s).empty());
    const long long first = m_renderer.counters().shadowMapRenders;
    EXPECT_EQ(first, 1) << "one perspective map";
    for (double angle : {10.0, 20.0, 30.0}) {
        const double a = glm::radians(angle);
        s.camera.eye = {6.5 * std::sin(a), 4.0, 6.5 * std::cos(a)};
        ASSERT_FALSE(gl(s).empty());
    }
    s.objects[0].material.kd = {0.1, 0.8, 0.1};  // a material is no caster change
    s.lights[1].intensity = {0.5, 0.5, 0.5};     // nor is the light's intensity
    ASSERT_FALSE(gl(s).empty());
    EXPECT_EQ(m_renderer.counters().shadowMapRenders, first) << "orbit and colour edits reuse the map";
    s.objects[0].transform.translate.x += 0.2;
    ASSERT_FALSE(gl(s).empty());
    EXPECT_EQ(m_renderer.counters().shadowMapRenders, first + 1) << "a moved caster draws it again";
    s.lights[1].position.y += 0.5;
    ASSERT_FALSE(gl(s).empty());
    EXPECT_EQ(m_renderer.counters().shadowMapRenders, first + 2) << "a moved light draws it again";
}

TEST_F(ShadowsGlTest, theProgramHasNoShadowCodeWhenNothingCanShadowAVisibleReceiver)
{
    core::Scene s = sphereOnFloor(core::LightType::Point);
    ASSERT_FALSE(gl(s).empty());
    EXPECT_TRUE(m_renderer.lastSceneKey().shadows);
    EXPECT_TRUE(
        ui::GlRenderer::shaderSource(m_renderer.lastSceneKey(), true).contains("#define HAS_SHADOWS 1"));
    // The ball alone (convex, hard light): nothing to shadow.
    core::Scene lone = s;
    lone.objects.pop_back();
    ASSERT_FALSE(gl(lone).empty());
    EXPECT_FALSE(m_renderer.lastSceneKey().shadows);
    EXPECT_FALSE(
        ui::GlRenderer::shaderSource(m_renderer.lastSceneKey(), true).contains("#define HAS_SHADOWS"));
    EXPECT_EQ(m_renderer.lastShadowPlans()[1].kind, core::ShadowMapKind::None);
    // The floor turned away out of view behind the camera, the ball beside: the ball could
    // shadow only the floor, which is not in view.
    core::Scene away = s;
    away.camera.eye = {0.0, 1.0, 30.0};
    away.camera.target = {0.0, 1.0, 60.0};
    ASSERT_FALSE(gl(away).empty());
    EXPECT_FALSE(m_renderer.lastSceneKey().shadows);
    // And the unshadowed picture is the picture without the shadows flag, bit for bit.
    const core::Image a = gl(lone);
    const core::Image b = gl(withoutShadows(lone));
    EXPECT_EQ(a.rgba, b.rgba);
}

TEST_F(ShadowsGlTest, accumulatedSoftShadowsOfASphereLightAndASunMatchTheCpuOn98PercentOfPixels)
{
    core::Scene point = sphereOnFloor(core::LightType::Point);
    point.lights[1].radius = 0.5;
    expectAgreement(point, "soft point R = 0.5, 64 maps", 0.98);
    EXPECT_EQ(m_renderer.lastAccumulatedPasses(), 64);
    core::Scene sun = sphereOnFloor(core::LightType::Directional);
    sun.lights[1].angularDiameterDeg = 8.0;
    expectAgreement(sun, "soft sun 8 deg, 64 maps", 0.98);
    core::Scene spot = sphereOnFloor(core::LightType::Spot);
    spot.lights[1].radius = 0.4;
    expectAgreement(spot, "soft spot R = 0.4, 64 maps", 0.98);
}

TEST_F(ShadowsGlTest, anAccumulatedPictureShowsOnlyTheNearestSurfaceWhateverTheDrawingOrder)
{
    // The passes are added with blending: a floor drawn before the ball in front of it must not
    // be added under the ball (the Cornell box drew its walls first and showed its box and ball
    // half transparent).
    core::Scene ballFirst = sphereOnFloor(core::LightType::Point);
    ballFirst.lights[1].radius = 0.5;
    core::Scene floorFirst = ballFirst;
    std::swap(floorFirst.objects[0], floorFirst.objects[1]);
    const core::Image a = gl(ballFirst), b = gl(floorFirst);
    EXPECT_EQ(m_renderer.lastAccumulatedPasses(), 64);
    const Agreement same = compare(a, b, 1.0 / 255.0);
    EXPECT_GE(same.fractionWithin, 0.999) << "max " << 255.0 * same.maxDiff << "/255";
    expectAgreement(floorFirst, "soft point R = 0.5, 64 maps, floor drawn first", 0.98);
}

/// The exact picture's regions for light `light`: 0 lit (V = 1: as without shadows), 2 umbra
/// (V = 0: as without the light), 1 penumbra (between), −1 background or where the light adds
/// nothing visible.
std::vector<int> regions(const core::Scene &scene, size_t light, const core::Image &exact)
{
    core::Scene off = withoutShadows(scene);
    core::Scene dark = scene;
    dark.lights[light].enabled = false;
    const core::Image lit = cpuImage(off), umbra = cpuImage(dark);
    std::vector<int> r(size_t(kW) * size_t(kH), -1);
    for (size_t p = 0; p < r.size(); ++p) {
        if (exact.rgba[p * 4 + 3] < 0.5f)
            continue;
        double toLit = 0.0, toUmbra = 0.0, span = 0.0;
        for (int c = 0; c < 3; ++c) {
            const size_t i = p * 4 + size_t(c);
            toLit = std::max(toLit, double(std::abs(exact.rgba[i] - lit.rgba[i])));
            toUmbra = std::max(toUmbra, double(std::abs(exact.rgba[i] - umbra.rgba[i])));
            span = std::max(span, double(lit.rgba[i] - umbra.rgba[i]));
        }
        if (span < 4.0 / 255.0)
            continue;
        r[p] = toLit <= 0.5 / 255.0 ? 0 : (toUmbra <= 0.5 / 255.0 ? 2 : 1);
    }
    return r;
}

/// Fraction of the pixels of region `which` within 4/255 of the exact picture.
double regionAgreement(const core::Image &a, const core::Image &exact, const std::vector<int> &r, int which)
{
    size_t n = 0, within = 0;
    for (size_t p = 0; p < r.size(); ++p) {
        if (r[p] != which)
            continue;
        double d = 0.0;
        for (int c = 0; c < 3; ++c)
            d = std::max(d, double(std::abs(a.rgba[p * 4 + size_t(c)] - exact.rgba[p * 4 + size_t(c)])));
        ++n;
        within += d <= 4.0 / 255.0 ? 1 : 0;
    }
    return n ? double(within) / double(n) : 1.0;
}

TEST_F(ShadowsGlTest, pcssApproachesTheSoftShadowInOnePassAndBeatsTheHardShadowInThePenumbra)
{
    core::Scene s = sphereOnFloor(core::LightType::Point);
    s.lights[1].radius = 0.5;
    ui::RenderOptions pcss;
    pcss.softShadows = ui::RenderOptions::SoftShadows::Pcss;
    expectAgreement(s, "soft point R = 0.5, PCSS", 0.97, nullptr, pcss);
    EXPECT_EQ(m_renderer.lastAccumulatedPasses(), 1);
    const core::Image exact = cpuImage(s);
    const std::vector<int> r = regions(s, 1, exact);
    ASSERT_GT(std::count(r.begin(), r.end(), 1), 200) << "the penumbra must be in the picture";
    const double soft = regionAgreement(gl(s, pcss), exact, r, 1);
    // The hard shadow of the light's centre against the same exact soft shadow.
    core::Scene hard = s;
    hard.lights[1].radius = 0.0;
    const double h = regionAgreement(gl(hard), exact, r, 1);
    const double accumulated = regionAgreement(gl(s), exact, r, 1);
    std::printf("penumbra within 4/255: hard %.1f %%, PCSS %.1f %%, 64 maps %.1f %%\n", 100.0 * h,
                100.0 * soft, 100.0 * accumulated);
    EXPECT_GT(soft, h + 0.05);
    EXPECT_GT(accumulated, soft);
}

TEST_F(ShadowsGlTest, theDragsCheaperFilterStaysNearTheSettledPictureAndNeverReachesAnExport)
{
    core::Scene s = sphereOnFloor(core::LightType::Point);
    s.lights[1].radius = 0.5;
    ui::RenderOptions pcss;
    pcss.softShadows = ui::RenderOptions::SoftShadows::Pcss;
    ui::RenderOptions drag = pcss;
    drag.dragShadows = true;
    const core::Image settled = gl(s);  // the accumulated picture: the export's and the still view's
    const core::Image one = gl(s, pcss);
    const core::Image cheap = gl(s, drag);
    EXPECT_GT(fractionDiffering(one, cheap, 0.5 / 255.0), 0.0) << "the drag's filter is the PCSS one";
    const Agreement a = compare(cheap, settled, 4.0 / 255.0);
    const Agreement b = compare(one, settled, 4.0 / 255.0);
    std::printf("against the settled picture, within 4/255: drag filter %.2f %% (max %.1f/255), PCSS %.2f %% "
                "(max %.1f/255)\n",
                100.0 * a.fractionWithin, 255.0 * a.maxDiff, 100.0 * b.fractionWithin, 255.0 * b.maxDiff);
    EXPECT_GE(a.fractionWithin, 0.95);
    // Accumulated passes ignore it: an export asked with it is the export, byte for byte.
    ui::RenderOptions exportWithDrag;
    exportWithDrag.dragShadows = true;
    EXPECT_EQ(gl(s, exportWithDrag).rgba, settled.rgba);
}

/// 8-bit error of `a` against `b` (floor(255·v + 0.5) of each clamped channel): the largest and
/// the mean over every channel, and the share of pixels whose channels are all within 4.
struct ByteError
{
    int max = 0;
    double mean = 0.0;
    double within4 = 0.0;
};
ByteError byteError(const core::Image &a, const core::Image &b)
{
    const auto byte = [](float v) { return int(std::floor(255.0 * std::clamp(double(v), 0.0, 1.0) + 0.5)); };
    ByteError e;
    size_t within = 0;
    double sum = 0.0;
    const size_t n = size_t(a.width) * size_t(a.height);
    for (size_t p = 0; p < n; ++p) {
        int worst = 0;
        for (int c = 0; c < 3; ++c) {
            const int d = std::abs(byte(a.rgba[p * 4 + size_t(c)]) - byte(b.rgba[p * 4 + size_t(c)]));
            worst = std::max(worst, d);
            sum += d;
        }
        e.max = std::max(e.max, worst);
        within += worst <= 4 ? 1 : 0;
    }
    e.mean = sum / double(3 * n);
    e.within4 = double(within) / double(n);
    return e;
}

struct NamedScene
{
    const char *name;
    core::Scene scene;
};

/// The scenes of docs/tradeoff.md's drag tables: the editor's default scene, and the same with
/// a soft spot aimed at the ball (as app/bench/configs/interact-soft-spot.json).
std::vector<NamedScene> dragTableScenes()
{
    core::Scene withSpot = core::defaultScene();
    core::Light spot = makeLight(core::LightType::Spot, {0.8, 0.8, 0.8});
    spot.position = {-1.6, 2.2, 1.4};
    spot.direction = -spot.position;
    spot.cutoffDeg = 30.0;
    spot.exponent = 8.0;
    spot.shadows = true;
    spot.radius = 0.25;
    withSpot.lights.push_back(spot);
    return {{"default", core::defaultScene()}, {"default + soft spot", withSpot}};
}

TEST_F(ShadowsGlTest, theDragPicturesOfTheDefaultScenesStayWithinTheirRecordedErrorOfTheSettledPicture)
{
    // docs/tradeoff.md, "The drag's soft shadow": the editor's default scene and the same with a
    // soft spot aimed at the ball, at 800x600, each drag picture against the settled one (the
    // export's accumulated passes).
    const std::vector<NamedScene> scenes = dragTableScenes();
    for (const auto &[name, scene] : scenes) {
        const core::Image settled = m_renderer.renderToImage(scene, 800, 600);
        ASSERT_FALSE(settled.empty()) << m_renderer.lastError().toStdString();
        const struct
        {
            const char *what;
            bool drag;
            int mapSize;
        } pictures[] = {{"PCSS, 1024 maps", false, 1024},
                        {"drag filter, 1024 maps", true, 1024},
                        {"PCSS, 512 maps", false, 512},
                        {"drag filter, 512 maps", true, 512}};
        for (const auto &p : pictures) {
            ui::RenderOptions o;
            o.softShadows = ui::RenderOptions::SoftShadows::Pcss;
            o.dragShadows = p.drag;
            o.shadowMapSize = p.mapSize;
            const ByteError e = byteError(m_renderer.renderToImage(scene, 800, 600, 1, o), settled);
            std::printf("%s, %s: max %d/255, mean %.3f/255, %.2f %% of pixels within 4/255\n", name, p.what,
                        e.max, e.mean, 100.0 * e.within4);
            EXPECT_GE(e.within4, 0.93) << name << ", " << p.what;
            EXPECT_LE(e.mean, 1.0) << name << ", " << p.what;
        }
    }
}

/// What the editor's window shows for a frame drawn with `options` (GlRenderer::render into an
/// RGBA8 target with a packed depth-stencil buffer, as a window's), read back, row 0 at the top.
core::Image shownFrame(ui::GlRenderer &renderer, const core::Scene &scene, int width, int height,
                       const ui::RenderOptions &options)
{
    QOpenGLFramebufferObjectFormat format;
    format.setAttachment(QOpenGLFramebufferObject::CombinedDepthStencil);
    format.setInternalTextureFormat(GL_RGBA8);
    QOpenGLFramebufferObject fbo(width, height, format);
    EXPECT_TRUE(fbo.isValid());
    fbo.bind();
    EXPECT_TRUE(renderer.render(scene, width, height, options)) << renderer.lastError().toStdString();
    std::vector<unsigned char> bytes(size_t(width) * size_t(height) * 4);
    QOpenGLFunctions *gl = QOpenGLContext::currentContext()->functions();
    gl->glPixelStorei(GL_PACK_ALIGNMENT, 1);
    gl->glReadPixels(0, 0, width, height, GL_RGBA, GL_UNSIGNED_BYTE, bytes.data());
    fbo.release();
    core::Image image(width, height);
    for (int j = 0; j < height; ++j)  // GL's row 0 is the bottom
        for (size_t i = 0; i < size_t(width) * 4; ++i)
            image.rgba[size_t(j) * size_t(width) * 4 + i] =
                float(bytes[size_t(height - 1 - j) * size_t(width) * 4 + i]) / 255.0f;
    return image;
}

TEST_F(ShadowsGlTest, theReducedMovingPicturesStayWithinTheirRecordedErrorOfTheSettledPicture)
{
    // docs/tradeoff.md, "The moving view's resolution": the drag picture (drag filter, 512
    // maps) drawn at 1/d of the width and height and stretched over the frame
    // (RenderOptions::sceneDivisor, the editor's view while it moves), against the settled one,
    // on the scenes of the drag-shadow table, at 800x600 and at the maximised view's size.
    const std::vector<NamedScene> scenes = dragTableScenes();
    for (const auto &[name, scene] : scenes)
        for (const QSize size : {QSize(800, 600), QSize(1079, 1034)}) {
            const core::Image settled = m_renderer.renderToImage(scene, size.width(), size.height());
            ASSERT_FALSE(settled.empty()) << m_renderer.lastError().toStdString();
            ByteError full;
            for (int d : {1, 2, 3}) {
                ui::RenderOptions o;
                o.softShadows = ui::RenderOptions::SoftShadows::Pcss;
                o.dragShadows = true;
                o.shadowMapSize = 512;
                o.sceneDivisor = d;
                const core::Image shown = shownFrame(m_renderer, scene, size.width(), size.height(), o);
                EXPECT_EQ(m_renderer.lastSceneSize(),
                          QSize((size.width() + d - 1) / d, (size.height() + d - 1) / d));
                const ByteError e = byteError(shown, settled);
                std::printf("%s, %dx%d, drag picture at 1/%d: max %d/255, mean %.3f/255, %.2f %% of pixels "
                            "within 4/255\n",
                            name, size.width(), size.height(), d, e.max, e.mean, 100.0 * e.within4);
                if (d == 1) {
                    full = e;
                    continue;
                }
                // Farther than the full-size drag picture (the edges are a stretched half-size
                // picture's), and within the bounds docs/tradeoff.md records for it.
                EXPECT_GT(e.mean, full.mean) << name << " at 1/" << d;
                if (d == 2) {
                    EXPECT_GE(e.within4, 0.85) << name;
                    EXPECT_LE(e.mean, 2.0) << name;
                }
            }
        }
}

TEST_F(ShadowsGlTest, theStillViewAccumulatesOverFramesToTheExactVAndThenDrawsNoMorePasses)
{
    // The viewport's still view (SoftShadows::Progressive): each frame adds a few of the
    // passes over points of the light into a float target kept across frames; the frames
    // converge to the exact renderer region by region, and once they have, a frame adds no
    // pass and renders no map; any change starts again.
    core::Scene s = sphereOnFloor(core::LightType::Point);
    s.lights[1].radius = 0.5;
    ui::RenderOptions still;
    still.softShadows = ui::RenderOptions::SoftShadows::Progressive;
    core::Image g;
    int frames = 0, previous = 0;
    do {
        g = gl(s, still);
        ++frames;
        ASSERT_GT(m_renderer.progressivePasses(), previous) << "every pending frame adds passes";
        previous = m_renderer.progressivePasses();
    } while (m_renderer.progressivePending() && frames < 1000);
    EXPECT_FALSE(m_renderer.progressivePending());
    EXPECT_EQ(m_renderer.progressivePasses(), still.shadowSamples);
    std::printf("still view: %d passes in %d frames\n", m_renderer.progressivePasses(), frames);
    const core::Image exact = cpuImage(s);
    const Agreement all = compare(g, exact, 4.0 / 255.0);
    const std::vector<int> r = regions(s, 1, exact);
    const double lit = regionAgreement(g, exact, r, 0), pen = regionAgreement(g, exact, r, 1),
                 umbra = regionAgreement(g, exact, r, 2);
    std::printf("still view converged: %.2f %% within 4/255; lit %.1f %%, penumbra %.1f %%, umbra %.1f %%\n",
                100.0 * all.fractionWithin, 100.0 * lit, 100.0 * pen, 100.0 * umbra);
    ASSERT_GT(std::count(r.begin(), r.end(), 1), 200) << "the penumbra must be in the picture";
    ASSERT_GT(std::count(r.begin(), r.end(), 2), 200) << "the umbra must be in the picture";
    EXPECT_GE(all.fractionWithin, 0.98);
    EXPECT_GE(lit, 0.98);
    EXPECT_GE(umbra, 0.98);
    EXPECT_GE(pen, 0.90);
    // The same picture export accumulates (the same passes, resolved on the GPU instead).
    EXPECT_GE(compare(g, gl(s), 1.5 / 255.0).fractionWithin, 0.999);
    // Converged: a frame adds nothing and renders no map.
    ASSERT_FALSE(gl(s, still).empty());
    const long long maps = m_renderer.counters().shadowMapRenders;
    const core::Image again = gl(s, still);
    EXPECT_EQ(m_renderer.counters().shadowMapRenders, maps);
    EXPECT_EQ(m_renderer.progressivePasses(), still.shadowSamples);
    EXPECT_FALSE(m_renderer.progressivePending());
    EXPECT_EQ(again.rgba, gl(s, still).rgba);
    // An orbit starts again: new passes, new maps.
    s.camera.eye.x += 0.5;
    ASSERT_FALSE(gl(s, still).empty());
    EXPECT_GT(m_renderer.counters().shadowMapRenders, maps);
    EXPECT_LE(m_renderer.progressivePasses(), still.shadowSamples);
    // A scene without finite lights is drawn in one pass: nothing pending.
    s.lights[1].radius = 0.0;
    ASSERT_FALSE(gl(s, still).empty());
    EXPECT_FALSE(m_renderer.progressivePending());
}

TEST_F(ShadowsGlTest, theStillViewShowsThePcssPictureUntilItsPassesAreAllInNeverAPartialMean)
{
    // A mean of the first few passes is a staircase of hard shadows from a few points of the
    // light (rings along the penumbra), which the view showed for seconds after every drag.
    // Until the last pass is in, the still view shows the drag's one-pass PCSS picture; then
    // the converged mean, which export gives too.
    core::Scene s = sphereOnFloor(core::LightType::Point);
    s.lights[1].radius = 0.5;
    ui::RenderOptions pcss;
    pcss.softShadows = ui::RenderOptions::SoftShadows::Pcss;
    const core::Image dragged = gl(s, pcss);
    ui::RenderOptions still;
    still.softShadows = ui::RenderOptions::SoftShadows::Progressive;
    still.shadowSamples = 4096;  // far more than one frame's budget of passes
    int frames = 0;
    for (; frames < 3; ++frames) {
        const core::Image shown = gl(s, still);
        ASSERT_TRUE(m_renderer.progressivePending());
        ASSERT_GT(m_renderer.progressivePasses(), 0);
        // The preview is kept as the window keeps its frame, in 8 bits: within half a step.
        EXPECT_EQ(compare(shown, dragged, 0.5001 / 255.0).fractionWithin, 1.0)
            << "frame " << frames << " after " << m_renderer.progressivePasses() << " passes";
    }
    still.shadowSamples = 16;  // a new picture: converges in a few frames
    core::Image shown;
    do {
        shown = gl(s, still);
    } while (m_renderer.progressivePending() && ++frames < 1000);
    ASSERT_FALSE(m_renderer.progressivePending());
    ui::RenderOptions exported;
    exported.shadowSamples = 16;
    EXPECT_GE(compare(shown, gl(s, exported), 1.5 / 255.0).fractionWithin, 0.999);
    EXPECT_LT(compare(shown, dragged, 0.5 / 255.0).fractionWithin, 0.999) << "the mean, not PCSS";
}

TEST_F(ShadowsGlTest, aPlaneHidesNoPartOfALightFromItselfWhenTheLightsSphereCutsIt)
{
    // A sphere light of radius 0.9 whose centre is 0.6 above the floor, beside a ball that
    // casts (so the floor takes the shadowed program). A plane is a surface without inside: the
    // part of the light below it stays seen from every point of it (CONTRACT §4; the CPU), so
    // V = 1 on the floor away from the ball's shadow, not only within d ≤ R. The GL gave the
    // plane a sphere's terminator (V ≈ 0.89 beyond the radius, a hard-edged bright disc), and
    // PCSS took the floor's own nearer texels for blockers (V ≈ 0.84) until the receiver-plane
    // bias (shadows.glsl, receiverPlaneGradient).
    core::Scene s = sphereOnFloor(core::LightType::Point);
    s.objects[0].transform.translate = {-1.0, 0.8, -0.5};
    s.objects[0].transform.scale = core::Vec3(0.8);
    s.lights[1].position = {1.2, 0.6, 0.6};
    s.lights[1].radius = 0.9;
    s.lights[1].attenuation = {1.0, 0.0, 0.0};
    for (auto mode : {ui::RenderOptions::SoftShadows::Accumulated, ui::RenderOptions::SoftShadows::Pcss}) {
        ui::RenderOptions view;
        view.softShadows = mode;
        view.termView = core::TermView::Visibility;
        view.selectedLight = 1;
        const core::Image v = gl(s, view);
        // The floor on the light's side, beyond its radius, away from the ball (right of it).
        int floorPixels = 0, seen = 0;
        const core::Image exact = cpuImage(s);
        for (int y = kH / 2; y < kH; ++y)
            for (int x = kW / 2; x < kW; ++x) {
                const float *px = v.pixel(x, y);
                if (exact.pixel(x, y)[0] < 0.05f)
                    continue;  // off the floor
                ++floorPixels;
                seen += px[0] >= 0.99f ? 1 : 0;
            }
        ASSERT_GT(floorPixels, kW * kH / 8);
        // Measured: 98.9 % (a few pixels at the ball's shadow); 7 % before.
        EXPECT_GE(seen, floorPixels * 98 / 100) << (mode == ui::RenderOptions::SoftShadows::Pcss ? "PCSS" : "accumulated");
    }
    // And the picture: within 4/255 of the exact renderer on that part of the floor.
    const core::Image g = gl(s), c = cpuImage(s);
    int near = 0, total = 0;
    for (int y = kH / 2; y < kH; ++y)
        for (int x = kW / 2; x < kW; ++x) {
            ++total;
            double d = 0.0;
            for (int k = 0; k < 3; ++k)
                d = std::max(d, double(std::abs(g.pixel(x, y)[k] - c.pixel(x, y)[k])));
            near += d <= 4.0 / 255.0 ? 1 : 0;
        }
    EXPECT_GE(near, total * 99 / 100);
}

// The trade of docs/tradeoff.md ("Shadows"): map size × filter against the exact renderer, per
// region. Printed; the laws checked are that accumulating converges (64 maps: ≥ 98 % of the
// lit and umbra pixels and of the whole picture, ≥ 90 % of the penumbra's, at 1024 and up)
// and that more maps do not do worse in the penumbra.
TEST_F(ShadowsGlTest, tradeOfMapSizeAndFilterPerRegionConvergesWithAccumulation)
{
    core::Scene s = sphereOnFloor(core::LightType::Point);
    s.lights[1].radius = 0.5;
    const core::Image exact = cpuImage(s);
    const std::vector<int> r = regions(s, 1, exact);
    std::printf(
        "| map | filter | lit | penumbra | umbra | all |\n| ---: | --- | ---: | ---: | ---: | ---: |\n");
    for (int size : {512, 1024, 2048, 4096}) {
        double previousPenumbra = -1.0;
        for (int filter = 0; filter < 4; ++filter) {
            ui::RenderOptions o;
            o.shadowMapSize = size;
            core::Scene drawn = s;
            const char *name = "";
            switch (filter) {
            case 0:
                name = "PCF, hard (R = 0)";
                drawn.lights[1].radius = 0.0;
                break;
            case 1:
                name = "PCSS";
                o.softShadows = ui::RenderOptions::SoftShadows::Pcss;
                break;
            case 2:
                name = "16 maps";
                o.shadowSamples = 16;
                break;
            case 3:
                name = "64 maps";
                o.shadowSamples = 64;
                break;
            }
            const core::Image g = gl(drawn, o);
            const double lit = regionAgreement(g, exact, r, 0), pen = regionAgreement(g, exact, r, 1),
                         umb = regionAgreement(g, exact, r, 2);
            const double all = compare(g, exact, 4.0 / 255.0).fractionWithin;
            std::printf("| %d | %s | %.1f %% | %.1f %% | %.1f %% | %.2f %% |\n", size, name, 100.0 * lit,
                        100.0 * pen, 100.0 * umb, 100.0 * all);
            if (filter == 3 && size >= 1024) {
                EXPECT_GE(lit, 0.98) << size;
                EXPECT_GE(pen, 0.90) << size;
                EXPECT_GE(umb, 0.98) << size;
                EXPECT_GE(all, 0.98) << size;
            }
            if (filter == 3) {
                EXPECT_GE(pen, previousPenumbra - 0.01) << size << ": 64 maps worse than 16";
            }
            if (filter >= 2)
                previousPenumbra = pen;
        }
    }
}

// ---- the visibility term view (docs/shadows.md "The visibility view") ----

core::Image cpuVisibility(const core::Scene &scene, int light)
{
    core::CpuRenderOptions o;
    o.width = kW;
    o.height = kH;
    o.termView = core::TermView::Visibility;
    o.visibilityLight = light;
    return core::renderCpu(scene, o);
}

/// Fractions of the lit (exact V = 1), penumbra (0 < V < 1) and umbra (V = 0, facing away
/// included) pixels of `a` within 4/255 of the exact `v`; counts of each region in `counts`,
/// the mean |a − v| of each in `mean`.
std::array<double, 3> visibilityRegions(const core::Image &a, const core::Image &v,
                                        std::array<int, 3> &counts, std::array<double, 3> *mean = nullptr)
{
    std::array<int, 3> within {};
    std::array<double, 3> sum {};
    counts = {};
    for (size_t p = 0; p < size_t(kW) * size_t(kH); ++p) {
        if (v.rgba[p * 4 + 3] < 0.5f)
            continue;  // background
        const float exact = v.rgba[p * 4];
        const int region = exact >= 1.0f ? 0 : exact <= 0.0f ? 2 : 1;
        ++counts[size_t(region)];
        double d = 0.0;
        for (int c = 0; c < 3; ++c)
            d = std::max(d, double(std::abs(a.rgba[p * 4 + size_t(c)] - v.rgba[p * 4 + size_t(c)])));
        within[size_t(region)] += d <= 4.0 / 255.0 ? 1 : 0;
        sum[size_t(region)] += d;
    }
    std::array<double, 3> f {};
    for (size_t r = 0; r < 3; ++r) {
        f[r] = counts[r] ? double(within[r]) / double(counts[r]) : 1.0;
        if (mean)
            (*mean)[r] = counts[r] ? sum[r] / double(counts[r]) : 0.0;
    }
    return f;
}

TEST_F(ShadowsGlTest, visibilityViewMatchesTheCpuVisibilityViewOn98PercentOfEachRegion)
{
    for (core::LightType type :
         {core::LightType::Point, core::LightType::Directional, core::LightType::Spot}) {
        core::Scene s = sphereOnFloor(type);
        if (type == core::LightType::Directional)
            s.lights[1].angularDiameterDeg = 8.0;
        else
            s.lights[1].radius = 0.5;
        const char *name = core::nameOf(type).data();
        ui::RenderOptions options;
        options.termView = core::TermView::Visibility;
        options.selectedLight = 1;
        const core::Image g = gl(s, options);
        const core::Image exact = cpuVisibility(s, 1);
        std::array<int, 3> counts {};
        std::array<double, 3> mean {};
        const std::array<double, 3> f = visibilityRegions(g, exact, counts, &mean);
        std::printf(
            "visibility view, soft %s, 64 maps: lit %.2f %% of %d, penumbra %.2f %% of %d (mean error "
            "%.2f/255), umbra %.2f %% of %d within 4/255 of the CPU\n",
            name, 100.0 * f[0], counts[0], 100.0 * f[1], counts[1], 255.0 * mean[1], 100.0 * f[2], counts[2]);
        for (size_t r = 0; r < 3; ++r)
            EXPECT_GT(counts[r], 200) << name << " region " << r << " must be in the picture";
        EXPECT_GE(f[0], 0.98) << name << ": lit";
        EXPECT_GE(f[2], 0.98) << name << ": umbra";
        // The penumbra at V's full scale, 64 maps (docs/shadows.md): 81.7 % for the sphere
        // lights (sampled in their ball: 70 % on a disc facing the casters). The sun's 67 % is
        // the 64-segment ball's outline and terminator against the exact sphere, not the maps
        // (256 segments: 100 %).
        const bool sun = type == core::LightType::Directional;
        EXPECT_GE(f[1], sun ? 0.65 : 0.80) << name << ": penumbra";
        EXPECT_LT(mean[1], 4.0 / 255.0) << name << ": penumbra";
        if (!sun) {
            // More maps converge to the exact V, not to a V beside it: 256 maps, ≥ 96 %
            // (measured 99.0 %; the disc sampled before gave 73.7 %).
            ui::RenderOptions more = options;
            more.shadowSamples = 256;
            const std::array<double, 3> f256 = visibilityRegions(gl(s, more), exact, counts, &mean);
            std::printf("visibility view, soft %s, 256 maps: penumbra %.2f %% (mean error %.2f/255)\n", name,
                        100.0 * f256[1], 255.0 * mean[1]);
            EXPECT_GE(f256[1], 0.96) << name << ": penumbra, 256 maps";
            EXPECT_GE(f256[1], f[1]) << name << ": more maps, closer";
        }
        for (size_t p = 0; p < g.rgba.size(); p += 4) {
            if (g.rgba[p + 3] < 1.0f)
                continue;  // the background, as in every view
            EXPECT_EQ(g.rgba[p], g.rgba[p + 1]);
            EXPECT_EQ(g.rgba[p], g.rgba[p + 2]) << "a grey";
        }
        // While the user drags: PCSS from one map, the same view of the same light.
        options.softShadows = ui::RenderOptions::SoftShadows::Pcss;
        const std::array<double, 3> pcss = visibilityRegions(gl(s, options), exact, counts);
        std::printf("visibility view, soft %s, PCSS: lit %.2f %%, penumbra %.2f %%, umbra %.2f %%\n", name,
                    100.0 * pcss[0], 100.0 * pcss[1], 100.0 * pcss[2]);
        EXPECT_GE(pcss[0], 0.95) << name;
        EXPECT_GE(pcss[2], 0.95) << name;
    }
}

TEST_F(ShadowsGlTest, visibilityViewInsideASpotsConeIgnoresItsFalloffAsTheCpuDoes)
{
    // incidentLight's inCone on both sides (core/model/phongshading.h, shaders/phongshading.glsl):
    // with exponent 1e6, f_spot is 0 but on the axis, yet the view shows V over the whole cone.
    core::Scene s = sphereOnFloor(core::LightType::Spot);
    s.lights[1].exponent = 1e6;
    ui::RenderOptions view;
    view.termView = core::TermView::Visibility;
    view.selectedLight = 1;
    std::array<int, 3> counts {};
    const std::array<double, 3> f = visibilityRegions(gl(s, view), cpuVisibility(s, 1), counts);
    EXPECT_GT(counts[0], 2000) << "the lit part of the cone must be in the picture";
    EXPECT_GT(counts[2], 200) << "outside the cone and the shadow";
    EXPECT_GE(f[0], 0.98) << "lit";
    EXPECT_GE(f[2], 0.98) << "umbra and outside the cone";
}

TEST_F(ShadowsGlTest, visibilityViewOfALightWithoutShadowsIsWhiteWhereverAnObjectIs)
{
    core::Scene s = sphereOnFloor(core::LightType::Point);
    s.lights[1].shadows = false;
    ui::RenderOptions options;
    options.termView = core::TermView::Visibility;
    options.selectedLight = 1;
    const core::Image g = gl(s, options);
    const core::Image c = cpuVisibility(s, 1);
    int covered = 0;
    for (size_t p = 0; p < g.rgba.size(); p += 4) {
        if (g.rgba[p + 3] < 1.0f)
            continue;
        ++covered;
        EXPECT_EQ(g.rgba[p], 1.0f);
        EXPECT_EQ(g.rgba[p + 1], 1.0f);
        EXPECT_EQ(g.rgba[p + 2], 1.0f);
    }
    EXPECT_GT(covered, kW * kH / 3);
    // The CPU's view: the same white, the same background (but for the tessellated sphere's
    // silhouette against the exact one).
    int differing = 0;
    for (size_t p = 0; p < g.rgba.size(); p += 4)
        differing += (g.rgba[p + 3] == c.rgba[p + 3] && g.rgba[p] != c.rgba[p]) ? 1 : 0;
    EXPECT_EQ(differing, 0);
    EXPECT_GE(compare(g, c, 0.0).fractionWithin, 0.999);
    EXPECT_EQ(m_renderer.lastSceneKey().visibilityLight, -1);
    EXPECT_FALSE(m_renderer.lastSceneKey().shadows) << "no shadow code for a V that is 1";
}

TEST_F(ShadowsGlTest, theCombinedImageIsTheSameBytesWhicheverLightIsSelected)
{
    core::Scene s = sphereOnFloor(core::LightType::Point);
    s.lights[1].radius = 0.5;
    ui::RenderOptions none, ambient, light;
    ambient.selectedLight = 0;
    light.selectedLight = 1;
    const core::Image a = gl(s, none);
    const std::string key = m_renderer.lastSceneKey().name();
    EXPECT_EQ(gl(s, ambient).rgba, a.rgba);
    EXPECT_EQ(gl(s, light).rgba, a.rgba);
    EXPECT_EQ(m_renderer.lastSceneKey().name(), key);
    EXPECT_EQ(key.find("visibility"), std::string::npos) << key;
}

TEST_F(ShadowsGlTest, lookupsRunOnlyWhereACasterCanReachAndThePictureIsTheOneTheyGiveEverywhere)
{
    // drawObjects draws the shadowed program only in a receiver's footprint (the map's frustum
    // and the casters' disc in it, widened by the filter's reach); outside it the floor takes the
    // plain program and the ball, under a finite light, the SHADOW_SELF_ONLY one (its own soft
    // terminator, no lookup: nothing else can shadow it). A forced key draws the shadowed
    // program everywhere: the same picture.
    for (const double radius : {0.0, 0.5}) {
        for (const auto mode :
             {ui::RenderOptions::SoftShadows::Pcss, ui::RenderOptions::SoftShadows::Accumulated}) {
            if (radius == 0.0 && mode == ui::RenderOptions::SoftShadows::Accumulated)
                continue;
            core::Scene s = sphereOnFloor(core::LightType::Point);
            s.lights[1].radius = radius;
            ui::RenderOptions o;
            o.softShadows = mode;
            o.shadowSamples = 16;
            const core::Image split = gl(s, o);
            const long long shadowed = m_renderer.lastShadowedPixels();
            const int selfOnly = m_renderer.lastSelfOnlyDraws();
            o.forcedKey = m_renderer.lastSceneKey();
            const core::Image whole = gl(s, o);
            const Agreement a = compare(split, whole, 0.5 / 255.0);
            std::printf(
                "R = %.1f, %s: the lookups run on %lld of %d pixels, %d self-only draws; max difference "
                "to the shadowed program everywhere %.2f/255\n",
                radius, mode == ui::RenderOptions::SoftShadows::Pcss ? "PCSS" : "16 maps", shadowed, kW * kH,
                selfOnly, 255.0 * a.maxDiff);
            EXPECT_LT(shadowed, kW * kH / 4) << radius;
            EXPECT_EQ(selfOnly, radius > 0.0 ? 1 : 0) << "the ball, not the floor under a light above it";
            EXPECT_LE(a.maxDiff, 1.0 / 255.0) << radius;
            EXPECT_GE(a.fractionWithin, 0.999) << radius;
        }
    }
}

// CONTRACT §4's V of a sphere light is a fraction of the solid angle of the cone it fills
// seen from p: from every receiver the light must look like a disc of radius R, uniformly
// covered. The accumulated maps' points (core::lightSamplePoint) lie in its ball with density
// ∝ 1/√(1 − r²/R²), whose shadow along any direction is uniform on that disc; a disc of points
// facing the casters (the sampling before) is an ellipse seen from the side.
TEST(ShadowSampling, sphereLightSamplesProjectUniformlyOntoADiscOfRadiusRFromEveryDirection)
{
    core::Light light = makeLight(core::LightType::Point, {1.0, 1.0, 1.0});
    light.position = {1.0, 2.0, 3.0};
    light.radius = 0.5;
    light.shadows = true;
    const glm::dvec3 towards = glm::normalize(glm::dvec3(-0.3, -1.0, 0.2));
    constexpr int n = 4096;
    std::vector<glm::dvec3> points;
    for (int k = 0; k < n; ++k) {
        points.push_back(core::lightSamplePoint(light, towards, k, n) - light.position);
        ASSERT_LE(glm::length(points.back()), light.radius * (1.0 + 1e-12)) << k;
    }
    const glm::dvec3 side = glm::normalize(glm::cross(towards, glm::dvec3(1.0, 0.0, 0.0)));
    for (double angleDeg : {0.0, 15.0, 45.0, 90.0}) {
        const double a = glm::radians(angleDeg);
        const glm::dvec3 along = std::cos(a) * towards + std::sin(a) * side;
        // Uniform on the disc: the fraction within ρ·R of the centre is ρ², and the mean
        // of the projection on any line across it is 0 with the variance R²/4.
        double maxGap = 0.0, meanX = 0.0, varX = 0.0;
        const glm::dvec3 x = glm::normalize(glm::cross(along, glm::dvec3(0.0, 0.0, 1.0)));
        const glm::dvec3 y = glm::cross(along, x);
        for (double rho : {0.25, 0.5, 0.75, 0.9}) {
            int inside = 0;
            for (const glm::dvec3 &p : points) {
                const glm::dvec3 q = p - glm::dot(p, along) * along;
                inside += glm::length(q) <= rho * light.radius ? 1 : 0;
            }
            maxGap = std::max(maxGap, std::abs(double(inside) / n - rho * rho));
        }
        for (const glm::dvec3 &p : points) {
            meanX += glm::dot(p, x) / n;
            varX += glm::dot(p, y) * glm::dot(p, y) / n;
        }
        EXPECT_LT(maxGap, 0.01) << angleDeg << "°: the fraction within ρR is ρ²";
        EXPECT_NEAR(meanX, 0.0, 0.01 * light.radius) << angleDeg;
        EXPECT_NEAR(varX, light.radius * light.radius / 4.0, 0.01 * light.radius * light.radius) << angleDeg;
    }
}

TEST(ShadowProbe, theProbeShowsVZeroInTheUmbraAndOneOutsideAndScalesTheTermsByIt)
{
    core::Scene s = sphereOnFloor(core::LightType::Point);
    s.lights[1].position = {0.0, 6.0, 0.0};
    s.camera.eye = {0.0, 0.5, 6.0};
    const ui::ViewRect rect {0, 0, 101, 101};
    s.camera.target = {0.0, 0.0, 1.1};  // under the ball's shadow (umbra radius ≈ 1.22)
    const ui::Probe inUmbra = ui::probeAt(s, {}, rect, 50.5, 50.5);
    ASSERT_TRUE(inUmbra.valid);
    ASSERT_EQ(inUmbra.objectIndex, 1);
    EXPECT_EQ(inUmbra.lights[1].V, 0.0);
    EXPECT_EQ(inUmbra.lights[1].terms.diffuse, glm::dvec3(0.0));
    s.camera.target = {0.0, 0.0, 2.0};  // beyond it
    const ui::Probe lit = ui::probeAt(s, {}, rect, 50.5, 50.5);
    ASSERT_TRUE(lit.valid);
    EXPECT_EQ(lit.lights[1].V, 1.0);
    EXPECT_GT(lit.lights[1].terms.diffuse.r, 0.1);
}

}  // namespace

int main(int argc, char **argv)
{
    return gltest::runGlTests(argc, argv, gltest::AppKind::Gui, true, "shadows_gl_test");
}

/// CONTRACT §3 with a finite light drawn in one pass (PCSS, as with shadowSamples 1): the
/// multisampled pixel is the mean of its samples' linear values, then clamped, as the
/// accumulated passes and the CPU form it. A ball ten times overexposed (every covered sample
/// at least 10) on black under a soft light: an edge pixel of coverage a is clamp(10 a), white
/// from a = 0.1 on, and the CPU's 4 samples give the same; clamping each sample first gave a.
TEST_F(ShadowsGlTest, aMultisampledOnePassSoftShadowPictureIsTheClampOfTheLinearMeanAtOverexposedEdges)
{
    core::Scene s = sphereOnFloor(core::LightType::Point);
    s.objects.resize(1);  // the ball alone: its edges against the background
    s.background = core::Color(0.0);
    s.lights[0].intensity = core::Color(10.0);
    s.lights[1].radius = 0.5;
    s.objects[0].material.ka = core::Color(1.0);
    core::CpuRenderOptions o;
    o.width = kW;
    o.height = kH;
    o.samples = 4;
    const core::Image cpu = core::renderCpu(s, o);
    for (auto mode : {ui::RenderOptions::SoftShadows::Pcss, ui::RenderOptions::SoftShadows::Accumulated}) {
        ui::RenderOptions options;
        options.softShadows = mode;
        const core::Image g = m_renderer.renderToImage(s, kW, kH, 4, options);
        ASSERT_FALSE(g.empty()) << m_renderer.lastError().toStdString();
        const char *what = mode == ui::RenderOptions::SoftShadows::Pcss ? "PCSS" : "accumulated";
        // The CPU's 4 samples lie on a 2 × 2 grid, GL's on its own pattern: compared where both
        // cover the pixel to at least a quarter.
        size_t edges = 0, compared = 0;
        for (size_t p = 0; p < size_t(kW) * kH; ++p) {
            const float a = g.rgba[p * 4 + 3];
            if (!(a >= 0.2f && a < 1.0f))
                continue;
            ++edges;
            const bool cpuCovered = cpu.rgba[p * 4 + 3] >= 0.25f;
            compared += cpuCovered ? 1 : 0;
            for (int c = 0; c < 3; ++c) {
                EXPECT_FLOAT_EQ(g.rgba[p * 4 + size_t(c)], 1.0f) << what << ", pixel " << p << ", coverage " << a;
                if (cpuCovered) {
                    EXPECT_NEAR(g.rgba[p * 4 + size_t(c)], cpu.rgba[p * 4 + size_t(c)], 1.0 / 255.0)
                        << what << ", pixel " << p << " against the CPU's mean of 4 samples";
                }
            }
        }
        EXPECT_GT(edges, size_t(20)) << what;
        EXPECT_GT(compared, edges * 3 / 4) << what;
    }
}
