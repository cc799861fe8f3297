// `envylight select` with strokes that run off the scene: the pixels that see the map are
// left out of the strokes' average transport and a warning line says how many; a stroke
// group that sees no geometry is a user error naming the group.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "core/edit/strokes.h"
#include "core/envmap/convert.h"
#include "core/envmap/envmap_io.h"
#include "core/scene/scene_loader.h"
#include "core/transport/transport_cache.h"
#include "tests/app/cli_test_util.h"

namespace envy::test {
namespace {

const Vec3 kSun = glm::normalize(Vec3(-0.4f, 0.7f, 0.6f));

struct SelectBox {
    CliSandbox box;
    std::string scene = box.file("ball.scene.json"), env = box.file("sky.exr"), strokes = box.file("strokes.json");
    SelectBox() {
        writeText(scene, sceneJson(sphereOnPlaneObjects()));
        writeEnvMap(env, latLongToCube(LatLongMap(latLongImage(32, [](const Vec3& d) { return skyWithSun(d, kSun); })), 16),
                    EnvmapLayout::LatLong, 32);
    }
    CliRun select(const nlohmann::json& s) {
        writeText(strokes, s.dump());
        return box.run({"select", scene, "--env", env, "--strokes", strokes, "--edit-res", "8", "--eps-scale", "0.05",
                        "--out", box.file("out")});
    }
};

TEST(CliSelect, StrokePixelsOnTheSkyAreLeftOutAndCounted) {
    SelectBox b;
    // The in stroke runs from the sky at the top of the image down onto the ball.
    const nlohmann::json s = {{"in", {{{"points", {{8.0, 0.5}, {8.0, 8.0}}}, {"radius", 1.0}}}},
                              {"out", {{{"points", {{3.0, 14.0}}}, {"radius", 1.5}}}}};
    const CliRun r = b.select(s);
    expectSuccess(r);
    // Independently: the stroke's pixels whose (single) sub-sample misses the scene.
    const Scene scene = loadScene(b.scene);
    auto transport = TransportCache::openOrBuild(scene, b.box.cacheDir());
    const auto px = rasterizeGroup(strokesFromJson(s, "strokes"), "in", 16, 16);
    size_t sky = 0;
    for (uint32_t p : px) sky += transport->pixel(p).coverage == 0;
    ASSERT_GT(sky, 0u);
    ASSERT_LT(sky, px.size());
    const std::string line = "envylight: warning: " + std::to_string(sky) + " of " + std::to_string(px.size()) +
                             " pixels of the in strokes were left out of their average transport";
    EXPECT_NE(r.err.find(line), std::string::npos) << r.describe();
    EXPECT_NE(r.err.find("(" + std::to_string(sky) + " see only the environment map)"), std::string::npos) << r.describe();
    EXPECT_EQ(r.err.find("out strokes"), std::string::npos) << "the out stroke is all on the ground\n" << r.describe();
}

TEST(CliSelect, AStrokeThatSeesOnlyTheSkyIsAnError) {
    SelectBox b;
    const nlohmann::json s = {{"in", {{{"points", {{8.0, 0.5}}}, {"radius", 1.0}}}},
                              {"out", {{{"points", {{3.0, 14.0}}}, {"radius", 1.5}}}}};
    const CliRun r = b.select(s);
    expectUserError(r, {"strokes.json: /in", "pixels the strokes cover sees the scene"});
}

}  // namespace
}  // namespace envy::test
