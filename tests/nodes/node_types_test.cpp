// The built-in node types that need no scene, against closed forms, through graphs.
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <set>
#include <thread>

#include "core/envmap/envmap_io.h"
#include "nodes/evaluator.h"
#include "nodes/graph_file.h"
#include "test_types.h"

namespace envy::nodes {
namespace {

namespace fs = std::filesystem;
using testing::testRegistry;

TEST(BuiltinTypes, AreRegisteredOnceWithConsistentDeclarations) {
    const NodeRegistry& reg = builtinNodeRegistry();
    std::vector<std::string> ids = reg.ids();
    EXPECT_EQ(ids, (std::vector<std::string>{"envy.Blur", "envy.Brightness", "envy.Contrast", "envy.EnvMap", "envy.FillIn",
                                             "envy.Merge", "envy.ReadLayers", "envy.Render", "envy.Rotate", "envy.Scene",
                                             "envy.Select", "envy.Sharpen", "envy.Swap", "envy.TranslateHighlight",
                                             "envy.TranslateShadow", "envy.Write", "envy.WriteImage", "envy.WriteLayers"}));
    std::set<std::string> names;
    for (const NodeType* t : reg.types()) {
        EXPECT_FALSE(t->category.empty()) << t->id;
        EXPECT_FALSE(t->doc.empty()) << t->id;
        EXPECT_TRUE(names.insert(t->displayName).second) << t->displayName;
        EXPECT_TRUE(t->evaluate) << t->id;
    }
    // A second registration of an id is a programming error, caught at once.
    NodeRegistry again;
    registerBuiltinNodeTypes(again);
    EXPECT_THROW(registerBuiltinNodeTypes(again), Error);
}

TEST(BuiltinTypes, DeclarationsAreChecked) {
    NodeRegistry reg;
    auto noop = [](EvalContext&) {};
    EXPECT_THROW(reg.add("Merge", "", [](NodeDeclBuilder&) {}, noop), Error);  // no namespace
    try {
        reg.add("t.Bad", "", [](NodeDeclBuilder& b) { b.addFloat("x", 5, 0, 1); }, noop);
        FAIL();
    } catch (const Error& e) {
        EXPECT_STREQ(e.what(), "t.Bad: default of parameter 'x': 5 is out of range [0, 1]");
    }
    EXPECT_THROW(reg.add("t.Twice", "", [](NodeDeclBuilder& b) { b.addBool("x", true), b.addInt("x", 1, 0, 2); }, noop), Error);
}

/// A graph with a test.Split of a uniform source (fg = ¼ L) feeding \p type as "edit".
struct LayersGraph {
    Graph g{testRegistry()};
    Evaluator ev;
    explicit LayersGraph(const std::string& type, int res = 4) {
        g.addNode("test.Const", "src");
        g.setParam("src", "res", res);
        g.addNode("test.Split", "split");
        g.connect({"src", "envmap"}, {"split", "envmap"});
        g.addNode(type, "edit");
        g.connect({"split", "layers"}, {"edit", "layers"});
    }
    std::shared_ptr<const LayersValue> layers(const std::string& node = "edit") {
        return valueAs<LayersValue>(ev.evaluate(g.data(), node, "layers", 1));
    }
};

TEST(Merge, SumsTheLayersBackToTheMap) {
    LayersGraph t("envy.Merge");
    auto v = valueAs<EnvMapValue>(t.ev.evaluate(t.g.data(), "edit", "envmap", 1));
    auto src = valueAs<EnvMapValue>(t.ev.evaluate(t.g.data(), "src", "envmap", 1));
    ASSERT_EQ(v->map().texelCount(), src->map().texelCount());
    for (size_t k = 0; k < v->map().texelCount(); ++k) EXPECT_EQ(v->map()[k], src->map()[k]);  // ¼L + ¾L is exact here
}

TEST(Swap, ExchangesTheLayersWithoutCopying) {
    LayersGraph t("envy.Swap");
    auto in = t.layers("split"), out = t.layers();
    EXPECT_EQ(out->foregroundPtr(), in->backgroundPtr());
    EXPECT_EQ(out->backgroundPtr(), in->foregroundPtr());
}

TEST(Brightness, ScalesTheChosenLayerByScaleTimesTint) {
    LayersGraph t("envy.Brightness");
    t.g.setParam("edit", "scale", 2.0);
    t.g.setParam("edit", "tint", glm::dvec3(1.0, 0.5, 0.0));
    auto in = t.layers("split"), out = t.layers();
    EXPECT_EQ(out->backgroundPtr(), in->backgroundPtr());  // untouched, shared
    for (size_t k = 0; k < in->foreground().texelCount(); ++k) EXPECT_EQ(out->foreground()[k], in->foreground()[k] * Rgb(2, 1, 0));
    t.g.setParam("edit", "layer", std::string("background"));
    out = t.layers();
    EXPECT_EQ(out->foregroundPtr(), in->foregroundPtr());
    EXPECT_EQ(out->background()[5], in->background()[5] * Rgb(2, 1, 0));
}

TEST(Rotate, AFullTurnIsTheIdentityAndAQuarterMovesAFace) {
    // A map lit only on its +X face, rotated 90° about +Y: light at +X moves to R·(+X) = −Z.
    NodeRegistry reg;
    registerBuiltinNodeTypes(reg);
    reg.add("test.Face", "Face",
            [](NodeDeclBuilder& b) { b.output("layers", PortType::Layers); },
            [](EvalContext& ctx) {
                CubeMap fg(8);
                for (Rgb& t : fg.face(Face::PosX)) t = Rgb(1, 2, 4);
                ctx.setOutput("layers", std::make_shared<LayersValue>(std::make_shared<const CubeMap>(std::move(fg)),
                                                                      std::make_shared<const CubeMap>(CubeMap(8, Rgb(0.5f)))));
            });
    Graph g(reg);
    g.addNode("test.Face", "face");
    g.addNode("envy.Rotate", "rot");
    g.connect({"face", "layers"}, {"rot", "layers"});
    Evaluator ev;
    auto in = valueAs<LayersValue>(ev.evaluate(g.data(), "face", "layers", 1));
    g.setParam("rot", "rotation", Rotation::euler({0, 360, 0}));
    auto same = valueAs<LayersValue>(ev.evaluate(g.data(), "rot", "layers", 1));
    for (size_t k = 0; k < in->foreground().texelCount(); ++k)
        for (int c = 0; c < 3; ++c) EXPECT_NEAR(same->foreground()[k][c], in->foreground()[k][c], 1e-5f) << k;
    g.setParam("rot", "rotation", Rotation::euler({0, 90, 0}));
    auto turned = valueAs<LayersValue>(ev.evaluate(g.data(), "rot", "layers", 1));
    EXPECT_EQ(turned->backgroundPtr(), in->backgroundPtr());
    const Rgb before = in->foreground().integral(), after = turned->foreground().integral();
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(after[c], before[c], 1e-4f * before[c]);  // energy kept
    // The −Z face now holds the light; +X is dark.
    float negZ = 0, posX = 0;
    for (const Rgb& t : turned->foreground().face(Face::NegZ)) negZ += t.r;
    for (const Rgb& t : turned->foreground().face(Face::PosX)) posX += t.r;
    EXPECT_GT(negZ, 0.9f * 64);
    EXPECT_LT(posX, 0.1f * 64);
}

TEST(Blur, ZeroSizeIsAPassThroughAndBlurKeepsEnergy) {
    LayersGraph t("envy.Blur");
    auto in = t.layers("split");
    EXPECT_EQ(t.ev.evaluate(t.g.data(), "edit", "layers", 1), std::static_pointer_cast<const Value>(in));
    t.g.setParam("edit", "size", 0.05);
    auto out = t.layers();
    const Rgb a = in->foreground().integral(), b = out->foreground().integral();
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(b[c], a[c], 1e-4f * a[c]);
    // A uniform layer stays uniform under a normalised kernel.
    for (size_t k = 0; k < out->foreground().texelCount(); ++k) EXPECT_NEAR(out->foreground()[k].r, in->foreground()[k].r, 1e-4f);
}

TEST(Sharpen, RatioOneIsThePassThroughAndShrinkingKeepsEnergy) {
    LayersGraph t("envy.Sharpen");
    auto in = t.layers("split");
    EXPECT_EQ(t.layers(), in);
    t.g.setParam("edit", "ratio", 0.5);
    t.g.setParam("edit", "centre", std::string("direction"));
    auto out = t.layers();
    const Rgb a = in->foreground().integral(), b = out->foreground().integral();
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(b[c], a[c], 1e-4f * a[c]);
    EXPECT_EQ(out->backgroundPtr(), in->backgroundPtr());
}

TEST(FillInAndContrast, ExplainWhatTheLayersLack) {
    LayersGraph fill("envy.FillIn");
    try {
        fill.layers();
        FAIL();
    } catch (const NodeError& e) {
        EXPECT_EQ(e.nodeId(), "edit");
        EXPECT_NE(std::string(e.what()).find("the layers carry no selection mask"), std::string::npos) << e.what();
    }
    LayersGraph contrast("envy.Contrast");
    EXPECT_THROW(contrast.layers(), NodeError);
}

class TempDir {
public:
    TempDir() : path_(fs::temp_directory_path() / ("envy-nodes-" + std::to_string(::getpid()) + "-" + std::to_string(n()++))) {
        fs::create_directories(path_);
    }
    ~TempDir() { fs::remove_all(path_); }
    std::string operator/(const std::string& f) const { return (path_ / f).string(); }
    std::string str() const { return path_.string(); }

private:
    static int& n() {
        static int c = 0;
        return c;
    }
    fs::path path_;
};

TEST(EnvMapNode, AnExposureChangeReusesTheFilesMapAsAWeightedTerm) {
    TempDir dir;
    writeEnvMap(dir / "sky.exr", CubeMap(4, Rgb(0.5f, 1.0f, 2.0f)), EnvmapLayout::Cube);
    const std::string text = R"({"format": "envylight-graph", "version": 1, "nodes": [
        {"id": "env", "type": "envy.EnvMap", "params": {"file": "sky.exr", "face_res": 4}}]})";
    Graph g(builtinNodeRegistry(), parseGraph(text, "g.envy", dir.str()));
    Evaluator ev;
    const auto plain = valueAs<EnvMapValue>(ev.evaluate(g.data(), "env", "envmap", 1));
    const size_t reads = ev.resources().makeCount();
    g.setParam("env", "exposure", 2.0);
    const auto bright = valueAs<EnvMapValue>(ev.evaluate(g.data(), "env", "envmap", 1));
    EXPECT_EQ(ev.resources().makeCount(), reads);  // the file was not read again
    ASSERT_EQ(bright->linear()->terms().size(), 1u);
    EXPECT_EQ(bright->linear()->terms()[0].basis, plain->linear()->terms()[0].basis);  // the same texels
    EXPECT_EQ(bright->linear()->terms()[0].weight, Rgb(4.0f));
    EXPECT_EQ(bright->map().at(Face::NegZ, 3, 0), Rgb(2, 4, 8));  // 2² · (0.5, 1, 2)
    // Another face resolution is another map, read and resampled anew.
    g.setParam("env", "face_res", 2);
    ev.evaluate(g.data(), "env", "envmap", 1);
    EXPECT_EQ(ev.resources().makeCount(), reads + 1);
}

TEST(EnvMapNode, ReadsTurnsAndExposesAndSeesTheFileChange) {
    TempDir dir;
    CubeMap m(4, Rgb(0.5f, 1.0f, 2.0f));
    for (Rgb& t : m.face(Face::PosY)) t = Rgb(8.0f);
    writeEnvMap(dir / "sky.exr", m, EnvmapLayout::Cube);
    const std::string text = R"({"format": "envylight-graph", "version": 1, "nodes": [
        {"id": "env", "type": "envy.EnvMap", "params": {"file": "sky.exr", "face_res": 4, "exposure": 1}}]})";
    Graph g(builtinNodeRegistry(), parseGraph(text, "g.envy", dir.str()));
    Evaluator ev;
    auto v = valueAs<EnvMapValue>(ev.evaluate(g.data(), "env", "envmap", 1));
    EXPECT_EQ(v->map().at(Face::PosX, 1, 1), Rgb(1, 2, 4));  // 2^1 · (0.5, 1, 2)
    EXPECT_EQ(v->map().at(Face::PosY, 2, 2), Rgb(16));
    // Rotated 90° about X the +Y light moves to R·(+Y) = +Z.
    g.setParam("env", "rotation", Rotation::euler({90, 0, 0}));
    v = valueAs<EnvMapValue>(ev.evaluate(g.data(), "env", "envmap", 1));
    EXPECT_GT(v->map().at(Face::PosZ, 1, 2).r, 12.0f);
    EXPECT_GT(v->map().at(Face::PosZ, 2, 1).r, 12.0f);
    EXPECT_LT(v->map().at(Face::PosY, 1, 1).r, 4.0f);
    g.setParam("env", "rotation", Rotation());
    // Rewriting the file (another size, so the stamp changes even within one clock tick)
    // changes the cache key: the node reads it again.
    const uint64_t key = ev.cacheKey(g.data(), "env", 1);
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    writeEnvMap(dir / "sky.exr", CubeMap(8, Rgb(0.25f)), EnvmapLayout::Cube);
    EXPECT_NE(ev.cacheKey(g.data(), "env", 1), key);
    v = valueAs<EnvMapValue>(ev.evaluate(g.data(), "env", "envmap", 1));
    EXPECT_EQ(v->map().at(Face::PosY, 2, 2), Rgb(0.5f));
    // A missing file is the node's error, naming the file.
    g.setParam("env", "file", std::string("nope.exr"));
    try {
        ev.evaluate(g.data(), "env", "envmap", 1);
        FAIL();
    } catch (const NodeError& e) {
        EXPECT_EQ(e.nodeId(), "env");
        EXPECT_NE(std::string(e.what()).find(dir / "nope.exr"), std::string::npos) << e.what();
    }
}

TEST(WriteNode, WritesOneFilePerFrameEveryTimeItIsAsked) {
    TempDir dir;
    writeEnvMap(dir / "sky.exr", CubeMap(4, Rgb(0.5f)), EnvmapLayout::Cube);
    const std::string text = R"({"format": "envylight-graph", "version": 1, "frames": {"start": 1, "end": 3}, "nodes": [
        {"id": "env", "type": "envy.EnvMap", "params": {"file": "sky.exr", "face_res": 4},
         "keys": {"exposure": [{"frame": 1, "value": 0}, {"frame": 3, "value": 2}]}},
        {"id": "out", "type": "envy.Write", "params": {"file": "out/env.####.exr", "layout": "latlong", "height": 8}}],
      "connections": [{"from": "env.envmap", "to": "out.envmap"}]})";
    const GraphData g = parseGraph(text, "g.envy", dir.str());
    Evaluator ev;
    for (int f = g.frames.start; f <= g.frames.end; ++f) ev.evaluateNode(g, "out", f);
    for (int f = 1; f <= 3; ++f) {
        const EnvMapFile file = readEnvMap(dir / ("out/env.000" + std::to_string(f) + ".exr"), 4);
        EXPECT_EQ(file.layout, EnvmapLayout::LatLong);
        EXPECT_EQ(file.height, 8);
        EXPECT_NEAR(file.map.mean().r, 0.5f * std::exp2(float(f - 1)), 0.01f) << f;  // exposure 0, 1, 2 stops
    }
    fs::remove(dir / "out/env.0002.exr");
    ev.evaluateNode(g, "out", 2);  // not cached: the file is written again
    EXPECT_TRUE(fs::exists(dir / "out/env.0002.exr"));
}

}  // namespace
}  // namespace envy::nodes
