#pragma once
// The move / rotate / scale handles of the selected object, drawn with the overlays and
// dragged with the mouse (Viewport; W, E, R switch the mode). No GL here: the handles are
// world-space polylines, so drawing, picking and dragging are testable without a context.
// - Move: three arrows along the world axes from the object's position (X red, Y green,
//   Z blue), `length` long; a drag moves the object along the grabbed axis, following the
//   cursor's projection on the axis' screen direction.
// - Rotate: three rings of radius `length` about the axes each Euler angle turns about
//   (M = T · Rz · Ry · Rx · S: z about world Z, y about Rz·Y, x about Rz·Ry·X); a drag turns
//   the grabbed angle by the angle the cursor sweeps around the object's centre on screen.
// - Scale: three lines along the object's own axes ending in a small square; a drag scales
//   that axis by the ratio of the cursor's distance along it (Shift: all three alike).
// Handle length: 90 screen pixels at the object's position (core::worldPerPixel).
#include "ui/gl/gizmos.h"

#include <QPointF>

#include <vector>

namespace ui {

enum class GizmoMode { Move, Rotate, Scale };

/// The world-space polyline of each axis' handle (index 0 x, 1 y, 2 z).
std::vector<std::vector<glm::dvec3>> transformHandles(const core::Transform &transform, GizmoMode mode,
                                                      double length);
/// The unit world axis a handle works along (move: world; scale: the object's; rotate: the
/// Euler angle's axis).
glm::dvec3 handleAxis(const core::Transform &transform, GizmoMode mode, int axis);
/// Appends the handles, the `hotAxis` one (−1: none) brighter.
void appendTransformGizmo(const core::Transform &transform, GizmoMode mode, double length, int hotAxis,
                          OverlayLines &out);
/// The axis whose handle passes within `radius` pixels of widget position `pos` in `rect`
/// (nearest), −1 when none.
int pickTransformHandle(const core::Camera &camera, const ViewRect &rect, const core::Transform &transform,
                        GizmoMode mode, double length, const QPointF &pos, double radius);
/// The transform after dragging handle `axis` from `from` to `to` (widget pixels in `rect`),
/// starting at `start`. `uniform` scales all three axes alike (Scale only).
core::Transform dragTransform(const core::Camera &camera, const ViewRect &rect, const core::Transform &start,
                              GizmoMode mode, int axis, double length, const QPointF &from, const QPointF &to,
                              bool uniform = false);
/// The handle length in world units at the object's position for a view `viewHeight` high.
double handleLength(const core::Camera &camera, const core::Transform &transform, int viewHeight);
inline constexpr double kHandlePixels = 90.0;

}  // namespace ui
