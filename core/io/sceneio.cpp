#include "core/io/sceneio.h"

#include "core/io/errorline.h"
#include "core/io/jsonsupport.h"
#include "core/io/materiallibrary.h"
#include "core/io/scenemeshes.h"
#include "core/io/textureio.h"
#include "core/model/names.h"

#include <dirent.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <iterator>
#include <random>
#include <string_view>

namespace core {

using namespace jsonio;

namespace {

constexpr int kSceneVersion = 1;

[[noreturn]] void fail(const JsonPath &where, std::string reason)
{
    throw JsonReadError {where.str(), std::move(reason)};
}

/// A string that must name a value of `Enum` (core/model/names.h), or "unknown WHAT \"s\"
/// (expected \"a\", \"b\" or \"c\")".
template<typename Enum>
Enum readChoice(const Json &j, const JsonPath &path, const char *what)
{
    const std::string s = readString(j, path);
    if (const std::optional<Enum> e = fromName<Enum>(s))
        return *e;
    fail(path, "unknown " + std::string(what) + " \"" + s + "\" (expected " + expectedNames<Enum>() + ")");
}

Camera readCamera(const Json &j, const JsonPath &path)
{
    expectObject(j, path);
    Camera c;
    c.eye = readVec3(required(j, "eye", path), path.key("eye"));
    c.target = readVec3(required(j, "target", path), path.key("target"));
    c.up = readVec3(required(j, "up", path), path.key("up"));
    c.fovYDeg = readNumber(required(j, "fovYDeg", path), path.key("fovYDeg"));
    check(cameraProblem(c), path);
    return c;
}

Geometry readGeometry(const Json &j, const JsonPath &path)
{
    expectObject(j, path);
    Geometry g;
    const Json *builtin = member(j, "builtin");
    const Json *file = member(j, "file");
    if (file) {
        g.file = readString(*file, path.key("file"));
        if (auto bad = pathProblem(g.file); bad && !g.file.empty())
            fail(path.key("file"), *bad);
    }
    if (builtin) {
        g.kind = readChoice<GeometryKind>(*builtin, path.key("builtin"), "builtin");
    } else if (file) {
        g.kind = GeometryKind::File;
        if (g.file.empty())
            fail(path.key("file"), "must not be empty");
    } else {
        fail(path, "must have \"builtin\" or \"file\"");
    }
    if (const Json *seg = member(j, "segments"))
        g.segments = static_cast<int>(readInteger(*seg, path.key("segments"), 3, kMaxSphereSegments));
    if (const Json *crease = member(j, "creaseAngleDeg"))
        g.creaseAngleDeg = readNumber(*crease, path.key("creaseAngleDeg"));
    return g;
}

Transform readTransform(const Json &j, const JsonPath &path)
{
    expectObject(j, path);
    Transform t;
    if (const Json *v = member(j, "translate"))
        t.translate = readVec3(*v, path.key("translate"));
    if (const Json *v = member(j, "rotateDeg"))
        t.rotateDeg = readVec3(*v, path.key("rotateDeg"));
    if (const Json *v = member(j, "scale")) {
        const JsonPath sp = path.key("scale");
        if (v->is_number()) {
            t.scale = Vec3(readNumber(*v, sp));
        } else if (!v->is_array()) {
            fail(sp, "must be a number or an array of 3 numbers");
        } else {
            t.scale = readVec3(*v, sp);
        }
    }
    return t;
}

Object readObject(const Json &j, const JsonPath &path, const MaterialResolver &resolver)
{
    expectObject(j, path);
    Object o;
    if (const Json *v = member(j, "name"))
        o.name = readString(*v, path.key("name"));
    o.geometry = readGeometry(required(j, "geometry", path), path.key("geometry"));
    if (const Json *v = member(j, "transform"))
        o.transform = readTransform(*v, path.key("transform"));
    if (const Json *v = member(j, "castsShadows"))
        o.castsShadows = readBool(*v, path.key("castsShadows"));
    const Json &mj = required(j, "material", path);
    const JsonPath mp = path.key("material");
    if (mj.is_string()) {
        const std::string name = mj.get<std::string>();
        std::optional<Material> m = findLibraryMaterial(name);
        if (!m && resolver)
            m = resolver(name);
        if (!m)
            fail(mp, "unknown material \"" + name + "\" (not a built-in library material" +
                         (resolver ? " or a saved preset)" : ")"));
        check(materialProblem(*m), mp);  // a resolver's preset is held to the same rules
        o.material = *m;
        o.materialRef = name;
    } else if (mj.is_object()) {
        o.material = readMaterial(mj, mp);
    } else {
        fail(mp, "must be an object or the name of a material");
    }
    check(objectProblem(o), path);  // what the reads above did not already hold it to
    return o;
}

/// CONTRACT §5: {model, bounces, environment}, each optional.
Illumination readIllumination(const Json &j, const JsonPath &path)
{
    expectObject(j, path);
    Illumination i;
    if (const Json *v = member(j, "model"))
        i.model = readChoice<IlluminationModel>(*v, path.key("model"), "illumination model");
    if (const Json *v = member(j, "bounces"))
        i.bounces = static_cast<int>(readInteger(*v, path.key("bounces"), 0, kMaxBounces));
    if (const Json *v = member(j, "environment"))
        i.environment = readVec3(*v, path.key("environment"));
    check(illuminationProblem(i), path);
    return i;
}

Scene readSceneJson(const Json &root, const MaterialResolver &resolver)
{
    if (!root.is_object())
        fail("", "the top level must be a JSON object");
    checkHeader(root, "phong-scene", kSceneVersion);
    Scene s;
    s.camera = readCamera(required(root, "camera", ""), "camera");
    s.background = readVec3(required(root, "background", ""), "background");

    const Json &shading = required(root, "shading", "");
    expectObject(shading, "shading");
    s.shading.reflection = readChoice<Reflection>(required(shading, "reflection", "shading"),
                                                  "shading.reflection", "reflection");
    s.shading.interpolation = readChoice<Interpolation>(required(shading, "interpolation", "shading"),
                                                        "shading.interpolation", "interpolation");
    if (const Json *output = member(root, "output")) {
        expectObject(*output, "output");
        if (const Json *enc = member(*output, "encoding"))
            s.encoding = readChoice<Encoding>(*enc, "output.encoding", "encoding");
    }
    if (const Json *illumination = member(root, "illumination"))
        s.illumination = readIllumination(*illumination, "illumination");
    s.lights = readLights(required(root, "lights", ""), "lights");

    const Json &objects = required(root, "objects", "");
    if (!objects.is_array())
        fail("objects", "must be an array");
    s.objects.reserve(objects.size());
    const JsonPath objectsPath("objects");
    for (size_t i = 0; i < objects.size(); ++i)
        s.objects.push_back(readObject(objects[i], objectsPath.index(i), resolver));
    // The editor's saved cameras: an extension (unknown to other readers, which ignore it).
    if (const Json *views = member(root, "views")) {
        if (!views->is_array())
            fail("views", "must be an array");
        const JsonPath viewsPath("views");
        for (size_t i = 0; i < views->size(); ++i) {
            const Json &v = (*views)[i];
            const JsonPath at = viewsPath.index(i);
            expectObject(v, at);
            SavedView view;
            view.name = readString(required(v, "name", at), at.key("name"));
            view.camera = readCamera(v, at);
            s.views.push_back(std::move(view));
        }
    }
    return s;
}

void collectKeys(const JsonSchema &schema, std::vector<std::string> &out)
{
    for (size_t i = 0; i < schema.memberCount; ++i) {
        const JsonSchema::Member &m = schema.members[i];
        if (std::find(out.begin(), out.end(), m.key) == out.end())
            out.emplace_back(m.key);
        if (m.schema)
            collectKeys(*m.schema, out);
    }
    if (schema.element)
        collectKeys(*schema.element, out);
}

/// Whether a string material reference still names exactly the values the object has: true for
/// an unedited library material, and for a name the library does not know (a preset, whose
/// values only its resolver knows). An edited library material is written inline instead.
bool referenceStillHolds(const Object &o)
{
    if (o.materialRef.empty())
        return false;
    const std::optional<Material> lib = findLibraryMaterial(o.materialRef);
    return !lib || *lib == o.material;
}

OrderedJson objectJson(const Object &o)
{
    const Geometry defaults;
    OrderedJson j = OrderedJson::object();
    j["name"] = o.name;
    OrderedJson g = OrderedJson::object();
    if (o.geometry.kind == GeometryKind::File) {
        g["file"] = o.geometry.file;
    } else {
        g["builtin"] = std::string(nameOf(o.geometry.kind));
        if (!o.geometry.file.empty())
            g["file"] = o.geometry.file;  // kept only for an exact round trip
    }
    if (o.geometry.kind == GeometryKind::Sphere || o.geometry.segments != defaults.segments)
        g["segments"] = o.geometry.segments;
    if (o.geometry.creaseAngleDeg != defaults.creaseAngleDeg)
        g["creaseAngleDeg"] = o.geometry.creaseAngleDeg;
    j["geometry"] = std::move(g);
    j["transform"] = OrderedJson {{"translate", vec3Json(o.transform.translate)},
                                  {"rotateDeg", vec3Json(o.transform.rotateDeg)},
                                  {"scale", vec3Json(o.transform.scale)}};
    if (referenceStillHolds(o))
        j["material"] = o.materialRef;
    else
        j["material"] = materialJson(o.material);
    if (!o.castsShadows)
        j["castsShadows"] = false;  // CONTRACT §4: written only when not the default
    return j;
}

std::string randomSuffix()
{
    static std::atomic<unsigned> counter {0};
    std::random_device rd;
    const unsigned long long x = (static_cast<unsigned long long>(rd()) << 20) ^
                                 (static_cast<unsigned long long>(::getpid()) << 8) ^ counter.fetch_add(1);
    static const char digits[] = "abcdefghijklmnopqrstuvwxyz0123456789";
    std::string s;
    unsigned long long v = x;
    for (int i = 0; i < 8; ++i) {
        s += digits[v % 36];
        v /= 36;
    }
    return s;
}

// ---- temporary files: named by PID, removed on a signal, and when stale -------------------

/// The temporary files this process is writing now, for the signal handler: fixed storage,
/// written before the file exists and cleared after the rename, read with atomics only.
struct TempSlot
{
    std::atomic<bool> taken {false};
    std::atomic<bool> active {false};
    char path[4096] = {};
};
TempSlot g_tempSlots[16];

int registerTemp(const std::string &path)
{
    if (path.size() >= sizeof g_tempSlots[0].path)
        return -1;
    for (int i = 0; i < int(std::size(g_tempSlots)); ++i) {
        bool expected = false;
        if (g_tempSlots[i].taken.compare_exchange_strong(expected, true)) {
            std::memcpy(g_tempSlots[i].path, path.c_str(), path.size() + 1);
            g_tempSlots[i].active.store(true);
            return i;
        }
    }
    return -1;  // more than 16 writes at once: this one is not cleaned up on a signal
}

void releaseTemp(int slot)
{
    if (slot < 0)
        return;
    g_tempSlots[slot].active.store(false);
    g_tempSlots[slot].taken.store(false);
}

char g_signalProgram[64] = "";

// A signal may be taken by any thread (the CPU renderer's and the PNG encoder's TBB workers
// too), while the writing thread goes on towards its rename. So the handler and a writer's
// commit (close, rename) meet through two atomics, Dekker-style: the handler stores the signal
// and then reads g_committing; a writer raises g_committing and then reads the signal. Either
// the writer sees the signal before its rename and ends the process with nothing written, or
// the handler sees the commit and leaves the end to the writer, which renames a complete file
// and then ends the process, saying so. No temporary file survives either way.
std::atomic<int> g_signal {0};
std::atomic<int> g_committing {0};

void writeSignalLine(int sig, const char *outcome)
{
    if (!g_signalProgram[0])
        return;
    const char *what = sig == SIGINT ? ": interrupted (SIGINT); " : ": terminated (SIGTERM); ";
    (void)!::write(2, g_signalProgram, std::strlen(g_signalProgram));
    (void)!::write(2, what, std::strlen(what));
    (void)!::write(2, outcome, std::strlen(outcome));
    (void)!::write(2, "\n", 1);
}

/// Removes every temporary file being written, says why and ends the process (async-signal-safe).
[[noreturn]] void endOnSignal(int sig, const char *outcome)
{
    for (TempSlot &t : g_tempSlots)
        if (t.active.load())
            ::unlink(t.path);
    writeSignalLine(sig, outcome);
    ::_exit(128 + sig);
}

extern "C" void removeTempsAndExit(int sig)
{
    g_signal.store(sig);
    if (g_committing.load() == 0)
        endOnSignal(sig, "nothing was written");
    // A writer is renaming its complete file: it ends the process right after (commitFile).
}

/// close() and rename() of a complete temporary file, in the handshake with the handler above.
/// Returns {0, nullptr}, or the errno and the failed step; does not return when a signal came.
struct CommitFailure
{
    int err = 0;
    const char *what = nullptr;
};
CommitFailure commitFile(int fd, const std::string &tmp, const std::string &path, int slot)
{
    g_committing.fetch_add(1);
    if (const int sig = g_signal.load()) {
        ::close(fd);
        endOnSignal(sig, "nothing was written");  // this file's slot is still active: removed
    }
    // Test hook (tests/cli): PHONG_TEST_STOP_IN_WRITE=commit stops here, inside the commit, so
    // that a signal finds the rename already decided.
    static const bool stopInCommit = [] {
        const char *v = std::getenv("PHONG_TEST_STOP_IN_WRITE");
        return v && std::strcmp(v, "commit") == 0;
    }();
    if (stopInCommit)
        ::raise(SIGSTOP);
    CommitFailure failure;
    if (::close(fd) != 0)
        failure = {errno, "cannot write"};
    else if (::rename(tmp.c_str(), path.c_str()) != 0)
        failure = {errno, "cannot replace the file"};
    if (failure.err == 0)
        releaseTemp(slot);  // renamed: nothing left to remove
    g_committing.fetch_sub(1);
    if (const int sig = g_signal.load())
        endOnSignal(sig, failure.err == 0 ? "the file being written was complete and was kept"
                                          : "nothing was written");
    return failure;
}

/// The PID in a temporary name ".NAME.tmp-PID-XXXXXXXX" of ours, or 0.
pid_t tempOwner(const char *name)
{
    const std::string_view n(name);
    if (n.size() < 16 || n[0] != '.')
        return 0;
    const size_t tag = n.rfind(".tmp-");
    if (tag == std::string_view::npos)
        return 0;
    const std::string_view rest = n.substr(tag + 5);  // "PID-XXXXXXXX"
    const size_t dash = rest.find('-');
    if (dash == 0 || dash == std::string_view::npos || rest.size() != dash + 9)
        return 0;
    long long pid = 0;
    for (size_t i = 0; i < dash; ++i) {
        if (rest[i] < '0' || rest[i] > '9' || pid > 4'194'304)
            return 0;
        pid = pid * 10 + (rest[i] - '0');
    }
    for (size_t i = dash + 1; i < rest.size(); ++i)
        if (!((rest[i] >= 'a' && rest[i] <= 'z') || (rest[i] >= '0' && rest[i] <= '9')))
            return 0;
    return static_cast<pid_t>(pid);
}

}  // namespace

size_t removeStaleTemporaryFiles(const std::string &folder)
{
    const int dfd = ::open(folder.empty() ? "." : folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (dfd < 0)
        return 0;
    DIR *d = ::fdopendir(dfd);
    if (!d) {
        ::close(dfd);
        return 0;
    }
    size_t removed = 0;
    const pid_t self = ::getpid();
    while (const dirent *e = ::readdir(d)) {
        const pid_t owner = tempOwner(e->d_name);
        if (owner <= 0 || owner == self)
            continue;
        // Gone means ESRCH: a live process (EPERM: someone else's) keeps its file.
        if (::kill(owner, 0) == 0 || errno != ESRCH)
            continue;
        struct stat st
        { };
        if (::fstatat(dfd, e->d_name, &st, AT_SYMLINK_NOFOLLOW) != 0 || !S_ISREG(st.st_mode) ||
            st.st_uid != ::geteuid())
            continue;
        if (::unlinkat(dfd, e->d_name, 0) == 0)
            ++removed;
    }
    ::closedir(d);
    return removed;
}

void removeTemporaryFilesOnSignals(const char *program)
{
    std::snprintf(g_signalProgram, sizeof g_signalProgram, "%s", program ? program : "");
    struct sigaction sa
    { };
    sa.sa_handler = removeTempsAndExit;
    sigemptyset(&sa.sa_mask);
    sigaddset(&sa.sa_mask, SIGINT);
    sigaddset(&sa.sa_mask, SIGTERM);
    ::sigaction(SIGINT, &sa, nullptr);
    ::sigaction(SIGTERM, &sa, nullptr);
}

namespace { }  // namespace

Result<Scene> parseScene(const std::string &text, const std::string &fileLabel)
{
    return parseScene(text, fileLabel, MaterialResolver());
}

Result<Scene> parseScene(const std::string &text, const std::string &fileLabel,
                         const MaterialResolver &resolver)
{
    const HeaderRule header {"phong-scene", kSceneVersion};
    Result<Json> root = parseJsonText(text, fileLabel, &sceneSchema(), &header);
    if (!root)
        return root.error();
    try {
        return readSceneJson(root.value(), resolver);
    } catch (const JsonReadError &e) {
        return Error {fileLabel, e.where, e.reason};
    }
}

Result<Scene> readSceneFile(const std::string &path)
{
    return readSceneFile(path, MaterialResolver());
}

Result<Scene> readSceneFile(const std::string &path, const MaterialResolver &resolver)
{
    Result<std::string> text = readTextFile(path, kMaxSceneFileBytes);
    if (!text)
        return text.error();
    Result<Scene> scene = parseScene(text.value(), path, resolver);
    if (!scene)
        return scene;
    // CONTRACT §6: a map that cannot be read is a bad scene, the texture named.
    if (Result<void> maps =
            loadSceneTextures(scene.value(), std::filesystem::path(path).parent_path().string(), path);
        !maps)
        return maps.error();
    return scene;
}

Result<void> validateScene(const Scene &s)
{
    if (std::optional<Problem> p = sceneProblem(s))
        return Error {"", std::move(p->where), std::move(p->reason)};
    return {};
}

std::vector<std::string> sceneFieldKeys()
{
    std::vector<std::string> keys;
    collectKeys(sceneSchema(), keys);
    return keys;
}

std::string writeScene(const Scene &s)
{
    OrderedJson doc = OrderedJson::object();
    doc["format"] = "phong-scene";
    doc["version"] = kSceneVersion;
    doc["camera"] = OrderedJson {{"eye", vec3Json(s.camera.eye)},
                                 {"target", vec3Json(s.camera.target)},
                                 {"up", vec3Json(s.camera.up)},
                                 {"fovYDeg", numberJson(s.camera.fovYDeg)}};
    doc["background"] = vec3Json(s.background);
    doc["shading"] = OrderedJson {{"reflection", std::string(nameOf(s.shading.reflection))},
                                  {"interpolation", std::string(nameOf(s.shading.interpolation))}};
    doc["output"] = OrderedJson {{"encoding", std::string(nameOf(s.encoding))}};
    // CONTRACT §5: written only when it differs from the default (a local scene is written as before).
    if (s.illumination != Illumination {})
        doc["illumination"] = OrderedJson {{"model", std::string(nameOf(s.illumination.model))},
                                           {"bounces", s.illumination.bounces},
                                           {"environment", vec3Json(s.illumination.environment)}};
    OrderedJson lights = OrderedJson::array();
    for (const Light &l : s.lights)
        lights.push_back(lightJson(l));
    doc["lights"] = std::move(lights);
    OrderedJson objects = OrderedJson::array();
    for (const Object &o : s.objects)
        objects.push_back(objectJson(o));
    doc["objects"] = std::move(objects);
    if (!s.views.empty()) {  // written only when there are any (a plain v1 file otherwise)
        OrderedJson views = OrderedJson::array();
        for (const SavedView &v : s.views)
            views.push_back(OrderedJson {{"name", v.name},
                                         {"eye", vec3Json(v.camera.eye)},
                                         {"target", vec3Json(v.camera.target)},
                                         {"up", vec3Json(v.camera.up)},
                                         {"fovYDeg", numberJson(v.camera.fovYDeg)}});
        doc["views"] = std::move(views);
    }
    return dumpDocument(doc);
}

Result<void> saveSceneFile(const Scene &scene, const std::string &path)
{
    Result<void> valid = validateScene(scene);
    if (!valid) {
        Error e = valid.error();
        e.file = path;
        e.reason = "not saved: " + e.reason;
        return e;
    }
    return writeFileAtomically(path, writeScene(scene));
}

Result<void> writeFileAtomically(const std::string &path, std::string_view bytes)
{
    namespace fs = std::filesystem;
    if (auto bad = pathProblem(path))
        return Error {path, "", *bad};
    const fs::path target(path);
    if (!target.has_filename())
        return Error {path, "", "is not a file name"};
    const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");

    // The temporary file lives in the target's folder so that rename() is atomic (same file
    // system); O_EXCL makes sure we never write through someone else's file or symlink.
    // (Built with append: GCC 12's -Wrestrict misfires on `"." + std::string` at -O3.)
    // The name carries our PID, so that a later write can tell a file left by a killed
    // writer (its PID gone) from one being written now, and remove it.
    removeStaleTemporaryFiles(dir.string());
    std::string prefix = ".";
    prefix.append(target.filename().string()).append(".tmp-").append(std::to_string(::getpid())).append("-");
    std::string tmp;
    int fd = -1;
    int slot = -1;
    for (int attempt = 0; attempt < 100 && fd < 0; ++attempt) {
        tmp = (dir / (prefix + randomSuffix())).string();
        slot = registerTemp(tmp);  // before it exists: a signal right after open() removes it
        fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
        if (fd < 0) {
            const int err = errno;
            releaseTemp(slot);
            if (err != EEXIST)
                return Error {path, "",
                              "cannot create a temporary file in " + dir.string() + ": " + errnoText(err)};
        }
    }
    if (fd < 0)
        return Error {path, "", "cannot create a temporary file in " + dir.string()};
    struct SlotRelease
    {
        int slot;
        ~SlotRelease() { releaseTemp(slot); }
    } slotRelease {slot};

    auto abandon = [&](const std::string &what, int err) -> Result<void> {
        if (fd >= 0)
            ::close(fd);
        ::unlink(tmp.c_str());
        return Error {path, "", what + ": " + errnoText(err)};
    };

    // Keep the permissions of a file being replaced (best effort).
    struct stat old
    { };
    if (::stat(path.c_str(), &old) == 0 && S_ISREG(old.st_mode))
        (void)::fchmod(fd, old.st_mode & 07777);

    size_t done = 0;
    while (done < bytes.size()) {
        const ssize_t w = ::write(fd, bytes.data() + done, bytes.size() - done);
        if (w < 0) {
            if (errno == EINTR)
                continue;
            return abandon("cannot write", errno);
        }
        done += static_cast<size_t>(w);
    }
    if (::fsync(fd) != 0)
        return abandon("cannot write", errno);
    // Test hook (tests/cli): PHONG_TEST_STOP_IN_WRITE=1 stops with the temporary file complete
    // and the commit not begun, so that a test can signal a writer that is certainly mid-write.
    static const bool stopInWrite = [] {
        const char *v = std::getenv("PHONG_TEST_STOP_IN_WRITE");
        return v && std::strcmp(v, "1") == 0;
    }();
    if (stopInWrite)
        ::raise(SIGSTOP);
    const int written = fd;
    fd = -1;
    if (const CommitFailure failed = commitFile(written, tmp, path, slot); failed.err != 0)
        return abandon(failed.what, failed.err);
    slotRelease.slot = -1;  // commitFile released it with the rename (it may be taken again now)

    // Make the rename itself durable (best effort: some file systems refuse to fsync a folder).
    const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (dfd >= 0) {
        (void)::fsync(dfd);
        ::close(dfd);
    }
    return {};
}

std::string resolveScenePath(const std::string &sceneFile, const std::string &relative)
{
    // The one path rule (scenemeshes.h): relative to the scene file's folder.
    return sceneFile.empty()
               ? relative
               : resolveInFolder(std::filesystem::path(sceneFile).parent_path().string(), relative);
}

}  // namespace core
