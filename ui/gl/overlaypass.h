#pragma once
// The overlay pass: interactive lines after the scene. Depth-tested against the scene's depth
// (hidden behind the objects): the ground grid (RenderOptions::groundGrid, ui::appendGroundGrid)
// and the spots' cones; over everything, depth test off: the light markers and arrows
// (ui::appendLightGizmos), RenderOptions::overlayLines (the probe's arrows, the transform
// handles) and, in Compare, the split line. Reads: the scene's camera and lights, the options,
// the bound framebuffer's depth, or the frame's SceneDepth over a reduced scene; writes: its
// colour. Nothing unless RenderOptions::overlays or groundGrid. shaders/overlay.{vert,frag},
// overlaydepth.frag.
#include "ui/gl/frame.h"
#include "ui/gl/resourcecache.h"

#include <vector>

namespace ui {

class OverlayPass : public FramePass
{
public:
    explicit OverlayPass(ResourceCache &cache) : m_cache(cache) { }
    bool run(const Frame &frame) override;
    void release() override;
    /// Overlay vertices the last run drew (0 without overlays), and of those the depth-tested.
    int lastVertexCount() const { return m_lastVertices; }
    int lastDepthTestedVertexCount() const { return m_lastDepthTestedVertices; }

private:
    /// Lines into viewport (x, y, w, h) with the scene camera, depth-tested (against the
    /// frame's SceneDepth when it has one, else the bound framebuffer's) or over everything.
    bool drawLines(const Frame &frame, const std::vector<OverlayVertex> &lines, int x, int y, int width,
                   int height, bool depthTested);
    /// Clip-space depth a depth-tested line is moved towards the eye (NDC units, × w).
    static constexpr float kDepthBias = 1e-3f;

    ResourceCache &m_cache;
    unsigned m_vao = 0, m_vbo = 0;
    int m_lastVertices = 0, m_lastDepthTestedVertices = 0;
};

}  // namespace ui
