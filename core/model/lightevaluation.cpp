#include "core/model/lightevaluation.h"

namespace core {

std::vector<LightEvaluation> evaluateLights(const Scene &scene, const Material &material, const Vec3 &p,
                                            const Vec3 &n, const Vec3 &v)
{
    std::vector<LightEvaluation> out;
    const MaterialT<double> m = toEval<double>(material);
    for (size_t i = 0; i < scene.lights.size(); ++i) {
        const Light &light = scene.lights[i];
        if (!light.enabled)
            continue;
        const LightT<double> e = toEval<double>(light);
        LightEvaluation q;
        q.lightIndex = int(i);
        q.incident = incidentLight(e, p);
        q.positional = e.positional;
        q.isCone = e.isCone;
        q.terms = shadeLight(m, e, p, n, v, scene.shading.reflection);
        const Vec3 l = q.incident.l;
        if (!q.incident.ambient) {
            if (e.isCone)
                q.cosGamma = glm::dot(-l, e.s);
            q.nl = glm::dot(n, l);
            if (scene.shading.reflection == Reflection::Phong)
                q.rv = glm::dot(2.0 * q.nl * n - l, v);
            else
                q.rv = glm::dot(n, safeNormalize(l + v));
        }
        if (l != Vec3(0.0)) {
            q.r = 2.0 * glm::dot(n, l) * n - l;
            q.h = safeNormalize(l + v);
        }
        out.push_back(q);
    }
    return out;
}

}  // namespace core
