#pragma once
// The probe: the surface point under a click, found with the CPU renderer's own ray cast
// (core::castRay), and the equation's terms there per light, evaluated with the same
// core::shadeLight the CPU renderer calls, in double precision. The viewport draws its
// vectors; the Probe dock shows its numbers.
#include "core/model/meshset.h"
#include "core/model/phongshading.h"
#include "core/model/scene.h"
#include "ui/gl/gizmos.h"

#include <vector>

namespace ui {

/// One enabled light's contribution at the probe point and its vectors (unit; zero when
/// undefined, e.g. l for an ambient light).
struct ProbeLight
{
    int lightIndex = -1;        ///< index into scene.lights
    core::Terms<double> terms;  ///< core::shadeLight at (p, n, v), times V
    /// CONTRACT §4: the light's visibility at p (core::ShadowTracer; 1 without shadows).
    double V = 1.0;
    glm::dvec3 l {0.0};  ///< towards the light
    glm::dvec3 r {0.0};  ///< 2(n·l)n − l
    glm::dvec3 h {0.0};  ///< normalize(l + v)
};

struct Probe
{
    bool valid = false;
    int objectIndex = -1;
    core::Material material;  ///< the material shaded with (the compare material on B's side)
    glm::dvec3 p {0.0};
    glm::dvec3 n {0.0};  ///< unit, turned towards the viewer (core::faceForward)
    glm::dvec3 v {0.0};  ///< unit, towards the eye
    std::vector<ProbeLight> lights;
    core::Terms<double> total;  ///< Σ of the lights' terms: core::shade at the point
    /// CONTRACT §6: the object has a map at p: its (u, v) and T of each map (1 without one);
    /// the terms above are made with k_d ⊙ tkd and k_s ⊙ tks (`material` keeps k_d and k_s).
    bool textured = false;
    glm::dvec2 uv {0.0};
    glm::dvec3 tkd {1.0};
    glm::dvec3 tks {1.0};
};

/// Evaluates the equation at world point p with raw normal `normal` on an object wearing
/// `material`, for the scene's enabled lights and eye: n = faceForward(normalize(normal), v),
/// v = normalize(eye − p), each light through core::shadeLight<double> (as core::shade does).
Probe evaluateProbe(const core::Scene &scene, int objectIndex, const core::Material &material,
                    const glm::dvec3 &p, const glm::dvec3 &normal);

/// evaluateProbe with CONTRACT §6's maps: at `uv` (the point's coordinates; null when no map
/// applies there) the terms take k_d ⊙ T_kd and k_s ⊙ T_ks (the maps found through
/// core::surfaceMaps, `meshes` for a model's embedded images); `material` stays as given.
Probe evaluateMappedProbe(const core::Scene &scene, const core::MeshList &meshes, int objectIndex,
                          const core::Material &material, const glm::dvec3 &p, const glm::dvec3 &normal,
                          const glm::dvec2 *uv);

/// Casts the camera ray through widget pixel (px, py) of `rect` with core::castRay (the exact
/// renderer's intersection) and evaluates there with the hit object's material; each light
/// with shadows gets its V from core::ShadowTracer (tolerance 1e-3), which scales its diffuse
/// and specular terms as in the renderer. No hit: valid = false.
Probe probeAt(const core::Scene &scene, const core::MeshList &meshes, const ViewRect &rect, double px,
              double py);

/// The light whose l, r and h the probe draws: `preferred` when it is among the probe's lights
/// and has an l (not ambient, not at p), else the first such; −1 when none.
int probeFocusLight(const Probe &probe, int preferred);

/// Colours of the probe's arrows (the lecture's figure): l yellow, n blue, v green, r red,
/// h magenta.
inline const glm::vec3 kProbeL {1.0f, 0.85f, 0.1f}, kProbeN {0.25f, 0.5f, 1.0f}, kProbeV {0.2f, 0.9f, 0.3f},
    kProbeR {1.0f, 0.25f, 0.2f}, kProbeH {0.95f, 0.3f, 0.95f};

/// Appends the arrows n, v and — for `focusLight` — l and r (and h under Blinn-Phong), each
/// `length` long from p.
void appendProbeArrows(const Probe &probe, const core::Scene &scene, int focusLight, double length,
                       OverlayLines &out);

}  // namespace ui
