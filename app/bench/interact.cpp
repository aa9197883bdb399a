// `phong-bench interact`: the editor's real frame, measured at the swap while a user drags.
// See interact.h for the command and docs/performance.md for the figures.
#include "app/bench/interact.h"

#include "app/common/commandline.h"
#include "core/analysis/tradeoff.h"
#include "core/io/scenemeshes.h"
#include "core/model/image.h"
#include "ui/editing/document.h"
#include "ui/editing/settings.h"
#include "ui/gl/offscreencontext.h"
#include "ui/gl/qtenvironment.h"
#include "ui/mainwindow.h"
#include "ui/panels/materialpanel.h"
#include "ui/widgets/numberslider.h"
#include "ui/widgets/viewport.h"
#include "ui/windowlayout.h"

#include <QApplication>
#include <QDeadlineTimer>
#include <QElapsedTimer>
#include <QScreen>
#include <QSlider>
#include <QStyle>
#include <QStyleOptionSlider>
#include <QTest>
#include <QTimer>
#include <QWindow>

#include <glm/glm.hpp>

#include <sys/resource.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <optional>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace {

constexpr int kExitNothingMeasured = 1;

const char *const kInteractUsage =
    "usage: phong-bench interact [SCENE|:default] [--size WxH] [--maximized] [--gesture alpha|orbit|both|light|undo|all]"
    " [--seconds S] [--warmup S] [--input-hz N] [--viewport widget|native] [--qt-native none|viewport|parent]"
    " [--reduced-while-moving on|off]";

/// Which of Qt's native-window arrangements the QOpenGLWidget viewport runs in (measured in
/// docs/performance.md, "The editor's real frame").
enum class QtNative { None, Viewport, Parent };

struct InteractOptions
{
    std::string scenePath = ":default";
    int width = 1920;
    int height = 1080;
    bool maximized = false;
    bool alpha = true;
    bool orbit = true;
    bool light = false;
    bool undo = false;
    double seconds = 4.0;
    double warmup = 1.0;
    int inputHz = 250;
    QtNative qtNative = QtNative::None;
    ui::ViewportHost host = ui::ViewportHost::Widget;
    std::optional<bool> reducedWhileMoving;  ///< default: the editor's (ui::defaultReducedWhileMoving)
};

void printInteractHelp()
{
    std::cout
        << kInteractUsage << "\n\n"
        << "Opens the editor's MainWindow on SCENE (default :default, the editor's default scene), drives\n"
        << "mouse drags through Qt's window-system input path (QTest on the QWindow) and times every frame\n"
        << "when its buffer swap returns. Prints one JSON line:\n"
        << "  {\"window\":\"WxH\",\"view\":\"WxH\",\"viewport\":\"widget\",\"alpha\":{...},\"orbit\":{...}}\n"
        << "each gesture with frames (swaps after the view drew a new input), interval_ms_median,\n"
        << "interval_ms_p95 (between the swaps of consecutive frames),\n"
        << "latency_ms_median, latency_ms_p95 (from each mouse move's delivery to the swap of the first\n"
        << "frame drawn after it), other_frames (the view drawn again with no new input: an expose, the\n"
        << "baked program arriving), other_swaps (swaps that composed only widgets, such as the status\n"
        << "text: the widget host's window composition), inputs (mouse moves), edits (document changes),\n"
        << "status_updates and status_fps (the status bar's refreshes and its fps at the end),\n"
        << "cpu_ms_per_frame (the process's CPU time, every thread, over the frames: with\n"
        << "LP_NUM_THREADS=0 a load-robust estimate of a quiet machine's interval), and what\n"
        << "the gesture changed: alpha_min/alpha_max (the selected object's shininess seen), orbit_deg\n"
        << "(the camera's turn, summed over the moves).\n\n"
        << "  --size WxH       window size (default 1920x1080), docks at their size hints\n"
        << "  --maximized      instead, open as the editor does (fitted to the screen, docks at their\n"
        << "                   default shares), then maximise to the screen's available area\n"
        << "  --gesture G      alpha (drag the Material panel's alpha slider), orbit (left drag in the\n"
        << "                   viewport), both (default, in that order), light (drag the first light\n"
        << "                   gizmo in view sideways: its shadow maps redrawn every frame), undo (a\n"
        << "                   light moved by the document, the view left to settle, then Ctrl+Z on the\n"
        << "                   window: \"undo\":{samples, latency_ms_median, latency_ms_p95} from the key\n"
        << "                   to the swap of the first frame after it) or all (the four in that order)\n"
        << "  --seconds S      measured length of each gesture (default 4)\n"
        << "  --warmup S       unmeasured drag first (default 1: the first frame of an alpha drag\n"
        << "                   builds the uniform program)\n"
        << "  --input-hz N     mouse moves per second (default 250; 1..1000); the pointer sweeps back\n"
        << "                   and forth at 1000 pixels per second\n"
        << "  --viewport V     widget (default: the QOpenGLWidget) or native (a QOpenGLWindow in a\n"
        << "                   window container), as phong-editor --viewport\n"
        << "  --qt-native M    none (default); viewport: Qt::WA_NativeWindow on the QOpenGLWidget;\n"
        << "                   parent: on its parent, the Viewport widget (measurements of Qt's\n"
        << "                   native-window options for the widget, docs/performance.md)\n"
        << "  --reduced-while-moving on|off\n"
        << "                   View -> Reduced Resolution While Moving (default: the editor's default,\n"
        << "                   on with a software rasteriser)\n\n"
        << "The settings are the bench's own (a fresh layout each run). Needs a display: run under\n"
        << "xvfb-run -a -s \"-screen 0 1920x1080x24\" without one.\n"
        << "Exit status: 0 success, 1 a gesture drew no frame or changed nothing, 2 bad input or\n"
        << "arguments, 3 no OpenGL 3.3 context.\n";
}

std::optional<double> parseSeconds(const std::string &s, double lo, double hi)
{
    if (s.empty())
        return std::nullopt;
    char *end = nullptr;
    const double v = std::strtod(s.c_str(), &end);
    if (end != s.c_str() + s.size() || !std::isfinite(v) || v < lo || v > hi)
        return std::nullopt;
    return v;
}

/// A duration option: seconds in [lo, 600], stored into `out`; `range` is how the message says it.
cli::ValueFn secondsOption(const char *name, double &out, double lo, const char *range)
{
    return [name, &out, lo, range](const std::string &v) -> std::optional<std::string> {
        const auto s = parseSeconds(v, lo, 600.0);
        if (!s)
            return std::string("bad ") + name + " '" + v + "': expected " + range;
        out = *s;
        return std::nullopt;
    };
}

/// The options of `phong-bench interact`, stored into `opt` as they are parsed.
void declareInteractOptions(cli::Command &command, InteractOptions &opt)
{
    command.help(printInteractHelp)
        .size(opt.width, opt.height)
        .flag("--maximized", [&opt] { opt.maximized = true; })
        .option("--gesture",
                [&opt](const std::string &v) -> std::optional<std::string> {
                    if (v != "alpha" && v != "orbit" && v != "both" && v != "light" && v != "undo" && v != "all")
                        return "bad --gesture '" + v + "': expected alpha, orbit, both, light, undo or all";
                    opt.alpha = v == "alpha" || v == "both" || v == "all";
                    opt.orbit = v == "orbit" || v == "both" || v == "all";
                    opt.light = v == "light" || v == "all";
                    opt.undo = v == "undo" || v == "all";
                    return std::nullopt;
                })
        .option("--seconds", secondsOption("--seconds", opt.seconds, 0.1, "0.1 to 600"))
        .option("--warmup", secondsOption("--warmup", opt.warmup, 0.0, "0 to 600"))
        .integer("--input-hz", opt.inputHz, 1, 1000)
        .option("--viewport",
                [&opt](const std::string &v) -> std::optional<std::string> {
                    const std::optional<ui::ViewportHost> host =
                        ui::viewportHostFromName(QString::fromStdString(v));
                    if (!host)
                        return "bad --viewport '" + v + "': expected widget or native";
                    opt.host = *host;
                    return std::nullopt;
                })
        .option("--qt-native",
                [&opt](const std::string &v) -> std::optional<std::string> {
                    if (v == "none")
                        opt.qtNative = QtNative::None;
                    else if (v == "viewport")
                        opt.qtNative = QtNative::Viewport;
                    else if (v == "parent")
                        opt.qtNative = QtNative::Parent;
                    else
                        return "bad --qt-native '" + v + "': expected none, viewport or parent";
                    return std::nullopt;
                })
        .option("--reduced-while-moving",
                [&opt](const std::string &v) -> std::optional<std::string> {
                    if (v != "on" && v != "off")
                        return "bad --reduced-while-moving '" + v + "': expected on or off";
                    opt.reducedWhileMoving = v == "on";
                    return std::nullopt;
                })
        .positional(opt.scenePath);
}

/// The nearest-rank 95th percentile.
double p95(std::vector<double> v)
{
    if (v.empty())
        return std::nan("");
    std::sort(v.begin(), v.end());
    const size_t rank = size_t(std::ceil(0.95 * double(v.size())));
    return v[std::clamp<size_t>(rank, 1, v.size()) - 1];
}

std::string number(double v, int decimals = 3)
{
    if (!std::isfinite(v))
        return "null";
    char buf[48];
    std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
    return buf;
}

/// Where a real pointer event for `widget` at its local `pos` arrives: the nearest window of
/// the widget or its ancestors (the top-level's, unless a widget on the way is native); for
/// the viewport, the window its surface has (Viewport::inputWindow).
QWindow *inputWindow(QWidget *widget, QPointF local, QPointF &inWindow)
{
    if (auto *view = qobject_cast<ui::Viewport *>(widget))
        return view->inputWindow(local, inWindow);
    QWidget *host = widget->internalWinId() ? widget : widget->nativeParentWidget();
    if (!host)
        host = widget->window();
    inWindow = host == widget ? local : QPointF(widget->mapTo(host, local.toPoint()));
    return host->windowHandle();
}

/// The pointer sweeps back and forth about its start at `speed` px/s, `amplitude` px each way.
double sweep(double seconds, double speed, double amplitude)
{
    const double u = std::fmod(seconds * speed / amplitude, 4.0);  // 0..4: up, down, down, up
    return amplitude * (u < 1.0 ? u : u < 3.0 ? 2.0 - u : u - 4.0);
}

/// User + system CPU time of the whole process so far (ms).
double processCpuMs()
{
    rusage u {};
    getrusage(RUSAGE_SELF, &u);
    const auto ms = [](const timeval &t) { return double(t.tv_sec) * 1e3 + double(t.tv_usec) / 1e3; };
    return ms(u.ru_utime) + ms(u.ru_stime);
}

struct GestureResult
{
    int frames = 0;       ///< swaps of frames the view drew with new input
    int otherFrames = 0;  ///< swaps of frames the view drew again with no new input
    int otherSwaps = 0;   ///< swaps that composed only widgets (the widget host)
    int inputs = 0;
    int edits = 0;
    int statusUpdates = 0;   ///< Viewport::statsChanged (the status bar's text)
    double cpuMs = 0.0;      ///< the process's CPU time (every thread, llvmpipe's too) while measured
    double statusFps = 0.0;  ///< the status bar's fps (Viewport::framesPerSecond) at the end
    std::vector<double> intervals;
    std::vector<double> latencies;
    double alphaMin = std::numeric_limits<double>::infinity();
    double alphaMax = -std::numeric_limits<double>::infinity();
    double orbitDeg = 0.0;
};

/// One drag: press at `start` (widget-local), moves along x at the input rate, release. Frames
/// and latencies count from `warmup` seconds after the press.
GestureResult drag(QWidget *widget, QPointF start, double amplitude, const InteractOptions &opt,
                   ui::Viewport *viewport, ui::Document *document)
{
    GestureResult r;
    QElapsedTimer clock;
    clock.start();
    const auto nowMs = [&clock] { return double(clock.nsecsElapsed()) / 1e6; };
    const double measureFromMs = opt.warmup * 1000.0;
    const double endMs = measureFromMs + opt.seconds * 1000.0;
    std::vector<double> pendingInputs;
    double lastSwap = -1.0;
    bool viewPainted = false;
    // A frame is a swap after the view drew. The widget host also swaps when Qt composes the
    // window for other widgets alone (the status text, the slider): those are counted apart.
    const QMetaObject::Connection painted =
        QObject::connect(viewport, &ui::Viewport::frameRendered, [&] { viewPainted = true; });
    const QMetaObject::Connection swapped = QObject::connect(viewport, &ui::Viewport::frameSwapped, [&] {
        const double t = nowMs();
        const bool viewFrame = std::exchange(viewPainted, false);
        if (t < measureFromMs)
            return;
        if (!viewFrame) {
            ++r.otherSwaps;
            return;
        }
        if (pendingInputs.empty()) {
            ++r.otherFrames;  // drawn again with nothing new: an expose, the baked program's swap
            return;
        }
        ++r.frames;
        if (lastSwap >= 0.0)
            r.intervals.push_back(t - lastSwap);
        lastSwap = t;
        for (double input : pendingInputs)
            r.latencies.push_back(t - input);
        pendingInputs.clear();
    });
    const QMetaObject::Connection stats = QObject::connect(viewport, &ui::Viewport::statsChanged, [&] {
        if (nowMs() >= measureFromMs)
            ++r.statusUpdates;
    });
    const core::Camera cameraBefore = document->scene().camera;
    glm::dvec3 lastOffset = cameraBefore.eye - cameraBefore.target;
    const auto selectedAlpha = [document]() -> double {
        const int o = document->selectedObject();
        const auto &objects = document->scene().objects;
        return o >= 0 && o < int(objects.size()) ? objects[size_t(o)].material.shininess : std::nan("");
    };
    const QMetaObject::Connection changed = QObject::connect(document, &ui::Document::changed, [&] {
        if (nowMs() < measureFromMs)
            return;
        ++r.edits;
        const double a = selectedAlpha();
        r.alphaMin = std::min(r.alphaMin, a);
        r.alphaMax = std::max(r.alphaMax, a);
        const core::Camera &c = document->scene().camera;
        const glm::dvec3 offset = c.eye - c.target;
        const double cosine = glm::dot(glm::normalize(offset), glm::normalize(lastOffset));
        r.orbitDeg += glm::degrees(std::acos(std::clamp(cosine, -1.0, 1.0)));
        lastOffset = offset;
    });

    QPointF at;
    QWindow *window = inputWindow(widget, start, at);
    const QPoint pressAt = at.toPoint();
    QTest::mousePress(window, Qt::LeftButton, Qt::NoModifier, pressAt);
    double cpuFrom = -1.0;
    QTimer ticks;
    ticks.setTimerType(Qt::PreciseTimer);
    ticks.setInterval(std::max(1, int(std::lround(1000.0 / opt.inputHz))));
    QPoint lastAt = pressAt;
    QEventLoop loop;
    QObject::connect(&ticks, &QTimer::timeout, [&] {
        const double t = nowMs();
        if (t >= measureFromMs && cpuFrom < 0.0)
            cpuFrom = processCpuMs();
        if (t >= endMs) {
            r.cpuMs = cpuFrom < 0.0 ? 0.0 : processCpuMs() - cpuFrom;
            loop.quit();
            return;
        }
        const QPoint to = pressAt + QPoint(int(std::lround(sweep(t / 1000.0, 1000.0, amplitude))), 0);
        if (to == lastAt)
            return;
        lastAt = to;
        if (t >= measureFromMs) {
            ++r.inputs;
            pendingInputs.push_back(t);
        }
        QTest::mouseMove(window, to);  // delivered before it returns (qt_handleMouseEvent)
    });
    ticks.start();
    loop.exec();
    ticks.stop();
    QTest::mouseRelease(window, Qt::LeftButton, Qt::NoModifier, lastAt);
    QObject::disconnect(swapped);
    QObject::disconnect(painted);
    QObject::disconnect(stats);
    r.statusFps = viewport->framesPerSecond();
    QObject::disconnect(changed);
    return r;
}

/// Lets the view settle after an edit: the baked program compiled and drawing (bounded; says
/// on stderr when the bound ran out). Waits without spinning (QTest::qWait sleeps between its
/// event loops), so the background compile has the cores.
void settle(ui::Viewport *viewport, int ms)
{
    QElapsedTimer waited;
    waited.start();
    while (!viewport->bakedAndSettled() && waited.elapsed() < ms)
        QTest::qWait(20);
    if (!viewport->bakedAndSettled())
        std::cerr << "phong-bench interact: the view had not settled after " << ms << " ms\n";
    QTest::qWait(200);
}

enum class Gesture { Alpha, Orbit, Light };

std::string gestureJson(const GestureResult &r, Gesture gesture)
{
    std::ostringstream s;
    s << "{\"frames\":" << r.frames << ",\"other_frames\":" << r.otherFrames
      << ",\"other_swaps\":" << r.otherSwaps
      << ",\"interval_ms_median\":" << number(core::median(r.intervals))
      << ",\"interval_ms_p95\":" << number(p95(r.intervals))
      << ",\"latency_ms_median\":" << number(core::median(r.latencies))
      << ",\"latency_ms_p95\":" << number(p95(r.latencies)) << ",\"inputs\":" << r.inputs
      << ",\"edits\":" << r.edits << ",\"status_updates\":" << r.statusUpdates
      << ",\"status_fps\":" << number(r.statusFps, 1)
      << ",\"cpu_ms_per_frame\":" << number(r.frames > 0 ? r.cpuMs / r.frames : std::nan(""));
    if (gesture == Gesture::Alpha)
        s << ",\"alpha_min\":" << number(r.alphaMin, 4) << ",\"alpha_max\":" << number(r.alphaMax, 4);
    else if (gesture == Gesture::Orbit)
        s << ",\"orbit_deg\":" << number(r.orbitDeg, 2);
    s << "}";
    return s.str();
}

QRect sliderHandle(QSlider *slider)
{
    QStyleOptionSlider o;
    o.initFrom(slider);
    o.orientation = slider->orientation();
    o.minimum = slider->minimum();
    o.maximum = slider->maximum();
    o.sliderPosition = slider->sliderPosition();
    o.sliderValue = slider->value();
    o.subControls = QStyle::SC_All;
    return slider->style()->subControlRect(QStyle::CC_Slider, &o, QStyle::SC_SliderHandle, slider);
}

/// Where the first light whose gizmo is in view is grabbed (a left press there drags it).
std::optional<QPointF> lightStart(ui::Viewport *viewport, const ui::Document &document)
{
    for (int i = 0; i < int(document.scene().lights.size()); ++i) {
        const std::optional<QPointF> p = viewport->gizmoPosition(i);
        if (p && viewport->rect().adjusted(20, 20, -20, -20).contains(p->toPoint()) && viewport->gizmoAt(*p) == i)
            return *p;
    }
    return std::nullopt;
}

/// Undo latency: `samples` times, a light moved through the document (one undo step), the
/// view left to settle, then Ctrl+Z through the window-system path; each sample is the time
/// from the key to the swap of the first frame the view drew after it.
std::string undoJson(QApplication &app, QWindow *window, ui::Viewport *viewport, ui::Document *document,
                     int samples)
{
    std::vector<double> latencies;
    QElapsedTimer clock;
    clock.start();
    double keyAt = -1.0;
    bool undone = false, painted = false;
    // Only the frames drawn after the undo changed the document count (the still view may be
    // drawing its passes when the key comes).
    const QMetaObject::Connection change =
        QObject::connect(document, &ui::Document::changed, [&] { undone = keyAt >= 0.0; });
    const QMetaObject::Connection paint =
        QObject::connect(viewport, &ui::Viewport::frameRendered, [&] { painted = undone; });
    const QMetaObject::Connection swap = QObject::connect(viewport, &ui::Viewport::frameSwapped, [&] {
        if (keyAt >= 0.0 && std::exchange(painted, false)) {
            latencies.push_back(double(clock.nsecsElapsed()) / 1e6 - keyAt);
            keyAt = -1.0;
        }
    });
    int light = -1;
    for (int i = 0; i < int(document->scene().lights.size()) && light < 0; ++i)
        if (document->scene().lights[size_t(i)].type != core::LightType::Ambient)
            light = i;
    double cpuMs = 0.0;
    for (int k = 0; k < samples && light >= 0; ++k) {
        core::Light moved = document->scene().lights[size_t(light)];
        moved.position += core::Vec3(k % 2 ? -0.3 : 0.3, 0.0, 0.0);
        document->setLight(light, moved, QStringLiteral("bench:%1").arg(k));
        settle(viewport, 3000);
        const double cpuFrom = processCpuMs();
        painted = undone = false;
        window->requestActivate();  // a window shortcut needs its window active (no window manager under Xvfb)
        QGuiApplication::processEvents();
        keyAt = double(clock.nsecsElapsed()) / 1e6;
        QTest::keyClick(window, Qt::Key_Z, Qt::ControlModifier);
        const QDeadlineTimer deadline(5000);
        while (keyAt >= 0.0 && !deadline.hasExpired())
            app.processEvents(QEventLoop::AllEvents, 5);
        cpuMs += processCpuMs() - cpuFrom;
        keyAt = -1.0;
    }
    QObject::disconnect(change);
    QObject::disconnect(paint);
    QObject::disconnect(swap);
    std::ostringstream s;
    s << "{\"samples\":" << latencies.size() << ",\"latency_ms_median\":" << number(core::median(latencies))
      << ",\"latency_ms_p95\":" << number(p95(latencies)) << ",\"cpu_ms_per_undo\":"
      << number(latencies.empty() ? std::nan("") : cpuMs / double(latencies.size())) << "}";
    return latencies.empty() ? std::string() : s.str();
}

/// A point of the viewport where a left press orbits: no light gizmo, no transform handle.
std::optional<QPointF> orbitStart(ui::Viewport *viewport)
{
    for (double fy : {0.5, 0.35, 0.65, 0.2, 0.8})
        for (double fx : {0.5, 0.4, 0.6, 0.3, 0.7}) {
            const QPointF p(viewport->width() * fx, viewport->height() * fy);
            if (viewport->gizmoAt(p) < 0 && viewport->transformHandleAt(p) < 0)
                return p;
        }
    return std::nullopt;
}

}  // namespace

int runInteractBench(int argc, char **argv)
{
    InteractOptions opt;
    cli::Command command("phong-bench interact", kInteractUsage);
    declareInteractOptions(command, opt);
    if (const std::optional<int> status = command.parse(argc, argv, 2))
        return *status;
    if (opt.qtNative != QtNative::None && opt.host == ui::ViewportHost::Native)
        return command.usageError("--qt-native goes with --viewport widget");

    core::Scene scene = core::defaultScene();
    core::MeshList meshes;
    QString scenePath;
    if (opt.scenePath != ":default") {
        core::Result<core::OpenedScene> opened = core::openSceneFile(opt.scenePath);
        if (!opened)
            return command.inputError(opened.error().message());
        scene = std::move(opened.value().scene);
        meshes = std::move(opened.value().meshes);
        scenePath = QString::fromStdString(opt.scenePath);
    }

    const QByteArray platform = qgetenv("QT_QPA_PLATFORM");
    if (platform.isEmpty())
        qputenv("QT_QPA_PLATFORM", "xcb");  // the offscreen/minimal platforms have no GL here
    if ((platform.isEmpty() || platform.startsWith("xcb")) && qEnvironmentVariableIsEmpty("DISPLAY")) {
        std::cerr << "phong-bench interact: no display (DISPLAY is not set; run under xvfb-run -a)\n";
        return cli::kExitNoContext;
    }
    QCoreApplication::setApplicationName(QStringLiteral("phong-bench"));
    QSurfaceFormat::setDefaultFormat(ui::glSurfaceFormat());
    ui::prepareQtEnvironment();
    QApplication app(argc, argv);
    // A store of the bench's own, emptied: the window opens in the default layout every run.
    ui::setEditorSettingsApplication(QStringLiteral("phong-bench interact"));
    ui::editorSettings()->clear();
    if (opt.reducedWhileMoving)
        ui::saveReducedWhileMoving(*opt.reducedWhileMoving);

    ui::MainWindow window(nullptr, opt.host);
    window.document()->setScene(scene, scenePath, std::move(meshes));
    ui::Viewport *viewport = window.viewport();
    if (opt.qtNative == QtNative::Viewport)
        viewport->surfaceWidget()->setAttribute(Qt::WA_NativeWindow);  // the QOpenGLWidget itself
    else if (opt.qtNative == QtNative::Parent)
        viewport->setAttribute(Qt::WA_NativeWindow);  // the Viewport, the QOpenGLWidget's parent
    window.windowLayout()->setFitOnFirstShow(false);
    window.resize(opt.width, opt.height);
    if (opt.maximized) {
        // Without a window manager (Xvfb) nothing maximises: give the window what one would.
        window.windowLayout()->applyDefaultGeometry();  // what a first show without a saved layout does
        QTest::qWait(300);                              // its dock sizes apply on the next layout pass
        if (QScreen *screen = QGuiApplication::primaryScreen())
            window.setGeometry(screen->availableGeometry());
        window.showMaximized();
    } else {
        window.show();
    }
    if (!QTest::qWaitForWindowExposed(&window, 20000)) {
        std::cerr << "phong-bench interact: the window was not shown\n";
        return cli::kExitNoContext;
    }
    const QDeadlineTimer glDeadline(20000);
    while (!viewport->glInitializeAttempted() && !glDeadline.hasExpired())
        app.processEvents(QEventLoop::AllEvents, 50);
    if (!viewport->glReady()) {
        std::cerr << "phong-bench interact: no OpenGL 3.3 context: "
                  << (viewport->glError().isEmpty() ? std::string("the viewport did not initialize")
                                                    : viewport->glError().toStdString())
                  << "\n";
        return cli::kExitNoContext;
    }
    settle(viewport, 20000);

    std::ostringstream out;
    out << "{\"window\":\"" << window.width() << "x" << window.height() << "\",\"view\":\""
        << viewport->width() << "x" << viewport->height() << "\",\"viewport\":\""
        << (opt.qtNative == QtNative::None       ? ui::viewportHostName(opt.host).toStdString()
            : opt.qtNative == QtNative::Viewport ? std::string("widget-native")
                                                 : std::string("widget-native-parent"))
        << "\",\"lights\":" << window.document()->scene().lights.size() << ",\"input_hz\":" << opt.inputHz
        << ",\"reduced_while_moving\":" << (viewport->reducedWhileMoving() ? "true" : "false");
    bool ok = true;
    if (opt.alpha) {
        ui::MaterialPanel *panel = window.findChild<ui::MaterialPanel *>();
        QSlider *slider = panel ? panel->alphaControl()->slider() : nullptr;
        if (!slider || !slider->isVisible()) {
            std::cerr << "phong-bench interact: the Material panel's alpha slider is not shown\n";
            return kExitNothingMeasured;
        }
        const QRect handle = sliderHandle(slider);
        // Stay on the groove: at most 100 px either way from the handle, and 6 px from its ends.
        const double room = std::min(handle.center().x(), slider->width() - 1 - handle.center().x()) - 6.0;
        const double amplitude = std::clamp(room, 4.0, 100.0);
        const GestureResult r = drag(slider, handle.center(), amplitude, opt, viewport, window.document());
        out << ",\"alpha\":" << gestureJson(r, Gesture::Alpha);
        ok = ok && r.frames > 0 && r.alphaMax > r.alphaMin;
        settle(viewport, 20000);
    }
    // A drag in the viewport from `start` (none: `missing` on stderr), `share` of its width each
    // way, written as `name`.
    const auto viewDrag = [&](std::optional<QPointF> start, const char *missing, double share, Gesture gesture,
                              const char *name) -> std::optional<GestureResult> {
        if (!start) {
            std::cerr << "phong-bench interact: " << missing << "\n";
            return std::nullopt;
        }
        const GestureResult r =
            drag(viewport, *start, std::max(8.0, share * viewport->width()), opt, viewport, window.document());
        out << ",\"" << name << "\":" << gestureJson(r, gesture);
        return r;
    };
    if (opt.orbit) {
        const std::optional<GestureResult> r = viewDrag(
            orbitStart(viewport), "no point of the viewport is free of gizmos to orbit from", 0.3, Gesture::Orbit, "orbit");
        if (!r)
            return kExitNothingMeasured;
        ok = ok && r->frames > 0 && r->orbitDeg > 0.0;
    }
    if (opt.light) {
        settle(viewport, 20000);
        const std::optional<GestureResult> r = viewDrag(lightStart(viewport, *window.document()),
                                                        "no light gizmo is in view to drag", 0.1, Gesture::Light, "light");
        if (!r)
            return kExitNothingMeasured;
        ok = ok && r->frames > 0 && r->edits > 0;
    }
    if (opt.undo) {
        settle(viewport, 20000);
        const std::string undo = undoJson(app, window.windowHandle(), viewport, window.document(), 10);
        if (undo.empty()) {
            std::cerr << "phong-bench interact: no undo was shown (no light to move, or no frame)\n";
            return kExitNothingMeasured;
        }
        out << ",\"undo\":" << undo;
    }
    out << "}";
    std::cout << out.str() << std::endl;
    if (!ok) {
        std::cerr << "phong-bench interact: a gesture drew no frame or changed nothing\n";
        return kExitNothingMeasured;
    }
    return cli::kExitOk;
}
