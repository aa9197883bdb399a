#include "ui/gl/glrenderer.h"

#include "core/model/bakedconstants.h"
#include "core/model/phongshading.h"
#include "core/model/shadowcasters.h"

#include <QCoreApplication>
#include <QElapsedTimer>
#include <QFile>
#include <QOffscreenSurface>
#include <QOpenGLContext>
#include <QOpenGLFramebufferObject>
#include <QOpenGLShaderProgram>
#include <QOpenGLVersionFunctionsFactory>
#include <QThread>
#include <QTimer>

#include <glm/gtc/type_ptr.hpp>

#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <bit>
#include <array>
#include <cmath>
#include <condition_variable>
#include <cstddef>
#include <cstdio>
#include <cstring>
#include <deque>
#include <limits>
#include <mutex>
#include <set>
#include <tuple>
#include <utility>

namespace ui {

namespace {

/// The normal matrix divided by its largest |entry| (in double, before rounding to float): the
/// fragment stage only wants n's direction, and at a largest entry of 1 a unit normal keeps a
/// length in [1/ratio of the scale's components, √3], so its square neither overflows nor
/// underflows float (docs/numerics.md, "Plain normalize of l, v and n"). A matrix with no finite
/// positive largest entry (a zero scale) is passed on as it is.
glm::dmat3 directionNormalMatrix(const glm::dmat4 &model)
{
    const glm::dmat3 nm = core::normalMatrix(model);
    double big = 0.0;
    for (int c = 0; c < 3; ++c)
        for (int r = 0; r < 3; ++r)
            big = std::max(big, std::abs(nm[c][r]));
    return big > 0.0 && std::isfinite(big) ? nm * (1.0 / big) : nm;
}

/// κ of shadows.glsl's shadowSubLight: an accumulated pass of N filters over the penumbra of
/// a part of size κ/√N of its light (a part of area 1/N has κ = 1; wider smooths the mean of
/// the passes further, docs/shadows.md has the figures).
constexpr double kShadowSubLightScale = 1.5;

QByteArray readResource(const QString &path)
{
    QFile f(path);
    if (!f.open(QIODevice::ReadOnly))
        return {};
    return f.readAll();
}

std::string builtinMeshKey(const core::Geometry &g)
{
    switch (g.kind) {
    case core::GeometryKind::Sphere:
        return "sphere:" + std::to_string(std::max(g.segments, 3));
    case core::GeometryKind::Plane:
        return "plane";
    case core::GeometryKind::Cube:
        return "cube";
    case core::GeometryKind::File:
        break;
    }
    return {};
}

glm::vec3 encodedBackground(const core::Scene &scene)
{
    return glm::vec3(float(core::encodeChannel(scene.background.r, scene.encoding)),
                     float(core::encodeChannel(scene.background.g, scene.encoding)),
                     float(core::encodeChannel(scene.background.b, scene.encoding)));
}

constexpr GLenum kFloatFormat = GL_RGBA32F;

/// Compiles and links a program in the current context (any thread): the program, or the
/// compiler's or linker's log.
Outcome<GLuint> buildProgram(QOpenGLFunctions_3_3_Core *gl, const QByteArray &vertex,
                             const QByteArray &fragment)
{
    QString log;
    const auto shader = [&](GLenum stage, const QByteArray &source, const char *what) -> GLuint {
        const GLuint id = gl->glCreateShader(stage);
        const char *text = source.constData();
        const GLint length = GLint(source.size());
        gl->glShaderSource(id, 1, &text, &length);
        gl->glCompileShader(id);
        GLint ok = GL_FALSE;
        gl->glGetShaderiv(id, GL_COMPILE_STATUS, &ok);
        if (ok != GL_TRUE) {
            GLint size = 0;
            gl->glGetShaderiv(id, GL_INFO_LOG_LENGTH, &size);
            QByteArray infoLog(std::max(size, 1), '\0');
            gl->glGetShaderInfoLog(id, size, nullptr, infoLog.data());
            log += QStringLiteral("%1 shader: %2")
                       .arg(QLatin1String(what), QString::fromUtf8(infoLog.constData()));
            gl->glDeleteShader(id);
            return 0;
        }
        return id;
    };
    const GLuint vs = shader(GL_VERTEX_SHADER, vertex, "vertex");
    const GLuint fs = vs ? shader(GL_FRAGMENT_SHADER, fragment, "fragment") : 0;
    if (!vs || !fs) {
        if (vs)
            gl->glDeleteShader(vs);
        return Failure {log};
    }
    const GLuint program = gl->glCreateProgram();
    gl->glAttachShader(program, vs);
    gl->glAttachShader(program, fs);
    gl->glLinkProgram(program);
    gl->glDetachShader(program, vs);
    gl->glDetachShader(program, fs);
    gl->glDeleteShader(vs);
    gl->glDeleteShader(fs);
    GLint ok = GL_FALSE;
    gl->glGetProgramiv(program, GL_LINK_STATUS, &ok);
    if (ok != GL_TRUE) {
        GLint size = 0;
        gl->glGetProgramiv(program, GL_INFO_LOG_LENGTH, &size);
        QByteArray text(std::max(size, 1), '\0');
        gl->glGetProgramInfoLog(program, size, nullptr, text.data());
        log += QStringLiteral("link: %1").arg(QString::fromUtf8(text.constData()));
        gl->glDeleteProgram(program);
        return Failure {log};
    }
    // GLSL 3.30 has no layout(binding): the light block is bound here, once per program.
    const GLuint block = gl->glGetUniformBlockIndex(program, "LightBlock");
    if (block != GL_INVALID_INDEX)
        gl->glUniformBlockBinding(program, block, 0);
    return program;
}

}  // namespace

/// Bake::Background's worker: one thread with an OpenGL context shared with the renderer's,
/// compiling and linking the requested programs in order. Program objects are shared between
/// the two contexts; the worker calls glFinish before it hands a program over, so the GUI
/// thread sees it complete. The GUI thread takes the results in GlRenderer::render.
class GlRenderer::BackgroundCompiler
{
public:
    /// `entry` describes the program (ProgramEntry::describing): what the GUI thread must
    /// send it (shadow uniforms, the accumulation weight…); the built program inherits it.
    struct Job
    {
        std::string name;
        QByteArray vertex, fragment;
        ProgramEntry entry;
    };
    struct Result
    {
        std::string name;
        GLuint id = 0;
        QString log;
        double ms = 0.0;
        ProgramEntry entry;
    };

    Outcome<> start(QOpenGLContext *share, std::function<void()> ready)
    {
        m_ready = std::move(ready);
        m_surface.setFormat(share->format());
        m_surface.create();
        m_context = std::make_unique<QOpenGLContext>();
        m_context->setFormat(share->format());
        m_context->setShareContext(share);
        if (!m_surface.isValid() || !m_context->create() || m_context->shareContext() != share) {
            m_context.reset();
            return Failure {QStringLiteral("cannot create an OpenGL context shared with the viewport's")};
        }
        QThread *gui = QThread::currentThread();
        m_thread.reset(QThread::create([this, gui] { run(gui); }));
        m_context->moveToThread(m_thread.get());
        m_thread->start(QThread::LowPriority);
        return {};
    }

    ~BackgroundCompiler()
    {
        if (!m_thread)
            return;
        {
            std::lock_guard<std::mutex> lock(m_mutex);
            m_stop = true;
        }
        m_wake.notify_all();
        m_thread->wait();
    }

    void request(Job job)
    {
        {
            std::lock_guard<std::mutex> lock(m_mutex);
            if (!m_pending.insert(job.name).second)
                return;
            m_jobs.push_back(std::move(job));
        }
        m_wake.notify_one();
    }
    bool pending(const std::string &name) const
    {
        std::lock_guard<std::mutex> lock(m_mutex);
        return m_pending.count(name) > 0;
    }
    int pendingCount() const
    {
        std::lock_guard<std::mutex> lock(m_mutex);
        return int(m_pending.size());
    }
    /// The finished builds; their names stop being pending.
    std::vector<Result> take()
    {
        std::lock_guard<std::mutex> lock(m_mutex);
        std::vector<Result> out = std::move(m_done);
        m_done.clear();
        for (const Result &r : out)
            m_pending.erase(r.name);
        return out;
    }

private:
    void run(QThread *gui)
    {
        QOpenGLFunctions_3_3_Core *gl = nullptr;
        if (m_context->makeCurrent(&m_surface))
            gl = QOpenGLVersionFunctionsFactory::get<QOpenGLFunctions_3_3_Core>(m_context.get());
        if (gl && !gl->initializeOpenGLFunctions())
            gl = nullptr;
        for (;;) {
            Job job;
            {
                std::unique_lock<std::mutex> lock(m_mutex);
                m_wake.wait(lock, [this] { return m_stop || !m_jobs.empty(); });
                if (m_stop)
                    break;
                job = std::move(m_jobs.front());
                m_jobs.pop_front();
            }
            Result r;
            r.name = job.name;
            r.entry = std::move(job.entry);
            QElapsedTimer timer;
            timer.start();
            if (gl) {
                const Outcome<GLuint> built = buildProgram(gl, job.vertex, job.fragment);
                r.id = built ? built.value() : 0;
                r.log = built.error();
                gl->glFinish();
            } else {
                r.log = QStringLiteral("the background OpenGL context cannot be made current");
            }
            r.ms = double(timer.nsecsElapsed()) / 1e6;
            {
                std::lock_guard<std::mutex> lock(m_mutex);
                m_done.push_back(std::move(r));
            }
            if (m_ready)
                QMetaObject::invokeMethod(&m_receiver, m_ready, Qt::QueuedConnection);
        }
        // Programs nobody took are deleted here, where a context is current.
        {
            std::lock_guard<std::mutex> lock(m_mutex);
            if (gl)
                for (const Result &r : m_done)
                    if (r.id)
                        gl->glDeleteProgram(r.id);
            m_done.clear();
        }
        m_context->doneCurrent();
        m_context->moveToThread(gui);
    }

    QOffscreenSurface m_surface;  // destroyed after the context
    std::unique_ptr<QOpenGLContext> m_context;
    std::unique_ptr<QThread> m_thread;
    QObject m_receiver;  // lives on the GUI thread: m_ready runs there
    std::function<void()> m_ready;
    mutable std::mutex m_mutex;
    std::condition_variable m_wake;
    std::deque<Job> m_jobs;
    std::set<std::string> m_pending;
    std::vector<Result> m_done;
    bool m_stop = false;
};

GlRenderer::GlRenderer() = default;
GlRenderer::~GlRenderer() = default;

Outcome<> GlRenderer::setBackgroundCompile(std::function<void()> ready)
{
    m_compiler.reset();
    QOpenGLContext *ctx = QOpenGLContext::currentContext();
    if (!m_initialized || !ctx)
        return Failure {QStringLiteral("renderer not initialized")};
    auto compiler = std::make_unique<BackgroundCompiler>();
    if (Outcome<> started = compiler->start(ctx, std::move(ready)); !started)
        return started;
    m_compiler = std::move(compiler);
    return {};
}

int GlRenderer::pendingBackgroundCompiles() const
{
    return m_compiler ? m_compiler->pendingCount() : 0;
}

void GlRenderer::adoptBackgroundBuilds()
{
    if (!m_compiler)
        return;
    for (BackgroundCompiler::Result &r : m_compiler->take()) {
        ++m_counters.programBuilds;
        m_lastCompileMs = r.ms;
        m_lastCompileKey = QString::fromStdString(r.name.substr(0, r.name.find('\n')));
        if (!r.id)
            m_lastError = QStringLiteral("shader variant %1: %2").arg(m_lastCompileKey, r.log);
        ProgramEntry &entry = m_programs[r.name];
        if (entry.id)
            m_gl->glDeleteProgram(entry.id);
        entry = std::move(r.entry);
        entry.id = r.id;
        entry.lastUse = m_frameCounter;
    }
    evictBakedPrograms();
}

void GlRenderer::evictBakedPrograms()
{
    std::vector<std::pair<long long, std::string>> baked;
    for (const auto &[name, entry] : m_programs)
        if (name.find('\n') != std::string::npos)
            baked.emplace_back(entry.lastUse, name);
    if (int(baked.size()) <= kMaxBakedPrograms)
        return;
    std::sort(baked.begin(), baked.end());
    for (size_t i = 0; i + size_t(kMaxBakedPrograms) < baked.size(); ++i) {
        auto it = m_programs.find(baked[i].second);
        if (it->second.id)
            m_gl->glDeleteProgram(it->second.id);
        m_programs.erase(it);
    }
}

Outcome<> GlRenderer::initialize()
{
    QOpenGLContext *ctx = QOpenGLContext::currentContext();
    const auto fail = [&](const QString &why) {
        m_lastError = why;
        return Failure {why};
    };
    if (!ctx)
        return fail(QStringLiteral("no current OpenGL context"));
    const QSurfaceFormat f = ctx->format();
    if (ctx->isOpenGLES() || f.version() < qMakePair(3, 3))
        return fail(QStringLiteral("OpenGL 3.3 core needed, the context has %1.%2")
                        .arg(f.majorVersion())
                        .arg(f.minorVersion()));
    m_gl = QOpenGLVersionFunctionsFactory::get<QOpenGLFunctions_3_3_Core>(ctx);
    if (!m_gl || !m_gl->initializeOpenGLFunctions())
        return fail(QStringLiteral("the context does not provide the OpenGL 3.3 core functions"));
    m_rendererName = QString::fromLatin1(reinterpret_cast<const char *>(m_gl->glGetString(GL_RENDERER)));
    m_initialized = true;
    return {};
}

namespace {
bool sameMesh(const core::Mesh &a, const core::Mesh &b)
{
    return a.positions == b.positions && a.normals == b.normals && a.indices == b.indices;
}
}  // namespace

const core::MeshList &GlRenderer::objectMeshes() const
{
    static const core::MeshList none;
    return m_meshSet ? *m_meshSet : none;
}

void GlRenderer::setObjectMeshes(std::vector<core::Mesh> meshes)
{
    // Not shared yet: a mesh equal to the one held for its index keeps that handle.
    core::MeshList next = core::shareMeshes(std::move(meshes));
    const core::MeshList &held = objectMeshes();
    for (size_t i = 0; i < next.size() && i < held.size(); ++i)
        if (next[i] && held[i] && sameMesh(*next[i], *held[i]))
            next[i] = held[i];
    setObjectMeshes(std::move(next));
}

void GlRenderer::setObjectMeshes(core::MeshList meshes)
{
    setObjectMeshes(std::make_shared<const core::MeshList>(std::move(meshes)));
}

void GlRenderer::setObjectMeshes(core::MeshSet meshes)
{
    // The set already held (the viewport hands it over after every replacement, an edit of a
    // material keeps it): nothing to compare, nothing to upload.
    if (meshes == m_meshSet)
        return;
    // A new set: an object whose mesh is not the one drawn for its index before makes the
    // shadow maps stale; an uploaded mesh that the new set does not hold is freed on the next
    // draw; a mesh it holds keeps its buffers wherever it moved in the list.
    static const core::MeshList none;
    const core::MeshList &next = meshes ? *meshes : none;
    const core::MeshList &held = objectMeshes();
    const size_t n = std::max(next.size(), held.size());
    for (size_t i = 0; i < n; ++i)
        if (core::meshAt(next, i) != core::meshAt(held, i)) {
            ++m_meshGeneration;  // the shadow maps drawn with the old mesh are stale
            break;
        }
    for (const auto &uploaded : m_fileMeshes) {
        const core::Mesh *mesh = uploaded.first;
        if (std::none_of(next.begin(), next.end(),
                         [mesh](const core::MeshHandle &h) { return h.get() == mesh; }))
            m_staleFileMeshes.push_back(mesh);
    }
    m_meshSet = std::move(meshes);
}

bool GlRenderer::isUberKey(const core::VariantKey &key)
{
    const int n = key.lightCounts[0];
    return key.attenuation && key.spotCone && key.spotExponent && key.specular && key.steepPower &&
           key.extremeGeometry && n >= 1 &&
           std::all_of(key.lightCounts.begin(), key.lightCounts.end(), [n](int c) { return c == n; });
}

void GlRenderer::setUniform(ProgramEntry &entry, const char *name, UniformKind kind, const void *data,
                            int count)
{
    auto loc = entry.locations.find(name);
    if (loc == entry.locations.end())
        loc = entry.locations.emplace(name, m_gl->glGetUniformLocation(entry.id, name)).first;
    const GLint location = loc->second;
    if (location < 0 || count <= 0)
        return;
    size_t bytes = 0;
    switch (kind) {
    case UniformKind::Float:
        bytes = sizeof(GLfloat);
        break;
    case UniformKind::Vec2:
        bytes = 2 * sizeof(GLfloat);
        break;
    case UniformKind::Vec3:
        bytes = 3 * sizeof(GLfloat);
        break;
    case UniformKind::Vec4:
        bytes = 4 * sizeof(GLfloat);
        break;
    case UniformKind::Mat3:
        bytes = 9 * sizeof(GLfloat);
        break;
    case UniformKind::Mat4:
        bytes = 16 * sizeof(GLfloat);
        break;
    case UniformKind::Int:
        bytes = sizeof(GLint);
        break;
    }
    bytes *= size_t(count);
    std::vector<unsigned char> &held = entry.values[location];
    if (held.size() == bytes && std::memcmp(held.data(), data, bytes) == 0)
        return;  // the program holds this value already: no idle uniform update
    held.assign(static_cast<const unsigned char *>(data), static_cast<const unsigned char *>(data) + bytes);
    const auto *f = static_cast<const GLfloat *>(data);
    switch (kind) {
    case UniformKind::Float:
        m_gl->glUniform1fv(location, count, f);
        break;
    case UniformKind::Vec2:
        m_gl->glUniform2fv(location, count, f);
        break;
    case UniformKind::Vec3:
        m_gl->glUniform3fv(location, count, f);
        break;
    case UniformKind::Vec4:
        m_gl->glUniform4fv(location, count, f);
        break;
    case UniformKind::Mat3:
        m_gl->glUniformMatrix3fv(location, count, GL_FALSE, f);
        break;
    case UniformKind::Mat4:
        m_gl->glUniformMatrix4fv(location, count, GL_FALSE, f);
        break;
    case UniformKind::Int:
        m_gl->glUniform1iv(location, count, static_cast<const GLint *>(data));
        break;
    }
    ++m_counters.uniformUpdates;
}

QByteArray GlRenderer::shaderSource(const core::VariantKey &key, bool fragmentStage, bool uber,
                                    const std::string &baked, bool accumulate, bool selfOnly)
{
    QByteArray src = "#version 330 core\n";
    src += QByteArray::fromStdString(core::glslDefines(key));
    if (uber)
        src += "#define UBER 1\n";
    src += QByteArray::fromStdString(baked);
    if (accumulate)
        src += "#define ACCUMULATE 1\n";
    if (selfOnly && key.softShadows)
        src += "#define SHADOW_SELF_ONLY 1\n";
    if (key.shadows)
        src += "#define MAX_SHADOW_LAYERS " + QByteArray::number(kMaxShadowLayers) + "\n";
    // The unrolled light list of a specialised variant: each light's type function with its
    // constant index in the type-grouped array (core::gpuLights' order), e.g.
    // "AMBIENT_LIGHT(0) POINT_LIGHT(1) POINT_LIGHT(2)". UBER loops instead: empty.
    src += "#define FOR_EACH_LIGHT";
    if (!uber) {
        int index = 0;
        for (const core::LightTypeInfo &info : core::lightTypes())
            for (int i = 0; i < key.lights(info.type); ++i)
                src += ' ' + QByteArray::fromStdString(std::string(info.glsl)) + "_LIGHT(" +
                       QByteArray::number(index++) + ')';
    }
    src += '\n';
    src += "#line 1 1\n";  // errors in the shared file report source string 1
    src += readResource(QStringLiteral(":/shaders/phongshading.glsl"));
    src += "\n#line 1 3\n";  // shadows.glsl: empty without HAS_SHADOWS
    src += readResource(QStringLiteral(":/shaders/shadows.glsl"));
    src += "\n#line 1 2\n";
    src += readResource(fragmentStage ? QStringLiteral(":/shaders/phong.frag")
                                      : QStringLiteral(":/shaders/phong.vert"));
    return src;
}

GlRenderer::ProgramEntry *GlRenderer::cachedProgram(const std::string &name)
{
    auto it = m_programs.find(name);
    return it == m_programs.end() ? nullptr : &it->second;
}

GlRenderer::ProgramEntry GlRenderer::ProgramEntry::describing(const core::VariantKey &key, bool uber,
                                                              const std::string &baked, bool accumulate)
{
    ProgramEntry entry;
    entry.uber = uber;
    entry.baked = !baked.empty();
    entry.bakedLights = baked.find("#define BAKED_LIGHTS") != std::string::npos;
    entry.shadows = key.shadows;
    entry.accumulate = accumulate;
    return entry;
}

GlRenderer::ProgramEntry *GlRenderer::programFor(const core::VariantKey &key, bool uber,
                                                 const std::string &baked, RenderOptions::Bake mode,
                                                 bool accumulate, bool selfOnly, const std::string &bakedFallback)
{
    selfOnly = selfOnly && key.softShadows;
    if (accumulate && mode != RenderOptions::Bake::Off)
        mode = RenderOptions::Bake::Now;  // export waits for its program; its fallback would not accumulate
    const std::string name =
        key.name() + (uber ? "+uber" : "") + (accumulate ? "+accum" : "") + (selfOnly ? "+self" : "");
    // A baked program's cache name carries its constants: "scene:NAME\n#define BAKED_…".
    const std::string cacheName =
        std::string(passName(Pass::Scene)) + ":" + name + (baked.empty() ? "" : "\n" + baked);
    const ProgramEntry described = ProgramEntry::describing(key, uber, baked, accumulate);
    // What draws while this baked program is not ready or failed: the fallback's program (with
    // the same mode), or without one the uniform program.
    const auto fallback = [&] {
        return programFor(key, uber, bakedFallback, bakedFallback.empty() ? RenderOptions::Bake::Off : mode,
                          accumulate, selfOnly);
    };
    if (ProgramEntry *cached = cachedProgram(cacheName)) {
        if (!cached->id && !baked.empty())  // a failed baked build: the fallback draws
            return fallback();
        cached->lastUse = m_frameCounter;
        return cached->id ? cached : nullptr;
    }
    if (!baked.empty() && mode == RenderOptions::Bake::IfReady)
        return fallback();
    if (!baked.empty() && mode == RenderOptions::Bake::Background && m_compiler) {
        m_compiler->request({cacheName, shaderSource(key, false, uber, baked, accumulate, selfOnly),
                             shaderSource(key, true, uber, baked, accumulate, selfOnly), described});
        return fallback();  // which Background requests too when missing
    }
    QElapsedTimer timer;
    timer.start();
    const Outcome<GLuint> built =
        buildProgram(m_gl, shaderSource(key, false, uber, baked, accumulate, selfOnly),
                     shaderSource(key, true, uber, baked, accumulate, selfOnly));
    const GLuint id = built ? built.value() : 0;
    m_lastCompileMs = double(timer.nsecsElapsed()) / 1e6;
    m_lastCompileKey = QString::fromStdString(name);
    ++m_counters.programBuilds;
    if (!id)  // cached as 0: a broken variant is not recompiled every frame
        m_lastError =
            QStringLiteral("shader variant %1: %2").arg(QString::fromStdString(name), built.error());
    ProgramEntry &entry = m_programs[cacheName];
    entry = described;
    entry.id = id;
    entry.lastUse = m_frameCounter;
    if (!baked.empty()) {
        evictBakedPrograms();
        if (!id)
            return fallback();
        return cachedProgram(cacheName);
    }
    return id ? &entry : nullptr;
}

GlRenderer::GpuMesh GlRenderer::upload(const core::Mesh &mesh)
{
    GpuMesh g;
    if (mesh.positions.empty() || mesh.indices.empty() || mesh.normals.size() != mesh.positions.size())
        return g;
    // Orientation, holes and the runs of the hole pass once per upload (a geometry change),
    // not per frame.
    core::MeshCulling culling = core::prepareCulling(mesh);
    g.cullable = culling.cullable;
    g.outward = culling.outward;
    g.caps = std::move(culling.caps);
    g.runs = std::move(culling.runs);
    g.planes = std::move(culling.planes);
    g.lo = culling.lo;
    g.hi = culling.hi;
    // The side of the normals over the triangles in draw order; the others move to the end.
    std::vector<std::uint32_t> indices = std::move(culling.indices);
    const core::NormalSide side = core::normalSide(mesh, indices);
    g.normalSide = side.side;
    g.mainCount = int(indices.size());
    for (const std::uint32_t t : side.others) {
        const std::uint32_t a = indices[size_t(t) * 3], b = indices[size_t(t) * 3 + 1], c = indices[size_t(t) * 3 + 2];
        indices.insert(indices.end(), {a, b, c});
        indices[size_t(t) * 3 + 1] = indices[size_t(t) * 3 + 2] = indices[size_t(t) * 3];  // no area
        if (size_t(t) < g.planes.size())
            g.planes[t] = glm::dvec4(0.0);  // drawn by drawOthers, not in its run
    }
    for (GpuMesh::Run &run : g.runs)
        for (int i = 0; i < run.indexCount / 3; ++i)
            if (g.planes[size_t(run.firstIndex / 3 + i)] == glm::dvec4(0.0))
                run.withArea &= ~(std::uint32_t(1) << i);
    // Interleaved position, normal.
    std::vector<float> data;
    data.reserve(mesh.positions.size() * 6);
    for (size_t i = 0; i < mesh.positions.size(); ++i) {
        const glm::vec3 &p = mesh.positions[i];
        const glm::vec3 &n = mesh.normals[i];
        data.insert(data.end(), {p.x, p.y, p.z, n.x, n.y, n.z});
    }
    m_gl->glGenVertexArrays(1, &g.vao);
    m_gl->glBindVertexArray(g.vao);
    m_gl->glGenBuffers(1, &g.vbo);
    m_gl->glBindBuffer(GL_ARRAY_BUFFER, g.vbo);
    m_gl->glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(data.size() * sizeof(float)), data.data(), GL_STATIC_DRAW);
    m_gl->glEnableVertexAttribArray(0);
    m_gl->glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float), nullptr);
    m_gl->glEnableVertexAttribArray(1);
    m_gl->glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float),
                                reinterpret_cast<const void *>(3 * sizeof(float)));
    m_gl->glGenBuffers(1, &g.ibo);
    m_gl->glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, g.ibo);
    m_gl->glBufferData(GL_ELEMENT_ARRAY_BUFFER, GLsizeiptr(indices.size() * sizeof(std::uint32_t)),
                       indices.data(), GL_STATIC_DRAW);
    m_gl->glBindVertexArray(0);
    g.indexCount = int(indices.size());
    if (!g.runs.empty()) {
        // drawObjects lists the triangles of the runs it keeps per frame into a buffer of its
        // own, drawn through a second vertex array over the same vertices.
        m_gl->glGenVertexArrays(1, &g.listVao);
        m_gl->glBindVertexArray(g.listVao);
        m_gl->glBindBuffer(GL_ARRAY_BUFFER, g.vbo);
        m_gl->glEnableVertexAttribArray(0);
        m_gl->glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float), nullptr);
        m_gl->glEnableVertexAttribArray(1);
        m_gl->glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float),
                                    reinterpret_cast<const void *>(3 * sizeof(float)));
        m_gl->glBindVertexArray(0);
        indices.resize(size_t(g.mainCount));
        g.indices = std::move(indices);
        if (!g.caps.empty())
            g.positions = mesh.positions;
    }
    ++m_counters.meshUploads;
    return g;
}

void GlRenderer::freeMesh(GpuMesh &mesh)
{
    if (mesh.vao)
        m_gl->glDeleteVertexArrays(1, &mesh.vao);
    if (mesh.vbo)
        m_gl->glDeleteBuffers(1, &mesh.vbo);
    if (mesh.ibo)
        m_gl->glDeleteBuffers(1, &mesh.ibo);
    if (mesh.listVao)
        m_gl->glDeleteVertexArrays(1, &mesh.listVao);
    mesh = {};
}

const GlRenderer::GpuMesh *GlRenderer::meshFor(size_t objectIndex, const core::Object &object)
{
    if (object.geometry.kind == core::GeometryKind::File) {
        for (const core::Mesh *stale : m_staleFileMeshes) {
            auto old = m_fileMeshes.find(stale);
            if (old != m_fileMeshes.end()) {
                freeMesh(old->second.gpu);
                m_fileMeshes.erase(old);
            }
        }
        m_staleFileMeshes.clear();
        const core::MeshHandle &handle =
            objectIndex < objectMeshes().size() ? objectMeshes()[objectIndex] : core::MeshHandle();
        if (!handle)
            return nullptr;
        auto it = m_fileMeshes.find(handle.get());
        if (it == m_fileMeshes.end())
            it = m_fileMeshes.emplace(handle.get(), FileMesh {handle, upload(*handle)}).first;
        return it->second.gpu.indexCount > 0 ? &it->second.gpu : nullptr;
    }
    const std::string key = builtinMeshKey(object.geometry);
    auto it = m_builtinMeshes.find(key);
    if (it == m_builtinMeshes.end())
        it = m_builtinMeshes.emplace(key, upload(core::makeBuiltin(object.geometry))).first;
    return it->second.indexCount > 0 ? &it->second : nullptr;
}

core::GpuLights GlRenderer::setLights(ProgramEntry &entry, const core::Scene &scene, int slotCount)
{
    // The same conversion as the CPU (core::toEval<float>): s normalized, the cone's chord.
    core::GpuLights gpu = core::gpuLights(scene);
    // The buffer backs the whole block: an uber program's block has more slots than lights.
    if (int(gpu.lights.size()) < slotCount)
        gpu.lights.resize(size_t(slotCount), core::GpuLight {});
    const bool same = m_lightUboValid && gpu.lights.size() == m_lightUboContents.size() &&
                      std::memcmp(gpu.lights.data(), m_lightUboContents.data(),
                                  gpu.lights.size() * sizeof(core::GpuLight)) == 0;
    if (!same && !gpu.lights.empty()) {
        if (!m_lightUbo)
            m_gl->glGenBuffers(1, &m_lightUbo);
        m_gl->glBindBuffer(GL_UNIFORM_BUFFER, m_lightUbo);
        m_gl->glBufferData(GL_UNIFORM_BUFFER, GLsizeiptr(gpu.lights.size() * sizeof(core::GpuLight)),
                           gpu.lights.data(), GL_DYNAMIC_DRAW);
        m_gl->glBindBuffer(GL_UNIFORM_BUFFER, 0);
        m_lightUboContents = gpu.lights;
        m_lightUboValid = true;
        ++m_counters.uniformUpdates;
    }
    if (m_lightUbo)
        m_gl->glBindBufferBase(GL_UNIFORM_BUFFER, kLightBlockBinding, m_lightUbo);
    if (entry.uber) {
        setUniform(entry, "lightFirst", UniformKind::Int, gpu.first.data(), int(gpu.first.size()));
        setUniform(entry, "lightCount", UniformKind::Int, gpu.count.data(), int(gpu.count.size()));
    }
    return gpu;
}

bool GlRenderer::render(const core::Scene &scene, int width, int height, const RenderOptions &options)
{
    if (!m_initialized || width <= 0 || height <= 0)
        return false;
    if (options.softShadows == RenderOptions::SoftShadows::Progressive && !m_accumulating) {
        if (options.shadowSamples > 1 &&
            core::variantKeyFor(scene, core::TermView::Combined, &objectMeshes()).softShadows)
            return renderProgressive(scene, width, height, options);
        m_progressive.active = false;  // nothing to converge: the one-pass picture is exact
    }
    ++m_frameCounter;
    adoptBackgroundBuilds();  // a baked program finished since the last frame is used now
    m_bake = options.bake;
    m_gl->glViewport(0, 0, width, height);
    m_gl->glDisable(GL_SCISSOR_TEST);
    const glm::vec3 bg = m_accumulating ? glm::vec3(0.0f) : encodedBackground(scene);
    m_gl->glClearColor(bg.r, bg.g, bg.b, 0.0f);
    m_gl->glClearDepth(1.0);
    m_gl->glDepthMask(GL_TRUE);
    m_gl->glDisable(GL_BLEND);
    m_gl->glDisable(GL_FRAMEBUFFER_SRGB);  // encoding is the shader's job (ENCODE_SRGB)
    m_gl->glDisable(GL_CULL_FACE);         // two-sided lighting: culled per object in drawObjects
    m_lastCulledDraws = 0;
    m_lastWindingDraws = 0;
    m_lastHoleDraws = 0;
    m_lastSkippedRuns = 0;
    m_lastSubmittedTriangles = 0;
    m_lastDraws = 0;
    m_lastBakedDraws = 0;
    m_gl->glEnable(GL_DEPTH_TEST);
    m_gl->glDepthFunc(GL_LESS);
    // An accumulation pass after the first adds to the colour so far (see renderToImage).
    m_gl->glClear(m_accumulating && m_shadowSample > 0 ? GL_DEPTH_BUFFER_BIT
                                                       : GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);

    const Frame frame {scene, width, height, options,
                       viewRects(options.layout, width, height, options.termView)};
    bool ok = true;
    for (Pass pass : kFramePasses)
        ok = runPass(pass, frame) && ok;
    m_gl->glViewport(0, 0, width, height);
    return ok;
}

bool GlRenderer::runPass(Pass pass, const Frame &frame)
{
    switch (pass) {
    case Pass::Shadow:
        return shadowPass(frame);
    case Pass::Scene:
        return scenePass(frame);
    case Pass::Overlay:
        return overlayPass(frame);
    }
    return false;
}

const char *GlRenderer::passName(Pass pass)
{
    switch (pass) {
    case Pass::Shadow:
        return "shadow";
    case Pass::Scene:
        return "scene";
    case Pass::Overlay:
        return "overlay";
    }
    return "?";
}

int GlRenderer::glY(const Frame &frame, const ViewRect &r)
{
    // Rects are in widget pixels from the top; GL's viewport origin is the bottom-left.
    return frame.height - r.y - r.height;
}

/// The objects, lit: one view per ViewRect (FourUp: four term views), or the A/B halves of
/// Compare through two scissors.
bool GlRenderer::scenePass(const Frame &frame)
{
    const RenderOptions &options = frame.options;
    bool ok = true;
    m_termExposure = options.termExposure;    // drawObjects sends it to the term variants
    m_selectedLight = options.selectedLight;  // the visibility view's light (drawObjects' key)
    // An accumulation pass adds its colour to the passes before it (GL_ONE, GL_ONE), so each
    // pixel must receive the nearest surface only: with blending, a wall drawn before the box
    // in front of it would be added too. A depth-only pass first (the same programs, so the
    // same depths), then the colour with GL_LEQUAL and the depth buffer kept.
    if (m_accumulating) {
        const auto counters =
            std::make_tuple(m_lastDraws, m_lastBakedDraws, m_lastCulledDraws, m_lastHoleDraws,
                            m_lastWindingDraws, m_lastSkippedRuns, m_lastSubmittedTriangles);
        m_gl->glColorMask(GL_FALSE, GL_FALSE, GL_FALSE, GL_FALSE);
        ok = drawScene(frame) && ok;
        m_gl->glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
        std::tie(m_lastDraws, m_lastBakedDraws, m_lastCulledDraws, m_lastHoleDraws, m_lastWindingDraws,
                 m_lastSkippedRuns, m_lastSubmittedTriangles) = counters;
        m_gl->glEnable(GL_BLEND);
        m_gl->glBlendFunc(GL_ONE, GL_ONE);
        m_gl->glDepthFunc(GL_LEQUAL);
        m_gl->glDepthMask(GL_FALSE);
    }
    ok = drawScene(frame) && ok;
    m_gl->glDisable(GL_BLEND);
    m_gl->glDepthFunc(GL_LESS);
    m_gl->glDepthMask(GL_TRUE);
    return ok;
}

/// scenePass's draws: one view per ViewRect, or Compare's two halves.
bool GlRenderer::drawScene(const Frame &frame)
{
    const core::Scene &scene = frame.scene;
    const RenderOptions &options = frame.options;
    const int width = frame.width, height = frame.height;
    bool ok = true;
    if (options.layout == ViewLayout::Compare) {
        const int split = width / 2;
        core::Scene b = scene;
        if (options.compareObject >= 0 && size_t(options.compareObject) < b.objects.size())
            b.objects[size_t(options.compareObject)].material = options.compareMaterial;
        m_gl->glEnable(GL_SCISSOR_TEST);
        m_scissor = std::array<int, 4> {0, 0, split, height};
        m_gl->glScissor(0, 0, split, height);
        ok = drawObjects(scene, 0, 0, width, height, options.termView, options);
        m_scissor = std::array<int, 4> {split, 0, width - split, height};
        m_gl->glScissor(split, 0, width - split, height);
        ok = drawObjects(b, 0, 0, width, height, options.termView, options) && ok;
        m_scissor.reset();
        m_gl->glDisable(GL_SCISSOR_TEST);
    } else {
        for (const ViewRect &r : frame.rects)
            ok = drawObjects(scene, r.x, glY(frame, r), r.width, r.height, r.termView, options) && ok;
    }
    return ok;
}

/// Interactive overlays after the scene, depth test off: light gizmos, the caller's lines
/// (the probe's arrows) and the Compare split line. Nothing unless options.overlays.
bool GlRenderer::overlayPass(const Frame &frame)
{
    const core::Scene &scene = frame.scene;
    const RenderOptions &options = frame.options;
    const int width = frame.width, height = frame.height;
    bool ok = true;
    m_lastOverlayVertices = 0;
    if (options.overlays) {
        const core::SceneSphere bounds = core::sceneSphere(scene, objectMeshes());
        for (const ViewRect &r : frame.rects) {
            OverlayLines lines;
            appendLightGizmos(scene, bounds, options.selectedLight, r.height, lines);
            lines.vertices.insert(lines.vertices.end(), options.overlayLines.begin(),
                                  options.overlayLines.end());
            ok = drawOverlays(scene, lines.vertices, r.x, glY(frame, r), r.width, r.height) && ok;
        }
        if (options.layout == ViewLayout::Compare && width > 1) {
            // The split line: a one-pixel column cleared to light grey.
            m_gl->glEnable(GL_SCISSOR_TEST);
            m_gl->glScissor(width / 2, 0, 1, height);
            m_gl->glClearColor(0.85f, 0.85f, 0.85f, 1.0f);
            m_gl->glClear(GL_COLOR_BUFFER_BIT);
            m_gl->glDisable(GL_SCISSOR_TEST);
        }
    }
    return ok;
}

namespace {

/// The window rectangle (GL's bottom-left origin; x0 ≤ x < x1, y0 ≤ y < y1) through which a
/// ray from the eye can enter an open mesh: the union of the window bounds of the cap
/// triangles whose outer side faces the eye, widened by a pixel for rounding, clipped to
/// `within` (the viewport, or less under a scissor). Empty (x0 ≥ x1) when every hole faces
/// away; all of `within` when a cap vertex cannot be projected (at or behind the eye).
struct WindowRect
{
    int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
    bool empty() const { return x0 >= x1 || y0 >= y1; }
};

/// Window coordinates (GL's bottom-left origin) of object-space point p in `viewport`; false
/// when p is at or behind the eye (clip w ≤ 0) and has none.
bool toWindow(const glm::dmat4 &objectToClip, const WindowRect &viewport, const glm::dvec3 &p, glm::dvec2 &w)
{
    const glm::dvec4 clip = objectToClip * glm::dvec4(p, 1.0);
    if (!(clip.w > 0.0))
        return false;
    w.x = viewport.x0 + (clip.x / clip.w + 1.0) * 0.5 * (viewport.x1 - viewport.x0);
    w.y = viewport.y0 + (clip.y / clip.w + 1.0) * 0.5 * (viewport.y1 - viewport.y0);
    return true;
}

WindowRect holeWindow(const std::vector<glm::vec3> &caps, bool outward, const glm::dvec3 &eyeObject,
                      const glm::dmat4 &objectToClip, const WindowRect &viewport, const WindowRect &within)
{
    glm::dvec2 lo(std::numeric_limits<double>::infinity()), hi = -lo;
    const double side = outward ? 1.0 : -1.0;
    for (size_t t = 0; t + 2 < caps.size(); t += 3) {
        const glm::dvec3 a(caps[t]), b(caps[t + 1]), c(caps[t + 2]);
        const glm::dvec3 n = glm::cross(b - a, c - a) * side;  // outward for the capped surface
        const glm::dvec3 toEye = eyeObject - a;
        // Seen from its inner side a cap lets no ray in; edge-on (within rounding) counts as seen.
        if (glm::dot(n, toEye) < -1e-9 * glm::length(n) * glm::length(toEye))
            continue;
        for (const glm::dvec3 &p : {a, b, c}) {
            glm::dvec2 w;
            if (!toWindow(objectToClip, viewport, p, w))
                return within;
            lo = glm::min(lo, w);
            hi = glm::max(hi, w);
        }
    }
    if (!(lo.x <= hi.x) || !(lo.y <= hi.y))
        return {};  // no cap faces the eye
    const auto clampTo = [](double v, int a, int b) { return int(std::clamp(v, double(a), double(b))); };
    WindowRect r;
    r.x0 = clampTo(std::floor(lo.x) - 1.0, within.x0, within.x1);
    r.y0 = clampTo(std::floor(lo.y) - 1.0, within.y0, within.y1);
    r.x1 = clampTo(std::ceil(hi.x) + 1.0, within.x0, within.x1);
    r.y1 = clampTo(std::ceil(hi.y) + 1.0, within.y0, within.y1);
    return r;
}

/// Whether the window bounds of a box or a triangle (object space) meet one rect, without a
/// division: a point in front of the eye (clip w > 0) has its window x ≥ X exactly when
/// (row 0 − u · row 3) · (p, 1) ≥ 0, u the clip x/w of X; likewise for the other three edges.
/// Each edge is widened by a pixel, since a pixel is covered when its centre (i + 0.5) is
/// inside. Points meet the rect unless all are in front of the eye and all beyond one edge
/// (so a point behind the eye, which has no window position, meets it).
class WindowPlanes
{
public:
    WindowPlanes(const glm::dmat4 &objectToClip, const WindowRect &viewport, const WindowRect &rect)
    {
        const glm::dmat4 m = glm::transpose(objectToClip);  // m[i]: row i of objectToClip
        const double sx = 2.0 / double(viewport.x1 - viewport.x0), sy = 2.0 / double(viewport.y1 - viewport.y0);
        const double ux0 = (rect.x0 - 1.0 - viewport.x0) * sx - 1.0, ux1 = (rect.x1 + 1.0 - viewport.x0) * sx - 1.0;
        const double uy0 = (rect.y0 - 1.0 - viewport.y0) * sy - 1.0, uy1 = (rect.y1 + 1.0 - viewport.y0) * sy - 1.0;
        m_planes = {m[0] - ux0 * m[3], ux1 * m[3] - m[0], m[1] - uy0 * m[3], uy1 * m[3] - m[1], m[3]};
    }
    bool meetsTriangle(const glm::dvec3 &a, const glm::dvec3 &b, const glm::dvec3 &c) const
    {
        const glm::dvec4 pa(a, 1.0), pb(b, 1.0), pc(c, 1.0);
        const glm::dvec4 &w = m_planes[4];
        if (!(glm::dot(w, pa) > 0.0 && glm::dot(w, pb) > 0.0 && glm::dot(w, pc) > 0.0))
            return true;
        for (size_t e = 0; e < 4; ++e) {
            const glm::dvec4 &q = m_planes[e];
            if (glm::dot(q, pa) < 0.0 && glm::dot(q, pb) < 0.0 && glm::dot(q, pc) < 0.0)
                return false;
        }
        return true;
    }
    bool meetsBox(const glm::dvec3 &lo, const glm::dvec3 &hi) const
    {
        const glm::dvec3 centre = 0.5 * (lo + hi), half = 0.5 * (hi - lo);
        const auto least = [&](const glm::dvec4 &q) {
            return glm::dot(glm::dvec3(q), centre) + q.w - glm::dot(glm::abs(glm::dvec3(q)), half);
        };
        const auto most = [&](const glm::dvec4 &q) {
            return glm::dot(glm::dvec3(q), centre) + q.w + glm::dot(glm::abs(glm::dvec3(q)), half);
        };
        if (!(least(m_planes[4]) > 0.0))
            return true;
        for (size_t e = 0; e < 4; ++e)
            if (most(m_planes[e]) < 0.0)
                return false;
        return true;
    }

private:
    std::array<glm::dvec4, 5> m_planes;
};

}  // namespace

bool GlRenderer::drawObjects(const core::Scene &scene, int x, int y, int width, int height,
                             core::TermView termView, const RenderOptions &options)
{
    const std::optional<core::VariantKey> &forcedKey = options.forcedKey;
    if (scene.objects.empty() || width <= 0 || height <= 0)
        return true;
    m_gl->glViewport(x, y, width, height);
    m_gl->glEnable(GL_DEPTH_TEST);

    core::VariantKey sceneKey = core::variantKeyFor(scene, termView, &objectMeshes(), m_selectedLight);
    // The shadow pass knows which receivers are in view: no map, no shadow code.
    sceneKey.shadows = sceneKey.shadows && m_anyShadowMap;
    sceneKey.softShadows = sceneKey.shadows && sceneKey.softShadows && m_anySoftShadowMap;
    m_lastSceneKey = sceneKey;
    const bool uber = forcedKey && isUberKey(*forcedKey);
    if (uber) {
        const core::VariantKey &k = *forcedKey;
        bool fits = true;
        for (size_t t = 0; t < core::kLightTypeCount; ++t)
            fits = fits && sceneKey.lightCounts[t] <= k.lightCounts[t];
        if (!fits) {
            m_lastError = QStringLiteral("the uber shader %1 has fewer light slots than the scene (%2)")
                              .arg(QString::fromStdString(k.name()), QString::fromStdString(sceneKey.name()));
            return false;
        }
    }
    const core::VariantKey &programKey = forcedKey ? *forcedKey : sceneKey;
    // Baked constants (RenderOptions::bake): the lights once per frame, the material per object
    // while the scene has at most kMaxBakedMaterials distinct ones. UBER never bakes: it is the
    // comparison of one program for every scene.
    const RenderOptions::Bake bake = uber ? RenderOptions::Bake::Off : m_bake;
    const core::GpuLights gpu = core::gpuLights(scene);
    std::string bakedLights;
    std::vector<std::string> bakedMaterials;  // per object, empty beyond kMaxBakedMaterials
    std::string bakedEye;
    if (bake != RenderOptions::Bake::Off) {
        bakedLights = core::glslBakedLights(gpu);
        bakedEye = core::glslBakedEye(glm::vec3(scene.camera.eye));
        for (const core::Object &o : scene.objects) {
            const core::MaterialT<float> m = core::toEval<float>(o.material);
            bakedMaterials.push_back(core::glslBakedMaterial(m, core::ambientTerm(m, gpu)));
        }
        if (int(std::set<std::string>(bakedMaterials.begin(), bakedMaterials.end()).size()) >
            kMaxBakedMaterials)
            bakedMaterials.clear();
    }

    const core::ClipPlanes planes = core::clipPlanes(scene, objectMeshes());
    const glm::dmat4 view = core::viewMatrix(scene.camera);
    const glm::dmat4 viewProjection =
        core::projectionMatrix(scene.camera, double(width) / double(height), planes.zNear, planes.zFar) *
        view;
    m_eye = glm::vec3(scene.camera.eye);
    m_boundProgram = nullptr;
    ProgramEntry *entry = nullptr;

    // Shadow code only where a lookup can find a caster: a receiver's pixels outside every
    // map's frustum (ui::shadowFootprint) are drawn with the same variant without shadows,
    // whose V = 1 is what the lookup would give there. The shadowed program draws first,
    // scissored to the footprint; the plain one then draws the rest, where the depth test
    // (LESS against the equal depth of the same triangles, gl_Position is invariant) keeps
    // the footprint's pixels. A sphere or a cube under a finite light draws the rest with the
    // SHADOW_SELF_ONLY variant instead: its own soft terminator, no lookup (a plane has none:
    // core::isClosedConvexBuiltin).
    core::VariantKey plainKey = sceneKey;
    plainKey.shadows = plainKey.softShadows = false;
    const bool splitShadows = !forcedKey && sceneKey.shadows;
    const WindowBox wholeView {x, y, x + width, y + height};
    m_lastShadowedPixels = 0;
    m_lastSelfOnlyDraws = 0;

    for (size_t i = 0; i < scene.objects.size(); ++i) {
        const core::Object &o = scene.objects[i];
        const GpuMesh *mesh = meshFor(i, o);
        if (!mesh)
            continue;
        const core::MaterialT<float> m = core::toEval<float>(o.material);
        const glm::vec3 ambient = core::ambientTerm(m, gpu);
        // The eye last: the program without it (bakedFallback) draws while the camera moves.
        const std::string bakedFallback =
            bakedLights + (bakedMaterials.empty() ? std::string() : bakedMaterials[i]);
        const std::string baked = bakedFallback.empty() ? std::string() : bakedFallback + bakedEye;
        const glm::dmat4 model = core::modelMatrix(o.transform);
        WindowBox footprint = wholeView;
        bool needsSelf = false;  // outside the footprint: its own soft terminator
        if (splitShadows) {
            footprint = {};
            std::vector<bool> onlyThis(scene.objects.size(), false);
            onlyThis[i] = true;
            for (size_t li = 0; li < m_shadowPlans.size() && li < scene.lights.size(); ++li) {
                const ShadowMapPlan &plan = m_shadowPlans[li];
                if (plan.kind == ShadowMapKind::None)
                    continue;
                if (plan.size > 0.0 && core::isClosedConvexBuiltin(o))
                    needsSelf = true;
                // No caster of this light can reach this receiver (a convex builtin is not its
                // own): its lookups would all find V = 1.
                if (core::shadowCasters(scene, scene.lights[li], &objectMeshes(), &onlyThis).empty())
                    continue;
                const WindowBox f =
                    shadowFootprint(plan, model, mesh->lo, mesh->hi, viewProjection, x, y, width, height);
                if (f.empty())
                    continue;
                footprint = footprint.empty()
                                ? f
                                : WindowBox {std::min(footprint.x0, f.x0), std::min(footprint.y0, f.y0),
                                             std::max(footprint.x1, f.x1), std::max(footprint.y1, f.y1)};
            }
        }
        m_lastShadowedPixels +=
            footprint.empty() ? 0 : (long long)(footprint.x1 - footprint.x0) * (footprint.y1 - footprint.y0);
        // The side the eye sees by the winding (SIDE_BY_WINDING) where the mesh's normals lie
        // on one side of all its triangles but a few (core::normalSide; those few are drawn
        // apart, by the plane), in the per-pixel Phong views: that side, mirrored by a
        // transform with det < 0, is made the front face below.
        const double det = glm::determinant(glm::dmat3(model));
        const bool byWinding = options.sideByWinding && mesh->normalSide != 0 && std::isfinite(det) && det != 0.0 &&
                               programKey.interpolation == core::Interpolation::Phong &&
                               termView != core::TermView::Visibility;
        const bool normalSideCcw = (mesh->normalSide > 0) == (det > 0.0);
        const glm::dmat4 objectToClip = viewProjection * model;
        const glm::mat4 modelF(model);
        const glm::mat4 mvp(objectToClip);  // multiplied in double, then rounded
        const glm::mat3 normalF(directionNormalMatrix(model));
        // Back-face culling where it changes no pixel. Take mesh + caps (its holes closed,
        // core::SurfaceTopology): a closed, consistently oriented surface. Along a ray
        // from an eye outside its bounds the first crossing enters it, through a front face or
        // through a cap from outside; so a back face that is the nearest hit of the mesh lies
        // behind a cap that faces the eye, inside the window bounds of that cap. Pass 1 draws
        // the front faces; pass 2 the back faces, scissored to those bounds (none when every
        // hole faces away; a closed mesh has no caps). Both passes keep the nearest fragment,
        // so the image is the one-pass image. This assumes the capped surface does not pass
        // through itself inside out; tests/gl/culling_test.cpp holds the images equal on the
        // builtins, on cups seen into and on real models (docs/performance.md).
        // Otherwise (no volume, many holes, the eye inside the bounds) every face is drawn.
        // Decided once per object: drawWith may draw it in up to five scissored parts.
        bool cull = false;
        if (options.cullHidden && mesh->cullable && std::isfinite(det) && det != 0.0) {
            const glm::dmat4 mv = view * model;
            double nearest = std::numeric_limits<double>::infinity();
            for (int c = 0; c < 8; ++c) {
                const glm::dvec3 corner((c & 1) ? mesh->hi.x : mesh->lo.x,
                                        (c & 2) ? mesh->hi.y : mesh->lo.y,
                                        (c & 4) ? mesh->hi.z : mesh->lo.z);
                nearest = std::min(nearest, -(mv * glm::dvec4(corner, 1.0)).z);
            }
            cull = nearest > planes.zNear;
        }
        // A mirroring transform (det < 0) or an inward-facing mesh turns the winding. The
        // front face is the outside, or with SIDE_BY_WINDING the normals' side; `outside`
        // names the faces whose outside the eye sees (kept by pass 1, culled by the hole pass).
        const bool ccwOutside = mesh->outward == (det > 0.0);
        const bool frontCcw = byWinding ? normalSideCcw : ccwOutside;
        const GLenum outside = frontCcw == ccwOutside ? GL_FRONT : GL_BACK;
        const GLenum inside = outside == GL_FRONT ? GL_BACK : GL_FRONT;
        // The runs that face the eye only the culled way are not drawn at all: the culling
        // would drop every triangle of them, but only after the vertex stage, clipping and
        // triangle setup (the main thread's work under llvmpipe). Pass 1 keeps the faces
        // of type `outside`; in object space (a mirroring model turns the winding) those
        // are the ones wound keepCcw as the eye sees them.
        const glm::dvec3 eyeObject =
            cull ? glm::dvec3(glm::inverse(model) * glm::dvec4(scene.camera.eye, 1.0)) : glm::dvec3(0.0);
        const bool keepCcw = ((outside == GL_FRONT) == frontCcw) != (det < 0.0);
        const bool skipRuns = cull && options.skipFacingAway && !mesh->runs.empty();
        std::vector<core::RunFacing> &facings = m_runFacings;
        facings.clear();
        if (skipRuns)
            for (const GpuMesh::Run &run : mesh->runs)
                facings.push_back(core::runFacing(run, mesh->planes, eyeObject));
        // Within the runs kept, the triangles too, listed per frame in draw order. Pass 1's:
        // those that may show the eye the winding it keeps (core::RunFacing's bits; a run all of
        // whose triangles with area may, whole). The hole pass's: those that may show the other
        // winding and whose window bounds meet the hole window (taken in the whole viewport:
        // the scissored parts below draw within it). GL would cull or scissor away every
        // triangle left out, but only after the vertex stage and clipping (llvmpipe's main
        // thread). One index buffer per object and frame holds both lists, a new one each
        // time, so that no write waits on a draw still queued.
        const WindowRect viewport {x, y, x + width, y + height};
        GLsizei frontCount = 0, holeCount = 0;
        unsigned listBuffer = 0;
        if (skipRuns) {
            std::vector<std::uint32_t> &list = m_triangleList;
            if (list.size() < size_t(mesh->mainCount) * 2)
                list.resize(size_t(mesh->mainCount) * 2);  // at most every triangle in each pass; kept
            size_t used = 0;
            const std::uint32_t *const indices = mesh->indices.data();
            // The triangles of run `run` whose bits are set in `bits`, in order.
            const auto appendTriangles = [&](const GpuMesh::Run &run, std::uint32_t bits) {
                const std::uint32_t *first = indices + run.firstIndex;
                for (; bits != 0; bits &= bits - 1) {
                    std::copy_n(first + 3 * std::countr_zero(bits), 3, list.data() + used);
                    used += 3;
                }
            };
            for (size_t r = 0; r < mesh->runs.size(); ++r) {
                const GpuMesh::Run &run = mesh->runs[r];
                const std::uint32_t keeps = keepCcw ? facings[r].ccwTriangles : facings[r].cwTriangles;
                if (keeps == 0) {
                    ++m_lastSkippedRuns;
                } else if (keeps == run.withArea) {
                    std::copy_n(indices + run.firstIndex, run.indexCount, list.data() + used);
                    used += size_t(run.indexCount);
                } else {
                    appendTriangles(run, keeps);
                }
            }
            frontCount = GLsizei(used);
            const WindowRect hole = mesh->caps.empty() ? WindowRect {}
                                                       : holeWindow(mesh->caps, mesh->outward, eyeObject,
                                                                    objectToClip, viewport, viewport);
            if (!hole.empty()) {
                const WindowPlanes window(objectToClip, viewport, hole);
                for (size_t r = 0; r < mesh->runs.size(); ++r) {
                    const GpuMesh::Run &run = mesh->runs[r];
                    std::uint32_t shows = keepCcw ? facings[r].cwTriangles : facings[r].ccwTriangles;
                    if (shows == 0) {
                        ++m_lastSkippedRuns;
                        continue;
                    }
                    if (!window.meetsBox(run.lo, run.hi))
                        continue;
                    for (std::uint32_t bits = shows; bits != 0; bits &= bits - 1) {
                        const int k = std::countr_zero(bits);
                        const std::uint32_t *v = indices + run.firstIndex + 3 * k;
                        if (!window.meetsTriangle(mesh->positions[v[0]], mesh->positions[v[1]], mesh->positions[v[2]]))
                            shows &= ~(std::uint32_t(1) << k);
                    }
                    appendTriangles(run, shows);
                }
            }
            holeCount = GLsizei(used) - frontCount;
            if (used > 0) {
                m_gl->glBindVertexArray(mesh->listVao);
                m_gl->glGenBuffers(1, &listBuffer);
                m_gl->glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, listBuffer);
                m_gl->glBufferData(GL_ELEMENT_ARRAY_BUFFER, GLsizeiptr(used * sizeof(std::uint32_t)),
                                   list.data(), GL_STREAM_DRAW);
            }
        }
        // Deleted when this object is drawn (llvmpipe reads the indices at the draw call; a
        // driver that reads them later keeps the storage alive until then).
        const struct ListBufferGuard
        {
            QOpenGLFunctions_3_3_Core *gl;
            unsigned id;
            ~ListBufferGuard()
            {
                if (id)
                    gl->glDeleteBuffers(1, &id);
            }
        } listBufferGuard {m_gl, listBuffer};
        // The program for `key`, in use with this object's uniforms; `counted` for the draw
        // counters (the triangles off the normals' side are part of the same draw).
        const auto bindProgram = [&](const core::VariantKey &key, bool selfOnly, bool counted) -> bool {
            entry = programFor(key, uber, baked, bake, m_accumulating, selfOnly, bakedFallback);
            m_lastSelfOnlyDraws += selfOnly && counted ? 1 : 0;
            if (!entry)
                return false;
            useProgram(*entry, scene, key.totalLights(), sceneKey);
            m_lastBakedDraws += entry->baked && counted ? 1 : 0;
            setUniform(*entry, "modelMatrix", UniformKind::Mat4, glm::value_ptr(modelF));
            setUniform(*entry, "modelViewProjection", UniformKind::Mat4, glm::value_ptr(mvp));
            setUniform(*entry, "normalMatrix", UniformKind::Mat3, glm::value_ptr(normalF));
            // Inactive in a program with the material baked (or without ambient lights): not sent.
            setUniform(*entry, "ambientTerm", UniformKind::Vec3, glm::value_ptr(ambient));
            setUniform(*entry, "kd", UniformKind::Vec3, glm::value_ptr(m.kd));
            setUniform(*entry, "ks", UniformKind::Vec3, glm::value_ptr(m.ks));
            setUniform(*entry, "alpha", UniformKind::Float, &m.alpha);
            if (entry->shadows) {
                const GLint convex = core::isClosedConvexBuiltin(o) ? 1 : 0;
                setUniform(*entry, "shadowSelfConvex", UniformKind::Int, &convex);
            }
            return true;
        };
        const auto drawWith = [&](const core::VariantKey &drawKey, bool selfOnly = false) -> bool {
            core::VariantKey key = drawKey;
            key.sideByWinding = byWinding;
            if (!bindProgram(key, selfOnly, true))
                return false;
            m_lastWindingDraws += byWinding ? 1 : 0;
            // The triangles off the normals' side (core::NormalSide::others, stored after the
            // rest): every face, with the side the eye sees by the plane of the triangle.
            const int mainCount = mesh->mainCount;
            const auto drawOthers = [&]() -> bool {
                if (mesh->indexCount == mainCount)
                    return true;
                if (byWinding) {
                    key.sideByWinding = false;
                    if (!bindProgram(key, selfOnly, false))
                        return false;
                }
                m_gl->glDisable(GL_CULL_FACE);
                m_gl->glBindVertexArray(mesh->vao);
                m_gl->glDrawElements(GL_TRIANGLES, mesh->indexCount - mainCount, GL_UNSIGNED_INT,
                                     reinterpret_cast<const void *>(size_t(mainCount) * sizeof(std::uint32_t)));
                return true;
            };

            ++m_lastDraws;
            m_gl->glBindVertexArray(mesh->vao);
            if (!cull) {
                m_gl->glDisable(GL_CULL_FACE);
                if (byWinding)
                    m_gl->glFrontFace(normalSideCcw ? GL_CCW : GL_CW);
                m_gl->glDrawElements(GL_TRIANGLES, mainCount, GL_UNSIGNED_INT, nullptr);
                return drawOthers();
            }
            m_gl->glEnable(GL_CULL_FACE);
            m_gl->glFrontFace(frontCcw ? GL_CCW : GL_CW);
            m_gl->glCullFace(inside);
            if (skipRuns) {
                if (frontCount > 0) {
                    m_gl->glBindVertexArray(mesh->listVao);
                    m_gl->glDrawElements(GL_TRIANGLES, frontCount, GL_UNSIGNED_INT, nullptr);
                    m_lastSubmittedTriangles += frontCount / 3;
                }
            } else {
                m_gl->glDrawElements(GL_TRIANGLES, mainCount, GL_UNSIGNED_INT, nullptr);
                m_lastSubmittedTriangles += mainCount / 3;
            }
            ++m_lastCulledDraws;
            if (mesh->caps.empty())
                return drawOthers();
            WindowRect bounds = viewport;
            if (m_scissor) {
                const std::array<int, 4> &sc = *m_scissor;
                bounds = {std::max(bounds.x0, sc[0]), std::max(bounds.y0, sc[1]),
                          std::min(bounds.x1, sc[0] + sc[2]), std::min(bounds.y1, sc[1] + sc[3])};
            }
            if (bounds.empty() || (skipRuns && holeCount == 0))
                return drawOthers();
            const WindowRect hole =
                holeWindow(mesh->caps, mesh->outward, eyeObject, objectToClip, viewport, bounds);
            if (hole.empty())
                return drawOthers();
            m_gl->glEnable(GL_SCISSOR_TEST);
            m_gl->glScissor(hole.x0, hole.y0, hole.x1 - hole.x0, hole.y1 - hole.y0);
            m_gl->glCullFace(outside);
            if (skipRuns) {
                m_gl->glBindVertexArray(mesh->listVao);
                m_gl->glDrawElements(GL_TRIANGLES, holeCount, GL_UNSIGNED_INT,
                                     reinterpret_cast<const void *>(size_t(frontCount) * sizeof(std::uint32_t)));
                m_lastSubmittedTriangles += holeCount / 3;
            } else {
                // Only the runs of triangles whose window bounds meet the hole window, contiguous
                // runs in one list.
                m_runCounts.clear();
                m_runStarts.clear();
                int end = -1;
                const WindowPlanes window(objectToClip, viewport, hole);
                for (const GpuMesh::Run &run : mesh->runs) {
                    if (!window.meetsBox(run.lo, run.hi))
                        continue;
                    if (run.firstIndex == end) {
                        m_runCounts.back() += run.indexCount;
                    } else {
                        m_runCounts.push_back(run.indexCount);
                        m_runStarts.push_back(
                            reinterpret_cast<const void *>(size_t(run.firstIndex) * sizeof(std::uint32_t)));
                    }
                    end = run.firstIndex + run.indexCount;
                    m_lastSubmittedTriangles += run.indexCount / 3;
                }
                if (!m_runCounts.empty())
                    m_gl->glMultiDrawElements(GL_TRIANGLES, m_runCounts.data(), GL_UNSIGNED_INT,
                                              m_runStarts.data(), GLsizei(m_runCounts.size()));
            }
            m_gl->glCullFace(inside);
            if (m_scissor) {
                const std::array<int, 4> &sc = *m_scissor;
                m_gl->glScissor(sc[0], sc[1], sc[2], sc[3]);
            } else {
                m_gl->glDisable(GL_SCISSOR_TEST);
            }
            ++m_lastHoleDraws;
            return drawOthers();
        };
        if (footprint.empty()) {
            if (!(needsSelf ? drawWith(programKey, true) : drawWith(plainKey)))
                return false;
        } else if (footprint == wholeView) {
            if (!drawWith(programKey))
                return false;
        } else {
            const std::optional<std::array<int, 4>> outer = m_scissor;
            std::array<int, 4> box {footprint.x0, footprint.y0, footprint.x1 - footprint.x0,
                                    footprint.y1 - footprint.y0};
            if (outer) {
                const std::array<int, 4> &sc = *outer;
                const int x0 = std::max(box[0], sc[0]), y0 = std::max(box[1], sc[1]);
                const int x1 = std::min(box[0] + box[2], sc[0] + sc[2]),
                          y1 = std::min(box[1] + box[3], sc[1] + sc[3]);
                box = {x0, y0, std::max(x1 - x0, 0), std::max(y1 - y0, 0)};
            }
            // Draws under the scissor `sc` (inside the outer one), then restores the outer.
            const auto drawScissored = [&](const std::array<int, 4> &sc, const auto &draw) -> bool {
                if (sc[2] <= 0 || sc[3] <= 0)
                    return true;
                m_scissor = sc;
                m_gl->glEnable(GL_SCISSOR_TEST);
                m_gl->glScissor(sc[0], sc[1], sc[2], sc[3]);
                const bool drawn = draw();
                m_scissor = outer;
                if (outer)
                    m_gl->glScissor((*outer)[0], (*outer)[1], (*outer)[2], (*outer)[3]);
                else
                    m_gl->glDisable(GL_SCISSOR_TEST);
                return drawn;
            };
            const auto drawPlain = [&] { return needsSelf ? drawWith(programKey, true) : drawWith(plainKey); };
            if (!drawScissored(box, [&] { return drawWith(programKey); }))
                return false;
            if (!m_accumulating || box[2] <= 0 || box[3] <= 0) {
                if (!drawPlain())
                    return false;
            } else {
                // An accumulation pass draws with GL_LEQUAL after a depth-only pass (scenePass),
                // so the depth test cannot keep the footprint's pixels: the rest is drawn in
                // the four strips around the footprint instead.
                const std::array<int, 4> r = outer ? *outer : std::array<int, 4> {x, y, width, height};
                const std::array<int, 4> strips[4] = {
                    {r[0], r[1], r[2], box[1] - r[1]},
                    {r[0], box[1] + box[3], r[2], r[1] + r[3] - (box[1] + box[3])},
                    {r[0], box[1], box[0] - r[0], box[3]},
                    {box[0] + box[2], box[1], r[0] + r[2] - (box[0] + box[2]), box[3]}};
                for (const std::array<int, 4> &strip : strips)
                    if (!drawScissored(strip, drawPlain))
                        return false;
            }
        }
    }
    m_gl->glBindVertexArray(0);
    m_gl->glDisable(GL_CULL_FACE);
    m_gl->glFrontFace(GL_CCW);
    m_gl->glUseProgram(0);
    if (m_shadowRawSampler)
        m_gl->glBindSampler(GLuint(kShadowRawUnit), 0);  // the unit's texture reads as before
    m_boundProgram = nullptr;
    return true;
}

void GlRenderer::useProgram(ProgramEntry &entry, const core::Scene &scene, int slotCount,
                            const core::VariantKey &sceneKey)
{
    if (m_boundProgram == &entry)
        return;
    m_boundProgram = &entry;
    m_gl->glUseProgram(entry.id);
    if (!entry.bakedLights)
        setLights(entry, scene, slotCount);
    if (entry.uber) {
        // The scene's own features as runtime values (see phongshading.glsl); its per-type
        // ranges of the light array were set by setLights.
        const GLint flags[4] = {sceneKey.attenuation, sceneKey.spotCone, sceneKey.spotExponent,
                                sceneKey.specular};
        setUniform(entry, "useAttenuation", UniformKind::Int, &flags[0]);
        setUniform(entry, "useSpotCone", UniformKind::Int, &flags[1]);
        setUniform(entry, "useSpotExponent", UniformKind::Int, &flags[2]);
        setUniform(entry, "useSpecular", UniformKind::Int, &flags[3]);
    }
    if (entry.shadows)
        setShadowUniforms(entry, scene, slotCount);
    if (entry.accumulate)
        setUniform(entry, "accumWeight", UniformKind::Float, &m_accumWeight);
    setUniform(entry, "eye", UniformKind::Vec3, glm::value_ptr(m_eye));
    setUniform(entry, "exposure", UniformKind::Float, &m_termExposure);  // term variants only
}

bool GlRenderer::drawOverlays(const core::Scene &scene, const std::vector<OverlayVertex> &lines, int x, int y,
                              int width, int height)
{
    if (lines.empty() || width <= 0 || height <= 0)
        return true;
    const std::string cacheName = std::string(passName(Pass::Overlay)) + ":lines";
    ProgramEntry *entry = cachedProgram(cacheName);
    if (!entry) {
        static const char *vertex = R"(#version 330 core
layout(location = 0) in vec3 position;
layout(location = 1) in vec3 colour;
uniform mat4 viewProjection;
out vec3 lineColour;
void main()
{
    gl_Position = viewProjection * vec4(position, 1.0);
    lineColour = colour;
}
)";
        static const char *fragment = R"(#version 330 core
in vec3 lineColour;
out vec4 fragColour;
void main() { fragColour = vec4(lineColour, 1.0); }
)";
        const Outcome<GLuint> built = buildProgram(m_gl, vertex, fragment);
        const GLuint id = built ? built.value() : 0;
        if (id) {
            m_gl->glGenVertexArrays(1, &m_overlayVao);
            m_gl->glGenBuffers(1, &m_overlayVbo);
            m_gl->glBindVertexArray(m_overlayVao);
            m_gl->glBindBuffer(GL_ARRAY_BUFFER, m_overlayVbo);
            m_gl->glEnableVertexAttribArray(0);
            m_gl->glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(OverlayVertex), nullptr);
            m_gl->glEnableVertexAttribArray(1);
            m_gl->glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, sizeof(OverlayVertex),
                                        reinterpret_cast<const void *>(offsetof(OverlayVertex, colour)));
            m_gl->glBindVertexArray(0);
        } else {
            m_lastError =
                QStringLiteral("overlay program: %1").arg(built.error());  // cached as 0: not rebuilt
        }
        entry = &m_programs[cacheName];
        entry->id = id;
    }
    if (!entry->id)
        return false;
    // Own clip planes: gizmos may lie far outside the objects' depth range, and with the depth
    // test off only the clipping matters, so a wide range costs nothing.
    const double distance = std::max(glm::length(scene.camera.eye - scene.camera.target), 1e-6);
    const glm::mat4 viewProjection(core::projectionMatrix(scene.camera, double(width) / double(height),
                                                          distance * 1e-4, distance * 1e5) *
                                   core::viewMatrix(scene.camera));
    m_gl->glViewport(x, y, width, height);
    m_gl->glDisable(GL_DEPTH_TEST);
    m_gl->glUseProgram(entry->id);
    m_gl->glUniformMatrix4fv(m_gl->glGetUniformLocation(entry->id, "viewProjection"), 1, GL_FALSE,
                             glm::value_ptr(viewProjection));
    m_gl->glBindVertexArray(m_overlayVao);
    m_gl->glBindBuffer(GL_ARRAY_BUFFER, m_overlayVbo);
    m_gl->glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(lines.size() * sizeof(OverlayVertex)), lines.data(),
                       GL_STREAM_DRAW);
    m_gl->glDrawArrays(GL_LINES, 0, GLsizei(lines.size()));
    m_gl->glBindVertexArray(0);
    m_gl->glUseProgram(0);
    m_gl->glEnable(GL_DEPTH_TEST);
    m_lastOverlayVertices += int(lines.size());
    return true;
}

bool GlRenderer::ensureFramebuffers(int width, int height, int samples)
{
    GLint maxSamples = 0;
    m_gl->glGetIntegerv(GL_MAX_SAMPLES, &maxSamples);
    samples = samples > 1 ? std::min(samples, int(maxSamples)) : 0;
    const QSize size(width, height);
    if (m_targets.render && m_targets.render->size() == size && m_targets.samples == samples)
        return true;
    m_targets.render.reset();
    m_targets.resolve.reset();
    QOpenGLFramebufferObjectFormat format;
    format.setAttachment(QOpenGLFramebufferObject::Depth);
    format.setInternalTextureFormat(kFloatFormat);
    format.setSamples(samples);
    m_targets.render = std::make_unique<QOpenGLFramebufferObject>(size, format);
    if (!m_targets.render->isValid()) {
        m_targets.render.reset();
        m_lastError = QStringLiteral("cannot make a %1x%2 float framebuffer with %3 samples")
                          .arg(width)
                          .arg(height)
                          .arg(samples);
        return false;
    }
    if (samples > 1) {
        QOpenGLFramebufferObjectFormat resolveFormat;
        resolveFormat.setAttachment(QOpenGLFramebufferObject::NoAttachment);
        resolveFormat.setInternalTextureFormat(kFloatFormat);
        m_targets.resolve = std::make_unique<QOpenGLFramebufferObject>(size, resolveFormat);
        if (!m_targets.resolve->isValid()) {
            m_targets.render.reset();
            m_targets.resolve.reset();
            m_lastError =
                QStringLiteral("cannot make a %1x%2 float resolve framebuffer").arg(width).arg(height);
            return false;
        }
    }
    m_targets.samples = samples;
    return true;
}

namespace {

/// Whether two option sets draw the same picture (the overlays aside).
bool samePicture(const RenderOptions &a, const RenderOptions &b)
{
    return a.termView == b.termView && a.forcedKey == b.forcedKey && a.layout == b.layout &&
           a.compareObject == b.compareObject && a.compareMaterial == b.compareMaterial &&
           a.cullHidden == b.cullHidden && a.sideByWinding == b.sideByWinding &&
           a.termExposure == b.termExposure &&
           a.shadowMapSize == b.shadowMapSize && a.shadowSamples == b.shadowSamples &&
           // the visibility view shows the selected light's V; the highlight alone is an overlay
           (a.termView != core::TermView::Visibility || a.selectedLight == b.selectedLight);
}

}  // namespace

bool GlRenderer::renderProgressive(const core::Scene &scene, int width, int height,
                                   const RenderOptions &options)
{
    GLint previousFbo = 0;
    m_gl->glGetIntegerv(GL_FRAMEBUFFER_BINDING, &previousFbo);
    ProgressiveState &p = m_progressive;
    const QSize size(width, height);
    if (!p.target || p.target->size() != size) {
        QOpenGLFramebufferObjectFormat format;
        format.setAttachment(QOpenGLFramebufferObject::Depth);
        format.setInternalTextureFormat(kFloatFormat);
        p.target = std::make_unique<QOpenGLFramebufferObject>(size, format);
        p.active = false;
        if (!p.target->isValid()) {
            p.target.reset();
            m_gl->glBindFramebuffer(GL_FRAMEBUFFER, GLuint(previousFbo));
            m_lastError = QStringLiteral("cannot make a %1x%2 float framebuffer").arg(width).arg(height);
            return false;
        }
    }
    if (!p.active || !(p.scene == scene) || !samePicture(p.options, options) || p.width != width ||
        p.height != height || p.meshGeneration != m_meshGeneration) {
        p.active = true;
        p.scene = scene;
        p.options = options;
        p.width = width;
        p.height = height;
        p.meshGeneration = m_meshGeneration;
        p.passes = 0;
        p.total = std::min(options.shadowSamples, 4096);
        p.previewValid = false;
    }
    bool ok = true;
    // Until every pass is in, the view shows the one-pass PCSS picture (what the drag showed),
    // drawn once into p.preview and copied each frame: a mean of the first few passes is a
    // staircase of hard shadows from a few points of the light (rings at the penumbra), which
    // showed for seconds after every drag. The converged mean replaces it in one step.
    if (p.passes < p.total && !p.previewValid) {
        if (!p.preview || p.preview->size() != size) {
            QOpenGLFramebufferObjectFormat format;
            format.setAttachment(QOpenGLFramebufferObject::Depth);
            format.setInternalTextureFormat(GL_RGBA8);  // as the window's own framebuffer
            p.preview = std::make_unique<QOpenGLFramebufferObject>(size, format);
        }
        if (p.preview->isValid()) {
            RenderOptions previewOptions = options;
            previewOptions.overlays = false;
            previewOptions.softShadows = RenderOptions::SoftShadows::Pcss;
            // The drag's programs: a baked one if it is there, no new compile for a preview.
            if (previewOptions.bake != RenderOptions::Bake::Off)
                previewOptions.bake = RenderOptions::Bake::IfReady;
            p.preview->bind();
            ok = render(scene, width, height, previewOptions);
            m_gl->glBindFramebuffer(GL_FRAMEBUFFER, GLuint(previousFbo));
            p.previewValid = ok;
        }
    }
    if (p.passes < p.total) {
        // The passes of renderToImage's accumulation (weight 1 each: the mean is Σ / passes),
        // a few per frame, uniforms only (no baked compile stalls a frame).
        RenderOptions passOptions = options;
        passOptions.overlays = false;
        passOptions.softShadows = RenderOptions::SoftShadows::Accumulated;
        passOptions.bake = RenderOptions::Bake::Off;
        p.target->bind();
        m_accumulating = true;
        m_shadowSampleCount = p.total;
        m_accumWeight = 1.0f;
        QElapsedTimer timer;
        timer.start();
        do {
            m_shadowSample = p.passes;
            ok = render(scene, width, height, passOptions);
            ++p.passes;
        } while (ok && p.passes < p.total && double(timer.nsecsElapsed()) / 1e6 < kProgressiveBudgetMs);
        m_accumulating = false;
        m_shadowSample = -1;
        m_shadowSampleCount = 0;
        m_gl->glBindFramebuffer(GL_FRAMEBUFFER, GLuint(previousFbo));
        if (!ok) {
            p.active = false;
            return false;
        }
    }
    m_lastAccumulatedPasses = p.passes;
    const Frame frame {scene, width, height, options,
                       viewRects(options.layout, width, height, options.termView)};
    if (p.passes < p.total && p.previewValid) {
        m_gl->glBindFramebuffer(GL_READ_FRAMEBUFFER, p.preview->handle());
        m_gl->glBindFramebuffer(GL_DRAW_FRAMEBUFFER, GLuint(previousFbo));
        m_gl->glDisable(GL_SCISSOR_TEST);
        m_gl->glBlitFramebuffer(0, 0, width, height, 0, 0, width, height, GL_COLOR_BUFFER_BIT, GL_NEAREST);
        m_gl->glBindFramebuffer(GL_FRAMEBUFFER, GLuint(previousFbo));
        m_gl->glViewport(0, 0, width, height);
        ok = overlayPass(frame);
        m_gl->glViewport(0, 0, width, height);
        return ok;
    }

    // Resolve: the mean of the passes, clamped, encoded and laid over the background by the
    // coverage, as renderToImage does on the CPU.
    const std::string cacheName = std::string(passName(Pass::Scene)) + ":resolve";
    ProgramEntry *entry = cachedProgram(cacheName);
    if (!entry) {
        static const char *vertex = R"(#version 330 core
void main()
{
    vec2 p = vec2(float((gl_VertexID & 1) * 4 - 1), float((gl_VertexID >> 1) * 4 - 1));
    gl_Position = vec4(p, 0.0, 1.0);
}
)";
        static const char *fragment = R"(#version 330 core
uniform sampler2D sums;
uniform float passes;
uniform vec3 background;
uniform int srgb;
out vec4 fragColor;
float encode(float x)
{
    float c = clamp(x, 0.0, 1.0);
    return srgb != 0 ? (c <= 0.0031308 ? 12.92 * c : 1.055 * pow(c, 1.0 / 2.4) - 0.055) : c;
}
void main()
{
    vec4 s = texelFetch(sums, ivec2(gl_FragCoord.xy), 0);
    float a = clamp(s.a / passes, 0.0, 1.0);
    vec3 mean = s.a > 0.0 ? s.rgb / s.a : vec3(0.0);
    fragColor = vec4(a * vec3(encode(mean.r), encode(mean.g), encode(mean.b)) + (1.0 - a) * background, a);
}
)";
        const Outcome<GLuint> built = buildProgram(m_gl, vertex, fragment);
        const GLuint id = built ? built.value() : 0;
        ++m_counters.programBuilds;
        if (!id)
            m_lastError = QStringLiteral("resolve program: %1").arg(built.error());
        entry = &m_programs[cacheName];
        entry->id = id;
        if (id && !m_resolveVao)
            m_gl->glGenVertexArrays(1, &m_resolveVao);
    }
    if (!entry->id)
        return false;
    m_gl->glViewport(0, 0, width, height);
    m_gl->glDisable(GL_SCISSOR_TEST);
    m_gl->glDisable(GL_BLEND);
    m_gl->glDisable(GL_DEPTH_TEST);
    m_gl->glDisable(GL_CULL_FACE);
    m_gl->glUseProgram(entry->id);
    const GLint unit = 0;
    const GLfloat passes = GLfloat(std::max(p.passes, 1));
    const glm::vec3 bg = encodedBackground(scene);
    const GLint srgb = scene.encoding == core::Encoding::Srgb ? 1 : 0;
    setUniform(*entry, "sums", UniformKind::Int, &unit);
    setUniform(*entry, "passes", UniformKind::Float, &passes);
    setUniform(*entry, "background", UniformKind::Vec3, glm::value_ptr(bg));
    setUniform(*entry, "srgb", UniformKind::Int, &srgb);
    m_gl->glActiveTexture(GL_TEXTURE0);
    m_gl->glBindTexture(GL_TEXTURE_2D, p.target->texture());
    m_gl->glBindVertexArray(m_resolveVao);
    m_gl->glDrawArrays(GL_TRIANGLES, 0, 3);
    m_gl->glBindVertexArray(0);
    m_gl->glBindTexture(GL_TEXTURE_2D, 0);
    m_gl->glUseProgram(0);
    m_gl->glEnable(GL_DEPTH_TEST);
    ok = overlayPass(frame);
    m_gl->glViewport(0, 0, width, height);
    return ok;
}

core::Image GlRenderer::renderToImage(const core::Scene &scene, int width, int height, int samples,
                                      const RenderOptions &options)
{
    if (!m_initialized) {
        m_lastError = QStringLiteral("renderer not initialized");
        return {};
    }
    GLint maxSize = 0;
    m_gl->glGetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &maxSize);
    if (width <= 0 || height <= 0 || width > maxSize || height > maxSize) {
        m_lastError = QStringLiteral("image size %1x%2 outside 1..%3").arg(width).arg(height).arg(maxSize);
        return {};
    }
    GLint previousFbo = 0;
    std::array<GLint, 4> previousViewport {};
    m_gl->glGetIntegerv(GL_FRAMEBUFFER_BINDING, &previousFbo);
    m_gl->glGetIntegerv(GL_VIEWPORT, previousViewport.data());
    const auto restore = [&] {
        m_gl->glBindFramebuffer(GL_FRAMEBUFFER, GLuint(previousFbo));
        m_gl->glViewport(previousViewport[0], previousViewport[1], previousViewport[2], previousViewport[3]);
    };

    if (!ensureFramebuffers(width, height, samples)) {
        restore();
        return {};
    }
    m_targets.render->bind();
    // Finite lights, converged: the picture from `shadowSamples` points of each such light,
    // averaged in linear light before the clamp (V enters the sum linearly, so the mean of
    // the passes is the picture with the mean V), then clamped and encoded below.
    const bool accumulate = options.softShadows == RenderOptions::SoftShadows::Accumulated &&
                            !options.overlays && options.shadowSamples > 1 &&
                            core::variantKeyFor(scene, core::TermView::Combined, &objectMeshes()).softShadows;
    bool ok = true;
    m_lastAccumulatedPasses = 1;
    if (accumulate) {
        m_accumulating = true;
        m_shadowSampleCount = std::min(options.shadowSamples, 4096);
        m_accumWeight = 1.0f / float(m_shadowSampleCount);
        for (int k = 0; k < m_shadowSampleCount && ok; ++k) {
            m_shadowSample = k;
            ok = render(scene, width, height, options);
        }
        m_lastAccumulatedPasses = m_shadowSampleCount;
        m_accumulating = false;
        m_shadowSample = -1;
        m_shadowSampleCount = 0;
    } else {
        ok = render(scene, width, height, options);
    }
    QOpenGLFramebufferObject *source = m_targets.render.get();
    if (ok && m_targets.resolve) {
        QOpenGLFramebufferObject::blitFramebuffer(m_targets.resolve.get(), m_targets.render.get(),
                                                  GL_COLOR_BUFFER_BIT, GL_NEAREST);
        source = m_targets.resolve.get();
    }
    core::Image image;
    if (ok) {
        source->bind();
        std::vector<float> rows(size_t(width) * size_t(height) * 4);
        m_gl->glPixelStorei(GL_PACK_ALIGNMENT, 4);
        m_gl->glReadPixels(0, 0, width, height, GL_RGBA, GL_FLOAT, rows.data());
        image = core::Image(width, height);
        const size_t rowFloats = size_t(width) * 4;
        for (int j = 0; j < height; ++j)  // GL's row 0 is the bottom
            std::copy_n(rows.data() + size_t(height - 1 - j) * rowFloats, rowFloats,
                        image.rgba.data() + size_t(j) * rowFloats);
        if (accumulate) {
            // Each pixel holds Σ w·(colour, 1) over its covered samples: the coverage a and
            // a times the mean linear colour. Clamp and encode the mean, then lay it over the
            // encoded background by the coverage (a multisampled edge mixes as the one-pass
            // image does, up to encoding the mean instead of meaning the encoded samples).
            const glm::vec3 bg = encodedBackground(scene);
            for (size_t p = 0; p < size_t(width) * size_t(height); ++p) {
                float *px = image.rgba.data() + p * 4;
                const double a = std::clamp(double(px[3]), 0.0, 1.0);
                for (int c = 0; c < 3; ++c) {
                    const double mean = a > 0.0 ? double(px[c]) / double(px[3]) : 0.0;
                    px[c] = float(a * core::encodeChannel(mean, scene.encoding) + (1.0 - a) * double(bg[c]));
                }
                px[3] = float(a);
            }
        }
    }
    restore();
    return image;
}

// ---- shadow maps (CONTRACT §4; docs/shadows.md "The GL side") ----

GlRenderer::ProgramEntry *GlRenderer::shadowProgram()
{
    const std::string cacheName = std::string(passName(Pass::Shadow)) + ":metric";
    if (ProgramEntry *cached = cachedProgram(cacheName))
        return cached->id ? cached : nullptr;
    // Each texel: the caster's metric (|p − origin| from an eye, or dot(p, s) along a sun's
    // travel direction s) as the depth (m − m0) / range (ShadowMapPlan::depthOffset/Range),
    // nearest wins. The world position is the scene pass's (modelMatrix · position in float),
    // so a receiver compares like with like.
    static const char *vertex = R"(#version 330 core
layout(location = 0) in vec3 position;
uniform mat4 modelMatrix;
uniform mat4 layerMatrix;
out vec3 worldPosition;
void main()
{
    worldPosition = (modelMatrix * vec4(position, 1.0)).xyz;
    gl_Position = layerMatrix * vec4(worldPosition, 1.0);
}
)";
    static const char *fragment = R"(#version 330 core
in vec3 worldPosition;
uniform vec3 origin;
uniform int ortho;
uniform vec2 depthMap;  // (m0, 1 / range)
void main()
{
    float metric = ortho != 0 ? dot(worldPosition, origin) : length(worldPosition - origin);
    gl_FragDepth = clamp((metric - depthMap.x) * depthMap.y, 0.0, 1.0);
}
)";
    const Outcome<GLuint> built = buildProgram(m_gl, vertex, fragment);
    const GLuint id = built ? built.value() : 0;
    if (!id)  // cached as 0: not rebuilt every frame
        m_lastError = QStringLiteral("shadow program: %1").arg(built.error());
    ++m_counters.programBuilds;
    ProgramEntry &entry = m_programs[cacheName];
    entry.id = id;
    return id ? &entry : nullptr;
}

void GlRenderer::releaseShadowMaps()
{
    if (m_gl) {
        if (m_shadowTexture)
            m_gl->glDeleteTextures(1, &m_shadowTexture);
        if (m_shadowRawSampler)
            m_gl->glDeleteSamplers(1, &m_shadowRawSampler);
        if (m_shadowFbo)
            m_gl->glDeleteFramebuffers(1, &m_shadowFbo);
    }
    m_shadowTexture = m_shadowRawSampler = m_shadowFbo = 0;
    m_shadowTextureSize = m_shadowTextureLayers = 0;
    m_shadowCache.clear();
    m_shadowPlans.clear();
    m_anyShadowMap = m_anySoftShadowMap = false;
}

bool GlRenderer::shadowPass(const Frame &frame)
{
    const core::Scene &scene = frame.scene;
    m_anyShadowMap = m_anySoftShadowMap = false;
    m_shadowPlans.assign(scene.lights.size(), ShadowMapPlan {});
    m_shadowCache.resize(scene.lights.size());
    const bool anyShadowed = std::any_of(scene.lights.begin(), scene.lights.end(), [](const core::Light &l) {
        return l.enabled && l.shadows && core::usesField(l.type, core::kFieldShadows);
    });
    if (!anyShadowed || scene.objects.empty())
        return true;

    // Receivers in view, and every object's bounding sphere.
    const size_t n = scene.objects.size();
    std::vector<core::BoundingSphere> spheres(n);
    std::vector<bool> inView(n, false);
    const double aspect = double(frame.width) / double(std::max(frame.height, 1));
    for (size_t i = 0; i < n; ++i) {
        const auto b = core::worldBoundingSphere(scene.objects[i], core::meshAt(objectMeshes(), i));
        if (!b)
            continue;
        spheres[i] = *b;
        inView[i] = sphereInView(scene.camera, aspect, *b);
    }
    const int size = std::clamp(frame.options.shadowMapSize, 16, 8192);
    int layers = 0;
    for (size_t li = 0; li < scene.lights.size(); ++li) {
        const core::Light &light = scene.lights[li];
        if (!light.enabled || !light.shadows || !core::usesField(light.type, core::kFieldShadows)) {
            m_shadowCache[li].reset();
            continue;
        }
        const std::vector<int> casters = core::shadowCasters(scene, light, &objectMeshes(), &inView);
        const bool soft = core::hasSoftShadows(light);
        const int sample = soft && m_accumulating ? m_shadowSample : -1;
        const int count = soft && m_accumulating ? m_shadowSampleCount : 0;
        ShadowMapPlan plan = planShadowMap(light, casters, spheres, size, sample, count);
        if (plan.kind == ShadowMapKind::None || layers + int(plan.layers.size()) > kMaxShadowLayers) {
            if (plan.kind != ShadowMapKind::None)
                m_lastError = QStringLiteral("more than %1 shadow-map layers: light %2 drawn unshadowed")
                                  .arg(kMaxShadowLayers)
                                  .arg(li);
            m_shadowCache[li].reset();
            continue;
        }
        plan.firstLayer = layers;
        layers += int(plan.layers.size());
        m_shadowPlans[li] = std::move(plan);
    }
    if (layers == 0)
        return true;

    GLint previousFbo = 0;
    std::array<GLint, 4> previousViewport {};
    m_gl->glGetIntegerv(GL_FRAMEBUFFER_BINDING, &previousFbo);
    m_gl->glGetIntegerv(GL_VIEWPORT, previousViewport.data());
    if (!m_shadowFbo || m_shadowTextureSize != size || m_shadowTextureLayers < layers) {
        // New storage: every map is drawn again (the cache goes), the plans above stay.
        std::vector<ShadowMapPlan> plans = std::move(m_shadowPlans);
        releaseShadowMaps();
        m_shadowPlans = std::move(plans);
        m_shadowCache.resize(scene.lights.size());
        m_gl->glGenTextures(1, &m_shadowTexture);
        // A depth texture: the scene pass's compares are the hardware's (GL_LINEAR: the
        // bilinear weights of 2 × 2 compares in one fetch); the raw sampler reads the values.
        m_gl->glBindTexture(GL_TEXTURE_2D_ARRAY, m_shadowTexture);
        m_gl->glTexImage3D(GL_TEXTURE_2D_ARRAY, 0, GL_DEPTH_COMPONENT32F, size, size, layers, 0,
                           GL_DEPTH_COMPONENT, GL_FLOAT, nullptr);
        m_gl->glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
        m_gl->glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
        m_gl->glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_MAX_LEVEL, 0);
        m_gl->glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
        m_gl->glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
        m_gl->glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_COMPARE_MODE, GL_COMPARE_REF_TO_TEXTURE);
        m_gl->glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_COMPARE_FUNC, GL_LEQUAL);
        m_gl->glBindTexture(GL_TEXTURE_2D_ARRAY, 0);
        m_gl->glGenSamplers(1, &m_shadowRawSampler);
        m_gl->glSamplerParameteri(m_shadowRawSampler, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
        m_gl->glSamplerParameteri(m_shadowRawSampler, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
        m_gl->glSamplerParameteri(m_shadowRawSampler, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
        m_gl->glSamplerParameteri(m_shadowRawSampler, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
        m_gl->glSamplerParameteri(m_shadowRawSampler, GL_TEXTURE_COMPARE_MODE, GL_NONE);
        m_gl->glGenFramebuffers(1, &m_shadowFbo);
        m_gl->glBindFramebuffer(GL_FRAMEBUFFER, m_shadowFbo);
        m_gl->glFramebufferTextureLayer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, m_shadowTexture, 0, 0);
        m_gl->glDrawBuffer(GL_NONE);
        m_gl->glReadBuffer(GL_NONE);
        const GLenum status = m_gl->glCheckFramebufferStatus(GL_FRAMEBUFFER);
        m_gl->glBindFramebuffer(GL_FRAMEBUFFER, GLuint(previousFbo));
        if (status != GL_FRAMEBUFFER_COMPLETE) {
            m_lastError =
                QStringLiteral("cannot make a %1x%1 shadow-map array of %2 layers").arg(size).arg(layers);
            releaseShadowMaps();
            m_shadowPlans.assign(scene.lights.size(), ShadowMapPlan {});
            return false;
        }
        m_shadowTextureSize = size;
        m_shadowTextureLayers = layers;
    }

    ProgramEntry *entry = shadowProgram();
    if (!entry)
        return false;
    bool bound = false;
    for (size_t li = 0; li < scene.lights.size(); ++li) {
        const ShadowMapPlan &plan = m_shadowPlans[li];
        if (plan.kind == ShadowMapKind::None)
            continue;
        m_anyShadowMap = true;
        m_anySoftShadowMap = m_anySoftShadowMap || plan.size > 0.0;
        // What the layers would be drawn from; equal to the last drawing: nothing to do.
        ShadowSignature sig;
        sig.light = scene.lights[li];
        sig.light.name.clear();
        sig.light.intensity = core::Color(0.0);  // V does not depend on these
        for (int c : plan.casters) {
            core::Object o = scene.objects[size_t(c)];
            o.name.clear();
            o.material = {};
            o.materialRef.clear();
            sig.casters.emplace_back(c, std::move(o));
        }
        const bool soft = plan.size > 0.0;
        sig.sample = soft && m_accumulating ? m_shadowSample : -1;
        sig.count = soft && m_accumulating ? m_shadowSampleCount : 0;
        sig.size = size;
        sig.firstLayer = plan.firstLayer;
        sig.meshGeneration = m_meshGeneration;
        if (m_shadowCache[li] && *m_shadowCache[li] == sig)
            continue;
        if (!bound) {
            m_gl->glBindFramebuffer(GL_FRAMEBUFFER, m_shadowFbo);
            m_gl->glViewport(0, 0, size, size);
            m_gl->glDisable(GL_BLEND);
            m_gl->glDisable(GL_SCISSOR_TEST);
            m_gl->glDisable(GL_CULL_FACE);  // both faces: the nearest surface, whichever side
            m_gl->glEnable(GL_DEPTH_TEST);
            m_gl->glDepthFunc(GL_LESS);
            m_gl->glDepthMask(GL_TRUE);
            m_gl->glUseProgram(entry->id);
            bound = true;
        }
        const glm::vec3 origin(plan.origin);
        const GLint ortho = plan.kind == ShadowMapKind::Ortho ? 1 : 0;
        const GLfloat depthMap[2] = {GLfloat(plan.depthOffset), GLfloat(1.0 / plan.depthRange)};
        setUniform(*entry, "origin", UniformKind::Vec3, glm::value_ptr(origin));
        setUniform(*entry, "ortho", UniformKind::Int, &ortho);
        setUniform(*entry, "depthMap", UniformKind::Vec2, depthMap);
        for (size_t layer = 0; layer < plan.layers.size(); ++layer) {
            m_gl->glFramebufferTextureLayer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, m_shadowTexture, 0,
                                            GLint(plan.firstLayer + int(layer)));
            m_gl->glClear(GL_DEPTH_BUFFER_BIT);  // 1: no caster
            const glm::mat4 layerMatrix(plan.layers[layer]);
            setUniform(*entry, "layerMatrix", UniformKind::Mat4, glm::value_ptr(layerMatrix));
            for (int c : plan.casters) {
                const core::Object &o = scene.objects[size_t(c)];
                const GpuMesh *mesh = meshFor(size_t(c), o);
                if (!mesh)
                    continue;
                const glm::dmat4 model = core::modelMatrix(o.transform);
                const glm::mat4 modelF(model);
                setUniform(*entry, "modelMatrix", UniformKind::Mat4, glm::value_ptr(modelF));
                // A closed convex builtin (sphere, cube) by its faces turned away from the light
                // only: they lie behind its lit side along every ray from the light, so it never
                // hides that side from itself, and its outline (its shadow) is the same.
                const double det = glm::determinant(glm::dmat3(model));
                const bool backOnly =
                    core::isClosedConvexBuiltin(o) && mesh->cullable && std::isfinite(det) && det != 0.0;
                if (backOnly) {
                    m_gl->glEnable(GL_CULL_FACE);
                    m_gl->glFrontFace(mesh->outward == (det > 0.0) ? GL_CCW : GL_CW);
                    m_gl->glCullFace(GL_FRONT);
                } else {
                    m_gl->glDisable(GL_CULL_FACE);
                }
                m_gl->glBindVertexArray(mesh->vao);
                m_gl->glDrawElements(GL_TRIANGLES, mesh->indexCount, GL_UNSIGNED_INT, nullptr);
            }
            ++m_counters.shadowMapRenders;
        }
        m_shadowCache[li] = std::move(sig);
    }
    if (bound) {
        m_gl->glDisable(GL_CULL_FACE);
        m_gl->glFrontFace(GL_CCW);
        m_gl->glCullFace(GL_BACK);
        m_gl->glBindVertexArray(0);
        m_gl->glUseProgram(0);
        m_gl->glBindFramebuffer(GL_FRAMEBUFFER, GLuint(previousFbo));
        m_gl->glViewport(previousViewport[0], previousViewport[1], previousViewport[2], previousViewport[3]);
    }
    return true;
}

void GlRenderer::setShadowUniforms(ProgramEntry &entry, const core::Scene &scene, int slotCount)
{
    // Per light in the GPU's order (core::gpuLights: grouped by type in table order, scene
    // order within a type, enabled only).
    std::vector<GLfloat> a(size_t(std::max(slotCount, 1)) * 4, 0.0f), b(a.size(), 0.0f),
        c(size_t(std::max(slotCount, 1)) * 2, 0.0f);
    int g = 0;
    for (const core::LightTypeInfo &info : core::lightTypes())
        for (size_t li = 0; li < scene.lights.size(); ++li) {
            const core::Light &light = scene.lights[li];
            if (!light.enabled || light.type != info.type)
                continue;
            if (g >= slotCount)
                break;
            if (li < m_shadowPlans.size() && m_shadowPlans[li].kind != ShadowMapKind::None) {
                const ShadowMapPlan &plan = m_shadowPlans[li];
                GLfloat *pa = &a[size_t(g) * 4];
                GLfloat *pb = &b[size_t(g) * 4];
                pa[0] = GLfloat(int(plan.kind));
                pa[1] = GLfloat(plan.firstLayer);
                pa[2] = GLfloat(plan.texel);
                pa[3] = GLfloat(plan.size);
                pb[0] = GLfloat(plan.origin.x);
                pb[1] = GLfloat(plan.origin.y);
                pb[2] = GLfloat(plan.origin.z);
                pb[3] = GLfloat(plan.nearMetric);
                c[size_t(g) * 2] = GLfloat(plan.depthOffset);
                c[size_t(g) * 2 + 1] = GLfloat(1.0 / plan.depthRange);
            }
            ++g;
        }
    std::vector<GLfloat> matrices(size_t(kMaxShadowLayers) * 16, 0.0f);
    for (const ShadowMapPlan &plan : m_shadowPlans)
        for (size_t layer = 0; layer < plan.layers.size(); ++layer) {
            const glm::mat4 m(plan.layers[layer]);
            std::copy_n(glm::value_ptr(m), 16, matrices.data() + size_t(plan.firstLayer + int(layer)) * 16);
        }
    setUniform(entry, "shadowParamA", UniformKind::Vec4, a.data(), slotCount);
    setUniform(entry, "shadowParamB", UniformKind::Vec4, b.data(), slotCount);
    setUniform(entry, "shadowParamC", UniformKind::Vec2, c.data(), slotCount);
    setUniform(entry, "shadowMatrix", UniformKind::Mat4, matrices.data(), kMaxShadowLayers);
    // An accumulated pass stands for 1/N of the light: it filters over the penumbra of a part of
    // size κ/√N of it (shadows.glsl; κ = 1.5, the figures in docs/shadows.md).
    const GLfloat subLight = m_accumulating && m_shadowSampleCount > 0
                                 ? GLfloat(kShadowSubLightScale / std::sqrt(double(m_shadowSampleCount)))
                                 : 0.0f;
    setUniform(entry, "shadowSubLight", UniformKind::Float, &subLight);
    const GLint units[2] = {kShadowTextureUnit, kShadowRawUnit};
    setUniform(entry, "shadowMaps", UniformKind::Int, &units[0]);
    setUniform(entry, "shadowDepths", UniformKind::Int, &units[1]);
    // One texture on two units: compared (its own state) and raw (the sampler object's).
    m_gl->glActiveTexture(GL_TEXTURE0 + kShadowTextureUnit);
    m_gl->glBindTexture(GL_TEXTURE_2D_ARRAY, m_shadowTexture);
    m_gl->glActiveTexture(GL_TEXTURE0 + kShadowRawUnit);
    m_gl->glBindTexture(GL_TEXTURE_2D_ARRAY, m_shadowTexture);
    m_gl->glBindSampler(GLuint(kShadowRawUnit), m_shadowRawSampler);
    m_gl->glActiveTexture(GL_TEXTURE0);
}

void GlRenderer::releaseResources()
{
    if (!m_initialized)
        return;
    for (auto &entry : m_builtinMeshes)
        freeMesh(entry.second);
    m_builtinMeshes.clear();
    for (auto &entry : m_fileMeshes)
        freeMesh(entry.second.gpu);
    m_fileMeshes.clear();
    m_staleFileMeshes.clear();
    m_compiler.reset();  // its thread deletes the programs nobody took
    for (auto &entry : m_programs)
        if (entry.second.id)
            m_gl->glDeleteProgram(entry.second.id);
    m_programs.clear();
    if (m_overlayVao)
        m_gl->glDeleteVertexArrays(1, &m_overlayVao);
    if (m_overlayVbo)
        m_gl->glDeleteBuffers(1, &m_overlayVbo);
    m_overlayVao = m_overlayVbo = 0;
    if (m_lightUbo)
        m_gl->glDeleteBuffers(1, &m_lightUbo);
    m_lightUbo = 0;
    m_lightUboContents.clear();
    m_lightUboValid = false;
    m_targets.render.reset();
    m_targets.resolve.reset();
    m_targets.samples = 0;
    m_progressive = ProgressiveState {};
    if (m_resolveVao)
        m_gl->glDeleteVertexArrays(1, &m_resolveVao);
    m_resolveVao = 0;
    releaseShadowMaps();
    m_initialized = false;
    m_gl = nullptr;
}

}  // namespace ui
