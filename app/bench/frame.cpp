// `phong-bench frame`: times frames of a scene through ui::GlRenderer, the editor's one drawing
// path, so the figure is the editor's own frame cost. See frame.h for the command and
// docs/performance.md for how it is used against glmark2.
#include "app/bench/frame.h"

#include "app/bench/glbench.h"
#include "app/common/commandline.h"
#include "core/analysis/tradeoff.h"

#include "core/io/sceneio.h"
#include "core/io/scenemeshes.h"
#include "core/model/image.h"
#include "core/model/names.h"
#include "core/model/variantkey.h"
#include "ui/gl/glrenderer.h"

#include <QGuiApplication>
#include <QOpenGLFramebufferObject>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace {

constexpr int kExitRenderFailed = 1;
constexpr int kMaxFrames = 100000;
constexpr int kMaxLightsPerType = 64;

const char *const kFrameUsage =
    "usage: phong-bench frame SCENE [--size WxH] [--frames N] [--warmup N] [--uber] [--uber-lights N]"
    " [--turn DEG] [--target rgba8|rgba32f] [--term combined|ambient|diffuse|specular|visibility] [--no-cull]"
    " [--no-bake] [--no-winding] [--no-run-cull] [--drag-shadows] [--shadow-map N] [--scene-divisor D]"
    " [--overlays]";

struct FrameOptions
{
    std::string scenePath;
    int width = 800;
    int height = 600;
    int frames = 200;
    int warmup = 20;
    bool uber = false;
    std::optional<int> uberLights;  ///< default: the scene's largest per-type light count
    double turnDeg = 0.0;           ///< y-rotation swept over the timed frames
    bool floatTarget = false;       ///< RGBA32F like the image export, else RGBA8 like a window
    core::TermView termView = core::TermView::Combined;
    bool cull = true;          ///< ui::RenderOptions::cullHidden
    bool bake = true;          ///< ui::RenderOptions::Bake::Now (lights and materials as GLSL const)
    bool winding = true;       ///< ui::RenderOptions::sideByWinding
    bool runCull = true;       ///< ui::RenderOptions::skipFacingAway
    bool dragShadows = false;  ///< ui::RenderOptions::dragShadows
    int shadowMapSize = ui::RenderOptions {}.shadowMapSize;
    int sceneDivisor = 1;   ///< ui::RenderOptions::sceneDivisor
    bool overlays = false;  ///< ui::RenderOptions::overlays (the editor's gizmos)
};

void printFrameHelp()
{
    std::cout << kFrameUsage << "\n\n"
              << "Draws SCENE offscreen through the editor's GL renderer and prints one JSON line:\n"
              << "  {\"frames\":N,\"gpu_ms_median\":G,\"wall_ms_median\":W,\"variant\":\"NAME\","
                 "\"cpu_ms_median\":C}\n\n"
              << "  --size WxH       framebuffer size (default 800x600)\n"
              << "  --frames N       timed frames (default 200); medians over them are printed\n"
              << "  --warmup N       untimed frames first (default 20; the first compiles the program)\n"
              << "  --uber           draw with the uber shader core::uberKey(n, scene key): every feature\n"
              << "                   on, n lights of every type, instead of the scene's own variant\n"
              << "  --uber-lights N  n for --uber (default: the scene's largest count of one light type)\n"
              << "  --turn DEG       every object turns about its y axis, rotateDeg[1] + DEG*i/N on timed\n"
              << "                   frame i (default 0: the scene as saved on every frame)\n"
              << "  --target T       colour format: rgba8 (default, like a window or glmark2's FBO) or\n"
              << "                   rgba32f (like the editor's image export)\n"
              << "  --term T         the term view drawn (default combined); ambient draws the same\n"
              << "                   geometry with almost no per-pixel work: the floor of a frame\n"
              << "                   visibility draws V of the first light with shadows on as a grey\n"
              << "  --no-cull        draw every face in one pass (RenderOptions::cullHidden off), to\n"
              << "                   measure what exact back-face culling saves\n"
              << "  --no-bake        lights and materials as uniforms (RenderOptions::Bake::Off) instead\n"
              << "                   of baked into the program as GLSL const (the default, Bake::Now)\n"
              << "  --no-winding     the side the eye sees from the plane of each triangle for every mesh\n"
              << "                   (RenderOptions::sideByWinding off), not from gl_FrontFacing\n"
              << "  --no-run-cull    draw the runs of triangles that face the eye only the culled way\n"
              << "                   too (RenderOptions::skipFacingAway off): the GL culling drops them\n"
              << "  --drag-shadows   the editor's drag filter for soft shadows (RenderOptions::dragShadows)\n"
              << "  --shadow-map N   shadow maps N texels a side (default 1024; 16..8192): with --turn the\n"
              << "                   maps are redrawn every frame, as while a light or an object moves\n"
              << "  --scene-divisor D the scene drawn at 1/D of the width and height and stretched over\n"
              << "                   the frame, as the editor's view while it moves (RenderOptions::\n"
              << "                   sceneDivisor; default 1, the full size; 1..8)\n"
              << "  --overlays       the editor's gizmos drawn over the frame (RenderOptions::overlays):\n"
              << "                   light markers, and spots' cones hidden behind the objects, as in\n"
              << "                   the editor's view (with --scene-divisor, against the reduced depth)\n\n"
              << "gpu_ms is a GL_TIME_ELAPSED query around the frame's draw calls; wall_ms is the wall\n"
              << "clock from the start of the frame to the end of glFinish; cpu_ms is the CPU time of the\n"
              << "whole process over the same span (every thread: llvmpipe's rasteriser threads too),\n"
              << "which load from other processes inflates far less than wall_ms. Needs an OpenGL 3.3\n"
              << "core context: run under Xvfb without a display (xvfb-run -a phong-bench frame ...).\n"
              << "Exit status: 0 success, 1 a frame failed, 2 bad input or arguments, 3 no OpenGL context.\n";
}

std::optional<double> parseFinite(const std::string &s)
{
    if (s.empty())
        return std::nullopt;
    char *end = nullptr;
    const double v = std::strtod(s.c_str(), &end);
    if (end != s.c_str() + s.size() || !std::isfinite(v))
        return std::nullopt;
    return v;
}

/// The options of `phong-bench frame`, stored into `opt` as they are parsed.
void declareFrameOptions(cli::Command &command, FrameOptions &opt)
{
    command.help(printFrameHelp)
        .size(opt.width, opt.height)
        .integer("--frames", opt.frames, 1, kMaxFrames)
        .integer("--warmup", opt.warmup, 0, kMaxFrames)
        .option("--uber-lights",
                [&opt](const std::string &v) -> std::optional<std::string> {
                    const auto n = core::parseCliInteger(v, 1, kMaxLightsPerType, cli::kMaxDigits);
                    if (!n)
                        return core::cliBadRangeMessage("--uber-lights", v, 1, kMaxLightsPerType);
                    opt.uberLights = int(*n);
                    return std::nullopt;
                })
        .option("--turn",
                [&opt](const std::string &v) -> std::optional<std::string> {
                    const auto d = parseFinite(v);
                    if (!d || std::abs(*d) > 1e6)
                        return "bad --turn '" + v + "': expected a number of degrees";
                    opt.turnDeg = *d;
                    return std::nullopt;
                })
        .option("--target",
                [&opt](const std::string &v) -> std::optional<std::string> {
                    if (v == "rgba8")
                        opt.floatTarget = false;
                    else if (v == "rgba32f")
                        opt.floatTarget = true;
                    else
                        return "bad --target '" + v + "': expected rgba8 or rgba32f";
                    return std::nullopt;
                })
        .option("--term",
                [&opt](const std::string &v) -> std::optional<std::string> {
                    const std::optional<core::TermView> term = core::fromName<core::TermView>(v);
                    if (!term)
                        return "bad --term '" + v + "': expected " + core::expectedNames<core::TermView>(0);
                    opt.termView = *term;
                    return std::nullopt;
                })
        .flag("--no-cull", [&opt] { opt.cull = false; })
        .flag("--no-bake", [&opt] { opt.bake = false; })
        .flag("--no-winding", [&opt] { opt.winding = false; })
        .flag("--no-run-cull", [&opt] { opt.runCull = false; })
        .flag("--drag-shadows", [&opt] { opt.dragShadows = true; })
        .integer("--shadow-map", opt.shadowMapSize, 16, 8192)
        .integer("--scene-divisor", opt.sceneDivisor, 1, 8)
        .flag("--overlays", [&opt] { opt.overlays = true; })
        .flag("--uber", [&opt] { opt.uber = true; })
        .positional(opt.scenePath);
}

std::string jsonEscape(const std::string &s)
{
    std::string out;
    for (char c : s) {
        if (c == '"' || c == '\\')
            out += '\\';
        out += c;
    }
    return out;
}

std::string formatMs(double ms)
{
    if (!std::isfinite(ms))
        return "null";
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.4f", ms);
    return buf;
}

/// The n of uberKey(n): enough slots for the scene's most numerous light type, at least one.
int uberLightsFor(const core::VariantKey &key)
{
    return std::max(1, *std::max_element(key.lightCounts.begin(), key.lightCounts.end()));
}

}  // namespace

int runFrameBench(int argc, char **argv)
{
    FrameOptions opt;
    cli::Command command("phong-bench frame", kFrameUsage);
    declareFrameOptions(command, opt);
    if (const std::optional<int> status = command.parse(argc, argv, 2))
        return *status;
    if (opt.scenePath.empty())
        return command.usageError("no scene file given");

    auto sceneRead = core::readSceneFile(opt.scenePath);
    if (!sceneRead)
        return command.inputError(sceneRead.error().message());
    const core::Scene scene = std::move(sceneRead).value();
    const std::string sceneDir = std::filesystem::path(opt.scenePath).parent_path().string();
    auto meshes = core::loadSceneMeshes(scene, sceneDir);
    if (!meshes)
        return command.inputError(meshes.error().message());

    std::unique_ptr<QGuiApplication> app;
    std::string why;
    if (!bench::makeGlApplication(app, argc, argv, why)) {
        std::cerr << "phong-bench frame: " << why << "\n";
        return cli::kExitNoContext;
    }
    bench::OffscreenGl offscreen;
    if (!offscreen.create(why)) {
        std::cerr << "phong-bench frame: " << why << "\n";
        return cli::kExitNoContext;
    }
    ui::GlRenderer &renderer = offscreen.renderer();

    int status = cli::kExitOk;
    {
        // The frame target: RGBA8 (the format of a window and of glmark2's --off-screen FBO)
        // or RGBA32F (the editor's export), with a depth attachment, one sample.
        QOpenGLFramebufferObjectFormat format;
        // A reduced scene copies its depth, which needs the same packed format as a window's.
        format.setAttachment(opt.sceneDivisor > 1 ? QOpenGLFramebufferObject::CombinedDepthStencil
                                                  : QOpenGLFramebufferObject::Depth);
        format.setInternalTextureFormat(opt.floatTarget ? GL_RGBA32F : GL_RGBA8);
        QOpenGLFramebufferObject fbo(opt.width, opt.height, format);
        if (!fbo.isValid()) {
            std::cerr << "phong-bench frame: cannot make a " << opt.width << "x" << opt.height
                      << " framebuffer\n";
            status = kExitRenderFailed;
        }

        renderer.setObjectMeshes(std::move(meshes.value()));
        const core::VariantKey sceneKey = core::variantKeyFor(scene, opt.termView);
        ui::RenderOptions renderOptions;
        renderOptions.termView = opt.termView;
        renderOptions.cullHidden = opt.cull;
        renderOptions.sideByWinding = opt.winding;
        renderOptions.skipFacingAway = opt.runCull;
        renderOptions.dragShadows = opt.dragShadows;
        renderOptions.shadowMapSize = opt.shadowMapSize;
        renderOptions.sceneDivisor = opt.sceneDivisor;
        renderOptions.overlays = opt.overlays;
        renderOptions.bake = opt.bake ? ui::RenderOptions::Bake::Now : ui::RenderOptions::Bake::Off;
        if (opt.uber)
            renderOptions.forcedKey =
                core::uberKey(opt.uberLights.value_or(uberLightsFor(sceneKey)), sceneKey);
        const core::VariantKey usedKey = renderOptions.forcedKey.value_or(sceneKey);

        bench::GlFrameTimer timer(offscreen.gl());
        std::vector<double> gpuMs, wallMs, cpuMs, firstFrameMs;
        gpuMs.reserve(size_t(opt.frames));
        wallMs.reserve(size_t(opt.frames));
        core::Scene frameScene = scene;
        const int total = opt.warmup + opt.frames;
        for (int i = 0; status == cli::kExitOk && i < total; ++i) {
            const bool timed = i >= opt.warmup;
            if (opt.turnDeg != 0.0 && timed) {
                // The scene is edited outside the timed interval: only drawing is measured.
                const double angle = opt.turnDeg * double(i - opt.warmup) / double(opt.frames);
                for (size_t o = 0; o < scene.objects.size(); ++o)
                    frameScene.objects[o].transform.rotateDeg.y =
                        scene.objects[o].transform.rotateDeg.y + angle;
            }
            fbo.bind();
            bench::GlFrameTimer::Times t;
            const bool ok = timer.time(
                [&] { return renderer.render(frameScene, opt.width, opt.height, renderOptions); }, t);
            if (!ok) {
                std::cerr << "phong-bench frame: " << opt.scenePath
                          << ": cannot render: " << renderer.lastError().toStdString() << "\n";
                status = kExitRenderFailed;
                break;
            }
            if (i == 0)
                firstFrameMs.push_back(t.wallMs);
            if (timed) {
                gpuMs.push_back(t.gpuMs);
                wallMs.push_back(t.wallMs);
                cpuMs.push_back(t.cpuMs);
            }
        }
        fbo.release();

        if (status == cli::kExitOk) {
            std::cerr << "phong-bench frame: " << renderer.rendererName().toStdString() << ", " << opt.width
                      << "x" << opt.height << (opt.floatTarget ? " rgba32f" : " rgba8")
                      << ", first frame (compile) "
                      << formatMs(firstFrameMs.empty() ? std::nan("") : firstFrameMs.front()) << " ms\n";
            std::cout << "{\"frames\":" << opt.frames
                      << ",\"gpu_ms_median\":" << formatMs(core::median(gpuMs))
                      << ",\"wall_ms_median\":" << formatMs(core::median(wallMs)) << ",\"variant\":\""
                      << jsonEscape(usedKey.name())
                      << "\",\"cpu_ms_median\":" << formatMs(core::median(cpuMs)) << "}" << std::endl;
        }
    }
    return status;  // offscreen releases the renderer's GL objects, then the context
}
