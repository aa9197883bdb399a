#include "core/model/bakedconstants.h"

#include <charconv>
#include <cmath>

namespace core {

std::optional<std::string> glslFloatLiteral(float x)
{
    if (!std::isfinite(x))
        return std::nullopt;
    char buffer[64];
    // Shortest round-trip form (std::to_chars without a precision): strtof, which Mesa's GLSL
    // lexer uses, reads it back as exactly x.
    const std::to_chars_result r = std::to_chars(buffer, buffer + sizeof buffer, x);
    std::string s(buffer, r.ptr);
    if (s.find_first_of(".e") == std::string::npos)
        s += ".0";  // "1" would be an int literal
    return s;
}

glm::vec3 ambientTerm(const MaterialT<float> &m, const GpuLights &lights)
{
    glm::vec3 sum(0.0f);
    const auto t = static_cast<std::size_t>(LightType::Ambient);
    for (int i = lights.first[t]; i < lights.first[t] + lights.count[t]; ++i) {
        const GpuLight &l = lights.lights[std::size_t(i)];
        sum += m.ka * glm::vec3(l.I[0], l.I[1], l.I[2]);
    }
    return sum;
}

namespace {

bool appendFloat(std::string &out, float x)
{
    const std::optional<std::string> s = glslFloatLiteral(x);
    if (!s)
        return false;
    out += *s;
    return true;
}

bool appendVec3(std::string &out, const float (&v)[3])
{
    out += "vec3(";
    for (int k = 0; k < 3; ++k) {
        if (k)
            out += ", ";
        if (!appendFloat(out, v[k]))
            return false;
    }
    out += ')';
    return true;
}

bool appendVec3(std::string &out, const glm::vec3 &v)
{
    const float a[3] = {v.x, v.y, v.z};
    return appendVec3(out, a);
}

}  // namespace

std::string glslBakedLights(const GpuLights &lights)
{
    if (lights.lights.empty())
        return {};
    std::string out = "#define BAKED_LIGHTS Light[" + std::to_string(lights.lights.size()) + "](";
    bool first = true;
    for (const GpuLight &l : lights.lights) {
        if (!first)
            out += ", ";
        first = false;
        // The struct's field order (phongshading.glsl's Light, core::GpuLight's rows).
        out += "Light(";
        if (!appendVec3(out, l.position))
            return {};
        out += ", " + std::to_string(l.type) + ", ";
        if (!appendVec3(out, l.s))
            return {};
        out += ", ";
        if (!appendFloat(out, l.coneChord2))
            return {};
        out += ", ";
        if (!appendVec3(out, l.I))
            return {};
        out += ", ";
        if (!appendFloat(out, l.exponent))
            return {};
        out += ", ";
        if (!appendVec3(out, l.attenuation))
            return {};
        out += ", " + std::to_string(l.flags) + ")";
    }
    out += ")\n";
    return out;
}

std::string glslBakedMaterial(const MaterialT<float> &m, const glm::vec3 &ambient)
{
    std::string out = "#define BAKED_MATERIAL 1\n#define BAKED_KD ";
    if (!appendVec3(out, m.kd))
        return {};
    out += "\n#define BAKED_KS ";
    if (!appendVec3(out, m.ks))
        return {};
    out += "\n#define BAKED_ALPHA ";
    if (!appendFloat(out, m.alpha))
        return {};
    out += "\n#define BAKED_AMBIENT ";
    if (!appendVec3(out, ambient))
        return {};
    out += '\n';
    return out;
}

std::string glslBakedEye(const glm::vec3 &eye)
{
    std::string out = "#define BAKED_EYE ";
    if (!appendVec3(out, eye))
        return {};
    out += '\n';
    return out;
}

}  // namespace core
