#pragma once
// Untrusted text (file names, names and strings from files, Assimp's messages) made safe for
// one error line on a terminal, in a dialog or in a status bar: nothing in it can start a new
// line, move the cursor, set a window title or reorder the text, and it has a bounded length.
#include "core/model/validation.h"

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

namespace core {

/// Longest error line, in characters (Unicode code points).
inline constexpr size_t kMaxErrorLineChars = 300;

/// `text` with every character that could break or forge a line written as a visible escape:
/// \n \r \t, other C0 controls and DEL as \xNN (ESC is \x1b), C1 controls (U+0080–U+009F),
/// the line and paragraph separators U+2028/U+2029 and the bidirectional controls
/// (U+200E/F, U+202A–U+202E, U+2066–U+2069) as \uNNNN, and each byte that is not valid UTF-8
/// as \xNN. Printable text, including non-ASCII, is kept. Idempotent: the result has nothing
/// left to escape.
std::string escapeForLine(std::string_view text);

/// escapeForLine(text) cut to at most `maxChars` characters: when longer, the first
/// maxChars − 1 characters (never half an escape) and "…".
std::string errorLine(std::string_view text, size_t maxChars = kMaxErrorLineChars);

// pathProblem(path), why a path cannot be handed to the OS, is core/model/validation.h's.

}  // namespace core
