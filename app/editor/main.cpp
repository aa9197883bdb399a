// phong-editor [SCENE.json] [--viewport widget|native]
// phong-editor SCENE.json --screenshot OUT.png [--size WxH] [--samples N]
//              [--illumination local|global] [--bounces B]
// The screenshot path opens the real window, then renders through the viewport's own export
// path (GlRenderer::renderToImage), so it gives the same image as `phong-render --backend gl`.
// A global scene (or --illumination global) is written as File → Export Image's "global
// illumination (path traced)" writes it (ui::renderGlobalImage, ui::writeGlobalImageFile):
// the same file, byte for byte, as phong-render gives for the scene, size and --samples paths.
#include "core/io/cliargs.h"
#include "core/io/errorline.h"
#include "core/io/sceneio.h"
#include "core/io/scenemeshes.h"
#include "core/model/image.h"
#include "ui/editing/document.h"
#include "ui/filecontroller.h"
#include "ui/gl/offscreencontext.h"
#include "ui/gl/qtenvironment.h"
#include "ui/mainwindow.h"
#include "ui/panels/exportdialog.h"
#include "ui/widgets/viewport.h"
#include "ui/windowlayout.h"

#include <QApplication>
#include <QCommandLineParser>
#include <QDeadlineTimer>
#include <QFileInfo>

#include <cstdio>
#include <cstdlib>
#include <optional>

namespace {

// The exit statuses and the size rule of every command (core/io/cliargs.h, app/README.md).
using core::kExitBadInput;
using core::kExitNoContext;
using core::kExitOk;

int fail(int status, const QString &line)
{
    // One safe line: file names and messages in `line` may hold anything (core::errorLine).
    std::fprintf(stderr, "%s\n",
                 core::errorLine(QStringLiteral("phong-editor: %1").arg(line).toStdString()).c_str());
    return status;
}

bool parseSize(const QString &text, int &w, int &h)
{
    const std::optional<core::CliSize> size = core::parseCliImageSize(text.toStdString());
    if (!size)
        return false;
    w = size->width;
    h = size->height;
    return true;
}

// Qt's xcb platform aborts the process when it cannot reach a display; say so instead.
bool displayAvailable()
{
    const QByteArray platform = qgetenv("QT_QPA_PLATFORM");
    if (!platform.isEmpty() && !platform.startsWith("xcb"))
        return true;  // the user chose another platform; let Qt try it
    return !qEnvironmentVariableIsEmpty("DISPLAY");
}

// Can this platform give an OpenGL 3.3 core context? (Qt's offscreen platform cannot.)
bool canMakeGlContext(QString &why)
{
    ui::OffscreenContext probe;
    if (const ui::Outcome<> created = probe.create(); !created) {
        why = created.error();
        return false;
    }
    probe.doneCurrent();
    return true;
}

}  // namespace

int main(int argc, char **argv)
{
    QCoreApplication::setApplicationName(QStringLiteral("phong-editor"));
    QCoreApplication::setApplicationVersion(QStringLiteral(PHONG_VERSION));

    QStringList args;
    for (int i = 0; i < argc; ++i)
        args << QString::fromLocal8Bit(argv[i]);
    // Parsed before any QApplication exists so --help, --version and bad input need no display.
    QCommandLineParser parser;
    parser.setApplicationDescription(
        QStringLiteral("Phong Editor: edit Phong materials and lights on a scene (CONTRACT v1).\n"
                       "With --screenshot, renders the viewport to OUT through the export path and exits."));
    const QCommandLineOption helpOption = parser.addHelpOption();
    const QCommandLineOption versionOption = parser.addVersionOption();
    const QCommandLineOption screenshotOption(
        QStringLiteral("screenshot"), QStringLiteral("Render the viewport to <OUT> (PNG, JPEG; EXR, PFM: the linear means) and exit."),
        QStringLiteral("OUT"));
    const QCommandLineOption sizeOption(QStringLiteral("size"),
                                        QStringLiteral("Screenshot size, default the viewport's size."),
                                        QStringLiteral("WxH"));
    const QCommandLineOption samplesOption(QStringLiteral("samples"),
                                           QStringLiteral("Multisampling samples per pixel (default 1)."),
                                           QStringLiteral("N"), QStringLiteral("1"));
    const QCommandLineOption viewportOption(
        QStringLiteral("viewport"),
        QStringLiteral(
            "The 3D view's surface: widget (a QOpenGLWidget) or native (a window of its own, which "
            "spares composing the whole window each frame on software OpenGL). Default: View → "
            "Native Viewport Window, else widget."),
        QStringLiteral("widget|native"));
    const QCommandLineOption illuminationOption(
        QStringLiteral("illumination"),
        QStringLiteral("With --screenshot: override the scene's illumination.model (CONTRACT 5); global is "
                       "path traced with --samples paths per pixel (at most 65536)."),
        QStringLiteral("local|global"));
    const QCommandLineOption bouncesOption(QStringLiteral("bounces"),
                                           QStringLiteral("With --screenshot: override illumination.bounces (0 to 64)."),
                                           QStringLiteral("B"));
    parser.addOptions({screenshotOption, sizeOption, samplesOption, viewportOption, illuminationOption, bouncesOption});
    parser.addPositionalArgument(QStringLiteral("SCENE.json"), QStringLiteral("Scene file to open."),
                                 QStringLiteral("[SCENE.json]"));

    if (!parser.parse(args))
        return fail(kExitBadInput, parser.errorText());
    if (parser.isSet(helpOption)) {
        // No QCoreApplication exists yet, so Qt cannot name the program in the usage line.
        std::fputs(qPrintable(parser.helpText().replace(QStringLiteral("<executable_name>"),
                                                        QStringLiteral("phong-editor"))),
                   stdout);
        return kExitOk;
    }
    if (parser.isSet(versionOption)) {
        std::printf("phong-editor %s\n", PHONG_VERSION);
        return kExitOk;
    }
    const QStringList positional = parser.positionalArguments();
    if (positional.size() > 1)
        return fail(kExitBadInput, QStringLiteral("more than one scene file given"));
    const bool screenshot = parser.isSet(screenshotOption);
    const QString outPath = parser.value(screenshotOption);
    if (screenshot && positional.isEmpty())
        return fail(kExitBadInput, QStringLiteral("--screenshot needs a scene file"));
    if (!screenshot && (parser.isSet(sizeOption) || parser.isSet(samplesOption) ||
                        parser.isSet(illuminationOption) || parser.isSet(bouncesOption)))
        return fail(kExitBadInput, QStringLiteral("--size, --samples, --illumination and --bounces go with --screenshot"));
    const QString illumination = parser.value(illuminationOption);
    if (parser.isSet(illuminationOption) && illumination != QLatin1String("local") &&
        illumination != QLatin1String("global"))
        return fail(kExitBadInput,
                    QStringLiteral("bad --illumination '%1': expected local or global").arg(illumination));
    int bounces = -1;
    if (parser.isSet(bouncesOption)) {
        bool ok = false;
        bounces = parser.value(bouncesOption).toInt(&ok);
        if (!ok || bounces < 0 || bounces > core::kMaxBounces)
            return fail(kExitBadInput, QStringLiteral("--bounces %1: expected a whole number 0..%2")
                                           .arg(parser.value(bouncesOption))
                                           .arg(core::kMaxBounces));
    }
    int width = 0, height = 0;
    if (parser.isSet(sizeOption) && !parseSize(parser.value(sizeOption), width, height))
        return fail(kExitBadInput, QString::fromStdString(
                                       core::cliBadImageSizeMessage(parser.value(sizeOption).toStdString())));
    std::optional<ui::ViewportHost> host;
    if (parser.isSet(viewportOption)) {
        host = ui::viewportHostFromName(parser.value(viewportOption));
        if (!host)
            return fail(
                kExitBadInput,
                QStringLiteral("--viewport %1: expected widget or native").arg(parser.value(viewportOption)));
    }
    bool samplesOk = false;
    const int samples = parser.value(samplesOption).toInt(&samplesOk);
    if (screenshot) {
        const QString ext = QFileInfo(outPath).suffix().toLower();
        if (ext != QLatin1String("png") && ext != QLatin1String("jpg") && ext != QLatin1String("jpeg") &&
            !ui::isFloatFormat(ext.toLatin1()))
            return fail(kExitBadInput,
                        QStringLiteral("%1: unsupported image format '%2' (use .png, .jpg, .jpeg, .exr or .pfm)")
                            .arg(outPath, ext));
    }

    // The scene is read before the window exists: bad input is exit 2 even without a display.
    core::Scene scene = core::defaultScene();
    core::MeshList meshes;
    QString scenePath;
    if (!positional.isEmpty()) {
        scenePath = positional.first();
        core::Result<core::OpenedScene> opened = core::openSceneFile(scenePath.toStdString());
        if (!opened)
            return fail(kExitBadInput, QString::fromStdString(opened.error().message()));
        scene = std::move(opened.value().scene);
        meshes = std::move(opened.value().meshes);
    }
    if (illumination == QLatin1String("global"))
        scene.illumination.model = core::IlluminationModel::Global;
    else if (illumination == QLatin1String("local"))
        scene.illumination.model = core::IlluminationModel::Local;
    if (bounces >= 0)
        scene.illumination.bounces = bounces;
    // CONTRACT §5: under the global model --samples counts paths per pixel, as for phong-render.
    const bool global = scene.illumination.model == core::IlluminationModel::Global;
    const int maxSamples = global ? ui::kMaxExportPaths : 64;
    if (!samplesOk || samples < 1 || samples > maxSamples)
        return fail(kExitBadInput, QStringLiteral("--samples %1: expected a whole number 1..%2")
                                       .arg(parser.value(samplesOption))
                                       .arg(maxSamples));

    if (!displayAvailable())
        return fail(kExitNoContext, QStringLiteral("no OpenGL 3.3 context: no display (DISPLAY is not set)"));
    QSurfaceFormat::setDefaultFormat(ui::glSurfaceFormat());
    ui::prepareQtEnvironment();
    QApplication app(argc, argv);
    QString why;
    if (!canMakeGlContext(why))
        return fail(kExitNoContext, QStringLiteral("no OpenGL 3.3 context: %1").arg(why));

    ui::MainWindow window(nullptr, host);
    window.document()->setScene(scene, scenePath, std::move(meshes));
    // Interactive: the window fits the screen (ui/windowlayout.h) or takes the saved layout.
    // --screenshot: resize(), unlike the first show's adjustSize(), does not cap the window at
    // 2/3 of the screen, so the viewport gets its 800x600 size hint, the size phong-render
    // uses by default.
    if (screenshot) {
        window.windowLayout()->setFitOnFirstShow(false);
        window.resize(window.sizeHint());
    }
    window.show();
    if (!screenshot) {
        window.fileController()->offerRecovery();  // after a crash: restore the unsaved scene?
        return app.exec();
    }

    // Wait (bounded) until the viewport has made its context, as a user would see the window.
    ui::Viewport *viewport = window.viewport();
    const QDeadlineTimer deadline(20000);
    while (!viewport->glInitializeAttempted() && !deadline.hasExpired())
        app.processEvents(QEventLoop::AllEvents, 50);
    if (!viewport->glReady())
        return fail(kExitNoContext,
                    QStringLiteral("no OpenGL 3.3 context: %1")
                        .arg(viewport->glError().isEmpty() ? QStringLiteral("the viewport did not initialize")
                                                           : viewport->glError()));
    if (width == 0) {
        const qreal dpr = viewport->devicePixelRatioF();
        width = int(viewport->width() * dpr);
        height = int(viewport->height() * dpr);
    }
    // .exr, .pfm: the linear means before clamping and encoding (CONTRACT §3), with the header
    // phong-render writes for the same render.
    const bool linear = ui::isFloatFormat(QFileInfo(outPath).suffix().toLower().toLatin1());
    ui::ImageWriteOptions floatFile;
    if (global) {
        // What File → Export Image writes with "global illumination (path traced)".
        static const core::MeshList none;
        const core::MeshSet held = window.document()->meshSet();
        core::Scene traced = window.document()->scene();
        traced.illumination.model = core::IlluminationModel::Global;
        core::Image image =
            ui::renderGlobalImage(traced, held ? *held : none, width, height, samples, 0.0, nullptr, {}, linear);
        floatFile.floatInfo = ui::floatInfoOf(traced, width, height, samples, samples);
        if (const ui::Outcome<> written = linear ? ui::writeImageFile(image, outPath, floatFile)
                                                 : ui::writeGlobalImageFile(std::move(image), outPath);
            !written)
            return fail(kExitBadInput, written.error());
        return kExitOk;
    }
    const ui::Outcome<core::Image> image = viewport->renderToImage(
        width, height, samples, {}, linear ? ui::GlRenderer::ImageValues::Linear : ui::GlRenderer::ImageValues::Encoded);
    if (!image)
        return fail(kExitBadInput, QStringLiteral("%1: cannot render: %2").arg(scenePath, image.error()));
    floatFile.floatInfo = ui::floatInfoOf(window.document()->scene(), width, height, samples, samples);
    if (const ui::Outcome<> written = linear ? ui::writeImageFile(image.value(), outPath, floatFile)
                                             : ui::MainWindow::writeImage(image.value(), outPath);
        !written)
        return fail(kExitBadInput, written.error());
    return kExitOk;
}
