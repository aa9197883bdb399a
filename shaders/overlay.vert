#version 330 core
// The overlay lines (ui::OverlayPass): light gizmos, the probe's arrows, the transform
// handles, world space, coloured per vertex.
layout(location = 0) in vec3 position;
layout(location = 1) in vec3 colour;
uniform mat4 viewProjection;
out vec3 lineColour;
void main()
{
    gl_Position = viewProjection * vec4(position, 1.0);
    lineColour = colour;
}
