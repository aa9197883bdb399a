#pragma once
// A rectangle of window pixels, the one type the view plans share (core/view/drawplan.h's hole
// window, core/view/shadowplan.h's shadow footprints, the scene pass's scissors).
#include <glm/glm.hpp>

#include <algorithm>
#include <cmath>

namespace core {

/// A window rectangle in pixels (GL's bottom-left origin; x0 ≤ x < x1, y0 ≤ y < y1).
struct WindowRect
{
    int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
    bool empty() const { return x0 >= x1 || y0 >= y1; }
    bool operator==(const WindowRect &) const = default;
};

inline WindowRect intersect(const WindowRect &a, const WindowRect &b)
{
    return {std::max(a.x0, b.x0), std::max(a.y0, b.y0), std::min(a.x1, b.x1), std::min(a.y1, b.y1)};
}

/// The smallest rectangle holding both (an empty one holds nothing).
inline WindowRect unite(const WindowRect &a, const WindowRect &b)
{
    if (a.empty())
        return b;
    if (b.empty())
        return a;
    return {std::min(a.x0, b.x0), std::min(a.y0, b.y0), std::max(a.x1, b.x1), std::max(a.y1, b.y1)};
}

/// The pixels of the window bounds [lo, hi] (window coordinates, finite) widened by `margin`
/// pixels on every side and clamped to `within`.
inline WindowRect pixelBounds(const glm::dvec2 &lo, const glm::dvec2 &hi, double margin, const WindowRect &within)
{
    const auto clampTo = [](double v, int a, int b) { return int(std::clamp(v, double(a), double(b))); };
    return {clampTo(std::floor(lo.x) - margin, within.x0, within.x1),
            clampTo(std::floor(lo.y) - margin, within.y0, within.y1),
            clampTo(std::ceil(hi.x) + margin, within.x0, within.x1),
            clampTo(std::ceil(hi.y) + margin, within.y0, within.y1)};
}

}  // namespace core
