// phong-bench: measures the speed/accuracy trade of the rendering modes.
//   phong-bench tradeoff SCENE --out DIR [--size WxH] [--runs N] [--frames N] [--cpu-only]
//                        [--metrics 8bit|float]
//   phong-bench frame ... (app/bench/frame.h)
//   phong-bench interact ... (app/bench/interact.h)
//   phong-bench --help | --version
// `tradeoff` renders SCENE in every configuration (core/analysis/tradeoff.h: the CPU renderer at
// 1, 4 and 16 samples in float and double, and the 72 GL configurations of glTradeoffConfigs
// through ui::GlRenderer offscreen), times each (CPU: median wall clock; GL: median GPU time of
// GL_TIME_ELAPSED queries and median wall clock to the end of glFinish), compares it with the
// exact references and writes DIR/tradeoff.csv, DIR/tradeoff.json, DIR/tradeoff.png.
#include "app/bench/frame.h"
#include "app/bench/glbench.h"
#include "app/bench/interact.h"
#include "app/bench/numericsbench.h"
#include "app/bench/tradeoffplot.h"
#include "app/common/commandline.h"
#include "core/analysis/tradeoff.h"
#include "core/cpu/cpurenderer.h"
#include "core/io/sceneio.h"
#include "core/model/image.h"
#if __has_include("core/io/modelimport.h")
#include "core/io/modelimport.h"
#include "core/io/scenemeshes.h"
#include "ui/gl/qtenvironment.h"
#define PHONG_HAVE_MODEL_IMPORT 1
#endif

#include <QBuffer>
#include <QGuiApplication>
#include <QOpenGLFramebufferObject>
#include <QSaveFile>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace {

constexpr int kExitWriteFailed = 1;
constexpr int kMaxRuns = 100;
constexpr int kMaxFrames = 100000;
// GL timing: warm-up frames (the first compiles the program and uploads the mesh), then at
// least kMinGlFrames and at most kMaxGlFrames timed frames, as many as fit kGlBudgetMs of
// wall time per configuration (estimated from the warm-up): 72 configurations × 0.8 s keep
// the GL part near one minute on llvmpipe at 800x600 (docs/tradeoff.md).
constexpr int kGlWarmup = 5;
constexpr int kMinGlFrames = 50;
constexpr int kMaxGlFrames = 200;
constexpr double kGlBudgetMs = 800.0;

const char *const kUsage =
    "usage: phong-bench tradeoff SCENE --out DIR [--size WxH] [--runs N] [--frames N]"
    " [--cpu-only] [--metrics 8bit|float] | phong-bench frame ... | phong-bench interact ... | --help | --version";

void printHelp()
{
    std::cout
        << "phong-bench " PHONG_VERSION " - measure the speed/accuracy trade of the rendering modes\n\n"
        << "  phong-bench tradeoff SCENE --out DIR [--size WxH] [--runs N] [--frames N] [--cpu-only]\n"
        << "                       [--metrics 8bit|float]\n"
        << "  phong-bench frame --help       GPU frame time of one scene (see there)\n"
        << "  phong-bench interact --help    the editor's real frame while dragging (see there)\n\n"
        << "  SCENE            a phong-scene v1 file, or :default for the editor's default scene\n"
        << "  --out DIR        output folder (created): tradeoff.csv, tradeoff.json, tradeoff.png\n"
        << "  --size WxH       image size (default 400x300)\n"
        << "  --runs N         at most N timed runs per configuration (default 7; at least 3 unless\n"
        << "                   N < 3, fewer once a configuration has taken 3 s); the median is reported\n"
        << "  --frames N       timed frames per GL configuration (default: as many as fit 0.8 s,\n"
        << "                   at least 50, at most 200), after 5 warm-up frames\n"
        << "  --cpu-only       leave out the GL configurations (needs no display)\n"
        << "  --metrics M      8bit (default): compare the 8-bit values an output file holds;\n"
        << "                   float: compare the float values as rendered\n\n"
        << "Configurations: the CPU renderer at 1, 4 and 16 stratified samples, float and double;\n"
        << "GL (ui::GlRenderer, offscreen): interpolation flat/gouraud/phong x reflection\n"
        << "phong/blinn-phong x sphere segments 8..256 (every sphere of the scene) x MSAA 1/4.\n"
        << "GL frames are timed into an RGBA8 target like a window (MSAA resolve included):\n"
        << "gpu_ms = median GL_TIME_ELAPSED, frame_ms = median wall clock to the end of glFinish;\n"
        << "the image compared is GlRenderer::renderToImage (the export path). GL needs a display:\n"
        << "run under xvfb-run -a where there is none.\n"
        << "References: \"point\" = CPU, 1 sample (pixel centre), double; \"area\" = CPU, 64\n"
        << "stratified samples, double. The CSV's error columns are over all pixels; the JSON adds\n"
        << "interior/silhouette/background breakdowns. gpu_ms is empty for CPU rows.\n\n"
        << "Exit status: 0 success, 1 an output could not be written or a GL frame failed,\n"
        << "2 bad input or arguments, 3 no OpenGL context (no display).\n";
}

/// Bad arguments (one line with the problem and the usage) and bad input (one line) before the
/// command is known.
const core::CliErrors kErrors {"phong-bench", kUsage};

struct Options
{
    std::string scenePath;
    std::string outDir;
    int width = 400;
    int height = 300;
    int runs = 7;
    int frames = 0;  ///< timed frames per GL configuration; 0 = adaptive (kGlBudgetMs)
    bool cpuOnly = false;
    core::MetricsMode mode = core::MetricsMode::Quantized8;
};

/// Writes `bytes` to `path` through QSaveFile (atomic: a temporary file, renamed on commit).
bool writeAtomically(const QString &path, const QByteArray &bytes)
{
    QSaveFile f(path);
    if (!f.open(QIODevice::WriteOnly))
        return false;
    if (f.write(bytes) != bytes.size()) {
        f.cancelWriting();
        return false;
    }
    return f.commit();
}

/// The scene a GL configuration draws: its interpolation and reflection, and every builtin
/// sphere tessellated with the configuration's segments.
core::Scene glSceneFor(const core::Scene &scene, const core::TradeoffConfig &c)
{
    core::Scene s = scene;
    s.shading.reflection = c.reflection;
    s.shading.interpolation = c.interpolation;
    for (core::Object &o : s.objects)
        if (o.geometry.kind == core::GeometryKind::Sphere)
            o.geometry.segments = c.segments;
    return s;
}

/// Renders and times GL configurations through ui::GlRenderer in an offscreen context.
/// Frames are timed into an RGBA8 framebuffer (a window's format) with c.samples MSAA
/// samples, the resolve blit inside the timed frame as a window's swap would do it; the image
/// compared is GlRenderer::renderToImage at the same samples (the export path).
class GlTradeoffRenderer
{
public:
    GlTradeoffRenderer(bench::OffscreenGl &gl, int width, int height, int frames) :
        m_gl(gl), m_width(width), m_height(height), m_frames(frames), m_timer(gl.gl())
    { }

    /// The timed rendering of `c`; an empty image with `failed()` set when GL cannot draw it.
    core::TimedRender render(const core::Scene &scene, const core::TradeoffConfig &c)
    {
        const core::Scene s = glSceneFor(scene, c);
        Target &t = targetFor(c.samples);
        core::TimedRender out;
        if (!t.draw || !t.draw->isValid() || (t.resolve && !t.resolve->isValid())) {
            fail("cannot make a " + std::to_string(m_width) + "x" + std::to_string(m_height) +
                 " framebuffer with " + std::to_string(c.samples) + " samples");
            return out;
        }
        ui::GlRenderer &r = m_gl.renderer();
        const auto frame = [&] {
            t.draw->bind();
            const bool ok = r.render(s, m_width, m_height);
            if (ok && t.resolve)
                QOpenGLFramebufferObject::blitFramebuffer(t.resolve.get(), t.draw.get(), GL_COLOR_BUFFER_BIT,
                                                          GL_NEAREST);
            return ok;
        };
        std::vector<double> warm;
        for (int k = 0; k < kGlWarmup; ++k) {
            bench::GlFrameTimer::Times times;
            if (!m_timer.time(frame, times)) {
                fail(r.lastError().toStdString());
                return out;
            }
            if (k > 0)  // the first frame compiles and uploads
                warm.push_back(times.wallMs);
        }
        int frames = m_frames;
        if (frames <= 0) {
            const double estimate = std::max(core::median(warm), 1e-3);
            frames = std::clamp(int(kGlBudgetMs / estimate), kMinGlFrames, kMaxGlFrames);
        }
        std::vector<double> gpu, wall;
        for (int k = 0; k < frames; ++k) {
            bench::GlFrameTimer::Times times;
            if (!m_timer.time(frame, times)) {
                fail(r.lastError().toStdString());
                return out;
            }
            gpu.push_back(times.gpuMs);
            wall.push_back(times.wallMs);
        }
        t.draw->release();
        out.image = r.renderToImage(s, m_width, m_height, c.samples);
        if (out.image.width == 0)
            fail(r.lastError().toStdString());
        out.frameMs = core::median(wall);
        out.gpuMs = core::median(gpu);
        out.runs = frames;
        return out;
    }

    /// The first failure ("" if none).
    const std::string &failure() const { return m_failure; }

private:
    struct Target
    {
        std::unique_ptr<QOpenGLFramebufferObject> draw;
        std::unique_ptr<QOpenGLFramebufferObject> resolve;  ///< only with MSAA
    };

    Target &targetFor(int samples)
    {
        auto it = m_targets.find(samples);
        if (it != m_targets.end())
            return it->second;
        Target t;
        QOpenGLFramebufferObjectFormat format;
        format.setAttachment(QOpenGLFramebufferObject::Depth);
        format.setInternalTextureFormat(GL_RGBA8);
        format.setSamples(samples > 1 ? samples : 0);
        t.draw = std::make_unique<QOpenGLFramebufferObject>(m_width, m_height, format);
        if (samples > 1) {
            QOpenGLFramebufferObjectFormat single;
            single.setInternalTextureFormat(GL_RGBA8);
            t.resolve = std::make_unique<QOpenGLFramebufferObject>(m_width, m_height, single);
        }
        return m_targets.emplace(samples, std::move(t)).first->second;
    }

    void fail(const std::string &why)
    {
        if (m_failure.empty())
            m_failure = why.empty() ? std::string("GL frame failed") : why;
    }

    bench::OffscreenGl &m_gl;
    int m_width;
    int m_height;
    int m_frames;
    bench::GlFrameTimer m_timer;
    std::map<int, Target> m_targets;
    std::string m_failure;
};

int runTradeoffCommand(const Options &opt, int argc, char **argv)
{
    core::Scene scene;
    if (opt.scenePath == ":default") {
        scene = core::defaultScene();
    } else {
        core::Result<core::Scene> read = core::readSceneFile(opt.scenePath);
        if (!read)
            return kErrors.inputError(read.error().message());
        scene = std::move(read).value();
    }

    // File geometry: meshes read once, paths relative to the scene file's folder.
    core::MeshList meshes;
#ifdef PHONG_HAVE_MODEL_IMPORT
    core::SceneMeshFailure failed;
    core::Result<core::MeshList> loaded =
        core::loadSceneMeshes(scene, core::cliDirectoryOf(opt.scenePath), {}, &failed);
    if (!loaded)
        return kErrors.inputError(opt.scenePath + ": objects[" + std::to_string(failed.object) +
                                  "].geometry.file: " + loaded.error().message());
    meshes = std::move(loaded).value();
#else
    for (size_t i = 0; i < scene.objects.size(); ++i)
        if (scene.objects[i].geometry.kind == core::GeometryKind::File)
            return kErrors.inputError(opt.scenePath + ": objects[" + std::to_string(i) +
                                      "].geometry.file: model import not available");
#endif

    // The GL configurations need a context (xcb platform, a display); the plot alone needs
    // only raster painting, for which the offscreen platform suffices.
    std::unique_ptr<QGuiApplication> app;
    std::unique_ptr<bench::OffscreenGl> gl;
    if (!opt.cpuOnly) {
        std::string why;
        if (!bench::makeGlApplication(app, argc, argv, why)) {
            std::cerr << "phong-bench: " << why << " (or use --cpu-only)\n";
            return core::kExitNoContext;
        }
        gl = std::make_unique<bench::OffscreenGl>();
        if (!gl->create(why)) {
            std::cerr << "phong-bench: " << why << " (or use --cpu-only)\n";
            return core::kExitNoContext;
        }
        gl->renderer().setObjectMeshes(meshes);
    } else {
        if (qEnvironmentVariableIsEmpty("QT_QPA_PLATFORM") && qEnvironmentVariableIsEmpty("DISPLAY") &&
            qEnvironmentVariableIsEmpty("WAYLAND_DISPLAY"))
            qputenv("QT_QPA_PLATFORM", "offscreen");
        ui::prepareQtEnvironment();
        app = std::make_unique<QGuiApplication>(argc, argv);
    }

    std::error_code ec;
    std::filesystem::create_directories(opt.outDir, ec);
    if (ec || !std::filesystem::is_directory(opt.outDir)) {
        std::cerr << "phong-bench: " << opt.outDir << ": cannot create the output folder"
                  << (ec ? ": " + ec.message() : std::string()) << "\n";
        return kExitWriteFailed;
    }

    // The scene as one configuration sees it: its reflection model and interpolation.
    auto sceneFor = [&](const core::TradeoffConfig &c) {
        core::Scene s = scene;
        s.shading.reflection = c.reflection;
        s.shading.interpolation = c.interpolation;
        return s;
    };
    core::TimingPolicy policy;
    policy.maxRuns = opt.runs;
    policy.minRuns = std::min(3, opt.runs);
    policy.warmup = 0;  // every CPU run starts cold (threads, allocation) like a real command

    const core::TradeoffRenderFn renderCpu = [&](const core::TradeoffConfig &c) {
        const core::Scene s = sceneFor(c);
        core::CpuRenderOptions ro;
        ro.width = opt.width;
        ro.height = opt.height;
        ro.samples = c.samples;
        ro.floatPrecision = c.precision == core::TradeoffPrecision::Float;
        ro.meshes = &meshes;
        return core::timeRepeated([&] { return core::renderCpu(s, ro); }, policy);
    };
    // The exact references: double precision, per-pixel normals (phong interpolation for meshes).
    const core::TradeoffReferenceFn renderReference = [&](const core::TradeoffConfig &c,
                                                          const core::TradeoffReference &r) {
        core::TradeoffConfig exact = c;
        exact.interpolation = core::Interpolation::Phong;
        const core::Scene s = sceneFor(exact);
        core::CpuRenderOptions ro;
        ro.width = opt.width;
        ro.height = opt.height;
        ro.samples = r.samples;
        ro.floatPrecision = false;
        ro.meshes = &meshes;
        return core::renderCpu(s, ro);
    };

    std::vector<core::TradeoffConfig> configs =
        core::cpuTradeoffConfigs(scene.shading.reflection, scene.shading.interpolation);
    std::unique_ptr<GlTradeoffRenderer> glRenderer;
    if (gl) {
        glRenderer = std::make_unique<GlTradeoffRenderer>(*gl, opt.width, opt.height, opt.frames);
        for (const core::TradeoffConfig &c : core::glTradeoffConfigs())
            configs.push_back(c);
    }
    const core::TradeoffRenderFn render = [&](const core::TradeoffConfig &c) {
        if (c.backend == core::TradeoffBackend::Gl)
            return glRenderer->render(scene, c);
        return renderCpu(c);
    };
    using Clock = std::chrono::steady_clock;
    const Clock::time_point sweepStart = Clock::now();
    const std::vector<core::TradeoffRow> rows =
        core::runTradeoff(configs, core::defaultTradeoffReferences(), render, renderReference, opt.mode,
                          [&](const std::string &line) {
                              const double s =
                                  std::chrono::duration<double>(Clock::now() - sweepStart).count();
                              char t[32];
                              std::snprintf(t, sizeof t, "%6.1f s ", s);
                              std::cerr << "phong-bench: " << t << line << std::endl;
                          });
    const double sweepSeconds = std::chrono::duration<double>(Clock::now() - sweepStart).count();
    if (glRenderer && !glRenderer->failure().empty()) {
        std::cerr << "phong-bench: " << opt.scenePath << ": GL rendering failed: " << glRenderer->failure()
                  << "\n";
        return kExitWriteFailed;
    }

    const core::TradeoffRunInfo info {opt.scenePath, opt.width, opt.height, opt.mode};
    const std::filesystem::path dir(opt.outDir);
    const std::string csvPath = (dir / "tradeoff.csv").string();
    const std::string jsonPath = (dir / "tradeoff.json").string();
    const std::string pngPath = (dir / "tradeoff.png").string();
    const std::string csv = core::tradeoffCsv(rows);
    const std::string json = core::tradeoffJson(rows, info);
    for (const auto &[path, text] : {std::pair {csvPath, &csv}, std::pair {jsonPath, &json}}) {
        const core::Result<void> written = core::writeFileAtomically(path, *text);
        if (!written) {
            std::cerr << "phong-bench: " << written.error().message() << "\n";
            return kExitWriteFailed;
        }
    }

    const QString title = QString("Speed/accuracy: %1 at %2x%3 (%4 metrics)")
                              .arg(QString::fromStdString(opt.scenePath))
                              .arg(opt.width)
                              .arg(opt.height)
                              .arg(opt.mode == core::MetricsMode::Quantized8 ? "8-bit" : "float");
    const QImage plot = plotTradeoff(rows, title);
    QByteArray png;
    {
        QBuffer buffer(&png);
        buffer.open(QIODevice::WriteOnly);
        plot.save(&buffer, "PNG");
    }
    if (png.isEmpty() || !writeAtomically(QString::fromStdString(pngPath), png)) {
        std::cerr << "phong-bench: " << pngPath << ": cannot write the plot\n";
        return kExitWriteFailed;
    }
    std::cerr << "phong-bench: sweep of " << configs.size() << " configurations took " << sweepSeconds
              << " s\n";
    std::cerr << "phong-bench: wrote " << csvPath << ", " << jsonPath << ", " << pngPath << "\n";
    return core::kExitOk;
}

}  // namespace

int main(int argc, char **argv)
{
    std::vector<std::string> args(argv + 1, argv + argc);
    if (args.empty())
        return kErrors.usageError("no command given");
    if (args[0] == "frame")
        return runFrameBench(argc, argv);  // app/bench/frame.h; parses its own options
    if (args[0] == "interact")
        return runInteractBench(argc, argv);  // app/bench/interact.h
    if (args[0] == "numerics")
        return bench::runNumericsBench(argc, argv);  // app/bench/numericsbench.h
    // The program's --help and --version come before the command's name is checked.
    if (std::find(args.begin(), args.end(), "--help") != args.end() || args[0] == "-h") {
        printHelp();
        return cli::kExitOk;
    }
    if (std::find(args.begin(), args.end(), "--version") != args.end()) {
        std::cout << "phong-bench " PHONG_VERSION "\n";
        return cli::kExitOk;
    }
    if (args[0] != "tradeoff")
        return kErrors.usageError("unknown command '" + args[0] + "'");

    Options opt;
    cli::Command command("phong-bench", kUsage);
    command.help(printHelp)
        .option("-o,--out",
                [&](const std::string &v) -> std::optional<std::string> {
                    if (v.empty())
                        return "empty output folder";
                    opt.outDir = v;
                    return std::nullopt;
                })
        .size(opt.width, opt.height)
        .integer("--runs", opt.runs, 1, kMaxRuns)
        .integer("--frames", opt.frames, 1, kMaxFrames)
        .flag("--cpu-only", [&] { opt.cpuOnly = true; })
        .option("--metrics",
                [&](const std::string &v) -> std::optional<std::string> {
                    if (v == "8bit" || v == "8-bit")
                        opt.mode = core::MetricsMode::Quantized8;
                    else if (v == "float")
                        opt.mode = core::MetricsMode::Float;
                    else
                        return "bad --metrics '" + v + "': expected 8bit or float";
                    return std::nullopt;
                })
        .positional(opt.scenePath);
    if (const std::optional<int> status = command.parse(argc, argv, 2))
        return *status;
    if (opt.scenePath.empty())
        return kErrors.usageError("no scene file given");
    if (opt.outDir.empty())
        return kErrors.usageError("no output folder given (--out DIR)");
    return runTradeoffCommand(opt, argc, argv);
}
