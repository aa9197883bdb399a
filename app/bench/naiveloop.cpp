// phong-naive-loop: the floor that `phong-render --backend cpu` is measured against
// (docs/performance.md). The ball scene (core::ballScene, app/bench/configs/ball.json): one unit
// sphere, an ambient and a point light, as the plainest program can render it: a double loop
// over the pixels in double precision, split between two std::threads by halves, quantised
// straight into 8 bits, written as a binary PPM with fwrite (no PNG, no fsync, no rename, no scene file, no threading library).
//
//   phong-naive-loop OUT.ppm [WxH]      (default 800x600)
//
// Its image is the exact renderer's, pixel for pixel (tests/cli/naiveloop_cli_test.cpp checks
// it against phong-render's PNG). The scene's values come from core::ballScene(), a plain
// struct (no I/O), so that the two cannot drift apart; anything but the shape above is refused.
#include "core/model/scene.h"

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <thread>
#include <vector>

namespace {

struct V
{
    double x, y, z;
};
V operator+(V a, V b)
{
    return {a.x + b.x, a.y + b.y, a.z + b.z};
}
V operator-(V a, V b)
{
    return {a.x - b.x, a.y - b.y, a.z - b.z};
}
V operator*(double s, V a)
{
    return {s * a.x, s * a.y, s * a.z};
}
double dot(V a, V b)
{
    return a.x * b.x + a.y * b.y + a.z * b.z;
}
V cross(V a, V b)
{
    return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
V normalize(V a)
{
    return (1.0 / std::sqrt(dot(a, a))) * a;
}
V fromVec(const core::Vec3 &v)
{
    return {v.x, v.y, v.z};
}

int usage(const char *why)
{
    std::fprintf(stderr, "phong-naive-loop: %s\nusage: phong-naive-loop OUT.ppm [WxH]\n", why);
    return 2;
}

}  // namespace

int main(int argc, char **argv)
{
    if (argc < 2 || argc > 3)
        return usage("expected an output file and an optional size");
    int w = 800, h = 600;
    if (argc == 3 && (std::sscanf(argv[2], "%dx%d", &w, &h) != 2 || w < 1 || h < 1 || w > 16384 || h > 16384))
        return usage("bad size");

    const core::Scene s = core::ballScene();
    if (s.objects.size() != 1 || s.objects[0].geometry.kind != core::GeometryKind::Sphere ||
        s.objects[0].transform != core::Transform {} || s.encoding != core::Encoding::Direct)
        return usage("the ball scene is no longer one untransformed sphere in direct encoding");
    for (const core::Light &l : s.lights)
        if (l.type != core::LightType::Ambient &&
            (l.type != core::LightType::Point || l.attenuation != core::Vec3(1, 0, 0) || l.shadows))
            return usage("the ball scene has a light other than ambient and unattenuated point lights");
    const core::Material &m = s.objects[0].material;

    // Camera basis: forward, right and up scaled by the half-field of view (CONTRACT §2).
    const V eye = fromVec(s.camera.eye);
    const V forward = normalize(fromVec(s.camera.target) - eye);
    const V right0 = normalize(cross(forward, fromVec(s.camera.up)));
    const V up0 = cross(right0, forward);
    const double tanHalf = std::tan(s.camera.fovYDeg * M_PI / 360.0);
    const V right = (tanHalf * double(w) / double(h)) * right0, up = tanHalf * up0;

    std::vector<std::uint8_t> rgb(size_t(w) * size_t(h) * 3);
    auto quantize = [](double c) {
        c = c > 0.0 ? (c < 1.0 ? c : 1.0) : 0.0;
        return std::uint8_t(int(double(float(c)) * 255.0 + 0.5));  // a float framebuffer's value
    };
    auto rows = [&](int j0, int j1) {
        for (int j = j0; j < j1; ++j)
            for (int i = 0; i < w; ++i) {
                const double x = 2.0 * (i + 0.5) / w - 1.0, y = 1.0 - 2.0 * (j + 0.5) / h;
                const V d = forward + x * right + y * up;
                double c[3] = {s.background.r, s.background.g, s.background.b};
                // |eye + t d|² = 1
                const double a = dot(d, d), b = dot(eye, d), cc = dot(eye, eye) - 1.0;
                const double disc = b * b - a * cc;
                if (disc >= 0.0) {
                    const double t = (-b - std::sqrt(disc)) / a;
                    const V p = eye + t * d;
                    V n = normalize(p);
                    const V v = normalize(eye - p);
                    if (dot(n, v) < 0.0)
                        n = -1.0 * n;
                    for (int k = 0; k < 3; ++k)
                        c[k] = 0.0;
                    for (const core::Light &l : s.lights) {
                        if (!l.enabled)
                            continue;
                        if (l.type == core::LightType::Ambient) {
                            for (int k = 0; k < 3; ++k)
                                c[k] += m.ka[k] * l.intensity[k];
                            continue;
                        }
                        const V lv = normalize(fromVec(l.position) - p);
                        const double nl = dot(n, lv);
                        if (nl <= 0.0)
                            continue;
                        const V r = 2.0 * nl * n - lv;
                        const double rv = dot(r, v);
                        const double spec = rv > 0.0 ? std::pow(rv, m.shininess) : 0.0;
                        for (int k = 0; k < 3; ++k)
                            c[k] += m.kd[k] * l.intensity[k] * nl + m.ks[k] * l.intensity[k] * spec;
                    }
                }
                std::uint8_t *o = &rgb[(size_t(j) * size_t(w) + size_t(i)) * 3];
                for (int k = 0; k < 3; ++k)
                    o[k] = quantize(c[k]);
            }
    };
    std::thread second(rows, h / 2, h);
    rows(0, h / 2);
    second.join();

    std::FILE *f = std::fopen(argv[1], "wb");
    if (!f)
        return usage("cannot open the output file");
    std::fprintf(f, "P6\n%d %d\n255\n", w, h);
    const bool ok = std::fwrite(rgb.data(), 1, rgb.size(), f) == rgb.size();
    return std::fclose(f) == 0 && ok ? 0 : 1;
}
