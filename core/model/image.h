#pragma once
// A float RGBA image: the output of every renderer in the project (CPU and GL), row 0 at the
// top. Values are final pixel values: clamped and encoded per output.encoding, not yet
// quantized; `toRgba8` applies CONTRACT §1's floor(255·v + 0.5).
#include <cstddef>
#include <cstdint>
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

}  // namespace core
