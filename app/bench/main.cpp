// phong-bench: measures the speed/accuracy trade of the rendering modes.
//   phong-bench tradeoff SCENE --out DIR [--size WxH] [--runs N] [--metrics 8bit|float]
//   phong-bench --help | --version
// `tradeoff` renders SCENE in every configuration (core/model/tradeoff.h: for now the CPU
// renderer at 1, 4 and 16 samples in float and double), times each (median wall clock), compares
// it with the exact references and writes DIR/tradeoff.csv, DIR/tradeoff.json, DIR/tradeoff.png.
// The GL configurations (glTradeoffConfigs) plug in as another TradeoffRenderFn.
#include "app/bench/frame.h"
#include "app/bench/tradeoffplot.h"
#include "core/cpu/cpurenderer.h"
#include "core/io/sceneio.h"
#include "core/model/tradeoff.h"
#if __has_include("core/io/modelimport.h")
#include "core/io/modelimport.h"
#define PHONG_HAVE_MODEL_IMPORT 1
#endif

#include <QBuffer>
#include <QGuiApplication>
#include <QSaveFile>

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#ifndef PHONG_VERSION
#define PHONG_VERSION "0.0.0"
#endif

namespace {

constexpr int kExitOk = 0;
constexpr int kExitWriteFailed = 1;
constexpr int kExitBadInput = 2;
constexpr int kMaxSide = 8192;
constexpr int kMaxRuns = 100;

const char *const kUsage = "usage: phong-bench tradeoff SCENE --out DIR [--size WxH] [--runs N] [--metrics 8bit|float]"
                           " | --help | --version";

void printHelp()
{
    std::cout
        << "phong-bench " PHONG_VERSION " - measure the speed/accuracy trade of the rendering modes\n\n"
        << "  phong-bench tradeoff SCENE --out DIR [--size WxH] [--runs N] [--metrics 8bit|float]\n\n"
        << "  SCENE            a phong-scene v1 file, or :default for the editor's default scene\n"
        << "  --out DIR        output folder (created): tradeoff.csv, tradeoff.json, tradeoff.png\n"
        << "  --size WxH       image size (default 400x300)\n"
        << "  --runs N         at most N timed runs per configuration (default 7; at least 3 unless\n"
        << "                   N < 3, fewer once a configuration has taken 3 s); the median is reported\n"
        << "  --metrics M      8bit (default): compare the 8-bit values an output file holds;\n"
        << "                   float: compare the float values as rendered\n\n"
        << "Configurations: the CPU renderer at 1, 4 and 16 stratified samples, float and double.\n"
        << "References: \"point\" = CPU, 1 sample (pixel centre), double; \"area\" = CPU, 64\n"
        << "stratified samples, double. The CSV's error columns are over all pixels; the JSON adds\n"
        << "interior/silhouette/background breakdowns. gpu_ms is empty for CPU rows.\n\n"
        << "Exit status: 0 success, 1 an output could not be written, 2 bad input or arguments.\n";
}

int usageError(const std::string &problem)
{
    std::cerr << "phong-bench: " << problem << " (" << kUsage << ")\n";
    return kExitBadInput;
}

int inputError(const std::string &message)
{
    std::cerr << "phong-bench: " << message << "\n";
    return kExitBadInput;
}

std::optional<int> parseInt(const std::string &s, int lo, int hi)
{
    if (s.empty() || s.size() > 9 || !std::all_of(s.begin(), s.end(), [](unsigned char c) { return std::isdigit(c); }))
        return std::nullopt;
    const int v = std::stoi(s);
    if (v < lo || v > hi)
        return std::nullopt;
    return v;
}

#ifdef PHONG_HAVE_MODEL_IMPORT
std::string directoryOf(const std::string &path)
{
    const size_t slash = path.find_last_of('/');
    return slash == std::string::npos ? std::string(".") : (slash == 0 ? std::string("/") : path.substr(0, slash));
}
#endif

struct Options
{
    std::string scenePath;
    std::string outDir;
    int width = 400;
    int height = 300;
    int runs = 7;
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

int runTradeoffCommand(const Options &opt, int argc, char **argv)
{
    core::Scene scene;
    if (opt.scenePath == ":default") {
        scene = core::defaultScene();
    } else {
        core::Result<core::Scene> read = core::readSceneFile(opt.scenePath);
        if (!read)
            return inputError(read.error().message());
        scene = std::move(read).value();
    }

    // File geometry: meshes read once, paths relative to the scene file's folder.
    std::vector<core::Mesh> meshes(scene.objects.size());
    for (size_t i = 0; i < scene.objects.size(); ++i) {
        const core::Geometry &g = scene.objects[i].geometry;
        if (g.kind != core::GeometryKind::File)
            continue;
        const std::string where = opt.scenePath + ": objects[" + std::to_string(i) + "].geometry.file: ";
#ifdef PHONG_HAVE_MODEL_IMPORT
        const std::string path = !g.file.empty() && g.file[0] == '/' ? g.file : directoryOf(opt.scenePath) + "/" + g.file;
        auto model = core::importModel(path);
        if (!model)
            return inputError(where + model.error().message());
        meshes[i] = std::move(model).value().mesh;
#else
        return inputError(where + "model import not available");
#endif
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

    const std::vector<core::TradeoffConfig> configs =
        core::cpuTradeoffConfigs(scene.shading.reflection, scene.shading.interpolation);
    const std::vector<core::TradeoffRow> rows =
        core::runTradeoff(configs, core::defaultTradeoffReferences(), renderCpu, renderReference, opt.mode,
                          [](const std::string &line) { std::cerr << "phong-bench: " << line << std::endl; });

    const core::TradeoffRunInfo info{opt.scenePath, opt.width, opt.height, opt.mode};
    const std::filesystem::path dir(opt.outDir);
    const std::string csvPath = (dir / "tradeoff.csv").string();
    const std::string jsonPath = (dir / "tradeoff.json").string();
    const std::string pngPath = (dir / "tradeoff.png").string();
    const std::string csv = core::tradeoffCsv(rows);
    const std::string json = core::tradeoffJson(rows, info);
    for (const auto &[path, text] : {std::pair{csvPath, &csv}, std::pair{jsonPath, &json}}) {
        const core::Result<bool> written = core::writeFileAtomically(path, *text);
        if (!written) {
            std::cerr << "phong-bench: " << written.error().message() << "\n";
            return kExitWriteFailed;
        }
    }

    // Raster painting only: the offscreen platform suffices where there is no display.
    if (qEnvironmentVariableIsEmpty("QT_QPA_PLATFORM") && qEnvironmentVariableIsEmpty("DISPLAY")
        && qEnvironmentVariableIsEmpty("WAYLAND_DISPLAY"))
        qputenv("QT_QPA_PLATFORM", "offscreen");
    QGuiApplication app(argc, argv);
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
    std::cerr << "phong-bench: wrote " << csvPath << ", " << jsonPath << ", " << pngPath << "\n";
    return kExitOk;
}

} // namespace

int main(int argc, char **argv)
{
    std::vector<std::string> args(argv + 1, argv + argc);
    if (args.empty())
        return usageError("no command given");
    if (args[0] == "frame")
        return runFrameBench(argc, argv);  // app/bench/frame.h; parses its own options
    if (std::find(args.begin(), args.end(), "--help") != args.end() || args[0] == "-h") {
        printHelp();
        return kExitOk;
    }
    if (std::find(args.begin(), args.end(), "--version") != args.end()) {
        std::cout << "phong-bench " PHONG_VERSION "\n";
        return kExitOk;
    }
    if (args[0] != "tradeoff")
        return usageError("unknown command '" + args[0] + "'");

    Options opt;
    for (size_t k = 1; k < args.size(); ++k) {
        const std::string &a = args[k];
        const bool takesValue = a == "--out" || a == "-o" || a == "--size" || a == "--runs" || a == "--metrics";
        std::string value;
        if (takesValue) {
            if (k + 1 >= args.size())
                return usageError("option " + a + " needs a value");
            value = args[++k];
        }
        if (a == "--out" || a == "-o") {
            if (value.empty())
                return usageError("empty output folder");
            opt.outDir = value;
        } else if (a == "--size") {
            const size_t x = value.find_first_of("xX");
            const auto w = x == std::string::npos ? std::nullopt : parseInt(value.substr(0, x), 1, kMaxSide);
            const auto h = x == std::string::npos ? std::nullopt : parseInt(value.substr(x + 1), 1, kMaxSide);
            if (!w || !h)
                return usageError("bad --size '" + value + "': expected WxH, 1 to " + std::to_string(kMaxSide)
                                  + " pixels a side");
            opt.width = *w;
            opt.height = *h;
        } else if (a == "--runs") {
            const auto n = parseInt(value, 1, kMaxRuns);
            if (!n)
                return usageError("bad --runs '" + value + "': expected 1 to " + std::to_string(kMaxRuns));
            opt.runs = *n;
        } else if (a == "--metrics") {
            if (value == "8bit" || value == "8-bit")
                opt.mode = core::MetricsMode::Quantized8;
            else if (value == "float")
                opt.mode = core::MetricsMode::Float;
            else
                return usageError("bad --metrics '" + value + "': expected 8bit or float");
        } else if (a.size() > 1 && a[0] == '-' && a != ":default") {
            return usageError("unknown option '" + a + "'");
        } else if (opt.scenePath.empty()) {
            opt.scenePath = a;
        } else {
            return usageError("unexpected argument '" + a + "'");
        }
    }
    if (opt.scenePath.empty())
        return usageError("no scene file given");
    if (opt.outDir.empty())
        return usageError("no output folder given (--out DIR)");
    return runTradeoffCommand(opt, argc, argv);
}
