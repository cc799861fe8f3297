// Tests for core/image/exr_io.h. Files with unusual layouts (RGBA, B/G/R, tiled, offset data
// windows, layers, luminance, multi-part, uint) are written with OpenEXR's own API, so the
// reader is checked against files it did not write itself.
#include "core/image/exr_io.h"

#include <OpenColorIO/OpenColorIO.h>
#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfMultiPartOutputFile.h>
#include <OpenEXR/ImfOutputFile.h>
#include <OpenEXR/ImfOutputPart.h>
#include <OpenEXR/ImfPartType.h>
#include <OpenEXR/ImfRgbaFile.h>
#include <OpenEXR/ImfStandardAttributes.h>
#include <OpenEXR/ImfTiledOutputFile.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <random>

#include "core/util/error.h"
#include "temp_dir.h"

namespace envy {
namespace {

using test::TempDir;

/// Channel name → w·h values, row-major over the data window.
using Planes = std::map<std::string, std::vector<float>>;

ImageRgb randomImage(int w, int h, float lo, float hi, unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(lo, hi);
    ImageRgb img(w, h);
    for (Rgb& p : img.pixels) p = Rgb(u(rng), u(rng), u(rng));
    return img;
}

Planes planesOf(const ImageRgb& img, const std::string& prefix = "") {
    Planes p;
    for (int c = 0; c < 3; ++c) {
        auto& v = p[prefix + std::string(1, "RGB"[c])];
        for (const Rgb& px : img.pixels) v.push_back(px[c]);
    }
    return p;
}

/// Converted copies of planes for half and uint channels (OpenEXR's writer wants the frame
/// buffer's type to match the file's).
struct Converted {
    std::map<std::string, std::vector<uint32_t>> uints;
    std::map<std::string, std::vector<half>> halves;
};

/// Fills a frame buffer with one slice per channel of \p header from \p planes.
Imf::FrameBuffer frameBuffer(const Imf::Header& header, Planes& planes, Converted& conv) {
    const Imath::Box2i dw = header.dataWindow();
    const size_t w = size_t(dw.max.x - dw.min.x + 1);
    Imf::FrameBuffer fb;
    for (auto it = header.channels().begin(); it != header.channels().end(); ++it) {
        std::vector<float>& v = planes.at(it.name());
        if (it.channel().type == Imf::HALF) {
            auto& hv = conv.halves[it.name()];
            for (float f : v) hv.push_back(half(f));
            fb.insert(it.name(), Imf::Slice::Make(Imf::HALF, hv.data(), dw, sizeof(half), w * sizeof(half)));
        } else if (it.channel().type == Imf::UINT) {
            auto& u = conv.uints[it.name()];
            for (float f : v) u.push_back(uint32_t(f));
            fb.insert(it.name(),
                      Imf::Slice::Make(Imf::UINT, u.data(), dw, sizeof(uint32_t), w * sizeof(uint32_t)));
        } else {
            fb.insert(it.name(),
                      Imf::Slice::Make(Imf::FLOAT, v.data(), dw, sizeof(float), w * sizeof(float)));
        }
    }
    return fb;
}

void writeRaw(const std::string& path, const Imf::Header& header, Planes planes) {
    Converted conv;
    Imf::FrameBuffer fb = frameBuffer(header, planes, conv);
    Imf::OutputFile out(path.c_str(), header);
    out.setFrameBuffer(fb);
    out.writePixels(header.dataWindow().max.y - header.dataWindow().min.y + 1);
}

void writeTiled(const std::string& path, Imf::Header header, Planes planes) {
    header.setTileDescription(Imf::TileDescription(4, 4, Imf::ONE_LEVEL));
    Converted conv;
    Imf::FrameBuffer fb = frameBuffer(header, planes, conv);
    Imf::TiledOutputFile out(path.c_str(), header);
    out.setFrameBuffer(fb);
    out.writeTiles(0, out.numXTiles() - 1, 0, out.numYTiles() - 1);
}

Imf::Header headerWith(int w, int h, std::initializer_list<std::pair<const char*, Imf::PixelType>> channels) {
    Imf::Header header(w, h);
    for (const auto& [name, type] : channels) header.channels().insert(name, Imf::Channel(type));
    return header;
}

void expectImagesEqual(const ImageRgb& a, const ImageRgb& b, float tol = 0.0f) {
    ASSERT_EQ(a.width, b.width);
    ASSERT_EQ(a.height, b.height);
    for (int y = 0; y < a.height; ++y)
        for (int x = 0; x < a.width; ++x)
            for (int c = 0; c < 3; ++c)
                ASSERT_NEAR(a.at(x, y)[c], b.at(x, y)[c], tol * std::max(1.0f, std::abs(b.at(x, y)[c])))
                    << "pixel (" << x << ", " << y << ") channel " << c;
}

std::string errorOf(const std::function<void()>& f) {
    try {
        f();
    } catch (const Error& e) {
        return e.what();
    }
    return "(no error)";
}

TEST(ExrIo, FloatRoundTripIsExact) {
    TempDir dir;
    const ImageRgb img = randomImage(7, 5, -2.0f, 1e5f, 1);
    writeExr(dir.file("a.exr"), img, EnvmapLayout::None, ExrPixelType::Float);
    EnvmapLayout layout = EnvmapLayout::Cube;
    expectImagesEqual(readExr(dir.file("a.exr"), &layout), img);
    EXPECT_EQ(layout, EnvmapLayout::None);
    EXPECT_EQ(dir.list(), std::vector<std::string>{"a.exr"});  // the temporary file was renamed
}

TEST(ExrIo, HalfRoundTripRoundsToNearestHalfAndClampsOverflow) {
    TempDir dir;
    ImageRgb img = randomImage(6, 3, 0.0f, 60000.0f, 2);
    img.at(0, 0) = Rgb(1e6f, -1e6f, 65504.0f);  // beyond half's range: clamped, never infinite
    writeExr(dir.file("h.exr"), img, EnvmapLayout::None, ExrPixelType::Half, ExrCompression::Piz);
    const ImageRgb back = readExr(dir.file("h.exr"));
    ImageRgb expected = img;
    for (Rgb& p : expected.pixels)
        for (int c = 0; c < 3; ++c) p[c] = float(half(std::clamp(p[c], -65504.0f, 65504.0f)));
    expectImagesEqual(back, expected);
    EXPECT_EQ(back.at(0, 0), Rgb(65504.0f, -65504.0f, 65504.0f));
    const ExrInfo info = probeExr(dir.file("h.exr"));
    EXPECT_EQ(info.compression, "piz");
    ASSERT_EQ(info.channels.size(), 3u);
    EXPECT_EQ(info.channels[0].name, "B");  // OpenEXR lists channels by name
    EXPECT_EQ(info.channels[0].type, "half");
}

TEST(ExrIo, EnvmapAttributeRoundTrips) {
    TempDir dir;
    EnvmapLayout layout = EnvmapLayout::None;
    writeExr(dir.file("ll.exr"), randomImage(8, 4, 0, 1, 3), EnvmapLayout::LatLong);
    readExr(dir.file("ll.exr"), &layout);
    EXPECT_EQ(layout, EnvmapLayout::LatLong);
    EXPECT_EQ(probeExr(dir.file("ll.exr")).layout, EnvmapLayout::LatLong);

    writeExr(dir.file("cube.exr"), randomImage(2, 12, 0, 1, 4), EnvmapLayout::Cube);
    readExr(dir.file("cube.exr"), &layout);
    EXPECT_EQ(layout, EnvmapLayout::Cube);
    // What OpenEXR itself reads from the header.
    Imf::RgbaInputFile raw(dir.file("cube.exr").c_str());
    ASSERT_TRUE(Imf::hasEnvmap(raw.header()));
    EXPECT_EQ(Imf::envmap(raw.header()), Imf::ENVMAP_CUBE);

    EXPECT_EQ(errorOf([&] { writeExr(dir.file("bad.exr"), ImageRgb(2, 10), EnvmapLayout::Cube); }),
              dir.file("bad.exr") +
                  ": cannot write a cube map of 2×10 pixels: a cube map is W×6W (six square faces "
                  "stacked vertically)");
}

TEST(ExrIo, ReadsRgbaIgnoringAlpha) {
    TempDir dir;
    const ImageRgb img = randomImage(5, 4, 0, 4, 5);
    Planes p = planesOf(img);
    p["A"] = std::vector<float>(20, 0.5f);
    writeRaw(dir.file("rgba.exr"),
             headerWith(5, 4, {{"R", Imf::HALF}, {"G", Imf::HALF}, {"B", Imf::HALF}, {"A", Imf::HALF}}), p);
    ImageRgb expected = img;
    for (Rgb& px : expected.pixels) px = Rgb(float(half(px.r)), float(half(px.g)), float(half(px.b)));
    expectImagesEqual(readExr(dir.file("rgba.exr")), expected);
}

TEST(ExrIo, ReadsChannelsInsertedBlueGreenRedAsBlenderWritesThem) {
    TempDir dir;
    const ImageRgb img = randomImage(4, 3, 0, 100, 6);
    writeRaw(dir.file("bgr.exr"), headerWith(4, 3, {{"B", Imf::FLOAT}, {"G", Imf::FLOAT}, {"R", Imf::FLOAT}}),
             planesOf(img));
    expectImagesEqual(readExr(dir.file("bgr.exr")), img);
}

TEST(ExrIo, ReadsTiledFiles) {
    TempDir dir;
    const ImageRgb img = randomImage(10, 7, 0, 10, 7);  // 3×2 tiles of 4×4, partial at the edges
    writeTiled(dir.file("tiled.exr"),
               headerWith(10, 7, {{"R", Imf::FLOAT}, {"G", Imf::FLOAT}, {"B", Imf::FLOAT}}), planesOf(img));
    expectImagesEqual(readExr(dir.file("tiled.exr")), img);
    const ExrInfo info = probeExr(dir.file("tiled.exr"));
    EXPECT_TRUE(info.tiled);
    EXPECT_EQ(info.width, 10);
    EXPECT_EQ(info.height, 7);
}

TEST(ExrIo, RespectsDataWindowOrigin) {
    TempDir dir;
    for (const Imath::V2i origin : {Imath::V2i(3, 2), Imath::V2i(-2, -3)}) {
        Imf::Header header = headerWith(10, 10, {{"R", Imf::FLOAT}, {"G", Imf::FLOAT}, {"B", Imf::FLOAT}});
        header.dataWindow() = Imath::Box2i(origin, origin + Imath::V2i(5, 4));  // 6×5
        const ImageRgb img = randomImage(6, 5, 0, 1, 8);
        writeRaw(dir.file("dw.exr"), header, planesOf(img));
        expectImagesEqual(readExr(dir.file("dw.exr")), img);
        writeTiled(dir.file("dwt.exr"), header, planesOf(img));
        expectImagesEqual(readExr(dir.file("dwt.exr")), img);
        const ExrInfo info = probeExr(dir.file("dw.exr"));
        EXPECT_EQ(info.dataX, origin.x);
        EXPECT_EQ(info.dataY, origin.y);
        EXPECT_EQ(info.displayWidth, 10);
    }
}

TEST(ExrIo, LuminanceOnlyIsGrey) {
    TempDir dir;
    Planes p{{"Y", {0.0f, 0.25f, 1.0f, 7.5f, 100.0f, 3.0f}}};
    writeRaw(dir.file("y.exr"), headerWith(3, 2, {{"Y", Imf::FLOAT}}), p);
    const ImageRgb img = readExr(dir.file("y.exr"));
    for (size_t i = 0; i < 6; ++i) EXPECT_EQ(img.pixels[i], Rgb(p["Y"][i])) << i;
}

TEST(ExrIo, LuminanceChromaIsConvertedToRgb) {
    TempDir dir;
    // A constant colour survives chroma subsampling; the only loss is half precision.
    const Rgb colour(0.5f, 0.25f, 0.125f);
    std::vector<Imf::Rgba> px(16 * 8, Imf::Rgba(colour.r, colour.g, colour.b, 1.0f));
    {
        Imf::RgbaOutputFile out(dir.file("yc.exr").c_str(), 16, 8, Imf::WRITE_YC);
        out.setFrameBuffer(px.data(), 1, 16);
        out.writePixels(8);
    }
    const ImageRgb img = readExr(dir.file("yc.exr"));
    ASSERT_EQ(img.width, 16);
    for (const Rgb& p : img.pixels)
        for (int c = 0; c < 3; ++c) ASSERT_NEAR(p[c], colour[c], 0.01f * colour[c]);
}

TEST(ExrIo, ReadsFirstLayerWithRgbWhenThereAreNoBareChannels) {
    TempDir dir;
    const ImageRgb img = randomImage(3, 3, 0, 1, 9);
    Planes p = planesOf(img, "diffuse.");
    p["Z"] = std::vector<float>(9, 5.0f);
    writeRaw(dir.file("layer.exr"),
             headerWith(3, 3,
                        {{"diffuse.R", Imf::FLOAT},
                         {"diffuse.G", Imf::FLOAT},
                         {"diffuse.B", Imf::FLOAT},
                         {"Z", Imf::FLOAT}}),
             p);
    expectImagesEqual(readExr(dir.file("layer.exr")), img);
}

TEST(ExrIo, ConvertsUintChannels) {
    TempDir dir;
    ImageRgb img(4, 2);
    for (size_t i = 0; i < img.pixels.size(); ++i)
        img.pixels[i] = Rgb(float(i), float(10 * i), float(1000 + i));
    writeRaw(dir.file("u.exr"), headerWith(4, 2, {{"R", Imf::UINT}, {"G", Imf::UINT}, {"B", Imf::UINT}}),
             planesOf(img));
    expectImagesEqual(readExr(dir.file("u.exr")), img);
    EXPECT_EQ(probeExr(dir.file("u.exr")).channels[0].type, "uint");
}

TEST(ExrIo, ReadsTheFirstPartWithColourOfAMultiPartFile) {
    TempDir dir;
    const ImageRgb img = randomImage(4, 4, 0, 1, 10);
    Imf::Header depth = headerWith(4, 4, {{"Z", Imf::FLOAT}});
    depth.setName("depth");
    depth.setType(Imf::SCANLINEIMAGE);
    Imf::Header beauty = headerWith(4, 4, {{"R", Imf::FLOAT}, {"G", Imf::FLOAT}, {"B", Imf::FLOAT}});
    beauty.setName("beauty");
    beauty.setType(Imf::SCANLINEIMAGE);
    {
        const Imf::Header headers[] = {depth, beauty};
        Imf::MultiPartOutputFile out(dir.file("mp.exr").c_str(), headers, 2);
        Planes zp{{"Z", std::vector<float>(16, 1.0f)}}, cp = planesOf(img);
        Converted conv;
        Imf::OutputPart part0(out, 0), part1(out, 1);
        part0.setFrameBuffer(frameBuffer(depth, zp, conv));
        part0.writePixels(4);
        part1.setFrameBuffer(frameBuffer(beauty, cp, conv));
        part1.writePixels(4);
    }
    expectImagesEqual(readExr(dir.file("mp.exr")), img);
    EXPECT_EQ(probeExr(dir.file("mp.exr")).parts, 2);
}

TEST(ExrIo, ConvertsAcesPrimariesToRec709) {
    TempDir dir;
    Imf::Header header = headerWith(3, 1, {{"R", Imf::FLOAT}, {"G", Imf::FLOAT}, {"B", Imf::FLOAT}});
    const Imf::Chromaticities ap0(Imath::V2f(0.7347f, 0.2653f), Imath::V2f(0.0f, 1.0f),
                                  Imath::V2f(0.0001f, -0.0770f), Imath::V2f(0.32168f, 0.33767f));
    Imf::addChromaticities(header, ap0);
    ImageRgb aces(3, 1);
    aces.pixels = {Rgb(1, 0, 0), Rgb(0.18f, 0.18f, 0.18f), Rgb(0.1f, 0.5f, 2.0f)};
    writeRaw(dir.file("aces.exr"), header, planesOf(aces));
    const ImageRgb img = readExr(dir.file("aces.exr"));

    // Independent reference: OCIO's built-in AP0 → XYZ D65 (Bradford), then the published
    // IEC 61966-2-1 XYZ → linear sRGB matrix.
    namespace OCIO = OCIO_NAMESPACE;
    auto group = OCIO::GroupTransform::Create();
    auto builtin = OCIO::BuiltinTransform::Create();
    builtin->setStyle("UTILITY - ACES-AP0_to_CIE-XYZ-D65_BFD");
    group->appendTransform(builtin);
    auto toSrgb = OCIO::MatrixTransform::Create();
    const double m[16] = {3.2409699419,
                          -1.5373831776,
                          -0.4986107603,
                          0,
                          -0.9692436363,
                          1.8759675015,
                          0.0415550574,
                          0,
                          0.0556300797,
                          -0.2039769589,
                          1.0569715142,
                          0,
                          0,
                          0,
                          0,
                          1};
    toSrgb->setMatrix(m);
    group->appendTransform(toSrgb);
    auto cpu = OCIO::Config::CreateRaw()->getProcessor(group)->getDefaultCPUProcessor();
    for (size_t i = 0; i < 3; ++i) {
        float ref[3] = {aces.pixels[i].r, aces.pixels[i].g, aces.pixels[i].b};
        cpu->applyRGB(ref);
        for (int c = 0; c < 3; ++c)
            EXPECT_NEAR(img.pixels[i][c], ref[c], 2e-4f * std::max(1.0f, std::abs(ref[c]))) << i << c;
    }
    EXPECT_EQ(probeExr(dir.file("aces.exr")).primaries,
              "r(0.7347,0.2653) g(0.0000,1.0000) b(0.0001,-0.0770) w(0.3217,0.3377)");
}

TEST(ExrIo, NoColourChannelsListsWhatThereIs) {
    TempDir dir;
    writeRaw(dir.file("z.exr"), headerWith(2, 2, {{"Z", Imf::FLOAT}, {"A", Imf::HALF}}),
             Planes{{"Z", std::vector<float>(4, 1.0f)}, {"A", std::vector<float>(4, 1.0f)}});
    EXPECT_EQ(errorOf([&] { readExr(dir.file("z.exr")); }),
              dir.file("z.exr") + ": has no R, G, B or Y channels; it has: A, Z");
}

TEST(ExrIo, TruncatedFileIsReported) {
    TempDir dir;
    const std::string path = dir.file("t.exr");
    writeExr(path, randomImage(64, 64, 0, 1, 11), EnvmapLayout::None, ExrPixelType::Float);  // 4 ZIP chunks
    const std::vector<char> bytes = test::readBytes(path);
    // Cut inside the last chunk, in the middle, and inside the offset table.
    for (const size_t keep : {bytes.size() - 1, bytes.size() / 2, size_t(400)}) {
        test::writeBytes(path, std::vector<char>(bytes.begin(), bytes.begin() + std::ptrdiff_t(keep)));
        const std::string msg = errorOf([&] { readExr(path); });
        EXPECT_EQ(msg.rfind(path + ": truncated or corrupt EXR file (", 0), 0u) << keep << ": " << msg;
    }

    // A valid magic number followed by garbage: the header itself is broken.
    test::writeBytes(path, {0x76, 0x2f, 0x31, 0x01, 2, 0, 0, 0, 'x', 'y', 'z'});
    const std::string header = errorOf([&] { probeExr(path); });
    EXPECT_EQ(header.rfind(path + ": truncated or corrupt EXR file (", 0), 0u) << header;
}

TEST(ExrIo, NonExrAndMissingFilesAreReported) {
    TempDir dir;
    test::writeBytes(dir.file("text.exr"), {'h', 'e', 'l', 'l', 'o'});
    EXPECT_EQ(errorOf([&] { readExr(dir.file("text.exr")); }),
              dir.file("text.exr") + ": not an OpenEXR file (wrong magic number)");
    test::writeBytes(dir.file("empty.exr"), {});
    EXPECT_EQ(errorOf([&] { readExr(dir.file("empty.exr")); }),
              dir.file("empty.exr") + ": not an OpenEXR file (the file is empty)");
    EXPECT_EQ(errorOf([&] { readExr(dir.file("missing.exr")); }),
              dir.file("missing.exr") + ": cannot open (No such file or directory)");
    EXPECT_EQ(errorOf([&] { probeExr(dir.file("missing.exr")); }),
              dir.file("missing.exr") + ": cannot open (No such file or directory)");
}

TEST(ExrIo, NonFinitePixelsAreRejectedWithTheFirstOneAndACount) {
    TempDir dir;
    ImageRgb img = randomImage(5, 3, 0, 1, 12);
    img.at(3, 1).g = std::numeric_limits<float>::quiet_NaN();
    img.at(0, 2).r = std::numeric_limits<float>::infinity();
    writeRaw(dir.file("nan.exr"), headerWith(5, 3, {{"R", Imf::FLOAT}, {"G", Imf::FLOAT}, {"B", Imf::FLOAT}}),
             planesOf(img));
    EXPECT_EQ(errorOf([&] { readExr(dir.file("nan.exr")); }),
              dir.file("nan.exr") +
                  ": pixel (3, 1) is NaN (2 pixels are NaN or infinite); environment maps must hold "
                  "finite radiance");
    EXPECT_EQ(
        errorOf([&] { writeExr(dir.file("out.exr"), img, EnvmapLayout::None); }),
        dir.file("out.exr") + ": pixel (3, 1) is NaN (2 pixels are NaN or infinite); refusing to write it");
    img.at(3, 1).g = 0.0f;
    EXPECT_EQ(errorOf([&] { writeExr(dir.file("out.exr"), img, EnvmapLayout::None); }),
              dir.file("out.exr") +
                  ": pixel (0, 2) is infinite (1 pixel is NaN or infinite); refusing to write it");
    EXPECT_FALSE(std::filesystem::exists(dir.file("out.exr")));
}

TEST(ExrIo, UnwritableDestinationIsReportedAndLeavesNothing) {
    TempDir dir;
    const std::string path = dir.file("no/such/dir/out.exr");
    EXPECT_EQ(errorOf([&] { writeExr(path, ImageRgb(2, 1), EnvmapLayout::None); }),
              path + ": cannot write (No such file or directory)");
    EXPECT_EQ(errorOf([&] { writeExr(dir.file("e.exr"), ImageRgb(), EnvmapLayout::None); }),
              dir.file("e.exr") + ": cannot write an empty image");
    EXPECT_TRUE(dir.list().empty());
}

TEST(ExrIo, OverwritesAnExistingFile) {
    TempDir dir;
    writeExr(dir.file("o.exr"), ImageRgb(2, 2, Rgb(1.0f)), EnvmapLayout::None);
    writeExr(dir.file("o.exr"), ImageRgb(3, 1, Rgb(2.0f)), EnvmapLayout::None);
    expectImagesEqual(readExr(dir.file("o.exr")), ImageRgb(3, 1, Rgb(2.0f)));
    EXPECT_EQ(dir.list(), std::vector<std::string>{"o.exr"});
}

TEST(ExrIo, CompressionNames) {
    for (int i = 0; i <= int(ExrCompression::Dwab); ++i) {
        const ExrCompression c = ExrCompression(i);
        EXPECT_EQ(parseExrCompression(exrCompressionName(c)), c);
    }
    EXPECT_EQ(parseExrCompression("DWAA"), ExrCompression::Dwaa);
    EXPECT_EQ(parseExrCompression("lzw"), std::nullopt);
    TempDir dir;
    writeExr(dir.file("d.exr"), randomImage(40, 20, 0, 1, 13), EnvmapLayout::LatLong, ExrPixelType::Half,
             ExrCompression::Dwab);
    EXPECT_EQ(probeExr(dir.file("d.exr")).compression, "dwab");
}

TEST(ExrIo, ReadsBlenderSampleLikeOpenExrsRgbaInterface) {
    const std::string path = std::string(ENVY_SAMPLES_DIR) + "/hdri/sunset.exr";
    if (!std::filesystem::exists(path)) GTEST_SKIP() << path << " not found (run scripts/fetch-samples.sh)";
    const ExrInfo info = probeExr(path);
    EXPECT_EQ(info.width, 1024);
    EXPECT_EQ(info.height, 512);
    EnvmapLayout layout;
    const ImageRgb img = readExr(path, &layout);
    EXPECT_EQ(layout, info.layout);
    // Independent read through OpenEXR's RGBA interface (half precision).
    Imf::RgbaInputFile ref(path.c_str());
    std::vector<Imf::Rgba> px(1024 * 512);
    ref.setFrameBuffer(px.data(), 1, 1024);
    ref.readPixels(0, 511);
    for (size_t i = 0; i < px.size(); i += 97)
        for (int c = 0; c < 3; ++c) {
            const float r = float(c == 0 ? px[i].r : c == 1 ? px[i].g : px[i].b);
            ASSERT_NEAR(img.pixels[i][c], r, 1e-3f * std::max(1.0f, r)) << i;
        }
}

}  // namespace
}  // namespace envy
