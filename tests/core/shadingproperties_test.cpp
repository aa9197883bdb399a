// Property-based tests of the shading equation (rapidcheck): random parameter sets, half of
// every parameter drawn from a list of extremes (0, 1e-6, 1, 1e3, 1e6, huge distances, grazing
// angles, degenerate vectors), the other half uniform. For Phong and Blinn-Phong, in double and
// in float, every term is finite, non-negative and within its analytic bound (before clamping):
//   ambient  ≤ Σ_ambient ka ⊙ I
//   diffuse  ≤ Σ_others  f_att · (kd ⊙ I)        (f_spot ≤ 1, n·l ≤ 1)
//   specular ≤ Σ_others  f_att · (ks ⊙ I)        (f_spot ≤ 1, cos^α ≤ 1)
// with f_att = min(1/(a + b·d + c·d²), 1e12) recomputed here in long double from the positions
// each precision actually saw. 2 × 50,000 parameter sets per run (1e5 in total, plus 20,000 for attenuation).
#include "core/model/phongshading.h"

#include <gtest/gtest.h>

#ifdef PHONG_HAVE_RAPIDCHECK
#include <rapidcheck.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <ostream>
#include <sstream>
#include <vector>

namespace {

using D3 = glm::dvec3;
using core::Light;
using core::LightType;
using core::Reflection;

constexpr int kCasesPerProperty = 50000;

/// Uniform in [lo, hi), independent of rapidcheck's growing size parameter.
rc::Gen<double> uniform(double lo, double hi)
{
    return rc::gen::map(
        rc::gen::resize(100, rc::gen::inRange<std::int64_t>(0, std::int64_t(1) << 40)),
        [lo, hi](std::int64_t x) { return lo + (hi - lo) * double(x) / double(std::int64_t(1) << 40); });
}

/// Half from the list of extremes, half uniform in [lo, hi).
rc::Gen<double> extremeOr(std::vector<double> extremes, double lo, double hi)
{
    return rc::gen::weightedOneOf<double>({{1, rc::gen::elementOf(extremes)}, {1, uniform(lo, hi)}});
}

/// A unit vector, uniform on the sphere.
D3 unitVector()
{
    const double z = *uniform(-1.0, 1.0);
    const double phi = *uniform(0.0, 2.0 * std::numbers::pi);
    const double s = std::sqrt(std::max(0.0, 1.0 - z * z));
    return {s * std::cos(phi), s * std::sin(phi), z};
}

/// A vector with weight on the degenerate and grazing cases relative to `n`:
/// zero, exactly in n's tangent plane, 1e-6 or 1e-12 rad off it (either side), else uniform.
D3 directionNear(D3 n)
{
    const int kind = *rc::gen::inRange(0, 8);
    if (kind == 0)
        return D3(0.0);
    if (kind >= 5 || glm::dot(n, n) == 0.0)
        return unitVector();
    D3 t = glm::cross(n, unitVector());
    if (glm::dot(t, t) < 1e-12)
        return unitVector();
    t = glm::normalize(t);
    const double off = kind == 1 ? 0.0 : kind == 2 ? 1e-6 : kind == 3 ? -1e-6 : 1e-12;
    return glm::normalize(std::cos(off) * t + std::sin(off) * glm::normalize(n));
}

struct Case
{
    core::Material m;
    std::vector<Light> lights;
    D3 p {0.0}, n {0, 0, 1}, v {0, 0, 1};
};

std::ostream &operator<<(std::ostream &os, const D3 &x)
{
    return os << '(' << x.x << ", " << x.y << ", " << x.z << ')';
}

std::ostream &operator<<(std::ostream &os, const Case &c)
{
    os.precision(17);
    os << "ka=" << c.m.ka << " kd=" << c.m.kd << " ks=" << c.m.ks << " alpha=" << c.m.shininess
       << " p=" << c.p << " n=" << c.n << " v=" << c.v << '\n';
    for (const Light &l : c.lights)
        os << "  light type=" << int(l.type) << " I=" << l.intensity << " pos=" << l.position
           << " dir=" << l.direction << " att=" << l.attenuation << " cutoff=" << l.cutoffDeg
           << " exp=" << l.exponent << '\n';
    return os;
}

rc::Gen<Case> genCase()
{
    return rc::gen::exec([] {
        const auto coef = extremeOr({0.0, 1e-6, 1.0, 3.0, 10.0}, 0.0, 1.0);
        const auto intensity = extremeOr({0.0, 1e-6, 1.0, 1e3, 1e6}, 0.0, 2.0);
        Case c;
        c.m.ka = D3(*coef, *coef, *coef);
        c.m.kd = D3(*coef, *coef, *coef);
        c.m.ks = D3(*coef, *coef, *coef);
        c.m.shininess = *extremeOr({0.0, 1e-6, 1.0, 1e3, 1e4, 1e6}, 0.0, 200.0);
        c.p = *rc::gen::weightedOneOf<D3>(
            {{1, rc::gen::just(D3(0.0))},
             {3, rc::gen::exec([] { return D3(*uniform(-2, 2), *uniform(-2, 2), *uniform(-2, 2)); })}});
        c.n = *rc::gen::inRange(0, 10) == 0 ? D3(0.0) : unitVector();
        c.v = directionNear(c.n);
        const int count = *rc::gen::inRange(1, 5);
        for (int i = 0; i < count; ++i) {
            Light l;
            l.type = LightType(*rc::gen::inRange(0, 4));
            l.intensity = D3(*intensity, *intensity, *intensity);
            const double dist = *extremeOr({0.0, 1e-30, 1e-6, 1.0, 1e3, 1e6, 1e20}, 0.0, 10.0);
            // The light's direction from p: often grazing or behind relative to n.
            // (a zero direction puts the light exactly at p, another extreme)
            l.position = c.p + dist * core::safeNormalize(directionNear(c.n));
            l.direction = *rc::gen::inRange(0, 10) == 0 ? D3(0.0) : unitVector();
            if (*rc::gen::inRange(0, 2) == 0 && l.type == LightType::Spot)
                l.direction = c.p - l.position;  // aimed at p (toEval normalizes; 0 if at p)
            l.attenuation = *rc::gen::weightedOneOf<D3>(
                {{2, rc::gen::just(D3(1, 0, 0))},
                 {1, rc::gen::just(D3(0, 0, 1))},
                 {1, rc::gen::just(D3(1e-20, 0, 0))},
                 {1, rc::gen::just(D3(0, 1e-6, 0))},
                 {1, rc::gen::just(D3(0, 1e-30, 1e-30))},
                 {2, rc::gen::exec([] { return D3(*uniform(0, 2), *uniform(0, 1), *uniform(0, 1)); })}});
            if (l.attenuation == D3(0.0))
                l.attenuation = D3(1, 0, 0);
            l.cutoffDeg = *extremeOr({0.0, 1e-4, 90.0, 120.0, 179.9, 180.0}, 0.0, 180.0);
            l.exponent = *extremeOr({0.0, 1.0, 1e4}, 0.0, 100.0);
            c.lights.push_back(l);
        }
        return c;
    });
}

struct Bound
{
    D3 ambient {0.0}, diffuse {0.0}, specular {0.0};
};

/// The analytic bounds of the header comment, from the inputs as precision T sees them.
template<typename T>
Bound boundsFor(const Case &c)
{
    auto seen = [](D3 x) { return glm::vec<3, long double>(core::V3<T>(x)); };
    Bound b;
    const auto ka = seen(c.m.ka), kd = seen(c.m.kd), ks = seen(c.m.ks);
    for (const Light &l : c.lights) {
        const auto I = seen(l.intensity);
        if (l.type == LightType::Ambient) {
            b.ambient += D3(ka * I);
            continue;
        }
        long double fatt = 1.0L;
        if (l.type != LightType::Directional) {
            const auto d3 = seen(l.position) - seen(c.p);
            const long double d = std::sqrt(d3.x * d3.x + d3.y * d3.y + d3.z * d3.z);
            const auto abc = seen(l.attenuation);
            const long double denom = abc.x + abc.y * d + abc.z * d * d;
            fatt = std::min(1.0L / denom, (long double)core::kMaxAttenuation);
        }
        b.diffuse += D3(fatt * kd * I);
        b.specular += D3(fatt * ks * I);
    }
    return b;
}

template<typename T>
core::Terms<T> evaluate(const Case &c, Reflection refl)
{
    std::vector<core::LightT<T>> lights;
    for (const Light &l : c.lights)
        lights.push_back(core::toEval<T>(l));
    return core::shade(core::toEval<T>(c.m), lights, core::V3<T>(c.p), core::V3<T>(c.n), core::V3<T>(c.v),
                       refl);
}

/// Every channel of `got` finite, ≥ 0 and ≤ bound·(1 + rel) + abs.
template<typename T>
void assertWithin(const core::V3<T> &got, const D3 &bound, double rel, const char *what)
{
    for (int i = 0; i < 3; ++i) {
        RC_ASSERT(std::isfinite(got[i]));
        RC_ASSERT(got[i] >= T(0));
        // Absolute slack of a few subnormal steps of T: below FLT_MIN a float keeps fewer
        // significant bits, so a relative tolerance alone fails there (seen: 6.3723e-41 against
        // a bound of 6.3722e-41, one step of 1.4e-45 being 2.2e-5 of the value).
        const double slack = 4.0 * double(std::numeric_limits<T>::denorm_min()) + 1e-300;
        if (!(double(got[i]) <= bound[i] * (1.0 + rel) + slack)) {
            std::ostringstream ss;
            ss.precision(17);
            ss << what << " channel " << i << " = " << double(got[i]) << " exceeds bound " << bound[i];
            RC_FAIL(ss.str());
        }
    }
}

void checkShadingIsFiniteAndBounded(Reflection refl)
{
    const auto c = *genCase();
    const auto d = evaluate<double>(c, refl);
    const Bound bd = boundsFor<double>(c);
    assertWithin(d.ambient, bd.ambient, 1e-12, "double ambient");
    assertWithin(d.diffuse, bd.diffuse, 1e-9, "double diffuse");
    assertWithin(d.specular, bd.specular, 1e-9, "double specular");
    const auto f = evaluate<float>(c, refl);
    const Bound bf = boundsFor<float>(c);
    assertWithin(f.ambient, bf.ambient, 1e-5, "float ambient");
    assertWithin(f.diffuse, bf.diffuse, 1e-5, "float diffuse");
    assertWithin(f.specular, bf.specular, 1e-5, "float specular");
    // The clamped outputs are in [0, 1] in both precisions (clamp01 maps NaN to 0, but there is
    // none: checked above).
    for (int i = 0; i < 3; ++i) {
        const double od = core::clamp01(d.sum()[i]), of = core::clamp01(double(f.sum()[i]));
        RC_ASSERT(od >= 0.0 && od <= 1.0 && of >= 0.0 && of <= 1.0);
    }
    RC_CLASSIFY(d.diffuse.x > 0.0, "lit");
}

/// rc::check with an explicit number of cases; the seed and other parameters still come from
/// RC_PARAMS, so a failure reported by rapidcheck can be reproduced.
template<typename Testable>
void checkCases(int cases, Testable &&testable)
{
    auto params = rc::detail::configuration().testParams;
    params.maxSuccess = cases;
    const auto *info = ::testing::UnitTest::GetInstance()->current_test_info();
    rc::detail::TestMetadata metadata;
    metadata.id = std::string(info->test_suite_name()) + "/" + info->name();
    metadata.description = info->name();
    const auto result = rc::detail::checkTestable(std::forward<Testable>(testable), metadata, params);
    if (!result.template is<rc::detail::SuccessResult>()) {
        std::ostringstream ss;
        rc::detail::printResultMessage(result, ss);
        FAIL() << ss.str();
    } else {
        const auto success = result.template get<rc::detail::SuccessResult>();
        EXPECT_EQ(success.numSuccess, cases);
    }
}

TEST(ShadingProperties, phongIsFiniteNonNegativeAndWithinBoundsAtExtremes)
{
    checkCases(kCasesPerProperty, [] { checkShadingIsFiniteAndBounded(Reflection::Phong); });
}

TEST(ShadingProperties, blinnPhongIsFiniteNonNegativeAndWithinBoundsAtExtremes)
{
    checkCases(kCasesPerProperty, [] { checkShadingIsFiniteAndBounded(Reflection::BlinnPhong); });
}

TEST(ShadingProperties, attenuationIsFiniteMonotoneAndCapped)
{
    // f_att is finite, in (0, 1e12], and does not grow with d, for every a, b, c ≥ 0 (not all 0).
    checkCases(20000, [] {
        const auto part = extremeOr({0.0, 1e-30, 1e-6, 1.0, 1e6}, 0.0, 2.0);
        D3 abc(*part, *part, *part);
        if (abc == D3(0.0))
            abc.x = 1.0;
        const double d1 = *extremeOr({0.0, 1e-30, 1e-6, 1.0, 1e20, 1e200}, 0.0, 100.0);
        const double d2 = d1 + *extremeOr({0.0, 1e-6, 1.0, 1e20}, 0.0, 100.0);
        const double f1 = core::attenuationFactor(abc, d1), f2 = core::attenuationFactor(abc, d2);
        RC_ASSERT(std::isfinite(f1) && f1 >= 0.0 && f1 <= core::kMaxAttenuation);
        RC_ASSERT(f2 <= f1);
        const float ff = core::attenuationFactor(glm::vec3(abc), float(d1));
        RC_ASSERT(std::isfinite(ff) && ff >= 0.0f && ff <= float(core::kMaxAttenuation));
    });
}

}  // namespace

#else

TEST(ShadingProperties, needsRapidcheck)
{
    GTEST_SKIP() << "rapidcheck not found at configure time";
}

#endif
