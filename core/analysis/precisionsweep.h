#pragma once
// The float-vs-double sweeps of issue 6 (docs/numerics.md, "Measured float-vs-double limits"):
// one parameter at a time is driven towards its extreme over a log grid, and for each value a
// fixed set of sample configurations is evaluated through core::shade in both precisions.
// Shared by phong-numerics (the C++ float curve) and `phong-bench numerics` (which also draws
// the GLSL curve on the same parameter values) so that both use one definition of the sweeps.
#include "core/model/scene.h"

#include <functional>
#include <optional>
#include <random>
#include <string>
#include <vector>

namespace core {

/// One shading configuration: a material, its lights, the point p with normal n seen along v.
struct PrecisionSample
{
    Material m;
    std::vector<Light> lights;
    Vec3 p {0.0}, n {0, 0, 1}, v {0, 0, 1};
    Reflection refl = Reflection::Phong;
};

/// Sample `index` of a sweep at `value`; `rng` is reseeded for every value (reproducible).
using PrecisionSampleFn = std::function<PrecisionSample(double value, int index, std::mt19937_64 &rng)>;

struct PrecisionSweep
{
    std::string name;            ///< e.g. "alpha", "cutoff_180_minus"
    std::vector<double> values;  ///< in the order "towards the extreme"
    PrecisionSampleFn sample;
};

/// 10^(a + (b − a)·i/n), i = 0..n, a = log10 from, b = log10 to, n = round(|b − a|·perDecade).
std::vector<double> logSweep(double from, double to, int perDecade);

/// The sweeps of docs/numerics.md: alpha, distance, distance_c_scaled, intensity, cutoff,
/// cutoff_180_minus, exponent, grazing_light, grazing_view.
std::vector<PrecisionSweep> precisionSweeps();

/// max over r, g, b of |clamp01(float) − clamp01(double)| of core::shade(...).sum(); a
/// non-finite channel in either precision counts as the full deviation 1.
double floatDeviation(const PrecisionSample &sample);

struct SweepPoint
{
    double value = 0.0;
    double maxDeviation = 0.0;
};

/// For each value of the sweep, the largest floatDeviation over `samples` samples (rng seeded
/// with 12345 for every value).
std::vector<SweepPoint> runFloatSweep(const PrecisionSweep &sweep, int samples);

/// The first values whose deviation passes 1/255 and 2/255 (strictly greater); nullopt: never.
struct SweepLimits
{
    std::optional<double> over1;
    std::optional<double> over2;
};
SweepLimits firstValuesOver(const std::vector<SweepPoint> &points);

}  // namespace core
