#include "core/model/gpulight.h"

#include "core/model/phongshading.h"

namespace core {

namespace {

void copy3(float (&out)[3], const glm::vec3 &v)
{
    out[0] = v.x;
    out[1] = v.y;
    out[2] = v.z;
}

GpuLight pack(const LightT<float> &l)
{
    GpuLight g {};
    copy3(g.position, l.position);
    g.type = static_cast<std::int32_t>(l.type);
    copy3(g.s, l.s);
    g.coneChord2 = l.coneChord2;
    copy3(g.I, l.I);
    g.exponent = l.exponent;
    copy3(g.attenuation, l.attenuation);
    g.flags = (l.isCone ? kGpuLightIsCone : 0) | (l.coneWide ? kGpuLightConeWide : 0) |
              (l.positional ? kGpuLightPositional : 0);
    return g;
}

}  // namespace

GpuLights gpuLights(const Scene &scene)
{
    const std::vector<LightT<float>> enabled = enabledLights<float>(scene);
    GpuLights out;
    out.lights.reserve(enabled.size());
    for (const LightTypeInfo &info : lightTypes()) {
        const std::size_t t = static_cast<std::size_t>(info.type);
        out.first[t] = int(out.lights.size());
        for (const LightT<float> &l : enabled)
            if (l.type == info.type)
                out.lights.push_back(pack(l));
        out.count[t] = int(out.lights.size()) - out.first[t];
    }
    return out;
}

int gpuLightIndex(const Scene &scene, int sceneIndex)
{
    if (sceneIndex < 0 || std::size_t(sceneIndex) >= scene.lights.size() ||
        !scene.lights[std::size_t(sceneIndex)].enabled)
        return -1;
    const LightType type = scene.lights[std::size_t(sceneIndex)].type;
    int index = 0;
    // The types before this one, then the enabled lights of this type before it (gpuLights' order).
    for (const LightTypeInfo &info : lightTypes()) {
        if (info.type == type)
            break;
        for (const Light &l : scene.lights)
            index += l.enabled && l.type == info.type ? 1 : 0;
    }
    for (int k = 0; k < sceneIndex; ++k)
        index += scene.lights[std::size_t(k)].enabled && scene.lights[std::size_t(k)].type == type ? 1 : 0;
    return index;
}

}  // namespace core
