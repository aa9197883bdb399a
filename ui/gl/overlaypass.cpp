#include "ui/gl/overlaypass.h"

#include <glm/gtc/type_ptr.hpp>

#include <algorithm>
#include <cstddef>

namespace ui {

bool OverlayPass::run(const Frame &frame)
{
    const core::Scene &scene = frame.scene;
    const RenderOptions &options = frame.options;
    const int width = frame.width, height = frame.height;
    bool ok = true;
    m_lastVertices = 0;
    m_lastDepthTestedVertices = 0;
    if (!options.overlays && !options.groundGrid)
        return ok;
    const core::SceneSphere bounds = core::sceneSphere(scene, m_cache.objectMeshes());
    OverlayLines grid;
    if (options.groundGrid)
        appendGroundGrid(scene, m_cache.objectMeshes(), bounds, grid);
    for (const ViewRect &r : frame.rects) {
        // Behind the objects: the grid and the spots' cones; over everything: the markers,
        // arrows and handles a user grabs, and the probe's arrows.
        OverlayLines behind = grid, onTop;
        if (options.overlays) {
            appendLightGizmos(scene, bounds, options.selectedLight, r.height, onTop, &behind);
            onTop.vertices.insert(onTop.vertices.end(), options.overlayLines.begin(),
                                  options.overlayLines.end());
        }
        ok = drawLines(frame, behind.vertices, r.x, frame.glY(r), r.width, r.height, true) && ok;
        ok = drawLines(frame, onTop.vertices, r.x, frame.glY(r), r.width, r.height, false) && ok;
    }
    if (options.overlays && options.layout == ViewLayout::Compare && width > 1) {
        // The split line: a one-pixel column cleared to light grey.
        QOpenGLFunctions_3_3_Core *gl = m_cache.gl();
        gl->glEnable(GL_SCISSOR_TEST);
        gl->glScissor(compareSplitX(options, width), 0, 1, height);
        gl->glClearColor(0.85f, 0.85f, 0.85f, 1.0f);
        gl->glClear(GL_COLOR_BUFFER_BIT);
        gl->glDisable(GL_SCISSOR_TEST);
    }
    return ok;
}

bool OverlayPass::drawLines(const Frame &frame, const std::vector<OverlayVertex> &lines, int x, int y,
                            int width, int height, bool depthTested)
{
    if (lines.empty() || width <= 0 || height <= 0)
        return true;
    const core::Scene &scene = frame.scene;
    // Depth-tested over a reduced scene: against its depth texture, in the shader.
    const bool depthTexture = depthTested && frame.sceneDepth.texture != 0;
    ProgramEntry *entry = depthTexture ? m_cache.helperProgram("overlay:lines-depth", "overlay.vert",
                                                               "overlaydepth.frag", "overlay", false)
                                       : m_cache.helperProgram("overlay:lines", "overlay.vert",
                                                               "overlay.frag", "overlay", false);
    if (!entry)
        return false;
    QOpenGLFunctions_3_3_Core *gl = m_cache.gl();
    if (!m_vao) {
        gl->glGenVertexArrays(1, &m_vao);
        gl->glGenBuffers(1, &m_vbo);
        gl->glBindVertexArray(m_vao);
        gl->glBindBuffer(GL_ARRAY_BUFFER, m_vbo);
        gl->glEnableVertexAttribArray(0);
        gl->glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(OverlayVertex), nullptr);
        gl->glEnableVertexAttribArray(1);
        gl->glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, sizeof(OverlayVertex),
                                  reinterpret_cast<const void *>(offsetof(OverlayVertex, colour)));
        gl->glBindVertexArray(0);
    }
    // Over everything: own clip planes (gizmos may lie far outside the objects' depth range, and
    // with the depth test off only the clipping matters, so a wide range costs nothing).
    // Depth-tested: the scene pass's clip planes, so the depths compare with the objects', and
    // depth clamping instead of near/far clipping (a line beyond the far plane is kept at depth
    // 1, where only the background is), a little nearer than the surface a line lies on (the
    // grid on the floor) so that it is not hidden by its own surface's depth.
    const double distance = std::max(glm::length(scene.camera.eye - scene.camera.target), 1e-6);
    const core::ClipPlanes planes = depthTested ? core::clipPlanes(scene, m_cache.objectMeshes())
                                                : core::ClipPlanes {distance * 1e-4, distance * 1e5};
    const glm::mat4 viewProjection(
        core::projectionMatrix(scene.camera, double(width) / double(height), planes.zNear, planes.zFar) *
        core::viewMatrix(scene.camera));
    gl->glViewport(x, y, width, height);
    if (depthTexture) {
        gl->glDisable(GL_DEPTH_TEST);
        gl->glEnable(GL_DEPTH_CLAMP);
    } else if (depthTested) {
        gl->glEnable(GL_DEPTH_TEST);
        gl->glEnable(GL_DEPTH_CLAMP);
        gl->glDepthFunc(GL_LEQUAL);
        gl->glDepthMask(GL_FALSE);
    } else {
        gl->glDisable(GL_DEPTH_TEST);
    }
    gl->glUseProgram(entry->id);
    gl->glUniformMatrix4fv(gl->glGetUniformLocation(entry->id, "viewProjection"), 1, GL_FALSE,
                           glm::value_ptr(viewProjection));
    gl->glUniform1f(gl->glGetUniformLocation(entry->id, "depthBias"), depthTested ? kDepthBias : 0.0f);
    if (depthTexture) {
        gl->glActiveTexture(GL_TEXTURE0);
        gl->glBindTexture(GL_TEXTURE_2D, frame.sceneDepth.texture);
        gl->glBindSampler(0, 0);
        gl->glUniform1i(gl->glGetUniformLocation(entry->id, "sceneDepth"), 0);
        gl->glUniform2f(gl->glGetUniformLocation(entry->id, "sceneDepthScale"),
                        float(frame.sceneDepth.width) / float(std::max(frame.width, 1)),
                        float(frame.sceneDepth.height) / float(std::max(frame.height, 1)));
    }
    gl->glBindVertexArray(m_vao);
    gl->glBindBuffer(GL_ARRAY_BUFFER, m_vbo);
    gl->glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(lines.size() * sizeof(OverlayVertex)), lines.data(),
                     GL_STREAM_DRAW);
    gl->glDrawArrays(GL_LINES, 0, GLsizei(lines.size()));
    gl->glBindVertexArray(0);
    if (depthTexture)
        gl->glBindTexture(GL_TEXTURE_2D, 0);
    gl->glUseProgram(0);
    gl->glDisable(GL_DEPTH_CLAMP);
    gl->glDepthFunc(GL_LESS);
    gl->glDepthMask(GL_TRUE);
    gl->glEnable(GL_DEPTH_TEST);
    m_lastVertices += int(lines.size());
    m_lastDepthTestedVertices += depthTested ? int(lines.size()) : 0;
    return true;
}

void OverlayPass::release()
{
    QOpenGLFunctions_3_3_Core *gl = m_cache.gl();
    if (gl && m_vao)
        gl->glDeleteVertexArrays(1, &m_vao);
    if (gl && m_vbo)
        gl->glDeleteBuffers(1, &m_vbo);
    m_vao = m_vbo = 0;
}

}  // namespace ui
