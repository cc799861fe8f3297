#pragma once
/// \file The on-disk layout of a transport cache file (docs/transport-cache.md), apart
/// from the reading and writing in transport_cache.cpp. Little-endian throughout.
///
///     offset            size            content
///     0                 256             header (below), its own checksum last
///     256               8·P             checksum of each row (hashBytes(row, rowBytes, p))
///     256 + 8P          48·P            pixel samples (PixelRecord)
///     256 + 56P         rowBytes·P      rows: 6N² texels × RGB half, value·valueScale
///
/// P = width·height pixels. Every byte of the file is covered by a checksum: the header by
/// its last field, the table and the pixel records by header fields, each row by its
/// table entry; the file size is in the header too, so truncation is detected.
#include <array>
#include <bit>
#include <cstdint>
#include <string>

#include "core/transport/transport_source.h"

namespace envy::cachefmt {

static_assert(std::endian::native == std::endian::little, "the cache format is little-endian");

constexpr std::array<char, 8> kMagic = {'E', 'N', 'V', 'Y', 'T', 'R', 'N', 'S'};
constexpr uint32_t kHeaderBytes = 256;
constexpr uint32_t kPixelRecordBytes = 48;
constexpr uint32_t kEncodingHalfRgb = 1;  ///< rows are IEEE half RGB, times valueScale

/// Header fields, at the offsets given in the comments.
struct Header {
    uint32_t formatVersion = 0;      // 8   (magic at 0, header size at 12)
    uint64_t key = 0;                // 16  TransportCache::keyFor(scene)
    uint64_t sceneHash = 0;          // 24  Scene::contentHash()
    uint32_t width = 0;              // 32
    uint32_t height = 0;             // 36
    uint32_t lightFaceRes = 0;       // 40
    uint32_t samplesPerPixel = 0;    // 44
    uint32_t encoding = 0;           // 48
    float valueScale = 0;            // 52  stored value = T·valueScale
    uint64_t rowBytes = 0;           // 56
    uint64_t tableOffset = 0;        // 64
    uint64_t tableHash = 0;          // 72
    uint64_t pixelsOffset = 0;       // 80
    uint64_t pixelsHash = 0;         // 88
    uint64_t rowsOffset = 0;         // 96
    uint64_t fileBytes = 0;          // 104
    double precomputeSeconds = 0;    // 112
    uint64_t occlusionRays = 0;      // 120
    int64_t createdUnixSeconds = 0;  // 128
    // 136: pixel record size (u32); 140..247 zero; 248: hashBytes(header[0, 248))

    uint64_t pixelCount() const { return uint64_t(width) * height; }
    uint64_t texelCount() const { return 6ull * lightFaceRes * lightFaceRes; }
};

constexpr uint32_t kHeaderHashOffset = 248;

/// Fills in the layout fields (rowBytes and offsets) from the dimensions.
void computeLayout(Header& h);

std::array<uint8_t, kHeaderBytes> encodeHeader(const Header& h);

/// Parses a header; returns an empty string, or what is wrong with it (magic, checksum,
/// version, inconsistent layout). \p stale is set when the header is intact but written
/// by another format version.
std::string decodeHeader(const uint8_t* bytes, Header* h, bool* stale);

void encodePixel(const PixelSample& s, uint8_t* out);
PixelSample decodePixel(const uint8_t* in);

}  // namespace envy::cachefmt
