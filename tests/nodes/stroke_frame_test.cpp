// The nodes that read strokes drawn on the rendered image: they read the scene at the frame
// the strokes were drawn on (parameter "frame", §3.3), so with an animated scene their
// results — and Contrast's β after them — hold at every frame; stroke pixels that see the
// map are left out with a warning, a stroke that sees no geometry is an error naming the
// node and the group; version-1 graphs are upgraded to pin their strokes to the first frame.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "core/edit/selection.h"
#include "core/edit/strokes.h"
#include "core/envmap/envmap_io.h"
#include "core/scene/scene_description.h"
#include "core/scene/scene_loader.h"
#include "core/transport/transport_cache.h"
#include "nodes/evaluator.h"
#include "nodes/graph_file.h"

namespace envy::nodes {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const Vec3 kSun = glm::normalize(Vec3(0.5f, 1.0f, 0.3f));

/// A ball over a plane, 20×20 pixels, a 6·4² light; the ball hops from frame 1 to frame 3.
const char* kHopScene = R"({ "format": "envylight-scene", "version": 2,
  "camera": {"eye": [0, 2, 3], "target": [0, 0.3, 0], "fov_y_deg": 50, "width": 20, "height": 20},
  "objects": [{"name": "ball", "primitive": "sphere", "radius": 0.4, "segments": 16,
               "transform": {"keyframes": [{"frame": 1, "translate": [0, 0.4, 0]},
                                           {"frame": 3, "translate": [0.9, 1.1, 0]}]},
               "material": {"kd": 0.5, "ks": 0.3, "exponent": 10}},
              {"name": "ground", "primitive": "plane", "size": 6}],
  "transport": {"light_face_res": 4, "samples_per_pixel": 4}})";

class StrokeFrame : public ::testing::Test {
protected:
    void SetUp() override {
        const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
        dir_ = fs::temp_directory_path() / ("envy-stroke-frame-" + std::string(info->name()) + "-" + std::to_string(::getpid()));
        fs::remove_all(dir_);
        fs::create_directories(dir_ / "cache");
        std::ofstream(dir_ / "hop.scene.json") << kHopScene;
        CubeMap env(8, Rgb(0.125f));
        for (size_t k = 0; k < env.texelCount(); ++k)
            if (glm::dot(env.direction(k), kSun) > std::cos(glm::radians(25.0f))) env[k] = Rgb(8.0f);
        writeEnvMap((dir_ / "sky.exr").string(), env, EnvmapLayout::Cube);
        frame1_ = loadSceneDescription((dir_ / "hop.scene.json").string())->at(1);
    }
    void TearDown() override { fs::remove_all(dir_); }

    json pixelOf(const Vec3& p) const {
        Vec2 px;
        EXPECT_TRUE(frame1_.camera.project(p, &px));
        return json::array({px.x, px.y});
    }
    /// In on the ball's shadow at frame 1, out on lit ground.
    json shadowStrokes() const {
        const Vec3 centre(0, 0.4f, 0);
        return {{"in", {{{"points", {pixelOf(centre - kSun * (centre.y / kSun.y))}}, {"radius", 1.5}}}},
                {"out", {{{"points", {pixelOf(Vec3(-1.0f, 0, 0.8f))}}, {"radius", 1.5}}}}};
    }

    /// Scene, EnvMap → Select (its params) → Contrast(α = 0.5) ; frames \p start–3.
    std::unique_ptr<Graph> graph(const json& selectParams, int start = 1) const {
        const json g = {
            {"format", "envylight-graph"},
            {"version", kGraphVersion},
            {"frames", {{"start", start}, {"end", 3}}},
            {"nodes",
             {{{"id", "scene"}, {"type", "envy.Scene"}, {"params", {{"file", "hop.scene.json"}, {"cache_dir", "cache"}}}},
              {{"id", "env"}, {"type", "envy.EnvMap"}, {"params", {{"file", "sky.exr"}, {"face_res", 8}}}},
              {{"id", "sel"}, {"type", "envy.Select"}, {"params", selectParams}},
              {{"id", "con"}, {"type", "envy.Contrast"}, {"params", {{"alpha", 0.5}}}}}},
            {"connections",
             {{{"from", "env.envmap"}, {"to", "sel.envmap"}},
              {{"from", "scene.scene"}, {"to", "sel.scene"}},
              {{"from", "sel.layers"}, {"to", "con.layers"}}}}};
        return std::make_unique<Graph>(builtinNodeRegistry(), parseGraph(g.dump(), "g.envy", dir_.string()));
    }

    std::shared_ptr<const LayersValue> layers(const Graph& g, const std::string& node, int frame) {
        return valueAs<LayersValue>(ev_.evaluate(g.data(), node, "layers", frame, opts_));
    }

    /// selectFeature() on the scene of \p frame, from core (the independent way).
    Selection directSelection(int frame, const json& strokes) const {
        const Scene scene = loadSceneDescription((dir_ / "hop.scene.json").string())->at(frame);
        auto transport = TransportCache::openOrBuild(scene, (dir_ / "cache").string());
        SelectOptions o;
        o.kind = FeatureKind::Shadow;
        o.meanAlbedo = scene.meanAlbedo();
        const CubeMap env = loadEnvMap((dir_ / "sky.exr").string(), 8);
        return selectFeature(env, *transport, strokesFromJson(strokes, "strokes"), o, {}, &scene.camera);
    }

    fs::path dir_;
    Scene frame1_;
    Evaluator ev_;
    EvalOptions opts_;
};

TEST_F(StrokeFrame, TheSplitIsTheStrokeFramesAtEveryFrame) {
    const json strokes = shadowStrokes();
    auto g = graph({{"strokes", strokes}, {"kind", "shadow"}, {"frame", 1}});
    // The test needs a scene where the frame matters: at frame 3 the ball has left its
    // shadow, so selecting there (what Select did before it had a frame) is another split.
    const Selection at1 = directSelection(1, strokes);
    bool differs = false;
    try {
        differs = directSelection(3, strokes).mask.texels().size() != at1.mask.texels().size() ||
                  !std::equal(at1.mask.texels().begin(), at1.mask.texels().end(), directSelection(3, strokes).mask.texels().begin());
    } catch (const Error&) {
        differs = true;  // or no split at all
    }
    ASSERT_TRUE(differs);

    EXPECT_EQ(ev_.cacheKey(g->data(), "sel", 1), ev_.cacheKey(g->data(), "sel", 3));
    EXPECT_EQ(ev_.cacheKey(g->data(), "con", 1), ev_.cacheKey(g->data(), "con", 3));
    for (int frame : {1, 2, 3}) {
        auto l = layers(*g, "sel", frame);
        for (size_t k = 0; k < at1.mask.texelCount(); ++k) {
            ASSERT_EQ(l->foreground()[k], at1.layers.foreground[k]) << "frame " << frame << " texel " << k;
            ASSERT_EQ(l->background()[k], at1.layers.background[k]) << "frame " << frame << " texel " << k;
        }
    }
    // Contrast's β comes from the Select's out stroke: the same at every frame too.
    auto c1 = layers(*g, "con", 1), c3 = layers(*g, "con", 3);
    for (size_t k = 0; k < at1.mask.texelCount(); ++k) ASSERT_EQ(c1->background()[k], c3->background()[k]) << k;
    EXPECT_EQ(ev_.stats().evaluations, 4u) << "scene, env, sel and con ran once for three frames";
}

TEST_F(StrokeFrame, FrameZeroIsTheGraphsFirstFrame) {
    const json strokes = shadowStrokes();
    EXPECT_EQ(builtinNodeRegistry().find("envy.Select")->findParam("frame")->defaultValue, ParamValue(0));
    auto zero = graph({{"strokes", strokes}, {"kind", "shadow"}}, 2);  // frames 2–3
    auto two = graph({{"strokes", strokes}, {"kind", "shadow"}, {"frame", 2}}, 2);
    auto one = graph({{"strokes", strokes}, {"kind", "shadow"}, {"frame", 1}}, 2);
    EXPECT_EQ(ev_.cacheKey(zero->data(), "sel", 2), ev_.cacheKey(zero->data(), "sel", 3));
    // The in stroke's transport (what the stroke sees of the scene) tells the frames apart.
    auto z = layers(*zero, "sel", 3), t = layers(*two, "sel", 3), o = layers(*one, "sel", 3);
    EXPECT_EQ(z->context()->in.rows, t->context()->in.rows);
    EXPECT_NE(z->context()->in.rows, o->context()->in.rows) << "frame 0 read frame 1's scene, not the graph's first (2)";
}

TEST_F(StrokeFrame, AFrameWithNoSceneIsAnErrorSayingWhichFrame) {
    // A scene file per frame ("####"), present only for frame 1.
    fs::copy_file(dir_ / "hop.scene.json", dir_ / "hop.0001.scene.json");
    json g = json::parse(R"({"format": "envylight-graph", "version": 2, "frames": {"start": 1, "end": 3},
      "nodes": [{"id": "scene", "type": "envy.Scene", "params": {"file": "hop.####.scene.json", "cache_dir": "cache"}},
                {"id": "env", "type": "envy.EnvMap", "params": {"file": "sky.exr", "face_res": 8}},
                {"id": "sel", "type": "envy.Select", "params": {"frame": 2, "kind": "shadow"}}],
      "connections": [{"from": "env.envmap", "to": "sel.envmap"}, {"from": "scene.scene", "to": "sel.scene"}]})");
    g["nodes"][2]["params"]["strokes"] = shadowStrokes();
    Graph graph(builtinNodeRegistry(), parseGraph(g.dump(), "g.envy", dir_.string()));
    try {
        ev_.evaluate(graph.data(), "sel", "layers", 1);
        FAIL() << "evaluated against a scene that does not exist";
    } catch (const NodeError& e) {
        EXPECT_EQ(e.nodeId(), "sel");
        const std::string m = e.what();
        EXPECT_NE(m.find("the scene at frame 2, the frame the strokes were drawn on (parameter 'frame')"), std::string::npos) << m;
        EXPECT_NE(m.find("node 'scene'"), std::string::npos) << m;
        EXPECT_NE(m.find("hop.0002.scene.json"), std::string::npos) << m;
    }
}

TEST_F(StrokeFrame, PixelsThatSeeTheMapAreLeftOutWithAWarningAndAStrokeOnTheSkyIsRefused) {
    std::vector<std::string> warnings;
    opts_.warning = [&](const std::string& node, const std::string& message) { warnings.push_back(node + ": " + message); };
    // The top rows of the image see the sky behind the ground's far edge.
    ASSERT_FALSE(loadSceneDescription((dir_ / "hop.scene.json").string())->at(1).camera.width != 20);
    json strokes = shadowStrokes();
    strokes["out"] = {{{"points", {{10.0, 0.5}, {10.0, 12.0}}}, {"radius", 1.0}}};  // from the sky onto the ground
    auto g = graph({{"strokes", strokes}, {"kind", "shadow"}, {"frame", 1}});
    auto l = layers(*g, "sel", 1);
    const StrokeTransport& out = l->context()->out;
    ASSERT_GT(out.missedPixels, 0u);
    ASSERT_EQ(warnings.size(), 1u);
    EXPECT_EQ(warnings[0], "sel: " + droppedPixelsNote(out, "out"));
    EXPECT_NE(warnings[0].find(std::to_string(out.missedPixels) + " see only the environment map"), std::string::npos) << warnings[0];

    strokes["out"] = {{{"points", {{10.0, 0.5}}}, {"radius", 1.0}}};  // only sky
    auto sky = graph({{"strokes", strokes}, {"kind", "shadow"}, {"frame", 1}});
    try {
        layers(*sky, "sel", 1);
        FAIL() << "a stroke on the sky was accepted";
    } catch (const NodeError& e) {
        EXPECT_EQ(e.nodeId(), "sel");
        EXPECT_NE(std::string(e.what()).find("parameter 'strokes': /out: none of the"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("sees the scene"), std::string::npos) << e.what();
    }
}

TEST_F(StrokeFrame, AVersion1GraphPinsItsStrokesToTheFirstFrame) {
    const std::string v1 = R"({"format": "envylight-graph", "version": 1, "frames": {"start": 5, "end": 9},
      "nodes": [{"id": "scene", "type": "envy.Scene", "params": {"file": "hop.scene.json"}},
                {"id": "env", "type": "envy.EnvMap", "params": {"file": "sky.exr"}},
                {"id": "sel", "type": "envy.Select", "params": {"kind": "shadow"}},
                {"id": "keyed", "type": "envy.Select", "keys": {"frame": [{"frame": 5, "value": 6}, {"frame": 9, "value": 8}]}},
                {"id": "move", "type": "envy.TranslateShadow"},
                {"id": "high", "type": "envy.TranslateHighlight", "params": {"amount": 0.5}},
                {"id": "con", "type": "envy.Contrast"}],
      "connections": []})";
    json doc = parseGraphText(v1, "old.envy");
    EXPECT_EQ(upgradeGraphJson(doc, "old.envy"), 1);
    EXPECT_EQ(doc["version"], 2);
    EXPECT_EQ(doc["nodes"][2]["params"], (json{{"kind", "shadow"}, {"frame", 5}}));
    EXPECT_FALSE(doc["nodes"][3].contains("params")) << "a keyed frame is kept as keyed";
    EXPECT_EQ(doc["nodes"][4]["params"], (json{{"frame", 5}}));
    EXPECT_EQ(doc["nodes"][5]["params"], (json{{"amount", 0.5}, {"frame", 5}}));
    EXPECT_FALSE(doc["nodes"][6].contains("params")) << "Contrast reads no scene: no frame";
    EXPECT_FALSE(doc["nodes"][0]["params"].contains("frame"));
    // Loaded and saved, it is a version-2 file that says the frame.
    const GraphData g = parseGraph(v1, "old.envy", dir_.string());
    EXPECT_EQ(std::get<int>(g.findNode("sel")->param("frame").constant()), 5);
    const std::string saved = graphToText(g, dir_.string());
    EXPECT_NE(saved.find("\"version\": 2"), std::string::npos);
    EXPECT_NE(saved.find("\"frame\": 5"), std::string::npos) << saved;
    // Its problems still say line and column (the upgrade only added keys).
    const std::string bad = std::string(v1).replace(v1.find("\"kind\": \"shadow\""), 16, "\"kind\": \"shadw\"");
    try {
        parseGraph(bad, "old.envy", dir_.string());
        FAIL();
    } catch (const GraphFileError& e) {
        const size_t at = bad.find("\"shadw\"");
        const size_t line = 1 + size_t(std::count(bad.begin(), bad.begin() + long(at), '\n'));
        const size_t col = at - bad.rfind('\n', at);
        EXPECT_EQ(e.diagnostics().at(0).where,
                  "old.envy:" + std::to_string(line) + ":" + std::to_string(col) + ": /nodes/2/params/kind");
    }
}

}  // namespace
}  // namespace envy::nodes
