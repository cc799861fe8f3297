// envy.Scene over frames: an animated scene file gives each frame its own scene and transport,
// a static one the same scene and one shared transport at every frame; the file is read once
// for all frames, again when it (or a mesh) changes — once, the frame key's read serving the
// evaluation; the shipped animated sample renders
// differently at two frames.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "core/envmap/envmap_io.h"
#include "core/scene/scene_description.h"
#include "core/scene/scene_loader.h"
#include "nodes/evaluator.h"
#include "nodes/graph_file.h"

namespace envy::nodes {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

/// A ball over a plane, 12×12 pixels, a 6·4² light; \p transform is the ball's transform body.
std::string ballScene(const std::string& transform) {
    return R"({ "format": "envylight-scene", "version": 2,
      "camera": {"eye": [0, 2, 3], "target": [0, 0.3, 0], "fov_y_deg": 50, "width": 12, "height": 12},
      "objects": [{"name": "ball", "primitive": "sphere", "radius": 0.4, "segments": 12,
                   "transform": {)" +
           transform + R"(}, "material": {"kd": 0.5, "ks": 0.3, "exponent": 10}},
                  {"name": "ground", "primitive": "plane", "size": 6}],
      "transport": {"light_face_res": 4, "samples_per_pixel": 1}})";
}

const char* kStill = R"("translate": [0, 0.4, 0])";
const char* kHop =
    R"("keyframes": [{"frame": 1, "translate": [0, 0.4, 0]}, {"frame": 3, "translate": [0.8, 1.0, 0]}])";

class SceneAnimation : public ::testing::Test {
protected:
    void SetUp() override {
        const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
        dir_ = fs::temp_directory_path() /
               ("envy-scene-anim-" + std::string(info->name()) + "-" + std::to_string(::getpid()));
        fs::remove_all(dir_);
        fs::create_directories(dir_ / "cache");
        write("still.scene.json", ballScene(kStill));
        write("hop.scene.json", ballScene(kHop));
        // A dim sky with a sun cap, so that the ball casts a shadow.
        const Vec3 sun = glm::normalize(Vec3(0.5f, 1.0f, 0.3f));
        CubeMap env(8, Rgb(0.125f));
        for (size_t k = 0; k < env.texelCount(); ++k)
            if (glm::dot(env.direction(k), sun) > std::cos(glm::radians(25.0f))) env[k] = Rgb(8.0f);
        writeEnvMap((dir_ / "sky.exr").string(), env, EnvmapLayout::Cube);
    }
    void TearDown() override { fs::remove_all(dir_); }

    void write(const std::string& name, const std::string& text) const {
        std::ofstream(dir_ / name, std::ios::binary) << text;
    }

    /// Scene → Render ← EnvMap, reading \p sceneFile.
    std::unique_ptr<Graph> graph(const std::string& sceneFile) const {
        const json g = {
            {"format", "envylight-graph"},
            {"version", 1},
            {"nodes",
             {{{"id", "scene"},
               {"type", "envy.Scene"},
               {"params", {{"file", sceneFile}, {"cache_dir", "cache"}}}},
              {{"id", "env"}, {"type", "envy.EnvMap"}, {"params", {{"file", "sky.exr"}, {"face_res", 8}}}},
              {{"id", "render"}, {"type", "envy.Render"}, {"params", {{"terms", 96}}}}}},
            {"connections",
             {{{"from", "scene.scene"}, {"to", "render.scene"}},
              {{"from", "env.envmap"}, {"to", "render.envmap"}}}}};
        return std::make_unique<Graph>(builtinNodeRegistry(), parseGraph(g.dump(), "g.envy", dir_.string()));
    }

    std::shared_ptr<const SceneValue> scene(const Graph& g, int frame) {
        return valueAs<SceneValue>(ev_.evaluate(g.data(), "scene", "scene", frame));
    }
    ImageRgb render(const Graph& g, int frame) {
        return valueAs<ImageValue>(ev_.evaluate(g.data(), "render", "image", frame))->image();
    }
    size_t cacheFiles() const {
        size_t n = 0;
        for (const auto& e : fs::directory_iterator(dir_ / "cache")) n += e.path().extension() == ".envt";
        return n;
    }

    fs::path dir_;
    Evaluator ev_;
};

TEST_F(SceneAnimation, TheSceneNodeKeysOnlyTheFramesTheFileTellsApart) {
    EXPECT_TRUE(builtinNodeRegistry().find("envy.Scene")->timeDependent);
    // A static file: one result for every frame, so nothing downstream re-runs per frame.
    auto still = graph("still.scene.json");
    EXPECT_EQ(ev_.cacheKey(still->data(), "scene", 1), ev_.cacheKey(still->data(), "scene", 2));
    EXPECT_EQ(ev_.cacheKey(still->data(), "scene", 1), ev_.cacheKey(still->data(), "scene", 900));
    // Keys on frames 1–3: each of those its own; outside, the nearest key's.
    auto hop = graph("hop.scene.json");
    EXPECT_NE(ev_.cacheKey(hop->data(), "scene", 1), ev_.cacheKey(hop->data(), "scene", 2));
    EXPECT_NE(ev_.cacheKey(hop->data(), "scene", 2), ev_.cacheKey(hop->data(), "scene", 3));
    EXPECT_EQ(ev_.cacheKey(hop->data(), "scene", 0), ev_.cacheKey(hop->data(), "scene", 1));
    EXPECT_EQ(ev_.cacheKey(hop->data(), "scene", 5), ev_.cacheKey(hop->data(), "scene", 3));
}

TEST_F(SceneAnimation, AStaticFileGivesTheSameSceneAndStoreAtEveryFrame) {
    auto g = graph("still.scene.json");
    const size_t reads = sceneDescriptionReads();
    auto s1 = scene(*g, 1), s2 = scene(*g, 2), s9 = scene(*g, 9);
    EXPECT_EQ(s1->contentHash(), s2->contentHash());
    EXPECT_EQ(s1->contentHash(), s9->contentHash());
    EXPECT_EQ(s2->scene().positions, s1->scene().positions);
    EXPECT_EQ(&s1->resources(), &s2->resources()) << "one transport store for every frame";
    EXPECT_EQ(&s1->resources(), &s9->resources());
    // The file was read once: one description, one store.
    EXPECT_EQ(s1->scene().description, s9->scene().description);
    EXPECT_EQ(sceneDescriptionReads(), reads + 1);
    EXPECT_EQ(ev_.resources().makeCount(), 1u);
    EXPECT_EQ(s9, s1) << "one value for every frame of a static file";
}

TEST_F(SceneAnimation, AnAnimatedFileGivesEachFrameItsOwnScene) {
    auto g = graph("hop.scene.json");
    const size_t reads = sceneDescriptionReads();
    auto s0 = scene(*g, 0), s1 = scene(*g, 1), s2 = scene(*g, 2), s3 = scene(*g, 3), s4 = scene(*g, 4);
    EXPECT_NE(s1->contentHash(), s2->contentHash());
    EXPECT_NE(s2->contentHash(), s3->contentHash());
    EXPECT_NE(&s1->resources(), &s2->resources());
    // Held outside the keys: frame 0 is frame 1's scene, frame 4 frame 3's, with their stores.
    EXPECT_EQ(s0->contentHash(), s1->contentHash());
    EXPECT_EQ(&s0->resources(), &s1->resources());
    EXPECT_EQ(&s4->resources(), &s3->resources());
    // The ball moved by the interpolated amount: halfway at frame 2.
    const Bounds b1 = s1->scene().bounds(), b2 = s2->scene().bounds();
    EXPECT_NEAR(b2.hi.y - b1.hi.y, 0.3f, 1e-5f);
    // One description for all frames, read once; stores for frames 1, 2, 3.
    EXPECT_EQ(s1->scene().description, s3->scene().description);
    EXPECT_TRUE(s1->scene().description->animated());
    EXPECT_EQ(sceneDescriptionReads(), reads + 1);
    EXPECT_EQ(ev_.resources().makeCount(), 3u);
}

TEST_F(SceneAnimation, AStaticSceneSharesOneTransportOverFramesAnAnimatedOneHasOnePerFrame) {
    auto still = graph("still.scene.json");
    const ImageRgb a = render(*still, 1);
    // What rendering frame 1 made in the scene's store (its exact and compressed transports, …)
    // serves frames 2 and 3: nothing more is made.
    const size_t makes = scene(*still, 1)->resources().makeCount();
    EXPECT_GE(makes, 2u);
    const ImageRgb b = render(*still, 2), c = render(*still, 3);
    EXPECT_EQ(scene(*still, 3)->resources().makeCount(), makes);
    EXPECT_EQ(cacheFiles(), 1u);
    EXPECT_EQ(a.pixels, b.pixels);
    EXPECT_EQ(a.pixels, c.pixels);

    auto hop = graph("hop.scene.json");
    const ImageRgb h1 = render(*hop, 1), h2 = render(*hop, 2), h3 = render(*hop, 3), h5 = render(*hop, 5);
    // Frame 1 of the hop is the still scene: its transport is found, not recomputed.
    EXPECT_EQ(h1.pixels, a.pixels);
    EXPECT_EQ(cacheFiles(), 3u);  // still = hop@1, hop@2, hop@3 (= hop@5)
    EXPECT_NE(h2.pixels, h1.pixels);
    EXPECT_NE(h3.pixels, h2.pixels);
    EXPECT_EQ(h5.pixels, h3.pixels);
}

TEST_F(SceneAnimation, AnEditedSceneOrMeshFileIsReadAgain) {
    write("tet.off", "OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n");
    write("mesh.scene.json", R"({ "format": "envylight-scene", "version": 2,
      "camera": {"eye": [0, 1, 5], "target": [0, 0, 0], "width": 8, "height": 8},
      "objects": [{"name": "tet", "mesh": "tet.off"}], "transport": {"light_face_res": 2, "samples_per_pixel": 1}})");
    auto g = graph("mesh.scene.json");
    auto s1 = scene(*g, 1);
    EXPECT_EQ(s1->scene().bounds().hi, Vec3(1, 1, 1));
    // A bigger tetrahedron (another size on disk): frames evaluated from now on see it.
    write("tet.off", "OFF\n4 4 0\n0 0 0\n2.5 0 0\n0 2.5 0\n0 0 2.5\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n");
    auto s2 = scene(*g, 2);
    EXPECT_EQ(s2->scene().bounds().hi, Vec3(2.5f, 2.5f, 2.5f));
    EXPECT_NE(s1->scene().description, s2->scene().description);
    EXPECT_EQ(scene(*g, 3)->scene().description, s2->scene().description) << "and share the new read";
}

TEST_F(SceneAnimation, TheFrameKeysReadOfTheFileServesTheEvaluation) {
    // A mesh, so that a read reads two files.
    write("tet.off", "OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n");
    const std::string scene0 = R"({ "format": "envylight-scene", "version": 2,
      "camera": {"eye": [0, 1, 5], "target": [0, 0, 0], "width": 8, "height": 8},
      "objects": [{"name": "tet", "mesh": "tet.off"}], "transport": {"light_face_res": 2, "samples_per_pixel": 1}})";
    write("mesh.scene.json", scene0);
    auto g = graph("mesh.scene.json");
    const size_t before = sceneDescriptionReads();
    // The first evaluation computes the frame key (which parses the file for its key range and
    // meshes) and then the scene: one read for both.
    auto s1 = scene(*g, 1);
    EXPECT_EQ(s1->scene().bounds().hi, Vec3(1, 1, 1));
    EXPECT_EQ(sceneDescriptionReads() - before, 1u);
    scene(*g, 2);
    EXPECT_EQ(sceneDescriptionReads() - before, 1u) << "a static file's other frames read nothing";
    // An edited scene file (another size on disk, so another stamp): read once more, not twice.
    std::string wider = scene0;
    const std::string narrow = R"("width": 8)";
    wider.replace(wider.find(narrow), narrow.size(), R"("width": 10)");
    write("mesh.scene.json", wider);
    auto s3 = scene(*g, 3);
    EXPECT_EQ(s3->scene().camera.width, 10);
    EXPECT_EQ(sceneDescriptionReads() - before, 2u);
    // An edited mesh: the frame key has nothing new to read; the evaluation reads once.
    write("tet.off", "OFF\n4 4 0\n0 0 0\n2.5 0 0\n0 2.5 0\n0 0 2.5\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n");
    auto s4 = scene(*g, 4);
    EXPECT_EQ(s4->scene().bounds().hi, Vec3(2.5f, 2.5f, 2.5f));
    EXPECT_EQ(sceneDescriptionReads() - before, 3u);
}

TEST_F(SceneAnimation, TheShippedAnimatedSampleRendersDifferentlyAtTwoFrames) {
    const std::string path = std::string(ENVY_SOURCE_DIR) + "/graphs/ball-roll.envy";
    Graph g(builtinNodeRegistry(), loadGraph(path));
    EXPECT_EQ(g.data().frames, (FrameRange{1, 4}));
    // The sample map may not be installed: light it with the test's sky; keep caches here.
    g.setParam("env", "file", ParamValue((dir_ / "sky.exr").string()));
    g.setParam("scene", "cache_dir", ParamValue((dir_ / "cache").string()));
    auto s1 = scene(g, 1), s4 = scene(g, 4);
    ASSERT_TRUE(s1->scene().description->animated());
    EXPECT_EQ(s1->scene().description->keyRange(), (KeyRange{1, 4}));
    EXPECT_NE(s1->contentHash(), s4->contentHash());
    const ImageRgb r1 = render(g, 1), r4 = render(g, 4);
    EXPECT_EQ(cacheFiles(), 2u);
    ASSERT_EQ(r1.pixels.size(), r4.pixels.size());
    double change = 0, sum = 0;
    for (size_t i = 0; i < r1.pixels.size(); ++i) {
        change += glm::length(r4.pixels[i] - r1.pixels[i]);
        sum += glm::length(r1.pixels[i]);
    }
    EXPECT_GT(sum, 0.0);
    EXPECT_GT(change, 0.05 * sum) << "the ball rolled and the camera moved";
}

}  // namespace
}  // namespace envy::nodes
