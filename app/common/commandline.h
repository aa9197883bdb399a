#pragma once
// The one command-line layer of phong-render, phong-bench's commands and phong-gi-tradeoff, on
// CLI11 (Debian libcli11-dev, header-only). A command declares its options once; CLI11 matches
// them (long and short names, `--name value` and `--name=value`, `-oVALUE`); this layer turns
// every failure into the project's one error line and exit status (CONTRACT §3), and holds the
// one image-size option. No Qt: phong-render links none. The number parsers and the message
// formats it builds on are core/io/cliargs.h.
//
// Rules every command gets (app/README.md):
//  - `--help` / `-h` (and `--version` where the command has one) anywhere win over everything
//    else, the first of them in argument order; so does every `exclusive` argument.
//  - A value option takes the next argument whatever it looks like (`--bounces -1` is a bad
//    value, not a missing one); "option NAME needs a value" only when it is the last argument.
//  - An argument that starts with '-' (longer than "-") and names no option, `--` included, is
//    "unknown option 'ARG'"; a flag given a value (`--uber=1`) too. Positionals fill the
//    declared slots in order; one more is "unexpected argument 'ARG'".
//  - Options are applied in argument order, so the last of a repeated option wins. A bad value
//    is reported when it is reached; an unknown option or an extra positional after the parse.
#include "core/io/cliargs.h"

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace CLI {
class App;
}

namespace cli {

using core::kExitBadInput;
using core::kExitNoContext;
using core::kExitOk;

/// Whole numbers and image sides take up to 12 digits (leading zeros included): far from
/// overflow before the range check.
inline constexpr int kMaxDigits = 12;

/// A value option's check: the problem ("bad --x 'V': expected ..."), or nullopt when the value
/// was taken.
using ValueFn = std::function<std::optional<std::string>(const std::string &value)>;

class Command
{
public:
    /// `program` names the command in its lines ("phong-bench frame"); `usage` is its one-line
    /// usage, appended to every bad-argument line.
    Command(std::string program, std::string usage);
    ~Command();
    Command(const Command &) = delete;
    Command &operator=(const Command &) = delete;

    /// `--help` and `-h`: `print` writes the help on stdout; exit 0.
    Command &help(std::function<void()> print);
    /// `--version`: "PROGRAM VERSION" on stdout; exit 0.
    Command &version(const std::string &version);
    /// An argument that, anywhere, ends the parse with `run(args)`'s status (before any other
    /// check; `args` as given to parse).
    Command &exclusive(const std::string &name, std::function<int(const std::vector<std::string> &args)> run);

    /// An option with a value ("-o,--output"); `take` checks and stores it.
    Command &option(const std::string &names, ValueFn take);
    /// An option without a value.
    Command &flag(const std::string &names, std::function<void()> set);
    /// A whole number in [lo, hi] (digits only): "bad NAME 'V': expected LO to HI" otherwise.
    /// NAME is the first of `names`.
    Command &integer(const std::string &names, int &value, long long lo, long long hi);
    /// `--size WxH`: each side 1 to core::kMaxImageSide, at most core::kMaxImagePixels in all
    /// (the one image-size limit, core/model/image.h).
    Command &size(int &width, int &height);
    /// The next positional argument fills `value`.
    Command &positional(std::string &value);

    /// Parses `args` (without the program and command names). nullopt: go on with the values
    /// stored; otherwise the status to exit with (the help was printed, or the error line).
    std::optional<int> parse(const std::vector<std::string> &args);
    /// The same over main's arguments after the first `skip` (1: the program; 2: "phong-bench CMD").
    std::optional<int> parse(int argc, char **argv, int skip = 1);

    /// "PROGRAM: PROBLEM (USAGE)" on stderr; returns kExitBadInput.
    int usageError(const std::string &problem) const;
    /// "PROGRAM: MESSAGE" on stderr; returns kExitBadInput.
    int inputError(const std::string &message) const;

    const std::string &program() const { return m_errors.program; }

private:
    struct Early
    {
        std::string name;
        std::function<int(const std::vector<std::string> &)> run;
    };

    core::CliErrors m_errors;
    std::unique_ptr<CLI::App> m_app;
    std::vector<Early> m_early;
    std::vector<std::string *> m_positionals;
    std::vector<std::string> m_flagNames;  ///< every name of every flag, with its dashes
};

}  // namespace cli
