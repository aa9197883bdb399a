#pragma once
// The overlay pass: interactive lines after the scene, depth test off — the light gizmos
// (ui::appendLightGizmos), RenderOptions::overlayLines (the probe's arrows, the transform
// handles) and, in Compare, the split line. Reads: the scene's camera and lights, the options;
// writes: the colour of the bound framebuffer. Nothing unless RenderOptions::overlays.
// shaders/overlay.{vert,frag}.
#include "ui/gl/frame.h"
#include "ui/gl/resourcecache.h"

#include <vector>

namespace ui {

class OverlayPass : public FramePass
{
public:
    explicit OverlayPass(ResourceCache &cache) : m_cache(cache) {}
    bool run(const Frame &frame) override;
    void release() override;
    /// Overlay vertices the last run drew (0 without overlays).
    int lastVertexCount() const { return m_lastVertices; }

private:
    /// Lines into viewport (x, y, w, h) with the scene camera, depth test off.
    bool drawLines(const core::Scene &scene, const std::vector<OverlayVertex> &lines, int x, int y, int width,
                   int height);

    ResourceCache &m_cache;
    unsigned m_vao = 0, m_vbo = 0;
    int m_lastVertices = 0;
};

}  // namespace ui
