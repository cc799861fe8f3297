#include "core/transport/transport_cache.h"

#include <fcntl.h>
#include <pwd.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <tbb/parallel_for.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <future>
#include <thread>

#include "core/envmap/cubemap.h"
#include "core/image/atomic_write.h"
#include "core/transport/cache_format.h"
#include "core/transport/half_codec.h"
#include "core/util/hash.h"
#include "core/util/temp_files.h"

namespace envy {

namespace {

namespace fs = std::filesystem;
using cachefmt::Header;

static_assert(sizeof(Rgb) == 3 * sizeof(float), "rows are read and written as packed float RGB");

constexpr size_t kDefaultRowCacheBytes = size_t(64) << 20;
constexpr size_t kIoBlockBytes = size_t(8) << 20;

std::string sysError(const char* what) { return std::string(what) + " (" + std::strerror(errno) + ")"; }

/// pread until done; false on error or end of file.
bool preadAll(int fd, void* buf, size_t n, uint64_t offset) {
    auto* p = static_cast<uint8_t*>(buf);
    while (n > 0) {
        const ssize_t r = ::pread(fd, p, n, off_t(offset));
        if (r < 0 && errno == EINTR) continue;
        if (r <= 0) return false;
        p += r;
        n -= size_t(r);
        offset += uint64_t(r);
    }
    return true;
}

void pwriteAll(int fd, const void* buf, size_t n, uint64_t offset, const std::string& path) {
    const auto* p = static_cast<const uint8_t*>(buf);
    while (n > 0) {
        const ssize_t r = ::pwrite(fd, p, n, off_t(offset));
        if (r < 0 && errno == EINTR) continue;
        if (r <= 0) throw Error(path, sysError("cannot write the transport cache"));
        p += r;
        n -= size_t(r);
        offset += uint64_t(r);
    }
}

class Fd {
public:
    explicit Fd(int fd) : fd_(fd) {}
    ~Fd() {
        if (fd_ >= 0) ::close(fd_);
    }
    Fd(const Fd&) = delete;
    Fd& operator=(const Fd&) = delete;
    int get() const { return fd_; }
    int release() { return std::exchange(fd_, -1); }

private:
    int fd_;
};

inline uint64_t rowChecksum(const void* row, size_t bytes, uint32_t p) { return hashBytes(row, bytes, p); }

std::string rowMismatch(uint32_t p) {
    return "row " + std::to_string(p) +
           " does not match its checksum (the file is corrupt or changed on disk)";
}

/// Reads and checks everything but the rows. Returns the problem, or "" if none.
std::string inspect(int fd, TransportCacheInfo& info, std::vector<uint64_t>* checksums,
                    std::vector<PixelSample>* pixels) {
    struct stat st {};
    if (::fstat(fd, &st) != 0) return sysError("cannot stat");
    info.fileBytes = uint64_t(st.st_size);
    if (info.fileBytes < cachefmt::kHeaderBytes)
        return "truncated: " + std::to_string(info.fileBytes) + " bytes, shorter than the header";
    std::array<uint8_t, cachefmt::kHeaderBytes> hb{};
    if (!preadAll(fd, hb.data(), hb.size(), 0)) return sysError("cannot read the header");
    Header h;
    const std::string bad = cachefmt::decodeHeader(hb.data(), &h, &info.stale);
    info.formatVersion = h.formatVersion;
    if (!bad.empty()) return bad;
    info.readable = true;
    info.key = h.key;
    info.sceneHash = h.sceneHash;
    info.width = int(h.width);
    info.height = int(h.height);
    info.lightFaceRes = int(h.lightFaceRes);
    info.samplesPerPixel = int(h.samplesPerPixel);
    info.rowBytes = h.rowBytes;
    info.checksumsOffset = h.tableOffset;
    info.pixelsOffset = h.pixelsOffset;
    info.rowsOffset = h.rowsOffset;
    info.valueScale = h.valueScale;
    info.precomputeSeconds = h.precomputeSeconds;
    info.occlusionRays = h.occlusionRays;
    info.createdUnixSeconds = h.createdUnixSeconds;
    if (info.fileBytes < h.fileBytes)
        return "truncated: " + std::to_string(info.fileBytes) + " of " + std::to_string(h.fileBytes) +
               " bytes";
    if (info.fileBytes > h.fileBytes)
        return std::to_string(info.fileBytes - h.fileBytes) + " bytes longer than its header says";

    const size_t count = size_t(h.pixelCount());
    std::vector<uint64_t> table(count);
    if (!preadAll(fd, table.data(), count * 8, h.tableOffset))
        return sysError("cannot read the checksum table");
    if (hashBytes(table.data(), count * 8) != h.tableHash)
        return "checksum table does not match its checksum";
    std::vector<uint8_t> records(count * cachefmt::kPixelRecordBytes);
    if (!preadAll(fd, records.data(), records.size(), h.pixelsOffset))
        return sysError("cannot read the pixel samples");
    if (hashBytes(records.data(), records.size()) != h.pixelsHash)
        return "pixel samples do not match their checksum";
    if (pixels) {
        pixels->resize(count);
        for (size_t p = 0; p < count; ++p)
            (*pixels)[p] = cachefmt::decodePixel(&records[p * cachefmt::kPixelRecordBytes]);
    }
    if (checksums) *checksums = std::move(table);
    return std::string();
}

/// Hashes every row against the table, in parallel; "" or the first bad row.
std::string verifyRows(int fd, const TransportCacheInfo& info, const std::vector<uint64_t>& table) {
    const uint32_t count = uint32_t(table.size());
    const uint32_t chunk = uint32_t(std::max<uint64_t>(1, kIoBlockBytes / info.rowBytes));
    const uint32_t chunks = (count + chunk - 1) / chunk;
    std::atomic<uint32_t> firstBad{UINT32_MAX};
    std::atomic<bool> ioError{false};
    tbb::parallel_for(uint32_t(0), chunks, [&](uint32_t c) {
        const uint32_t first = c * chunk, n = std::min(chunk, count - first);
        std::vector<uint8_t> buf(size_t(n) * info.rowBytes);
        if (!preadAll(fd, buf.data(), buf.size(), info.rowsOffset + first * info.rowBytes)) {
            ioError = true;
            return;
        }
        for (uint32_t q = 0; q < n; ++q)
            if (rowChecksum(&buf[q * info.rowBytes], info.rowBytes, first + q) != table[first + q]) {
                uint32_t cur = firstBad.load();
                while (first + q < cur && !firstBad.compare_exchange_weak(cur, first + q)) {
                }
                break;
            }
    });
    if (ioError) return "cannot read the rows";
    return firstBad == UINT32_MAX ? std::string() : rowMismatch(firstBad);
}

/// Stored value = T·scale: as large as possible for half's precision (tiny diffuse values
/// stay out of its subnormals), bounded so the largest possible entry stays finite.
float valueScaleFor(const Scene& scene) {
    const int n = scene.transport.lightFaceRes;
    const auto& omega = CubeGeometry::of(n).solidAngles;
    const float maxOmega = *std::max_element(omega.begin(), omega.end());
    float maxRho = 0;
    for (const Material& m : scene.materials) {
        const float kd = std::max({m.kd.r, m.kd.g, m.kd.b, 0.0f}),
                    ks = std::max({m.ks.r, m.ks.g, m.ks.b, 0.0f});
        maxRho = std::max(maxRho, kd / kPi + ks * (std::max(m.exponent, 0.0f) + 2.0f) / (2.0f * kPi));
    }
    // A texel holds at most its misses' weight (≤ 1) plus max ρ·Ω_j of transport.
    const float bound = 1.0f + maxRho * maxOmega;
    return std::min(float(6.0 * n * n / (4.0 * kPiD)), 30000.0f / bound);
}

/// An exclusive lock on one cache entry (flock on `transport-KEY.envt.lock` beside it), held
/// while a process checks the entry and builds it. Waiting polls, so that a cancel
/// (\p progress returning false) is still seen; a folder where no lock file can be made
/// (read-only) goes without, as before.
class EntryLock {
public:
    EntryLock(const std::string& lockPath, const ProgressFn& progress, bool* waited) {
        fd_ = ::open(lockPath.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0666);
        if (fd_ < 0) return;
        while (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
            if (errno != EWOULDBLOCK && errno != EINTR) return;  // no locking here: go on
            *waited = true;
            if (progress && !progress(0.0)) {
                ::close(fd_);
                fd_ = -1;
                throw Cancelled();
            }
            std::this_thread::sleep_for(std::chrono::milliseconds(20));
        }
    }
    EntryLock(const EntryLock&) = delete;
    EntryLock& operator=(const EntryLock&) = delete;
    ~EntryLock() {
        if (fd_ >= 0) ::close(fd_);  // releases the lock
    }

private:
    int fd_ = -1;
};

}  // namespace

TransportCacheInfo probeCache(const std::string& path, bool verify) {
    TransportCacheInfo info;
    info.path = path;
    const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) {
        info.problem = sysError("cannot open");
        return info;
    }
    Fd guard(fd);
    std::vector<uint64_t> table;
    info.problem = inspect(fd, info, &table, nullptr);
    if (info.problem.empty() && verify) info.problem = verifyRows(fd, info, table);
    info.valid = info.problem.empty();
    return info;
}

uint64_t TransportCache::keyFor(const Scene& scene) {
    return Hasher().str("envy-transport-cache").pod(kFormatVersion).pod(transportKey(scene)).digest();
}

std::string TransportCache::fileNameFor(uint64_t key) { return "transport-" + hex64(key) + ".envt"; }

std::string TransportCache::defaultCacheDir() {
    auto env = [](const char* name) -> std::string {
        const char* v = std::getenv(name);
        return v && *v ? std::string(v) : std::string();
    };
    if (std::string d = env("ENVY_CACHE_DIR"); !d.empty()) return d;
    if (std::string d = env("XDG_CACHE_HOME"); !d.empty()) return d + "/envylight";
    std::string home = env("HOME");
    if (home.empty())
        if (const passwd* pw = ::getpwuid(::getuid()); pw && pw->pw_dir) home = pw->pw_dir;
    if (home.empty()) return (fs::temp_directory_path() / "envylight-cache").string();
    return home + "/.cache/envylight";
}

TransportCache::~TransportCache() {
    if (fd_ >= 0) ::close(fd_);
}

std::shared_ptr<TransportCache> TransportCache::open(const std::string& path, uint64_t expectedKey,
                                                     bool verify) {
    const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) throw Error(path, sysError("cannot open the transport cache"));
    std::shared_ptr<TransportCache> c(new TransportCache());
    c->fd_ = fd;
    c->info_.path = path;
    std::string problem = inspect(fd, c->info_, &c->checksums_, &c->pixels_);
    if (problem.empty() && expectedKey != 0 && c->info_.key != expectedKey) {
        c->info_.stale = true;
        problem = "holds the transport of another scene or settings (key " + hex64(c->info_.key) +
                  ", expected " + hex64(expectedKey) + ")";
    }
    if (problem.empty() && verify) problem = verifyRows(fd, c->info_, c->checksums_);
    if (!problem.empty()) throw Error(path, problem);
    c->info_.valid = true;
    c->setRowCacheBytes(kDefaultRowCacheBytes);
    return c;
}

std::shared_ptr<TransportCache> TransportCache::build(const Scene& scene, const std::string& path,
                                                      ProgressFn progress, PrecomputeStats* statsOut,
                                                      const PrecomputeOptions& options) {
    validateTransportSettings(scene);
    Header h;
    h.formatVersion = kFormatVersion;
    h.key = keyFor(scene);
    h.sceneHash = scene.contentHash();
    h.width = uint32_t(scene.camera.width);
    h.height = uint32_t(scene.camera.height);
    h.lightFaceRes = uint32_t(scene.transport.lightFaceRes);
    h.samplesPerPixel = uint32_t(scene.transport.samplesPerPixel);
    h.encoding = cachefmt::kEncodingHalfRgb;
    h.valueScale = valueScaleFor(scene);
    cachefmt::computeLayout(h);
    const size_t count = size_t(h.pixelCount());
    const size_t texels = size_t(h.texelCount());
    const RayTracer tracer(scene);

    writeFileAtomically(path, [&](const std::string& temp) {
        Fd fd(::open(temp.c_str(), O_RDWR | O_TRUNC | O_CLOEXEC));
        if (fd.get() < 0) throw Error(path, sysError("cannot write the transport cache"));
        // Reserve the whole file first: a full disk fails now, not after the precompute.
        if (const int err = ::posix_fallocate(fd.get(), 0, off_t(h.fileBytes)); err != 0) {
            if (err == ENOSPC)
                throw Error(path, "not enough disk space for the transport cache (" +
                                      std::to_string((h.fileBytes + (1u << 20) - 1) >> 20) + " MiB needed)");
            if (::ftruncate(fd.get(), off_t(h.fileBytes)) != 0)
                throw Error(path, sysError("cannot size the transport cache"));
        }
        std::vector<uint64_t> table(count);
        std::vector<PixelSample> pixels(count);
        const float scale = h.valueScale;
        // Rows are encoded, checksummed and written by the worker that computed them, so
        // memory stays at a block per thread however large the matrix is.
        // Pixels come in visiting order (precompute.h): runs of consecutive pixels go in one write.
        auto sink = [&](std::span<const uint32_t> done, std::span<const Rgb> rows) {
            thread_local std::vector<uint16_t> buf;
            const size_t n = done.size();
            buf.resize(n * texels * 3);
            halfcodec::encode(&rows[0].r, scale, buf.data(), buf.size());
            if (halfcodec::anyNonFinite(buf.data(), buf.size()))
                throw Error(path, "non-finite transport computed near pixel " + std::to_string(done[0]));
            for (size_t q = 0; q < n; ++q) table[done[q]] = rowChecksum(&buf[q * texels * 3], h.rowBytes, done[q]);
            for (size_t q = 0; q < n;) {
                size_t run = 1;
                while (q + run < n && done[q + run] == done[q] + run) ++run;
                pwriteAll(fd.get(), &buf[q * texels * 3], run * h.rowBytes, h.rowsOffset + uint64_t(done[q]) * h.rowBytes, path);
                q += run;
            }
        };
        const PrecomputeStats stats = precomputeTransport(scene, tracer, pixels, sink, std::move(progress), options);
        if (statsOut) *statsOut = stats;

        std::vector<uint8_t> records(count * cachefmt::kPixelRecordBytes);
        for (size_t p = 0; p < count; ++p)
            cachefmt::encodePixel(pixels[p], &records[p * cachefmt::kPixelRecordBytes]);
        h.tableHash = hashBytes(table.data(), count * 8);
        h.pixelsHash = hashBytes(records.data(), records.size());
        h.precomputeSeconds = stats.seconds;
        h.occlusionRays = stats.occlusionRays;
        h.createdUnixSeconds = int64_t(std::time(nullptr));
        pwriteAll(fd.get(), table.data(), count * 8, h.tableOffset, path);
        pwriteAll(fd.get(), records.data(), records.size(), h.pixelsOffset, path);
        const auto header = cachefmt::encodeHeader(h);  // last: a file without it is invalid
        pwriteAll(fd.get(), header.data(), header.size(), 0, path);
        if (::fsync(fd.get()) != 0) throw Error(path, sysError("cannot flush the transport cache"));
        if (::close(fd.release()) != 0) throw Error(path, sysError("cannot close the transport cache"));
    });
    // Make the rename itself durable.
    const std::string dir = fs::path(path).parent_path().string();
    if (const int dfd = ::open(dir.empty() ? "." : dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
        dfd >= 0) {
        ::fsync(dfd);
        ::close(dfd);
    }
    return open(path, h.key, /*verify=*/false);  // rows are checked whenever read
}

std::shared_ptr<TransportCache> TransportCache::openOrBuild(const Scene& scene, const std::string& cacheDir,
                                                            ProgressFn progress, bool* built,
                                                            std::string* warning, const PrecomputeOptions& options) {
    validateTransportSettings(scene);
    if (built) *built = false;
    if (warning) warning->clear();
    const std::string dir = cacheDir.empty() ? defaultCacheDir() : cacheDir;
    std::error_code ec;
    fs::create_directories(dir, ec);
    if (ec) throw Error(dir, "cannot create the transport cache directory (" + ec.message() + ")");
    const uint64_t key = keyFor(scene);
    const std::string name = fileNameFor(key);
    const std::string path = (fs::path(dir) / name).string();
    // Temporaries of killed builds, of every key (a dead build of another scene's transport
    // would otherwise hold its gigabytes forever).
    sweepAbandonedTemps(dir);

    // Two precomputes of one scene: the second waits for the first (the entry's lock) and
    // then finds its file, instead of computing the same transport again.
    bool waited = false;
    const EntryLock lock(path + ".lock", progress, &waited);
    std::string why;
    if (fs::exists(path, ec)) {
        try {
            return open(path, key, /*verify=*/true);
        } catch (const Cancelled&) {
            throw;
        } catch (const Error& e) {
            why = "transport cache " + path + " is unusable (" + e.what_only() + "); recomputing it";
        }
        fs::remove(path, ec);  // free its space before writing the new one
    }
    auto cache = build(scene, path, std::move(progress), nullptr, options);
    if (built) *built = true;
    if (warning) *warning = why;
    return cache;
}

void TransportCache::setRowCacheBytes(size_t bytes) {
    std::lock_guard<std::mutex> lock(lruMutex_);
    lruCapacityRows_ = std::max<size_t>(1, bytes / std::max<size_t>(1, texelCount() * sizeof(Rgb)));
    while (lru_.size() > lruCapacityRows_) {
        lruIndex_.erase(lru_.back().first);
        lru_.pop_back();
    }
}

void TransportCache::readStored(uint32_t first, uint32_t count, std::vector<uint16_t>& buf) const {
    buf.resize(size_t(count) * info_.rowBytes / sizeof(uint16_t));
    if (!preadAll(fd_, buf.data(), size_t(count) * info_.rowBytes,
                  info_.rowsOffset + uint64_t(first) * info_.rowBytes))
        throw Error(info_.path, sysError("cannot read the transport cache"));
}

void TransportCache::decodeVerified(uint32_t first, uint32_t count, const uint16_t* stored, Rgb* out) const {
    const size_t values = texelCount() * 3;
    const float inv = 1.0f / info_.valueScale;
    for (uint32_t q = 0; q < count; ++q) {
        const uint16_t* row = stored + size_t(q) * values;
        if (rowChecksum(row, info_.rowBytes, first + q) != checksums_[first + q])
            throw Error(info_.path, rowMismatch(first + q) + "; delete it to recompute");
        halfcodec::decode(row, inv, &out[size_t(q) * texelCount()].r, values);
    }
}

void TransportCache::readRow(uint32_t p, std::span<Rgb> out) const {
    if (p >= pixelCount())
        throw Error(info_.path, "pixel " + std::to_string(p) + " is outside the transport");
    if (out.size() < texelCount()) throw Error(info_.path, "readRow: output span is shorter than a row");
    {
        std::lock_guard<std::mutex> lock(lruMutex_);
        if (auto it = lruIndex_.find(p); it != lruIndex_.end()) {
            lru_.splice(lru_.begin(), lru_, it->second);
            std::copy(it->second->second.begin(), it->second->second.end(), out.begin());
            return;
        }
    }
    std::vector<uint16_t> stored;
    readStored(p, 1, stored);
    std::vector<Rgb> row(texelCount());
    decodeVerified(p, 1, stored.data(), row.data());
    std::copy(row.begin(), row.end(), out.begin());
    std::lock_guard<std::mutex> lock(lruMutex_);
    if (lruIndex_.count(p)) return;  // another thread read it meanwhile
    lru_.emplace_front(p, std::move(row));
    lruIndex_[p] = lru_.begin();
    if (lru_.size() > lruCapacityRows_) {
        lruIndex_.erase(lru_.back().first);
        lru_.pop_back();
    }
}

void TransportCache::forEachBlock(const std::function<void(uint32_t, uint32_t, std::span<const Rgb>)>& visit,
                                  ProgressFn progress) const {
    const uint32_t count = uint32_t(pixelCount());
    const uint32_t block = uint32_t(std::clamp<uint64_t>(kIoBlockBytes / info_.rowBytes, 1, count));
    const uint32_t blocks = (count + block - 1) / block;
    const size_t texels = texelCount();
    std::vector<uint16_t> stored[2];
    std::vector<Rgb> rows(size_t(block) * texels);
    auto rowsIn = [&](uint32_t b) { return std::min(block, count - b * block); };
    // Double buffering: the next block is read while this one is decoded and visited.
    std::future<void> pending = std::async(std::launch::async, [&] { readStored(0, rowsIn(0), stored[0]); });
    for (uint32_t b = 0; b < blocks; ++b) {
        pending.get();
        if (b + 1 < blocks)
            pending = std::async(std::launch::async,
                                 [&, b] { readStored((b + 1) * block, rowsIn(b + 1), stored[(b + 1) % 2]); });
        const uint32_t first = b * block, n = rowsIn(b);
        const uint16_t* src = stored[b % 2].data();
        tbb::parallel_for(uint32_t(0), n, [&](uint32_t q) {
            decodeVerified(first + q, 1, src + size_t(q) * texels * 3, rows.data() + size_t(q) * texels);
        });
        visit(first, n, std::span<const Rgb>(rows.data(), size_t(n) * texels));
        if (progress && !progress(double(first + n) / double(count))) {
            if (pending.valid()) pending.wait();
            throw Cancelled();
        }
    }
}

}  // namespace envy
