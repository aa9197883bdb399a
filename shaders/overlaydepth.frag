#version 330 core
// The depth-tested overlay lines (the ground grid, the spots' cones) over a frame whose scene
// was drawn at a reduced size (ui::GlRenderer::renderReduced): the frame has no depth of its
// own, so each line fragment compares with the reduced scene's depth at the texel the colour
// stretch showed there (nearest: texel ⌊(x + ½) · scale⌋), as GL_LEQUAL would against that
// depth copied over the frame, with no full-size copy. Depth clamping as the GL path's.
in vec3 lineColour;
out vec4 fragColour;
uniform sampler2D sceneDepth;
uniform vec2 sceneDepthScale;  // texels of sceneDepth per pixel of the frame, per axis
void main()
{
    ivec2 texel = min(ivec2(gl_FragCoord.xy * sceneDepthScale), textureSize(sceneDepth, 0) - 1);
    if (clamp(gl_FragCoord.z, 0.0, 1.0) > texelFetch(sceneDepth, texel, 0).r)
        discard;
    fragColour = vec4(lineColour, 1.0);
}
