#pragma once
// Errors in ui/ are values: an operation that can fail returns ui::Outcome<T>, the value or the
// one line a dialog or the status bar shows, never a bool with a QString* out-parameter.
// core::Result<T> is the same idea one layer down, with a core::Error (file, place, reason);
// an Outcome built from one carries its message(), escaped and cut to one safe line.
#include "core/io/error.h"

#include <QString>

#include <optional>
#include <utility>

namespace ui {

/// What the editor shows for a core::Error: its one safe line.
inline QString messageOf(const core::Error &e)
{
    return QString::fromStdString(e.message());
}

/// The failing side of an Outcome: `return ui::Failure {tr("a preset needs a name")};`.
struct Failure
{
    QString message;
};

template<typename T = void>
class Outcome
{
public:
    Outcome(T value) : m_value(std::move(value)) { }
    Outcome(Failure failure) : m_error(std::move(failure.message)) { }
    Outcome(const core::Error &error) : m_error(messageOf(error)) { }
    bool ok() const { return m_value.has_value(); }
    explicit operator bool() const { return ok(); }
    const T &value() const { return *m_value; }
    /// The value to move out of (ok() only): `core::Image image = std::move(out.value());`.
    T &value() { return *m_value; }
    /// The message; empty when ok().
    const QString &error() const { return m_error; }

private:
    std::optional<T> m_value;
    QString m_error;
};

template<>
class Outcome<void>
{
public:
    Outcome() = default;
    Outcome(Failure failure) : m_failed(true), m_error(std::move(failure.message)) { }
    Outcome(const core::Error &error) : m_failed(true), m_error(messageOf(error)) { }
    bool ok() const { return !m_failed; }
    explicit operator bool() const { return ok(); }
    /// The message; empty when ok().
    const QString &error() const { return m_error; }

private:
    bool m_failed = false;
    QString m_error;
};

}  // namespace ui
