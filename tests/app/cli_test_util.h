#pragma once
/// \file Running the real `envylight` binary from tests, and the tiny inputs it is run on.
///
/// Every test gets its own scratch folder (inputs, outputs, and the transport cache, which
/// the child finds through $ENVY_CACHE_DIR so nothing touches ~/.cache). The child's stdout
/// and stderr go to files in that folder, so a chatty child can never block on a full pipe,
/// and a child that hangs is killed after a deadline and reported as a failure.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <string>
#include <thread>
#include <vector>

#include "core/envmap/latlong.h"
#include "core/image/exr_io.h"
#include "core/image/image.h"

extern char** environ;

namespace envy::test {

/// What one run of the binary did.
struct CliRun {
    bool exited = false;  ///< false: killed by a signal (a crash) or by the deadline
    int status = -1;      ///< exit status when exited
    int signal = 0;       ///< the terminating signal otherwise
    std::string out;      ///< everything written to stdout
    std::string err;      ///< everything written to stderr

    /// For failure messages: how it ended and what it said.
    std::string describe() const {
        return (exited ? "exit " + std::to_string(status) : "killed by signal " + std::to_string(signal)) +
               "\n--- stdout ---\n" + out + "--- stderr ---\n" + err;
    }
};

inline std::string readText(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

inline void writeText(const std::string& path, const std::string& text) {
    std::ofstream out(path, std::ios::binary);
    out << text;
}

/// A scratch folder named after the running test, removed afterwards.
class CliSandbox {
public:
    CliSandbox() {
        const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
        root_ = std::filesystem::temp_directory_path() /
                ("envy-cli-" +
                 (info ? std::string(info->test_suite_name()) + "." + info->name() : std::string("x")) + "-" +
                 std::to_string(::getpid()));
        std::filesystem::remove_all(root_);
        std::filesystem::create_directories(root_ / "cache");
    }
    ~CliSandbox() {
        std::error_code ec;
        std::filesystem::remove_all(root_, ec);
    }
    CliSandbox(const CliSandbox&) = delete;
    CliSandbox& operator=(const CliSandbox&) = delete;

    /// A path inside the folder.
    std::string file(const std::string& name) const { return (root_ / name).string(); }
    /// The child's $ENVY_CACHE_DIR.
    std::string cacheDir() const { return (root_ / "cache").string(); }
    /// Transport cache files (*.envt) now in cacheDir().
    std::vector<std::string> cacheFiles() const {
        std::vector<std::string> out;
        for (const auto& e : std::filesystem::directory_iterator(root_ / "cache"))
            if (e.path().extension() == ".envt") out.push_back(e.path().string());
        return out;
    }

    /// Runs `envylight ARGS...` in this folder with $ENVY_CACHE_DIR = cacheDir() and $OCIO
    /// unset (so the project's own colour config is used), and waits for it.
    CliRun run(const std::vector<std::string>& args, double timeoutSeconds = 60) const {
        const pid_t pid = spawn(args);
        if (pid < 0) return CliRun{};
        return wait(pid, timeoutSeconds);
    }

    /// Starts `envylight ARGS...` as run() does, without waiting; -1 if it cannot start.
    pid_t spawn(const std::vector<std::string>& args) const {
        const std::string outPath = file(".stdout"), errPath = file(".stderr");

        std::vector<std::string> argStore{ENVY_CLI};
        argStore.insert(argStore.end(), args.begin(), args.end());
        std::vector<char*> argv;
        for (auto& a : argStore) argv.push_back(a.data());
        argv.push_back(nullptr);

        std::vector<std::string> envStore;
        for (char** e = environ; *e; ++e) {
            const std::string kv = *e;
            if (kv.rfind("ENVY_CACHE_DIR=", 0) == 0 || kv.rfind("OCIO=", 0) == 0) continue;
            envStore.push_back(kv);
        }
        envStore.push_back("ENVY_CACHE_DIR=" + cacheDir());
        std::vector<char*> envp;
        for (auto& e : envStore) envp.push_back(e.data());
        envp.push_back(nullptr);

        posix_spawn_file_actions_t fa;
        posix_spawn_file_actions_init(&fa);
        posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
        posix_spawn_file_actions_addopen(&fa, 1, outPath.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
        posix_spawn_file_actions_addopen(&fa, 2, errPath.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
        posix_spawn_file_actions_addchdir_np(&fa, root_.c_str());
        pid_t pid = -1;
        const int rc = posix_spawn(&pid, argv[0], &fa, nullptr, argv.data(), envp.data());
        posix_spawn_file_actions_destroy(&fa);
        if (rc != 0) {
            ADD_FAILURE() << "cannot start " << ENVY_CLI << ": " << std::strerror(rc);
            return -1;
        }
        return pid;
    }

    /// Waits for a spawn()ed run (killing it after \p timeoutSeconds) and collects its output.
    CliRun wait(pid_t pid, double timeoutSeconds = 60) const {
        CliRun r;
        const std::string outPath = file(".stdout"), errPath = file(".stderr");
        int ws = 0;
        const auto deadline =
            std::chrono::steady_clock::now() + std::chrono::duration<double>(timeoutSeconds);
        for (;;) {
            const pid_t w = ::waitpid(pid, &ws, WNOHANG);
            if (w == pid) break;
            if (std::chrono::steady_clock::now() > deadline) {
                ::kill(pid, SIGKILL);
                ::waitpid(pid, &ws, 0);
                ADD_FAILURE() << "envylight did not finish within " << timeoutSeconds << " s";
                break;
            }
            std::this_thread::sleep_for(std::chrono::milliseconds(2));
        }
        r.exited = WIFEXITED(ws);
        r.status = r.exited ? WEXITSTATUS(ws) : -1;
        r.signal = WIFSIGNALED(ws) ? WTERMSIG(ws) : 0;
        r.out = readText(outPath);
        r.err = readText(errPath);
        return r;
    }

private:
    std::filesystem::path root_;
};

/// The "WHERE: WHAT" of the first "envylight: error: WHERE: WHAT" line on stderr ("" if none).
inline std::string errorLine(const CliRun& r) {
    const std::string prefix = "envylight: error: ";
    const size_t at = r.err.find(prefix);
    if (at == std::string::npos) return std::string();
    const size_t end = r.err.find('\n', at);
    return r.err.substr(at + prefix.size(),
                        end == std::string::npos ? std::string::npos : end - at - prefix.size());
}

/// A user error: exit status 2 (not a crash), and an "envylight: error: …" line on stderr
/// that contains every one of \p phrases.
inline void expectUserError(const CliRun& r, const std::vector<std::string>& phrases) {
    ASSERT_TRUE(r.exited) << r.describe();
    EXPECT_EQ(r.status, 2) << r.describe();
    const std::string line = errorLine(r);
    EXPECT_FALSE(line.empty()) << "no 'envylight: error: ' line\n" << r.describe();
    for (const std::string& p : phrases)
        EXPECT_NE(line.find(p), std::string::npos) << "missing '" << p << "'\n" << r.describe();
}

/// A run that succeeded: exit 0 and no error line.
inline void expectSuccess(const CliRun& r) {
    ASSERT_TRUE(r.exited) << r.describe();
    EXPECT_EQ(r.status, 0) << r.describe();
    EXPECT_EQ(r.err.find("envylight: error"), std::string::npos) << r.describe();
}

/// A W×H (W = 2H) lat-long image whose pixel values are \p f of the pixel-centre direction.
inline ImageRgb latLongImage(int height, const std::function<Rgb(const Vec3&)>& f) {
    LatLongMap m(2 * height, height);
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < 2 * height; ++x) m.at(x, y) = f(m.direction(float(x) + 0.5f, float(y) + 0.5f));
    return m.image();
}

/// A smooth, strictly positive sky with a soft bright lobe towards \p sun.
inline Rgb skyWithSun(const Vec3& d, const Vec3& sun) {
    const float s = std::max(0.0f, glm::dot(d, sun));
    const float lobe = 40.0f * std::pow(s, 64.0f);
    return Rgb(0.4f + 0.3f * d.y + lobe, 0.5f + 0.35f * d.y + 0.9f * lobe, 0.7f + 0.25f * d.y + 0.7f * lobe);
}

/// A scene file of primitives: \p objectsJson is the body of the "objects" array. 16×16 pixels,
/// light_face_res 4, one sample per pixel, so a precompute takes milliseconds.
inline std::string sceneJson(
    const std::string& objectsJson,
    const std::string& camera = R"("eye": [0, 1.2, 4], "target": [0, 0.4, 0], "fov_y_deg": 40)") {
    return "{\n"
           "  \"format\": \"envylight-scene\",\n"
           "  \"version\": 1,\n"
           "  \"camera\": { " +
           camera +
           ", \"width\": 16, \"height\": 16 },\n"
           "  \"objects\": [\n" +
           objectsJson +
           "\n  ],\n"
           "  \"transport\": { \"light_face_res\": 4, \"samples_per_pixel\": 1 }\n"
           "}\n";
}

/// A glossy sphere (16 segments: 224 triangles) resting on a 4×4 plane (2 triangles).
inline std::string sphereOnPlaneObjects() {
    return R"(    { "name": "ball", "primitive": "sphere", "radius": 0.5, "segments": 16,
      "transform": { "translate": [0, 0.5, 0] },
      "material": { "kd": [0.6, 0.5, 0.4], "ks": 0.2, "exponent": 20 } },
    { "name": "ground", "primitive": "plane", "size": 4, "material": { "kd": 0.5 } })";
}

/// Flips every bit of the byte at \p offset of \p path.
inline void flipByte(const std::string& path, uint64_t offset) {
    std::fstream f(path, std::ios::in | std::ios::out | std::ios::binary);
    f.seekg(std::streamoff(offset));
    char c = 0;
    f.get(c);
    f.seekp(std::streamoff(offset));
    f.put(char(~c));
}

}  // namespace envy::test
