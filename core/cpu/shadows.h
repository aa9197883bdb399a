#pragma once
// The visibility V of CONTRACT §4 for the exact CPU renderer: the fraction of a light's solid
// angle seen from a point, through the surfaces of the objects whose castsShadows is true.
// See docs/shadows.md for the method (closed forms where the occluders allow, else stratified
// sampling with a count chosen for the asked tolerance) and its measured error.
#include "core/cpu/trianglerays.h"
#include "core/model/meshset.h"
#include "core/model/phongshading.h"
#include "core/model/scene.h"

#include <memory>
#include <vector>

namespace core {

/// Solid angle of a spherical cap of half-angle a (radians, in [0, π]): 2π(1 − cos a),
/// computed as 4π sin²(a/2) so that tiny caps keep their digits.
double capSolidAngle(double a);

/// Solid angle of the intersection of two spherical caps with half-angles a1, a2 in [0, π]
/// whose centres are g radians apart (g in [0, π]). Closed form (Tovchigrechko & Vakser 2001,
/// "How common is the funnel-like energy landscape in protein-protein interactions?"; the
/// formula is also on Wikipedia's "Spherical cap"): for |a1 − a2| < g < a1 + a2,
///   Ω = 2[π − acos((cos g − cos a1 cos a2)/(sin a1 sin a2))
///          − cos a1 · acos((cos a2 − cos g cos a1)/(sin g sin a1))
///          − cos a2 · acos((cos a1 − cos g cos a2)/(sin g sin a2))];
/// the smaller cap when one contains the other, 0 when they are apart.
double capIntersectionSolidAngle(double a1, double a2, double g);

/// Solid angle of the directions ω within `alpha` (in (0, 1.4], below π/2) of the unit axis
/// `a` that lie in every hemisphere N_i·ω ≥ 0 (at most 64; the cone over a convex polygon or polyhedron seen
/// from its apex, the tangent plane of a convex body; no N: the whole cap). Closed form
/// (docs/shadows.md): in the gnomonic plane the cap is a disc and the great circles are lines,
/// and the solid angle is a boundary integral with a closed form on every piece.
double coneConvexSolidAngle(const Vec3 &a, double alpha, const std::vector<Vec3> &halfSpaces);

/// How visibility was found at a point (for tests and docs: which path was taken).
enum class VisibilityMethod { Unshadowed, NoOccluder, Segment, ClosedForm, Azimuthal, Sampled };

struct VisibilityResult
{
    double v = 1.0;
    VisibilityMethod method = VisibilityMethod::Unshadowed;
    int samples = 0;  ///< rays cast (Sampled), azimuth slices (Azimuthal), 1 (Segment)
};

/// The occluders of a scene, prepared once per render; V at any point after that. Thread-safe
/// for concurrent visibility() calls once constructed.
class ShadowTracer
{
public:
    /// `meshes`: per-object meshes for File geometry (as CpuRenderOptions::meshes).
    ShadowTracer(const Scene &scene, const MeshList *meshes);
    ~ShadowTracer();
    ShadowTracer(const ShadowTracer &) = delete;
    ShadowTracer &operator=(const ShadowTracer &) = delete;

    /// V(p) for `light` (a light of the scene) at point p on object `self` (its index; −1 when
    /// p lies on no object) whose outward unit geometric normal there is `n`. `tolerance` is
    /// the largest error in V the caller accepts where V must be sampled (closed forms and
    /// hard shadows are exact up to rounding); the sample count is chosen from it.
    VisibilityResult visibility(const Light &light, const Vec3 &p, const Vec3 &n, int self,
                                double tolerance) const;
    /// The same for a light already in evaluation form (core::toEval<double>), as if its
    /// `shadows` were true: for callers that ask per pixel and convert each light once.
    VisibilityResult visibility(const LightT<double> &light, const Vec3 &p, const Vec3 &n, int self,
                                double tolerance) const;

    /// Whether the open segment from p along the unit direction w, of length tMax (may be
    /// +inf), meets an occluder; the intersection at p itself on object `self` does not count.
    bool occluded(const Vec3 &p, const Vec3 &w, double tMax, int self) const;

    /// Rays the sampled path casts for a tolerance (the count rule of docs/shadows.md).
    static int sampleCountFor(double tolerance);

    /// Sampled V with `count` rays, ignoring every closed form: the reference the tests
    /// compare the closed forms against, and what docs/shadows.md measures.
    double sampledVisibility(const Light &light, const Vec3 &p, const Vec3 &n, int self, int count) const;

    struct Occluder;
    struct Cone;
    struct Node;

private:
    static bool separated(const Occluder &o, const Cone &cone);
    bool anyCandidate(const Cone &cone, int self, std::vector<int> &candidates) const;
    double sampleCone(const Cone &cone, const std::vector<int> &candidates, int self, int count) const;
    bool occludedBy(int index, const Vec3 &p, const Vec3 &w, double tMax, int self) const;
    bool meshesOccluded(const Vec3 &p, const Vec3 &w, double tMax) const;

    void buildTree(int first, int count);

    std::vector<Occluder> m_occluders;
    /// A bounding-sphere tree over m_occluders (docs/shadows.md, "Cost"): a segment or a light's
    /// cone visits the nodes whose sphere it meets, so the occluders that cannot matter cost a
    /// few node tests, not one test each. m_order: occluder indices, each leaf a range of it.
    std::vector<Node> m_nodes;
    std::vector<int> m_order;
    std::vector<int> m_selfOccluder;           ///< per object index: its entry in m_occluders, or −1
    std::unique_ptr<TriangleRays> m_meshRays;  ///< the casting meshes; null when there are none
    unsigned m_meshCount = 0;
};

}  // namespace core
