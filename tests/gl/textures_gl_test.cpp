// Texture maps through GL (CONTRACT §6), held against the exact CPU renderer:
// - the law: a constant map of colour c renders exactly as kd ⊙ c without a map, on GL too
//   (every interpolation, both encodings, kdMap and ksMap);
// - the checkerboard: a plane at a grazing angle under a checkerboard kdMap, GL's filtered
//   lookup against the CPU's box filter of 64 exact bilinear lookups per pixel, within the
//   tolerance docs/tradeoff.md documents ("Texture filtering"), for each filter, with its cost.
// Needs an OpenGL 3.3 context: run under Xvfb (`xvfb-run -a ctest -L gl`).
#include "core/cpu/cpurenderer.h"
#include "core/model/texturelookup.h"
#include "core/model/variantkey.h"
#include "support/gltestsupport.h"
#include "tests/core/support/textures.h"
#include "ui/gl/glrenderer.h"

#include <QElapsedTimer>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <vector>

namespace {

using testtextures::solid;

/// `squares` × `squares` black and white squares of `side` texels each.
core::Texture checkerboard(int squares, int side)
{
    core::Texture t = solid(squares * side, squares * side, 0, 0, 0);
    for (int j = 0; j < t.height; ++j)
        for (int i = 0; i < t.width; ++i)
            if (((i / side) + (j / side)) % 2 == 0)
                for (int k = 0; k < 3; ++k)
                    t.rgb[(size_t(j) * size_t(t.width) + size_t(i)) * 3 + size_t(k)] = 255;
    return t;
}

core::Scene lawScene()
{
    core::Scene s;
    s.camera.eye = {0.0, 2.5, 1.5};
    s.lights = {gltest::makeLight(core::LightType::Ambient, {0.2, 0.2, 0.2}),
                gltest::makeLight(core::LightType::Point, {1.0, 1.0, 1.0})};
    s.lights[1].position = {1.0, 2.0, 1.5};
    core::Object plane;
    plane.geometry.kind = core::GeometryKind::Plane;
    plane.material.kd = {0.5, 0.75, 0.25};
    plane.material.ks = {0.5, 0.5, 0.5};
    core::Object ball = plane, box = plane;
    ball.geometry.kind = core::GeometryKind::Sphere;
    ball.transform.translate = {0.3, 0.4, 0.0};
    ball.transform.scale = {0.4, 0.4, 0.4};
    box.geometry.kind = core::GeometryKind::Cube;
    box.transform.translate = {-0.5, 0.25, 0.3};
    box.transform.scale = {0.25, 0.25, 0.25};
    s.objects = {plane, ball, box};
    return s;
}

class TexturesGl : public gltest::RendererTest
{
};

TEST_F(TexturesGl, constantMapRendersExactlyAsKdTimesItsColour)
{
    const auto t = std::make_shared<const core::Texture>(solid(4, 3, 204, 51, 153));
    for (const core::Encoding e : {core::Encoding::Direct, core::Encoding::Srgb})
        for (const core::Interpolation interp :
             {core::Interpolation::Phong, core::Interpolation::Gouraud, core::Interpolation::Flat}) {
            core::Scene plain = lawScene();
            plain.encoding = e;
            plain.shading.interpolation = interp;
            core::Scene mapped = plain, premultiplied = plain;
            const glm::dvec3 c = core::textureAt(*t, {0.5, 0.5}, e);
            for (size_t i = 0; i < plain.objects.size(); ++i) {
                mapped.objects[i].material.kdMap = core::TextureMap("c.png", t);
                mapped.objects[i].material.ksMap = core::TextureMap("c.png", t);
                premultiplied.objects[i].material.kd *= c;
                premultiplied.objects[i].material.ks *= c;
            }
            ASSERT_TRUE(core::variantKeyFor(mapped).textures);
            const core::Image a = m_renderer.renderToImage(mapped, 96, 64);
            ASSERT_FALSE(a.empty()) << m_renderer.lastError().toStdString();
            const core::Image b = m_renderer.renderToImage(premultiplied, 96, 64);
            const std::vector<std::uint8_t> pa = a.toRgba8(), pb = b.toRgba8();
            if (e == core::Encoding::Direct) {
                EXPECT_EQ(pa, pb) << int(interp);  // v/255 is what GL's unorm texel holds
            } else {
                // GL_SRGB8's decode is the driver's (Mesa: a table), not IEC 61966-2-1 in double:
                // within one 8-bit level (docs/tradeoff.md, "Texture filtering").
                int differ = 0, most = 0;
                for (size_t k = 0; k < pa.size(); ++k) {
                    const int d = std::abs(int(pa[k]) - int(pb[k]));
                    differ += d != 0;
                    most = std::max(most, d);
                }
                std::printf("srgb, interpolation %d: %d of %zu values differ, at most by %d\n", int(interp), differ,
                            pa.size(), most);
                EXPECT_LE(most, 1) << int(interp);
            }
            EXPECT_NE(a.toRgba8(), m_renderer.renderToImage(plain, 96, 64).toRgba8());
        }
}

/// The checkerboard plane at a grazing angle: 16 × 16 squares of 8 texels, repeated 4 times
/// across the plane (scaled ×4, so the far squares shrink below a pixel).
core::Scene checkerScene(const core::TextureHandle &t)
{
    core::Scene s;
    s.camera.eye = {0.0, 0.35, 3.6};
    s.camera.target = {0.0, 0.0, -2.0};
    s.camera.fovYDeg = 40.0;
    s.background = {0.0, 0.0, 0.0};
    // Straight down on the plane, diffuse only: every pixel is T itself (n·l = 1, kd = 1).
    s.lights = {gltest::makeLight(core::LightType::Directional, {1.0, 1.0, 1.0})};
    s.lights[0].direction = {0.0, -1.0, 0.0};
    core::Object plane;
    plane.geometry.kind = core::GeometryKind::Plane;
    plane.transform.scale = {4.0, 1.0, 4.0};
    plane.material.ka = {0.0, 0.0, 0.0};
    plane.material.kd = {1.0, 1.0, 1.0};
    plane.material.ks = {0.0, 0.0, 0.0};
    plane.material.kdMap = core::TextureMap("checker.png", t);
    s.objects = {plane};
    return s;
}

struct Agreement
{
    double mean = 0.0;  ///< mean |GL − CPU| over covered pixels and channels, in 8-bit levels
    double p99 = 0.0;   ///< 99th percentile
    double max = 0.0;
};

Agreement agreement(const core::Image &gl, const core::Image &cpu)
{
    std::vector<double> d;
    const std::vector<std::uint8_t> a = gl.toRgba8(), b = cpu.toRgba8();
    for (size_t k = 0; k < a.size(); k += 4)
        if (b[k + 3] == 255)  // covered by the plane in the CPU's picture
            for (int c = 0; c < 3; ++c)
                d.push_back(std::abs(double(a[k + size_t(c)]) - double(b[k + size_t(c)])));
    Agreement r;
    if (d.empty())
        return r;
    for (double x : d)
        r.mean += x;
    r.mean /= double(d.size());
    std::sort(d.begin(), d.end());
    r.p99 = d[size_t(0.99 * double(d.size() - 1))];
    r.max = d.back();
    return r;
}

TEST_F(TexturesGl, checkerboardAtAGrazingAngleMatchesTheCpuAt64SamplesWithinTheDocumentedTolerance)
{
    const auto t = std::make_shared<const core::Texture>(checkerboard(16, 8));
    const core::Scene s = checkerScene(t);
    constexpr int kW = 320, kH = 180;
    core::CpuRenderOptions o;
    o.width = kW;
    o.height = kH;
    o.samples = 64;
    QElapsedTimer timer;
    timer.start();
    const core::Image cpu64 = core::renderCpu(s, o);
    const double cpuMs = double(timer.nsecsElapsed()) / 1e6;
    o.samples = 1;
    const core::Image cpu1 = core::renderCpu(s, o);
    const Agreement exact1 = agreement(cpu1, cpu64);
    std::printf("checkerboard %dx%d: CPU 64 samples %.0f ms; CPU 1 sample vs 64: mean %.2f p99 %.0f max %.0f\n",
                kW, kH, cpuMs, exact1.mean, exact1.p99, exact1.max);
    const struct
    {
        ui::RenderOptions::TextureFilter filter;
        const char *name;
        double meanBound;
    } filters[] = {{ui::RenderOptions::TextureFilter::Bilinear, "bilinear", 8.0},
                   {ui::RenderOptions::TextureFilter::Trilinear, "trilinear", 6.0},
                   {ui::RenderOptions::TextureFilter::Anisotropic, "anisotropic", 4.0}};
    Agreement aniso;
    for (const auto &f : filters) {
        ui::RenderOptions options;
        options.textureFilter = f.filter;
        core::Image gl = m_renderer.renderToImage(s, kW, kH, 1, options);
        ASSERT_FALSE(gl.empty()) << m_renderer.lastError().toStdString();
        constexpr int kRuns = 10;
        timer.restart();
        for (int k = 0; k < kRuns; ++k)
            gl = m_renderer.renderToImage(s, kW, kH, 1, options);
        const double ms = double(timer.nsecsElapsed()) / 1e6 / kRuns;
        const Agreement a = agreement(gl, cpu64);
        std::printf("GL %-11s (max anisotropy %.0f): %.2f ms per frame; vs CPU 64: mean %.2f p99 %.0f max %.0f\n",
                    f.name, double(m_renderer.maxTextureAnisotropy()), ms, a.mean, a.p99, a.max);
        EXPECT_LT(a.mean, f.meanBound) << f.name;
        if (f.filter == ui::RenderOptions::TextureFilter::Anisotropic)
            aniso = a;
    }
    // The documented tolerance (docs/tradeoff.md, "Texture filtering"): GL's default filter
    // (anisotropic) within a mean of 4 8-bit levels of the CPU's 64-sample box filter, 99 % of
    // the values within 40 (the rest: the horizon, where both blur to grey differently).
    EXPECT_LT(aniso.mean, 4.0);
    EXPECT_LE(aniso.p99, 40.0);
}

}  // namespace

int main(int argc, char **argv)
{
    return gltest::runGlTests(argc, argv, gltest::AppKind::Gui, true, "textures_gl_test");
}
