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

#include <tbb/parallel_for.h>
#include <zlib.h>

namespace {

/// zlib level for PNG data. 1 (Z_BEST_SPEED) because renders are mostly flat colour, which
/// PNG's row filters turn into long runs that the fastest level already finds; higher levels
/// cost time for a few percent of size (docs/performance.md "PNG compression").
constexpr int kPngZlibLevel = 1;

}  // namespace

// stb encodes JPEG and decodes both formats; its implementation lives in this file only, with
// its own warnings silenced (they are stb's, not ours).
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

// --- PNG (ISO/IEC 15948): signature, IHDR, one IDAT holding the zlib stream of the filtered
// rows, IEND. The filtered rows are the image's own bytes (Rgba8Image keeps a spare byte in
// front of every row for the filter type), and zlib deflates them straight into the file's
// buffer, whose size is known before: no copy of the pixels on the way.

constexpr std::size_t kBpp = 4;  // RGBA, 8 bits per channel

inline std::uint8_t paeth(int a, int b, int c)
{
    const int p = a + b - c, pa = std::abs(p - a), pb = std::abs(p - b), pc = std::abs(p - c);
    if (pa <= pb && pa <= pc)
        return std::uint8_t(a);
    return std::uint8_t(pb <= pc ? b : c);
}

/// Filters one row in place: `row` is its n pixel bytes, row[-1] its filter-type byte, `up` the
/// unfiltered row above (nullptr for the first row, which sees zeros above, as PNG says).
/// The filter is the one whose output has the least sum of |byte as signed| (the heuristic of
/// the PNG specification's §12.8, as libpng and stb_image_write use it), the first of equals in
/// the order None, Sub, Up, Average, Paeth.
void filterRow(std::uint8_t *row, const std::uint8_t *up, std::size_t n)
{
    auto above = [&](std::size_t i) -> int { return up ? up[i] : 0; };
    auto mag = [](int v) { return std::abs(int(std::int8_t(std::uint8_t(v)))); };
    long long est[5] = {0, 0, 0, 0, 0};
    for (std::size_t i = 0; i < n; ++i) {
        const int x = row[i], a = i >= kBpp ? row[i - kBpp] : 0, b = above(i),
                  c = i >= kBpp ? above(i - kBpp) : 0;
        est[0] += mag(x);
        est[1] += mag(x - a);
        est[2] += mag(x - b);
        est[3] += mag(x - ((a + b) >> 1));
        est[4] += mag(x - paeth(a, b, c));
    }
    int best = 0;
    for (int f = 1; f < 5; ++f)
        if (est[f] < est[best])
            best = f;
    row[-1] = std::uint8_t(best);
    if (best == 0)
        return;
    // Right to left, so that the left neighbour is still unfiltered when it is read.
    for (std::size_t i = n; i-- > 0;) {
        const int x = row[i], a = i >= kBpp ? row[i - kBpp] : 0, b = above(i),
                  c = i >= kBpp ? above(i - kBpp) : 0;
        int predicted = 0;
        switch (best) {
        case 1:
            predicted = a;
            break;
        case 2:
            predicted = b;
            break;
        case 3:
            predicted = (a + b) >> 1;
            break;
        default:
            predicted = paeth(a, b, c);
            break;
        }
        row[i] = std::uint8_t(x - predicted);
    }
}

/// Filters every row in place on TBB's workers. Each row's filter reads the unfiltered row
/// above, so the rows go in bands, each band bottom-up; the row above a band's top belongs to
/// the band before it and is copied first.
void filterRows(Rgba8Image &image)
{
    const std::size_t n = kBpp * std::size_t(image.width);
    const int bands = std::min(image.height, 16);
    auto bandStart = [&](int b) { return int((long long)image.height * b / bands); };
    std::vector<std::uint8_t> above(std::size_t(bands) * n);
    for (int b = 1; b < bands; ++b)
        std::copy_n(image.row(bandStart(b) - 1), n, above.data() + std::size_t(b) * n);
    tbb::parallel_for(0, bands, [&](int b) {
        const int first = bandStart(b), last = bandStart(b + 1);
        for (int j = last - 1; j >= first; --j) {
            const std::uint8_t *up = j > first ? image.row(j - 1)
                                     : j > 0   ? above.data() + std::size_t(b) * n
                                               : nullptr;
            filterRow(image.row(j), up, n);
        }
    });
}

void put32(std::uint8_t *p, std::uint32_t v)
{
    p[0] = std::uint8_t(v >> 24);
    p[1] = std::uint8_t(v >> 16);
    p[2] = std::uint8_t(v >> 8);
    p[3] = std::uint8_t(v);
}

/// Writes a chunk's CRC after its type and data (CRC-32 of both, zlib's crc32).
void putCrc(std::uint8_t *type, std::size_t dataLength)
{
    put32(type + 4 + dataLength, std::uint32_t(crc32(0L, type, uInt(4 + dataLength))));
}

}  // namespace

EncodedImage encodePng(Rgba8Image &&image)
{
    EncodedImage out;
    if (image.empty())
        return out;
    filterRows(image);
    const std::size_t raw = std::size_t(image.height) * image.stride();
    z_stream zs {};
    if (raw > std::size_t(UINT_MAX) || deflateInit(&zs, kPngZlibLevel) != Z_OK)
        return out;
    struct Ender
    {
        z_stream &zs;
        ~Ender() { deflateEnd(&zs); }
    } ender {zs};
    const std::size_t bound = deflateBound(&zs, uLong(raw));
    // signature 8, IHDR 12 + 13, IDAT 12 + data, IEND 12. Not zeroed: only what deflate
    // writes is touched (a few pages for a typical render, not deflateBound's whole size).
    constexpr std::size_t kHead = 8 + 25 + 8;
    std::unique_ptr<std::uint8_t[]> buffer(new std::uint8_t[kHead + bound + 4 + 12]);
    std::uint8_t *o = buffer.get();
    static const std::uint8_t kSignature[8] = {137, 80, 78, 71, 13, 10, 26, 10};
    std::copy_n(kSignature, 8, o);
    put32(o + 8, 13);
    std::memcpy(o + 12, "IHDR", 4);
    put32(o + 16, std::uint32_t(image.width));
    put32(o + 20, std::uint32_t(image.height));
    const std::uint8_t ihdr[5] = {8, 6, 0, 0, 0};  // 8 bits, RGBA, deflate, adaptive filters, no interlace
    std::copy_n(ihdr, 5, o + 24);
    putCrc(o + 12, 13);
    std::memcpy(o + 37, "IDAT", 4);
    zs.next_in = image.bytes.get();
    zs.avail_in = uInt(raw);
    zs.next_out = o + kHead;
    zs.avail_out = uInt(bound);
    if (deflate(&zs, Z_FINISH) != Z_STREAM_END)
        return out;
    const std::size_t zlen = zs.total_out;
    put32(o + 33, std::uint32_t(zlen));
    putCrc(o + 37, zlen);
    std::uint8_t *end = o + kHead + zlen + 4;
    put32(end, 0);
    std::memcpy(end + 4, "IEND", 4);
    putCrc(end + 4, 0);
    out.bytes = std::move(buffer);
    out.size = kHead + zlen + 4 + 12;
    return out;
}

Result<void> writeImageFile(const Image &image, const std::string &path)
{
    if (image.empty() || image.rgba.size() != size_t(image.width) * size_t(image.height) * 4)
        return Error {path, "", "empty image"};
    // CONTRACT §1's floor(255·v + 0.5) on the clamped value (quantizeRgba8).
    return writeImageFile(Rgba8Image::fromImage(image), path);
}

Result<void> writeImageFile(Rgba8Image &&image, const std::string &path)
{
    if (auto bad = pathProblem(path))
        return Error {path, "", *bad};
    const Format format = formatOf(path);
    if (format == Format::Unknown)
        return Error {path, "", "unsupported image format (use .png, .jpg or .jpeg)"};
    if (image.empty())
        return Error {path, "", "empty image"};
    if (image.width > INT_MAX / 4 || image.height > 65535)
        return Error {path, "", "image too large"};
    if (format == Format::Png) {
        const EncodedImage png = encodePng(std::move(image));
        if (png.size == 0)
            return Error {path, "", "could not encode the image"};
        return writeFileAtomically(path, png.view());
    }
    std::string bytes;
    {
        // JPEG has no alpha: the colour channels are written as they are.
        std::vector<std::uint8_t> rgb(size_t(image.width) * size_t(image.height) * 3);
        for (int j = 0; j < image.height; ++j) {
            const std::uint8_t *src = image.row(j);
            std::uint8_t *dst = rgb.data() + size_t(j) * size_t(image.width) * 3;
            for (int i = 0; i < image.width; ++i)
                std::copy_n(src + 4 * size_t(i), 3, dst + 3 * size_t(i));
        }
        if (!stbi_write_jpg_to_func(appendBytes, &bytes, image.width, image.height, 3, rgb.data(), 95))
            bytes.clear();
    }
    if (bytes.empty())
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
