// Tests for core/image/png_io.h: PNGs written here are read back with stb_image (an
// independent decoder) and compared byte for byte.
#include "core/image/png_io.h"

#include <gtest/gtest.h>
#include <stb_image.h>  // Debian's libstb holds the implementation

#include <cmath>
#include <functional>

#include "core/image/ocio_display.h"
#include "core/util/error.h"
#include "temp_dir.h"

namespace envy {
namespace {

std::vector<uint8_t> readPng(const std::string& path, int& w, int& h) {
    int n = 0;
    uint8_t* data = stbi_load(path.c_str(), &w, &h, &n, 0);
    if (!data) return {};
    EXPECT_EQ(n, 3);
    std::vector<uint8_t> out(data, data + size_t(w) * size_t(h) * size_t(n));
    stbi_image_free(data);
    return out;
}

std::string errorOf(const std::function<void()>& f) {
    try {
        f();
    } catch (const Error& e) {
        return e.what();
    }
    return "(no error)";
}

TEST(PngIo, Png8RoundTripsExactly) {
    test::TempDir dir;
    std::vector<uint8_t> rgb(5 * 3 * 3);
    for (size_t i = 0; i < rgb.size(); ++i) rgb[i] = uint8_t(i * 37 % 256);
    writePng8(dir.file("a.png"), 5, 3, rgb.data());
    int w = 0, h = 0;
    EXPECT_EQ(readPng(dir.file("a.png"), w, h), rgb);
    EXPECT_EQ(w, 5);
    EXPECT_EQ(h, 3);
    EXPECT_EQ(dir.list(), std::vector<std::string>{"a.png"});
}

TEST(PngIo, LinearImageGoesThroughTheDisplayTransform) {
    test::TempDir dir;
    DisplaySettings s;
    s.config = std::string(ENVY_SOURCE_DIR) + "/config/ocio/config.ocio";
    const DisplayTransform srgb(s);
    ImageRgb img(4, 2);
    img.pixels = {Rgb(0.0f),    Rgb(0.18f),      Rgb(1.0f),        Rgb(4.0f),
                  Rgb(1, 0, 0), Rgb(0, 0.5f, 0), Rgb(0, 0, 0.01f), Rgb(0.002f)};
    writePng(dir.file("lin.png"), img, srgb);
    int w = 0, h = 0;
    const std::vector<uint8_t> got = readPng(dir.file("lin.png"), w, h);
    ASSERT_EQ(got.size(), 24u);
    for (size_t i = 0; i < img.pixels.size(); ++i)
        for (int c = 0; c < 3; ++c) {
            const double v = std::min(1.0, double(img.pixels[i][c]));
            const double e = v <= 0.0031308 ? 12.92 * v : 1.055 * std::pow(v, 1.0 / 2.4) - 0.055;
            EXPECT_EQ(got[3 * i + size_t(c)], uint8_t(std::lround(255.0 * e))) << i << " " << c;
        }
}

TEST(PngIo, ErrorsNameTheFile) {
    test::TempDir dir;
    const uint8_t px[3] = {1, 2, 3};
    const std::string missing = dir.file("nodir/x.png");
    EXPECT_EQ(errorOf([&] { writePng8(missing, 1, 1, px); }),
              missing + ": cannot write (No such file or directory)");
    EXPECT_EQ(errorOf([&] { writePng8(dir.file("e.png"), 0, 1, px); }),
              dir.file("e.png") + ": cannot write an empty image");
    DisplaySettings s;
    s.config = std::string(ENVY_SOURCE_DIR) + "/config/ocio/config.ocio";
    EXPECT_EQ(errorOf([&] { writePng(dir.file("e.png"), ImageRgb(), DisplayTransform(s)); }),
              dir.file("e.png") + ": cannot write an empty image");
    EXPECT_TRUE(dir.list().empty());
}

}  // namespace
}  // namespace envy
