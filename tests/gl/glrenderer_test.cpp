// GL renderer against the CPU ground truth and against its own laws. Needs an OpenGL 3.3
// context: run under Xvfb (`xvfb-run -a ctest -L gl`). Own main: a QGuiApplication and one
// offscreen context current for every test.
#include "core/cpu/cpurenderer.h"
#include "core/io/sceneio.h"
#include "core/model/phongshading.h"
#include "support/gltestsupport.h"
#include "ui/gl/glrenderer.h"
#include "ui/widgets/viewport.h"

#include <QGuiApplication>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>

namespace {

class GlRendererTest : public gltest::RendererTest
{
protected:
    core::Image render(const core::Scene &scene, int w, int h, core::TermView view = core::TermView::Combined,
                       int samples = 1)
    {
        ui::RenderOptions options;
        options.termView = view;
        core::Image image = m_renderer.renderToImage(scene, w, h, samples, options);
        EXPECT_FALSE(image.empty()) << m_renderer.lastError().toStdString();
        return image;
    }
};

using gltest::makeLight;

// A plane (exact in both renderers) under a point light, an ambient and a directional light,
// seen at an angle so that the image holds the plane, its highlight and background.
core::Scene planeScene()
{
    core::Scene s;
    s.camera.eye = {0.0, 2.0, 3.5};
    s.camera.target = {0.0, 0.0, 0.0};
    s.camera.fovYDeg = 45.0;
    s.background = {0.05, 0.05, 0.08};
    s.shading.interpolation = core::Interpolation::Phong;
    core::Light ambient = makeLight(core::LightType::Ambient, {0.2, 0.2, 0.2});
    core::Light point = makeLight(core::LightType::Point, {1.0, 0.9, 0.8});
    point.position = {0.3, 1.2, 0.5};
    point.attenuation = {1.0, 0.1, 0.05};
    core::Light directional = makeLight(core::LightType::Directional, {0.3, 0.3, 0.4});
    directional.direction = {-1.0, -2.0, -0.5};
    s.lights = {ambient, point, directional};
    core::Object plane;
    plane.name = "floor";
    plane.geometry.kind = core::GeometryKind::Plane;
    plane.transform.scale = {1.5, 1.0, 1.5};
    plane.transform.rotateDeg = {0.0, 20.0, 0.0};
    plane.material.ka = {0.3, 0.3, 0.3};
    plane.material.kd = {0.5, 0.4, 0.3};
    plane.material.ks = {0.6, 0.6, 0.6};
    plane.material.shininess = 20.0;
    s.objects = {plane};
    return s;
}

struct Agreement
{
    double fractionWithin = 0.0;
    double maxDiff = 0.0;
    double maxDiffSameCoverage = 0.0;  // over pixels that both images cover or both leave empty
};

// Per pixel, the largest |a − b| over r, g, b; the fraction of pixels within `tolerance`.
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
        if (a.rgba[p * 4 + 3] == b.rgba[p * 4 + 3])
            r.maxDiffSameCoverage = std::max(r.maxDiffSameCoverage, d);
        within += d <= tolerance ? 1 : 0;
    }
    r.fractionWithin = double(within) / double(n);
    return r;
}

TEST_F(GlRendererTest, planeMatchesCpuGroundTruthWithinTwoLevelsOnNearlyAllPixels)
{
    const core::Scene scene = planeScene();
    const int w = 200, h = 150;
    const core::Image gl = render(scene, w, h);
    core::CpuRenderOptions options;
    options.width = w;
    options.height = h;
    const core::Image cpu = core::renderCpu(scene, options);
    ASSERT_EQ(gl.width, cpu.width);
    ASSERT_EQ(gl.height, cpu.height);
    const Agreement a = compare(gl, cpu, 2.0 / 255.0);
    std::printf("GL vs CPU, plane %dx%d: %.4f %% of pixels within 2/255, max diff %.2f/255 (%.4f/255 where "
                "coverage agrees)\n",
                w, h, 100.0 * a.fractionWithin, 255.0 * a.maxDiff, 255.0 * a.maxDiffSameCoverage);
    EXPECT_GE(a.fractionWithin, 0.995);
    // The plane must be in the picture, or the comparison says nothing.
    size_t covered = 0;
    for (size_t p = 0; p < size_t(w) * size_t(h); ++p)
        covered += cpu.rgba[p * 4 + 3] > 0.5f ? 1 : 0;
    EXPECT_GT(covered, size_t(w) * size_t(h) / 4);
}

TEST_F(GlRendererTest, planeUnderSpotsWithBlinnPhongAndSrgbMatchesCpuGroundTruth)
{
    core::Scene scene = planeScene();
    scene.shading.reflection = core::Reflection::BlinnPhong;
    scene.encoding = core::Encoding::Srgb;
    core::Light spot = makeLight(core::LightType::Spot, {0.9, 0.9, 1.0});
    spot.position = {-0.4, 1.5, 0.2};
    spot.direction = {0.2, -1.0, 0.1};
    spot.cutoffDeg = 35.0;
    spot.exponent = 6.0;
    spot.attenuation = {1.0, 0.0, 0.2};
    core::Light wide = spot;  // a 180° spot is a point light
    wide.cutoffDeg = 180.0;
    wide.position = {0.8, 0.7, -0.6};
    wide.intensity = {0.3, 0.2, 0.1};
    scene.lights.push_back(spot);
    scene.lights.push_back(wide);
    const int w = 200, h = 150;
    const core::Image gl = render(scene, w, h);
    core::CpuRenderOptions options;
    options.width = w;
    options.height = h;
    const core::Image cpu = core::renderCpu(scene, options);
    const Agreement a = compare(gl, cpu, 2.0 / 255.0);
    std::printf("GL vs CPU, spots + blinn-phong + srgb plane %dx%d: %.4f %% within 2/255, max diff %.2f/255 "
                "(%.4f/255 where coverage agrees)\n",
                w, h, 100.0 * a.fractionWithin, 255.0 * a.maxDiff, 255.0 * a.maxDiffSameCoverage);
    EXPECT_GE(a.fractionWithin, 0.995);
}

TEST_F(GlRendererTest, veryShinyHighlightMatchesCpuInFloat)
{
    // alpha = 1e4: the highlight is a few pixels wide, where cos^alpha needs 1 − cos accurately
    // (powCosine on chords); a float dot product would be off by 1e-7 · 1e4 in the exponent.
    core::Scene scene = planeScene();
    scene.lights = {scene.lights[1]};
    scene.lights[0].attenuation = {1.0, 0.0, 0.0};
    scene.objects[0].material.shininess = 1e4;
    scene.objects[0].material.ks = {1.0, 1.0, 1.0};
    scene.objects[0].material.kd = {0.0, 0.0, 0.0};  // specular only: the peak is the highlight
    const int w = 200, h = 150;
    const core::Image gl = render(scene, w, h);
    core::CpuRenderOptions options;
    options.width = w;
    options.height = h;
    const core::Image cpu = core::renderCpu(scene, options);
    const Agreement a = compare(gl, cpu, 2.0 / 255.0);
    double peak = 0.0;
    for (size_t i = 0; i < cpu.rgba.size(); i += 4)
        peak = std::max(peak, double(cpu.rgba[i + 2]));
    std::printf(
        "GL vs CPU, alpha 1e4 highlight: %.4f %% within 2/255, max diff %.4f/255 where coverage agrees, "
        "peak %.3f\n",
        100.0 * a.fractionWithin, 255.0 * a.maxDiffSameCoverage, peak);
    EXPECT_GT(peak, 0.05);  // the highlight is in the picture (its peak falls between pixel centres)
    EXPECT_GE(a.fractionWithin, 0.995);
    EXPECT_LE(a.maxDiffSameCoverage, 2.0 / 255.0);
}

TEST_F(GlRendererTest, sphereCentreIsLitInItsMaterialColourAboveBackground)
{
    const core::Scene scene = core::ballScene();  // red plastic ball, key light
    const core::Image img = render(scene, 128, 128);
    const float *centre = img.pixel(64, 64);
    const float *corner = img.pixel(0, 0);
    EXPECT_GT(centre[0], corner[0] + 0.2f);  // red well above the background
    EXPECT_GT(centre[0], 2.0f * centre[1]);  // red material: red dominates
    EXPECT_GT(centre[0], 2.0f * centre[2]);
    EXPECT_FLOAT_EQ(centre[3], 1.0f);  // covered
    EXPECT_FLOAT_EQ(corner[3], 0.0f);  // background
    EXPECT_NEAR(corner[0], 0.05f, 1e-6f);
    EXPECT_NEAR(corner[2], 0.08f, 1e-6f);
}

TEST_F(GlRendererTest, renderToImageHasTheAskedSizeWithAndWithoutMultisampling)
{
    const core::Scene scene = core::ballScene();
    for (int samples : {1, 4}) {
        const core::Image img = render(scene, 123, 45, core::TermView::Combined, samples);
        EXPECT_EQ(img.width, 123);
        EXPECT_EQ(img.height, 45);
        EXPECT_EQ(img.rgba.size(), size_t(123) * 45 * 4);
    }
}

TEST_F(GlRendererTest, imageRowZeroIsTheTop)
{
    core::Scene scene = planeScene();  // the plane is below the eye: it fills the bottom rows
    scene.camera.eye = {0.0, 0.5, 2.0};
    scene.camera.target = {0.0, 0.5, 0.0};
    const core::Image img = render(scene, 64, 64);
    EXPECT_FLOAT_EQ(img.pixel(32, 0)[3], 0.0f);   // top row: sky
    EXPECT_FLOAT_EQ(img.pixel(32, 63)[3], 1.0f);  // bottom row: the plane
}

TEST_F(GlRendererTest, multisamplingAveragesCoverageAtTheSilhouette)
{
    const core::Scene scene = core::ballScene();
    const core::Image img = render(scene, 96, 96, core::TermView::Combined, 4);
    size_t partial = 0;
    for (size_t p = 0; p < size_t(96) * 96; ++p) {
        const float a = img.rgba[p * 4 + 3];
        partial += (a > 0.0f && a < 1.0f) ? 1 : 0;
    }
    EXPECT_GT(partial, size_t(20));  // edge pixels have fractional alpha
}

/// CONTRACT §3: a multisampled pixel is the mean of its samples' linear values, then clamped.
/// A ball ten times overexposed (every covered sample 10, the black background 0): an edge
/// pixel with coverage a is clamp(10 a), white from a = 0.1 on; clamping each sample first
/// would give a instead.
TEST_F(GlRendererTest, multisampledOverexposedEdgesAreTheClampOfTheLinearMean)
{
    core::Scene scene = core::ballScene();
    scene.background = core::Color(0.0);
    scene.lights.resize(1);
    scene.lights[0].type = core::LightType::Ambient;
    scene.lights[0].intensity = core::Color(10.0);
    scene.objects[0].material.ka = core::Color(1.0);
    const core::Image img = render(scene, 96, 96, core::TermView::Combined, 4);
    size_t edges = 0;
    for (size_t p = 0; p < size_t(96) * 96; ++p) {
        const float a = img.rgba[p * 4 + 3];
        if (!(a >= 0.2f && a < 1.0f))
            continue;
        ++edges;
        for (int c = 0; c < 3; ++c)
            EXPECT_FLOAT_EQ(img.rgba[p * 4 + size_t(c)], 1.0f) << "pixel " << p << ", coverage " << a;
    }
    EXPECT_GT(edges, size_t(20));
}

/// CONTRACT §3's float output from the export path: ImageValues::Linear holds the pixel means
/// before the clamp and the encoding, so where nothing clips the encoded image is their
/// encoding (within the 8-bit step), and an overexposed surface keeps its value above 1.
TEST_F(GlRendererTest, linearImageValuesAreTheUnclampedMeansTheEncodedImageClampsAndEncodes)
{
    core::Scene scene = planeScene();
    scene.encoding = core::Encoding::Srgb;
    scene.objects.push_back(core::ballScene().objects.front());
    scene.objects.back().transform.translate = {0.0, 0.6, 0.0};
    scene.objects.back().transform.scale = {0.5, 0.5, 0.5};
    scene.objects.back().material.ka = core::Color(20.0);  // 20 × ambient 0.2: 4, overexposed
    for (int samples : {1, 4}) {
        const core::Image encoded = m_renderer.renderToImage(scene, 120, 90, samples);
        const core::Image linear =
            m_renderer.renderToImage(scene, 120, 90, samples, {}, ui::GlRenderer::ImageValues::Linear);
        ASSERT_FALSE(encoded.empty() || linear.empty()) << m_renderer.lastError().toStdString();
        size_t over = 0;
        for (size_t p = 0; p < size_t(120) * 90; ++p) {
            EXPECT_EQ(linear.rgba[p * 4 + 3], encoded.rgba[p * 4 + 3]) << "coverage, pixel " << p;
            for (int c = 0; c < 3; ++c) {
                const double v = linear.rgba[p * 4 + size_t(c)];
                over += v > 1.5 ? 1 : 0;
                EXPECT_NEAR(core::encodeChannel(v, scene.encoding), encoded.rgba[p * 4 + size_t(c)], 1.0 / 255.0)
                    << samples << " samples, pixel " << p;
            }
        }
        EXPECT_GT(over, size_t(300)) << "the ball's overexposed values are kept above 1";
    }
}

/// Gouraud under multisampling: a pixel a triangle covers in part takes the colour inside the
/// triangle (centroid), not the one extrapolated to the pixel's centre beyond its edge, which
/// went below 0 at dark edges and, kept by the linear mean (CONTRACT §3), darkened them. The
/// scene is app/bench/scripts' "four-types-gouraud" (a ball, a box and a floor under the four
/// light types): 202 negative values at 400 × 300 with 4 samples before.
TEST_F(GlRendererTest, multisampledGouraudColoursAreTakenInsideTheTriangleSoNoneIsNegative)
{
    const auto parsed = core::parseScene(
        R"({"format":"phong-scene","version":1,"camera":{"eye":[0,1.5,5],"target":[0,-0.35,0],"up":)"
        R"([0,1,0],"fovYDeg":45},"background":[0.05,0.05,0.08],"shading":{"reflection":"phong","int)"
        R"(erpolation":"gouraud"},"output":{"encoding":"direct"},"lights":[{"type":"ambient","inten)"
        R"(sity":[0.15,0.15,0.15]},{"type":"point","intensity":[0.7,0.7,0.7],"position":[2,2,3],"at)"
        R"(tenuation":[1,0.05,0.01]},{"type":"directional","intensity":[0.4,0.3,0.3],"direction":[-)"
        R"(1,-0.5,-1]},{"type":"spot","intensity":[0.9,0.9,0.6],"position":[0,3,1],"direction":[0,-)"
        R"(1,-0.2],"cutoffDeg":35,"exponent":6,"attenuation":[1,0,0.05]}],"objects":[{"name":"ball")"
        R"(,"geometry":{"builtin":"sphere","segments":48},"transform":{"translate":[-1.1,0,0],"rota)"
        R"(teDeg":[0,0,0],"scale":[1,1,1]},"material":{"name":"red plastic","ka":[0.1,0,0],"kd":[0.)"
        R"(6,0.05,0.05],"ks":[0.5,0.5,0.5],"shininess":32}},{"name":"box","geometry":{"builtin":"cu)"
        R"(be"},"transform":{"translate":[1.1,0,0],"rotateDeg":[20,35,0],"scale":[0.7,0.7,0.7]},"ma)"
        R"(terial":{"name":"gold","ka":[0.25,0.2,0.07],"kd":[0.75,0.6,0.23],"ks":[0.63,0.56,0.37],")"
        R"(shininess":51.2}},{"name":"floor","geometry":{"builtin":"plane"},"transform":{"translate)"
        R"(":[0,-1,0],"rotateDeg":[0,0,0],"scale":[4,1,4]},"material":{"name":"matte","ka":[0.1,0.1)"
        R"(,0.1],"kd":[0.2,0.6,0.3],"ks":[0,0,0],"shininess":10}}]})",
        "four-types-gouraud");
    ASSERT_TRUE(parsed.ok()) << parsed.error().message();
    const core::Image linear =
        m_renderer.renderToImage(parsed.value(), 400, 300, 4, {}, ui::GlRenderer::ImageValues::Linear);
    ASSERT_FALSE(linear.empty()) << m_renderer.lastError().toStdString();
    size_t negative = 0;
    for (size_t p = 0; p < size_t(400) * 300; ++p)
        for (int c = 0; c < 3; ++c)
            negative += linear.rgba[p * 4 + size_t(c)] < 0.0f ? 1 : 0;
    EXPECT_EQ(negative, size_t(0));
}

TEST_F(GlRendererTest, ambientDiffuseAndSpecularTermViewsAddUpToCombined)
{
    // Dim enough that no channel clamps, background black so it does not add up three times.
    core::Scene scene = planeScene();
    scene.background = {0.0, 0.0, 0.0};
    for (core::Light &l : scene.lights)
        l.intensity *= 0.25;
    scene.objects.push_back(core::ballScene().objects.front());
    scene.objects.back().transform.translate = {0.0, 0.6, 0.0};
    scene.objects.back().transform.scale = {0.5, 0.5, 0.5};
    const int w = 120, h = 90;
    const core::Image ambient = render(scene, w, h, core::TermView::Ambient);
    const core::Image diffuse = render(scene, w, h, core::TermView::Diffuse);
    const core::Image specular = render(scene, w, h, core::TermView::Specular);
    const core::Image combined = render(scene, w, h, core::TermView::Combined);
    double maxDiff = 0.0, maxCombined = 0.0, maxSpecular = 0.0;
    for (size_t i = 0; i < combined.rgba.size(); ++i) {
        if (i % 4 == 3)
            continue;
        maxDiff = std::max(maxDiff, double(std::abs(ambient.rgba[i] + diffuse.rgba[i] + specular.rgba[i] -
                                                    combined.rgba[i])));
        maxCombined = std::max(maxCombined, double(combined.rgba[i]));
        maxSpecular = std::max(maxSpecular, double(specular.rgba[i]));
    }
    EXPECT_LT(maxCombined, 1.0);   // nothing clamped, or the law would not hold
    EXPECT_GT(maxSpecular, 0.01);  // each term is really there
    EXPECT_LT(maxDiff, 1e-5);
}

TEST_F(GlRendererTest, flatShadingOfAPlaneEqualsPhongShadingBecauseItsNormalIsConstant)
{
    core::Scene scene = planeScene();
    const core::Image phong = render(scene, 100, 75);
    scene.shading.interpolation = core::Interpolation::Flat;
    const core::Image flat = render(scene, 100, 75);
    EXPECT_LT(compare(phong, flat, 0.0).maxDiff, 1e-4);
}

TEST_F(GlRendererTest, gouraudInterpolatesVertexColoursSoItMissesAHighlightInsideAFace)
{
    // The point light's highlight sits in the middle of the plane, away from its 4 vertices.
    core::Scene scene = planeScene();
    scene.lights = {scene.lights[1]};
    scene.lights[0].position = {0.0, 0.5, 0.6};
    scene.objects[0].material.shininess = 200.0;
    const core::Image phong = render(scene, 100, 75);
    scene.shading.interpolation = core::Interpolation::Gouraud;
    const core::Image gouraud = render(scene, 100, 75);
    double peakPhong = 0.0, peakGouraud = 0.0;
    for (size_t i = 0; i < phong.rgba.size(); i += 4) {
        peakPhong = std::max(peakPhong, double(phong.rgba[i]));
        peakGouraud = std::max(peakGouraud, double(gouraud.rgba[i]));
    }
    EXPECT_GT(peakPhong, peakGouraud + 0.2);
}

TEST_F(GlRendererTest, srgbEncodingAppliesToObjectsAndBackground)
{
    core::Scene scene = core::ballScene();
    const core::Image direct = render(scene, 64, 64);
    scene.encoding = core::Encoding::Srgb;
    const core::Image srgb = render(scene, 64, 64);
    EXPECT_NEAR(srgb.pixel(0, 0)[0], core::srgbEncode(0.05), 1e-5);
    const float *d = direct.pixel(32, 32), *s = srgb.pixel(32, 32);
    EXPECT_NEAR(s[0], core::srgbEncode(d[0]), 1e-4);
}

TEST_F(GlRendererTest, everyShaderVariantCompilesAndRenders)
{
    core::Scene scene = planeScene();
    core::Light spot = makeLight(core::LightType::Spot, {1.0, 1.0, 1.0});
    spot.position = {0.0, 2.0, 0.0};
    spot.cutoffDeg = 30.0;
    spot.exponent = 4.0;
    spot.attenuation = {1.0, 0.0, 0.1};
    core::Light wideSpot = spot;
    wideSpot.cutoffDeg = 180.0;
    scene.lights.push_back(spot);
    scene.lights.push_back(wideSpot);
    for (auto interp : {core::Interpolation::Flat, core::Interpolation::Gouraud, core::Interpolation::Phong})
        for (auto refl : {core::Reflection::Phong, core::Reflection::BlinnPhong})
            for (auto enc : {core::Encoding::Direct, core::Encoding::Srgb})
                for (auto view : {core::TermView::Combined, core::TermView::Ambient, core::TermView::Diffuse,
                                  core::TermView::Specular}) {
                    scene.shading = {refl, interp};
                    scene.encoding = enc;
                    const core::Image img = render(scene, 32, 24, view);
                    ASSERT_FALSE(img.empty()) << core::variantKeyFor(scene, view).name();
                    EXPECT_TRUE(m_renderer.lastError().isEmpty()) << m_renderer.lastError().toStdString();
                }
}

TEST_F(GlRendererTest, spotConeLightsOnlyInsideItsCutoff)
{
    core::Scene scene = planeScene();
    core::Light spot = makeLight(core::LightType::Spot, {1.0, 1.0, 1.0});
    spot.position = {0.0, 1.0, 0.0};
    spot.direction = {0.0, -1.0, 0.0};
    spot.cutoffDeg = 20.0;
    scene.lights = {spot};
    scene.camera.eye = {0.0, 3.0, 0.0};
    scene.camera.up = {0.0, 0.0, -1.0};
    scene.objects[0].transform = {};
    scene.objects[0].material.ks = {0.0, 0.0, 0.0};
    const core::Image img = render(scene, 101, 101);
    EXPECT_GT(img.pixel(50, 50)[0], 0.3f);        // under the spot
    EXPECT_FLOAT_EQ(img.pixel(85, 50)[0], 0.0f);  // on the plane, outside the cone
    EXPECT_FLOAT_EQ(img.pixel(85, 50)[3], 1.0f);
}

}  // namespace

int main(int argc, char **argv)
{
    return gltest::runGlTests(argc, argv, gltest::AppKind::Gui, true, "glrenderer_test");
}
