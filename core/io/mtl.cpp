#include "core/io/mtl.h"

#include "core/io/errorline.h"
#include "core/io/sceneio.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <optional>
#include <system_error>

namespace core {

namespace {

bool isSpace(char c)
{
    return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v';
}

std::string trim(const std::string &s)
{
    size_t b = 0, e = s.size();
    while (b < e && isSpace(s[b]))
        ++b;
    while (e > b && isSpace(s[e - 1]))
        --e;
    return s.substr(b, e - b);
}

std::string lower(std::string s)
{
    std::transform(s.begin(), s.end(), s.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return s;
}

/// The line without its comment: '#' at the start of a word begins one (so "mat#1" survives).
std::string stripComment(const std::string &line)
{
    for (size_t i = 0; i < line.size(); ++i)
        if (line[i] == '#' && (i == 0 || isSpace(line[i - 1])))
            return line.substr(0, i);
    return line;
}

std::vector<std::string> words(const std::string &s)
{
    std::vector<std::string> out;
    for (size_t i = 0; i < s.size();) {
        while (i < s.size() && isSpace(s[i]))
            ++i;
        size_t j = i;
        while (j < s.size() && !isSpace(s[j]))
            ++j;
        if (j > i)
            out.push_back(s.substr(i, j - i));
        i = j;
    }
    return out;
}

/// A finite double, the whole word (a leading '+' allowed), or the reason it is not.
std::optional<std::string> parseNumber(const std::string &word, double &out)
{
    const char *b = word.data();
    const char *e = b + word.size();
    if (b < e && *b == '+')
        ++b;
    auto [ptr, ec] = std::from_chars(b, e, out);
    if (ec == std::errc::result_out_of_range)
        return "'" + word + "' is not a finite number";
    if (ec != std::errc() || ptr != e)
        return "'" + word + "' is not a number";
    if (!std::isfinite(out))
        return "'" + word + "' is not a finite number";
    return std::nullopt;
}

std::string formatDouble(double v)
{
    char buf[64];
    auto [ptr, ec] = std::to_chars(buf, buf + sizeof buf, v);  // shortest exact round trip
    return ec == std::errc() ? std::string(buf, ptr) : std::string("0");
}

std::string cleanName(const std::string &name)
{
    std::string n = name;
    std::replace(n.begin(), n.end(), '\n', ' ');
    std::replace(n.begin(), n.end(), '\r', ' ');
    n = trim(n);
    return n.empty() ? "unnamed" : n;
}

/// The file of a `map_Kd` line `w` (its words): the options the MTL spec defines are skipped with
/// their arguments (numbers, or on/off for -blendu, -blendv, -clamp; -imfchan's channel
/// letter), and the rest of the line, trimmed, is the file (it may hold spaces).
std::optional<std::string> mapFile(const std::string &line, const std::vector<std::string> &w, std::string &file)
{
    size_t k = 1;
    while (k < w.size() && w[k].size() > 1 && w[k][0] == '-') {
        const std::string option = lower(w[k]);
        size_t most = 0;
        if (option == "-o" || option == "-s" || option == "-t")
            most = 3;
        else if (option == "-mm")
            most = 2;
        else if (option == "-blendu" || option == "-blendv" || option == "-bm" || option == "-boost" ||
                 option == "-cc" || option == "-clamp" || option == "-imfchan" || option == "-texres" ||
                 option == "-type")
            most = 1;
        else
            return "unknown option " + w[k];
        ++k;
        for (size_t n = 0; n < most && k < w.size(); ++n) {
            double v = 0.0;
            const std::string a = lower(w[k]);
            const bool word = a == "on" || a == "off" || (option == "-imfchan" && a.size() == 1) || option == "-type";
            if (!word && parseNumber(w[k], v))
                break;  // not an argument: the file begins here
            ++k;
        }
    }
    if (k >= w.size())
        return std::string("needs a file name");
    // The rest of the line from word k on, as written (spaces inside the name kept).
    size_t at = 0;
    for (size_t i = 0; i <= k; ++i)
        at = line.find(w[i], at) + (i < k ? w[i].size() : 0);
    file = trim(line.substr(at));
    if (auto bad = pathProblem(file))
        return *bad;
    if (!isValidUtf8(file))
        return std::string("the file name is not valid UTF-8");
    return std::nullopt;
}

}  // namespace

Result<std::vector<Material>> parseMtl(const std::string &text, const std::string &label)
{
    std::vector<Material> out;
    size_t lineNo = 0;
    size_t pos = 0;
    const auto fail = [&](const std::string &reason) {
        return Error {label, "line " + std::to_string(lineNo), reason};
    };
    while (pos <= text.size()) {
        size_t eol = text.find('\n', pos);
        if (eol == std::string::npos)
            eol = text.size();
        const std::string raw = text.substr(pos, eol - pos);
        pos = eol + 1;
        ++lineNo;
        const std::string line = stripComment(raw);
        const std::vector<std::string> w = words(line);
        if (w.empty())
            continue;
        const std::string key = lower(w[0]);
        if (key == "newmtl") {
            // The name is the rest of the line: names with spaces ("red plastic") survive.
            const size_t at = line.find(w[0]) + w[0].size();
            const std::string name = trim(line.substr(at));
            if (name.empty())
                return fail("newmtl needs a name");
            Material m;
            m.name = name;
            out.push_back(m);
        } else if (key == "ka" || key == "kd" || key == "ks") {
            if (out.empty())
                return fail(w[0] + " before any newmtl");
            if (w.size() >= 2 && (lower(w[1]) == "spectral" || lower(w[1]) == "xyz"))
                return fail(w[0] + " " + w[1] + " colours are not supported (use r g b)");
            if (w.size() != 2 && w.size() != 4)
                return fail(w[0] + " needs 3 numbers (r g b) or 1 (grey), got " +
                            std::to_string(w.size() - 1));
            Color c;
            for (size_t i = 0; i < 3; ++i) {
                double v = 0.0;
                if (auto bad = parseNumber(w[w.size() == 2 ? 1 : i + 1], v))
                    return fail(w[0] + ": " + *bad);
                if (v < 0.0)
                    return fail(w[0] + " must not be negative");
                c[static_cast<int>(i)] = v;
            }
            Material &m = out.back();
            (key == "ka" ? m.ka : key == "kd" ? m.kd : m.ks) = c;
        } else if (key == "ns") {
            if (out.empty())
                return fail(w[0] + " before any newmtl");
            if (w.size() != 2)
                return fail(w[0] + " needs 1 number, got " + std::to_string(w.size() - 1));
            double v = 0.0;
            if (auto bad = parseNumber(w[1], v))
                return fail(w[0] + ": " + *bad);
            if (v < 0.0)
                return fail(w[0] + " must not be negative");
            out.back().shininess = v;  // MTL Ns is the Phong exponent: 1:1
        } else if (key == "map_kd" || key == "map_ks") {
            // CONTRACT §6: `map_Kd [-option args…] FILE`, FILE the rest of the line.
            if (out.empty())
                return fail(w[0] + " before any newmtl");
            std::string file;
            if (auto bad = mapFile(line, w, file))
                return fail(w[0] + ": " + *bad);
            (key == "map_kd" ? out.back().kdMap : out.back().ksMap) = TextureMap(file);
        }
        // Every other keyword (d, Tr, illum, Ke, Ni, map_Ka, ...) is ignored on purpose.
        if (eol == text.size())
            break;
    }
    return out;
}

Result<std::vector<Material>> readMtl(const std::string &path)
{
    namespace fs = std::filesystem;
    if (auto bad = pathProblem(path))
        return Error {path, "", *bad};
    std::error_code ec;
    const fs::file_status st = fs::status(path, ec);
    if (ec && ec != std::errc::no_such_file_or_directory)
        return Error {path, "", "cannot open: " + ec.message()};  // a symlink loop, a denied folder
    if (ec || !fs::exists(st))
        return Error {path, "", "no such file"};
    if (fs::is_directory(st))
        return Error {path, "", "is a directory, not an MTL file"};
    if (!fs::is_regular_file(st))
        return Error {path, "", "not a regular file"};
    const std::uintmax_t size = fs::file_size(path, ec);
    if (ec)
        return Error {path, "", "cannot read the file size: " + ec.message()};
    if (size > kMaxMtlFileBytes)
        return Error {path, "",
                      "file is " + std::to_string(size) + " bytes, above the MTL limit of " +
                          std::to_string(kMaxMtlFileBytes) + " bytes"};
    std::ifstream in(path, std::ios::binary);
    if (!in)
        return Error {path, "", "cannot open the file for reading"};
    std::string text(static_cast<size_t>(size), '\0');
    in.read(text.data(), static_cast<std::streamsize>(text.size()));
    text.resize(static_cast<size_t>(std::max<std::streamsize>(in.gcount(), 0)));
    if (const size_t nul = text.find('\0'); nul != std::string::npos)
        return Error {path, "", "not a text file (NUL byte at offset " + std::to_string(nul) + ")"};
    Result<std::vector<Material>> materials = parseMtl(text, path);
    if (!materials)
        return materials;
    // CONTRACT §6: a map is relative to the MTL file's folder; the materials leave it absolute,
    // so a scene that takes them can name the file from its own folder.
    const fs::path folder = fs::absolute(fs::path(path), ec).parent_path();
    for (Material &m : materials.value())
        for (TextureMap *map : {&m.kdMap, &m.ksMap})
            if (!map->empty() && !fs::path(map->path).is_absolute())
                map->path = (folder / map->path).lexically_normal().string();
    return materials;
}

std::string writeMtl(const std::vector<Material> &materials)
{
    std::string s = "# Wavefront MTL written by Phong Editor\n"
                    "# Ns is the Phong exponent (shininess), unchanged.\n";
    const auto triple = [](const char *key, const Color &c) {
        return std::string(key) + " " + formatDouble(c.r) + " " + formatDouble(c.g) + " " +
               formatDouble(c.b) + "\n";
    };
    for (const Material &m : materials) {
        s += "\nnewmtl " + cleanName(m.name) + "\n";
        s += triple("Ka", m.ka);
        s += triple("Kd", m.kd);
        s += triple("Ks", m.ks);
        s += "Ns " + formatDouble(m.shininess) + "\n";
        if (!m.kdMap.empty())
            s += "map_Kd " + m.kdMap.path + "\n";
        if (!m.ksMap.empty())
            s += "map_Ks " + m.ksMap.path + "\n";
    }
    return s;
}

Result<void> saveMtl(const std::vector<Material> &materials, const std::string &path)
{
    return writeFileAtomically(path, writeMtl(materials));
}

}  // namespace core
