#pragma once
// The exact CPU renderer: the ground truth every cheaper mode is measured against.
// Evaluates CONTRACT §1 per pixel in double precision (or float, to measure precision) on
// exact geometry: builtin spheres, planes and cubes are intersected analytically.
#include "core/model/image.h"
#include "core/model/mesh.h"
#include "core/model/scene.h"

#include <vector>

namespace core {

struct CpuRenderOptions
{
    int width = 800;
    int height = 600;
    int samples = 1;          ///< per pixel: 1 = the pixel centre; N = N stratified samples
    int threads = 0;          ///< 0 = all hardware threads
    bool floatPrecision = false;  ///< evaluate in float instead of double
    TermView termView = TermView::Combined;
    /// Optional per-object meshes for File geometry (index = object index; null or empty =
    /// object skipped). Builtins ignore it.
    const std::vector<Mesh> *meshes = nullptr;
};

/// Renders the scene; each pixel's value is clamped and encoded per scene.encoding.
/// Alpha is 1 where an object covers the pixel sample(s) (fraction for several samples), else 0.
Image renderCpu(const Scene &scene, const CpuRenderOptions &options);

} // namespace core
