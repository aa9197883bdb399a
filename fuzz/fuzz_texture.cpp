// Texture decoding (CONTRACT §6, core::decodeTexture: PNG and JPEG through stb_image). No crash,
// no allocation beyond what the header's size allows; an accepted texture has the size the
// project accepts (core::imageSizeAllowed), exactly 3·W·H bytes, and samples to values in [0, 1]
// in both encodings; a rejection says why.
#include "core/io/textureio.h"
#include "core/model/image.h"
#include "core/model/texturelookup.h"
#include "fuzzcheck.h"

#include <cstdint>
#include <string_view>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t *data, size_t size)
{
    const std::string_view bytes(reinterpret_cast<const char *>(data), size);
    const core::Result<core::Texture> t = core::decodeTexture(bytes, "fuzz.png");
    if (!t) {
        FUZZ_CHECK(!t.error().reason.empty(), "a rejection says why");
        return 0;
    }
    const core::Texture &tex = t.value();
    FUZZ_CHECK(core::imageSizeAllowed(tex.width, tex.height), "an accepted size is one the project accepts");
    FUZZ_CHECK(tex.rgb.size() == size_t(tex.width) * size_t(tex.height) * 3, "three bytes a texel");
    for (const core::Encoding e : {core::Encoding::Direct, core::Encoding::Srgb})
        for (const glm::dvec2 uv : {glm::dvec2(0.0, 0.0), glm::dvec2(0.37, -2.6), glm::dvec2(1e9, 0.5)}) {
            const glm::dvec3 v = core::textureAt(tex, uv, e);
            for (int k = 0; k < 3; ++k)
                FUZZ_CHECK(v[k] >= 0.0 && v[k] <= 1.0, "T lies in [0, 1]");
        }
    return 0;
}
