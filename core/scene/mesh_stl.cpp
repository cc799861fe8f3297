// Our own STL reader (ASCII and binary). VTK's reader allocated whatever triangle count a
// binary header claimed (2³¹ ended in std::bad_alloc); this one tells binary from ASCII by
// the file's length, which a binary file's count fixes exactly, and so never allocates more
// than the file holds.
#include <algorithm>
#include <charconv>
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "core/scene/mesh_readers.h"
#include "core/util/error.h"

namespace envy {

namespace {

constexpr size_t kBinaryHeader = 84;  // 80-byte comment + uint32 triangle count
constexpr size_t kBinaryFacet = 50;   // normal, three corners (12 floats) + uint16 attribute

/// Merges corners that facets share (STL repeats them per facet), so that smooth normals
/// can be computed across facets as for the other formats.
class CornerMerger {
public:
    uint32_t index(const Vec3& p, MeshData& mesh) {
        // −0 and +0 are one corner.
        const Vec3 q(p.x == 0 ? 0.0f : p.x, p.y == 0 ? 0.0f : p.y, p.z == 0 ? 0.0f : p.z);
        Key k;
        std::memcpy(k.bits, &q.x, 4);
        std::memcpy(k.bits + 1, &q.y, 4);
        std::memcpy(k.bits + 2, &q.z, 4);
        auto [it, fresh] = ids_.emplace(k, uint32_t(mesh.positions.size()));
        if (fresh) mesh.positions.push_back(q);
        return it->second;
    }
    /// Adds the fan of \p corners; facets whose corners merged into fewer than three
    /// distinct points have no area and are dropped.
    void addPolygon(const std::vector<Vec3>& corners, MeshData& mesh) {
        polygon_.clear();
        for (const Vec3& c : corners) polygon_.push_back(index(c, mesh));
        const std::vector<uint32_t>& v = polygon_;
        for (size_t k = 1; k + 1 < v.size(); ++k)
            if (v[0] != v[k] && v[k] != v[k + 1] && v[0] != v[k + 1]) mesh.triangles.emplace_back(v[0], v[k], v[k + 1]);
    }

private:
    struct Key {
        uint32_t bits[3];
        bool operator==(const Key& o) const { return std::memcmp(bits, o.bits, sizeof bits) == 0; }
    };
    struct KeyHash {
        size_t operator()(const Key& k) const {
            return (size_t(k.bits[0]) * 73856093u) ^ (size_t(k.bits[1]) * 19349663u) ^ (size_t(k.bits[2]) * 83492791u);
        }
    };
    std::unordered_map<Key, uint32_t, KeyHash> ids_;
    std::vector<uint32_t> polygon_;
};

float littleFloat(const char* p) {
    unsigned char b[4];
    std::memcpy(b, p, 4);
    const uint32_t u = uint32_t(b[0]) | uint32_t(b[1]) << 8 | uint32_t(b[2]) << 16 | uint32_t(b[3]) << 24;
    float f;
    std::memcpy(&f, &u, 4);
    return f;
}

MeshData readBinary(const std::string& path, const std::string& bytes, uint32_t count) {
    MeshData mesh;
    CornerMerger merger;
    std::vector<Vec3> corners(3);
    mesh.triangles.reserve(count);
    for (uint32_t i = 0; i < count; ++i) {
        const size_t at = kBinaryHeader + size_t(i) * kBinaryFacet;
        for (int c = 0; c < 3; ++c) {
            const char* p = bytes.data() + at + 12 + 12 * size_t(c);  // after the facet normal
            corners[size_t(c)] = Vec3(littleFloat(p), littleFloat(p + 4), littleFloat(p + 8));
            for (int a = 0; a < 3; ++a)
                if (!isFloatCoordinate(corners[size_t(c)][a]))
                    throw Error(path + ": byte offset " + std::to_string(at + 12 + 12 * size_t(c) + 4 * size_t(a)),
                                "facet " + std::to_string(i) + ": a corner coordinate is not finite");
        }
        merger.addPolygon(corners, mesh);
    }
    return mesh;
}

/// Whitespace-separated words of an ASCII STL, with their line numbers.
class StlWords {
public:
    StlWords(const std::string& path, const std::string& text) : path_(path), text_(text) {}
    bool next(std::string_view* w) {
        while (pos_ < text_.size() && std::isspace(static_cast<unsigned char>(text_[pos_]))) {
            if (text_[pos_] == '\n') ++line_;
            ++pos_;
        }
        if (pos_ >= text_.size()) return false;
        const size_t b = pos_;
        while (pos_ < text_.size() && !std::isspace(static_cast<unsigned char>(text_[pos_]))) ++pos_;
        *w = std::string_view(text_.data() + b, pos_ - b);
        return true;
    }
    /// The next word, which must be \p want.
    void expect(std::string_view want) {
        std::string_view w;
        if (!next(&w)) fail("expected '" + std::string(want) + "' (end of file)");
        if (w != want) fail("expected '" + std::string(want) + "', found " + quotedExcerpt(w));
    }
    float number(const char* what) {
        std::string_view w;
        if (!next(&w)) fail(std::string("expected ") + what + " (end of file)");
        const char* b = w.data();
        const char* e = b + w.size();
        if (*b == '+') ++b;
        float v = 0;
        auto [p, ec] = std::from_chars(b, e, v);
        if (ec != std::errc() || p != e || !isFloatCoordinate(v))
            fail(std::string("expected ") + what + " as a finite single-precision number, found " + quotedExcerpt(w));
        return v;
    }
    /// Skips the rest of the current line (a solid's name).
    void skipLine() {
        while (pos_ < text_.size() && text_[pos_] != '\n') ++pos_;
    }
    [[noreturn]] void fail(const std::string& what) const { throw Error(path_ + ":" + std::to_string(line_), what); }

private:
    const std::string& path_;
    const std::string& text_;
    size_t pos_ = 0;
    int line_ = 1;
};

MeshData readAscii(const std::string& path, const std::string& text) {
    StlWords words(path, text);
    MeshData mesh;
    CornerMerger merger;
    std::vector<Vec3> corners;
    std::string_view w;
    words.expect("solid");
    words.skipLine();
    // solid NAME (facet normal N N N outer loop (vertex X Y Z)+ endloop endfacet)* endsolid NAME,
    // possibly several solids one after another.
    while (words.next(&w)) {
        if (w == "endsolid") {
            words.skipLine();
            if (!words.next(&w)) break;
            if (w != "solid") words.fail("expected 'solid' or the end of the file, found " + quotedExcerpt(w));
            words.skipLine();
            continue;
        }
        if (w != "facet") words.fail("expected 'facet' or 'endsolid', found " + quotedExcerpt(w));
        words.expect("normal");
        for (int a = 0; a < 3; ++a) words.number("a normal component");
        words.expect("outer");
        words.expect("loop");
        corners.clear();
        for (;;) {
            if (!words.next(&w)) words.fail("expected 'vertex' or 'endloop' (end of file)");
            if (w == "endloop") break;
            if (w != "vertex") words.fail("expected 'vertex' or 'endloop', found " + quotedExcerpt(w));
            Vec3 p;
            for (int a = 0; a < 3; ++a) p[a] = words.number("a vertex coordinate");
            corners.push_back(p);
        }
        if (corners.size() < 3)
            words.fail("facet " + std::to_string(mesh.triangles.size()) + ": " + std::to_string(corners.size()) +
                       " vertices (at least 3 needed)");
        words.expect("endfacet");
        merger.addPolygon(corners, mesh);
    }
    return mesh;
}

/// An ASCII STL starts with "solid" and is text; a binary one whose comment starts with
/// "solid" too has NUL bytes soon (in its count, floats or attributes).
bool looksAscii(const std::string& bytes) {
    size_t i = 0;
    while (i < bytes.size() && std::isspace(static_cast<unsigned char>(bytes[i]))) ++i;
    if (bytes.compare(i, 5, "solid") != 0) return false;
    return bytes.find('\0', 0) >= std::min<size_t>(bytes.size(), 4096);
}

}  // namespace

MeshData readStl(const std::string& path, const std::string& bytes) {
    // A binary file's length is 84 + 50·count exactly; many binary files' 80-byte comment
    // starts with "solid" too, so the length decides first.
    uint32_t count = 0;
    if (bytes.size() >= kBinaryHeader) {
        const auto* b = reinterpret_cast<const unsigned char*>(bytes.data() + 80);
        count = uint32_t(b[0]) | uint32_t(b[1]) << 8 | uint32_t(b[2]) << 16 | uint32_t(b[3]) << 24;
    }
    const uint64_t binarySize = kBinaryHeader + uint64_t(count) * kBinaryFacet;
    MeshData mesh;
    if (bytes.size() >= kBinaryHeader && bytes.size() == binarySize) {
        mesh = readBinary(path, bytes, count);
    } else if (looksAscii(bytes)) {
        mesh = readAscii(path, bytes);
    } else if (bytes.size() < kBinaryHeader) {
        throw Error(path, "not an STL file: " + std::to_string(bytes.size()) +
                              " bytes, too short for a binary STL header (84) and no ASCII 'solid' line");
    } else if (bytes.size() < binarySize) {
        throw Error(path + ": byte offset 80",
                    "the binary STL header claims " + std::to_string(count) + " triangles (" +
                        std::to_string(binarySize) + " bytes), but the file has " + std::to_string(bytes.size()) +
                        " bytes: truncated or not an STL file");
    } else {
        // Longer than its count says: some writers pad; the facets counted are read.
        mesh = readBinary(path, bytes, count);
    }
    if (mesh.triangles.empty()) throw Error(path, "no facets with area read");
    return mesh;
}

}  // namespace envy
