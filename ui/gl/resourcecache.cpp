#include "ui/gl/resourcecache.h"

#include "core/model/bakedconstants.h"

#include <QElapsedTimer>
#include <QFile>
#include <QOffscreenSurface>
#include <QOpenGLContext>
#include <QOpenGLVersionFunctionsFactory>
#include <QThread>

#include <algorithm>
#include <condition_variable>
#include <cstring>
#include <deque>
#include <mutex>
#include <set>
#include <utility>

namespace ui {

namespace {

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

}  // namespace

bool isUberKey(const core::VariantKey &key)
{
    const int n = key.lightCounts[0];
    return key.attenuation && key.spotCone && key.spotExponent && key.specular && key.steepPower &&
           key.extremeGeometry && n >= 1 &&
           std::all_of(key.lightCounts.begin(), key.lightCounts.end(), [n](int c) { return c == n; });
}

QByteArray shaderResource(const char *name)
{
    QFile f(QStringLiteral(":/shaders/") + QLatin1String(name));
    if (!f.open(QIODevice::ReadOnly))
        return {};
    return f.readAll();
}

namespace {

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
/// thread sees it complete. The GUI thread takes the results in ResourceCache::beginFrame.
class ResourceCache::BackgroundCompiler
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

ResourceCache::ResourceCache() = default;
ResourceCache::~ResourceCache() = default;

void ResourceCache::beginFrame()
{
    ++m_frameCounter;
    adoptBackgroundBuilds();  // a baked program finished since the last frame is used now
    freeUnheldTextures();
}

namespace {

// GL_EXT_texture_filter_anisotropic's enums, the same values as GL 4.6's
// GL_TEXTURE_MAX_ANISOTROPY and GL_MAX_TEXTURE_MAX_ANISOTROPY (ARB_texture_filter_anisotropic).
constexpr GLenum kTextureMaxAnisotropy = 0x84FE;
constexpr GLenum kMaxTextureMaxAnisotropy = 0x84FF;

}  // namespace

float ResourceCache::maxAnisotropy()
{
    if (m_maxAnisotropy > 0.0f)
        return m_maxAnisotropy;
    m_maxAnisotropy = 1.0f;
    const QOpenGLContext *ctx = QOpenGLContext::currentContext();
    if (m_gl && ctx &&
        (ctx->hasExtension("GL_EXT_texture_filter_anisotropic") ||
         ctx->hasExtension("GL_ARB_texture_filter_anisotropic") || ctx->format().version() >= qMakePair(4, 6))) {
        GLfloat most = 1.0f;
        m_gl->glGetFloatv(kMaxTextureMaxAnisotropy, &most);
        m_maxAnisotropy = std::max(1.0f, most);
    }
    return m_maxAnisotropy;
}

unsigned ResourceCache::textureSampler(RenderOptions::TextureFilter filter)
{
    const size_t k = size_t(filter);
    if (m_textureSamplers[k])
        return m_textureSamplers[k];
    GLuint s = 0;
    m_gl->glGenSamplers(1, &s);
    m_gl->glSamplerParameteri(s, GL_TEXTURE_WRAP_S, GL_REPEAT);
    m_gl->glSamplerParameteri(s, GL_TEXTURE_WRAP_T, GL_REPEAT);
    m_gl->glSamplerParameteri(s, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    m_gl->glSamplerParameteri(s, GL_TEXTURE_MIN_FILTER,
                              filter == RenderOptions::TextureFilter::Bilinear ? GL_LINEAR : GL_LINEAR_MIPMAP_LINEAR);
    if (filter == RenderOptions::TextureFilter::Anisotropic && maxAnisotropy() > 1.0f)
        m_gl->glSamplerParameterf(s, kTextureMaxAnisotropy, maxAnisotropy());
    m_textureSamplers[k] = s;
    return s;
}

unsigned ResourceCache::textureFor(const core::TextureHandle &texture, core::Encoding encoding)
{
    const bool white = !texture || texture->empty();
    if (white && m_whiteTexture)
        return m_whiteTexture;
    if (!white) {
        auto found = m_textures.find({texture.get(), encoding});
        if (found != m_textures.end())
            return found->second.id;
    }
    static const std::uint8_t kWhite[3] = {255, 255, 255};
    const int w = white ? 1 : texture->width, h = white ? 1 : texture->height;
    // The upload binds on the active unit: what was bound there is put back afterwards.
    GLint bound = 0;
    m_gl->glGetIntegerv(GL_TEXTURE_BINDING_2D, &bound);
    GLuint id = 0;
    m_gl->glGenTextures(1, &id);
    m_gl->glBindTexture(GL_TEXTURE_2D, id);
    GLint alignment = 4;
    m_gl->glGetIntegerv(GL_UNPACK_ALIGNMENT, &alignment);
    m_gl->glPixelStorei(GL_UNPACK_ALIGNMENT, 1);  // rows of 3·W bytes
    m_gl->glTexImage2D(GL_TEXTURE_2D, 0, encoding == core::Encoding::Srgb ? GL_SRGB8 : GL_RGB8, w, h, 0, GL_RGB,
                       GL_UNSIGNED_BYTE, white ? kWhite : texture->rgb.data());
    m_gl->glPixelStorei(GL_UNPACK_ALIGNMENT, alignment);
    m_gl->glGenerateMipmap(GL_TEXTURE_2D);
    m_gl->glBindTexture(GL_TEXTURE_2D, GLuint(bound));
    if (white)
        return m_whiteTexture = id;
    m_textures[{texture.get(), encoding}] = GpuTexture {texture, id};
    return id;
}

void ResourceCache::freeUnheldTextures()
{
    for (auto it = m_textures.begin(); it != m_textures.end();) {
        if (it->second.texture.use_count() == 1) {  // only this cache holds it
            m_gl->glDeleteTextures(1, &it->second.id);
            it = m_textures.erase(it);
        } else {
            ++it;
        }
    }
}

Outcome<> ResourceCache::setBackgroundCompile(std::function<void()> ready)
{
    m_compiler.reset();
    QOpenGLContext *ctx = QOpenGLContext::currentContext();
    if (!m_gl || !ctx)
        return Failure {QStringLiteral("renderer not initialized")};
    auto compiler = std::make_unique<BackgroundCompiler>();
    if (Outcome<> started = compiler->start(ctx, std::move(ready)); !started)
        return started;
    m_compiler = std::move(compiler);
    return {};
}

int ResourceCache::pendingBackgroundCompiles() const
{
    return m_compiler ? m_compiler->pendingCount() : 0;
}

void ResourceCache::adoptBackgroundBuilds()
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

void ResourceCache::evictBakedPrograms()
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

const core::MeshList &ResourceCache::objectMeshes() const
{
    static const core::MeshList none;
    return m_meshSet ? *m_meshSet : none;
}

void ResourceCache::setObjectMeshes(core::MeshSet meshes)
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

void ResourceCache::setUniform(ProgramEntry &entry, const char *name, UniformKind kind, const void *data,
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

QByteArray sceneShaderSource(const core::VariantKey &key, bool fragmentStage, bool uber, const std::string &baked,
                             bool accumulate, bool selfOnly, const std::string &shadowDefines)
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
        src += QByteArray::fromStdString(shadowDefines);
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
    src += shaderResource("phongshading.glsl");
    src += "\n#line 1 3\n";  // shadows.glsl: empty without HAS_SHADOWS
    src += shaderResource("shadows.glsl");
    src += "\n#line 1 2\n";
    src += shaderResource(fragmentStage ? "phong.frag" : "phong.vert");
    return src;
}

ProgramEntry *ResourceCache::cachedProgram(const std::string &name)
{
    auto it = m_programs.find(name);
    return it == m_programs.end() ? nullptr : &it->second;
}

ProgramEntry ProgramEntry::describing(const core::VariantKey &key, bool uber, const std::string &baked,
                                      bool accumulate)
{
    ProgramEntry entry;
    entry.uber = uber;
    entry.baked = !baked.empty();
    entry.bakedLights = baked.find("#define BAKED_LIGHTS") != std::string::npos;
    entry.shadows = key.shadows;
    entry.accumulate = accumulate;
    return entry;
}

ProgramEntry *ResourceCache::sceneProgram(const core::VariantKey &key, bool uber, const std::string &baked,
                                          RenderOptions::Bake mode, bool accumulate, bool selfOnly,
                                          std::span<const std::string> bakedFallbacks,
                                          const std::string &shadowDefines)
{
    selfOnly = selfOnly && key.softShadows;
    if (accumulate && mode != RenderOptions::Bake::Off)
        mode = RenderOptions::Bake::Now;  // export waits for its program; its fallback would not accumulate
    const std::string name =
        key.name() + (uber ? "+uber" : "") + (accumulate ? "+accum" : "") + (selfOnly ? "+self" : "") +
        (key.shadows && !shadowDefines.empty() ? "\n" + shadowDefines : std::string());
    // A baked program's cache name carries its constants: "scene:NAME\n#define BAKED_…".
    const std::string cacheName =
        std::string("scene:") + name + (baked.empty() ? "" : "\n" + baked);
    const ProgramEntry described = ProgramEntry::describing(key, uber, baked, accumulate);
    // What draws while this baked program is not ready or failed: the first fallback's program
    // (with the same mode, and the rest of the list as its own fallbacks), or without one the
    // uniform program.
    const auto fallback = [&] {
        if (bakedFallbacks.empty())
            return sceneProgram(key, uber, {}, RenderOptions::Bake::Off, accumulate, selfOnly, {}, shadowDefines);
        return sceneProgram(key, uber, bakedFallbacks.front(), mode, accumulate, selfOnly, bakedFallbacks.subspan(1),
                            shadowDefines);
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
        m_compiler->request({cacheName, sceneShaderSource(key, false, uber, baked, accumulate, selfOnly, shadowDefines),
                             sceneShaderSource(key, true, uber, baked, accumulate, selfOnly, shadowDefines), described});
        return fallback();  // which Background requests too when missing
    }
    QElapsedTimer timer;
    timer.start();
    const Outcome<GLuint> built =
        buildProgram(m_gl, sceneShaderSource(key, false, uber, baked, accumulate, selfOnly, shadowDefines),
                     sceneShaderSource(key, true, uber, baked, accumulate, selfOnly, shadowDefines));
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

ProgramEntry *ResourceCache::helperProgram(const std::string &name, const char *vertexFile,
                                           const char *fragmentFile, const char *what, bool counted)
{
    if (ProgramEntry *cached = cachedProgram(name))
        return cached->id ? cached : nullptr;
    const Outcome<GLuint> built = buildProgram(m_gl, shaderResource(vertexFile), shaderResource(fragmentFile));
    const GLuint id = built ? built.value() : 0;
    if (counted)
        ++m_counters.programBuilds;
    if (!id)  // cached as 0: not rebuilt every frame
        m_lastError = QStringLiteral("%1 program: %2").arg(QLatin1String(what), built.error());
    ProgramEntry &entry = m_programs[name];
    entry.id = id;
    return id ? &entry : nullptr;
}

GpuMesh ResourceCache::upload(const core::Mesh &mesh)
{
    GpuMesh g;
    if (mesh.positions.empty() || mesh.indices.empty() || mesh.normals.size() != mesh.positions.size())
        return g;
    static_cast<core::DrawMesh &>(g) = core::prepareDrawMesh(mesh);
    std::vector<std::uint32_t> indices = std::move(g.indices);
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
    if (mesh.hasUvs()) {  // CONTRACT §6: attribute 2, in a buffer of its own
        g.hasUvs = true;
        m_gl->glGenBuffers(1, &g.uvVbo);
        m_gl->glBindBuffer(GL_ARRAY_BUFFER, g.uvVbo);
        m_gl->glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(mesh.uvs.size() * sizeof(glm::vec2)), mesh.uvs.data(),
                           GL_STATIC_DRAW);
        m_gl->glEnableVertexAttribArray(2);
        m_gl->glVertexAttribPointer(2, 2, GL_FLOAT, GL_FALSE, 2 * sizeof(float), nullptr);
    }
    m_gl->glBindVertexArray(0);
    g.indexCount = int(indices.size());
    if (!g.runs.empty()) {
        // The scene pass lists the triangles of the runs it keeps per frame into a buffer of its
        // own, drawn through a second vertex array over the same vertices.
        m_gl->glGenVertexArrays(1, &g.listVao);
        m_gl->glBindVertexArray(g.listVao);
        m_gl->glBindBuffer(GL_ARRAY_BUFFER, g.vbo);
        m_gl->glEnableVertexAttribArray(0);
        m_gl->glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float), nullptr);
        m_gl->glEnableVertexAttribArray(1);
        m_gl->glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float),
                                    reinterpret_cast<const void *>(3 * sizeof(float)));
        if (g.uvVbo) {
            m_gl->glBindBuffer(GL_ARRAY_BUFFER, g.uvVbo);
            m_gl->glEnableVertexAttribArray(2);
            m_gl->glVertexAttribPointer(2, 2, GL_FLOAT, GL_FALSE, 2 * sizeof(float), nullptr);
        }
        m_gl->glBindVertexArray(0);
        indices.resize(size_t(g.mainCount));
        g.indices = std::move(indices);
    }
    ++m_counters.meshUploads;
    return g;
}

void ResourceCache::freeMesh(GpuMesh &mesh)
{
    if (mesh.vao)
        m_gl->glDeleteVertexArrays(1, &mesh.vao);
    if (mesh.vbo)
        m_gl->glDeleteBuffers(1, &mesh.vbo);
    if (mesh.ibo)
        m_gl->glDeleteBuffers(1, &mesh.ibo);
    if (mesh.listVao)
        m_gl->glDeleteVertexArrays(1, &mesh.listVao);
    if (mesh.uvVbo)
        m_gl->glDeleteBuffers(1, &mesh.uvVbo);
    mesh = {};
}

const GpuMesh *ResourceCache::meshFor(size_t objectIndex, const core::Object &object)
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

void ResourceCache::setLights(ProgramEntry &entry, const core::Scene &scene, int slotCount)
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
}

void ResourceCache::release()
{
    if (!m_gl)
        return;
    for (auto &entry : m_builtinMeshes)
        freeMesh(entry.second);
    m_builtinMeshes.clear();
    for (auto &entry : m_fileMeshes)
        freeMesh(entry.second.gpu);
    m_fileMeshes.clear();
    m_staleFileMeshes.clear();
    for (auto &entry : m_textures)
        m_gl->glDeleteTextures(1, &entry.second.id);
    m_textures.clear();
    if (m_whiteTexture)
        m_gl->glDeleteTextures(1, &m_whiteTexture);
    m_whiteTexture = 0;
    for (unsigned &s : m_textureSamplers)
        if (s) {
            m_gl->glDeleteSamplers(1, &s);
            s = 0;
        }
    m_compiler.reset();  // its thread deletes the programs nobody took
    for (auto &entry : m_programs)
        if (entry.second.id)
            m_gl->glDeleteProgram(entry.second.id);
    m_programs.clear();
    if (m_lightUbo)
        m_gl->glDeleteBuffers(1, &m_lightUbo);
    m_lightUbo = 0;
    m_lightUboContents.clear();
    m_lightUboValid = false;
    m_gl = nullptr;
}

}  // namespace ui
