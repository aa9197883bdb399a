// core::importModelIsolated: Assimp in a child process that can be abandoned (issue 16).
#include "core/io/isolatedimport.h"

#include <gtest/gtest.h>

#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <thread>

namespace {

const std::string kTetra = std::string(PHONG_TEST_DATA_DIR) + "/models/tetra-material.obj";

TEST(IsolatedImport, givesExactlyWhatTheInProcessImportGives)
{
    const auto direct = core::importModel(kTetra);
    const auto isolated = core::importModelIsolated(kTetra);
    ASSERT_TRUE(direct.ok()) << direct.error().message();
    ASSERT_TRUE(isolated.ok()) << isolated.error().message();
    EXPECT_EQ(isolated.value().mesh.positions, direct.value().mesh.positions);
    EXPECT_EQ(isolated.value().mesh.normals, direct.value().mesh.normals);
    EXPECT_EQ(isolated.value().mesh.indices, direct.value().mesh.indices);
    EXPECT_EQ(isolated.value().materials, direct.value().materials);
    EXPECT_EQ(isolated.value().boundsMin, direct.value().boundsMin);
    EXPECT_EQ(isolated.value().boundsMax, direct.value().boundsMax);
}

TEST(IsolatedImport, errorsAreTheInProcessErrors)
{
    const std::string missing = std::string(PHONG_TEST_DATA_DIR) + "/models/missing.obj";
    const auto direct = core::importModel(missing);
    const auto isolated = core::importModelIsolated(missing);
    ASSERT_FALSE(isolated.ok());
    EXPECT_EQ(isolated.error().message(), direct.error().message());
}

TEST(IsolatedImport, anImportThatNeverEndsIsStoppedAtTheTimeLimit)
{
    core::IsolatedImportOptions o;
    o.timeLimitSeconds = 0.3;
    o.inChildBeforeImport = [] {
        for (;;)
            ::pause();
    };
    const auto r = core::importModelIsolated(kTetra, o);
    ASSERT_FALSE(r.ok());
    EXPECT_NE(r.error().reason.find("took longer than"), std::string::npos) << r.error().reason;
}

TEST(IsolatedImport, aCancelStopsAnImportThatNeverEnds)
{
    std::atomic<bool> cancel {false};
    core::IsolatedImportOptions o;
    o.cancel = &cancel;
    o.inChildBeforeImport = [] {
        for (;;)
            ::pause();
    };
    std::thread canceller([&] {
        std::this_thread::sleep_for(std::chrono::milliseconds(200));
        cancel = true;
    });
    const auto r = core::importModelIsolated(kTetra, o);
    canceller.join();
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error().reason, "cancelled");
}

TEST(IsolatedImport, aCrashingImporterIsAnErrorNotACrash)
{
    core::IsolatedImportOptions o;
    // SIG_DFL first: under `make asan` AddressSanitizer's own SEGV handler would turn the crash
    // into exit status 1; the law is about a child that dies by a signal.
    o.inChildBeforeImport = [] {
        ::signal(SIGSEGV, SIG_DFL);
        ::raise(SIGSEGV);
    };
    const auto r = core::importModelIsolated(kTetra, o);
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error().reason, "the importer crashed (signal 11)");
}

TEST(IsolatedImport, progressArrivesInTheCallingProcessAndEndsAtOne)
{
    core::IsolatedImportOptions o;
    float last = -1.0f;
    bool increasing = true;
    o.import.progress = [&](float f) {
        increasing = increasing && f >= last;
        last = f;
        return true;
    };
    ASSERT_TRUE(core::importModelIsolated(kTetra, o).ok());
    EXPECT_TRUE(increasing);
    EXPECT_EQ(last, 1.0f);
}

}  // namespace
