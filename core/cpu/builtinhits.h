// The builtins' ray roots in object space (unit sphere, the square [−1, 1]² in y = 0, the cube
// [−1, 1]³), shared by the shadow tracer (visibility: is there a root below tMax) and the path
// tracer (the nearest root and its normal). `self`: the ray starts on this object, so the root
// at the start never counts (a sphere's chord root q/a, a cube's other slab root; a plane is
// never met again). Double precision, no Qt, no GL.
#pragma once

#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

#include <cmath>
#include <utility>

namespace core::builtin {

using Vec3 = glm::dvec3;

/// Nearest root of the unit sphere in (0, tMax); from a point on it (`self`) the chord's far
/// root q/a, so the start itself never counts.
inline bool sphereRoot(const Vec3 &o, const Vec3 &d, double tMax, bool self, double &tHit)
{
    const double a = glm::dot(d, d);
    const double b = glm::dot(o, d);
    const double c = glm::dot(o, o) - 1.0;
    const Vec3 od = glm::cross(o, d);
    const double disc = a - glm::dot(od, od);
    if (!(disc >= 0.0) || !(a > 0.0))
        return false;
    const double q = -b - std::copysign(std::sqrt(disc), b);
    double t;
    if (self) {
        if (!(b < 0.0))
            return false;  // leaving the sphere: only the start point lies on the ray
        t = q / a;
    } else {
        double t0 = q / a;
        double t1 = q != 0.0 ? c / q : 0.0;
        if (t0 > t1)
            std::swap(t0, t1);
        t = t0 > 0.0 ? t0 : t1;
    }
    if (!(t > 0.0) || !(t < tMax))
        return false;
    tHit = t;
    return true;
}

inline bool planeRoot(const Vec3 &o, const Vec3 &d, double tMax, bool self, double &tHit)
{
    if (self || d.y == 0.0)
        return false;
    const double t = -o.y / d.y;
    if (!(t > 0.0) || !(t < tMax))
        return false;
    if (!(std::abs(o.x + t * d.x) <= 1.0) || !(std::abs(o.z + t * d.z) <= 1.0))
        return false;
    tHit = t;
    return true;
}

/// The cube by slabs; the normal is the face the hit lies on. From a point on it (`self`) the
/// slab root nearer 0 is the start and not counted.
inline bool cubeRoot(const Vec3 &o, const Vec3 &d, double tMax, bool self, double &tHit, Vec3 &nObj)
{
    double tNear = -HUGE_VAL, tFar = HUGE_VAL;
    int nearAxis = -1, farAxis = -1;
    for (int k = 0; k < 3; ++k) {
        if (d[k] == 0.0) {
            if (std::abs(o[k]) > 1.0)
                return false;
            continue;
        }
        double t1 = (-1.0 - o[k]) / d[k], t2 = (1.0 - o[k]) / d[k];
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
    double t;
    int axis;
    if (self) {
        const bool farIsHit = std::abs(tNear) < std::abs(tFar);
        t = farIsHit ? tFar : tNear;
        axis = farIsHit ? farAxis : nearAxis;
    } else if (tNear > 0.0) {
        t = tNear;
        axis = nearAxis;
    } else {
        t = tFar;
        axis = farAxis;
    }
    if (axis < 0 || !(t > 0.0) || !(t < tMax))
        return false;
    tHit = t;
    nObj = Vec3(0.0);
    nObj[axis] = o[axis] + t * d[axis] > 0.0 ? 1.0 : -1.0;
    return true;
}

}  // namespace core::builtin
