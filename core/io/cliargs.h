#pragma once
// Command-line pieces shared by phong-render and phong-bench (tradeoff, frame): strict number
// and size parsing and the one-line error formats. No Qt: phong-render links none.
#include <cstddef>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#ifndef PHONG_VERSION
#define PHONG_VERSION "0.0.0"  // each command's target defines the project version
#endif

namespace core {

/// Exit statuses the commands share (CONTRACT §3): success, bad input or arguments, no OpenGL
/// context. Status 1 (an output or a frame failed) is named by each command.
inline constexpr int kExitOk = 0;
inline constexpr int kExitBadInput = 2;
inline constexpr int kExitNoContext = 3;

/// A decimal integer written only with the digits 0-9 (no sign, no space), at most `maxDigits`
/// of them, whose value lies in [lo, hi]; nullopt otherwise. The digit cap keeps the value far
/// from overflow before the range check.
std::optional<long long> parseCliInteger(const std::string &s, long long lo, long long hi, int maxDigits = 9);

/// An image size "WxH" (the separator x or X) with each side a parseCliInteger in [1, maxSide].
struct CliSize
{
    int width = 0;
    int height = 0;
};
std::optional<CliSize> parseCliSize(const std::string &value, int maxSide, int maxDigits = 9);

/// "bad --size 'VALUE': expected WxH, 1 to MAXSIDE pixels a side".
std::string cliBadSizeMessage(const std::string &value, int maxSide);

/// The one image size of every command (phong-render, phong-bench, phong-editor): parseCliSize
/// within core::imageSizeAllowed (core/model/image.h), up to 12 digits a side.
std::optional<CliSize> parseCliImageSize(const std::string &value);

/// "bad --size 'VALUE': expected WxH, 1 to kMaxImageSide pixels a side, at most kMaxImagePixels
/// pixels".
std::string cliBadImageSizeMessage(const std::string &value);

/// "bad OPTION 'VALUE': expected LO to HI".
std::string cliBadRangeMessage(const std::string &option, const std::string &value, long long lo,
                               long long hi);

/// "option OPTION needs a value".
std::string cliMissingValueMessage(const std::string &option);

/// The value following the option at args[k]: args[k + 1], with k advanced onto it; nullopt
/// (k unchanged) when the option is the last argument.
std::optional<std::string> takeCliValue(const std::vector<std::string> &args, size_t &k);

/// The error lines of one command on std::cerr; both return kExitBadInput, the status to exit with.
struct CliErrors
{
    std::string program;  ///< "phong-render", "phong-bench frame", ...
    std::string usage;    ///< the one-line usage
    /// Bad arguments: "PROGRAM: PROBLEM (USAGE)".
    int usageError(const std::string &problem) const;
    /// Bad input: "PROGRAM: MESSAGE".
    int inputError(const std::string &message) const;
};

/// Writes the one line "PROGRAM: PROBLEM (USAGE)" for bad arguments.
void printCliUsageError(std::ostream &out, const std::string &program, const std::string &problem,
                        const std::string &usage);

/// Writes the one line "PROGRAM: MESSAGE" for bad input (a file that cannot be read, ...).
void printCliInputError(std::ostream &out, const std::string &program, const std::string &message);

/// The folder part of `path`: "." when it has no slash, "/" for a file in the root.
std::string cliDirectoryOf(const std::string &path);

}  // namespace core
