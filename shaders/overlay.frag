#version 330 core
in vec3 lineColour;
out vec4 fragColour;
void main() { fragColour = vec4(lineColour, 1.0); }
