#pragma once
// Temporary files for the core tests (header-only): a folder per test, a scratch folder per
// test program removed when the run ends, and whole-file reads and writes.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <system_error>

namespace testfiles {

/// A fresh, empty folder PREFIX-PID-TESTNAME under the temporary folder for the running test,
/// removed with everything in it when the object goes: parallel runs and tests never meet.
struct TempDir
{
    std::filesystem::path path;
    explicit TempDir(const std::string &prefix)
    {
        path = std::filesystem::temp_directory_path() /
               (prefix + std::to_string(::getpid()) + "-" +
                ::testing::UnitTest::GetInstance()->current_test_info()->name());
        std::filesystem::remove_all(path);
        std::filesystem::create_directories(path);
    }
    ~TempDir() { std::filesystem::remove_all(path); }
    TempDir(const TempDir &) = delete;
    TempDir &operator=(const TempDir &) = delete;
    /// The path of `name` inside the folder.
    std::string file(const std::string &name) const { return (path / name).string(); }
};

/// Creates (if need be) and returns the folder PREFIX-PID under the temporary folder.
inline std::filesystem::path makeScratchDir(const std::string &prefix)
{
    std::filesystem::path d = std::filesystem::temp_directory_path() / (prefix + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    return d;
}

/// A gtest environment that removes the folder `dir()` names when the whole run ends.
class RemoveAtEnd : public ::testing::Environment
{
public:
    explicit RemoveAtEnd(std::filesystem::path (*dir)()) : m_dir(dir) { }
    void TearDown() override
    {
        std::error_code ec;
        std::filesystem::remove_all(m_dir(), ec);
    }

private:
    std::filesystem::path (*m_dir)();
};

/// The whole file at `path` as bytes ("" when it cannot be read).
inline std::string readBytes(const std::string &path)
{
    std::ifstream in(path, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

/// Replaces the file at `path` with exactly `bytes`.
inline void writeBytes(const std::string &path, const std::string &bytes)
{
    std::ofstream(path, std::ios::binary) << bytes;
}

}  // namespace testfiles
