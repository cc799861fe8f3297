#include "core/image/hdr_io.h"

#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <vector>

#include "core/image/image_checks.h"
#include "core/image/primaries.h"
#include "core/util/error.h"

namespace envy {

namespace {

constexpr int64_t kMaxPixels = int64_t(1) << 28;  // refuse absurd resolutions before allocating
constexpr size_t kMaxHeaderLine = 1 << 16;

std::vector<uint8_t> readAll(const std::string& path) {
    std::error_code ec;
    if (std::filesystem::is_directory(path, ec)) throw Error(path, "cannot open (it is a directory)");
    std::ifstream in(path, std::ios::binary | std::ios::ate);
    if (!in) throw Error(path, std::string("cannot open (") + std::strerror(errno) + ")");
    const std::streamoff size = in.tellg();
    std::vector<uint8_t> data(size > 0 ? size_t(size) : 0);
    in.seekg(0);
    if (!in.read(reinterpret_cast<char*>(data.data()), std::streamsize(data.size())))
        throw Error(path, std::string("cannot read (") + std::strerror(errno) + ")");
    return data;
}

/// The resolution line "±A n ±B m": A is the scanline (major) axis, B the axis along a scanline.
struct Orientation {
    bool majorIsY = true;
    bool majorNegative = true;  // "-Y": first scanline at the top; "-X": first column at the right
    bool minorNegative = false;
    int majorSize = 0, minorSize = 0;
};

struct Header {
    HdrInfo info;
    Orientation orient;
    Chromaticities primaries;
    size_t dataStart = 0;
};

std::string trim(const std::string& s) {
    const size_t b = s.find_first_not_of(" \t\r");
    if (b == std::string::npos) return std::string();
    return s.substr(b, s.find_last_not_of(" \t\r") - b + 1);
}

/// Parses exactly \p n numbers from \p text; false if there are fewer, more, or non-finite ones.
bool parseNumbers(const std::string& text, double* out, int n) {
    const char* p = text.c_str();
    for (int i = 0; i < n; ++i) {
        char* end = nullptr;
        out[i] = std::strtod(p, &end);
        if (end == p || !std::isfinite(out[i])) return false;
        p = end;
    }
    return trim(p).empty();
}

bool parseResolution(const std::string& line, Orientation& o) {
    char s1 = 0, a1 = 0, s2 = 0, a2 = 0;
    int n1 = 0, n2 = 0, consumed = 0;
    if (std::sscanf(line.c_str(), " %c%c %d %c%c %d %n", &s1, &a1, &n1, &s2, &a2, &n2, &consumed) != 6)
        return false;
    if (size_t(consumed) != line.size()) return false;
    auto sign = [](char c) { return c == '-' || c == '+'; };
    if (!sign(s1) || !sign(s2) || n1 <= 0 || n2 <= 0) return false;
    if (!((a1 == 'Y' && a2 == 'X') || (a1 == 'X' && a2 == 'Y'))) return false;
    o.majorIsY = a1 == 'Y';
    o.majorNegative = s1 == '-';
    o.minorNegative = s2 == '-';
    o.majorSize = n1, o.minorSize = n2;
    return true;
}

Header parseHeader(const std::string& path, const std::vector<uint8_t>& data) {
    Header h;
    size_t pos = 0;
    int lineNo = 0;
    // Returns the next '\n'-terminated line; false at end of data.
    auto nextLine = [&](std::string& line) {
        if (pos >= data.size()) return false;
        const size_t start = pos;
        while (pos < data.size() && data[pos] != '\n') {
            if (pos - start > kMaxHeaderLine)
                throw Error(path, "bad header line " + std::to_string(lineNo + 1) +
                                      ": longer than 64 KiB (binary data?)");
            ++pos;
        }
        line.assign(reinterpret_cast<const char*>(data.data()) + start, pos - start);
        if (pos < data.size()) ++pos;  // the '\n'
        ++lineNo;
        return true;
    };
    std::string line;
    if (!nextLine(line) || line.compare(0, 2, "#?") != 0)
        throw Error(path, "not a Radiance HDR file (it does not start with \"#?RADIANCE\")");
    auto bad = [&](const std::string& why) {
        return Error(path, "bad header line " + std::to_string(lineNo) + ": " + why);
    };

    for (;;) {
        if (!nextLine(line))
            throw Error(path, "truncated header (no blank line and resolution line after it)");
        line = trim(line);
        if (line.empty()) break;
        if (line[0] == '#') continue;
        const size_t eq = line.find('=');
        if (eq == std::string::npos) continue;  // Radiance writes the commands that made the file here
        const std::string key = trim(line.substr(0, eq)), value = trim(line.substr(eq + 1));
        if (key == "FORMAT") {
            if (value == "32-bit_rle_xyze")
                throw bad(
                    "FORMAT=32-bit_rle_xyze (CIE XYZ pixels) is not supported; convert the file to RGBE");
            if (value != "32-bit_rle_rgbe")
                throw bad("unknown FORMAT=" + value + " (expected 32-bit_rle_rgbe)");
            h.info.format = value;
        } else if (key == "EXPOSURE") {
            double e = 0;
            if (!parseNumbers(value, &e, 1) || e <= 0)
                throw bad("EXPOSURE must be a positive number, not \"" + value + "\"");
            h.info.exposure *= e;  // Radiance: successive EXPOSURE lines multiply
        } else if (key == "COLORCORR") {
            double c[3];
            if (!parseNumbers(value, c, 3) || c[0] <= 0 || c[1] <= 0 || c[2] <= 0)
                throw bad("COLORCORR must be three positive numbers, not \"" + value + "\"");
            for (int i = 0; i < 3; ++i) h.info.colorCorrection[i] *= c[i];
        } else if (key == "PRIMARIES") {
            double p[8];
            if (!parseNumbers(value, p, 8) || p[1] <= 0 || p[3] <= 0 || p[5] <= 0 || p[7] <= 0)
                throw bad("PRIMARIES must be eight chromaticity coordinates, not \"" + value + "\"");
            h.primaries.red = {p[0], p[1]}, h.primaries.green = {p[2], p[3]};
            h.primaries.blue = {p[4], p[5]}, h.primaries.white = {p[6], p[7]};
            h.info.hasPrimaries = true;
        }
        // Other variables (SOFTWARE, VIEW, PIXASPECT, GAMMA, CAPDATE…) do not change radiance.
    }
    if (!nextLine(line)) throw Error(path, "truncated header (no resolution line)");
    line = trim(line);
    if (!parseResolution(line, h.orient))
        throw Error(path, "bad resolution line " + std::to_string(lineNo) + ": \"" + line +
                              "\" (expected e.g. \"-Y 512 +X 1024\")");
    if (int64_t(h.orient.majorSize) * h.orient.minorSize > kMaxPixels)
        throw Error(path,
                    "bad resolution line " + std::to_string(lineNo) + ": \"" + line + "\" is too large");
    h.info.resolution = line;
    h.info.width = h.orient.majorIsY ? h.orient.minorSize : h.orient.majorSize;
    h.info.height = h.orient.majorIsY ? h.orient.majorSize : h.orient.minorSize;
    h.dataStart = pos;
    return h;
}

/// Decodes one scanline of \p len RGBE pixels at data[pos…] into \p out (4·len bytes),
/// advancing pos. Follows Radiance's freadcolrs()/oldreadcolrs().
void readScanline(const std::string& path, const std::vector<uint8_t>& data, size_t& pos, int len, int row,
                  uint8_t* out) {
    const size_t n = data.size();
    auto truncated = [&] { return Error(path, "truncated scanline at row " + std::to_string(row)); };
    auto corrupt = [&](const std::string& why) {
        return Error(path, "corrupt scanline at row " + std::to_string(row) + ": " + why);
    };
    // New-style RLE: marker 2, 2, then the length (high byte < 128), then the four components
    // one after another, each as runs (count > 128: repeat the next byte count−128 times) and
    // literals (count ≤ 128: copy count bytes).
    if (len >= 8 && len <= 0x7fff && pos + 4 <= n && data[pos] == 2 && data[pos + 1] == 2 &&
        !(data[pos + 2] & 0x80)) {
        if (((data[pos + 2] << 8) | data[pos + 3]) != len)
            throw corrupt("run-length scanline of " + std::to_string((data[pos + 2] << 8) | data[pos + 3]) +
                          " pixels, expected " + std::to_string(len));
        pos += 4;
        for (int c = 0; c < 4; ++c) {
            int x = 0;
            while (x < len) {
                if (pos >= n) throw truncated();
                int count = data[pos++];
                if (count > 128) {
                    count -= 128;
                    if (x + count > len) throw corrupt("a run overflows the scanline");
                    if (pos >= n) throw truncated();
                    const uint8_t v = data[pos++];
                    for (int i = 0; i < count; ++i) out[4 * (x++) + c] = v;
                } else {
                    // count == 0 is a no-op, as in Radiance's reader.
                    if (x + count > len) throw corrupt("a literal overflows the scanline");
                    if (pos + size_t(count) > n) throw truncated();
                    for (int i = 0; i < count; ++i) out[4 * (x++) + c] = data[pos++];
                }
            }
        }
        return;
    }
    // Flat pixels, possibly with old-style runs: (1,1,1,k) repeats the previous pixel k·256^s
    // times, s counting consecutive run markers.
    int x = 0, shift = 0;
    while (x < len) {
        if (pos + 4 > n) throw truncated();
        const uint8_t* p = &data[pos];
        pos += 4;
        if (p[0] == 1 && p[1] == 1 && p[2] == 1) {
            if (x == 0) throw corrupt("a run at the start of a scanline");
            if (shift > 16) throw corrupt("a run overflows the scanline");
            const int64_t count = int64_t(p[3]) << shift;
            if (x + count > len) throw corrupt("a run overflows the scanline");
            for (int64_t i = 0; i < count; ++i, ++x) std::memcpy(out + 4 * x, out + 4 * (x - 1), 4);
            shift += 8;
        } else {
            std::memcpy(out + 4 * x, p, 4);
            ++x;
            shift = 0;
        }
    }
}

}  // namespace

HdrInfo probeHdr(const std::string& path) { return parseHeader(path, readAll(path)).info; }

ImageRgb readHdr(const std::string& path) {
    const std::vector<uint8_t> data = readAll(path);
    const Header h = parseHeader(path, data);
    const Orientation& o = h.orient;
    ImageRgb img(h.info.width, h.info.height);
    // Radiance: value = (mantissa + 0.5)·2^(e−136), i.e. the centre of the encoding's interval
    // (writers truncate); then undo EXPOSURE and COLORCORR, which multiplied the stored pixels.
    // factor[c][e] = 2^(e−136) / (EXPOSURE · COLORCORR[c]); e = 0 stays 0 (black).
    std::vector<float> factor(3 * 256, 0.0f);
    for (int c = 0; c < 3; ++c)
        for (int e = 1; e < 256; ++e)
            factor[size_t(c * 256 + e)] =
                float(std::ldexp(1.0, e - (128 + 8)) / (h.info.exposure * h.info.colorCorrection[c]));

    std::vector<uint8_t> line(size_t(o.minorSize) * 4);
    size_t pos = h.dataStart;
    for (int s = 0; s < o.majorSize; ++s) {
        readScanline(path, data, pos, o.minorSize, s, line.data());
        for (int i = 0; i < o.minorSize; ++i) {
            const uint8_t* p = &line[size_t(i) * 4];
            // Image (0,0) is top-left; Radiance's +Y is up and +X is right.
            const int major = o.majorNegative == o.majorIsY ? s : o.majorSize - 1 - s;
            const int minor = o.minorNegative == !o.majorIsY ? i : o.minorSize - 1 - i;
            const int x = o.majorIsY ? minor : major, y = o.majorIsY ? major : minor;
            Rgb& px = img.pixels[size_t(y) * size_t(o.majorIsY ? o.minorSize : o.majorSize) + size_t(x)];
            for (int c = 0; c < 3; ++c) px[c] = (float(p[c]) + 0.5f) * factor[size_t(c * 256 + p[3])];
        }
    }
    if (h.info.hasPrimaries && !h.primaries.isRec709()) {
        const glm::mat3 m(rgbToRec709(h.primaries));
        for (Rgb& px : img.pixels) px = m * px;
    }
    requireFinite(img, path);
    return img;
}

}  // namespace envy
