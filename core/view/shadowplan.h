#pragma once
// Where the shadow maps of one frame look from, without GL (CONTRACT §4, docs/shadows.md
// "The GL side"): per shadowed light the layers of GlRenderer's map array and the
// world → clip matrix of each, fitted to the casters that can shadow a visible receiver.
//   directional: one orthographic map around the casters' bounding spheres;
//   spot: one perspective map over the cone (or over the casters, when narrower);
//   point: one perspective map when every caster lies inside one cone of ≤ 60° half-angle
//          seen from the light, else a cube (six 90° maps, a few texels wider for the filter).
// A finite light is sampled at `sampleCount` points (sphere lights: points in its ball whose
// shadow along every direction is uniform on a disc of radius R; a sun: directions within
// θ/2 of l), golden-angle spiral, equal areas.
#include "core/model/meshset.h"
#include "core/model/phongshading.h"
#include "core/model/scene.h"
#include "core/model/shadowcasters.h"
#include "core/view/windowrect.h"

#include <glm/glm.hpp>

#include <vector>

namespace core {

enum class ShadowMapKind { None = 0, Ortho = 1, Perspective = 2, Cube = 3 };

struct ShadowMapPlan
{
    ShadowMapKind kind = ShadowMapKind::None;
    int firstLayer = 0;
    /// ortho: the unit direction the light travels (the map's metric is dot(p, origin));
    /// perspective and cube: the eye (the metric is |p − origin|).
    glm::dvec3 origin {0.0};
    /// ortho: the world size of a texel; perspective and cube: per unit of distance.
    double texel = 0.0;
    /// For PCSS: the sphere's radius R, or tan(θ/2) of a sun; 0 for a hard light.
    double size = 0.0;
    /// The smallest metric of a caster (PCSS's blocker search stops there).
    double nearMetric = 0.0;
    /// How a metric m is stored in the depth map: (m − depthOffset) / depthRange, in [0, 1)
    /// for every caster (1: no caster).
    double depthOffset = 0.0;
    double depthRange = 1.0;
    std::vector<glm::dmat4> layers;  ///< world → clip, one per layer (cube: +x −x +y −y +z −z)
    /// Every caster's outline lies in the disc x² + y² ≤ (reach·w)² of the (single) layer's
    /// clip coordinates (≥ √2: not known, the whole square). shadowFootprint clips to it.
    double reach = 2.0;
    int mapTexels = 0;         ///< texels a side
    std::vector<int> casters;  ///< object indices drawn into the maps
};

/// The plan of one light's maps: `casters` as core::shadowCasters, `spheres` the objects'
/// world bounding spheres (index = object), `mapSize` texels a side. kind None when there is
/// nothing to draw. `sample`/`count` as core::lightSamplePoint (phongshading.h; hard lights
/// ignore them). The light's shape reaches the plan only through its cone (coneKindOf,
/// shadowProjection, shadowSize, lightSamplePoint).
ShadowMapPlan planShadowMap(const core::Light &light, const std::vector<int> &casters,
                            const std::vector<core::BoundingSphere> &spheres, int mapSize, int sample,
                            int count);

/// Where in the viewport (x, y, width, height; GL's origin) a receiver can lie inside the map
/// of `plan` — the only place its lookup can find a caster: the window bounds of the
/// receiver's box (object-space [lo, hi] under `model`) clipped to the map's frustum (its four
/// side planes, and in front of a perspective map's eye) and to the 16-gon about the casters'
/// disc (`reach`) widened by the filter's reach (3 texels hard, 36 soft), widened by two pixels. Empty when
/// they do not meet; the whole viewport for a cube map, or when a clipped point lies at or
/// behind the camera's eye. `viewProjection`: world → the camera's clip space.
WindowRect shadowFootprint(const ShadowMapPlan &plan, const glm::dmat4 &model, const glm::dvec3 &lo,
                          const glm::dvec3 &hi, const glm::dmat4 &viewProjection, int x, int y, int width,
                          int height);

/// Where in the viewport `view` object `objectIndex` (model, object-space box [lo, hi]) can
/// find a caster in some map of `plans` (by scene light index): the union of shadowFootprint
/// over the lights some of whose casters can reach it (core::shadowCasters with it as the
/// only receiver; a convex builtin is not its own) — outside it every lookup finds V = 1, so
/// the scene pass draws it there without shadow code. `needsSelf`: a sphere or a cube under a
/// finite light, which outside the box still needs its own soft terminator
/// (isClosedConvexBuiltin; a plane has none).
struct ReceiverFootprint
{
    WindowRect box;
    bool needsSelf = false;
};
ReceiverFootprint receiverFootprint(const std::vector<ShadowMapPlan> &plans, const Scene &scene,
                                    const MeshList *meshes, size_t objectIndex, const glm::dmat4 &model,
                                    const glm::dvec3 &lo, const glm::dvec3 &hi, const glm::dmat4 &viewProjection,
                                    const WindowRect &view);

/// Whether a bounding sphere meets the view frustum of `camera` (aspect = width / height).
bool sphereInView(const core::Camera &camera, double aspect, const core::BoundingSphere &sphere);

}  // namespace core
