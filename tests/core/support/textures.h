#pragma once
// Textures for the tests of CONTRACT §6 (header-only; tests/core and tests/gl).
#include "core/model/texture.h"

#include <cstdint>

namespace testtextures {

/// A w × h texture of one colour (r, g, b).
inline core::Texture solid(int w, int h, std::uint8_t r, std::uint8_t g, std::uint8_t b)
{
    core::Texture t;
    t.width = w;
    t.height = h;
    t.rgb.resize(size_t(w) * size_t(h) * 3);
    for (size_t k = 0; k < t.rgb.size(); k += 3) {
        t.rgb[k] = r;
        t.rgb[k + 1] = g;
        t.rgb[k + 2] = b;
    }
    return t;
}

}  // namespace testtextures
