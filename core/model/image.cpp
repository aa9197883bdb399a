#include "core/model/image.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

#if defined(__linux__)
#include <sys/mman.h>
#endif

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
// default (-fno-trapping-math), so it needs none. On x86-64 the loop is also compiled for AVX2
// (8 lanes instead of 4; no FMA, so the same arithmetic), chosen once at load time.
#if defined(__GNUC__) && !defined(__clang__)
#define PHONG_NO_TRAPPING_MATH __attribute__((optimize("no-trapping-math")))
#else
#define PHONG_NO_TRAPPING_MATH
#endif
#if defined(__x86_64__) && defined(__GNUC__)
#define PHONG_AVX2_CLONE __attribute__((target_clones("avx2", "default")))
#else
#define PHONG_AVX2_CLONE
#endif
PHONG_AVX2_CLONE PHONG_NO_TRAPPING_MATH void quantizeRgba8(const float *src, std::uint8_t *dst, std::size_t n)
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
    const std::size_t n = std::size_t(h) * out.stride();
#if defined(__linux__) && defined(MADV_HUGEPAGE)
    // From a quarter of a huge page on, one 2 MiB fault (the kernel zeroes the page in one go,
    // ~0.13 ms) is cheaper than the 4 KiB faults it replaces. The mapping is aligned to the huge
    // page by mapping one more and unmapping the ends, and nothing is touched before madvise.
    if (n >= kHugePageBytes / 4) {
        const std::size_t len = (n + kHugePageBytes - 1) / kHugePageBytes * kHugePageBytes;
        void *const mapped =
            ::mmap(nullptr, len + kHugePageBytes, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
        if (mapped != MAP_FAILED) {
            const std::uintptr_t base = reinterpret_cast<std::uintptr_t>(mapped);
            const std::uintptr_t aligned = (base + kHugePageBytes - 1) & ~std::uintptr_t(kHugePageBytes - 1);
            if (aligned > base)
                ::munmap(mapped, aligned - base);
            if (base + kHugePageBytes > aligned)
                ::munmap(reinterpret_cast<void *>(aligned + len), base + kHugePageBytes - aligned);
            auto *p = reinterpret_cast<std::uint8_t *>(aligned);
            ::madvise(p, len, MADV_HUGEPAGE);  // a hint: without THP the pages are 4 KiB, as before
            out.bytes = std::unique_ptr<std::uint8_t[], Rgba8Deleter>(p, Rgba8Deleter {len});
            return out;
        }
    }
#endif
    // new[] of a trivial type leaves the bytes as they are: faulted in by whoever writes them.
    out.bytes.reset(new std::uint8_t[n]);
    return out;
}

void Rgba8Deleter::operator()(std::uint8_t *p) const noexcept
{
#if defined(__linux__)
    if (mapped > 0) {
        ::munmap(p, mapped);
        return;
    }
#endif
    delete[] p;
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
