#pragma once
// Plain value types of the domain: material, lights, camera, transform, objects, scene.
// Units: positions and distances in scene units (metres by convention), angles in degrees,
// colours and coefficients as linear RGB triples. No Qt, no GL. Defaults are the contract's
// (../shared/CONTRACT.md §2) and are written next to each field.
#include "core/model/texture.h"

#include <glm/glm.hpp>

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace core {

using Vec3 = glm::dvec3;
using Color = glm::dvec3;

/// A Phong material: ambient, diffuse and specular reflection coefficients (per channel, ≥ 0)
/// and the shininess exponent alpha (≥ 0; 5–10 looks like plastic, 100–200 like metal).
struct Material
{
    std::string name = "default";
    Color ka {0.1, 0.1, 0.1};  ///< ambient reflectance k_a
    Color kd {0.6, 0.6, 0.6};  ///< diffuse reflectance k_d
    Color ks {0.5, 0.5, 0.5};  ///< specular reflectance k_s
    double shininess = 32.0;   ///< Phong exponent alpha
    /// CONTRACT §5: the perfect mirror's reflectance k_m (per channel, ≥ 0; default 0). Only
    /// the global illumination model uses it; the local model (§1) ignores it.
    Color km {0.0, 0.0, 0.0};
    /// CONTRACT §6: k_d(p) = kd ⊙ T(p) and k_s(p) = ks ⊙ T(p) where a map is given (default
    /// none: T = 1). See core/model/texture.h; sampled by core::textureAt.
    TextureMap kdMap {};
    TextureMap ksMap {};
    bool operator==(const Material &) const = default;
};

enum class LightType { Ambient, Point, Directional, Spot };
/// Number of light types: the last enumerator + 1, beside the enum so that a new type is one
/// line here (core::lightTypes() holds a row per type, docs/architecture.md).
inline constexpr std::size_t kLightTypeCount = std::size_t(LightType::Spot) + 1;

/// One light of the lecture. A single value type for all four kinds, so that the editor can
/// change a light's type without losing its other fields; fields a type does not use are ignored.
struct Light
{
    LightType type = LightType::Point;
    std::string name;                  ///< optional, "" when absent
    bool enabled = true;               ///< default true
    Color intensity {1.0, 1.0, 1.0};   ///< I, per channel, ≥ 0
    Vec3 position {0.0, 0.0, 0.0};     ///< point, spot
    Vec3 direction {0.0, -1.0, 0.0};   ///< directional (light travels along it), spot (cone axis)
    Vec3 attenuation {1.0, 0.0, 0.0};  ///< [a, b, c] of 1/(a + b·d + c·d²); point, spot
    double cutoffDeg = 180.0;          ///< spot half-angle in [0, 180]; 180 = a point light
    double exponent = 0.0;             ///< spot falloff exponent ≥ 0; 0 lights the cone evenly
    /// CONTRACT §4: the light's term is multiplied by the visibility V (default false: V = 1).
    bool shadows = false;             ///< point, spot, directional
    double radius = 0.0;              ///< point, spot: the light is a sphere of radius R ≥ 0
    double angularDiameterDeg = 0.0;  ///< directional: disc of directions θ in [0, 90] (sun 0.53)
    /// What a spot keeps aiming at as it or its target moves (the optional "lookAt", an
    /// editor extension of v1 that other readers ignore): the object named `object` (the
    /// centre of its world box), else `point`. The renderers read only `direction`; the
    /// editor's document re-aims the spot after every edit (core::aimAtLookAt).
    struct LookAt
    {
        std::string object;  ///< an object's name; empty: `point`
        Vec3 point {0.0, 0.0, 0.0};
        bool operator==(const LookAt &) const = default;
    };
    std::optional<LookAt> lookAt {};
    bool operator==(const Light &) const = default;
};

/// Perspective camera: view = lookAt(eye, target, up), vertical field of view in degrees.
struct Camera
{
    Vec3 eye {0.0, 0.0, 4.0};
    Vec3 target {0.0, 0.0, 0.0};
    Vec3 up {0.0, 1.0, 0.0};
    double fovYDeg = 45.0;  ///< in (0, 180)
    bool operator==(const Camera &) const = default;
};

/// M = T · Rz · Ry · Rx · S (degrees, right-handed, as glm::rotate).
struct Transform
{
    Vec3 translate {0.0, 0.0, 0.0};
    Vec3 rotateDeg {0.0, 0.0, 0.0};
    Vec3 scale {1.0, 1.0, 1.0};
    bool operator==(const Transform &) const = default;
};

enum class GeometryKind { Sphere, Plane, Cube, File };

/// Default crease angle of the normals made for a model file without normals: 30°, Blender's
/// auto-smooth default (docs/models.md, "What comes out").
inline constexpr double kDefaultCreaseAngleDeg = 30.0;

struct Geometry
{
    GeometryKind kind = GeometryKind::Sphere;
    int segments = 64;  ///< sphere only: N longitudes, N/2 latitudes when tessellated
    std::string file;   ///< File only: path as written in the scene (relative to the scene's folder)
    /// File only, optional field "creaseAngleDeg" in [0, 180] (default 30): where the model
    /// file has no normals, edges sharper than this stay hard (core::ImportOptions).
    double creaseAngleDeg = kDefaultCreaseAngleDeg;
    bool operator==(const Geometry &) const = default;
};

struct Object
{
    std::string name;
    Geometry geometry;
    Transform transform;
    Material material;
    /// When the scene file named the material by a string ("gold"), that name; "" for inline.
    /// The resolved values are in `material`; a writer writes the reference back.
    std::string materialRef;
    /// CONTRACT §4: the object's surfaces occlude shadowed lights (default true).
    bool castsShadows = true;
    bool operator==(const Object &) const = default;
};

enum class Reflection { Phong, BlinnPhong };
enum class Interpolation { Flat, Gouraud, Phong };
enum class Encoding { Direct, Srgb };
/// Which terms of the equation a renderer shows (the editor's term views; not in the file).
/// Visibility is not a term but the factor V of CONTRACT §4 of one light, as a grey
/// (core::visibilityViewLight says which light; docs/shadows.md "The visibility view").
enum class TermView { Combined, Ambient, Diffuse, Specular, Visibility };

struct Shading
{
    Reflection reflection = Reflection::Phong;
    Interpolation interpolation = Interpolation::Phong;
    bool operator==(const Shading &) const = default;
};

/// CONTRACT §5: which equation a renderer solves. Local: §1 with §4's shadows; Global: the
/// rendering equation of §5 (path traced by --backend cpu).
enum class IlluminationModel { Local, Global };

/// CONTRACT §5 `illumination` (optional; the defaults are a file without it).
struct Illumination
{
    IlluminationModel model = IlluminationModel::Local;
    int bounces = 4;                    ///< B in [0, 64]: at depth B the integral terms are left out
    Color environment {0.0, 0.0, 0.0};  ///< radiance a ray meeting nothing receives (each part ≥ 0)
    bool operator==(const Illumination &) const = default;
};

/// Largest `illumination.bounces` (CONTRACT §5).
inline constexpr int kMaxBounces = 64;

/// A camera the user saved under a name (the optional top-level "views" of a scene file, an
/// extension of v1 that other readers ignore; docs/scene-format.md).
struct SavedView
{
    std::string name;
    Camera camera;
    bool operator==(const SavedView &) const = default;
};

struct Scene
{
    Camera camera;
    Color background {0.05, 0.05, 0.08};
    Shading shading;
    Encoding encoding = Encoding::Direct;  ///< output.encoding
    Illumination illumination;             ///< CONTRACT §5 (optional)
    std::vector<Light> lights;
    std::vector<Object> objects;
    std::vector<SavedView> views {};  ///< optional "views": the editor's saved cameras
    bool operator==(const Scene &) const = default;
};

/// The model matrix M = T · Rz · Ry · Rx · S of CONTRACT §2.
glm::dmat4 modelMatrix(const Transform &t);
/// The normal matrix: inverse transpose of the upper 3×3 of M.
glm::dmat3 normalMatrix(const glm::dmat4 &model);
/// view = lookAt(eye, target, up).
glm::dmat4 viewMatrix(const Camera &c);
/// Perspective projection with fovYDeg, aspect = width/height and the given clip planes.
glm::dmat4 projectionMatrix(const Camera &c, double aspect, double zNear, double zFar);

/// The scene the editor opens with (also printed by `phong-render --print-default-scene`):
/// a red plastic ball on a grey floor under a key light in view, with a soft shadow.
Scene defaultScene();
/// The smallest lit scene: a red plastic unit ball at the origin, eye at (0, 0, 4), an ambient
/// light and a point light at (2, 2, 3) without shadows (the "Ball" preset; many tests' base).
Scene ballScene();

}  // namespace core
