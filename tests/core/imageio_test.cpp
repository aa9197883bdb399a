// Image files (core/io/imageio.h): PNG and JPEG written atomically, 8-bit per CONTRACT §1,
// PNG lossless (our own encoder over zlib, so the round trip is the law, and its bytes are
// those stb_image_write wrote before it: a golden file).
#include "core/io/imageio.h"

#include <zlib.h>

#include <gtest/gtest.h>
#include <tbb/task_arena.h>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <string>
#include <utility>
#include <vector>

namespace {

std::string tempPath(const std::string &name)
{
    return "/tmp/phong-imageio-" + std::to_string(getpid()) + "-" + name;
}

std::string readAll(const std::string &path)
{
    std::ifstream in(path, std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

/// Flat areas, gradients, noise and a hard edge: what renders look like, plus the worst case.
core::Image testImage(int w, int h)
{
    core::Image img(w, h);
    std::uint32_t seed = 12345u;
    for (int j = 0; j < h; ++j)
        for (int i = 0; i < w; ++i) {
            float *p = img.pixel(i, j);
            seed = seed * 1664525u + 1013904223u;
            const float noise = float(seed >> 8) / float(1u << 24);
            const bool flat = i < w / 3;
            p[0] = flat ? 0.05f : float(i) / float(w);
            p[1] = flat ? 0.05f : (j < h / 2 ? noise : float(j) / float(h));
            p[2] = flat ? 0.08f : (i + j) % 7 == 0 ? 1.0f : 0.25f;
            p[3] = (i * j) % 3 == 0 ? 1.0f : 0.5f;
        }
    return img;
}

TEST(ImageIo, pngRoundTripIsLossless)
{
    for (const auto &[w, h] :
         {std::pair {1, 1}, std::pair {3, 2}, std::pair {257, 131}, std::pair {800, 600}}) {
        const core::Image img = testImage(w, h);
        const std::string path = tempPath("rt.png");
        const core::Result<void> ok = core::writeImageFile(img, path);
        ASSERT_TRUE(ok.ok()) << ok.error().message();
        const core::Result<core::Image> back = core::readImageFile(path);
        ASSERT_TRUE(back.ok()) << back.error().message();
        EXPECT_EQ(back.value().width, w);
        EXPECT_EQ(back.value().height, h);
        EXPECT_EQ(back.value().toRgba8(), img.toRgba8()) << w << "x" << h;
        std::remove(path.c_str());
    }
}

TEST(ImageIo, flatImagesCompressWell)
{
    core::Image img(800, 600);
    for (size_t k = 0; k < img.rgba.size(); ++k)
        img.rgba[k] = k % 4 == 3 ? 1.0f : 0.05f;
    const std::string path = tempPath("flat.png");
    ASSERT_TRUE(core::writeImageFile(img, path).ok());
    EXPECT_LT(readAll(path).size(), 40000u);  // 1.9 MB of pixels
    std::remove(path.c_str());
}

TEST(ImageIo, quantizesAsTheContractSays)
{
    // floor(255·v + 0.5) after clamping: 0.5/255 rounds up, just below it rounds down; NaN → 0.
    core::Image img(5, 1);
    const float values[5] = {0.5f / 255.0f, 0.49f / 255.0f, -1.0f, 2.0f, std::nanf("")};
    for (int i = 0; i < 5; ++i)
        for (int k = 0; k < 4; ++k)
            img.pixel(i, 0)[k] = values[i];
    const std::string path = tempPath("q.png");
    ASSERT_TRUE(core::writeImageFile(img, path).ok());
    const core::Result<core::Image> back = core::readImageFile(path);
    ASSERT_TRUE(back.ok());
    const std::vector<std::uint8_t> px = back.value().toRgba8();
    const int expected[5] = {1, 0, 0, 255, 0};
    for (int i = 0; i < 5; ++i)
        EXPECT_EQ(int(px[size_t(i) * 4]), expected[i]) << i;
    std::remove(path.c_str());
}

TEST(ImageIo, jpegIsWrittenAndReadBackClose)
{
    const core::Image img = testImage(64, 48);
    for (const char *name : {"a.jpg", "b.JPEG"}) {
        const std::string path = tempPath(name);
        ASSERT_TRUE(core::writeImageFile(img, path).ok());
        EXPECT_EQ(readAll(path).substr(0, 2), std::string("\xFF\xD8"));
        const core::Result<core::Image> back = core::readImageFile(path);
        ASSERT_TRUE(back.ok());
        EXPECT_EQ(back.value().width, 64);
        // Lossy, but the flat left third survives almost exactly.
        EXPECT_NEAR(back.value().pixel(5, 5)[0], 0.05f, 3.0f / 255.0f);
        std::remove(path.c_str());
    }
}

TEST(ImageIo, unsupportedExtensionOrEmptyImageIsAnErrorAndWritesNothing)
{
    const std::string bmp = tempPath("x.bmp");
    const core::Result<void> r = core::writeImageFile(testImage(4, 4), bmp);
    EXPECT_FALSE(r.ok());
    EXPECT_NE(r.error().message().find(bmp), std::string::npos);
    EXPECT_NE(access(bmp.c_str(), F_OK), 0);
    const std::string png = tempPath("empty.png");
    EXPECT_FALSE(core::writeImageFile(core::Image(), png).ok());
    EXPECT_NE(access(png.c_str(), F_OK), 0);
}

TEST(ImageIo, failedWriteLeavesTheOldFileIntact)
{
    const std::string path = tempPath("keep.png");
    {
        std::ofstream(path) << "old";
    }
    // A directory where the file should go: the write fails, nothing else changes.
    const core::Result<void> r = core::writeImageFile(testImage(4, 4), tempPath("no-such-dir/x.png"));
    EXPECT_FALSE(r.ok());
    EXPECT_EQ(readAll(path), "old");
    std::remove(path.c_str());
}

TEST(ImageIo, unreadableImagesAreErrorsNamingTheFile)
{
    const std::string missing = tempPath("missing.png");
    core::Result<core::Image> r = core::readImageFile(missing);
    ASSERT_FALSE(r.ok());
    EXPECT_NE(r.error().message().find(missing), std::string::npos);
    const std::string garbage = tempPath("garbage.png");
    {
        std::ofstream(garbage) << "\x89PNG\r\n\x1a\n this is not a png";
    }
    r = core::readImageFile(garbage);
    EXPECT_FALSE(r.ok());
    std::remove(garbage.c_str());
}

/// The synthetic image of tests/data/images/pattern-67x43.png: flat, ramps both ways, noise
/// and a varying alpha in four bands, so that every PNG filter type wins on some row.
float patternValue(int i, int j, int c, int w, int h)
{
    const int band = 4 * j / h;
    if (band == 0)
        return c == 3 ? 1.0f : (c == 0 ? 0.8f : 0.1f);
    if (band == 1)
        return c == 3 ? 1.0f : float(i) / float(w - 1) * float(c + 1) / 3.0f;
    if (band == 2)
        return c == 3 ? float(j) / float(h) : float((i * 7 + j * 13 + c * 29) % 50) / 49.0f;
    std::uint32_t x =
        std::uint32_t(i * 73856093u) ^ std::uint32_t(j * 19349663u) ^ std::uint32_t(c * 83492791u);
    x ^= x >> 13;
    x *= 0x5bd1e995u;
    x ^= x >> 15;
    return float(x % 256u) / 255.0f;
}

/// The payloads of a PNG file's IDAT chunks, joined in order (one zlib stream).
std::string joinedImageData(const std::string &png)
{
    std::string idat;
    for (size_t p = 8; p + 12 <= png.size();) {
        const std::uint32_t n =
            (std::uint32_t(std::uint8_t(png[p])) << 24) | (std::uint32_t(std::uint8_t(png[p + 1])) << 16) |
            (std::uint32_t(std::uint8_t(png[p + 2])) << 8) | std::uint32_t(std::uint8_t(png[p + 3]));
        if (png.compare(p + 4, 4, "IDAT") == 0)
            idat += png.substr(p + 8, n);
        p += 12 + n;
    }
    return idat;
}

/// The filter-type byte of every row of a PNG's image data (one IDAT chunk or several).
std::vector<int> pngRowFilters(const std::string &png, int w, int h)
{
    const std::string idat = joinedImageData(png);
    std::vector<unsigned char> raw(size_t(h) * (4 * size_t(w) + 1));
    uLongf len = uLongf(raw.size());
    if (uncompress(raw.data(), &len, reinterpret_cast<const Bytef *>(idat.data()), uLong(idat.size())) !=
            Z_OK ||
        len != raw.size())
        return {};
    std::vector<int> out;
    for (int j = 0; j < h; ++j)
        out.push_back(raw[size_t(j) * (4 * size_t(w) + 1)]);
    return out;
}

TEST(ImageIo, pngBytesAreThoseOfTheEarlierStbEncoder)
{
    // pattern-67x43.png was written by writeImageFile when stb_image_write encoded PNGs (its
    // filter heuristic, zlib level 1). Ours must give the same bytes, from a float image and
    // from 8-bit rows alike, and the golden must use all five filter types (else the test
    // would not see a wrong one).
    const int w = 67, h = 43;
    core::Image img(w, h);
    for (int j = 0; j < h; ++j)
        for (int i = 0; i < w; ++i)
            for (int c = 0; c < 4; ++c)
                img.pixel(i, j)[c] = patternValue(i, j, c, w, h);
    const std::string golden = readAll(std::string(PHONG_TEST_DATA_DIR) + "/images/pattern-67x43.png");
    ASSERT_GT(golden.size(), 1000u);
    const std::vector<int> filters = pngRowFilters(golden, w, h);
    ASSERT_EQ(filters.size(), size_t(h));
    for (int f = 0; f < 5; ++f)
        EXPECT_NE(std::find(filters.begin(), filters.end(), f), filters.end()) << "filter " << f;

    const std::string a = tempPath("pattern-float.png"), b = tempPath("pattern-8bit.png");
    ASSERT_TRUE(core::writeImageFile(img, a));
    ASSERT_TRUE(core::writeImageFile(core::Rgba8Image::fromImage(img), b));
    EXPECT_TRUE(readAll(a) == golden);
    EXPECT_TRUE(readAll(b) == golden);
    std::remove(a.c_str());
    std::remove(b.c_str());
}

/// The image data of a PNG file (the IDAT chunks joined) inflated by zlib, which checks the
/// stream's Adler-32: empty when the stream is not valid or not exactly `size` bytes.
std::string inflatedImageData(const std::string &png, std::size_t size)
{
    const std::string idat = joinedImageData(png);
    std::string raw(size + 1, '\0');
    uLongf len = uLongf(raw.size());
    if (uncompress(reinterpret_cast<Bytef *>(raw.data()), &len, reinterpret_cast<const Bytef *>(idat.data()),
                   uLong(idat.size())) != Z_OK ||
        len != size)
        return {};
    raw.resize(len);
    return raw;
}

TEST(ImageIo, pngDeflatedInPiecesIsOneValidZlibStreamNoLargerThanOneDeflate)
{
    // Images of more than one deflate piece (256 KiB of filtered rows) are deflated in pieces
    // on TBB's workers and joined: the result must be one zlib stream of exactly the filtered
    // rows whose Adler-32 zlib accepts, decode to the image, and stay within 1 % of deflating
    // the same rows in one stream (the split must not cost compression).
    for (auto [w, h] : {std::pair {300, 300}, std::pair {800, 600}, std::pair {1021, 257}}) {
        const core::Image img = testImage(w, h);
        const core::EncodedImage png = core::encodePng(core::Rgba8Image::fromImage(img));
        ASSERT_GT(png.size, 57u) << w << "x" << h;
        const std::string file(png.view());
        const std::size_t rawSize = std::size_t(h) * (4 * std::size_t(w) + 1);
        ASSERT_GT(rawSize, std::size_t(1) << 18) << "the image must span several pieces";
        const std::string raw = inflatedImageData(file, rawSize);
        ASSERT_EQ(raw.size(), rawSize) << w << "x" << h << ": not a valid zlib stream of the rows";
        uLongf oneSize = compressBound(uLong(raw.size()));
        std::vector<Bytef> one(oneSize);
        ASSERT_EQ(compress2(one.data(), &oneSize, reinterpret_cast<const Bytef *>(raw.data()),
                            uLong(raw.size()), 1),
                  Z_OK);
        const std::size_t idatSize = png.size - (8 + 25 + 12 + 12);
        EXPECT_LE(double(idatSize), 1.01 * double(oneSize)) << w << "x" << h;
        // And the pixels are the image's (stb's decoder).
        const std::string path = tempPath("pieces.png");
        {
            std::ofstream out(path, std::ios::binary);
            out.write(file.data(), std::streamsize(file.size()));
        }
        const auto back = core::readImageFile(path);
        ASSERT_TRUE(back) << w << "x" << h;
        EXPECT_EQ(back.value().toRgba8(), core::Rgba8Image::fromImage(img).packed()) << w << "x" << h;
        std::remove(path.c_str());
    }
}

TEST(ImageIo, pngBytesDoNotDependOnTheNumberOfThreads)
{
    // Rows are filtered in bands and deflated in pieces on TBB's workers; the split depends on
    // the image alone, so one thread and all of them give the same file.
    const core::Image img = testImage(640, 480);
    const core::EncodedImage all = core::encodePng(core::Rgba8Image::fromImage(img));
    core::EncodedImage one;
    tbb::task_arena single(1);
    single.execute([&] { one = core::encodePng(core::Rgba8Image::fromImage(img)); });
    ASSERT_GT(all.size, 0u);
    EXPECT_TRUE(all.view() == one.view());
}

/// The "THPeligible" line of /proc/self/smaps for the mapping that holds `p`: 1 when the
/// kernel may back it with transparent huge pages, 0 when not, −1 when not found.
int hugePageEligible(const void *p)
{
    std::ifstream smaps("/proc/self/smaps");
    const auto addr = reinterpret_cast<std::uintptr_t>(p);
    bool inside = false;
    for (std::string line; std::getline(smaps, line);) {
        unsigned long long lo = 0, hi = 0;
        if (std::sscanf(line.c_str(), "%llx-%llx ", &lo, &hi) == 2 && line.find(':') > line.find(' ')) {
            inside = addr >= lo && addr < hi;
            continue;
        }
        if (inside && line.rfind("THPeligible:", 0) == 0)
            return std::atoi(line.c_str() + 12);
    }
    return -1;
}

TEST(ImageIo, largeEightBitImagesLiveInHugePagesAndSmallOnesOnTheHeap)
{
    // An 800x600 8-bit image would cost 470 page faults of ~10 µs on the build machines; from
    // 512 KiB on it is a 2 MiB-aligned mapping of its own, marked for huge pages (one fault).
    std::ifstream thp("/sys/kernel/mm/transparent_hugepage/enabled");
    std::string mode((std::istreambuf_iterator<char>(thp)), std::istreambuf_iterator<char>());
    if (mode.empty() || mode.find("[never]") != std::string::npos)
        GTEST_SKIP() << "transparent huge pages are off on this machine";
    core::Rgba8Image big = core::Rgba8Image::uninitialized(800, 600);
    ASSERT_FALSE(big.empty());
    EXPECT_EQ(reinterpret_cast<std::uintptr_t>(big.bytes.get()) % core::Rgba8Image::kHugePageBytes, 0u);
    EXPECT_EQ(hugePageEligible(big.bytes.get()), 1);
    EXPECT_EQ(big.bytes.get_deleter().mapped, core::Rgba8Image::kHugePageBytes);
    // Every byte is usable, and the image frees its mapping (ASan and the kernel would see a
    // wrong length).
    for (int j = 0; j < big.height; ++j)
        std::fill_n(big.row(j) - 1, big.stride(), std::uint8_t(j));
    EXPECT_EQ(big.row(599)[3199], std::uint8_t(599 % 256));
    const core::Rgba8Image small = core::Rgba8Image::uninitialized(64, 64);
    EXPECT_EQ(small.bytes.get_deleter().mapped, 0u);
}

TEST(ImageIo, pngOfEveryShapeDecodesToItsPixels)
{
    // One row, one column, and sizes around the 16 bands that filter in parallel: each band's
    // top row reads the row above it unfiltered, which a wrong band split would break.
    for (auto [w, h] : {std::pair {1, 1}, std::pair {1, 40}, std::pair {40, 1}, std::pair {5, 15},
                        std::pair {7, 16}, std::pair {9, 17}, std::pair {33, 161}}) {
        const core::Image img = testImage(w, h);
        const core::Rgba8Image rows = core::Rgba8Image::fromImage(img);
        const std::vector<std::uint8_t> want = rows.packed();
        const core::EncodedImage png = core::encodePng(core::Rgba8Image::fromImage(img));
        ASSERT_GT(png.size, 57u) << w << "x" << h;
        const std::string path = tempPath("shape.png");
        {
            std::ofstream out(path, std::ios::binary);
            out.write(reinterpret_cast<const char *>(png.bytes.get()), std::streamsize(png.size));
        }
        const auto back = core::readImageFile(path);
        ASSERT_TRUE(back) << w << "x" << h;
        EXPECT_EQ(back.value().toRgba8(), want) << w << "x" << h;
        std::remove(path.c_str());
    }
}

}  // namespace
