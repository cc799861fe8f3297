#include "core/envmap/envmap_io.h"

#include <ImfEnvmap.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "core/envmap/convert.h"
#include "core/image/exr_io.h"
#include "core/util/error.h"

namespace envy {
namespace {

namespace fs = std::filesystem;

struct TempDir {
    fs::path path;
    TempDir() {
        path = fs::temp_directory_path() / ("envy_envmap_io_" + std::to_string(::getpid()) + "_" +
                                            ::testing::UnitTest::GetInstance()->current_test_info()->name());
        fs::create_directories(path);
    }
    ~TempDir() { fs::remove_all(path); }
    std::string file(const std::string& name) const { return (path / name).string(); }
};

TEST(EnvMapIo, CubeImageLayoutIsOpenExrs) {
    // Imf::CubeMap::pixelPosition is the independent reference for where each face
    // texel sits in the N×6N file image, and Imf::CubeMap::direction for where it points.
    const int n = 4;
    CubeMap m(n);
    for (size_t k = 0; k < m.texelCount(); ++k) m[k] = Rgb(float(k), 0, 0);
    const ImageRgb img = cubeToImage(m);
    const Imath::Box2i dw(Imath::V2i(0, 0), Imath::V2i(n - 1, 6 * n - 1));
    for (int f = 0; f < 6; ++f)
        for (int j = 0; j < n; ++j)
            for (int i = 0; i < n; ++i) {
                const auto face = Imf::CubeMapFace(f);
                const Imath::V2f p = Imf::CubeMap::pixelPosition(face, dw, Imath::V2f(float(i), float(j)));
                EXPECT_EQ(img.at(int(p.x), int(p.y)).r, float(m.index(Face(f), i, j)));
                Imath::V3f d = Imf::CubeMap::direction(face, dw, Imath::V2f(float(i), float(j)));
                d.normalize();
                // Same texel up to OpenEXR's edge-centred vs our cell-centred texels.
                EXPECT_GT(glm::dot(m.direction(m.index(Face(f), i, j)), Vec3(d.x, d.y, d.z)), std::cos(0.8f));
            }
    const CubeMap back = cubeFromImage(img);
    for (size_t k = 0; k < m.texelCount(); ++k) EXPECT_EQ(back[k], m[k]);
}

TEST(EnvMapIo, LatLongDirectionsMatchOpenExr) {
    LatLongMap m(64, 32);
    const Imath::Box2i dw(Imath::V2i(0, 0), Imath::V2i(63, 31));
    for (int y = 1; y < 31; y += 3)
        for (int x = 0; x < 64; x += 5) {
            // OpenEXR maps pixel positions over (W−1, H−1); evaluate it at our cell centres' scaled positions.
            const Imath::V2f p((x + 0.5f) / 64 * 63, (y + 0.5f) / 32 * 31);
            const Imath::V3f d = Imf::LatLongMap::direction(dw, p);
            EXPECT_NEAR(glm::distance(m.direction(x + 0.5f, y + 0.5f), Vec3(d.x, d.y, d.z)), 0, 1e-4);
        }
}

TEST(EnvMapIo, WriteAndReadBackBothLayouts) {
    TempDir tmp;
    CubeMap m(8);
    for (size_t k = 0; k < m.texelCount(); ++k) {
        const Vec3 d = m.direction(k);
        m[k] = Rgb(1 + d.x, 1 + d.y, 1 + d.z);
    }
    writeEnvMap(tmp.file("c.exr"), m, EnvmapLayout::Cube);
    const EnvMapFile c = readEnvMap(tmp.file("c.exr"));
    EXPECT_EQ(c.layout, EnvmapLayout::Cube);
    ASSERT_EQ(c.map.faceRes(), 8);
    for (size_t k = 0; k < m.texelCount(); ++k) EXPECT_NEAR(glm::distance(c.map[k], m[k]), 0, 2e-3);  // half

    writeEnvMap(tmp.file("l.exr"), m, EnvmapLayout::LatLong, 32);
    const EnvMapFile l = readEnvMap(tmp.file("l.exr"), 8);
    EXPECT_EQ(l.layout, EnvmapLayout::LatLong);
    EXPECT_EQ(l.width, 64);
    for (size_t k = 0; k < m.texelCount(); ++k) EXPECT_NEAR(glm::distance(l.map[k], m[k]), 0, 0.05);
}

TEST(EnvMapIo, RejectsImagesThatAreNotEnvironmentMaps) {
    TempDir tmp;
    writeExr(tmp.file("square.exr"), ImageRgb(16, 16, Rgb(1)), EnvmapLayout::None);
    try {
        readEnvMap(tmp.file("square.exr"));
        FAIL() << "expected an error";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("square.exr"), std::string::npos);
        EXPECT_NE(std::string(e.what()).find("neither 2:1 (lat-long) nor 1:6 (cube)"), std::string::npos) << e.what();
    }
    writeExr(tmp.file("wrong.exr"), ImageRgb(30, 16, Rgb(1)), EnvmapLayout::LatLong);
    EXPECT_THROW(readEnvMap(tmp.file("wrong.exr")), Error);
    EXPECT_THROW(readEnvMap(tmp.file("map.png")), Error);
    EXPECT_THROW(readEnvMap(tmp.file("missing.exr")), Error);
}

TEST(EnvMapIo, SunsetSunWhereTheIndependentRendererFoundIt) {
    const std::string path = std::string(ENVY_SAMPLES_DIR) + "/hdri/sunset.exr";
    if (!fs::exists(path)) GTEST_SKIP() << "sample data absent: " << path;
    const EnvMapFile f = readEnvMap(path, 64);
    EXPECT_EQ(f.width, 1024);
    EXPECT_EQ(f.height, 512);
    // DESIGN.md: the sun is low, ≈ (−0.59, 0.06, 0.81).
    const Vec3 sun = glm::normalize(Vec3(-0.59f, 0.06f, 0.81f));
    EXPECT_GT(glm::dot(f.map.brightestDirection(), sun), std::cos(glm::radians(3.0f)));
}

}  // namespace
}  // namespace envy

namespace envy {
namespace {

/// A dim sky (0.5) with a 2×2-texel sun at 2·10⁵ on face +Y: a real sun is above half's 65504.
CubeMap skyWithSun(int n) {
    CubeMap m(n, Rgb(0.5f));
    for (int j = n / 2 - 1; j <= n / 2; ++j)
        for (int i = n / 2 - 1; i <= n / 2; ++i) m.at(Face::PosY, i, j) = Rgb(2e5f, 1.8e5f, 1.5e5f);
    return m;
}

// Issue 12: env maps were written as half floats, clamping the sun: ∫L dω lost 31% (41% as a
// cube) against the 0.5% the conversions keep. Float is written wherever half would clip.
TEST(EnvMapIo, ValuesBeyondHalfAreWrittenAsFloatAndKeepTheIntegral) {
    TempDir dir;
    const CubeMap sun = skyWithSun(16);
    const Rgb truth = sun.integral();
    for (EnvmapLayout layout : {EnvmapLayout::Cube, EnvmapLayout::LatLong}) {
        const std::string file = dir.file(layout == EnvmapLayout::Cube ? "cube.exr" : "latlong.exr");
        const EnvMapWritten w = writeEnvMap(file, sun, layout);
        EXPECT_EQ(w.type, ExrPixelType::Float);
        EXPECT_GT(w.valuesBeyondHalf, 0u);
        if (layout == EnvmapLayout::Cube)  // 4 texels × 3 channels
            EXPECT_EQ(w.note(), "12 values up to 200000 exceed half floats' 65504: written as 32-bit float");
        for (const ExrChannelInfo& c : probeExr(file).channels) EXPECT_EQ(c.type, "float") << c.name;
        // Float: the file holds exactly the image written, the sun included.
        const ImageRgb written = layout == EnvmapLayout::Cube ? cubeToImage(sun) : cubeToLatLong(sun).image();
        EXPECT_EQ(readExr(file).pixels, written.pixels);
    }
    // So ∫L dω survives: exactly as a cube, and as a lat-long within what resampling a 2×2-texel
    // sun costs (clamping to 65504 lost 31% here).
    const Rgb cubeIntegral = loadEnvMap(dir.file("cube.exr")).integral();
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(cubeIntegral[c], truth[c], 1e-5 * truth[c]) << "channel " << c;
    const Rgb latlong = LatLongMap(readExr(dir.file("latlong.exr"))).integral();
    const Rgb latlongTruth = cubeToLatLong(sun).integral();
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(latlong[c], latlongTruth[c], 1e-5 * latlongTruth[c]) << "channel " << c;
    // The cube reads back exactly; its peak survives.
    const CubeMap cube = loadEnvMap(dir.file("cube.exr"));
    EXPECT_EQ(cube.at(Face::PosY, 8, 8), Rgb(2e5f, 1.8e5f, 1.5e5f));
}

TEST(EnvMapIo, MapsWithinHalfRangeStayHalf) {
    TempDir dir;
    CubeMap m(8, Rgb(0.25f));
    m.at(Face::NegZ, 3, 3) = Rgb(65504.0f);  // half's largest value is kept exactly
    const EnvMapWritten w = writeEnvMap(dir.file("h.exr"), m, EnvmapLayout::Cube);
    EXPECT_EQ(w.type, ExrPixelType::Half);
    EXPECT_EQ(w.valuesBeyondHalf, 0u);
    EXPECT_EQ(w.peak, 65504.0f);
    EXPECT_EQ(w.note(), "");
    for (const ExrChannelInfo& c : probeExr(dir.file("h.exr")).channels) EXPECT_EQ(c.type, "half") << c.name;
    EXPECT_EQ(loadEnvMap(dir.file("h.exr")).at(Face::NegZ, 3, 3), Rgb(65504.0f));
}

}  // namespace
}  // namespace envy
