#include "core/io/sceneio.h"

#include "core/io/errorline.h"
#include "core/io/jsonsupport.h"
#include "core/io/materiallibrary.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <filesystem>
#include <random>

namespace core {

using namespace jsonio;

namespace {

constexpr int kSceneVersion = 1;

[[noreturn]] void fail(const std::string &where, std::string reason)
{
    throw JsonReadError{where, std::move(reason)};
}

template<typename Enum, size_t N>
Enum readChoice(const Json &j, const std::string &path, const char *what,
                const std::pair<const char *, Enum> (&choices)[N])
{
    const std::string s = readString(j, path);
    std::string expected;
    for (size_t i = 0; i < N; ++i) {
        if (s == choices[i].first)
            return choices[i].second;
        expected += (i == 0 ? "" : i + 1 == N ? " or " : ", ") + std::string("\"") + choices[i].first + "\"";
    }
    fail(path, "unknown " + std::string(what) + " \"" + s + "\" (expected " + expected + ")");
}

constexpr std::pair<const char *, Reflection> kReflections[] = {
    {"phong", Reflection::Phong}, {"blinn-phong", Reflection::BlinnPhong}};
constexpr std::pair<const char *, Interpolation> kInterpolations[] = {
    {"flat", Interpolation::Flat}, {"gouraud", Interpolation::Gouraud}, {"phong", Interpolation::Phong}};
constexpr std::pair<const char *, Encoding> kEncodings[] = {
    {"direct", Encoding::Direct}, {"srgb", Encoding::Srgb}};
constexpr std::pair<const char *, GeometryKind> kBuiltins[] = {
    {"sphere", GeometryKind::Sphere}, {"plane", GeometryKind::Plane}, {"cube", GeometryKind::Cube}};

template<typename Enum, size_t N>
const char *choiceName(Enum e, const std::pair<const char *, Enum> (&choices)[N])
{
    for (const auto &c : choices)
        if (c.second == e)
            return c.first;
    return choices[0].first;
}

Camera readCamera(const Json &j, const std::string &path)
{
    expectObject(j, path);
    Camera c;
    c.eye = readVec3(required(j, "eye", path), childPath(path, "eye"));
    c.target = readVec3(required(j, "target", path), childPath(path, "target"));
    c.up = readVec3(required(j, "up", path), childPath(path, "up"));
    c.fovYDeg = readNumber(required(j, "fovYDeg", path), childPath(path, "fovYDeg"));
    validateCamera(c, path);
    return c;
}

Geometry readGeometry(const Json &j, const std::string &path)
{
    expectObject(j, path);
    Geometry g;
    const Json *builtin = member(j, "builtin");
    const Json *file = member(j, "file");
    if (file) {
        g.file = readString(*file, childPath(path, "file"));
        if (auto bad = pathProblem(g.file); bad && !g.file.empty())
            fail(childPath(path, "file"), *bad);
    }
    if (builtin) {
        g.kind = readChoice(*builtin, childPath(path, "builtin"), "builtin", kBuiltins);
    } else if (file) {
        g.kind = GeometryKind::File;
        if (g.file.empty())
            fail(childPath(path, "file"), "must not be empty");
    } else {
        fail(path, "must have \"builtin\" or \"file\"");
    }
    if (const Json *seg = member(j, "segments"))
        g.segments = static_cast<int>(
            readInteger(*seg, childPath(path, "segments"), 3, kMaxSphereSegments));
    return g;
}

Transform readTransform(const Json &j, const std::string &path)
{
    expectObject(j, path);
    Transform t;
    if (const Json *v = member(j, "translate"))
        t.translate = readVec3(*v, childPath(path, "translate"));
    if (const Json *v = member(j, "rotateDeg"))
        t.rotateDeg = readVec3(*v, childPath(path, "rotateDeg"));
    if (const Json *v = member(j, "scale")) {
        const std::string sp = childPath(path, "scale");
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

Object readObject(const Json &j, const std::string &path, const MaterialResolver &resolver)
{
    expectObject(j, path);
    Object o;
    if (const Json *v = member(j, "name"))
        o.name = readString(*v, childPath(path, "name"));
    o.geometry = readGeometry(required(j, "geometry", path), childPath(path, "geometry"));
    if (const Json *v = member(j, "transform"))
        o.transform = readTransform(*v, childPath(path, "transform"));
    const Json &mj = required(j, "material", path);
    const std::string mp = childPath(path, "material");
    if (mj.is_string()) {
        const std::string name = mj.get<std::string>();
        std::optional<Material> m = findLibraryMaterial(name);
        if (!m && resolver)
            m = resolver(name);
        if (!m)
            fail(mp, "unknown material \"" + name + "\" (not a built-in library material"
                         + (resolver ? " or a saved preset)" : ")"));
        validateMaterial(*m, mp);  // a resolver's preset is held to the same rules
        o.material = *m;
        o.materialRef = name;
    } else if (mj.is_object()) {
        o.material = readMaterial(mj, mp);
    } else {
        fail(mp, "must be an object or the name of a material");
    }
    return o;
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
    s.shading.reflection = readChoice(required(shading, "reflection", "shading"),
                                      "shading.reflection", "reflection", kReflections);
    s.shading.interpolation = readChoice(required(shading, "interpolation", "shading"),
                                         "shading.interpolation", "interpolation", kInterpolations);
    if (const Json *output = member(root, "output")) {
        expectObject(*output, "output");
        if (const Json *enc = member(*output, "encoding"))
            s.encoding = readChoice(*enc, "output.encoding", "encoding", kEncodings);
    }
    s.lights = readLights(required(root, "lights", ""), "lights");

    const Json &objects = required(root, "objects", "");
    if (!objects.is_array())
        fail("objects", "must be an array");
    s.objects.reserve(objects.size());
    for (size_t i = 0; i < objects.size(); ++i)
        s.objects.push_back(readObject(objects[i], indexPath("objects", i), resolver));
    return s;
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
        g["builtin"] = choiceName(o.geometry.kind, kBuiltins);
        if (!o.geometry.file.empty())
            g["file"] = o.geometry.file;  // kept only for an exact round trip
    }
    if (o.geometry.kind == GeometryKind::Sphere || o.geometry.segments != defaults.segments)
        g["segments"] = o.geometry.segments;
    j["geometry"] = std::move(g);
    j["transform"] = OrderedJson{{"translate", vec3Json(o.transform.translate)},
                                 {"rotateDeg", vec3Json(o.transform.rotateDeg)},
                                 {"scale", vec3Json(o.transform.scale)}};
    if (referenceStillHolds(o))
        j["material"] = o.materialRef;
    else
        j["material"] = materialJson(o.material);
    return j;
}

std::string randomSuffix()
{
    static std::atomic<unsigned> counter{0};
    std::random_device rd;
    const unsigned long long x = (static_cast<unsigned long long>(rd()) << 20)
                                 ^ (static_cast<unsigned long long>(::getpid()) << 8)
                                 ^ counter.fetch_add(1);
    static const char digits[] = "abcdefghijklmnopqrstuvwxyz0123456789";
    std::string s;
    unsigned long long v = x;
    for (int i = 0; i < 8; ++i) {
        s += digits[v % 36];
        v /= 36;
    }
    return s;
}

} // namespace

Result<Scene> parseScene(const std::string &text, const std::string &fileLabel)
{
    return parseScene(text, fileLabel, MaterialResolver());
}

Result<Scene> parseScene(const std::string &text, const std::string &fileLabel,
                         const MaterialResolver &resolver)
{
    Result<Json> root = parseJsonText(text, fileLabel);
    if (!root)
        return root.error();
    try {
        return readSceneJson(root.value(), resolver);
    } catch (const JsonReadError &e) {
        return Error{fileLabel, e.where, e.reason};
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
    return parseScene(text.value(), path, resolver);
}

Result<bool> validateScene(const Scene &s)
{
    try {
        validateCamera(s.camera, "camera");
        validateFinite(s.background, "background");
        for (size_t i = 0; i < s.lights.size(); ++i)
            validateLight(s.lights[i], indexPath("lights", i));
        for (size_t i = 0; i < s.objects.size(); ++i) {
            const Object &o = s.objects[i];
            const std::string p = indexPath("objects", i);
            validateText(o.name, p + ".name");
            const Geometry &g = o.geometry;
            validateText(g.file, p + ".geometry.file");
            if (auto bad = pathProblem(g.file); bad && !g.file.empty())
                fail(p + ".geometry.file", *bad);
            if (g.segments < 3 || g.segments > kMaxSphereSegments)
                fail(p + ".geometry.segments",
                     "must be within [3, " + std::to_string(kMaxSphereSegments) + "]");
            if (g.kind == GeometryKind::File && g.file.empty())
                fail(p + ".geometry.file", "must not be empty");
            for (auto [v, key] : {std::pair{o.transform.translate, "translate"},
                                  std::pair{o.transform.rotateDeg, "rotateDeg"},
                                  std::pair{o.transform.scale, "scale"}})
                validateFinite(v, p + ".transform." + key);
            validateMaterial(o.material, p + ".material");
            validateText(o.materialRef, p + ".material");
        }
    } catch (const JsonReadError &e) {
        return Error{"", e.where, e.reason};
    }
    return true;
}

std::string writeScene(const Scene &s)
{
    OrderedJson doc = OrderedJson::object();
    doc["format"] = "phong-scene";
    doc["version"] = kSceneVersion;
    doc["camera"] = OrderedJson{{"eye", vec3Json(s.camera.eye)},
                                {"target", vec3Json(s.camera.target)},
                                {"up", vec3Json(s.camera.up)},
                                {"fovYDeg", numberJson(s.camera.fovYDeg)}};
    doc["background"] = vec3Json(s.background);
    doc["shading"] = OrderedJson{{"reflection", choiceName(s.shading.reflection, kReflections)},
                                 {"interpolation", choiceName(s.shading.interpolation, kInterpolations)}};
    doc["output"] = OrderedJson{{"encoding", choiceName(s.encoding, kEncodings)}};
    OrderedJson lights = OrderedJson::array();
    for (const Light &l : s.lights)
        lights.push_back(lightJson(l));
    doc["lights"] = std::move(lights);
    OrderedJson objects = OrderedJson::array();
    for (const Object &o : s.objects)
        objects.push_back(objectJson(o));
    doc["objects"] = std::move(objects);
    return dumpDocument(doc);
}

Result<bool> saveSceneFile(const Scene &scene, const std::string &path)
{
    Result<bool> valid = validateScene(scene);
    if (!valid) {
        Error e = valid.error();
        e.file = path;
        e.reason = "not saved: " + e.reason;
        return e;
    }
    return writeFileAtomically(path, writeScene(scene));
}

Result<bool> writeFileAtomically(const std::string &path, const std::string &bytes)
{
    namespace fs = std::filesystem;
    if (auto bad = pathProblem(path))
        return Error{path, "", *bad};
    const fs::path target(path);
    if (!target.has_filename())
        return Error{path, "", "is not a file name"};
    const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");

    // The temporary file lives in the target's folder so that rename() is atomic (same file
    // system); O_EXCL makes sure we never write through someone else's file or symlink.
    // (Built with append: GCC 12's -Wrestrict misfires on `"." + std::string` at -O3.)
    std::string prefix = ".";
    prefix.append(target.filename().string()).append(".tmp-");
    std::string tmp;
    int fd = -1;
    for (int attempt = 0; attempt < 100 && fd < 0; ++attempt) {
        tmp = (dir / (prefix + randomSuffix())).string();
        fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
        if (fd < 0 && errno != EEXIST)
            return Error{path, "", "cannot create a temporary file in " + dir.string() + ": "
                                       + errnoText(errno)};
    }
    if (fd < 0)
        return Error{path, "", "cannot create a temporary file in " + dir.string()};

    auto abandon = [&](const std::string &what, int err) -> Result<bool> {
        if (fd >= 0)
            ::close(fd);
        ::unlink(tmp.c_str());
        return Error{path, "", what + ": " + errnoText(err)};
    };

    // Keep the permissions of a file being replaced (best effort).
    struct stat old {};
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
    const int closed = ::close(fd);
    fd = -1;
    if (closed != 0)
        return abandon("cannot write", errno);
    if (::rename(tmp.c_str(), path.c_str()) != 0)
        return abandon("cannot replace the file", errno);

    // Make the rename itself durable (best effort: some file systems refuse to fsync a folder).
    const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (dfd >= 0) {
        (void)::fsync(dfd);
        ::close(dfd);
    }
    return true;
}

std::string resolveScenePath(const std::string &sceneFile, const std::string &relative)
{
    namespace fs = std::filesystem;
    const fs::path rel(relative);
    if (rel.is_absolute() || sceneFile.empty())
        return relative;
    const fs::path dir = fs::path(sceneFile).parent_path();
    return dir.empty() ? relative : (dir / rel).lexically_normal().string();
}

} // namespace core
