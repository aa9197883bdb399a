#include "core/model/texturelookup.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace core {

namespace {

/// The sRGB decoding (IEC 61966-2-1) of c in [0, 1], the inverse of srgbEncode.
double srgbDecode(double c)
{
    return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
}

struct TexelTables
{
    std::array<double, 256> direct {};
    std::array<double, 256> srgb {};
    TexelTables()
    {
        for (int v = 0; v < 256; ++v) {
            direct[size_t(v)] = double(v) / 255.0;
            srgb[size_t(v)] = srgbDecode(double(v) / 255.0);
        }
    }
};

const TexelTables &tables()
{
    static const TexelTables t;
    return t;
}

/// x mod n in [0, n) for any int.
int wrapIndex(long long x, int n)
{
    const long long r = x % n;
    return int(r < 0 ? r + n : r);
}

}  // namespace

double texelValue(std::uint8_t v, Encoding e)
{
    return e == Encoding::Srgb ? tables().srgb[v] : tables().direct[v];
}

glm::dvec3 textureAt(const Texture &t, glm::dvec2 uv, Encoding e)
{
    if (t.empty())
        return glm::dvec3(1.0);
    if (!std::isfinite(uv.x) || !std::isfinite(uv.y))
        uv = glm::dvec2(0.0);
    // Wrap first (T has period 1 in u and v), so the texel indices stay small.
    const double u = uv.x - std::floor(uv.x), v = uv.y - std::floor(uv.y);
    const double x = u * double(t.width) - 0.5, y = (1.0 - v) * double(t.height) - 0.5;
    const double x0 = std::floor(x), y0 = std::floor(y);
    const double fx = x - x0, fy = y - y0;
    const int i0 = wrapIndex((long long)x0, t.width), i1 = wrapIndex((long long)x0 + 1, t.width);
    const int j0 = wrapIndex((long long)y0, t.height), j1 = wrapIndex((long long)y0 + 1, t.height);
    const std::array<double, 256> &table = e == Encoding::Srgb ? tables().srgb : tables().direct;
    const std::uint8_t *a = t.texel(i0, j0), *b = t.texel(i1, j0), *c = t.texel(i0, j1), *d = t.texel(i1, j1);
    glm::dvec3 out;
    for (int k = 0; k < 3; ++k) {
        // a + f·(b − a): equal texels give their value exactly.
        const double ta = table[a[k]], tb = table[b[k]], tc = table[c[k]], td = table[d[k]];
        const double top = ta + fx * (tb - ta), bottom = tc + fx * (td - tc);
        out[k] = top + fy * (bottom - top);
    }
    return out;
}

glm::dvec2 sphereUv(const glm::dvec3 &p)
{
    const double len = glm::length(p);
    const glm::dvec3 q = len > 0.0 ? p / len : glm::dvec3(0.0, 0.0, 1.0);
    return {0.5 + std::atan2(q.x, q.z) / (2.0 * M_PI), 0.5 + std::asin(std::clamp(q.y, -1.0, 1.0)) / M_PI};
}

glm::dvec2 planeUv(const glm::dvec3 &p)
{
    return {(p.x + 1.0) / 2.0, (1.0 - p.z) / 2.0};
}

glm::dvec2 cubeUv(const glm::dvec3 &p, const glm::dvec3 &faceNormal)
{
    const glm::dvec3 a = glm::abs(faceNormal);
    const int axis = a.x >= a.y && a.x >= a.z ? 0 : (a.y >= a.z ? 1 : 2);
    glm::dvec3 n(0.0);
    n[axis] = faceNormal[axis] < 0.0 ? -1.0 : 1.0;
    // Up: +y on the side faces, −z on top, +z below; right = up × n (seen from outside).
    const glm::dvec3 up = axis != 1 ? glm::dvec3(0.0, 1.0, 0.0) : glm::dvec3(0.0, 0.0, -n.y);
    const glm::dvec3 right = glm::cross(up, n);
    return {(glm::dot(p, right) + 1.0) / 2.0, (glm::dot(p, up) + 1.0) / 2.0};
}

glm::dvec2 builtinUv(GeometryKind kind, const glm::dvec3 &p, const glm::dvec3 &faceNormal)
{
    switch (kind) {
    case GeometryKind::Sphere:
        return sphereUv(p);
    case GeometryKind::Plane:
        return planeUv(p);
    case GeometryKind::Cube:
        return cubeUv(p, faceNormal);
    case GeometryKind::File:
        break;
    }
    return glm::dvec2(0.0);
}

bool embeddedImageIndex(const std::string &path, std::size_t &index)
{
    if (path.size() < 2 || path.size() > 10 || path[0] != '*')
        return false;
    std::size_t n = 0;
    for (std::size_t k = 1; k < path.size(); ++k) {
        if (path[k] < '0' || path[k] > '9')
            return false;
        n = n * 10 + std::size_t(path[k] - '0');
    }
    index = n;
    return true;
}

TextureHandle mapTexture(const TextureMap &map, const Mesh *mesh)
{
    if (map.loaded())
        return map.texture;
    std::size_t n = 0;
    if (mesh && embeddedImageIndex(map.path, n) && n < mesh->embeddedTextures.size() &&
        mesh->embeddedTextures[n] && !mesh->embeddedTextures[n]->empty())
        return mesh->embeddedTextures[n];
    return nullptr;
}

SurfaceMaps surfaceMaps(const Material &m, Encoding e, const Mesh *mesh)
{
    SurfaceMaps s;
    s.kd = mapTexture(m.kdMap, mesh).get();  // held by the material or the mesh
    s.ks = mapTexture(m.ksMap, mesh).get();
    s.encoding = e;
    return s;
}

}  // namespace core
