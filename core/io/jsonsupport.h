#pragma once
// Private to phong_io (it includes nlohmann-json, which phong_io links PRIVATE): the strict JSON
// reading shared by scene files and presets, so that a light in a light-rig preset and a light
// in a scene are read and validated by the same code and fail with the same messages.
//
// Inside this layer a problem is thrown as a JsonReadError {where, reason}; the public entry
// points (sceneio.cpp, presetio.cpp) catch it and return it as a core::Error with the file name.
#include "core/io/error.h"
#include "core/model/scene.h"

#include <nlohmann/json.hpp>

#include <cstddef>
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
/// Largest sphere `segments` accepted: 1024 longitudes × 512 latitudes ≈ 0.5 M vertices.
inline constexpr int kMaxSphereSegments = 1024;

struct JsonReadError
{
    std::string where;
    std::string reason;
};

/// "line L, column C" of a byte offset (0-based) in `text`; lines count '\n', columns count
/// UTF-8 code points from 1.
std::string lineColumn(std::string_view text, size_t offset);

/// Parses JSON text strictly: valid UTF-8 only, nesting ≤ kMaxJsonDepth, no duplicate keys, no
/// number that overflows a double; errors carry "line L, column C" (or the JSON path of a
/// duplicate key). Never recurses on the input's depth.
Result<Json> parseJsonText(const std::string &text, const std::string &fileLabel);

/// Reads a whole regular file of at most `maxBytes` bytes that is not empty and has no NUL byte
/// (a JSON text never does). FIFOs and devices are refused without blocking.
Result<std::string> readTextFile(const std::string &path, size_t maxBytes);

/// `strerror(err)` with a lower-case first letter (Error reasons are lower case).
std::string errnoText(int err);

// ---- paths -------------------------------------------------------------------------------
std::string childPath(const std::string &path, std::string_view key);
std::string indexPath(const std::string &path, size_t index);

// ---- typed reading (throw JsonReadError) -------------------------------------------------
/// Throws "must be an object" unless `j` is one.
void expectObject(const Json &j, const std::string &path);
/// The member `key` of object `obj`, or nullptr when absent.
const Json *member(const Json &obj, std::string_view key);
/// The member `key`, or throws "<path>.<key>: is required".
const Json &required(const Json &obj, std::string_view key, const std::string &path);
double readNumber(const Json &j, const std::string &path);
/// An integral number (64 and 64.0 both count) within [lo, hi].
long long readInteger(const Json &j, const std::string &path, long long lo, long long hi);
bool readBool(const Json &j, const std::string &path);
std::string readString(const Json &j, const std::string &path);
/// Exactly three finite numbers.
Vec3 readVec3(const Json &j, const std::string &path);

/// Checks "format" (== `format`) and "version" (1 ≤ version ≤ `maxVersion`).
void checkHeader(const Json &root, std::string_view format, int maxVersion);

/// An inline material object {name?, ka, kd, ks, shininess}, validated.
Material readMaterial(const Json &j, const std::string &path);
/// One light object of CONTRACT §2, validated.
Light readLight(const Json &j, const std::string &path);
/// An array of lights; elements' paths are `path[i]`.
std::vector<Light> readLights(const Json &j, const std::string &path);

// ---- validation of values (throw JsonReadError); shared by reading and validateScene --------
void validateMaterial(const Material &m, const std::string &path);
void validateLight(const Light &l, const std::string &path);
void validateCamera(const Camera &c, const std::string &path);
/// Whether `text` is well-formed UTF-8 (RFC 3629).
bool isValidUtf8(std::string_view text);
/// Throws "must be valid UTF-8" unless `s` is (names from the editor end up in JSON text).
void validateText(const std::string &s, const std::string &path);
/// Throws "must be finite" unless all three components are.
void validateFinite(const Vec3 &v, const std::string &path);

// ---- writing ------------------------------------------------------------------------------
/// A number as JSON: integral values (|x| < 2^53, not -0) as integers for readability, others
/// as doubles, which nlohmann prints in the shortest form that reads back to the same double.
OrderedJson numberJson(double x);
OrderedJson vec3Json(const Vec3 &v);
OrderedJson materialJson(const Material &m);
OrderedJson lightJson(const Light &l);
/// 2-space indent, UTF-8 kept as is, trailing newline.
std::string dumpDocument(const OrderedJson &doc);

/// Lower-case name of a light type as written in files ("ambient", "point", …).
std::string_view lightTypeName(LightType t);

} // namespace core::jsonio
