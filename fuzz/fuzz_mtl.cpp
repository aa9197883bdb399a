// Wavefront MTL reader. No crash; an accepted library writes and reads back to the same
// materials (names are one trimmed line, so writeMtl keeps them) and the same text.
#include "core/io/mtl.h"
#include "fuzzcheck.h"

#include <cstdint>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t *data, size_t size)
{
    const std::string text(reinterpret_cast<const char *>(data), size);
    const auto first = core::parseMtl(text, "fuzz.mtl");
    if (!first)
        return 0;
    const std::string written = core::writeMtl(first.value());
    const auto second = core::parseMtl(written, "written.mtl");
    FUZZ_CHECK(second.ok(), "a written MTL reads back");
    FUZZ_CHECK(second.value().size() == first.value().size(), "every material is written");
    FUZZ_CHECK(core::writeMtl(second.value()) == written, "writing is stable");
    return 0;
}
