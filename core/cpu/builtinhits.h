// The builtins' ray roots in object space (unit sphere, the square [−1, 1]² in y = 0, the cube
// [−1, 1]³): the one intersection code of the CPU renderer (primary rays, float or double), the
// shadow tracer (visibility: is there a root below tMax) and the path tracer (the nearest root
// and its normal). `self`: the ray starts on this object, so the root at the start never counts
// (a sphere's chord root q/a, a cube's other slab root; a plane is never met again). No Qt, no GL.
#pragma once

#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

#include <cmath>
#include <limits>
#include <utility>

namespace core::builtin {

template<typename T>
using Vec = glm::vec<3, T, glm::defaultp>;

/// Nearest root of the unit sphere |o + t·d| = 1 in (0, tMax), in the stable form (Ray Tracing
/// Gems, ch. 7): the discriminant from the line's distance to the centre, the smaller root as
/// c/q. From a point on the sphere (`self`) the chord's far root q/a, so the start never counts.
/// The object-space normal at the root is o + t·d.
template<typename T>
inline bool sphereRoot(const Vec<T> &o, const Vec<T> &d, T tMax, bool self, T &tHit)
{
    const T a = glm::dot(d, d);
    const T b = glm::dot(o, d);  // half of the usual b
    const T c = glm::dot(o, o) - T(1);
    // b² − a·c = a·(1 − |o × d|²/a): the squared distance of the line from the centre is
    // |o × d|²/a, which keeps the digits that b² − a·c would cancel, and needs no division.
    const Vec<T> od = glm::cross(o, d);
    const T disc = a - glm::dot(od, od);
    if (!(disc >= T(0)) || !(a > T(0)))
        return false;
    const T q = -b - std::copysign(std::sqrt(disc), b);
    T t;
    if (self) {
        if (!(b < T(0)))
            return false;  // leaving the sphere: only the start point lies on the ray
        t = q / a;
    } else {
        // Roots q/a and c/q of a·t² + 2b·t + c = 0 (q = 0 only when o is on the sphere, b = 0).
        T t0 = q / a;
        T t1 = q != T(0) ? c / q : T(0);
        if (t0 > t1)
            std::swap(t0, t1);
        t = t0 > T(0) ? t0 : t1;
    }
    if (!(t > T(0)) || !(t < tMax))
        return false;
    tHit = t;
    return true;
}

/// The root in (0, tMax) of the square [−1, 1]² in y = 0; its normal is +y.
template<typename T>
inline bool planeRoot(const Vec<T> &o, const Vec<T> &d, T tMax, bool self, T &tHit)
{
    if (self || d.y == T(0))
        return false;
    const T t = -o.y / d.y;
    if (!(t > T(0)) || !(t < tMax))
        return false;
    if (!(std::abs(o.x + t * d.x) <= T(1)) || !(std::abs(o.z + t * d.z) <= T(1)))
        return false;
    tHit = t;
    return true;
}

/// The cube by slabs; `nObj` is the normal of the face the root lies on, outwards (from the
/// direction alone: a ray enters a face against its normal and leaves along it). From a point
/// on it (`self`) the slab root nearer 0 is the start and not counted.
template<typename T>
inline bool cubeRoot(const Vec<T> &o, const Vec<T> &d, T tMax, bool self, T &tHit, Vec<T> &nObj)
{
    T tNear = -std::numeric_limits<T>::infinity(), tFar = std::numeric_limits<T>::infinity();
    int nearAxis = -1, farAxis = -1;
    for (int k = 0; k < 3; ++k) {
        if (d[k] == T(0)) {
            if (std::abs(o[k]) > T(1))
                return false;
            continue;
        }
        T t1 = (T(-1) - o[k]) / d[k];
        T t2 = (T(1) - o[k]) / d[k];
        if (t1 > t2)
            std::swap(t1, t2);
        if (t1 > tNear) {
            tNear = t1;
            nearAxis = k;
        }
        if (t2 < tFar) {
            tFar = t2;
            farAxis = k;
        }
    }
    if (!(tNear <= tFar))
        return false;
    // The near root unless it is the start (self) or behind the origin (inside).
    const bool entering = self ? !(std::abs(tNear) < std::abs(tFar)) : tNear > T(0);
    const T t = entering ? tNear : tFar;
    const int axis = entering ? nearAxis : farAxis;
    if (axis < 0 || !(t > T(0)) || !(t < tMax))
        return false;
    tHit = t;
    nObj = Vec<T>(T(0));
    nObj[axis] = (d[axis] < T(0)) == entering ? T(1) : T(-1);
    return true;
}

}  // namespace core::builtin
