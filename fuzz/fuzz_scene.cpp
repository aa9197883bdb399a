// Scene reader (CONTRACT §2) on arbitrary bytes. Properties: parseScene never crashes; a scene
// it accepts passes validateScene, and parse → write → parse gives the same scene and the same
// text again (writeScene is lossless and stable).
#include "core/io/sceneio.h"
#include "fuzzcheck.h"

#include <cstdint>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t *data, size_t size)
{
    const std::string text(reinterpret_cast<const char *>(data), size);
    const core::Result<core::Scene> first = core::parseScene(text, "fuzz.json");
    if (!first) {
        FUZZ_CHECK(!first.error().reason.empty(), "a rejection says why");
        return 0;
    }
    FUZZ_CHECK(core::validateScene(first.value()).ok(), "an accepted scene is valid");
    const std::string written = core::writeScene(first.value());
    const core::Result<core::Scene> second = core::parseScene(written, "written.json");
    FUZZ_CHECK(second.ok(), "a written scene reads back");
    FUZZ_CHECK(second.value() == first.value(), "parse -> write -> parse keeps the scene");
    FUZZ_CHECK(core::writeScene(second.value()) == written, "writing is stable");
    return 0;
}
