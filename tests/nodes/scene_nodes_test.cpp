// The node types that read a scene (Scene, Select, FillIn, Contrast, Render), end to end on
// a tiny scene: a sphere over a plane, 24² pixels, a 6·4² light, under a map with a sun.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "core/edit/fill_in.h"
#include "core/edit/selection.h"
#include "core/edit/strokes.h"
#include "core/edit/translate.h"
#include "core/envmap/envmap_io.h"
#include "core/scene/scene_loader.h"
#include "core/transport/transport_cache.h"
#include "nodes/evaluator.h"
#include "nodes/graph_file.h"
#include "tiny_scene.h"

namespace envy::nodes {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const Vec3 kSun = testing::kTinySun;

/// A folder with the scene, a sun-and-sky map (sky 0.125, sun cap of 25° at 8), and a graph
/// EnvMap → Select(shadow of the sphere) → FillIn / Contrast / Merge, Scene → Render.
class SceneGraph : public ::testing::Test {
protected:
    static void SetUpTestSuite() {
        dir_ = fs::temp_directory_path() / ("envy-scene-nodes-" + std::to_string(::getpid()));
        fs::create_directories(dir_ / "cache");
        testing::writeTinySceneAndSky(dir_);
        strokes_ = testing::tinyShadowStrokes(dir_);
        outPixel_ = testing::tinyPixelOf(dir_, testing::kTinyLitGround);
    }
    static void TearDownTestSuite() { fs::remove_all(dir_); }

    static std::string graphText() {
        json g = {{"format", "envylight-graph"},
                  {"version", 1},
                  {"nodes",
                   {{{"id", "scene"}, {"type", "envy.Scene"}, {"params", {{"file", "tiny.scene.json"}, {"cache_dir", "cache"}}}},
                    {{"id", "env"}, {"type", "envy.EnvMap"}, {"params", {{"file", "sky.exr"}, {"face_res", 8}}}},
                    {{"id", "sel"}, {"type", "envy.Select"}, {"params", {{"strokes", strokes_}, {"kind", "shadow"}}}},
                    {{"id", "fill"}, {"type", "envy.FillIn"}},
                    {{"id", "con"}, {"type", "envy.Contrast"}, {"params", {{"alpha", 0.0}}}},
                    {{"id", "merge"}, {"type", "envy.Merge"}},
                    {{"id", "render"}, {"type", "envy.Render"}, {"params", {{"terms", 96}}}}}},
                  {"connections",
                   {{{"from", "env.envmap"}, {"to", "sel.envmap"}},
                    {{"from", "scene.scene"}, {"to", "sel.scene"}},
                    {{"from", "sel.layers"}, {"to", "fill.layers"}},
                    {{"from", "sel.layers"}, {"to", "con.layers"}},
                    {{"from", "sel.layers"}, {"to", "merge.layers"}},
                    {{"from", "scene.scene"}, {"to", "render.scene"}},
                    {{"from", "sel.layers"}, {"to", "render.layers"}}}}};
        return g.dump(2);
    }

    void SetUp() override { graph_ = std::make_unique<Graph>(builtinNodeRegistry(), parseGraph(graphText(), "g.envy", dir_.string())); }

    std::shared_ptr<const LayersValue> layers(const std::string& node) {
        return valueAs<LayersValue>(ev_.evaluate(graph_->data(), node, "layers", 1));
    }
    const ImageRgb& image() {
        lastImage_ = valueAs<ImageValue>(ev_.evaluate(graph_->data(), "render", "image", 1));
        return lastImage_->image();
    }
    /// Mean colour of the out stroke's 3×3 pixels.
    Rgb outMean(const ImageRgb& img) const {
        Rgb s(0);
        const int x = int(outPixel_[0].get<float>()), y = int(outPixel_[1].get<float>());
        for (int dy = -1; dy <= 1; ++dy)
            for (int dx = -1; dx <= 1; ++dx) s += img.at(x + dx, y + dy);
        return s / 9.0f;
    }

    static inline fs::path dir_;
    static inline json strokes_;
    static inline json outPixel_;
    std::unique_ptr<Graph> graph_;
    Evaluator ev_;
    std::shared_ptr<const ImageValue> lastImage_;
};

TEST_F(SceneGraph, SelectSplitsExactlyAndFindsTheSun) {
    auto env = valueAs<EnvMapValue>(ev_.evaluate(graph_->data(), "env", "envmap", 1));
    auto merged = valueAs<EnvMapValue>(ev_.evaluate(graph_->data(), "merge", "envmap", 1));
    for (size_t k = 0; k < env->map().texelCount(); ++k) ASSERT_EQ(merged->map()[k], env->map()[k]) << k;  // L = Lf + Lb
    auto l = layers("sel");
    const size_t sun = env->map().texelIndexOf(kSun), ground = env->map().texelIndexOf(Vec3(0, -1, 0));
    EXPECT_EQ(l->foreground()[sun], env->map()[sun]);  // the light the shadow lacks
    EXPECT_EQ(l->foreground()[ground], Rgb(0));
    ASSERT_TRUE(l->selectionMask());
    ASSERT_TRUE(l->context());
    EXPECT_EQ(l->context()->kind, FeatureKind::Shadow);
    auto delta = valueAs<EnvMapValue>(ev_.evaluate(graph_->data(), "sel", "delta", 1));
    EXPECT_GT(delta->map()[sun].r, 0.0f);  // −Δ > 0 at the sun: the red channel of the view
}

TEST_F(SceneGraph, TheTransportIsComputedOnceAndShared) {
    layers("sel");
    // A second selection with another ε, and a render, on the same scene.
    graph_->addNode("envy.Select", "sel2");
    graph_->setParam("sel2", "strokes", JsonBlob(strokes_));
    graph_->setParam("sel2", "kind", std::string("shadow"));
    graph_->setParam("sel2", "eps_scale", 2.0);
    graph_->connect({"env", "envmap"}, {"sel2", "envmap"});
    graph_->connect({"scene", "scene"}, {"sel2", "scene"});
    layers("sel2");
    image();
    size_t transports = 0;
    for (const auto& e : fs::directory_iterator(dir_ / "cache")) transports += e.path().extension() == ".envt";
    EXPECT_EQ(transports, 1u);
    auto s = valueAs<SceneValue>(ev_.evaluate(graph_->data(), "scene", "scene", 1));
    EXPECT_EQ(s->resources().makeCount(), 3u);  // one exact transport, one compressed, one background
}

TEST_F(SceneGraph, RenderIsLinearInTheLayers) {
    const ImageRgb sum = image();
    graph_->setParam("render", "show", std::string("foreground"));
    const ImageRgb fg = image();
    EXPECT_EQ(lastImage_->layer(), ImageLayer::Foreground);
    graph_->setParam("render", "show", std::string("background"));
    const ImageRgb bg = image();
    graph_->disconnect({"render", "layers"});
    graph_->connect({"env", "envmap"}, {"render", "envmap"});
    graph_->setParam("render", "show", std::string("sum"));
    const ImageRgb direct = image();
    float peak = 0;
    for (size_t p = 0; p < sum.pixels.size(); ++p) {
        peak = std::max(peak, sum.pixels[p].g);
        for (int c = 0; c < 3; ++c) {
            EXPECT_NEAR(fg.pixels[p][c] + bg.pixels[p][c], sum.pixels[p][c], 1e-3f * (1 + sum.pixels[p][c])) << p;
            EXPECT_NEAR(direct.pixels[p][c], sum.pixels[p][c], 1e-3f * (1 + sum.pixels[p][c])) << p;
        }
    }
    EXPECT_GT(peak, 0.1f);
    // The out stroke sees the sun: its foreground render is most of its light.
    EXPECT_GT(outMean(fg).g, 0.5f * outMean(sum).g);
}

/// Max over pixels and channels of |a − b| / (1 + |b|).
float maxRelativeDifference(const ImageRgb& a, const ImageRgb& b) {
    EXPECT_EQ(a.pixels.size(), b.pixels.size());
    float worst = 0;
    for (size_t p = 0; p < a.pixels.size(); ++p)
        for (int c = 0; c < 3; ++c)
            worst = std::max(worst, std::abs(a.pixels[p][c] - b.pixels[p][c]) / (1 + std::abs(b.pixels[p][c])));
    return worst;
}

TEST_F(SceneGraph, ScalingALayerRecomposesTheRendersAlreadyMade) {
    // sel → tint (Brightness) → merge2 → render (envmap), and the same map read back from a
    // file by a plain EnvMap → direct: the independent render of the summed texels.
    graph_->addNode("envy.Brightness", "tint");
    graph_->addNode("envy.Merge", "merge2");
    graph_->connect({"sel", "layers"}, {"tint", "layers"});
    graph_->connect({"tint", "layers"}, {"merge2", "layers"});
    graph_->disconnect({"render", "layers"});
    graph_->connect({"merge2", "envmap"}, {"render", "envmap"});
    graph_->setParam("tint", "scale", 2.0);
    image();
    EXPECT_TRUE(lastImage_->parts().empty()) << "new maps: their sum is rendered, one light";
    graph_->setParam("tint", "scale", 2.5);
    image();
    const auto before = lastImage_;
    ASSERT_EQ(before->parts().size(), 2u);  // the same maps again: one render per layer map

    graph_->setParam("tint", "scale", 3.5);
    graph_->setParam("tint", "tint", glm::dvec3(1.0, 0.5, 0.25));
    const ImageRgb composed = image();
    ASSERT_EQ(lastImage_->parts().size(), 2u);
    for (size_t i = 0; i < 2; ++i) EXPECT_EQ(lastImage_->parts()[i], before->parts()[i]) << "no new transport multiply";

    auto merged = valueAs<EnvMapValue>(ev_.evaluate(graph_->data(), "merge2", "envmap", 1));
    writeEnvMap((dir_ / "merged.exr").string(), merged->map(), EnvmapLayout::Cube);
    graph_->addNode("envy.EnvMap", "read");
    graph_->setParam("read", "file", std::string("merged.exr"));
    graph_->setParam("read", "face_res", 8);
    graph_->addNode("envy.Render", "direct");
    graph_->setParam("direct", "terms", 96);
    graph_->connect({"read", "envmap"}, {"direct", "envmap"});
    graph_->connect({"scene", "scene"}, {"direct", "scene"});
    auto direct = valueAs<ImageValue>(ev_.evaluate(graph_->data(), "direct", "image", 1));
    ASSERT_EQ(direct->parts().size(), 1u);
    EXPECT_LT(maxRelativeDifference(composed, direct->image()), 1e-5f);
    // The edit is visible: the tinted foreground changed the image.
    EXPECT_GT(maxRelativeDifference(composed, before->image()), 0.01f);
}

TEST_F(SceneGraph, AnExposureChangeOnTheMapRecomposesTheRenderOfIt) {
    graph_->addNode("envy.Render", "plain");
    graph_->setParam("plain", "terms", 96);
    graph_->connect({"env", "envmap"}, {"plain", "envmap"});
    graph_->connect({"scene", "scene"}, {"plain", "scene"});
    auto render = [&] { return valueAs<ImageValue>(ev_.evaluate(graph_->data(), "plain", "image", 1)); };
    const auto before = render();
    ASSERT_EQ(before->parts().size(), 1u);
    graph_->setParam("env", "exposure", 1.5);
    const auto after = render();
    ASSERT_EQ(after->parts().size(), 1u);
    EXPECT_EQ(after->parts()[0], before->parts()[0]) << "no new transport multiply";
    // Every pixel the scene covers is 2^1.5 brighter (the plate, drawn from the map, too).
    const float gain = std::exp2(1.5f);
    size_t lit = 0;
    for (int y = 0; y < before->image().height; ++y)
        for (int x = 0; x < before->image().width; ++x)
            for (int c = 0; c < 3; ++c) {
                const float b = before->image().at(x, y)[c];
                EXPECT_NEAR(after->image().at(x, y)[c], gain * b, 1e-5f * (1 + gain * b)) << x << "," << y;
                lit += b > 0;
            }
    EXPECT_GT(lit, 0u);
}

TEST_F(SceneGraph, AContrastChangeRecomposesAndKeepsTheOutStroke) {
    graph_->disconnect({"render", "layers"});
    graph_->connect({"con", "layers"}, {"render", "layers"});
    // α below 1 (β = 1 + (1 − α)·f/b > 0): within the bound, so the out stroke is kept.
    graph_->setParam("con", "alpha", 0.25);
    const Rgb low = outMean(image());
    EXPECT_TRUE(lastImage_->parts().empty());  // first meeting of the layers: the sum
    graph_->setParam("con", "alpha", 0.5);
    const Rgb mid = outMean(image());
    const auto first = lastImage_;
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(mid[c], low[c], 0.02f * low[c]);
    graph_->setParam("con", "alpha", 0.75);
    const Rgb high = outMean(image());
    ASSERT_EQ(lastImage_->parts().size(), 2u);
    for (size_t i = 0; i < 2; ++i) EXPECT_EQ(lastImage_->parts()[i], first->parts()[i]);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(high[c], low[c], 0.02f * low[c]);
    EXPECT_GT(maxRelativeDifference(lastImage_->image(), first->image()), 0.01f);  // the shadow did change
}

TEST_F(SceneGraph, TheSharpBackgroundIsDrawnFromTheMap) {
    // Looking up from the ground: the top rows see the sky at the map's resolution
    // (8² per face), not the light's (4²).
    graph_->disconnect({"render", "layers"});
    graph_->connect({"env", "envmap"}, {"render", "envmap"});
    const ImageRgb sharp = image();
    graph_->setParam("render", "background", std::string("light"));
    const ImageRgb light = image();
    const Scene scene = loadScene((dir_ / "tiny.scene.json").string());
    auto env = valueAs<EnvMapValue>(ev_.evaluate(graph_->data(), "env", "envmap", 1));
    // Pixel (0, 0) misses the scene; the sharp render shows the map's box-filtered lookup.
    Rgb expected(0);
    for (int v = 0; v < 3; ++v)
        for (int u = 0; u < 3; ++u) expected += env->map().sampleBilinear(scene.camera.rayDirection((u + 0.5f) / 3, (v + 0.5f) / 3));
    expected /= 9.0f;
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(sharp.at(0, 0)[c], expected[c], 1e-5f * (1 + expected[c]));
    EXPECT_NE(sharp.at(0, 0), light.at(0, 0));
}

TEST_F(SceneGraph, ReselectingOnANewMapReusesTheStrokesTransport) {
    auto first = layers("sel");
    const size_t made = ev_.resources().makeCount();
    // Brighter map, same strokes: Select runs again but averages no rows.
    graph_->setParam("env", "exposure", 1.0);
    auto second = layers("sel");
    EXPECT_NE(first, second);
    EXPECT_EQ(ev_.resources().makeCount(), made);
    // The same result as the selection done in one piece by core/edit.
    auto env = valueAs<EnvMapValue>(ev_.evaluate(graph_->data(), "env", "envmap", 1));
    auto scene = valueAs<SceneValue>(ev_.evaluate(graph_->data(), "scene", "scene", 1));
    const auto transport = TransportCache::openOrBuild(scene->scene(), (dir_ / "cache").string());
    SelectOptions opts;
    opts.kind = FeatureKind::Shadow;
    opts.meanAlbedo = scene->scene().meanAlbedo();
    const Selection direct = selectFeature(env->map(), *transport, strokesFromJson(strokes_, "strokes"), opts);
    for (size_t k = 0; k < direct.layers.foreground.texelCount(); ++k) {
        ASSERT_EQ(second->foreground()[k], direct.layers.foreground[k]) << k;
        ASSERT_EQ(second->background()[k], direct.layers.background[k]) << k;
    }
    // New strokes are averaged afresh.
    json moved = strokes_;
    moved["out"][0]["radius"] = 2.5;
    graph_->setParam("sel", "strokes", JsonBlob(moved));
    layers("sel");
    EXPECT_EQ(ev_.resources().makeCount(), made + 1);  // the out stroke only
}

TEST_F(SceneGraph, ContrastKeepsTheOutStroke) {
    const Rgb before = outMean(image());
    graph_->disconnect({"render", "layers"});
    graph_->connect({"con", "layers"}, {"render", "layers"});
    const Rgb after = outMean(image());  // α = 0: the sun is gone, β lifts the sky to make up for it
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(after[c], before[c], 0.02f * before[c]);
    auto con = layers("con");
    EXPECT_EQ(con->foreground().integral(), Rgb(0));
}

TEST_F(SceneGraph, FillInKeepsTheSumAndSwapLosesTheMask) {
    auto sel = layers("sel"), fill = layers("fill");
    for (size_t k = 0; k < sel->foreground().texelCount(); ++k)
        ASSERT_EQ(fill->foreground()[k] + fill->background()[k], sel->foreground()[k] + sel->background()[k]) << k;
    graph_->addNode("envy.Swap", "swap");
    graph_->addNode("envy.FillIn", "fill2");
    graph_->connect({"sel", "layers"}, {"swap", "layers"});
    graph_->connect({"swap", "layers"}, {"fill2", "layers"});
    EXPECT_THROW(layers("fill2"), NodeError);
}

TEST_F(SceneGraph, FillInRefusesEditedLayersSayingWhyAndWorksRightAfterTheSplit) {
    // Contrast α = 0 left the hole black: a fill of its layers broke Lb = min(L, L̂) (the
    // hole stayed black), and before this check FillIn returned that silently.
    graph_->addNode("envy.FillIn", "fill_after_contrast");
    graph_->connect({"con", "layers"}, {"fill_after_contrast", "layers"});
    graph_->addNode("envy.Brightness", "brighter");
    graph_->addNode("envy.FillIn", "fill_after_brightness");
    graph_->connect({"sel", "layers"}, {"brighter", "layers"});
    graph_->connect({"brighter", "layers"}, {"fill_after_brightness", "layers"});
    for (const char* id : {"fill_after_contrast", "fill_after_brightness"}) {
        try {
            layers(id);
            FAIL() << id << " filled edited layers";
        } catch (const NodeError& e) {
            EXPECT_EQ(e.nodeId(), id);
            EXPECT_NE(std::string(e.what()).find("the layers were edited after their selection"), std::string::npos) << e.what();
            EXPECT_NE(std::string(e.what()).find("directly after the Select or Read Layers"), std::string::npos) << e.what();
        }
    }
    // Right after the Select (and after another FillIn) it works, and Lb = min(L, L̂) holds.
    graph_->addNode("envy.FillIn", "fill_twice");
    graph_->connect({"fill", "layers"}, {"fill_twice", "layers"});
    auto sel = layers("sel"), fill = layers("fill"), twice = layers("fill_twice");
    const CubeMap hat = fillInInterpolant(sel->foreground() + sel->background(), *sel->selectionMask());
    for (size_t k = 0; k < sel->foreground().texelCount(); ++k)
        for (int c = 0; c < 3; ++c) {
            const float l = sel->foreground()[k][c] + sel->background()[k][c];
            if ((*sel->selectionMask())[k][c] > 0.5f) ASSERT_EQ(fill->background()[k][c], std::min(l, hat[k][c])) << k;
            ASSERT_EQ(twice->background()[k][c], fill->background()[k][c]) << k;
        }
}

TEST_F(SceneGraph, TranslateHighlightMovesTheLayerByTheAmountAsked) {
    // Reference on the lit ground, target on the ball's sunny side: some rotation R.
    json strokes = {{"reference", strokes_["out"]}, {"target", {{{"points", {outPixel_}}, {"radius", 1.5}}}}};
    const Scene scene = loadScene((dir_ / "tiny.scene.json").string());
    Vec2 ball;
    ASSERT_TRUE(scene.camera.project(Vec3(0.3f, 1.15f, 0.2f), &ball));
    strokes["target"][0]["points"] = {{ball.x, ball.y}};
    graph_->addNode("envy.TranslateHighlight", "move");
    graph_->setParam("move", "strokes", JsonBlob(strokes));
    graph_->connect({"sel", "layers"}, {"move", "layers"});
    graph_->connect({"scene", "scene"}, {"move", "scene"});
    auto in = layers("sel");
    auto all = layers("move");
    const Rgb e0 = in->foreground().integral(), e1 = all->foreground().integral();
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(e1[c], e0[c], 1e-4f * e0[c]);  // a rotation keeps energy
    const Vec3 d0 = in->foreground().brightestDirection(), d1 = all->foreground().brightestDirection();
    EXPECT_LT(glm::dot(d0, d1), 0.999f);  // it moved
    // The result is the one core/edit computes from the strokes in one piece.
    const auto transport = TransportCache::openOrBuild(scene, (dir_ / "cache").string());
    const TranslationResult direct = translateHighlight(in->toLayers(), *transport, strokesFromJson(strokes, "strokes"));
    for (size_t k = 0; k < direct.layers.foreground.texelCount(); ++k)
        ASSERT_EQ(all->foreground()[k], direct.layers.foreground[k]) << k;
    // The strokes' averages are kept: a brighter map reads no rows, a moved target only its own.
    const size_t made = ev_.resources().makeCount();
    graph_->setParam("env", "exposure", 0.5);
    layers("move");
    EXPECT_EQ(ev_.resources().makeCount(), made);
    strokes["target"][0]["radius"] = 2.5;
    graph_->setParam("move", "strokes", JsonBlob(strokes));
    layers("move");
    EXPECT_EQ(ev_.resources().makeCount(), made + 1);
    graph_->setParam("env", "exposure", 0.0);
    graph_->setParam("move", "amount", 0.0);
    auto none = layers("move");
    in = layers("sel");
    for (size_t k = 0; k < in->foreground().texelCount(); ++k) ASSERT_EQ(none->foreground()[k], in->foreground()[k]) << k;
    for (size_t k = 0; k < in->background().texelCount(); ++k) ASSERT_EQ(none->background()[k], in->background()[k]) << k;
}

TEST_F(SceneGraph, StrokesAreCheckedWhenTheFileLoads) {
    std::string text = graphText();
    const std::string from = "\"in\":";
    text.replace(text.find(from), from.size(), "\"inn\":");
    try {
        parseGraph(text, "g.envy", dir_.string());
        FAIL();
    } catch (const GraphFileError& e) {
        // Located at the parameter's value: its line and column, then its JSON path.
        const size_t value = text.find("\"strokes\":") + 11;
        const size_t line = 1 + size_t(std::count(text.begin(), text.begin() + long(value), '\n'));
        const size_t col = value - text.rfind('\n', value);
        EXPECT_EQ(e.where(), "g.envy:" + std::to_string(line) + ":" + std::to_string(col) + ": /nodes/2/params/strokes");
        EXPECT_NE(e.what_only().find("node 'sel': parameter 'strokes':"), std::string::npos) << e.what();
        EXPECT_NE(e.what_only().find("inn"), std::string::npos) << e.what();
    }
}

TEST_F(SceneGraph, SavesAndReloadsByteIdentically) {
    saveGraph(graph_->data(), (dir_ / "a.envy").string());
    saveGraph(loadGraph((dir_ / "a.envy").string()), (dir_ / "b.envy").string());
    std::ifstream a(dir_ / "a.envy"), b(dir_ / "b.envy");
    EXPECT_EQ(std::string(std::istreambuf_iterator<char>(a), {}), std::string(std::istreambuf_iterator<char>(b), {}));
}

}  // namespace
}  // namespace envy::nodes
