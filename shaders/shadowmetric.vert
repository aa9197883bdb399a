#version 330 core
// The shadow-map pass (ui::ShadowMapPass): each texel holds the caster's metric (|p − origin|
// from an eye, or dot(p, s) along a sun's travel direction s) as the depth
// (m − m0) / range (ShadowMapPlan::depthOffset/Range), nearest wins. The world position is the
// scene pass's (modelMatrix · position in float), so a receiver compares like with like.
layout(location = 0) in vec3 position;
uniform mat4 modelMatrix;
uniform mat4 layerMatrix;
out vec3 worldPosition;
void main()
{
    worldPosition = (modelMatrix * vec4(position, 1.0)).xyz;
    gl_Position = layerMatrix * vec4(worldPosition, 1.0);
}
