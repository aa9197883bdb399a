#pragma once
// Scene files, format "phong-scene" version 1 (CONTRACT §2), read strictly and written
// losslessly. Parsing uses nlohmann-json (see docs/scene-format.md for why).
#include "core/io/error.h"
#include "core/model/scene.h"

#include <string>

namespace core {

/// Largest scene file accepted (bytes); larger files are rejected before parsing.
inline constexpr size_t kMaxSceneFileBytes = 64u * 1024u * 1024u;

/// Parses scene JSON text. `fileLabel` names the source in errors. Every rejection rule of
/// CONTRACT §2 gives an Error whose `where` is the JSON path (e.g. "lights[1].cutoffDeg") and
/// whose reason says what is wrong ("must be within [0, 180]"); syntax errors give
/// "line L, column C". A string material ("gold") is resolved through the built-in library.
Result<Scene> parseScene(const std::string &text, const std::string &fileLabel = "");
/// Reads and parses a scene file (missing, directory, empty, too large, binary: an Error).
Result<Scene> readSceneFile(const std::string &path);
/// The scene as v1 JSON (2-space indent, trailing newline); parseScene(writeScene(s)) == s.
std::string writeScene(const Scene &scene);
/// Writes atomically (temporary file in the same folder, then rename); the old file stays
/// intact on any failure.
Result<bool> saveSceneFile(const Scene &scene, const std::string &path);

/// Writes `bytes` to `path` atomically: a temporary file beside it, fsync, rename.
/// On failure nothing at `path` changes and no temporary file is left.
Result<bool> writeFileAtomically(const std::string &path, const std::string &bytes);

} // namespace core
