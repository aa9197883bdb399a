// The catalogue of extreme inputs (docs/numerics.md) through the GLSL: each row the GLSL can be
// driven to is rendered by ui::GlRenderer::renderToImage (a plane, exact in both renderers,
// 64x48) and compared pixel by pixel with core::renderCpu in double, the ground truth.
// Every value read back from the float framebuffer must be finite and in [0, 1]; every pixel
// both renderers cover (and every pixel both leave empty) must agree within kTolerance, except
// pixels whose exact surface point lies within 1 % of a decision boundary of the contract (a
// spot's cone edge), which any precision may take either way (docs/numerics.md). Each test
// also checks the contract's own answer on the GL image, so agreement on a wrong answer fails.
// Needs an OpenGL 3.3 context: run under Xvfb (`xvfb-run -a ctest -L gl`).
#include "core/analysis/stability.h"
#include "core/cpu/cpurenderer.h"
#include "core/model/phongshading.h"
#include "core/model/variantkey.h"
#include "support/gltestsupport.h"
#include "ui/editing/document.h"
#include "ui/editing/userwords.h"
#include "ui/gl/glrenderer.h"
#include "ui/widgets/stabilityindicator.h"
#include "ui/widgets/viewport.h"

#include <QApplication>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <numbers>

namespace {

constexpr int kW = 64;
constexpr int kH = 48;
/// GL against double, per channel of the final value: one 8-bit level. Measured maxima are
/// printed by each test (most rows agree to ~1e-6; see docs/numerics.md, "GLSL").
constexpr double kTolerance = 1.0 / 255.0;

using D3 = glm::dvec3;

/// True for a surface point that sits on a decision boundary (excluded from the comparison).
using BoundaryFn = std::function<bool(const D3 &p)>;

struct Comparison
{
    core::Image gl, cpu;
    size_t compared = 0;  ///< pixels compared (same coverage, not on a boundary)
    size_t covered = 0;   ///< of those, covered by the object
    size_t coverageDiffers = 0;
    size_t badValues = 0;  ///< GL values not finite or outside [0, 1]
    double maxDiff = 0.0;
};

/// The point where the ray through pixel (i, j)'s centre meets the plane y = 0 (double).
D3 pixelOnGround(const core::Scene &s, int i, int j)
{
    const glm::dmat4 inv = glm::inverse(core::projectionMatrix(s.camera, double(kW) / kH, 1.0, 2.0) *
                                        core::viewMatrix(s.camera));
    const double x = 2.0 * (i + 0.5) / kW - 1.0, y = 1.0 - 2.0 * (j + 0.5) / kH;
    glm::dvec4 a = inv * glm::dvec4(x, y, -1.0, 1.0), b = inv * glm::dvec4(x, y, 1.0, 1.0);
    const D3 o = D3(a) / a.w, d = D3(b) / b.w - o;
    return o - d * (o.y / d.y);
}

class NumericsGl : public gltest::RendererTest
{
protected:
    core::Image renderGl(const core::Scene &scene, core::TermView view = core::TermView::Combined)
    {
        ui::RenderOptions options;
        options.termView = view;
        return m_renderer.renderToImage(scene, kW, kH, 1, options);
    }

    Comparison compare(const core::Scene &scene, const BoundaryFn &onBoundary = {},
                       core::TermView view = core::TermView::Combined)
    {
        Comparison c;
        c.gl = renderGl(scene, view);
        core::CpuRenderOptions options;
        options.width = kW;
        options.height = kH;
        options.termView = view;
        c.cpu = core::renderCpu(scene, options);
        EXPECT_EQ(c.gl.width, kW) << m_renderer.lastError().toStdString();
        if (c.gl.width != kW || c.gl.height != kH)
            return c;
        for (int j = 0; j < kH; ++j)
            for (int i = 0; i < kW; ++i) {
                const float *g = c.gl.pixel(i, j);
                const float *r = c.cpu.pixel(i, j);
                for (int k = 0; k < 4; ++k)
                    c.badValues += std::isfinite(g[k]) && g[k] >= 0.0f && g[k] <= 1.0f ? 0 : 1;
                if (g[3] != r[3]) {
                    ++c.coverageDiffers;
                    continue;
                }
                if (onBoundary && r[3] > 0.5f && onBoundary(pixelOnGround(scene, i, j)))
                    continue;
                ++c.compared;
                c.covered += r[3] > 0.5f ? 1 : 0;
                for (int k = 0; k < 3; ++k)
                    c.maxDiff = std::max(c.maxDiff, double(std::abs(g[k] - r[k])));
            }
        return c;
    }

    /// The common assertions: no bad value, almost all of the picture covered and compared,
    /// and agreement within `tolerance`.
    void expectAgrees(const Comparison &c, const char *what, double tolerance = kTolerance,
                      double minCoveredFraction = 0.3)
    {
        std::printf("[%s] GL vs double: max diff %.3g (%.4f/255) over %zu pixels (%zu covered), %zu coverage "
                    "differences\n",
                    what, c.maxDiff, 255.0 * c.maxDiff, c.compared, c.covered, c.coverageDiffers);
        EXPECT_EQ(c.badValues, 0u) << what << ": NaN, Inf or a value outside [0, 1] in the float image";
        EXPECT_GE(double(c.covered), minCoveredFraction * kW * kH)
            << what << ": the object must fill the picture";
        EXPECT_LE(c.coverageDiffers, size_t(kW + kH)) << what << ": coverage differs beyond the silhouette";
        EXPECT_LE(c.maxDiff, tolerance) << what;
    }
};

core::Light makeLight(core::LightType type, D3 intensity = D3(1.0))
{
    core::Light l;
    l.type = type;
    l.intensity = intensity;
    return l;
}

core::Material makeMaterial(D3 ka, D3 kd, D3 ks, double alpha)
{
    core::Material m;
    m.ka = ka;
    m.kd = kd;
    m.ks = ks;
    m.shininess = alpha;
    return m;
}

/// A 3 × 3 floor (y = 0, normal +y) seen from above at an angle; an ambient light of 0.1.
core::Scene floorScene()
{
    core::Scene s;
    s.camera.eye = {0.35, 2.3, 2.6};
    s.camera.target = {0.0, 0.0, 0.1};
    s.camera.fovYDeg = 50.0;
    s.background = {0.05, 0.05, 0.08};
    core::Object plane;
    plane.name = "floor";
    plane.geometry.kind = core::GeometryKind::Plane;
    plane.transform.scale = {1.5, 1.0, 1.5};
    plane.material = makeMaterial(D3(0.2, 0.1, 0.1), D3(0.6, 0.5, 0.4), D3(0.5), 32.0);
    s.objects = {plane};
    s.lights = {makeLight(core::LightType::Ambient, D3(0.1))};
    return s;
}

/// Camera straight above `centre` at height `height` (up = −z), its view `halfHeight` wide
/// each way at the floor; the floor is moved under it and scaled to twice the view.
void lookDownAt(core::Scene &s, D3 centre, double height, double halfHeight)
{
    s.camera.eye = centre + D3(0.0, height, 0.0);
    s.camera.target = centre;
    s.camera.up = {0.0, 0.0, -1.0};
    s.camera.fovYDeg = glm::degrees(2.0 * std::atan(halfHeight / height));
    s.objects[0].transform.translate = {centre.x, 0.0, centre.z};
    s.objects[0].transform.scale = {3.0 * halfHeight, 1.0, 3.0 * halfHeight};
}

/// Unit direction at angle `theta` from +y, azimuth `phi` about y.
D3 fromZenith(double theta, double phi = 0.0)
{
    return {std::sin(theta) * std::cos(phi), std::cos(theta), std::sin(theta) * std::sin(phi)};
}

/// The floor under a directional light at 0.7 rad from the zenith, seen from its mirror
/// direction with a view ±3 lobe widths (1/√α) wide: the highlight fills the picture.
core::Scene highlightScene(double alpha, core::Reflection refl)
{
    core::Scene s = floorScene();
    const D3 l = fromZenith(0.7, 0.3);
    const D3 mirror(-l.x, l.y, -l.z);
    core::Light sun = makeLight(core::LightType::Directional);
    sun.direction = -l;
    s.lights = {sun};
    s.shading.reflection = refl;
    s.objects[0].material = makeMaterial(D3(0.0), D3(0.0), D3(1.0), alpha);
    const double width = alpha > 1.0 ? std::min(3.0 / std::sqrt(alpha), 0.4) : 0.4;  // half-angle of the view
    const double distance = 3.0;
    s.camera.eye = distance * mirror;
    s.camera.target = {0.0, 0.0, 0.0};
    s.camera.fovYDeg = glm::degrees(2.0 * width);
    const double extent = 3.0 * distance * std::tan(width) / std::cos(0.7);
    s.objects[0].transform.scale = {extent, 1.0, extent};
    return s;
}

/// Every covered pixel of `img` (alpha 1), channel by channel, within `tol` of `expected`.
void expectEveryCoveredPixel(const core::Image &img, D3 expected, double tol, const char *what)
{
    size_t bad = 0, covered = 0;
    for (int j = 0; j < img.height; ++j)
        for (int i = 0; i < img.width; ++i) {
            const float *p = img.pixel(i, j);
            if (p[3] < 0.5f)
                continue;
            ++covered;
            for (int k = 0; k < 3; ++k)
                bad += std::abs(double(p[k]) - core::clamp01(expected[k])) <= tol ? 0 : 1;
        }
    EXPECT_GT(covered, 0u) << what;
    EXPECT_EQ(bad, 0u) << what << ": expected (" << expected.x << ", " << expected.y << ", " << expected.z
                       << ")";
}

double peakOf(const core::Image &img)
{
    double peak = 0.0;
    for (size_t i = 0; i < img.rgba.size(); i += 4)
        peak = std::max(peak, double(img.rgba[i]));
    return peak;
}

// ---- shininess --------------------------------------------------------------------------------

TEST_F(NumericsGl, alphaZeroGivesFullSpecularEverywhereTheLightIsInFront)
{
    // 0^0 = 1 by contract: the specular term is ks ⊙ I at every lit pixel, also where r·v < 0
    // (GLSL's pow(0, 0) would be undefined; powCosine returns 1 for a = 0).
    for (core::Reflection refl : {core::Reflection::Phong, core::Reflection::BlinnPhong}) {
        core::Scene s = highlightScene(0.0, refl);
        s.camera.fovYDeg = 60.0;
        s.objects[0].transform.scale = {4.0, 1.0, 4.0};
        s.objects[0].material.ks = {0.25, 0.5, 0.75};
        expectAgrees(compare(s), "alpha 0");
        expectEveryCoveredPixel(renderGl(s), D3(0.25, 0.5, 0.75), 1e-6, "alpha 0");
    }
}

TEST_F(NumericsGl, alphaMillionthIsNearlyFlat)
{
    for (core::Reflection refl : {core::Reflection::Phong, core::Reflection::BlinnPhong}) {
        core::Scene s = highlightScene(1e-6, refl);
        s.objects[0].material.ks = {0.5, 0.5, 0.5};
        expectAgrees(compare(s), "alpha 1e-6", kTolerance);
        // cos^1e-6 differs from 1 by 1e-6·|ln cos| < 1e-5 where the reflection points at the eye.
        expectEveryCoveredPixel(renderGl(s), D3(0.5), 1e-5, "alpha 1e-6");
    }
}

TEST_F(NumericsGl, alphaThousandHighlightFollowsTheCosinePower)
{
    for (core::Reflection refl : {core::Reflection::Phong, core::Reflection::BlinnPhong}) {
        const core::Scene s = highlightScene(1e3, refl);
        const Comparison c = compare(s);
        expectAgrees(c, "alpha 1e3");
        EXPECT_GT(peakOf(c.gl), 0.9);  // the peak is in the picture
    }
}

TEST_F(NumericsGl, alphaJustBelowTheSteepPowerAgreesWithoutTheAccurateLog)
{
    // α = 999 < core::kSteepPower: the variant takes cos^α as exp2(α·log2(1 − c)), without the
    // log1p series; the error bound (α · 1.2e-7, relative) must hold where the highlight peaks.
    for (core::Reflection refl : {core::Reflection::Phong, core::Reflection::BlinnPhong}) {
        const core::Scene s = highlightScene(999.0, refl);
        EXPECT_FALSE(core::variantKeyFor(s).steepPower);
        const Comparison c = compare(s);
        expectAgrees(c, "alpha 999", 1.5e-4);  // measured 9.5e-5
        EXPECT_GT(peakOf(c.gl), 0.9);
    }
}

TEST_F(NumericsGl, alphaTenThousandHighlightAgreesInFloat)
{
    for (core::Reflection refl : {core::Reflection::Phong, core::Reflection::BlinnPhong}) {
        const core::Scene s = highlightScene(1e4, refl);
        const Comparison c = compare(s);
        expectAgrees(c, "alpha 1e4");
        EXPECT_GT(peakOf(c.gl), 0.9);
    }
}

TEST_F(NumericsGl, alphaMillionHighlightAgreesInFloat)
{
    for (core::Reflection refl : {core::Reflection::Phong, core::Reflection::BlinnPhong}) {
        const core::Scene s = highlightScene(1e6, refl);
        const Comparison c = compare(s);
        expectAgrees(c, "alpha 1e6");
        EXPECT_GT(peakOf(c.gl), 0.9);
    }
}

// ---- coefficients and intensity --------------------------------------------------------------

core::Scene litFloor()
{
    core::Scene s = floorScene();
    core::Light p = makeLight(core::LightType::Point, D3(0.9, 0.8, 0.7));
    p.position = {0.3, 1.4, 0.2};
    p.attenuation = {1.0, 0.1, 0.05};
    core::Light sun = makeLight(core::LightType::Directional, D3(0.3));
    sun.direction = {-0.4, -1.0, -0.3};
    s.lights.push_back(p);
    s.lights.push_back(sun);
    return s;
}

TEST_F(NumericsGl, zeroCoefficientsGiveBlack)
{
    core::Scene s = litFloor();
    s.objects[0].material = makeMaterial(D3(0.0), D3(0.0), D3(0.0), 32.0);
    expectAgrees(compare(s), "k = 0");
    expectEveryCoveredPixel(renderGl(s), D3(0.0), 0.0, "k = 0");
}

TEST_F(NumericsGl, coefficientsAboveOneAreNotClampedBeforeTheSum)
{
    core::Scene s = litFloor();
    s.objects[0].material = makeMaterial(D3(3.0, 0.0, 0.0), D3(0.0, 3.0, 0.0), D3(0.0), 32.0);
    // red = 3 · 0.1 (ambient) = 0.3: a term above 1 only saturates once the sum is clamped.
    const Comparison c = compare(s);
    expectAgrees(c, "k > 1");
    size_t saturatedGreen = 0;
    for (size_t i = 0; i < c.gl.rgba.size(); i += 4) {
        if (c.gl.rgba[i + 3] < 0.5f)
            continue;
        EXPECT_NEAR(c.gl.rgba[i], 0.3, 1e-6);
        saturatedGreen += c.gl.rgba[i + 1] == 1.0f ? 1 : 0;
    }
    EXPECT_GT(saturatedGreen, 100u);
}

TEST_F(NumericsGl, zeroIntensityContributesNothing)
{
    core::Scene s = litFloor();
    for (core::Light &l : s.lights)
        if (l.type != core::LightType::Ambient)
            l.intensity = D3(0.0);
    expectAgrees(compare(s), "intensity 0");
    expectEveryCoveredPixel(renderGl(s), s.objects[0].material.ka * 0.1, 1e-6, "intensity 0");
}

TEST_F(NumericsGl, hugeIntensitySaturatesWithoutOverflow)
{
    core::Scene s = litFloor();
    for (core::Light &l : s.lights)
        if (l.type != core::LightType::Ambient)
            l.intensity = D3(1e6);
    expectAgrees(compare(s), "intensity 1e6");
    expectEveryCoveredPixel(renderGl(s), D3(1.0), 0.0, "intensity 1e6");
}

// ---- attenuation and distance ----------------------------------------------------------------

TEST_F(NumericsGl, tinyAttenuationDenominatorIsCappedAt1e12)
{
    // a = 1e-20: f_att = min(1e20, 1e12) = 1e12, so I = 1e-12 gives exactly kd·n·l; without
    // the cap the floor would be white.
    core::Scene s = floorScene();
    s.lights.clear();
    core::Light p = makeLight(core::LightType::Point, D3(1e-12));
    p.position = {0.2, 1.0, -0.1};
    p.attenuation = {1e-20, 0.0, 0.0};
    s.lights = {p};
    s.objects[0].material.ks = D3(0.0);
    const Comparison c = compare(s);
    expectAgrees(c, "a = 1e-20");
    EXPECT_LT(peakOf(c.gl), 0.61);  // ≤ kd.r = 0.6: the cap holds
    EXPECT_GT(peakOf(c.gl), 0.3);
    s.lights[0].attenuation = {1e-6, 0.0, 0.0};
    s.lights[0].intensity = D3(1e-6);
    expectAgrees(compare(s), "a = 1e-6");
}

TEST_F(NumericsGl, lightOnTheSurfaceIsFiniteAndGivesNoDiffuse)
{
    // A point light 1e-30 above the floor, attenuation 1/d² with a = 0: n·l = 1e-30/d > 0, so
    // the diffuse term is ~1e-30 and only the grazing specular (r ≈ −l) remains; exactly on the
    // floor (y = 0), n·l = 0: ambient only.
    core::Scene s = floorScene();
    core::Light p = makeLight(core::LightType::Point);
    p.position = {0.1, 1e-30, 0.2};
    p.attenuation = {0.0, 0.0, 1.0};
    s.lights.push_back(p);
    s.objects[0].material.shininess = 4.0;
    ASSERT_TRUE(core::variantKeyFor(s).extremeGeometry);  // |toLight|² may underflow: safeNormalize
    expectAgrees(compare(s), "light 1e-30 above the floor");
    // Exactly on the floor, n·l = 0 is the [n·l > 0] decision itself: the GL interpolates
    // points exactly on y = 0 and gives ambient only, as the contract says. The CPU ray hit
    // eye + t·d lands ±1e-16 off the plane, which decides n·l's sign per pixel (and with
    // f_att = 1/d² lights some pixels fully): not compared, see docs/numerics.md.
    s.lights[1].position.y = 0.0;
    const core::Image gl = renderGl(s);
    expectEveryCoveredPixel(gl, s.objects[0].material.ka * 0.1, 1e-6, "light on the floor");
    for (float v : gl.rgba)
        EXPECT_TRUE(std::isfinite(v) && v >= 0.0f && v <= 1.0f);
}

TEST_F(NumericsGl, lightAtDistance1e20ActsAsDirectionalOrVanishes)
{
    // [1, 0, 0]: a light 1e20 away is a directional light (d² = 1e40 overflows float; the
    // guards never square it); [0, 0, 1]: f_att = 1e-40 in double, 0 in float: both black.
    core::Scene s = floorScene();
    core::Light far = makeLight(core::LightType::Point);
    far.position = 1e20 * glm::normalize(D3(0.3, 1.0, 0.2));
    s.lights.push_back(far);
    // The key must take the scaled safeNormalize (HAS_EXTREME_GEOMETRY): plain normalize squares
    // |toLight| = 1e20 to inf and gives l = 0.
    ASSERT_TRUE(core::variantKeyFor(s).extremeGeometry);
    const Comparison c = compare(s);
    expectAgrees(c, "light at 1e20, [1, 0, 0]");
    core::Scene dir = floorScene();
    core::Light sun = makeLight(core::LightType::Directional);
    sun.direction = -glm::normalize(D3(0.3, 1.0, 0.2));
    dir.lights.push_back(sun);
    const core::Image asDirectional = renderGl(dir);
    double d = 0.0;
    for (size_t i = 0; i < c.gl.rgba.size(); ++i)
        d = std::max(d, double(std::abs(c.gl.rgba[i] - asDirectional.rgba[i])));
    EXPECT_LE(d, kTolerance);
    s.lights[1].attenuation = {0.0, 0.0, 1.0};
    expectAgrees(compare(s), "light at 1e20, [0, 0, 1]");
    expectEveryCoveredPixel(renderGl(s), s.objects[0].material.ka * 0.1, 1e-6, "light at 1e20, [0, 0, 1]");
}

TEST_F(NumericsGl, plainAndScaledNormalizeDrawTheSamePicture)
{
    // Within the bounds of docs/numerics.md ("Plain normalize of l, v and n") the variant
    // without HAS_EXTREME_GEOMETRY normalises l, v and n without scaling: the same directions,
    // so the same picture as the scaled safeNormalize, on curved surfaces under point, spot
    // and directional lights, a rotated and a non-uniformly scaled (and a mirrored) object.
    core::Scene s = core::ballScene();
    s.lights.push_back(makeLight(core::LightType::Spot));
    s.lights.back().position = {1.5, 2.5, 2.0};
    s.lights.back().direction = glm::normalize(D3(-0.5, -1.0, -0.6));
    s.lights.back().cutoffDeg = 40.0;
    s.lights.push_back(makeLight(core::LightType::Directional));
    s.lights.back().direction = glm::normalize(D3(0.4, -1.0, 0.3));
    core::Object egg = s.objects.front();
    egg.transform.translate = {1.2, 0.3, 0.4};
    egg.transform.scale = {0.3, 0.7, -0.45};
    egg.transform.rotateDeg = {25.0, 40.0, -10.0};
    egg.material.shininess = 60.0;
    s.objects.push_back(egg);
    const core::VariantKey plainKey = core::variantKeyFor(s);
    ASSERT_FALSE(plainKey.extremeGeometry) << plainKey.name();
    core::VariantKey scaledKey = plainKey;
    scaledKey.extremeGeometry = true;
    ui::RenderOptions plain, scaled;
    plain.forcedKey = plainKey;
    scaled.forcedKey = scaledKey;
    const int w = 160, h = 120;
    const core::Image a = m_renderer.renderToImage(s, w, h, 1, plain);
    const core::Image b = m_renderer.renderToImage(s, w, h, 1, scaled);
    ASSERT_EQ(a.rgba.size(), size_t(w) * h * 4);
    ASSERT_EQ(b.rgba.size(), a.rgba.size());
    double maxDiff = 0.0;
    size_t lit = 0;
    for (size_t i = 0; i < a.rgba.size(); ++i) {
        ASSERT_TRUE(std::isfinite(a.rgba[i])) << i;
        maxDiff = std::max(maxDiff, double(std::abs(a.rgba[i] - b.rgba[i])));
        lit += a.rgba[i] > 0.1f ? 1 : 0;
    }
    std::printf("plain against scaled normalize: max difference %.3g (of 1/255 = %.3g)\n", maxDiff,
                1.0 / 255.0);
    EXPECT_GT(lit, size_t(w) * h / 4);  // a lit picture, not two black ones
    EXPECT_LE(maxDiff, 1e-4);
}

// ---- spot lights ---------------------------------------------------------------------------

/// A spot at height 1 above the origin, its axis tilted off the vertical; the camera looks
/// down on the axis' foot with a view of ±2 cone radii (at least `minHalf`).
core::Scene spotScene(double cutoffDeg, double exponent, double halfHeight)
{
    core::Scene s = floorScene();
    core::Light spot = makeLight(core::LightType::Spot);
    spot.position = {0.0, 1.0, 0.0};
    spot.direction = {0.1, -1.0, 0.05};
    spot.cutoffDeg = cutoffDeg;
    spot.exponent = exponent;
    s.lights.push_back(spot);
    s.objects[0].material = makeMaterial(D3(0.2, 0.1, 0.1), D3(0.7), D3(0.0), 1.0);
    lookDownAt(s, D3(0.1, 0.0, 0.05), 2.0, halfHeight);
    return s;
}

/// γ of the surface point p from the spot's axis, within 1 % of the cutoff (the decision).
BoundaryFn nearCone(const core::Light &spot)
{
    return [spot](const D3 &p) {
        const double gamma = std::acos(std::clamp(
            glm::dot(glm::normalize(p - spot.position), glm::normalize(spot.direction)), -1.0, 1.0));
        const double theta = glm::radians(spot.cutoffDeg);
        return std::abs(gamma - theta) <= 0.01 * std::min(theta, std::numbers::pi - theta) + 1e-9;
    };
}

TEST_F(NumericsGl, spotCutoffZeroLeavesEveryPixelDark)
{
    // Lit only exactly on the axis, which no pixel centre hits: ambient everywhere.
    const core::Scene s = spotScene(0.0, 0.0, 1e-3);
    expectAgrees(compare(s), "cutoff 0");
    expectEveryCoveredPixel(renderGl(s), D3(0.02, 0.01, 0.01), 1e-6, "cutoff 0");
}

TEST_F(NumericsGl, spotCutoffTenThousandthDegreeIsResolvedInFloat)
{
    // cos(1e-4°) rounds to 1 in float: the chord test keeps the 1.7e-6 rad cone.
    const double radius = 1.005 * std::tan(glm::radians(1e-4));  // the axis is 1.005 long to the floor
    const core::Scene s = spotScene(1e-4, 0.0, 2.0 * radius);
    const Comparison c = compare(s, nearCone(s.lights[1]));
    expectAgrees(c, "cutoff 1e-4 deg");
    size_t lit = 0;
    for (size_t i = 0; i < c.gl.rgba.size(); i += 4)
        lit += c.gl.rgba[i + 1] > 0.5f ? 1 : 0;
    // The cone covers π r² of the (4r·4r·4/3) view: ~15 % of the pixels, not all of them.
    EXPECT_GT(lit, size_t(kW * kH / 10));
    EXPECT_LT(lit, size_t(kW * kH / 4));
}

TEST_F(NumericsGl, spotCutoffNinetyLightsTheHalfSpaceInFront)
{
    core::Scene s = floorScene();
    core::Light spot = makeLight(core::LightType::Spot);
    spot.position = {0.1, 0.5, 0.0};
    spot.direction = {1.0, 0.02, 0.03};
    spot.cutoffDeg = 90.0;
    s.lights.push_back(spot);
    const Comparison c = compare(s, nearCone(spot));
    expectAgrees(c, "cutoff 90");
    EXPECT_GT(peakOf(c.gl), 0.3);
}

TEST_F(NumericsGl, spotCutoffBeyondNinetyLightsUpToTheCutoff)
{
    // 135°: lit up to 45° behind the spot's plane; exponent 0 → f = 0^0 = 1 there, exponent 2
    // → max(cosγ, 0)² = 0 beyond 90°.
    for (double exponent : {0.0, 2.0}) {
        core::Scene s = floorScene();
        core::Light spot = makeLight(core::LightType::Spot);
        spot.position = {0.1, 0.5, 0.0};
        spot.direction = {1.0, 0.02, 0.03};
        spot.cutoffDeg = 135.0;
        spot.exponent = exponent;
        s.lights.push_back(spot);
        s.objects[0].material.ks = D3(0.0);
        const Comparison c = compare(s, nearCone(spot));
        expectAgrees(c, exponent == 0.0 ? "cutoff 135, exponent 0" : "cutoff 135, exponent 2");
    }
}

TEST_F(NumericsGl, spotCutoff180IsAPointLightEvenStraightBehind)
{
    core::Scene s = floorScene();
    core::Light spot = makeLight(core::LightType::Spot);
    spot.position = {0.1, 0.8, 0.2};
    spot.direction = {0.0, 1.0, 0.0};  // pointing away from the floor
    spot.cutoffDeg = 180.0;
    spot.attenuation = {1.0, 0.0, 0.3};
    s.lights.push_back(spot);
    const Comparison c = compare(s);
    expectAgrees(c, "cutoff 180");
    core::Scene point = s;
    point.lights[1].type = core::LightType::Point;
    const core::Image asPoint = renderGl(point);
    double d = 0.0;
    for (size_t i = 0; i < c.gl.rgba.size(); ++i)
        d = std::max(d, double(std::abs(c.gl.rgba[i] - asPoint.rgba[i])));
    EXPECT_LE(d, 1e-6);
}

TEST_F(NumericsGl, spotExponentZeroLightsTheConeEvenly)
{
    const double radius = 1.005 * std::tan(glm::radians(10.0));
    const core::Scene s = spotScene(10.0, 0.0, 2.0 * radius);
    const Comparison c = compare(s, nearCone(s.lights[1]));
    expectAgrees(c, "exponent 0");
}

TEST_F(NumericsGl, spotExponentTenThousandIsANarrowLobe)
{
    // lobe width 1/√e = 0.01 rad: the view is ±3 lobe widths around the axis.
    const core::Scene s = spotScene(90.0, 1e4, 0.03);
    const Comparison c = compare(s);
    expectAgrees(c, "exponent 1e4");
    EXPECT_GT(peakOf(c.gl), 0.5);
}

// ---- directions -----------------------------------------------------------------------------

TEST_F(NumericsGl, zeroLengthDirectionLightsNothingUnlessTheSpotIsAPointLight)
{
    core::Scene s = floorScene();
    core::Light sun = makeLight(core::LightType::Directional);
    sun.direction = D3(0.0);
    core::Light cone = makeLight(core::LightType::Spot);
    cone.position = {0.0, 1.0, 0.0};
    cone.direction = D3(0.0);
    cone.cutoffDeg = 30.0;
    s.lights.push_back(sun);
    s.lights.push_back(cone);
    expectAgrees(compare(s), "zero direction");
    expectEveryCoveredPixel(renderGl(s), s.objects[0].material.ka * 0.1, 1e-6, "zero direction");
    s.lights[2].cutoffDeg = 180.0;  // a point light needs no axis
    const Comparison c = compare(s);
    expectAgrees(c, "zero direction, 180 deg spot");
    EXPECT_GT(peakOf(c.gl), 0.3);
}

TEST_F(NumericsGl, grazingLightGivesVanishingDiffuseAndNoNan)
{
    // n·l = sin(1e-6): diffuse kd·1e-6, the grazing specular (r ≈ −l) where it points at the
    // eye; −1e-6 (just below the horizon): ambient only.
    for (double g : {1e-6, -1e-6}) {
        core::Scene s = floorScene();
        core::Light sun = makeLight(core::LightType::Directional);
        sun.direction = -D3(std::cos(g), std::sin(g), 0.2);
        s.lights.push_back(sun);
        s.objects[0].material.shininess = 2.0;
        const Comparison c = compare(s);
        expectAgrees(c, g > 0 ? "grazing light +1e-6" : "grazing light -1e-6");
        if (g < 0)
            expectEveryCoveredPixel(c.gl, s.objects[0].material.ka * 0.1, 1e-6, "grazing light -1e-6");
    }
}

TEST_F(NumericsGl, grazingViewAgreesDownToTenMicroradians)
{
    // The eye 1e-5 rad above the floor's plane, the view ±1e-5 rad: n·v ~ 1e-5 at every pixel.
    for (double g : {1e-3, 1e-5}) {
        core::Scene s = floorScene();
        core::Light p = makeLight(core::LightType::Point);
        p.position = {0.2, 1.0, 0.4};
        s.lights.push_back(p);
        s.objects[0].transform.scale = {1.0, 1.0, 1.0};
        const double distance = 3.0;
        s.camera.eye = {0.0, distance * std::sin(g), distance * std::cos(g)};
        s.camera.target = {0.0, 0.0, 0.0};
        s.camera.fovYDeg = glm::degrees(1.6 * g);
        const Comparison c = compare(s);
        expectAgrees(c, g > 1e-4 ? "grazing view 1e-3" : "grazing view 1e-5", kTolerance, 0.2);
    }
}

TEST_F(NumericsGl, lightBehindTheSurfaceGivesAmbientOnlyForEveryLightType)
{
    core::Scene s = floorScene();
    core::Light p = makeLight(core::LightType::Point);
    p.position = {0.2, -0.5, 0.1};
    core::Light sun = makeLight(core::LightType::Directional);
    sun.direction = {0.2, 1.0, 0.1};
    core::Light spot = makeLight(core::LightType::Spot);
    spot.position = {0.0, -1.0, 0.0};
    spot.direction = {0.0, 1.0, 0.0};
    spot.cutoffDeg = 60.0;
    s.lights.push_back(p);
    s.lights.push_back(sun);
    s.lights.push_back(spot);
    s.objects[0].material.shininess = 0.0;  // even 0^0 = 1 does not light it from behind
    expectAgrees(compare(s), "light behind");
    expectEveryCoveredPixel(renderGl(s), s.objects[0].material.ka * 0.1, 1e-6, "light behind");
}

// ---- camera -----------------------------------------------------------------------------------

TEST_F(NumericsGl, eyeAlmostOnTheUpAxisStillGivesTheImage)
{
    core::Scene s = litFloor();
    s.camera.eye = {1e-9, 4.0, 0.0};
    s.camera.target = {0.0, 0.0, 0.0};
    s.camera.up = {0.0, 1.0, 0.0};
    expectAgrees(compare(s), "eye 1e-9 off the up axis");
}

TEST_F(NumericsGl, eyeInsideAnObjectSeesItsInsideLitTwoSided)
{
    core::Scene s = litFloor();
    s.objects[0].geometry.kind = core::GeometryKind::Cube;
    s.objects[0].transform.scale = {2.0, 2.0, 2.0};
    s.lights[1].position = {0.5, 0.5, 0.5};
    s.camera.eye = {0.2, 0.1, 0.3};
    s.camera.target = {1.0, 0.3, -2.0};
    s.camera.up = {0.0, 1.0, 0.0};
    const Comparison c = compare(s);
    expectAgrees(c, "eye inside a cube", kTolerance, 0.9);
    EXPECT_GT(peakOf(c.gl), 0.1);  // lit from inside, not culled or clipped away
}

TEST_F(NumericsGl, extremeSceneScalesGiveTheSameImage)
{
    // The whole scene scaled by 1e-6 and 1e6 (attenuation [1, 0, 0] keeps the image the same):
    // the near and far planes follow the scene; the image matches the unit scene's.
    const core::Scene unit = litFloor();
    core::Scene unitNoAtt = unit;
    unitNoAtt.lights[1].attenuation = {1.0, 0.0, 0.0};
    const core::Image reference = renderGl(unitNoAtt);
    for (double scale : {1e-6, 1e6}) {
        core::Scene s = unitNoAtt;
        s.camera.eye *= scale;
        s.camera.target *= scale;
        s.objects[0].transform.scale *= scale;
        s.objects[0].transform.scale.y = 1.0;
        s.lights[1].position *= scale;
        const Comparison c = compare(s);
        expectAgrees(c, scale < 1 ? "scene scale 1e-6" : "scene scale 1e6");
        double d = 0.0;
        size_t same = 0;
        for (size_t i = 0; i < c.gl.rgba.size(); i += 4) {
            if (c.gl.rgba[i + 3] != reference.rgba[i + 3])
                continue;
            ++same;
            for (int k = 0; k < 3; ++k)
                d = std::max(d, double(std::abs(c.gl.rgba[i + k] - reference.rgba[i + k])));
        }
        EXPECT_GT(same, size_t(kW * kH * 9 / 10));
        EXPECT_LE(d, kTolerance);
    }
}

// ---- the editor's warning -----------------------------------------------------------------

TEST(NumericsEditor, shininessPastTheStableRangeWarnsAndIsStillApplied)
{
    ui::Document doc;
    ui::StabilityIndicator indicator(&doc);
    core::Material m = doc.scene().objects.at(0).material;
    m.shininess = 100.0;
    ASSERT_TRUE(doc.setMaterial(0, m));
    EXPECT_EQ(indicator.warningCount(), 0);
    EXPECT_TRUE(indicator.isHidden());
    m.shininess = 2.0 * core::kStableShininessMax;
    ASSERT_TRUE(doc.setMaterial(0, m));  // warned, not refused
    EXPECT_DOUBLE_EQ(doc.scene().objects.at(0).material.shininess, 2.0 * core::kStableShininessMax);
    EXPECT_EQ(indicator.warningCount(), 1);
    EXPECT_FALSE(indicator.isHidden());
    // In the panels' words (ui/userwords.h), not the file's JSON path.
    const QString where = ui::describeScenePath("objects[0].material.shininess", doc.scene());
    EXPECT_TRUE(where.contains(QStringLiteral("shininess α"))) << where.toStdString();
    EXPECT_TRUE(indicator.text().contains(where)) << indicator.text().toStdString();
    EXPECT_TRUE(indicator.toolTip().contains(where));
    EXPECT_FALSE(indicator.text().contains(QStringLiteral("objects[0]")));
    m.shininess = 32.0;
    ASSERT_TRUE(doc.setMaterial(0, m));
    EXPECT_EQ(indicator.warningCount(), 0);
    EXPECT_TRUE(indicator.isHidden());
}

}  // namespace

int main(int argc, char **argv)
{
    return gltest::runGlTests(argc, argv, gltest::AppKind::Widgets, true, "numerics_gl_test");
}
