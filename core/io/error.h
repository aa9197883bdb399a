#pragma once
// Bad input is a value, not a crash: every reader returns its result or an Error saying the
// file, the place in it and the reason. `message()` is the one line the commands print.
#include "core/io/errorline.h"

#include <optional>
#include <string>
#include <utility>

namespace core {

struct Error
{
    std::string file;    ///< path as the user gave it ("" for in-memory text)
    std::string where;   ///< "line 3, column 14" or a JSON path "lights[1].cutoffDeg" ("" if none)
    std::string reason;  ///< what is wrong, lower case, no trailing period
    /// "FILE: WHERE: REASON" (parts that are empty are left out) as one safe line: escaped
    /// and cut to kMaxErrorLineChars (errorLine), since every part may hold untrusted text.
    std::string message() const { return errorLine(rawMessage()); }
    /// The same text unescaped and uncut (for logs and tests, never for a terminal or a box).
    std::string rawMessage() const
    {
        std::string m = file;
        if (!where.empty())
            m += (m.empty() ? "" : ": ") + where;
        if (!reason.empty())
            m += (m.empty() ? "" : ": ") + reason;
        return m;
    }
};

/// A value or an Error.
template<typename T>
class Result
{
public:
    Result(T value) : m_value(std::move(value)) { }
    Result(Error error) : m_error(std::move(error)) { }
    bool ok() const { return m_value.has_value(); }
    explicit operator bool() const { return ok(); }
    const T &value() const & { return *m_value; }
    T &value() & { return *m_value; }
    T &&value() && { return std::move(*m_value); }
    const Error &error() const { return m_error; }

private:
    std::optional<T> m_value;
    Error m_error;
};

/// Success or an Error, for operations that give nothing back (writing a file, validating).
/// `return {};` is success.
template<>
class Result<void>
{
public:
    Result() = default;
    Result(Error error) : m_failed(true), m_error(std::move(error)) { }
    bool ok() const { return !m_failed; }
    explicit operator bool() const { return ok(); }
    const Error &error() const { return m_error; }

private:
    bool m_failed = false;
    Error m_error;
};

}  // namespace core
