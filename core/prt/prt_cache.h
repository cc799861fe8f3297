#pragma once
/// \file The persistent cache of a scene's compressed transport.
///
/// One file per (TransportSource::key(), CompressionSettings), named
/// `prt-<source key>-<settings hash>.envyprt` in the cache directory, reused across runs and
/// processes. The file is memory-mapped when opened: the relight kernels read the terms
/// straight from the page cache, nothing is copied.
///
/// Layout (little-endian; docs/prt.md has the field table):
///
///     [0, 4096)        header: magic "ENVYPRT\0", format version, byte-order mark, source
///                      key, settings (and their hash), sizes, the four section offsets,
///                      file size, payload checksum, header checksum
///     4096-aligned     offsets  u64 × (lists + 1)
///     4096-aligned     scales   f32 × lists
///     4096-aligned     scaling  f32 × pixels × 18
///     4096-aligned     terms    u64 (shared index) or u32 (per channel) × termCount
///
/// The payload checksum covers every byte after the header (padding included), hashed in
/// 1 MiB chunks in parallel; it is verified on every open, so a flipped byte anywhere is
/// found. Writes go to a temporary file that is renamed into place (atomic: readers see the
/// old file or the new one, never half of one).
#include <cstdint>
#include <string>

#include "core/prt/compressed_transport.h"
#include "core/transport/transport_source.h"
#include "core/util/progress.h"

namespace envy {

/// Version of the cache file format; files of another version are rebuilt.
constexpr uint32_t kPrtCacheVersion = 1;

/// File name of the cache of (\p sourceKey, \p settings) inside \p cacheDir.
std::string prtCachePath(const std::string& cacheDir, uint64_t sourceKey,
                         const CompressionSettings& settings);

/// Writes \p transport to \p path atomically. Throws envy::Error(path, …) if it cannot.
void writePrtCache(const std::string& path, const CompressedTransport& transport);

/// Maps and verifies \p path. Throws envy::Error(path, reason) when it is missing, not a
/// cache file, of another version, truncated, corrupt (checksum), or made for another source
/// key or other settings.
CompressedTransport readPrtCache(const std::string& path, uint64_t expectedKey,
                                 const CompressionSettings& expected);

/// The compressed transport of \p source with \p settings: read from \p cacheDir when a valid
/// file is there, else compressed (calling \p progress) and written there. A file that is
/// stale or corrupt is never used: it is rebuilt and \p warning says why ("<path>: <reason>;
/// rebuilt"); a cache that cannot be written is reported in \p warning too, and the transport
/// is returned all the same. \p built (optional) tells whether compression ran.
/// \p cacheDir is created if needed. Throws envy::Cancelled if \p progress cancels.
CompressedTransport openOrBuild(const TransportSource& source, const CompressionSettings& settings,
                                const std::string& cacheDir, ProgressFn progress = {}, bool* built = nullptr,
                                std::string* warning = nullptr);

}  // namespace envy
