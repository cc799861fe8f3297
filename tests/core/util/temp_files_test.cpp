// Temporaries never outlive their process (core/util/temp_files.h): a SIGINT/SIGTERM/SIGHUP
// removes the registered ones before the signal ends the process; a sweep removes those of
// processes that are gone (issue 12: a cancelled precompute left gigabytes behind).
#include "core/util/temp_files.h"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <thread>

namespace envy {
namespace {

namespace fs = std::filesystem;

struct Scratch {
    fs::path dir = fs::temp_directory_path() /
                   ("envy-temps-" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) +
                    "-" + std::to_string(::getpid()));
    Scratch() {
        fs::remove_all(dir);
        fs::create_directories(dir);
    }
    ~Scratch() { fs::remove_all(dir); }
    std::string touch(const std::string& name) const {
        const std::string p = (dir / name).string();
        std::ofstream(p) << "x";
        return p;
    }
};

/// The id of a process that has ended (and been reaped), so no process has it for now.
long deadPid() {
    const pid_t child = ::fork();
    if (child == 0) ::_exit(0);
    ::waitpid(child, nullptr, 0);
    return long(child);
}

TEST(TempFiles, OwnersComeFromTheName) {
    EXPECT_EQ(tempFileOwners(".x.exr.tmp-12-3"), (std::vector<long>{12}));
    EXPECT_EQ(tempFileOwners("..x.exr.tmp-12-3.tmp-13-4"), (std::vector<long>{12, 13}));
    EXPECT_EQ(tempFileOwners(".transport-0123abcd.envt.tmp-99-0"), (std::vector<long>{99}));
    EXPECT_TRUE(tempFileOwners("x.exr.tmp-12-3").empty()) << "not hidden: not one of ours";
    EXPECT_TRUE(tempFileOwners(".x.exr.tmp-12-3.bak").empty());
    EXPECT_TRUE(tempFileOwners(".x.exr.tmp-12").empty());
    EXPECT_TRUE(tempFileOwners(".x.exr").empty());
}

TEST(TempFiles, TheSweepRemovesOnlyTemporariesOfEndedProcesses) {
    Scratch s;
    const std::string dead = std::to_string(deadPid()), self = std::to_string(::getpid());
    const std::string gone1 = s.touch(".a.exr.tmp-" + dead + "-0");
    const std::string gone2 = s.touch("..a.exr.tmp-" + dead + "-0.tmp-" + dead + "-1");  // nested
    const std::string gone3 = s.touch(".transport-00ff.envt.tmp-" + dead + "-7");
    const std::string mine = s.touch(".a.exr.tmp-" + self + "-0");
    const std::string init = s.touch(".a.exr.tmp-1-0");  // pid 1 runs (kill says EPERM or 0)
    const std::string mixed = s.touch("..a.exr.tmp-" + self + "-1.tmp-" + dead + "-2");
    const std::string data = s.touch("a.exr");
    const std::string other = s.touch(".hidden.tmp-" + dead);
    EXPECT_EQ(sweepAbandonedTemps(s.dir.string()), 3u);
    for (const std::string& f : {gone1, gone2, gone3}) EXPECT_FALSE(fs::exists(f)) << f;
    for (const std::string& f : {mine, init, mixed, data, other}) EXPECT_TRUE(fs::exists(f)) << f;
    EXPECT_EQ(sweepAbandonedTemps((s.dir / "missing").string()), 0u);
}

/// Forks a child that registers \p file, installs the handlers and waits; sends it \p sig;
/// returns its wait status.
int statusAfterSignal(int sig, const std::string& file, const std::string& unregistered) {
    int ready[2];
    EXPECT_EQ(::pipe(ready), 0);
    const pid_t child = ::fork();
    if (child == 0) {
        installTempCleanupOnSignals();
        registerTempFile(file);
        registerTempFile(unregistered);
        unregisterTempFile(unregistered);
        const char c = 'r';
        (void)!::write(ready[1], &c, 1);
        for (;;) ::pause();
    }
    char c = 0;
    (void)!::read(ready[0], &c, 1);
    ::close(ready[0]);
    ::close(ready[1]);
    ::kill(child, sig);
    int ws = 0;
    ::waitpid(child, &ws, 0);
    return ws;
}

TEST(TempFiles, SignalsRemoveRegisteredTemporariesAndStillEndTheProcess) {
    for (int sig : {SIGINT, SIGTERM, SIGHUP}) {
        Scratch s;
        const std::string temp = s.touch(".out.exr.tmp-1-0"), kept = s.touch(".kept.exr.tmp-1-1");
        const int ws = statusAfterSignal(sig, temp, kept);
        ASSERT_TRUE(WIFSIGNALED(ws)) << "signal " << sig;
        EXPECT_EQ(WTERMSIG(ws), sig) << "the parent sees the signal (a shell: 128 + " << sig << ")";
        EXPECT_FALSE(fs::exists(temp)) << "signal " << sig;
        EXPECT_TRUE(fs::exists(kept)) << "an unregistered file is not the handler's";
    }
}

}  // namespace
}  // namespace envy
