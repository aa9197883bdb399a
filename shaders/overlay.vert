#version 330 core
// The overlay lines (ui::OverlayPass): light gizmos, the probe's arrows, the transform
// handles, the ground grid, world space, coloured per vertex. depthBias: how far towards the
// eye a depth-tested line is moved in clip space (0 for the lines drawn over everything).
layout(location = 0) in vec3 position;
layout(location = 1) in vec3 colour;
uniform mat4 viewProjection;
uniform float depthBias;
out vec3 lineColour;
void main()
{
    gl_Position = viewProjection * vec4(position, 1.0);
    gl_Position.z -= depthBias * gl_Position.w;
    lineColour = colour;
}
