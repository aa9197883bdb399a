#include "core/io/imageio.h"

#include "core/io/errorline.h"

#include "core/io/sceneio.h"

#include <algorithm>
#include <cctype>
#include <climits>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <vector>

#include <zlib.h>

namespace {

/// zlib level for PNG data. 1 (Z_BEST_SPEED) because renders are mostly flat colour, which
/// PNG's row filters turn into long runs that the fastest level already finds; higher levels
/// cost time for a few percent of size (docs/performance.md "PNG compression").
constexpr int kPngZlibLevel = 1;

/// stb_image_write's compression hook, through zlib (Debian zlib1g) instead of stb's own
/// compressor or a hand-written deflate. The buffer is malloc()ed: stb frees it with free().
unsigned char *zlibCompress(unsigned char *data, int dataLen, int *outLen, int /*quality*/)
{
    const uLong n = dataLen > 0 ? uLong(dataLen) : 0;
    uLongf capacity = compressBound(n);
    auto *out = static_cast<unsigned char *>(std::malloc(capacity));
    if (!out)
        return nullptr;
    if (compress2(out, &capacity, data, n, kPngZlibLevel) != Z_OK) {
        std::free(out);
        return nullptr;
    }
    *outLen = int(capacity);
    return out;
}

}  // namespace

// stb is the one place image bytes are encoded and decoded; its implementation lives in this
// file only, with its own warnings silenced (they are stb's, not ours).
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
#pragma GCC diagnostic ignored "-Wsign-compare"
#pragma GCC diagnostic ignored "-Wunused-parameter"
#pragma GCC diagnostic ignored "-Wunused-function"
#pragma GCC diagnostic ignored "-Wimplicit-fallthrough"
#pragma GCC diagnostic ignored "-Wdouble-promotion"
#pragma GCC diagnostic ignored "-Wpedantic"
#pragma GCC diagnostic ignored "-Wshadow"
#pragma GCC diagnostic ignored "-Wcast-qual"
#pragma GCC diagnostic ignored "-Wconversion"
#define STB_IMAGE_WRITE_IMPLEMENTATION
#define STBIW_ZLIB_COMPRESS zlibCompress
#define STB_IMAGE_WRITE_STATIC
#define STBI_WRITE_NO_STDIO
#include <stb_image_write.h>
#define STB_IMAGE_IMPLEMENTATION
#define STB_IMAGE_STATIC
#define STBI_NO_STDIO
#define STBI_ONLY_PNG
#define STBI_ONLY_JPEG
#include <stb_image.h>
#pragma GCC diagnostic pop

namespace core {

namespace {

enum class Format { Png, Jpeg, Unknown };

Format formatOf(const std::string &path)
{
    const size_t slash = path.find_last_of('/');
    const size_t dot = path.find_last_of('.');
    if (dot == std::string::npos || (slash != std::string::npos && dot < slash))
        return Format::Unknown;
    std::string ext = path.substr(dot + 1);
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return char(std::tolower(c)); });
    if (ext == "png")
        return Format::Png;
    if (ext == "jpg" || ext == "jpeg")
        return Format::Jpeg;
    return Format::Unknown;
}

void appendBytes(void *context, void *data, int size)
{
    auto *out = static_cast<std::string *>(context);
    out->append(static_cast<const char *>(data), size_t(size));
}

/// 8-bit values floor(255·v + 0.5) of the clamped v (NaN → 0). `v > 0 ? v : 0` is maxps and
/// maps NaN to 0; a float times 255 is exact in double, so the rounding is the contract's.
/// GCC if-converts (and so vectorizes) these comparisons only without -ftrapping-math; the
/// project never enables floating-point traps, so the attribute changes no result.
__attribute__((optimize("no-trapping-math"))) void quantize(const float *src, std::uint8_t *dst, size_t n)
{
    for (size_t k = 0; k < n; ++k) {
        float v = src[k];
        v = v > 0.0f ? v : 0.0f;
        v = v < 1.0f ? v : 1.0f;
        dst[k] = std::uint8_t(int(double(v) * 255.0 + 0.5));
    }
}

}  // namespace

Result<void> writeImageFile(const Image &image, const std::string &path)
{
    if (auto bad = pathProblem(path))
        return Error {path, "", *bad};
    const Format format = formatOf(path);
    if (format == Format::Unknown)
        return Error {path, "", "unsupported image format (use .png, .jpg or .jpeg)"};
    if (image.empty() || image.rgba.size() != size_t(image.width) * size_t(image.height) * 4)
        return Error {path, "", "empty image"};
    if (image.width > INT_MAX / 4 || image.height > 65535)
        return Error {path, "", "image too large"};
    // CONTRACT §1's floor(255·v + 0.5) on the clamped value; for v in [0, 1] the truncation of
    // a positive number is its floor, which spares a libm call per channel.
    std::vector<std::uint8_t> rgba(image.rgba.size());
    quantize(image.rgba.data(), rgba.data(), rgba.size());
    std::string bytes;
    int ok = 0;
    if (format == Format::Png) {
        ok = stbi_write_png_to_func(appendBytes, &bytes, image.width, image.height, 4, rgba.data(),
                                    image.width * 4);
    } else {
        // JPEG has no alpha: the colour channels are written as they are.
        std::vector<std::uint8_t> rgb(size_t(image.width) * size_t(image.height) * 3);
        for (size_t k = 0, n = size_t(image.width) * size_t(image.height); k < n; ++k)
            std::copy_n(&rgba[4 * k], 3, &rgb[3 * k]);
        ok = stbi_write_jpg_to_func(appendBytes, &bytes, image.width, image.height, 3, rgb.data(), 95);
    }
    if (!ok || bytes.empty())
        return Error {path, "", "could not encode the image"};
    return writeFileAtomically(path, bytes);
}

Result<Image> readImageFile(const std::string &path)
{
    std::ifstream in(path, std::ios::binary);
    if (!in)
        return Error {path, "", "cannot open the file"};
    const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (bytes.empty())
        return Error {path, "", "empty file"};
    if (bytes.size() > size_t(INT_MAX))
        return Error {path, "", "file too large"};
    int w = 0, h = 0, channels = 0;
    stbi_uc *data = stbi_load_from_memory(reinterpret_cast<const stbi_uc *>(bytes.data()), int(bytes.size()),
                                          &w, &h, &channels, 4);
    if (!data)
        return Error {path, "", std::string("not a readable PNG or JPEG (") + stbi_failure_reason() + ")"};
    Image image(w, h);
    for (size_t k = 0; k < image.rgba.size(); ++k)
        image.rgba[k] = float(data[k]) / 255.0f;
    stbi_image_free(data);
    return image;
}

}  // namespace core
