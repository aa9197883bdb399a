#include "core/cpu/raycast.h"

// castRay itself is defined in cpurenderer.cpp, next to the renderer whose intersection code
// it runs (one implementation, not a copy); this file holds what only maps coordinates.

namespace core {

RayHit castPixelRay(const Scene &scene, const CpuRenderOptions &options, double px, double py)
{
    if (options.width <= 0 || options.height <= 0)
        return {};
    return castRay(scene, options, 2.0 * px / double(options.width) - 1.0,
                   1.0 - 2.0 * py / double(options.height));
}

}  // namespace core
