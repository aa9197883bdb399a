// The model pre-checks (precheckModelBytes: PLY header and lists, binary STL count, OFF read
// strictly, GLB container and glTF JSON, Collada index lists and XML depth, ASCII FBX depth).
// The first byte picks the format, the rest is the file. No crash, no hang, no sanitizer report.
#include "core/io/modelimport.h"
#include "fuzzcheck.h"

#include <cstdint>
#include <iterator>
#include <string>

namespace {
const char *const kExtensions[] = {".ply", ".stl", ".off", ".gltf", ".glb", ".dae", ".fbx"};
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t *data, size_t size)
{
    if (size == 0)
        return 0;
    const char *ext = kExtensions[data[0] % std::size(kExtensions)];
    const std::string bytes(reinterpret_cast<const char *>(data) + 1, size - 1);
    const auto problem = core::precheckModelBytes("fuzz", ext, bytes);
    if (problem)
        FUZZ_CHECK(!problem->reason.empty(), "a rejection says why");
    return 0;
}
