// `envylight convert` and `envylight info`, run as a user would, checked against the core
// API on the files the binary wrote (docs/cli.md: resampling keeps ∫L dω within 0.5%,
// --rotate-deg 0 360 0 is the identity, outputs carry the envmap attribute).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "core/envmap/convert.h"
#include "core/envmap/envmap_io.h"
#include "core/image/exr_io.h"
#include "core/scene/scene_loader.h"
#include "core/transport/transport_cache.h"
#include "tests/app/cli_test_util.h"

namespace envy::test {
namespace {

const Vec3 kSun = glm::normalize(Vec3(0.3f, 0.8f, -0.5f));

/// A 64×32 lat-long sky with a sun, with the envmap attribute (float, so the input is exact).
std::string writeSky(const CliSandbox& box, const std::string& name = "sky.exr",
                     EnvmapLayout layout = EnvmapLayout::LatLong) {
    const std::string path = box.file(name);
    writeExr(path, latLongImage(32, [](const Vec3& d) { return skyWithSun(d, kSun); }), layout,
             ExrPixelType::Float);
    return path;
}

double relDiff(const Rgb& a, const Rgb& b, int c) {
    return std::abs(double(a[c]) - b[c]) / std::abs(double(b[c]));
}

/// Parses "brightest:   direction (x, y, z)" from info's output.
bool parseBrightest(const std::string& out, Vec3* d) {
    const size_t at = out.find("brightest:   direction (");
    return at != std::string::npos &&
           std::sscanf(out.c_str() + at, "brightest:   direction (%f, %f, %f)", &d->x, &d->y, &d->z) == 3;
}

// ---- convert -------------------------------------------------------------------------

TEST(CliConvert, LatLongToCubeToLatLongKeepsTheIntegral) {
    CliSandbox box;
    const std::string in = writeSky(box), cube = box.file("cube.exr"), back = box.file("back.exr");

    CliRun r = box.run({"convert", in, cube, "--to", "cube"});
    expectSuccess(r);
    EXPECT_NE(r.out.find("wrote " + cube + " (cube, 16² per face)"), std::string::npos) << r.describe();
    r = box.run({"convert", cube, back, "--to", "latlong", "--height", "32"});
    expectSuccess(r);
    EXPECT_NE(r.out.find("wrote " + back + " (latlong, 64×32)"), std::string::npos) << r.describe();

    const ExrInfo cubeInfo = probeExr(cube), backInfo = probeExr(back);
    EXPECT_EQ(cubeInfo.layout, EnvmapLayout::Cube);
    EXPECT_EQ(cubeInfo.width, 16);  // the power of two at or below height/2
    EXPECT_EQ(cubeInfo.height, 96);
    EXPECT_EQ(backInfo.layout, EnvmapLayout::LatLong);
    EXPECT_EQ(backInfo.width, 64);
    EXPECT_EQ(backInfo.height, 32);

    // ∫L dω of each file, from its pixels, by the core API (exact per-pixel solid angles).
    const Rgb original = LatLongMap(readExr(in)).integral();
    const Rgb viaCube = cubeFromImage(readExr(cube)).integral();
    const Rgb roundTrip = LatLongMap(readExr(back)).integral();
    for (int c = 0; c < 3; ++c) {
        EXPECT_LT(relDiff(viaCube, original, c), 0.005) << "channel " << c;
        EXPECT_LT(relDiff(roundTrip, original, c), 0.005) << "channel " << c;
    }
}

TEST(CliConvert, FullTurnIsTheIdentityWithinHalfPrecision) {
    CliSandbox box;
    const std::string in = writeSky(box), plain = box.file("plain.exr"), turned = box.file("turned.exr");
    expectSuccess(box.run({"convert", in, plain}));
    expectSuccess(box.run({"convert", in, turned, "--rotate-deg", "0", "360", "0"}));
    EXPECT_EQ(probeExr(turned).layout, EnvmapLayout::LatLong);

    const ImageRgb a = readExr(plain), b = readExr(turned);
    ASSERT_EQ(a.width, 64);
    ASSERT_EQ(b.width, a.width);
    ASSERT_EQ(b.height, a.height);
    // Half floats carry 11 significant bits (relative step 2^-10 ≈ 1e-3); sin(2π) in float is
    // ~1e-7, far below a texel. Allow two half steps.
    double worst = 0;
    for (size_t i = 0; i < a.pixels.size(); ++i)
        for (int c = 0; c < 3; ++c) worst = std::max(worst, relDiff(b.pixels[i], a.pixels[i], c));
    EXPECT_LT(worst, 2.0 / 1024.0);
}

TEST(CliConvert, RotationMovesTheSunWhereTheMatrixSays) {
    CliSandbox box;
    const std::string in = writeSky(box), turned = box.file("turned.exr");
    expectSuccess(box.run({"convert", in, turned, "--to", "cube", "--rotate-deg", "0", "90", "0"}));
    EXPECT_EQ(probeExr(turned).layout, EnvmapLayout::Cube);
    // A light at direction d moves to R·d (convert.h).
    const Vec3 expected = eulerXyzDegrees(Vec3(0, 90, 0)) * kSun;
    const Vec3 got = loadEnvMap(turned).brightestDirection();
    EXPECT_GT(glm::dot(got, expected), std::cos(glm::radians(12.0f)))
        << "brightest (" << got.x << ", " << got.y << ", " << got.z << ")";
}

// ---- info ----------------------------------------------------------------------------

TEST(CliInfo, EnvMapLayoutAndBrightestDirection) {
    CliSandbox box;
    const std::string in = writeSky(box);
    const CliRun r = box.run({"info", in});
    expectSuccess(r);
    EXPECT_NE(r.out.find(in + ": OpenEXR image"), std::string::npos) << r.describe();
    EXPECT_NE(r.out.find("size:        64×32"), std::string::npos) << r.describe();
    EXPECT_NE(r.out.find("envmap attr: lat-long"), std::string::npos) << r.describe();
    EXPECT_NE(r.out.find("as env map:  lat-long"), std::string::npos) << r.describe();
    Vec3 d;
    ASSERT_TRUE(parseBrightest(r.out, &d)) << r.describe();
    // The same texel the core API picks (printed to 3 decimals), and it is the sun's.
    const Vec3 expected = loadEnvMap(in).brightestDirection();
    EXPECT_NEAR(d.x, expected.x, 1e-3);
    EXPECT_NEAR(d.y, expected.y, 1e-3);
    EXPECT_NEAR(d.z, expected.z, 1e-3);
    EXPECT_GT(glm::dot(glm::normalize(d), kSun), std::cos(glm::radians(12.0f)));
    char elevation[64];
    std::snprintf(elevation, sizeof elevation, "%.1f° above the horizon",
                  glm::degrees(std::asin(expected.y)));
    EXPECT_NE(r.out.find(elevation), std::string::npos) << r.describe();
}

TEST(CliInfo, LayoutFromTheAspectWithoutAttributeAndCubeFiles) {
    CliSandbox box;
    const std::string bare = writeSky(box, "bare.exr", EnvmapLayout::None);
    CliRun r = box.run({"info", bare});
    expectSuccess(r);
    EXPECT_NE(r.out.find("envmap attr: none"), std::string::npos) << r.describe();
    EXPECT_NE(r.out.find("as env map:  lat-long"), std::string::npos) << r.describe();

    const std::string cube = box.file("cube.exr");
    writeEnvMap(cube, latLongToCube(LatLongMap(readExr(bare)), 8), EnvmapLayout::Cube);
    r = box.run({"info", cube});
    expectSuccess(r);
    EXPECT_NE(r.out.find("size:        8×48"), std::string::npos) << r.describe();
    EXPECT_NE(r.out.find("envmap attr: cube"), std::string::npos) << r.describe();
    EXPECT_NE(r.out.find("as env map:  cube, read into a cube of 8² per face"), std::string::npos)
        << r.describe();
}

TEST(CliInfo, SceneTriangleCountsAndCacheState) {
    CliSandbox box;
    const std::string scene = box.file("ball.scene.json");
    writeText(scene, sceneJson(sphereOnPlaneObjects()));
    CliRun r = box.run({"info", scene});
    expectSuccess(r);
    // A 16-segment UV sphere with single poles: 16 + 16 pole triangles and 2·16 per each of
    // the 6 inner stacks = 224; the plane is 2.
    EXPECT_EQ(loadScene(scene).triangles.size(), 226u);
    EXPECT_NE(r.out.find(scene + ": envylight scene"), std::string::npos) << r.describe();
    EXPECT_NE(r.out.find("2 objects"), std::string::npos) << r.describe();
    EXPECT_NE(r.out.find("226 triangles"), std::string::npos) << r.describe();
    EXPECT_NE(r.out.find("ball              224 triangles"), std::string::npos) << r.describe();
    EXPECT_NE(r.out.find("ground              2 triangles"), std::string::npos) << r.describe();
    EXPECT_NE(r.out.find("16×16, fov 40°"), std::string::npos) << r.describe();
    EXPECT_NE(r.out.find("light 6×4² texels, 1 samples per pixel"), std::string::npos) << r.describe();
    // The cache is looked for in $ENVY_CACHE_DIR, under the scene's key.
    const std::string cache =
        box.cacheDir() + "/" + TransportCache::fileNameFor(TransportCache::keyFor(loadScene(scene)));
    EXPECT_NE(r.out.find(cache + " (not built)"), std::string::npos) << r.describe();

    expectSuccess(box.run({"precompute", scene}));
    r = box.run({"info", scene});
    EXPECT_NE(r.out.find(cache + " (present)"), std::string::npos) << r.describe();
}

TEST(CliInfo, CacheDimensionsAndChecksumsThenCorruption) {
    CliSandbox box;
    const std::string scene = box.file("ball.scene.json");
    writeText(scene, sceneJson(sphereOnPlaneObjects()));
    expectSuccess(box.run({"precompute", scene}));
    const std::vector<std::string> files = box.cacheFiles();
    ASSERT_EQ(files.size(), 1u);
    const std::string cache = files[0];

    CliRun r = box.run({"info", cache});
    expectSuccess(r);
    EXPECT_NE(r.out.find(cache + ": envylight transport cache"), std::string::npos) << r.describe();
    EXPECT_NE(r.out.find("16×16 pixels, light 6×4², 1 samples per pixel"), std::string::npos) << r.describe();
    EXPECT_NE(r.out.find("valid:       yes, every checksum verified"), std::string::npos) << r.describe();

    // One flipped byte in the middle of the rows: a checksum no longer matches.
    const TransportCacheInfo info = probeCache(cache);
    ASSERT_TRUE(info.valid) << info.problem;
    ASSERT_GT(info.fileBytes, info.rowsOffset);
    flipByte(cache, info.rowsOffset + (info.fileBytes - info.rowsOffset) / 2);
    r = box.run({"info", cache});
    expectUserError(r, {cache + ": ", "checksum"});
    EXPECT_NE(r.out.find("valid:       no:"), std::string::npos) << r.describe();
}

// ---- real sample data ------------------------------------------------------------------

std::string sample(const std::string& rel) { return std::string(ENVY_SAMPLES_DIR) + "/" + rel; }

TEST(CliSamples, InfoAndRoundTripOnARealHdri) {
    const std::string hdri = sample("hdri/sunset.exr");
    if (!std::filesystem::exists(hdri)) GTEST_SKIP() << hdri << " is absent (run scripts/fetch-samples.sh)";
    CliSandbox box;
    CliRun r = box.run({"info", hdri});
    expectSuccess(r);
    EXPECT_NE(r.out.find("size:        1024×512"), std::string::npos) << r.describe();
    EXPECT_NE(r.out.find("as env map:  lat-long"), std::string::npos) << r.describe();
    Vec3 d;
    ASSERT_TRUE(parseBrightest(r.out, &d)) << r.describe();
    const Vec3 expected = loadEnvMap(hdri).brightestDirection();
    EXPECT_NEAR(d.x, expected.x, 1e-3);
    EXPECT_NEAR(d.y, expected.y, 1e-3);
    EXPECT_NEAR(d.z, expected.z, 1e-3);

    // A real map (DWAB, B/G/R, a sun hundreds of times the sky) keeps its energy both ways,
    // through a coarser cube and back to a smaller lat-long (resolution changes included).
    const std::string cube = box.file("cube.exr"), back = box.file("back.exr");
    expectSuccess(box.run({"convert", hdri, cube, "--to", "cube", "--face-res", "128"}));
    EXPECT_EQ(probeExr(cube).width, 128);
    expectSuccess(box.run({"convert", cube, back, "--height", "256"}));
    EXPECT_EQ(probeExr(back).height, 256);
    const Rgb original = LatLongMap(readExr(hdri)).integral();
    const Rgb viaCube = cubeFromImage(readExr(cube)).integral();
    const Rgb roundTrip = LatLongMap(readExr(back)).integral();
    for (int c = 0; c < 3; ++c) {
        EXPECT_LT(relDiff(viaCube, original, c), 0.005) << "channel " << c;
        EXPECT_LT(relDiff(roundTrip, original, c), 0.005) << "channel " << c;
    }
}

TEST(CliSamples, InfoOnTheShippedDemoScene) {
    const std::string scene = std::string(ENVY_SOURCE_DIR) + "/graphs/scenes/bunny-sunset.scene.json";
    if (!std::filesystem::exists(sample("meshes/bunny00.off")) || !std::filesystem::exists(scene))
        GTEST_SKIP() << "bunny00.off or the demo scene is absent (run scripts/fetch-samples.sh)";
    CliSandbox box;
    const CliRun r = box.run({"info", scene});
    expectSuccess(r);
    // bunny00 has 75,408 faces (PLATFORM.md); the ground plane 2.
    EXPECT_NE(r.out.find("75410 triangles"), std::string::npos) << r.describe();
    EXPECT_NE(r.out.find("75408 triangles"), std::string::npos) << r.describe();
    EXPECT_NE(r.out.find("256×256"), std::string::npos) << r.describe();
}

}  // namespace
}  // namespace envy::test
