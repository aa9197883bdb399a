#pragma once
// Model only what a scene requires: the shader variant a scene needs, as a small value.
// Computed here without a GPU and unit-tested; ui/ turns it into #defines after #version
// (glslDefines) and caches one program per key; the CPU renderer skips the same features.
#include "core/model/lighttypes.h"
#include "core/model/meshset.h"
#include "core/model/scene.h"

#include <array>
#include <string>
#include <vector>

namespace core {

/// The exponent from which cos^e is computed with the accurate log(1 − c) (VariantKey::steepPower).
constexpr double kSteepPower = 1000.0;

struct VariantKey
{
    /// Enabled lights of each type, indexed by LightType (core::lightTypes() order).
    std::array<int, kLightTypeCount> lightCounts {};
    bool attenuation = false;   ///< some enabled point/spot light has attenuation ≠ [1, 0, 0]
    bool spotCone = false;      ///< some enabled spot has cutoffDeg < 180
    bool spotExponent = false;  ///< some enabled spot cone has exponent ≠ 0
    bool specular = false;      ///< some object has k_s ≠ 0 (and the term view shows specular)
    /// Some power the picture uses has an exponent ≥ kSteepPower: α of an object with k_s ≠ 0
    /// (when the specular term shows) or the exponent of a spot cone. Only then does cos^e
    /// need the accurate log(1 − c) of docs/numerics.md; below, log2(1 − c) is within
    /// e · 1.2e-7 of it (relative), under 1.2e-4 (0.03/255).
    bool steepPower = false;
    /// CONTRACT §4: some enabled light with shadows true has a caster that can reach a
    /// receiver (core::shadowCasters) and the term view shows a lit term (not ambient).
    bool shadows = false;
    /// Of those lights, some is finite (core::hasSoftShadows): the soft-shadow code (PCSS, the
    /// convex self-shadow of a finite light).
    bool softShadows = false;
    /// Some squared length the fragment stage takes could overflow or underflow float: of a
    /// point or spot light's toLight, of v = eye − p, or of the normal through the normal
    /// matrix (the eye, a light or an object far, near or non-finite, or an object's scale
    /// zero or spanning more than 1e15; the rule is in docs/numerics.md, "Plain normalize of
    /// l, v and n"). True: l, v and n take the scaled safeNormalize. False: plain normalize
    /// for l, and x·inversesqrt(max(x·x, FLT_MIN)) for v and n (cheaper per light and pixel).
    bool extremeGeometry = false;
    /// CONTRACT §6: some object has a loaded kdMap or ksMap and the term view shows a term a
    /// map scales (diffuse or specular): the texture coordinates and the two samplers
    /// (HAS_TEXTURES; an object without a map samples a white texel, T = 1).
    bool textures = false;
    /// Set by the renderer per object, not by variantKeyFor: the object's mesh has every vertex
    /// normal on one side of its triangles (core::normalSide) and the renderer made that side
    /// the front face, so the Phong fragment stage takes the side the eye sees from
    /// gl_FrontFacing (SIDE_BY_WINDING) instead of the plane of the triangle (derivatives).
    bool sideByWinding = false;
    Interpolation interpolation = Interpolation::Phong;
    Reflection reflection = Reflection::Phong;
    TermView termView = TermView::Combined;
    /// TermView::Visibility only: the index in the GPU light array (core::gpuLightIndex) of
    /// the light whose V the view shows, or −1 when that V is 1 everywhere (no light to show,
    /// or its shadows are off). −1 in every other view.
    int visibilityLight = -1;
    Encoding encoding = Encoding::Direct;
    bool operator==(const VariantKey &) const = default;

    int &lights(LightType type) { return lightCounts[static_cast<std::size_t>(type)]; }
    int lights(LightType type) const { return lightCounts[static_cast<std::size_t>(type)]; }
    /// All enabled lights: the length of the shader's light array (NUM_LIGHTS).
    int totalLights() const;

    /// Short stable name, e.g. "A1P1D0S0-att-spec-phong-phong-combined-direct" (one letter
    /// and count per light type, LightTypeInfo::keyLetter; "-shadow", "-soft" for the shadow
    /// flags, "-extreme" for extremeGeometry, "-tex" for textures, "-winding" for sideByWinding; the visibility view adds its light: "visibility@1",
    /// "visibility@none").
    std::string name() const;
};

/// The light whose V the visibility term view shows, as an index into scene.lights:
/// `selected` when it names an enabled light that is not ambient (whether or not its shadows
/// are on: with shadows off its V is 1, white); otherwise (nothing selected, an ambient or a
/// disabled light selected) the first enabled light with shadows on that can have them
/// (point, spot, directional); −1 when there is none (the view is white: V = 1).
int visibilityViewLight(const Scene &scene, int selected);

/// The key for a scene and term view. `meshes` (as CpuRenderOptions::meshes) bound File
/// objects for the shadow flags; without them a File object neither casts nor receives.
/// `selectedLight` (an index into scene.lights, −1 none) only matters for
/// TermView::Visibility: the view shows the V of visibilityViewLight(scene, selectedLight), so
/// its key has no specular, attenuation, cone or steep-power code, the shadow flags of that
/// light alone, and the scene's encoding (V is written like any other colour).
VariantKey variantKeyFor(const Scene &scene, TermView termView = TermView::Combined,
                         const MeshList *meshes = nullptr, int selectedLight = -1);
/// The key that enables every feature with `maxLightsPerType` lights each: the uber shader.
/// Every HAS_* flag is true and every light count is `maxLightsPerType` (negative → 0);
/// interpolation, reflection, term view and encoding are not features but choices, so they
/// are copied from `base` (the one-argument form uses a default VariantKey: Phong, Phong,
/// Combined, Direct). An uber program is therefore still one per such choice.
VariantKey uberKey(int maxLightsPerType);
VariantKey uberKey(int maxLightsPerType, const VariantKey &base);
/// The #define lines (after #version) for a key: NUM_LIGHTS (all), NUM_<TYPE>_LIGHTS per row
/// of core::lightTypes() (NUM_AMBIENT_LIGHTS, NUM_POINT_LIGHTS, …), HAS_ATTENUATION, HAS_SPOT_CONE, HAS_SPOT_EXPONENT,
/// HAS_SPECULAR, HAS_STEEP_POWER, HAS_SHADOWS, HAS_SOFT_SHADOWS, HAS_EXTREME_GEOMETRY, HAS_TEXTURES, INTERP_FLAT / INTERP_GOURAUD / INTERP_PHONG, REFLECT_BLINN_PHONG,
/// TERM_AMBIENT / TERM_DIFFUSE / TERM_SPECULAR / TERM_VISIBILITY (absent = combined; with
/// TERM_VISIBILITY, VISIBILITY_LIGHT k when visibilityLight ≥ 0), ENCODE_SRGB.
std::string glslDefines(const VariantKey &key);

}  // namespace core
