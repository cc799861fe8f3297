// envy.WriteLayers and envy.ReadLayers (§6's integrated workflow) in graphs on a tiny scene:
// Select → WriteLayers, then ReadLayers → Merge → Write and ReadLayers → Contrast, the cache
// noticing a layer file edited outside the graph, and a rewrite removing a mask it no longer
// writes.
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "core/edit/layers_io.h"
#include "core/envmap/convert.h"
#include "core/envmap/envmap_io.h"
#include "core/image/exr_io.h"
#include "core/scene/scene_loader.h"
#include "nodes/evaluator.h"
#include "nodes/graph_file.h"
#include "tiny_scene.h"

namespace envy::nodes {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

bool sameBits(const CubeMap& a, const CubeMap& b) {
    return a.faceRes() == b.faceRes() &&
           std::memcmp(a.texels().data(), b.texels().data(), a.texelCount() * sizeof(Rgb)) == 0;
}

/// A sphere over a plane (24² pixels, a 6·4² light) under a sun-and-sky map; the graph selects
/// the sphere's shadow, writes the layers (cube, so they read back exactly) and reads them back.
class LayersIoGraph : public ::testing::Test {
protected:
    static void SetUpTestSuite() {
        dir_ = fs::temp_directory_path() / ("envy-layers-nodes-" + std::to_string(::getpid()));
        fs::create_directories(dir_ / "cache");
        testing::writeTinySceneAndSky(dir_);
        strokes_ = testing::tinyShadowStrokes(dir_);
    }
    static void TearDownTestSuite() { fs::remove_all(dir_); }

    static std::string graphText() {
        json g = {
            {"format", "envylight-graph"},
            {"version", 1},
            {"nodes",
             {{{"id", "scene"},
               {"type", "envy.Scene"},
               {"params", {{"file", "tiny.scene.json"}, {"cache_dir", "cache"}}}},
              {{"id", "env"}, {"type", "envy.EnvMap"}, {"params", {{"file", "sky.exr"}, {"face_res", 8}}}},
              {{"id", "sel"},
               {"type", "envy.Select"},
               {"params", {{"strokes", strokes_}, {"kind", "shadow"}}}},
              {{"id", "wl"},
               {"type", "envy.WriteLayers"},
               {"params", {{"file", "layers/shot.####"}, {"layout", "cube"}}}},
              {{"id", "rl"},
               {"type", "envy.ReadLayers"},
               {"params", {{"file", "layers/shot.####.layers.json"}}}},
              {{"id", "merge"}, {"type", "envy.Merge"}},
              {{"id", "write"},
               {"type", "envy.Write"},
               {"params", {{"file", "out/merged.####.exr"}, {"layout", "cube"}}}},
              {{"id", "con_sel"}, {"type", "envy.Contrast"}, {"params", {{"alpha", 0.5}}}},
              {{"id", "con_read"}, {"type", "envy.Contrast"}, {"params", {{"alpha", 0.5}}}}}},
            {"connections",
             {{{"from", "env.envmap"}, {"to", "sel.envmap"}},
              {{"from", "scene.scene"}, {"to", "sel.scene"}},
              {{"from", "sel.layers"}, {"to", "wl.layers"}},
              {{"from", "rl.layers"}, {"to", "merge.layers"}},
              {{"from", "merge.envmap"}, {"to", "write.envmap"}},
              {{"from", "sel.layers"}, {"to", "con_sel.layers"}},
              {{"from", "rl.layers"}, {"to", "con_read.layers"}}}}};
        return g.dump(2);
    }

    void SetUp() override {
        fs::remove_all(dir_ / "layers");
        fs::remove_all(dir_ / "out");
        graph_ =
            std::make_unique<Graph>(builtinNodeRegistry(), parseGraph(graphText(), "g.envy", dir_.string()));
        opts_.warning = [this](const std::string& node, const std::string& message) {
            warnings_.push_back(node + ": " + message);
        };
    }

    std::shared_ptr<const LayersValue> layers(const std::string& node, int frame = 1) {
        return valueAs<LayersValue>(ev_.evaluate(graph_->data(), node, "layers", frame, opts_));
    }
    std::shared_ptr<const EnvMapValue> merged(int frame = 1) {
        return valueAs<EnvMapValue>(ev_.evaluate(graph_->data(), "merge", "envmap", frame, opts_));
    }
    std::string file(const std::string& name) const { return (dir_ / name).string(); }

    static inline fs::path dir_;
    static inline json strokes_;
    std::unique_ptr<Graph> graph_;
    Evaluator ev_;
    EvalOptions opts_;
    std::vector<std::string> warnings_;
};

TEST_F(LayersIoGraph, TheNodeTypesAreDeclaredAsWritersAndReaders) {
    const NodeType& w = builtinNodeRegistry().get("envy.WriteLayers");
    EXPECT_TRUE(w.outputs.empty());  // a sink, like Write: `envylight render` evaluates it
    EXPECT_FALSE(w.cacheable);
    EXPECT_EQ(w.findParam("file")->pathRole, PathRole::Output);
    const NodeType& r = builtinNodeRegistry().get("envy.ReadLayers");
    ASSERT_EQ(r.outputs.size(), 1u);
    EXPECT_EQ(r.outputs[0].type, PortType::Layers);
    EXPECT_EQ(r.findParam("file")->pathRole, PathRole::Input);
}

TEST_F(LayersIoGraph, SelectWriteLayersThenReadLayersMergeWrite) {
    ev_.evaluateNode(graph_->data(), "wl", 1, opts_);
    for (const char* f : {"shot.0001.fg.exr", "shot.0001.bg.exr", "shot.0001.mask.exr", "shot.0001.t_in.exr",
                          "shot.0001.t_out.exr", "shot.0001.layers.json"})
        EXPECT_TRUE(fs::exists(dir_ / "layers" / f)) << f;
    EXPECT_EQ(probeExr(file("layers/shot.0001.fg.exr")).layout, EnvmapLayout::Cube);

    auto sel = layers("sel");
    auto read = layers("rl");
    EXPECT_TRUE(sameBits(read->foreground(), sel->foreground()));
    EXPECT_TRUE(sameBits(read->background(), sel->background()));
    ASSERT_TRUE(read->selectionMask());
    EXPECT_TRUE(sameBits(*read->selectionMask(), *sel->selectionMask()));
    ASSERT_TRUE(read->context());
    EXPECT_EQ(read->context()->kind, FeatureKind::Shadow);

    // Merge gives back the map, exactly (L = Lf + Lb); Write writes it.
    auto env = valueAs<EnvMapValue>(ev_.evaluate(graph_->data(), "env", "envmap", 1));
    EXPECT_TRUE(sameBits(merged()->map(), env->map()));
    ev_.evaluateNode(graph_->data(), "write", 1, opts_);
    const CubeMap written = loadEnvMap(file("out/merged.0001.exr"));
    EXPECT_EQ(written.faceRes(), 8);
    EXPECT_NEAR(written[0].r, env->map()[0].r, 1e-3f * env->map()[0].r);  // Write stores half floats
    EXPECT_TRUE(warnings_.empty());

    // Frame patterns: frame 2 is a set of its own.
    ev_.evaluateNode(graph_->data(), "wl", 2, opts_);
    EXPECT_TRUE(fs::exists(dir_ / "layers" / "shot.0002.layers.json"));
    EXPECT_TRUE(sameBits(layers("rl", 2)->foreground(), sel->foreground()));
}

TEST_F(LayersIoGraph, WritingWithoutTheMaskRemovesTheOneWrittenBefore) {
    ev_.evaluateNode(graph_->data(), "wl", 1, opts_);
    ASSERT_TRUE(fs::exists(dir_ / "layers" / "shot.0001.mask.exr"));
    ASSERT_TRUE(layers("rl")->selectionMask());
    graph_->setParam("wl", "mask", ParamValue(false));
    ev_.evaluateNode(graph_->data(), "wl", 1, opts_);
    EXPECT_FALSE(fs::exists(dir_ / "layers" / "shot.0001.mask.exr"));
    EXPECT_TRUE(fs::exists(dir_ / "layers" / "shot.0001.t_in.exr"));
    EXPECT_FALSE(layers("rl")->selectionMask());
}

TEST_F(LayersIoGraph, ContrastAfterReadLayersIsContrastAfterSelect) {
    ev_.evaluateNode(graph_->data(), "wl", 1, opts_);
    for (const double alpha : {0.5, 0.0, 1.3}) {
        graph_->setParam("con_sel", "alpha", alpha);
        graph_->setParam("con_read", "alpha", alpha);
        auto a = layers("con_sel"), b = layers("con_read");
        EXPECT_TRUE(sameBits(a->foreground(), b->foreground())) << alpha;
        EXPECT_TRUE(sameBits(a->background(), b->background())) << alpha;
    }
}

TEST_F(LayersIoGraph, AnEditedLayerFileIsReadAgainAndUntouchedOnesHitTheCache) {
    ev_.evaluateNode(graph_->data(), "wl", 1, opts_);
    const CubeMap before = merged()->map();
    const uint64_t key = ev_.cacheKey(graph_->data(), "rl", 1);
    const uint64_t runs = ev_.stats().evaluations;
    // Nothing changed on disk: ReadLayers and Merge come from the cache.
    EXPECT_TRUE(sameBits(merged()->map(), before));
    EXPECT_EQ(ev_.stats().evaluations, runs);
    EXPECT_EQ(ev_.cacheKey(graph_->data(), "rl", 1), key);
    EXPECT_TRUE(ev_.isCached(graph_->data(), "rl", 1));

    // Rewriting the sidecar (its own stamp) is always noticed.
    const std::string sidecar = file("layers/shot.0001.layers.json");
    fs::last_write_time(sidecar, fs::last_write_time(sidecar) + std::chrono::seconds(5));
    EXPECT_NE(ev_.cacheKey(graph_->data(), "rl", 1), key);
    const uint64_t keyAfterSidecar = ev_.cacheKey(graph_->data(), "rl", 1);

    // The user doubles Lf in an editor that saves a lat-long.
    const std::string fg = file("layers/shot.0001.fg.exr");
    const CubeMap doubled = layers("sel")->foreground() * Rgb(2.0f);
    writeExr(fg, cubeToLatLong(doubled, 32).image(), EnvmapLayout::LatLong, ExrPixelType::Float);
    fs::last_write_time(fg, fs::last_write_time(fg) + std::chrono::seconds(10));
    EXPECT_NE(ev_.cacheKey(graph_->data(), "rl", 1), keyAfterSidecar);
    EXPECT_FALSE(ev_.isCached(graph_->data(), "rl", 1));
    const uint64_t runsBefore = ev_.stats().evaluations;
    const CubeMap after = merged()->map();
    EXPECT_EQ(ev_.stats().evaluations, runsBefore + 2);  // ReadLayers and Merge, nothing upstream
    // The edit is visible: the merged map gained the foreground's light once more.
    const Rgb gain = after.integral() - before.integral(),
              fgLight = layers("sel")->foreground().integral();
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(gain[c], fgLight[c], 0.03f * fgLight[c]);
    ASSERT_EQ(warnings_.size(), 1u);
    EXPECT_EQ(warnings_[0], "rl: " + fg +
                                ": the foreground was written as a 8×48 cube and is now a 64×32 "
                                "lat-long; resampled to 8² per face");
    // Asked again, it is cached under the new key.
    const uint64_t runsAfter = ev_.stats().evaluations;
    merged();
    EXPECT_EQ(ev_.stats().evaluations, runsAfter);
}

TEST_F(LayersIoGraph, ErrorsNameTheNodeAndTheFile) {
    try {
        ev_.evaluate(graph_->data(), "rl", "layers", 1, opts_);
        FAIL() << "no error";
    } catch (const NodeError& e) {
        EXPECT_EQ(e.nodeId(), "rl");
        EXPECT_EQ(std::string(e.what()), "node 'rl': " + file("layers/shot.0001.layers.json") +
                                             ": cannot open the layers file (No such file or directory)");
    }
    graph_->setParam("wl", "file", std::string(""));
    try {
        ev_.evaluateNode(graph_->data(), "wl", 1, opts_);
        FAIL() << "no error";
    } catch (const NodeError& e) {
        EXPECT_EQ(std::string(e.what()), "node 'wl': parameter 'file' names no file");
    }
}

}  // namespace
}  // namespace envy::nodes
