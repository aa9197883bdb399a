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

namespace {

/// A fast zlib stream (RFC 1950/1951) for PNG data: greedy LZ77 with one hash-table probe per
/// position and a single fixed-Huffman block. stb's own compressor searches hash chains and took
/// as long as the whole render; renders are mostly flat colour, which PNG's row filters turn into
/// long runs that one probe finds. The buffer is malloc()ed: stb frees it with free().
unsigned char *fastZlibCompress(unsigned char *data, int dataLen, int *outLen, int /*quality*/)
{
    static const unsigned short lengthBase[29] = {3,  4,  5,  6,  7,  8,  9,  10, 11,  13,  15,  17,  19,  23, 27,
                                                  31, 35, 43, 51, 59, 67, 83, 99, 115, 131, 163, 195, 227, 258};
    static const unsigned char lengthExtra[29] = {0, 0, 0, 0, 0, 0, 0, 0, 1, 1, 1, 1, 2, 2, 2,
                                                  2, 3, 3, 3, 3, 4, 4, 4, 4, 5, 5, 5, 5, 0};
    static const unsigned short distBase[30] = {1,    2,    3,    4,    5,    7,     9,     13,    17,  25,
                                                33,   49,   65,   97,   129,  193,   257,   385,   513, 769,
                                                1025, 1537, 2049, 3073, 4097, 6145, 8193, 12289, 16385, 24577};
    static const unsigned char distExtra[30] = {0, 0, 0, 0, 1, 1, 2, 2, 3, 3, 4, 4, 5, 5, 6,
                                                6, 7, 7, 8, 8, 9, 9, 10, 10, 11, 11, 12, 12, 13, 13};
    const size_t n = dataLen > 0 ? size_t(dataLen) : 0;
    // Worst case: every byte a 9-bit literal, plus header, block codes and Adler-32.
    const size_t capacity = n + n / 8 + 64;
    auto *out = static_cast<unsigned char *>(std::malloc(capacity));
    if (!out)
        return nullptr;
    size_t o = 0;
    out[o++] = 0x78;  // deflate, 32 KiB window
    out[o++] = 0x01;  // (0x78·256 + 0x01) % 31 == 0, fastest-compression flag
    std::uint64_t bits = 0;
    int nbits = 0;
    // Huffman codes go most-significant bit first into the LSB-first stream: write them reversed.
    const auto put = [&](std::uint32_t value, int count) {
        bits |= std::uint64_t(value) << nbits;
        nbits += count;
        while (nbits >= 8) {
            out[o++] = std::uint8_t(bits);
            bits >>= 8;
            nbits -= 8;
        }
    };
    const auto reversed = [](std::uint32_t code, int len) {
        std::uint32_t r = 0;
        for (int k = 0; k < len; ++k)
            r |= ((code >> k) & 1u) << (len - 1 - k);
        return r;
    };
    // The fixed literal/length code of RFC 1951 §3.2.6.
    std::uint32_t litCode[288];
    int litLen[288];
    for (int sym = 0; sym < 288; ++sym) {
        if (sym < 144) {
            litCode[sym] = reversed(0x30u + unsigned(sym), 8);
            litLen[sym] = 8;
        } else if (sym < 256) {
            litCode[sym] = reversed(0x190u + unsigned(sym - 144), 9);
            litLen[sym] = 9;
        } else if (sym < 280) {
            litCode[sym] = reversed(unsigned(sym - 256), 7);
            litLen[sym] = 7;
        } else {
            litCode[sym] = reversed(0xC0u + unsigned(sym - 280), 8);
            litLen[sym] = 8;
        }
    }
    unsigned char lengthIndex[259];
    for (int len = 3, k = 0; len <= 258; ++len) {
        while (k + 1 < 29 && lengthBase[k + 1] <= len)
            ++k;
        lengthIndex[len] = std::uint8_t(k);
    }
    put(1, 1);  // BFINAL
    put(1, 2);  // BTYPE = 01, fixed Huffman

    constexpr int kHashBits = 15;
    std::vector<std::int32_t> head(size_t(1) << kHashBits, -1);
    const auto hash4 = [&](size_t i) {
        std::uint32_t v;
        std::memcpy(&v, data + i, 4);
        return (v * 2654435761u) >> (32 - kHashBits);
    };
    size_t i = 0;
    while (i < n) {
        size_t bestLen = 0, bestDist = 0;
        if (i + 4 <= n) {
            const std::uint32_t h = hash4(i);
            const std::int32_t cand = head[h];
            head[h] = std::int32_t(i);
            if (cand >= 0 && i - size_t(cand) <= 32768) {
                const size_t limit = std::min<size_t>(258, n - i);
                size_t len = 0;
                while (len < limit && data[size_t(cand) + len] == data[i + len])
                    ++len;
                if (len >= 4) {
                    bestLen = len;
                    bestDist = i - size_t(cand);
                }
            }
        }
        if (bestLen == 0) {
            put(litCode[data[i]], litLen[data[i]]);
            ++i;
            continue;
        }
        const int li = lengthIndex[bestLen];
        put(litCode[257 + li], litLen[257 + li]);
        put(std::uint32_t(bestLen - lengthBase[li]), lengthExtra[li]);
        int di = 0;
        while (di + 1 < 30 && distBase[di + 1] <= bestDist)
            ++di;
        put(reversed(std::uint32_t(di), 5), 5);
        put(std::uint32_t(bestDist - distBase[di]), distExtra[di]);
        // Keep the table fresh at the end of the match so that the next run finds a near copy.
        const size_t end = i + bestLen;
        if (end + 4 <= n && end >= 1)
            head[hash4(end - 1)] = std::int32_t(end - 1);
        i = end;
    }
    put(litCode[256], litLen[256]);  // end of block
    if (nbits > 0)
        put(0, 8 - nbits);
    // Adler-32 of the uncompressed data, big-endian (5552: the most sums that cannot overflow).
    std::uint32_t a = 1, b = 0;
    for (size_t k = 0; k < n;) {
        const size_t stop = std::min(n, k + 5552);
        for (; k < stop; ++k) {
            a += data[k];
            b += a;
        }
        a %= 65521u;
        b %= 65521u;
    }
    const std::uint32_t adler = (b << 16) | a;
    out[o++] = std::uint8_t(adler >> 24);
    out[o++] = std::uint8_t(adler >> 16);
    out[o++] = std::uint8_t(adler >> 8);
    out[o++] = std::uint8_t(adler);
    *outLen = int(o);
    return out;
}

} // namespace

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
#define STBIW_ZLIB_COMPRESS fastZlibCompress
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

} // namespace

Result<bool> writeImageFile(const Image &image, const std::string &path)
{
    if (auto bad = pathProblem(path))
        return Error{path, "", *bad};
    const Format format = formatOf(path);
    if (format == Format::Unknown)
        return Error{path, "", "unsupported image format (use .png, .jpg or .jpeg)"};
    if (image.empty() || image.rgba.size() != size_t(image.width) * size_t(image.height) * 4)
        return Error{path, "", "empty image"};
    if (image.width > INT_MAX / 4 || image.height > 65535)
        return Error{path, "", "image too large"};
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
        return Error{path, "", "could not encode the image"};
    return writeFileAtomically(path, bytes);
}

Result<Image> readImageFile(const std::string &path)
{
    std::ifstream in(path, std::ios::binary);
    if (!in)
        return Error{path, "", "cannot open the file"};
    const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (bytes.empty())
        return Error{path, "", "empty file"};
    if (bytes.size() > size_t(INT_MAX))
        return Error{path, "", "file too large"};
    int w = 0, h = 0, channels = 0;
    stbi_uc *data = stbi_load_from_memory(reinterpret_cast<const stbi_uc *>(bytes.data()),
                                          int(bytes.size()), &w, &h, &channels, 4);
    if (!data)
        return Error{path, "", std::string("not a readable PNG or JPEG (") + stbi_failure_reason() + ")"};
    Image image(w, h);
    for (size_t k = 0; k < image.rgba.size(); ++k)
        image.rgba[k] = float(data[k]) / 255.0f;
    stbi_image_free(data);
    return image;
}

} // namespace core
