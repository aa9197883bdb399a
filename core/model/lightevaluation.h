#pragma once
// The equation at one surface point, light by light, with every intermediate value the lecture
// names (l, d, f_att, f_spot, cos γ, n·l, r·v or n·h, r, h) beside the light's terms: what the
// Probe dock and the Equation dock print (ui/widgets/probe.h, ui/panels/equationpanel.h). One
// loop for both, in double, through core::incidentLight and core::shadeLight, so their numbers
// are the CPU renderer's.
#include "core/model/phongshading.h"
#include "core/model/scene.h"

#include <vector>

namespace core {

/// One enabled light at a surface point.
struct LightEvaluation
{
    int lightIndex = -1;             ///< index into scene.lights
    IncidentLight<double> incident;  ///< l, d, f_att, f_spot and the cone (core::incidentLight)
    bool positional = false;         ///< l, d and f_att come from a position (LightT::positional)
    bool isCone = false;             ///< a spot with cutoff < 180° (LightT::isCone)
    double cosGamma = 1.0;           ///< (−l)·s for a light with a cone, else 1
    double nl = 0.0;                 ///< n·l (0 for an ambient light)
    double rv = 0.0;                 ///< r·v (Phong) or n·h (Blinn-Phong); 0 for an ambient light
    Vec3 r {0.0};                    ///< 2(n·l)n − l; zero when l is
    Vec3 h {0.0};                    ///< normalize(l + v); zero when l is
    Terms<double> terms;             ///< core::shadeLight at (p, n, v)
};

/// Every enabled light of `scene` at surface point p with unit normal n (already turned towards
/// v, core::faceForward) and unit view vector v, on an object wearing `material`, in the
/// scene's order. Σ terms is core::shade at the point.
std::vector<LightEvaluation> evaluateLights(const Scene &scene, const Material &material, const Vec3 &p,
                                            const Vec3 &n, const Vec3 &v);

}  // namespace core
