#pragma once
// One frame of ui::GlRenderer as its passes see it, and what a pass is. GlRenderer composes
// the frame: it runs its passes in order (GlRenderer::m_passes), each with the same Frame;
// a pass names in its constructor the passes whose output it reads (the scene pass reads the
// shadow-map pass's maps) and keeps its own output for the passes after it.
#include "core/model/phongshading.h"
#include "core/model/scene.h"
#include "ui/gl/gizmos.h"
#include "ui/gl/renderoptions.h"

#include <vector>

namespace ui {

/// A pass over points of the finite lights (ui::Accumulator): pass `sample` of `count`, its
/// colour weighted by `weight` and added to the passes before it. Inactive: one plain pass.
struct Accumulation
{
    bool active = false;
    int sample = -1, count = 0;
    float weight = 1.0f;
    /// Whether the pass draws one point of each finite light (pass `sample` of `count` > 1);
    /// a single pass (count 1) stands for the whole light, as a plain pass does.
    bool overLightPoints() const { return active && count > 1; }
};

/// The background clamped and encoded per output.encoding, as every pixel no object covers.
inline glm::vec3 encodedBackground(const core::Scene &scene)
{
    return glm::vec3(float(core::encodeChannel(scene.background.r, scene.encoding)),
                     float(core::encodeChannel(scene.background.g, scene.encoding)),
                     float(core::encodeChannel(scene.background.b, scene.encoding)));
}

/// The scene's depth as a texture, for a frame whose bound framebuffer holds none of it: the
/// scene drawn at a reduced size and stretched (GlRenderer::renderReduced). The depth-tested
/// overlays compare with it in their shader (shaders/overlaydepth.frag) instead of a copy of
/// it stretched into the frame's own depth. texture 0: the bound framebuffer's depth is the
/// scene's.
struct SceneDepth
{
    unsigned texture = 0;
    int width = 0, height = 0;  ///< in texels, each a block of the frame's pixels
};

/// What every pass of one frame sees.
struct Frame
{
    const core::Scene &scene;
    int width, height;
    const RenderOptions &options;
    std::vector<ViewRect> rects;  ///< ui::viewRects of the layout, widget pixels from the top
    Accumulation accumulation;
    SceneDepth sceneDepth;
    /// GL's bottom-left y of a view rect (rects are in widget pixels from the top).
    int glY(const ViewRect &r) const { return height - r.y - r.height; }
};

class FramePass
{
public:
    virtual ~FramePass() = default;
    /// Draws into the bound framebuffer (or the pass's own targets); false when it fails
    /// (ResourceCache::lastError says why).
    virtual bool run(const Frame &frame) = 0;
    /// Frees the pass's own GL objects; needs the context current.
    virtual void release() = 0;
};

}  // namespace ui
