#pragma once
// One primary ray through the exact CPU renderer's intersection code (core::renderCpu), for
// tools that need the surface under a pixel: the editor's probe, picking. Same camera rays,
// same analytic builtins and Embree meshes, same nearest-hit rule as the renderer, so the
// point and normal found here are those the renderer shades at that pixel sample.
#include "core/cpu/cpurenderer.h"
#include "core/model/scene.h"

namespace core {

/// The surface a primary ray hit.
struct RayHit
{
    bool hit = false;
    int objectIndex = -1;  ///< index into scene.objects
    double t = 0.0;        ///< ray parameter: p = eye + t·d, d = forward + x·right + y·up (unnormalized)
    Vec3 p {0.0};          ///< world-space hit point
    /// World-space unit normal as the renderer shades it (analytic normal for builtins; for
    /// meshes per shading.interpolation: face normal when flat, interpolated vertex normals
    /// otherwise, Gouraud included). Not yet turned towards the viewer (core::faceForward).
    Vec3 n {0.0};
    /// CONTRACT §6: the point's (u, v), when the object has a map it can apply (hasUv).
    bool hasUv = false;
    glm::dvec2 uv {0.0};
};

/// The nearest hit of the primary ray through NDC (x, y) (CONTRACT §2: x = −1 left edge,
/// y = +1 top edge) for an image of options.width × options.height (the aspect ratio) with
/// options.meshes for File geometry. Evaluated in double precision. No hit: hit = false.
RayHit castRay(const Scene &scene, const CpuRenderOptions &options, double ndcX, double ndcY);

/// castRay at continuous pixel coordinates (px, py), (0, 0) the image's top-left corner:
/// NDC x = 2·px/W − 1, y = 1 − 2·py/H; the pixel centre of pixel (i, j) is (i + 0.5, j + 0.5).
RayHit castPixelRay(const Scene &scene, const CpuRenderOptions &options, double px, double py);

}  // namespace core
