// `envylight precompute SCENE --frame F | --frames A-B` and `envylight render SCENE --frames
// A-B` on animated scene files: each frame gets its scene's transport (one cache file per
// distinct frame), ranges write numbered files, and the frame options are checked.
#include <gtest/gtest.h>

#include <filesystem>

#include "core/image/exr_io.h"
#include "core/scene/scene_loader.h"
#include "core/transport/transport_cache.h"
#include "tests/app/cli_test_util.h"

namespace envy::test {
namespace {

namespace fs = std::filesystem;

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

/// The CLI tests' tiny scene (16² pixels, a 6·4² light) as version 2, the ball's transform
/// body \p transform.
std::string ballScene(const std::string& transform) {
    return R"({ "format": "envylight-scene", "version": 2,
  "camera": { "eye": [0, 1.2, 4], "target": [0, 0.4, 0], "fov_y_deg": 40, "width": 16, "height": 16 },
  "objects": [
    { "name": "ball", "primitive": "sphere", "radius": 0.5, "segments": 16, "transform": { )" +
           transform + R"( },
      "material": { "kd": [0.6, 0.5, 0.4], "ks": 0.2, "exponent": 20 } },
    { "name": "ground", "primitive": "plane", "size": 4, "material": { "kd": 0.5 } } ],
  "transport": { "light_face_res": 4, "samples_per_pixel": 1 } })";
}

/// The ball rises over frames 1–3 and stays.
const char* kHop =
    R"("keyframes": [ { "frame": 1, "translate": [0, 0.5, 0] }, { "frame": 3, "translate": [0.5, 1.1, 0] } ])";

struct Inputs {
    explicit Inputs(const CliSandbox& box)
        : hop(box.file("hop.scene.json")), still(box.file("still.scene.json")), sky(box.file("sky.exr")) {
        writeText(hop, ballScene(kHop));
        writeText(still, ballScene(R"("translate": [0, 0.5, 0])"));
        const Vec3 sun = glm::normalize(Vec3(-0.4f, 0.7f, 0.6f));
        writeExr(sky, latLongImage(16, [&](const Vec3& d) { return skyWithSun(d, sun); }),
                 EnvmapLayout::LatLong, ExrPixelType::Float);
    }
    std::string hop, still, sky;
};

std::string cacheName(const std::string& scene, int frame) {
    return TransportCache::fileNameFor(TransportCache::keyFor(loadScene(scene, frame)));
}

TEST(CliAnimation, PrecomputeOneFrameOrARange) {
    CliSandbox box;
    const Inputs in(box);
    // Without a frame: frame 1, and a note that the scene is animated.
    CliRun r = box.run({"precompute", in.hop});
    expectSuccess(r);
    EXPECT_TRUE(contains(r.out, "frame 1: computed transport ")) << r.describe();
    EXPECT_TRUE(contains(r.out, "note: the scene is animated (keys on frames 1-3); this precomputed frame 1"))
        << r.describe();
    ASSERT_EQ(box.cacheFiles().size(), 1u);
    EXPECT_EQ(fs::path(box.cacheFiles()[0]).filename().string(), cacheName(in.hop, 1));

    r = box.run({"precompute", in.hop, "--frame", "3"});
    expectSuccess(r);
    EXPECT_TRUE(contains(r.out, "frame 3: computed transport " + box.cacheDir() + "/" + cacheName(in.hop, 3)))
        << r.describe();
    EXPECT_FALSE(contains(r.out, "note:")) << r.describe();

    // A range: what exists is loaded, frame 2 computed, frame 4 (held) is frame 3's transport.
    r = box.run({"precompute", in.hop, "--frames", "0-4"});
    expectSuccess(r);
    EXPECT_TRUE(contains(r.out, "frame 0: loaded transport ")) << r.describe();
    EXPECT_TRUE(contains(r.out, "frame 1: same transport as frame 0")) << r.describe();
    EXPECT_TRUE(contains(r.out, "frame 2: computed transport ")) << r.describe();
    EXPECT_TRUE(contains(r.out, "frame 3: loaded transport ")) << r.describe();
    EXPECT_TRUE(contains(r.out, "frame 4: same transport as frame 3")) << r.describe();
    EXPECT_EQ(box.cacheFiles().size(), 3u);
}

TEST(CliAnimation, AStaticSceneIsPrecomputedOnceForARange) {
    CliSandbox box;
    const Inputs in(box);
    const CliRun r = box.run({"precompute", in.still, "--frames", "1-3"});
    expectSuccess(r);
    EXPECT_TRUE(contains(r.out, "frame 1: computed transport ")) << r.describe();
    EXPECT_TRUE(contains(r.out, "frame 2: same transport as frame 1")) << r.describe();
    EXPECT_TRUE(contains(r.out, "frame 3: same transport as frame 1")) << r.describe();
    EXPECT_EQ(box.cacheFiles().size(), 1u);
    // Static scenes without frame options print what they always did.
    const CliRun again = box.run({"precompute", in.still});
    EXPECT_TRUE(contains(again.out, "loaded transport ")) << again.describe();
    EXPECT_FALSE(contains(again.out, "frame ")) << again.describe();
}

TEST(CliAnimation, RenderARangeWritesNumberedFramesThatDiffer) {
    CliSandbox box;
    const Inputs in(box);
    CliRun r = box.run({"render", in.hop, "--env", in.sky, "--frames", "1-3", "--out", "out"});
    expectSuccess(r);
    for (int f = 1; f <= 3; ++f)
        for (const char* ext : {".exr", ".png"}) {
            const std::string file = box.file("out/hop.000" + std::to_string(f) + ext);
            EXPECT_TRUE(fs::exists(file)) << file << "\n" << r.describe();
            EXPECT_TRUE(contains(
                r.out, "frame " + std::to_string(f) + ": wrote out/hop.000" + std::to_string(f) + ext))
                << r.describe();
        }
    EXPECT_TRUE(contains(r.out, "rendered 3 frames in ")) << r.describe();
    EXPECT_EQ(box.cacheFiles().size(), 3u);
    const ImageRgb f1 = readExr(box.file("out/hop.0001.exr")), f2 = readExr(box.file("out/hop.0002.exr")),
                   f3 = readExr(box.file("out/hop.0003.exr"));
    EXPECT_NE(f1.pixels, f2.pixels) << "the ball moved";
    EXPECT_NE(f2.pixels, f3.pixels);

    // One frame by --frame is written without a number, and is that frame of the range.
    r = box.run({"render", in.hop, "--env", in.sky, "--frame", "2", "--out", "out"});
    expectSuccess(r);
    EXPECT_TRUE(contains(r.out, "frame 2: loaded transport ")) << r.describe();
    EXPECT_EQ(readExr(box.file("out/hop.exr")).pixels, f2.pixels);
    // '#'s in --name place the number.
    r = box.run({"render", in.hop, "--env", in.sky, "--frames", "3-4", "--out", "out", "--name", "shot_##"});
    expectSuccess(r);
    EXPECT_EQ(readExr(box.file("out/shot_03.exr")).pixels, f3.pixels);
    EXPECT_EQ(readExr(box.file("out/shot_04.exr")).pixels, f3.pixels) << "frame 4 holds frame 3";
    EXPECT_TRUE(contains(r.out, "frame 4: same transport as frame 3")) << r.describe();
}

TEST(CliAnimation, RenderAStaticSceneOverARangeUsesOneTransport) {
    CliSandbox box;
    const Inputs in(box);
    const CliRun r = box.run({"render", in.still, "--env", in.sky, "--frames", "5-6", "--out", "out"});
    expectSuccess(r);
    EXPECT_EQ(box.cacheFiles().size(), 1u);
    EXPECT_EQ(readExr(box.file("out/still.0005.exr")).pixels, readExr(box.file("out/still.0006.exr")).pixels);
}

TEST(CliAnimation, FrameOptionErrors) {
    CliSandbox box;
    const Inputs in(box);
    expectUserError(box.run({"precompute", in.hop, "--frame", "1", "--frames", "1-2"}),
                    {"--frames", "give --frame F (one frame) or --frames A-B (a range), not both"});
    expectUserError(box.run({"render", in.hop, "--env", in.sky, "--frames", "3-1"}),
                    {"--frames", "the range 3-1 ends before it starts"});
    expectUserError(box.run({"precompute", in.hop, "--frame", "x"}),
                    {"--frame: expected a frame number, got 'x'"});
    expectUserError(box.run({"render", in.hop, "--env", in.sky, "--frames", "1-b"}),
                    {"--frames: expected A-B or A (frame numbers), got '1-b'"});
    // Frames a loop would overflow on (issue 12: these ran until the disk was full).
    const std::string range = " is out of range (frames are between -100000000 and 100000000)";
    expectUserError(box.run({"precompute", in.hop, "--frame", "2147483647"}, 20),
                    {"--frame: frame 2147483647" + range});
    expectUserError(box.run({"render", in.hop, "--env", in.sky, "--frames", "2147483646-2147483647"}, 20),
                    {"--frames: frame 2147483646" + range});
    expectUserError(box.run({"render", in.hop, "--env", in.sky, "--frames", "1-99999999999999999999"}, 20),
                    {"--frames: frame 99999999999999999999" + range});
    // A negative frame is a frame ("-2--1": from −2 to −1), held at the first key's scene.
    const CliRun r = box.run({"precompute", in.hop, "--frames", "-2--1"});
    expectSuccess(r);
    EXPECT_TRUE(contains(r.out, "frame -1: same transport as frame -2")) << r.describe();
    // Scene-file errors of version 2 reach the user located.
    writeText(
        box.file("bad.scene.json"),
        ballScene(
            R"("keyframes": [ { "frame": 2, "translate": [0, 0.5, 0] }, { "frame": 1, "translate": [0, 1, 0] } ])"));
    expectUserError(box.run({"precompute", box.file("bad.scene.json")}),
                    {"bad.scene.json:4:160: /objects/0/transform/keyframes/1/frame:", "increasing frame order"});
}

}  // namespace
}  // namespace envy::test
