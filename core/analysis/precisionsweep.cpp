// The sweeps moved here from app/numerics/main.cpp (phong-numerics) unchanged, so that
// phong-numerics and `phong-bench numerics` measure the same configurations.
#include "core/analysis/precisionsweep.h"

#include "core/model/phongshading.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace core {

namespace {

using D3 = glm::dvec3;

template<typename T>
V3<T> evalSum(const PrecisionSample &s)
{
    std::vector<LightT<T>> lights;
    for (const Light &l : s.lights)
        lights.push_back(toEval<T>(l));
    return shade(toEval<T>(s.m), lights, V3<T>(s.p), V3<T>(s.n), V3<T>(s.v), s.refl).sum();
}

/// max over channels of |clamp01(float) − clamp01(double)|; a non-finite float channel counts
/// as the full deviation 1 (it would be a wrong pixel whatever the clamp does with it).
double deviationOf(const PrecisionSample &s)
{
    const D3 d = evalSum<double>(s);
    const glm::vec3 f = evalSum<float>(s);
    double dev = 0.0;
    for (int i = 0; i < 3; ++i) {
        if (!std::isfinite(f[i]) || !std::isfinite(d[i]))
            return 1.0;
        dev = std::max(dev, std::abs(clamp01(double(f[i])) - clamp01(d[i])));
    }
    return dev;
}

/// Rodrigues rotation about a unit axis: the samples are turned by a fixed generic rotation so
/// that no vector is axis-aligned and every dot product really rounds in float.
struct Rotation
{
    glm::dmat3 R {1.0};
    Rotation(D3 axis, double angle)
    {
        axis = glm::normalize(axis);
        const double c = std::cos(angle), s = std::sin(angle), t = 1 - c;
        const double x = axis.x, y = axis.y, z = axis.z;
        R = glm::dmat3(t * x * x + c, t * x * y + s * z, t * x * z - s * y, t * x * y - s * z, t * y * y + c,
                       t * y * z + s * x, t * x * z + s * y, t * y * z - s * x, t * z * z + c);
    }
    D3 operator()(D3 v) const { return R * v; }
};

const Rotation kTurn(D3(0.3, -0.7, 0.45), 0.83);
const D3 kOrigin(0.37, -0.21, 0.58);  ///< surface point, off the origin so positions round too

D3 atAngles(double theta, double phi)
{
    return {std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta)};
}

Light directionalTowards(D3 towards, D3 I = D3(1.0))
{
    Light l;
    l.type = LightType::Directional;
    l.direction = -towards;
    l.intensity = I;
    return l;
}

Material material(D3 ka, D3 kd, D3 ks, double alpha)
{
    Material m;
    m.ka = ka;
    m.kd = kd;
    m.ks = ks;
    m.shininess = alpha;
    return m;
}

/// A sample in the local frame (n = +z at the origin), turned and moved to kOrigin.
PrecisionSample place(Material m, std::vector<Light> lights, D3 vLocal, Reflection refl)
{
    PrecisionSample s;
    s.m = m;
    s.refl = refl;
    s.p = kOrigin;
    s.n = kTurn(D3(0, 0, 1));
    s.v = kTurn(vLocal);
    for (Light &l : lights) {
        l.position = kOrigin + kTurn(l.position);
        l.direction = kTurn(l.direction);
    }
    s.lights = std::move(lights);
    return s;
}

double uniform(std::mt19937_64 &rng, double lo, double hi)
{
    return std::uniform_real_distribution<double>(lo, hi)(rng);
}

Reflection reflFor(int index)
{
    return index % 2 ? Reflection::BlinnPhong : Reflection::Phong;
}

}  // namespace

std::vector<double> logSweep(double from, double to, int perDecade)
{
    std::vector<double> out;
    const double a = std::log10(from), b = std::log10(to);
    const int n = int(std::lround(std::abs(b - a) * perDecade));
    if (n == 0)
        return {from};
    for (int i = 0; i <= n; ++i)
        out.push_back(std::pow(10.0, a + (b - a) * i / n));
    return out;
}

double floatDeviation(const PrecisionSample &sample)
{
    return deviationOf(sample);
}

std::vector<SweepPoint> runFloatSweep(const PrecisionSweep &sweep, int samples)
{
    std::vector<SweepPoint> out;
    for (double value : sweep.values) {
        std::mt19937_64 rng(12345);
        double maxDev = 0.0;
        for (int i = 0; i < samples; ++i)
            maxDev = std::max(maxDev, deviationOf(sweep.sample(value, i, rng)));
        out.push_back({value, maxDev});
    }
    return out;
}

SweepLimits firstValuesOver(const std::vector<SweepPoint> &points)
{
    SweepLimits limits;
    for (const SweepPoint &p : points) {
        if (!limits.over1 && p.maxDeviation > 1.0 / 255.0)
            limits.over1 = p.value;
        if (!limits.over2 && p.maxDeviation > 2.0 / 255.0)
            limits.over2 = p.value;
    }
    return limits;
}

std::vector<PrecisionSweep> precisionSweeps()
{
    const double pi = std::numbers::pi;
    std::vector<PrecisionSweep> out;

    // alpha: highlight of peak 1 (ks = I = 1, no diffuse); v within ±3 lobe widths of the
    // mirror direction (width 1/√α), in and out of the plane of incidence.
    out.push_back(
        {"alpha", logSweep(1.0, 1e12, 4), [pi](double alpha, int i, std::mt19937_64 &rng) {
             const double w = 1.0 / std::sqrt(alpha);
             const double thL = 0.7;
             const D3 l = atAngles(thL, 0.0);
             const double dth = uniform(rng, -3, 3) * w, dph = uniform(rng, -3, 3) * w;
             // mirror of l is at (thL, π); Blinn's lobe is twice as wide in angle: same sampling.
             // θ kept ≤ 1.4 rad: a grazing v would measure the n·v sign decision (grazing_view), not α.
             const D3 v = atAngles(std::clamp(thL + dth, 0.0, 1.4), pi + dph);
             return place(material(D3(0), D3(0), D3(1), alpha), {directionalTowards(l)}, v, reflFor(i));
         }});

    // distance, attenuation [1, 0, 0]: only the geometry of l and d is at stake.
    out.push_back({"distance", logSweep(1.0, 1e36, 2), [](double d, int i, std::mt19937_64 &rng) {
                       Light pl;
                       pl.type = LightType::Point;
                       pl.position = d * atAngles(uniform(rng, 0.0, 1.4), uniform(rng, 0.0, 6.28));
                       const D3 v = atAngles(uniform(rng, 0.0, 1.4), uniform(rng, 0.0, 6.28));
                       return place(material(D3(0), D3(0.7), D3(0.3), 8.0), {pl}, v, reflFor(i));
                   }});

    // distance with c = 1/d² (f_att = 1/(1 + 1) at every d): c itself leaves float's range.
    out.push_back({"distance_c_scaled", logSweep(1.0, 1e36, 2), [](double d, int i, std::mt19937_64 &rng) {
                       Light pl;
                       pl.type = LightType::Point;
                       pl.position = d * atAngles(uniform(rng, 0.0, 1.4), uniform(rng, 0.0, 6.28));
                       pl.attenuation = D3(1.0, 0.0, 1.0 / (d * d));
                       pl.intensity = D3(2.0);
                       const D3 v = atAngles(uniform(rng, 0.0, 1.4), uniform(rng, 0.0, 6.28));
                       return place(material(D3(0), D3(0.7), D3(0.3), 8.0), {pl}, v, reflFor(i));
                   }});

    // intensity scaled towards float's range; ks·I·(r·v)^α and kd·I·(n·l) saturate the clamp,
    // so any deviation comes from overflow.
    out.push_back({"intensity", logSweep(1.0, 1e40, 2), [](double I, int i, std::mt19937_64 &rng) {
                       const D3 l = atAngles(uniform(rng, 0.0, 1.5), uniform(rng, 0.0, 6.28));
                       const D3 v = atAngles(uniform(rng, 0.0, 1.5), uniform(rng, 0.0, 6.28));
                       return place(material(D3(0.1), D3(0.6), D3(0.4), 32.0), {directionalTowards(l, D3(I))},
                                    v, reflFor(i));
                   }});

    // cutoff towards 0°: p at γ = t·cutoff from the axis, t ∈ [0, 2) but |t − 1| ≥ 0.01 (the
    // boundary itself is a decision any precision may take either way); exponent 0, so inside
    // the output is 0.7·n·l = 0.7·cos γ. Local frame: p = 0, n = +z, the spot above at
    // (−tan γ, 0, 1) pointing straight down, so the ray to p makes angle γ with the axis.
    auto spotSample = [](double cutoffDeg, double gamma, double exponent) {
        Light sl;
        sl.type = LightType::Spot;
        sl.position = D3(-std::tan(gamma), 0.0, 1.0);
        sl.direction = D3(0, 0, -1);
        sl.cutoffDeg = cutoffDeg;
        sl.exponent = exponent;
        return place(material(D3(0), D3(0.7), D3(0), 1.0), {sl}, D3(0, 0, 1), Reflection::Phong);
    };
    auto tForIndex = [](int i) {
        const double t = (i % 200) / 100.0;  // 0 .. 1.99
        return std::abs(t - 1.0) < 0.01 ? t + 0.02 : t;
    };
    out.push_back(
        {"cutoff", logSweep(10.0, 1e-10, 4), [spotSample, tForIndex](double c, int i, std::mt19937_64 &) {
             const double gamma = tForIndex(i) * c * std::numbers::pi / 180.0;
             return spotSample(c, gamma, 0.0);
         }});
    // cutoff towards 180° (value δ = 180° − cutoff): the dark cone is the δ-cone around −s.
    // Local frame: p = 0, s = +x, the ray light → p is u at angle π − t·δ from s; the light
    // sits at −u and the normal faces it (n = v = −u, n·l = 1), so inside gives 0.7.
    out.push_back(
        {"cutoff_180_minus", logSweep(10.0, 1e-10, 4), [tForIndex](double delta, int i, std::mt19937_64 &) {
             const double g = std::numbers::pi - tForIndex(i) * delta * std::numbers::pi / 180.0;
             const D3 u(std::cos(g), 0.0, std::sin(g));
             Light sl;
             sl.type = LightType::Spot;
             sl.position = kOrigin + kTurn(-u);
             sl.direction = kTurn(D3(1, 0, 0));
             sl.cutoffDeg = 180.0 - delta;
             PrecisionSample s;
             s.m = material(D3(0), D3(0.7), D3(0), 1.0);
             s.p = kOrigin;
             s.n = kTurn(-u);
             s.v = s.n;
             s.lights = {sl};
             return s;
         }});

    // spot exponent: p within ±3 lobe widths (1/√e) of the axis, cutoff 90°.
    out.push_back({"exponent", logSweep(1.0, 1e12, 4), [spotSample](double e, int, std::mt19937_64 &rng) {
                       const double gamma = std::abs(uniform(rng, 0.0, 3.0)) / std::sqrt(e);
                       return spotSample(90.0, std::min(gamma, 1.4), e);
                   }});

    // grazing light: l at angle g above the tangent plane, v anywhere in the upper hemisphere.
    out.push_back({"grazing_light", logSweep(0.1, 1e-12, 4), [pi](double g, int i, std::mt19937_64 &rng) {
                       const D3 l = atAngles(pi / 2 - g, uniform(rng, 0.0, 6.28));
                       const D3 v = atAngles(uniform(rng, 0.0, 1.5), uniform(rng, 0.0, 6.28));
                       return place(material(D3(0), D3(0.7), D3(0.3), 4.0), {directionalTowards(l)}, v,
                                    reflFor(i));
                   }});

    // grazing view: v at angle g above the tangent plane, light in front.
    out.push_back({"grazing_view", logSweep(0.1, 1e-12, 4), [pi](double g, int i, std::mt19937_64 &rng) {
                       const D3 l = atAngles(uniform(rng, 0.0, 1.2), uniform(rng, 0.0, 6.28));
                       const D3 v = atAngles(pi / 2 - g, uniform(rng, 0.0, 6.28));
                       return place(material(D3(0), D3(0.7), D3(0.3), 4.0), {directionalTowards(l)}, v,
                                    reflFor(i));
                   }});
    return out;
}

}  // namespace core
