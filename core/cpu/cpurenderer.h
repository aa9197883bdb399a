#pragma once
// The exact CPU renderer: the ground truth every cheaper mode is measured against.
// Evaluates CONTRACT §1 per pixel in double precision (or float, to measure precision) on
// exact geometry: builtin spheres, planes and cubes are intersected analytically.
#include "core/model/image.h"
#include "core/model/meshset.h"
#include "core/model/scene.h"

#include <vector>

namespace core {

struct CpuRenderOptions
{
    int width = 800;
    int height = 600;
    int samples = 1;              ///< per pixel: 1 = the pixel centre; N = N stratified samples (≤ 4096)
    int threads = 0;              ///< 0 = every hardware thread (TBB's workers)
    bool floatPrecision = false;  ///< evaluate in float instead of double
    TermView termView = TermView::Combined;
    /// TermView::Visibility: the selected light (an index into scene.lights, −1 none); the
    /// view shows the V of core::visibilityViewLight(scene, visibilityLight) as a grey (see
    /// renderCpu). Ignored by the other views.
    int visibilityLight = -1;
    /// Optional per-object meshes for File geometry (index = object index; no set, no handle
    /// or an empty mesh = object skipped). Builtins ignore it.
    const MeshList *meshes = nullptr;
    /// The pixel means before clamping and encoding (linear radiance, CONTRACT §3's float
    /// output) instead of the final values.
    bool linear = false;
};

/// Most samples per pixel the CPU renderer takes (a 64 × 64 grid); more count as this many.
inline constexpr int kMaxCpuSamples = 4096;

/// The sub-pixel sample positions for `n` samples per pixel (offsets in [0, 1)² from the
/// pixel's top-left corner; n < 1 counts as 1). The pixel is cut into n cells of equal area
/// 1/n and each cell is sampled at its centre: R = ceil(sqrt n) rows, row r holding
/// n_r = floor((r+1)·n/R) − floor(r·n/R) cells of width 1/n_r, its height n_r/n. A square n
/// is the regular √n × √n grid; n = 1 is the pixel centre (0.5, 0.5). n is capped at
/// kMaxCpuSamples.
std::vector<glm::dvec2> stratifiedSamples(int n);

/// Renders the scene; each pixel's value is clamped and encoded per scene.encoding.
/// TermView::Visibility shows, instead of a colour, the grey (V, V, V) of the light L =
/// visibilityViewLight(scene, options.visibilityLight) (encoded like a colour, no exposure):
/// with L's shadows on, its exact V (CONTRACT §4, within 0.9/255) where L's centre is above the
/// surface (n·l > 0, n the normal facing the eye) and, for a spot, inside its cone, and 0
/// where no light of L arrives whatever V is; V = 1 (white) when L's shadows are off or
/// there is no such light.
/// Alpha is 1 where an object covers the pixel sample(s) (fraction for several samples), else 0.
/// With several samples (at stratifiedSamples(n)), the pixel is the mean of its samples'
/// linear, unclamped values (background included), then clamped and encoded (CONTRACT §3; the
/// visibility view: the mean V, then encoded). `options.linear`: the mean itself.
Image renderCpu(const Scene &scene, const CpuRenderOptions &options);

/// renderCpu's image quantised to 8 bits (quantizeRgba8, the values of Image::toRgba8), each
/// row on the worker thread that rendered it; no float image is made (for callers that only
/// write a file: phong-render). `opaque`: alpha 255 everywhere instead of the coverage.
Rgba8Image renderCpuRgba8(const Scene &scene, const CpuRenderOptions &options, bool opaque = false);

}  // namespace core
