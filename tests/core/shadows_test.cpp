// CONTRACT §4: the visibility V of finite-size lights in the exact CPU renderer
// (core/cpu/shadows), against closed forms, and its effect on rendered pixels.
#include "core/cpu/cpurenderer.h"
#include "core/cpu/raycast.h"
#include "core/cpu/shadows.h"
#include "core/model/mesh.h"
#include "core/model/phongshading.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>

namespace {

using core::Light;
using core::LightType;
using core::Object;
using core::Scene;
using core::ShadowTracer;
using core::Vec3;
using core::VisibilityMethod;

constexpr double kPi = std::numbers::pi;
const Vec3 kUp(0.0, 1.0, 0.0);

Object sphere(Vec3 centre, double r, std::string name = "ball")
{
    Object o;
    o.name = std::move(name);
    o.geometry.kind = core::GeometryKind::Sphere;
    o.transform.translate = centre;
    o.transform.scale = Vec3(r);
    return o;
}

Object floorPlane(double y = 0.0, double half = 50.0)
{
    Object o;
    o.name = "floor";
    o.geometry.kind = core::GeometryKind::Plane;
    o.transform.translate = Vec3(0.0, y, 0.0);
    o.transform.scale = Vec3(half, 1.0, half);
    return o;
}

Light sphereLight(Vec3 position, double radius)
{
    Light l;
    l.type = LightType::Point;
    l.position = position;
    l.radius = radius;
    l.shadows = true;
    return l;
}

/// The test scene of the similar-triangles laws, scaled by `k`: a sphere light of radius 0.3k at
/// height 6k, a sphere of radius 0.5k at height 2k, the floor y = 0 (object 1).
struct Umbra
{
    double k;
    Scene scene;
    Light light;
    explicit Umbra(double scale) : k(scale)
    {
        scene.objects = {sphere(Vec3(0.0, 2.0 * k, 0.0), 0.5 * k), floorPlane(0.0, 50.0 * k)};
        light = sphereLight(Vec3(0.0, 6.0 * k, 0.0), 0.3 * k);
        scene.lights = {light};
    }
    // Similar triangles on the common tangent cones of the two spheres (centres L = 4k apart):
    // the internal cone's apex divides L in the ratio R : r (4.5k above the floor), its
    // half-angle has sine (R + r)/L; the external cone's apex lies r·L/(r − R) = 10k above the
    // occluder (12k above the floor), its sine (r − R)/L.
    double penumbraRadius() const { return 4.5 * k * std::tan(std::asin(0.8 / 4.0)); }
    double umbraRadius() const { return 12.0 * k * std::tan(std::asin(0.2 / 4.0)); }
};

double floorV(const ShadowTracer &t, const Umbra &u, double rho, VisibilityMethod *method = nullptr)
{
    const core::VisibilityResult r = t.visibility(u.light, Vec3(rho, 0.0, 0.0), kUp, 1, 1e-3);
    if (method)
        *method = r.method;
    return r.v;
}

TEST(ShadowCaps, capIntersectionIsTheSmallerCapWhenNestedZeroWhenApartAndHalfForTwoHemispheresAtRightAngles)
{
    EXPECT_NEAR(core::capIntersectionSolidAngle(0.3, 0.1, 0.05), core::capSolidAngle(0.1), 1e-15);
    EXPECT_EQ(core::capIntersectionSolidAngle(0.3, 0.1, 0.41), 0.0);
    // Two hemispheres whose poles are 90° apart meet in a lune of a quarter sphere.
    EXPECT_NEAR(core::capIntersectionSolidAngle(kPi / 2, kPi / 2, kPi / 2), kPi, 1e-12);
    // A cap against a hemisphere through its centre: exactly half of it.
    EXPECT_NEAR(core::capIntersectionSolidAngle(0.4, kPi / 2, kPi / 2), 0.5 * core::capSolidAngle(0.4),
                1e-12);
    EXPECT_NEAR(core::capSolidAngle(kPi), 4.0 * kPi, 1e-12);
}

TEST(ShadowCaps, capIntersectionAgreesWithMonteCarloOverTheSphere)
{
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (int trial = 0; trial < 5; ++trial) {
        const double a1 = 0.2 + 1.2 * u(rng), a2 = 0.2 + 1.2 * u(rng), g = 2.0 * u(rng);
        const Vec3 c1(0, 0, 1), c2(std::sin(g), 0, std::cos(g));
        const int n = 400000;
        int in = 0;
        std::mt19937_64 r2(trial);
        for (int i = 0; i < n; ++i) {
            const double z = 2.0 * u(r2) - 1.0, phi = 2.0 * kPi * u(r2);
            const double s = std::sqrt(1 - z * z);
            const Vec3 w(s * std::cos(phi), s * std::sin(phi), z);
            in += (glm::dot(w, c1) >= std::cos(a1) && glm::dot(w, c2) >= std::cos(a2)) ? 1 : 0;
        }
        const double mc = 4.0 * kPi * in / n;
        EXPECT_NEAR(core::capIntersectionSolidAngle(a1, a2, g), mc, 4.0 * kPi * 3e-3)
            << a1 << " " << a2 << " " << g;
    }
}

TEST(ShadowVisibility, umbraAndPenumbraRadiiOfASphereBetweenASphereLightAndAPlaneMatchSimilarTriangles)
{
    const Umbra u(1.0);
    const ShadowTracer t(u.scene, nullptr);
    const double ru = u.umbraRadius(), rp = u.penumbraRadius();
    VisibilityMethod m {};
    EXPECT_EQ(floorV(t, u, 0.0, &m), 0.0);
    EXPECT_EQ(m, VisibilityMethod::ClosedForm);
    EXPECT_EQ(floorV(t, u, ru * (1 - 1e-6)), 0.0);
    EXPECT_GT(floorV(t, u, ru * (1 + 1e-4)), 0.0);
    EXPECT_LT(floorV(t, u, rp * (1 - 1e-4)), 1.0);
    EXPECT_EQ(floorV(t, u, rp * (1 + 1e-6)), 1.0);
    // V grows monotonically across the penumbra.
    double last = 0.0;
    for (int i = 0; i <= 50; ++i) {
        const double v = floorV(t, u, ru + (rp - ru) * i / 50.0);
        EXPECT_GE(v, last - 1e-12);
        last = v;
    }
}

TEST(ShadowVisibility, closedFormAgreesWithHighCountSamplingAcrossThePenumbra)
{
    const Umbra u(1.0);
    const ShadowTracer t(u.scene, nullptr);
    for (int i = 0; i <= 12; ++i) {
        const double rho = u.umbraRadius() + (u.penumbraRadius() - u.umbraRadius()) * i / 12.0;
        const double exact = floorV(t, u, rho);
        const double sampled = t.sampledVisibility(u.light, Vec3(rho, 0, 0), kUp, 1, 65536);
        EXPECT_NEAR(sampled, exact, 1e-3) << rho;
    }
}

/// The visible fraction of a sphere light (centre at height d above p, radius R) when the
/// horizontal plane y = s (d − R < s < d) hides what lies above it: the light's near side
/// below the plane is the cap θ ≤ θ* with cos θ* (d cos θ* − √(R² − d² sin² θ*)) = s.
double planeCutV(double d, double R, double s)
{
    const double alpha = std::asin(R / d);
    auto height = [&](double th) {
        return std::cos(th) *
               (d * std::cos(th) - std::sqrt(std::max(0.0, R * R - d * d * std::sin(th) * std::sin(th))));
    };
    double lo = 0.0, hi = alpha;
    for (int i = 0; i < 200; ++i) {
        const double mid = 0.5 * (lo + hi);
        (height(mid) < s ? lo : hi) = mid;
    }
    return (1.0 - std::cos(lo)) / (1.0 - std::cos(alpha));
}

TEST(ShadowVisibility, aPlaneCuttingTheLightHidesTheCapBeyondItWithinTheAskedTolerance)
{
    Scene s;
    s.objects = {floorPlane(3.5, 100.0)};
    const Light l = sphereLight(Vec3(0, 4, 0), 1.0);
    s.lights = {l};
    const ShadowTracer t(s, nullptr);
    const double exact = planeCutV(4.0, 1.0, 3.5);
    ASSERT_GT(exact, 0.05);
    ASSERT_LT(exact, 0.95);
    for (double tol : {0.05, 0.01, 0.9 / 255.0, 1e-3}) {
        const core::VisibilityResult r = t.visibility(l, Vec3(0, 0, 0), kUp, -1, tol);
        EXPECT_EQ(r.method, VisibilityMethod::Sampled);
        EXPECT_NEAR(r.v, exact, tol) << "tolerance " << tol << " samples " << r.samples;
    }
}

TEST(ShadowVisibility, visibilityIsOneWithNoOccluderAndTheRenderIsUnchanged)
{
    Scene s = core::ballScene();  // one sphere, an ambient and a point light
    for (Light &l : s.lights)
        l.shadows = true;
    const ShadowTracer t(s, nullptr);
    const core::VisibilityResult r =
        t.visibility(sphereLight(Vec3(0, 5, 0), 0.5), Vec3(3, 0, 0), kUp, -1, 1e-3);
    EXPECT_EQ(r.v, 1.0);
    EXPECT_EQ(r.method, VisibilityMethod::NoOccluder);
    // A hard light on a lone sphere: nothing but the sphere itself, which hides no lit point.
    core::CpuRenderOptions o;
    o.width = 64;
    o.height = 48;
    const core::Image shadowed = core::renderCpu(s, o);
    for (Light &l : s.lights)
        l.shadows = false;
    const core::Image plain = core::renderCpu(s, o);
    EXPECT_EQ(shadowed.rgba, plain.rgba);
}

TEST(ShadowVisibility, anObjectThatDoesNotCastShadowsHidesNothing)
{
    Umbra u(1.0);
    u.scene.objects[0].castsShadows = false;
    const ShadowTracer t(u.scene, nullptr);
    EXPECT_EQ(floorV(t, u, 0.0), 1.0);
    Light hard = u.light;
    hard.radius = 0.0;
    EXPECT_EQ(t.visibility(hard, Vec3(0, 0, 0), kUp, 1, 1e-3).v, 1.0);
}

TEST(ShadowVisibility, aSphereShadowsItsOwnFarSideAndHalfOfALightOnItsTangentPlane)
{
    Scene s;
    s.objects = {sphere(Vec3(0.0), 1.0)};
    const ShadowTracer t(s, nullptr);
    // Hard: from the far side, the segment to the light crosses the sphere itself.
    EXPECT_TRUE(t.occluded(Vec3(0, -1, 0), kUp, 9.0, 0));
    EXPECT_FALSE(t.occluded(Vec3(0, 1, 0), kUp, 9.0, 0));  // the start itself does not count
    // A sphere light centred on the tangent plane at p: its lower half lies inside the body.
    const Light l = sphereLight(Vec3(1, 5, 0), 0.8);
    const core::VisibilityResult r = t.visibility(l, Vec3(1, 0, 0), Vec3(1, 0, 0), 0, 1e-3);
    EXPECT_EQ(r.method, VisibilityMethod::ClosedForm);
    EXPECT_NEAR(r.v, 0.5, 1e-12);
    EXPECT_NEAR(t.sampledVisibility(l, Vec3(1, 0, 0), Vec3(1, 0, 0), 0, 16384), 0.5, 2e-3);
}

TEST(ShadowVisibility, selfShadowTogetherWithAnotherSphereAgreesWithSampling)
{
    Scene s;
    s.objects = {sphere(Vec3(0.0), 1.0), sphere(Vec3(1.6, 2.0, 0.0), 0.5, "other")};
    const ShadowTracer t(s, nullptr);
    const Light l = sphereLight(Vec3(2, 6, 0), 1.5);
    for (double ang : {0.2, 0.35, 0.5}) {
        const Vec3 n(std::cos(ang), std::sin(ang), 0.0);
        const core::VisibilityResult r = t.visibility(l, n, n, 0, 1e-4);
        const double ref = t.sampledVisibility(l, n, n, 0, 65536);
        EXPECT_NEAR(r.v, ref, 2e-3) << ang << " method " << int(r.method);
    }
}

TEST(ShadowVisibility, radiusToZeroGivesTheHardShadow)
{
    Umbra u(1.0);
    const ShadowTracer t(u.scene, nullptr);
    Light hard = u.light;
    hard.radius = 0.0;
    Light tiny = u.light;
    tiny.radius = 1e-9;
    // The hard shadow's edge: the line from the light's centre tangent to the occluder.
    const double edge = 6.0 * std::tan(std::asin(0.5 / 4.0));
    for (int i = 0; i <= 40; ++i) {
        const double rho = 2.0 * edge * i / 40.0;
        if (std::abs(rho - edge) < 1e-3)
            continue;
        const Vec3 p(rho, 0, 0);
        const core::VisibilityResult h = t.visibility(hard, p, kUp, 1, 1e-3);
        EXPECT_EQ(h.method, VisibilityMethod::Segment);
        EXPECT_EQ(h.v, rho < edge ? 0.0 : 1.0) << rho;
        EXPECT_EQ(t.visibility(tiny, p, kUp, 1, 1e-3).v, h.v) << rho;
    }
}

TEST(ShadowVisibility, aHugeLightStaysWithinZeroAndOneAndAgreesWithSampling)
{
    Scene s;
    s.objects = {sphere(Vec3(0, 1e6, 0), 2e5), floorPlane(0.0, 1e8)};
    const Light l = sphereLight(Vec3(0, 2e12, 0), 1e12);  // a 60° cone
    s.lights = {l};
    const ShadowTracer t(s, nullptr);
    for (double x : {0.0, 3e5, 1e6, 3e6}) {
        const core::VisibilityResult r = t.visibility(l, Vec3(x, 0, 0), kUp, 1, 1e-3);
        ASSERT_TRUE(std::isfinite(r.v));
        EXPECT_GE(r.v, 0.0);
        EXPECT_LE(r.v, 1.0);
        EXPECT_NEAR(r.v, t.sampledVisibility(l, Vec3(x, 0, 0), kUp, 1, 65536), 2e-3) << x;
    }
    // A light far larger than the scene, with every point within its radius: V = 1.
    EXPECT_EQ(t.visibility(sphereLight(Vec3(0, 1, 0), 1e30), Vec3(0, 0, 0), kUp, 1, 1e-3).v, 1.0);
}

TEST(ShadowVisibility, aLightInsideAnObjectIsHiddenFromEveryPointOutside)
{
    Scene s;
    s.objects = {sphere(Vec3(0, 3, 0), 1.0), floorPlane()};
    const ShadowTracer t(s, nullptr);
    for (double R : {0.0, 0.2, 0.9}) {
        const Light l = sphereLight(Vec3(0, 3, 0), R);
        for (double x : {0.0, 2.0, 10.0})
            EXPECT_EQ(t.visibility(l, Vec3(x, 0, 0), kUp, 1, 1e-3).v, 0.0) << R << " " << x;
    }
}

TEST(ShadowVisibility, pointsWithinTheLightsRadiusSeeAllOfIt)
{
    Umbra u(1.0);
    Light big = u.light;
    big.radius = 7.0;  // the floor's centre lies inside the light (d = 6)
    const ShadowTracer t(u.scene, nullptr);
    const core::VisibilityResult r = t.visibility(big, Vec3(0, 0, 0), kUp, 1, 1e-3);
    EXPECT_EQ(r.v, 1.0);
    EXPECT_EQ(r.method, VisibilityMethod::NoOccluder);
    big.radius = 6.0;  // d = R exactly
    EXPECT_EQ(t.visibility(big, Vec3(0, 0, 0), kUp, 1, 1e-3).v, 1.0);
}

TEST(ShadowVisibility, aGrazingReceiverHasNoAcneAndNoNaN)
{
    Scene s;
    s.objects = {floorPlane(), sphere(Vec3(0, 1, 0), 1.0)};
    const ShadowTracer t(s, nullptr);
    std::mt19937_64 rng(3);
    std::uniform_real_distribution<double> u(-40.0, 40.0);
    for (double elevationDeg : {1e-4, 0.01, 1.0}) {
        Light dir;
        dir.type = LightType::Directional;
        dir.shadows = true;
        const double e = elevationDeg * kPi / 180.0;
        dir.direction = Vec3(-std::cos(e), -std::sin(e), 0.0);
        for (int i = 0; i < 200; ++i) {
            const Vec3 p(u(rng), 0.0, 50.0 * (i % 2 ? 1 : -1) * (0.1 + 0.8 * (i / 200.0)));
            EXPECT_EQ(t.visibility(dir, p, kUp, 0, 1e-3).v, 1.0)
                << p.x << " " << p.z;  // the plane never hides itself
        }
        // Lit points of the sphere (n·l > 1e-6) see the light: no self-intersection at the start.
        for (int i = 0; i < 200; ++i) {
            const double a = 2.0 * kPi * i / 200.0;
            const Vec3 n(std::cos(a), std::sin(a), 0.0);
            if (glm::dot(n, -dir.direction) > 1e-6 && n.y > -0.5) {
                EXPECT_EQ(t.visibility(dir, Vec3(0, 1, 0) + n, n, 1, 1e-3).v, 1.0) << a;
            }
        }
        dir.angularDiameterDeg = 0.53;
        const double v = t.visibility(dir, Vec3(5, 0, 0), kUp, 0, 1e-3).v;
        EXPECT_TRUE(v >= 0.0 && v <= 1.0);
    }
}

TEST(ShadowVisibility, aCasterTouchingItsReceiverLeavesNoLightAtTheContact)
{
    Scene s;
    s.objects = {sphere(Vec3(0, 1, 0), 1.0), floorPlane()};
    const ShadowTracer t(s, nullptr);
    const Light hard = sphereLight(Vec3(0.5, 5, 0.3), 0.0);
    const Light soft = sphereLight(Vec3(0.5, 5, 0.3), 0.5);
    for (double rho : {0.0, 1e-9, 1e-6, 1e-3, 0.05}) {
        EXPECT_EQ(t.visibility(hard, Vec3(rho, 0, 0), kUp, 1, 1e-3).v, 0.0) << rho;
        EXPECT_LT(t.visibility(soft, Vec3(rho, 0, 0), kUp, 1, 1e-3).v, 1e-3) << rho;
    }
}

TEST(ShadowVisibility, scenesAtOneThousandthAndTenThousandUnitsCastTheSameShadows)
{
    const Umbra unit(1.0);
    const ShadowTracer tu(unit.scene, nullptr);
    for (double k : {1e-3, 1e4}) {
        const Umbra u(k);
        const ShadowTracer t(u.scene, nullptr);
        for (int i = 0; i <= 20; ++i) {
            const double rho = 1.2 * unit.penumbraRadius() * i / 20.0;
            EXPECT_NEAR(floorV(t, u, rho * k), floorV(tu, unit, rho), 1e-9) << k << " " << rho;
        }
        // Hard shadows at both scales: inside and outside the tangent line's edge.
        Light hard = u.light;
        hard.radius = 0.0;
        EXPECT_EQ(t.visibility(hard, Vec3(0.5 * k, 0, 0), kUp, 1, 1e-3).v, 0.0);
        EXPECT_EQ(t.visibility(hard, Vec3(1.0 * k, 0, 0), kUp, 1, 1e-3).v, 1.0);
    }
}

TEST(ShadowVisibility, noNaNAnywhereForRandomScenesLightsAndPoints)
{
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<double> u(-3.0, 3.0), pos(0.0, 2.0);
    for (int trial = 0; trial < 20; ++trial) {
        Scene s;
        s.objects = {sphere(Vec3(u(rng), pos(rng), u(rng)), 0.2 + pos(rng)), floorPlane()};
        Object cube;
        cube.geometry.kind = core::GeometryKind::Cube;
        cube.transform.translate = Vec3(u(rng), 1.0, u(rng));
        cube.transform.rotateDeg = Vec3(10 * u(rng), 10 * u(rng), 0);
        cube.transform.scale = Vec3(0.3, 0.7, 0.4);
        s.objects.push_back(cube);
        const ShadowTracer t(s, nullptr);
        const Light l = sphereLight(Vec3(u(rng), 3 + pos(rng), u(rng)), trial % 3 == 0 ? 0.0 : pos(rng));
        Light sun;
        sun.type = LightType::Directional;
        sun.shadows = true;
        sun.direction = Vec3(u(rng), -1.0 - pos(rng), u(rng));
        sun.angularDiameterDeg = trial * 4.5;
        for (int i = 0; i < 10; ++i) {
            const Vec3 p(u(rng), 0.0, u(rng));
            for (const Light &light : {l, sun}) {
                const double v = t.visibility(light, p, kUp, 1, 0.02).v;
                EXPECT_TRUE(v >= 0.0 && v <= 1.0) << v;
            }
        }
    }
}

TEST(ShadowVisibility, aMeshOccluderThroughEmbreeCastsTheShadowOfTheSameBuiltinCube)
{
    Scene builtin;
    Object cube;
    cube.geometry.kind = core::GeometryKind::Cube;
    cube.transform.translate = Vec3(0, 2, 0);
    cube.transform.scale = Vec3(0.5);
    builtin.objects = {cube, floorPlane()};
    Scene mesh = builtin;
    mesh.objects[0].geometry.kind = core::GeometryKind::File;
    mesh.objects[0].geometry.file = "cube.obj";
    const core::MeshList meshes = core::shareMeshes({core::makeCube(), core::Mesh {}});
    const ShadowTracer tb(builtin, nullptr), tm(mesh, &meshes);
    const Light hard = sphereLight(Vec3(0.3, 6, 0.2), 0.0);
    const Light soft = sphereLight(Vec3(0.3, 6, 0.2), 0.4);
    for (int i = 0; i <= 30; ++i) {
        const Vec3 p(-1.5 + 0.1 * i, 0.0, 0.05 * i - 0.7);
        EXPECT_EQ(tm.visibility(hard, p, kUp, 1, 1e-3).v, tb.visibility(hard, p, kUp, 1, 1e-3).v) << p.x;
        EXPECT_NEAR(tm.visibility(soft, p, kUp, 1, 5e-3).v, tb.visibility(soft, p, kUp, 1, 5e-3).v, 1e-2)
            << p.x;
    }
}

/// A cube or a card (a plane's square) of the given transform.
Object box(Vec3 centre, Vec3 scale, Vec3 rotateDeg, core::GeometryKind kind = core::GeometryKind::Cube)
{
    Object o;
    o.name = kind == core::GeometryKind::Cube ? "box" : "card";
    o.geometry.kind = kind;
    o.transform.translate = centre;
    o.transform.scale = scale;
    o.transform.rotateDeg = rotateDeg;
    return o;
}

/// The hemisphere N·ω ≥ 0 whose great circle cuts the cone around `a` at `g` from its centre is
/// a cap of half-angle π/2: the gnomonic closed form against the two-cap closed form, for every
/// cut from missing the cone to containing it, narrow and wide cones.
TEST(ShadowPolygons, aGreatCircleCuttingTheConeHidesWhatTheTwoCapClosedFormSays)
{
    const Vec3 a = glm::normalize(Vec3(0.3, 1.0, -0.2));
    Vec3 e = glm::normalize(glm::cross(a, Vec3(1, 0, 0)));
    for (double alpha : {1e-3, 0.05, 0.3, 0.8, 1.3}) {
        for (int i = 0; i <= 40; ++i) {
            const double g = 0.5 * kPi - 1.2 * alpha + 2.4 * alpha * i / 40.0;
            const Vec3 N = std::cos(g) * a + std::sin(g) * e;
            const double closed = core::coneConvexSolidAngle(a, alpha, {N});
            const double caps = core::capIntersectionSolidAngle(alpha, 0.5 * kPi, g);
            // 1e-9 for the tiniest cone: the two-cap form's acos of values near 1 loses digits.
            EXPECT_NEAR(closed / core::capSolidAngle(alpha), caps / core::capSolidAngle(alpha),
                        alpha < 0.01 ? 1e-9 : 1e-12)
                << alpha << " " << g;
        }
        EXPECT_NEAR(core::coneConvexSolidAngle(a, alpha, {}), core::capSolidAngle(alpha),
                    1e-15 * core::capSolidAngle(alpha));
    }
}

/// A spherical triangle wholly inside the cone: its solid angle is Van Oosterom & Strackee's
/// tan(Ω/2) = |v1·(v2 × v3)| / (1 + v1·v2 + v2·v3 + v3·v1); half-way out, it agrees with
/// Monte Carlo over the cone; a wedge (two great circles through the axis) is its angle's share.
TEST(ShadowPolygons, aTriangleInsideTheConeHasGirardsAreaAndOneHalfOutAgreesWithMonteCarlo)
{
    const Vec3 a(0, 0, 1);
    const double alpha = 0.4;
    auto halfSpaces = [](const Vec3 &v1, const Vec3 &v2, const Vec3 &v3) {
        std::vector<Vec3> hs;
        const Vec3 c = v1 + v2 + v3;
        for (const auto &[p, q] : {std::pair(v1, v2), std::pair(v2, v3), std::pair(v3, v1)}) {
            Vec3 N = glm::normalize(glm::cross(p, q));
            hs.push_back(glm::dot(N, c) < 0 ? -N : N);
        }
        return hs;
    };
    auto dir = [](double x, double y) { return glm::normalize(Vec3(x, y, 1.0)); };
    {
        const Vec3 v1 = dir(0.1, -0.05), v2 = dir(-0.2, 0.15), v3 = dir(0.05, 0.3);
        const double num = std::abs(glm::dot(v1, glm::cross(v2, v3)));
        const double den = 1 + glm::dot(v1, v2) + glm::dot(v2, v3) + glm::dot(v3, v1);
        const double girard = 2.0 * std::atan2(num, den);
        EXPECT_NEAR(core::coneConvexSolidAngle(a, alpha, halfSpaces(v1, v2, v3)), girard, 1e-14);
    }
    {
        const Vec3 v1 = dir(0.1, -0.05), v2 = dir(-0.9, 0.15), v3 = dir(0.25, 0.8);
        const std::vector<Vec3> hs = halfSpaces(v1, v2, v3);
        std::mt19937_64 rng(3);
        std::uniform_real_distribution<double> u(0.0, 1.0);
        const int n = 400000;
        int in = 0;
        const double omc = 1.0 - std::cos(alpha);
        for (int i = 0; i < n; ++i) {
            const double z = 1.0 - omc * u(rng), phi = 2.0 * kPi * u(rng), s = std::sqrt(1 - z * z);
            const Vec3 w(s * std::cos(phi), s * std::sin(phi), z);
            in += std::all_of(hs.begin(), hs.end(), [&](const Vec3 &N) { return glm::dot(N, w) >= 0; });
        }
        const double mc = double(in) / n;
        EXPECT_NEAR(core::coneConvexSolidAngle(a, alpha, hs) / core::capSolidAngle(alpha), mc, 3e-3);
    }
    for (double wedge : {0.3, 1.0, 2.5}) {
        const Vec3 N1(0, 1, 0), N2(std::sin(wedge), -std::cos(wedge), 0);  // 0 ≤ φ ≤ wedge
        EXPECT_NEAR(core::coneConvexSolidAngle(a, alpha, {N1, N2}) / core::capSolidAngle(alpha),
                    wedge / (2 * kPi), 1e-13)
            << wedge;
    }
}

/// The floor's penumbra of a rotated cube and of a tilted card under a sphere light and a sun:
/// the closed form (the silhouette polygon clipped to the light's cone) against 65536-ray
/// sampling, which ShadowSampling bounds to 2.4e-4; the cube's umbra is exactly 0.
TEST(ShadowPolygons, theCubesAndTheCardsPenumbraOnTheFloorIsTheClosedFormAndAgreesWithSampling)
{
    Light sun;
    sun.type = LightType::Directional;
    sun.direction = Vec3(-0.4, -1.0, -0.2);
    sun.angularDiameterDeg = 12.0;
    sun.shadows = true;
    const Light point = sphereLight(Vec3(1.5, 4, 1), 0.3);
    for (core::GeometryKind kind : {core::GeometryKind::Cube, core::GeometryKind::Plane}) {
        Scene s;
        s.objects = {box(Vec3(0, 1, 0), Vec3(0.7), Vec3(10, 30, 20), kind), floorPlane()};
        const ShadowTracer t(s, nullptr);
        for (const Light &l : {point, sun}) {
            int closed = 0, umbra = 0, penumbra = 0;
            double worst = 0.0;
            for (int i = 0; i < 15; ++i)
                for (int j = 0; j < 15; ++j) {
                    const Vec3 p(-2.0 + 4.0 * i / 14.0, 0.0, -2.0 + 4.0 * j / 14.0);
                    const core::VisibilityResult r = t.visibility(l, p, kUp, 1, 1e-3);
                    if (r.method == VisibilityMethod::NoOccluder)
                        continue;
                    EXPECT_EQ(r.method, VisibilityMethod::ClosedForm) << p.x << " " << p.z;
                    ++closed;
                    umbra += r.v == 0.0;
                    penumbra += r.v > 0.0 && r.v < 1.0;
                    const double ref = t.sampledVisibility(l, p, kUp, 1, 65536);
                    worst = std::max(worst, std::abs(r.v - ref));
                    if (ref == 0.0) {
                        EXPECT_LT(r.v, 1e-12);
                    }
                }
            std::printf("%s, %s light: %d points in the cone of an occluder (%d umbra, %d penumbra), "
                        "largest |V - V_65536| %.3g\n",
                        kind == core::GeometryKind::Cube ? "cube" : "card",
                        l.type == LightType::Point ? "sphere" : "sun", closed, umbra, penumbra, worst);
            EXPECT_GT(closed, 10);
            EXPECT_GT(penumbra, 5);
            if (kind == core::GeometryKind::Cube) {
                EXPECT_GT(umbra, 0);
            }
            EXPECT_LT(worst, 5e-4) << (kind == core::GeometryKind::Cube ? "cube" : "card");
        }
    }
}

/// A point on a cube's face sees its own tangent plane and a second cube; a point on the floor
/// two cubes: inclusion–exclusion of the regions, each a closed form, against sampling.
TEST(ShadowPolygons, twoCubesAndACubesOwnTangentPlaneUniteByInclusionExclusion)
{
    Scene s;
    s.objects = {box(Vec3(0, 0.5, 0), Vec3(0.5), Vec3(0, 20, 0)),
                 box(Vec3(0.9, 1.6, 0.1), Vec3(0.3), Vec3(30, 0, 15)), floorPlane()};
    const ShadowTracer t(s, nullptr);
    const Light l = sphereLight(Vec3(2.5, 1.8, 0.3), 1.0);  // low: its cone dips below the top face
    int both = 0;
    for (int i = 0; i <= 20; ++i) {
        // The top face of the first cube (turned by 20° about y: its normal is still +y).
        const Vec3 top(-0.4 + 0.8 * i / 20.0, 1.0, 0.1);
        const core::VisibilityResult r = t.visibility(l, top, kUp, 0, 1e-3);
        const double ref = t.sampledVisibility(l, top, kUp, 0, 65536);
        if (r.method != VisibilityMethod::NoOccluder) {
            EXPECT_EQ(r.method, VisibilityMethod::ClosedForm) << top.x;
            ++both;
        }
        EXPECT_NEAR(r.v, ref, 5e-4) << top.x;
        const Vec3 ground(-1.0 + 2.5 * i / 20.0, 0.0, -0.8);
        const core::VisibilityResult g = t.visibility(l, ground, kUp, 2, 1e-3);
        EXPECT_NEAR(g.v, t.sampledVisibility(l, ground, kUp, 2, 65536),
                    g.method == VisibilityMethod::Sampled ? 1.5e-3 : 5e-4)
            << ground.x;
    }
    EXPECT_GT(both, 3);
}

/// A ball beside a box under one light: a cap and a polygon together are neither one closed
/// form nor lines only, so V is exact along each meridian of the cone (the cap's and the
/// polygon's θ-intervals) with the midpoint rule over the azimuth; it agrees with sampling.
TEST(ShadowPolygons, aBallBesideABoxIsExactAlongEveryMeridianAndAgreesWithSampling)
{
    Scene s;
    s.objects = {sphere(Vec3(-0.35, 1.5, 0), 0.3), box(Vec3(0.4, 1.0, 0.1), Vec3(0.3), Vec3(0, 35, 10)),
                 floorPlane()};
    const ShadowTracer t(s, nullptr);
    const Light l = sphereLight(Vec3(0.1, 5, 0), 1.0);
    int azimuthal = 0;
    for (int i = 0; i <= 20; ++i) {
        const Vec3 p(-1.0 + 2.0 * i / 20.0, 0.0, 0.05);
        const core::VisibilityResult r = t.visibility(l, p, kUp, 2, 1e-4);
        azimuthal += r.method == VisibilityMethod::Azimuthal;
        EXPECT_NE(r.method, VisibilityMethod::Sampled) << p.x;
        EXPECT_NEAR(r.v, t.sampledVisibility(l, p, kUp, 2, 65536), 5e-4)
            << p.x << " method " << int(r.method);
    }
    EXPECT_GT(azimuthal, 5);
}

/// Random boxes and cards (any rotation, non-uniform scale), sphere lights and suns, points on
/// the floor around the shadow: wherever V takes a closed form it agrees with 16384-ray
/// sampling (its error bound 6.9e-4), so no silhouette, orientation or clipping case is wrong.
TEST(ShadowPolygons, randomBoxesCardsAndLightsAgreeWithSamplingWhereverTheClosedFormIsTaken)
{
    std::mt19937_64 rng(23);
    std::uniform_real_distribution<double> u(-1.0, 1.0), pos(0.0, 1.0);
    int closedForms = 0, penumbra = 0;
    for (int trial = 0; trial < 40; ++trial) {
        const core::GeometryKind kind = trial % 3 == 2 ? core::GeometryKind::Plane : core::GeometryKind::Cube;
        Scene s;
        s.objects = {box(Vec3(0.5 * u(rng), 1.0 + 0.5 * pos(rng), 0.5 * u(rng)),
                         Vec3(0.2 + 0.5 * pos(rng), 0.2 + 0.5 * pos(rng), 0.2 + 0.5 * pos(rng)),
                         Vec3(180 * u(rng), 180 * u(rng), 180 * u(rng)), kind),
                     floorPlane()};
        const ShadowTracer t(s, nullptr);
        Light l = sphereLight(Vec3(2 * u(rng), 3.5 + pos(rng), 2 * u(rng)), 0.1 + 0.6 * pos(rng));
        if (trial % 4 == 1) {
            l.type = LightType::Directional;
            l.direction = Vec3(u(rng), -1.0, u(rng));
            l.angularDiameterDeg = 2.0 + 20.0 * pos(rng);
        }
        const Vec3 toward = l.type == LightType::Directional
                                ? -glm::normalize(l.direction)
                                : glm::normalize(l.position - s.objects[0].transform.translate);
        for (int i = 0; i < 12; ++i) {
            // Floor points under the box, spread around the foot of its shadow.
            const Vec3 c = s.objects[0].transform.translate;
            const Vec3 foot = c - (c.y / std::max(0.2, toward.y)) * toward;
            const Vec3 p(foot.x + 0.8 * u(rng), 0.0, foot.z + 0.8 * u(rng));
            const core::VisibilityResult r = t.visibility(l, p, kUp, 1, 1e-3);
            if (r.method != VisibilityMethod::ClosedForm)
                continue;
            ++closedForms;
            penumbra += r.v > 0.0 && r.v < 1.0;
            EXPECT_NEAR(r.v, t.sampledVisibility(l, p, kUp, 1, 16384), 1.5e-3)
                << trial << " " << p.x << " " << p.z;
        }
    }
    std::printf("%d closed forms, %d of them in a penumbra\n", closedForms, penumbra);
    EXPECT_GT(closedForms, 200);
    EXPECT_GT(penumbra, 40);
}

/// An ellipsoid (a sphere scaled unevenly and turned) is an elliptic cone of directions: exact
/// along each meridian (a quadratic in tan θ) with the midpoint rule over the azimuth, alone or
/// beside a box, under a sphere light and a sun; it agrees with 65536-ray sampling.
TEST(ShadowPolygons, anEllipsoidIsExactAlongEveryMeridianAndAgreesWithSampling)
{
    Light sun;
    sun.type = LightType::Directional;
    sun.direction = Vec3(0.3, -1.0, 0.2);
    sun.angularDiameterDeg = 15.0;
    sun.shadows = true;
    const Light point = sphereLight(Vec3(0.4, 4.5, 0.2), 0.8);
    Object egg = sphere(Vec3(0.0, 1.2, 0.0), 1.0, "egg");
    egg.transform.scale = Vec3(0.6, 0.25, 0.4);
    egg.transform.rotateDeg = Vec3(20, 40, 10);
    for (bool withBox : {false, true}) {
        Scene s;
        s.objects = {egg, floorPlane()};
        if (withBox)
            s.objects.push_back(box(Vec3(0.25, 0.5, 0.05), Vec3(0.15), Vec3(0, 25, 0)));  // under the egg
        const ShadowTracer t(s, nullptr);
        for (const Light &l : {point, sun}) {
            int meridians = 0, penumbra = 0;
            double sumV = 0.0;
            // Along a line through the foot of the egg's shadow.
            const Vec3 toward = l.type == LightType::Directional
                                    ? -glm::normalize(l.direction)
                                    : glm::normalize(l.position - egg.transform.translate);
            const Vec3 foot = egg.transform.translate - (egg.transform.translate.y / toward.y) * toward;
            for (int i = 0; i <= 24; ++i) {
                const Vec3 p(foot.x - 1.2 + 2.4 * i / 24.0, 0.0, foot.z + 0.3 - 0.025 * i);
                const core::VisibilityResult r = t.visibility(l, p, kUp, 1, 1e-4);
                if (r.method == VisibilityMethod::NoOccluder)
                    continue;
                EXPECT_EQ(r.method, VisibilityMethod::Azimuthal) << p.x;
                ++meridians;
                penumbra += r.v > 0.0 && r.v < 1.0;
                sumV += r.v;
                EXPECT_NEAR(r.v, t.sampledVisibility(l, p, kUp, 1, 65536), 5e-4) << withBox << " " << p.x;
            }
            std::printf("egg%s, %s: %d points in an occluder's cone, %d in a penumbra, sum of V %.4f\n",
                        withBox ? " and box" : "", l.type == LightType::Point ? "sphere light" : "sun",
                        meridians, penumbra, sumV);
            EXPECT_GT(meridians, 5);
            EXPECT_GT(penumbra, 3);
        }
    }
}

/// A cube that reaches past the light's near side (the light sits in a notch above it, the
/// segments to its far part pass beside the cube) is no region of directions: sampled, within
/// the asked tolerance of a high-count sampling.
TEST(ShadowPolygons, aCubeReachingPastTheLightsNearSideFallsBackToSampling)
{
    Scene s;
    s.objects = {box(Vec3(2.0, 2.0, 0), Vec3(1.0, 2.0, 1.0), Vec3(0.0)), floorPlane()};
    const ShadowTracer t(s, nullptr);
    const Light l = sphereLight(Vec3(0.9, 4.2, 0), 0.4);
    const core::VisibilityResult r = t.visibility(l, Vec3(0, 0, 0), kUp, 1, 1e-2);
    EXPECT_EQ(r.method, VisibilityMethod::Sampled);
    EXPECT_NEAR(r.v, t.sampledVisibility(l, Vec3(0, 0, 0), kUp, 1, 65536), 1e-2);
}

/// The sampled path asks Embree for the meshes' rays in one batch (docs/performance.md): every
/// way of asking — one rtcOccluded1 per ray, a 1M stream, packets of 4, 8 and 16, with counts
/// that leave partial packets — answers each ray as occluded() does, hits and misses both.
TEST(ShadowMeshes, everyBatchOfMeshRaysAnswersAsOneRayAtATime)
{
    const core::Mesh cube = core::makeCube();
    std::vector<glm::dvec3> world;
    for (const glm::vec3 &v : cube.positions)
        world.push_back(glm::dvec3(v) * 0.5 + glm::dvec3(0.0, 2.0, 0.0));
    core::TriangleRays rays;
    ASSERT_TRUE(rays.add(0, world, cube.indices));
    rays.commit();
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<float> u(-1.0f, 1.0f);
    for (size_t count : {size_t(1), size_t(7), size_t(37), size_t(300)}) {
        std::vector<float> org, orgLocal, dir, tnear, tfar;
        for (size_t i = 0; i < count; ++i) {
            const glm::vec3 o(2.0f * u(rng), 0.0f, 2.0f * u(rng));
            const glm::vec3 d =
                glm::normalize(glm::vec3(0.0f, 2.0f, 0.0f) + 0.8f * glm::vec3(u(rng), u(rng), u(rng)) - o);
            org.insert(org.end(), {o.x, o.y, o.z});
            const glm::vec3 ol = rays.local(glm::dvec3(o));  // occludedMany's frame
            orgLocal.insert(orgLocal.end(), {ol.x, ol.y, ol.z});
            dir.insert(dir.end(), {d.x, d.y, d.z});
            tnear.push_back(1e-4f);
            tfar.push_back(i % 5 == 0 ? 1.0f : 10.0f);  // some stop short of the cube
        }
        std::vector<unsigned char> one(count);
        int hits = 0;
        for (size_t i = 0; i < count; ++i) {
            one[i] = rays.occluded(glm::dvec3(org[3 * i], org[3 * i + 1], org[3 * i + 2]),
                                   glm::dvec3(dir[3 * i], dir[3 * i + 1], dir[3 * i + 2]), tnear[i], tfar[i])
                         ? 1
                         : 0;
            hits += one[i];
        }
        if (count >= 37) {
            EXPECT_GT(hits, 0);
            EXPECT_LT(hits, int(count));
        }
        using B = core::TriangleRays::Batch;
        for (B b : {B::Single, B::Stream, B::Packet4, B::Packet8, B::Packet16}) {
            std::vector<unsigned char> many(count, 7);
            rays.occludedMany(count, orgLocal.data(), dir.data(), tnear.data(), tfar.data(), many.data(), b);
            EXPECT_EQ(many, one) << "batch " << int(b) << ", " << count << " rays";
        }
    }
}

/// A scene with mesh occluders and a mesh floor, moved by `shift` (camera, lights, objects).
Scene shiftedMeshScene(std::mt19937_64 &rng, core::MeshList &meshes)
{
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    Scene s;
    Light ambient;
    ambient.type = LightType::Ambient;
    ambient.intensity = Vec3(0.1);
    Light key = sphereLight(Vec3(2.0 * u(rng), 4.0 + u(rng), 2.0 * u(rng)), 0.3 + 0.3 * u(rng));
    Light sun;
    sun.type = LightType::Directional;
    sun.direction = Vec3(u(rng), -1.5, u(rng));
    sun.intensity = Vec3(0.5);
    sun.shadows = true;
    s.lights = {ambient, key, sun};
    Object mesh;
    mesh.geometry.kind = core::GeometryKind::File;
    mesh.geometry.file = "cube.obj";
    Object caster = mesh, floor = mesh, ball = mesh;
    // A box standing on the floor (turned about y) and a tessellated ball resting on it: the
    // contact lines and the ball's terminator are where a ray's start offset shows.
    caster.transform.translate = Vec3(0.5 * u(rng), 0.5, 0.5 * u(rng));
    caster.transform.rotateDeg = Vec3(0.0, 45.0 * u(rng), 0.0);
    caster.transform.scale = Vec3(0.5);
    floor.transform.scale = Vec3(4.0, 1.0, 4.0);  // a mesh square that receives the shadows
    ball.transform.translate = Vec3(-1.2, 0.4, 0.8 * u(rng));
    ball.transform.scale = Vec3(0.4);
    s.objects = {caster, floor, ball};
    s.camera.eye = Vec3(1.5 * u(rng), 5.0, 6.0);
    s.camera.target = Vec3(0.0);
    s.camera.fovYDeg = 40.0;
    meshes = core::shareMeshes({core::makeCube(), core::makePlane(), core::makeSphere(48)});
    return s;
}

Scene shifted(Scene s, const Vec3 &by)
{
    s.camera.eye += by;
    s.camera.target += by;
    for (Light &l : s.lights)
        l.position += by;
    for (Object &o : s.objects)
        o.transform.translate += by;
    return s;
}

/// CONTRACT §4 promises V within 1/255 wherever the scene is: random scenes of mesh occluders
/// over a mesh floor, lit by a sphere light and a sun, moved by 10³, 10⁴ and 10⁸ along a
/// diagonal, match the unmoved render within one 8-bit step on 99.9 % of the pixels and differ
/// nowhere by more than one step (docs/numerics.md, "Meshes far from the origin": from 1e10 on,
/// the double rounding of the move itself shows).
TEST(ShadowMeshes, meshShadowsAreInvariantUnderTranslationsOfTenToTheThreeAndFour)
{
    std::mt19937_64 rng(30);
    core::CpuRenderOptions o;
    o.width = 96;
    o.height = 72;
    for (int trial = 0; trial < 3; ++trial) {
        core::MeshList meshes;
        const Scene base = shiftedMeshScene(rng, meshes);
        o.meshes = &meshes;
        const std::vector<std::uint8_t> ref = core::renderCpu(base, o).toRgba8();
        int shadowed = 0;
        for (size_t k = 0; k < ref.size(); k += 4)
            shadowed += ref[k] < 40 ? 1 : 0;
        EXPECT_GT(shadowed, 20) << "trial " << trial << ": the scene should show shadows";
        for (double shift : {1e3, 1e4, 1e8}) {
            const std::vector<std::uint8_t> moved =
                core::renderCpu(shifted(base, Vec3(shift, 0.5 * shift, -0.7 * shift)), o).toRgba8();
            int off = 0, worst = 0;
            for (size_t k = 0; k < ref.size(); k += 4) {
                int d = 0;
                for (size_t c = 0; c < 3; ++c)
                    d = std::max(d, std::abs(int(ref[k + c]) - int(moved[k + c])));
                off += d > 1 ? 1 : 0;
                worst = std::max(worst, d);
            }
            EXPECT_LE(off, int(0.001 * o.width * o.height)) << "trial " << trial << ", shift " << shift;
            EXPECT_LE(worst, 1) << "trial " << trial << ", shift " << shift;  // before: up to 70/255 at 1e4
        }
    }
}

/// The sampled path's error law (docs/shadows.md): over penumbra points of the similar-
/// triangles scene (closed form) and the plane cutting the light (closed form), the largest
/// |V_N − V| stays below 1/N^¾ for every N the renderer may pick. Prints the table for the docs.
TEST(ShadowSampling, sampledErrorStaysBelowOneOverNToTheThreeQuartersWhichTheCountRuleInverts)
{
    const Umbra u(1.0);
    const ShadowTracer t(u.scene, nullptr);
    Scene cut;
    cut.objects = {floorPlane(3.5, 100.0)};
    const ShadowTracer tc(cut, nullptr);
    std::printf("N,max_abs_error_sphere_penumbra,max_abs_error_plane_cut,bound_N^-0.75\n");
    for (int n : {16, 64, 256, 1024, 4096, 16384, 65536}) {
        double worstSphere = 0.0, worstCut = 0.0;
        for (int i = 1; i < 40; ++i) {
            const double rho = u.umbraRadius() + (u.penumbraRadius() - u.umbraRadius()) * i / 40.0;
            for (double phi : {0.0, 0.7, 2.1}) {
                const Vec3 p(rho * std::cos(phi), 0.0, rho * std::sin(phi));
                const double exact = t.visibility(u.light, p, kUp, 1, 1e-3).v;
                worstSphere =
                    std::max(worstSphere, std::abs(t.sampledVisibility(u.light, p, kUp, 1, n) - exact));
            }
        }
        for (double s : {3.05, 3.2, 3.35, 3.5, 3.65, 3.8, 3.95}) {
            Scene c2;
            c2.objects = {floorPlane(s, 100.0)};
            const ShadowTracer t2(c2, nullptr);
            const Light l = sphereLight(Vec3(0, 4, 0), 1.0);
            worstCut = std::max(
                worstCut, std::abs(t2.sampledVisibility(l, Vec3(0, 0, 0), kUp, -1, n) - planeCutV(4, 1, s)));
        }
        const double bound = std::pow(double(n), -0.75);
        std::printf("%d,%.3g,%.3g,%.3g\n", n, worstSphere, worstCut, bound);
        EXPECT_LE(worstSphere, bound) << n;
        EXPECT_LE(worstCut, bound) << n;
    }
    for (double tol : {0.1, 0.01, 0.9 / 255.0, 1e-3})
        EXPECT_LE(std::pow(double(ShadowTracer::sampleCountFor(tol)), -0.75), tol * (1 + 1e-12));
    (void)tc;
}

TEST(ShadowRender, floorPixelsInTheUmbraKeepOnlyTheAmbientTermAndPixelsBeyondThePenumbraAreUnchanged)
{
    Umbra u(1.0);
    Light ambient;
    ambient.type = LightType::Ambient;
    ambient.intensity = Vec3(0.2);
    u.scene.lights = {ambient, u.light};
    u.scene.camera.eye = Vec3(0, 10, 6);
    u.scene.camera.target = Vec3(0, 0, 0);
    u.scene.camera.up = Vec3(0, 1, 0);
    u.scene.camera.fovYDeg = 20;
    core::CpuRenderOptions o;
    o.width = 64;
    o.height = 64;
    Scene noShadow = u.scene;
    noShadow.lights[1].shadows = false;
    Scene ambientOnly = u.scene;
    ambientOnly.lights.pop_back();
    const core::Image shadowed = core::renderCpu(u.scene, o), plain = core::renderCpu(noShadow, o),
                      dark = core::renderCpu(ambientOnly, o);
    int umbra = 0, lit = 0, penumbra = 0;
    for (int j = 0; j < o.height; ++j)
        for (int i = 0; i < o.width; ++i) {
            const core::RayHit hit = core::castPixelRay(u.scene, o, i + 0.5, j + 0.5);
            if (!hit.hit || hit.objectIndex != 1)
                continue;
            const double rho = std::hypot(hit.p.x, hit.p.z);
            const core::Image *expected = rho < 0.99 * u.umbraRadius()      ? &dark
                                          : rho > 1.01 * u.penumbraRadius() ? &plain
                                                                            : nullptr;
            if (!expected) {
                // In the penumbra: between the two, strictly inside (V ≈ 1 rounds to plain at the edge).
                EXPECT_GE(shadowed.pixel(i, j)[0], dark.pixel(i, j)[0]) << i << "," << j;
                EXPECT_LE(shadowed.pixel(i, j)[0], plain.pixel(i, j)[0]) << i << "," << j;
                if (shadowed.pixel(i, j)[0] > dark.pixel(i, j)[0] &&
                    shadowed.pixel(i, j)[0] < plain.pixel(i, j)[0])
                    ++penumbra;
                continue;
            }
            (expected == &dark ? umbra : lit) += 1;
            for (int k = 0; k < 3; ++k)
                EXPECT_EQ(shadowed.pixel(i, j)[k], expected->pixel(i, j)[k]) << i << "," << j;
        }
    EXPECT_GT(umbra, 10);
    EXPECT_GT(penumbra, 10);
    EXPECT_GT(lit, 100);
}

// ---- the visibility term view (TermView::Visibility, docs/shadows.md) ----

/// The Umbra scene (an ambient light first) seen from above, for the visibility view.
Scene visibilityViewScene(const Umbra &u)
{
    Scene s = u.scene;
    Light ambient;
    ambient.type = LightType::Ambient;
    ambient.intensity = Vec3(0.2);
    s.lights = {ambient, u.light};
    s.camera.eye = Vec3(0, 10, 6);
    s.camera.target = Vec3(0, 0, 0);
    s.camera.up = Vec3(0, 1, 0);
    s.camera.fovYDeg = 20;
    return s;
}

/// V at the floor point (rho, 0, 0) in closed form: the light's cone minus the ball's cap
/// inside it (the ball lies nearer than the light along every direction of the cap).
double closedFormFloorV(const Umbra &u, double rho)
{
    const Vec3 p(rho, 0.0, 0.0);
    const Vec3 toLight = u.light.position - p, toBall = u.scene.objects[0].transform.translate - p;
    const double a1 = std::asin(u.light.radius / glm::length(toLight));
    const double a2 = std::asin(u.scene.objects[0].transform.scale.x / glm::length(toBall));
    const double g =
        std::acos(std::clamp(glm::dot(glm::normalize(toLight), glm::normalize(toBall)), -1.0, 1.0));
    return 1.0 - core::capIntersectionSolidAngle(a1, a2, g) / core::capSolidAngle(a1);
}

TEST(VisibilityView, everyFloorPixelIsTheClosedFormVWithinOneEightBitStepAcrossUmbraPenumbraAndLight)
{
    const Umbra u(1.0);
    const Scene s = visibilityViewScene(u);
    core::CpuRenderOptions o;
    o.width = 96;
    o.height = 96;
    o.termView = core::TermView::Visibility;
    o.visibilityLight = 1;
    const core::Image img = core::renderCpu(s, o);
    int umbra = 0, penumbra = 0, lit = 0;
    for (int j = 0; j < o.height; ++j)
        for (int i = 0; i < o.width; ++i) {
            const core::RayHit hit = core::castPixelRay(s, o, i + 0.5, j + 0.5);
            if (!hit.hit || hit.objectIndex != 1)
                continue;
            const double v = closedFormFloorV(u, std::hypot(hit.p.x, hit.p.z));
            const float *px = img.pixel(i, j);
            EXPECT_NEAR(px[0], v, 1.0 / 255.0) << i << "," << j;
            EXPECT_EQ(px[0], px[1]);
            EXPECT_EQ(px[0], px[2]) << "a grey";
            (v == 0.0 ? umbra : v == 1.0 ? lit : penumbra) += 1;
        }
    EXPECT_GT(umbra, 10);
    EXPECT_GT(penumbra, 50);
    EXPECT_GT(lit, 100);
}

TEST(VisibilityView, aLightWithoutShadowsIsWhiteOnEveryCoveredPixelAndTheBackgroundStays)
{
    const Umbra u(1.0);
    Scene s = visibilityViewScene(u);
    s.lights[1].shadows = false;
    s.camera.eye = Vec3(0, 2, 6);  // the ball's dark underside in view too
    s.camera.target = Vec3(0, 1, 0);
    s.camera.fovYDeg = 40;
    core::CpuRenderOptions o;
    o.width = 64;
    o.height = 48;
    o.termView = core::TermView::Visibility;
    o.visibilityLight = 1;
    const core::Image img = core::renderCpu(s, o);
    const core::Image combined = core::renderCpu(s, core::CpuRenderOptions {64, 48});
    int covered = 0;
    for (int j = 0; j < o.height; ++j)
        for (int i = 0; i < o.width; ++i) {
            const float *px = img.pixel(i, j);
            if (px[3] == 0.0f) {
                EXPECT_EQ(px[0], combined.pixel(i, j)[0]) << "the background as in every view";
                continue;
            }
            ++covered;
            EXPECT_EQ(px[0], 1.0f);
            EXPECT_EQ(px[1], 1.0f);
            EXPECT_EQ(px[2], 1.0f);
        }
    EXPECT_GT(covered, 500);
}

TEST(VisibilityView, isBlackWhereTheSurfaceFacesAwayFromTheLightAndWhiteOnTheBallsOpenTop)
{
    const Umbra u(1.0);
    Scene s = visibilityViewScene(u);
    s.camera.eye = Vec3(0, 2, 6);
    s.camera.target = Vec3(0, 2, 0);
    s.camera.fovYDeg = 20;
    core::CpuRenderOptions o;
    o.width = 64;
    o.height = 64;
    o.termView = core::TermView::Visibility;
    o.visibilityLight = 1;
    const core::Image img = core::renderCpu(s, o);
    int away = 0, open = 0;
    for (int j = 0; j < o.height; ++j)
        for (int i = 0; i < o.width; ++i) {
            const core::RayHit hit = core::castPixelRay(s, o, i + 0.5, j + 0.5);
            if (!hit.hit || hit.objectIndex != 0)
                continue;
            const double nl = glm::dot(glm::normalize(hit.n), glm::normalize(u.light.position - hit.p));
            if (nl < -0.01) {
                EXPECT_EQ(img.pixel(i, j)[0], 0.0f) << i << "," << j;
                ++away;
            } else if (nl > 0.3) {
                EXPECT_EQ(img.pixel(i, j)[0], 1.0f) << i << "," << j << ": nothing above the ball";
                ++open;
            }
        }
    EXPECT_GT(away, 50);
    EXPECT_GT(open, 50);
}

TEST(VisibilityView, anAmbientOrNoSelectedLightShowsTheFirstShadowedLightsV)
{
    const Umbra u(1.0);
    const Scene s = visibilityViewScene(u);
    core::CpuRenderOptions o;
    o.width = 48;
    o.height = 48;
    o.termView = core::TermView::Visibility;
    o.visibilityLight = 1;
    const core::Image shadowed = core::renderCpu(s, o);
    for (int selected : {0, -1}) {
        o.visibilityLight = selected;
        EXPECT_EQ(core::renderCpu(s, o).rgba, shadowed.rgba) << selected;
    }
}

}  // namespace
