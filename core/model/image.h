#pragma once
// A float RGBA image: the output of every renderer in the project (CPU and GL), row 0 at the
// top. Values are final pixel values: clamped and encoded per output.encoding, not yet
// quantized; `toRgba8` applies CONTRACT §1's floor(255·v + 0.5).
#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

namespace core {

/// The one image-size limit of every image the project renders (phong-render, phong-editor
/// --screenshot, File → Export Image, phong-bench): each side 1..kMaxImageSide and at most
/// kMaxImagePixels pixels in all (8192², 1 GiB as float RGBA), so 8192x8192 and 16384x4096 fit.
inline constexpr int kMaxImageSide = 16384;
inline constexpr long long kMaxImagePixels = 8192LL * 8192LL;
constexpr bool imageSizeAllowed(long long width, long long height)
{
    return width >= 1 && height >= 1 && width <= kMaxImageSide && height <= kMaxImageSide &&
           width * height <= kMaxImagePixels;
}

struct Image
{
    int width = 0;
    int height = 0;
    std::vector<float> rgba;  ///< width·height·4 floats, row-major, top row first

    Image() = default;
    Image(int w, int h) : width(w), height(h), rgba(size_t(w) * size_t(h) * 4, 0.0f) { }
    float *pixel(int i, int j) { return &rgba[(size_t(j) * size_t(width) + size_t(i)) * 4]; }
    const float *pixel(int i, int j) const { return &rgba[(size_t(j) * size_t(width) + size_t(i)) * 4]; }
    bool empty() const { return width <= 0 || height <= 0; }
    /// 8-bit RGBA, floor(255·v + 0.5) per channel after clamping to [0, 1].
    std::vector<std::uint8_t> toRgba8() const;
};

/// CONTRACT §1's 8-bit values of n final pixel values: floor(255·v + 0.5) of v clamped to
/// [0, 1], NaN → 0 (what Image::toRgba8 gives, vectorised).
void quantizeRgba8(const float *src, std::uint8_t *dst, std::size_t n);

/// An 8-bit RGBA image as a file writer wants it: row j's 4·width bytes at row(j), with one
/// spare byte in front of every row (PNG's filter-type byte, so that a PNG is encoded in place,
/// core::writeImageFile). Made by renderCpuRgba8 (rows quantised on the threads that render
/// them) or from a float Image; no float image is needed on the way.
/// Frees an Rgba8Image's pixels: a mapping of `mapped` bytes (Rgba8Image::uninitialized's huge
/// pages), or new[]ed memory when mapped is 0.
struct Rgba8Deleter
{
    std::size_t mapped = 0;
    void operator()(std::uint8_t *p) const noexcept;
};

struct Rgba8Image
{
    int width = 0;
    int height = 0;
    /// height·stride() bytes; row j's pixels at bytes[j·stride() + 1]. See uninitialized().
    std::unique_ptr<std::uint8_t[], Rgba8Deleter> bytes;

    Rgba8Image() = default;
    /// Memory for w×h pixels that is NOT zeroed: fill every row. From a quarter of
    /// kHugePageBytes on (Linux) it is a mapping of its own in transparent huge pages (madvise),
    /// so that 800x600 costs one page fault instead of 470 (~10 µs each on the build machines,
    /// docs/performance.md); smaller images are new[]ed.
    static Rgba8Image uninitialized(int w, int h);
    static constexpr std::size_t kHugePageBytes = std::size_t(1) << 21;
    /// The quantised pixels of `image` (quantizeRgba8 per row).
    static Rgba8Image fromImage(const Image &image);
    std::size_t stride() const { return 4 * std::size_t(width) + 1; }
    std::uint8_t *row(int j) { return bytes.get() + std::size_t(j) * stride() + 1; }
    const std::uint8_t *row(int j) const { return bytes.get() + std::size_t(j) * stride() + 1; }
    bool empty() const { return width <= 0 || height <= 0 || !bytes; }
    /// The pixels without the spare bytes: width·height·4 bytes, as Image::toRgba8 lays them out.
    std::vector<std::uint8_t> packed() const;
};

}  // namespace core
