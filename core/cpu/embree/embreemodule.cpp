// The phong_embree module: every Embree call of the project. Loaded at run time by
// core::TriangleRays (core/cpu/trianglerays.cpp) the first time a render has a triangle mesh.
#include "core/cpu/embreeabi.h"

#include <embree3/rtcore.h>

#include <algorithm>
#include <vector>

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

}  // extern "C"

namespace {

template<typename Packet, int N>
void occludedPackets(RTCScene scene, RTCIntersectContext *ctx, size_t count, const float *org,
                     const float *dir, const float *tnear, const float *tfar, unsigned mask,
                     unsigned char *hit,
                     void (*trace)(const int *, RTCScene, RTCIntersectContext *, Packet *))
{
    alignas(64) Packet packet;
    alignas(64) int valid[N];
    for (size_t base = 0; base < count; base += N) {
        const int n = int(std::min<size_t>(N, count - base));
        for (int k = 0; k < N; ++k) {
            const size_t i = base + size_t(std::min(k, n - 1));
            valid[k] = k < n ? -1 : 0;
            packet.org_x[k] = org[3 * i];
            packet.org_y[k] = org[3 * i + 1];
            packet.org_z[k] = org[3 * i + 2];
            packet.dir_x[k] = dir[3 * i];
            packet.dir_y[k] = dir[3 * i + 1];
            packet.dir_z[k] = dir[3 * i + 2];
            packet.tnear[k] = tnear[i];
            packet.tfar[k] = tfar[i];
            packet.time[k] = 0.0f;
            packet.mask[k] = mask;
            packet.id[k] = unsigned(k);
            packet.flags[k] = 0;
        }
        trace(valid, scene, ctx, &packet);
        for (int k = 0; k < n; ++k)
            hit[base + size_t(k)] = packet.tfar[k] < 0.0f ? 1 : 0;
    }
}

}  // namespace

extern "C" {

__attribute__((visibility("default"))) void phongRaysOccludedMany(const void *s, size_t count,
                                                                  const float *org, const float *dir,
                                                                  const float *tnear, const float *tfar,
                                                                  unsigned mask, int mode, unsigned char *hit)
{
    const auto *p = static_cast<const Scene *>(s);
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    switch (mode) {
    case 4:
        occludedPackets<RTCRay4, 4>(p->scene, &ctx, count, org, dir, tnear, tfar, mask, hit, rtcOccluded4);
        return;
    case 8:
        occludedPackets<RTCRay8, 8>(p->scene, &ctx, count, org, dir, tnear, tfar, mask, hit, rtcOccluded8);
        return;
    case 16:
        occludedPackets<RTCRay16, 16>(p->scene, &ctx, count, org, dir, tnear, tfar, mask, hit, rtcOccluded16);
        return;
    case 0: {
        ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
        thread_local std::vector<RTCRay> rays;  // RTCRay is 16-byte aligned; the vector honours it
        rays.resize(count);
        for (size_t i = 0; i < count; ++i) {
            RTCRay &r = rays[i];
            r = RTCRay {};
            r.org_x = org[3 * i];
            r.org_y = org[3 * i + 1];
            r.org_z = org[3 * i + 2];
            r.dir_x = dir[3 * i];
            r.dir_y = dir[3 * i + 1];
            r.dir_z = dir[3 * i + 2];
            r.tnear = tnear[i];
            r.tfar = tfar[i];
            r.mask = mask;
        }
        rtcOccluded1M(p->scene, &ctx, rays.data(), unsigned(count), sizeof(RTCRay));
        for (size_t i = 0; i < count; ++i)
            hit[i] = rays[i].tfar < 0.0f ? 1 : 0;
        return;
    }
    default:
        for (size_t i = 0; i < count; ++i)
            hit[i] = phongRaysOccluded(s, org + 3 * i, dir + 3 * i, tnear[i], tfar[i], mask) ? 1 : 0;
        return;
    }
}

__attribute__((visibility("default"))) int phongRaysVersion(void)
{
    return RTC_VERSION_MAJOR * 10000 + RTC_VERSION_MINOR * 100 + RTC_VERSION_PATCH;
}
}
