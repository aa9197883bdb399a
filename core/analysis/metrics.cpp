#include "core/analysis/metrics.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

namespace core {

namespace {

enum class Coverage : std::uint8_t { Empty, Partial, Full };

/// clamp to [0, 1] with NaN → 0, as Image::toRgba8 does.
double clamp01(float v)
{
    return v > 0.0f ? (v < 1.0f ? double(v) : 1.0) : 0.0;
}

/// CONTRACT §1's 8-bit value: floor(255·v + 0.5).
int quantize8(float v)
{
    return int(std::floor(255.0 * clamp01(v) + 0.5));
}

Coverage coverageOf(float alpha)
{
    const int q = quantize8(alpha);
    return q == 0 ? Coverage::Empty : (q == 255 ? Coverage::Full : Coverage::Partial);
}

std::vector<Coverage> coverageMap(const Image &image)
{
    std::vector<Coverage> c(size_t(image.width) * size_t(image.height));
    for (int j = 0; j < image.height; ++j)
        for (int i = 0; i < image.width; ++i)
            c[size_t(j) * size_t(image.width) + size_t(i)] = coverageOf(image.pixel(i, j)[3]);
    return c;
}

/// Running sums of one region; finish() turns them into ErrorStats.
struct Accumulator
{
    std::size_t n = 0;
    double sumSq = 0.0;  // over colour samples
    double sumE = 0.0;   // over pixels
    double maxE = 0.0;
    std::size_t over1 = 0;
    std::size_t over2 = 0;

    void add(double sumSqPixel, double e, bool isOver1, bool isOver2)
    {
        ++n;
        sumSq += sumSqPixel;
        sumE += e;
        maxE = std::max(maxE, e);
        over1 += isOver1 ? 1 : 0;
        over2 += isOver2 ? 1 : 0;
    }

    ErrorStats finish() const
    {
        ErrorStats s;
        s.pixels = n;
        if (n == 0) {
            const double nan = std::numeric_limits<double>::quiet_NaN();
            s.rmse = s.psnrDb = s.maxError = s.meanError = s.fracOver1 = s.fracOver2 = nan;
            return s;
        }
        s.rmse = std::sqrt(sumSq / (3.0 * double(n)));
        s.psnrDb = s.rmse > 0.0 ? 20.0 * std::log10(1.0 / s.rmse) : std::numeric_limits<double>::infinity();
        s.maxError = maxE;
        s.meanError = sumE / double(n);
        s.fracOver1 = double(over1) / double(n);
        s.fracOver2 = double(over2) / double(n);
        return s;
    }
};

/// The error of one pixel: per-channel differences (for the squared sum), their maximum, and
/// whether it exceeds 1 and 2 steps (integer steps in Quantized8 mode).
struct PixelError
{
    double sumSq = 0.0;
    double e = 0.0;
    bool over1 = false;
    bool over2 = false;
};

PixelError pixelError(const float *t, const float *r, MetricsMode mode)
{
    PixelError pe;
    if (mode == MetricsMode::Quantized8) {
        int maxSteps = 0;
        for (int c = 0; c < 3; ++c) {
            const int steps = std::abs(quantize8(t[c]) - quantize8(r[c]));
            const double d = double(steps) / 255.0;
            pe.sumSq += d * d;
            maxSteps = std::max(maxSteps, steps);
        }
        pe.e = double(maxSteps) / 255.0;
        pe.over1 = maxSteps > 1;
        pe.over2 = maxSteps > 2;
    } else {
        for (int c = 0; c < 3; ++c) {
            const double d = std::abs(clamp01(t[c]) - clamp01(r[c]));
            pe.sumSq += d * d;
            pe.e = std::max(pe.e, d);
        }
        pe.over1 = pe.e > 1.0 / 255.0;
        pe.over2 = pe.e > 2.0 / 255.0;
    }
    return pe;
}

bool sameSize(const Image &a, const Image &b)
{
    return a.width == b.width && a.height == b.height &&
           a.rgba.size() == size_t(a.width) * size_t(a.height) * 4 && b.rgba.size() == a.rgba.size();
}

}  // namespace

std::vector<PixelRegion> classifyPixels(const Image &test, const Image &reference)
{
    if (!sameSize(test, reference))
        return {};
    const int w = test.width;
    const int h = test.height;
    const std::vector<Coverage> ct = coverageMap(test);
    const std::vector<Coverage> cr = coverageMap(reference);
    std::vector<PixelRegion> regions(size_t(w) * size_t(h), PixelRegion::Silhouette);
    for (int j = 0; j < h; ++j) {
        for (int i = 0; i < w; ++i) {
            bool allFull = true;
            bool allEmpty = true;
            for (int dj = -1; dj <= 1; ++dj) {
                for (int di = -1; di <= 1; ++di) {
                    const int x = i + di;
                    const int y = j + dj;
                    if (x < 0 || y < 0 || x >= w || y >= h)
                        continue;
                    const size_t k = size_t(y) * size_t(w) + size_t(x);
                    allFull = allFull && ct[k] == Coverage::Full && cr[k] == Coverage::Full;
                    allEmpty = allEmpty && ct[k] == Coverage::Empty && cr[k] == Coverage::Empty;
                }
            }
            const size_t k = size_t(j) * size_t(w) + size_t(i);
            if (allFull)
                regions[k] = PixelRegion::Interior;
            else if (allEmpty)
                regions[k] = PixelRegion::Background;
        }
    }
    return regions;
}

std::optional<ImageMetrics> compareImages(const Image &test, const Image &reference, MetricsMode mode)
{
    if (!sameSize(test, reference))
        return std::nullopt;
    const std::vector<PixelRegion> regions = classifyPixels(test, reference);
    Accumulator all, interior, silhouette, background;
    PixelCounts counts;
    for (int j = 0; j < test.height; ++j) {
        for (int i = 0; i < test.width; ++i) {
            const float *t = test.pixel(i, j);
            const float *r = reference.pixel(i, j);
            const PixelError pe = pixelError(t, r, mode);
            all.add(pe.sumSq, pe.e, pe.over1, pe.over2);
            const PixelRegion region = regions[size_t(j) * size_t(test.width) + size_t(i)];
            Accumulator &acc = region == PixelRegion::Interior
                                   ? interior
                                   : (region == PixelRegion::Background ? background : silhouette);
            acc.add(pe.sumSq, pe.e, pe.over1, pe.over2);

            const Coverage a = coverageOf(t[3]);
            const Coverage b = coverageOf(r[3]);
            if ((a == Coverage::Empty) != (b == Coverage::Empty))
                ++counts.coverageMismatch;
            if (a == Coverage::Partial || b == Coverage::Partial)
                ++counts.partial;
        }
    }
    ImageMetrics m;
    m.all = all.finish();
    m.interior = interior.finish();
    m.silhouette = silhouette.finish();
    m.background = background.finish();
    counts.total = all.n;
    counts.interior = interior.n;
    counts.silhouette = silhouette.n;
    counts.background = background.n;
    m.counts = counts;
    return m;
}

Image differenceImage(const Image &test, const Image &reference, MetricsMode mode)
{
    if (!sameSize(test, reference))
        return {};
    Image out(test.width, test.height);
    for (int j = 0; j < test.height; ++j) {
        for (int i = 0; i < test.width; ++i) {
            const float e = float(pixelError(test.pixel(i, j), reference.pixel(i, j), mode).e);
            float *o = out.pixel(i, j);
            o[0] = o[1] = o[2] = e;
            o[3] = 1.0f;
        }
    }
    return out;
}

glm::vec3 errorColormap(float t)
{
    static const glm::vec3 stops[5] = {
        {0.0f, 0.0f, 0.0f},  // black
        {0.0f, 0.0f, 1.0f},  // blue
        {0.0f, 1.0f, 0.0f},  // green
        {1.0f, 1.0f, 0.0f},  // yellow
        {1.0f, 0.0f, 0.0f},  // red
    };
    if (!(t < 1.0f))  // also NaN
        return stops[4];
    if (t <= 0.0f)
        return stops[0];
    const float x = t * 4.0f;
    const int k = std::min(int(x), 3);
    const float f = x - float(k);
    return stops[k] * (1.0f - f) + stops[k + 1] * f;
}

Image falseColorImage(const Image &error, float scale)
{
    Image out(error.width, error.height);
    const bool usable = scale > 0.0f;  // false for NaN too
    for (int j = 0; j < error.height; ++j) {
        for (int i = 0; i < error.width; ++i) {
            const float e = error.pixel(i, j)[0];
            const float t = usable ? e / scale : (e > 0.0f ? 1.0f : 0.0f);
            const glm::vec3 c = errorColormap(t);
            float *o = out.pixel(i, j);
            o[0] = c.r;
            o[1] = c.g;
            o[2] = c.b;
            o[3] = 1.0f;
        }
    }
    return out;
}

}  // namespace core
