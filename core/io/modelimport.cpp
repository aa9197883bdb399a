// The one Assimp adapter of the project: every Assimp call sits in this file (STYLE.md §1).
#include "core/io/modelimport.h"

#include "core/io/assimpabi.h"
#include "core/io/errorline.h"
#include "core/module/runtimemodule.h"

#include <nlohmann/json.hpp>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <mutex>
#include <optional>
#include <string_view>
#include <system_error>
#include <unordered_map>
#include <unordered_set>
#include <utility>
#include <vector>

namespace core {

namespace {

/// The whitespace-separated tokens of one header line, into `tok` (cleared first).
void splitWhitespace(const std::string &line, std::vector<std::string> &tok)
{
    tok.clear();
    for (size_t i = 0; i < line.size();) {
        while (i < line.size() && std::isspace(static_cast<unsigned char>(line[i])))
            ++i;
        size_t j = i;
        while (j < line.size() && !std::isspace(static_cast<unsigned char>(line[j])))
            ++j;
        if (j > i)
            tok.push_back(line.substr(i, j - i));
        i = j;
    }
}

constexpr std::uint64_t kMiB = 1024ull * 1024ull;
constexpr std::uint64_t kU64Max = std::numeric_limits<std::uint64_t>::max();
/// Deepest nesting accepted where Assimp recurses (JSON, XML, ASCII FBX, glTF nodes): real
/// files stay below 50; Assimp overflows its stack somewhere past 10^4 (checked).
constexpr int kMaxNesting = 1024;
/// How much of a PLY/OFF/STL file is read to check its header (the header must end in it).
constexpr std::uint64_t kHeaderProbeBytes = 1 * kMiB;

std::uint64_t satMul(std::uint64_t a, std::uint64_t b)
{
    if (a != 0 && b > kU64Max / a)
        return kU64Max;
    return a * b;
}

std::uint64_t satAdd(std::uint64_t a, std::uint64_t b)
{
    return b > kU64Max - a ? kU64Max : a + b;
}

std::optional<std::uint64_t> positiveFromEnv(const char *name)
{
    const char *text = std::getenv(name);
    if (!text || !*text)
        return std::nullopt;
    std::uint64_t value = 0;
    const char *end = text + std::strlen(text);
    auto [ptr, ec] = std::from_chars(text, end, value);
    if (ec != std::errc() || ptr != end || value == 0)
        return std::nullopt;
    return value;
}

/// "37 bytes", "3 MiB", "600.5 MiB": sizes in the user's terms (MiB unless below one).
std::string formatBytes(std::uint64_t bytes)
{
    char buf[64];
    if (bytes < kMiB)
        std::snprintf(buf, sizeof buf, "%llu bytes", static_cast<unsigned long long>(bytes));
    else if (bytes % kMiB == 0)
        std::snprintf(buf, sizeof buf, "%llu MiB", static_cast<unsigned long long>(bytes / kMiB));
    else
        std::snprintf(buf, sizeof buf, "%.1f MiB", static_cast<double>(bytes) / double(kMiB));
    return buf;
}

std::string lowerExtension(const std::string &path)
{
    std::string ext = std::filesystem::path(path).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return ext;
}

// ---------------------------------------------------------------------------------------------
// Header pre-validation. Assimp 5.2.5's PLY and OFF readers allocate what the header claims
// before reading a single element (measured: `element vertex 1000000000` in a 200-byte ASCII
// PLY asks for ~12 GB; the same in binary PLY spins ~30 s before failing). So the counts are
// checked against the bytes that follow the header first, with a lower bound on the bytes
// each element needs: binary PLY, the sum of its property sizes (a list at least its count);
// ASCII PLY and OFF, two bytes per value (a digit and a separator); binary STL, exactly
// 84 + 50 × triangles bytes. The bound can only reject files that cannot be whole.

/// The size of a PLY property type, 0 for a name the format does not have.
std::uint64_t plyTypeSize(const std::string &type)
{
    if (type == "char" || type == "uchar" || type == "int8" || type == "uint8")
        return 1;
    if (type == "short" || type == "ushort" || type == "int16" || type == "uint16")
        return 2;
    if (type == "int" || type == "uint" || type == "float" || type == "int32" || type == "uint32" ||
        type == "float32")
        return 4;
    if (type == "double" || type == "float64")
        return 8;
    return 0;
}

struct PlyProperty
{
    bool list = false;
    std::uint64_t countSize = 0;  // list only
    bool countSigned = false;     // list only
    std::uint64_t itemSize = 4;   // a scalar's size, or a list item's
};

struct PlyElement
{
    std::string name;
    std::uint64_t count = 0;
    std::uint64_t binaryBytes = 0;  // lower bound per instance, binary
    std::uint64_t values = 0;       // properties per instance (a list counts one)
    std::vector<PlyProperty> properties;
};

bool plyTypeSigned(const std::string &type)
{
    return type == "char" || type == "int8" || type == "short" || type == "int16" || type == "int" ||
           type == "int32";
}

/// Walks every element of the body with the header's structure, checking that each list's
/// count fits in what is left of the file. Assimp reads a list count as it finds it and
/// allocates that many entries (fuzzing: an ASCII list count of 30200043003 made it fill
/// 540 MB over 2.4 s; a count type of int allows 2^31 in binary), so this runs before it.
/// ASCII: words separated by white space, a list item at least two bytes; binary: sizes.
std::optional<std::string> checkPlyBody(const std::string &data, size_t start, bool ascii, bool bigEndian,
                                        const std::vector<PlyElement> &elements)
{
    size_t p = start;
    const size_t end = data.size();
    auto word = [&](std::string_view &out) {
        while (p < end && std::isspace(static_cast<unsigned char>(data[p])))
            ++p;
        const size_t b = p;
        while (p < end && !std::isspace(static_cast<unsigned char>(data[p])))
            ++p;
        out = std::string_view(data).substr(b, p - b);
        return p > b;
    };
    auto place = [](const PlyElement &e, std::uint64_t i) {
        return "PLY element '" + e.name + "' #" + std::to_string(i);
    };
    for (const PlyElement &e : elements) {
        for (std::uint64_t i = 0; i < e.count; ++i) {
            for (const PlyProperty &prop : e.properties) {
                std::uint64_t items = 1;
                if (ascii) {
                    std::string_view w;
                    if (prop.list) {
                        if (!word(w))
                            return place(e, i) + ": the file ends inside it";
                        std::int64_t c = 0;
                        auto [ptr, ec] = std::from_chars(w.data(), w.data() + w.size(), c);
                        if (ec != std::errc() || ptr != w.data() + w.size() || c < 0)
                            return place(e, i) + ": list count '" + std::string(w.substr(0, 24)) +
                                   "' is not a whole number";
                        items = static_cast<std::uint64_t>(c);
                        if (items > (end - p) / 2 + 1)
                            return place(e, i) + ": a list of " + std::to_string(items) +
                                   " entries, more than the " + std::to_string(end - p) +
                                   " bytes left can hold";
                    }
                    for (std::uint64_t k = 0; k < items; ++k)
                        if (!word(w))
                            return place(e, i) + ": the file ends inside it";
                } else {
                    if (prop.list) {
                        if (end - p < prop.countSize)
                            return place(e, i) + ": the file ends inside it";
                        unsigned char b[8] = {};
                        std::memcpy(b, data.data() + p, static_cast<size_t>(prop.countSize));
                        p += static_cast<size_t>(prop.countSize);
                        std::uint64_t c = 0;
                        for (std::uint64_t k = 0; k < prop.countSize; ++k) {
                            const std::uint64_t byte = b[bigEndian ? k : prop.countSize - 1 - k];
                            c = (c << 8) | byte;
                        }
                        if (prop.countSigned && (c >> (8 * prop.countSize - 1)) & 1)
                            return place(e, i) + ": negative list count";
                        items = c;
                    }
                    const std::uint64_t bytes = satMul(items, prop.itemSize);
                    if (bytes > end - p)
                        return place(e, i) + (prop.list ? ": a list of " + std::to_string(items) +
                                                              " entries runs past the end of the file"
                                                        : std::string(": the file ends inside it"));
                    p += static_cast<size_t>(bytes);
                }
            }
        }
    }
    return std::nullopt;
}

std::optional<std::string> checkPlyHeader(const std::string &data)
{
    const std::uint64_t fileSize = data.size();
    const std::string head = data.substr(0, static_cast<size_t>(std::min(fileSize, kHeaderProbeBytes)));
    using Element = PlyElement;
    std::vector<Element> elements;
    bool ascii = true;
    bool bigEndian = false;
    size_t pos = 0;
    bool first = true;
    std::optional<size_t> dataStart;
    int lineNumber = 0;
    while (pos < head.size()) {
        size_t eol = head.find('\n', pos);
        if (eol == std::string::npos)
            break;
        std::string line = head.substr(pos, eol - pos);
        pos = eol + 1;
        ++lineNumber;
        if (!line.empty() && line.back() == '\r')
            line.pop_back();
        // A PLY header is text. Assimp 5.2.5 splits its words at ' ' and '\t' only, so a line
        // such as "end_header\v1 1 1" is not its end_header, and with such control characters in
        // the header its reader spins until killed (fuzzing found two). Other control characters
        // (NUL, \v, \f, ESC ...) are refused here, before Assimp sees them; bytes of 0x80 and up
        // (UTF-8 in comments) are kept.
        for (size_t c = 0; c < line.size(); ++c) {
            const auto byte = static_cast<unsigned char>(line[c]);
            if ((byte < 0x20 && byte != '\t') || byte == 0x7f) {
                char code[8];
                std::snprintf(code, sizeof code, "0x%02x", byte);
                return "PLY header line " + std::to_string(lineNumber) + ", column " + std::to_string(c + 1) +
                       ": control character " + code +
                       " (a PLY header is text: words separated by spaces or tabs)";
            }
        }
        std::vector<std::string> tok;
        splitWhitespace(line, tok);
        if (first) {
            // Assimp takes any file starting with the three bytes "ply" as PLY (then hangs on
            // some of them, e.g. "ply123" with no end_header); the format's first line is
            // exactly "ply".
            if (line.compare(0, 3, "ply") != 0)
                return std::string("not a PLY file: it does not start with 'ply'");
            if (tok.size() != 1 || tok[0] != "ply")
                return std::string("PLY header line 1 is '") + line.substr(0, 40) + "', not 'ply'";
            first = false;
            continue;
        }
        if (tok.empty())
            continue;
        if (tok[0] == "format" && tok.size() >= 2) {
            ascii = tok[1] == "ascii";
            bigEndian = tok[1] == "binary_big_endian";
        } else if (tok[0] == "element" && tok.size() >= 3) {
            // Assimp 5.2.5 corrupts its heap on a second element of the same name together
            // with an unknown property type (fuzzing: "free(): invalid pointer"); the format
            // has neither.
            for (const Element &earlier : elements)
                if (earlier.name == tok[1])
                    return "PLY header line " + std::to_string(lineNumber) + ": a second element '" +
                           tok[1].substr(0, 40) + "'";
            Element e;
            e.name = tok[1];
            const std::string &c = tok[2];
            auto [ptr, ec] = std::from_chars(c.data(), c.data() + c.size(), e.count);
            if (ec == std::errc::result_out_of_range)
                e.count = kU64Max;
            else if (ec != std::errc() || ptr != c.data() + c.size())
                return "PLY header: element '" + e.name + "' has count '" + c + "', not a whole number";
            elements.push_back(e);
        } else if (tok[0] == "property" && !elements.empty()) {
            const bool isList = tok.size() >= 2 && tok[1] == "list";
            for (size_t t = isList ? 2 : 1; t < std::min<size_t>(tok.size(), isList ? 4 : 2); ++t)
                if (plyTypeSize(tok[t]) == 0)
                    return "PLY header line " + std::to_string(lineNumber) + ": '" + tok[t].substr(0, 40) +
                           "' is not a PLY property type";
            Element &e = elements.back();
            e.values += 1;
            PlyProperty prop;
            if (tok.size() >= 2 && tok[1] == "list") {
                prop.list = true;
                prop.countSize = tok.size() >= 3 ? plyTypeSize(tok[2]) : 1;
                prop.countSigned = tok.size() >= 3 && plyTypeSigned(tok[2]);
                prop.itemSize = tok.size() >= 4 ? plyTypeSize(tok[3]) : 1;
                e.binaryBytes += prop.countSize;
            } else {
                prop.itemSize = tok.size() >= 2 ? plyTypeSize(tok[1]) : 1;
                e.binaryBytes += prop.itemSize;
            }
            e.properties.push_back(prop);
        } else if (tok[0] == "end_header") {
            dataStart = pos;
            break;
        }
    }
    if (!dataStart)
        return head.size() < fileSize ? "PLY header does not end (no end_header) within the "
                                        "first " +
                                            formatBytes(kHeaderProbeBytes)
                                      : std::string("PLY header has no end_header line");
    const std::uint64_t available = fileSize - *dataStart;
    std::uint64_t needed = 0;
    const Element *largest = nullptr;
    for (const Element &e : elements) {
        std::uint64_t per =
            ascii ? (e.values == 0 ? 1 : 2 * e.values) : std::max<std::uint64_t>(e.binaryBytes, 1);
        needed = satAdd(needed, satMul(e.count, per));
        if (!largest || e.count > largest->count)
            largest = &e;
    }
    // ASCII: the last value may end the file without a separator.
    if (needed > (ascii ? satAdd(available, 1) : available) && largest) {
        return "PLY header claims " + std::to_string(largest->count) + " '" + largest->name +
               "' elements; all elements need at least " +
               (needed == kU64Max ? std::string("2^64") : std::to_string(needed)) + " bytes, but only " +
               std::to_string(available) + " bytes follow the header";
    }
    // The counts fit: now the lists.
    return checkPlyBody(data, *dataStart, ascii, bigEndian, elements);
}

/// A problem found in a file before Assimp reads it: the place ("line 7" or "") and the reason.
struct PreProblem
{
    std::string where;
    std::string reason;
};

/// OFF is read strictly here and handed to Assimp as canonical text ("OFF" or "NOFF", one
/// vertex per line, faces of 3–9 corners), because Assimp 5.2.5's OFF reader is unsafe on
/// malformed files: fuzzing found 13-byte files that crash it (segfault), it allocates what the
/// header claims, clamps out-of-range indices to the last vertex and drops faces of more than 9
/// corners. Here: comments (#) and blank lines are skipped; the keyword [ST][C][N][4]OFF is
/// optional; counts "V F [E]" follow on one line; each vertex line holds 3 coordinates (4 with
/// '4', divided by w), then 3 normal components with 'N' (kept), then anything (colours and
/// texture coordinates, dropped); each face line holds k and k vertex indices, then anything.
/// Faces of fewer than 3 corners are skipped (points and lines); of more than 9, split into a
/// fan. Before anything is allocated, V and F must fit in the file at two bytes per record.
std::optional<PreProblem> canonicalOff(const std::string &text, std::string &out)
{
    const std::uint64_t fileSize = text.size();
    size_t pos = 0;
    size_t lineNo = 0;
    std::vector<std::string> tok;
    // The next line that holds anything besides a comment, split into words; false at the end.
    auto nextLine = [&]() {
        while (pos < text.size()) {
            size_t eol = text.find('\n', pos);
            if (eol == std::string::npos)
                eol = text.size();
            std::string line = text.substr(pos, eol - pos);
            pos = eol + 1;
            ++lineNo;
            if (size_t hash = line.find('#'); hash != std::string::npos)
                line.resize(hash);
            splitWhitespace(line, tok);
            if (!tok.empty())
                return true;
        }
        return false;
    };
    auto at = [&] { return "line " + std::to_string(lineNo); };
    auto count = [&](const std::string &w, std::uint64_t &v) {
        auto [ptr, ec] = std::from_chars(w.data(), w.data() + w.size(), v);
        if (ec == std::errc::result_out_of_range) {
            v = kU64Max;
            return true;
        }
        return ec == std::errc() && ptr == w.data() + w.size();
    };
    auto real = [&](const std::string &w, float &v) {
        const char *b = w.data() + (!w.empty() && w[0] == '+' ? 1 : 0);
        auto [ptr, ec] = std::from_chars(b, w.data() + w.size(), v);
        return ec == std::errc() && ptr == w.data() + w.size() && std::isfinite(v);
    };

    if (!nextLine())
        return PreProblem {"", "no OFF header"};
    bool hasNormals = false, homogeneous = false;
    size_t first = 0;
    {
        const std::string &w = tok[0];
        size_t k = 0;
        if (w.compare(k, 2, "ST") == 0)
            k += 2;
        if (k < w.size() && w[k] == 'C')
            ++k;
        if (k < w.size() && w[k] == 'N') {
            hasNormals = true;
            ++k;
        }
        if (k < w.size() && w[k] == '4') {
            homogeneous = true;
            ++k;
        }
        if (w.compare(k, std::string::npos, "OFF") == 0) {
            first = 1;
        } else if (w.compare(k, std::string::npos, "nOFF") == 0) {
            return PreProblem {at(), "nOFF (a dimension other than 3) is not supported"};
        } else if (!std::isdigit(static_cast<unsigned char>(w[0]))) {
            return PreProblem {at(), "not an OFF file: it starts with '" + w.substr(0, 20) + "'"};
        } else {
            hasNormals = homogeneous = false;  // no keyword: the counts come first
        }
        if (first == 1 && tok.size() == 1) {  // the counts are on a line of their own
            if (!nextLine())
                return PreProblem {"", "OFF header has no vertex and face counts"};
            first = 0;
        }
    }
    std::uint64_t vertices = 0, faces = 0, edges = 0;
    if (tok.size() < first + 2 || tok.size() > first + 3 || !count(tok[first], vertices) ||
        !count(tok[first + 1], faces) || (tok.size() == first + 3 && !count(tok[first + 2], edges)))
        return PreProblem {at(), "OFF counts must be \"vertices faces [edges]\", whole numbers"};
    const std::uint64_t available = fileSize - std::min<std::uint64_t>(fileSize, pos);
    const std::uint64_t needed = satMul(satAdd(vertices, faces), 2);
    if (needed > satAdd(available, 1))
        return PreProblem {"", "OFF header claims " + std::to_string(vertices) + " vertices and " +
                                   std::to_string(faces) + " faces, which need at least " +
                                   (needed == kU64Max ? std::string("2^64") : std::to_string(needed)) +
                                   " bytes, but only " + std::to_string(available) +
                                   " bytes follow the header"};
    if (vertices == 0)
        return PreProblem {at(), "OFF file has no vertices"};

    std::string body;
    body.reserve(static_cast<size_t>(std::min<std::uint64_t>(fileSize, 64 * kMiB)) + 64);
    char buf[160];
    const size_t coords = homogeneous ? 4 : 3;
    for (std::uint64_t v = 0; v < vertices; ++v) {
        if (!nextLine())
            return PreProblem {"", "OFF file ends after " + std::to_string(v) + " of " +
                                       std::to_string(vertices) + " vertices"};
        const size_t want = coords + (hasNormals ? 3 : 0);
        if (tok.size() < want)
            return PreProblem {at(), "OFF vertex needs " + std::to_string(want) + " numbers, got " +
                                         std::to_string(tok.size())};
        float x[7] = {};
        for (size_t i = 0; i < want; ++i)
            if (!real(tok[i], x[i]))
                return PreProblem {at(), "OFF vertex: '" + tok[i].substr(0, 40) + "' is not a finite number"};
        if (homogeneous) {
            if (x[3] == 0.0f)
                return PreProblem {at(), "OFF vertex has w = 0"};
            x[0] /= x[3];
            x[1] /= x[3];
            x[2] /= x[3];
            for (size_t i = 3; i < 6; ++i)
                x[i] = x[i + 1];  // the normal follows the four coordinates
        }
        int n = hasNormals ? std::snprintf(buf, sizeof buf, "%.9g %.9g %.9g %.9g %.9g %.9g\n", x[0], x[1],
                                           x[2], x[3], x[4], x[5])
                           : std::snprintf(buf, sizeof buf, "%.9g %.9g %.9g\n", x[0], x[1], x[2]);
        body.append(buf, static_cast<size_t>(n));
    }
    std::uint64_t written = 0;
    std::vector<std::uint64_t> corners;
    for (std::uint64_t f = 0; f < faces; ++f) {
        if (!nextLine())
            return PreProblem {"", "OFF file ends after " + std::to_string(f) + " of " +
                                       std::to_string(faces) + " faces"};
        std::uint64_t k = 0;
        if (!count(tok[0], k) || k >= tok.size())
            return PreProblem {at(), "OFF face must be \"k i1 ... ik\" with k whole and k indices"};
        corners.assign(static_cast<size_t>(k), 0);
        for (size_t i = 0; i < k; ++i) {
            if (!count(tok[i + 1], corners[i]))
                return PreProblem {at(),
                                   "OFF face: '" + tok[i + 1].substr(0, 40) + "' is not a vertex index"};
            if (corners[i] >= vertices)
                return PreProblem {at(), "OFF face uses vertex " + tok[i + 1] +
                                             ", out of range (the file has " + std::to_string(vertices) +
                                             " vertices)"};
        }
        if (k < 3)
            continue;  // a point or a line: nothing to draw
        auto emit = [&](std::initializer_list<std::uint64_t> idx) {
            body += std::to_string(idx.size());
            for (std::uint64_t i : idx)
                body += ' ' + std::to_string(i);
            body += '\n';
            ++written;
        };
        if (k <= 9) {
            body += std::to_string(k);
            for (std::uint64_t i : corners)
                body += ' ' + std::to_string(i);
            body += '\n';
            ++written;
        } else {
            for (size_t i = 1; i + 1 < k; ++i)
                emit({corners[0], corners[i], corners[i + 1]});
        }
    }
    if (written == 0)
        return PreProblem {"", "no faces (every OFF face has fewer than 3 corners)"};
    out = std::string(hasNormals ? "NOFF\n" : "OFF\n") + std::to_string(vertices) + " " +
          std::to_string(written) + " 0\n" + body;
    return std::nullopt;
}

/// Assimp 5.2.5's Collada reader parses a <p> index list with `while (*c) { strtol10(c, &c);
/// push_back; }`, which never moves past a character that is not part of a number: one stray
/// letter in <p> (found by fuzzing) grows the list without end, 3 GB in 7 s here. So every <p>
/// must hold only digits, signs and white space.
std::optional<PreProblem> checkColladaIndexLists(const std::string &text)
{
    for (size_t at = text.find("<p"); at != std::string::npos; at = text.find("<p", at + 2)) {
        const size_t after = at + 2;
        if (after >= text.size())
            break;
        const char c = text[after];
        if (c != '>' && !std::isspace(static_cast<unsigned char>(c)))
            continue;  // <param>, <polylist>, ...
        const size_t open = text.find('>', after);
        if (open == std::string::npos)
            break;
        if (text[open - 1] == '/')
            continue;  // <p/>
        for (size_t i = open + 1; i < text.size() && text[i] != '<'; ++i) {
            const unsigned char ch = static_cast<unsigned char>(text[i]);
            if (std::isdigit(ch) || std::isspace(ch) || ch == '-' || ch == '+')
                continue;
            const auto line = 1 + std::count(text.begin(), text.begin() + static_cast<long>(i), '\n');
            return PreProblem {"line " + std::to_string(line), "Collada <p> index list holds '" +
                                                                   std::string(1, text[i]) +
                                                                   "', not a number"};
        }
    }
    // Every <polylist> holds a <vcount> (corners per polygon): Assimp 5.2.5 reads a null pointer
    // without one (fuzzing: a segfault).
    for (size_t at = text.find("<polylist"); at != std::string::npos; at = text.find("<polylist", at + 9)) {
        const size_t after = at + 9;
        if (after < text.size() && !std::isspace(static_cast<unsigned char>(text[after])) &&
            text[after] != '>' && text[after] != '/')
            continue;  // another tag that starts with the same letters
        const size_t end = text.find("</polylist", after);
        const size_t vcount = text.find("<vcount", after);
        if (vcount == std::string::npos || (end != std::string::npos && vcount > end)) {
            const auto line = 1 + std::count(text.begin(), text.begin() + static_cast<long>(at), '\n');
            return PreProblem {"line " + std::to_string(line), "Collada <polylist> has no <vcount>"};
        }
    }
    // Every data array (<float_array>, <int_array>, <Name_array>, …) must say its count:
    // Assimp 5.2.5 dereferences a null pointer on one without (fuzzing: a segfault).
    for (size_t at = text.find("_array"); at != std::string::npos; at = text.find("_array", at + 6)) {
        size_t b = at;
        while (b > 0 && (std::isalnum(static_cast<unsigned char>(text[b - 1])) || text[b - 1] == '_'))
            --b;
        const size_t after = at + 6;
        if (b == 0 || text[b - 1] != '<' || after >= text.size() ||
            !(std::isspace(static_cast<unsigned char>(text[after])) || text[after] == '>' ||
              text[after] == '/'))
            continue;  // a closing tag, an attribute value, text
        const size_t close = text.find('>', after);
        const std::string_view tag = std::string_view(text).substr(
            after, close == std::string::npos ? std::string::npos : close - after);
        bool counted = false;
        for (size_t c = tag.find("count"); c != std::string_view::npos; c = tag.find("count", c + 5)) {
            size_t e = c + 5;
            while (e < tag.size() && std::isspace(static_cast<unsigned char>(tag[e])))
                ++e;
            const bool startsWord = c == 0 || std::isspace(static_cast<unsigned char>(tag[c - 1]));
            if (startsWord && e < tag.size() && tag[e] == '=')
                counted = true;
        }
        if (!counted) {
            const auto line = 1 + std::count(text.begin(), text.begin() + static_cast<long>(b), '\n');
            return PreProblem {"line " + std::to_string(line), "Collada <" +
                                                                   std::string(text.substr(b, after - b)) +
                                                                   "> has no count attribute"};
        }
    }
    return std::nullopt;
}

/// glTF and GLB: the JSON is checked before Assimp sees it. Assimp parses it with a recursive
/// parser (a 400 KB file of nested '[' overflows the stack: a segfault, checked), and when its
/// two glTF readers both refuse a file (broken JSON, or no asset.version 1.x/2.x) it falls back
/// to asking every other reader, one of which spent 1.7 s and 760 MB on a fuzzed 600-byte GLB.
/// So: the GLB container well formed, the JSON at most 256 levels deep, valid, with an
/// "asset" object whose "version" starts with 1 or 2.
std::optional<std::string> checkGltf(const std::string &bytes, bool binary)
{
    std::string_view json = bytes;
    if (binary) {
        if (bytes.size() < 20)
            return "GLB file is too short for its header";
        if (bytes.compare(0, 4, "glTF") != 0)
            return "not a GLB file: it does not start with 'glTF'";
        std::uint32_t version = 0, length = 0, chunkLength = 0, chunkType = 0;
        std::memcpy(&version, bytes.data() + 4, 4);
        std::memcpy(&length, bytes.data() + 8, 4);
        std::memcpy(&chunkLength, bytes.data() + 12, 4);
        std::memcpy(&chunkType, bytes.data() + 16, 4);
        if (version != 2)
            return version == 1 ? std::nullopt  // glTF 1.0 binary: another layout, Assimp's
                                : std::optional<std::string>("GLB version " + std::to_string(version) +
                                                             " is not supported (2 is)");
        if (length > bytes.size())
            return "GLB header says " + std::to_string(length) + " bytes, the file has " +
                   std::to_string(bytes.size());
        if (chunkType != 0x4E4F534Au)
            return std::string("GLB's first chunk is not JSON");
        if (chunkLength > length - 20)
            return "GLB JSON chunk of " + std::to_string(chunkLength) +
                   " bytes runs past the end of the file";
        json = json.substr(20, chunkLength);
    }
    int depth = 0;
    bool inString = false;
    for (size_t i = 0; i < json.size(); ++i) {
        const char c = json[i];
        if (inString) {
            if (c == '\\')
                ++i;
            else if (c == '"')
                inString = false;
        } else if (c == '"') {
            inString = true;
        } else if (c == '[' || c == '{') {
            if (++depth > kMaxNesting)
                return "glTF JSON nests deeper than " + std::to_string(kMaxNesting) + " levels";
        } else if (c == ']' || c == '}') {
            --depth;
        }
    }
    try {
        const nlohmann::json doc = nlohmann::json::parse(json.begin(), json.end());
        const auto asset = doc.find("asset");
        if (!doc.is_object() || asset == doc.end() || !asset->is_object())
            return std::string("glTF JSON has no \"asset\" object");
        // A string "2…" or "1…" (the specification's form), or a number in [1, 2): Assimp's
        // glTF 1 reader takes the number 1 that some glTF 1.0 exporters wrote; its glTF 2
        // reader takes only a string, so a number 2 would only start the fallback.
        const auto version = asset->find("version");
        const bool versionOk =
            version != asset->end() &&
            ((version->is_string() && !version->get<std::string>().empty() &&
              (version->get<std::string>()[0] == '2' || version->get<std::string>()[0] == '1')) ||
             (version->is_number() && version->get<double>() >= 1.0 && version->get<double>() < 2.0));
        if (!versionOk)
            return std::string("glTF asset.version must be \"2.0\" (or 1.x, as a string or a number)");
        // Assimp walks the node tree recursively: a chain of 20000 nodes overflows its stack
        // (checked). Depth is measured without recursion; a cycle is Assimp's to report.
        const auto nodes = doc.find("nodes");
        if (nodes != doc.end() && nodes->is_array()) {
            const size_t n = nodes->size();
            std::vector<int> nodeDepth(n, 0);  // 0 = not reached yet
            std::vector<std::pair<size_t, int>> stack;
            for (size_t root = 0; root < n; ++root) {
                if (nodeDepth[root] != 0)
                    continue;
                stack.assign(1, {root, 1});
                while (!stack.empty()) {
                    auto [node, d] = stack.back();
                    stack.pop_back();
                    if (nodeDepth[node] >= d)
                        continue;
                    nodeDepth[node] = d;
                    if (d > kMaxNesting)
                        return "glTF node hierarchy is deeper than " + std::to_string(kMaxNesting) +
                               " levels";
                    const auto &entry = (*nodes)[node];
                    const auto children = entry.is_object() ? entry.find("children") : entry.end();
                    if (entry.is_object() && children != entry.end() && children->is_array())
                        for (const auto &c : *children)
                            if (c.is_number_unsigned() && c.get<std::uint64_t>() < n &&
                                c.get<size_t>() != node)
                                stack.emplace_back(c.get<size_t>(), d + 1);
                }
            }
        }
    } catch (const nlohmann::json::exception &e) {
        const auto *parse = dynamic_cast<const nlohmann::json::parse_error *>(&e);
        return parse ? "glTF JSON is not valid (at byte " + std::to_string(parse->byte) + ")"
                     : std::string("glTF JSON is not valid");
    }
    return std::nullopt;
}

/// Element depth of XML text (Collada): Assimp recurses per <node>, and 100000 nested nodes
/// overflow its stack (checked). Comments, CDATA, <?...?>, <!...> and quoted attribute values
/// are skipped.
std::optional<PreProblem> checkXmlDepth(const std::string &text)
{
    int depth = 0;
    for (size_t i = text.find('<'); i != std::string::npos; i = text.find('<', i)) {
        if (text.compare(i, 4, "<!--") == 0) {
            i = text.find("-->", i + 4);
            if (i == std::string::npos)
                break;
            continue;
        }
        if (text.compare(i, 9, "<![CDATA[") == 0) {
            i = text.find("]]>", i + 9);
            if (i == std::string::npos)
                break;
            continue;
        }
        const bool closing = i + 1 < text.size() && text[i + 1] == '/';
        const bool special = i + 1 < text.size() && (text[i + 1] == '?' || text[i + 1] == '!');
        size_t j = i + 1;
        char quote = 0;
        for (; j < text.size(); ++j) {
            if (quote) {
                if (text[j] == quote)
                    quote = 0;
            } else if (text[j] == '"' || text[j] == '\'') {
                quote = text[j];
            } else if (text[j] == '>') {
                break;
            }
        }
        if (j >= text.size())
            break;
        if (closing)
            --depth;
        else if (!special && text[j - 1] != '/' && ++depth > kMaxNesting) {
            const auto line = 1 + std::count(text.begin(), text.begin() + static_cast<long>(i), '\n');
            return PreProblem {"line " + std::to_string(line),
                               "XML nests deeper than " + std::to_string(kMaxNesting) + " levels"};
        }
        i = j;
    }
    return std::nullopt;
}

/// Brace depth of an ASCII FBX file (Assimp parses its scopes recursively: 100000 nested
/// scopes overflow the stack, checked). Strings and ';' comments are skipped. Binary FBX is
/// not checked (see docs/models.md, known limits).
std::optional<PreProblem> checkFbxAsciiDepth(const std::string &text)
{
    if (text.compare(0, 18, "Kaydara FBX Binary") == 0)
        return std::nullopt;
    int depth = 0;
    size_t line = 1;
    for (size_t i = 0; i < text.size(); ++i) {
        const char c = text[i];
        if (c == '\n') {
            ++line;
        } else if (c == ';') {
            while (i + 1 < text.size() && text[i + 1] != '\n')
                ++i;
        } else if (c == '"') {
            while (i + 1 < text.size() && text[i + 1] != '"' && text[i + 1] != '\n')
                ++i;
            ++i;
        } else if (c == '{') {
            if (++depth > kMaxNesting)
                return PreProblem {"line " + std::to_string(line),
                                   "FBX scopes nest deeper than " + std::to_string(kMaxNesting) + " levels"};
        } else if (c == '}') {
            --depth;
        }
    }
    return std::nullopt;
}

/// Object connections of an ASCII FBX file that form a cycle (`C: "OO", child, parent` in FBX 7,
/// `Connect: "OO", "child", "parent"` in FBX 6). Assimp 5.2.5 follows the connections from the
/// root recursively and never stops on a cycle: `C: "OO", 1000003, 1000003` overflows its stack
/// (found by fuzz_model_import). Every object-object and object-property link is an edge from
/// child to parent; any directed cycle is refused, with the line of the link that closes it.
std::optional<PreProblem> checkFbxAsciiConnections(const std::string &text)
{
    if (text.compare(0, 18, "Kaydara FBX Binary") == 0)
        return std::nullopt;
    std::unordered_map<std::string, std::uint32_t> ids;
    std::vector<std::vector<std::pair<std::uint32_t, std::uint64_t>>> parents;  // (parent, line)
    auto idOf = [&](const std::string &name) {
        const auto [it, inserted] = ids.emplace(name, static_cast<std::uint32_t>(parents.size()));
        if (inserted)
            parents.emplace_back();
        return it->second;
    };
    auto field = [](std::string_view f) {
        while (!f.empty() && (f.front() == ' ' || f.front() == '\t'))
            f.remove_prefix(1);
        while (!f.empty() && (f.back() == ' ' || f.back() == '\t' || f.back() == '\r'))
            f.remove_suffix(1);
        if (f.size() >= 2 && f.front() == '"' && f.back() == '"')
            f = f.substr(1, f.size() - 2);
        return std::string(f);
    };
    std::uint64_t lineNumber = 0;
    for (size_t pos = 0; pos < text.size();) {
        size_t eol = text.find('\n', pos);
        if (eol == std::string::npos)
            eol = text.size();
        std::string_view line(text.data() + pos, eol - pos);
        pos = eol + 1;
        ++lineNumber;
        while (!line.empty() && (line.front() == ' ' || line.front() == '\t'))
            line.remove_prefix(1);
        size_t start;
        if (line.substr(0, 2) == "C:")
            start = 2;
        else if (line.substr(0, 8) == "Connect:")
            start = 8;
        else
            continue;
        std::vector<std::string> fields;
        for (size_t i = start; i <= line.size() && fields.size() < 3;) {
            size_t comma = line.find(',', i);
            if (comma == std::string_view::npos)
                comma = line.size();
            fields.push_back(field(line.substr(i, comma - i)));
            i = comma + 1;
        }
        if (fields.size() < 3 || (fields[0] != "OO" && fields[0] != "OP"))
            continue;
        const std::uint32_t child = idOf(fields[1]);
        const std::uint32_t parent = idOf(fields[2]);
        parents[child].emplace_back(parent, lineNumber);
    }
    // Iterative depth-first search (no recursion of our own on hostile input): 0 unseen,
    // 1 on the current path, 2 done.
    std::vector<std::uint8_t> state(parents.size(), 0);
    std::vector<std::pair<std::uint32_t, size_t>> stack;
    for (std::uint32_t root = 0; root < parents.size(); ++root) {
        if (state[root] != 0)
            continue;
        stack.emplace_back(root, 0);
        state[root] = 1;
        while (!stack.empty()) {
            auto &[node, next] = stack.back();
            if (next == parents[node].size()) {
                state[node] = 2;
                stack.pop_back();
                continue;
            }
            const auto [parent, line] = parents[node][next++];
            if (state[parent] == 1)
                return PreProblem {"line " + std::to_string(line),
                                   "FBX connections form a cycle (an object is its own ancestor)"};
            if (state[parent] == 0) {
                state[parent] = 1;
                stack.emplace_back(parent, 0);
            }
        }
    }
    return std::nullopt;
}

std::optional<std::string> checkStlHeader(const std::string &head, std::uint64_t fileSize)
{
    if (head.size() < 84)
        return std::nullopt;  // too small to be binary: ASCII or Assimp's error
    std::uint32_t count = 0;
    std::memcpy(&count, head.data() + 80, 4);  // little-endian, as the machines here
    const std::uint64_t expected = 84ull + 50ull * count;
    if (expected == fileSize)
        return std::nullopt;
    // Assimp decides "binary" when 84 + 50 n, computed in 32 bits, equals the size: reject a
    // count that only matches after wrapping. Otherwise a file not starting with "solid" is
    // binary and its count must fit.
    const std::uint32_t wrapped = static_cast<std::uint32_t>(count * 50u + 84u);
    size_t s = 0;
    while (s < head.size() && std::isspace(static_cast<unsigned char>(head[s])))
        ++s;
    const bool looksAscii = head.compare(s, 5, "solid") == 0;
    if (wrapped == fileSize || (!looksAscii && expected > fileSize))
        return "binary STL header claims " + std::to_string(count) + " triangles, which need " +
               std::to_string(expected) + " bytes, but the file has " + std::to_string(fileSize) + " bytes";
    return std::nullopt;
}

/// strerror(err) with a lower-case first letter (reasons are lower case).
std::string errnoDescription(int err)
{
    std::string s = std::strerror(err);
    if (s.size() > 1 && s[0] >= 'A' && s[0] <= 'Z' && !(s[1] >= 'A' && s[1] <= 'Z'))
        s[0] = static_cast<char>(s[0] - 'A' + 'a');
    return s;
}

Error importError(const std::string &path, const std::string &reason)
{
    return Error {path, "", reason};
}

/// The pre-checks of one format on the file's bytes: `bytes` is the whole file, except for
/// STL, where the first kHeaderProbeBytes suffice and `fileSize` is the real size.
std::optional<Error> precheck(const std::string &label, const std::string &ext, const std::string &bytes,
                              std::uint64_t fileSize, std::string *offOut)
{
    std::optional<std::string> headerProblem;
    std::optional<PreProblem> problem;
    if (ext == ".ply") {
        headerProblem = checkPlyHeader(bytes);
    } else if (ext == ".stl") {
        headerProblem = checkStlHeader(
            bytes.substr(0, static_cast<size_t>(std::min<std::uint64_t>(bytes.size(), kHeaderProbeBytes))),
            fileSize);
    } else if (ext == ".off") {
        std::string off;
        problem = canonicalOff(bytes, off);
        if (offOut)
            *offOut = std::move(off);
    } else if (ext == ".gltf" || ext == ".glb") {
        headerProblem = checkGltf(bytes, ext == ".glb");
    } else if (ext == ".dae") {
        problem = checkColladaIndexLists(bytes);
        if (!problem)
            problem = checkXmlDepth(bytes);
    } else if (ext == ".fbx") {
        problem = checkFbxAsciiDepth(bytes);
        if (!problem)
            problem = checkFbxAsciiConnections(bytes);
    }
    if (problem)
        return Error {label, problem->where, problem->reason};
    if (headerProblem)
        return Error {label, "", *headerProblem};
    return std::nullopt;
}

/// Whether importModel runs pre-checks on the format of `ext` (and so reads the file first).
bool hasPrecheck(const std::string &ext)
{
    return ext == ".ply" || ext == ".stl" || ext == ".off" || ext == ".gltf" || ext == ".glb" ||
           ext == ".dae" || ext == ".fbx";
}

/// Reads at most `limit` bytes of the open file `fd` from its start.
std::optional<std::string> readPrefix(int fd, std::uint64_t limit)
{
    std::string bytes(static_cast<size_t>(limit), '\0');
    size_t got = 0;
    while (got < bytes.size()) {
        const ssize_t r = ::pread(fd, bytes.data() + got, bytes.size() - got, static_cast<off_t>(got));
        if (r < 0) {
            if (errno == EINTR)
                continue;
            return std::nullopt;
        }
        if (r == 0)
            break;
        got += static_cast<size_t>(r);
    }
    bytes.resize(got);
    return bytes;
}

// ---------------------------------------------------------------------------------------------
// Assimp itself: the phong_assimp module (core/io/assimp/assimpmodule.cpp), loaded the first
// time it is needed, so that a program that reads no model never maps libassimp.

struct AssimpModule
{
    decltype(&phongAssimpSupports) supports = nullptr;
    decltype(&phongAssimpExtensions) extensions = nullptr;
    decltype(&phongAssimpVersion) version = nullptr;
    decltype(&phongAssimpImport) import = nullptr;
    std::string problem;  ///< why there is none (one line)
    explicit operator bool() const { return import != nullptr; }
};

const AssimpModule &assimpModule()
{
    static AssimpModule a;
    static std::once_flag once;
    std::call_once(once, [] {
        const RuntimeModule &m = loadRuntimeModule("phong_assimp");
        if (!m) {
            a.problem =
                "model import is not available (the Assimp module cannot be loaded: " + m.problem + ")";
            return;
        }
        a.supports = reinterpret_cast<decltype(a.supports)>(m.symbol("phongAssimpSupports"));
        a.extensions = reinterpret_cast<decltype(a.extensions)>(m.symbol("phongAssimpExtensions"));
        a.version = reinterpret_cast<decltype(a.version)>(m.symbol("phongAssimpVersion"));
        a.import = reinterpret_cast<decltype(a.import)>(m.symbol("phongAssimpImport"));
        if (!a.supports || !a.extensions || !a.version || !a.import) {
            a.problem = "model import is not available (the Assimp module lacks its entry points)";
            a.import = nullptr;
        }
    });
    return a;
}

}  // namespace

std::uint64_t defaultMaxModelFileBytes()
{
    if (auto mib = positiveFromEnv("PHONG_MAX_MODEL_MIB"))
        return satMul(*mib, kMiB);
    return kDefaultMaxModelFileBytes;
}

std::uint64_t defaultMaxModelTriangles()
{
    if (auto n = positiveFromEnv("PHONG_MAX_MODEL_TRIANGLES"))
        return *n;
    return kDefaultMaxModelTriangles;
}

bool isModelFileSupported(const std::string &path)
{
    const std::string ext = lowerExtension(path);
    if (ext.size() < 2)
        return false;
    const AssimpModule &assimp = assimpModule();
    return assimp && assimp.supports(ext.c_str()) != 0;
}

std::string supportedModelExtensions()
{
    const AssimpModule &assimp = assimpModule();
    std::string list;
    if (assimp)
        assimp.extensions(&list);
    return list;
}

Result<ImportedModel> importModel(const std::string &path, const ImportOptions &options)
{
    // The string checked here is exactly the string the OS opens: a NUL would cut it (the
    // format would be judged by one name and another file read), a control character is
    // never part of a model's name on purpose.
    if (auto bad = pathProblem(path))
        return importError(path, *bad);
    const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
    if (fd < 0) {
        const int err = errno;
        if (err == ENOENT)
            return importError(path, "no such file");
        return importError(path, "cannot open the file: " + errnoDescription(err));
    }
    struct FdCloser
    {
        int fd;
        ~FdCloser() { ::close(fd); }
    } closer {fd};
    struct stat st
    { };
    if (::fstat(fd, &st) != 0)
        return importError(path, "cannot read the file: " + errnoDescription(errno));
    if (S_ISDIR(st.st_mode))
        return importError(path, "is a directory, not a model file");
    if (!S_ISREG(st.st_mode))
        return importError(path, "not a regular file");
    const std::uint64_t size = static_cast<std::uint64_t>(st.st_size);
    if (size == 0)
        return importError(path, "file is empty");
    if (size > options.maxFileBytes)
        return importError(path, "file is " + formatBytes(size) + ", above the limit of " +
                                     formatBytes(options.maxFileBytes) +
                                     " (raise it with PHONG_MAX_MODEL_MIB=N)");

    const AssimpModule &assimp = assimpModule();
    if (!assimp)
        return importError(path, assimp.problem);
    const std::string ext = lowerExtension(path);
    if (ext.size() < 2 || !assimp.supports(ext.c_str()))
        return importError(path, (ext.empty() ? std::string("no file extension")
                                              : "unsupported model format '" + ext + "'") +
                                     " (Assimp reads .obj .ply .stl .off .gltf .glb .dae .fbx "
                                     ".3ds and more)");

    std::string offText;  // canonical OFF for Assimp, see canonicalOff
    if (hasPrecheck(ext)) {
        const std::optional<std::string> bytes =
            readPrefix(fd, ext == ".stl" ? std::min(size, kHeaderProbeBytes) : size);
        if (!bytes)
            return importError(path, "cannot read the file: " + errnoDescription(errno));
        if (ext != ".stl" && bytes->size() != size)
            return importError(path, "the file could not be read whole");
        if (auto problem = precheck(path, ext, *bytes, size, &offText))
            return *problem;
    }

    // Read, check, post-process and convert: Assimp's part, in the module.
    ImportedModel model;
    Error failure;
    if (!assimp.import(&path, &offText, &options, &model, &failure))
        return failure;
    return model;
}

std::optional<Error> precheckModelBytes(const std::string &label, const std::string &extension,
                                        const std::string &bytes)
{
    std::string ext = extension;
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return precheck(label, ext, bytes, bytes.size(), nullptr);
}

std::string assimpVersion()
{
    const AssimpModule &assimp = assimpModule();
    std::string version = "unavailable";
    if (assimp)
        assimp.version(&version);
    return version;
}

std::string axisName(ModelAxis axis)
{
    switch (axis) {
    case ModelAxis::PosX: return "+X";
    case ModelAxis::NegX: return "-X";
    case ModelAxis::PosY: return "+Y";
    case ModelAxis::NegY: return "-Y";
    case ModelAxis::PosZ: return "+Z";
    case ModelAxis::NegZ: return "-Z";
    }
    return "+Y";
}

}  // namespace core
