// The phong_glbackend module that phong-render dlopen()s for `--backend gl`: a hidden
// QGuiApplication (xcb), a QOffscreenSurface and an OpenGL 3.3 core context, and the editor's
// GlRenderer::renderToImage — the same renderer and framebuffer path as the editor's export.
#include "app/glbackend/glbackend.h"

#include "core/io/scenemeshes.h"
#include "ui/gl/glrenderer.h"
#include "ui/gl/offscreencontext.h"
#include "ui/gl/qtenvironment.h"

#include <QGuiApplication>

#include <cstdlib>
#include <memory>

namespace {

// Qt's xcb platform aborts the process without a display, so check before creating the app.
bool ensureApplication(std::string *why)
{
    if (QGuiApplication::instance())
        return true;
    const QByteArray platform = qgetenv("QT_QPA_PLATFORM");
    if (platform.isEmpty()) {
        if (qEnvironmentVariableIsEmpty("DISPLAY")) {
            if (why)
                *why = "no display (DISPLAY is not set)";
            return false;
        }
        qputenv("QT_QPA_PLATFORM", "xcb");
    } else if (platform.startsWith("xcb") && qEnvironmentVariableIsEmpty("DISPLAY")) {
        if (why)
            *why = "no display (DISPLAY is not set)";
        return false;
    }
    ui::prepareQtEnvironment();
    QSurfaceFormat::setDefaultFormat(ui::glSurfaceFormat());
    // Created once and left alive for the process: QGuiApplication must outlive every Qt
    // object, and destroying it from a module's static destructor at exit is not safe.
    static int argc = 1;
    static char arg0[] = "phong-render";
    static char *argv[] = {arg0, nullptr};
    new QGuiApplication(argc, argv);
    return true;
}

// One context for one render, torn down in order: GL objects, context, surface.
struct GlSession
{
    ui::OffscreenContext context;
    ui::GlRenderer renderer;

    bool open(std::string *why)
    {
        if (const ui::Outcome<> created = context.create(); !created) {
            *why = created.error().toStdString();
            return false;
        }
        if (const ui::Outcome<> initialized = renderer.initialize(); !initialized) {
            *why = initialized.error().toStdString();
            context.doneCurrent();
            return false;
        }
        return true;
    }
    ~GlSession()
    {
        if (renderer.isInitialized() && context.makeCurrent()) {
            renderer.releaseResources();
            context.doneCurrent();
        }
    }
};

}  // namespace

extern "C" {

int phongGlAvailable(std::string *rendererName)
{
    std::string why;
    if (!ensureApplication(&why)) {
        if (rendererName)
            *rendererName = why;
        return 0;
    }
    GlSession session;
    if (!session.open(&why)) {
        if (rendererName)
            *rendererName = why;
        return 0;
    }
    if (rendererName)
        *rendererName = session.renderer.rendererName().toStdString();
    return 1;
}

int phongGlRender(const core::Scene *scene, const char *sceneDir, int width, int height, int samples,
                  core::Image *out, std::string *error)
{
    std::string why;
    if (!scene || !out)
        return PhongGlBadInput;
    if (!ensureApplication(&why)) {
        if (error)
            *error = why;
        return PhongGlNoContext;
    }
    auto meshes = core::loadSceneMeshes(*scene, sceneDir ? sceneDir : "");
    if (!meshes) {
        if (error)
            *error = meshes.error().message();
        return PhongGlBadInput;
    }
    GlSession session;
    if (!session.open(&why)) {
        if (error)
            *error = why;
        return PhongGlNoContext;
    }
    session.renderer.setObjectMeshes(std::move(meshes.value()));
    // One render of a fixed scene: its lights and materials are baked into the program (the
    // same image as the uniform program, bit for bit; cheaper per pixel).
    ui::RenderOptions options;
    options.bake = ui::RenderOptions::Bake::Now;
    *out = session.renderer.renderToImage(*scene, width, height, std::max(samples, 1), options);
    if (out->empty()) {
        if (error)
            *error = session.renderer.lastError().toStdString();
        return PhongGlBadInput;
    }
    return PhongGlOk;
}

}  // extern "C"
