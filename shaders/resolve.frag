#version 330 core
// The mean of the accumulated passes (sums: Σ (colour, 1) per covered sample) over every
// sample, an uncovered one counting as the linear background, then clamped and encoded
// (CONTRACT §3), as Accumulator::resolveImage does on the CPU for an export.
uniform sampler2D sums;
uniform float passes;
uniform vec3 background;        // encoded: where nothing is covered
uniform vec3 backgroundLinear;  // the scene's value, for the mean
uniform int srgb;
out vec4 fragColor;
float encode(float x)
{
    float c = clamp(x, 0.0, 1.0);
    return srgb != 0 ? (c <= 0.0031308 ? 12.92 * c : 1.055 * pow(c, 1.0 / 2.4) - 0.055) : c;
}
void main()
{
    vec4 s = texelFetch(sums, ivec2(gl_FragCoord.xy), 0);
    float a = clamp(s.a / passes, 0.0, 1.0);
    vec3 mean = s.a > 0.0 ? a * (s.rgb / s.a) + (1.0 - a) * backgroundLinear : vec3(0.0);
    fragColor = vec4(a > 0.0 ? vec3(encode(mean.r), encode(mean.g), encode(mean.b)) : background, a);
}
