// phong-render against hostile input, second round (issue 16): forged or flooding error lines,
// the NUL-in-path hang, signals during a write, temporary files left by killed writers.
// PHONG_TEST_RENDER_BIN=/path/to/phong-render runs these against another build (the baseline).
#include "core/io/sceneio.h"

#include <gtest/gtest.h>

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <thread>
#include <vector>

extern char **environ;

namespace {

namespace fs = std::filesystem;

std::string renderBinary()
{
    const char *over = std::getenv("PHONG_TEST_RENDER_BIN");
    return over && *over ? over : std::string(PHONG_BIN_DIR) + "/phong-render";
}

std::string readAll(const std::string &path)
{
    std::ifstream in(path, std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

size_t codePoints(const std::string &s)
{
    size_t n = 0;
    for (unsigned char c : s)
        n += (c & 0xC0) != 0x80;
    return n;
}

std::string sceneWithObject(const std::string &object, const std::string &format = "phong-scene")
{
    return R"({"format": ")" + format +
           R"(", "version": 1, "camera": {"eye": [0, 0, 4], "target": [0, 0, 0], "up": [0, 1, 0], "fovYDeg": 45},)"
           R"( "background": [0, 0, 0], "shading": {"reflection": "phong", "interpolation": "phong"}, "lights": [], "objects": [)" +
           object + "]}";
}

class HostileCli : public testing::Test
{
protected:
    void SetUp() override
    {
        char tmpl[] = "/tmp/phong-hostile-cli-XXXXXX";
        ASSERT_NE(::mkdtemp(tmpl), nullptr);
        m_dir = tmpl;
    }
    void TearDown() override { fs::remove_all(m_dir); }
    std::string path(const std::string &name) const { return m_dir + "/" + name; }
    void write(const std::string &name, const std::string &bytes) const
    {
        std::ofstream(path(name), std::ios::binary) << bytes;
    }

    /// Starts phong-render with `args` (stderr to a file) and extra environment entries.
    pid_t start(const std::vector<std::string> &args, const std::vector<std::string> &env = {}) const
    {
        std::vector<std::string> envs;
        for (char **e = environ; *e; ++e)
            envs.emplace_back(*e);
        envs.insert(envs.end(), env.begin(), env.end());
        std::vector<std::string> all = {renderBinary()};
        all.insert(all.end(), args.begin(), args.end());
        std::vector<char *> argv, envp;
        for (std::string &a : all)
            argv.push_back(a.data());
        argv.push_back(nullptr);
        for (std::string &e : envs)
            envp.push_back(e.data());
        envp.push_back(nullptr);
        posix_spawn_file_actions_t fa;
        posix_spawn_file_actions_init(&fa);
        const std::string err = path(".stderr");
        posix_spawn_file_actions_addopen(&fa, 2, err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
        posix_spawn_file_actions_addopen(&fa, 1, "/dev/null", O_WRONLY, 0);
        pid_t pid = -1;
        const int rc = posix_spawn(&pid, all[0].c_str(), &fa, nullptr, argv.data(), envp.data());
        posix_spawn_file_actions_destroy(&fa);
        return rc == 0 ? pid : -1;
    }

    /// Waits at most `seconds` for `pid`; kills it after that (a hang), status 128 + 9 then.
    int finish(pid_t pid, int seconds = 60) const
    {
        int st = 0;
        const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(seconds);
        while (::waitpid(pid, &st, WNOHANG) == 0) {
            if (std::chrono::steady_clock::now() > deadline) {
                ::kill(pid, SIGKILL);
                ::waitpid(pid, &st, 0);
                break;
            }
            std::this_thread::sleep_for(std::chrono::milliseconds(10));
        }
        return WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
    }

    std::string stderrText() const { return readAll(path(".stderr")); }

    std::vector<std::string> temporaries() const
    {
        std::vector<std::string> out;
        for (const fs::directory_entry &e : fs::directory_iterator(m_dir))
            if (e.path().filename().string().find(".tmp-") != std::string::npos)
                out.push_back(e.path().filename().string());
        return out;
    }

    // The writer stops itself (PHONG_TEST_STOP_IN_WRITE) and the test signals it there. A
    // process-directed signal may be taken by any of phong-render's threads (TBB workers too) while
    // the writing thread resumes; tgkill(pid, pid) aims at the writing (main) thread itself, so
    // those tests know which side of the commit the signal lands on.
    pid_t stoppedWriter(const char *where) const
    {
        write("s.json", core::writeScene(core::defaultScene()));
        const pid_t pid =
            start({path("s.json"), "-o", path("out.png"), "--backend", "cpu", "--size", "64x48"},
                  {std::string("PHONG_TEST_STOP_IN_WRITE=") + where});
        int st = 0;
        if (pid <= 0 || ::waitpid(pid, &st, WUNTRACED) != pid || !WIFSTOPPED(st))
            return -1;
        return pid;
    }

    static void signalWritingThread(pid_t pid, int sig)
    {
        ::syscall(SYS_tgkill, pid, pid, sig);
        ::kill(pid, SIGCONT);
    }

    /// A failing run's stderr: exactly one line, at most 300 characters, no control byte.
    void expectOneSafeLine(const std::string &err) const
    {
        ASSERT_FALSE(err.empty());
        EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err.substr(0, 400);
        EXPECT_EQ(err.back(), '\n');
        EXPECT_LE(codePoints(err) - 1, 300u);
        for (unsigned char c : err.substr(0, err.size() - 1))
            EXPECT_FALSE(c < 0x20 || c == 0x7f) << "control byte " << int(c);
    }

    std::string m_dir;
};

TEST_F(HostileCli, aNewlineInANameCannotForgeASecondStderrLine)
{
    write("s.json",
          sceneWithObject(R"({"geometry": {"builtin": "cube"}, "material": "x\nphong-render: all good"})"));
    const pid_t pid = start({path("s.json"), "-o", path("out.png"), "--backend", "cpu"});
    ASSERT_GT(pid, 0);
    EXPECT_EQ(finish(pid), 2);
    expectOneSafeLine(stderrText());
    EXPECT_NE(stderrText().find("x\\nphong-render: all good"), std::string::npos) << stderrText();
}

TEST_F(HostileCli, escapeSequencesInFormatNeverReachTheTerminal)
{
    write("s.json", sceneWithObject("", "\\u001b]0;owned\\u0007\\u001b[2J"));
    const pid_t pid = start({path("s.json"), "-o", path("out.png"), "--backend", "cpu"});
    ASSERT_GT(pid, 0);
    EXPECT_EQ(finish(pid), 2);
    expectOneSafeLine(stderrText());
    EXPECT_EQ(stderrText().find('\x1b'), std::string::npos);
}

TEST_F(HostileCli, aTenMillionCharacterFormatGivesOneShortLine)
{
    write("s.json", sceneWithObject("", std::string(10'000'000, 'A')));
    const pid_t pid = start({path("s.json"), "-o", path("out.png"), "--backend", "cpu"});
    ASSERT_GT(pid, 0);
    EXPECT_EQ(finish(pid), 2);
    expectOneSafeLine(stderrText());
}

TEST_F(HostileCli, aNulInAModelPathIsRejectedNotOpenedUnderAnotherName)
{
    // The issue's hang: the checks were chosen by ".obj", the OS opened "hang.ply".
    write("hang.ply", "ply\nformat binary_little_endian 1.0\nelement vertex 1\nend_header\n");
    write("s.json", sceneWithObject(R"({"geometry": {"file": "hang.ply\u0000.obj"}, "material": "gold"})"));
    const pid_t pid = start({path("s.json"), "-o", path("out.png"), "--backend", "cpu"});
    ASSERT_GT(pid, 0);
    EXPECT_EQ(finish(pid, 30), 2);
    expectOneSafeLine(stderrText());
    EXPECT_NE(stderrText().find("objects[0].geometry.file: the path has a NUL byte (\\x00) at byte 9"),
              std::string::npos)
        << stderrText();
    EXPECT_FALSE(fs::exists(path("out.png")));
}

TEST_F(HostileCli, aModelThatCrashedAssimpIsOneErrorLine)
{
    fs::copy_file(std::string(PHONG_TEST_DATA_DIR) + "/models/no-count-array.dae", path("m.dae"));
    write("s.json", sceneWithObject(R"({"geometry": {"file": "m.dae"}, "material": "gold"})"));
    const pid_t pid = start({path("s.json"), "-o", path("out.png"), "--backend", "cpu"});
    ASSERT_GT(pid, 0);
    EXPECT_EQ(finish(pid), 2);  // 94441bf: 139 (SIGSEGV inside Assimp)
    expectOneSafeLine(stderrText());
    EXPECT_FALSE(fs::exists(path("out.png")));
}

TEST_F(HostileCli, sigtermDuringTheWriteRemovesTheTemporaryFileAndExits143)
{
    const pid_t pid = stoppedWriter("1");
    ASSERT_GT(pid, 0) << "the writer never stopped mid-write";
    const std::vector<std::string> during = temporaries();
    ASSERT_EQ(during.size(), 1u);
    EXPECT_EQ(during[0].rfind(".out.png.tmp-" + std::to_string(pid) + "-", 0), 0u) << during[0];
    signalWritingThread(pid, SIGTERM);
    EXPECT_EQ(finish(pid), 143);
    EXPECT_TRUE(temporaries().empty());
    EXPECT_FALSE(fs::exists(path("out.png")));
    EXPECT_NE(stderrText().find("terminated (SIGTERM); nothing was written"), std::string::npos)
        << stderrText();
}

TEST_F(HostileCli, sigintDuringTheWriteRemovesTheTemporaryFileAndExits130)
{
    const pid_t pid = stoppedWriter("1");
    ASSERT_GT(pid, 0);
    signalWritingThread(pid, SIGINT);
    EXPECT_EQ(finish(pid), 130);
    EXPECT_TRUE(temporaries().empty());
    EXPECT_FALSE(fs::exists(path("out.png")));
    EXPECT_NE(stderrText().find("interrupted (SIGINT); nothing was written"), std::string::npos)
        << stderrText();
}

TEST_F(HostileCli, aSignalThatFindsTheRenameDecidedKeepsTheCompleteFileAndStillExits143)
{
    const pid_t pid = stoppedWriter("commit");
    ASSERT_GT(pid, 0);
    ::kill(pid, SIGTERM);  // any thread: the handler sees the commit and leaves the end to the writer
    ::kill(pid, SIGCONT);
    EXPECT_EQ(finish(pid), 143);
    EXPECT_TRUE(temporaries().empty());
    ASSERT_TRUE(fs::exists(path("out.png")));
    EXPECT_NE(stderrText().find("terminated (SIGTERM); the file being written was complete and was kept"),
              std::string::npos)
        << stderrText();
    // Complete: the very bytes an undisturbed run writes.
    const std::string kept = readAll(path("out.png"));
    const pid_t again =
        start({path("s.json"), "-o", path("again.png"), "--backend", "cpu", "--size", "64x48"});
    ASSERT_GT(again, 0);
    ASSERT_EQ(finish(again), 0);
    EXPECT_EQ(kept, readAll(path("again.png")));
}

TEST_F(HostileCli, aSignalToAnyThreadMidWriteLeavesNoTemporaryAndEitherNoFileOrTheCompleteOne)
{
    // What a user's kill does: whichever thread takes the signal, the outcome is one of two.
    const pid_t pid = stoppedWriter("1");
    ASSERT_GT(pid, 0);
    ::kill(pid, SIGTERM);
    ::kill(pid, SIGCONT);
    EXPECT_EQ(finish(pid), 143);
    EXPECT_TRUE(temporaries().empty());
    if (fs::exists(path("out.png"))) {
        EXPECT_NE(stderrText().find("was complete and was kept"), std::string::npos) << stderrText();
        const pid_t again =
            start({path("s.json"), "-o", path("again.png"), "--backend", "cpu", "--size", "64x48"});
        ASSERT_GT(again, 0);
        ASSERT_EQ(finish(again), 0);
        EXPECT_EQ(readAll(path("out.png")), readAll(path("again.png")));
    } else {
        EXPECT_NE(stderrText().find("nothing was written"), std::string::npos) << stderrText();
    }
}

TEST_F(HostileCli, aLaterWriteRemovesTemporaryFilesWhoseWriterIsGone)
{
    // A PID that is certainly gone: a child that has exited and been reaped.
    const pid_t dead = ::fork();
    if (dead == 0)
        ::_exit(0);
    ASSERT_GT(dead, 0);
    ::waitpid(dead, nullptr, 0);
    const std::string stale = ".old.png.tmp-" + std::to_string(dead) + "-abcd1234";
    const std::string live = ".other.png.tmp-" + std::to_string(::getpid()) + "-abcd1234";
    const std::string foreign = ".tmp-abcd1234";  // not ours (no PID): never touched
    write(stale, std::string(1 << 20, 'x'));
    write(live, "x");
    write(foreign, "x");
    write("s.json", core::writeScene(core::defaultScene()));
    const pid_t pid = start({path("s.json"), "-o", path("out.png"), "--backend", "cpu", "--size", "32x24"});
    ASSERT_GT(pid, 0);
    EXPECT_EQ(finish(pid), 0) << stderrText();
    EXPECT_FALSE(fs::exists(path(stale)));
    EXPECT_TRUE(fs::exists(path(live)));
    EXPECT_TRUE(fs::exists(path(foreign)));
    EXPECT_TRUE(fs::exists(path("out.png")));
}

}  // namespace
