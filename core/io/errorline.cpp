#include "core/io/errorline.h"

#include <cstdio>

namespace core {

namespace {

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

}  // namespace core
