// The phong_embree module: every Embree call of the project. Loaded at run time by
// core::TriangleRays (core/cpu/trianglerays.cpp) the first time a render has a triangle mesh.
#include "core/cpu/embreeabi.h"

#include <embree3/rtcore.h>

#include <algorithm>

namespace {

struct Scene
{
    RTCDevice device = nullptr;
    RTCScene scene = nullptr;
};

}  // namespace

extern "C" {

__attribute__((visibility("default"))) void *phongRaysCreate(void)
{
    RTCDevice device = rtcNewDevice(nullptr);
    if (!device)
        return nullptr;
    RTCScene scene = rtcNewScene(device);
    if (!scene) {
        rtcReleaseDevice(device);
        return nullptr;
    }
    return new Scene {device, scene};
}

__attribute__((visibility("default"))) void phongRaysDestroy(void *s)
{
    auto *p = static_cast<Scene *>(s);
    if (!p)
        return;
    rtcReleaseScene(p->scene);
    rtcReleaseDevice(p->device);
    delete p;
}

__attribute__((visibility("default"))) int phongRaysAddTriangles(void *s, unsigned id, const float *xyz,
                                                                 size_t vertexCount, const unsigned *indices,
                                                                 size_t triangleCount, unsigned mask)
{
    auto *p = static_cast<Scene *>(s);
    if (!p || vertexCount == 0 || triangleCount == 0)
        return 0;
    RTCGeometry g = rtcNewGeometry(p->device, RTC_GEOMETRY_TYPE_TRIANGLE);
    if (!g)
        return 0;
    auto *vb = static_cast<float *>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                            3 * sizeof(float), vertexCount));
    auto *ib = static_cast<unsigned *>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                               3 * sizeof(unsigned), triangleCount));
    if (!vb || !ib) {
        rtcReleaseGeometry(g);
        return 0;
    }
    std::copy(xyz, xyz + 3 * vertexCount, vb);
    std::copy(indices, indices + 3 * triangleCount, ib);
    if (mask != ~0u)
        rtcSetGeometryMask(g, mask);
    rtcCommitGeometry(g);
    rtcAttachGeometryByID(p->scene, g, id);
    rtcReleaseGeometry(g);
    return 1;
}

__attribute__((visibility("default"))) void phongRaysCommit(void *s)
{
    if (auto *p = static_cast<Scene *>(s))
        rtcCommitScene(p->scene);
}

__attribute__((visibility("default"))) int phongRaysIntersect(const void *s, const float *org,
                                                              const float *dir, float tnear, float tfar,
                                                              unsigned mask, PhongRaysHit *hit)
{
    const auto *p = static_cast<const Scene *>(s);
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    RTCRayHit rh {};
    rh.ray.org_x = org[0];
    rh.ray.org_y = org[1];
    rh.ray.org_z = org[2];
    rh.ray.dir_x = dir[0];
    rh.ray.dir_y = dir[1];
    rh.ray.dir_z = dir[2];
    rh.ray.tnear = tnear;
    rh.ray.tfar = tfar;
    rh.ray.mask = mask;
    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
    rtcIntersect1(p->scene, &ctx, &rh);
    if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID)
        return 0;
    *hit = PhongRaysHit {rh.hit.geomID, rh.hit.primID, rh.ray.tfar, rh.hit.u, rh.hit.v};
    return 1;
}

__attribute__((visibility("default"))) int
phongRaysOccluded(const void *s, const float *org, const float *dir, float tnear, float tfar, unsigned mask)
{
    const auto *p = static_cast<const Scene *>(s);
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    RTCRay ray {};
    ray.org_x = org[0];
    ray.org_y = org[1];
    ray.org_z = org[2];
    ray.dir_x = dir[0];
    ray.dir_y = dir[1];
    ray.dir_z = dir[2];
    ray.tnear = tnear;
    ray.tfar = tfar;
    ray.mask = mask;
    ray.flags = 0;
    rtcOccluded1(p->scene, &ctx, &ray);
    return ray.tfar < 0.0f ? 1 : 0;  // Embree sets tfar = −inf on a hit
}

__attribute__((visibility("default"))) int phongRaysVersion(void)
{
    return RTC_VERSION_MAJOR * 10000 + RTC_VERSION_MINOR * 100 + RTC_VERSION_PATCH;
}
}
