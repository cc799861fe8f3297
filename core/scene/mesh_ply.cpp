// Our own PLY 1.0 reader (ASCII, binary little and big endian). VTK's reader crashed on
// malformed files (a garbage count, a vertex with only x, a face list longer than its data,
// a truncated file); this one checks every count against the bytes that follow the header
// before it allocates, and locates every error at "FILE:LINE" or "FILE: byte offset N".
#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/scene/mesh_readers.h"
#include "core/util/error.h"

namespace envy {

namespace {

enum class PlyType { Int8, UInt8, Int16, UInt16, Int32, UInt32, Float32, Float64 };

std::optional<PlyType> plyType(std::string_view s) {
    // Both the PLY 1.0 names and the sized ones later writers use.
    if (s == "char" || s == "int8") return PlyType::Int8;
    if (s == "uchar" || s == "uint8") return PlyType::UInt8;
    if (s == "short" || s == "int16") return PlyType::Int16;
    if (s == "ushort" || s == "uint16") return PlyType::UInt16;
    if (s == "int" || s == "int32") return PlyType::Int32;
    if (s == "uint" || s == "uint32") return PlyType::UInt32;
    if (s == "float" || s == "float32") return PlyType::Float32;
    if (s == "double" || s == "float64") return PlyType::Float64;
    return std::nullopt;
}

size_t sizeOf(PlyType t) {
    switch (t) {
        case PlyType::Int8:
        case PlyType::UInt8:
            return 1;
        case PlyType::Int16:
        case PlyType::UInt16:
            return 2;
        case PlyType::Int32:
        case PlyType::UInt32:
        case PlyType::Float32:
            return 4;
        case PlyType::Float64:
            return 8;
    }
    return 1;
}

bool isInteger(PlyType t) { return t != PlyType::Float32 && t != PlyType::Float64; }

/// The range an integer type holds, for ASCII values that must fit it.
void integerRange(PlyType t, double* lo, double* hi) {
    switch (t) {
        case PlyType::Int8: *lo = -128, *hi = 127; return;
        case PlyType::UInt8: *lo = 0, *hi = 255; return;
        case PlyType::Int16: *lo = -32768, *hi = 32767; return;
        case PlyType::UInt16: *lo = 0, *hi = 65535; return;
        case PlyType::Int32: *lo = -2147483648.0, *hi = 2147483647.0; return;
        default: *lo = 0, *hi = 4294967295.0; return;
    }
}

struct PlyProperty {
    std::string name;
    PlyType type = PlyType::Float32;  ///< of the value, or of a list's items
    bool isList = false;
    PlyType countType = PlyType::UInt8;  ///< of a list's length
};

struct PlyElement {
    std::string name;
    long long count = 0;
    std::vector<PlyProperty> properties;
    int line = 0;  ///< of its "element" line in the header
    /// The fewest bytes one element takes in a binary file (every list empty).
    size_t minBinaryBytes() const {
        size_t n = 0;
        for (const PlyProperty& p : properties) n += sizeOf(p.isList ? p.countType : p.type);
        return n;
    }
    int find(std::string_view name) const {
        for (size_t i = 0; i < properties.size(); ++i)
            if (properties[i].name == name) return int(i);
        return -1;
    }
};

enum class PlyFormat { Ascii, BinaryLittleEndian, BinaryBigEndian };

struct PlyHeader {
    PlyFormat format = PlyFormat::Ascii;
    std::vector<PlyElement> elements;
    size_t bodyOffset = 0;  ///< first byte after "end_header\n"
    int bodyLine = 0;       ///< line number of the first body line (ASCII)
};

std::vector<std::string_view> words(std::string_view line) {
    std::vector<std::string_view> w;
    size_t i = 0;
    while (i < line.size()) {
        while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r')) ++i;
        size_t j = i;
        while (j < line.size() && line[j] != ' ' && line[j] != '\t' && line[j] != '\r') ++j;
        if (j > i) w.push_back(line.substr(i, j - i));
        i = j;
    }
    return w;
}

PlyHeader parseHeader(const std::string& path, const std::string& bytes) {
    PlyHeader h;
    size_t pos = 0;
    int lineNo = 0;
    bool sawFormat = false;
    auto fail = [&](const std::string& what) -> void { throw Error(path + ":" + std::to_string(lineNo), what); };
    for (;;) {
        if (pos >= bytes.size()) {
            if (lineNo == 0) fail("empty file: expected a 'ply' header (end of file)");
            fail("the header has no 'end_header' line (end of file)");
        }
        size_t end = bytes.find('\n', pos);
        if (end == std::string::npos) end = bytes.size();
        std::string_view line(bytes.data() + pos, end - pos);
        pos = end + 1;
        ++lineNo;
        const std::vector<std::string_view> w = words(line);
        if (lineNo == 1) {
            if (w.size() != 1 || w[0] != "ply") fail("expected 'ply' as the first line, found " + quotedExcerpt(line));
            continue;
        }
        if (w.empty()) continue;
        const std::string_view key = w[0];
        if (key == "comment" || key == "obj_info") continue;
        if (key == "end_header") {
            if (!sawFormat) fail("'end_header' before any 'format' line");
            h.bodyOffset = std::min(pos, bytes.size());
            h.bodyLine = lineNo + 1;
            return h;
        }
        if (key == "format") {
            if (w.size() != 3) fail("expected 'format ascii|binary_little_endian|binary_big_endian 1.0', found " + quotedExcerpt(line));
            if (w[1] == "ascii")
                h.format = PlyFormat::Ascii;
            else if (w[1] == "binary_little_endian")
                h.format = PlyFormat::BinaryLittleEndian;
            else if (w[1] == "binary_big_endian")
                h.format = PlyFormat::BinaryBigEndian;
            else
                fail("unknown PLY format " + quotedExcerpt(w[1]) + " (ascii, binary_little_endian and binary_big_endian are read)");
            if (w[2] != "1.0" && w[2] != "1") fail("unsupported PLY version " + quotedExcerpt(w[2]) + " (1.0 is read)");
            sawFormat = true;
            continue;
        }
        if (key == "element") {
            if (w.size() != 3) fail("expected 'element NAME COUNT', found " + quotedExcerpt(line));
            PlyElement e;
            e.name = std::string(w[1]);
            e.line = lineNo;
            auto [p, ec] = std::from_chars(w[2].data(), w[2].data() + w[2].size(), e.count);
            // 2³¹ elements is past any mesh a scene can hold (indices are 32-bit).
            if (ec != std::errc() || p != w[2].data() + w[2].size() || e.count < 0 || e.count > (1ll << 31))
                fail("element '" + e.name + "': count " + quotedExcerpt(w[2]) + " is not a number of elements (0 to 2147483648)");
            h.elements.push_back(std::move(e));
            continue;
        }
        if (key == "property") {
            if (h.elements.empty()) fail("'property' before any 'element' line");
            PlyProperty p;
            if (w.size() >= 2 && w[1] == "list") {
                if (w.size() != 5) fail("expected 'property list COUNT_TYPE ITEM_TYPE NAME', found " + quotedExcerpt(line));
                const auto ct = plyType(w[2]), it = plyType(w[3]);
                if (!ct || !isInteger(*ct)) fail("a list's count type must be an integer type, found " + quotedExcerpt(w[2]));
                if (!it) fail("unknown property type " + quotedExcerpt(w[3]));
                p.isList = true;
                p.countType = *ct;
                p.type = *it;
                p.name = std::string(w[4]);
            } else {
                if (w.size() != 3) fail("expected 'property TYPE NAME', found " + quotedExcerpt(line));
                const auto t = plyType(w[1]);
                if (!t) fail("unknown property type " + quotedExcerpt(w[1]));
                p.type = *t;
                p.name = std::string(w[2]);
            }
            h.elements.back().properties.push_back(std::move(p));
            continue;
        }
        fail("unknown header line " + quotedExcerpt(line));
    }
}

/// The element data after the header, ASCII (one element a line, values separated by
/// blanks) or binary; every read is checked against the end of the file.
class PlyBody {
public:
    PlyBody(const std::string& path, const std::string& bytes, const PlyHeader& h)
        : path_(path), bytes_(bytes), format_(h.format), pos_(h.bodyOffset), lineNo_(h.bodyLine - 1) {}

    bool binary() const { return format_ != PlyFormat::Ascii; }
    size_t remaining() const { return bytes_.size() - pos_; }

    /// Starts element \p index of \p e ("vertex 3" in messages).
    void begin(const PlyElement& e, long long index) {
        element_ = &e;
        index_ = index;
        valueStart_ = pos_;
        if (binary()) return;
        // The next line with content.
        for (;;) {
            if (pos_ >= bytes_.size())
                failHere("expected " + std::to_string(e.count) + " '" + e.name + "' elements, found " +
                         std::to_string(index) + " (end of file)");
            size_t end = bytes_.find('\n', pos_);
            if (end == std::string::npos) end = bytes_.size();
            line_ = std::string_view(bytes_.data() + pos_, end - pos_);
            pos_ = end + 1;
            ++lineNo_;
            while (!line_.empty() && std::isspace(static_cast<unsigned char>(line_.front()))) line_.remove_prefix(1);
            while (!line_.empty() && std::isspace(static_cast<unsigned char>(line_.back()))) line_.remove_suffix(1);
            if (!line_.empty()) return;
        }
    }

    /// Ends the element: in ASCII its line must hold nothing more.
    void end() {
        if (binary()) return;
        skipBlanks();
        if (!line_.empty())
            failHere(what() + ": more values than the header's properties, found " + quotedExcerpt(line_));
    }

    /// The next value, of type \p t; \p name says what it is in messages.
    double value(PlyType t, const std::string& name) {
        valueStart_ = pos_;
        return binary() ? binaryValue(t, name) : asciiValue(t, name);
    }

    [[noreturn]] void failHere(const std::string& what) const {
        // A binary error is located at the start of the value it is about.
        if (binary()) throw Error(path_ + ": byte offset " + std::to_string(valueStart_), what);
        throw Error(path_ + ":" + std::to_string(lineNo_), what);
    }
    std::string what() const { return element_->name + " " + std::to_string(index_); }

private:
    void skipBlanks() {
        while (!line_.empty() && std::isspace(static_cast<unsigned char>(line_.front()))) line_.remove_prefix(1);
    }

    double asciiValue(PlyType t, const std::string& name) {
        skipBlanks();
        if (line_.empty()) failHere(what() + ": expected " + name + ", found the end of the line");
        size_t n = 0;
        while (n < line_.size() && !std::isspace(static_cast<unsigned char>(line_[n]))) ++n;
        const std::string_view token = line_.substr(0, n);
        line_.remove_prefix(n);
        const char* b = token.data();
        const char* e = b + token.size();
        if (b != e && *b == '+') ++b;  // from_chars refuses a leading '+'
        double v = 0;
        auto [p, ec] = std::from_chars(b, e, v);
        if (ec != std::errc() || p != e) failHere(what() + ": " + name + " is not a number: " + quotedExcerpt(token));
        if (isInteger(t)) {
            double lo, hi;
            integerRange(t, &lo, &hi);
            if (!(std::floor(v) == v && v >= lo && v <= hi))
                failHere(what() + ": " + name + " must be an integer from " + formatInt(lo) + " to " + formatInt(hi) +
                         ", found " + quotedExcerpt(token));
        }
        return v;
    }

    double binaryValue(PlyType t, const std::string& name) {
        const size_t n = sizeOf(t);
        if (n > remaining())
            failHere(what() + ": the file ends inside " + name + " (" + std::to_string(remaining()) + " of " +
                     std::to_string(n) + " bytes)");
        unsigned char b[8];
        std::memcpy(b, bytes_.data() + pos_, n);
        pos_ += n;
        const bool little = format_ == PlyFormat::BinaryLittleEndian;
        const uint16_t one = 1;
        const bool hostLittle = *reinterpret_cast<const unsigned char*>(&one) == 1;
        if (little != hostLittle) std::reverse(b, b + n);
        switch (t) {
            case PlyType::Int8: { int8_t v; std::memcpy(&v, b, 1); return v; }
            case PlyType::UInt8: return b[0];
            case PlyType::Int16: { int16_t v; std::memcpy(&v, b, 2); return v; }
            case PlyType::UInt16: { uint16_t v; std::memcpy(&v, b, 2); return v; }
            case PlyType::Int32: { int32_t v; std::memcpy(&v, b, 4); return v; }
            case PlyType::UInt32: { uint32_t v; std::memcpy(&v, b, 4); return v; }
            case PlyType::Float32: { float v; std::memcpy(&v, b, 4); return v; }
            case PlyType::Float64: { double v; std::memcpy(&v, b, 8); return v; }
        }
        return 0;
    }

    static std::string formatInt(double v) { return std::to_string((long long)v); }

    const std::string& path_;
    const std::string& bytes_;
    PlyFormat format_;
    size_t pos_;
    size_t valueStart_ = 0;
    int lineNo_;
    std::string_view line_;
    const PlyElement* element_ = nullptr;
    long long index_ = 0;
};

/// Where the mesh's data are among the elements' properties, checked against the header.
struct MeshLayout {
    const PlyElement* vertex = nullptr;
    const PlyElement* face = nullptr;
    int xyz[3] = {-1, -1, -1};
    int indices = -1;
};

MeshLayout layoutOf(const std::string& path, const PlyHeader& h) {
    MeshLayout m;
    for (const PlyElement& e : h.elements) {
        auto fail = [&](const std::string& what) { throw Error(path + ":" + std::to_string(e.line), what); };
        if (e.name == "vertex") {
            if (m.vertex) fail("a second 'vertex' element");
            m.vertex = &e;
            for (int k = 0; k < 3; ++k) {
                const char* axis[] = {"x", "y", "z"};
                m.xyz[k] = e.find(axis[k]);
                if (m.xyz[k] < 0) fail(std::string("element 'vertex' has no property '") + axis[k] + "'");
                if (e.properties[size_t(m.xyz[k])].isList) fail(std::string("vertex property '") + axis[k] + "' is a list");
            }
        } else if (e.name == "face") {
            if (m.face) fail("a second 'face' element");
            m.face = &e;
            m.indices = e.find("vertex_indices");
            if (m.indices < 0) m.indices = e.find("vertex_index");
            if (m.indices < 0) fail("element 'face' has no list property 'vertex_indices'");
            const PlyProperty& p = e.properties[size_t(m.indices)];
            if (!p.isList || !isInteger(p.type)) fail("face property '" + p.name + "' must be a list of integers");
        }
    }
    if (!m.vertex) throw Error(path, "no 'vertex' element in the header");
    if (!m.face) throw Error(path, "no 'face' element in the header: a PLY point cloud has no surface to render");
    if (m.vertex->count == 0) throw Error(path + ":" + std::to_string(m.vertex->line), "no vertices (element 'vertex' 0)");
    if (m.face->count == 0) throw Error(path + ":" + std::to_string(m.face->line), "no faces (element 'face' 0)");
    return m;
}

}  // namespace

MeshData readPly(const std::string& path, const std::string& bytes) {
    const PlyHeader header = parseHeader(path, bytes);
    const MeshLayout layout = layoutOf(path, header);
    PlyBody body(path, bytes, header);
    // Check each count against the bytes after the header before anything is allocated:
    // a binary element takes at least its fixed-size properties, an ASCII one a character
    // and a separator per property.
    // (An ASCII file may end without a separator after its last value: one byte of slack.)
    const size_t available = body.remaining() + (body.binary() ? 0 : 1);
    size_t needed = 0;  // by the elements checked so far; never above available
    for (const PlyElement& e : header.elements) {
        const size_t per = body.binary() ? e.minBinaryBytes() : 2 * e.properties.size();
        if (per == 0) continue;
        if (size_t(e.count) > (available - needed) / per)
            throw Error(path + ":" + std::to_string(e.line),
                        "element '" + e.name + "' claims " + std::to_string(e.count) + " elements of at least " +
                            std::to_string(per) + " bytes each, but only " + std::to_string(body.remaining()) +
                            " bytes follow the header: the file is truncated or the count is wrong");
        needed += size_t(e.count) * per;
    }

    const long long nv = layout.vertex->count;
    MeshData mesh;
    mesh.positions.reserve(size_t(nv));
    mesh.triangles.reserve(size_t(layout.face->count));
    std::vector<uint32_t> poly;
    for (const PlyElement& e : header.elements) {
        // An element without properties takes no bytes and no values: nothing to read.
        if (e.properties.empty()) continue;
        const bool isVertex = &e == layout.vertex, isFace = &e == layout.face;
        for (long long i = 0; i < e.count; ++i) {
            body.begin(e, i);
            double xyz[3] = {0, 0, 0};
            for (size_t k = 0; k < e.properties.size(); ++k) {
                const PlyProperty& p = e.properties[k];
                if (!p.isList) {
                    const double v = body.value(p.type, "property '" + p.name + "'");
                    for (int a = 0; a < 3; ++a)
                        if (isVertex && int(k) == layout.xyz[a]) {
                            if (!isFloatCoordinate(v))
                                body.failHere(body.what() + ": coordinate '" + p.name +
                                              "' is not a finite single-precision number");
                            xyz[a] = v;
                        }
                    continue;
                }
                const double count = body.value(p.countType, "the length of list '" + p.name + "'");
                if (count < 0) body.failHere(body.what() + ": list '" + p.name + "' has a negative length");
                const bool indices = isFace && int(k) == layout.indices;
                if (indices && count < 3)
                    body.failHere(body.what() + ": " + std::to_string((long long)count) +
                                  " vertices (at least 3 needed)");
                poly.clear();
                for (long long j = 0; j < (long long)count; ++j) {
                    const double v = body.value(p.type, "item " + std::to_string(j) + " of list '" + p.name + "'");
                    if (!indices) continue;
                    if (!(v >= 0 && v < double(nv)))
                        body.failHere(body.what() + ": vertex index " + std::to_string((long long)v) +
                                      " out of range (0.." + std::to_string(nv - 1) + ")");
                    poly.push_back(uint32_t(v));
                }
                // Polygons are fan-triangulated, as for OFF.
                for (size_t j = 1; j + 1 < poly.size(); ++j) mesh.triangles.emplace_back(poly[0], poly[j], poly[j + 1]);
            }
            body.end();
            if (isVertex) mesh.positions.emplace_back(float(xyz[0]), float(xyz[1]), float(xyz[2]));
        }
    }
    // Whatever follows the last element (a trailing newline, padding) is ignored.
    return mesh;
}

}  // namespace envy
