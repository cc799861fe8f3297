// Signals and kills leave nothing behind (issue 12): SIGINT and SIGTERM during a precompute
// remove its preallocated `.transport-*.tmp-PID-N` file and end the process by the signal; a
// temporary a killed process left, of any key, is swept by the next precompute.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>

#include <chrono>
#include <filesystem>
#include <thread>

#include "tests/app/cli_test_util.h"

namespace envy::test {
namespace {

namespace fs = std::filesystem;

/// A scene whose transport takes far longer than the test waits (256² pixels × 6·32² texels).
const char* kSlowScene = R"({ "format": "envylight-scene", "version": 2,
  "camera": { "eye": [0, 1.2, 4], "target": [0, 0.4, 0], "fov_y_deg": 40, "width": 256, "height": 256 },
  "objects": [ { "primitive": "sphere", "radius": 0.5, "segments": 64 },
               { "primitive": "plane", "size": 4 } ],
  "transport": { "light_face_res": 32, "samples_per_pixel": 16 } })";

/// The hidden temporaries now in \p dir.
std::vector<std::string> temporaries(const std::string& dir) {
    std::vector<std::string> out;
    for (const auto& e : fs::directory_iterator(dir))
        if (e.path().filename().string().find(".tmp-") != std::string::npos) out.push_back(e.path().string());
    return out;
}

TEST(CliSignals, InterruptedPrecomputeRemovesItsPreallocatedFile) {
    for (int sig : {SIGINT, SIGTERM, SIGHUP}) {
        CliSandbox box;
        writeText(box.file("slow.scene.json"), kSlowScene);
        const pid_t pid = box.spawn({"precompute", "slow.scene.json"});
        ASSERT_GT(pid, 0);
        // Wait until the build has created (and preallocated) its temporary.
        const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
        while (temporaries(box.cacheDir()).empty() && std::chrono::steady_clock::now() < deadline)
            std::this_thread::sleep_for(std::chrono::milliseconds(5));
        ASSERT_FALSE(temporaries(box.cacheDir()).empty()) << "the build never started";
        ::kill(pid, sig);
        const CliRun r = box.wait(pid, 30);
        EXPECT_FALSE(r.exited) << r.describe();
        EXPECT_EQ(r.signal, sig) << "ends by the signal, as a shell expects (128 + " << sig << ")";
        EXPECT_TRUE(temporaries(box.cacheDir()).empty()) << "signal " << sig << ": " << temporaries(box.cacheDir())[0];
        EXPECT_TRUE(box.cacheFiles().empty()) << "no half-built cache";
    }
}

TEST(CliSignals, TemporariesOfKilledProcessesAreSweptForEveryKey) {
    CliSandbox box;
    // What a SIGKILLed build of another scene left: its owner is gone.
    const pid_t child = ::fork();
    if (child == 0) ::_exit(0);
    ::waitpid(child, nullptr, 0);
    const std::string left = box.file("cache/.transport-00000000000000ff.envt.tmp-" + std::to_string(child) + "-0");
    writeText(left, "preallocated");
    writeText(box.file("ball.scene.json"), R"({ "format": "envylight-scene", "version": 2,
      "camera": { "eye": [0, 1.2, 4], "target": [0, 0.4, 0], "width": 8, "height": 8 },
      "objects": [ { "primitive": "sphere", "radius": 0.5, "segments": 8 } ],
      "transport": { "light_face_res": 2, "samples_per_pixel": 1 } })");
    expectSuccess(box.run({"precompute", "ball.scene.json"}));
    EXPECT_FALSE(fs::exists(left));
    EXPECT_EQ(box.cacheFiles().size(), 1u);
}

}  // namespace
}  // namespace envy::test
