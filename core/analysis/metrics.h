#pragma once
// Image comparison: how far a test image (a cheaper rendering mode) is from a reference (the
// exact CPU renderer). Pure functions on core::Image; GLM and the standard library only.
//
// Pixel error. e(p) = max over r, g, b of |test − reference| (alpha is not a colour: it is
// coverage and only decides the pixel's region, below). Values are clamped to [0, 1] first
// (NaN → 0, as Image::toRgba8 does): images hold final pixel values, so this only matters
// for a broken renderer, and then the metric reports what its output file would show. In Mode::Quantized8 both values are
// first quantized as the output file would be (CONTRACT §1: q = floor(255·clamp(v) + 0.5)) and
// e(p) = |q_test − q_ref| / 255, so the thresholds "more than 1 (2) steps" are exact integer
// comparisons. In Mode::Float the unquantized values are compared and a threshold k/255 is a
// strict double comparison (e > k/255), so an error of exactly k steps computed in float may
// land on either side of it: use Quantized8 for the contract's 8-bit tolerances.
//
// Regions. A pixel's coverage class in one image comes from its alpha quantized to 8 bits,
// qa = floor(255·clamp(alpha) + 0.5): Empty if qa = 0, Full if qa = 255, Partial otherwise
// (so a value a reader got back from an 8-bit PNG classifies the same as the float it came
// from). Then, over the pixel and its in-bounds 8-neighbours (3×3), in BOTH images:
//   - Interior:   every one of those pixels is Full in both images;
//   - Background: every one of those pixels is Empty in both images;
//   - Silhouette: anything else — covered in one image only, partially covered in either, or
//                 next to a pixel where coverage changes (in either image).
// The one-pixel band keeps edge pixels — where a tessellated or point-sampled outline differs
// from the exact one by a fraction of a pixel — out of the interior statistics, so a large
// edge error cannot hide (or be hidden by) a small shading error. Edges between two objects
// (both covered) are not coverage changes and count as interior: RGBA carries no depth.
// "All" covers every pixel of the image, whatever its region.
#include "core/model/image.h"

#include <glm/vec3.hpp>

#include <cstddef>
#include <optional>
#include <vector>

namespace core {

enum class MetricsMode {
    Float,       ///< compare the float values as rendered
    Quantized8,  ///< compare the 8-bit values the output file would hold
};

/// Error statistics over one set of pixels (n pixels, 3 colour channels each).
/// With n = 0 every statistic is NaN.
struct ErrorStats
{
    std::size_t pixels = 0;
    /// sqrt( Σ_p Σ_c (test − ref)² / (3·n) ): over all colour samples of the region.
    double rmse = 0.0;
    /// 20·log10(1 / rmse) dB (peak value 1). +infinity when rmse = 0 (identical); writers
    /// print "inf".
    double psnrDb = 0.0;
    /// max_p e(p).
    double maxError = 0.0;
    /// Σ_p e(p) / n.
    double meanError = 0.0;
    /// Fraction of the n pixels with e(p) > 1/255 (Quantized8: differing by 2 steps or more).
    double fracOver1 = 0.0;
    /// Fraction of the n pixels with e(p) > 2/255 (Quantized8: differing by 3 steps or more).
    double fracOver2 = 0.0;
};

/// How the pixels split into regions (see the header comment for the rules).
struct PixelCounts
{
    std::size_t total = 0;
    std::size_t interior = 0;
    std::size_t silhouette = 0;
    std::size_t background = 0;
    /// Pixels covered (not Empty) in exactly one of the two images: a subset of silhouette.
    std::size_t coverageMismatch = 0;
    /// Pixels Partial in at least one image: a subset of silhouette.
    std::size_t partial = 0;
};

struct ImageMetrics
{
    ErrorStats all;         ///< every pixel
    ErrorStats interior;    ///< pixels fully covered in both images, away from coverage edges
    ErrorStats silhouette;  ///< the coverage-edge band
    ErrorStats background;  ///< pixels empty in both images, away from coverage edges
    PixelCounts counts;
};

enum class PixelRegion { Interior, Silhouette, Background };

/// The regions of every pixel (row-major, top row first). Empty when the sizes differ.
std::vector<PixelRegion> classifyPixels(const Image &test, const Image &reference);

/// Compares `test` against `reference`. std::nullopt when their sizes differ.
std::optional<ImageMetrics> compareImages(const Image &test, const Image &reference,
                                          MetricsMode mode = MetricsMode::Float);

/// The per-pixel error image: r = g = b = e(p), alpha = 1. Empty when the sizes differ.
Image differenceImage(const Image &test, const Image &reference, MetricsMode mode = MetricsMode::Float);

/// The colormap of falseColorImage: t in [0, 1] (clamped; NaN maps to 1) through
/// black (0) → blue (1/4) → green (1/2) → yellow (3/4) → red (1), linear between the stops.
glm::vec3 errorColormap(float t);

/// A false-colour view of an error image (e.g. differenceImage): each pixel's red channel
/// e is mapped to errorColormap(e / scale), so e = 0 is black and e ≥ scale is red; alpha = 1.
/// `scale` ≤ 0 or NaN is the limit scale → 0: e = 0 is black, any e > 0 is red.
Image falseColorImage(const Image &error, float scale);

}  // namespace core
