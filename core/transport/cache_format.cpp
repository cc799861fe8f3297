#include "core/transport/cache_format.h"

#include <cstring>

#include "core/transport/transport_cache.h"
#include "core/util/hash.h"

namespace envy::cachefmt {

namespace {

template <class T>
void put(uint8_t* base, size_t offset, const T& v) {
    std::memcpy(base + offset, &v, sizeof v);
}

template <class T>
T get(const uint8_t* base, size_t offset) {
    T v;
    std::memcpy(&v, base + offset, sizeof v);
    return v;
}

}  // namespace

void computeLayout(Header& h) {
    h.rowBytes = h.texelCount() * 3 * sizeof(uint16_t);
    h.tableOffset = kHeaderBytes;
    h.pixelsOffset = h.tableOffset + 8 * h.pixelCount();
    h.rowsOffset = h.pixelsOffset + uint64_t(kPixelRecordBytes) * h.pixelCount();
    h.fileBytes = h.rowsOffset + h.rowBytes * h.pixelCount();
}

std::array<uint8_t, kHeaderBytes> encodeHeader(const Header& h) {
    std::array<uint8_t, kHeaderBytes> b{};
    uint8_t* p = b.data();
    std::memcpy(p, kMagic.data(), kMagic.size());
    put(p, 8, h.formatVersion);
    put(p, 12, kHeaderBytes);
    put(p, 16, h.key);
    put(p, 24, h.sceneHash);
    put(p, 32, h.width);
    put(p, 36, h.height);
    put(p, 40, h.lightFaceRes);
    put(p, 44, h.samplesPerPixel);
    put(p, 48, h.encoding);
    put(p, 52, h.valueScale);
    put(p, 56, h.rowBytes);
    put(p, 64, h.tableOffset);
    put(p, 72, h.tableHash);
    put(p, 80, h.pixelsOffset);
    put(p, 88, h.pixelsHash);
    put(p, 96, h.rowsOffset);
    put(p, 104, h.fileBytes);
    put(p, 112, h.precomputeSeconds);
    put(p, 120, h.occlusionRays);
    put(p, 128, h.createdUnixSeconds);
    put(p, 136, kPixelRecordBytes);
    put(p, kHeaderHashOffset, hashBytes(p, kHeaderHashOffset));
    return b;
}

std::string decodeHeader(const uint8_t* p, Header* h, bool* stale) {
    *stale = false;
    if (std::memcmp(p, kMagic.data(), kMagic.size()) != 0)
        return "not an envyLight transport cache (bad magic)";
    if (get<uint64_t>(p, kHeaderHashOffset) != hashBytes(p, kHeaderHashOffset))
        return "header checksum mismatch (the file is corrupt)";
    h->formatVersion = get<uint32_t>(p, 8);
    if (h->formatVersion != TransportCache::kFormatVersion) {
        *stale = true;
        return "written in cache format version " + std::to_string(h->formatVersion) +
               ", this build uses version " + std::to_string(TransportCache::kFormatVersion);
    }
    h->key = get<uint64_t>(p, 16);
    h->sceneHash = get<uint64_t>(p, 24);
    h->width = get<uint32_t>(p, 32);
    h->height = get<uint32_t>(p, 36);
    h->lightFaceRes = get<uint32_t>(p, 40);
    h->samplesPerPixel = get<uint32_t>(p, 44);
    h->encoding = get<uint32_t>(p, 48);
    h->valueScale = get<float>(p, 52);
    h->rowBytes = get<uint64_t>(p, 56);
    h->tableOffset = get<uint64_t>(p, 64);
    h->tableHash = get<uint64_t>(p, 72);
    h->pixelsOffset = get<uint64_t>(p, 80);
    h->pixelsHash = get<uint64_t>(p, 88);
    h->rowsOffset = get<uint64_t>(p, 96);
    h->fileBytes = get<uint64_t>(p, 104);
    h->precomputeSeconds = get<double>(p, 112);
    h->occlusionRays = get<uint64_t>(p, 120);
    h->createdUnixSeconds = get<int64_t>(p, 128);
    // A header that checksums right but describes an impossible layout was written by a
    // broken program; refuse it rather than trust its offsets.
    Header expect = *h;
    if (h->width == 0 || h->height == 0 || h->lightFaceRes == 0 || h->lightFaceRes > 4096 ||
        uint64_t(h->width) * h->height > UINT32_MAX)
        return "header has impossible dimensions";
    computeLayout(expect);
    if (get<uint32_t>(p, 12) != kHeaderBytes || get<uint32_t>(p, 136) != kPixelRecordBytes ||
        h->encoding != kEncodingHalfRgb || !(h->valueScale > 0) || expect.rowBytes != h->rowBytes ||
        expect.tableOffset != h->tableOffset || expect.pixelsOffset != h->pixelsOffset ||
        expect.rowsOffset != h->rowsOffset || expect.fileBytes != h->fileBytes)
        return "header describes an inconsistent layout";
    return std::string();
}

void encodePixel(const PixelSample& s, uint8_t* out) {
    put(out, 0, uint32_t(s.hit ? 1 : 0));
    put(out, 4, s.material);
    put(out, 8, s.coverage);
    put(out, 12, s.position);
    put(out, 24, s.normal);
    put(out, 36, s.viewDir);
}

PixelSample decodePixel(const uint8_t* in) {
    static_assert(sizeof(Vec3) == 12);
    PixelSample s;
    s.hit = get<uint32_t>(in, 0) != 0;
    s.material = get<uint32_t>(in, 4);
    s.coverage = get<float>(in, 8);
    s.position = get<Vec3>(in, 12);
    s.normal = get<Vec3>(in, 24);
    s.viewDir = get<Vec3>(in, 36);
    return s;
}

}  // namespace envy::cachefmt
