#pragma once
// Small geometric helpers that the renderers, the mesh code and the gizmos share: π, a frame
// around a unit vector and a direction about one. GLM and the standard library only.
#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace core {

inline constexpr double kPi = std::numbers::pi;

/// Unit vectors e1, e2 that make (e1, e2, a) a right-handed orthonormal frame (e1 × e2 = a)
/// around the unit vector a, without branches on a's direction except the sign of a.z
/// (Duff et al. 2017, "Building an Orthonormal Basis, Revisited", listing 3). The frame is
/// continuous except across the plane a.z = 0 (where the sign flips), and exact to rounding
/// for every unit a, ±z included.
inline void orthonormalBasis(const glm::dvec3 &a, glm::dvec3 &e1, glm::dvec3 &e2)
{
    const double s = std::copysign(1.0, a.z);
    const double g = -1.0 / (s + a.z);
    const double h = a.x * a.y * g;
    e1 = glm::dvec3(1.0 + s * a.x * a.x * g, s * h, -s * a.x);
    e2 = glm::dvec3(h, s + a.y * a.y * g, -a.y);
}

/// A direction about the unit axis a with cos θ = 1 − c (c in [0, 2]) and azimuth φ in the
/// frame of orthonormalBasis.
inline glm::dvec3 around(const glm::dvec3 &a, double c, double phi)
{
    glm::dvec3 e1, e2;
    orthonormalBasis(a, e1, e2);
    const double cosT = 1.0 - c;
    const double sinT = std::sqrt(std::max(0.0, c * (2.0 - c)));
    return cosT * a + sinT * (std::cos(phi) * e1 + std::sin(phi) * e2);
}

/// A unit vector perpendicular to unit `a`. Not core::orthonormalBasis on purpose: this one
/// turns every shadow map about its axis and the light-sample spiral about `towards`, so any
/// other perpendicular changes the GL shadow pixels (measured with Duff's frame: hard shadows
/// 45 values by up to 44, soft ones up to 5.6k values by up to 32, of 200x150x4).
inline glm::dvec3 anyPerpendicular(const glm::dvec3 &a)
{
    const glm::dvec3 helper = std::abs(a.y) < 0.9 ? glm::dvec3(0.0, 1.0, 0.0) : glm::dvec3(1.0, 0.0, 0.0);
    return glm::normalize(glm::cross(helper, a));
}

/// v / |v|, or `fallback` when |v| is 0 or not finite.
inline glm::dvec3 safeUnit(const glm::dvec3 &v, const glm::dvec3 &fallback)
{
    const double len = glm::length(v);
    return len > 0.0 && std::isfinite(len) ? v / len : fallback;
}

}  // namespace core
