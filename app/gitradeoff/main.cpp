// phong-gi-tradeoff: the measurements of docs/tradeoff.md, "Global illumination" (CONTRACT §5).
//   phong-gi-tradeoff [SCENE.json] [--size WxH] [--reference N] [--svg DIR]
//   phong-gi-tradeoff --print-cornell-box     (the preset as a v1 file: app/bench/cornell-box.json)
//   phong-gi-tradeoff [SCENE.json] [--size WxH] --render N --pfm OUT.pfm [--seed S]
//     one render of N paths per pixel: writes the mean linear radiance (unclamped, before the
//     encoding) as a PFM file and prints one line "seconds S paths P noise E" (the render only,
//     from building the tracer to the last pass). The peer anchors of docs/performance.md use it.
// Without SCENE: the Cornell box preset (core::cornellBoxScene). Prints Markdown tables:
//   1. noise (RMSE of the linear radiance against a converged render) against paths per pixel
//      and against time;
//   2. the error of 0–8 bounces against 64 bounces (the same random numbers: only the cut differs);
//   3. the ambient term against computed interreflection: the local model with the ambient light
//      that fits the global image best (least squares), its RMSE and where it errs.
// With --svg DIR also writes the plots (log-log) as SVG files there. Links only core.
#include "app/common/commandline.h"
#include "core/cpu/cpurenderer.h"
#include "core/cpu/pathtracer.h"
#include "core/cpu/trianglerays.h"
#include "core/io/scenemeshes.h"
#include "core/io/sceneio.h"
#include "core/model/phongshading.h"
#include "core/model/scenepresets.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

namespace {

using Clock = std::chrono::steady_clock;

const char *const kUsage = "usage: phong-gi-tradeoff [SCENE.json] [--size WxH] [--reference N] [--svg DIR]"
                           " | --print-cornell-box | [SCENE.json] [--size WxH] --render N --pfm OUT.pfm"
                           " [--seed S]";
constexpr int kMaxSide = 4096;

struct Run
{
    std::vector<double> radiance;
    double seconds = 0.0;
    core::PathTraceStats stats;
};

Run trace(const core::Scene &scene, const core::MeshList &meshes, int w, int h, int paths, std::uint64_t seed,
          int bounces = -1)
{
    core::PathTraceOptions o;
    o.meshes = &meshes;
    o.width = w;
    o.height = h;
    o.samples = paths;
    o.seed = seed;
    o.bounces = bounces;
    const auto t0 = Clock::now();
    core::PathTracer tracer(scene, o);
    for (int k = 0; k < paths; ++k)
        tracer.pass();
    Run r;
    r.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
    r.radiance = tracer.meanRadiance();
    r.stats = tracer.stats();
    return r;
}

double rmse(const std::vector<double> &a, const std::vector<double> &b)
{
    double s = 0.0;
    for (size_t k = 0; k < a.size(); ++k)
        s += (a[k] - b[k]) * (a[k] - b[k]);
    return std::sqrt(s / double(a.size()));
}

/// RMSE of the 8-bit output values (clamped, encoded per the scene), in 1/255 steps.
double rmse8(const std::vector<double> &a, const std::vector<double> &b, core::Encoding e)
{
    double s = 0.0;
    for (size_t k = 0; k < a.size(); ++k) {
        const int qa = core::quantize8(core::encodeChannel(a[k], e)),
                  qb = core::quantize8(core::encodeChannel(b[k], e));
        s += double(qa - qb) * double(qa - qb);
    }
    return std::sqrt(s / double(a.size()));
}

/// A log-log line plot as SVG: one series of (x, y) points.
void writeSvg(const std::string &path, const std::string &title, const std::string &xLabel,
              const std::string &yLabel, const std::vector<std::pair<double, double>> &pts)
{
    const double W = 560, H = 360, L = 70, R = 20, T = 40, B = 50;
    double x0 = HUGE_VAL, x1 = -HUGE_VAL, y0 = HUGE_VAL, y1 = -HUGE_VAL;
    for (auto [x, y] : pts) {
        x0 = std::min(x0, std::log10(x));
        x1 = std::max(x1, std::log10(x));
        y0 = std::min(y0, std::log10(y));
        y1 = std::max(y1, std::log10(y));
    }
    x0 = std::floor(x0);
    x1 = std::ceil(x1);
    y0 = std::floor(y0);
    y1 = std::ceil(y1);
    if (x1 <= x0)
        x1 = x0 + 1;
    if (y1 <= y0)
        y1 = y0 + 1;
    auto px = [&](double x) { return L + (std::log10(x) - x0) / (x1 - x0) * (W - L - R); };
    auto py = [&](double y) { return H - B - (std::log10(y) - y0) / (y1 - y0) * (H - T - B); };
    std::ofstream out(path);
    out << "<svg xmlns='http://www.w3.org/2000/svg' width='" << W << "' height='" << H
        << "' font-family='sans-serif' font-size='12'>\n<rect width='100%' height='100%' fill='white'/>\n";
    out << "<text x='" << W / 2 << "' y='20' text-anchor='middle' font-size='14'>" << title << "</text>\n";
    for (double e = x0; e <= x1 + 1e-9; e += 1.0) {
        const double x = L + (e - x0) / (x1 - x0) * (W - L - R);
        out << "<line x1='" << x << "' y1='" << T << "' x2='" << x << "' y2='" << H - B << "' stroke='#ddd'/>"
            << "<text x='" << x << "' y='" << H - B + 16 << "' text-anchor='middle'>1e" << int(e)
            << "</text>\n";
    }
    for (double e = y0; e <= y1 + 1e-9; e += 1.0) {
        const double y = H - B - (e - y0) / (y1 - y0) * (H - T - B);
        out << "<line x1='" << L << "' y1='" << y << "' x2='" << W - R << "' y2='" << y << "' stroke='#ddd'/>"
            << "<text x='" << L - 6 << "' y='" << y + 4 << "' text-anchor='end'>1e" << int(e) << "</text>\n";
    }
    out << "<text x='" << W / 2 << "' y='" << H - 12 << "' text-anchor='middle'>" << xLabel << "</text>\n";
    out << "<text x='16' y='" << H / 2 << "' transform='rotate(-90 16 " << H / 2 << ")' text-anchor='middle'>"
        << yLabel << "</text>\n<polyline fill='none' stroke='#c03' stroke-width='2' points='";
    for (auto [x, y] : pts)
        out << px(x) << "," << py(y) << " ";
    out << "'/>\n";
    for (auto [x, y] : pts)
        out << "<circle cx='" << px(x) << "' cy='" << py(y) << "' r='3' fill='#c03'/>\n";
    out << "</svg>\n";
}

/// The linear radiance as a Portable Float Map (colour, little-endian, rows bottom to top),
/// written to a temporary file renamed over `path` (no half-written file). False on failure.
bool writePfm(const std::string &path, const std::vector<double> &rgb, int w, int h)
{
    const std::string tmp = path + ".tmp";
    {
        std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
        if (!out)
            return false;
        out << "PF\n" << w << " " << h << "\n-1.0\n";
        std::vector<float> row(size_t(w) * 3);
        for (int j = h - 1; j >= 0; --j) {
            for (size_t k = 0; k < row.size(); ++k)
                row[k] = float(rgb[size_t(j) * row.size() + k]);
            out.write(reinterpret_cast<const char *>(row.data()),
                      std::streamsize(row.size() * sizeof(float)));
        }
        out.flush();
        if (!out)
            return false;
    }
    return std::rename(tmp.c_str(), path.c_str()) == 0;
}

}  // namespace

int main(int argc, char **argv)
{
    std::setvbuf(stdout, nullptr, _IOLBF, 0);  // tables appear as they are measured
    std::string scenePath, svgDir, pfmPath;
    int w = 160, h = 120, reference = 4096, renderPaths = 0;
    std::uint64_t seed = 7;
    cli::Command command("phong-gi-tradeoff", kUsage);
    command
        .help([] {
            std::printf("usage: phong-gi-tradeoff [SCENE.json] [--size WxH] [--reference N] [--svg DIR]"
                        " | --print-cornell-box\n"
                        "       phong-gi-tradeoff [SCENE.json] [--size WxH] --render N --pfm OUT.pfm [--seed S]\n");
        })
        .exclusive("--print-cornell-box",
                   [](const std::vector<std::string> &) {
                       std::fputs(core::writeScene(core::cornellBoxScene()).c_str(), stdout);
                       return cli::kExitOk;
                   })
        .option("--size",
                [&](const std::string &v) -> std::optional<std::string> {
                    // A measurement's size: the traces at every count of paths take minutes at 4096².
                    const auto s = core::parseCliSize(v, kMaxSide, cli::kMaxDigits);
                    if (!s)
                        return core::cliBadSizeMessage(v, kMaxSide);
                    w = s->width;
                    h = s->height;
                    return std::nullopt;
                })
        .integer("--reference", reference, 16, 1 << 20)
        .integer("--render", renderPaths, 1, 1 << 20)
        .option("--seed",
                [&](const std::string &v) -> std::optional<std::string> {
                    const auto n = core::parseCliInteger(v, 0, 1 << 30, cli::kMaxDigits);
                    if (!n)
                        return core::cliBadRangeMessage("--seed", v, 0, 1 << 30);
                    seed = std::uint64_t(*n);
                    return std::nullopt;
                })
        .option("--pfm",
                [&](const std::string &v) -> std::optional<std::string> {
                    if (v.empty())
                        return "empty --pfm path";
                    pfmPath = v;
                    return std::nullopt;
                })
        .option("--svg",
                [&](const std::string &v) -> std::optional<std::string> {
                    if (v.empty())
                        return "empty --svg folder";
                    svgDir = v;
                    return std::nullopt;
                })
        .positional(scenePath);
    if (const std::optional<int> status = command.parse(argc, argv))
        return *status;
    core::Scene scene = core::cornellBoxScene();
    core::MeshList meshes;
    if (!scenePath.empty()) {
        // The scene's File models too (as phong-render reads them): a mesh is never dropped.
        core::SceneMeshFailure failed;
        core::Result<core::OpenedScene> r = core::openSceneFile(scenePath, {}, {}, &failed);
        if (!r)
            return command.inputError(failed.object != core::SceneMeshFailure::kNoObject ? scenePath + ": objects[" + std::to_string(failed.object) +
                                                               "].geometry.file: " + r.error().message()
                                                         : r.error().message());
        scene = r.value().scene;
        meshes = r.value().meshes;
        if (std::any_of(meshes.begin(), meshes.end(), [](const core::MeshHandle &m) { return m && !m->positions.empty(); }))
            if (const std::optional<std::string> why = core::TriangleRays::unavailable())
                return command.inputError(scenePath + ": " + *why);
    }
    scene.illumination.model = core::IlluminationModel::Global;
    if (renderPaths > 0 || !pfmPath.empty()) {
        if (renderPaths == 0 || pfmPath.empty())
            return command.usageError("--render N and --pfm OUT.pfm go together");
        const Run r = trace(scene, meshes, w, h, renderPaths, seed);
        if (!writePfm(pfmPath, r.radiance, w, h)) {
            std::fprintf(stderr, "phong-gi-tradeoff: %s: cannot write the file\n", pfmPath.c_str());
            return 1;
        }
        std::printf("seconds %.6f paths %lld noise %.6g nonfinite %lld\n", r.seconds, r.stats.paths,
                    r.stats.noise, r.stats.nonFinitePaths);
        return 0;
    }
    const int B = scene.illumination.bounces;
    std::printf("Scene: %s, %dx%d, %d bounces; reference: %d paths per pixel.\n\n",
                scenePath.empty() ? "the Cornell box preset" : scenePath.c_str(), w, h, B, reference);

    const Run ref = trace(scene, meshes, w, h, reference, 1000);
    std::printf("Reference: %.1f s, %.3g paths/s, its own noise estimate %.3g (RMS standard error), "
                "%lld non-finite paths.\n\n",
                ref.seconds, double(ref.stats.paths) / ref.seconds, ref.stats.noise,
                ref.stats.nonFinitePaths);

    // 1. noise against samples and time.
    std::printf(
        "| paths per pixel | time (s) | RMSE vs reference (linear) | noise estimate | RMSE of 8-bit values |\n");
    std::printf("| ---: | ---: | ---: | ---: | ---: |\n");
    std::vector<std::pair<double, double>> bySamples, byTime;
    for (int n = 1; n <= std::min(1024, reference / 4); n *= 2) {
        std::fprintf(stderr, "samples %d\n", n);
        const Run r = trace(scene, meshes, w, h, n, 7);
        const double e = rmse(r.radiance, ref.radiance);
        std::printf("| %d | %.3f | %.4g | %.4g | %.3g |\n", n, r.seconds, e, r.stats.noise,
                    rmse8(r.radiance, ref.radiance, scene.encoding));
        bySamples.emplace_back(n, e);
        byTime.emplace_back(std::max(r.seconds, 1e-4), e);
    }
    std::printf("\n");

    // 2. bounces against 64 (same seed: identical paths up to the cut).
    const int nB = 128;
    const Run deep = trace(scene, meshes, w, h, nB, 11, 64);
    std::printf(
        "| bounces | RMSE vs 64 bounces (linear) | relative to the 64-bounce mean | RMSE of 8-bit values | time (s) |\n");
    std::printf("| ---: | ---: | ---: | ---: | ---: |\n");
    double meanDeep = 0.0;
    for (double x : deep.radiance)
        meanDeep += x;
    meanDeep /= double(deep.radiance.size());
    std::vector<std::pair<double, double>> byBounces;
    for (int b = 0; b <= 8; ++b) {
        const Run r = trace(scene, meshes, w, h, nB, 11, b);
        const double e = rmse(r.radiance, deep.radiance);
        std::printf("| %d | %.4g | %.3g | %.3g | %.2f |\n", b, e, e / meanDeep,
                    rmse8(r.radiance, deep.radiance, scene.encoding), r.seconds);
        byBounces.emplace_back(b + 1, std::max(e, 1e-12));
    }
    std::printf("| 64 | 0 | 0 | 0 | %.2f |\n\n", deep.seconds);

    // 3. ambient against computed interreflection: the local model (0 bounces, the ambient light
    // off) plus s × (the ambient term of intensity 1), s fitted by least squares to the global image.
    core::Scene local = scene;
    local.illumination.bounces = 0;
    for (core::Light &l : local.lights)
        if (l.type == core::LightType::Ambient)
            l.enabled = false;
    core::Scene ambientOnly = local;
    ambientOnly.lights.clear();
    core::Light unit;
    unit.type = core::LightType::Ambient;
    unit.intensity = core::Color(1.0);
    ambientOnly.lights.push_back(unit);
    core::Scene globalNoAmbient = scene;
    for (core::Light &l : globalNoAmbient.lights)
        if (l.type == core::LightType::Ambient)
            l.enabled = false;
    const Run g = trace(globalNoAmbient, meshes, w, h, reference, 1000);
    const Run l0 = trace(local, meshes, w, h, std::min(reference, 512), 1000);
    const Run a1 = trace(ambientOnly, meshes, w, h, 1, 1000);
    double num = 0.0, den = 0.0;
    for (size_t k = 0; k < g.radiance.size(); ++k) {
        num += (g.radiance[k] - l0.radiance[k]) * a1.radiance[k];
        den += a1.radiance[k] * a1.radiance[k];
    }
    const double s = den > 0.0 ? num / den : 0.0;
    std::vector<double> fitted(g.radiance.size());
    for (size_t k = 0; k < fitted.size(); ++k)
        fitted[k] = l0.radiance[k] + s * a1.radiance[k];
    double indirect = 0.0;
    for (size_t k = 0; k < g.radiance.size(); ++k)
        indirect += (g.radiance[k] - l0.radiance[k]) * (g.radiance[k] - l0.radiance[k]);
    indirect = std::sqrt(indirect / double(g.radiance.size()));
    std::printf("Indirect light (global − local), RMS over pixels and channels: %.4g.\n\n", indirect);
    std::printf("| local model | RMSE vs global (linear) | RMSE of 8-bit values |\n| --- | ---: | ---: |\n");
    std::printf("| no ambient | %.4g | %.3g |\n", rmse(l0.radiance, g.radiance),
                rmse8(l0.radiance, g.radiance, scene.encoding));
    std::printf("| best ambient I_a = %.3f (least squares) | %.4g | %.3g |\n", s, rmse(fitted, g.radiance),
                rmse8(fitted, g.radiance, scene.encoding));
    // Where it errs: the red bleed on the floor beside the red wall (r − g of the floor pixel
    // nearest the wall's foot, lower left of the picture), which no ambient term can give.
    auto at = [&](const std::vector<double> &img, int i, int j, int c) {
        return img[3 * (size_t(j) * size_t(w) + size_t(i)) + size_t(c)];
    };
    const int fi = w * 23 / 100, fj = h * 91 / 100;
    std::printf(
        "\nFloor beside the red wall (pixel %d,%d): global r−g = %.4g, best-ambient local r−g = %.4g.\n", fi,
        fj, at(g.radiance, fi, fj, 0) - at(g.radiance, fi, fj, 1),
        at(fitted, fi, fj, 0) - at(fitted, fi, fj, 1));
    if (!svgDir.empty()) {
        writeSvg(svgDir + "/gi-noise-vs-samples.svg", "Cornell box: RMSE against a converged render",
                 "paths per pixel", "RMSE (linear radiance)", bySamples);
        writeSvg(svgDir + "/gi-noise-vs-time.svg", "Cornell box: RMSE against time", "seconds",
                 "RMSE (linear radiance)", byTime);
        writeSvg(svgDir + "/gi-bounces.svg", "Cornell box: error of B bounces against 64", "B + 1",
                 "RMSE vs 64 bounces", byBounces);
    }
    return 0;
}
