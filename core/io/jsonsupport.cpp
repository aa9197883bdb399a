#include "core/io/jsonsupport.h"

#include "core/io/errorline.h"
#include "core/model/lighttypes.h"
#include "core/model/names.h"
#include "core/model/validation.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <limits>
#include <optional>

namespace core::jsonio {

namespace {

[[noreturn]] void fail(const JsonPath &where, std::string reason)
{
    throw JsonReadError {where.str(), std::move(reason)};
}

/// One pass over the raw bytes before nlohmann sees them: rejects invalid UTF-8 (anywhere, so
/// that the error has a line and column even outside strings) and nesting deeper than
/// kMaxJsonDepth, at the byte where it happens. Returns the offending offset and reason.
std::optional<std::pair<size_t, std::string>> prescan(std::string_view text)
{
    const size_t n = text.size();
    int depth = 0;
    bool inString = false;
    size_t stringStart = 0;
    size_t i = 0;
    while (i < n) {
        const auto c = static_cast<unsigned char>(text[i]);
        if (inString && i - stringStart > kMaxStringTokenBytes)
            return std::pair {stringStart, "a string longer than " + std::to_string(kMaxStringTokenBytes) +
                                               " bytes (the limit for any string in the file)"};
        if (c < 0x80) {
            if (inString) {
                if (c == '\\' && i + 1 < n && static_cast<unsigned char>(text[i + 1]) < 0x80) {
                    i += 2;  // an escaped quote must not end the string
                    continue;
                }
                if (c == '"')
                    inString = false;
            } else if (c == '"') {
                inString = true;
                stringStart = i;
            } else if (c == '[' || c == '{') {
                if (++depth > kMaxJsonDepth)
                    return std::pair {i,
                                      "nesting is deeper than " + std::to_string(kMaxJsonDepth) + " levels"};
            } else if (c == ']' || c == '}') {
                --depth;  // unbalanced input is the parser's to report
            }
            ++i;
            continue;
        }
        const size_t len = utf8SequenceLength(text, i);
        if (len == 0) {
            char buf[8];
            std::snprintf(buf, sizeof buf, "0x%02x", c);
            return std::pair {i, std::string("invalid UTF-8 (byte ") + buf + ")"};
        }
        i += len;
    }
    return std::nullopt;
}

/// nlohmann's message without its "[json.exception…] parse error at line…: " prefix and its
/// "; last read: '…'" echo (the position is reported separately, from the byte offset).
std::string cleanParseReason(const std::string &what)
{
    std::string s = what;
    if (const size_t col = s.find("column "); col != std::string::npos) {
        if (const size_t colon = s.find(": ", col); colon != std::string::npos)
            s = s.substr(colon + 2);
    } else if (const size_t bracket = s.find("] "); bracket != std::string::npos) {
        s = s.substr(bracket + 2);
    }
    if (const size_t lr = s.find("; last read: "); lr != std::string::npos) {
        const size_t next = s.find("; expected", lr + 1);
        s.erase(lr, next == std::string::npos ? std::string::npos : next - lr);
    }
    return s;
}

/// A DOM-building SAX handler. Unlike nlohmann's own DOM parser it keeps the byte position of a
/// number overflow (1e999), rejects duplicate keys, stores only what the schema names (so that
/// a 64 MiB array nobody reads costs no memory), holds arrays to the schema's limits and checks
/// the header the moment its values arrive. Paths are built only for an error.
class SchemaDomBuilder final : public nlohmann::json_sax<Json>
{
public:
    SchemaDomBuilder(Json &root, const JsonSchema *schema, const HeaderRule *header) :
        m_root(root), m_rootSchema(schema), m_header(header)
    { }

    bool null() override { return scalar(Json(nullptr)); }
    bool boolean(bool v) override { return scalar(Json(v)); }
    bool number_integer(number_integer_t v) override { return scalar(Json(v)); }
    bool number_unsigned(number_unsigned_t v) override { return scalar(Json(v)); }
    bool number_float(number_float_t v, const string_t &text) override
    {
        return scalar(Json(v == 0.0 ? underflowed(text, v) : v));
    }
    bool string(string_t &v) override { return scalar(Json(std::move(v))); }
    bool binary(binary_t &) override { return scalar(Json(nullptr)); }  // not in JSON text
    bool start_object(std::size_t) override { return open(true); }
    bool start_array(std::size_t) override { return open(false); }
    bool end_object() override { return close(); }
    bool end_array() override { return close(); }

    bool key(string_t &k) override
    {
        if (m_skip > 0)
            return true;
        Frame &top = m_stack.back();
        top.skipChild = false;
        top.childSchema = nullptr;
        if (top.schema) {
            const JsonSchema::Member *m = nullptr;
            for (size_t i = 0; i < top.schema->memberCount; ++i)
                if (top.schema->members[i].key == k)
                    m = &top.schema->members[i];
            if (!m) {
                top.skipChild = true;  // unknown keys are ignored (CONTRACT §2)
                return true;
            }
            top.childSchema = m->schema;
        } else if (m_rootSchema) {
            top.skipChild = true;  // a leaf object: its keys are never read
            return true;
        }
        if (top.value->contains(k)) {
            m_readError = JsonReadError {containerPath(m_stack.size()) + (m_stack.size() > 1 ? "." : "") + k,
                                         "duplicate key"};
            return false;
        }
        top.key = std::move(k);
        return true;
    }

    bool parse_error(std::size_t position, const std::string &lastToken,
                     const nlohmann::json::exception &ex) override
    {
        m_errorPosition = position;
        m_errorToken = lastToken;
        m_errorId = ex.id;
        m_errorWhat = ex.what();
        return false;
    }

    /// A problem found while building (duplicate key, limit, header), with its path.
    std::optional<JsonReadError> m_readError;
    size_t m_errorPosition = 0;
    std::string m_errorToken;
    int m_errorId = 0;
    std::string m_errorWhat;

private:
    /// A literal that is not zero but underflows to 0 (1e-400) is read as the smallest
    /// subnormal of its sign, as 4.9e-324 is: one rule for every tiny number, so an integer
    /// field refuses both and a coefficient reads both as (nearly) 0 (docs/numerics.md).
    static double underflowed(const string_t &text, double zero)
    {
        for (const char c : text) {
            if (c == 'e' || c == 'E')
                break;
            if (c >= '1' && c <= '9')
                return std::copysign(std::numeric_limits<double>::denorm_min(), text[0] == '-' ? -1.0 : 1.0);
        }
        return zero;
    }

    struct Frame
    {
        Json *value;
        const JsonSchema *schema;  // nullptr: a leaf container (or no schema at all)
        std::string key;           // object: the current key
        size_t count = 0;          // array: elements seen
        bool skipChild = false;    // object: the current key's value is dropped
        const JsonSchema *childSchema = nullptr;
    };

    /// The path of the container at depth `depth` (1 = the root container).
    std::string containerPath(size_t depth) const
    {
        std::string out;
        for (size_t i = 0; i + 1 < depth; ++i) {
            const Frame &f = m_stack[i];
            if (f.value->is_array()) {
                out += '[' + std::to_string(f.count - 1) + ']';
            } else {
                if (!out.empty())
                    out += '.';
                out += f.key;
            }
        }
        return out;
    }

    /// The path of the value just placed (decide() has counted it).
    std::string valuePath() const
    {
        std::string out = containerPath(m_stack.size());
        if (m_stack.empty())
            return out;
        const Frame &f = m_stack.back();
        if (f.value->is_array())
            return out + '[' + std::to_string(f.count - 1) + ']';
        return out + (out.empty() ? "" : ".") + f.key;
    }

    enum class Place { Drop, Store, StoreEmpty };
    /// Where the next value goes, and (for a container) its schema.
    Place decide(const JsonSchema *&schema)
    {
        schema = nullptr;
        if (m_stack.empty()) {
            schema = m_rootSchema;
            return Place::Store;
        }
        Frame &top = m_stack.back();
        if (top.value->is_object()) {
            if (top.skipChild)
                return Place::Drop;
            schema = top.childSchema;
            return Place::Store;
        }
        const size_t index = top.count++;
        if (top.schema) {
            if (index >= top.schema->maxElements) {
                m_readError = JsonReadError {containerPath(m_stack.size()),
                                             "more than " + std::to_string(top.schema->maxElements) + " " +
                                                 top.schema->elementNoun + " (the limit)"};
                return Place::Drop;
            }
            schema = top.schema->element;
            return Place::Store;
        }
        if (!m_rootSchema)
            return Place::Store;  // no schema: the whole document
        return index < kLeafArrayKeep ? Place::StoreEmpty : Place::Drop;
    }

    Json *put(Json &&v)
    {
        if (m_stack.empty()) {
            m_root = std::move(v);
            return &m_root;
        }
        Frame &top = m_stack.back();
        if (top.value->is_array()) {
            top.value->push_back(std::move(v));
            return &top.value->back();
        }
        Json &slot = (*top.value)[top.key];
        slot = std::move(v);
        return &slot;
    }

    bool scalar(Json &&v)
    {
        if (m_skip > 0)
            return true;
        const JsonSchema *schema = nullptr;
        const Place place = decide(schema);
        if (m_readError)
            return false;
        if (place == Place::Drop)
            return true;
        const bool headerKey = m_header && m_stack.size() == 1 && m_stack[0].value->is_object() &&
                               (m_stack[0].key == "format" || m_stack[0].key == "version");
        if (!headerKey && v.is_string() && v.get_ref<const std::string &>().size() > kMaxStringBytes) {
            m_readError = JsonReadError {valuePath(), "is longer than " + std::to_string(kMaxStringBytes) +
                                                          " bytes (the limit for a string)"};
            return false;
        }
        Json *stored = put(std::move(v));
        if (headerKey)
            return checkHeaderValue(m_stack[0].key == "format", *stored);
        return true;
    }

    bool open(bool object)
    {
        if (m_skip > 0) {
            ++m_skip;
            return true;
        }
        const JsonSchema *schema = nullptr;
        const Place place = decide(schema);
        if (m_readError)
            return false;
        if (place == Place::Drop) {
            m_skip = 1;
            return true;
        }
        Json *where = put(object ? Json::object() : Json::array());
        if (place == Place::StoreEmpty) {
            m_skip = 1;  // an element of a leaf array: its type is kept, its content never read
            return true;
        }
        // A container of the kind its schema expects is read by the schema; any other (an
        // object where an array belongs, a container at a leaf) is a leaf.
        if (schema && !(object ? schema->members != nullptr : schema->maxElements > 0))
            schema = nullptr;
        if (!schema && m_rootSchema && object) {
            m_skip = 1;  // a leaf object is stored empty: "must be …" is all a reader says of it
            return true;
        }
        m_stack.push_back(Frame {where, schema, std::string(), 0, false, nullptr});
        return true;
    }

    bool close()
    {
        if (m_skip > 0) {
            --m_skip;
            return true;
        }
        m_stack.pop_back();
        return true;
    }

    /// "format" and "version" are checked the moment both are known (a wrong format at once).
    bool checkHeaderValue(bool isFormat, const Json &value)
    {
        (isFormat ? m_format : m_version) = &value;
        try {
            if (m_format) {
                checkFormatValue(*m_format, m_header->format);
                if (m_version)
                    checkVersionValue(*m_version, m_header->maxVersion);
            }
        } catch (const JsonReadError &e) {
            m_readError = e;
            return false;
        }
        return true;
    }

    Json &m_root;
    const JsonSchema *m_rootSchema;
    const HeaderRule *m_header;
    const Json *m_format = nullptr;
    const Json *m_version = nullptr;
    std::vector<Frame> m_stack;
    int m_skip = 0;  // depth inside a dropped container
};

LightType parseLightType(const std::string &s, const JsonPath &path)
{
    if (const std::optional<LightType> type = fromName<LightType>(s))
        return *type;
    // "(expected "ambient", "point", "directional" or "spot")", from the table.
    fail(path, "unknown light type \"" + s + "\" (expected " + expectedNames<LightType>() + ")");
}

}  // namespace

void check(const std::optional<Problem> &problem, const JsonPath &path)
{
    if (problem)
        fail(path.key(problem->where), problem->reason);
}

std::string lineColumn(std::string_view text, size_t offset)
{
    offset = std::min(offset, text.size());
    size_t line = 1, column = 1;
    for (size_t i = 0; i < offset; ++i) {
        const auto c = static_cast<unsigned char>(text[i]);
        if (c == '\n') {
            ++line;
            column = 1;
        } else if ((c & 0xC0) != 0x80) {  // continuation bytes belong to the previous column
            ++column;
        }
    }
    return "line " + std::to_string(line) + ", column " + std::to_string(column);
}

Result<Json> parseJsonText(const std::string &text, const std::string &fileLabel, const JsonSchema *schema,
                           const HeaderRule *header)
{
    if (auto bad = prescan(text))
        return Error {fileLabel, lineColumn(text, bad->first), bad->second};

    Json root;
    SchemaDomBuilder builder(root, schema, header);
    const bool ok = Json::sax_parse(text, &builder, Json::input_format_t::json, /*strict=*/true);
    if (ok)
        return root;
    if (builder.m_readError)
        return Error {fileLabel, builder.m_readError->where, builder.m_readError->reason};
    // nlohmann's position is the count of characters read, i.e. the 1-based offset of the last
    // one; a number overflow is reported at the start of the number.
    size_t offset = builder.m_errorPosition == 0 ? 0 : builder.m_errorPosition - 1;
    std::string reason = cleanParseReason(builder.m_errorWhat);
    if (builder.m_errorId == 406) {
        offset = builder.m_errorPosition >= builder.m_errorToken.size()
                     ? builder.m_errorPosition - builder.m_errorToken.size()
                     : 0;
        reason = "number " + builder.m_errorToken + " is out of range of a double";
    }
    return Error {fileLabel, lineColumn(text, offset), reason};
}

std::string errnoText(int err)
{
    std::string s = std::strerror(err);
    if (!s.empty() && s[0] >= 'A' && s[0] <= 'Z' && !(s.size() > 1 && s[1] >= 'A' && s[1] <= 'Z'))
        s[0] = static_cast<char>(s[0] - 'A' + 'a');
    return s;
}

Result<std::string> readFileBytes(const std::string &path, size_t maxBytes)
{
    if (auto bad = pathProblem(path))
        return Error {path, "", *bad};
    // O_NONBLOCK: opening a FIFO for reading would otherwise wait for a writer forever.
    const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
    if (fd < 0)
        return Error {path, "", "cannot open: " + errnoText(errno)};
    struct Closer
    {
        int fd;
        ~Closer() { ::close(fd); }
    } closer {fd};

    struct stat st
    { };
    if (::fstat(fd, &st) != 0)
        return Error {path, "", "cannot read: " + errnoText(errno)};
    if (S_ISDIR(st.st_mode))
        return Error {path, "", "is a directory, not a file"};
    if (!S_ISREG(st.st_mode))
        return Error {path, "", "is not a regular file"};
    const std::string limit = std::to_string(maxBytes) + " bytes";
    if (static_cast<unsigned long long>(st.st_size) > maxBytes)
        return Error {path, "",
                      "is too large (" + std::to_string(st.st_size) + " bytes; the limit is " + limit + ")"};

    std::string text;
    // Capacity for the end-of-file probe below too: growing the string at the end would copy
    // it, and for a 64 MiB file hold both copies at once (a peak of 2× the file).
    text.reserve(static_cast<size_t>(st.st_size) + 4096);
    text.resize(static_cast<size_t>(st.st_size));
    size_t got = 0;
    for (;;) {
        if (got == text.size()) {
            if (text.size() > maxBytes)
                return Error {path, "", "is too large (the limit is " + limit + ")"};
            text.resize(text.size() + 4096);  // the file grew since fstat
        }
        const ssize_t r = ::read(fd, text.data() + got, text.size() - got);
        if (r < 0) {
            if (errno == EINTR)
                continue;
            return Error {path, "", "cannot read: " + errnoText(errno)};
        }
        if (r == 0)
            break;
        got += static_cast<size_t>(r);
    }
    text.resize(got);
    if (text.size() > maxBytes)
        return Error {path, "", "is too large (the limit is " + limit + ")"};
    if (text.empty())
        return Error {path, "", "is empty"};
    return text;
}

Result<std::string> readTextFile(const std::string &path, size_t maxBytes)
{
    Result<std::string> text = readFileBytes(path, maxBytes);
    if (text && text.value().find('\0') != std::string::npos)
        return Error {path, "", "is a binary file, not JSON text (it contains NUL bytes)"};
    return text;
}

std::string JsonPath::str() const
{
    // Collect the links root-first, then join: "a", ".b", "[3]".
    const JsonPath *links[kMaxJsonDepth * 2 + 8];
    size_t n = 0;
    for (const JsonPath *p = this; p && n < std::size(links); p = p->m_parent)
        links[n++] = p;
    std::string out;
    while (n > 0) {
        const JsonPath &l = *links[--n];
        if (l.m_kind == Kind::Key && !l.m_key.empty()) {
            if (!out.empty())
                out += '.';
            out += l.m_key;
        } else if (l.m_kind == Kind::Index) {
            out += '[' + std::to_string(l.m_index) + ']';
        }
    }
    return out;
}

void expectObject(const Json &j, const JsonPath &path)
{
    if (!j.is_object())
        fail(path, "must be an object");
}

const Json *member(const Json &obj, std::string_view key)
{
    const auto it = obj.find(key);
    return it == obj.end() ? nullptr : &*it;
}

const Json &required(const Json &obj, std::string_view key, const JsonPath &path)
{
    const Json *m = member(obj, key);
    if (!m)
        fail(path.key(key), "is required");
    return *m;
}

double readNumber(const Json &j, const JsonPath &path)
{
    if (!j.is_number())
        fail(path, "must be a number");
    const double x = j.get<double>();
    if (!std::isfinite(x))
        fail(path, "must be finite");
    return x;
}

long long readInteger(const Json &j, const JsonPath &path, long long lo, long long hi)
{
    const std::string range = "must be within [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
    if (j.is_number_unsigned()) {
        const auto u = j.get<unsigned long long>();
        if (u > static_cast<unsigned long long>(hi) || static_cast<long long>(u) < lo)
            fail(path, range);
        return static_cast<long long>(u);
    }
    long long v = 0;
    if (j.is_number_integer()) {
        v = j.get<long long>();
    } else if (j.is_number_float()) {
        const double d = j.get<double>();
        if (!std::isfinite(d) || d != std::floor(d))
            fail(path, "must be an integer");
        if (d < static_cast<double>(lo) || d > static_cast<double>(hi))
            fail(path, range);
        v = static_cast<long long>(d);
    } else {
        fail(path, "must be an integer");
    }
    if (v < lo || v > hi)
        fail(path, range);
    return v;
}

bool readBool(const Json &j, const JsonPath &path)
{
    if (!j.is_boolean())
        fail(path, "must be true or false");
    return j.get<bool>();
}

std::string readString(const Json &j, const JsonPath &path)
{
    if (!j.is_string())
        fail(path, "must be a string");
    return j.get<std::string>();
}

Vec3 readVec3(const Json &j, const JsonPath &path)
{
    if (!j.is_array() || j.size() != 3 || !j[0].is_number() || !j[1].is_number() || !j[2].is_number())
        fail(path, "must be an array of 3 numbers");
    const Vec3 v(j[0].get<double>(), j[1].get<double>(), j[2].get<double>());
    if (!std::isfinite(v.x) || !std::isfinite(v.y) || !std::isfinite(v.z))
        fail(path, "must be finite");
    return v;
}

void checkFormatValue(const Json &value, std::string_view format)
{
    const std::string f = readString(value, "format");
    if (f != format)
        fail("format", "unknown format \"" + f + "\" (expected \"" + std::string(format) + "\")");
}

void checkVersionValue(const Json &vj, int maxVersion)
{
    if (!vj.is_number())
        fail("version", "must be an integer");
    if (vj.is_number_float() && vj.get<double>() != std::floor(vj.get<double>()))
        fail("version", "must be an integer");
    const double v = vj.get<double>();
    if (v < 1.0)
        fail("version", "must be at least 1");
    if (v > maxVersion) {
        char buf[64];
        std::snprintf(buf, sizeof buf, "%.0f", v);
        fail("version", std::string("version ") + buf + " is newer than this program reads (" +
                            std::to_string(maxVersion) + ")");
    }
}

void checkHeader(const Json &root, std::string_view format, int maxVersion)
{
    checkFormatValue(required(root, "format", ""), format);
    checkVersionValue(required(root, "version", ""), maxVersion);
}

Material readMaterial(const Json &j, const JsonPath &path)
{
    expectObject(j, path);
    Material m;
    if (const Json *name = member(j, "name"))
        m.name = readString(*name, path.key("name"));
    m.ka = readVec3(required(j, "ka", path), path.key("ka"));
    m.kd = readVec3(required(j, "kd", path), path.key("kd"));
    m.ks = readVec3(required(j, "ks", path), path.key("ks"));
    m.shininess = readNumber(required(j, "shininess", path), path.key("shininess"));
    if (const Json *km = member(j, "km"))  // CONTRACT §5, optional
        m.km = readVec3(*km, path.key("km"));
    // CONTRACT §6, optional: the paths only; core::loadSceneTextures reads the images.
    if (const Json *map = member(j, "kdMap"))
        m.kdMap.path = readString(*map, path.key("kdMap"));
    if (const Json *map = member(j, "ksMap"))
        m.ksMap.path = readString(*map, path.key("ksMap"));
    check(materialProblem(m), path);
    return m;
}

Light readLight(const Json &j, const JsonPath &path)
{
    expectObject(j, path);
    Light l;
    const JsonPath typePath = path.key("type");
    l.type = parseLightType(readString(required(j, "type", path), typePath), typePath);
    const bool positioned = usesField(l.type, kFieldPosition);
    const bool aimed = usesField(l.type, kFieldDirection);

    if (const Json *v = member(j, "name"))
        l.name = readString(*v, path.key("name"));
    if (const Json *v = member(j, "enabled"))
        l.enabled = readBool(*v, path.key("enabled"));
    l.intensity = readVec3(required(j, "intensity", path), path.key("intensity"));

    // Fields the type uses are required (or defaulted per the contract); fields it does not use
    // are still read when present, so an editor that switched a light's type loses nothing.
    auto vec = [&](const char *key, bool need, Vec3 &out) {
        const Json *v = need ? &required(j, key, path) : member(j, key);
        if (v)
            out = readVec3(*v, path.key(key));
    };
    auto num = [&](const char *key, bool need, double &out) {
        const Json *v = need ? &required(j, key, path) : member(j, key);
        if (v)
            out = readNumber(*v, path.key(key));
    };
    vec("position", positioned, l.position);
    vec("direction", aimed, l.direction);
    vec("attenuation", false, l.attenuation);
    num("cutoffDeg", usesField(l.type, kFieldCone), l.cutoffDeg);
    num("exponent", false, l.exponent);
    // CONTRACT §4 (optional everywhere; read when present whatever the type, as above).
    if (const Json *v = member(j, "shadows"))
        l.shadows = readBool(*v, path.key("shadows"));
    num("radius", false, l.radius);
    num("angularDiameterDeg", false, l.angularDiameterDeg);
    // The editor's extension: what a spot stays aimed at ({"object": NAME} or {"point": [x, y, z]}).
    if (const Json *v = member(j, "lookAt")) {
        const JsonPath at = path.key("lookAt");
        expectObject(*v, at);
        Light::LookAt look;
        if (const Json *object = member(*v, "object"))
            look.object = readString(*object, at.key("object"));
        else
            look.point = readVec3(required(*v, "point", at), at.key("point"));
        l.lookAt = look;
    }
    check(lightProblem(l), path);
    return l;
}

std::vector<Light> readLights(const Json &j, const JsonPath &path)
{
    if (!j.is_array())
        fail(path, "must be an array");
    std::vector<Light> lights;
    lights.reserve(j.size());
    for (size_t i = 0; i < j.size(); ++i)
        lights.push_back(readLight(j[i], path.index(i)));
    return lights;
}

OrderedJson numberJson(double x)
{
    if (std::isfinite(x) && x == std::floor(x) && std::fabs(x) < 9007199254740992.0 &&
        !(x == 0.0 && std::signbit(x)))
        return OrderedJson(static_cast<long long>(x));
    return OrderedJson(x);
}

OrderedJson vec3Json(const Vec3 &v)
{
    return OrderedJson::array({numberJson(v.x), numberJson(v.y), numberJson(v.z)});
}

OrderedJson materialJson(const Material &m)
{
    OrderedJson j = OrderedJson::object();
    j["name"] = m.name;
    j["ka"] = vec3Json(m.ka);
    j["kd"] = vec3Json(m.kd);
    j["ks"] = vec3Json(m.ks);
    j["shininess"] = numberJson(m.shininess);
    if (m.km != Material {}.km)
        j["km"] = vec3Json(m.km);  // CONTRACT §5: only when not the default
    if (!m.kdMap.empty())
        j["kdMap"] = m.kdMap.path;  // CONTRACT §6: only when given
    if (!m.ksMap.empty())
        j["ksMap"] = m.ksMap.path;
    return j;
}

OrderedJson lightJson(const Light &l)
{
    const Light defaults;
    const bool positioned = usesField(l.type, kFieldPosition);
    const bool aimed = usesField(l.type, kFieldDirection);
    const bool cone = usesField(l.type, kFieldCone);
    const bool attenuated = usesField(l.type, kFieldAttenuation);
    OrderedJson j = OrderedJson::object();
    j["type"] = std::string(nameOf(l.type));
    if (!l.name.empty())
        j["name"] = l.name;
    j["enabled"] = l.enabled;
    j["intensity"] = vec3Json(l.intensity);
    // What the type uses is always written; what it ignores only when it differs from the
    // default, so that the round trip is exact without cluttering ambient lights.
    if (positioned || l.position != defaults.position)
        j["position"] = vec3Json(l.position);
    if (aimed || l.direction != defaults.direction)
        j["direction"] = vec3Json(l.direction);
    if (cone || l.cutoffDeg != defaults.cutoffDeg)
        j["cutoffDeg"] = numberJson(l.cutoffDeg);
    if (cone || l.exponent != defaults.exponent)
        j["exponent"] = numberJson(l.exponent);
    if (attenuated || l.attenuation != defaults.attenuation)
        j["attenuation"] = vec3Json(l.attenuation);
    // CONTRACT §4: optional, written only when they differ from the default, so that a scene
    // without shadows is written exactly as before.
    if (l.shadows != defaults.shadows)
        j["shadows"] = l.shadows;
    if (l.radius != defaults.radius)
        j["radius"] = numberJson(l.radius);
    if (l.angularDiameterDeg != defaults.angularDiameterDeg)
        j["angularDiameterDeg"] = numberJson(l.angularDiameterDeg);
    if (l.lookAt) {
        if (!l.lookAt->object.empty())
            j["lookAt"] = OrderedJson {{"object", l.lookAt->object}};
        else
            j["lookAt"] = OrderedJson {{"point", vec3Json(l.lookAt->point)}};
    }
    return j;
}

namespace {

/// Pretty printing with 2-space indent, except that an array of scalars ("eye": [0, 0, 4])
/// stays on one line. Scalars are printed by nlohmann (exact shortest doubles, JSON escapes);
/// a string that is not UTF-8 (only possible from a caller's value) gets U+FFFD instead of
/// throwing. Recursion is bounded by the documents we build (≤ 5 levels).
void appendPretty(std::string &out, const OrderedJson &j, size_t indent)
{
    const auto scalar = [](const OrderedJson &v) {
        return v.dump(-1, ' ', false, OrderedJson::error_handler_t::replace);
    };
    const bool flatArray = j.is_array() && std::none_of(j.begin(), j.end(), [](const OrderedJson &e) {
                               return e.is_structured();
                           });
    if (!j.is_structured() || j.empty() || flatArray) {
        if (!j.is_structured()) {
            out += scalar(j);
            return;
        }
        out += j.is_object() ? "{" : "[";
        bool first = true;
        for (const OrderedJson &e : j) {
            out += first ? "" : ", ";
            out += scalar(e);
            first = false;
        }
        out += j.is_object() ? "}" : "]";
        return;
    }
    const std::string pad(indent + 2, ' ');
    out += j.is_object() ? "{\n" : "[\n";
    bool first = true;
    for (auto it = j.begin(); it != j.end(); ++it) {
        out += first ? "" : ",\n";
        first = false;
        out += pad;
        if (j.is_object()) {
            out += scalar(OrderedJson(it.key()));
            out += ": ";
        }
        appendPretty(out, it.value(), indent + 2);
    }
    out += "\n" + std::string(indent, ' ') + (j.is_object() ? "}" : "]");
}

}  // namespace

std::string dumpDocument(const OrderedJson &doc)
{
    std::string out;
    appendPretty(out, doc, 0);
    out += "\n";
    return out;
}

namespace {

using M = JsonSchema::Member;
// Every key a reader of this folder reads; keep in step with readCamera, readLight, readObject …
const M kCameraMembers[] = {{"eye", nullptr}, {"target", nullptr}, {"up", nullptr}, {"fovYDeg", nullptr}};
const JsonSchema kCamera {kCameraMembers, std::size(kCameraMembers)};
const M kShadingMembers[] = {{"reflection", nullptr}, {"interpolation", nullptr}};
const JsonSchema kShading {kShadingMembers, std::size(kShadingMembers)};
const M kOutputMembers[] = {{"encoding", nullptr}};
const JsonSchema kOutput {kOutputMembers, std::size(kOutputMembers)};
const M kLookAtMembers[] = {{"object", nullptr}, {"point", nullptr}};
const JsonSchema kLookAt {kLookAtMembers, std::size(kLookAtMembers)};
const M kLightMembers[] = {{"type", nullptr},        {"name", nullptr},      {"enabled", nullptr},
                           {"intensity", nullptr},   {"position", nullptr},  {"direction", nullptr},
                           {"attenuation", nullptr}, {"cutoffDeg", nullptr}, {"exponent", nullptr},
                           {"shadows", nullptr},     {"radius", nullptr},    {"angularDiameterDeg", nullptr},
                           {"lookAt", &kLookAt}};
const JsonSchema kLight {kLightMembers, std::size(kLightMembers)};
const JsonSchema kLights {nullptr, 0, &kLight, kMaxLights, "lights"};
const M kMaterialMembers[] = {{"name", nullptr}, {"ka", nullptr},        {"kd", nullptr},
                              {"ks", nullptr},   {"shininess", nullptr}, {"km", nullptr},
                              {"kdMap", nullptr}, {"ksMap", nullptr}};
const JsonSchema kMaterial {kMaterialMembers, std::size(kMaterialMembers)};
const M kGeometryMembers[] = {
    {"builtin", nullptr}, {"file", nullptr}, {"segments", nullptr}, {"creaseAngleDeg", nullptr}};
const JsonSchema kGeometry {kGeometryMembers, std::size(kGeometryMembers)};
const M kTransformMembers[] = {{"translate", nullptr}, {"rotateDeg", nullptr}, {"scale", nullptr}};
const JsonSchema kTransform {kTransformMembers, std::size(kTransformMembers)};
const M kObjectMembers[] = {{"name", nullptr},
                            {"geometry", &kGeometry},
                            {"transform", &kTransform},
                            {"material", &kMaterial},
                            {"castsShadows", nullptr}};
const JsonSchema kObject {kObjectMembers, std::size(kObjectMembers)};
const JsonSchema kObjects {nullptr, 0, &kObject, kMaxObjects, "objects"};
const M kIlluminationMembers[] = {{"model", nullptr}, {"bounces", nullptr}, {"environment", nullptr}};
const JsonSchema kIllumination {kIlluminationMembers, std::size(kIlluminationMembers)};
const M kViewMembers[] = {
    {"name", nullptr}, {"eye", nullptr}, {"target", nullptr}, {"up", nullptr}, {"fovYDeg", nullptr}};
const JsonSchema kView {kViewMembers, std::size(kViewMembers)};
const JsonSchema kViews {nullptr, 0, &kView, kMaxViews, "views"};
const M kSceneMembers[] = {{"format", nullptr},     {"version", nullptr},   {"camera", &kCamera},
                           {"background", nullptr}, {"shading", &kShading}, {"output", &kOutput},
                           {"lights", &kLights},    {"objects", &kObjects}, {"illumination", &kIllumination},
                           {"views", &kViews}};
const JsonSchema kScene {kSceneMembers, std::size(kSceneMembers)};
const M kMaterialPresetMembers[] = {{"format", nullptr}, {"version", nullptr}, {"material", &kMaterial}};
const JsonSchema kMaterialPreset {kMaterialPresetMembers, std::size(kMaterialPresetMembers)};
const M kLightRigMembers[] = {{"format", nullptr}, {"version", nullptr}, {"lights", &kLights}};
const JsonSchema kLightRig {kLightRigMembers, std::size(kLightRigMembers)};

}  // namespace

const JsonSchema &sceneSchema()
{
    return kScene;
}
const JsonSchema &materialPresetSchema()
{
    return kMaterialPreset;
}
const JsonSchema &lightRigPresetSchema()
{
    return kLightRig;
}

}  // namespace core::jsonio
