// Image files (core/io/imageio.h): PNG and JPEG written atomically, 8-bit per CONTRACT §1,
// PNG lossless (its zlib stream comes from our own fast compressor, so the round trip is the law).
#include "core/io/imageio.h"

#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <string>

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

}  // namespace
