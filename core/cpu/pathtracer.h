#pragma once
// Global illumination (CONTRACT §5): the rendering equation of the project solved by path
// tracing on the CPU, in double precision, with the exact geometry of the CPU renderer
// (analytic builtins, Embree for meshes) and the visibility of §4 through core::ShadowTracer.
// See docs/global-illumination.md for the estimator and why it is unbiased.
//
//   L(p, v) = local(p, v)                                   every non-ambient light shadowed (§4)
//           + k_d ⊙ (1/π) ∫_hemisphere L_in(p, ω) (n·ω) dω   cosine-weighted sampling
//           + k_m ⊙ L_in(p, 2(n·v)n − v)                    the perfect mirror
//
// Progressive: every pass adds one path per pixel; an image is available after every pass.
// Deterministic: path k of pixel (i, j) draws its numbers from randomised quasi-Monte Carlo
// sequences (core/cpu/qmc.h) keyed by (seed, i, j, k mod 2, the dimension) alone, so the image
// depends on neither the thread count nor the schedule.
#include "core/model/image.h"
#include "core/model/meshset.h"
#include "core/model/scene.h"

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

namespace core {

struct PathTraceOptions
{
    int width = 800;
    int height = 600;
    /// Paths per pixel the render aims at (CLI --samples): the pixel's area is cut into this many
    /// cells as core::stratifiedSamples does (§3) and path k goes through the centre of cell
    /// order(k); passes beyond it start over. 1 = the pixel centre.
    int samples = 1;
    /// The pixel's area is cut into this many cells (core::stratifiedSamples); 0: `samples` (plus
    /// firstSample). A render split over machines gives every part the whole render's count, so
    /// that its paths are those of the single render (CONTRACT §5, docs/global-illumination.md).
    int strata = 0;
    /// The first path of each pixel's deterministic sequence (CONTRACT §5 --first-sample): the
    /// render computes paths firstSample … firstSample + samples − 1.
    int firstSample = 0;
    int bounces = -1;  ///< B; −1: the scene's illumination.bounces
    int threads = 0;   ///< 0 = every hardware thread (TBB)
    std::uint64_t seed = 0;
    /// Optional per-object meshes for File geometry (as CpuRenderOptions::meshes).
    const MeshList *meshes = nullptr;
};

/// What the accumulated estimate says about itself.
struct PathTraceStats
{
    int passes = 0;                ///< paths per pixel so far
    long long paths = 0;           ///< paths traced (every pixel, every pass)
    long long nonFinitePaths = 0;  ///< paths whose value was NaN or infinite: counted, never accumulated
    /// The estimated noise of the image: the root mean square over pixels and channels of the
    /// standard error of each pixel's mean of the linear (unclamped) radiance. The paths of a
    /// pixel alternate between two independent randomisations of the sampler (replicates); the
    /// squared difference of their two means, (m0 − m1)²/4, is an unbiased estimate of the
    /// variance of the pixel's mean, however fast the quasi-Monte Carlo sequences converge
    /// (the spread of single paths would overstate it). So noise estimates the RMSE against the
    /// exact image. 0 before two passes.
    double noise = 0.0;
};

/// A progressive path tracer for one scene and image size. Not copyable; pass() and the
/// readers must not run concurrently (the editor's worker calls them from one thread).
class PathTracer
{
public:
    PathTracer(const Scene &scene, const PathTraceOptions &options);
    ~PathTracer();
    PathTracer(const PathTracer &) = delete;
    PathTracer &operator=(const PathTracer &) = delete;

    /// One pass: one more path through every pixel, on TBB worker threads. Returns false, and
    /// leaves the accumulated image as it was before the pass, when `cancel` became true.
    bool pass(const std::atomic<bool> *cancel = nullptr);

    /// The mean of the paths so far per pixel, clamped and encoded as CONTRACT §1 says (the
    /// camera rays that meet nothing give `background`); alpha = the fraction of paths whose
    /// camera ray met an object. Before the first pass: an image of the background.
    Image image() const;
    /// The per-pixel mean linear radiance (rgb, 3 doubles a pixel, row-major): what image()
    /// clamps and encodes. For tests and the trade-off measurements.
    const std::vector<double> &meanRadiance() const;
    PathTraceStats stats() const;

    int width() const;
    int height() const;

private:
    struct Impl;
    std::unique_ptr<Impl> m_impl;
    friend class PathTraceRows;
};

/// Called once per row j (on a worker thread, rows in any order, each once) with the row's
/// pixel means of the linear radiance (3 doubles a pixel; `background` where no path counted)
/// and the fraction of paths whose camera ray met an object (1 float a pixel).
using PathTraceRowSink = std::function<void(int j, const double *meanRgb, const float *coverage)>;

/// The bounded-memory render of `options.samples` paths per pixel, from path
/// `options.firstSample` on: every pixel's paths are traced one after the other on one worker
/// and their mean handed to `sink` row by row, so no per-pixel state outlives its row (the
/// memory is the caller's output plus a few rows per worker; docs/performance.md). The means
/// are those PathTracer gives after as many passes, to the bit. Returns the stats; `cancel`
/// stops between rows (the rows not yet done are never handed over).
PathTraceStats renderPathTracedRows(const Scene &scene, const PathTraceOptions &options,
                                    const PathTraceRowSink &sink, const std::atomic<bool> *cancel = nullptr);

/// renderPathTracedRows over a scene prepared once (lights, surfaces, the mesh rays, the cells
/// of `options.strata`, else of `options.firstSample + options.samples`), for a caller that
/// traces its paths in several batches (the editor's Global view: one path per pixel a pass,
/// its means kept in core::ReplicateMeans). No per-pixel state.
class PathTraceRows
{
public:
    PathTraceRows(const Scene &scene, const PathTraceOptions &options);
    ~PathTraceRows();
    PathTraceRows(const PathTraceRows &) = delete;
    PathTraceRows &operator=(const PathTraceRows &) = delete;
    /// Paths firstSample … firstSample + samples − 1 of every pixel, as renderPathTracedRows
    /// with those options gives them (to the bit).
    PathTraceStats trace(int firstSample, int samples, const PathTraceRowSink &sink,
                         const std::atomic<bool> *cancel = nullptr) const;

private:
    std::unique_ptr<PathTracer::Impl> m_impl;
};

/// The running means of a progressive path-traced image in 24 bytes a pixel (the editor's
/// Global view; docs/performance.md): for each of the two replicates of PathTracer (paths of
/// even and of odd index), the mean of its paths' linear radiance, RGB in float. Each pass adds
/// one path to every pixel (addRow for every row, then finishPass); the image is the mean of
/// both, and the noise PathTraceStats::noise's estimate from their difference. A pixel whose
/// path was non-finite adds the value its row sink gave it (the background).
class ReplicateMeans
{
public:
    ReplicateMeans(int width, int height);
    /// Row j of path `sample` (3 doubles a pixel); rows of one pass in any order, on any thread.
    void addRow(int sample, int j, const double *rgb);
    void finishPass() { ++m_passes; }
    int passes() const { return m_passes; }
    /// The mean of every path of pixel `p` (row-major), channel `c`: 0 before the first pass.
    double mean(std::size_t p, int c) const;
    /// As PathTraceStats::noise: 0 before two passes.
    double noise() const;
    /// The bytes of the per-pixel state: 24 a pixel.
    std::size_t bytes() const { return (m_rep[0].size() + m_rep[1].size()) * sizeof(float); }

private:
    int m_width;
    int m_passes = 0;
    std::vector<float> m_rep[2];  ///< RGB per pixel, per replicate (path index mod 2)
};

/// Called on the rendering thread after every pass with the stats so far.
using PathTraceProgress = std::function<void(const PathTraceStats &)>;

/// Renders `options.samples` passes (paths per pixel) and returns the image. `progress`, when
/// given, is called after every pass; `cancel` stops between rows (the image returned is then
/// of the passes completed). `stats`, when given, receives the final stats.
Image renderPathTraced(const Scene &scene, const PathTraceOptions &options, PathTraceStats *stats = nullptr,
                       const std::atomic<bool> *cancel = nullptr, const PathTraceProgress &progress = {});

/// Cell visit order for n stratified samples: a permutation of 0 … n−1 that spreads the first
/// cells over the whole pixel (k ↦ k·g mod n with g the integer nearest n·0.618… coprime to n),
/// so an early image of a progressive render already averages over the pixel's area.
std::vector<int> stratumOrder(int n);

}  // namespace core
