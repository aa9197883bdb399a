#version 330 core
in vec3 worldPosition;
uniform vec3 origin;
uniform int ortho;
uniform vec2 depthMap;  // (m0, 1 / range)
void main()
{
    float metric = ortho != 0 ? dot(worldPosition, origin) : length(worldPosition - origin);
    gl_FragDepth = clamp((metric - depthMap.x) * depthMap.y, 0.0, 1.0);
}
