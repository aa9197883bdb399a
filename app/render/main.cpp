// phong-render: renders a scene file to an image (CONTRACT §3).
//   phong-render SCENE.json -o OUT.png [--size WxH] [--backend gl|cpu] [--samples N]
//   phong-render --print-default-scene | --help | --version
// Links no Qt and no GL: `--backend gl` dlopen()s the phong_glbackend module from ../lib next to
// this executable, so `--backend cpu` runs with no display and loads no GL library.
#include "app/common/commandline.h"
#include "app/glbackend/glbackend.h"
#include "core/cpu/cpurenderer.h"
#include "core/cpu/pathtracer.h"
#include "core/cpu/trianglerays.h"
#include "core/io/errorline.h"
#include "core/io/floatimage.h"
#include "core/io/imageio.h"
#include "core/io/sceneio.h"
#include "core/model/phongshading.h"
#include "core/module/runtimemodule.h"
#if __has_include("core/io/modelimport.h")
#include "core/io/isolatedimport.h"
#include "core/io/modelimport.h"
#include "core/io/scenemeshes.h"
#include "core/model/image.h"
#define PHONG_HAVE_MODEL_IMPORT 1
#endif

#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <fstream>
#include <iostream>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

namespace {

constexpr int kMaxSamples = 256;
/// Paths per pixel under global illumination (CONTRACT §5): a path is far cheaper than a
/// local sample's worth of image, and noise falls not much faster than 1/√N (docs/global-illumination.md).
constexpr int kMaxPaths = 65536;

const char *const kUsage =
    "usage: phong-render SCENE.json -o OUT.png|.exr|.pfm [--size WxH] [--backend gl|cpu] [--samples N]"
    " [--illumination local|global] [--bounces B] [--first-sample K [--total-samples T]]"
    " | --merge A.exr B.exr ... -o OUT | --print-default-scene | --help | --version";

void printHelp()
{
    std::cout
        << "phong-render " PHONG_VERSION " - render a phong-scene v1 file to an image\n\n"
        << "  phong-render SCENE.json -o OUT.png [--size WxH] [--backend gl|cpu] [--samples N]\n"
        << "  phong-render --print-default-scene\n\n"
        << "  -o OUT            output image; the format follows the extension (.png, .jpg, .jpeg;\n"
        << "                    .exr and .pfm: 32-bit float linear radiance, the pixel means before\n"
        << "                    clamping and encoding; cpu backend)\n"
        << "  --size WxH        image size in pixels (default 800x600)\n"
        << "  --backend cpu     the exact CPU renderer (double precision, no display, no GPU)\n"
        << "  --backend gl      the editor's OpenGL renderer (needs an OpenGL 3.3 context)\n"
        << "                    default: gl where a context can be made, else cpu\n"
        << "  --samples N       samples per pixel (cpu: N stratified samples; gl: N x MSAA; default 1);\n"
        << "                    global illumination: N paths per pixel (at most 65536)\n"
        << "  --illumination local|global   override the scene's illumination.model (CONTRACT 5);\n"
        << "                    global is path traced by the cpu backend, with a summary line on\n"
        << "                    stderr (time, paths/s, noise) and a progress bar while it is a terminal\n"
        << "  --bounces B       override illumination.bounces (0 to 64; 0 = the shadowed local model)\n"
        << "  --first-sample K  global illumination: paths K to K+N-1 of each pixel's sequence (default 0),\n"
        << "                    so that parts of one render run on different machines\n"
        << "  --total-samples T the paths of the whole split render (default K+N): every part of a\n"
        << "                    split gives the same T, so its paths are those of the single render\n"
        << "  --merge A.exr B.exr ... -o OUT   combine .exr parts of one scene and size, weighted by\n"
        << "                    their paths (OUT: .exr, .pfm, .png, .jpg)\n"
        << "  --print-default-scene   print the editor's default scene as a v1 file\n"
        << "  --help, --version\n\n"
        << "Exit status: 0 success, 2 bad input or arguments, 3 no OpenGL context for --backend gl.\n";
}

/// The dlopen()ed GL backend, or why there is none.
struct GlBackend
{
    void *handle = nullptr;
    PhongGlAvailableFn available = nullptr;
    PhongGlRenderFn render = nullptr;
    std::string problem;
};

GlBackend loadGlBackend()
{
    GlBackend gl;
    const core::RuntimeModule &m = core::loadRuntimeModule("phong_glbackend");
    if (!m) {
        gl.problem = "the GL backend module is not available: " + m.problem;
        return gl;
    }
    gl.handle = m.handle;
    gl.available = reinterpret_cast<PhongGlAvailableFn>(m.symbol("phongGlAvailable"));
    gl.render = reinterpret_cast<PhongGlRenderFn>(m.symbol("phongGlRender"));
    if (!gl.available || !gl.render)
        gl.problem = "the GL backend module lacks its entry points";
    return gl;
}

bool hasDisplay()
{
    for (const char *var : {"DISPLAY", "WAYLAND_DISPLAY", "QT_QPA_PLATFORM"}) {
        const char *v = std::getenv(var);
        if (v && *v)
            return true;
    }
    return false;
}

/// Can the GL backend render here? Fills `why` with the reason when not, or the renderer name.
bool glUsable(GlBackend &gl, std::string &why)
{
    // Without any display Qt cannot make a context here (its offscreen platform has no GL), and
    // it would abort trying: do not even load the module.
    if (!hasDisplay()) {
        why = "no display (DISPLAY is not set)";
        return false;
    }
    gl = loadGlBackend();
    if (!gl.problem.empty()) {
        why = gl.problem;
        return false;
    }
    std::string name;
    if (!gl.available(&name)) {
        why = name.empty() ? "no OpenGL 3.3 context can be made" : name;
        return false;
    }
    why = name;
    return true;
}

struct Options
{
    std::string scenePath;
    std::string outPath;
    int width = 800;
    int height = 600;
    int samples = 1;
    std::string backend;       // "", "gl" or "cpu"
    std::string illumination;  // "", "local" or "global"
    int bounces = -1;          // −1: the scene's
    int firstSample = -1;      // −1: not given (0)
    int totalSamples = 0;      // 0: firstSample + samples
};

/// The value of `key` (in kB) in a /proc file of "Key: value kB" lines, in bytes; 0 when absent.
double procKibibytes(const char *file, const std::string &key)
{
    std::ifstream in(file);
    std::string line;
    while (std::getline(in, line))
        if (line.rfind(key, 0) == 0)
            return std::atof(line.c_str() + key.size()) * 1024.0;
    return 0.0;
}

/// Bytes this process can still get: the system's MemAvailable, and below an address-space
/// limit (ulimit -v) what is left of it; 0 when unknown.
double availableMemoryBytes()
{
    double available = procKibibytes("/proc/meminfo", "MemAvailable:");
    struct rlimit limit {};
    if (::getrlimit(RLIMIT_AS, &limit) == 0 && limit.rlim_cur != RLIM_INFINITY) {
        const double left = std::max(0.0, double(limit.rlim_cur) - procKibibytes("/proc/self/status", "VmSize:"));
        available = available > 0.0 ? std::min(available, left) : left;
    }
    return available;
}

/// The one check before a big render: the image's bytes against the memory available, with a
/// clear line instead of an allocation that fails (or swaps) half-way (docs/performance.md).
std::optional<std::string> memoryProblem(int width, int height, double bytesPerPixel)
{
    const double fixed = 64.0 * 1024 * 1024;  // rows in flight, the scene, the encoder
    const double need = double(width) * double(height) * bytesPerPixel + fixed;
    const double available = availableMemoryBytes();
    if (available <= 0.0 || need <= available)
        return std::nullopt;
    char line[240];
    std::snprintf(line, sizeof line,
                  "--size %dx%d needs about %.0f MiB (%.0f bytes per pixel), more than the %.0f MiB available",
                  width, height, need / 1048576.0, bytesPerPixel, available / 1048576.0);
    return std::string(line);
}

/// The float image of a CPU render's linear means (RGBA → RGB).
core::FloatImage rgbOf(const core::Image &image)
{
    core::FloatImage out {image.width, image.height, 3, {}};
    out.data.resize(size_t(image.width) * size_t(image.height) * 3);
    for (size_t p = 0; p < size_t(image.width) * size_t(image.height); ++p)
        std::copy_n(image.rgba.data() + 4 * p, 3, out.data.data() + 3 * p);
    return out;
}

/// `phong-render --merge A.exr B.exr ... -o OUT` (CONTRACT §5): the parts' means weighted by
/// their path counts; parts of different scenes or sizes, or with overlapping ranges, exit 2.
int runMerge(cli::Command &command, const std::vector<std::string> &args)
{
    std::vector<std::string> parts;
    std::string out;
    bool seenMerge = false;
    for (size_t k = 0; k < args.size(); ++k) {
        const std::string &a = args[k];
        if (a == "--merge") {
            seenMerge = true;
        } else if (a == "-o" || a == "--output") {
            if (k + 1 >= args.size())
                return command.usageError("option " + a + " needs a value");
            out = args[++k];
        } else if (a.rfind("--output=", 0) == 0) {
            out = a.substr(9);
        } else if (!a.empty() && a[0] == '-') {
            return command.usageError("--merge takes .exr parts and -o OUT only, not '" + a + "'");
        } else if (seenMerge) {
            parts.push_back(a);
        } else {
            return command.usageError("--merge takes .exr parts and -o OUT only, not '" + a + "'");
        }
    }
    if (parts.empty())
        return command.usageError("--merge needs at least one .exr part");
    if (out.empty())
        return command.usageError("no output file given (-o OUT)");
    const std::string ext = core::lowerExtension(out);
    if (ext != "exr" && ext != "pfm" && ext != "png" && ext != "jpg" && ext != "jpeg")
        return command.usageError(out + ": unsupported output format '" + ext + "' (use .exr, .pfm, .png or .jpg)");
    core::FloatImage sum;
    core::FloatImageInfo merged;
    std::vector<std::pair<long long, long long>> ranges;
    double total = 0.0;
    std::vector<double> acc;
    bool sameStrata = true;
    for (const std::string &path : parts) {
        core::FloatImageInfo info;
        core::Result<core::FloatImage> part = core::readExrFile(path, info);
        if (!part)
            return command.inputError(part.error().message());
        const core::FloatImage &img = part.value();
        if (info.samples <= 0 || info.scene.empty())
            return command.inputError(path + ": not a part of a phong-render split (no phong.samples or phong.scene)");
        if (acc.empty()) {
            sum = core::FloatImage {img.width, img.height, 3, {}};
            acc.assign(size_t(img.width) * size_t(img.height) * 3, 0.0);
            merged = info;
            merged.samples = 0;
        } else if (img.width != sum.width || img.height != sum.height) {
            return command.inputError(path + ": " + std::to_string(img.width) + "x" + std::to_string(img.height) +
                                      ", not the " + std::to_string(sum.width) + "x" + std::to_string(sum.height) +
                                      " of " + parts.front());
        } else if (info.scene != merged.scene) {
            return command.inputError(path + ": a part of another scene than " + parts.front() + " (phong.scene " +
                                      info.scene + ", not " + merged.scene + ")");
        }
        const long long lo = info.firstSample, hi = lo + info.samples;
        for (const auto &[a, b] : ranges)
            if (lo < b && a < hi)
                return command.inputError(path + ": paths " + std::to_string(lo) + " to " + std::to_string(hi - 1) +
                                          " overlap another part's " + std::to_string(a) + " to " +
                                          std::to_string(b - 1));
        ranges.emplace_back(lo, hi);
        sameStrata = sameStrata && info.strata == merged.strata;
        merged.firstSample = int(std::min<long long>(merged.firstSample, lo));
        merged.samples += info.samples;
        const double w = double(info.samples);
        for (size_t p = 0; p < acc.size() / 3; ++p)
            for (size_t c = 0; c < 3; ++c)
                acc[3 * p + c] += w * double(img.data[size_t(img.channels) * p + c]);
        total += w;
    }
    if (!sameStrata)
        std::cerr << core::errorLine("phong-render: the parts were stratified for different --total-samples: the "
                                     "merge is an unbiased estimate, not the single render's paths")
                  << "\n";
    sum.data.resize(acc.size());
    for (size_t k = 0; k < acc.size(); ++k)
        sum.data[k] = float(acc[k] / total);
    core::Result<void> written;
    if (ext == "exr" || ext == "pfm") {
        written = core::writeFloatImageFile(sum, out, merged);
    } else {
        core::Image image(sum.width, sum.height);
        for (size_t p = 0; p < size_t(sum.width) * size_t(sum.height); ++p) {
            for (size_t c = 0; c < 3; ++c)
                image.rgba[4 * p + c] = float(core::encodeChannel(double(sum.data[3 * p + c]), merged.encoding));
            image.rgba[4 * p + 3] = 1.0f;
        }
        written = core::writeImageFile(image, out);
    }
    if (!written)
        return command.inputError(written.error().message());
    return cli::kExitOk;
}

/// The progress bar on stderr (a terminal): one line redrawn after every pass.
void drawProgress(const core::PathTraceStats &st, int total, double seconds)
{
    constexpr int kWidth = 30;
    const int filled = int(double(kWidth) * st.passes / std::max(total, 1));
    std::string bar(size_t(filled), '#');
    bar.resize(kWidth, '.');
    std::fprintf(stderr, "\r[%s] %d/%d paths per pixel, %.1f s, noise %.3g ", bar.c_str(), st.passes, total,
                 seconds, st.noise);
    std::fflush(stderr);
}

int run(int argc, char **argv)
{
    Options opt;
    cli::Command command("phong-render", kUsage);
    command.help(printHelp)
        .version(PHONG_VERSION)
        .exclusive("--print-default-scene",
                   [&command](const std::vector<std::string> &args) {
                       if (args.size() != 1)
                           return command.usageError("--print-default-scene takes no other arguments");
                       std::cout << core::writeScene(core::defaultScene());
                       std::cout.flush();
                       return std::cout ? cli::kExitOk : cli::kExitBadInput;
                   })
        .option("-o,--output",
                [&](const std::string &v) -> std::optional<std::string> {
                    if (v.empty())
                        return "empty output path";
                    opt.outPath = v;
                    return std::nullopt;
                })
        .size(opt.width, opt.height)
        .option("--backend",
                [&](const std::string &v) -> std::optional<std::string> {
                    if (v != "gl" && v != "cpu")
                        return "bad --backend '" + v + "': expected gl or cpu";
                    opt.backend = v;
                    return std::nullopt;
                })
        .integer("--samples", opt.samples, 1, kMaxPaths)
        .option("--illumination",
                [&](const std::string &v) -> std::optional<std::string> {
                    if (v != "local" && v != "global")
                        return "bad --illumination '" + v + "': expected local or global";
                    opt.illumination = v;
                    return std::nullopt;
                })
        .integer("--bounces", opt.bounces, 0, core::kMaxBounces)
        .integer("--first-sample", opt.firstSample, 0, 1 << 30)
        .integer("--total-samples", opt.totalSamples, 1, 1 << 30)
        .positional(opt.scenePath);
    command.exclusive("--merge", [&command](const std::vector<std::string> &args) { return runMerge(command, args); });
    if (const std::optional<int> status = command.parse(argc, argv))
        return *status;
    if (opt.scenePath.empty())
        return command.usageError("no scene file given");
    if (opt.outPath.empty())
        return command.usageError("no output file given (-o OUT.png)");
    const std::string ext = core::lowerExtension(opt.outPath);
    const bool floatOut = ext == "exr" || ext == "pfm";
    if (ext != "png" && ext != "jpg" && ext != "jpeg" && !floatOut)
        return command.usageError(opt.outPath + ": unsupported output format '" + ext +
                                  "' (use .png, .jpg, .jpeg, .exr or .pfm)");

    core::Result<core::Scene> sceneResult = core::readSceneFile(opt.scenePath);
    if (!sceneResult)
        return command.inputError(sceneResult.error().message());
    core::Scene &scene = sceneResult.value();
    const std::string sceneDir = core::cliDirectoryOf(opt.scenePath);
    if (opt.illumination == "global")
        scene.illumination.model = core::IlluminationModel::Global;
    else if (opt.illumination == "local")
        scene.illumination.model = core::IlluminationModel::Local;
    if (opt.bounces >= 0)
        scene.illumination.bounces = opt.bounces;
    const bool global = scene.illumination.model == core::IlluminationModel::Global;
    if (!global && opt.samples > kMaxSamples)
        return command.usageError(
            core::cliBadRangeMessage("--samples", std::to_string(opt.samples), 1, kMaxSamples) + " (up to " +
            std::to_string(kMaxPaths) + " paths under --illumination global)");
    // CONTRACT §5: global illumination is the cpu backend's (its default for such a scene).
    if (global && opt.backend == "gl")
        return command.inputError(
            opt.scenePath +
            ": global illumination needs --backend cpu (the gl backend renders the local model)");
    if (floatOut && opt.backend == "gl")
        return command.usageError(opt.outPath + ": float output (.exr, .pfm) needs --backend cpu");
    if (!global && (opt.firstSample >= 0 || opt.totalSamples > 0))
        return command.usageError("--first-sample and --total-samples split a global render (--illumination global)");
    const int firstSample = std::max(opt.firstSample, 0);
    if (opt.totalSamples > 0 && opt.totalSamples < firstSample + opt.samples)
        return command.usageError("--total-samples " + std::to_string(opt.totalSamples) +
                                  " is less than --first-sample + --samples (" +
                                  std::to_string(firstSample + opt.samples) + ")");
    // The bounded memory of a global render (docs/performance.md): the output (4 bytes a
    // pixel for 8 bits, 12 for float RGB) and the encoded file, checked before the first path.
    if (global)
        if (const std::optional<std::string> why = memoryProblem(opt.width, opt.height, floatOut ? 24.0 : 8.0))
            return command.inputError(*why);

    // Backend choice (CONTRACT §3): gl where a context can be made, else cpu, said on stderr.
    GlBackend gl;
    bool useGl = false;
    std::string backendNote;
    if (opt.backend == "gl") {
        std::string why;
        if (!glUsable(gl, why)) {
            std::cerr << core::errorLine("phong-render: no OpenGL 3.3 context: " + why) << "\n";
            return cli::kExitNoContext;
        }
        useGl = true;
    } else if (opt.backend.empty() && global) {
        backendNote = "phong-render: using the cpu backend (global illumination is path traced on the cpu)";
    } else if (opt.backend.empty() && floatOut) {
        backendNote = "phong-render: using the cpu backend (float output is the cpu backend's)";
    } else if (opt.backend.empty()) {
        std::string why;
        useGl = glUsable(gl, why);
        // Said once the image is written, so that a failure is still the one line on stderr.
        backendNote = useGl ? "phong-render: using the gl backend (" + why + ")"
                            : "phong-render: using the cpu backend (no OpenGL 3.3 context: " + why + ")";
    }

    core::Image image;        // the GL backend's float image
    core::Rgba8Image image8;  // the CPU renderer's and the path tracer's: quantised row by row
    core::FloatImage linear;  // .exr, .pfm: the pixel means before clamping and encoding
    core::FloatImageInfo linearInfo;
    std::string summary;
    if (useGl) {
        std::string error;
        const int status =
            gl.render(&scene, sceneDir.c_str(), opt.width, opt.height, opt.samples, &image, &error);
        if (status == PhongGlNoContext) {
            std::cerr << core::errorLine("phong-render: no OpenGL 3.3 context: " + error) << "\n";
            return cli::kExitNoContext;
        }
        if (status != PhongGlOk)
            return command.inputError(error.empty() ? opt.scenePath + ": the GL backend failed" : error);
    } else {
        // File geometry: the meshes are read here, paths relative to the scene file's folder.
        core::MeshList meshes;
#ifdef PHONG_HAVE_MODEL_IMPORT
        // In a child process with a time limit: a model that hangs Assimp is stopped.
        core::SceneMeshFailure failed;
        core::Result<core::MeshList> loaded = core::loadSceneMeshes(scene, sceneDir, {}, &failed);
        if (!loaded)
            return command.inputError(opt.scenePath + ": objects[" + std::to_string(failed.object) +
                                      "].geometry.file: " + loaded.error().message());
        meshes = std::move(loaded).value();
        // CONTRACT §6: a model without texture coordinates has no maps applied; said once.
        for (size_t i = 0; i < scene.objects.size(); ++i) {
            const core::Material &m = scene.objects[i].material;
            const core::Mesh *mesh = core::meshAt(meshes, i);
            if (mesh && !mesh->hasUvs() && (!m.kdMap.empty() || !m.ksMap.empty())) {
                std::cerr << core::errorLine("phong-render: objects[" + std::to_string(i) +
                                             "]: the model has no texture coordinates, so its maps are not applied")
                          << "\n";
                break;
            }
        }
        // Meshes are traced through the Embree module: say so in one line if it cannot load.
        if (std::any_of(meshes.begin(), meshes.end(),
                        [](const core::MeshHandle &m) { return m && !m->positions.empty(); }))
            if (const std::optional<std::string> why = core::TriangleRays::unavailable())
                return command.inputError(opt.scenePath + ": " + *why);
#else
        for (size_t i = 0; i < scene.objects.size(); ++i)
            if (scene.objects[i].geometry.kind == core::GeometryKind::File)
                return command.inputError(opt.scenePath + ": objects[" + std::to_string(i) +
                                          "].geometry.file: model import not available");
#endif
        if (global) {
            core::PathTraceOptions po;
            po.width = opt.width;
            po.height = opt.height;
            po.samples = opt.samples;
            po.firstSample = firstSample;
            po.strata = opt.totalSamples > 0 ? opt.totalSamples : firstSample + opt.samples;
            po.meshes = &meshes;
            const bool tty = ::isatty(STDERR_FILENO) == 1;
            const auto start = std::chrono::steady_clock::now();
            auto elapsed = [&] {
                return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
            };
            // Bounded memory: each row's means go straight into the output (8-bit rows as
            // PathTracer::image() would give them, or float RGB), no per-pixel accumulation.
            const size_t w = size_t(opt.width);
            if (floatOut) {
                linear = core::FloatImage {opt.width, opt.height, 3, {}};
                linear.data.resize(w * size_t(opt.height) * 3);
            } else {
                image8 = core::Rgba8Image::uninitialized(opt.width, opt.height);
            }
            std::mutex progressMutex;
            int rowsDone = 0;
            const core::PathTraceStats st = core::renderPathTracedRows(
                scene, po, [&](int j, const double *mean, const float *) {
                    if (floatOut) {
                        for (size_t k = 0; k < 3 * w; ++k)
                            linear.data[size_t(j) * 3 * w + k] = float(mean[k]);
                    } else {
                        thread_local std::vector<float> row;
                        row.resize(4 * w);
                        for (size_t i = 0; i < w; ++i) {
                            for (size_t c = 0; c < 3; ++c)
                                row[4 * i + c] = float(core::encodeChannel(mean[3 * i + c], scene.encoding));
                            row[4 * i + 3] = 1.0f;  // the file is opaque (below)
                        }
                        core::quantizeRgba8(row.data(), image8.row(j), row.size());
                    }
                    if (tty) {
                        const std::lock_guard<std::mutex> lock(progressMutex);
                        ++rowsDone;
                        core::PathTraceStats p;
                        p.passes = int((long long)opt.samples * rowsDone / opt.height);
                        drawProgress(p, opt.samples, elapsed());
                    }
                });
            linearInfo.samples = opt.samples;
            linearInfo.firstSample = firstSample;
            linearInfo.strata = po.strata;
            linearInfo.scene = core::sceneFingerprint(scene, opt.width, opt.height);
            linearInfo.encoding = scene.encoding;
            const double seconds = elapsed();
            if (tty)
                std::fprintf(stderr, "\r\033[K");
            char noise[96];
            if (st.passes >= 2)
                std::snprintf(noise, sizeof noise, "noise %.3g (RMS standard error of the pixel means)",
                              st.noise);
            else
                std::snprintf(noise, sizeof noise,
                              "noise unknown (one path per pixel: no second replicate to compare)");
            char line[400];
            std::snprintf(
                line, sizeof line,
                "phong-render: global illumination, %d paths per pixel, %d bounces: %.3f s, %.3g paths/s, "
                "%s, %lld non-finite paths%s",
                st.passes, scene.illumination.bounces, seconds,
                seconds > 0.0 ? double(st.paths) / seconds : 0.0, noise, st.nonFinitePaths,
                st.nonFinitePaths > 0 ? " (a bug: please report the scene)" : "");
            summary = line;
        } else {
            core::CpuRenderOptions ro;
            ro.width = opt.width;
            ro.height = opt.height;
            ro.samples = opt.samples;
            ro.meshes = &meshes;
            if (floatOut) {
                ro.linear = true;
                linear = rgbOf(core::renderCpu(scene, ro));
                linearInfo.samples = opt.samples;
                linearInfo.strata = opt.samples;
                linearInfo.scene = core::sceneFingerprint(scene, opt.width, opt.height);
                linearInfo.encoding = scene.encoding;
            } else {
                // The file is opaque (below): alpha 255 as the rows are quantised.
                image8 = core::renderCpuRgba8(scene, ro, true);
            }
        }
    }
    core::Result<void> written;
    if (floatOut) {
        if (linear.width != opt.width || linear.height != opt.height)
            return command.inputError(opt.outPath + ": the renderer returned no image of the requested size");
        written = core::writeFloatImageFile(linear, opt.outPath, linearInfo);
    } else {
        const bool eightBit = !image8.empty();
        if ((eightBit ? image8.width : image.width) != opt.width ||
            (eightBit ? image8.height : image.height) != opt.height)
            return command.inputError(opt.outPath + ": the renderer returned no image of the requested size");
        // The file is opaque: CONTRACT §1 gives uncovered pixels the background colour, and a
        // viewer would show transparency instead if alpha (the coverage) were kept.
        for (size_t k = 3; k < image.rgba.size(); k += 4)
            image.rgba[k] = 1.0f;
        written = eightBit ? core::writeImageFile(std::move(image8), opt.outPath) : core::writeImageFile(image, opt.outPath);
    }
    if (!written)
        return command.inputError(written.error().message());
    if (!backendNote.empty())
        std::cerr << core::errorLine(backendNote) << "\n";
    if (!summary.empty())
        std::cerr << summary << "\n";
    return cli::kExitOk;
}

}  // namespace

int main(int argc, char **argv)
{
    // Ctrl-C or a kill during the write removes the temporary file (exit 130 / 143).
    core::removeTemporaryFilesOnSignals("phong-render");
    try {
        return run(argc, argv);
    } catch (const std::bad_alloc &) {
        std::cerr << "phong-render: out of memory\n";
    } catch (const std::exception &e) {
        std::cerr << core::errorLine(std::string("phong-render: ") + e.what()) << "\n";
    }
    return cli::kExitBadInput;
}
