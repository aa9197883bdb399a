#include "core/model/validation.h"

#include "core/model/scaledvector.h"

#include <cmath>
#include <cstdio>
#include <utility>

namespace core {

namespace {

using Check = std::optional<Problem>;

Check problem(std::string where, std::string reason)
{
    return Problem {std::move(where), std::move(reason)};
}

/// `inner` seen from one level up: "lights[1]" + "cutoffDeg" → "lights[1].cutoffDeg".
Check within(const std::string &outer, Check inner)
{
    if (inner)
        inner->where = inner->where.empty() ? outer : outer + "." + inner->where;
    return inner;
}

bool allFinite(const Vec3 &v)
{
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

Check finite(double x, const char *where)
{
    if (!std::isfinite(x))
        return problem(where, "must be finite");
    return std::nullopt;
}

Check finite(const Vec3 &v, const char *where)
{
    if (!allFinite(v))
        return problem(where, "must be finite");
    return std::nullopt;
}

Check nonNegative(const Vec3 &v, const char *where)
{
    if (Check p = finite(v, where))
        return p;
    if (v.x < 0.0 || v.y < 0.0 || v.z < 0.0)
        return problem(where, "must not be negative");
    return std::nullopt;
}

Check nonNegative(double x, const char *where)
{
    if (Check p = finite(x, where))
        return p;
    if (x < 0.0)
        return problem(where, "must not be negative");
    return std::nullopt;
}

Check nonZeroLength(const Vec3 &v, const char *where)
{
    if (Check p = finite(v, where))
        return p;
    if (maxAbsComponent(v) == 0.0)  // exact: any non-zero component gives a direction
        return problem(where, "must not be zero-length");
    return std::nullopt;
}

Check text(const std::string &s, const char *where)
{
    if (!isValidUtf8(s))
        return problem(where, "must be valid UTF-8");
    return std::nullopt;
}

/// CONTRACT §6: a given map names a path the OS can be given (UTF-8, no control character).
Check mapPath(const TextureMap &map, const char *where)
{
    if (map.empty())
        return std::nullopt;
    if (Check p = text(map.path, where))
        return p;
    if (std::optional<std::string> bad = pathProblem(map.path))
        return problem(where, *bad);
    return std::nullopt;
}

/// The first problem of a list of checks, in order.
template<typename... Checks>
Check first(Checks &&...checks)
{
    Check found;
    ((found ? void() : void(found = std::forward<Checks>(checks)())), ...);
    return found;
}

}  // namespace

size_t decodeUtf8(std::string_view text, size_t i, char32_t &cp)
{
    if (i >= text.size())
        return 0;
    const auto c = static_cast<unsigned char>(text[i]);
    if (c < 0x80) {
        cp = c;
        return 1;
    }
    size_t len = 0;
    unsigned char lo = 0x80, hi = 0xBF;
    if (c >= 0xC2 && c <= 0xDF) {
        len = 2;
        cp = c & 0x1F;
    } else if (c >= 0xE0 && c <= 0xEF) {
        len = 3;
        cp = c & 0x0F;
        lo = c == 0xE0 ? 0xA0 : 0x80;
        hi = c == 0xED ? 0x9F : 0xBF;
    } else if (c >= 0xF0 && c <= 0xF4) {
        len = 4;
        cp = c & 0x07;
        lo = c == 0xF0 ? 0x90 : 0x80;
        hi = c == 0xF4 ? 0x8F : 0xBF;
    }
    if (len == 0 || i + len > text.size())
        return 0;
    for (size_t k = 1; k < len; ++k) {
        const auto b = static_cast<unsigned char>(text[i + k]);
        if (b < (k == 1 ? lo : 0x80) || b > (k == 1 ? hi : 0xBF))
            return 0;
        cp = (cp << 6) | (b & 0x3F);
    }
    return len;
}

size_t utf8SequenceLength(std::string_view text, size_t i)
{
    char32_t cp = 0;
    return decodeUtf8(text, i, cp);
}

bool isValidUtf8(std::string_view text)
{
    for (size_t i = 0; i < text.size();) {
        const size_t len = utf8SequenceLength(text, i);
        if (len == 0)
            return false;
        i += len;
    }
    return true;
}

std::optional<std::string> pathProblem(std::string_view path)
{
    if (path.empty())
        return std::string("the path is empty");
    for (size_t i = 0; i < path.size(); ++i) {
        const auto c = static_cast<unsigned char>(path[i]);
        if (c == 0)
            return "the path has a NUL byte (\\x00) at byte " + std::to_string(i + 1);
        if (c < 0x20 || c == 0x7F) {
            char buf[8];
            std::snprintf(buf, sizeof buf, "\\x%02x", c);
            return std::string("the path has a control character (") + buf + ") at byte " +
                   std::to_string(i + 1);
        }
    }
    return std::nullopt;
}

std::optional<Problem> materialProblem(const Material &m)
{
    return first([&] { return text(m.name, "name"); },  //
                 [&] { return nonNegative(m.ka, "ka"); }, [&] { return nonNegative(m.kd, "kd"); },
                 [&] { return nonNegative(m.ks, "ks"); },
                 [&] { return nonNegative(m.shininess, "shininess"); },
                 [&] { return nonNegative(m.km, "km"); }, [&] { return mapPath(m.kdMap, "kdMap"); },
                 [&] { return mapPath(m.ksMap, "ksMap"); });
}

std::optional<Problem> lightProblem(const Light &l)
{
    return first(
        [&] { return text(l.name, "name"); },  //
        [&] { return nonNegative(l.intensity, "intensity"); }, [&] { return finite(l.position, "position"); },
        [&] { return nonZeroLength(l.direction, "direction"); },
        [&] {
            if (Check p = nonNegative(l.attenuation, "attenuation"))
                return p;
            if (l.attenuation == Vec3(0.0))
                return problem("attenuation", "must not be all zero");
            return Check();
        },
        [&] {
            if (Check p = finite(l.cutoffDeg, "cutoffDeg"))
                return p;
            if (l.cutoffDeg < 0.0 || l.cutoffDeg > 180.0)
                return problem("cutoffDeg", "must be within [0, 180]");
            return Check();
        },
        [&] { return nonNegative(l.exponent, "exponent"); }, [&] { return nonNegative(l.radius, "radius"); },
        [&] {
            if (Check p = finite(l.angularDiameterDeg, "angularDiameterDeg"))
                return p;
            if (l.angularDiameterDeg < 0.0 || l.angularDiameterDeg > 90.0)
                return problem("angularDiameterDeg", "must be within [0, 90]");
            return Check();
        },
        [&] {
            if (!l.lookAt)
                return Check();
            if (Check p = text(l.lookAt->object, "lookAt.object"))
                return p;
            return finite(l.lookAt->point, "lookAt.point");
        });
}

std::optional<Problem> cameraProblem(const Camera &c)
{
    return first([&] { return finite(c.eye, "eye"); },  //
                 [&] { return finite(c.target, "target"); }, [&] { return nonZeroLength(c.up, "up"); },
                 [&] {
                     if (Check p = finite(c.fovYDeg, "fovYDeg"))
                         return p;
                     if (!(c.fovYDeg > 0.0 && c.fovYDeg < 180.0))
                         return problem("fovYDeg", "must be within (0, 180)");
                     return Check();
                 },
                 [&] {
                     if (c.eye == c.target)
                         return problem("target", "must differ from the eye position");
                     // lookAt needs up × (target − eye) ≠ 0; compare the sine of the angle
                     // between them with a tolerance, because nearly parallel vectors give a
                     // degenerate (noisy) view basis too. Both vectors scaled to unit length
                     // first (scaledvector.h): up = [0, 1e-200, 0] and an eye at 1e308 or
                     // 1e-300 are valid, and the unscaled products overflow or underflow there.
                     const double sine = sineBetween(c.up, unitDirection(c.eye, c.target));
                     if (!(sine > 1e-9))
                         return problem("up", "up is parallel to the view direction");
                     return Check();
                 });
}

std::optional<Problem> illuminationProblem(const Illumination &i)
{
    if (i.bounces < 0 || i.bounces > kMaxBounces)
        return problem("bounces", "must be within [0, " + std::to_string(kMaxBounces) + "]");
    return nonNegative(i.environment, "environment");
}

std::optional<Problem> objectProblem(const Object &o)
{
    const Geometry &g = o.geometry;
    return first([&] { return text(o.name, "name"); },  //
                 [&] { return text(g.file, "geometry.file"); },
                 [&] {
                     if (auto bad = pathProblem(g.file); bad && !g.file.empty())
                         return problem("geometry.file", *bad);
                     return Check();
                 },
                 [&] {
                     if (g.segments < 3 || g.segments > kMaxSphereSegments)
                         return problem("geometry.segments",
                                        "must be within [3, " + std::to_string(kMaxSphereSegments) + "]");
                     return Check();
                 },
                 [&] {
                     if (!(g.creaseAngleDeg >= 0.0 && g.creaseAngleDeg <= 180.0))
                         return problem("geometry.creaseAngleDeg", "must be within [0, 180]");
                     return Check();
                 },
                 [&] {
                     if (g.kind == GeometryKind::File && g.file.empty())
                         return problem("geometry.file", "must not be empty");
                     return Check();
                 },
                 [&] { return finite(o.transform.translate, "transform.translate"); },
                 [&] { return finite(o.transform.rotateDeg, "transform.rotateDeg"); },
                 [&] { return finite(o.transform.scale, "transform.scale"); },
                 [&] { return within("material", materialProblem(o.material)); },
                 [&] { return text(o.materialRef, "material"); });
}

std::optional<Problem> sceneProblem(const Scene &s)
{
    if (Check p = within("camera", cameraProblem(s.camera)))
        return p;
    if (Check p = finite(s.background, "background"))
        return p;
    if (Check p = within("illumination", illuminationProblem(s.illumination)))
        return p;
    for (size_t i = 0; i < s.lights.size(); ++i)
        if (Check p = lightProblem(s.lights[i]))
            return within("lights[" + std::to_string(i) + "]", std::move(p));
    for (size_t i = 0; i < s.objects.size(); ++i)
        if (Check p = objectProblem(s.objects[i]))
            return within("objects[" + std::to_string(i) + "]", std::move(p));
    for (size_t i = 0; i < s.views.size(); ++i) {
        const std::string where = "views[" + std::to_string(i) + "]";
        if (!isValidUtf8(s.views[i].name))
            return problem(where + ".name", "must be valid UTF-8");
        if (Check p = within(where, cameraProblem(s.views[i].camera)))
            return p;
    }
    return std::nullopt;
}

}  // namespace core
