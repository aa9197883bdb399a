// Material presets ("phong-material" v1). Properties as for scenes: no crash; an accepted
// preset writes and reads back to the same material and the same text.
#include "core/io/presetio.h"
#include "fuzzcheck.h"

#include <cstdint>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t *data, size_t size)
{
    const std::string text(reinterpret_cast<const char *>(data), size);
    const core::Result<core::Material> first = core::parseMaterialPreset(text, "fuzz.json");
    if (!first)
        return 0;
    const std::string written = core::writeMaterialPreset(first.value());
    const core::Result<core::Material> second = core::parseMaterialPreset(written, "written.json");
    FUZZ_CHECK(second.ok(), "a written material preset reads back");
    FUZZ_CHECK(second.value() == first.value(), "parse -> write -> parse keeps the material");
    FUZZ_CHECK(core::writeMaterialPreset(second.value()) == written, "writing is stable");
    return 0;
}
