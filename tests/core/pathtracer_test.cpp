// CONTRACT §5: the path tracer (core/cpu/pathtracer) against closed forms derived from the
// rendering equation (furnaces, mirrors, enclosures), the bounces = 0 identity with the local
// renderer, determinism, its noise (at least as fast as 1/√N, and the estimate is the error),
// cancel, and no NaN at the extremes.
#include "core/cpu/cpurenderer.h"
#include "core/cpu/pathtracer.h"
#include "core/model/phongshading.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <numeric>
#include <set>

namespace {

using core::Color;
using core::Light;
using core::LightType;
using core::Object;
using core::PathTraceOptions;
using core::PathTracer;
using core::Scene;
using core::Vec3;

Object sphere(Vec3 centre, double r)
{
    Object o;
    o.name = "ball";
    o.geometry.kind = core::GeometryKind::Sphere;
    o.transform.translate = centre;
    o.transform.scale = Vec3(r);
    return o;
}

Object plane(Vec3 at, Vec3 rotateDeg, double half)
{
    Object o;
    o.name = "plane";
    o.geometry.kind = core::GeometryKind::Plane;
    o.transform.translate = at;
    o.transform.rotateDeg = rotateDeg;
    o.transform.scale = Vec3(half, 1.0, half);
    return o;
}

core::Material matte(Color kd, Color ka = Color(0.0))
{
    core::Material m;
    m.ka = ka;
    m.kd = kd;
    m.ks = Color(0.0);
    m.shininess = 1.0;
    return m;
}

Scene globalScene(int bounces, Color environment = Color(0.0))
{
    Scene s;
    s.background = Color(0.0);
    s.illumination.model = core::IlluminationModel::Global;
    s.illumination.bounces = bounces;
    s.illumination.environment = environment;
    return s;
}

Light ambientLight(Color i)
{
    Light l;
    l.type = LightType::Ambient;
    l.intensity = i;
    return l;
}

PathTraceOptions small(int w, int h, int samples = 1)
{
    PathTraceOptions o;
    o.width = w;
    o.height = h;
    o.samples = samples;
    return o;
}

/// Runs `passes` passes; returns the tracer.
std::unique_ptr<PathTracer> traced(const Scene &s, const PathTraceOptions &o, int passes)
{
    auto t = std::make_unique<PathTracer>(s, o);
    for (int k = 0; k < passes; ++k)
        EXPECT_TRUE(t->pass());
    return t;
}

Color radianceAt(const PathTracer &t, int i, int j)
{
    const std::vector<double> &m = t.meanRadiance();
    const size_t px = size_t(j) * size_t(t.width()) + size_t(i);
    return {m[3 * px], m[3 * px + 1], m[3 * px + 2]};
}

/// The pixels whose every path met an object (alpha 1).
std::vector<std::pair<int, int>> coveredPixels(const PathTracer &t)
{
    const core::Image img = t.image();
    std::vector<std::pair<int, int>> out;
    for (int j = 0; j < img.height; ++j)
        for (int i = 0; i < img.width; ++i)
            if (img.pixel(i, j)[3] == 1.0f)
                out.emplace_back(i, j);
    return out;
}

// ---- closed forms -----------------------------------------------------------------------------

// A convex object in a uniform environment E, no lights: every diffuse ray leaves it, so
// L = k_d ⊙ E exactly (every path: P(diffuse) = 1 and β = k_d), for any B ≥ 1; 0 for B = 0.
TEST(PathTracerFurnace, aConvexObjectInAUniformEnvironmentReflectsKdTimesTheEnvironment)
{
    const Color E(1.0, 2.0, 0.5);
    const Color kd(0.5, 0.3, 0.8);
    for (int bounces : {0, 1, 4, 64}) {
        Scene s = globalScene(bounces, E);
        Object ball = sphere(Vec3(0.0), 1.0);
        ball.material = matte(kd);
        s.objects = {ball};
        const auto t = traced(s, small(24, 18), 8);
        const auto px = coveredPixels(*t);
        ASSERT_GT(px.size(), 50u);
        const Color expected = bounces == 0 ? Color(0.0) : kd * E;
        for (auto [i, j] : px) {
            const Color c = radianceAt(*t, i, j);
            for (int k = 0; k < 3; ++k)
                ASSERT_NEAR(c[k], expected[k], 1e-12) << "B " << bounces << " pixel " << i << "," << j;
        }
        EXPECT_EQ(t->stats().nonFinitePaths, 0);
    }
}

// A uniform enclosure: the eye inside a sphere of albedo a whose every point emits e = k_a ⊙ I
// (an ambient light is the local term everywhere, unshadowed). Each bounce sees the same
// radiance one order lower, so L_B = e (1 + a + … + a^B) = e (1 − a^(B+1)) / (1 − a).
// For B ≤ 2 no path meets Russian roulette (β ≥ 1/4) and every path gives the sum exactly.
TEST(PathTracerFurnace, aUniformEnclosureGivesTheGeometricSeriesOfItsAlbedo)
{
    const double a = 0.5, e = 0.2;
    for (int bounces : {0, 1, 2, 3, 8, 64}) {
        Scene s = globalScene(bounces);
        s.camera.eye = Vec3(0.3, -0.2, 0.1);
        s.camera.target = Vec3(0.0, 0.0, -5.0);
        s.lights = {ambientLight(Color(1.0))};
        Object room = sphere(Vec3(0.0), 10.0);
        room.material = matte(Color(a), Color(e));
        s.objects = {room};
        const int passes = 64;
        const auto t = traced(s, small(16, 12), passes);
        const double expected = e * (1.0 - std::pow(a, bounces + 1)) / (1.0 - a);
        const auto px = coveredPixels(*t);
        ASSERT_EQ(px.size(), 16u * 12u);  // closed: every camera ray meets the room
        double sum = 0.0;
        for (auto [i, j] : px) {
            const Color c = radianceAt(*t, i, j);
            if (bounces <= 2) {
                ASSERT_NEAR(c.x, expected, 1e-12) << "B " << bounces;
            }
            sum += c.x;
        }
        const double mean = sum / double(px.size());
        // 16·12·64 paths; the per-path spread is below e·a³·4 (a roulette survivor's weight).
        const double standardError = t->stats().noise / std::sqrt(double(px.size()));
        EXPECT_NEAR(mean, expected, 5.0 * standardError + 1e-12) << "B " << bounces;
    }
}

// k_d = 1 with 64 bounces: no roulette (β stays 1), L = e (B + 1) exactly: bounded, no energy
// beyond the closed form.
TEST(PathTracerFurnace, aWhiteEnclosureWithSixtyFourBouncesAddsExactlyBPlusOneTimesTheEmission)
{
    Scene s = globalScene(64);
    s.camera.eye = Vec3(0.0);
    s.camera.target = Vec3(0.0, 0.0, -1.0);
    s.lights = {ambientLight(Color(1.0))};
    Object room = sphere(Vec3(0.0), 3.0);
    room.material = matte(Color(1.0), Color(0.01));
    s.objects = {room};
    const auto t = traced(s, small(8, 6), 4);
    for (auto [i, j] : coveredPixels(*t))
        ASSERT_NEAR(radianceAt(*t, i, j).y, 0.01 * 65.0, 1e-12);
    EXPECT_EQ(t->stats().nonFinitePaths, 0);
}

// A perfect mirror (k_d = 0) in a uniform environment: L = k_m ⊙ E on every pixel it covers.
TEST(PathTracerMirror, aMirrorReflectsTheEnvironmentTimesKm)
{
    const Color E(1.0, 0.5, 2.0), km(0.8, 0.5, 0.3);
    for (auto kind : {core::GeometryKind::Sphere, core::GeometryKind::Cube}) {
        Scene s = globalScene(1, E);
        Object o = sphere(Vec3(0.0), 1.0);
        o.geometry.kind = kind;
        o.transform.rotateDeg = Vec3(20.0, 30.0, 0.0);
        o.material = matte(Color(0.0));
        o.material.km = km;
        s.objects = {o};
        const auto t = traced(s, small(20, 16), 2);
        const auto px = coveredPixels(*t);
        ASSERT_GT(px.size(), 20u);
        for (auto [i, j] : px) {
            const Color c = radianceAt(*t, i, j);
            for (int k = 0; k < 3; ++k)
                ASSERT_NEAR(c[k], km[k] * E[k], 1e-12);
        }
    }
}

// Two facing mirrors (k_m = 1) with an ambient term e: the path bounces between them and ends at
// depth B with L = e (B + 1); no path escapes, none diverges.
TEST(PathTracerMirror, twoFacingMirrorsEndThePathAtBouncesWithBPlusOneTimesTheLocalTerm)
{
    for (int bounces : {0, 5, 64}) {
        Scene s = globalScene(bounces, Color(100.0));
        s.camera.eye = Vec3(0.0, 0.0, 0.0);
        s.camera.target = Vec3(0.0, -1.0, 0.05);
        s.camera.up = Vec3(0.0, 0.0, 1.0);
        s.camera.fovYDeg = 10.0;
        s.lights = {ambientLight(Color(1.0))};
        Object lower = plane(Vec3(0.0, -1.0, 0.0), Vec3(0.0), 1e6);
        Object upper = plane(Vec3(0.0, 1.0, 0.0), Vec3(0.0), 1e6);
        for (Object *o : {&lower, &upper}) {
            o->material = matte(Color(0.0), Color(0.02));
            o->material.km = Color(1.0);
        }
        s.objects = {lower, upper};
        const auto t = traced(s, small(4, 4), 1);
        for (int j = 0; j < 4; ++j)
            for (int i = 0; i < 4; ++i)
                ASSERT_NEAR(radianceAt(*t, i, j).x, 0.02 * (bounces + 1), 1e-12) << bounces;
        EXPECT_EQ(t->stats().nonFinitePaths, 0);
    }
}

// ---- bounces = 0 is the shadowed local model ---------------------------------------------------

Scene litScene()
{
    Scene s = core::ballScene();
    Object floor = plane(Vec3(0.0, -1.0, 0.0), Vec3(0.0), 4.0);
    floor.material = matte(Color(0.6, 0.6, 0.5), Color(0.1));
    Object box = sphere(Vec3(1.3, -0.5, -0.8), 0.5);
    box.geometry.kind = core::GeometryKind::Cube;
    box.transform.rotateDeg = Vec3(0.0, 30.0, 0.0);
    s.objects.push_back(floor);
    s.objects.push_back(box);
    Light spot;
    spot.type = LightType::Spot;
    spot.position = Vec3(-1.0, 3.0, 1.0);
    spot.direction = Vec3(0.3, -1.0, -0.2);
    spot.cutoffDeg = 35.0;
    spot.exponent = 4.0;
    spot.intensity = Color(0.6, 0.5, 0.4);
    Light sun;
    sun.type = LightType::Directional;
    sun.direction = Vec3(-1.0, -2.0, -0.5);
    sun.intensity = Color(0.3);
    s.lights.push_back(spot);
    s.lights.push_back(sun);
    return s;
}

TEST(PathTracerLocal, bouncesZeroEqualsTheCpuRendererWithEveryLightShadowed)
{
    for (auto reflection : {core::Reflection::Phong, core::Reflection::BlinnPhong}) {
        Scene s = litScene();
        s.shading.reflection = reflection;
        s.illumination.model = core::IlluminationModel::Global;
        s.illumination.bounces = 0;
        s.objects[0].material.km = Color(0.9);  // km and kd do not matter at B = 0
        Scene local = s;
        for (Light &l : local.lights)
            l.shadows = true;
        core::CpuRenderOptions ro;
        ro.width = 64;
        ro.height = 48;
        const core::Image expected = core::renderCpu(local, ro);
        const auto t = traced(s, small(64, 48), 1);
        const core::Image got = t->image();
        int shadowed = 0;
        for (int j = 0; j < 48; ++j)
            for (int i = 0; i < 64; ++i)
                for (int k = 0; k < 4; ++k)
                    ASSERT_NEAR(got.pixel(i, j)[k], expected.pixel(i, j)[k], 1e-6) << i << "," << j;
        // … and shadows are there: the unshadowed image differs.
        Scene unshadowed = local;
        for (Light &l : unshadowed.lights)
            l.shadows = false;
        const core::Image plain = core::renderCpu(unshadowed, ro);
        for (size_t k = 0; k < plain.rgba.size(); ++k)
            shadowed += std::abs(plain.rgba[k] - expected.rgba[k]) > 1e-3f;
        EXPECT_GT(shadowed, 20);
    }
}

// With a sphere light the local term's V is sampled (one cone direction a path): its mean
// converges to the CPU renderer's V.
TEST(PathTracerLocal, bouncesZeroWithASphereLightConvergesToTheCpuRenderersSoftShadow)
{
    Scene s = litScene();
    s.lights[1].radius = 0.6;
    s.illumination.model = core::IlluminationModel::Global;
    s.illumination.bounces = 0;
    Scene local = s;
    for (Light &l : local.lights)
        l.shadows = true;
    core::CpuRenderOptions ro;
    ro.width = 32;
    ro.height = 24;
    const core::Image expected = core::renderCpu(local, ro);
    const auto t = traced(s, small(32, 24), 256);
    const core::Image got = t->image();
    double se = 0.0;
    for (size_t k = 0; k < got.rgba.size(); ++k)
        if (k % 4 != 3)
            se += std::pow(double(got.rgba[k]) - double(expected.rgba[k]), 2);
    const double rmse = std::sqrt(se / double(got.rgba.size() * 3 / 4));
    EXPECT_LT(rmse, 3.0 * t->stats().noise + 1.0 / 255.0);
    EXPECT_GT(t->stats().noise, 0.0);  // sampled: there is noise, and it is small
    EXPECT_LT(t->stats().noise, 0.02);
}

// ---- determinism, noise, progress, cancel -----------------------------------------------------

Scene cornell()
{
    Scene s = globalScene(4);
    s.camera.eye = Vec3(0.0, 0.0, 3.4);
    s.camera.target = Vec3(0.0);
    Object floor = plane(Vec3(0.0, -1.0, 0.0), Vec3(0.0), 1.0);
    Object ceiling = plane(Vec3(0.0, 1.0, 0.0), Vec3(180.0, 0.0, 0.0), 1.0);
    Object back = plane(Vec3(0.0, 0.0, -1.0), Vec3(90.0, 0.0, 0.0), 1.0);
    Object left = plane(Vec3(-1.0, 0.0, 0.0), Vec3(0.0, 0.0, -90.0), 1.0);
    Object right = plane(Vec3(1.0, 0.0, 0.0), Vec3(0.0, 0.0, 90.0), 1.0);
    for (Object *o : {&floor, &ceiling, &back})
        o->material = matte(Color(0.7));
    left.material = matte(Color(0.7, 0.1, 0.1));
    right.material = matte(Color(0.1, 0.7, 0.1));
    Object ball = sphere(Vec3(0.3, -0.6, -0.2), 0.4);
    ball.material = matte(Color(0.7));
    s.objects = {floor, ceiling, back, left, right, ball};
    Light lamp;
    lamp.type = LightType::Point;
    lamp.position = Vec3(0.0, 0.9, 0.0);
    lamp.intensity = Color(0.8);
    lamp.radius = 0.05;
    s.lights = {lamp};
    return s;
}

TEST(PathTracerDeterminism, theSameSceneAndSampleCountGiveTheSameImageWhateverTheThreadCount)
{
    const Scene s = cornell();
    std::vector<double> first;
    for (int threads : {1, 2, 0, 3}) {
        PathTraceOptions o = small(24, 18, 8);
        o.threads = threads;
        const auto t = traced(s, o, 8);
        if (first.empty())
            first = t->meanRadiance();
        else
            ASSERT_EQ(t->meanRadiance(), first) << threads << " threads";
    }
    PathTraceOptions other = small(24, 18, 8);
    other.seed = 7;
    EXPECT_NE(traced(s, other, 8)->meanRadiance(), first);  // the seed is the only source of change
}

/// An enabled light of intensity 0 adds nothing to any path, so the image is the same to the
/// bit with it, in front of the other lights or after them: it draws no random numbers.
TEST(PathTracerDeterminism, anEnabledLightOfIntensityZeroLeavesTheNoisePatternUnchanged)
{
    const Scene s = cornell();
    const std::vector<double> plain = traced(s, small(16, 12, 4), 4)->meanRadiance();
    Light dark;
    dark.type = LightType::Point;
    dark.position = Vec3(0.5, 0.5, 0.5);
    dark.intensity = Color(0.0);
    dark.radius = 0.1;
    for (bool first : {true, false}) {
        Scene d = s;
        d.lights.insert(first ? d.lights.begin() : d.lights.end(), dark);
        EXPECT_EQ(traced(d, small(16, 12, 4), 4)->meanRadiance(), plain) << (first ? "first" : "last");
    }
}

/// The RMSE between two renders of n paths per pixel with different seeds: √2 times the RMSE
/// of one against the exact image (the two are independent and unbiased).
double rmseBetweenSeeds(const Scene &s, int w, int h, int n)
{
    PathTraceOptions a = small(w, h, n), b = a;
    b.seed = 99;
    const auto ta = traced(s, a, n), tb = traced(s, b, n);
    double se = 0.0;
    for (size_t k = 0; k < ta->meanRadiance().size(); ++k)
        se += std::pow(ta->meanRadiance()[k] - tb->meanRadiance()[k], 2);
    return std::sqrt(se / double(ta->meanRadiance().size()));
}

// Independent sampling gives an error ∝ 1/√N; the randomised quasi-Monte Carlo sampler
// (core/cpu/qmc.h) falls at least that fast (faster where the integrand is smooth). Both the
// estimate and the measured error between two seeds fall at least 4× from N to 16 N.
TEST(PathTracerNoise, noiseFallsAtLeastLikeOneOverTheSquareRootOfTheSampleCount)
{
    const Scene s = cornell();
    const auto t = std::make_unique<PathTracer>(s, small(20, 16, 256));
    double at16 = 0.0;
    for (int k = 1; k <= 256; ++k) {
        ASSERT_TRUE(t->pass());
        if (k == 16)
            at16 = t->stats().noise;
    }
    const double at256 = t->stats().noise;
    ASSERT_GT(at256, 0.0);
    EXPECT_GT(at16 / at256, 4.0 * 0.85);  // √(256/16), less the estimate's own spread
    EXPECT_GT(rmseBetweenSeeds(s, 20, 16, 4) / rmseBetweenSeeds(s, 20, 16, 64), 4.0 * 0.85);
}

/// RMSE of t's mean against ref's, less ref's own noise (in quadrature).
double errorAgainst(const PathTracer &t, const PathTracer &ref)
{
    double se = 0.0;
    for (size_t k = 0; k < t.meanRadiance().size(); ++k)
        se += std::pow(t.meanRadiance()[k] - ref.meanRadiance()[k], 2);
    const double rmse2 = se / double(t.meanRadiance().size());
    return std::sqrt(std::max(0.0, rmse2 - std::pow(ref.stats().noise, 2)));
}

// The noise shown to the user is the error of the image: the RMSE against a converged render
// (1024 paths per pixel; its own small noise taken out in quadrature). Here the eye is inside
// a lit room (a sphere, a sphere light, two bounces): no edges, every pixel a smooth integral,
// where quasi-Monte Carlo gains most and the spread of single paths would overstate the error
// most (a "stop at noise ≤ e" would then run long). Measured: 1.02 at 8 paths, 1.01 at 64.
TEST(PathTracerNoise, theNoiseEstimateIsTheErrorAgainstTheConvergedImage)
{
    Scene s = globalScene(2);
    s.camera.eye = Vec3(0.5, -0.5, 1.0);
    s.camera.target = Vec3(0.0, 0.0, -3.0);
    Object room = sphere(Vec3(0.0), 3.0);
    room.material = matte(Color(0.6, 0.5, 0.4));
    s.objects = {room};
    Light lamp;
    lamp.type = LightType::Point;
    lamp.position = Vec3(0.5, 1.8, -0.5);
    lamp.intensity = Color(1.0);
    lamp.radius = 0.6;
    s.lights = {lamp};
    const int w = 24, h = 18;
    const auto ref = traced(s, small(w, h, 1024), 1024);
    for (int n : {8, 64}) {
        PathTraceOptions o = small(w, h, n);
        o.seed = 5;
        const auto t = traced(s, o, n);
        EXPECT_NEAR(t->stats().noise / errorAgainst(*t, *ref), 1.0, 0.15) << n << " paths per pixel";
    }
}

// The Cornell box has edges: there the estimate is somewhat high, never low. Its two
// replicates go through different halves of the pixel's cells (§3's stratification), and it
// counts the difference of the two halves at an edge as noise, which the error against the
// converged image (all the cells) does not have. Measured: 1.01 at 8 paths, 1.34 at 64 on this
// coarse 32×24 picture (1.05 on the 160×120 Cornell box of the benchmarks, docs/performance.md).
TEST(PathTracerNoise, atEdgesTheNoiseEstimateErsOnTheHighSide)
{
    const Scene s = cornell();
    const int w = 32, h = 24;
    const auto ref = traced(s, small(w, h, 1024), 1024);
    for (int n : {8, 64}) {
        PathTraceOptions o = small(w, h, n);
        o.seed = 5;
        const auto t = traced(s, o, n);
        const double ratio = t->stats().noise / errorAgainst(*t, *ref);
        EXPECT_GT(ratio, 0.95) << n << " paths per pixel";
        EXPECT_LT(ratio, 1.5) << n << " paths per pixel";
    }
}

// Stratified light samples: at 0 bounces the image is the soft shadow of a sphere light, a
// smooth integral over the light's cone per pixel. Its error falls clearly faster than the
// 1/√N of independent samples (16× the paths: 4× less error); here it falls more than 5×.
TEST(PathTracerNoise, aSoftShadowConvergesFasterThanIndependentSamplesWould)
{
    Scene s = cornell();
    s.illumination.bounces = 0;
    s.lights[0].radius = 0.3;
    const double ratio = rmseBetweenSeeds(s, 40, 30, 4) / rmseBetweenSeeds(s, 40, 30, 64);
    EXPECT_GT(ratio, 5.0);
}

TEST(PathTracerProgress, anImageIsAvailableAfterEveryPassAndTheRenderStopsAtTheSampleCount)
{
    const Scene s = cornell();
    int calls = 0;
    core::PathTraceStats last;
    core::PathTraceStats final;
    const core::Image img =
        core::renderPathTraced(s, small(12, 9, 5), &final, nullptr, [&](const core::PathTraceStats &st) {
            ++calls;
            EXPECT_EQ(st.passes, calls);
            last = st;
        });
    EXPECT_EQ(calls, 5);
    EXPECT_EQ(final.passes, 5);
    EXPECT_EQ(final.paths, 5LL * 12 * 9);
    EXPECT_EQ(img.width, 12);
    PathTracer t(s, small(12, 9, 5));
    const core::Image before = t.image();  // the background before any pass
    EXPECT_EQ(before.pixel(5, 5)[3], 0.0f);
    ASSERT_TRUE(t.pass());
    EXPECT_GT(t.image().pixel(5, 5)[3], 0.0f);
}

TEST(PathTracerCancel, aCancelledPassLeavesTheImageAndTheCountsAsTheyWere)
{
    const Scene s = cornell();
    PathTracer t(s, small(16, 12, 4));
    ASSERT_TRUE(t.pass());
    const std::vector<double> before = t.meanRadiance();
    std::atomic<bool> cancel {true};
    EXPECT_FALSE(t.pass(&cancel));
    EXPECT_EQ(t.stats().passes, 1);
    EXPECT_EQ(t.meanRadiance(), before);
    cancel = false;
    EXPECT_TRUE(t.pass(&cancel));
    EXPECT_EQ(t.stats().passes, 2);
    // renderPathTraced with a cancel raised from its own progress callback stops after that pass.
    core::PathTraceStats st;
    std::atomic<bool> stop {false};
    core::renderPathTraced(s, small(16, 12, 50), &st, &stop, [&](const core::PathTraceStats &p) {
        if (p.passes == 3)
            stop = true;
    });
    EXPECT_EQ(st.passes, 3);
}

TEST(PathTracerStrata, theCellOrderIsAPermutationThatSpreadsTheFirstCells)
{
    for (int n : {1, 2, 3, 4, 5, 16, 17, 64, 100, 4096}) {
        const std::vector<int> order = core::stratumOrder(n);
        ASSERT_EQ(order.size(), size_t(n));
        EXPECT_EQ(std::set<int>(order.begin(), order.end()).size(), size_t(n));
        EXPECT_EQ(*std::max_element(order.begin(), order.end()), n - 1);
    }
    // The first two of 64 cells are far apart (not two neighbours of the top row).
    const auto cells = core::stratifiedSamples(64);
    const auto order = core::stratumOrder(64);
    const glm::dvec2 d = cells[size_t(order[1])] - cells[size_t(order[0])];
    EXPECT_GT(glm::length(d), 0.3);
}

// ---- colour bleed, which no ambient term gives ------------------------------------------------

TEST(PathTracerInterreflection, aRedWallBleedsRedOntoTheWhiteFloorBesideIt)
{
    const Scene s = cornell();
    Scene local = s;
    local.illumination.bounces = 0;
    const int w = 40, h = 30;
    const auto g = traced(s, small(w, h, 64), 64);
    const auto l = traced(local, small(w, h, 1), 1);
    // The floor near the red (left) wall and near the green (right) wall, low in the picture.
    const Color nearRed = radianceAt(*g, 9, 26), nearGreen = radianceAt(*g, 30, 26);
    EXPECT_GT(nearRed.x - nearRed.y, 0.02);
    EXPECT_GT(nearGreen.y - nearGreen.x, 0.02);
    EXPECT_GT(nearRed.x, nearGreen.x);
    const Color localRed = radianceAt(*l, 9, 26);
    EXPECT_NEAR(localRed.x, localRed.y, 1e-12);  // the local model: white floor stays white
}

// ---- numerics: no NaN or infinity reaches a pixel ---------------------------------------------

TEST(PathTracerNumerics, theNonFiniteCounterStaysZeroAtTheExtremes)
{
    struct Case
    {
        const char *name;
        std::function<void(Scene &)> edit;
    };
    const std::vector<Case> cases = {
        {"alpha 0",
         [](Scene &s) {
             s.objects[5].material.shininess = 0.0;
             s.objects[5].material.ks = Color(0.5);
         }},
        {"alpha 1e6",
         [](Scene &s) {
             s.objects[5].material.shininess = 1e6;
             s.objects[5].material.ks = Color(0.5);
         }},
        {"light on a surface",
         [](Scene &s) {
             s.lights[0].position = Vec3(0.0, 1.0, 0.0);
             s.lights[0].attenuation = Vec3(0.0, 0.0, 1.0);
         }},
        {"light inside the ball", [](Scene &s) { s.lights[0].position = Vec3(0.3, -0.6, -0.2); }},
        {"spot with a zero axis",
         [](Scene &s) {
             s.lights[0].type = LightType::Spot;
             s.lights[0].cutoffDeg = 30.0;
             s.lights[0].direction = Vec3(0.0);
         }},
        {"zero scale", [](Scene &s) { s.objects[5].transform.scale = Vec3(0.0); }},
        {"huge environment",
         [](Scene &s) {
             s.objects.resize(1);
             s.illumination.environment = Color(1e300);
         }},
        {"huge light", [](Scene &s) { s.lights[0].intensity = Color(1e300); }},
        {"kd 1 and km 1, 64 bounces",
         [](Scene &s) {
             s.illumination.bounces = 64;
             for (Object &o : s.objects) {
                 o.material.kd = Color(1.0);
                 o.material.km = Color(1.0);
             }
         }},
        {"eye inside the ball",
         [](Scene &s) {
             s.camera.eye = Vec3(0.3, -0.6, -0.2);
             s.camera.target = Vec3(0.0, -0.6, -1.0);
         }},
        {"grazing view of the floor",
         [](Scene &s) {
             s.camera.eye = Vec3(0.0, -1.0 + 1e-9, 0.9);
             s.camera.target = Vec3(0.0, -1.0 + 1e-9, -1.0);
         }},
    };
    for (const Case &c : cases) {
        Scene s = cornell();
        c.edit(s);
        const auto t = traced(s, small(16, 12, 4), 4);
        EXPECT_EQ(t->stats().nonFinitePaths, 0) << c.name;
        for (double x : t->meanRadiance())
            ASSERT_TRUE(std::isfinite(x)) << c.name;
        for (float x : t->image().rgba)
            ASSERT_TRUE(std::isfinite(x)) << c.name;
    }
}

/// The two scenes of issue 30 that dropped paths: a mirror ball (km 2) under an environment of
/// 1e308, and a light of 1e308 on a kd of 1e308 with attenuation 1e-308. Every path has a
/// finite value (a radiance beyond the largest double is that double, which clamps to 1), so
/// the ball is white, as the local renderer draws it, not the background.
TEST(PathTracerNumerics, radianceBeyondTheLargestDoubleIsKeptAndClampsToOneNotDropped)
{
    Scene mirror = globalScene(4, Color(1e308));
    mirror.camera.eye = Vec3(0.0, 0.0, 3.0);
    mirror.camera.target = Vec3(0.0);
    Object ball = sphere(Vec3(0.0), 1.0);
    ball.material = matte(Color(0.0));
    ball.material.km = Color(2.0);
    mirror.objects = {ball};
    mirror.lights = {ambientLight(Color(0.1))};

    Scene hot = globalScene(4);
    hot.camera = mirror.camera;
    Object hotBall = sphere(Vec3(0.0), 1.0);
    hotBall.material = matte(Color(1e308));
    hotBall.material.km = Color(0.5);
    Object floor = plane(Vec3(0.0, -1.0, 0.0), Vec3(0.0), 5.0);
    floor.material = matte(Color(0.5, 0.0, 0.2));  // zero channels: 0 · (1e308 · 1e308) must stay 0
    hot.objects = {hotBall, floor};
    Light lamp;
    lamp.type = LightType::Point;
    lamp.position = Vec3(1.0, 2.0, 2.0);
    lamp.intensity = Color(1e308);
    lamp.attenuation = Vec3(1e-308, 0.0, 0.0);
    hot.lights = {lamp};

    for (const Scene *s : {&mirror, &hot}) {
        const auto t = traced(*s, small(16, 16, 4), 4);
        EXPECT_EQ(t->stats().nonFinitePaths, 0);
        for (double x : t->meanRadiance())
            ASSERT_TRUE(std::isfinite(x));
        const core::Image image = t->image();
        const float *centre = image.pixel(8, 8);
        EXPECT_EQ(centre[0], 1.0f);
        EXPECT_EQ(centre[1], 1.0f);
        EXPECT_EQ(centre[2], 1.0f);
        EXPECT_EQ(centre[3], 1.0f);
    }
}

}  // namespace

namespace {

/// The Global view's bounded accumulation (core::PathTraceRows, one path a pixel a pass, into
/// core::ReplicateMeans) against PathTracer's passes over the same scene and sequence.
TEST(PathTracerBoundedMemory, replicateMeansOfOnePathPassesAreThePathTracersMeansIn24BytesAPixel)
{
    const Scene s = cornell();
    const PathTraceOptions o = small(20, 15, 7);
    std::unique_ptr<PathTracer> t = traced(s, o, 7);
    const core::PathTraceRows rows(s, o);
    core::ReplicateMeans means(20, 15);
    for (int k = 0; k < 7; ++k) {
        const core::PathTraceStats st =
            rows.trace(k, 1, [&](int j, const double *rgb, const float *) { means.addRow(k, j, rgb); });
        ASSERT_EQ(st.passes, 1);
        means.finishPass();
    }
    EXPECT_EQ(means.passes(), 7);
    EXPECT_EQ(means.bytes(), size_t(24) * 20 * 15);
    const std::vector<double> &exact = t->meanRadiance();
    for (size_t x = 0; x < exact.size(); ++x)
        EXPECT_NEAR(means.mean(x / 3, int(x % 3)), exact[x], 1e-6 * std::max(1.0, std::abs(exact[x]))) << x;
    const double noise = t->stats().noise;
    ASSERT_GT(noise, 0.0);
    EXPECT_NEAR(means.noise(), noise, 1e-4 * noise);
}

}  // namespace
