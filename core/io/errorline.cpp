#include "core/io/errorline.h"

#include <cstdio>

namespace core {

namespace {

/// Length of the valid UTF-8 sequence at text[i] (RFC 3629) and its code point; 0 if invalid.
size_t decodeUtf8(std::string_view text, size_t i, char32_t &cp)
{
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

bool needsUnicodeEscape(char32_t cp)
{
    return (cp >= 0x80 && cp <= 0x9F) || cp == 0x2028 || cp == 0x2029 || cp == 0x200E || cp == 0x200F ||
           (cp >= 0x202A && cp <= 0x202E) || (cp >= 0x2066 && cp <= 0x2069);
}

/// Calls `piece(bytes)` with each output piece: a kept character or one escape (one piece is
/// one character of a visible escape sequence group, counted as its length in characters).
template<typename Piece>
void forEachPiece(std::string_view text, Piece piece)
{
    char buf[16];
    for (size_t i = 0; i < text.size();) {
        char32_t cp = 0;
        const size_t len = decodeUtf8(text, i, cp);
        if (len == 0) {
            std::snprintf(buf, sizeof buf, "\\x%02x", static_cast<unsigned char>(text[i]));
            if (!piece(std::string_view(buf), size_t(4)))
                return;
            ++i;
            continue;
        }
        if (cp < 0x20 || cp == 0x7F) {
            const char *named = cp == '\n' ? "\\n" : cp == '\r' ? "\\r" : cp == '\t' ? "\\t" : nullptr;
            if (named) {
                if (!piece(std::string_view(named), size_t(2)))
                    return;
            } else {
                std::snprintf(buf, sizeof buf, "\\x%02x", static_cast<unsigned>(cp));
                if (!piece(std::string_view(buf), size_t(4)))
                    return;
            }
        } else if (needsUnicodeEscape(cp)) {
            std::snprintf(buf, sizeof buf, "\\u%04x", static_cast<unsigned>(cp));
            if (!piece(std::string_view(buf), size_t(6)))
                return;
        } else if (!piece(text.substr(i, len), size_t(1))) {
            return;
        }
        i += len;
    }
}

}  // namespace

std::string escapeForLine(std::string_view text)
{
    std::string out;
    out.reserve(text.size());
    forEachPiece(text, [&](std::string_view p, size_t) {
        out += p;
        return true;
    });
    return out;
}

std::string errorLine(std::string_view text, size_t maxChars)
{
    if (maxChars == 0)
        return std::string();
    // Count first (cheap, no output): most lines fit and are returned whole.
    size_t total = 0;
    forEachPiece(text, [&](std::string_view, size_t chars) {
        total += chars;
        return total <= maxChars;
    });
    if (total <= maxChars)
        return escapeForLine(text);
    std::string out;
    size_t used = 0;
    forEachPiece(text, [&](std::string_view p, size_t chars) {
        if (used + chars > maxChars - 1)
            return false;
        out += p;
        used += chars;
        return true;
    });
    out += "\xE2\x80\xA6";  // …
    return out;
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

}  // namespace core
