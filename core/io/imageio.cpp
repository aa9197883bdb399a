#include "core/io/imageio.h"

#include "core/io/errorline.h"

#include "core/io/sceneio.h"
#include "core/io/textureio.h"

#include <algorithm>
#include <cctype>
#include <climits>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <vector>

#include <tbb/enumerable_thread_specific.h>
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
// buffer, whose size is known before: no copy of the pixels on the way (a large image's
// deflate pieces go to slots of that buffer and only their compressed bytes are moved).

constexpr std::size_t kBpp = 4;  // RGBA, 8 bits per channel

/// |v as a signed byte|: the weight of a filtered byte v (mod 256) in the filter choice.
inline int signedMagnitude(int v)
{
    v &= 255;
    return v < 128 ? v : 256 - v;
}

/// PNG's Paeth predictor of x from its left a, upper b and upper-left c neighbours (§9.4),
/// written without branches (pa = |p − a| = |b − c| and so on, p = a + b − c) so that it
/// vectorises.
inline int paethPredictor(int a, int b, int c)
{
    const int pa = std::abs(b - c), pb = std::abs(a - c), pc = std::abs(a + b - 2 * c);
    return ((pa <= pb) & (pa <= pc)) ? a : (pb <= pc ? b : c);
}

/// The filter type of the row `x` (n bytes; `up` the unfiltered row above, zeros when !HasUp):
/// the one whose output has the least sum of |byte as signed| (the heuristic of the PNG
/// specification's §12.8, as libpng and stb_image_write use it), the first of equals in the
/// order None, Sub, Up, Average, Paeth. The sums fit an int: a row has at most 4·16384 bytes.
template<bool HasUp>
__attribute__((always_inline)) inline int chooseFilter(const std::uint8_t *__restrict x,
                                                       const std::uint8_t *__restrict up, std::size_t n)
{
    int e0 = 0, e1 = 0, e2 = 0, e3 = 0, e4 = 0;
    const std::size_t head = std::min(n, kBpp);
    for (std::size_t i = 0; i < head; ++i) {  // the first pixel: no left neighbours (a = c = 0)
        const int xi = x[i], b = HasUp ? up[i] : 0;
        e0 += signedMagnitude(xi);
        e1 += signedMagnitude(xi);
        e2 += signedMagnitude(xi - b);
        e3 += signedMagnitude(xi - (b >> 1));
        e4 += signedMagnitude(xi - b);
    }
    for (std::size_t i = kBpp; i < n; ++i) {
        const int xi = x[i], a = x[i - kBpp], b = HasUp ? up[i] : 0, c = HasUp ? up[i - kBpp] : 0;
        e0 += signedMagnitude(xi);
        e1 += signedMagnitude(xi - a);
        e2 += signedMagnitude(xi - b);
        e3 += signedMagnitude(xi - ((a + b) >> 1));
        e4 += signedMagnitude(xi - paethPredictor(a, b, c));
    }
    const int est[5] = {e0, e1, e2, e3, e4};
    int best = 0;
    for (int f = 1; f < 5; ++f)
        if (est[f] < est[best])
            best = f;
    return best;
}

/// Filters one row in place: `row` is its n pixel bytes, row[-1] its filter-type byte, `up` the
/// unfiltered row above (ignored when !HasUp: the first row sees zeros above, as PNG says).
/// The row is read from a copy, so each filter is one loop with no dependence between bytes.
template<bool HasUp>
__attribute__((always_inline)) inline void filterRowWith(std::uint8_t *row, const std::uint8_t *__restrict up,
                                                         std::size_t n)
{
    const int f = chooseFilter<HasUp>(row, up, n);
    row[-1] = std::uint8_t(f);
    const std::size_t head = std::min(n, kBpp);
    auto b = [&](std::size_t i) -> int { return HasUp ? up[i] : 0; };
    if (f == 0)
        return;
    if (f == 2) {  // Up reads no left neighbour: in place
        for (std::size_t i = 0; i < n; ++i)
            row[i] = std::uint8_t(row[i] - b(i));
        return;
    }
    thread_local std::vector<std::uint8_t> copy;
    copy.assign(row, row + n);
    const std::uint8_t *__restrict x = copy.data();
    std::uint8_t *__restrict out = row;
    if (f == 1) {  // Sub: the first pixel stays as it is
        for (std::size_t i = kBpp; i < n; ++i)
            out[i] = std::uint8_t(x[i] - x[i - kBpp]);
    } else if (f == 3) {  // Average
        for (std::size_t i = 0; i < head; ++i)
            out[i] = std::uint8_t(x[i] - (b(i) >> 1));
        for (std::size_t i = kBpp; i < n; ++i)
            out[i] = std::uint8_t(x[i] - ((x[i - kBpp] + b(i)) >> 1));
    } else {  // Paeth: the first pixel predicted by b alone
        for (std::size_t i = 0; i < head; ++i)
            out[i] = std::uint8_t(x[i] - b(i));
        for (std::size_t i = kBpp; i < n; ++i)
            out[i] = std::uint8_t(x[i] - paethPredictor(x[i - kBpp], b(i), HasUp ? up[i - kBpp] : 0));
    }
}

// On x86-64 the filter is also compiled for AVX2 (32-byte vectors, and the byte abs/min/max
// SSE2 lacks), chosen once at load time; elsewhere, and on older x86, the portable build.
#if defined(__x86_64__) && defined(__GNUC__)
#define PHONG_FILTER_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define PHONG_FILTER_CLONES
#endif

/// filterRowWith for one row; `up` nullptr for the first row.
PHONG_FILTER_CLONES void filterRow(std::uint8_t *row, const std::uint8_t *up, std::size_t n)
{
    if (up)
        filterRowWith<true>(row, up, n);
    else
        filterRowWith<false>(row, nullptr, n);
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

namespace {

/// Filtered bytes per deflate piece. An image of more is deflated in pieces of this size on
/// TBB's workers (as pigz does): each piece a raw deflate stream primed with the 32 KiB before
/// it (so the matches across a seam are still found) and ended by a sync flush (an empty
/// stored block, so that the pieces join at byte boundaries), the last one final; the zlib
/// header and the Adler-32 (adler32_combine of the pieces') go around them. The split
/// depends on the size only, never on the threads, so the bytes are the same on every run.
/// An image of at most one piece is one zlib stream, byte for byte what it was before the
/// split existed (ImageIo.pngBytesAreThoseOfTheEarlierStbEncoder).
constexpr std::size_t kDeflatePiece = std::size_t(1) << 18;
constexpr std::size_t kDeflateWindow = std::size_t(1) << 15;

/// A raw deflate stream kept by one thread for all the pieces it deflates in one encodePng
/// (deflateReset between them): zlib's 256 KiB of state is faulted in once per thread, not
/// once per piece.
struct PieceDeflater
{
    z_stream zs {};
    bool ready = false;
    PieceDeflater()
    {
        ready = deflateInit2(&zs, kPngZlibLevel, Z_DEFLATED, -15, 8, Z_DEFAULT_STRATEGY) == Z_OK;
    }
    ~PieceDeflater()
    {
        if (ready)
            deflateEnd(&zs);
    }
    PieceDeflater(const PieceDeflater &) = delete;
    PieceDeflater &operator=(const PieceDeflater &) = delete;
};

/// The most a piece of n bytes deflates to: deflateBound of a raw stream covers Z_FINISH; a
/// sync flush adds at most an empty stored block (5 bytes) and the bits pending before it.
std::size_t pieceCapacity(std::size_t n)
{
    return n + (n >> 12) + (n >> 14) + (n >> 25) + 7 + 16;
}

/// Deflates data[0, n) into out (pieceCapacity(n) bytes), primed with the `dictionary` bytes
/// before data; the size written, or 0 when zlib fails.
std::size_t deflatePiece(PieceDeflater &d, const std::uint8_t *data, std::size_t n, std::size_t dictionary,
                         bool last, std::uint8_t *out)
{
    z_stream &zs = d.zs;
    if (!d.ready || deflateReset(&zs) != Z_OK)
        return 0;
    if (dictionary > 0 && deflateSetDictionary(&zs, data - dictionary, uInt(dictionary)) != Z_OK)
        return 0;
    const std::size_t capacity = pieceCapacity(n);
    zs.next_in = const_cast<std::uint8_t *>(data);
    zs.avail_in = uInt(n);
    zs.next_out = out;
    zs.avail_out = uInt(capacity);
    const int status = deflate(&zs, last ? Z_FINISH : Z_SYNC_FLUSH);
    if (last ? status != Z_STREAM_END : (status != Z_OK || zs.avail_in != 0 || zs.avail_out == 0))
        return 0;
    return capacity - zs.avail_out;
}

}  // namespace

EncodedImage encodePng(Rgba8Image &&image)
{
    EncodedImage out;
    if (image.empty())
        return out;
    filterRows(image);
    const std::size_t raw = std::size_t(image.height) * image.stride();
    if (raw > std::size_t(UINT_MAX))
        return out;
    const std::uint8_t *in = image.bytes.get();
    // signature 8, IHDR 12 + 13, IDAT 12 + data, IEND 12. Not zeroed: only what deflate
    // writes is touched (a few pages for a typical render, not deflateBound's whole size).
    constexpr std::size_t kHead = 8 + 25 + 8;
    std::unique_ptr<std::uint8_t[]> buffer;
    std::size_t zlen = 0;
    if (raw <= kDeflatePiece) {
        // One zlib stream, deflated straight into the file's buffer.
        z_stream zs {};
        if (deflateInit(&zs, kPngZlibLevel) != Z_OK)
            return out;
        struct Ender
        {
            z_stream &zs;
            ~Ender() { deflateEnd(&zs); }
        } ender {zs};
        const std::size_t bound = deflateBound(&zs, uLong(raw));
        buffer.reset(new std::uint8_t[kHead + bound + 4 + 12]);
        zs.next_in = const_cast<std::uint8_t *>(in);
        zs.avail_in = uInt(raw);
        zs.next_out = buffer.get() + kHead;
        zs.avail_out = uInt(bound);
        if (deflate(&zs, Z_FINISH) != Z_STREAM_END)
            return out;
        zlen = zs.total_out;
    } else {
        // Each piece deflates into its own slot of one buffer (not zeroed: only the bytes
        // written are faulted in), then the slots are moved together, left to right.
        const std::size_t pieces = (raw + kDeflatePiece - 1) / kDeflatePiece;
        const std::size_t slot = pieceCapacity(kDeflatePiece);
        buffer.reset(new std::uint8_t[kHead + 2 + pieces * slot + 4 + 12]);
        std::uint8_t *z = buffer.get() + kHead;
        std::vector<std::size_t> sizes(pieces);
        std::vector<uLong> adlers(pieces);
        {
            tbb::enumerable_thread_specific<PieceDeflater> deflaters;
            tbb::parallel_for(std::size_t(0), pieces, [&](std::size_t k) {
                const std::size_t first = k * kDeflatePiece, n = std::min(kDeflatePiece, raw - first);
                sizes[k] = deflatePiece(deflaters.local(), in + first, n, std::min(first, kDeflateWindow),
                                        k + 1 == pieces, z + 2 + k * slot);
                adlers[k] = adler32(1L, in + first, uInt(n));
            });
        }
        // The zlib header of level 1 (CMF 0x78: deflate, 32 KiB window; FLG 0x01: fastest, no
        // dictionary, check bits), as deflateInit writes it.
        z[0] = 0x78;
        z[1] = 0x01;
        zlen = 2;
        uLong adler = 1;
        for (std::size_t k = 0; k < pieces; ++k) {
            if (sizes[k] == 0)
                return out;
            std::memmove(z + zlen, z + 2 + k * slot, sizes[k]);
            zlen += sizes[k];
            const std::size_t n = std::min(kDeflatePiece, raw - k * kDeflatePiece);
            adler = k == 0 ? adlers[k] : adler32_combine(adler, adlers[k], z_off_t(n));
        }
        put32(z + zlen, std::uint32_t(adler));
        zlen += 4;
    }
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
    put32(o + 33, std::uint32_t(zlen));
    std::memcpy(o + 37, "IDAT", 4);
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

Result<Texture> decodeTexture(std::string_view bytes, const std::string &label)
{
    if (bytes.empty())
        return Error {label, "", "is empty"};
    if (bytes.size() > kMaxTextureFileBytes)
        return Error {label, "", "is too large (the limit is " + std::to_string(kMaxTextureFileBytes) + " bytes)"};
    const auto *data = reinterpret_cast<const stbi_uc *>(bytes.data());
    const int size = int(bytes.size());
    long long w = 0, h = 0;
    int channels = 0;
    // The header first: a size the project does not accept is refused before any allocation.
    // A PNG's IHDR is read here (stb_image would only say "unknown image type" for a size it
    // refuses itself); JPEG's size comes from stb_image.
    static const unsigned char kPngSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
    const auto be32 = [&](size_t at) {
        return (long long)data[at] << 24 | (long long)data[at + 1] << 16 | (long long)data[at + 2] << 8 |
               (long long)data[at + 3];
    };
    if (bytes.size() >= 24 && std::memcmp(data, kPngSignature, 8) == 0) {
        w = be32(16);
        h = be32(20);
    } else {
        int iw = 0, ih = 0;
        if (!stbi_info_from_memory(data, size, &iw, &ih, &channels))
            return Error {label, "", std::string("not a readable PNG or JPEG (") + stbi_failure_reason() + ")"};
        w = iw;
        h = ih;
    }
    if (!imageSizeAllowed(w, h))
        return Error {label, "",
                      "the image is " + std::to_string(w) + "x" + std::to_string(h) +
                          ", larger than textures may be (each side at most " + std::to_string(kMaxImageSide) +
                          ", at most " + std::to_string(kMaxImagePixels) + " texels)"};
    int dw = 0, dh = 0;
    stbi_uc *pixels = stbi_load_from_memory(data, size, &dw, &dh, &channels, 3);
    if (!pixels)
        return Error {label, "", std::string("not a readable PNG or JPEG (") + stbi_failure_reason() + ")"};
    struct Freer
    {
        stbi_uc *p;
        ~Freer() { stbi_image_free(p); }
    } freer {pixels};
    if (dw != w || dh != h)
        return Error {label, "", "the image's size changed while it was decoded"};
    Texture t;
    t.width = w;
    t.height = h;
    t.rgb.assign(pixels, pixels + std::size_t(w) * std::size_t(h) * 3);
    return t;
}

}  // namespace core
