#pragma once
// Scene files, format "phong-scene" version 1 (CONTRACT §2), read strictly and written
// losslessly. Parsing uses nlohmann-json (see docs/scene-format.md for why).
#include "core/io/error.h"
#include "core/model/scene.h"

#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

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

/// Resolves a string material that is not in the built-in library (e.g. a saved preset of
/// the user's); nullopt when unknown. The built-in library is always asked first.
using MaterialResolver = std::function<std::optional<Material>(const std::string &name)>;
/// parseScene / readSceneFile that also look string materials up through `resolver`.
Result<Scene> parseScene(const std::string &text, const std::string &fileLabel,
                         const MaterialResolver &resolver);
Result<Scene> readSceneFile(const std::string &path, const MaterialResolver &resolver);

/// Checks a scene value against every value rule of CONTRACT §2 (finite numbers, ranges,
/// non-zero directions, camera). The Error has the JSON path the value would have in a file.
Result<void> validateScene(const Scene &scene);

/// Every key the scene reader reads, at any depth, each once in schema order ("format",
/// "camera", "eye", …, "angularDiameterDeg", …): the keys a JSON path of a scene may name, so
/// what the editor's words for a path (ui/editing/userwords.h) must cover.
std::vector<std::string> sceneFieldKeys();

/// The path of a `{"file": …}` geometry as a program opens it: `relative` resolved against the
/// folder of `sceneFile` (absolute paths and an empty `sceneFile` leave it unchanged).
std::string resolveScenePath(const std::string &sceneFile, const std::string &relative);
/// The scene as v1 JSON (2-space indent, trailing newline); parseScene(writeScene(s)) == s.
std::string writeScene(const Scene &scene);
/// Validates (validateScene), then writes atomically (temporary file in the same folder, then
/// rename); the old file stays intact on any failure.
Result<void> saveSceneFile(const Scene &scene, const std::string &path);

/// Writes `bytes` to `path` atomically: a temporary file beside it, fsync, rename.
/// On failure nothing at `path` changes and no temporary file is left. The temporary file is
/// ".NAME.tmp-PID-XXXXXXXX" (PID: the writer's); each write first removes the temporary files
/// in the folder whose writer is gone (removeStaleTemporaryFiles).
Result<void> writeFileAtomically(const std::string &path, std::string_view bytes);

/// Removes from `folder` every ".NAME.tmp-PID-XXXXXXXX" file (a regular file of this user)
/// whose PID names no running process (kill(PID, 0) fails with ESRCH); files of live writers,
/// this process's own and anything else are kept. Returns how many were removed.
size_t removeStaleTemporaryFiles(const std::string &folder);

/// Installs SIGINT and SIGTERM handlers that remove the temporary files of writes in progress
/// (writeFileAtomically), write "PROGRAM: interrupted (SIGINT); nothing was written" on stderr
/// and exit with 128 + the signal (130, 143). A signal that finds a write's rename already
/// decided lets it finish, then exits the same way, saying the complete file was kept. For
/// commands (phong-render); the editor has its own shutdown.
void removeTemporaryFilesOnSignals(const char *program);

}  // namespace core
