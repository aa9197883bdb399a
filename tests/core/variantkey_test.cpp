// Laws of the shader variant key: it changes exactly when a property that needs different
// shader code changes, and never for properties that are only uniform values.
#include "core/model/gpulight.h"
#include "core/model/lighttypes.h"
#include "core/model/shadowcasters.h"
#include "core/model/variantkey.h"

#include <gtest/gtest.h>

#ifdef PHONG_HAVE_RAPIDCHECK
#include <rapidcheck/gtest.h>
#endif

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <map>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <vector>

using namespace core;

namespace {

Light makeLight(LightType type)
{
    Light l;
    l.type = type;
    l.name = "light";
    l.position = Vec3(1.0, 2.0, 3.0);
    l.direction = Vec3(0.0, -1.0, 0.0);
    return l;
}

/// A scene with one light of each type, all plain: unit attenuation, spot with cutoff 180 and
/// exponent 0, one object with k_s ≠ 0. Every test mutates one thing from here.
Scene baseScene()
{
    Scene s;
    s.lights.push_back(makeLight(LightType::Ambient));
    s.lights.push_back(makeLight(LightType::Point));
    s.lights.push_back(makeLight(LightType::Directional));
    s.lights.push_back(makeLight(LightType::Spot));
    Object o;
    o.name = "ball";
    s.objects.push_back(o);
    Object p;
    p.name = "floor";
    p.geometry.kind = GeometryKind::Plane;
    s.objects.push_back(p);
    return s;
}

constexpr int kSpot = 3;
constexpr int kPoint = 1;

// ---- parsing the #defines back, to check they carry the whole key ----

std::map<std::string, std::string> parseDefines(const std::string &text)
{
    std::map<std::string, std::string> defs;
    std::istringstream in(text);
    std::string line;
    while (std::getline(in, line)) {
        std::istringstream words(line);
        std::string directive, name, value, extra;
        words >> directive >> name >> value;
        EXPECT_EQ(directive, "#define") << line;
        EXPECT_FALSE(name.empty()) << line;
        EXPECT_FALSE(value.empty()) << line;
        EXPECT_FALSE(words >> extra) << "trailing text in: " << line;
        EXPECT_EQ(defs.count(name), 0u) << "defined twice: " << name;
        defs[name] = value;
    }
    return defs;
}

VariantKey keyFromDefines(const std::string &text)
{
    const auto defs = parseDefines(text);
    auto has = [&](const char *n) { return defs.count(n) == 1; };
    auto count = [&](const char *n) {
        EXPECT_TRUE(has(n)) << n << " missing";
        return has(n) ? std::stoi(defs.at(n)) : -1;
    };
    VariantKey k;
    k.lights(core::LightType::Ambient) = count("NUM_AMBIENT_LIGHTS");
    k.lights(core::LightType::Point) = count("NUM_POINT_LIGHTS");
    k.lights(core::LightType::Directional) = count("NUM_DIRECTIONAL_LIGHTS");
    k.lights(core::LightType::Spot) = count("NUM_SPOT_LIGHTS");
    EXPECT_EQ(count("NUM_LIGHTS"), k.totalLights()) << "NUM_LIGHTS is the sum of the per-type counts";
    k.attenuation = has("HAS_ATTENUATION");
    k.spotCone = has("HAS_SPOT_CONE");
    k.spotExponent = has("HAS_SPOT_EXPONENT");
    k.specular = has("HAS_SPECULAR");
    k.steepPower = has("HAS_STEEP_POWER");
    k.shadows = has("HAS_SHADOWS");
    k.softShadows = has("HAS_SOFT_SHADOWS");
    k.extremeGeometry = has("HAS_EXTREME_GEOMETRY");
    k.sideByWinding = has("SIDE_BY_WINDING");
    const int interps = int(has("INTERP_FLAT")) + int(has("INTERP_GOURAUD")) + int(has("INTERP_PHONG"));
    EXPECT_EQ(interps, 1) << "exactly one INTERP_* expected in:\n" << text;
    k.interpolation = has("INTERP_FLAT")      ? Interpolation::Flat
                      : has("INTERP_GOURAUD") ? Interpolation::Gouraud
                                              : Interpolation::Phong;
    k.reflection = has("REFLECT_BLINN_PHONG") ? Reflection::BlinnPhong : Reflection::Phong;
    const int terms = int(has("TERM_AMBIENT")) + int(has("TERM_DIFFUSE")) + int(has("TERM_SPECULAR")) +
                      int(has("TERM_VISIBILITY"));
    EXPECT_LE(terms, 1) << "at most one TERM_* expected in:\n" << text;
    k.termView = has("TERM_AMBIENT")      ? TermView::Ambient
                 : has("TERM_DIFFUSE")    ? TermView::Diffuse
                 : has("TERM_SPECULAR")   ? TermView::Specular
                 : has("TERM_VISIBILITY") ? TermView::Visibility
                                          : TermView::Combined;
    if (has("VISIBILITY_LIGHT")) {
        EXPECT_EQ(k.termView, TermView::Visibility) << "VISIBILITY_LIGHT only in the visibility view";
        k.visibilityLight = std::stoi(defs.at("VISIBILITY_LIGHT"));
    }
    k.encoding = has("ENCODE_SRGB") ? Encoding::Srgb : Encoding::Direct;
    static const std::set<std::string> known = {
        "NUM_LIGHTS",          "NUM_AMBIENT_LIGHTS", "NUM_POINT_LIGHTS", "NUM_DIRECTIONAL_LIGHTS",
        "NUM_SPOT_LIGHTS",     "HAS_ATTENUATION",    "HAS_SPOT_CONE",    "HAS_SPOT_EXPONENT",
        "HAS_SPECULAR",        "HAS_STEEP_POWER",    "HAS_SHADOWS",      "HAS_SOFT_SHADOWS",
        "HAS_EXTREME_GEOMETRY",   "INTERP_FLAT",        "INTERP_GOURAUD",   "INTERP_PHONG",
        "REFLECT_BLINN_PHONG", "TERM_AMBIENT",       "TERM_DIFFUSE",     "TERM_SPECULAR",
        "TERM_VISIBILITY",     "VISIBILITY_LIGHT",   "ENCODE_SRGB",      "SIDE_BY_WINDING"};
    for (const auto &[name, value] : defs)
        EXPECT_EQ(known.count(name), 1u) << "unknown define " << name;
    return k;
}

/// Every combination of the key's fields, with light counts 0 and 2 (and 1 for ambient).
std::vector<VariantKey> allKeys()
{
    std::vector<VariantKey> keys;
    for (int bits = 0; bits < (1 << 13); ++bits)
        for (int interp = 0; interp < 3; ++interp)
            for (int refl = 0; refl < 2; ++refl)
                for (int term = 0; term < 6; ++term)  // 4, 5: the visibility view without and with a light
                    for (int enc = 0; enc < 2; ++enc) {
                        VariantKey k;
                        k.lights(core::LightType::Ambient) = (bits & 1) ? 1 : 0;
                        k.lights(core::LightType::Point) = (bits & 2) ? 2 : 0;
                        k.lights(core::LightType::Directional) = (bits & 4) ? 2 : 0;
                        k.lights(core::LightType::Spot) = (bits & 8) ? 2 : 0;
                        k.attenuation = bits & 16;
                        k.spotCone = bits & 32;
                        k.spotExponent = bits & 64;
                        k.specular = bits & 128;
                        k.steepPower = bits & 256;
                        k.shadows = bits & 512;
                        k.softShadows = bits & 1024;
                        k.extremeGeometry = bits & 2048;
                        k.sideByWinding = bits & 4096;
                        k.interpolation = Interpolation(interp);
                        k.reflection = Reflection(refl);
                        k.termView = TermView(std::min(term, 4));
                        k.visibilityLight = term == 5 ? 1 : -1;
                        k.encoding = Encoding(enc);
                        keys.push_back(k);
                    }
    return keys;
}

// ---- random scenes for the property test ----

double uniform(std::mt19937 &rng, double lo, double hi)
{
    return std::uniform_real_distribution<double>(lo, hi)(rng);
}

bool coin(std::mt19937 &rng)
{
    return std::bernoulli_distribution(0.5)(rng);
}

Vec3 randomVec(std::mt19937 &rng, double lo, double hi)
{
    return Vec3(uniform(rng, lo, hi), uniform(rng, lo, hi), uniform(rng, lo, hi));
}

Vec3 randomNonZeroDirection(std::mt19937 &rng)
{
    Vec3 d = randomVec(rng, -1.0, 1.0);
    if (d == Vec3(0.0))
        d.y = -1.0;
    return d;
}

/// k_s with at least one channel > 0.
Color randomNonZeroColor(std::mt19937 &rng)
{
    Color c = randomVec(rng, 0.0, 1.0);
    c[std::uniform_int_distribution<int>(0, 2)(rng)] = uniform(rng, 0.01, 1.0);
    return c;
}

std::string randomName(std::mt19937 &rng)
{
    std::string s;
    const int n = std::uniform_int_distribution<int>(0, 8)(rng);
    for (int i = 0; i < n; ++i)
        s += char('a' + std::uniform_int_distribution<int>(0, 25)(rng));
    return s;
}

/// A random valid scene that exercises every branch of the key: lights of every type,
/// enabled or not, attenuation unit or not, spots with and without a cone and an exponent,
/// objects with and without k_s.
Scene randomScene(std::mt19937 &rng)
{
    Scene s;
    const int lights = std::uniform_int_distribution<int>(0, 7)(rng);
    for (int i = 0; i < lights; ++i) {
        Light l;
        l.type = LightType(std::uniform_int_distribution<int>(0, 3)(rng));
        l.enabled = std::bernoulli_distribution(0.75)(rng);
        l.name = randomName(rng);
        l.intensity = randomVec(rng, 0.0, 2.0);
        l.position = randomVec(rng, -5.0, 5.0);
        l.direction = randomNonZeroDirection(rng);
        if (coin(rng))
            l.attenuation = Vec3(uniform(rng, 0.1, 2.0), uniform(rng, 0.0, 1.0), uniform(rng, 0.0, 1.0));
        l.cutoffDeg = coin(rng) ? 180.0 : uniform(rng, 0.0, 179.0);
        l.exponent = coin(rng) ? 0.0 : uniform(rng, 0.1, 64.0);
        s.lights.push_back(l);
    }
    const int objects = std::uniform_int_distribution<int>(0, 4)(rng);
    for (int i = 0; i < objects; ++i) {
        Object o;
        o.name = randomName(rng);
        o.material.ks = coin(rng) ? Color(0.0) : randomNonZeroColor(rng);
        s.objects.push_back(o);
    }
    s.shading.interpolation = Interpolation(std::uniform_int_distribution<int>(0, 2)(rng));
    s.shading.reflection = Reflection(std::uniform_int_distribution<int>(0, 1)(rng));
    s.encoding = Encoding(std::uniform_int_distribution<int>(0, 1)(rng));
    return s;
}

/// A copy of `s` with every field the key must ignore given new random values: light
/// position, direction, intensity, name; spot exponent where the spot has no cone; attenuation
/// of lights that do not use it; camera, background, object names, geometry, transforms,
/// k_a, k_d, shininess, and k_s values (keeping whether k_s is zero).
Scene randomiseIrrelevant(const Scene &s, std::mt19937 &rng)
{
    Scene t = s;
    for (Light &l : t.lights) {
        l.name = randomName(rng);
        l.intensity = randomVec(rng, 0.0, 3.0);
        l.position = randomVec(rng, -9.0, 9.0);
        l.direction = randomNonZeroDirection(rng);
        const bool usesAttenuation = l.enabled && (l.type == LightType::Point || l.type == LightType::Spot);
        if (!usesAttenuation)
            l.attenuation = Vec3(uniform(rng, 0.1, 2.0), uniform(rng, 0.0, 1.0), uniform(rng, 0.0, 1.0));
        const bool usesCone = l.enabled && l.type == LightType::Spot;
        if (!usesCone)
            l.cutoffDeg = uniform(rng, 0.0, 180.0);
        if (!usesCone || l.cutoffDeg >= 180.0)
            l.exponent = uniform(rng, 0.0, 64.0);
    }
    t.camera.eye = randomVec(rng, -9.0, 9.0) + Vec3(0.0, 0.0, 20.0);
    t.camera.target = randomVec(rng, -1.0, 1.0);
    t.camera.fovYDeg = uniform(rng, 10.0, 120.0);
    t.background = randomVec(rng, 0.0, 1.0);
    for (Object &o : t.objects) {
        o.name = randomName(rng);
        o.geometry.kind = GeometryKind(std::uniform_int_distribution<int>(0, 2)(rng));
        o.geometry.segments = std::uniform_int_distribution<int>(4, 128)(rng);
        o.transform.translate = randomVec(rng, -5.0, 5.0);
        o.transform.rotateDeg = randomVec(rng, -180.0, 180.0);
        o.transform.scale = randomVec(rng, 0.1, 3.0);
        o.material.name = randomName(rng);
        o.material.ka = randomVec(rng, 0.0, 1.0);
        o.material.kd = randomVec(rng, 0.0, 1.0);
        o.material.shininess = uniform(rng, 0.0, 256.0);
        if (o.material.ks != Color(0.0))
            o.material.ks = randomNonZeroColor(rng);
    }
    return t;
}

/// The laws checked on one random scene (shared by the rapidcheck and the seeded-loop form).
/// Returns "" when they hold, else what failed: no gtest assertion here, so rapidcheck can
/// shrink and rerun without earlier failures sticking.
std::string checkRandomScene(std::uint32_t seed)
{
    std::mt19937 rng(seed);
    const Scene s = randomScene(rng);
    const Scene t = randomiseIrrelevant(s, rng);
    const std::string where = "seed " + std::to_string(seed) + ": ";
    for (int term = 0; term < 5; ++term) {
        const VariantKey k = variantKeyFor(s, TermView(term));
        const VariantKey kt = variantKeyFor(t, TermView(term));
        if (!(k == kt))
            return where + "key " + k.name() + " became " + kt.name() + " after value-only edits";
        if (!(keyFromDefines(glslDefines(k)) == k))
            return where + "#defines of " + k.name() + " do not parse back to it";
        // The uber shader covers every scene: as many lights of each type, every flag on.
        const int most = std::max({k.lights(core::LightType::Ambient), k.lights(core::LightType::Point),
                                   k.lights(core::LightType::Directional), k.lights(core::LightType::Spot)});
        const VariantKey u = uberKey(most, k);
        const bool covers =
            u.lights(core::LightType::Ambient) >= k.lights(core::LightType::Ambient) &&
            u.lights(core::LightType::Point) >= k.lights(core::LightType::Point) &&
            u.lights(core::LightType::Directional) >= k.lights(core::LightType::Directional) &&
            u.lights(core::LightType::Spot) >= k.lights(core::LightType::Spot) && u.attenuation &&
            u.spotCone && u.spotExponent && u.specular && u.extremeGeometry && u.termView == k.termView &&
            u.interpolation == k.interpolation && u.reflection == k.reflection && u.encoding == k.encoding;
        if (!covers)
            return where + "uber key " + u.name() + " does not cover " + k.name();
    }
    return "";
}

VariantKey keyOf(const Scene &s, TermView t = TermView::Combined)
{
    return variantKeyFor(s, t);
}

}  // namespace

// ---- what the key holds ----

TEST(VariantKey, baseSceneCountsOneLightOfEachTypeAndNoOptionalFeatureButSpecular)
{
    const VariantKey k = keyOf(baseScene());
    EXPECT_EQ(k.lights(core::LightType::Ambient), 1);
    EXPECT_EQ(k.lights(core::LightType::Point), 1);
    EXPECT_EQ(k.lights(core::LightType::Directional), 1);
    EXPECT_EQ(k.lights(core::LightType::Spot), 1);
    EXPECT_FALSE(k.attenuation);
    EXPECT_FALSE(k.spotCone);
    EXPECT_FALSE(k.spotExponent);
    EXPECT_TRUE(k.specular);
    EXPECT_EQ(k.name(), "A1P1D1S1-spec-phong-phong-combined-direct");
}

TEST(VariantKey, emptySceneHasNoLightsAndNoSpecular)
{
    const VariantKey k = keyOf(Scene {});
    EXPECT_EQ(k, VariantKey {});
    EXPECT_EQ(k.name(), "A0P0D0S0-phong-phong-combined-direct");
}

TEST(VariantKey, countsEnabledLightsPerType)
{
    Scene s;
    for (int i = 0; i < 3; ++i)
        s.lights.push_back(makeLight(LightType::Point));
    s.lights.push_back(makeLight(LightType::Spot));
    s.lights.push_back(makeLight(LightType::Spot));
    s.lights.back().enabled = false;
    const VariantKey k = keyOf(s);
    EXPECT_EQ(k.lights(core::LightType::Point), 3);
    EXPECT_EQ(k.lights(core::LightType::Spot), 1);
    EXPECT_EQ(k.lights(core::LightType::Ambient), 0);
    EXPECT_EQ(k.lights(core::LightType::Directional), 0);
}

TEST(VariantKey, defaultSceneKeyMatchesItsLights)
{
    const Scene s = ballScene();
    const VariantKey k = keyOf(s);
    int counts[4] = {0, 0, 0, 0};
    for (const Light &l : s.lights)
        counts[int(l.type)] += l.enabled ? 1 : 0;
    EXPECT_EQ(k.lights(core::LightType::Ambient), counts[0]);
    EXPECT_EQ(k.lights(core::LightType::Point), counts[1]);
    EXPECT_EQ(k.lights(core::LightType::Directional), counts[2]);
    EXPECT_EQ(k.lights(core::LightType::Spot), counts[3]);
}

TEST(VariantKeyExtremeGeometry, defaultSceneNormalisesLVAndNWithThePlainForms)
{
    const VariantKey k = keyOf(defaultScene());
    EXPECT_FALSE(k.extremeGeometry);
    EXPECT_EQ(k.name().find("-extreme"), std::string::npos) << k.name();
    EXPECT_EQ(glslDefines(k).find("HAS_EXTREME_GEOMETRY"), std::string::npos);
    EXPECT_FALSE(keyOf(baseScene()).extremeGeometry);
}

TEST(VariantKeyExtremeGeometry, aLightAt1e20NeedsTheScaledNormalisation)
{
    // |toLight|² = 1e40 overflows float: only safeNormalize keeps it a directional light.
    Scene s = ballScene();
    Light far = makeLight(LightType::Point);
    far.position = 1e20 * glm::normalize(Vec3(0.3, 1.0, 0.2));
    s.lights.push_back(far);
    const VariantKey k = keyOf(s);
    EXPECT_TRUE(k.extremeGeometry);
    EXPECT_NE(k.name().find("-extreme-"), std::string::npos) << k.name();
    EXPECT_NE(glslDefines(k).find("#define HAS_EXTREME_GEOMETRY 1\n"), std::string::npos);
    s.lights.back().enabled = false;  // a disabled light needs no code
    EXPECT_FALSE(keyOf(s).extremeGeometry);
    s.lights.back().enabled = true;
    s.lights.back().type = LightType::Spot;
    EXPECT_TRUE(keyOf(s).extremeGeometry);
    s.lights.back().type = LightType::Directional;  // no position: l = −s is unit already
    EXPECT_FALSE(keyOf(s).extremeGeometry);
}

TEST(VariantKeyExtremeGeometry, theBoundsAre1e18AndATinyNonzeroCoordinate)
{
    Scene s = ballScene();
    Light p = makeLight(LightType::Point);
    p.position = {1e18, 0.0, -1e18};  // |toLight|² ≤ 3·(2e18)² < 3.4e38: plain normalize
    s.lights.push_back(p);
    EXPECT_FALSE(keyOf(s).extremeGeometry);
    s.lights.back().position.x = std::nextafter(1e18, 2e18);
    EXPECT_TRUE(keyOf(s).extremeGeometry);
    s.lights.back().position = {0.1, 1e-30, 0.2};  // 1e-30 above a floor: |toLight|² underflows
    EXPECT_TRUE(keyOf(s).extremeGeometry);
    s.lights.back().position = {0.1, 1e-12, 0.2};  // ulp(1e-12 in float) > √FLT_MIN
    EXPECT_FALSE(keyOf(s).extremeGeometry);
    s.lights.back().position = {0.1, std::nan(""), 0.2};
    EXPECT_TRUE(keyOf(s).extremeGeometry);
    s.lights.back().position = {0.0, 3.0, 0.0};
    EXPECT_FALSE(keyOf(s).extremeGeometry);
    // An object reaching beyond 1e18 makes a light at an ordinary place far from it.
    ASSERT_FALSE(s.objects.empty());
    s.objects[0].transform.translate.x = 1e20;
    EXPECT_TRUE(keyOf(s).extremeGeometry);
    s.objects[0].transform.translate.x = 0.0;
    s.objects[0].transform.scale = Vec3(1e18);
    EXPECT_TRUE(keyOf(s).extremeGeometry);
}

TEST(VariantKeyExtremeGeometry, theEyeTakesTheBoundsOfALightBecauseVIsEyeMinusP)
{
    Scene s = ballScene();
    s.lights.erase(std::remove_if(s.lights.begin(), s.lights.end(),
                                  [](const Light &l) { return usesField(l.type, kFieldPosition); }),
                   s.lights.end());
    s.lights.push_back(makeLight(LightType::Directional));  // no toLight at all: only v is left
    EXPECT_FALSE(keyOf(s).extremeGeometry);
    s.camera.eye = {0.0, 2.0, 1e18};  // |v|² ≤ 3·(2e18)²: plain
    EXPECT_FALSE(keyOf(s).extremeGeometry);
    s.camera.eye.z = 1e19;
    EXPECT_TRUE(keyOf(s).extremeGeometry);
    s.camera.eye = {0.0, 1e-30, 5.0};  // a nonzero coordinate below 1e-12
    EXPECT_TRUE(keyOf(s).extremeGeometry);
    s.camera.eye = {0.0, 1e-12, 5.0};
    EXPECT_FALSE(keyOf(s).extremeGeometry);
    s.camera.eye = {0.0, std::numeric_limits<double>::infinity(), 5.0};
    EXPECT_TRUE(keyOf(s).extremeGeometry);
    s.camera.eye = {0.0, 2.0, 5.0};
    ASSERT_FALSE(s.objects.empty());
    s.objects[0].transform.translate.x = 1e20;  // far from the eye, with no positional light
    EXPECT_TRUE(keyOf(s).extremeGeometry);
}

TEST(VariantKeyExtremeGeometry, anObjectsScaleIsNonzeroFiniteAndSpansAtMost1e15ForPlainNormals)
{
    // The normal matrix, scaled to a largest entry of 1, keeps a unit normal at least
    // min|s| / max|s| long: ≥ 1e-15 keeps its square above FLT_MIN.
    Scene s = ballScene();
    ASSERT_FALSE(s.objects.empty());
    Transform &t = s.objects[0].transform;
    t.scale = {1.0, 1.0, 1e-15};
    EXPECT_FALSE(keyOf(s).extremeGeometry);
    t.scale.z = 1e-16;
    EXPECT_TRUE(keyOf(s).extremeGeometry);
    t.scale.z = -1e-15;  // a mirror is no extreme
    EXPECT_FALSE(keyOf(s).extremeGeometry);
    t.scale.z = 0.0;
    EXPECT_TRUE(keyOf(s).extremeGeometry);
    t.scale.z = std::nan("");
    EXPECT_TRUE(keyOf(s).extremeGeometry);
    t.scale = Vec3(1e-12);  // small, but not within √FLT_MIN of the eye
    EXPECT_FALSE(keyOf(s).extremeGeometry);
    t.scale = Vec3(1e-13);
    EXPECT_TRUE(keyOf(s).extremeGeometry);
    t.scale = Vec3(1.0);
    t.translate = {1e-13, 0.0, 0.0};
    EXPECT_TRUE(keyOf(s).extremeGeometry);
    t.translate = {1e-12, 0.0, -1e-12};
    EXPECT_FALSE(keyOf(s).extremeGeometry);
}

TEST(VariantKeyExtremeGeometry, aFileMeshWithFarVerticesCountsOnceItsMeshIsKnown)
{
    Scene s;
    s.lights.push_back(makeLight(LightType::Point));
    Object o;
    o.geometry.kind = GeometryKind::File;
    s.objects.push_back(o);
    Mesh m;
    m.positions = {glm::vec3(0.0f), glm::vec3(1e19f, 0.0f, 0.0f), glm::vec3(0.0f, 1.0f, 0.0f)};
    m.indices = {0, 1, 2};
    const MeshList meshes = shareMeshes({m});
    EXPECT_FALSE(variantKeyFor(s, TermView::Combined).extremeGeometry);
    EXPECT_TRUE(variantKeyFor(s, TermView::Combined, &meshes).extremeGeometry);
}

// ---- relevant properties change the key ----

TEST(VariantKeyChanges, whenALightIsDisabled)
{
    Scene s = baseScene();
    const VariantKey before = keyOf(s);
    s.lights[kPoint].enabled = false;
    const VariantKey after = keyOf(s);
    EXPECT_NE(before, after);
    EXPECT_EQ(after.lights(core::LightType::Point), 0);
    s.lights[kPoint].enabled = true;
    EXPECT_EQ(keyOf(s), before) << "re-enabling restores the key";
}

TEST(VariantKeyChanges, whenALightIsEnabled)
{
    Scene s = baseScene();
    s.lights[kSpot].enabled = false;
    const VariantKey before = keyOf(s);
    s.lights[kSpot].enabled = true;
    EXPECT_NE(keyOf(s), before);
    EXPECT_EQ(keyOf(s).lights(core::LightType::Spot), 1);
}

TEST(VariantKeyChanges, whenALightChangesType)
{
    Scene s = baseScene();
    const VariantKey before = keyOf(s);
    s.lights[kPoint].type = LightType::Directional;
    const VariantKey after = keyOf(s);
    EXPECT_NE(before, after);
    EXPECT_EQ(after.lights(core::LightType::Point), 0);
    EXPECT_EQ(after.lights(core::LightType::Directional), 2);
}

TEST(VariantKeyChanges, whenPointAttenuationLeavesUnit)
{
    Scene s = baseScene();
    const VariantKey before = keyOf(s);
    s.lights[kPoint].attenuation = Vec3(1.0, 0.1, 0.0);
    EXPECT_NE(keyOf(s), before);
    EXPECT_TRUE(keyOf(s).attenuation);
}

TEST(VariantKeyChanges, whenSpotAttenuationLeavesUnit)
{
    Scene s = baseScene();
    const VariantKey before = keyOf(s);
    s.lights[kSpot].attenuation = Vec3(1.0, 0.1, 0.0);
    EXPECT_NE(keyOf(s), before);
    EXPECT_TRUE(keyOf(s).attenuation);
}

TEST(VariantKeyChanges, whenSpotCutoffDropsBelow180)
{
    Scene s = baseScene();
    const VariantKey before = keyOf(s);
    s.lights[kSpot].cutoffDeg = 30.0;
    EXPECT_NE(keyOf(s), before);
    EXPECT_TRUE(keyOf(s).spotCone);
    EXPECT_FALSE(keyOf(s).spotExponent) << "exponent is still 0";
}

TEST(VariantKeyChanges, whenSpotConeExponentLeavesZero)
{
    Scene s = baseScene();
    s.lights[kSpot].cutoffDeg = 30.0;
    const VariantKey before = keyOf(s);
    s.lights[kSpot].exponent = 8.0;
    EXPECT_NE(keyOf(s), before);
    EXPECT_TRUE(keyOf(s).spotExponent);
}

TEST(VariantKeyChanges, whenKsBecomesZeroOnAllObjects)
{
    Scene s = baseScene();
    const VariantKey before = keyOf(s);
    s.objects[0].material.ks = Color(0.0);
    EXPECT_EQ(keyOf(s), before) << "one object still has k_s != 0";
    s.objects[1].material.ks = Color(0.0);
    EXPECT_NE(keyOf(s), before);
    EXPECT_FALSE(keyOf(s).specular);
}

TEST(VariantKeyChanges, whenAShininessReachesTheSteepPower)
{
    // α ≥ 1000 needs the accurate log(1 − c) in cos^α; below, log2(1 − c) suffices.
    Scene s = baseScene();
    s.objects[0].material.shininess = 999.0;
    const VariantKey before = keyOf(s);
    EXPECT_FALSE(before.steepPower);
    s.objects[0].material.shininess = core::kSteepPower;
    EXPECT_NE(keyOf(s), before);
    EXPECT_TRUE(keyOf(s).steepPower);
    s.objects[0].material.shininess = 1e6;
    EXPECT_TRUE(keyOf(s).steepPower);
}

TEST(VariantKeyChanges, whenASpotConeExponentReachesTheSteepPower)
{
    Scene s = baseScene();
    s.lights[kSpot].cutoffDeg = 20.0;
    s.lights[kSpot].exponent = 500.0;
    const VariantKey before = keyOf(s);
    EXPECT_FALSE(before.steepPower);
    s.lights[kSpot].exponent = 5000.0;
    EXPECT_NE(keyOf(s), before);
    EXPECT_TRUE(keyOf(s).steepPower);
}

TEST(VariantKeyIgnores, steepPowersThePictureDoesNotUse)
{
    // A steep α on an object without k_s, a steep exponent on a spot without a cone, and a
    // steep α under a term view that hides the specular term draw no power at all.
    Scene s = baseScene();
    s.objects[1].material.ks = Color(0.0);
    s.objects[1].material.shininess = 1e5;
    s.lights[kSpot].exponent = 1e5;  // cutoff 180: a point light
    EXPECT_FALSE(keyOf(s).steepPower);
    s.objects[0].material.shininess = 1e5;
    EXPECT_TRUE(variantKeyFor(s, TermView::Combined).steepPower);
    EXPECT_TRUE(variantKeyFor(s, TermView::Specular).steepPower);
    EXPECT_FALSE(variantKeyFor(s, TermView::Diffuse).steepPower);
    EXPECT_FALSE(variantKeyFor(s, TermView::Ambient).steepPower);
}

TEST(VariantKeyChanges, whenInterpolationChanges)
{
    Scene s = baseScene();
    std::set<std::string> names;
    for (Interpolation i : {Interpolation::Flat, Interpolation::Gouraud, Interpolation::Phong}) {
        s.shading.interpolation = i;
        EXPECT_EQ(keyOf(s).interpolation, i);
        names.insert(keyOf(s).name());
    }
    EXPECT_EQ(names.size(), 3u);
}

TEST(VariantKeyChanges, whenReflectionChanges)
{
    Scene s = baseScene();
    const VariantKey before = keyOf(s);
    s.shading.reflection = Reflection::BlinnPhong;
    EXPECT_NE(keyOf(s), before);
    EXPECT_EQ(keyOf(s).reflection, Reflection::BlinnPhong);
}

TEST(VariantKeyChanges, whenTermViewChanges)
{
    const Scene s = baseScene();
    std::set<std::string> names;
    for (TermView t : {TermView::Combined, TermView::Ambient, TermView::Diffuse, TermView::Specular,
                       TermView::Visibility}) {
        EXPECT_EQ(keyOf(s, t).termView, t);
        names.insert(keyOf(s, t).name());
    }
    EXPECT_EQ(names.size(), 5u);
}

TEST(VariantKeyChanges, whenEncodingChanges)
{
    Scene s = baseScene();
    const VariantKey before = keyOf(s);
    s.encoding = Encoding::Srgb;
    EXPECT_NE(keyOf(s), before);
    EXPECT_EQ(keyOf(s).encoding, Encoding::Srgb);
}

// ---- features that have no effect are not in the key ----

TEST(VariantKeyIgnores, exponentOfASpotWithoutCone)
{
    Scene s = baseScene();
    const VariantKey before = keyOf(s);
    s.lights[kSpot].exponent = 8.0;  // cutoff 180: f_spot = 1 whatever the exponent
    EXPECT_EQ(keyOf(s), before);
    EXPECT_FALSE(keyOf(s).spotExponent);
}

TEST(VariantKeyIgnores, featuresOfDisabledLights)
{
    Scene s = baseScene();
    s.lights[kPoint].enabled = false;
    s.lights[kSpot].enabled = false;
    const VariantKey before = keyOf(s);
    s.lights[kPoint].attenuation = Vec3(1.0, 0.1, 0.0);
    s.lights[kSpot].attenuation = Vec3(1.0, 0.0, 0.5);
    s.lights[kSpot].cutoffDeg = 30.0;
    s.lights[kSpot].exponent = 8.0;
    EXPECT_EQ(keyOf(s), before);
}

TEST(VariantKeyIgnores, attenuationOfDirectionalAndAmbientLights)
{
    Scene s = baseScene();
    const VariantKey before = keyOf(s);
    s.lights[0].attenuation = Vec3(1.0, 0.1, 0.0);
    s.lights[2].attenuation = Vec3(1.0, 0.1, 0.0);
    EXPECT_EQ(keyOf(s), before);
}

TEST(VariantKeyIgnores, specularUnderAmbientAndDiffuseTermViews)
{
    const Scene s = baseScene();
    EXPECT_FALSE(keyOf(s, TermView::Ambient).specular);
    EXPECT_FALSE(keyOf(s, TermView::Diffuse).specular);
    EXPECT_TRUE(keyOf(s, TermView::Specular).specular);
    EXPECT_TRUE(keyOf(s, TermView::Combined).specular);
}

TEST(VariantKeyIgnores, everyValueOnlyProperty)
{
    const Scene base = baseScene();
    const VariantKey k = keyOf(base);
    const std::vector<std::pair<const char *, std::function<void(Scene &)>>> edits = {
        {"light position", [](Scene &s) { s.lights[kPoint].position = Vec3(-4.0, 7.0, 1.0); }},
        {"spot position", [](Scene &s) { s.lights[kSpot].position = Vec3(0.0, 9.0, 0.0); }},
        {"light intensity", [](Scene &s) { s.lights[kPoint].intensity = Color(0.3, 0.7, 2.0); }},
        {"ambient intensity", [](Scene &s) { s.lights[0].intensity = Color(0.0); }},
        {"light direction", [](Scene &s) { s.lights[2].direction = Vec3(1.0, -1.0, -1.0); }},
        {"spot direction", [](Scene &s) { s.lights[kSpot].direction = Vec3(0.0, 0.0, -1.0); }},
        {"light name", [](Scene &s) { s.lights[kPoint].name = "key light"; }},
        {"ka", [](Scene &s) { s.objects[0].material.ka = Color(0.9, 0.0, 0.2); }},
        {"kd", [](Scene &s) { s.objects[0].material.kd = Color(0.0); }},
        {"ks value", [](Scene &s) { s.objects[0].material.ks = Color(0.0, 0.01, 0.0); }},
        {"material alpha", [](Scene &s) { s.objects[0].material.shininess = 128.0; }},
        {"material alpha 0", [](Scene &s) { s.objects[1].material.shininess = 0.0; }},
        {"material name", [](Scene &s) { s.objects[0].material.name = "gold"; }},
        {"material ref", [](Scene &s) { s.objects[0].materialRef = "gold"; }},
        {"camera eye", [](Scene &s) { s.camera.eye = Vec3(3.0, 1.0, 5.0); }},
        {"camera fov", [](Scene &s) { s.camera.fovYDeg = 90.0; }},
        {"camera up", [](Scene &s) { s.camera.up = Vec3(1.0, 0.0, 0.0); }},
        {"background", [](Scene &s) { s.background = Color(1.0, 0.0, 0.0); }},
        {"object translate", [](Scene &s) { s.objects[0].transform.translate = Vec3(1.0, 2.0, 3.0); }},
        {"object rotate", [](Scene &s) { s.objects[0].transform.rotateDeg = Vec3(0.0, 45.0, 0.0); }},
        {"object scale", [](Scene &s) { s.objects[0].transform.scale = Vec3(2.0); }},
        {"object name", [](Scene &s) { s.objects[0].name = "other"; }},
        {"geometry", [](Scene &s) { s.objects[0].geometry.kind = GeometryKind::Cube; }},
        {"segments", [](Scene &s) { s.objects[0].geometry.segments = 8; }},
        {"light order", [](Scene &s) { std::swap(s.lights[0], s.lights[3]); }},
    };
    for (const auto &[what, edit] : edits) {
        Scene s = base;
        edit(s);
        ASSERT_NE(s, base) << what << " edit did nothing: the test is wrong";
        EXPECT_EQ(keyOf(s), k) << what;
    }
}

TEST(VariantKeyIgnores, attenuationValueOnceNonUnit)
{
    Scene s = baseScene();
    s.lights[kPoint].attenuation = Vec3(1.0, 0.1, 0.0);
    const VariantKey before = keyOf(s);
    s.lights[kPoint].attenuation = Vec3(0.5, 0.0, 0.2);
    EXPECT_EQ(keyOf(s), before);
}

TEST(VariantKeyIgnores, cutoffAndExponentValuesOnceOn)
{
    Scene s = baseScene();
    s.lights[kSpot].cutoffDeg = 30.0;
    s.lights[kSpot].exponent = 8.0;
    const VariantKey before = keyOf(s);
    s.lights[kSpot].cutoffDeg = 0.0;
    s.lights[kSpot].exponent = 100.0;
    EXPECT_EQ(keyOf(s), before);
}

// ---- shadows (CONTRACT §4): the shadow code only when a caster can reach a receiver ----

namespace {

/// A unit sphere resting on a 4 × 4 floor under one point light straight above.
Scene sphereOnFloor()
{
    Scene s;
    Light l = makeLight(LightType::Point);
    l.position = Vec3(0.0, 5.0, 0.0);
    l.shadows = true;
    s.lights.push_back(l);
    Object ball;
    ball.name = "ball";
    ball.transform.translate = Vec3(0.0, 1.0, 0.0);
    s.objects.push_back(ball);
    Object floor;
    floor.name = "floor";
    floor.geometry.kind = GeometryKind::Plane;
    floor.transform.scale = Vec3(2.0, 1.0, 2.0);
    s.objects.push_back(floor);
    return s;
}

}  // namespace

TEST(VariantKeyShadows, aSphereOverAFloorUnderAShadowedLightNeedsHardShadowCode)
{
    const VariantKey k = keyOf(sphereOnFloor());
    EXPECT_TRUE(k.shadows);
    EXPECT_FALSE(k.softShadows);
    EXPECT_NE(k.name().find("-shadow"), std::string::npos);
    EXPECT_NE(glslDefines(k).find("#define HAS_SHADOWS 1\n"), std::string::npos);
}

TEST(VariantKeyShadows, aFiniteLightAddsTheSoftShadowCode)
{
    Scene s = sphereOnFloor();
    s.lights[0].radius = 0.3;
    EXPECT_TRUE(keyOf(s).softShadows);
    Light sun = makeLight(LightType::Directional);
    sun.shadows = true;
    sun.angularDiameterDeg = 0.53;
    s.lights = {sun};
    EXPECT_TRUE(keyOf(s).shadows);
    EXPECT_TRUE(keyOf(s).softShadows);
}

TEST(VariantKeyShadows, noShadowCodeWhenNothingCanShadow)
{
    const Scene base = sphereOnFloor();
    const std::vector<std::pair<const char *, std::function<void(Scene &)>>> edits = {
        {"shadows off", [](Scene &s) { s.lights[0].shadows = false; }},
        {"light disabled", [](Scene &s) { s.lights[0].enabled = false; }},
        {"no object casts",
         [](Scene &s) {
             for (Object &o : s.objects)
                 o.castsShadows = false;
         }},
        // A convex object under a hard light hides only what n·l > 0 already leaves dark.
        {"a lone sphere", [](Scene &s) { s.objects.pop_back(); }},
        // The ball far to the side: no segment from the floor to the light comes near it, and
        // the floor lies below every segment from the ball to the light.
        {"ball far aside", [](Scene &s) { s.objects[0].transform.translate = Vec3(20.0, 1.0, 0.0); }},
        {"ambient light", [](Scene &s) { s.lights[0].type = LightType::Ambient; }},
    };
    for (const auto &[what, edit] : edits) {
        Scene s = base;
        edit(s);
        EXPECT_FALSE(keyOf(s).shadows) << what;
        EXPECT_EQ(glslDefines(keyOf(s)).find("SHADOWS"), std::string::npos) << what;
    }
    EXPECT_FALSE(keyOf(base, TermView::Ambient).shadows) << "V never scales the ambient term";
    EXPECT_TRUE(keyOf(base, TermView::Diffuse).shadows);
}

TEST(VariantKeyShadows, aLoneConvexObjectUnderAFiniteLightShadowsItsOwnTerminator)
{
    Scene s = sphereOnFloor();
    s.objects.pop_back();
    s.lights[0].radius = 0.5;
    EXPECT_TRUE(keyOf(s).shadows);
}

TEST(VariantKeyShadows, aLoneMeshCanShadowItselfOnceItsMeshIsKnown)
{
    Scene s = sphereOnFloor();
    s.objects.pop_back();
    s.objects[0].geometry.kind = GeometryKind::File;
    s.objects[0].geometry.file = "cup.obj";
    EXPECT_FALSE(keyOf(s).shadows) << "a File object without a mesh is not drawn";
    const MeshList meshes = core::shareMeshes({core::makeBuiltin(Geometry {})});
    EXPECT_TRUE(variantKeyFor(s, TermView::Combined, &meshes).shadows);
}

TEST(ShadowCasters, aCasterBetweenLightAndReceiverCountsOneBesideTheSegmentDoesNot)
{
    Light l = makeLight(LightType::Point);
    l.position = Vec3(0.0, 10.0, 0.0);
    const BoundingSphere receiver {Vec3(0.0), 1.0};
    EXPECT_TRUE(canShadow(l, {Vec3(0.0, 5.0, 0.0), 0.1}, receiver));
    EXPECT_TRUE(canShadow(l, {Vec3(1.05, 5.0, 0.0), 0.1}, receiver)) << "within the receiver's radius";
    EXPECT_FALSE(canShadow(l, {Vec3(1.2, 5.0, 0.0), 0.1}, receiver));
    EXPECT_FALSE(canShadow(l, {Vec3(0.0, 11.5, 0.0), 0.1}, receiver)) << "beyond the light";
    l.radius = 2.0;
    EXPECT_TRUE(canShadow(l, {Vec3(2.0, 9.0, 0.0), 0.1}, receiver)) << "the light's sphere widens the hull";
    Light sun = makeLight(LightType::Directional);
    sun.direction = Vec3(0.0, -1.0, 0.0);
    EXPECT_TRUE(canShadow(sun, {Vec3(0.0, 100.0, 0.0), 0.1}, receiver));
    EXPECT_FALSE(canShadow(sun, {Vec3(0.0, -5.0, 0.0), 0.1}, receiver)) << "below, along the light";
    EXPECT_FALSE(canShadow(sun, {Vec3(5.0, 100.0, 0.0), 0.1}, receiver));
    sun.angularDiameterDeg = 10.0;  // the cone widens by tan(5°) per unit: 8.7 at 100
    EXPECT_TRUE(canShadow(sun, {Vec3(5.0, 100.0, 0.0), 0.1}, receiver));
}

// ---- the random-scene property ----

#ifdef PHONG_HAVE_RAPIDCHECK
RC_GTEST_PROP(VariantKeyProperty, keyIgnoresRandomisedValueOnlyFields, ())
{
    const auto seed = *rc::gen::arbitrary<std::uint32_t>();
    const std::string failure = checkRandomScene(seed);
    RC_LOG() << failure;
    RC_ASSERT(failure.empty());
}
#endif

TEST(VariantKeyProperty, keyIgnoresRandomisedValueOnlyFieldsSeededLoop)
{
    for (std::uint32_t seed = 1; seed <= 500; ++seed)
        ASSERT_EQ(checkRandomScene(seed), "");
}

TEST(VariantKeyProperty, randomScenesReachEveryFlag)
{
    // Guards the property test itself: its scenes must exercise both values of every flag.
    std::set<int> seen;
    for (std::uint32_t seed = 1; seed <= 500; ++seed) {
        std::mt19937 rng(seed);
        const VariantKey k = variantKeyFor(randomScene(rng));
        const bool flags[4] = {k.attenuation, k.spotCone, k.spotExponent, k.specular};
        for (int f = 0; f < 4; ++f)
            seen.insert(2 * f + int(flags[f]));
    }
    EXPECT_EQ(seen.size(), 8u);
}

// ---- names ----

TEST(VariantKeyName, everyFlagAndChoiceAppearsInOrder)
{
    VariantKey k;
    k.lights(core::LightType::Ambient) = 1;
    k.lights(core::LightType::Point) = 2;
    k.lights(core::LightType::Directional) = 0;
    k.lights(core::LightType::Spot) = 3;
    k.attenuation = true;
    k.spotCone = true;
    k.spotExponent = true;
    k.specular = true;
    k.steepPower = true;
    k.interpolation = Interpolation::Gouraud;
    k.reflection = Reflection::BlinnPhong;
    k.termView = TermView::Diffuse;
    k.encoding = Encoding::Srgb;
    EXPECT_EQ(k.name(), "A1P2D0S3-att-cone-spotexp-spec-steep-gouraud-blinn-diffuse-srgb");
    k.extremeGeometry = true;
    EXPECT_EQ(k.name(), "A1P2D0S3-att-cone-spotexp-spec-steep-extreme-gouraud-blinn-diffuse-srgb");
    k.sideByWinding = true;
    EXPECT_EQ(k.name(), "A1P2D0S3-att-cone-spotexp-spec-steep-extreme-winding-gouraud-blinn-diffuse-srgb");
    EXPECT_NE(glslDefines(k).find("#define SIDE_BY_WINDING 1\n"), std::string::npos);
}

TEST(VariantKey, sideByWindingIsTheRenderersToSetNeverTheScenes)
{
    // The flag belongs to an object's mesh as the renderer draws it (core::normalSide and the
    // front face it sets), so the scene's key never has it.
    EXPECT_FALSE(keyOf(defaultScene()).sideByWinding);
    EXPECT_FALSE(uberKey(4).sideByWinding);
}

TEST(VariantKeyName, distinctKeysHaveDistinctNames)
{
    std::set<std::string> names;
    const auto keys = allKeys();
    for (const VariantKey &k : keys) {
        EXPECT_EQ(k.name().find(' '), std::string::npos);
        names.insert(k.name());
    }
    EXPECT_EQ(names.size(), keys.size());
}

// ---- #defines ----

TEST(VariantKeyDefines, exactTextForAKnownKey)
{
    VariantKey k;
    k.lights(core::LightType::Ambient) = 1;
    k.lights(core::LightType::Point) = 2;
    k.lights(core::LightType::Directional) = 0;
    k.lights(core::LightType::Spot) = 1;
    k.attenuation = true;
    k.spotCone = true;
    k.spotExponent = false;
    k.specular = true;
    k.interpolation = Interpolation::Phong;
    k.reflection = Reflection::BlinnPhong;
    k.termView = TermView::Specular;
    k.encoding = Encoding::Srgb;
    EXPECT_EQ(glslDefines(k), "#define NUM_LIGHTS 4\n"
                              "#define NUM_AMBIENT_LIGHTS 1\n"
                              "#define NUM_POINT_LIGHTS 2\n"
                              "#define NUM_DIRECTIONAL_LIGHTS 0\n"
                              "#define NUM_SPOT_LIGHTS 1\n"
                              "#define HAS_ATTENUATION 1\n"
                              "#define HAS_SPOT_CONE 1\n"
                              "#define HAS_SPECULAR 1\n"
                              "#define INTERP_PHONG 1\n"
                              "#define REFLECT_BLINN_PHONG 1\n"
                              "#define TERM_SPECULAR 1\n"
                              "#define ENCODE_SRGB 1\n");
}

TEST(VariantKeyDefines, defaultKeyDefinesOnlyCountsAndInterpolation)
{
    EXPECT_EQ(glslDefines(VariantKey {}), "#define NUM_LIGHTS 0\n"
                                          "#define NUM_AMBIENT_LIGHTS 0\n"
                                          "#define NUM_POINT_LIGHTS 0\n"
                                          "#define NUM_DIRECTIONAL_LIGHTS 0\n"
                                          "#define NUM_SPOT_LIGHTS 0\n"
                                          "#define INTERP_PHONG 1\n");
}

TEST(VariantKeyDefines, everyCountIsPresentEvenWhenZero)
{
    for (const VariantKey &k : allKeys()) {
        const auto defs = parseDefines(glslDefines(k));
        for (const char *n :
             {"NUM_AMBIENT_LIGHTS", "NUM_POINT_LIGHTS", "NUM_DIRECTIONAL_LIGHTS", "NUM_SPOT_LIGHTS"})
            ASSERT_EQ(defs.count(n), 1u) << n << " missing for " << k.name();
    }
}

TEST(VariantKeyDefines, parseBackToTheSameKey)
{
    for (const VariantKey &k : allKeys())
        ASSERT_EQ(keyFromDefines(glslDefines(k)), k) << k.name();
}

TEST(VariantKeyDefines, combinedTermViewDefinesNoTerm)
{
    VariantKey k;
    k.termView = TermView::Combined;
    EXPECT_EQ(glslDefines(k).find("TERM_"), std::string::npos);
    k.termView = TermView::Ambient;
    EXPECT_NE(glslDefines(k).find("#define TERM_AMBIENT 1\n"), std::string::npos);
}

// ---- uber key ----

TEST(VariantKeyUber, setsEveryFeatureAndCountKeepingChoices)
{
    VariantKey base;
    base.interpolation = Interpolation::Gouraud;
    base.reflection = Reflection::BlinnPhong;
    base.termView = TermView::Ambient;
    base.encoding = Encoding::Srgb;
    const VariantKey u = uberKey(4, base);
    EXPECT_EQ(u.lights(core::LightType::Ambient), 4);
    EXPECT_EQ(u.lights(core::LightType::Point), 4);
    EXPECT_EQ(u.lights(core::LightType::Directional), 4);
    EXPECT_EQ(u.lights(core::LightType::Spot), 4);
    EXPECT_TRUE(u.attenuation);
    EXPECT_TRUE(u.spotCone);
    EXPECT_TRUE(u.spotExponent);
    EXPECT_TRUE(u.specular);
    EXPECT_TRUE(u.steepPower);
    EXPECT_TRUE(u.extremeGeometry);  // the uber program serves any scene, a light at 1e20 included
    EXPECT_EQ(u.interpolation, Interpolation::Gouraud);
    EXPECT_EQ(u.reflection, Reflection::BlinnPhong);
    EXPECT_EQ(u.termView, TermView::Ambient);
    EXPECT_EQ(u.encoding, Encoding::Srgb);
    EXPECT_EQ(u.name(), "A4P4D4S4-att-cone-spotexp-spec-steep-extreme-gouraud-blinn-ambient-srgb");
}

TEST(VariantKeyUber, oneArgumentFormUsesDefaultChoices)
{
    const VariantKey u = uberKey(2);
    EXPECT_EQ(u, uberKey(2, VariantKey {}));
    EXPECT_EQ(u.name(), "A2P2D2S2-att-cone-spotexp-spec-steep-extreme-phong-phong-combined-direct");
}

TEST(VariantKeyUber, negativeCountClampsToZero)
{
    EXPECT_EQ(uberKey(-3).lights(core::LightType::Point), 0);
}

// ---- the visibility view (docs/shadows.md "The visibility view") ----

namespace {

/// An ambient light, a hard point light without shadows, a soft point light with shadows, a
/// disabled directional light with shadows and a spot with shadows, over sphereOnFloor.
Scene visibilityScene()
{
    Scene s = sphereOnFloor();
    Light ambient = makeLight(LightType::Ambient);
    Light plain = s.lights[0];
    plain.shadows = false;
    Light soft = s.lights[0];
    soft.radius = 0.3;
    Light sun = makeLight(LightType::Directional);
    sun.shadows = true;
    sun.enabled = false;
    Light spot = makeLight(LightType::Spot);
    spot.position = Vec3(0.0, 5.0, 0.0);
    spot.shadows = true;
    s.lights = {ambient, plain, soft, sun, spot};
    return s;
}

}  // namespace

TEST(VisibilityView, showsTheSelectedLightUnlessItIsAmbientOffOrNoneThenTheFirstShadowedLight)
{
    const Scene s = visibilityScene();
    EXPECT_EQ(visibilityViewLight(s, 2), 2) << "the selected light";
    EXPECT_EQ(visibilityViewLight(s, 1), 1) << "shadows off: still that light (its V is 1)";
    EXPECT_EQ(visibilityViewLight(s, 4), 4);
    EXPECT_EQ(visibilityViewLight(s, 0), 2) << "an ambient light has no V: the first shadowed light";
    EXPECT_EQ(visibilityViewLight(s, 3), 2) << "a disabled light: the first shadowed light";
    EXPECT_EQ(visibilityViewLight(s, -1), 2) << "nothing selected";
    EXPECT_EQ(visibilityViewLight(s, 99), 2) << "out of range";
    Scene none = s;
    for (Light &l : none.lights)
        l.shadows = false;
    EXPECT_EQ(visibilityViewLight(none, -1), -1);
    EXPECT_EQ(visibilityViewLight(none, 0), -1);
    EXPECT_EQ(visibilityViewLight(Scene {}, 0), -1);
}

TEST(VisibilityView, gpuLightIndexIsThePositionInTheTypeGroupedGpuArray)
{
    Scene s = visibilityScene();
    s.lights[3].enabled = true;
    s.lights.push_back(s.lights[1]);  // a second point light after the spot in the file
    const GpuLights gpu = gpuLights(s);
    for (int i = 0; i < int(s.lights.size()); ++i) {
        const int g = gpuLightIndex(s, i);
        ASSERT_GE(g, 0) << i;
        ASSERT_LT(size_t(g), gpu.lights.size());
        EXPECT_EQ(gpu.lights[size_t(g)].type, int(s.lights[size_t(i)].type)) << i;
        EXPECT_FLOAT_EQ(gpu.lights[size_t(g)].position[1], float(s.lights[size_t(i)].position.y)) << i;
    }
    EXPECT_EQ(gpuLightIndex(s, 5), 3) << "ambient, point, point, then this third point light";
    EXPECT_EQ(gpuLightIndex(s, 4), 5) << "the spot comes after the directional light";
    s.lights[1].enabled = false;
    EXPECT_EQ(gpuLightIndex(s, 1), -1) << "a disabled light is not in the array";
    EXPECT_EQ(gpuLightIndex(s, 2), 1);
    EXPECT_EQ(gpuLightIndex(s, -1), -1);
    EXPECT_EQ(gpuLightIndex(s, 6), -1);
}

TEST(VisibilityView, keyNamesTheShownLightAndCarriesOnlyItsShadowCode)
{
    const Scene s = visibilityScene();
    const VariantKey soft = variantKeyFor(s, TermView::Visibility, nullptr, 2);
    EXPECT_EQ(soft.visibilityLight, gpuLightIndex(s, 2));
    EXPECT_TRUE(soft.shadows);
    EXPECT_TRUE(soft.softShadows);
    EXPECT_FALSE(soft.specular || soft.attenuation || soft.spotCone || soft.steepPower) << "no term is drawn";
    EXPECT_EQ(soft.totalLights(), variantKeyFor(s).totalLights()) << "the same light array to index";
    EXPECT_NE(glslDefines(soft).find("#define TERM_VISIBILITY 1\n#define VISIBILITY_LIGHT 2\n"),
              std::string::npos)
        << glslDefines(soft);
    EXPECT_NE(soft.name().find("-visibility@2-"), std::string::npos) << soft.name();

    const VariantKey hardSpot = variantKeyFor(s, TermView::Visibility, nullptr, 4);
    EXPECT_TRUE(hardSpot.shadows);
    EXPECT_FALSE(hardSpot.softShadows) << "the soft light is not the one shown";

    const VariantKey plain = variantKeyFor(s, TermView::Visibility, nullptr, 1);
    EXPECT_EQ(plain.visibilityLight, -1) << "shadows off: V = 1, no light to look up";
    EXPECT_FALSE(plain.shadows);
    EXPECT_EQ(glslDefines(plain).find("VISIBILITY_LIGHT"), std::string::npos);
    EXPECT_NE(plain.name().find("-visibility@none-"), std::string::npos) << plain.name();
}

TEST(VisibilityView, theCombinedKeyAndItsDefinesAreTheSameWhateverLightIsSelected)
{
    const Scene s = visibilityScene();
    const VariantKey combined = variantKeyFor(s);
    for (int selected = -1; selected < 6; ++selected) {
        EXPECT_EQ(variantKeyFor(s, TermView::Combined, nullptr, selected), combined) << selected;
        EXPECT_EQ(variantKeyFor(s, TermView::Diffuse, nullptr, selected),
                  variantKeyFor(s, TermView::Diffuse));
    }
    EXPECT_EQ(combined.visibilityLight, -1);
    // The name and the #defines of a combined key as they were before the visibility view.
    EXPECT_EQ(combined.name(), "A1P2D0S1-spec-shadow-soft-phong-phong-combined-direct");
    EXPECT_EQ(glslDefines(combined).find("VISIBILITY"), std::string::npos);
}
