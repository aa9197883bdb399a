#include "core/model/image.h"

#include <cmath>

namespace core {

std::vector<std::uint8_t> Image::toRgba8() const
{
    std::vector<std::uint8_t> out(rgba.size());
    for (size_t k = 0; k < rgba.size(); ++k) {
        const float v = rgba[k];
        const double c = v > 0.0f ? (v < 1.0f ? double(v) : 1.0) : 0.0;
        out[k] = std::uint8_t(std::floor(255.0 * c + 0.5));
    }
    return out;
}

}  // namespace core
