#include "core/prt/prt_cache.h"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <tbb/parallel_for.h>
#include <unistd.h>

#include <cerrno>
#include <cstddef>
#include <cstring>
#include <filesystem>
#include <vector>

#include "core/image/atomic_write.h"
#include "core/util/error.h"
#include "core/util/hash.h"

namespace envy {

namespace {

constexpr char kMagic[8] = {'E', 'N', 'V', 'Y', 'P', 'R', 'T', '\0'};
constexpr uint64_t kByteOrderMark = 0x0102030405060708ull;
constexpr size_t kAlign = 4096;
constexpr size_t kChunk = size_t(1) << 20;

enum Section { kOffsets = 0, kScales, kScaling, kTerms, kSectionCount };

// The first 256 bytes of the file; the rest of the first 4096 bytes is zero.
struct Header {
    char magic[8];
    uint32_t version;
    uint32_t headerBytes;
    uint64_t byteOrderMark;
    uint64_t sourceKey;
    uint64_t settingsHash;
    int32_t width, height, lightFaceRes, terms;
    uint8_t selection, rgb, termBytes, budget;
    uint32_t reserved1;
    uint64_t listCount;
    uint64_t termCount;
    uint64_t sectionOffset[kSectionCount];
    uint64_t sectionBytes[kSectionCount];
    uint64_t fileBytes;
    uint64_t payloadChecksum;
    uint64_t headerChecksum;
    uint8_t zero[88];
};
static_assert(sizeof(Header) == 256, "the header layout is part of the file format");

uint64_t alignUp(uint64_t v) { return (v + kAlign - 1) / kAlign * kAlign; }

// Chunks hashed in parallel, then the chunk digests hashed in order.
uint64_t payloadChecksum(const std::byte* data, size_t bytes) {
    const size_t chunks = (bytes + kChunk - 1) / kChunk;
    std::vector<uint64_t> digests(chunks);
    tbb::parallel_for(tbb::blocked_range<size_t>(0, chunks), [&](const auto& r) {
        for (size_t c = r.begin(); c < r.end(); ++c)
            digests[c] = hashBytes(data + c * kChunk, std::min(kChunk, bytes - c * kChunk), c);
    });
    return hashBytes(digests.data(), digests.size() * sizeof(uint64_t), bytes);
}

// Covers the whole first 4096 bytes (the header and its zero padding), the checksum field
// itself read as zero.
uint64_t headerChecksum(const std::byte* block) {
    std::vector<std::byte> copy(block, block + kAlign);
    std::memset(copy.data() + offsetof(Header, headerChecksum), 0, sizeof(uint64_t));
    return hashBytes(copy.data(), copy.size());
}

struct Mapping {
    void* addr = MAP_FAILED;
    size_t bytes = 0;
    ~Mapping() {
        if (addr != MAP_FAILED) ::munmap(addr, bytes);
    }
};

struct Fd {
    int fd = -1;
    ~Fd() {
        if (fd >= 0) ::close(fd);
    }
};

std::string sysError(const char* what) { return std::string(what) + " (" + std::strerror(errno) + ")"; }

void writeAll(int fd, const void* data, size_t bytes, const std::string& path) {
    const auto* p = static_cast<const char*>(data);
    while (bytes > 0) {
        const ssize_t n = ::write(fd, p, std::min(bytes, size_t(1) << 30));
        if (n < 0) {
            if (errno == EINTR) continue;
            throw Error(path, sysError("cannot write cache file"));
        }
        p += n;
        bytes -= size_t(n);
    }
}

}  // namespace

std::string prtCachePath(const std::string& cacheDir, uint64_t sourceKey,
                         const CompressionSettings& settings) {
    return (std::filesystem::path(cacheDir) /
            ("prt-" + hex64(sourceKey) + "-" + hex64(settings.hash()) + ".envyprt"))
        .string();
}

void writePrtCache(const std::string& path, const CompressedTransport& t) {
    const auto& v = t.view();
    const std::span<const std::byte> sections[kSectionCount] = {
        std::as_bytes(v.offsets), std::as_bytes(v.scales), std::as_bytes(v.scaling), v.terms};
    Header h{};
    std::memcpy(h.magic, kMagic, sizeof kMagic);
    h.version = kPrtCacheVersion;
    h.headerBytes = sizeof(Header);
    h.byteOrderMark = kByteOrderMark;
    h.sourceKey = v.sourceKey;
    h.settingsHash = v.settings.hash();
    h.width = v.width;
    h.height = v.height;
    h.lightFaceRes = v.lightFaceRes;
    h.terms = v.settings.terms;
    h.selection = uint8_t(v.settings.selection);
    h.rgb = uint8_t(v.settings.rgb);
    h.termBytes = uint8_t(t.termBytes());
    h.budget = uint8_t(v.settings.budget);
    h.listCount = t.listCount();
    h.termCount = t.termCount();
    uint64_t at = kAlign;
    for (int s = 0; s < kSectionCount; ++s) {
        h.sectionOffset[s] = at;
        h.sectionBytes[s] = sections[s].size();
        at = alignUp(at + sections[s].size());
    }
    h.fileBytes = at;

    writeFileAtomically(path, [&](const std::string& temp) {
        Fd f;
        f.fd = ::open(temp.c_str(), O_RDWR | O_TRUNC | O_CLOEXEC);
        if (f.fd < 0) throw Error(path, sysError("cannot open temporary cache file"));
        const std::vector<char> zeros(kAlign, 0);
        writeAll(f.fd, zeros.data(), kAlign, path);  // the header goes in last, checksums known
        uint64_t pos = kAlign;
        for (int s = 0; s < kSectionCount; ++s) {
            writeAll(f.fd, sections[s].data(), sections[s].size(), path);
            pos += sections[s].size();
            writeAll(f.fd, zeros.data(), alignUp(pos) - pos, path);
            pos = alignUp(pos);
        }
        // Checksum what is in the file, padding included, read back through a mapping.
        Mapping m;
        m.bytes = h.fileBytes;
        m.addr = ::mmap(nullptr, m.bytes, PROT_READ, MAP_SHARED, f.fd, 0);
        if (m.addr == MAP_FAILED) throw Error(path, sysError("cannot map temporary cache file"));
        h.payloadChecksum =
            payloadChecksum(static_cast<const std::byte*>(m.addr) + kAlign, h.fileBytes - kAlign);
        std::vector<std::byte> block(kAlign, std::byte(0));
        std::memcpy(block.data(), &h, sizeof h);
        h.headerChecksum = headerChecksum(block.data());
        if (::pwrite(f.fd, &h, sizeof h, 0) != ssize_t(sizeof h))
            throw Error(path, sysError("cannot write cache header"));
        if (::fsync(f.fd) != 0) throw Error(path, sysError("cannot flush cache file"));
    });
}

CompressedTransport readPrtCache(const std::string& path, uint64_t expectedKey,
                                 const CompressionSettings& expected) {
    Fd f;
    f.fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (f.fd < 0) throw Error(path, sysError("cannot open cache file"));
    struct stat st {};
    if (::fstat(f.fd, &st) != 0) throw Error(path, sysError("cannot stat cache file"));
    const uint64_t size = uint64_t(st.st_size);
    if (size < kAlign) throw Error(path, "truncated cache file (" + std::to_string(size) + " bytes)");
    auto m = std::make_shared<Mapping>();
    m->bytes = size;
    m->addr = ::mmap(nullptr, size, PROT_READ, MAP_PRIVATE | MAP_POPULATE, f.fd, 0);
    if (m->addr == MAP_FAILED) throw Error(path, sysError("cannot map cache file"));
    const auto* base = static_cast<const std::byte*>(m->addr);
    Header h;
    std::memcpy(&h, base, sizeof h);

    if (std::memcmp(h.magic, kMagic, sizeof kMagic) != 0)
        throw Error(path, "not an envyLight PRT cache file");
    if (h.version != kPrtCacheVersion)
        throw Error(path, "cache format version " + std::to_string(h.version) +
                              ", this program reads version " + std::to_string(kPrtCacheVersion));
    if (h.byteOrderMark != kByteOrderMark) throw Error(path, "cache file written with another byte order");
    if (h.headerChecksum != headerChecksum(base))
        throw Error(path, "corrupt cache file (header checksum mismatch)");
    if (h.fileBytes != size)
        throw Error(path, "truncated cache file (" + std::to_string(size) + " bytes, header says " +
                              std::to_string(h.fileBytes) + ")");
    if (h.sourceKey != expectedKey)
        throw Error(path, "stale cache: made for transport key " + hex64(h.sourceKey) + ", expected " +
                              hex64(expectedKey));
    CompressionSettings s;
    s.terms = h.terms;
    s.selection = TermSelection(h.selection);
    s.rgb = RgbMode(h.rgb);
    s.budget = TermBudget(h.budget);
    if (h.settingsHash != expected.hash() || !(s == expected))
        throw Error(path, "stale cache: made with settings {" + s.describe() + "}, expected {" +
                              expected.describe() + "}");

    // Sizes must agree with each other before any span is made of them.
    const uint64_t pixels = uint64_t(h.width) * uint64_t(h.height);
    const uint64_t lists = pixels * (s.rgb == RgbMode::PerChannel ? 3 : 1);
    const uint64_t termBytes = s.rgb == RgbMode::PerChannel ? 4 : 8;
    const uint64_t want[kSectionCount] = {(lists + 1) * 8, lists * 4, pixels * 18 * 4,
                                          h.termCount * termBytes};
    bool ok =
        h.width > 0 && h.height > 0 && h.lightFaceRes > 0 && h.listCount == lists && h.termBytes == termBytes;
    for (int k = 0; ok && k < kSectionCount; ++k)
        ok = h.sectionBytes[k] == want[k] && h.sectionOffset[k] % kAlign == 0 &&
             h.sectionOffset[k] >= kAlign && h.sectionOffset[k] + h.sectionBytes[k] <= size;
    if (!ok) throw Error(path, "corrupt cache file (inconsistent sizes in the header)");
    if (payloadChecksum(base + kAlign, size - kAlign) != h.payloadChecksum)
        throw Error(path, "corrupt cache file (payload checksum mismatch)");

    CompressedTransport::View v;
    v.width = h.width;
    v.height = h.height;
    v.lightFaceRes = h.lightFaceRes;
    v.sourceKey = h.sourceKey;
    v.settings = s;
    v.offsets = {reinterpret_cast<const uint64_t*>(base + h.sectionOffset[kOffsets]), size_t(lists + 1)};
    v.scales = {reinterpret_cast<const float*>(base + h.sectionOffset[kScales]), size_t(lists)};
    v.scaling = {reinterpret_cast<const float*>(base + h.sectionOffset[kScaling]), size_t(pixels * 18)};
    v.terms = {base + h.sectionOffset[kTerms], size_t(h.sectionBytes[kTerms])};
    if (v.offsets.front() != 0 || v.offsets.back() != h.termCount)
        throw Error(path, "corrupt cache file (term offsets do not span the terms)");
    return CompressedTransport(v, m);
}

CompressedTransport openOrBuild(const TransportSource& source, const CompressionSettings& settings,
                                const std::string& cacheDir, ProgressFn progress, bool* built,
                                std::string* warning) {
    settings.validate();
    if (built) *built = false;
    if (warning) warning->clear();
    std::error_code ec;
    std::filesystem::create_directories(cacheDir, ec);
    if (ec) throw Error(cacheDir, "cannot create the cache directory (" + ec.message() + ")");
    const std::string path = prtCachePath(cacheDir, source.key(), settings);
    std::string why;
    if (std::filesystem::exists(path, ec)) {
        try {
            return readPrtCache(path, source.key(), settings);
        } catch (const Error& e) {
            why = e.what();  // "path: reason"
        }
    }
    CompressedTransport t = compress(source, settings, std::move(progress));
    if (built) *built = true;
    try {
        writePrtCache(path, t);
        if (!why.empty()) why += "; rebuilt";
    } catch (const Error& e) {
        why += std::string(why.empty() ? "" : "; rebuilt, but ") + e.what();
    }
    if (warning) *warning = why;
    return t;
}

}  // namespace envy
