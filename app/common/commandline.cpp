#include "app/common/commandline.h"

#include "core/model/image.h"

#include <CLI/CLI.hpp>

#include <algorithm>
#include <cstdio>

namespace cli {

namespace {

/// Thrown from an option's callback inside CLI11's parse: the problem of the value just read.
struct BadValue
{
    std::string problem;
};

/// "-o,--output" → {"-o", "--output"}.
std::vector<std::string> splitNames(const std::string &names)
{
    std::vector<std::string> out;
    size_t start = 0;
    while (start <= names.size()) {
        const size_t comma = std::min(names.find(',', start), names.size());
        std::string name = names.substr(start, comma - start);
        name.erase(0, name.find_first_not_of(' '));
        name.erase(name.find_last_not_of(' ') + 1);
        if (!name.empty())
            out.push_back(name);
        start = comma + 1;
    }
    return out;
}

bool looksLikeOption(const std::string &arg)
{
    return arg.size() > 1 && arg[0] == '-';
}

}  // namespace

Command::Command(std::string program, std::string usage) :
    m_errors {std::move(program), std::move(usage)}, m_app(std::make_unique<CLI::App>("", m_errors.program))
{
    m_app->set_help_flag();  // --help is ours (exclusive, before any other check)
    m_app->allow_extras();   // unknown options and positionals are told apart below
}

Command::~Command() = default;

Command &Command::help(std::function<void()> print)
{
    const auto run = [print](const std::vector<std::string> &) {
        print();
        return kExitOk;
    };
    m_early.push_back({"--help", run});
    m_early.push_back({"-h", run});
    return *this;
}

Command &Command::version(const std::string &version)
{
    const std::string line = m_errors.program + " " + version + "\n";
    m_early.push_back({"--version", [line](const std::vector<std::string> &) {
                           std::fputs(line.c_str(), stdout);
                           return kExitOk;
                       }});
    return *this;
}

Command &Command::exclusive(const std::string &name, std::function<int(const std::vector<std::string> &)> run)
{
    m_early.push_back({name, std::move(run)});
    return *this;
}

Command &Command::option(const std::string &names, ValueFn take)
{
    m_app
        ->add_option(names,
                     [take = std::move(take)](const CLI::results_t &results) {
                         if (auto problem = take(results.empty() ? std::string() : results.back()))
                             throw BadValue {std::move(*problem)};
                         return true;
                     })
        ->expected(1)
        ->trigger_on_parse()
        ->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
    return *this;
}

Command &Command::flag(const std::string &names, std::function<void()> set)
{
    for (std::string &name : splitNames(names))
        m_flagNames.push_back(std::move(name));
    m_app->add_flag_callback(names, std::move(set))->trigger_on_parse();
    return *this;
}

Command &Command::integer(const std::string &names, int &value, long long lo, long long hi)
{
    const std::vector<std::string> all = splitNames(names);
    const std::string name = all.empty() ? names : all.front();
    return option(names, [&value, name, lo, hi](const std::string &v) -> std::optional<std::string> {
        const auto n = core::parseCliInteger(v, lo, hi, kMaxDigits);
        if (!n)
            return core::cliBadRangeMessage(name, v, lo, hi);
        value = int(*n);
        return std::nullopt;
    });
}

Command &Command::size(int &width, int &height)
{
    return option("--size", [&width, &height](const std::string &v) -> std::optional<std::string> {
        const auto s = core::parseCliSize(v, core::kMaxImageSide, kMaxDigits);
        if (!s || !core::imageSizeAllowed(s->width, s->height))
            return core::cliBadSizeMessage(v, core::kMaxImageSide) + ", at most " +
                   std::to_string(core::kMaxImagePixels) + " pixels";
        width = s->width;
        height = s->height;
        return std::nullopt;
    });
}

Command &Command::positional(std::string &value)
{
    m_positionals.push_back(&value);
    return *this;
}

std::optional<int> Command::parse(int argc, char **argv, int skip)
{
    std::vector<std::string> args;
    for (int i = std::max(skip, 0); i < argc; ++i)
        args.emplace_back(argv[i]);
    return parse(args);
}

std::optional<int> Command::parse(const std::vector<std::string> &args)
{
    for (const std::string &a : args)
        for (const Early &e : m_early)
            if (a == e.name)
                return e.run(args);
    // CLI11 would take `--flag=VALUE` as a flag; it is an option this command does not have.
    for (const std::string &a : args) {
        const size_t eq = a.find('=');
        if (looksLikeOption(a) && eq != std::string::npos &&
            std::find(m_flagNames.begin(), m_flagNames.end(), a.substr(0, eq)) != m_flagNames.end())
            return usageError("unknown option '" + a + "'");
    }

    try {
        m_app->parse(std::vector<std::string>(args.rbegin(), args.rend()));  // CLI11 reads from the back
    } catch (const BadValue &bad) {
        return usageError(bad.problem);
    } catch (const CLI::ArgumentMismatch &) {
        // A value option was the last argument (a value option takes any next argument).
        std::string name = args.empty() ? std::string() : args.back();
        name = name.substr(0, name.find('='));
        return usageError(core::cliMissingValueMessage(name));
    } catch (const CLI::ParseError &e) {
        return usageError(e.what());
    }

    size_t slot = 0;
    for (const std::string &a : m_app->remaining()) {
        if (looksLikeOption(a))
            return usageError("unknown option '" + a + "'");
        if (slot == m_positionals.size())
            return usageError("unexpected argument '" + a + "'");
        *m_positionals[slot++] = a;
    }
    return std::nullopt;
}

int Command::usageError(const std::string &problem) const
{
    return m_errors.usageError(problem);
}

int Command::inputError(const std::string &message) const
{
    return m_errors.inputError(message);
}

}  // namespace cli
