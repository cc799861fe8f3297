// Tests for core/image/hdr_io.h: Radiance files are encoded here, RGBE and run-lengths by hand,
// in every scanline flavour and orientation, and read back; stb_image is the independent reader.
#include "core/image/hdr_io.h"

#include <gtest/gtest.h>
#include <stb_image.h>  // Debian's libstb holds the implementations
#include <stb_image_write.h>

#include <array>
#include <cmath>
#include <functional>
#include <random>

#include "core/image/image_io.h"
#include "core/image/primaries.h"
#include "core/util/error.h"
#include "temp_dir.h"

namespace envy {
namespace {

using test::TempDir;
using Rgbe = std::array<uint8_t, 4>;

/// Worst relative error of an RGBE round trip: half a mantissa step of the largest component.
constexpr float kRgbeTol = (1.0f / 256.0f) * (1.0f + 1e-5f);

/// Radiance's setcolr(): mantissas truncated, shared exponent of the largest component.
Rgbe encode(const Rgb& c) {
    const double d = std::max({c.r, c.g, c.b});
    if (d <= 1e-32) return {0, 0, 0, 0};
    int e = 0;
    const double m = std::frexp(d, &e) * 256.0 / d;
    return {uint8_t(c.r * m), uint8_t(c.g * m), uint8_t(c.b * m), uint8_t(e + 128)};
}

/// Radiance's colr_color(): the centre of the interval the truncated mantissa stands for.
Rgb decode(const Rgbe& p) {
    if (p[3] == 0) return Rgb(0.0f);
    const double f = std::ldexp(1.0, p[3] - 136);
    return Rgb(float((p[0] + 0.5) * f), float((p[1] + 0.5) * f), float((p[2] + 0.5) * f));
}

enum class Scan { Flat, NewRle, OldRle };

void appendFlat(std::string& out, const std::vector<Rgbe>& line) {
    for (const Rgbe& p : line) out.append(reinterpret_cast<const char*>(p.data()), 4);
}

/// New-style RLE: runs of ≥ 3 equal bytes as (128 + n, byte), the rest as literals (n, bytes…).
/// Scanlines shorter than 8 or longer than 0x7fff pixels cannot be, and are written flat, as
/// Radiance's fwritecolrs() does.
void appendNewRle(std::string& out, const std::vector<Rgbe>& line) {
    const int len = int(line.size());
    if (len < 8 || len > 0x7fff) return appendFlat(out, line);
    out += char(2), out += char(2), out += char(len >> 8), out += char(len & 255);
    for (int c = 0; c < 4; ++c) {
        int j = 0;
        while (j < len) {
            int run = 1;
            while (j + run < len && run < 127 && line[size_t(j + run)][c] == line[size_t(j)][c]) ++run;
            if (run >= 3) {
                out += char(128 + run), out += char(line[size_t(j)][c]);
                j += run;
                continue;
            }
            int lit = 0;  // literal up to the next run of 3 (or 128 bytes)
            while (j + lit < len && lit < 128 &&
                   !(j + lit + 2 < len && line[size_t(j + lit)][c] == line[size_t(j + lit + 1)][c] &&
                     line[size_t(j + lit)][c] == line[size_t(j + lit + 2)][c]))
                ++lit;
            out += char(lit);
            for (int i = 0; i < lit; ++i) out += char(line[size_t(j + i)][c]);
            j += lit;
        }
    }
}

/// Old-style RLE: a pixel, then (1,1,1,k) markers repeating it k·256^s times.
void appendOldRle(std::string& out, const std::vector<Rgbe>& line) {
    size_t j = 0;
    while (j < line.size()) {
        size_t run = 1;
        while (j + run < line.size() && line[j + run] == line[j]) ++run;
        appendFlat(out, {line[j]});
        for (size_t rest = run - 1, shift = 0; rest > 0; rest >>= 8, shift += 8)
            out += char(1), out += char(1), out += char(1), out += char(rest & 255);
        j += run;
    }
}

struct Encoded {
    std::string bytes;
    std::vector<size_t> scanlineOffsets;
};

/// A whole file: \p header lines, then the resolution line and \p scanlines.
Encoded encodeFile(const std::vector<std::vector<Rgbe>>& scanlines, const std::string& resolution, Scan scan,
                   const std::string& header = "FORMAT=32-bit_rle_rgbe\n") {
    Encoded e;
    e.bytes = "#?RADIANCE\n# made by envyLight's tests\n" + header + "\n" + resolution + "\n";
    for (const auto& line : scanlines) {
        e.scanlineOffsets.push_back(e.bytes.size());
        if (scan == Scan::Flat) appendFlat(e.bytes, line);
        if (scan == Scan::NewRle) appendNewRle(e.bytes, line);
        if (scan == Scan::OldRle) appendOldRle(e.bytes, line);
    }
    return e;
}

/// Rows top to bottom (the usual "-Y H +X W").
std::vector<std::vector<Rgbe>> rowsOf(const ImageRgb& img) {
    std::vector<std::vector<Rgbe>> rows(size_t(img.height));
    for (int y = 0; y < img.height; ++y)
        for (int x = 0; x < img.width; ++x) rows[size_t(y)].push_back(encode(img.at(x, y)));
    return rows;
}

std::string standardResolution(const ImageRgb& img) {
    return "-Y " + std::to_string(img.height) + " +X " + std::to_string(img.width);
}

void save(const std::string& path, const std::string& bytes) {
    test::writeBytes(path, std::vector<char>(bytes.begin(), bytes.end()));
}

/// An image with runs (for the RLE paths), gradients and an HDR range.
ImageRgb testImage(int w, int h, unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    ImageRgb img(w, h);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            if (x % 7 < 4)
                img.at(x, y) = Rgb(0.25f * float(y + 1), 0.5f, 2.0f);  // runs
            else
                img.at(x, y) = Rgb(u(rng), u(rng), u(rng)) * std::exp2(float(x % 20) - 6.0f);
        }
    img.at(0, 0) = Rgb(0.0f);  // exact zero: exponent 0
    return img;
}

void expectDecodes(const ImageRgb& got, const ImageRgb& original, float exposure = 1.0f) {
    ASSERT_EQ(got.width, original.width);
    ASSERT_EQ(got.height, original.height);
    for (int y = 0; y < got.height; ++y)
        for (int x = 0; x < got.width; ++x) {
            const Rgb& o = original.at(x, y);
            const Rgb expected = decode(encode(o)) / exposure;
            const float maxc = std::max({o.r, o.g, o.b}) / exposure;
            for (int c = 0; c < 3; ++c) {
                ASSERT_FLOAT_EQ(got.at(x, y)[c], expected[c]) << x << "," << y << " channel " << c;
                // RGBE keeps 8 bits relative to the largest component (mantissa ≥ 128), and
                // decoding at the interval's centre errs by at most half a step: 1/256 of it
                // (plus float rounding).
                ASSERT_NEAR(got.at(x, y)[c], o[c] / exposure, maxc * kRgbeTol) << x << "," << y;
            }
        }
}

std::string errorOf(const std::function<void()>& f) {
    try {
        f();
    } catch (const Error& e) {
        return e.what();
    }
    return "(no error)";
}

TEST(HdrIo, ReadsEveryScanlineEncoding) {
    TempDir dir;
    const ImageRgb img = testImage(37, 5, 1);
    for (Scan scan : {Scan::Flat, Scan::NewRle, Scan::OldRle}) {
        const std::string path = dir.file("img" + std::to_string(int(scan)) + ".hdr");
        save(path, encodeFile(rowsOf(img), standardResolution(img), scan).bytes);
        expectDecodes(readHdr(path), img);
    }
}

TEST(HdrIo, NarrowImagesAreFlatAndLongOldStyleRunsShiftByEightBits) {
    TempDir dir;
    const ImageRgb narrow = testImage(5, 3, 2);  // < 8 pixels: never new-style RLE
    save(dir.file("n.hdr"), encodeFile(rowsOf(narrow), standardResolution(narrow), Scan::Flat).bytes);
    expectDecodes(readHdr(dir.file("n.hdr")), narrow);

    ImageRgb wide(301, 2, Rgb(0.75f, 0.5f, 0.25f));  // a run of 300 = markers 44 and 1<<8
    wide.at(300, 1) = Rgb(3.0f);
    save(dir.file("w.hdr"), encodeFile(rowsOf(wide), standardResolution(wide), Scan::OldRle).bytes);
    expectDecodes(readHdr(dir.file("w.hdr")), wide);
}

TEST(HdrIo, AgreesWithStbImage) {
    TempDir dir;
    const ImageRgb img = testImage(40, 9, 3);
    const std::string path = dir.file("stb.hdr");
    save(path, encodeFile(rowsOf(img), standardResolution(img), Scan::NewRle).bytes);
    int w = 0, h = 0, n = 0;
    float* ref = stbi_loadf(path.c_str(), &w, &h, &n, 3);
    ASSERT_NE(ref, nullptr) << stbi_failure_reason();
    const ImageRgb got = readHdr(path);
    ASSERT_EQ(w, got.width);
    ASSERT_EQ(h, got.height);
    for (size_t i = 0; i < got.pixels.size(); ++i) {
        const Rgb r(ref[3 * i], ref[3 * i + 1], ref[3 * i + 2]);
        const float tol = std::max({r.r, r.g, r.b}) / 128.0f;  // stb decodes m·2^(e−136), we (m+½)·2^(e−136)
        for (int c = 0; c < 3; ++c) ASSERT_NEAR(got.pixels[i][c], r[c], tol) << i;
    }
    stbi_image_free(ref);
}

TEST(HdrIo, ReadsFilesWrittenByStbImageWrite) {
    // stb's encoder is independent of ours: its own RLE, truncated mantissas.
    TempDir dir;
    const ImageRgb img = testImage(64, 7, 10);
    std::vector<float> flat;
    for (const Rgb& p : img.pixels) flat.insert(flat.end(), {p.r, p.g, p.b});
    ASSERT_TRUE(stbi_write_hdr(dir.file("stbw.hdr").c_str(), img.width, img.height, 3, flat.data()));
    const ImageRgb got = readHdr(dir.file("stbw.hdr"));
    ASSERT_EQ(got.width, 64);
    ASSERT_EQ(got.height, 7);
    for (size_t i = 0; i < got.pixels.size(); ++i) {
        const Rgb& o = img.pixels[i];
        for (int c = 0; c < 3; ++c)
            ASSERT_NEAR(got.pixels[i][c], o[c], std::max({o.r, o.g, o.b}) * kRgbeTol) << i;
    }
}

TEST(HdrIo, ExposureAndColorCorrectionAreDivided) {
    TempDir dir;
    const ImageRgb img = testImage(12, 2, 4);
    save(dir.file("e.hdr"),
         encodeFile(rowsOf(img), standardResolution(img), Scan::NewRle,
                    "FORMAT=32-bit_rle_rgbe\nEXPOSURE=2\nSOFTWARE=test\nEXPOSURE= 1.5\npfilt -x 512 in.hdr\n")
             .bytes);
    expectDecodes(readHdr(dir.file("e.hdr")), img, 3.0f);
    EXPECT_DOUBLE_EQ(probeHdr(dir.file("e.hdr")).exposure, 3.0);

    save(dir.file("c.hdr"),
         encodeFile(rowsOf(img), standardResolution(img), Scan::Flat, "COLORCORR=1 2 4\n").bytes);
    const ImageRgb cc = readHdr(dir.file("c.hdr"));
    for (size_t i = 0; i < cc.pixels.size(); ++i) {
        const Rgb d = decode(encode(img.pixels[i]));
        ASSERT_FLOAT_EQ(cc.pixels[i].g, d.g / 2.0f);
        ASSERT_FLOAT_EQ(cc.pixels[i].b, d.b / 4.0f);
    }
}

TEST(HdrIo, HandWrittenOrientationsPlacePixelsRadiancesWay) {
    TempDir dir;
    // Pixels numbered 1..6 in file order; the value is the mantissa of red.
    std::vector<std::vector<Rgbe>> lines;
    for (int s = 0; s < 3; ++s) {
        lines.emplace_back();
        for (int i = 0; i < 2; ++i) lines.back().push_back({uint8_t(2 * s + i + 1), 0, 0, 128});
    }
    auto order = [&](const std::string& res) {
        save(dir.file("o.hdr"), encodeFile(lines, res, Scan::Flat).bytes);
        const ImageRgb img = readHdr(dir.file("o.hdr"));
        std::string s;
        for (int y = 0; y < img.height; ++y) {
            for (int x = 0; x < img.width; ++x) s += char('0' + int(img.at(x, y).r * 256.0f));
            s += '/';
        }
        return s;
    };
    EXPECT_EQ(order("-Y 3 +X 2"), "12/34/56/");  // top row first, left to right
    EXPECT_EQ(order("+Y 3 +X 2"), "56/34/12/");  // bottom row first
    EXPECT_EQ(order("-Y 3 -X 2"), "21/43/65/");  // right to left
    EXPECT_EQ(order("+X 3 -Y 2"), "135/246/");   // columns left to right, each top to bottom
    EXPECT_EQ(order("-X 3 +Y 2"), "642/531/");   // columns right to left, each bottom to top
}

TEST(HdrIo, AllEightOrientationsGiveTheSameImage) {
    TempDir dir;
    const ImageRgb img = testImage(9, 4, 5);
    const int W = img.width, H = img.height;
    for (const bool yMajor : {true, false})
        for (const int majorSign : {-1, 1})
            for (const int minorSign : {-1, 1}) {
                // "+" means the coordinate grows along the file (Y grows upwards, X rightwards).
                const int majorN = yMajor ? H : W, minorN = yMajor ? W : H;
                std::vector<std::vector<Rgbe>> lines{size_t(majorN)};
                for (int s = 0; s < majorN; ++s)
                    for (int i = 0; i < minorN; ++i) {
                        const int a = majorSign > 0 ? s : majorN - 1 - s,
                                  b = minorSign > 0 ? i : minorN - 1 - i;
                        const int x = yMajor ? b : a, yUp = yMajor ? a : b;
                        lines[size_t(s)].push_back(encode(img.at(x, H - 1 - yUp)));
                    }
                auto axis = [](int sign, char a, int n) {
                    return std::string(sign > 0 ? "+" : "-") + a + " " + std::to_string(n);
                };
                const std::string res = yMajor ? axis(majorSign, 'Y', H) + " " + axis(minorSign, 'X', W)
                                               : axis(majorSign, 'X', W) + " " + axis(minorSign, 'Y', H);
                save(dir.file("o.hdr"), encodeFile(lines, res, Scan::NewRle).bytes);
                SCOPED_TRACE(res);
                expectDecodes(readHdr(dir.file("o.hdr")), img);
                EXPECT_EQ(probeHdr(dir.file("o.hdr")).resolution, res);
            }
}

TEST(HdrIo, PrimariesOtherThanRec709AreConverted) {
    TempDir dir;
    const ImageRgb img = testImage(8, 2, 6);
    save(dir.file("p709.hdr"), encodeFile(rowsOf(img), standardResolution(img), Scan::Flat,
                                          "PRIMARIES=0.640 0.330 0.300 0.600 0.150 0.060 0.3127 0.3290\n")
                                   .bytes);
    expectDecodes(readHdr(dir.file("p709.hdr")), img);  // Rec.709: untouched

    save(dir.file("rad.hdr"), encodeFile(rowsOf(img), standardResolution(img), Scan::Flat,
                                         "PRIMARIES=0.640 0.330 0.290 0.600 0.150 0.060 0.3333 0.3333\n")
                                  .bytes);
    Chromaticities radiance;  // Radiance's own default primaries, equal-energy white
    radiance.green = {0.290, 0.600};
    radiance.white = {0.3333, 0.3333};
    const glm::mat3 m(rgbToRec709(radiance));
    const ImageRgb got = readHdr(dir.file("rad.hdr"));
    EXPECT_TRUE(probeHdr(dir.file("rad.hdr")).hasPrimaries);
    for (size_t i = 0; i < got.pixels.size(); ++i) {
        const Rgb e = m * decode(encode(img.pixels[i]));
        for (int c = 0; c < 3; ++c)
            ASSERT_NEAR(got.pixels[i][c], e[c], 1e-6f * std::max(1.0f, std::abs(e[c])));
    }
    // White stays white (the adaptation maps E to D65), so it is not a no-op.
    const Rgb white = m * Rgb(1.0f);
    EXPECT_NEAR(white.r, 1.0f, 1e-3f);
    EXPECT_NEAR(white.b, 1.0f, 1e-3f);
    EXPECT_GT(std::abs((m * Rgb(0, 1, 0)).r), 0.01f);
}

TEST(HdrIo, HeaderErrorsNameTheLine) {
    TempDir dir;
    const ImageRgb img = testImage(8, 2, 7);
    const std::string p = dir.file("bad.hdr");
    auto err = [&](const std::string& header, const std::string& res = "-Y 2 +X 8") {
        save(p, encodeFile(rowsOf(img), res, Scan::Flat, header).bytes);
        return errorOf([&] { readHdr(p); });
    };
    // Line 1 is the magic, line 2 the tests' comment.
    EXPECT_EQ(err("FORMAT=32-bit_rle_xyze\n"), p + ": bad header line 3: FORMAT=32-bit_rle_xyze (CIE XYZ "
                                                   "pixels) is not supported; convert the file to RGBE");
    EXPECT_EQ(err("FORMAT=48-bit\n"),
              p + ": bad header line 3: unknown FORMAT=48-bit (expected 32-bit_rle_rgbe)");
    EXPECT_EQ(err("FORMAT=32-bit_rle_rgbe\nEXPOSURE=-1\n"),
              p + ": bad header line 4: EXPOSURE must be a positive number, not \"-1\"");
    EXPECT_EQ(err("COLORCORR=1 2\n"),
              p + ": bad header line 3: COLORCORR must be three positive numbers, not \"1 2\"");
    EXPECT_EQ(err("", "Y 2 X 8"),
              p + ": bad resolution line 4: \"Y 2 X 8\" (expected e.g. \"-Y 512 +X 1024\")");
    EXPECT_EQ(err("", "-Y 2 -Y 8"),
              p + ": bad resolution line 4: \"-Y 2 -Y 8\" (expected e.g. \"-Y 512 +X 1024\")");
    save(p, "P6\n2 2\n255\n");
    EXPECT_EQ(errorOf([&] { readHdr(p); }),
              p + ": not a Radiance HDR file (it does not start with \"#?RADIANCE\")");
    save(p, "#?RGBE\nFORMAT=32-bit_rle_rgbe\n");
    EXPECT_EQ(errorOf([&] { readHdr(p); }),
              p + ": truncated header (no blank line and resolution line after it)");
    EXPECT_EQ(errorOf([&] { readHdr(dir.file("none.hdr")); }),
              dir.file("none.hdr") + ": cannot open (No such file or directory)");
}

TEST(HdrIo, TruncatedAndCorruptScanlinesNameTheRow) {
    TempDir dir;
    const ImageRgb img = testImage(20, 6, 8);
    const std::string p = dir.file("t.hdr");
    for (Scan scan : {Scan::Flat, Scan::NewRle, Scan::OldRle}) {
        const Encoded e = encodeFile(rowsOf(img), standardResolution(img), scan);
        save(p, e.bytes.substr(0, e.scanlineOffsets[3] + 5));
        EXPECT_EQ(errorOf([&] { readHdr(p); }), p + ": truncated scanline at row 3") << int(scan);
    }
    Encoded e = encodeFile(rowsOf(img), standardResolution(img), Scan::NewRle);
    e.bytes[e.scanlineOffsets[2] + 3] = 19;  // the RLE marker's length: 19 instead of 20
    save(p, e.bytes);
    EXPECT_EQ(errorOf([&] { readHdr(p); }),
              p + ": corrupt scanline at row 2: run-length scanline of 19 pixels, expected 20");
    e = encodeFile(rowsOf(img), standardResolution(img), Scan::NewRle);
    e.bytes[e.scanlineOffsets[1] + 4] = char(128 + 21);  // a run longer than the scanline
    save(p, e.bytes);
    EXPECT_EQ(errorOf([&] { readHdr(p); }), p + ": corrupt scanline at row 1: a run overflows the scanline");
}

TEST(HdrIo, ReadImageDispatchesOnMagicBytes) {
    TempDir dir;
    const ImageRgb img = testImage(10, 3, 9);
    save(dir.file("a.exr"),
         encodeFile(rowsOf(img), standardResolution(img), Scan::NewRle).bytes);  // misnamed
    EnvmapLayout layout = EnvmapLayout::Cube;
    expectDecodes(readImage(dir.file("a.exr"), &layout), img);
    EXPECT_EQ(layout, EnvmapLayout::None);
    save(dir.file("x.img"), "hello");
    EXPECT_EQ(errorOf([&] { readImage(dir.file("x.img")); }),
              dir.file("x.img") + ": not an OpenEXR or Radiance HDR image");
    // Neither signature, but named .hdr: the Radiance reader's own diagnosis.
    save(dir.file("x.hdr"), "hello");
    EXPECT_EQ(errorOf([&] { readImage(dir.file("x.hdr")); }),
              dir.file("x.hdr") + ": not a Radiance HDR file (it does not start with \"#?RADIANCE\")");
}

}  // namespace
}  // namespace envy
