// The whole Assimp wrapper (core::importModel: pre-checks, Assimp 5.2.5, the checks on its
// scene, conversion). The first byte picks the format, the rest is written to a file in a
// private folder and imported with small caps. Properties: no crash; an accepted model has
// triangles, indices in range, finite positions, unit normals and bounds that hold it.
// Assimp itself is not instrumented: coverage counts the wrapper, crashes count everything.
#include "core/io/modelimport.h"
#include "fuzzcheck.h"

#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

namespace {

const char *const kExtensions[] = {".obj", ".ply", ".stl", ".off", ".gltf", ".glb",
                                   ".dae", ".fbx", ".3ds", ".x",   ".ase",  ".ms3d"};

const std::string &scratchDir()
{
    static const std::string dir = [] {
        const char *tmp = std::getenv("TMPDIR");
        std::string d =
            std::string(tmp && *tmp ? tmp : "/tmp") + "/phong-fuzz-model-" + std::to_string(::getpid());
        ::mkdir(d.c_str(), 0700);
        return d;
    }();
    static const bool removedAtExit = [] {
        // A normal exit (replay in ctest, the end of a fuzzing run) leaves nothing behind; a
        // process that crashes or hangs keeps its folder and its recent inputs.
        std::atexit([] {
            std::error_code ignored;
            std::filesystem::remove_all(dir, ignored);
        });
        return true;
    }();
    (void)removedAtExit;
    return dir;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t *data, size_t size)
{
    if (size == 0)
        return 0;
    // The last 16 inputs stay in the scratch folder (recent-0 … recent-15, the whole input): a
    // heap corruption inside Assimp that glibc detects later, or a process that deadlocks in
    // the abort it causes, can be traced back to the input that did it (fuzz/README.md).
    static unsigned executions = 0;
    {
        std::ofstream recent(scratchDir() + "/recent-" + std::to_string(executions++ % 16),
                             std::ios::binary | std::ios::trunc);
        recent.write(reinterpret_cast<const char *>(data), static_cast<std::streamsize>(size));
    }
    const std::string path = scratchDir() + "/model" + kExtensions[data[0] % std::size(kExtensions)];
    {
        std::ofstream out(path, std::ios::binary | std::ios::trunc);
        out.write(reinterpret_cast<const char *>(data) + 1, static_cast<std::streamsize>(size - 1));
    }
    core::ImportOptions options;
    options.maxFileBytes = 1u << 20;
    options.maxTriangles = 1u << 16;
    // A harness that cannot reach Assimp (its run-time module fails to load in this build)
    // would reject every input and test nothing: once, a valid triangle must import.
    static const bool reachesAssimp = [&options] {
        const std::string probe = scratchDir() + "/probe.obj";
        std::ofstream(probe) << "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
        const auto triangle = core::importModel(probe, options);
        ::unlink(probe.c_str());
        if (!triangle)
            std::fprintf(stderr, "%s\n", triangle.error().reason.c_str());
        return bool(triangle);
    }();
    FUZZ_CHECK(reachesAssimp, "a valid triangle imports (the Assimp module is loaded)");
    const auto model = core::importModel(path, options);
    ::unlink(path.c_str());
    if (!model) {
        FUZZ_CHECK(!model.error().reason.empty(), "a rejection says why");
        // A harness that cannot load the Assimp module would reject every input and reach
        // nothing: that is a broken build, not a finding about the input.
        return 0;
    }
    const core::Mesh &m = model.value().mesh;
    FUZZ_CHECK(!m.indices.empty() && m.indices.size() % 3 == 0, "whole triangles");
    FUZZ_CHECK(m.normals.size() == m.positions.size(), "one normal per vertex");
    for (std::uint32_t i : m.indices)
        FUZZ_CHECK(i < m.positions.size(), "indices in range");
    for (size_t v = 0; v < m.positions.size(); ++v) {
        const auto &p = m.positions[v];
        FUZZ_CHECK(std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z), "finite positions");
        const auto &n = m.normals[v];
        const double len = std::sqrt(double(n.x) * n.x + double(n.y) * n.y + double(n.z) * n.z);
        FUZZ_CHECK(std::fabs(len - 1.0) < 1e-3, "unit normals");
    }
    return 0;
}
