#pragma once
// The value rules of CONTRACT §2 on the value types themselves: one place for every rule and
// its message. The scene and preset readers (core/io) check what they read with these, the
// Document checks an edit with them before pushing it (no serialising), and the writers
// refuse what they refuse. Nothing throws; a problem is a value.
#include "core/model/scene.h"

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

namespace core {

/// Largest sphere `segments` accepted: 1024 longitudes × 512 latitudes ≈ 0.5 M vertices.
inline constexpr int kMaxSphereSegments = 1024;

/// A value that breaks a rule: where, as the JSON path the value would have in a file
/// relative to the value checked ("cutoffDeg", "geometry.file"; "" for the value itself), and
/// why ("must be within [0, 180]": lower case, no trailing period).
struct Problem
{
    std::string where;
    std::string reason;
    bool operator==(const Problem &) const = default;
};

/// Length of the valid UTF-8 sequence starting at text[i] (RFC 3629: no overlongs, no
/// surrogates, ≤ U+10FFFF) with its code point in `cp`, or 0 if it is not one (or i is past
/// the end). The one UTF-8 rule of the project (JSON text, names, error lines).
size_t decodeUtf8(std::string_view text, size_t i, char32_t &cp);
/// decodeUtf8's length alone.
size_t utf8SequenceLength(std::string_view text, size_t i);
/// Whether `text` is well-formed UTF-8 (RFC 3629).
bool isValidUtf8(std::string_view text);

/// Why `path` cannot be handed to the OS as it is, or nullopt: a NUL byte (the OS would open
/// the path cut there, which is not the file the name says) or another control character
/// (C0, DEL), reported with its byte position counted from 1, e.g.
/// "the path has a NUL byte (\x00) at byte 9" (an empty path: "the path is empty").
std::optional<std::string> pathProblem(std::string_view path);

/// Name (UTF-8), ka, kd, ks finite and ≥ 0, shininess finite and ≥ 0, km (CONTRACT §5) finite and ≥ 0,
/// kdMap and ksMap (CONTRACT §6), where given, UTF-8 paths without a control character.
std::optional<Problem> materialProblem(const Material &m);
/// Name (UTF-8), intensity finite ≥ 0, position finite, direction finite and non-zero,
/// attenuation finite ≥ 0 and not all zero, cutoff in [0, 180], exponent ≥ 0, radius ≥ 0,
/// angular diameter in [0, 90] — for every type (a type's unused fields are kept, so they
/// are held to the same rules).
std::optional<Problem> lightProblem(const Light &l);
/// eye and target finite and different, up finite, non-zero and not parallel to the view
/// direction (sine of the angle > 1e-9), fovYDeg in (0, 180).
std::optional<Problem> cameraProblem(const Camera &c);
/// CONTRACT §5: bounces in [0, kMaxBounces], a finite non-negative environment.
std::optional<Problem> illuminationProblem(const Illumination &i);
/// Name and material reference UTF-8, geometry (segments in [3, kMaxSphereSegments], the crease
/// angle in [0, 180], a File
/// geometry names a file, a file path the OS can be given), transform finite, the material.
std::optional<Problem> objectProblem(const Object &o);
/// Every rule above for the camera, the background (finite), the illumination, each light and each object;
/// `where` is the whole path ("lights[1].cutoffDeg", "objects[0].transform.scale").
std::optional<Problem> sceneProblem(const Scene &s);

}  // namespace core
