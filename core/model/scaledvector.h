#pragma once
// Lengths, directions and the parallel test for any finite vector, computed with scaling:
// |v| = m·|v/m| with m = max |v_i|, so that neither the squares overflow (a component near
// 1e308) nor underflow to zero (a component near 1e-200). glm::length and glm::normalize
// square the components as they are and get ∞ or 0 there. See docs/numerics.md.
#include <glm/glm.hpp>

#include <algorithm>
#include <cmath>

namespace core {

/// max(|v.x|, |v.y|, |v.z|).
inline double maxAbsComponent(const glm::dvec3 &v)
{
    return std::max({std::fabs(v.x), std::fabs(v.y), std::fabs(v.z)});
}

/// |v| without overflow or underflow of the squares: 0 only for v = 0; ∞ only when the true
/// length exceeds the largest double (every component finite, |v| > 1.8e308).
inline double scaledLength(const glm::dvec3 &v)
{
    const double m = maxAbsComponent(v);
    if (m == 0.0 || !std::isfinite(m))
        return m;
    return m * glm::length(v / m);
}

/// v / |v| for any finite non-zero v (the zero vector stays zero).
inline glm::dvec3 scaledNormalize(const glm::dvec3 &v)
{
    const double m = maxAbsComponent(v);
    if (m == 0.0 || !std::isfinite(m))
        return glm::dvec3(0.0);
    const glm::dvec3 w = v / m;  // largest component ±1: its length is in [1, √3]
    return w / glm::length(w);
}

/// The unit direction from `from` to `to` (finite points), also where `to − from` itself would
/// overflow (points near ±1.8e308 on opposite sides): then the half-difference is used.
inline glm::dvec3 unitDirection(const glm::dvec3 &from, const glm::dvec3 &to)
{
    glm::dvec3 d = to - from;
    if (!std::isfinite(d.x) || !std::isfinite(d.y) || !std::isfinite(d.z))
        d = 0.5 * to - 0.5 * from;
    return scaledNormalize(d);
}

/// |sin| of the angle between two finite non-zero vectors, |â × b̂| (0 when either is zero).
inline double sineBetween(const glm::dvec3 &a, const glm::dvec3 &b)
{
    return glm::length(glm::cross(scaledNormalize(a), scaledNormalize(b)));
}

}  // namespace core
