// The dark limb of a tessellated sphere lit from behind: the viewport (GL, Phong interpolation)
// must show it dark wherever the exact CPU renderer (analytic sphere) does. Near a tessellated
// silhouette the interpolated normal of a triangle facing the eye can point away from it; the
// two-sided flip by n·v then turned it towards a light behind the sphere and lit single pixels
// (bright dots, white at high intensity). phong.frag now flips the normal to the side of its
// triangle the eye sees. Needs an OpenGL 3.3 context (Xvfb).
#include "core/cpu/cpurenderer.h"
#include "support/gltestsupport.h"
#include "ui/gl/glrenderer.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>

namespace {

using gltest::makeLight;

class DarkLimbTest : public gltest::RendererTest
{ };

// One sphere, a strong light straight behind it (its lit cap, 78° about −z, never reaches the
// visible hemisphere): the exact picture is black wherever the sphere is.
core::Scene backLitSphere(int segments, core::LightType type)
{
    core::Scene s;
    s.camera.eye = {0.0, 0.0, 4.0};
    s.camera.target = {0.0, 0.0, 0.0};
    s.background = {0.0, 0.0, 0.0};
    s.shading.interpolation = core::Interpolation::Phong;
    core::Light light = makeLight(type, {6.0, 6.0, 6.0});
    light.position = {0.0, 0.0, -5.0};
    light.direction = {0.0, 0.0, 1.0};
    light.cutoffDeg = 40.0;
    s.lights = {light};
    core::Object ball;
    ball.geometry.kind = core::GeometryKind::Sphere;
    ball.geometry.segments = segments;
    ball.material.ka = {0.0, 0.0, 0.0};
    ball.material.kd = {0.6, 0.6, 0.6};
    ball.material.ks = {0.8, 0.8, 0.8};
    ball.material.shininess = 4.0;
    s.objects = {ball};
    return s;
}

// Pixels the GL image shows brighter than `threshold` where the exact image is black.
int brightWhereExactIsDark(const core::Image &gl, const core::Image &cpu, float threshold)
{
    int count = 0;
    for (int y = 0; y < gl.height; ++y)
        for (int x = 0; x < gl.width; ++x) {
            const float *g = gl.pixel(x, y), *c = cpu.pixel(x, y);
            const float exact = std::max({c[0], c[1], c[2]});
            const float shown = std::max({g[0], g[1], g[2]});
            if (exact <= 1.0f / 255.0f && shown > threshold)
                ++count;
        }
    return count;
}

TEST_F(DarkLimbTest, backLitTessellatedSphereHasNoBrightDotsOnItsDarkLimb)
{
    for (const int segments : {12, 32, 64}) {
        for (const core::LightType type : {core::LightType::Point, core::LightType::Spot}) {
            const core::Scene scene = backLitSphere(segments, type);
            const int w = 240, h = 240;
            const core::Image gl = m_renderer.renderToImage(scene, w, h, 1, ui::RenderOptions {});
            ASSERT_FALSE(gl.empty()) << m_renderer.lastError().toStdString();
            core::CpuRenderOptions options;
            options.width = w;
            options.height = h;
            const core::Image cpu = core::renderCpu(scene, options);
            // The residue allowed: a normal that leans away from the eye by a hair is lit by
            // that hair (n·l ≈ ε); a flipped one was lit by ~0.2 · 6.
            const int dots = brightWhereExactIsDark(gl, cpu, 8.0f / 255.0f);
            std::printf("segments %d, %s: %d bright pixels on the dark limb\n", segments,
                        type == core::LightType::Point ? "point" : "spot", dots);
            EXPECT_EQ(dots, 0) << "segments " << segments;
        }
    }
}

TEST_F(DarkLimbTest, frontLitSphereStillMatchesTheExactRendererInside)
{
    // The fix must not change what the eye sees away from the limb: a sphere lit from the
    // front agrees with the exact renderer at its centre region.
    core::Scene scene = backLitSphere(64, core::LightType::Point);
    scene.lights[0].position = {1.0, 1.5, 4.0};
    scene.lights[0].intensity = {1.0, 1.0, 1.0};
    const int w = 120, h = 120;
    const core::Image gl = m_renderer.renderToImage(scene, w, h, 1, ui::RenderOptions {});
    ASSERT_FALSE(gl.empty());
    core::CpuRenderOptions options;
    options.width = w;
    options.height = h;
    const core::Image cpu = core::renderCpu(scene, options);
    double maxDiff = 0.0;
    for (int y = 40; y < 80; ++y)
        for (int x = 40; x < 80; ++x)
            for (int c = 0; c < 3; ++c)
                maxDiff = std::max(maxDiff, double(std::abs(gl.pixel(x, y)[c] - cpu.pixel(x, y)[c])));
    EXPECT_LT(maxDiff, 0.03);  // tessellation (64 segments) only
    EXPECT_GT(gl.pixel(60, 60)[0], 0.2f);
}

}  // namespace

int main(int argc, char **argv)
{
    return gltest::runGlTests(argc, argv, gltest::AppKind::Gui, true, "darklimb_test");
}
