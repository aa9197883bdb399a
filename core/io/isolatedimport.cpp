#include "core/io/isolatedimport.h"

#include "core/io/textureio.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <optional>
#include <type_traits>

namespace core {

namespace {

std::optional<std::uint64_t> positiveEnv(const char *name)
{
    const char *v = std::getenv(name);
    if (!v || !*v)
        return std::nullopt;
    std::uint64_t n = 0;
    for (const char *p = v; *p; ++p) {
        if (*p < '0' || *p > '9' || n > (1ull << 40))
            return std::nullopt;
        n = n * 10 + std::uint64_t(*p - '0');
    }
    return n > 0 ? std::optional(n) : std::nullopt;
}

// ---- the child's answer: a tagged byte stream on a pipe ------------------------------------
// 'P' float                      progress
// 'E' str str str                Error{file, where, reason}
// 'M' mesh, materials, bounds    the model

template<typename T>
void put(std::string &out, const T &v)
{
    static_assert(std::is_trivially_copyable_v<T>);
    out.append(reinterpret_cast<const char *>(&v), sizeof v);
}
void putString(std::string &out, const std::string &s)
{
    put(out, std::uint64_t(s.size()));
    out += s;
}
template<typename T>
void putVector(std::string &out, const std::vector<T> &v)
{
    put(out, std::uint64_t(v.size()));
    out.append(reinterpret_cast<const char *>(v.data()), v.size() * sizeof(T));
}

struct Reader
{
    const std::string &in;
    size_t at = 0;
    bool ok = true;
    template<typename T>
    T get()
    {
        T v {};
        if (at + sizeof v > in.size()) {
            ok = false;
            return v;
        }
        std::memcpy(&v, in.data() + at, sizeof v);
        at += sizeof v;
        return v;
    }
    std::string getString()
    {
        const auto n = get<std::uint64_t>();
        if (!ok || n > in.size() - at) {
            ok = false;
            return {};
        }
        std::string s = in.substr(at, size_t(n));
        at += size_t(n);
        return s;
    }
    template<typename T>
    std::vector<T> getVector()
    {
        const auto n = get<std::uint64_t>();
        if (!ok || n > (in.size() - at) / sizeof(T)) {
            ok = false;
            return {};
        }
        std::vector<T> v(static_cast<size_t>(n));
        std::memcpy(v.data(), in.data() + at, size_t(n) * sizeof(T));
        at += size_t(n) * sizeof(T);
        return v;
    }
};

bool writeAll(int fd, const std::string &bytes)
{
    size_t done = 0;
    while (done < bytes.size()) {
        const ssize_t w = ::write(fd, bytes.data() + done, bytes.size() - done);
        if (w < 0 && errno == EINTR)
            continue;
        if (w <= 0)
            return false;
        done += size_t(w);
    }
    return true;
}

[[noreturn]] void runChild(int fd, const std::string &path, const IsolatedImportOptions &options)
{
    if (options.memoryLimitBytes > 0) {
#if !defined(__SANITIZE_ADDRESS__)
        rlimit lim {options.memoryLimitBytes, options.memoryLimitBytes};
        ::setrlimit(RLIMIT_AS, &lim);
#endif
    }
    // Nothing Assimp or its parsers print reaches the caller's terminal: the OpenDDL parser of
    // the OpenGEX reader writes to std::cerr past Assimp's logger. The answer goes on `fd`.
    if (const int null = ::open("/dev/null", O_WRONLY | O_CLOEXEC); null >= 0) {
        ::dup2(null, STDOUT_FILENO);
        ::dup2(null, STDERR_FILENO);
        ::close(null);
    }
    if (options.inChildBeforeImport)
        options.inChildBeforeImport();
    if (std::getenv("PHONG_TEST_IMPORT_STALL"))
        for (;;)
            ::pause();
    ImportOptions io = options.import;
    float last = -1.0f;
    io.progress = [fd, &last](float f) {
        if (f - last >= 0.005f || f >= 1.0f) {
            last = f;
            std::string msg(1, 'P');
            put(msg, f);
            writeAll(fd, msg);
        }
        return true;  // a cancel kills this process instead
    };
    std::string out;
    try {
        Result<ImportedModel> r = importModel(path, io);
        if (!r) {
            out += 'E';
            putString(out, r.error().file);
            putString(out, r.error().where);
            putString(out, r.error().reason);
        } else {
            const ImportedModel &m = r.value();
            out += 'M';
            putVector(out, m.mesh.positions);
            putVector(out, m.mesh.normals);
            putVector(out, m.mesh.indices);
            putVector(out, m.mesh.uvs);
            put(out, std::uint64_t(m.materials.size()));
            for (const Material &mat : m.materials) {
                putString(out, mat.name);
                put(out, mat.ka);
                put(out, mat.kd);
                put(out, mat.ks);
                put(out, mat.shininess);
                putString(out, mat.kdMap.path);
                putString(out, mat.ksMap.path);
            }
            put(out, std::uint64_t(m.embeddedImages.size()));
            for (const std::string &image : m.embeddedImages)
                putString(out, image);
            put(out, m.boundsMin);
            put(out, m.boundsMax);
            put(out, m.up.axis);
            put(out, m.up.fromFile);
            putString(out, m.up.source);
        }
    } catch (const std::bad_alloc &) {
        out = "E";
        putString(out, path);
        putString(out, "");
        putString(out, "the import ran out of memory");
    }
    writeAll(fd, out);
    ::_exit(0);  // no atexit handlers or static destructors of the parent's program
}

}  // namespace

double defaultModelTimeLimitSeconds()
{
    if (auto s = positiveEnv("PHONG_MODEL_TIME_LIMIT_S"))
        return double(*s);
    return kDefaultModelTimeLimitSeconds;
}

std::uint64_t defaultModelMemoryBytes()
{
    if (auto mib = positiveEnv("PHONG_MODEL_MEMORY_MIB"))
        return *mib << 20;
    return kDefaultModelMemoryBytes;
}

Result<ImportedModel> importModelIsolated(const std::string &path, const IsolatedImportOptions &options)
{
    // Assimp's logger and reader registry are set up here, once, before any fork: the child
    // then only reads (a lock held by another thread at fork time would never be released).
    static std::once_flag prepared;
    std::call_once(prepared, [] { (void)isModelFileSupported("prepare.obj"); });
    if (options.cancel && options.cancel->load())
        return Error {path, "", "cancelled"};

    int fds[2];
    if (::pipe2(fds, O_CLOEXEC) != 0)
        return Error {path, "", std::string("cannot start the import: ") + std::strerror(errno)};
    const pid_t pid = ::fork();
    if (pid < 0) {
        const int err = errno;
        ::close(fds[0]);
        ::close(fds[1]);
        return Error {path, "", std::string("cannot start the import: ") + std::strerror(err)};
    }
    if (pid == 0) {
        ::close(fds[0]);
        runChild(fds[1], path, options);
    }
    ::close(fds[1]);
    const int fd = fds[0];

    const auto start = std::chrono::steady_clock::now();
    std::string answer;
    bool gotAnswer = false;
    std::optional<Error> stopped;
    char buf[1 << 16];
    std::string pending;  // bytes not yet taken apart
    for (;;) {
        pollfd p {fd, POLLIN, 0};
        const int ready = ::poll(&p, 1, 50);
        if (ready < 0 && errno != EINTR)
            break;
        if (ready > 0) {
            const ssize_t n = ::read(fd, buf, sizeof buf);
            if (n < 0 && errno == EINTR)
                continue;
            if (n <= 0)
                break;  // the child closed its end: done (or dead)
            if (gotAnswer) {
                answer.append(buf, size_t(n));
                continue;
            }
            pending.append(buf, size_t(n));
            while (!pending.empty() && !gotAnswer) {
                if (pending[0] == 'P') {
                    if (pending.size() < 1 + sizeof(float))
                        break;
                    float f = 0.0f;
                    std::memcpy(&f, pending.data() + 1, sizeof f);
                    pending.erase(0, 1 + sizeof f);
                    if (options.import.progress && !options.import.progress(f))
                        stopped = Error {path, "", "cancelled"};
                } else {
                    gotAnswer = true;
                    answer = std::move(pending);
                    pending.clear();
                }
            }
        }
        if (stopped)
            break;
        if (options.cancel && options.cancel->load()) {
            stopped = Error {path, "", "cancelled"};
            break;
        }
        const double elapsed =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        if (elapsed > options.timeLimitSeconds) {
            char secs[32];
            std::snprintf(secs, sizeof secs, "%.0f", options.timeLimitSeconds);
            stopped = Error {path, "",
                             std::string("the import took longer than ") + secs +
                                 " s and was stopped (PHONG_MODEL_TIME_LIMIT_S raises the limit)"};
            break;
        }
    }
    ::close(fd);
    if (stopped)
        ::kill(pid, SIGKILL);
    int status = 0;
    while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
    }
    if (stopped)
        return *stopped;
    if (WIFSIGNALED(status)) {
        const int sig = WTERMSIG(status);
        if (sig == SIGKILL)
            return Error {path, "", "the import was killed (out of memory?)"};
        return Error {path, "", "the importer crashed (signal " + std::to_string(sig) + ")"};
    }
    if (!gotAnswer || answer.empty())
        return Error {path, "", "the import ran out of memory or ended without an answer"};

    Reader r {answer};
    const char tag = r.get<char>();
    if (tag == 'E') {
        Error e;
        e.file = r.getString();
        e.where = r.getString();
        e.reason = r.getString();
        if (r.ok)
            return e;
    } else if (tag == 'M') {
        ImportedModel m;
        m.mesh.positions = r.getVector<glm::vec3>();
        m.mesh.normals = r.getVector<glm::vec3>();
        m.mesh.indices = r.getVector<std::uint32_t>();
        m.mesh.uvs = r.getVector<glm::vec2>();
        const auto count = r.get<std::uint64_t>();
        for (std::uint64_t i = 0; r.ok && i < count; ++i) {
            Material mat;
            mat.name = r.getString();
            mat.ka = r.get<Color>();
            mat.kd = r.get<Color>();
            mat.ks = r.get<Color>();
            mat.shininess = r.get<double>();
            mat.kdMap.path = r.getString();
            mat.ksMap.path = r.getString();
            m.materials.push_back(mat);
        }
        const auto images = r.get<std::uint64_t>();
        for (std::uint64_t i = 0; r.ok && i < images; ++i)
            m.embeddedImages.push_back(r.getString());
        m.boundsMin = r.get<glm::dvec3>();
        m.boundsMax = r.get<glm::dvec3>();
        m.up.axis = r.get<ModelAxis>();
        m.up.fromFile = r.get<bool>();
        m.up.source = r.getString();
        if (int(m.up.axis) < 0 || int(m.up.axis) > int(ModelAxis::NegZ))
            r.ok = false;
        if (r.ok && r.at == answer.size()) {
            loadModelTextures(m);  // CONTRACT §6, decoded here, not in the importer's process
            if (options.import.progress)
                options.import.progress(1.0f);
            return m;
        }
    }
    return Error {path, "", "the import process gave a malformed answer"};
}

}  // namespace core
