#pragma once
// The plain C interface of the phong_embree module (core/cpu/embree/embreemodule.cpp), which
// core::TriangleRays (trianglerays.h) loads at run time: Embree 3 behind eight functions of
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
/// For each of `count` rays (origins and directions: 3 floats each; tnear, tfar: 1 each; all
/// rays share `mask`), hit[i] = 1 when a triangle meets it with t in [tnear, tfar], else 0.
/// `mode`: how Embree is asked — 1: rtcOccluded1 per ray; 0: one stream, rtcOccluded1M with
/// the coherent flag; 4, 8, 16: packets of that size (rtcOccluded4/8/16).
void phongRaysOccludedMany(const void *scene, size_t count, const float *org, const float *dir,
                           const float *tnear, const float *tfar, unsigned mask, int mode,
                           unsigned char *hit);
/// The Embree version as major·10000 + minor·100 + patch.
int phongRaysVersion(void);
}
