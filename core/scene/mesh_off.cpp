// Our own OFF reader (VTK has none) and what every mesh reader shares (mesh_readers.h).
// No VTK here, so the readers build alone (the fuzz targets: scripts/fuzz.sh).
#include <cctype>
#include <cfloat>
#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <string_view>

#include "core/scene/mesh_readers.h"
#include "core/util/error.h"

namespace envy {

std::string quotedExcerpt(std::string_view s) {
    std::string q(s.substr(0, 40));
    if (s.size() > 40) q += "...";
    return "'" + q + "'";
}

bool isFloatCoordinate(double v) { return std::isfinite(v) && std::abs(v) <= double(FLT_MAX); }

std::string readMeshFile(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw Error(path, "cannot open mesh file");
    std::ostringstream ss;
    ss << in.rdbuf();
    if (in.bad()) throw Error(path, "cannot read mesh file");
    return ss.str();
}

namespace {

// ---------------------------------------------------------------------------------------
// OFF

/// Line-oriented tokenizer over an OFF file that skips blank lines and '#' comments
/// and knows the line number of what it returns, for "file:line: what" errors.
class OffLines {
public:
    OffLines(const std::string& text, std::string path) : text_(text), path_(std::move(path)) {}

    /// Next line with content (comment stripped); false at end of file.
    bool next(std::string_view* line) {
        while (pos_ < text_.size()) {
            size_t end = text_.find('\n', pos_);
            if (end == std::string::npos) end = text_.size();
            std::string_view l(text_.data() + pos_, end - pos_);
            pos_ = end + 1;
            ++lineNo_;
            if (size_t hash = l.find('#'); hash != std::string_view::npos) l = l.substr(0, hash);
            while (!l.empty() && std::isspace(static_cast<unsigned char>(l.back()))) l.remove_suffix(1);
            while (!l.empty() && std::isspace(static_cast<unsigned char>(l.front()))) l.remove_prefix(1);
            if (!l.empty()) {
                *line = l;
                return true;
            }
        }
        return false;
    }
    size_t size() const { return text_.size(); }
    [[noreturn]] void fail(const std::string& what) const {
        throw Error(path_ + ":" + std::to_string(lineNo_), what);
    }
    [[noreturn]] void failEof(const std::string& what) const {
        throw Error(path_ + ":" + std::to_string(lineNo_), what + " (end of file)");
    }

private:
    const std::string& text_;
    std::string path_;
    size_t pos_ = 0;
    int lineNo_ = 0;
};

/// Reads whitespace-separated numbers from one line.
class Fields {
public:
    explicit Fields(std::string_view s) : s_(s) {}
    template <class T>
    bool read(T* v) {
        skip();
        if (p_ >= s_.size()) return false;
        const char* b = s_.data() + p_;
        const char* e = s_.data() + s_.size();
        if (*b == '+') ++b;  // from_chars refuses a leading '+'
        auto [ptr, ec] = std::from_chars(b, e, *v);
        if (ec != std::errc() || (ptr != e && !std::isspace(static_cast<unsigned char>(*ptr)))) return false;
        p_ = size_t(ptr - s_.data());
        return true;
    }
    bool atEnd() {
        skip();
        return p_ >= s_.size();
    }
    std::string_view rest() {
        skip();
        return s_.substr(p_);
    }

private:
    void skip() {
        while (p_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[p_]))) ++p_;
    }
    std::string_view s_;
    size_t p_ = 0;
};

std::string quoted(std::string_view s) { return quotedExcerpt(s); }

}  // namespace

MeshData readOff(const std::string& path, const std::string& text) {
    OffLines lines(text, path);

    std::string_view line;
    if (!lines.next(&line)) lines.failEof("empty file: expected an 'OFF' header");
    // Header: [C][N]OFF, optionally followed by the counts on the same line. Colours
    // (C) and normals (N) trail the coordinates and are skipped: shading normals are
    // recomputed from the triangles, as for every other format.
    std::string_view keyword = line.substr(0, line.find_first_of(" \t\r"));
    const bool known = keyword == "OFF" || keyword == "COFF" || keyword == "NOFF" || keyword == "CNOFF" ||
                       keyword == "NCOFF";
    if (!known) {
        if (keyword.size() >= 3 && keyword.substr(keyword.size() - 3) == "OFF")
            lines.fail("unsupported OFF variant " + quoted(keyword) +
                       " (OFF, COFF, NOFF and CNOFF are read)");
        lines.fail("expected an 'OFF' header, found " + quoted(line));
    }
    Fields header(line.substr(keyword.size()));
    if (header.rest() == "BINARY") lines.fail("binary OFF is not supported");
    if (header.atEnd()) {
        if (!lines.next(&line)) lines.failEof("expected vertex, face and edge counts");
        header = Fields(line);
    }
    long long nv = -1, nf = -1, ne = 0;
    if (!header.read(&nv) || !header.read(&nf))
        lines.fail("expected vertex, face and edge counts, found " + quoted(header.rest()));
    if (!header.atEnd() && !header.read(&ne)) lines.fail("bad edge count " + quoted(header.rest()));
    if (nv <= 0 || nv > (1ll << 31)) lines.fail("vertex count " + std::to_string(nv) + " out of range");
    if (nf <= 0 || nf > (1ll << 31)) lines.fail("face count " + std::to_string(nf) + " out of range");
    MeshData mesh;
    // A vertex takes at least 6 bytes ("0 0 0\n") and a face 8: reserve no more than the
    // file can hold, so a corrupt header fails at end of file instead of allocating 50 GB.
    mesh.positions.reserve(std::min(size_t(nv), lines.size() / 6 + 1));
    for (long long i = 0; i < nv; ++i) {
        if (!lines.next(&line))
            lines.failEof("expected " + std::to_string(nv) + " vertices, found " + std::to_string(i));
        Fields f(line);
        Vec3& p = mesh.positions.emplace_back();
        if (!f.read(&p.x) || !f.read(&p.y) || !f.read(&p.z))
            lines.fail("vertex " + std::to_string(i) + ": expected three coordinates, found " + quoted(line));
        if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
            lines.fail("vertex " + std::to_string(i) + ": coordinates must be finite, found " + quoted(line));
    }
    mesh.triangles.reserve(std::min(size_t(nf), lines.size() / 8 + 1));
    std::vector<uint32_t> poly;
    for (long long i = 0; i < nf; ++i) {
        if (!lines.next(&line))
            lines.failEof("expected " + std::to_string(nf) + " faces, found " + std::to_string(i));
        Fields f(line);
        long long n = 0;
        if (!f.read(&n))
            lines.fail("face " + std::to_string(i) + ": expected a vertex count, found " + quoted(line));
        if (n < 3)
            lines.fail("face " + std::to_string(i) + ": " + std::to_string(n) +
                       " vertices (at least 3 needed)");
        poly.clear();
        for (long long k = 0; k < n; ++k) {
            long long idx = 0;
            if (!f.read(&idx))
                lines.fail("face " + std::to_string(i) + ": expected " + std::to_string(n) +
                           " vertex indices, found " + quoted(line));
            if (idx < 0 || idx >= nv)
                lines.fail("face " + std::to_string(i) + ": vertex index " + std::to_string(idx) +
                           " out of range (0.." + std::to_string(nv - 1) + ")");
            poly.push_back(uint32_t(idx));
        }
        // Whatever follows the indices is a face colour; ignored.
        for (size_t k = 1; k + 1 < poly.size(); ++k)
            mesh.triangles.emplace_back(poly[0], poly[k], poly[k + 1]);
    }
    return mesh;
}


}  // namespace envy
