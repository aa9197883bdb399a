// Light-rig presets ("phong-lights" v1). No crash; an accepted rig writes and reads back to the
// same lights and the same text.
#include "core/io/presetio.h"
#include "fuzzcheck.h"

#include <cstdint>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t *data, size_t size)
{
    const std::string text(reinterpret_cast<const char *>(data), size);
    const auto first = core::parseLightRigPreset(text, "fuzz.json");
    if (!first)
        return 0;
    const std::string written = core::writeLightRigPreset(first.value());
    const auto second = core::parseLightRigPreset(written, "written.json");
    FUZZ_CHECK(second.ok(), "a written light rig reads back");
    FUZZ_CHECK(second.value() == first.value(), "parse -> write -> parse keeps the lights");
    FUZZ_CHECK(core::writeLightRigPreset(second.value()) == written, "writing is stable");
    return 0;
}
