#pragma once
// The plain C interface of the phong_embree module (core/cpu/embree/embreemodule.cpp), which
// core::TriangleRays (trianglerays.h) loads at run time: Embree 3 behind seven functions of
// plain data, so that nothing but that module links libembree.
#include <cstddef>

extern "C" {

/// The nearest hit of a ray: geometry id, triangle, ray parameter, Embree's barycentrics.
struct PhongRaysHit
{
    unsigned geomId;
    unsigned primId;
    float t;
    float u;
    float v;
};

/// A new Embree device and scene; nullptr when Embree cannot make a device.
void *phongRaysCreate(void);
void phongRaysDestroy(void *scene);
/// Adds triangles (vertices: 3 floats each; indices: 3 per triangle, all < vertexCount) as
/// geometry `id`, seen by rays whose mask shares a bit with `mask`. 0 on failure.
int phongRaysAddTriangles(void *scene, unsigned id, const float *xyz, size_t vertexCount,
                          const unsigned *indices, size_t triangleCount, unsigned mask);
/// Builds the acceleration structure; no geometry is added after it.
void phongRaysCommit(void *scene);
/// Nearest hit with t in [tnear, tfar]: 1 and `hit` filled, or 0.
int phongRaysIntersect(const void *scene, const float *org, const float *dir, float tnear, float tfar,
                       unsigned mask, PhongRaysHit *hit);
/// 1 when any triangle meets the ray with t in [tnear, tfar].
int phongRaysOccluded(const void *scene, const float *org, const float *dir, float tnear, float tfar,
                      unsigned mask);
/// The Embree version as major·10000 + minor·100 + patch.
int phongRaysVersion(void);
}
