// Laws of the exact CPU renderer (core/cpu/cpurenderer.h): geometry it must get right by
// projection, sampling, precision, term views and the transform order of CONTRACT §2.
#include "core/cpu/cpurenderer.h"
#include "core/model/phongshading.h"

#include <gtest/gtest.h>

#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <cmath>

namespace {

using core::Image;

core::Light ambientLight(double i)
{
    core::Light l;
    l.type = core::LightType::Ambient;
    l.intensity = core::Color(i);
    return l;
}

core::Light directionalLight(core::Vec3 dir, double i)
{
    core::Light l;
    l.type = core::LightType::Directional;
    l.direction = dir;
    l.intensity = core::Color(i);
    return l;
}

core::Object object(core::GeometryKind kind)
{
    core::Object o;
    o.geometry.kind = kind;
    return o;
}

Image render(const core::Scene &s, int w, int h, int samples = 1,
             core::TermView view = core::TermView::Combined, bool floatPrecision = false)
{
    core::CpuRenderOptions o;
    o.width = w;
    o.height = h;
    o.samples = samples;
    o.termView = view;
    o.floatPrecision = floatPrecision;
    return core::renderCpu(s, o);
}

/// Pixel coordinates (i, j as continuous values, pixel centres at integers) of a world point.
glm::dvec2 projectToPixel(const core::Scene &s, int w, int h, glm::dvec3 p)
{
    const glm::dmat4 pv =
        core::projectionMatrix(s.camera, double(w) / double(h), 0.1, 100.0) * core::viewMatrix(s.camera);
    const glm::dvec4 c = pv * glm::dvec4(p, 1.0);
    const double x = c.x / c.w, y = c.y / c.w;
    return {(x + 1.0) * 0.5 * w - 0.5, (1.0 - y) * 0.5 * h - 0.5};
}

struct Box
{
    double minI = 1e9, maxI = -1e9, minJ = 1e9, maxJ = -1e9;
};

Box coverageBox(const Image &img)
{
    Box b;
    for (int j = 0; j < img.height; ++j)
        for (int i = 0; i < img.width; ++i)
            if (img.pixel(i, j)[3] > 0.5f) {
                b.minI = std::min(b.minI, double(i));
                b.maxI = std::max(b.maxI, double(i));
                b.minJ = std::min(b.minJ, double(j));
                b.maxJ = std::max(b.maxJ, double(j));
            }
    return b;
}

TEST(CpuRenderer, sphereSilhouetteRadiusMatchesProjection)
{
    core::Scene s = core::ballScene();
    const int w = 400, h = 400;
    const Image img = render(s, w, h);
    // Unit sphere seen from distance 4: angular radius asin(1/4); in pixels tanθ / tan(fov/2) · H/2.
    const double theta = std::asin(1.0 / 4.0);
    const double radiusPx = std::tan(theta) / std::tan(glm::radians(22.5)) * h / 2.0;
    int row = 0, col = 0;
    for (int i = 0; i < w; ++i)
        row += img.pixel(i, h / 2)[3] > 0.5f;
    for (int j = 0; j < h; ++j)
        col += img.pixel(w / 2, j)[3] > 0.5f;
    EXPECT_NEAR(row, 2.0 * radiusPx, 1.5);
    EXPECT_NEAR(col, 2.0 * radiusPx, 1.5);
    // The covered area is the projected disc (a circle, not a tessellated polygon).
    double area = 0.0;
    for (int j = 0; j < h; ++j)
        for (int i = 0; i < w; ++i)
            area += img.pixel(i, j)[3];
    EXPECT_NEAR(area, M_PI * radiusPx * radiusPx, 2.0 * M_PI * radiusPx * 0.6);
}

TEST(CpuRenderer, backgroundWhereNothingIs)
{
    core::Scene s = core::ballScene();
    s.background = {0.25, 0.5, 2.0};  // 2.0 is clamped like every pixel
    s.encoding = core::Encoding::Srgb;
    const Image img = render(s, 64, 48);
    const float corner[4] = {img.pixel(0, 0)[0], img.pixel(0, 0)[1], img.pixel(0, 0)[2], img.pixel(0, 0)[3]};
    EXPECT_NEAR(corner[0], core::srgbEncode(0.25), 1e-6);
    EXPECT_NEAR(corner[1], core::srgbEncode(0.5), 1e-6);
    EXPECT_NEAR(corner[2], 1.0, 1e-6);
    EXPECT_EQ(corner[3], 0.0f);

    s.objects.clear();
    const Image empty = render(s, 32, 24);
    for (int j = 0; j < empty.height; ++j)
        for (int i = 0; i < empty.width; ++i)
            for (int k = 0; k < 4; ++k)
                ASSERT_EQ(empty.pixel(i, j)[k], corner[k]) << i << "," << j;
}

TEST(CpuRenderer, sphereHighlightLiesAtMirrorDirection)
{
    core::Scene s;
    s.camera.eye = {0, 0, 4};
    const core::Vec3 toLight = glm::normalize(core::Vec3(1.0, 1.2, 0.8));
    s.lights = {directionalLight(-toLight, 1.0)};
    core::Object ball = object(core::GeometryKind::Sphere);
    ball.material.ks = core::Color(0.5);
    ball.material.shininess = 200.0;
    s.objects = {ball};
    const int w = 300, h = 300;
    const Image img = render(s, w, h, 1, core::TermView::Specular);
    // r·v = 1 where n bisects l and v(p); on the unit sphere p = n: iterate to the fixed point.
    glm::dvec3 n = glm::normalize(toLight + glm::normalize(s.camera.eye));
    for (int it = 0; it < 100; ++it)
        n = glm::normalize(toLight + glm::normalize(s.camera.eye - n));
    const glm::dvec2 expected = projectToPixel(s, w, h, n);
    int bi = 0, bj = 0;
    float best = -1.0f;
    for (int j = 0; j < h; ++j)
        for (int i = 0; i < w; ++i)
            if (img.pixel(i, j)[0] > best) {
                best = img.pixel(i, j)[0];
                bi = i;
                bj = j;
            }
    EXPECT_NEAR(bi, expected.x, 1.0);
    EXPECT_NEAR(bj, expected.y, 1.0);
    EXPECT_NEAR(best, 0.5, 0.01);  // ks · I at the peak (up to the pixel grid)
}

TEST(CpuRenderer, stratifiedSamplesAreCentresOfEqualAreaCells)
{
    for (int n = 1; n <= 20; ++n) {
        const std::vector<glm::dvec2> s = core::stratifiedSamples(n);
        ASSERT_EQ(int(s.size()), n);
        glm::dvec2 mean(0.0);
        for (const glm::dvec2 &p : s) {
            EXPECT_GT(p.x, 0.0);
            EXPECT_LT(p.x, 1.0);
            EXPECT_GT(p.y, 0.0);
            EXPECT_LT(p.y, 1.0);
            mean += p / double(n);
        }
        // Centres of equal-area cells average to the pixel's centroid.
        EXPECT_NEAR(mean.x, 0.5, 1e-12) << n;
        EXPECT_NEAR(mean.y, 0.5, 1e-12) << n;
    }
    EXPECT_EQ(core::stratifiedSamples(1)[0], glm::dvec2(0.5, 0.5));
    const std::vector<glm::dvec2> four = core::stratifiedSamples(4);
    EXPECT_EQ(four[0], glm::dvec2(0.25, 0.25));
    EXPECT_EQ(four[3], glm::dvec2(0.75, 0.75));
}

TEST(CpuRenderer, fourSamplesAreTheEncodedMeanOfTheLinearSubPixelSamples)
{
    // With 4 samples a pixel's samples sit at the centres of its 2×2 quarters, which are the
    // pixel centres of the same view at twice the resolution. CONTRACT §3: the pixel is the mean
    // of the samples' linear, unclamped values, then clamped and encoded; the lights are made
    // four times brighter so that the silhouettes are overexposed edges, where clamping each
    // sample first would give a darker value.
    core::Scene s = core::ballScene();
    s.encoding = core::Encoding::Srgb;
    for (core::Light &l : s.lights)
        l.intensity *= 4.0;
    const int w = 80, h = 60;
    const Image four = render(s, w, h, 4);
    core::CpuRenderOptions linear;
    linear.width = 2 * w;
    linear.height = 2 * h;
    linear.linear = true;
    const Image fine = core::renderCpu(s, linear);
    int compared = 0, silhouette = 0, overexposedEdges = 0;
    for (int j = 0; j < h; ++j)
        for (int i = 0; i < w; ++i) {
            double mean[4] = {0, 0, 0, 0};
            bool clips = false;
            for (int dj = 0; dj < 2; ++dj)
                for (int di = 0; di < 2; ++di)
                    for (int k = 0; k < 4; ++k) {
                        const float x = fine.pixel(2 * i + di, 2 * j + dj)[k];
                        mean[k] += 0.25 * double(x);
                        clips = clips || (k < 3 && x > 1.0f);
                    }
            if (std::abs(float(mean[3]) - four.pixel(i, j)[3]) > 1e-6f) {
                ++silhouette;  // a sample on the very edge may fall either way in rounding
                continue;
            }
            overexposedEdges += clips && mean[3] > 0.1 && mean[3] < 0.9;
            for (int k = 0; k < 3; ++k)
                ASSERT_NEAR(four.pixel(i, j)[k], core::encodeChannel(mean[k], s.encoding), 2e-6) << i << "," << j;
            ASSERT_NEAR(four.pixel(i, j)[3], mean[3], 2e-6) << i << "," << j;
            ++compared;
        }
    EXPECT_GT(overexposedEdges, 5);
    EXPECT_LE(silhouette, 2);
    EXPECT_GT(compared, w * h - 3);
    // And the sampled image really is anti-aliased: some pixels are partly covered.
    int partial = 0;
    for (int j = 0; j < h; ++j)
        for (int i = 0; i < w; ++i)
            partial += four.pixel(i, j)[3] > 0.1f && four.pixel(i, j)[3] < 0.9f;
    EXPECT_GT(partial, 20);
}

TEST(CpuRenderer, floatAgreesWithDoubleOnDefaultScene)
{
    const core::Scene s = core::ballScene();
    const Image d = render(s, 200, 150, 1, core::TermView::Combined, false);
    const Image f = render(s, 200, 150, 1, core::TermView::Combined, true);
    double maxDiff = 0.0;
    int coverageDiffers = 0;
    for (int j = 0; j < d.height; ++j)
        for (int i = 0; i < d.width; ++i) {
            if (d.pixel(i, j)[3] != f.pixel(i, j)[3]) {
                ++coverageDiffers;
                continue;
            }
            for (int k = 0; k < 3; ++k)
                maxDiff = std::max(maxDiff, double(std::abs(d.pixel(i, j)[k] - f.pixel(i, j)[k])));
        }
    std::printf("float vs double: max difference %.3g, %d silhouette pixels differ\n", maxDiff,
                coverageDiffers);
    EXPECT_LT(maxDiff, 1e-3);
    EXPECT_LE(coverageDiffers, 10);
}

TEST(CpuRenderer, termViewsAddUpToCombined)
{
    // A dim scene so that nothing is clamped: then ambient + diffuse + specular = combined.
    core::Scene s = core::ballScene();
    s.background = {0, 0, 0};
    core::Light spot;
    spot.type = core::LightType::Spot;
    spot.position = {0, 3, 1};
    spot.direction = {0, -1, -0.3};
    spot.cutoffDeg = 40;
    spot.exponent = 4;
    spot.intensity = core::Color(0.2);
    s.lights = {ambientLight(0.1), directionalLight({-1, -1, -1}, 0.2), spot};
    s.lights.push_back(core::ballScene().lights[1]);
    s.lights.back().intensity = core::Color(0.3);
    core::Object floor = object(core::GeometryKind::Plane);
    floor.transform.translate = {0, -1, 0};
    floor.transform.scale = {3, 1, 3};
    s.objects.push_back(floor);
    const int w = 80, h = 60;
    const Image all = render(s, w, h);
    const Image a = render(s, w, h, 1, core::TermView::Ambient);
    const Image dif = render(s, w, h, 1, core::TermView::Diffuse);
    const Image spec = render(s, w, h, 1, core::TermView::Specular);
    float maxValue = 0.0f, maxSpec = 0.0f;
    for (int j = 0; j < h; ++j)
        for (int i = 0; i < w; ++i)
            for (int k = 0; k < 3; ++k) {
                const float sum = a.pixel(i, j)[k] + dif.pixel(i, j)[k] + spec.pixel(i, j)[k];
                ASSERT_NEAR(all.pixel(i, j)[k], sum, 1e-6f) << i << "," << j;
                maxValue = std::max(maxValue, all.pixel(i, j)[k]);
                maxSpec = std::max(maxSpec, spec.pixel(i, j)[k]);
            }
    EXPECT_LT(maxValue, 1.0f);  // the law needs no clamping
    EXPECT_GT(maxSpec, 0.05f);  // and every term is really there
}

/// M = T · Rz · Ry · Rx · S written out by hand, to check the renderer's order.
glm::dmat4 handModel(glm::dvec3 t, glm::dvec3 deg, glm::dvec3 sc, bool contractOrder)
{
    const auto rx = glm::rotate(glm::dmat4(1.0), glm::radians(deg.x), {1, 0, 0});
    const auto ry = glm::rotate(glm::dmat4(1.0), glm::radians(deg.y), {0, 1, 0});
    const auto rz = glm::rotate(glm::dmat4(1.0), glm::radians(deg.z), {0, 0, 1});
    const auto tr = glm::translate(glm::dmat4(1.0), t);
    const auto s = glm::scale(glm::dmat4(1.0), sc);
    return contractOrder ? tr * rz * ry * rx * s : tr * rx * ry * rz * s;
}

Box projectedCubeBox(const core::Scene &s, const glm::dmat4 &m, int w, int h)
{
    Box b;
    for (int c = 0; c < 8; ++c) {
        const glm::dvec3 corner((c & 1) ? 1 : -1, (c & 2) ? 1 : -1, (c & 4) ? 1 : -1);
        const glm::dvec2 p = projectToPixel(s, w, h, glm::dvec3(m * glm::dvec4(corner, 1.0)));
        b.minI = std::min(b.minI, p.x);
        b.maxI = std::max(b.maxI, p.x);
        b.minJ = std::min(b.minJ, p.y);
        b.maxJ = std::max(b.maxJ, p.y);
    }
    return b;
}

TEST(CpuRenderer, transformOrderIsTranslateRzRyRxScale)
{
    core::Scene s = core::ballScene();
    s.camera.eye = {0, 0, 8};
    core::Object cube = object(core::GeometryKind::Cube);
    cube.transform.translate = {0.4, -0.3, 0.2};
    cube.transform.rotateDeg = {30, 50, 70};
    cube.transform.scale = {1.5, 0.5, 0.25};
    s.objects = {cube};
    const int w = 300, h = 300;
    const Box got = coverageBox(render(s, w, h));
    const core::Transform &tf = cube.transform;
    const Box want = projectedCubeBox(s, handModel(tf.translate, tf.rotateDeg, tf.scale, true), w, h);
    const Box other = projectedCubeBox(s, handModel(tf.translate, tf.rotateDeg, tf.scale, false), w, h);
    // The silhouette's bounding box is that of the projected corners (pixel centres inside).
    EXPECT_NEAR(got.minI, want.minI, 1.0);
    EXPECT_NEAR(got.maxI, want.maxI, 1.0);
    EXPECT_NEAR(got.minJ, want.minJ, 1.0);
    EXPECT_NEAR(got.maxJ, want.maxJ, 1.0);
    // The law discriminates: the reversed rotation order gives a visibly different box.
    const double delta = std::max({std::abs(other.minI - want.minI), std::abs(other.maxI - want.maxI),
                                   std::abs(other.minJ - want.minJ), std::abs(other.maxJ - want.maxJ)});
    EXPECT_GT(delta, 5.0);
}

TEST(CpuRenderer, meshCubeMatchesBuiltinCube)
{
    // File geometry goes through Embree with interpolated vertex normals; a cube mesh with face
    // normals must look like the analytic cube everywhere but on its silhouette.
    core::Scene s = core::ballScene();
    core::Object cube = object(core::GeometryKind::Cube);
    cube.transform.rotateDeg = {20, 35, 0};
    cube.transform.scale = core::Vec3(0.8);
    s.objects = {cube};
    const int w = 120, h = 90;
    const Image builtin = render(s, w, h);
    s.objects[0].geometry.kind = core::GeometryKind::File;
    s.objects[0].geometry.file = "cube.obj";
    const core::MeshList meshes = core::shareMeshes({core::makeCube()});
    core::CpuRenderOptions o;
    o.width = w;
    o.height = h;
    o.meshes = &meshes;
    const Image mesh = core::renderCpu(s, o);
    int covered = 0, differ = 0;
    for (int j = 0; j < h; ++j)
        for (int i = 0; i < w; ++i) {
            covered += builtin.pixel(i, j)[3] > 0.5f;
            if (builtin.pixel(i, j)[3] != mesh.pixel(i, j)[3]) {
                ++differ;
                continue;
            }
            for (int k = 0; k < 3; ++k)
                EXPECT_NEAR(builtin.pixel(i, j)[k], mesh.pixel(i, j)[k], 1e-4f) << i << "," << j;
        }
    EXPECT_GT(covered, 500);
    EXPECT_LE(differ, 8);
    // Without meshes the File object is skipped: background only.
    o.meshes = nullptr;
    const Image none = core::renderCpu(s, o);
    EXPECT_EQ(coverageBox(none).maxI, -1e9);
}

TEST(CpuRenderer, meshInterpolationModesAgreeWhereLightingIsLinearAndDifferOnCurvedMeshes)
{
    // Diffuse-only under a directional light on flat faces is constant per face: flat, Gouraud
    // and Phong interpolation must give the same image. On a coarse sphere with a highlight they
    // must not (Gouraud smears the highlight, flat shows facets).
    core::Scene s;
    s.lights = {ambientLight(0.2), directionalLight({-1, -2, -3}, 0.8)};
    core::Object o = object(core::GeometryKind::File);
    o.transform.rotateDeg = {20, 30, 0};
    o.material.ks = core::Color(0.0);
    s.objects = {o};
    const core::MeshList cube = core::shareMeshes({core::makeCube()});
    core::CpuRenderOptions opt;
    opt.width = 64;
    opt.height = 48;
    opt.meshes = &cube;
    std::vector<Image> images;
    for (core::Interpolation mode :
         {core::Interpolation::Flat, core::Interpolation::Gouraud, core::Interpolation::Phong}) {
        s.shading.interpolation = mode;
        images.push_back(core::renderCpu(s, opt));
    }
    for (size_t k = 0; k < images[0].rgba.size(); ++k) {
        ASSERT_NEAR(images[0].rgba[k], images[1].rgba[k], 1e-5f) << k;
        ASSERT_NEAR(images[0].rgba[k], images[2].rgba[k], 1e-5f) << k;
    }

    const core::MeshList ball = core::shareMeshes({core::makeSphere(12)});
    opt.meshes = &ball;
    s.objects[0].material.ks = core::Color(0.6);
    s.objects[0].material.shininess = 40;
    images.clear();
    for (core::Interpolation mode :
         {core::Interpolation::Flat, core::Interpolation::Gouraud, core::Interpolation::Phong}) {
        s.shading.interpolation = mode;
        images.push_back(core::renderCpu(s, opt));
    }
    double dFlat = 0.0, dGouraud = 0.0;
    for (size_t k = 0; k < images[0].rgba.size(); ++k) {
        dFlat = std::max(dFlat, double(std::abs(images[0].rgba[k] - images[2].rgba[k])));
        dGouraud = std::max(dGouraud, double(std::abs(images[1].rgba[k] - images[2].rgba[k])));
    }
    EXPECT_GT(dFlat, 0.05);
    EXPECT_GT(dGouraud, 0.05);
}

TEST(CpuRenderer, objectsAroundOrBehindTheEyeAreStillHit)
{
    // Screen-space culling must not drop objects whose box reaches behind the eye.
    core::Scene s = core::ballScene();
    s.camera.eye = {0, 0, 0.5};  // inside the unit sphere: its inside covers every pixel
    s.camera.target = {0, 0, -1};
    Image img = render(s, 40, 30);
    for (int j = 0; j < img.height; ++j)
        for (int i = 0; i < img.width; ++i)
            ASSERT_EQ(img.pixel(i, j)[3], 1.0f) << i << "," << j;

    // A floor reaching behind a camera that looks at the horizon: the lower half is floor.
    core::Object floor = object(core::GeometryKind::Plane);
    floor.transform.scale = core::Vec3(100.0);
    s.objects = {floor};
    s.camera.eye = {0, 0.5, 0};
    s.camera.target = {0, 0.5, -10};
    img = render(s, 40, 30);
    for (int i = 0; i < img.width; ++i) {
        EXPECT_EQ(img.pixel(i, 29)[3], 1.0f) << i;
        EXPECT_EQ(img.pixel(i, 0)[3], 0.0f) << i;
    }
}

TEST(CpuRenderer, disabledLightsChangeNothing)
{
    // Disabled lights do no work and change nothing.
    core::Scene s = core::ballScene();
    const Image before = render(s, 40, 30);
    core::Light off = directionalLight({0, 0, -1}, 5.0);
    off.enabled = false;
    s.lights.push_back(off);
    const Image after = render(s, 40, 30);
    EXPECT_EQ(before.rgba, after.rgba);
}

TEST(CpuRenderer, threadCountDoesNotChangeTheImage)
{
    const core::Scene s = core::ballScene();
    core::CpuRenderOptions o;
    o.width = 64;
    o.height = 48;
    o.samples = 3;
    o.threads = 1;
    const Image one = core::renderCpu(s, o);
    o.threads = 5;
    const Image five = core::renderCpu(s, o);
    EXPECT_EQ(one.rgba, five.rgba);
}

TEST(CpuRenderer, eightBitRowsEqualTheQuantisedFloatImage)
{
    // renderCpuRgba8 quantises each row on its worker: the bytes must be the float image's
    // toRgba8() exactly, for every sample count, precision, term view and thread count, with
    // soft shadows (per-light V), an sRGB encoding and a mesh among the objects.
    core::Scene s = core::ballScene();
    s.encoding = core::Encoding::Srgb;
    core::Object floor = object(core::GeometryKind::Plane);
    floor.transform.translate = {0, -1, 0};
    floor.transform.scale = core::Vec3(3.0);
    core::Object cube = object(core::GeometryKind::File);
    cube.geometry.file = "cube.obj";
    cube.transform.translate = {1.4, -0.5, -0.5};
    cube.transform.scale = core::Vec3(0.4);
    s.objects.push_back(floor);
    s.objects.push_back(cube);
    s.lights[1].shadows = true;
    s.lights[1].radius = 0.3;
    const core::MeshList meshes = core::shareMeshes({core::Mesh(), core::Mesh(), core::makeCube()});
    struct Case
    {
        int samples;
        bool floatPrecision;
        core::TermView view;
        int threads;
    };
    for (const Case c :
         {Case {1, false, core::TermView::Combined, 0}, Case {3, false, core::TermView::Combined, 1},
          Case {4, true, core::TermView::Specular, 3}, Case {1, false, core::TermView::Ambient, 2}}) {
        core::CpuRenderOptions o;
        o.width = 57;  // odd sizes: no row or column is special
        o.height = 31;
        o.samples = c.samples;
        o.floatPrecision = c.floatPrecision;
        o.termView = c.view;
        o.threads = c.threads;
        o.meshes = &meshes;
        const Image f = core::renderCpu(s, o);
        const core::Rgba8Image b = core::renderCpuRgba8(s, o);
        ASSERT_EQ(b.width, o.width);
        ASSERT_EQ(b.height, o.height);
        const std::vector<std::uint8_t> want = f.toRgba8();
        EXPECT_EQ(b.packed(), want) << c.samples << " samples, threads " << c.threads;
        // Opaque: alpha 255 everywhere, the colour bytes unchanged.
        const std::vector<std::uint8_t> opaque = core::renderCpuRgba8(s, o, true).packed();
        ASSERT_EQ(opaque.size(), want.size());
        int partlyCovered = 0;
        for (size_t k = 0; k < want.size(); ++k) {
            if (k % 4 == 3) {
                EXPECT_EQ(opaque[k], 255);
                partlyCovered += want[k] != 255;
            } else {
                EXPECT_EQ(opaque[k], want[k]);
            }
        }
        EXPECT_GT(partlyCovered, 0);  // the test would see a coverage alpha that was kept
    }
}

TEST(CpuRenderer, eightBitRenderOfNothingIsEmpty)
{
    core::CpuRenderOptions o;
    o.width = 0;
    o.height = 10;
    EXPECT_TRUE(core::renderCpuRgba8(core::defaultScene(), o).empty());
}

}  // namespace
