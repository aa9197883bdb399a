// The speed/accuracy trade measured on the real renderers: the GL renderer's error against the
// exact CPU reference falls with tessellation, per-pixel Phong beats Gouraud, exact geometry is
// within the contract's 8-bit tolerance, `phong-bench tradeoff` writes every configuration,
// and the editor's Accuracy panel reports compareImages of the images it shows. Needs an
// OpenGL 3.3 context: run under Xvfb (`xvfb-run -a ctest -L gl`).
#include "core/analysis/metrics.h"
#include "core/analysis/tradeoff.h"
#include "core/cpu/cpurenderer.h"
#include "support/gltestsupport.h"
#include "ui/gl/glrenderer.h"
#include "ui/widgets/viewport.h"
#if __has_include("ui/panels/accuracypanel.h")
#include "ui/editing/document.h"
#include "ui/mainwindow.h"
#include "ui/panels/accuracypanel.h"
#define PHONG_HAVE_ACCURACY_PANEL 1
#include <QSignalSpy>
#endif

#include <QApplication>
#include <QDeadlineTimer>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace {

constexpr int kW = 160;
constexpr int kH = 120;

class TradeoffGlTest : public gltest::RendererTest
{
protected:
    core::Image gl(const core::Scene &scene, int samples = 1)
    {
        core::Image image = m_renderer.renderToImage(scene, kW, kH, samples);
        EXPECT_FALSE(image.empty()) << m_renderer.lastError().toStdString();
        return image;
    }
    static core::Image pointReference(const core::Scene &scene)
    {
        core::CpuRenderOptions o;
        o.width = kW;
        o.height = kH;
        o.samples = 1;
        return core::renderCpu(scene, o);
    }
};

/// The default scene's sphere made strongly specular (white highlight, α = 100).
core::Scene specularSphere(core::Interpolation interpolation, int segments)
{
    core::Scene s = core::ballScene();
    s.shading.interpolation = interpolation;
    s.objects[0].geometry.segments = segments;
    s.objects[0].material.ks = core::Color(1.0, 1.0, 1.0);
    s.objects[0].material.shininess = 100.0;
    return s;
}

/// RMSE over all pixels (float values) against the point-sampled exact reference.
double rmseAgainstPoint(const core::Image &test, const core::Image &reference)
{
    const auto m = core::compareImages(test, reference, core::MetricsMode::Float);
    EXPECT_TRUE(m.has_value());
    return m ? m->all.rmse : std::nan("");
}

}  // namespace

TEST_F(TradeoffGlTest, gouraudErrorFallsAsSphereSegmentsRise)
{
    double previous = INFINITY;
    for (int segments : {8, 16, 32, 64}) {
        const core::Scene s = specularSphere(core::Interpolation::Gouraud, segments);
        const double rmse = rmseAgainstPoint(gl(s), pointReference(s));
        EXPECT_LT(rmse, previous) << "segments " << segments;
        previous = rmse;
    }
}

TEST_F(TradeoffGlTest, perPixelPhongErrorIsBelowGouraudAtEqualSegments)
{
    for (int segments : {8, 16, 32, 64}) {
        const core::Scene g = specularSphere(core::Interpolation::Gouraud, segments);
        const core::Scene p = specularSphere(core::Interpolation::Phong, segments);
        const double gouraud = rmseAgainstPoint(gl(g), pointReference(g));
        const double phong = rmseAgainstPoint(gl(p), pointReference(p));
        EXPECT_LT(phong, gouraud) << "segments " << segments;
    }
}

TEST_F(TradeoffGlTest, phongInterpolationOnExactGeometryIsWithinTwoStepsOfReference)
{
    // A plane filling the whole view (no silhouette), lit close by a point light so the
    // specular term varies across it: triangles are the exact geometry here.
    core::Scene s;
    s.camera.eye = {0.0, 1.5, 1.5};
    s.camera.target = {0.0, 0.0, 0.0};
    s.camera.fovYDeg = 40.0;
    s.shading.interpolation = core::Interpolation::Phong;
    core::Light ambient;
    ambient.type = core::LightType::Ambient;
    ambient.intensity = core::Color(0.15);
    core::Light point;
    point.type = core::LightType::Point;
    point.position = {0.2, 0.8, 0.3};
    point.intensity = core::Color(1.0, 0.95, 0.9);
    s.lights = {ambient, point};
    core::Object plane;
    plane.geometry.kind = core::GeometryKind::Plane;
    plane.transform.scale = {20.0, 1.0, 20.0};
    plane.material.ka = core::Color(0.2);
    plane.material.kd = core::Color(0.5, 0.4, 0.3);
    plane.material.ks = core::Color(0.8);
    plane.material.shininess = 60.0;
    s.objects = {plane};

    const auto m = core::compareImages(gl(s), pointReference(s), core::MetricsMode::Quantized8);
    ASSERT_TRUE(m.has_value());
    EXPECT_EQ(m->counts.background, 0u) << "the plane must fill the view";
    EXPECT_LE(m->all.fracOver2, 0.005) << "max error " << m->all.maxError * 255.0 << "/255";
}

namespace {

std::vector<std::string> splitCsv(const std::string &line)
{
    std::vector<std::string> out;
    std::string field;
    std::istringstream in(line);
    while (std::getline(in, field, ','))
        out.push_back(field);
    if (!line.empty() && line.back() == ',')
        out.emplace_back();
    return out;
}

bool finiteNumber(const std::string &s)
{
    if (s.empty())
        return false;
    char *end = nullptr;
    const double v = std::strtod(s.c_str(), &end);
    return end == s.c_str() + s.size() && std::isfinite(v);
}

}  // namespace

TEST(TradeoffBenchCsv, holdsEveryConfigurationWithFiniteValues)
{
    const std::filesystem::path bench = std::filesystem::path(PHONG_BIN_DIR) / "phong-bench";
    ASSERT_TRUE(std::filesystem::exists(bench))
        << bench << " not built (cmake --build ... --target phong-bench)";
    const std::filesystem::path out = std::filesystem::temp_directory_path() / "phong-tradeoff-gl-test";
    std::filesystem::remove_all(out);
    const std::string cmd = bench.string() + " tradeoff :default --out " + out.string() +
                            " --size 96x72 --frames 3 --runs 1 2>" + (out.string() + ".log");
    ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;

    std::ifstream csv(out / "tradeoff.csv");
    ASSERT_TRUE(csv.good());
    std::string header;
    std::getline(csv, header);
    EXPECT_EQ(header,
              "backend,interpolation,reflection,segments,samples,precision,frame_ms,gpu_ms,rmse,psnr_db,"
              "max_err,frac_over_1,frac_over_2,reference");
    std::map<std::string, int> seen;  // configuration key (without reference) -> rows
    std::set<std::string> references;
    std::string line;
    int rows = 0;
    while (std::getline(csv, line)) {
        ++rows;
        const std::vector<std::string> f = splitCsv(line);
        ASSERT_EQ(f.size(), 14u) << line;
        const bool isGl = f[0] == "gl";
        ASSERT_TRUE(isGl || f[0] == "cpu") << line;
        EXPECT_TRUE(finiteNumber(f[6])) << "frame_ms: " << line;
        if (isGl) {
            EXPECT_TRUE(finiteNumber(f[3])) << "segments: " << line;
            EXPECT_TRUE(finiteNumber(f[7])) << "gpu_ms: " << line;
        } else {
            EXPECT_TRUE(f[7].empty()) << "gpu_ms of a CPU row: " << line;
        }
        for (int k : {8, 10, 11, 12})
            EXPECT_TRUE(finiteNumber(f[size_t(k)])) << "column " << k << ": " << line;
        // psnr_db is finite except for an exact match (rmse 0), where it is "inf".
        EXPECT_TRUE(finiteNumber(f[9]) || (f[9] == "inf" && std::strtod(f[8].c_str(), nullptr) == 0.0))
            << line;
        seen[f[0] + "," + f[1] + "," + f[2] + "," + f[3] + "," + f[4] + "," + f[5]] += 1;
        references.insert(f[13]);
    }
    EXPECT_EQ(rows, (72 + 6) * 2);
    EXPECT_EQ(references, (std::set<std::string> {"point", "area"}));
    int glConfigs = 0, cpuConfigs = 0;
    for (const auto &[key, n] : seen) {
        EXPECT_EQ(n, 2) << key << ": one row per reference";
        (key.rfind("gl,", 0) == 0 ? glConfigs : cpuConfigs) += 1;
    }
    EXPECT_EQ(glConfigs, 72);
    EXPECT_EQ(cpuConfigs, 6);
    for (const core::TradeoffConfig &c : core::glTradeoffConfigs()) {
        const std::string interp = c.interpolation == core::Interpolation::Flat      ? "flat"
                                   : c.interpolation == core::Interpolation::Gouraud ? "gouraud"
                                                                                     : "phong";
        const std::string refl = c.reflection == core::Reflection::Phong ? "phong" : "blinn-phong";
        const std::string key = "gl," + interp + "," + refl + "," + std::to_string(c.segments) + "," +
                                std::to_string(c.samples) + ",float";
        EXPECT_EQ(seen.count(key), 1u) << key;
    }
    EXPECT_TRUE(std::filesystem::exists(out / "tradeoff.json"));
    EXPECT_TRUE(std::filesystem::exists(out / "tradeoff.png"));
    std::filesystem::remove_all(out);
    std::filesystem::remove(out.string() + ".log");
}

#ifdef PHONG_HAVE_ACCURACY_PANEL
TEST(AccuracyPanel, metricsOfTheCurrentViewEqualCompareImagesOfItsImages)
{
    ui::MainWindow window;
    window.document()->setScene(core::ballScene(), {});  // no soft shadows to integrate: quick
    window.resize(700, 500);
    window.show();
    const QDeadlineTimer ready(20000);  // the native viewport (software GL's default) starts on exposure
    while (!window.viewport()->glInitializeAttempted() && !ready.hasExpired())
        QApplication::processEvents(QEventLoop::AllEvents, 50);
    ui::AccuracyPanel *panel = window.findChild<ui::AccuracyPanel *>();
    ASSERT_NE(panel, nullptr) << "MainWindow has no Accuracy panel";
    QSignalSpy measured(panel, &ui::AccuracyPanel::measured);
    panel->setAreaReferenceEnabled(true);
    panel->measureNow();
    ASSERT_TRUE(measured.wait(60000)) << "no measurement within 60 s";

    const core::Image &test = panel->testImage();
    ASSERT_FALSE(test.empty());
    // The panel's images are what they claim: the GL frame of the view and the exact CPU
    // references of the document's scene at the same size.
    const ui::Outcome<core::Image> glNow = window.viewport()->renderToImage(test.width, test.height, 1);
    ASSERT_TRUE(glNow) << glNow.error().toStdString();
    EXPECT_EQ(glNow.value().rgba, test.rgba);
    core::CpuRenderOptions o;
    o.width = test.width;
    o.height = test.height;
    o.samples = 1;
    EXPECT_EQ(core::renderCpu(window.document()->scene(), o).rgba, panel->pointReference().rgba);
    o.samples = 64;
    EXPECT_EQ(core::renderCpu(window.document()->scene(), o).rgba, panel->areaReference().rgba);

    const auto expectSame = [](const core::ImageMetrics &a, const core::ImageMetrics &b) {
        for (const auto &[x, y] : {std::pair {&a.all, &b.all}, std::pair {&a.interior, &b.interior},
                                   std::pair {&a.silhouette, &b.silhouette}}) {
            EXPECT_EQ(x->pixels, y->pixels);
            EXPECT_DOUBLE_EQ(x->rmse, y->rmse);
            EXPECT_DOUBLE_EQ(x->maxError, y->maxError);
            EXPECT_DOUBLE_EQ(x->fracOver1, y->fracOver1);
            EXPECT_DOUBLE_EQ(x->fracOver2, y->fracOver2);
        }
    };
    const auto point = core::compareImages(test, panel->pointReference(), core::MetricsMode::Quantized8);
    const auto area = core::compareImages(test, panel->areaReference(), core::MetricsMode::Quantized8);
    ASSERT_TRUE(point && area);
    expectSame(panel->pointMetrics(), *point);
    expectSame(panel->areaMetrics(), *area);
}
#endif

int main(int argc, char **argv)
{
    return gltest::runGlTests(argc, argv, gltest::AppKind::Widgets, true, "tradeoff_gl_test");
}
