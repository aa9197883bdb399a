// An independent second implementation of CONTRACT §1–§2, written from the contract's text in
// plain C-style double arithmetic (no GLM, no core::shade, no core matrices), against which the
// CPU renderer's 8-bit output is compared. Two implementations that share no code agreeing to
// one 8-bit step everywhere off the silhouettes is the evidence that the renderer computes the
// contract's equation and camera, not merely something self-consistent.
#include "core/cpu/cpurenderer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <vector>

namespace {

// ---- the reference: vectors, matrices, camera, intersection, shading ---------------------

struct V
{
    double x, y, z;
};

V vadd(V a, V b)
{
    return {a.x + b.x, a.y + b.y, a.z + b.z};
}
V vsub(V a, V b)
{
    return {a.x - b.x, a.y - b.y, a.z - b.z};
}
V vscale(V a, double s)
{
    return {a.x * s, a.y * s, a.z * s};
}
V vmul(V a, V b)
{
    return {a.x * b.x, a.y * b.y, a.z * b.z};
}
double vdot(V a, V b)
{
    return a.x * b.x + a.y * b.y + a.z * b.z;
}
V vcross(V a, V b)
{
    return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
double vlen(V a)
{
    return std::sqrt(vdot(a, a));
}
V vnorm(V a)
{
    return vscale(a, 1.0 / vlen(a));
}
V fromGlm(const glm::dvec3 &g)
{
    return {g.x, g.y, g.z};
}

struct M
{
    double m[3][3];  // row-major: m[row][column]
};

M mmul(const M &a, const M &b)
{
    M r {};
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
            for (int k = 0; k < 3; ++k)
                r.m[i][j] += a.m[i][k] * b.m[k][j];
    return r;
}

V mapply(const M &a, V v)
{
    return {a.m[0][0] * v.x + a.m[0][1] * v.y + a.m[0][2] * v.z,
            a.m[1][0] * v.x + a.m[1][1] * v.y + a.m[1][2] * v.z,
            a.m[2][0] * v.x + a.m[2][1] * v.y + a.m[2][2] * v.z};
}

M mtranspose(const M &a)
{
    M r {};
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
            r.m[i][j] = a.m[j][i];
    return r;
}

/// Inverse by the adjugate (cofactors) over the determinant.
M minverse(const M &a)
{
    const double(*m)[3] = a.m;
    const double det = m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) -
                       m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
                       m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
    M r {};
    r.m[0][0] = (m[1][1] * m[2][2] - m[1][2] * m[2][1]) / det;
    r.m[0][1] = (m[0][2] * m[2][1] - m[0][1] * m[2][2]) / det;
    r.m[0][2] = (m[0][1] * m[1][2] - m[0][2] * m[1][1]) / det;
    r.m[1][0] = (m[1][2] * m[2][0] - m[1][0] * m[2][2]) / det;
    r.m[1][1] = (m[0][0] * m[2][2] - m[0][2] * m[2][0]) / det;
    r.m[1][2] = (m[0][2] * m[1][0] - m[0][0] * m[1][2]) / det;
    r.m[2][0] = (m[1][0] * m[2][1] - m[1][1] * m[2][0]) / det;
    r.m[2][1] = (m[0][1] * m[2][0] - m[0][0] * m[2][1]) / det;
    r.m[2][2] = (m[0][0] * m[1][1] - m[0][1] * m[1][0]) / det;
    return r;
}

const double kPi = 3.14159265358979323846;
double rad(double deg)
{
    return deg * kPi / 180.0;
}

/// Right-handed rotations: a positive angle turns counter-clockwise seen from the axis's + end.
M rotX(double a)
{
    return {{{1, 0, 0}, {0, std::cos(a), -std::sin(a)}, {0, std::sin(a), std::cos(a)}}};
}
M rotY(double a)
{
    return {{{std::cos(a), 0, std::sin(a)}, {0, 1, 0}, {-std::sin(a), 0, std::cos(a)}}};
}
M rotZ(double a)
{
    return {{{std::cos(a), -std::sin(a), 0}, {std::sin(a), std::cos(a), 0}, {0, 0, 1}}};
}

struct RefObject
{
    core::GeometryKind kind;
    V translate;
    M inverseLinear;  // (Rz·Ry·Rx·S)⁻¹
    M normalMatrix;   // (Rz·Ry·Rx·S)⁻ᵀ
    core::Material material;
};

RefObject prepare(const core::Object &o)
{
    const core::Transform &t = o.transform;
    const M s = {{{t.scale.x, 0, 0}, {0, t.scale.y, 0}, {0, 0, t.scale.z}}};
    // M = T · Rz · Ry · Rx · S: the linear part, then the translation.
    const M linear =
        mmul(rotZ(rad(t.rotateDeg.z)), mmul(rotY(rad(t.rotateDeg.y)), mmul(rotX(rad(t.rotateDeg.x)), s)));
    const M inv = minverse(linear);
    return {o.geometry.kind, fromGlm(t.translate), inv, mtranspose(inv), o.material};
}

/// Smallest t > 0 where the object-space ray o + t·d meets the object; the object-space normal.
bool hitObject(core::GeometryKind kind, V o, V d, double &t, V &n)
{
    if (kind == core::GeometryKind::Sphere) {
        const double a = vdot(d, d), b = 2.0 * vdot(o, d), c = vdot(o, o) - 1.0;
        const double disc = b * b - 4.0 * a * c;
        if (disc < 0.0)
            return false;
        const double t0 = (-b - std::sqrt(disc)) / (2.0 * a), t1 = (-b + std::sqrt(disc)) / (2.0 * a);
        t = t0 > 0.0 ? t0 : t1;
        if (!(t > 0.0))
            return false;
        n = vadd(o, vscale(d, t));
        return true;
    }
    if (kind == core::GeometryKind::Plane) {
        if (d.y == 0.0)
            return false;
        t = -o.y / d.y;
        const V p = vadd(o, vscale(d, t));
        if (!(t > 0.0) || std::fabs(p.x) > 1.0 || std::fabs(p.z) > 1.0)
            return false;
        n = {0, 1, 0};
        return true;
    }
    // Cube [−1, 1]³: the latest entry over the three slabs, the earliest exit.
    const double oc[3] = {o.x, o.y, o.z}, dc[3] = {d.x, d.y, d.z};
    double tIn = -1e300, tOut = 1e300;
    int inAxis = 0, outAxis = 0;
    for (int k = 0; k < 3; ++k) {
        if (dc[k] == 0.0) {
            if (std::fabs(oc[k]) > 1.0)
                return false;
            continue;
        }
        double ta = (-1.0 - oc[k]) / dc[k], tb = (1.0 - oc[k]) / dc[k];
        if (ta > tb) {
            const double tmp = ta;
            ta = tb;
            tb = tmp;
        }
        if (ta > tIn) {
            tIn = ta;
            inAxis = k;
        }
        if (tb < tOut) {
            tOut = tb;
            outAxis = k;
        }
    }
    if (tIn > tOut || tOut <= 0.0)
        return false;
    const int axis = tIn > 0.0 ? inAxis : outAxis;
    t = tIn > 0.0 ? tIn : tOut;
    const V p = vadd(o, vscale(d, t));
    const double pc[3] = {p.x, p.y, p.z};
    double nc[3] = {0, 0, 0};
    nc[axis] = pc[axis] > 0.0 ? 1.0 : -1.0;  // the face the point lies on
    n = {nc[0], nc[1], nc[2]};
    return true;
}

double encode(double x, core::Encoding e)
{
    x = x < 0.0 ? 0.0 : (x > 1.0 ? 1.0 : x);
    if (e == core::Encoding::Direct)
        return x;
    return x <= 0.0031308 ? 12.92 * x : 1.055 * std::pow(x, 1.0 / 2.4) - 0.055;
}

int to8(double v)
{
    return int(std::floor(255.0 * v + 0.5));
}

/// CONTRACT §1 at p with normal n and view vector v, for the whole light list.
V shadeReference(const core::Scene &scene, const core::Material &mat, V p, V n, V v)
{
    v = vnorm(v);
    n = vnorm(n);
    if (vdot(n, v) < 0.0)
        n = vscale(n, -1.0);  // two-sided
    const V ka = fromGlm(mat.ka), kd = fromGlm(mat.kd), ks = fromGlm(mat.ks);
    V color = {0, 0, 0};
    for (const core::Light &light : scene.lights) {
        if (!light.enabled)
            continue;
        const V I = fromGlm(light.intensity);
        if (light.type == core::LightType::Ambient) {
            color = vadd(color, vmul(ka, I));
            continue;
        }
        V l;
        double fatt = 1.0, fspot = 1.0;
        if (light.type == core::LightType::Directional) {
            l = vscale(vnorm(fromGlm(light.direction)), -1.0);
        } else {
            const V toLight = vsub(fromGlm(light.position), p);
            const double d = vlen(toLight);
            l = vscale(toLight, 1.0 / d);
            fatt = 1.0 / (light.attenuation.x + light.attenuation.y * d + light.attenuation.z * d * d);
        }
        if (light.type == core::LightType::Spot && light.cutoffDeg != 180.0) {
            const double cosGamma = vdot(vscale(l, -1.0), vnorm(fromGlm(light.direction)));
            fspot = cosGamma < std::cos(rad(light.cutoffDeg))
                        ? 0.0
                        : std::pow(std::fmax(cosGamma, 0.0), light.exponent);
        }
        const double nl = vdot(n, l);
        V term = vscale(vmul(kd, I), std::fmax(nl, 0.0));
        if (nl > 0.0) {
            double base;
            if (scene.shading.reflection == core::Reflection::Phong) {
                const V r = vsub(vscale(n, 2.0 * nl), l);
                base = std::fmax(vdot(r, v), 0.0);
            } else {
                const V h = vnorm(vadd(l, v));
                base = std::fmax(vdot(n, h), 0.0);
            }
            term = vadd(term, vscale(vmul(ks, I), std::pow(base, mat.shininess)));  // pow(x, 0) = 1
        }
        color = vadd(color, vscale(term, fatt * fspot));
    }
    return color;
}

struct RefImage
{
    int w, h;
    std::vector<int> rgb;  // 8-bit
    std::vector<int> id;   // object index per pixel, −1 for background
};

RefImage renderReference(const core::Scene &scene, int w, int h)
{
    RefImage img {w, h, std::vector<int>(size_t(w) * size_t(h) * 3), std::vector<int>(size_t(w) * size_t(h))};
    const V eye = fromGlm(scene.camera.eye);
    const V f = vnorm(vsub(fromGlm(scene.camera.target), eye));
    const V s = vnorm(vcross(f, fromGlm(scene.camera.up)));
    const V u = vcross(s, f);
    const double tanHalf = std::tan(rad(scene.camera.fovYDeg) / 2.0), aspect = double(w) / double(h);
    std::vector<RefObject> objects;
    for (const core::Object &o : scene.objects)
        objects.push_back(prepare(o));
    for (int j = 0; j < h; ++j)
        for (int i = 0; i < w; ++i) {
            const double x = 2.0 * (i + 0.5) / w - 1.0, y = 1.0 - 2.0 * (j + 0.5) / h;
            const V d = vadd(f, vadd(vscale(s, x * tanHalf * aspect), vscale(u, y * tanHalf)));
            double best = 1e300;
            int bestId = -1;
            V bestN = {0, 0, 0};
            for (size_t k = 0; k < objects.size(); ++k) {
                const RefObject &ob = objects[k];
                const V oo = mapply(ob.inverseLinear, vsub(eye, ob.translate));
                const V od = mapply(ob.inverseLinear, d);
                double t;
                V n;
                if (hitObject(ob.kind, oo, od, t, n) && t < best) {
                    best = t;
                    bestId = int(k);
                    bestN = mapply(ob.normalMatrix, n);
                }
            }
            V c;
            if (bestId < 0) {
                c = fromGlm(scene.background);
            } else {
                const V p = vadd(eye, vscale(d, best));
                c = shadeReference(scene, objects[size_t(bestId)].material, p, bestN, vsub(eye, p));
            }
            int *px = &img.rgb[(size_t(j) * size_t(w) + size_t(i)) * 3];
            px[0] = to8(encode(c.x, scene.encoding));
            px[1] = to8(encode(c.y, scene.encoding));
            px[2] = to8(encode(c.z, scene.encoding));
            img.id[size_t(j) * size_t(w) + size_t(i)] = bestId;
        }
    return img;
}

// ---- the comparison ---------------------------------------------------------------------

struct Comparison
{
    int maxDiff = 0;
    long compared = 0;
    long silhouette = 0;
    long coverageMismatch = 0;
};

/// 8-bit difference of the renderer against the reference, skipping silhouette pixels (those
/// whose 3×3 neighbourhood in the reference's object map is not one object or background).
Comparison compare(const core::Scene &scene, int w, int h)
{
    core::CpuRenderOptions o;
    o.width = w;
    o.height = h;
    const core::Image img = core::renderCpu(scene, o);
    const std::vector<std::uint8_t> got = img.toRgba8();
    const RefImage ref = renderReference(scene, w, h);
    Comparison c;
    for (int j = 0; j < h; ++j)
        for (int i = 0; i < w; ++i) {
            const int id = ref.id[size_t(j) * size_t(w) + size_t(i)];
            bool edge = false;
            for (int dj = -1; dj <= 1 && !edge; ++dj)
                for (int di = -1; di <= 1 && !edge; ++di) {
                    const int ii = i + di, jj = j + dj;
                    if (ii >= 0 && jj >= 0 && ii < w && jj < h &&
                        ref.id[size_t(jj) * size_t(w) + size_t(ii)] != id)
                        edge = true;
                }
            if (edge) {
                ++c.silhouette;
                continue;
            }
            const size_t k = size_t(j) * size_t(w) + size_t(i);
            if ((got[k * 4 + 3] == 255) != (id >= 0))
                ++c.coverageMismatch;
            for (int ch = 0; ch < 3; ++ch)
                c.maxDiff =
                    std::max(c.maxDiff, std::abs(int(got[k * 4 + size_t(ch)]) - ref.rgb[k * 3 + size_t(ch)]));
            ++c.compared;
        }
    return c;
}

void expectAgreement(const char *name, const core::Scene &scene, int w, int h)
{
    const Comparison c = compare(scene, w, h);
    std::printf("%s: %dx%d, %ld pixels compared, %ld silhouette pixels skipped, max 8-bit difference %d\n",
                name, w, h, c.compared, c.silhouette, c.maxDiff);
    testing::Test::RecordProperty(std::string(name) + "_maxDifference", c.maxDiff);
    EXPECT_LE(c.maxDiff, 1) << name;
    EXPECT_EQ(c.coverageMismatch, 0) << name;
    EXPECT_GT(c.compared, long(w) * h * 8 / 10) << name;
}

core::Light light(core::LightType type, core::Color intensity)
{
    core::Light l;
    l.type = type;
    l.intensity = intensity;
    return l;
}

core::Object obj(core::GeometryKind kind, core::Vec3 t, core::Vec3 r, core::Vec3 s, core::Color ka,
                 core::Color kd, core::Color ks, double shininess)
{
    core::Object o;
    o.name = "o";
    o.geometry.kind = kind;
    o.transform.translate = t;
    o.transform.rotateDeg = r;
    o.transform.scale = s;
    o.material.ka = ka;
    o.material.kd = kd;
    o.material.ks = ks;
    o.material.shininess = shininess;
    return o;
}

/// Ambient, point with attenuation, directional, spot with exponent; two spheres, a plane and
/// a rotated, scaled cube.
core::Scene multiLightScene(core::Reflection reflection, core::Encoding encoding)
{
    core::Scene s;
    s.camera.eye = {1.5, 2.5, 6.0};
    s.camera.target = {0.0, 0.0, 0.0};
    s.camera.fovYDeg = 50.0;
    s.background = {0.1, 0.12, 0.2};
    s.shading.reflection = reflection;
    s.encoding = encoding;
    s.lights.push_back(light(core::LightType::Ambient, {0.15, 0.15, 0.2}));
    core::Light point = light(core::LightType::Point, {1.2, 1.0, 0.9});
    point.position = {2.0, 3.0, 2.5};
    point.attenuation = {1.0, 0.1, 0.02};
    s.lights.push_back(point);
    core::Light sun = light(core::LightType::Directional, {0.3, 0.3, 0.4});
    sun.direction = {-1.0, -2.0, -0.5};
    s.lights.push_back(sun);
    core::Light spot = light(core::LightType::Spot, {1.0, 0.9, 0.6});
    spot.position = {-1.0, 4.0, 1.0};
    spot.direction = {0.3, -1.0, -0.2};
    spot.cutoffDeg = 25.0;
    spot.exponent = 8.0;
    spot.attenuation = {1.0, 0.0, 0.05};
    s.lights.push_back(spot);
    s.objects.push_back(obj(core::GeometryKind::Sphere, {-0.9, 0.0, 0.0}, {0, 0, 0}, {1, 1, 1}, {0.1, 0, 0},
                            {0.6, 0.05, 0.05}, {0.5, 0.5, 0.5}, 32));
    s.objects.push_back(obj(core::GeometryKind::Sphere, {1.2, -0.4, 0.8}, {0, 0, 30}, {0.6, 0.4, 0.6},
                            {0.02, 0.05, 0.1}, {0.1, 0.3, 0.7}, {0.8, 0.8, 0.8}, 120));
    s.objects.push_back(obj(core::GeometryKind::Plane, {0.0, -1.0, 0.0}, {0, 10, 0}, {4, 1, 3},
                            {0.05, 0.05, 0.05}, {0.4, 0.4, 0.35}, {0.2, 0.2, 0.2}, 8));
    s.objects.push_back(obj(core::GeometryKind::Cube, {1.6, 0.2, -1.5}, {20, 35, 15}, {0.5, 0.8, 0.4},
                            {0.05, 0.1, 0.02}, {0.2, 0.6, 0.1}, {0.3, 0.3, 0.3}, 16));
    return s;
}

TEST(CpuReference, ballSceneMatchesIndependentImplementation)
{
    expectAgreement("ball", core::ballScene(), 800, 600);  // the reference has no planes or shadows
}

TEST(CpuReference, multiLightBlinnPhongSrgbSceneMatchesIndependentImplementation)
{
    expectAgreement("multiLightBlinnSrgb",
                    multiLightScene(core::Reflection::BlinnPhong, core::Encoding::Srgb), 400, 300);
}

TEST(CpuReference, multiLightPhongDirectSceneMatchesIndependentImplementation)
{
    expectAgreement("multiLightPhongDirect", multiLightScene(core::Reflection::Phong, core::Encoding::Direct),
                    400, 300);
}

TEST(CpuReference, zeroExponentsAndDisabledLightsMatchIndependentImplementation)
{
    // 0^0 = 1: shininess 0 gives ks ⊙ I wherever n·l > 0, a spot with exponent 0 lights its cone
    // evenly; a disabled light contributes nothing; a 180° spot is a point light.
    core::Scene s = multiLightScene(core::Reflection::Phong, core::Encoding::Direct);
    s.objects[0].material.shininess = 0.0;
    s.objects[0].material.ks = {0.2, 0.2, 0.2};
    s.lights[3].exponent = 0.0;
    s.lights[2].enabled = false;
    core::Light wide = light(core::LightType::Spot, {0.3, 0.3, 0.3});
    wide.position = {0.0, 1.0, 4.0};
    wide.direction = {1.0, 0.0, 0.0};  // pointing away: irrelevant at 180°
    wide.cutoffDeg = 180.0;
    s.lights.push_back(wide);
    expectAgreement("zeroExponents", s, 400, 300);
}

}  // namespace
