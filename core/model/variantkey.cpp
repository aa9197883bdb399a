#include "core/model/variantkey.h"

#include "core/model/gpulight.h"
#include "core/model/names.h"
#include "core/model/shadowcasters.h"
#include "core/model/texturelookup.h"

#include <algorithm>
#include <cmath>

namespace core {

namespace {

// "blinn", not the scene file's "blinn-phong" (names.h): '-' separates the parts of a name.
const char *reflectionName(Reflection r)
{
    return r == Reflection::BlinnPhong ? "blinn" : "phong";
}

bool isUnitAttenuation(const Vec3 &att)
{
    // Exact comparison on purpose: [1, 0, 0] is the contract's default and means f_att = 1;
    // any other value, however close, changes the image and needs the attenuation code.
    return att == Vec3(1.0, 0.0, 0.0);
}

}  // namespace

int VariantKey::totalLights() const
{
    int n = 0;
    for (int c : lightCounts)
        n += c;
    return n;
}

std::string VariantKey::name() const
{
    // Built by appending: `"A" + std::to_string(n)` trips GCC 12's false -Wrestrict at -O2.
    std::string s;
    for (const LightTypeInfo &info : lightTypes()) {
        s += info.keyLetter;
        s += std::to_string(lights(info.type));
    }
    if (attenuation)
        s += "-att";
    if (spotCone)
        s += "-cone";
    if (spotExponent)
        s += "-spotexp";
    if (specular)
        s += "-spec";
    if (steepPower)
        s += "-steep";
    if (shadows)
        s += "-shadow";
    if (softShadows)
        s += "-soft";
    if (extremeGeometry)
        s += "-extreme";
    if (textures)
        s += "-tex";
    if (sideByWinding)
        s += "-winding";
    s += '-';
    s += nameOf(interpolation);
    s += '-';
    s += reflectionName(reflection);
    s += '-';
    s += nameOf(termView);
    if (termView == TermView::Visibility) {
        s += '@';
        s += visibilityLight >= 0 ? std::to_string(visibilityLight) : std::string("none");
    }
    s += '-';
    s += nameOf(encoding);
    return s;
}

int visibilityViewLight(const Scene &scene, int selected)
{
    if (selected >= 0 && size_t(selected) < scene.lights.size()) {
        const Light &l = scene.lights[size_t(selected)];
        if (l.enabled && usesField(l.type, kFieldShadows))  // a light that can cast shadows
            return selected;
    }
    for (size_t i = 0; i < scene.lights.size(); ++i) {
        const Light &l = scene.lights[i];
        if (l.enabled && l.shadows && usesField(l.type, kFieldShadows))
            return int(i);
    }
    return -1;
}

namespace {

/// Whether the shader needs the shadow code for `light`: shadows on, and a caster that can
/// reach a receiver (a finite light also softens a convex object's own terminator, so any
/// object that casts is enough).
bool needsShadowCode(const Scene &scene, const Light &light, const MeshList *meshes)
{
    return light.enabled && light.shadows && usesField(light.type, kFieldShadows) &&
           (!shadowCasters(scene, light, meshes).empty() ||
            (hasSoftShadows(light) && std::any_of(scene.objects.begin(), scene.objects.end(),
                                                  [](const Object &o) { return o.castsShadows; })));
}

/// The visibility view's key: the light counts (the array the shader indexes), the shown
/// light and its own shadow flags; no term of the equation.
VariantKey visibilityKeyFor(const Scene &scene, const MeshList *meshes, int selectedLight)
{
    VariantKey key;
    for (const Light &light : scene.lights)
        if (light.enabled)
            ++key.lights(light.type);
    const int shown = visibilityViewLight(scene, selectedLight);
    if (shown >= 0 && scene.lights[size_t(shown)].shadows &&
        usesField(scene.lights[size_t(shown)].type, kFieldShadows)) {
        const Light &light = scene.lights[size_t(shown)];
        key.visibilityLight = gpuLightIndex(scene, shown);
        key.shadows = needsShadowCode(scene, light, meshes);
        key.softShadows = key.shadows && hasSoftShadows(light);
    }
    key.interpolation = scene.shading.interpolation;
    key.reflection = scene.shading.reflection;
    key.termView = TermView::Visibility;
    key.encoding = scene.encoding;
    return key;
}

// docs/numerics.md, "Plain normalize of l, v and n": the bounds within which |toLight|² and
// |eye − p|² can neither overflow nor underflow float. With every light coordinate and every scene point within
// kPlainFar of the origin, |toLight| ≤ √3 · 2e18 and |toLight|² ≤ 1.2e37 < 3.4e38. A light
// coordinate that is 0 or at least kPlainNear in magnitude has a float ulp above 1.1e-19 =
// √FLT_MIN, so a fragment differs from it there by 0 or enough not to underflow; a nonzero
// coordinate below kPlainNear (a light 1e-30 above a surface) may not.
constexpr double kPlainFar = 1e18;
constexpr double kPlainNear = 1e-12;
// The largest ratio of an object's scale components for which a unit normal through the normal
// matrix (scaled to a largest entry of 1) keeps a length of at least 1e-15: |n|² ≥ 1e-30 > FLT_MIN.
constexpr double kMaxScaleRatio = 1e15;

double maxAbs(const Vec3 &v)
{
    return std::max({std::abs(v.x), std::abs(v.y), std::abs(v.z)});
}

bool coordinateNeedsScaling(double c)
{
    const double a = std::abs(c);
    return !(a <= kPlainFar) || (a != 0.0 && a < kPlainNear);  // NaN fails a <= kPlainFar
}

bool pointNeedsScaling(const Vec3 &p)
{
    return coordinateNeedsScaling(p.x) || coordinateNeedsScaling(p.y) || coordinateNeedsScaling(p.z);
}

/// Whether some point of object `index` may lie beyond kPlainFar: its translation plus √3 times
/// its largest scale times the largest vertex coordinate of its mesh (1 for the builtin
/// primitives, which lie in [−1, 1]³; a File object's mesh from `meshes`, 1 without one).
bool objectReachesFar(const Scene &scene, size_t index, const MeshList *meshes)
{
    const Object &object = scene.objects[index];
    double radius = 1.0;
    if (const Mesh *mesh = object.geometry.kind == GeometryKind::File ? meshAt(meshes, index) : nullptr) {
        // The largest |coordinate| is the largest |bound| of a coordinate with any (not NaN).
        glm::vec3 lo, hi;
        positionBounds(mesh->positions, lo, hi);
        for (int c = 0; c < 3; ++c)
            if (lo[c] <= hi[c])
                radius = std::max({radius, double(std::abs(lo[c])), double(std::abs(hi[c]))});
    }
    const double extent =
        maxAbs(object.transform.translate) + 1.7320508075688772 * maxAbs(object.transform.scale) * radius;
    return !(extent <= kPlainFar);
}

/// Whether object `index`'s scale makes its normal matrix, scaled to a largest entry of 1, shorten
/// a unit normal below 1/kMaxScaleRatio (docs/numerics.md), or the object is so small or so
/// near the origin without being at it that the eye may come within √FLT_MIN of its points: a
/// scale component zero or not finite, the largest over the smallest above kMaxScaleRatio, the
/// object's reach (|scale|∞ · r) below kPlainNear, or a translation coordinate that
/// coordinateNeedsScaling.
bool objectNeedsScaling(const Scene &scene, size_t index, const MeshList *meshes)
{
    const Transform &t = scene.objects[index].transform;
    const double hi = maxAbs(t.scale);
    const double lo = std::min({std::abs(t.scale.x), std::abs(t.scale.y), std::abs(t.scale.z)});
    if (!std::isfinite(t.scale.x) || !std::isfinite(t.scale.y) || !std::isfinite(t.scale.z) || !(lo > 0.0) ||
        hi > lo * kMaxScaleRatio || hi < kPlainNear)
        return true;
    return pointNeedsScaling(t.translate) || objectReachesFar(scene, index, meshes);
}

/// VariantKey::extremeGeometry: the eye or some enabled light with a position has a coordinate
/// outside the bounds above, or some object needs scaling (objectNeedsScaling).
bool needsScaledVectors(const Scene &scene, const MeshList *meshes)
{
    if (pointNeedsScaling(scene.camera.eye))
        return true;
    for (const Light &light : scene.lights)
        if (light.enabled && usesField(light.type, kFieldPosition) && pointNeedsScaling(light.position))
            return true;
    for (size_t i = 0; i < scene.objects.size(); ++i)
        if (objectNeedsScaling(scene, i, meshes))
            return true;
    return false;
}

}  // namespace

VariantKey variantKeyFor(const Scene &scene, TermView termView, const MeshList *meshes, int selectedLight)
{
    if (termView == TermView::Visibility)
        return visibilityKeyFor(scene, meshes, selectedLight);
    VariantKey key;
    for (const Light &light : scene.lights) {
        if (!light.enabled)
            continue;  // a disabled light contributes nothing, so it needs no shader code
        ++key.lights(light.type);
        if (usesField(light.type, kFieldAttenuation) && !isUnitAttenuation(light.attenuation))
            key.attenuation = true;
        // cutoffDeg = 180 makes f_spot = 1 whatever the exponent (CONTRACT §1), so the
        // exponent only matters inside a real cone.
        if (usesField(light.type, kFieldCone) && light.cutoffDeg < 180.0) {
            key.spotCone = true;
            if (light.exponent != 0.0)
                key.spotExponent = true;
            // f_spot scales the diffuse and specular terms, so its power shows unless only
            // the ambient term does.
            if (light.exponent >= kSteepPower && termView != TermView::Ambient)
                key.steepPower = true;
        }
    }
    const bool showsSpecular = termView == TermView::Combined || termView == TermView::Specular;
    if (showsSpecular) {
        key.specular = std::any_of(scene.objects.begin(), scene.objects.end(),
                                   [](const Object &o) { return o.material.ks != Color(0.0); });
        if (std::any_of(scene.objects.begin(), scene.objects.end(), [](const Object &o) {
                return o.material.ks != Color(0.0) && o.material.shininess >= kSteepPower;
            }))
            key.steepPower = true;
    }
    // V multiplies the diffuse and specular terms, never the ambient one.
    if (termView != TermView::Ambient)
        for (const Light &light : scene.lights)
            if (needsShadowCode(scene, light, meshes)) {
                key.shadows = true;
                key.softShadows = key.softShadows || hasSoftShadows(light);
            }
    key.extremeGeometry = needsScaledVectors(scene, meshes);
    // CONTRACT §6: maps scale k_d and k_s, never the ambient term.
    if (termView != TermView::Ambient)
        for (size_t i = 0; i < scene.objects.size(); ++i)
            key.textures = key.textures || surfaceMaps(scene.objects[i].material, scene.encoding,
                                                       meshAt(meshes, i)).any();
    key.interpolation = scene.shading.interpolation;
    key.reflection = scene.shading.reflection;
    key.termView = termView;
    key.encoding = scene.encoding;
    return key;
}

VariantKey uberKey(int maxLightsPerType)
{
    return uberKey(maxLightsPerType, VariantKey {});
}

VariantKey uberKey(int maxLightsPerType, const VariantKey &base)
{
    const int n = std::max(maxLightsPerType, 0);
    VariantKey key = base;
    key.lightCounts.fill(n);
    key.attenuation = true;
    key.spotCone = true;
    key.spotExponent = true;
    key.specular = true;
    key.steepPower = true;
    key.extremeGeometry = true;
    return key;
}

std::string glslDefines(const VariantKey &key)
{
    std::string s;
    auto define = [&s](const char *name, int value) {
        s += "#define ";
        s += name;
        s += ' ';
        s += std::to_string(value);
        s += '\n';
    };
    // Counts are always defined (0 included) so a shader can size arrays and loops on them
    // without #ifdef; feature flags are defined only when on, so `#ifdef` tests them.
    define("NUM_LIGHTS", key.totalLights());
    for (const LightTypeInfo &info : lightTypes())
        define(("NUM_" + std::string(info.glsl) + "_LIGHTS").c_str(), key.lights(info.type));
    if (key.attenuation)
        define("HAS_ATTENUATION", 1);
    if (key.spotCone)
        define("HAS_SPOT_CONE", 1);
    if (key.spotExponent)
        define("HAS_SPOT_EXPONENT", 1);
    if (key.specular)
        define("HAS_SPECULAR", 1);
    if (key.steepPower)
        define("HAS_STEEP_POWER", 1);
    if (key.shadows)
        define("HAS_SHADOWS", 1);
    if (key.softShadows)
        define("HAS_SOFT_SHADOWS", 1);
    if (key.extremeGeometry)
        define("HAS_EXTREME_GEOMETRY", 1);
    if (key.textures)
        define("HAS_TEXTURES", 1);
    if (key.sideByWinding)
        define("SIDE_BY_WINDING", 1);
    switch (key.interpolation) {
    case Interpolation::Flat:
        define("INTERP_FLAT", 1);
        break;
    case Interpolation::Gouraud:
        define("INTERP_GOURAUD", 1);
        break;
    case Interpolation::Phong:
        define("INTERP_PHONG", 1);
        break;
    }
    if (key.reflection == Reflection::BlinnPhong)
        define("REFLECT_BLINN_PHONG", 1);
    switch (key.termView) {
    case TermView::Combined:
        break;  // absent = combined
    case TermView::Ambient:
        define("TERM_AMBIENT", 1);
        break;
    case TermView::Diffuse:
        define("TERM_DIFFUSE", 1);
        break;
    case TermView::Specular:
        define("TERM_SPECULAR", 1);
        break;
    case TermView::Visibility:
        define("TERM_VISIBILITY", 1);
        if (key.visibilityLight >= 0)
            define("VISIBILITY_LIGHT", key.visibilityLight);
        break;
    }
    if (key.encoding == Encoding::Srgb)
        define("ENCODE_SRGB", 1);
    return s;
}

}  // namespace core
