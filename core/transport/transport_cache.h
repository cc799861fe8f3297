#pragma once
/// \file The disk-backed transport matrix: one file per scene and settings in a cache
/// directory, computed once and reused by every node and every run that needs it
/// (DESIGN.md "Data flow"; §4 of the paper: "storing the uncompressed transport on disk
/// during precomputation", read back for the stroked pixels of a selection).
///
/// Rows are RGB half floats; the file is written while the precompute runs (the matrix
/// is ~10 GB at the paper's 256² × 6·64²), atomically (temporary file + rename), and
/// checksummed everywhere. Layout, versioning and invalidation: docs/transport-cache.md.
#include <cstdint>
#include <list>
#include <memory>
#include <mutex>
#include <string>
#include <unordered_map>
#include <vector>

#include "core/scene/scene.h"
#include "core/transport/precompute.h"
#include "core/transport/transport_source.h"

namespace envy {

/// What a cache file's header says, and whether the file is usable (`envylight info`).
struct TransportCacheInfo {
    std::string path;
    bool readable = false;  ///< the header is intact; the fields below are meaningful
    bool valid = false;     ///< readable, this format version, sizes right, checksums verified
    bool stale = false;     ///< intact but written by another format version
    std::string problem;    ///< why it is not valid; empty when valid
    uint32_t formatVersion = 0;
    uint64_t key = 0;        ///< TransportCache::keyFor() of the scene it was built for
    uint64_t sceneHash = 0;  ///< Scene::contentHash() of that scene
    int width = 0, height = 0, lightFaceRes = 0, samplesPerPixel = 0;
    uint64_t fileBytes = 0;                                          ///< size of the file on disk
    uint64_t rowBytes = 0;                                           ///< bytes per stored row
    uint64_t checksumsOffset = 0, pixelsOffset = 0, rowsOffset = 0;  ///< where each part starts
    float valueScale = 0;                                            ///< stored value = T·valueScale
    double precomputeSeconds = 0;
    uint64_t occlusionRays = 0;
    int64_t createdUnixSeconds = 0;
};

/// Reads and checks \p path's header, file size, checksum table and pixel samples (cheap);
/// with \p verifyRows every row's checksum too (reads the whole file). Never throws for a
/// bad or missing file: problem says what is wrong.
TransportCacheInfo probeCache(const std::string& path, bool verifyRows = false);

class TransportCache final : public TransportSource {
public:
    /// Bumped whenever the file layout or encoding changes; part of the key and the header.
    static constexpr uint32_t kFormatVersion = 1;

    /// The cache for \p scene in \p cacheDir ("" = defaultCacheDir(), created if missing):
    /// the existing file if it is valid (every checksum is verified on open), otherwise a new
    /// one computed by precomputeTransport() — then \p warning says why an existing file was
    /// not used (corrupt, truncated, stale). \p built tells whether it was computed.
    /// Throws envy::Cancelled if \p progress cancels (no file is left behind), envy::Error
    /// if the directory or file cannot be written.
    /// \p options reach the precompute (its visiting order and observer).
    static std::shared_ptr<TransportCache> openOrBuild(const Scene& scene, const std::string& cacheDir,
                                                       ProgressFn progress = {}, bool* built = nullptr,
                                                       std::string* warning = nullptr,
                                                       const PrecomputeOptions& options = {});

    /// Opens an existing cache file. Throws envy::Error(path, why) if it is missing,
    /// unreadable, corrupt, truncated, stale or (when \p expectedKey ≠ 0) for another key.
    /// \p verifyRows checks every row's checksum now; rows are checked again whenever read.
    static std::shared_ptr<TransportCache> open(const std::string& path, uint64_t expectedKey = 0,
                                                bool verifyRows = true);

    /// Computes \p scene's transport into \p path (atomically; the parent must exist).
    /// \p options choose the visiting order; the file is the same whatever they are.
    static std::shared_ptr<TransportCache> build(const Scene& scene, const std::string& path,
                                                 ProgressFn progress = {}, PrecomputeStats* stats = nullptr,
                                                 const PrecomputeOptions& options = {});

    /// The key of \p scene's cache: transportKey(scene) with the format version.
    static uint64_t keyFor(const Scene& scene);
    /// "transport-<16 hex digits of key>.envt".
    static std::string fileNameFor(uint64_t key);
    /// $ENVY_CACHE_DIR, else $XDG_CACHE_HOME/envylight, else ~/.cache/envylight.
    static std::string defaultCacheDir();

    ~TransportCache() override;
    TransportCache(const TransportCache&) = delete;
    TransportCache& operator=(const TransportCache&) = delete;

    int width() const override { return int(info_.width); }
    int height() const override { return int(info_.height); }
    int lightFaceRes() const override { return info_.lightFaceRes; }
    /// Row of pixel \p p as stored (half precision); recently read rows come from memory.
    /// Throws envy::Error if the row on disk no longer matches its checksum.
    void readRow(uint32_t p, std::span<Rgb> out) const override;
    /// Streams the file in blocks of a few MB (reading the next while \p visit runs).
    void forEachBlock(const std::function<void(uint32_t, uint32_t, std::span<const Rgb>)>& visit,
                      ProgressFn progress = {}) const override;
    const PixelSample& pixel(uint32_t p) const override { return pixels_[p]; }
    uint64_t key() const override { return info_.key; }

    const std::string& path() const { return info_.path; }
    const TransportCacheInfo& info() const { return info_; }
    /// Memory for recently read rows (default 64 MiB; at least one row is kept).
    void setRowCacheBytes(size_t bytes);

private:
    TransportCache() = default;
    void readStored(uint32_t first, uint32_t count, std::vector<uint16_t>& buf) const;
    void decodeVerified(uint32_t first, uint32_t count, const uint16_t* stored, Rgb* out) const;
    void verifyAllRows() const;

    int fd_ = -1;
    TransportCacheInfo info_;
    std::vector<uint64_t> checksums_;
    std::vector<PixelSample> pixels_;

    // LRU of decoded rows, most recent first.
    mutable std::mutex lruMutex_;
    mutable std::list<std::pair<uint32_t, std::vector<Rgb>>> lru_;
    mutable std::unordered_map<uint32_t, std::list<std::pair<uint32_t, std::vector<Rgb>>>::iterator>
        lruIndex_;
    size_t lruCapacityRows_ = 1;
};

}  // namespace envy
