#pragma once
// core::importModel run where it can be abandoned: in a child process (fork), with a time
// limit, a memory limit and a cancel flag. Assimp 5.2.5 can hang or allocate without bound on
// files our pre-checks do not foresee; a child that hangs, crashes or runs out of memory is
// killed and becomes an Error, and the caller (phong-render, the editor's loader thread) never
// waits longer than the time limit, nor longer than one poll (50 ms) after a cancel.
#include "core/io/modelimport.h"

#include <atomic>
#include <cstdint>
#include <functional>
#include <string>

namespace core {

/// Built-in time limit of one model import: 120 s. PHONG_MODEL_TIME_LIMIT_S (a positive whole
/// number of seconds) overrides it.
inline constexpr double kDefaultModelTimeLimitSeconds = 120.0;
double defaultModelTimeLimitSeconds();
/// Built-in address-space limit of the import process: 16 GiB; PHONG_MODEL_MEMORY_MIB overrides.
inline constexpr std::uint64_t kDefaultModelMemoryBytes = 16ull << 30;
std::uint64_t defaultModelMemoryBytes();

struct IsolatedImportOptions
{
    ImportOptions import;  ///< caps as for importModel; its progress is called in this process
    double timeLimitSeconds = defaultModelTimeLimitSeconds();
    std::uint64_t memoryLimitBytes = defaultModelMemoryBytes();  ///< RLIMIT_AS (not under ASan)
    /// When set and true, the import stops: the child is killed, the Error is "cancelled".
    const std::atomic<bool> *cancel = nullptr;
    /// Tests only: runs in the child before the import (to make it hang or crash).
    std::function<void()> inChildBeforeImport;
};

/// importModel(path, options.import) in a child process. The same model or Error as importModel,
/// or: "cancelled"; "the import took longer than N s and was stopped (PHONG_MODEL_TIME_LIMIT_S
/// raises the limit)"; "the import ran out of memory …"; "the importer crashed (signal N)".
/// The environment variable PHONG_TEST_IMPORT_STALL=1 makes every child hang (tests of the
/// editor's cancel).
Result<ImportedModel> importModelIsolated(const std::string &path, const IsolatedImportOptions &options = {});

}  // namespace core
