#pragma once
// What the viewport draws over the scene and how the mouse finds it again: light gizmos as
// world-space line lists, the probe's arrows, the view layouts (single, four-up, A/B compare)
// as screen rectangles, and the camera rays used to pick and drag. No GL here (GlRenderer
// draws the lines), so all of it is testable without a context.
#include "core/model/scene.h"
#include "core/view/cameragestures.h"
#include "core/view/scenebounds.h"

#include <optional>
#include <vector>

namespace ui {

/// One end of an overlay line: world position and colour (written as is, not shaded).
struct OverlayVertex
{
    glm::vec3 position {0.0f};
    glm::vec3 colour {1.0f};
};

/// GL_LINES: vertices in pairs.
struct OverlayLines
{
    std::vector<OverlayVertex> vertices;
    void add(const glm::dvec3 &a, const glm::dvec3 &b, const glm::vec3 &colour);
    /// A shaft from `from` to `to` with a four-line head of length `head` (a fraction of the
    /// shaft when it is short), so the direction reads from any view angle.
    void addArrow(const glm::dvec3 &from, const glm::dvec3 &to, const glm::vec3 &colour, double head);
};

/// The viewport's layouts. Single: the scene once. FourUp: combined (top left), ambient
/// (top right), diffuse (bottom left), specular (bottom right), each in its quadrant with the
/// quadrant's aspect, as the lecture's four spheres. Compare: one camera over the whole view,
/// the left half (x < ⌊w/2⌋) with the compared object's own material, the right half with
/// the compare material.
enum class ViewLayout { Single, FourUp, Compare };

/// A rectangle of the view in widget pixels, (x, y) its top-left corner, with the term it shows.
struct ViewRect
{
    int x = 0, y = 0, width = 0, height = 0;
    core::TermView termView = core::TermView::Combined;
    bool contains(double px, double py) const
    {
        return px >= x && px < x + width && py >= y && py < y + height;
    }
};

/// The rectangles the scene is drawn into with its camera: Single and Compare one (w × h,
/// `single` term view), FourUp four quadrants (left/top ones ⌊w/2⌋ × ⌊h/2⌋ wide/high).
std::vector<ViewRect> viewRects(ViewLayout layout, int width, int height, core::TermView single);

/// Where a light's gizmo sits and is grabbed: point and spot lights at their position; a
/// directional light's handle at centre − s · 1.6 · radius (s its unit direction, so the
/// arrow points into the scene from the side the light comes from). Ambient (no place) and
/// out-of-range indices: nullopt.
std::optional<glm::dvec3> gizmoAnchor(const core::Scene &scene, const core::SceneSphere &bounds,
                                      int lightIndex);
/// The light with its gizmo moved to `anchor`: point/spot get position = anchor; a
/// directional light gets direction = normalize(centre − anchor) (unchanged if anchor is the
/// centre). Ambient: unchanged.
core::Light moveGizmo(const core::Light &light, const core::SceneSphere &bounds, const glm::dvec3 &anchor);

/// Appends every light's gizmo: point light a wire octahedron with axis ticks; spot light the
/// same marker, its axis and 16 lines along the cone at the cutoff angle to length
/// clamp(|centre − position|, radius/2, 4·radius), joined by a circle; directional light an
/// arrow from its handle towards the scene. Colour: the light's intensity scaled to a
/// maximum of 1 (grey when disabled); the selected light is drawn in white and larger.
/// `cones`, when given, receives a spot's cone lines and circle instead of `out`: the overlay
/// pass draws them depth-tested (hidden behind objects), the rest over everything.
void appendLightGizmos(const core::Scene &scene, const core::SceneSphere &bounds, int selectedLight,
                       int viewHeight, OverlayLines &out, OverlayLines *cones = nullptr);

/// The ground grid (View → Ground Grid): lines on the plane y = the floor's top
/// (core::floorObject), else the bottom of the scene's box, else 0; spacing a power of ten
/// near a quarter of the scene's radius, reaching past the scene's sphere to a whole step; the
/// lines through the scene's centre tinted (x red, z blue), the others grey.
void appendGroundGrid(const core::Scene &scene, const core::MeshList &meshes, const core::SceneSphere &bounds,
                      OverlayLines &out);

/// The camera ray through widget pixel (px, py) of `rect`: eye + t·d, d unit, NDC as in
/// CONTRACT §2 with the rect's aspect.
struct Ray
{
    glm::dvec3 origin {0.0};
    glm::dvec3 direction {0.0, 0.0, -1.0};
};
Ray cameraRay(const core::Camera &camera, const ViewRect &rect, double px, double py);
/// NDC of widget pixel (px, py) in `rect`: x = 2(px − x0)/w − 1, y = 1 − 2(py − y0)/h.
glm::dvec2 rectNdc(const ViewRect &rect, double px, double py);
/// Widget pixel where `world` projects in `rect`; nullopt when it is at or behind the eye.
std::optional<glm::dvec2> projectToRect(const core::Camera &camera, const ViewRect &rect,
                                        const glm::dvec3 &world);
/// Where `ray` meets the plane through `point` with normal = the camera's view direction
/// (the plane parallel to the view plane); nullopt when it does not (ray parallel or behind).
std::optional<glm::dvec3> intersectViewPlane(const core::Camera &camera, const glm::dvec3 &point,
                                             const Ray &ray);

}  // namespace ui
