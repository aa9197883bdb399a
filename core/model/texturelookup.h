#pragma once
// CONTRACT §6's texture lookup, the one C++ definition every CPU path reads kd and ks through
// (renderCpu, the path tracer, the probe): the builtins' (u, v), the bilinear T(u, v) with
// wrapping, and the material's coefficients at a point. Its GLSL twin is textureAt in
// shaders/phong.frag (tests/core/shadernames_test.cpp holds the two to one vocabulary).
#include "core/model/mesh.h"
#include "core/model/phongshading.h"
#include "core/model/scene.h"
#include "core/model/texture.h"

#include <glm/vec2.hpp>

#include <cstddef>
#include <cstdint>
#include <string>

namespace core {

/// The value of an 8-bit texel component `v` in the scene's output encoding: v/255 with
/// "direct", the sRGB decoding of v/255 with "srgb" (so a texture shows as painted in both).
double texelValue(std::uint8_t v, Encoding e);

/// T(u, v): (u, v) wraps (repeat); the point lies at x = u·W − 0.5, y = (1 − v)·H − 0.5 in
/// texel centres (row 0 at the top) and T is the bilinear interpolation of the four texels
/// around it, wrapping at the edges, each decoded by texelValue first. A non-finite (u, v)
/// reads (0, 0). Four equal texels give their value exactly.
glm::dvec3 textureAt(const Texture &t, glm::dvec2 uv, Encoding e);

/// CONTRACT §6's coordinates of the builtins at the object-space point p:
/// sphere u = 0.5 + atan2(x, z)/(2π), v = 0.5 + asin(y)/π (p taken onto the unit sphere);
/// plane u = (x + 1)/2, v = (1 − z)/2; cube: the face of outward normal `faceNormal` maps its
/// square to [0, 1]² with v up (+y on the side faces, −z on top, +z below) and u to the right,
/// seen from outside. File geometry has no builtin coordinates: (0, 0).
glm::dvec2 sphereUv(const glm::dvec3 &p);
glm::dvec2 planeUv(const glm::dvec3 &p);
glm::dvec2 cubeUv(const glm::dvec3 &p, const glm::dvec3 &faceNormal);
glm::dvec2 builtinUv(GeometryKind kind, const glm::dvec3 &p, const glm::dvec3 &faceNormal);

/// Whether `path` is Assimp's name of an embedded image, "*N" (N decimal digits), and N.
bool embeddedImageIndex(const std::string &path, std::size_t &index);
/// The image of a map: the loaded one, else for "*N" the image N embedded in the object's model
/// `mesh` (core::Mesh::embeddedTextures); null when there is none (T = 1).
TextureHandle mapTexture(const TextureMap &map, const Mesh *mesh);

/// An object's loaded maps as a renderer reads them (null: no map, T = 1), with the encoding
/// their texels are read in.
struct SurfaceMaps
{
    const Texture *kd = nullptr;
    const Texture *ks = nullptr;
    Encoding encoding = Encoding::Direct;
    bool any() const { return kd || ks; }
};
/// The maps of `m` that are given and have an image (mapTexture; `mesh`: the object's model).
SurfaceMaps surfaceMaps(const Material &m, Encoding e, const Mesh *mesh = nullptr);

/// CONTRACT §6: the material at a point of coordinates uv, k_d(p) = kd ⊙ T_kd(p) and
/// k_s(p) = ks ⊙ T_ks(p) (each map only where given).
template<typename T>
MaterialT<T> materialAt(const MaterialT<T> &m, const SurfaceMaps &maps, glm::dvec2 uv)
{
    MaterialT<T> out = m;
    if (maps.kd)
        out.kd *= V3<T>(textureAt(*maps.kd, uv, maps.encoding));
    if (maps.ks)
        out.ks *= V3<T>(textureAt(*maps.ks, uv, maps.encoding));
    return out;
}

}  // namespace core
