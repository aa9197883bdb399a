#pragma once
// What one frame of ui::GlRenderer draws, besides the scene: the term view, the variant and
// baked constants, the layout, culling, overlays and shadows. Plain data (no GL).
#include "core/model/scene.h"
#include "core/model/variantkey.h"
#include "ui/gl/gizmos.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <vector>

namespace ui {

struct RenderOptions
{
    core::TermView termView = core::TermView::Combined;
    /// When set, draw with this key's program instead of core::variantKeyFor(scene, termView),
    /// e.g. core::uberKey(n, key) for the uber-shader comparison of `phong-bench frame --uber`.
    /// The key must cover the scene (at least as many lights of each type, every flag the
    /// scene needs), else render() fails. A key for which GlRenderer::isUberKey holds is
    /// compiled with UBER: the loops stop at the scene's light counts and every feature is a
    /// runtime bool set from the scene's own key, so one program draws any scene up to its
    /// maxima and no stale light slot is ever read.
    std::optional<core::VariantKey> forcedKey;

    /// Baked constants (core/model/bakedconstants.h): a specialised program with the scene's
    /// lights and the object's material as GLSL `const` instead of uniforms, the same image
    /// bit for bit but cheaper per pixel on llvmpipe. One program per light set and material
    /// (at most kMaxBakedMaterials distinct materials per frame are baked; beyond, materials
    /// stay uniforms). Never for UBER keys.
    ///   Off:        uniforms only (one program per variant key);
    ///   Now:        baked, compiled when first needed (phong-render, phong-bench);
    ///   Background: baked, compiled on a shared context in a worker thread
    ///               (GlRenderer::setBackgroundCompile); until it is ready the uniform program
    ///               draws, so no frame waits on a compile (the editor once an edit settles);
    ///   IfReady:    the baked program if it is ready, else the uniform one, and nothing is
    ///               requested (the editor while a value is dragged: it stays a uniform).
    enum class Bake { Off, Now, Background, IfReady };
    Bake bake = Bake::Off;

    /// Single (the default), FourUp (combined/ambient/diffuse/specular quadrants, termView
    /// unused) or Compare (A/B split, see ui::ViewLayout).
    ViewLayout layout = ViewLayout::Single;
    /// Compare: object `compareObject` wears `compareMaterial` right of the split
    /// (x ≥ compareSplitX); the left part shows the scene as it is. Out of range: both alike.
    int compareObject = 0;
    core::Material compareMaterial;
    /// Compare: where the split sits, as a fraction of the width (the user drags it; 0.5 is
    /// ⌊width/2⌋ as before).
    double compareSplit = 0.5;

    /// Cull back faces where that changes no pixel (closed meshes, and open ones whose holes
    /// are drawn through; see core::planObjectDraw). False draws every face of every
    /// object in one pass, for the tests that hold the two images equal.
    bool cullHidden = true;
    /// Take the side the eye sees from the winding (gl_FrontFacing, SIDE_BY_WINDING) for a mesh
    /// whose normals lie on one side of all its triangles but a few (core::normalSide; those
    /// few are drawn the other way), instead of from
    /// the plane of each triangle by derivatives. The same picture (tests/gl/culling_test.cpp);
    /// false is for the tests and `phong-bench frame --no-winding`.
    bool sideByWinding = true;
    /// With cullHidden: skip the runs of a mesh's triangles (core::MeshCulling::runs) that
    /// face the eye only the culled way (core::runFacing), and of the other runs submit only
    /// the triangles that may show the winding each pass keeps (the hole pass: also only those
    /// within the hole window), before the vertex stage rather than after it. The same picture
    /// (tests/gl/culling_test.cpp); false is for the tests and `phong-bench frame --no-run-cull`.
    bool skipFacingAway = true;

    /// Interactive overlays, drawn after the scene: the light gizmos (ui::appendLightGizmos;
    /// the markers and arrows over everything, a spot's cone hidden behind the objects by the
    /// depth test), `overlayLines` (over everything) and, in Compare, the split line. Off by
    /// default, so exports (renderToImage) never show them unless asked.
    bool overlays = false;
    /// The light drawn highlighted (−1: none), and the one whose V the visibility term view
    /// shows (core::visibilityViewLight: with none, or an ambient one, the first light with
    /// shadows on).
    int selectedLight = -1;
    /// Extra world-space line pairs drawn with the overlays, e.g. the probe's arrows.
    std::vector<OverlayVertex> overlayLines;
    /// The ground grid (View → Ground Grid; ui::appendGroundGrid): drawn by the overlay pass,
    /// hidden behind the objects by the depth test, whether or not the overlays are. Off by
    /// default, so exports (renderToImage) never show it unless asked.
    bool groundGrid = false;
    /// Exposure of the term views (ambient, diffuse, specular; the single view and the
    /// four-up quadrants): the term is multiplied by it before clamping, so a dim ambient term
    /// becomes visible. The combined view is never scaled. 1 = the term as it is.
    float termExposure = 1.0f;

    /// Shadow maps (CONTRACT §4, docs/shadows.md): texels a side of every map (512 … 4096).
    int shadowMapSize = 1024;
    /// Finite lights (radius, angular diameter): Accumulated renders the picture from
    /// `shadowSamples` points spread over each such light and averages it, converging to the
    /// contract's V (renderToImage only: export, --screenshot, phong-render; it needs the
    /// float target); Pcss filters one map from the light's centre by the penumbra its
    /// blockers cast (the viewport, and renderToImage with overlays).
    ///   Progressive (the viewport while the view is still): render() accumulates the same
    ///   passes as Accumulated into a float target it keeps across frames, a few per call
    ///   (GlRenderer::progressivePending); until the last is in it shows the one-pass Pcss
    ///   picture (drawn once, kept in 8 bits), then their mean; any change of the scene, the
    ///   options or the size starts again; once `shadowSamples` passes are in, a render()
    ///   adds none and only shows the result.
    enum class SoftShadows { Accumulated, Pcss, Progressive };
    SoftShadows softShadows = SoftShadows::Accumulated;
    int shadowSamples = 64;
    /// The drag's soft shadow (the editor while anything moves; never an export or the still
    /// view): the one-pass PCSS with a cheaper filter (SHADOW_DRAG in shaders/shadows.glsl: 5
    /// compares over the penumbra instead of 9). docs/tradeoff.md measures it against the
    /// settled picture. Ignored by the accumulated passes.
    bool dragShadows = false;
    /// The scene drawn at a reduced resolution (the editor while anything moves, View →
    /// Reduced Resolution While Moving; never an export or the still view): with a divisor
    /// d > 1, render() draws the shadow maps and the scene pass into an 8-bit target of
    /// ⌈width/d⌉ × ⌈height/d⌉ pixels (GlRenderer::lastSceneSize), stretches it over the bound
    /// framebuffer (nearest: each reduced pixel a block), copies its depth for the depth-tested
    /// overlays and draws the overlays at the full size on top. docs/tradeoff.md measures the
    /// picture against the full-resolution one. Ignored by renderToImage and the progressive
    /// still view. 1: the full resolution.
    int sceneDivisor = 1;
    /// CONTRACT §6: how the scene pass filters kdMap and ksMap (docs/tradeoff.md measures
    /// each against the CPU's box-filtered mean): Bilinear, the exact lookup at the pixel's
    /// centre (GL_LINEAR, no mipmaps); Trilinear (GL_LINEAR_MIPMAP_LINEAR); Anisotropic,
    /// trilinear with the most anisotropy the driver offers (GL_EXT/ARB_texture_filter_anisotropic;
    /// trilinear where it has none).
    enum class TextureFilter { Bilinear, Trilinear, Anisotropic };
    TextureFilter textureFilter = TextureFilter::Anisotropic;
};

/// The first pixel column right of the Compare split: round(width · compareSplit), kept one
/// column from either edge (width/2 for 0.5).
inline int compareSplitX(const RenderOptions &options, int width)
{
    if (width < 2)
        return width;
    const double split = options.compareSplit == 0.5 ? double(width / 2) : options.compareSplit * width;
    return std::clamp(int(std::lround(split)), 1, width - 1);
}

}  // namespace ui
