#pragma once
// Private to phong_io (it includes nlohmann-json, which phong_io links PRIVATE): the strict JSON
// reading shared by scene files and presets, so that a light in a light-rig preset and a light
// in a scene are read and validated by the same code and fail with the same messages.
//
// Inside this layer a problem is thrown as a JsonReadError {where, reason}; the public entry
// points (sceneio.cpp, presetio.cpp) catch it and return it as a core::Error with the file name.
#include "core/io/error.h"
#include "core/model/scene.h"
#include "core/model/validation.h"

#include <nlohmann/json.hpp>

#include <cstddef>
#include <iterator>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace core::jsonio {

using Json = nlohmann::json;
/// Writing keeps insertion order so files read top-down as in the contract ("format" first).
using OrderedJson = nlohmann::ordered_json;

/// Deepest nesting of arrays/objects accepted. Scenes nest 4 levels; the limit only exists so
/// that hostile input ("[[[[…" 100 000 deep) is rejected at the place it goes too deep.
inline constexpr int kMaxJsonDepth = 256;

struct JsonReadError
{
    std::string where;
    std::string reason;
};

/// The JSON path of a value ("lights[1].cutoffDeg") as a chain of links on the reader's stack,
/// turned into text only when an error names it (str()). A link points to its parent, so a
/// path must not outlive the path it was made from: pass `path.key("eye")` down a call, keep
/// a named JsonPath in a local for longer.
class JsonPath
{
public:
    /// The document root ("").
    JsonPath() = default;
    /// A path starting with `key` (a literal: "camera", "shading.reflection"; "" is the root).
    JsonPath(const char *key) : m_key(key), m_kind(key && *key ? Kind::Key : Kind::Root) { }
    JsonPath key(std::string_view k) const { return JsonPath(this, k); }
    JsonPath index(size_t i) const { return JsonPath(this, i); }
    std::string str() const;

private:
    enum class Kind { Root, Key, Index };
    JsonPath(const JsonPath *parent, std::string_view k) : m_parent(parent), m_key(k), m_kind(Kind::Key) { }
    JsonPath(const JsonPath *parent, size_t i) : m_parent(parent), m_index(i), m_kind(Kind::Index) { }
    const JsonPath *m_parent = nullptr;
    std::string_view m_key;
    size_t m_index = 0;
    Kind m_kind = Kind::Root;
};

/// What a reader reads of a document, so that the parser stores only that (the rest is
/// checked for syntax and dropped): an object's known keys with their own schemas, an array's
/// element schema and the most elements it may have. A member whose schema is nullptr is a
/// leaf: a scalar is stored, an array keeps its first kLeafArrayKeep elements (enough for
/// "must be an array of 3 numbers" to be said of a longer one), nested containers are stored
/// empty. See docs/scene-format.md, "Limits".
struct JsonSchema
{
    struct Member
    {
        std::string_view key;
        const JsonSchema *schema;  ///< nullptr: a leaf
    };
    const Member *members = nullptr;  ///< object: the keys read (nullptr: not an object)
    size_t memberCount = 0;
    const JsonSchema *element = nullptr;  ///< array: the elements' schema (nullptr: leaves)
    size_t maxElements = 0;               ///< array: the limit (0: not an array)
    const char *elementNoun = "";         ///< "lights", for "more than 1024 lights"
};
inline constexpr size_t kLeafArrayKeep = 4;
/// Longest string token anywhere in a file, keys and ignored values included, in bytes: the
/// JSON lexer holds a string twice while reading it, so this bounds what one token costs.
inline constexpr size_t kMaxStringTokenBytes = 1u << 20;
/// Longest string value a reader stores (names, paths, enumerations), in bytes.
inline constexpr size_t kMaxStringBytes = 65536;

/// Most lights in a scene or light rig, and most objects in a scene.
inline constexpr size_t kMaxLights = 1024;
inline constexpr size_t kMaxObjects = 10000;
/// Most saved views in a scene (the optional "views").
inline constexpr size_t kMaxViews = 256;

const JsonSchema &sceneSchema();
const JsonSchema &materialPresetSchema();
const JsonSchema &lightRigPresetSchema();

/// The format and newest version a document must have; checked while parsing, as soon as the
/// parser has met both values (or "format" alone when it is wrong).
struct HeaderRule
{
    std::string_view format;
    int maxVersion = 1;
};

/// "line L, column C" of a byte offset (0-based) in `text`; lines count '\n', columns count
/// UTF-8 code points from 1.
std::string lineColumn(std::string_view text, size_t offset);

/// Parses JSON text strictly: valid UTF-8 only, nesting ≤ kMaxJsonDepth, no duplicate keys, no
/// number that overflows a double; errors carry "line L, column C" (or the JSON path of a
/// duplicate key). Never recurses on the input's depth. With a schema, only what it names is
/// stored (duplicate keys are then checked among the stored keys) and arrays are held to its
/// limits; with a header rule, a wrong format or a newer version stops the parse where it is
/// met. Both errors name their JSON path.
Result<Json> parseJsonText(const std::string &text, const std::string &fileLabel,
                           const JsonSchema *schema = nullptr, const HeaderRule *header = nullptr);

/// Reads a whole regular file of at most `maxBytes` bytes that is not empty (a path with a
/// control character, a directory, a FIFO or a device: an Error, without blocking).
Result<std::string> readFileBytes(const std::string &path, size_t maxBytes);
/// readFileBytes of a file that has no NUL byte (a JSON text never does).
Result<std::string> readTextFile(const std::string &path, size_t maxBytes);

/// `strerror(err)` with a lower-case first letter (Error reasons are lower case).
std::string errnoText(int err);

// ---- typed reading (throw JsonReadError) -------------------------------------------------
/// Throws "must be an object" unless `j` is one.
void expectObject(const Json &j, const JsonPath &path);
/// The member `key` of object `obj`, or nullptr when absent.
const Json *member(const Json &obj, std::string_view key);
/// The member `key`, or throws "<path>.<key>: is required".
const Json &required(const Json &obj, std::string_view key, const JsonPath &path);
double readNumber(const Json &j, const JsonPath &path);
/// An integral number (64 and 64.0 both count) within [lo, hi].
long long readInteger(const Json &j, const JsonPath &path, long long lo, long long hi);
bool readBool(const Json &j, const JsonPath &path);
std::string readString(const Json &j, const JsonPath &path);
/// Exactly three finite numbers.
Vec3 readVec3(const Json &j, const JsonPath &path);

/// Checks "format" (== `format`) and "version" (1 ≤ version ≤ `maxVersion`).
void checkFormatValue(const Json &value, std::string_view format);
void checkVersionValue(const Json &value, int maxVersion);
void checkHeader(const Json &root, std::string_view format, int maxVersion);

/// An inline material object {name?, ka, kd, ks, shininess}, validated.
Material readMaterial(const Json &j, const JsonPath &path);
/// One light object of CONTRACT §2, validated.
Light readLight(const Json &j, const JsonPath &path);
/// An array of lights; elements' paths are `path[i]`.
std::vector<Light> readLights(const Json &j, const JsonPath &path);

// ---- validation of values: the rules are core/model/validation.h's ---------------------
/// Throws `problem` (if any) as a JsonReadError at `path` + its place.
void check(const std::optional<Problem> &problem, const JsonPath &path);

// ---- writing ------------------------------------------------------------------------------
/// A number as JSON: integral values (|x| < 2^53, not -0) as integers for readability, others
/// as doubles, which nlohmann prints in the shortest form that reads back to the same double.
OrderedJson numberJson(double x);
OrderedJson vec3Json(const Vec3 &v);
OrderedJson materialJson(const Material &m);
OrderedJson lightJson(const Light &l);
/// 2-space indent, UTF-8 kept as is, trailing newline.
std::string dumpDocument(const OrderedJson &doc);

}  // namespace core::jsonio
