// The command-line layer (app/common/commandline.h): the rules every command of phong-render,
// phong-bench and phong-gi-tradeoff gets from it, checked on a command of its own.
#include "app/common/commandline.h"

#include "core/model/image.h"

#include <gtest/gtest.h>

#include <iostream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

namespace {

/// A command with one of each kind of option, and what a parse left behind.
struct Probe
{
    std::string scene;
    std::string out;
    int samples = 1;
    int width = 800, height = 600;
    int fast = 0;
    int ranExclusive = 0;
    int helped = 0;
    std::optional<int> status;
    std::string err;  ///< what the parse wrote on stderr
    std::string stdoutText;

    void parse(const std::vector<std::string> &args)
    {
        cli::Command command("probe", "usage: probe SCENE -o OUT");
        command.help([this] { ++helped; })
            .version("9.9")
            .exclusive("--print-it",
                       [this](const std::vector<std::string> &all) {
                           ++ranExclusive;
                           return int(all.size());
                       })
            .option("-o,--output",
                    [this](const std::string &v) -> std::optional<std::string> {
                        if (v.empty())
                            return "empty output path";
                        out = v;
                        return std::nullopt;
                    })
            .integer("--samples", samples, 1, 256)
            .size(width, height)
            .flag("--fast", [this] { ++fast; })
            .positional(scene);
        std::ostringstream capturedErr;
        std::streambuf *const oldErr = std::cerr.rdbuf(capturedErr.rdbuf());
        status = command.parse(args);
        std::cerr.rdbuf(oldErr);
        err = capturedErr.str();
    }
};

Probe parsed(const std::vector<std::string> &args)
{
    Probe p;
    p.parse(args);
    return p;
}

/// The one bad-argument line: status 2, "probe: PROBLEM (usage: ...)".
void expectUsageError(const Probe &p, const std::string &problem)
{
    ASSERT_TRUE(p.status.has_value()) << problem;
    EXPECT_EQ(*p.status, cli::kExitBadInput);
    EXPECT_EQ(p.err, "probe: " + problem + " (usage: probe SCENE -o OUT)\n");
}

TEST(CommandLine, optionsAndPositionalsAreStoredInEitherSpelling)
{
    const Probe p = parsed({"scene.json", "--output=a.png", "--samples", "4", "--size=64x48", "--fast"});
    EXPECT_FALSE(p.status.has_value()) << p.err;
    EXPECT_EQ(p.scene, "scene.json");
    EXPECT_EQ(p.out, "a.png");
    EXPECT_EQ(p.samples, 4);
    EXPECT_EQ(p.width, 64);
    EXPECT_EQ(p.height, 48);
    EXPECT_EQ(p.fast, 1);
    EXPECT_EQ(p.err, "");
    EXPECT_EQ(parsed({"-o", "b.png"}).out, "b.png");
}

TEST(CommandLine, theLastOfARepeatedOptionWins)
{
    const Probe p = parsed({"-o", "first.png", "--samples", "2", "-o", "second.png", "--samples", "3"});
    EXPECT_FALSE(p.status.has_value()) << p.err;
    EXPECT_EQ(p.out, "second.png");
    EXPECT_EQ(p.samples, 3);
}

TEST(CommandLine, aValueOptionTakesTheNextArgumentWhateverItLooksLike)
{
    // "--samples -1" is a bad value, not a missing one, and "-o --fast" writes to "--fast".
    expectUsageError(parsed({"s.json", "--samples", "-1"}), "bad --samples '-1': expected 1 to 256");
    const Probe p = parsed({"s.json", "-o", "--fast"});
    EXPECT_FALSE(p.status.has_value()) << p.err;
    EXPECT_EQ(p.out, "--fast");
    EXPECT_EQ(p.fast, 0);
}

TEST(CommandLine, aValueOptionLastNeedsAValueNamedAsTyped)
{
    expectUsageError(parsed({"s.json", "-o"}), "option -o needs a value");
    expectUsageError(parsed({"s.json", "--output"}), "option --output needs a value");
    expectUsageError(parsed({"s.json", "--samples"}), "option --samples needs a value");
}

TEST(CommandLine, aBadValueIsTheCommandsOwnMessage)
{
    expectUsageError(parsed({"s.json", "-o", ""}), "empty output path");
    expectUsageError(parsed({"s.json", "--samples", "257"}), "bad --samples '257': expected 1 to 256");
    expectUsageError(parsed({"s.json", "--samples", "+4"}), "bad --samples '+4': expected 1 to 256");
    expectUsageError(parsed({"s.json", "--samples", "1e2"}), "bad --samples '1e2': expected 1 to 256");
}

TEST(CommandLine, sizeHoldsTheOneImageLimit)
{
    const std::string side = std::to_string(core::kMaxImageSide);
    const std::string limit = ": expected WxH, 1 to " + side + " pixels a side, at most " +
                              std::to_string(core::kMaxImagePixels) + " pixels";
    const std::string over = std::to_string(core::kMaxImageSide + 1) + "x1";
    expectUsageError(parsed({"--size", over}), "bad --size '" + over + "'" + limit);
    expectUsageError(parsed({"--size", "0x5"}), "bad --size '0x5'" + limit);
    expectUsageError(parsed({"--size", "64"}), "bad --size '64'" + limit);
    // Each side within the limit, the whole over it.
    const std::string tooMany = side + "x" + side;
    ASSERT_GT((long long)core::kMaxImageSide * core::kMaxImageSide, core::kMaxImagePixels);
    expectUsageError(parsed({"--size", tooMany}), "bad --size '" + tooMany + "'" + limit);
    const Probe widest = parsed({"--size", side + "x1"});
    EXPECT_FALSE(widest.status.has_value()) << widest.err;
    EXPECT_EQ(widest.width, core::kMaxImageSide);
    const Probe upper = parsed({"--size", "32X16"});
    EXPECT_FALSE(upper.status.has_value()) << upper.err;
    EXPECT_EQ(upper.width, 32);
    EXPECT_EQ(upper.height, 16);
}

TEST(CommandLine, anUnknownOptionIsNamedWithItsWholeText)
{
    expectUsageError(parsed({"s.json", "--colour=red"}), "unknown option '--colour=red'");
    expectUsageError(parsed({"s.json", "-q"}), "unknown option '-q'");
    expectUsageError(parsed({"-5"}), "unknown option '-5'");
    expectUsageError(parsed({"s.json", "--", "t.json"}), "unknown option '--'");
    // A flag takes no value: --fast=1 is no option of this command.
    expectUsageError(parsed({"s.json", "--fast=1"}), "unknown option '--fast=1'");
}

TEST(CommandLine, positionalsFillTheirSlotsAndOneMoreIsUnexpected)
{
    expectUsageError(parsed({"a.json", "b.json"}), "unexpected argument 'b.json'");
    const Probe dash = parsed({"-"});  // a lone dash is a name (stdin for some), not an option
    EXPECT_FALSE(dash.status.has_value()) << dash.err;
    EXPECT_EQ(dash.scene, "-");
    const Probe none = parsed({});
    EXPECT_FALSE(none.status.has_value());
    EXPECT_EQ(none.scene, "");
}

TEST(CommandLine, helpVersionAndExclusiveArgumentsWinOverEveryOtherCheck)
{
    const Probe help = parsed({"--samples", "9999", "--nonsense", "-h"});
    ASSERT_TRUE(help.status.has_value());
    EXPECT_EQ(*help.status, cli::kExitOk);
    EXPECT_EQ(help.helped, 1);
    EXPECT_EQ(help.err, "");
    EXPECT_EQ(parsed({"x", "y", "--help"}).helped, 1);

    const Probe exclusive = parsed({"--print-it", "--samples", "0"});
    ASSERT_TRUE(exclusive.status.has_value());
    EXPECT_EQ(*exclusive.status, 3);  // its own status: here the count of arguments it saw
    EXPECT_EQ(exclusive.ranExclusive, 1);
    EXPECT_EQ(exclusive.helped, 0);

    // The first of them in argument order is the one that runs.
    const Probe first = parsed({"--print-it", "--help"});
    EXPECT_EQ(first.ranExclusive, 1);
    EXPECT_EQ(first.helped, 0);
    const Probe version = parsed({"--version", "--help"});
    ASSERT_TRUE(version.status.has_value());
    EXPECT_EQ(*version.status, cli::kExitOk);
    EXPECT_EQ(version.helped, 0);
}

}  // namespace
