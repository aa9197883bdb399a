#include "core/model/image.h"

#include <algorithm>
#include <cmath>

namespace core {

std::vector<std::uint8_t> Image::toRgba8() const
{
    std::vector<std::uint8_t> out(rgba.size());
    quantizeRgba8(rgba.data(), out.data(), rgba.size());
    return out;
}

// `v > 0 ? v : 0` is maxps and maps NaN to 0; a float times 255 is exact in double, and for
// v in [0, 1] the truncation of the positive 255·v + 0.5 is its floor: CONTRACT §1's rounding
// without a libm call. GCC if-converts (and so vectorises) the comparisons only without
// -ftrapping-math; the project never enables floating-point traps, so the attribute changes no
// result. Clang has no per-function `optimize` attribute (it warns on it) and does not trap by
// default (-fno-trapping-math), so it needs none.
#if defined(__GNUC__) && !defined(__clang__)
#define PHONG_NO_TRAPPING_MATH __attribute__((optimize("no-trapping-math")))
#else
#define PHONG_NO_TRAPPING_MATH
#endif
PHONG_NO_TRAPPING_MATH void quantizeRgba8(const float *src, std::uint8_t *dst, std::size_t n)
{
    for (std::size_t k = 0; k < n; ++k) {
        float v = src[k];
        v = v > 0.0f ? v : 0.0f;
        v = v < 1.0f ? v : 1.0f;
        dst[k] = std::uint8_t(int(double(v) * 255.0 + 0.5));
    }
}

Rgba8Image Rgba8Image::uninitialized(int w, int h)
{
    Rgba8Image out;
    if (w <= 0 || h <= 0)
        return out;
    out.width = w;
    out.height = h;
    // new[] of a trivial type leaves the bytes as they are: a large block is fresh mmap()ed
    // pages, faulted in by whoever writes them first.
    out.bytes.reset(new std::uint8_t[std::size_t(h) * out.stride()]);
    return out;
}

Rgba8Image Rgba8Image::fromImage(const Image &image)
{
    if (image.empty() || image.rgba.size() != std::size_t(image.width) * std::size_t(image.height) * 4)
        return {};
    Rgba8Image out = uninitialized(image.width, image.height);
    for (int j = 0; j < image.height; ++j)
        quantizeRgba8(image.pixel(0, j), out.row(j), 4 * std::size_t(image.width));
    return out;
}

std::vector<std::uint8_t> Rgba8Image::packed() const
{
    std::vector<std::uint8_t> out;
    if (empty())
        return out;
    out.resize(std::size_t(width) * std::size_t(height) * 4);
    for (int j = 0; j < height; ++j)
        std::copy_n(row(j), 4 * std::size_t(width), out.data() + std::size_t(j) * 4 * std::size_t(width));
    return out;
}

}  // namespace core
