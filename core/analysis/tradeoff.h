#pragma once
// The speed/accuracy trade-off: a sweep over rendering configurations, each timed and compared
// (core/analysis/metrics.h) against the exact CPU renderer's references, the Pareto front of
// (time, error), and the rows written as CSV and JSON. Renderers come in as callbacks, so this
// file needs neither the CPU renderer nor GL, and the sweep runs in tests with fake renderers;
// `phong-bench tradeoff` (app/bench) plugs in the real ones.
#include "core/analysis/metrics.h"
#include "core/model/image.h"
#include "core/model/scene.h"

#include <functional>
#include <limits>
#include <string>
#include <vector>

namespace core {

enum class TradeoffBackend { Cpu, Gl };
enum class TradeoffPrecision { Float, Double };

/// One rendering configuration of the sweep: data, so new backends add rows, not code.
struct TradeoffConfig
{
    TradeoffBackend backend = TradeoffBackend::Cpu;
    Interpolation interpolation = Interpolation::Phong;  ///< CPU: builtins are exact whatever this says
    Reflection reflection = Reflection::Phong;
    int segments = 0;  ///< sphere tessellation (GL); 0 = analytic geometry (CPU), written as ""
    int samples = 1;   ///< CPU: stratified samples per pixel; GL: MSAA samples
    TradeoffPrecision precision = TradeoffPrecision::Double;
    bool operator==(const TradeoffConfig &) const = default;
    /// A short name for plots and progress lines: "cpu 4spp float", "gl phong/blinn-phong s64 msaa4".
    std::string label() const;
};

/// The CPU configurations: samples {1, 4, 16} × precision {float, double}, with the scene's
/// reflection and interpolation.
std::vector<TradeoffConfig> cpuTradeoffConfigs(Reflection reflection, Interpolation interpolation);
/// The GL configurations: interpolation {flat, gouraud, phong} × reflection {phong, blinn-phong}
/// × sphere segments {8, 16, 32, 64, 128, 256} × MSAA {1, 4}, all float (72 rows).
std::vector<TradeoffConfig> glTradeoffConfigs();

/// A reference the configurations are measured against: the CPU renderer in double precision
/// with `samples` stratified samples ("point": 1, "area": 64).
struct TradeoffReference
{
    std::string name;
    int samples = 1;
};
/// {"point", 1} and {"area", 64}.
std::vector<TradeoffReference> defaultTradeoffReferences();

/// One rendering with its time.
struct TimedRender
{
    Image image;
    double frameMs = 0.0;  ///< median wall-clock milliseconds per frame
    double gpuMs =
        std::numeric_limits<double>::quiet_NaN();  ///< median GPU ms (timer queries); NaN = not measured
    int runs = 0;                                  ///< how many timed runs the medians are over
};

/// One CSV/JSON row: a configuration measured against one reference.
struct TradeoffRow
{
    TradeoffConfig config;
    double frameMs = 0.0;
    double gpuMs = std::numeric_limits<double>::quiet_NaN();  ///< NaN for CPU rows
    int runs = 0;
    std::string reference;
    ImageMetrics metrics;  ///< the CSV's rmse … frac_over_2 are `metrics.all`
};

/// The median of the values (mean of the middle two for an even count); NaN when empty.
double median(std::vector<double> values);

/// How often to repeat a timed rendering: `warmup` untimed runs, then timed runs until
/// `maxRuns`, or until at least `minRuns` are done and they took `budgetMs` in total.
struct TimingPolicy
{
    int warmup = 0;
    int minRuns = 3;
    int maxRuns = 7;
    double budgetMs = 3000.0;
};

/// Runs `render` per `policy`, timing each run with std::chrono::steady_clock; returns the
/// last image and the median wall-clock time (gpuMs = NaN).
TimedRender timeRepeated(const std::function<Image()> &render, const TimingPolicy &policy);

/// Renders one configuration (timed); the GL part of the bench supplies its own.
using TradeoffRenderFn = std::function<TimedRender(const TradeoffConfig &)>;
/// Renders a reference for a configuration: the scene as the configuration would see it (same
/// reflection), exact, with the reference's samples. Called once per (reflection, reference).
using TradeoffReferenceFn = std::function<Image(const TradeoffConfig &, const TradeoffReference &)>;
/// Receives one progress line (no newline).
using TradeoffProgressFn = std::function<void(const std::string &)>;

/// Renders every configuration and compares it with every reference (rows in configuration
/// order, then reference order). References are rendered on first use and cached per
/// reflection. A rendering whose size differs from its reference gets NaN metrics.
std::vector<TradeoffRow>
runTradeoff(const std::vector<TradeoffConfig> &configs, const std::vector<TradeoffReference> &references,
            const TradeoffRenderFn &render, const TradeoffReferenceFn &renderReference,
            MetricsMode mode = MetricsMode::Quantized8, const TradeoffProgressFn &progress = {});

/// A point of the (time, error) plane.
struct TradeoffPoint
{
    double time = 0.0;
    double error = 0.0;
};

/// The Pareto front when both coordinates are to be minimised: the indices of the points no
/// other point dominates (q dominates p when q.time ≤ p.time and q.error ≤ p.error, one of
/// them strictly), sorted by time, then error. Equal points are all kept; points with a NaN
/// coordinate are never on the front.
std::vector<std::size_t> paretoFront(const std::vector<TradeoffPoint> &points);

/// The Pareto front (frame_ms against metrics.all.rmse) of the rows measured against
/// `reference`: indices into `rows`, sorted by time.
std::vector<std::size_t> paretoFrontOf(const std::vector<TradeoffRow> &rows, const std::string &reference);

/// Exactly "backend,interpolation,reflection,segments,samples,precision,frame_ms,gpu_ms,rmse,
/// psnr_db,max_err,frac_over_1,frac_over_2,reference" (one line, no newline).
std::string tradeoffCsvHeader();
/// A number as CSV/JSON text: shortest round-trip decimal; "" for NaN, "inf" / "-inf" for
/// infinities.
std::string formatTradeoffNumber(double value);
/// One CSV line (no newline) in the header's order. Names: backend "cpu"/"gl", interpolation
/// "flat"/"gouraud"/"phong", reflection "phong"/"blinn-phong", precision "float"/"double";
/// segments "" for analytic geometry; gpu_ms "" where not measured (CPU rows); psnr_db "inf"
/// for an exact match.
std::string tradeoffCsvRow(const TradeoffRow &row);
/// Header line and one line per row, each ending in '\n'.
std::string tradeoffCsv(const std::vector<TradeoffRow> &rows);

/// What a run was: written at the top of the JSON file.
struct TradeoffRunInfo
{
    std::string scene;  ///< the scene file as given (or ":default")
    int width = 0;
    int height = 0;
    MetricsMode mode = MetricsMode::Quantized8;
};

/// The rows as JSON: {"format": "phong-tradeoff", "version": 1, "scene", "width", "height",
/// "metrics": "8-bit"|"float", "rows": [...]}. Each row has the CSV's columns under the same
/// names (numbers; null for NaN — gpu_ms of CPU rows, segments of analytic geometry — and the
/// string "inf" for an infinite psnr_db, JSON having no infinity), plus "label", "runs",
/// "pareto" (on the front of its reference), and "interior", "silhouette", "background"
/// (pixels, rmse, psnr_db, max_err, mean_err, frac_over_1, frac_over_2) and "counts".
std::string tradeoffJson(const std::vector<TradeoffRow> &rows, const TradeoffRunInfo &info);

}  // namespace core
