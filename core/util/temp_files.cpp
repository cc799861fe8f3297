#include "core/util/temp_files.h"

#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <cctype>
#include <cerrno>
#include <climits>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <mutex>
#include <set>
#include <string_view>

namespace envy {

namespace fs = std::filesystem;

namespace {

// The table the signal handler reads. A slot is Free, being Filled (not yet safe to read),
// or Ready; the handler only unlinks Ready slots, and unlink() is async-signal-safe.
enum SlotState : int { Free = 0, Filling = 1, Ready = 2 };
constexpr size_t kSlots = 256;  // files written at once by one process: a handful
struct Slot {
    std::atomic<int> state{Free};
    char path[PATH_MAX];
};
Slot slots[kSlots];

void onSignal(int sig) {
    const int saved = errno;
    for (Slot& s : slots)
        if (s.state.load(std::memory_order_acquire) == Ready) ::unlink(s.path);
    errno = saved;
    // End the process as the signal would have, so the parent sees it (128 + sig in a shell).
    ::signal(sig, SIG_DFL);
    ::raise(sig);
}

}  // namespace

bool registerTempFile(const std::string& path) {
    if (path.size() >= PATH_MAX) return false;
    for (Slot& s : slots) {
        int expected = Free;
        if (!s.state.compare_exchange_strong(expected, Filling, std::memory_order_acq_rel)) continue;
        std::memcpy(s.path, path.c_str(), path.size() + 1);
        s.state.store(Ready, std::memory_order_release);
        return true;
    }
    return false;
}

void unregisterTempFile(const std::string& path) {
    for (Slot& s : slots) {
        int expected = Ready;
        if (s.state.load(std::memory_order_acquire) != Ready || std::strcmp(s.path, path.c_str()) != 0) continue;
        if (s.state.compare_exchange_strong(expected, Filling, std::memory_order_acq_rel)) {
            s.path[0] = '\0';
            s.state.store(Free, std::memory_order_release);
            return;
        }
    }
}

void installTempCleanupOnSignals() {
    static std::once_flag once;
    std::call_once(once, [] {
        struct sigaction sa;
        std::memset(&sa, 0, sizeof sa);
        sa.sa_handler = onSignal;
        sigemptyset(&sa.sa_mask);
        for (int sig : {SIGINT, SIGTERM, SIGHUP}) sigaddset(&sa.sa_mask, sig);
        for (int sig : {SIGINT, SIGTERM, SIGHUP}) {
            struct sigaction old;
            // A signal ignored by the parent (nohup) stays ignored.
            if (::sigaction(sig, nullptr, &old) == 0 && old.sa_handler == SIG_IGN) continue;
            ::sigaction(sig, &sa, nullptr);
        }
    });
}

std::vector<long> tempFileOwners(const std::string& name) {
    std::vector<long> pids;
    if (name.empty() || name[0] != '.') return pids;
    // Each ".tmp-PID-N" (N digits) the name holds, the last one ending it.
    constexpr std::string_view tag = ".tmp-";
    size_t at = 0;
    bool endsWithOne = false;
    while ((at = name.find(tag, at)) != std::string::npos) {
        size_t p = at + tag.size(), q = p;
        while (q < name.size() && std::isdigit(static_cast<unsigned char>(name[q]))) ++q;
        size_t r = q < name.size() && name[q] == '-' ? q + 1 : q;
        size_t e = r;
        while (e < name.size() && std::isdigit(static_cast<unsigned char>(name[e]))) ++e;
        if (q > p && r > q && e > r && (e == name.size() || name.compare(e, tag.size(), tag) == 0)) {
            pids.push_back(std::strtol(name.c_str() + p, nullptr, 10));
            endsWithOne = e == name.size();
        }
        at = p;
    }
    if (!endsWithOne) pids.clear();
    return pids;
}

size_t sweepAbandonedTemps(const std::string& dir) {
    size_t removed = 0;
    std::error_code ec;
    for (fs::directory_iterator it(dir.empty() ? "." : dir, ec), end; !ec && it != end; it.increment(ec)) {
        const std::vector<long> owners = tempFileOwners(it->path().filename().string());
        if (owners.empty()) continue;
        bool abandoned = true;
        for (long pid : owners)
            // kill(pid, 0) fails with ESRCH only when no such process exists; EPERM means one
            // runs (another user's): keep its file.
            if (pid <= 0 || pid == long(::getpid()) || !(::kill(pid_t(pid), 0) != 0 && errno == ESRCH))
                abandoned = false;
        std::error_code rm;
        if (abandoned && it->is_regular_file(rm) && fs::remove(it->path(), rm)) ++removed;
    }
    return removed;
}

void sweepAbandonedTempsOnce(const std::string& dir) {
    static std::mutex mutex;
    static std::set<std::string> swept;
    std::error_code ec;
    const std::string key = fs::weakly_canonical(dir.empty() ? "." : dir, ec).string();
    {
        std::lock_guard<std::mutex> lock(mutex);
        if (!swept.insert(ec ? dir : key).second) return;
    }
    sweepAbandonedTemps(dir);
}

}  // namespace envy
