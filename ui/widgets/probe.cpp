#include "ui/widgets/probe.h"

#include "core/cpu/shadows.h"

#include "core/cpu/raycast.h"
#include "core/model/lightevaluation.h"
#include "core/model/lighttypes.h"
#include "core/model/texturelookup.h"

#include <algorithm>

namespace ui {

Probe evaluateProbe(const core::Scene &scene, int objectIndex, const core::Material &material,
                    const glm::dvec3 &p, const glm::dvec3 &normal)
{
    Probe probe;
    probe.valid = true;
    probe.objectIndex = objectIndex;
    probe.material = material;
    probe.p = p;
    // The same preparation as core::shade: unit v, unit n turned to the viewer.
    probe.v = core::safeNormalize(scene.camera.eye - p);
    probe.n = core::faceForward(core::safeNormalize(normal), probe.v);
    for (const core::LightEvaluation &q : core::evaluateLights(scene, material, p, probe.n, probe.v)) {
        ProbeLight pl;
        pl.lightIndex = q.lightIndex;
        pl.terms = q.terms;
        pl.l = q.incident.l;
        pl.r = q.r;
        pl.h = q.h;
        probe.total.ambient += pl.terms.ambient;
        probe.total.diffuse += pl.terms.diffuse;
        probe.total.specular += pl.terms.specular;
        probe.lights.push_back(pl);
    }
    return probe;
}

Probe evaluateMappedProbe(const core::Scene &scene, const core::MeshList &meshes, int objectIndex,
                          const core::Material &material, const glm::dvec3 &p, const glm::dvec3 &normal,
                          const glm::dvec2 *uv)
{
    core::Material shaded = material;
    glm::dvec3 tkd(1.0), tks(1.0);
    if (uv) {  // CONTRACT §6: k_d and k_s at p
        const core::SurfaceMaps maps =
            core::surfaceMaps(material, scene.encoding, core::meshAt(meshes, size_t(objectIndex)));
        if (maps.kd)
            tkd = core::textureAt(*maps.kd, *uv, scene.encoding);
        if (maps.ks)
            tks = core::textureAt(*maps.ks, *uv, scene.encoding);
        shaded.kd *= tkd;
        shaded.ks *= tks;
    }
    Probe probe = evaluateProbe(scene, objectIndex, shaded, p, normal);
    probe.material = material;
    probe.textured = uv != nullptr;
    probe.uv = uv ? *uv : glm::dvec2(0.0);
    probe.tkd = tkd;
    probe.tks = tks;
    return probe;
}

Probe probeAt(const core::Scene &scene, const core::MeshList &meshes, const ViewRect &rect, double px,
              double py)
{
    core::CpuRenderOptions options;
    options.width = std::max(rect.width, 1);
    options.height = std::max(rect.height, 1);
    options.meshes = &meshes;
    const glm::dvec2 ndc = rectNdc(rect, px, py);
    const core::RayHit hit = core::castRay(scene, options, ndc.x, ndc.y);
    if (!hit.hit || hit.objectIndex < 0 || size_t(hit.objectIndex) >= scene.objects.size())
        return {};
    Probe probe = evaluateMappedProbe(scene, meshes, hit.objectIndex, scene.objects[size_t(hit.objectIndex)].material,
                                      hit.p, hit.n, hit.hasUv ? &hit.uv : nullptr);
    const bool anyShadowed = std::any_of(scene.lights.begin(), scene.lights.end(),
                                         [](const core::Light &l) { return l.enabled && l.shadows; });
    if (anyShadowed) {
        const core::ShadowTracer tracer(scene, &meshes);
        probe.total = {};
        for (ProbeLight &pl : probe.lights) {
            const core::Light &light = scene.lights[size_t(pl.lightIndex)];
            if (light.shadows && core::usesField(light.type, core::kFieldShadows)) {
                pl.V = tracer.visibility(light, hit.p, core::safeNormalize(hit.n), hit.objectIndex, 1e-3).v;
                pl.terms.diffuse *= pl.V;
                pl.terms.specular *= pl.V;
            }
            probe.total.ambient += pl.terms.ambient;
            probe.total.diffuse += pl.terms.diffuse;
            probe.total.specular += pl.terms.specular;
        }
    }
    return probe;
}

int probeFocusLight(const Probe &probe, int preferred)
{
    int first = -1;
    for (const ProbeLight &pl : probe.lights) {
        if (pl.l == glm::dvec3(0.0))  // an ambient light, or a light at p
            continue;
        if (pl.lightIndex == preferred)
            return preferred;
        if (first < 0)
            first = pl.lightIndex;
    }
    return first;
}

void appendProbeArrows(const Probe &probe, const core::Scene &scene, int focusLight, double length,
                       OverlayLines &out)
{
    if (!probe.valid)
        return;
    const double head = 0.18 * length;
    out.addArrow(probe.p, probe.p + probe.n * length, kProbeN, head);
    out.addArrow(probe.p, probe.p + probe.v * length, kProbeV, head);
    for (const ProbeLight &pl : probe.lights) {
        if (pl.lightIndex != focusLight)
            continue;
        out.addArrow(probe.p, probe.p + pl.l * length, kProbeL, head);
        if (glm::dot(probe.n, pl.l) > 0.0)  // r and h only mean something for a lit side
            out.addArrow(probe.p, probe.p + pl.r * length, kProbeR, head);
        if (scene.shading.reflection == core::Reflection::BlinnPhong && pl.h != glm::dvec3(0.0))
            out.addArrow(probe.p, probe.p + pl.h * length, kProbeH, head);
    }
}

}  // namespace ui
