#include "core/analysis/stability.h"

#include "core/model/phongshading.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace core {

namespace {

std::string num(double x)
{
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.3g", x);
    return buf;
}

std::string lightPath(size_t j, const char *field)
{
    return "lights[" + std::to_string(j) + "]." + field;
}

double maxChannel(const Color &c)
{
    return std::max({c.r, c.g, c.b});
}

}  // namespace

std::vector<StabilityWarning> stabilityWarnings(const Scene &scene)
{
    std::vector<StabilityWarning> out;
    for (size_t i = 0; i < scene.objects.size(); ++i) {
        const double alpha = scene.objects[i].material.shininess;
        if (alpha > kStableShininessMax)
            out.push_back({"objects[" + std::to_string(i) + "].material.shininess",
                           "shininess " + num(alpha) + " is above " + num(kStableShininessMax) +
                               ": the viewport's float highlight may differ from the exact render"});
    }
    for (size_t j = 0; j < scene.lights.size(); ++j) {
        const Light &l = scene.lights[j];
        if (!l.enabled)
            continue;
        if (maxChannel(l.intensity) > kStableIntensityMax)
            out.push_back({lightPath(j, "intensity"),
                           "intensity " + num(maxChannel(l.intensity)) + " is beyond float's range (" +
                               num(kStableIntensityMax) + "): the viewport computes it as infinite"});
        const LightT<double> e = toEval<double>(l);
        if (e.ambient && !scene.objects.empty()) {
            bool hidesAll = true;
            for (const Object &o : scene.objects) {
                const Color a = o.material.ka * l.intensity;
                hidesAll = hidesAll && std::min({a.r, a.g, a.b}) >= 1.0;
            }
            if (hidesAll)
                out.push_back({lightPath(j, "intensity"),
                               "ambient intensity " + num(maxChannel(l.intensity)) +
                                   " saturates every object on its own: clamping hides all shading"});
        }
        if (e.isCone) {
            if (l.exponent > kStableSpotExponentMax)
                out.push_back({lightPath(j, "exponent"),
                               "spot exponent " + num(l.exponent) + " is above " +
                                   num(kStableSpotExponentMax) +
                                   ": the viewport's float falloff may differ from the exact render"});
            if (l.cutoffDeg > 0.0 && l.cutoffDeg < kStableCutoffMinDeg)
                out.push_back({lightPath(j, "cutoffDeg"), "cutoff " + num(l.cutoffDeg) + "° is below " +
                                                              num(kStableCutoffMinDeg) +
                                                              "°: float cannot resolve so narrow a cone"});
            if (l.cutoffDeg > 180.0 - kStableCutoffBehindMinDeg)
                out.push_back({lightPath(j, "cutoffDeg"),
                               "cutoff " + num(l.cutoffDeg) + "° leaves a dark cone narrower than " +
                                   num(kStableCutoffBehindMinDeg) + "°: float cannot resolve it"});
        }
        if (e.positional) {
            const Vec3 &abc = l.attenuation;
            if ((abc.y > 0.0 && abc.y < kFloatMinNormal) || (abc.z > 0.0 && abc.z < kFloatMinNormal))
                out.push_back({lightPath(j, "attenuation"),
                               "attenuation coefficient below " + num(kFloatMinNormal) +
                                   " is zero or subnormal in float: the viewport drops it"});
            else if (!scene.objects.empty()) {
                // The light as the nearest object's centre receives it (f_att falls with d).
                IncidentLight<double> nearest;
                nearest.d = std::numeric_limits<double>::infinity();
                for (const Object &o : scene.objects) {
                    const IncidentLight<double> in = incidentLight(e, o.transform.translate);
                    if (in.d < nearest.d)
                        nearest = in;
                }
                if (nearest.fatt < kFloatMinNormal)
                    out.push_back({lightPath(j, "position"),
                                   "light " + num(nearest.d) + " away: its attenuation " + num(nearest.fatt) +
                                       " underflows in float (the light is black)"});
            }
        }
    }
    return out;
}

}  // namespace core
