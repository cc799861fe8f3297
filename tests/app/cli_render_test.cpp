// `envylight precompute` and `envylight render` end to end: the transport cache is reused,
// a corrupt one is rebuilt with a warning, and the rendered EXR is exactly B = T·L (§3) as
// the core API computes it in-process from the same cache and map.
#include <gtest/gtest.h>
#include <stb/stb_image.h>

#include <cmath>
#include <filesystem>

#include "core/envmap/convert.h"
#include "core/envmap/envmap_io.h"
#include "core/image/exr_io.h"
#include "core/scene/scene_loader.h"
#include "core/transport/background.h"
#include "core/transport/render_exact.h"
#include "core/transport/transport_cache.h"
#include "tests/app/cli_test_util.h"

namespace envy::test {
namespace {

const Vec3 kSun = glm::normalize(Vec3(-0.4f, 0.7f, 0.6f));

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

TEST(CliPrecompute, SecondRunLoadsTheCache) {
    CliSandbox box;
    const std::string scene = box.file("ball.scene.json");
    writeText(scene, sceneJson(sphereOnPlaneObjects()));

    CliRun r = box.run({"precompute", scene});
    expectSuccess(r);
    EXPECT_TRUE(contains(r.out, "computed transport ")) << r.describe();
    EXPECT_TRUE(contains(r.out, "(16×16 pixels, light 6×4², 1 spp)")) << r.describe();
    const std::vector<std::string> files = box.cacheFiles();
    ASSERT_EQ(files.size(), 1u) << "the cache goes to $ENVY_CACHE_DIR";
    EXPECT_EQ(std::filesystem::path(files[0]).filename().string(),
              TransportCache::fileNameFor(TransportCache::keyFor(loadScene(scene))));

    r = box.run({"precompute", scene});
    expectSuccess(r);
    EXPECT_TRUE(contains(r.out, "loaded transport " + files[0])) << r.describe();
    EXPECT_FALSE(contains(r.out, "computed")) << r.describe();
    EXPECT_TRUE(r.err.find("warning") == std::string::npos) << r.describe();
}

TEST(CliPrecompute, CacheOptionOverridesTheEnvironment) {
    CliSandbox box;
    const std::string scene = box.file("ball.scene.json"), dir = box.file("elsewhere/nested");
    writeText(scene, sceneJson(sphereOnPlaneObjects()));
    const CliRun r = box.run({"precompute", scene, "--cache", dir});
    expectSuccess(r);
    EXPECT_TRUE(contains(r.out, "computed transport " + dir + "/")) << r.describe();
    EXPECT_TRUE(box.cacheFiles().empty());
    EXPECT_TRUE(
        probeCache(dir + "/" + TransportCache::fileNameFor(TransportCache::keyFor(loadScene(scene)))).valid);
}

TEST(CliPrecompute, CorruptCacheIsRebuiltWithAWarning) {
    CliSandbox box;
    const std::string scene = box.file("ball.scene.json");
    writeText(scene, sceneJson(sphereOnPlaneObjects()));
    expectSuccess(box.run({"precompute", scene}));
    const std::string cache = box.cacheFiles().at(0);
    const TransportCacheInfo before = probeCache(cache);
    ASSERT_TRUE(before.valid) << before.problem;
    flipByte(cache, before.rowsOffset + 7);
    ASSERT_FALSE(probeCache(cache, true).valid);

    CliRun r = box.run({"precompute", scene});
    expectSuccess(r);
    EXPECT_TRUE(contains(r.err, "envylight: warning: transport cache " + cache + " is unusable"))
        << r.describe();
    EXPECT_TRUE(contains(r.err, "recomputing it")) << r.describe();
    EXPECT_TRUE(contains(r.out, "computed transport " + cache)) << r.describe();
    EXPECT_TRUE(probeCache(cache, true).valid) << "the rebuilt cache verifies";

    r = box.run({"precompute", scene});
    EXPECT_TRUE(contains(r.out, "loaded transport ")) << r.describe();
}

/// The map as `envylight render` reads it: at the file's own resolution (the light is
/// box-filtered from it by renderExact, the sharp background drawn from it), never coarser
/// than the transport's light.
CubeMap envAsTheCliReadsIt(const std::string& path, int lightFaceRes) {
    CubeMap env = loadEnvMap(path);
    return env.faceRes() < lightFaceRes ? resample(env, lightFaceRes) : env;
}

double worstRelativeDifference(const ImageRgb& got, const ImageRgb& expected) {
    double worst = 0;
    for (size_t i = 0; i < got.pixels.size(); ++i)
        for (int c = 0; c < 3; ++c)
            worst = std::max(worst, std::abs(double(got.pixels[i][c]) - expected.pixels[i][c]) /
                                        std::max(1e-6, std::abs(double(expected.pixels[i][c]))));
    return worst;
}

TEST(CliRender, WritesExrAndPngEqualToTheCoreRender) {
    CliSandbox box;
    const std::string scene = box.file("ball.scene.json"), env = box.file("sky.exr"),
                      out = box.file("renders");
    writeText(scene, sceneJson(sphereOnPlaneObjects()));
    writeEnvMap(
        env,
        latLongToCube(LatLongMap(latLongImage(32, [](const Vec3& d) { return skyWithSun(d, kSun); })), 16),
        EnvmapLayout::LatLong, 32);

    CliRun r =
        box.run({"render", scene, "--env", env, "--out", out, "--background", "light", "--name", "light"});
    expectSuccess(r);
    EXPECT_TRUE(contains(r.out, "computed transport ")) << r.describe();
    r = box.run({"render", scene, "--env", env, "--out", out});
    expectSuccess(r);
    EXPECT_TRUE(contains(r.out, "loaded transport ")) << r.describe();
    // The name defaults to the file name without ".scene.json".
    const std::string exr = out + "/ball.exr", png = out + "/ball.png";
    EXPECT_TRUE(contains(r.out, "wrote " + exr)) << r.describe();
    EXPECT_TRUE(contains(r.out, "wrote " + png)) << r.describe();
    for (const std::string& f : {exr, png, out + "/light.exr", out + "/light.png"})
        ASSERT_TRUE(std::filesystem::exists(f)) << f;
    EXPECT_EQ(probeExr(exr).layout, EnvmapLayout::None) << "a render is not an env map";

    // In-process, from the cache the binary wrote (so the same T) and the same map.
    const Scene s = loadScene(scene);
    bool built = true;
    auto transport = TransportCache::openOrBuild(s, box.cacheDir(), {}, &built);
    EXPECT_FALSE(built) << "the CLI's cache should have been reused";
    const CubeMap map = envAsTheCliReadsIt(env, s.transport.lightFaceRes);
    const ImageRgb exact = renderExact(*transport, map);
    ImageRgb sharp = exact;
    drawSharpBackground(sharp, *transport, s.camera, map);

    // --background light is B = T·L everywhere; the default redraws only what missed.
    const ImageRgb light = readExr(out + "/light.exr"), got = readExr(exr);
    ASSERT_EQ(got.width, 16);
    ASSERT_EQ(got.height, 16);
    ASSERT_EQ(light.width, 16);
    EXPECT_LT(worstRelativeDifference(light, exact), 1e-4);
    EXPECT_LT(worstRelativeDifference(got, sharp), 1e-4);
    int covered = 0;
    for (uint32_t p = 0; p < transport->pixelCount(); ++p) {
        if (transport->pixel(p).coverage < 1) continue;
        ++covered;
        for (int c = 0; c < 3; ++c) EXPECT_EQ(got.pixels[p][c], light.pixels[p][c]) << "lit pixel " << p;
    }
    EXPECT_GT(covered, 30) << "the sphere and the ground fill much of the frame";

    int w = 0, h = 0, comp = 0;
    ASSERT_EQ(stbi_info(png.c_str(), &w, &h, &comp), 1) << stbi_failure_reason();
    EXPECT_EQ(w, 16);
    EXPECT_EQ(h, 16);
    EXPECT_EQ(comp, 3);
}

TEST(CliRender, NameOptionAndRotatedEnvironment) {
    CliSandbox box;
    const std::string scene = box.file("ball.scene.json"), env = box.file("sky.exr"),
                      out = box.file("renders");
    writeText(scene, sceneJson(sphereOnPlaneObjects()));
    writeExr(env, latLongImage(32, [](const Vec3& d) { return skyWithSun(d, kSun); }), EnvmapLayout::LatLong);
    expectSuccess(box.run({"render", scene, "--env", env, "--out", out, "--name", "plain"}));
    expectSuccess(box.run({"render", scene, "--env", env, "--out", out, "--name", "full-turn",
                           "--env-rotate-deg", "0", "360", "0"}));
    expectSuccess(box.run({"render", scene, "--env", env, "--out", out, "--name", "quarter",
                           "--env-rotate-deg", "0", "90", "0"}));
    const ImageRgb plain = readExr(out + "/plain.exr"), full = readExr(out + "/full-turn.exr"),
                   quarter = readExr(out + "/quarter.exr");
    double fullWorst = 0, quarterWorst = 0;
    for (size_t i = 0; i < plain.pixels.size(); ++i)
        for (int c = 0; c < 3; ++c) {
            const double ref = std::max(1e-6, double(plain.pixels[i][c]));
            fullWorst = std::max(fullWorst, std::abs(full.pixels[i][c] - plain.pixels[i][c]) / ref);
            quarterWorst = std::max(quarterWorst, std::abs(quarter.pixels[i][c] - plain.pixels[i][c]) / ref);
        }
    EXPECT_LT(fullWorst, 1e-3) << "a full turn of the map changes nothing";
    EXPECT_GT(quarterWorst, 0.05) << "a quarter turn moves the sun, so the image must change";
}

TEST(CliRender, WhiteFurnaceThroughTheCli) {
    // A constant L = 1 and a lone diffuse sphere of albedo 0.5: every sphere pixel sees the
    // whole unoccluded hemisphere, B = ∫ (kd/π) cos dω · 1 = kd = 0.5; background pixels show
    // the map, 1.
    CliSandbox box;
    const std::string scene = box.file("furnace.scene.json"), env = box.file("one.exr"),
                      out = box.file("out");
    writeText(scene, sceneJson(R"(    { "name": "ball", "primitive": "sphere", "radius": 1, "segments": 32,
      "material": { "kd": 0.5 } })",
                               R"("eye": [0, 0, 4], "target": [0, 0, 0], "fov_y_deg": 40)"));
    writeExr(env, latLongImage(16, [](const Vec3&) { return Rgb(1); }), EnvmapLayout::LatLong,
             ExrPixelType::Float);
    expectSuccess(box.run({"render", scene, "--env", env, "--out", out}));
    const ImageRgb img = readExr(out + "/furnace.exr");
    ASSERT_EQ(img.width, 16);

    // Classify pixels by where their rays pass the sphere's centre, corners included, so the
    // sub-pixel sample position and the tessellated silhouette do not matter.
    const Camera cam = loadScene(scene).camera;
    auto missDistance = [&](float px, float py) {
        const Vec3 d = cam.rayDirection(px, py);
        return glm::length(glm::cross(-cam.eye, d));  // distance of the centre from the ray
    };
    int inside = 0, outside = 0;
    for (int y = 0; y < 16; ++y)
        for (int x = 0; x < 16; ++x) {
            float lo = 1e9f, hi = 0;
            for (float dx : {0.0f, 0.5f, 1.0f})
                for (float dy : {0.0f, 0.5f, 1.0f}) {
                    const float m = missDistance(float(x) + dx, float(y) + dy);
                    lo = std::min(lo, m);
                    hi = std::max(hi, m);
                }
            const Rgb& p = img.at(x, y);
            if (hi < 0.9f) {
                ++inside;
                for (int c = 0; c < 3; ++c)
                    EXPECT_NEAR(p[c], 0.5f, 0.005f) << "sphere pixel " << x << "," << y;
            } else if (lo > 1.1f) {
                ++outside;
                for (int c = 0; c < 3; ++c)
                    EXPECT_NEAR(p[c], 1.0f, 0.005f) << "background pixel " << x << "," << y;
            }
        }
    EXPECT_GT(inside, 50);
    EXPECT_GT(outside, 50);
}

}  // namespace
}  // namespace envy::test
