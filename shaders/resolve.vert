#version 330 core
// One triangle over the whole viewport (ui::Accumulator's resolve of the progressive view).
void main()
{
    vec2 p = vec2(float((gl_VertexID & 1) * 4 - 1), float((gl_VertexID >> 1) * 4 - 1));
    gl_Position = vec4(p, 0.0, 1.0);
}
