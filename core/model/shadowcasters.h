#pragma once
// Which objects can shadow what (CONTRACT §4), from bounding spheres alone: the part of the
// shadow work both renderers share and the variant key asks about (HAS_SHADOWS). "Can" is
// conservative: a caster that passes may still hide nothing, one that fails hides nothing.
#include "core/model/meshset.h"
#include "core/model/scene.h"

#include <optional>
#include <vector>

namespace core {

struct BoundingSphere
{
    Vec3 centre {0.0};
    double radius = 0.0;
};

/// The world bounding sphere of an object: a builtin sphere's own (centre T, radius the largest
/// |scale|); otherwise the sphere around the world box of its object-space box (cube [−1, 1]³,
/// the plane flat in y; a File mesh its positions). nullopt for a File
/// object without a mesh (nothing is drawn or traced for it).
std::optional<BoundingSphere> worldBoundingSphere(const Object &object, const Mesh *mesh);

/// Whether an object that is convex by construction (builtin sphere, cube, plane under any
/// transform) — it never hides a point of its own surface from a light the point faces, so
/// a hard light's self-shadow is already the n·l > 0 of the equation.
bool isConvexBuiltin(const Object &object);
/// Whether a builtin is a closed convex solid (sphere, cube under any transform): the part of
/// a finite light below the tangent plane at a point of its surface is hidden by the solid
/// itself (its soft terminator). Not a plane: it is a surface without inside, and a ray from
/// a point of it that goes below it meets it nowhere else (CONTRACT §4: the start does not
/// count), so it hides no part of a light from itself (core/cpu/shadows.cpp does the same).
bool isClosedConvexBuiltin(const Object &object);

/// Whether some segment from a point in `receiver` to a point of `light` (its sphere of
/// radius R, or for a directional light the cone of rays of half-angle θ/2 around l) can meet
/// `caster`: the caster's sphere meets the capsule around the segment from the receiver's
/// centre to the light's centre (a directional light: the ray along l, widened with the
/// distance by tan(θ/2)). Ambient lights: false.
bool canShadow(const Light &light, const BoundingSphere &caster, const BoundingSphere &receiver);

/// The objects that can shadow some receiver under `light`: castsShadows true and canShadow
/// onto a receiver for which `receivers` is true (null: every object); a plane also needs the
/// receiver and the light on different sides of it. A convex builtin is not its own receiver
/// here: its self-shadow is its terminator, which needs no caster (isConvexBuiltin). Empty
/// when the light is disabled, ambient or has shadows false. `meshes` as CpuRenderOptions::meshes;
/// a File object without a mesh is neither caster nor receiver.
std::vector<int> shadowCasters(const Scene &scene, const Light &light, const MeshList *meshes,
                               const std::vector<bool> *receivers = nullptr);

/// Whether the light is a finite one for §4: radius > 0 (point, spot) or angularDiameterDeg > 0
/// (directional).
bool hasSoftShadows(const Light &light);

}  // namespace core
