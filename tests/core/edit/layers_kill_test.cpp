// Kill test for layer sets (issue 12): a writer process that writes two alternating sets
// without pause is SIGKILLed at random moments, many times. After every kill a reader gets
// either a whole set — the old or the new, each file from the same write — or a clear
// refusal of the torn set; never a silent mix. The next write then succeeds and the killed
// writers' temporaries are gone.
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <random>
#include <thread>

#include "core/edit/layers_io.h"
#include "core/util/error.h"
#include "core/util/temp_files.h"

extern char** environ;

namespace envy {
namespace {

namespace fs = std::filesystem;

constexpr int kRes = 8;

/// Set v (0 or 1): Lf = 1 + 2v, Lb = 2 + 2v, the mask v, so every file says which write made it.
void writeSet(const std::string& base, int v) {
    const CubeMap fg(kRes, Rgb(float(1 + 2 * v))), bg(kRes, Rgb(float(2 + 2 * v))), mask(kRes, Rgb(float(v)));
    LayersWriteOptions o;
    o.layout = EnvmapLayout::Cube;
    writeLayers(base, fg, bg, nullptr, &mask, o);
}

// The writer, run as a child process by the test below (skipped when run on its own).
TEST(LayersKill, Writer) {
    const char* base = std::getenv("ENVY_LAYERS_KILL_BASE");
    if (!base) GTEST_SKIP() << "run by LayersKill.KilledWritesLeaveAWholeSetOrARefusal";
    for (int v = 0;; v ^= 1) writeSet(base, v);
}

TEST(LayersKill, KilledWritesLeaveAWholeSetOrARefusal) {
    const fs::path dir = fs::temp_directory_path() / ("envy-layers-kill-" + std::to_string(::getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
    const std::string base = (dir / "set").string();
    const std::string sidecar = base + ".layers.json";
    writeSet(base, 0);  // an old set to begin with

    std::string self = fs::read_symlink("/proc/self/exe").string();
    std::string filter = "--gtest_filter=LayersKill.Writer";
    std::vector<std::string> envStore;
    for (char** e = environ; *e; ++e) envStore.push_back(*e);
    envStore.push_back("ENVY_LAYERS_KILL_BASE=" + base);
    std::vector<char*> envp;
    for (auto& e : envStore) envp.push_back(e.data());
    envp.push_back(nullptr);
    char* argv[] = {self.data(), filter.data(), nullptr};

    std::mt19937 rng(12);
    int whole = 0, refused = 0;
    for (int round = 0; round < 40; ++round) {
        pid_t pid = -1;
        ASSERT_EQ(posix_spawn(&pid, self.c_str(), nullptr, nullptr, argv, envp.data()), 0);
        std::this_thread::sleep_for(std::chrono::milliseconds(std::uniform_int_distribution<int>(30, 200)(rng)));
        ::kill(pid, SIGKILL);
        int ws = 0;
        ::waitpid(pid, &ws, 0);
        ASSERT_TRUE(WIFSIGNALED(ws)) << "round " << round << ": the writer ended on its own";
        try {
            const LayersFromFiles s = readLayers(sidecar);
            // Whole: every map from one write.
            const float v = s.mask[0].r;
            ASSERT_TRUE(v == 0.0f || v == 1.0f) << "round " << round;
            EXPECT_EQ(s.layers.foreground[0], Rgb(1 + 2 * v)) << "round " << round << ": a foreground of another write";
            EXPECT_EQ(s.layers.background[0], Rgb(2 + 2 * v)) << "round " << round << ": a background of another write";
            ++whole;
        } catch (const Error& e) {
            EXPECT_NE(std::string(e.what()).find("was written by another write"), std::string::npos)
                << "round " << round << ": " << e.what();
            ++refused;
        }
    }
    std::printf("40 kills: %d whole sets read, %d torn sets refused\n", whole, refused);
    // What the killed writers left is swept by the first write of the next process into the
    // folder (each writer swept its predecessors'; this process swept the folder at its first
    // write, before the kills, so it sweeps as a next process would), and the next write
    // repairs the set.
    sweepAbandonedTemps(dir.string());
    writeSet(base, 1);
    EXPECT_EQ(readLayers(sidecar).mask[0].r, 1.0f);
    for (const auto& e : fs::directory_iterator(dir))
        EXPECT_EQ(e.path().filename().string().find(".tmp-"), std::string::npos) << e.path();
    fs::remove_all(dir);
}

}  // namespace
}  // namespace envy
