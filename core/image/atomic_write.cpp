#include "core/image/atomic_write.h"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>

#include "core/util/error.h"
#include "core/util/temp_files.h"

namespace envy {

namespace {

std::string directoryOf(const std::string& path) {
    const size_t slash = path.find_last_of('/');
    if (slash == std::string::npos) return std::string();
    return path.substr(0, slash + 1);
}

std::string baseName(const std::string& path) {
    const size_t slash = path.find_last_of('/');
    return slash == std::string::npos ? path : path.substr(slash + 1);
}

/// Creates an empty, uniquely named file next to \p path and returns its name. O_EXCL makes the
/// name ours even when several threads or processes write the same target at once; mode 0666
/// lets the umask decide permissions, as for any other newly created file (mkstemp's 0600 would
/// make outputs unreadable to other users).
std::string createTempBeside(const std::string& path) {
    static std::atomic<unsigned> counter{0};
    // What killed writers left here goes first (once per folder and process).
    sweepAbandonedTempsOnce(directoryOf(path));
    const std::string prefix =
        directoryOf(path) + "." + baseName(path) + ".tmp-" + std::to_string(::getpid()) + "-";
    for (int attempt = 0; attempt < 100; ++attempt) {
        const std::string name = prefix + std::to_string(counter.fetch_add(1));
        const int fd = ::open(name.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
        if (fd >= 0) {
            ::close(fd);
            registerTempFile(name);  // removed by a SIGINT/SIGTERM/SIGHUP (core/util/temp_files.h)
            return name;
        }
        if (errno != EEXIST) throw Error(path, std::string("cannot write (") + std::strerror(errno) + ")");
    }
    throw Error(path, "cannot write (no free temporary file name)");
}

}  // namespace

void writeFileAtomically(const std::string& path, const std::function<void(const std::string&)>& write) {
    if (path.empty()) throw Error("cannot write a file with an empty name");
    const std::string temp = createTempBeside(path);
    try {
        write(temp);
    } catch (...) {
        std::remove(temp.c_str());
        unregisterTempFile(temp);
        throw;
    }
    if (std::rename(temp.c_str(), path.c_str()) != 0) {
        const int err = errno;
        std::remove(temp.c_str());
        unregisterTempFile(temp);
        throw Error(path, std::string("cannot write (rename failed: ") + std::strerror(err) + ")");
    }
    unregisterTempFile(temp);
}

}  // namespace envy
