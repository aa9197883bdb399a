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
#include "core/io/imageio.h"
#include "core/io/sceneio.h"
#include "core/module/runtimemodule.h"
#if __has_include("core/io/modelimport.h")
#include "core/io/isolatedimport.h"
#include "core/io/modelimport.h"
#include "core/io/scenemeshes.h"
#include "core/model/image.h"
#define PHONG_HAVE_MODEL_IMPORT 1
#endif

#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

namespace {

constexpr int kMaxSamples = 256;
/// Paths per pixel under global illumination (CONTRACT §5): a path is far cheaper than a
/// local sample's worth of image, and noise falls not much faster than 1/√N (docs/global-illumination.md).
constexpr int kMaxPaths = 65536;

const char *const kUsage =
    "usage: phong-render SCENE.json -o OUT.png [--size WxH] [--backend gl|cpu] [--samples N]"
    " [--illumination local|global] [--bounces B] | --print-default-scene | --help | --version";

void printHelp()
{
    std::cout
        << "phong-render " PHONG_VERSION " - render a phong-scene v1 file to an image\n\n"
        << "  phong-render SCENE.json -o OUT.png [--size WxH] [--backend gl|cpu] [--samples N]\n"
        << "  phong-render --print-default-scene\n\n"
        << "  -o OUT            output image; the format follows the extension (.png, .jpg, .jpeg)\n"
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
        << "  --print-default-scene   print the editor's default scene as a v1 file\n"
        << "  --help, --version\n\n"
        << "Exit status: 0 success, 2 bad input or arguments, 3 no OpenGL context for --backend gl.\n";
}

std::string lowerExtension(const std::string &path)
{
    const size_t slash = path.find_last_of('/');
    const size_t dot = path.find_last_of('.');
    if (dot == std::string::npos || (slash != std::string::npos && dot < slash))
        return "";
    std::string ext = path.substr(dot + 1);
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return char(std::tolower(c)); });
    return ext;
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
};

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
        .positional(opt.scenePath);
    if (const std::optional<int> status = command.parse(argc, argv))
        return *status;
    if (opt.scenePath.empty())
        return command.usageError("no scene file given");
    if (opt.outPath.empty())
        return command.usageError("no output file given (-o OUT.png)");
    const std::string ext = lowerExtension(opt.outPath);
    if (ext != "png" && ext != "jpg" && ext != "jpeg")
        return command.usageError(opt.outPath + ": unsupported output format '" + ext +
                                  "' (use .png, .jpg or .jpeg)");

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
    } else if (opt.backend.empty()) {
        std::string why;
        useGl = glUsable(gl, why);
        // Said once the image is written, so that a failure is still the one line on stderr.
        backendNote = useGl ? "phong-render: using the gl backend (" + why + ")"
                            : "phong-render: using the cpu backend (no OpenGL 3.3 context: " + why + ")";
    }

    core::Image image;        // the GL backend's and the path tracer's float image
    core::Rgba8Image image8;  // the CPU renderer's: quantised row by row, no float image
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
            po.meshes = &meshes;
            const bool tty = ::isatty(STDERR_FILENO) == 1;
            const auto start = std::chrono::steady_clock::now();
            auto elapsed = [&] {
                return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
            };
            core::PathTraceStats st;
            image = core::renderPathTraced(scene, po, &st, nullptr, [&](const core::PathTraceStats &p) {
                if (tty)
                    drawProgress(p, opt.samples, elapsed());
            });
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
            // The file is opaque (below): alpha 255 as the rows are quantised.
            image8 = core::renderCpuRgba8(scene, ro, true);
        }
    }
    const bool eightBit = !image8.empty();
    if ((eightBit ? image8.width : image.width) != opt.width ||
        (eightBit ? image8.height : image.height) != opt.height)
        return command.inputError(opt.outPath + ": the renderer returned no image of the requested size");

    // The file is opaque: CONTRACT §1 gives uncovered pixels the background colour, and a
    // viewer would show transparency instead if alpha (the coverage) were kept.
    for (size_t k = 3; k < image.rgba.size(); k += 4)
        image.rgba[k] = 1.0f;
    const core::Result<void> written = eightBit ? core::writeImageFile(std::move(image8), opt.outPath)
                                                : core::writeImageFile(image, opt.outPath);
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
