#include "core/cpu/shadows.h"

#include "core/cpu/builtinhits.h"
#include "core/model/geometry.h"
#include "core/model/lighttypes.h"
#include "core/model/phongshading.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <string>

// CONTRACT §4 visibility. Every castsShadows object is an occluder with a world bounding
// sphere, and a tree of spheres over them answers segments and cones (cost grows with the
// occluders whose bound meets the light's cone or segment, not with the scene). Builtins are
// intersected analytically in object space; File meshes go through one Embree scene of their
// own (core::TriangleRays::occluded).
//
// The start point: a ray from p on object `self` must not count p itself. A sphere's start root
// is the one near 0, so its other root q/a (the chord) is the hit; a plane cannot be met again;
// a cube's other slab root is the hit; a mesh ray starts at TriangleRays::startOffset, 1e-5 ·
// (|p − o|∞ + the meshes' size) about the meshes' own origin o (Embree is float; its own error
// is ~1e-7 of those coordinates, whatever the distance of the scene from the world's origin).
//
// Finite lights (R > 0, θ > 0): the light's cone C (half-angle α around l) against regions of
// directions, for occluders wholly on p's side of the plane (x − p)·l = d − R bounding the light:
//   - round spheres: a cap;
//   - cubes and planes' squares: the cone over them, the hemispheres through p and their
//     silhouette edges;
//   - the object p lies on, when it is convex (sphere, cube) and apart from the light: the
//     half-space ω·n < 0 of its tangent plane, a cap of half-angle π/2;
//   - ellipsoids: an elliptic cone, per meridian a quadratic in tan θ;
// one cap → the closed form for two intersecting caps; hemispheres only → the disc clipped by
// lines in the gnomonic plane, in closed form (discConvexSolidAngle), several regions by
// inclusion–exclusion; caps among several → exact along every meridian of C (union of
// θ-intervals, ∫ sin θ dθ) and the midpoint rule over the azimuth (also for an ellipsoid). Anything
// else (meshes, a body reaching past the light's near side, a light touching the object p is on)
// → stratified sampling of C.

namespace core {

namespace {

/// The measured error law of the sampled path (docs/shadows.md): |V_N − V| ≤ this / N^¾.
constexpr double kSpiralErrorScale = 1.0;

double clampUnit(double x)
{
    return std::clamp(x, -1.0, 1.0);
}

/// How the sampled path asks Embree for the meshes' rays: PHONG_MESH_SHADOW_RAYS = 1 (one
/// rtcOccluded1 per ray), 1M (one rtcOccluded1M stream), 4, 8 or 16 (packets); the default is
/// the fastest measured (docs/performance.md, "Embree packets"). Read once.
TriangleRays::Batch meshBatch()
{
    static const TriangleRays::Batch batch = [] {
        const char *env = std::getenv("PHONG_MESH_SHADOW_RAYS");
        const std::string v = env ? env : "";
        if (v == "1")
            return TriangleRays::Batch::Single;
        if (v == "1M")
            return TriangleRays::Batch::Stream;
        if (v == "4")
            return TriangleRays::Batch::Packet4;
        if (v == "16")
            return TriangleRays::Batch::Packet16;
        if (v == "8")
            return TriangleRays::Batch::Packet8;
        return TriangleRays::Batch::Stream;
    }();
    return batch;
}

struct Cap
{
    Vec3 c;       ///< unit centre
    double beta;  ///< half-angle
};

/// A convex set of directions an occluder hides from p: a cap, or the cone over a convex
/// polygon or polyhedron, the intersection of the hemispheres N_i·ω ≥ 0 (no N: every direction,
/// p inside the body). The tangent plane of the convex body p lies on is the cap of half-angle
/// π/2 around −n, also the one hemisphere N = −n (`halfSpace`).
struct Region
{
    static constexpr int kMaxPlanes = 8;  ///< a cube's silhouette has at most 6 edges
    bool cap = false;
    bool halfSpace = false;  ///< a cap of half-angle π/2: N[0] = its centre, count = 1
    /// An ellipsoid M·(unit sphere) + c: the directions ω whose ray from p meets it, i.e. whose
    /// u = M⁻¹ω from pObj = M⁻¹(p − c) meets the unit sphere (an elliptic cone; per meridian only).
    bool quadric = false;
    glm::dmat3 invLinear {1.0};
    Vec3 pObj {0.0};
    Cap c {};
    int count = 0;
    Vec3 N[kMaxPlanes];
};

/// Ω(D ∩ Q): D the disc |x| ≤ ρ of the gnomonic plane (the cone C of half-angle α, ρ = tan α,
/// ω ∝ a + x e1 + y e2), Q the intersection of the half-planes c0 + cx·x + cy·y ≥ 0 (the
/// hemispheres N·ω ≥ 0 seen in that plane: great circles are lines). The solid angle is
/// ∫∫ dx dy / (1 + x² + y²)^{3/2} = ∮ (1 − 1/√(1 + r²)) dφ around the boundary (Green; the form
/// is smooth at the origin), which is closed form on both kinds of boundary piece:
///   - an arc of the circle r = ρ: (1 − cos α)·Δφ;
///   - a segment on the line at signed distance H from the origin, X(t) = F + t·u, r² = H² + t²:
///     dφ = H dt/(H² + t²), and ∫ (1 − 1/√(1 + H² + t²)) dφ = [atan(t/H) − atan(t/(H·S))] with
///     S = √(1 + H² + t²), i.e. [atan(t·H·(S − 1)/(H²·S + t²))] (one atan: both terms have the
///     sign of t·H; 0 for a segment through the origin).
/// Q is clipped from the square |x|, |y| ≤ 2ρ (its sides lie outside D, so they only turn into
/// arcs).
double discConvexSolidAngle(const glm::dvec3 *halfPlanes, int count, double rho, double oneMinusCos)
{
    using P2 = glm::dvec2;
    constexpr int kMax = 4 + 64;
    P2 buf[2][kMax];
    int n = 4;
    const double L = 2.0 * rho;
    buf[0][0] = P2(-L, -L);
    buf[0][1] = P2(L, -L);
    buf[0][2] = P2(L, L);
    buf[0][3] = P2(-L, L);
    int cur = 0;
    bool originInside = true;
    for (int h = 0; h < count && n > 0; ++h) {
        const glm::dvec3 &hp = halfPlanes[h];
        originInside = originInside && hp.x >= 0.0;
        if (!(std::abs(hp.y) + std::abs(hp.z) > 0.0)) {
            if (hp.x < 0.0)
                return 0.0;
            continue;
        }
        const P2 *in = buf[cur];
        P2 *out = buf[1 - cur];
        int m = 0;
        for (int i = 0; i < n && m + 2 <= kMax; ++i) {
            const P2 &A = in[i], &B = in[(i + 1) % n];
            const double ga = hp.x + hp.y * A.x + hp.z * A.y, gb = hp.x + hp.y * B.x + hp.z * B.y;
            if (ga >= 0.0)
                out[m++] = A;
            if ((ga >= 0.0) != (gb >= 0.0))
                out[m++] = A + (ga / (ga - gb)) * (B - A);
        }
        n = m;
        cur = 1 - cur;
    }
    if (n < 3)
        return 0.0;
    const P2 *q = buf[cur];
    struct Piece
    {
        P2 s, e;
        bool exits;
    };
    Piece pieces[kMax];
    int np = 0;
    const double rho2 = rho * rho;
    for (int i = 0; i < n; ++i) {
        const P2 &A = q[i], &B = q[(i + 1) % n];
        const P2 D = B - A;
        const double a2 = glm::dot(D, D);
        if (!(a2 > 0.0))
            continue;
        const double b = glm::dot(A, D), c = glm::dot(A, A) - rho2;
        const double disc = b * b - a2 * c;
        if (!(disc > 0.0))
            continue;
        const double qq = -(b + std::copysign(std::sqrt(disc), b));
        double s0 = qq / a2, s1 = qq != 0.0 ? c / qq : 0.0;
        if (s0 > s1)
            std::swap(s0, s1);
        const double lo = std::max(0.0, s0), hi = std::min(1.0, s1);
        if (!(lo < hi))
            continue;
        pieces[np++] = {lo == 0.0 ? A : A + lo * D, hi == 1.0 ? B : A + hi * D, hi < 1.0};
    }
    if (np == 0)  // Q misses the open disc, or contains it
        return originInside ? 2.0 * kPi * oneMinusCos : 0.0;
    double segments = 0.0, arcs = 0.0;
    auto f = [](double t, double H) {
        const double S = std::sqrt(1.0 + H * H + t * t);
        const double den = H * H * S + t * t;
        return den > 0.0 ? std::atan(t * H * ((H * H + t * t) / (S + 1.0)) / den) : 0.0;
    };
    for (int j = 0; j < np; ++j) {
        const Piece &pc = pieces[j];
        const P2 D = pc.e - pc.s;
        const double len = glm::length(D);
        if (len > 0.0) {
            const P2 u = D / len;
            const double H = pc.s.x * u.y - pc.s.y * u.x;
            const double t1 = glm::dot(pc.s, u);
            segments += f(t1 + len, H) - f(t1, H);
        }
        if (!pc.exits)
            continue;
        const P2 &E = pc.e, &S = pieces[(j + 1) % np].s;
        double dphi;
        if (glm::length(E - S) <= 1e-12 * rho) {
            // The same point: no arc, unless a lone piece cuts off a sliver and Q holds the rest.
            const bool originLeft = len > 0.0 && (D.x * (-pc.s.y) - D.y * (-pc.s.x)) > 0.0;
            dphi = np == 1 && originLeft ? 2.0 * kPi : 0.0;
        } else {
            dphi = std::atan2(E.x * S.y - E.y * S.x, glm::dot(E, S));
            if (dphi < 0.0)
                dphi += 2.0 * kPi;
        }
        arcs += dphi;
    }
    return std::clamp(segments + oneMinusCos * arcs, 0.0, 2.0 * kPi * oneMinusCos);
}

/// Ω(C ∩ (R_1 ∪ … ∪ R_k)) for regions that are all intersections of hemispheres (polygons and
/// tangent planes), by inclusion–exclusion: each term is a disc ∩ convex polygon (above).
double unionOfConvexSolidAngle(const Vec3 &a, const Vec3 &e1, const Vec3 &e2, double rho, double oneMinusCos,
                               const Region *regions, int k)
{
    double total = 0.0;
    glm::dvec3 hp[4 * Region::kMaxPlanes];
    for (int mask = 1; mask < (1 << k); ++mask) {
        int m = 0, bits = 0;
        for (int r = 0; r < k; ++r) {
            if (!(mask & (1 << r)))
                continue;
            ++bits;
            for (int i = 0; i < regions[r].count; ++i) {
                const Vec3 &N = regions[r].N[i];
                hp[m++] = glm::dvec3(glm::dot(N, a), glm::dot(N, e1), glm::dot(N, e2));
            }
        }
        const double omega = discConvexSolidAngle(hp, m, rho, oneMinusCos);
        total += bits % 2 ? omega : -omega;
    }
    return std::clamp(total, 0.0, 2.0 * kPi * oneMinusCos);
}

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

double coneConvexSolidAngle(const Vec3 &a, double alpha, const std::vector<Vec3> &halfSpaces)
{
    Vec3 e1, e2;
    orthonormalBasis(a, e1, e2);
    std::vector<glm::dvec3> hp;
    for (const Vec3 &N : halfSpaces)
        hp.emplace_back(glm::dot(N, a), glm::dot(N, e1), glm::dot(N, e2));
    const double s = std::sin(0.5 * alpha);
    return discConvexSolidAngle(hp.data(), int(hp.size()), std::tan(alpha), 2.0 * s * s);
}

struct ShadowTracer::Occluder
{
    GeometryKind kind = GeometryKind::Sphere;
    int objectIndex = -1;
    glm::dmat4 inv {1.0};
    glm::dmat3 invLinear {1.0};
    glm::dmat3 linear {1.0};  ///< the model's linear part (builtins)
    Vec3 centre {0.0};        ///< world bounding sphere
    double boundRadius = 0.0;
    bool round = false;  ///< a sphere scaled uniformly: a world sphere (centre, boundRadius)
    bool convex = true;  ///< sphere, ellipsoid, cube: the tangent-plane rule applies to self
    /// Plane: its one plane (either side separates). Cube: its six face planes, outward. Unit
    /// world normal and offset (n·x = offset on the plane).
    int planeCount = 0;
    Vec3 planeN[6];
    double planeD[6] = {};
    /// Plane: its 4 corners in order around it. Cube: its 8 corners, corner k at
    /// M·(±1, ±1, ±1) with bit j of k the sign of coordinate j (kCubeEdges).
    int vertexCount = 0;
    Vec3 vertex[8];
};

struct ShadowTracer::Node
{
    Vec3 centre {0.0};  ///< a sphere around every occluder's bounding sphere below
    double radius = 0.0;
    int first = 0;  ///< leaf: m_order[first, first + count); inner: the right child's index
    int count = 0;  ///< 0: inner node, its left child follows it
};

/// The cone C at p as the tracer walks it. Its shape is the light's (core::LightCone): every
/// test below that depends on it asks `light`, never the light's type.
struct ShadowTracer::Cone
{
    Vec3 p {0.0};
    Vec3 a {0.0};              ///< unit axis, towards the light's centre
    double alpha = 0.0;        ///< half-angle (of C's bounding circular cone)
    double oneMinusCos = 0.0;  ///< 1 − cos α, as 2 sin²(α/2)
    Vec3 n {0.0};  ///< the self normal
    LightCone<double> light;
};

ShadowTracer::ShadowTracer(const Scene &scene, const MeshList *meshes)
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
            o.linear = glm::dmat3(model);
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
            auto corner = [&](double x, double y, double z) {
                o.vertex[o.vertexCount++] = Vec3(model * glm::dvec4(x, y, z, 1.0));
            };
            if (o.kind == GeometryKind::Plane) {
                addPlane(Vec3(0, 1, 0), Vec3(0.0));
                corner(-1, 0, -1);
                corner(1, 0, -1);
                corner(1, 0, 1);
                corner(-1, 0, 1);
            } else if (o.kind == GeometryKind::Cube) {
                for (int k = 0; k < 3; ++k)
                    for (double sgn : {-1.0, 1.0}) {
                        Vec3 e(0.0);
                        e[k] = sgn;
                        addPlane(e, e);
                    }
                for (int k = 0; k < 8; ++k)
                    corner(k & 1 ? 1 : -1, k & 2 ? 1 : -1, k & 4 ? 1 : -1);
            }
            m_occluders.push_back(o);
            continue;
        }
        const Mesh *handle = meshAt(meshes, i);
        if (!handle || handle->positions.empty())
            continue;
        const Mesh &mesh = *handle;
        std::vector<Vec3> world;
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
        o.centre = 0.5 * (lo + hi);
        o.boundRadius = 0.5 * glm::length(hi - lo) * (1.0 + 1e-6);
        o.convex = false;
        m_occluders.push_back(o);
    }
    if (m_meshRays)
        m_meshRays->commit();
    m_selfOccluder.assign(scene.objects.size(), -1);
    for (size_t k = 0; k < m_occluders.size(); ++k) {
        m_order.push_back(int(k));
        m_selfOccluder[size_t(m_occluders[k].objectIndex)] = int(k);
    }
    if (!m_occluders.empty())
        buildTree(0, int(m_occluders.size()));
}

void ShadowTracer::buildTree(int first, int count)
{
    // Median split of the bounding spheres' centres along their longest extent; leaves of ≤ 2.
    Vec3 lo(HUGE_VAL), hi(-HUGE_VAL);
    for (int k = first; k < first + count; ++k) {
        const Occluder &o = m_occluders[size_t(m_order[size_t(k)])];
        lo = glm::min(lo, o.centre - Vec3(o.boundRadius));
        hi = glm::max(hi, o.centre + Vec3(o.boundRadius));
    }
    Node node;
    node.centre = 0.5 * (lo + hi);
    for (int k = first; k < first + count; ++k) {
        const Occluder &o = m_occluders[size_t(m_order[size_t(k)])];
        node.radius = std::max(node.radius, glm::length(o.centre - node.centre) + o.boundRadius);
    }
    node.radius *= 1.0 + 1e-12;
    const size_t at = m_nodes.size();
    m_nodes.push_back(node);
    if (count <= 2) {
        m_nodes[at].first = first;
        m_nodes[at].count = count;
        return;
    }
    Vec3 clo(HUGE_VAL), chi(-HUGE_VAL);
    for (int k = first; k < first + count; ++k) {
        clo = glm::min(clo, m_occluders[size_t(m_order[size_t(k)])].centre);
        chi = glm::max(chi, m_occluders[size_t(m_order[size_t(k)])].centre);
    }
    const Vec3 ext = chi - clo;
    const int axis = ext.x >= ext.y && ext.x >= ext.z ? 0 : (ext.y >= ext.z ? 1 : 2);
    const int half = count / 2;
    std::nth_element(m_order.begin() + first, m_order.begin() + first + half, m_order.begin() + first + count,
                     [&](int a, int b) {
                         return m_occluders[size_t(a)].centre[axis] < m_occluders[size_t(b)].centre[axis];
                     });
    buildTree(first, half);
    m_nodes[at].first = int(m_nodes.size());
    buildTree(first + half, count - half);
}

ShadowTracer::~ShadowTracer() = default;

bool ShadowTracer::meshesOccluded(const Vec3 &p, const Vec3 &w, double tMax) const
{
    if (!m_meshRays || m_meshRays->empty())
        return false;
    const double eps = m_meshRays->startOffset(p);
    if (!(tMax > eps))
        return false;
    return m_meshRays->occluded(p, w, eps, tMax - eps);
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
    if (m_nodes.empty())
        return false;
    // The bounding sphere (centre, r) against the segment: the distance of its centre from it.
    auto meets = [&](const Vec3 &centre, double r) {
        const Vec3 v = centre - p;
        const double along = std::clamp(glm::dot(v, w), 0.0, tMax);
        const Vec3 off = v - along * w;
        return glm::dot(off, off) <= r * r * (1.0 + 1e-9) + 1e-300;
    };
    bool meshesTried = false;
    int stack[64];
    int top = 0;
    stack[top++] = 0;
    while (top > 0) {
        const Node &node = m_nodes[size_t(stack[--top])];
        if (node.count == 0 && !meets(node.centre, node.radius))  // a leaf's occluders are tested below
            continue;
        if (node.count == 0) {
            const int left = int(&node - m_nodes.data()) + 1;
            stack[top++] = node.first;
            stack[top++] = left;
            continue;
        }
        for (int k = node.first; k < node.first + node.count; ++k) {
            const int i = m_order[size_t(k)];
            const Occluder &o = m_occluders[size_t(i)];
            if (!meets(o.centre, o.boundRadius))
                continue;
            if (o.kind == GeometryKind::File) {
                if (meshesTried)
                    continue;
                meshesTried = true;
            }
            if (occludedBy(i, p, w, tMax, self))
                return true;
        }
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
    return cone.light.withinHalfSpace(cone.p, n, offset, sign);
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
    if (m_nodes.empty())
        return false;
    // A bounding sphere that p is outside of can matter only if it reaches nearer than the
    // light's far side and into the cone. The object p lies on is always a candidate (below).
    auto mayMeet = [&](const Vec3 &centre, double radius) {
        const Vec3 v = centre - cone.p;
        const double D = glm::length(v);
        const double r = radius * (1.0 + 1e-9);
        if (D <= r)
            return true;
        if (D - r > cone.light.maxReach())
            return false;  // wholly beyond every point of the light the segments reach
        const double g = std::acos(clampUnit(glm::dot(v, cone.a) / D));
        return g - std::asin(std::min(1.0, r / D)) <= cone.alpha;
    };
    bool meshAdded = false;
    auto consider = [&](int i) {
        const Occluder &o = m_occluders[size_t(i)];
        if (separated(o, cone))
            return;
        if (o.kind == GeometryKind::File) {
            if (meshAdded)
                return;
            meshAdded = true;
        }
        candidates.push_back(i);
    };
    const int selfEntry =
        self >= 0 && size_t(self) < m_selfOccluder.size() ? m_selfOccluder[size_t(self)] : -1;
    if (selfEntry >= 0)
        consider(selfEntry);
    int stack[64];
    int top = 0;
    stack[top++] = 0;
    while (top > 0) {
        const Node &node = m_nodes[size_t(stack[--top])];
        if (node.count == 0 && !mayMeet(node.centre, node.radius))  // a leaf's occluders are tested below
            continue;
        if (node.count == 0) {
            stack[top++] = node.first;
            stack[top++] = int(&node - m_nodes.data()) + 1;
            continue;
        }
        for (int k = node.first; k < node.first + node.count; ++k) {
            const int i = m_order[size_t(k)];
            if (i != selfEntry && mayMeet(m_occluders[size_t(i)].centre, m_occluders[size_t(i)].boundRadius))
                consider(i);
        }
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
    orthonormalBasis(cone.a, e1, e2);
    // The meshes, if a candidate, are asked last and for all the rays the builtins left open at
    // once (TriangleRays::occludedMany: packets or a stream, docs/performance.md).
    const auto meshAt = std::find_if(candidates.begin(), candidates.end(), [&](int c) {
        return m_occluders[size_t(c)].kind == GeometryKind::File;
    });
    const bool batchMeshes = meshAt != candidates.end() && m_meshRays && !m_meshRays->empty();
    thread_local std::vector<float> org, dir, tnear, tfar;
    thread_local std::vector<unsigned char> hit;
    org.clear();
    dir.clear();
    tnear.clear();
    tfar.clear();
    const double eps = batchMeshes ? m_meshRays->startOffset(cone.p) : 0.0;
    const glm::vec3 localP = batchMeshes ? m_meshRays->local(cone.p) : glm::vec3(0.0f);
    int visible = 0;
    for (int k = 0; k < count; ++k) {
        const Vec3 w = cone.light.spiral(k, count, cone.oneMinusCos, e1, e2);
        const double tMax = cone.light.reach(w);
        bool blocked = false;
        for (int c : candidates) {
            if (batchMeshes && m_occluders[size_t(c)].kind == GeometryKind::File)
                continue;
            if (occludedBy(c, cone.p, w, tMax, self)) {
                blocked = true;
                break;
            }
        }
        if (!blocked && batchMeshes && tMax > eps) {  // as meshesOccluded, for the batch
            org.insert(org.end(), {localP.x, localP.y, localP.z});
            dir.insert(dir.end(), {float(w.x), float(w.y), float(w.z)});
            tnear.push_back(float(eps));
            tfar.push_back(std::isfinite(tMax) ? float(tMax - eps) : std::numeric_limits<float>::infinity());
            continue;
        }
        visible += blocked ? 0 : 1;
    }
    if (!tnear.empty()) {
        hit.resize(tnear.size());
        m_meshRays->occludedMany(tnear.size(), org.data(), dir.data(), tnear.data(), tfar.data(), hit.data(),
                                 meshBatch());
        visible += int(std::count(hit.begin(), hit.end(), static_cast<unsigned char>(0)));
    }
    return double(visible) / double(count);
}

namespace {

/// The θ-intervals of [0, α] (α < π/2) of the meridian ω(θ) = cos θ a + sin θ e whose ray
/// meets the ellipsoid of `r`. With t = tan θ and u = M⁻¹ω ∝ A + t B (A = M⁻¹a, B = M⁻¹e), the
/// ray from pObj meets the unit sphere iff (pObj·u)² − |u|²(|pObj|² − 1) ≥ 0 and pObj·u < 0:
/// a quadratic g(t) = a2 t² + 2 a1 t + a0 ≥ 0 on the side where pObj·A + t pObj·B < 0. A convex
/// cone meets the meridian's half-plane in one interval; the pieces found are merged anyway.
void quadricIntervals(const Region &r, const Vec3 &a, const Vec3 &e, double alpha,
                      std::vector<std::pair<double, double>> &iv)
{
    const Vec3 A = r.invLinear * a, B = r.invLinear * e;
    const double pA = glm::dot(r.pObj, A), pB = glm::dot(r.pObj, B);
    const double k = glm::dot(r.pObj, r.pObj) - 1.0;
    const double a2 = pB * pB - k * glm::dot(B, B), a1 = pA * pB - k * glm::dot(A, B),
                 a0 = pA * pA - k * glm::dot(A, A);
    const double T = std::tan(alpha);
    // The side of the ray that faces the body: pA + t·pB < 0.
    double sLo = 0.0, sHi = T;
    if (pB > 0.0)
        sHi = std::min(sHi, -pA / pB);
    else if (pB < 0.0)
        sLo = std::max(sLo, -pA / pB);
    else if (!(pA < 0.0))
        return;
    if (!(sLo < sHi))
        return;
    auto push = [&](double lo, double hi) {
        lo = std::max(lo, sLo);
        hi = std::min(hi, sHi);
        if (lo < hi)
            iv.emplace_back(std::atan(lo), std::atan(hi));
    };
    const double scale = std::abs(a2) + std::abs(a1) + std::abs(a0);
    if (!(scale > 0.0))
        return;
    if (std::abs(a2) <= 1e-14 * scale) {  // linear: 2 a1 t + a0 ≥ 0
        if (a1 > 0.0)
            push(-a0 / (2.0 * a1), HUGE_VAL);
        else if (a1 < 0.0)
            push(-HUGE_VAL, -a0 / (2.0 * a1));
        else if (a0 >= 0.0)
            push(-HUGE_VAL, HUGE_VAL);
        return;
    }
    const double disc = a1 * a1 - a2 * a0;
    if (disc < 0.0) {  // no root: g keeps the sign of a2
        if (a2 > 0.0)
            push(-HUGE_VAL, HUGE_VAL);
        return;
    }
    const double q = -(a1 + std::copysign(std::sqrt(disc), a1));
    double r1 = q / a2, r2 = q != 0.0 ? a0 / q : 0.0;
    if (r1 > r2)
        std::swap(r1, r2);
    if (a2 < 0.0) {
        push(r1, r2);
    } else {
        push(-HUGE_VAL, r1);
        push(r2, HUGE_VAL);
    }
}

/// The occluded solid angle of C by a union of regions: exact along each meridian θ ∈ [0, α] of
/// C (a cap meets it in an interval; a hemisphere N·ω ≥ 0 too, and a polygon in the
/// intersection of its hemispheres' intervals, one interval since α < π/2), midpoint rule over
/// K azimuth slices.
double azimuthalOccluded(const Vec3 &a, double alpha, const std::vector<Region> &regions, int K)
{
    Vec3 e1, e2;
    orthonormalBasis(a, e1, e2);
    double sum = 0.0;
    std::vector<std::pair<double, double>> iv;
    // The θ-interval of [0, α] where ρ cos(θ − ψ) ≥ cos β (A = c·a, B = c·e); false if none.
    auto capInterval = [alpha](double A, double B, double cb, double &lo, double &hi) {
        const double rho = std::hypot(A, B);
        if (rho <= 0.0) {
            lo = 0.0;
            hi = alpha;
            return cb <= 0.0;
        }
        const double x = cb / rho;
        if (x > 1.0)
            return false;
        const double gamma = x < -1.0 ? kPi : std::acos(x);
        const double psi = std::atan2(B, A);
        lo = HUGE_VAL;
        hi = -HUGE_VAL;
        for (double shift : {-2.0 * kPi, 0.0, 2.0 * kPi}) {
            const double l = std::max(0.0, psi + shift - gamma), h = std::min(alpha, psi + shift + gamma);
            if (l < h) {
                lo = std::min(lo, l);
                hi = std::max(hi, h);
            }
        }
        return lo < hi;
    };
    for (int k = 0; k < K; ++k) {
        const double phi = 2.0 * kPi * (k + 0.5) / K;
        const Vec3 e = std::cos(phi) * e1 + std::sin(phi) * e2;
        iv.clear();
        for (const Region &r : regions) {
            double lo = 0.0, hi = alpha;
            if (r.cap) {
                if (capInterval(glm::dot(a, r.c.c), glm::dot(e, r.c.c), std::cos(r.c.beta), lo, hi))
                    iv.emplace_back(lo, hi);
                continue;
            }
            if (r.quadric) {
                quadricIntervals(r, a, e, alpha, iv);
                continue;
            }
            bool any = true;
            for (int i = 0; i < r.count && any; ++i) {
                double l = 0.0, h = 0.0;
                any = capInterval(glm::dot(a, r.N[i]), glm::dot(e, r.N[i]), 0.0, l, h);
                lo = std::max(lo, l);
                hi = std::min(hi, h);
                any = any && lo < hi;
            }
            if (any)
                iv.emplace_back(lo, hi);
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

namespace {

/// The cone of directions from p over a cube or a plane's square (CONTRACT §4's occluder), as
/// the hemispheres through p and its silhouette edges, each N·ω ≥ 0 on the body's side. False
/// when the body reaches past the plane (x − p)·a = d − R that bounds the light's sphere (then
/// a segment may reach the light first: not a region of directions); `hidesNothing` when p lies
/// in the square's plane (it is seen edge-on).
bool polygonRegion(const ShadowTracer::Occluder &o, const ShadowTracer::Cone &cone, Region &out,
                   bool &hidesNothing)
{
    hidesNothing = false;
    out = Region {};
    if (const double limit = cone.light.nearPlane(); limit < HUGE_VAL) {
        for (int k = 0; k < o.vertexCount; ++k)
            if (!(glm::dot(o.vertex[k] - cone.p, cone.a) <= limit))
                return false;
    }
    const Vec3 toCentre = o.centre - cone.p;
    auto addEdge = [&](const Vec3 &v0, const Vec3 &v1) {
        Vec3 N = glm::cross(v0 - cone.p, v1 - cone.p);
        const double len = glm::length(N);
        if (!(len > 0.0))
            return;  // p on the edge's line: the neighbouring edges bound the cone
        N /= len;
        out.N[out.count++] = glm::dot(N, toCentre) < 0.0 ? -N : N;
    };
    if (o.kind == GeometryKind::Plane) {
        const double side = glm::dot(o.planeN[0], cone.p) - o.planeD[0];
        const double scale = std::max({std::abs(cone.p.x), std::abs(cone.p.y), std::abs(cone.p.z),
                                       std::abs(o.planeD[0]), o.boundRadius});
        if (std::abs(side) <= 1e-12 * scale) {
            hidesNothing = true;
            return true;
        }
        for (int k = 0; k < 4; ++k)
            addEdge(o.vertex[k], o.vertex[(k + 1) % 4]);
        return true;
    }
    // Cube: face 2j + b is the face of axis j on side b (the order of the constructor); an edge
    // along axis m joins the faces of the two other axes; it is on the silhouette when exactly
    // one of them faces p.
    bool facing[6];
    for (int f = 0; f < 6; ++f)
        facing[f] = glm::dot(o.planeN[f], cone.p) - o.planeD[f] > 0.0;
    for (int m = 0; m < 3; ++m) {
        const int i = (m + 1) % 3, j = (m + 2) % 3;
        for (int bi = 0; bi < 2; ++bi)
            for (int bj = 0; bj < 2; ++bj) {
                if (facing[2 * i + bi] == facing[2 * j + bj])
                    continue;
                const int k0 = (bi << i) | (bj << j);
                addEdge(o.vertex[k0], o.vertex[k0 | (1 << m)]);
            }
    }
    return true;
}

}  // namespace

namespace {

/// The cone C of CONTRACT §4 at p from the light's incident geometry (core::incidentLight):
/// false when there is none (an ambient light, p within a sphere light, or the light at p).
bool lightCone(const IncidentLight<double> &in, const Vec3 &p, const Vec3 &n, ShadowTracer::Cone &cone)
{
    if (in.cone.kind == ConeKind::None || in.l == Vec3(0.0))
        return false;
    cone.p = p;
    cone.n = n;
    cone.a = in.l;
    cone.alpha = in.cone.halfAngle();
    cone.light = in.cone;
    return true;
}

}  // namespace

double ShadowTracer::sampledVisibility(const Light &light, const Vec3 &p, const Vec3 &n, int self,
                                       int count) const
{
    // Build the cone as visibility() does, then sample it whatever the occluders.
    Cone cone;
    if (!lightCone(incidentLight(toEval<double>(light), p), p, n, cone))
        return 1.0;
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
    if (!light.shadows || !usesField(light.type, kFieldShadows))
        return {};
    return visibility(toEval<double>(light), p, n, self, tolerance);
}

VisibilityResult ShadowTracer::visibility(const LightT<double> &light, const Vec3 &p, const Vec3 &n, int self,
                                          double tolerance) const
{
    VisibilityResult out;
    Cone cone;
    if (!lightCone(incidentLight(light, p), p, n, cone)) {
        out.method = VisibilityMethod::NoOccluder;  // d ≤ R: V = 1 (CONTRACT §4), or no direction to block
        return out;
    }
    if (cone.alpha == 0.0) {  // hard shadow: one segment
        out.method = VisibilityMethod::Segment;
        out.samples = 1;
        out.v = occluded(p, cone.a, cone.light.distance, self) ? 0.0 : 1.0;
        return out;
    }
    const double s = std::sin(0.5 * cone.alpha);
    cone.oneMinusCos = 2.0 * s * s;

    std::vector<int> candidates;
    if (!anyCandidate(cone, self, candidates)) {
        out.method = VisibilityMethod::NoOccluder;
        return out;
    }
    // Closed forms: every candidate must be a convex region of directions (see the top of the
    // file): a cap, or the cone over a polygon or polyhedron wholly nearer than the light.
    thread_local std::vector<Region> regions;
    regions.clear();
    bool exact = cone.light.circular();  // the closed forms below integrate over a circular C
    for (int c : candidates) {
        if (!exact)
            break;
        const Occluder &o = m_occluders[size_t(c)];
        if (o.objectIndex == self) {
            // A convex body apart from the light hides exactly the directions entering it.
            const bool apart = cone.light.apartFrom(o.centre, o.boundRadius);
            if (o.kind == GeometryKind::Plane)
                continue;  // never met again from a point on it
            if (o.convex && apart && glm::dot(n, n) > 0.5) {
                const double g = std::acos(clampUnit(glm::dot(-n, cone.a)));
                if (g < 0.5 * kPi + cone.alpha) {  // else the cone lies wholly above the tangent plane
                    Region r;
                    r.cap = true;
                    r.halfSpace = true;
                    r.c = {-n, 0.5 * kPi};
                    r.count = 1;
                    r.N[0] = -n;
                    regions.push_back(r);
                }
                continue;
            }
            exact = false;
            break;
        }
        const Vec3 v = o.centre - p;
        const double D = glm::length(v);
        const double r = o.boundRadius;
        // Wholly on p's side of the plane ((x − p)·a = d − R) that bounds the light's sphere:
        // every segment that meets the occluder meets it before the light.
        if (o.round && D > r && glm::dot(v, cone.a) + r <= cone.light.nearPlane()) {
            Region reg;
            reg.cap = true;
            reg.c = {v / D, std::asin(r / D)};
            regions.push_back(reg);
            continue;
        }
        if (o.kind == GeometryKind::Sphere && !o.round) {
            // An ellipsoid wholly on p's side of the light's bounding plane: its support along
            // l is |Mᵀ l| from its centre.
            const Vec3 pObj = Vec3(o.inv * glm::dvec4(p, 1.0));
            if (glm::dot(pObj, pObj) > 1.0 &&
                glm::dot(v, cone.a) + glm::length(glm::transpose(o.linear) * cone.a) <= cone.light.nearPlane()) {
                Region reg;
                reg.quadric = true;
                reg.invLinear = o.invLinear;
                reg.pObj = pObj;
                regions.push_back(reg);
                continue;
            }
        }
        if (o.kind == GeometryKind::Cube || o.kind == GeometryKind::Plane) {
            Region reg;
            bool hidesNothing = false;
            if (polygonRegion(o, cone, reg, hidesNothing)) {
                if (!hidesNothing)
                    regions.push_back(reg);
                continue;
            }
        }
        exact = false;
        break;
    }
    if (exact) {
        const double omegaC = capSolidAngle(cone.alpha);
        if (regions.empty()) {
            out.method = VisibilityMethod::NoOccluder;
            return out;
        }
        if (regions.size() == 1 && regions[0].cap) {
            const Cap &cap = regions[0].c;
            const double g = std::acos(clampUnit(glm::dot(cap.c, cone.a)));
            out.method = VisibilityMethod::ClosedForm;
            out.v = std::clamp(1.0 - capIntersectionSolidAngle(cone.alpha, cap.beta, g) / omegaC, 0.0, 1.0);
            return out;
        }
        // Polygons and tangent planes only (great circles: lines of the gnomonic plane), a few of
        // them: inclusion–exclusion of disc ∩ convex polygon, each in closed form. The gnomonic
        // plane needs α well below π/2 (ρ = tan α; a light nearly touching p goes on below).
        const bool linesOnly = std::all_of(regions.begin(), regions.end(), [](const Region &r) {
            return !r.quadric && (!r.cap || r.halfSpace);
        });
        if (linesOnly && regions.size() <= 4 && cone.alpha < 1.4) {
            Vec3 e1, e2;
            orthonormalBasis(cone.a, e1, e2);
            const double omega = unionOfConvexSolidAngle(
                cone.a, e1, e2, std::tan(cone.alpha), cone.oneMinusCos, regions.data(), int(regions.size()));
            out.method = VisibilityMethod::ClosedForm;
            out.v = std::clamp(1.0 - omega / omegaC, 0.0, 1.0);
            return out;
        }
        // Several regions with a cap among them: exact per meridian, midpoint over the azimuth
        // (error ~ K⁻², docs/shadows.md).
        const int K = std::clamp(int(std::ceil(4.0 / std::sqrt(std::max(tolerance, 1e-8)))), 64, 4096);
        out.method = VisibilityMethod::Azimuthal;
        out.samples = K;
        out.v = std::clamp(1.0 - azimuthalOccluded(cone.a, cone.alpha, regions, K) / omegaC, 0.0, 1.0);
        return out;
    }
    out.method = VisibilityMethod::Sampled;
    out.samples = sampleCountFor(tolerance);
    out.v = sampleCone(cone, candidates, self, out.samples);
    return out;
}

}  // namespace core
