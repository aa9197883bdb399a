#include "core/cpu/shadows.h"

#include "core/cpu/builtinhits.h"
#include "core/model/phongshading.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

// CONTRACT §4 visibility. Every castsShadows object is an occluder with a world bounding
// sphere (the cull test: cost grows with the occluders whose bound meets the light's cone or
// segment, not with the scene). Builtins are intersected analytically in object space; File
// meshes go through one Embree scene of their own (core::TriangleRays::occluded).
//
// The start point: a ray from p on object `self` must not count p itself. A sphere's start root
// is the one near 0, so its other root q/a (the chord) is the hit; a plane cannot be met again;
// a cube's other slab root is the hit; a mesh ray starts at tnear = 1e-5 · (|p|∞ + the mesh's
// size) (Embree is float; its own error is ~1e-7 of the coordinates).
//
// Finite lights (R > 0, θ > 0): the light's cone C (half-angle α around l) against
//   - round spheres wholly nearer than the light (|c − p| + r ≤ d − R): a cap;
//   - the object p lies on, when it is convex (sphere, cube) and apart from the light: the
//     half-space ω·n < 0 of its tangent plane, a cap of half-angle π/2;
// one cap → the closed form for two intersecting caps; several caps → exact along every
// meridian of C (union of θ-intervals, ∫ sin θ dθ) and the midpoint rule over the azimuth.
// Anything else (meshes, cubes and planes in the cone, ellipsoids, a sphere that reaches past
// the light's near side, a light touching the object p is on) → stratified sampling of C.

namespace core {

namespace {

constexpr double kPi = std::numbers::pi;
/// The measured error law of the sampled path (docs/shadows.md): |V_N − V| ≤ this / N^¾.
constexpr double kSpiralErrorScale = 1.0;

double clampUnit(double x)
{
    return std::clamp(x, -1.0, 1.0);
}

/// An orthonormal basis (e1, e2) perpendicular to the unit vector a (Duff et al. 2017).
void basis(const Vec3 &a, Vec3 &e1, Vec3 &e2)
{
    const double s = std::copysign(1.0, a.z);
    const double g = -1.0 / (s + a.z);
    const double h = a.x * a.y * g;
    e1 = Vec3(1.0 + s * a.x * a.x * g, s * h, -s * a.x);
    e2 = Vec3(h, s + a.y * a.y * g, -a.y);
}

struct Cap
{
    Vec3 c;       ///< unit centre
    double beta;  ///< half-angle
};

}  // namespace

double capSolidAngle(double a)
{
    const double s = std::sin(0.5 * std::clamp(a, 0.0, kPi));
    return 4.0 * kPi * s * s;
}

double capIntersectionSolidAngle(double a1, double a2, double g)
{
    a1 = std::clamp(a1, 0.0, kPi);
    a2 = std::clamp(a2, 0.0, kPi);
    g = std::clamp(g, 0.0, kPi);
    if (g >= a1 + a2)
        return 0.0;  // apart
    if (g + std::min(a1, a2) <= std::max(a1, a2))
        return capSolidAngle(std::min(a1, a2));  // one inside the other
    if (a1 + a2 + g >= 2.0 * kPi)                // the complements are apart: Ω1 + Ω2 − 4π
        return capSolidAngle(a1) + capSolidAngle(a2) - 4.0 * kPi;
    const double c1 = std::cos(a1), c2 = std::cos(a2), cg = std::cos(g);
    const double s1 = std::sin(a1), s2 = std::sin(a2), sg = std::sin(g);
    const double t0 = std::acos(clampUnit((cg - c1 * c2) / (s1 * s2)));
    const double t1 = std::acos(clampUnit((c2 - cg * c1) / (sg * s1)));
    const double t2 = std::acos(clampUnit((c1 - cg * c2) / (sg * s2)));
    const double omega = 2.0 * (kPi - t0 - c1 * t1 - c2 * t2);
    return std::clamp(omega, 0.0, capSolidAngle(std::min(a1, a2)));
}

struct ShadowTracer::Occluder
{
    GeometryKind kind = GeometryKind::Sphere;
    int objectIndex = -1;
    glm::dmat4 inv {1.0};
    glm::dmat3 invLinear {1.0};
    Vec3 centre {0.0};  ///< world bounding sphere
    double boundRadius = 0.0;
    bool round = false;  ///< a sphere scaled uniformly: a world sphere (centre, boundRadius)
    bool convex = true;  ///< sphere, ellipsoid, cube: the tangent-plane rule applies to self
    /// Plane: its one plane (either side separates). Cube: its six face planes, outward. Unit
    /// world normal and offset (n·x = offset on the plane).
    int planeCount = 0;
    Vec3 planeN[6];
    double planeD[6] = {};
};

struct ShadowTracer::Cone
{
    Vec3 p {0.0};
    Vec3 a {0.0};              ///< unit axis, towards the light's centre
    double alpha = 0.0;        ///< half-angle
    double oneMinusCos = 0.0;  ///< 1 − cos α, as 2 sin²(α/2)
    double d = HUGE_VAL;       ///< distance to the light's centre (inf: directional)
    double R = 0.0;
    Vec3 n {0.0};  ///< the self normal
    bool directional = false;

    /// The segment length along unit ω in C: to the light sphere's nearer intersection.
    double reach(const Vec3 &w) const
    {
        if (directional)
            return HUGE_VAL;
        const double ct = glm::dot(w, a);
        const Vec3 perp = w - ct * a;
        const double st2 = glm::dot(perp, perp);
        const double under = std::max(0.0, (R - d * std::sqrt(st2)) * (R + d * std::sqrt(st2)));
        return std::max(0.0, d * ct - std::sqrt(under));
    }
};

ShadowTracer::ShadowTracer(const Scene &scene, const std::vector<Mesh> *meshes)
{
    for (size_t i = 0; i < scene.objects.size(); ++i) {
        const Object &object = scene.objects[i];
        if (!object.castsShadows)
            continue;
        Transform tf = object.transform;
        if (object.geometry.kind == GeometryKind::Plane && tf.scale.y == 0.0)
            tf.scale.y = 1.0;  // as the renderer: the same square
        const glm::dmat4 model = modelMatrix(tf);
        const double det = glm::determinant(glm::dmat3(model));
        if (!(std::abs(det) > 1e-300) || !std::isfinite(det))
            continue;  // the renderer does not see it either
        Occluder o;
        o.kind = object.geometry.kind;
        o.objectIndex = int(i);
        if (o.kind != GeometryKind::File) {
            o.inv = glm::inverse(model);
            o.invLinear = glm::dmat3(o.inv);
            o.centre = Vec3(model[3]);
            const glm::dmat3 lin(model);
            const double sx = glm::length(lin[0]), sy = glm::length(lin[1]), sz = glm::length(lin[2]);
            if (o.kind == GeometryKind::Sphere) {
                o.boundRadius = std::max({sx, sy, sz});
                o.round = std::abs(sx - sy) <= 1e-12 * sx && std::abs(sx - sz) <= 1e-12 * sx;
            } else if (o.kind == GeometryKind::Plane) {
                o.boundRadius = std::sqrt(sx * sx + sz * sz);
            } else {
                o.boundRadius = std::sqrt(sx * sx + sy * sy + sz * sz);
            }
            o.convex = o.kind != GeometryKind::Plane;
            const glm::dmat3 nm = normalMatrix(model);
            auto addPlane = [&](const Vec3 &nObj, const Vec3 &pointObj) {
                const Vec3 nw = glm::normalize(nm * nObj);
                o.planeN[o.planeCount] = nw;
                o.planeD[o.planeCount] = glm::dot(nw, Vec3(model * glm::dvec4(pointObj, 1.0)));
                ++o.planeCount;
            };
            if (o.kind == GeometryKind::Plane)
                addPlane(Vec3(0, 1, 0), Vec3(0.0));
            else if (o.kind == GeometryKind::Cube)
                for (int k = 0; k < 3; ++k)
                    for (double sgn : {-1.0, 1.0}) {
                        Vec3 e(0.0);
                        e[k] = sgn;
                        addPlane(e, e);
                    }
            m_occluders.push_back(o);
            continue;
        }
        if (!meshes || i >= meshes->size() || (*meshes)[i].positions.empty())
            continue;
        const Mesh &mesh = (*meshes)[i];
        std::vector<glm::vec3> world;
        world.reserve(mesh.positions.size());
        Vec3 lo(HUGE_VAL), hi(-HUGE_VAL);
        for (const glm::vec3 &v : mesh.positions) {
            const Vec3 w = Vec3(model * glm::dvec4(Vec3(v), 1.0));
            world.emplace_back(w);
            lo = glm::min(lo, w);
            hi = glm::max(hi, w);
        }
        std::vector<unsigned> tris;
        for (size_t k = 0; k + 2 < mesh.indices.size(); k += 3)
            if (mesh.indices[k] < world.size() && mesh.indices[k + 1] < world.size() &&
                mesh.indices[k + 2] < world.size())
                tris.insert(tris.end(), {mesh.indices[k], mesh.indices[k + 1], mesh.indices[k + 2]});
        if (tris.empty())
            continue;
        if (!m_meshRays)
            m_meshRays = std::make_unique<TriangleRays>();
        if (!m_meshRays->add(m_meshCount, world, tris))
            continue;
        ++m_meshCount;
        m_meshExtent = std::max({m_meshExtent, glm::length(lo), glm::length(hi)});
        o.centre = 0.5 * (lo + hi);
        o.boundRadius = 0.5 * glm::length(hi - lo) * (1.0 + 1e-6);
        o.convex = false;
        m_occluders.push_back(o);
    }
    if (m_meshRays)
        m_meshRays->commit();
}

ShadowTracer::~ShadowTracer() = default;

bool ShadowTracer::meshesOccluded(const Vec3 &p, const Vec3 &w, double tMax) const
{
    if (!m_meshRays || m_meshRays->empty())
        return false;
    const double eps = 1e-5 * (std::max({std::abs(p.x), std::abs(p.y), std::abs(p.z)}) + m_meshExtent);
    if (!(tMax > eps))
        return false;
    const float tfar = std::isfinite(tMax) ? float(tMax - eps) : std::numeric_limits<float>::infinity();
    return m_meshRays->occluded(glm::vec3(p), glm::vec3(w), float(eps), tfar);
}

bool ShadowTracer::occludedBy(int index, const Vec3 &p, const Vec3 &w, double tMax, int self) const
{
    const Occluder &o = m_occluders[size_t(index)];
    if (o.kind == GeometryKind::File)
        return meshesOccluded(p, w, tMax);
    const Vec3 op = Vec3(o.inv * glm::dvec4(p, 1.0));
    const Vec3 od = o.invLinear * w;
    const bool isSelf = o.objectIndex == self;
    double t = 0.0;
    Vec3 n(0.0);
    switch (o.kind) {
    case GeometryKind::Sphere:
        return builtin::sphereRoot(op, od, tMax, isSelf, t);
    case GeometryKind::Plane:
        return builtin::planeRoot(op, od, tMax, isSelf, t);
    case GeometryKind::Cube:
        return builtin::cubeRoot(op, od, tMax, isSelf, t, n);
    case GeometryKind::File:
        break;
    }
    return false;
}

bool ShadowTracer::occluded(const Vec3 &p, const Vec3 &w, double tMax, int self) const
{
    bool meshesTried = false;
    for (size_t i = 0; i < m_occluders.size(); ++i) {
        const Occluder &o = m_occluders[i];
        // Cull: the bounding sphere against the segment (distance of its centre from it).
        const Vec3 v = o.centre - p;
        const double along = std::clamp(glm::dot(v, w), 0.0, tMax);
        const Vec3 off = v - along * w;
        if (glm::dot(off, off) > o.boundRadius * o.boundRadius * (1.0 + 1e-9) + 1e-300)
            continue;
        if (o.kind == GeometryKind::File) {
            if (meshesTried)
                continue;
            meshesTried = true;
        }
        if (occludedBy(int(i), p, w, tMax, self))
            return true;
    }
    return false;
}

namespace {

/// Whether a plane through which no segment from p to the light can pass separates them: p and
/// every point of the light (the sphere, or the cone of directions to infinity) on one side.
bool sameSide(const Vec3 &n, double offset, const ShadowTracer::Cone &cone, double sign)
{
    const double scale =
        std::max({std::abs(cone.p.x), std::abs(cone.p.y), std::abs(cone.p.z), std::abs(offset)});
    const double dp = sign * (glm::dot(n, cone.p) - offset);
    if (dp < -1e-12 * scale)
        return false;
    if (cone.directional)  // every direction of C points away: the angle of a to n ≤ π/2 − α
        return std::acos(clampUnit(sign * glm::dot(n, cone.a))) <= 0.5 * kPi - cone.alpha;
    const Vec3 centre = cone.p + cone.d * cone.a;
    return sign * (glm::dot(n, centre) - offset) >= cone.R;
}

}  // namespace

bool ShadowTracer::separated(const Occluder &o, const Cone &cone)
{
    if (o.kind == GeometryKind::Plane)
        return sameSide(o.planeN[0], o.planeD[0], cone, 1.0) ||
               sameSide(o.planeN[0], o.planeD[0], cone, -1.0);
    for (int k = 0; k < o.planeCount; ++k)  // a cube: p and the light beyond one face plane
        if (sameSide(o.planeN[k], o.planeD[k], cone, 1.0))
            return true;
    return false;
}

bool ShadowTracer::anyCandidate(const Cone &cone, int self, std::vector<int> &candidates) const
{
    candidates.clear();
    bool meshAdded = false;
    for (size_t i = 0; i < m_occluders.size(); ++i) {
        const Occluder &o = m_occluders[i];
        const Vec3 v = o.centre - cone.p;
        const double D = glm::length(v);
        const double r = o.boundRadius * (1.0 + 1e-9);
        if (!(D <= r) && o.objectIndex != self) {
            if (D - r > cone.d)
                continue;  // wholly beyond every point of the light the segments reach
            const double g = std::acos(clampUnit(glm::dot(v, cone.a) / D));
            if (g - std::asin(std::min(1.0, r / D)) > cone.alpha)
                continue;  // outside the cone
        }
        if (separated(o, cone))
            continue;
        if (o.kind == GeometryKind::File) {
            if (meshAdded)
                continue;
            meshAdded = true;
        }
        candidates.push_back(int(i));
    }
    return !candidates.empty();
}

int ShadowTracer::sampleCountFor(double tolerance)
{
    // docs/shadows.md: over the measured configurations the spiral's error stays below
    // kSpiralErrorScale / N^¾; N = (scale / tolerance)^(4/3), at least 16, at most 65536.
    const double tol = std::max(tolerance, 1e-7);
    const double n = std::ceil(std::pow(kSpiralErrorScale / tol, 4.0 / 3.0));
    return int(std::clamp(n, 16.0, 65536.0));
}

double ShadowTracer::sampleCone(const Cone &cone, const std::vector<int> &candidates, int self,
                                int count) const
{
    // Vogel's golden-angle spiral on the unit disc: point k at r² = (k + ½)/N, φ = k·golden
    // angle. Stratified in r² (each of the N annuli of equal area holds one point) and evenly
    // spread in φ; unlike a grid, no two points share a radius, so a boundary that is a
    // circle about the axis (a plane cutting the light, a centred occluder) is met with an
    // error below 1/N. The disc's equal areas are equal solid angles: 1 − cos θ = r²(1 − cos α).
    Vec3 e1, e2;
    basis(cone.a, e1, e2);
    const double golden = kPi * (3.0 - std::sqrt(5.0));
    int visible = 0;
    for (int k = 0; k < count; ++k) {
        const double r2 = (k + 0.5) / count;
        const double phi = golden * k;
        const double omc = r2 * cone.oneMinusCos;
        const double ct = 1.0 - omc;
        const double st = std::sqrt(std::max(0.0, omc * (2.0 - omc)));
        const Vec3 w = glm::normalize(ct * cone.a + st * (std::cos(phi) * e1 + std::sin(phi) * e2));
        const double tMax = cone.reach(w);
        bool blocked = false;
        for (int c : candidates)
            if (occludedBy(c, cone.p, w, tMax, self)) {
                blocked = true;
                break;
            }
        visible += blocked ? 0 : 1;
    }
    return double(visible) / double(count);
}

namespace {

/// The occluded solid angle of C by a union of caps: exact along each meridian θ ∈ [0, α] of C,
/// midpoint rule over K azimuth slices.
double azimuthalOccluded(const Vec3 &a, double alpha, const std::vector<Cap> &caps, int K)
{
    Vec3 e1, e2;
    basis(a, e1, e2);
    double sum = 0.0;
    std::vector<std::pair<double, double>> iv;
    for (int k = 0; k < K; ++k) {
        const double phi = 2.0 * kPi * (k + 0.5) / K;
        const Vec3 e = std::cos(phi) * e1 + std::sin(phi) * e2;
        iv.clear();
        for (const Cap &c : caps) {
            const double A = glm::dot(a, c.c), B = glm::dot(e, c.c);
            const double rho = std::hypot(A, B);
            const double cb = std::cos(c.beta);
            // ω(θ) = cos θ a + sin θ e is in the cap iff ρ cos(θ − ψ) ≥ cos β.
            if (rho <= 0.0) {
                if (cb <= 0.0)
                    iv.emplace_back(0.0, alpha);
                continue;
            }
            const double x = cb / rho;
            if (x > 1.0)
                continue;
            const double gamma = x < -1.0 ? kPi : std::acos(x);
            const double psi = std::atan2(B, A);
            for (double shift : {-2.0 * kPi, 0.0, 2.0 * kPi}) {
                const double lo = std::max(0.0, psi + shift - gamma),
                             hi = std::min(alpha, psi + shift + gamma);
                if (lo < hi)
                    iv.emplace_back(lo, hi);
            }
        }
        std::sort(iv.begin(), iv.end());
        double curLo = 0.0, curHi = -1.0;
        auto flush = [&] {
            if (curHi >
                curLo)  // ∫ sin θ dθ over [lo, hi] = cos lo − cos hi = 2 sin((hi+lo)/2) sin((hi−lo)/2)
                sum += 2.0 * std::sin(0.5 * (curHi + curLo)) * std::sin(0.5 * (curHi - curLo));
        };
        for (const auto &[lo, hi] : iv) {
            if (lo > curHi) {
                flush();
                curLo = lo;
                curHi = hi;
            } else {
                curHi = std::max(curHi, hi);
            }
        }
        flush();
    }
    return sum * (2.0 * kPi / K);
}

}  // namespace

double ShadowTracer::sampledVisibility(const Light &light, const Vec3 &p, const Vec3 &n, int self,
                                       int count) const
{
    Light l = light;
    l.shadows = true;
    VisibilityResult r;
    // Build the cone as visibility() does, then sample it whatever the occluders.
    const bool directional = l.type == LightType::Directional;
    Cone cone;
    cone.p = p;
    cone.n = n;
    cone.directional = directional;
    if (directional) {
        cone.a = -safeNormalize(l.direction);
        cone.alpha = glm::radians(0.5 * l.angularDiameterDeg);
    } else {
        const Vec3 toLight = l.position - p;
        cone.d = safeLength(toLight);
        cone.R = l.radius;
        if (!(cone.d > cone.R))
            return 1.0;
        cone.a = safeNormalize(toLight);
        cone.alpha = std::asin(cone.R / cone.d);
    }
    const double s = std::sin(0.5 * cone.alpha);
    cone.oneMinusCos = 2.0 * s * s;
    std::vector<int> candidates;
    if (!anyCandidate(cone, self, candidates))
        return 1.0;
    return sampleCone(cone, candidates, self, count);
}

VisibilityResult ShadowTracer::visibility(const Light &light, const Vec3 &p, const Vec3 &n, int self,
                                          double tolerance) const
{
    VisibilityResult out;
    if (!light.shadows || light.type == LightType::Ambient)
        return out;
    const bool directional = light.type == LightType::Directional;
    Cone cone;
    cone.p = p;
    cone.n = n;
    cone.directional = directional;
    if (directional) {
        cone.a = -safeNormalize(light.direction);
        cone.alpha = glm::radians(0.5 * std::clamp(light.angularDiameterDeg, 0.0, 90.0));
    } else {
        const Vec3 toLight = light.position - p;
        cone.d = safeLength(toLight);
        cone.R = std::max(0.0, light.radius);
        cone.a = safeNormalize(toLight);
        if (cone.R > 0.0 && !(cone.d > cone.R)) {
            out.method = VisibilityMethod::NoOccluder;  // d ≤ R: V = 1 (CONTRACT §4)
            return out;
        }
        cone.alpha = cone.R > 0.0 ? std::asin(cone.R / cone.d) : 0.0;
    }
    if (cone.a == Vec3(0.0)) {
        out.method = VisibilityMethod::NoOccluder;  // the light at p: no direction to block
        return out;
    }
    if (cone.alpha == 0.0) {  // hard shadow: one segment
        out.method = VisibilityMethod::Segment;
        out.samples = 1;
        out.v = occluded(p, cone.a, directional ? HUGE_VAL : cone.d, self) ? 0.0 : 1.0;
        return out;
    }
    const double s = std::sin(0.5 * cone.alpha);
    cone.oneMinusCos = 2.0 * s * s;

    std::vector<int> candidates;
    if (!anyCandidate(cone, self, candidates)) {
        out.method = VisibilityMethod::NoOccluder;
        return out;
    }
    // Closed forms: every candidate must be a cap of directions (see the top of the file).
    std::vector<Cap> caps;
    bool capsOnly = true;
    for (int c : candidates) {
        const Occluder &o = m_occluders[size_t(c)];
        if (o.objectIndex == self) {
            // A convex body apart from the light hides exactly the directions entering it.
            const bool apart =
                directional || glm::length(light.position - o.centre) >= cone.R + o.boundRadius;
            if (o.kind == GeometryKind::Plane)
                continue;  // never met again from a point on it
            if (o.convex && apart && glm::dot(n, n) > 0.5) {
                const double g = std::acos(clampUnit(glm::dot(-n, cone.a)));
                if (g < 0.5 * kPi + cone.alpha)  // else the cone lies wholly above the tangent plane
                    caps.push_back({-n, 0.5 * kPi});
                continue;
            }
            capsOnly = false;
            break;
        }
        const Vec3 v = o.centre - p;
        const double D = glm::length(v);
        const double r = o.boundRadius;
        if (o.round && D > r && (directional || D + r <= cone.d - cone.R)) {
            caps.push_back({v / D, std::asin(r / D)});
            continue;
        }
        capsOnly = false;
        break;
    }
    if (capsOnly) {
        const double omegaC = capSolidAngle(cone.alpha);
        if (caps.empty()) {
            out.method = VisibilityMethod::NoOccluder;
            return out;
        }
        if (caps.size() == 1) {
            const double g = std::acos(clampUnit(glm::dot(caps[0].c, cone.a)));
            out.method = VisibilityMethod::ClosedForm;
            out.v =
                std::clamp(1.0 - capIntersectionSolidAngle(cone.alpha, caps[0].beta, g) / omegaC, 0.0, 1.0);
            return out;
        }
        // Several caps: exact per meridian, midpoint over the azimuth (error ~ K⁻², docs/shadows.md).
        const int K = std::clamp(int(std::ceil(4.0 / std::sqrt(std::max(tolerance, 1e-8)))), 64, 4096);
        out.method = VisibilityMethod::Azimuthal;
        out.samples = K;
        out.v = std::clamp(1.0 - azimuthalOccluded(cone.a, cone.alpha, caps, K) / omegaC, 0.0, 1.0);
        return out;
    }
    out.method = VisibilityMethod::Sampled;
    out.samples = sampleCountFor(tolerance);
    out.v = sampleCone(cone, candidates, self, out.samples);
    return out;
}

}  // namespace core
