#include "core/io/cliargs.h"

#include "core/io/errorline.h"
#include "core/model/image.h"

#include <iostream>

namespace core {

std::optional<long long> parseCliInteger(const std::string &s, long long lo, long long hi, int maxDigits)
{
    if (s.empty() || s.size() > size_t(maxDigits))
        return std::nullopt;
    long long v = 0;
    for (char c : s) {
        if (c < '0' || c > '9')
            return std::nullopt;
        v = v * 10 + (c - '0');
    }
    if (v < lo || v > hi)
        return std::nullopt;
    return v;
}

std::optional<CliSize> parseCliSize(const std::string &value, int maxSide, int maxDigits)
{
    const size_t x = value.find_first_of("xX");
    if (x == std::string::npos)
        return std::nullopt;
    const auto w = parseCliInteger(value.substr(0, x), 1, maxSide, maxDigits);
    const auto h = parseCliInteger(value.substr(x + 1), 1, maxSide, maxDigits);
    if (!w || !h)
        return std::nullopt;
    return CliSize {int(*w), int(*h)};
}

std::string cliBadSizeMessage(const std::string &value, int maxSide)
{
    return "bad --size '" + value + "': expected WxH, 1 to " + std::to_string(maxSide) + " pixels a side";
}

std::optional<CliSize> parseCliImageSize(const std::string &value)
{
    const std::optional<CliSize> size = parseCliSize(value, kMaxImageSide, 12);
    if (!size || !imageSizeAllowed(size->width, size->height))
        return std::nullopt;
    return size;
}

std::string cliBadImageSizeMessage(const std::string &value)
{
    return cliBadSizeMessage(value, kMaxImageSide) + ", at most " + std::to_string(kMaxImagePixels) + " pixels";
}

std::string cliBadRangeMessage(const std::string &option, const std::string &value, long long lo,
                               long long hi)
{
    return "bad " + option + " '" + value + "': expected " + std::to_string(lo) + " to " + std::to_string(hi);
}

std::string cliMissingValueMessage(const std::string &option)
{
    return "option " + option + " needs a value";
}

std::optional<std::string> takeCliValue(const std::vector<std::string> &args, size_t &k)
{
    if (k + 1 >= args.size())
        return std::nullopt;
    return args[++k];
}

void printCliUsageError(std::ostream &out, const std::string &program, const std::string &problem,
                        const std::string &usage)
{
    // The usage is ours and always whole; the problem (it may quote an argument) takes the rest.
    const size_t room =
        kMaxErrorLineChars > usage.size() + 3 + 80 ? kMaxErrorLineChars - usage.size() - 3 : 80;
    out << errorLine(program + ": " + problem, room) << " (" << errorLine(usage) << ")\n";
}

void printCliInputError(std::ostream &out, const std::string &program, const std::string &message)
{
    out << errorLine(program + ": " + message) << "\n";
}

int CliErrors::usageError(const std::string &problem) const
{
    printCliUsageError(std::cerr, program, problem, usage);
    return kExitBadInput;
}

int CliErrors::inputError(const std::string &message) const
{
    printCliInputError(std::cerr, program, message);
    return kExitBadInput;
}

std::string cliDirectoryOf(const std::string &path)
{
    const size_t slash = path.find_last_of('/');
    if (slash == std::string::npos)
        return ".";
    return slash == 0 ? "/" : path.substr(0, slash);
}

}  // namespace core
